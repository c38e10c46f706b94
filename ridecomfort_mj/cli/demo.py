"""``ridecomfort demo``, the main job (``make demo``). Options: the settings of
:class:`~ridecomfort_mj.studies.demo.DemoConfig`, ``VideoOptions`` and the parameter choice;
one :func:`ridecomfort_mj.studies.demo.study`, written by :func:`ridecomfort_mj.output.write`."""

from __future__ import annotations

import time
from pathlib import Path

from ridecomfort_mj.cli import _common, options
from ridecomfort_mj.studies import demo

#: What marks a demo folder written before manifests (replaced without --force).
LEGACY_OUTPUT = ("summary.json", "report.md")


def register(sub) -> None:
    p = sub.add_parser(
        "demo",
        help="the main demo: the ride scene passive vs active, metrics, plots, videos, report",
        description="The embedded default scenario: the car with the passenger in the "
        "rear-right seat (one two-way coupled MuJoCo model) drives 10 s at 25 m/s over a smooth "
        "ISO 8608 road, once with the passive seat and once with the active seat (observer-based "
        "LQR). Prints the comfort table (ISO 2631-1, BS 6841, VDI 2057, absorbed power, ARC) and "
        "writes summary.json, PNG plots, two videos (passenger side view passive | active, "
        "magnified; the car over the road) and report.md into --out.",
    )
    p.add_argument("--out", type=Path, default=Path("results/demo"), help="output directory")
    options.add_settings(p, demo.DemoConfig)
    options.add_settings(p, demo.VideoOptions)
    options.add_settings(p, options.ParameterChoice)
    _common.add_force(p)
    p.set_defaults(func=run)


def run(args) -> int:
    from ridecomfort_mj import output

    t0 = time.perf_counter()
    choice = options.choice(args)
    cfg = options.from_args(demo.DemoConfig, args, passenger=args.passenger)
    video = options.from_args(demo.VideoOptions, args)
    parts = demo.progress_parts(cfg.duration, video.fps, videos=video.videos)
    bar = _common.ProgressBar("demo", parts=parts)
    try:
        result = demo.study(cfg, bar.part, choice=choice, video=video)
        bar.at(demo.STAGE_OUTPUTS)
        # write_files draws the figures: the reports embed them (the demo has no --no-plots)
        kw = {"plots": False, "force": args.force, "legacy": LEGACY_OUTPUT, "echo": None}
        written = output.write(result, args.out, command=_common.command_line(), **kw)
        bar.finish()
    finally:
        bar.close()
    out = args.out
    print(
        f"\n{result.summary()}\n\nwrote {out}/: {', '.join(written)} (render again with "
        f"`ridecomfort render {out}/runs/passive {out}/runs/active --view passenger`) in "
        f"{time.perf_counter() - t0:.0f} s"
    )
    return 0
