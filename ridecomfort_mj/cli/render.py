"""``ridecomfort render RUN_DIR [RUN_DIR ...]``: saved runs side by side to an mp4 (options:
:class:`ridecomfort_mj.render.options.RenderOptions`). Exit 0 written, 2 bad arguments or
run files, 3 no off-screen GL or no ffmpeg."""

from __future__ import annotations

import sys

from ridecomfort_mj.cli import _common
from ridecomfort_mj.cli.options import add_settings, from_args
from ridecomfort_mj.errors import RenderUnavailable
from ridecomfort_mj.render.options import RenderOptions


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "render",
        help="render saved runs off-screen to an mp4 (passenger side view or following car)",
        description="Render run directories (run.npz + run.json, see ridecomfort_mj.io.runfile) "
        "to an mp4 with off-screen OpenGL (MUJOCO_GL=egl, falling back to osmesa) and ffmpeg. "
        "The passenger view draws q0 + k (q - q0) on the 25 passenger joints (k = --magnify, "
        "written on each frame with the time). Several RUN_DIRs are shown side by side. "
        "Exit 2: bad arguments or run files; 3: no GL or no ffmpeg.",
    )
    p.add_argument("run_dirs", nargs="+", metavar="RUN_DIR", help="saved run directory")
    add_settings(p, RenderOptions)
    p.add_argument("--out", metavar="FILE.mp4", help="default: <view>.mp4 in the first RUN_DIR")
    p.set_defaults(func=run)


def run(args) -> int:
    bar = _common.ProgressBar("render", None)  # n/total frames, on a terminal only
    try:
        info = from_args(RenderOptions, args).render(args.run_dirs, args.out, progress=bar)
        bar.finish()
    except RenderUnavailable as exc:
        print(f"ridecomfort render: error: {exc}", file=sys.stderr)
        return 3
    finally:
        bar.close()
    print(
        f"wrote {info.path} ({info.n_frames} frames, {info.width}x{info.height} px, "
        f"{info.fps:g} fps, motion x{info.magnify:g}; "
        f"{info.frames_per_second_rendered:.1f} frames/s rendered)"
    )
    return 0
