"""``ridecomfort demo``: the main job (what ``make demo`` runs).

Parses the options, runs :func:`ridecomfort_mj.studies.demo.study` and hands its result
(summary.json, figures, runs, videos, report.md, report.html) to
:func:`ridecomfort_mj.output.write`.
"""

from __future__ import annotations

import time
from pathlib import Path

from ridecomfort_mj import road as road_mod
from ridecomfort_mj.cli import _common
from ridecomfort_mj.cli.options import (
    add_param_options,
    add_passenger_argument,
    add_road_argument,
    add_seed_argument,
    is_parameter_file,
    passenger_parameters_from_args,
    seat_from_args,
    vehicle_from_args,
)
from ridecomfort_mj.errors import ParameterError

#: What marks a demo folder written before manifests (replaced without --force).
LEGACY_OUTPUT = ("summary.json", "report.md")


def register(sub) -> None:
    p = sub.add_parser(
        "demo",
        help="the main demo: the ride scene passive vs active, metrics, plots, videos, report",
        description=(
            "The embedded default scenario: the car with the passenger in the rear-right "
            "seat (one two-way coupled MuJoCo model) drives 10 s at 25 m/s over a smooth "
            "ISO 8608 road, once with the passive seat and once with the active seat "
            "(observer-based LQR). Prints the comfort table (ISO 2631-1, BS 6841, "
            "VDI 2057, absorbed power, ARC) and writes summary.json, PNG plots, two videos "
            "(passenger side view passive | active, magnified; the car over the road) and "
            "report.md into --out."
        ),
    )
    p.add_argument("--out", type=Path, default=Path("results/demo"), help="output directory")
    add_road_argument(p, "A", help="ISO 8608 class A-H")
    p.add_argument("--speed", type=float, default=25.0, help="speed [m/s] (> 0)")
    p.add_argument("--duration", type=float, default=10.0, help="simulated time [s] (> 2)")
    add_seed_argument(p, help="road seed")
    p.add_argument("--no-video", action="store_true", help="skip the videos")
    p.add_argument(
        "--video-size",
        default="480x640",
        help="passenger panel size WxH [px] (portrait: the seated passenger is tall); the car "
        "video is 2W x 9W/8",
    )
    p.add_argument("--fps", type=float, default=30.0, help="video frame rate")
    add_param_options(p)
    _common.add_force(p)
    add_passenger_argument(p)
    p.set_defaults(func=run)


def _size(text: str) -> tuple[int, int]:
    try:
        w, h = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise ParameterError(f"--video-size must look like 480x360, got {text!r}") from None
    if w < 16 or h < 16:
        raise ParameterError(f"--video-size must be at least 16x16 px, got {text!r}")
    return w, h


def run(args) -> int:
    from ridecomfort_mj import output
    from ridecomfort_mj.studies import demo

    t0 = time.perf_counter()
    road_class = road_mod.road_name(args.road, road_mod.ISO8608_CLASSES, what="--road")
    pas = passenger_parameters_from_args(args)  # an unknown preset fails here, before any run
    cfg = demo.DemoConfig(
        road=road_class,
        speed=args.speed,
        duration=args.duration,
        seed=args.seed,
        passenger=args.passenger,
    )
    video = None if args.no_video else demo.VideoOptions(_size(args.video_size), args.fps)
    vparams, seat_params = vehicle_from_args(args), seat_from_args(args)
    files = {"vehicle": args.vehicle, "seat": args.seat_params, "passenger": None}
    if args.passenger is not None and is_parameter_file(args.passenger):
        files["passenger"] = args.passenger
    parts = demo.progress_parts(cfg.duration, args.fps, videos=video is not None)
    bar = _common.ProgressBar("demo", parts=parts)
    try:
        result = demo.study(
            cfg,
            bar.part,
            vehicle_params=vparams,
            passenger_params=pas,
            seat_params=seat_params,
            parameter_files=files,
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
    print()
    print(result.summary())
    out = args.out
    print(
        f"\nwrote {out}/: {', '.join(written)} (render again with `ridecomfort render "
        f"{out}/runs/passive {out}/runs/active --view passenger`) in "
        f"{time.perf_counter() - t0:.0f} s"
    )
    return 0
