"""``ridecomfort render RUN_DIR [RUN_DIR ...]``: saved runs (:mod:`ridecomfort_mj.io.runfile`)
side by side to an mp4 through :func:`ridecomfort_mj.render.render_runs`. Exit codes: 0
written, 2 bad arguments or run files, 3 no off-screen GL or no ffmpeg."""

from __future__ import annotations

import sys

from ridecomfort_mj.cli import _common

VIEWS = ("car", "passenger")


def register(subparsers) -> None:
    from ridecomfort_mj.render import AUTO_MAGNIFY_DISPLACEMENT, AUTO_MAGNIFY_MAX

    p = subparsers.add_parser(
        "render",
        help="render saved runs off-screen to an mp4 (passenger side view or following car)",
        description=(
            "Render run directories (run.npz + run.json, see ridecomfort_mj.io.runfile) to an mp4 "
            "with off-screen OpenGL (MUJOCO_GL=egl, falling back to osmesa) and ffmpeg. "
            "The passenger view draws q0 + k (q - q0) on the 25 passenger joints (k = "
            "--magnify, written on each frame with the time). Several RUN_DIRs are shown "
            "side by side. Exit 2: bad arguments or run files; 3: no GL or no ffmpeg."
        ),
    )
    p.add_argument("run_dirs", nargs="+", metavar="RUN_DIR", help="saved run directory")
    p.add_argument(
        "--view",
        choices=VIEWS,
        default=None,
        help="passenger (side view, magnified) or car (following camera); "
        "default: car for car runs (simulate --mode car), passenger otherwise",
    )
    p.add_argument(
        "--magnify",
        default="auto",
        metavar="K|auto",
        help="magnification k of the passenger's motion about its equilibrium; "
        f"'auto' (default): the largest of 1, 2, 5, 10, ... up to "
        f"{AUTO_MAGNIFY_MAX:g} that keeps every body within "
        f"{AUTO_MAGNIFY_DISPLACEMENT:g} m of its equilibrium place, the same "
        f"for all panels. The car view is not magnified",
    )
    p.add_argument("--fps", type=float, default=30.0, help="frames per second (default 30)")
    p.add_argument("--width", type=int, default=640, help="panel width [px] (default 640)")
    p.add_argument("--height", type=int, default=480, help="panel height [px] (default 480)")
    p.add_argument(
        "--labels",
        default=None,
        metavar="A,B",
        help="comma-separated panel labels (default: each run's meta.label or directory name)",
    )
    p.add_argument(
        "--camera",
        default=None,
        metavar="NAME",
        help="use this model camera instead of the view's free camera",
    )
    p.add_argument(
        "--overlay",
        action="store_true",
        help="two passenger runs: add a panel with the second run solid and the first as a "
        "translucent blue ghost over it",
    )
    p.add_argument(
        "--difference-gain",
        default=None,
        metavar="G|auto",
        help="two passenger runs: draw the second run's difference from the first "
        "magnified by G (written on the panel); 'auto': the largest of 1, 2, 5, ... up to "
        "20 that moves a body by at most 0.05 m. Default: as recorded",
    )
    p.add_argument(
        "--subframes",
        default="auto",
        metavar="N|auto",
        help="car view: renders averaged into each frame (motion blur); 'auto' (default): "
        "1 while the wheels turn less than 0.45 revolution a frame, more above",
    )
    p.add_argument("--shadows", action="store_true", help="render shadows (slower)")
    p.add_argument(
        "--out",
        default=None,
        metavar="FILE.mp4",
        help="output file (default RUN_DIR/<view>.mp4 of the first run)",
    )
    p.set_defaults(func=run)


#: The options :func:`ridecomfort_mj.render.options.render_dirs` takes as they are.
OPTIONS = (
    "view magnify fps width height labels camera overlay difference_gain subframes shadows"
).split()


def run(args) -> int:
    from ridecomfort_mj import render
    from ridecomfort_mj.render.options import render_dirs

    bar = _common.ProgressBar("render", None)  # n/total frames, on a terminal only
    try:
        options = {k: getattr(args, k) for k in OPTIONS}
        info = render_dirs(args.run_dirs, args.out, **options, progress=bar)
        bar.finish()
    except render.RenderUnavailable as exc:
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
