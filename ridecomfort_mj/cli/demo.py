"""``ridecomfort demo``: the main job (what ``make demo`` runs).

The options are the settings of :class:`ridecomfort_mj.studies.demo.DemoConfig`,
:class:`~ridecomfort_mj.studies.demo.VideoOptions` and the parameter choice;
:func:`ridecomfort_mj.studies.demo.study` runs it and :func:`ridecomfort_mj.output.write`
writes summary.json, the figures, runs, videos, report.md and report.html.
"""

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
    options.add_settings(p, demo.DemoConfig, skip=("seed",))
    options.add_seed_argument(p, help="road seed")
    options.add_settings(p, demo.VideoOptions)
    options.add_settings(p, options.ParameterChoice)
    _common.add_force(p)
    p.set_defaults(func=run)


def run(args) -> int:
    from ridecomfort_mj import output

    t0 = time.perf_counter()
    choice = options.choice(args)
    pas = choice.passenger_parameters()  # an unknown preset fails here, before any run
    cfg = options.from_args(demo.DemoConfig, args, passenger=args.passenger)
    video = options.from_args(demo.VideoOptions, args)
    bar = _common.ProgressBar(
        "demo", parts=demo.progress_parts(cfg.duration, video.fps, videos=video.videos)
    )
    try:
        result = demo.study(
            cfg,
            bar.part,
            vehicle_params=choice.vehicle_parameters(),
            passenger_params=pas,
            seat_params=choice.seat(),
            parameter_files=choice.sources(),
            video=video,
        )
        bar.at(demo.STAGE_OUTPUTS)
        # write_files draws the figures: the reports embed them (the demo has no --no-plots)
        written = output.write(
            result,
            args.out,
            command=_common.command_line(),
            plots=False,
            force=args.force,
            legacy=LEGACY_OUTPUT,
            echo=None,
        )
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
