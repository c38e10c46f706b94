"""``ridecomfort simulate``: the full car over a road (Chapter 3 of the spec).

Parses the options and hands them to :func:`ridecomfort_mj.studies.simulate.run`; the
result (``summary.json``, ``signals.npz``, ``run.json`` + ``run.npz``, the ``--export``
files and the plots) goes to :func:`ridecomfort_mj.output.write`.
"""

from __future__ import annotations

import sys

from ridecomfort_mj.cli import _common
from ridecomfort_mj.cli.options import (
    add_neck_argument,
    add_param_options,
    add_passenger_argument,
    add_plots_argument,
    add_seed_argument,
    is_parameter_file,
    passenger_parameters_from_args,
    seat_from_args,
    vehicle_from_args,
)
from ridecomfort_mj.errors import ParameterError


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "simulate",
        help="drive the full car over an ISO 8608 road, a bump or a measured profile",
        description=(
            "Full-car run (spec Chapter 3): Dugoff tyres, ISO 8608 roads (left/right "
            "tracks), optional 1-degree-style step steer. Writes summary.json, "
            "run.json + run.npz (for `ridecomfort render DIR`), "
            "signals.npz and PNG plots to --out."
        ),
    )
    p.add_argument(
        "--road",
        default="A",
        metavar="A..H|bump|flat|FILE.csv",
        help="ISO 8608 class A-H, 'bump', 'flat' or a CSV 'x, z_left, z_right' [m] (default A)",
    )
    p.add_argument(
        "--road-coherence",
        default="independent",
        choices=("independent", "isotropic"),
        help="left/right tracks of an ISO 8608 road: independent (as the spec; "
        "default) or coherent by the isotropic-surface model (Kamash & Robson "
        "1978; road.isotropic_coherence)",
    )
    p.add_argument("--speed", type=float, default=25.0, help="initial speed [m/s] (default 25)")
    p.add_argument("--duration", type=float, default=10.0, help="simulated time [s] (default 10)")
    add_seed_argument(p)
    p.add_argument(
        "--steer-step-deg",
        type=float,
        default=0.0,
        metavar="DEG",
        help="front steer step [deg] applied at --steer-step-time (default 0)",
    )
    p.add_argument(
        "--steer-step-time",
        type=float,
        default=1.0,
        metavar="S",
        help="time of the steer step [s] (default 1, Sec. 3.13)",
    )
    p.add_argument(
        "--speed-hold",
        action="store_true",
        help="hold the initial speed with a PI controller on the wheel torques",
    )
    p.add_argument(
        "--seat",
        default="rr",
        help="seat track to report (and, in the scene and "
        "one-way modes, where the passenger sits): fl, fr, rl, rr (default rr)",
    )
    p.add_argument(
        "--mode",
        default="scene",
        choices=("scene", "one-way", "car"),
        help="scene: car + seat + passenger in one model, two-way coupled; "
        "one-way: the car alone, its seat motion then drives the "
        "passenger-only model (the dissertation's way); car: the car alone "
        "(default scene)",
    )
    p.add_argument("--out", required=True, metavar="DIR", help="output directory (created)")
    add_plots_argument(p)
    p.add_argument(
        "--export",
        action="append",
        default=[],
        choices=("csv", "parquet", "mat"),
        help="also write signals.csv / signals.parquet (units in the column names) "
        "or signals.mat (signals and the linear model A, B, C, D, K, L); "
        "repeat for several",
    )
    add_param_options(p)
    p.add_argument(
        "--strict",
        action="store_true",
        help="fail (exit 1, nothing written) on a plausibility warning",
    )
    _common.add_force(p)
    add_passenger_argument(p)
    add_neck_argument(p)
    p.set_defaults(func=run)


def check_arguments(args) -> None:
    """Every option of ``simulate`` checked before any computing (ParameterError)."""
    from ridecomfort_mj import vehicle
    from ridecomfort_mj.io import resultdir
    from ridecomfort_mj.studies import simulate as sim

    if args.seat not in vehicle.SEATS:
        raise ParameterError(f"unknown seat {args.seat!r}; allowed: {', '.join(vehicle.SEATS)}")
    _common.number("speed", args.speed, lo=0.0, hi=sim.SPEED_MAX, unit="m/s")
    _common.number("duration", args.duration, lo=sim.DURATION_MIN, unit="s")
    lim = sim.STEER_MAX_DEG
    _common.number("steer_step_deg", args.steer_step_deg, lo=-lim, hi=lim, unit="deg")
    _common.number("steer_step_time", args.steer_step_time, lo=0.0, unit="s")
    if args.seed < 0:
        raise ParameterError(f"--seed must be an integer >= 0, got {args.seed}")
    resultdir.check_out_dir(args.out, force=args.force)
    sim.check_memory(args)


def run(args) -> int:
    from ridecomfort_mj import output
    from ridecomfort_mj.studies import simulate as sim

    check_arguments(args)
    pas = args.passenger if args.passenger and is_parameter_file(args.passenger) else None
    cfg = sim.SimulateConfig(
        **{k: getattr(args, k) for k in _CONFIG_KEYS},
        export=tuple(args.export),
        plots=not args.no_plots,
        vehicle=vehicle_from_args(args),
        seat_params=seat_from_args(args),
        passenger=None if args.mode == "car" else passenger_parameters_from_args(args),
        parameter_files={"vehicle": args.vehicle, "seat": args.seat_params, "passenger": pas},
        arguments={k: v for k, v in vars(args).items() if k != "func"},
    )
    # staged from the start, as before: the folder shows the run under way; a stopped run
    # leaves nothing in --out
    with _common.out_folder(args) as stage:
        bar = _common.ProgressBar(f"simulate {args.mode}", duration=args.duration)
        pbar = _common.ProgressBar("simulate passenger (one-way)", duration=args.duration)
        try:
            result = sim.run(cfg, progress=bar, passenger_progress=pbar)
            bar.finish()
            pbar.finish()
        finally:
            bar.close()
            pbar.close()
        for line in result.warning_lines():
            print(f"ridecomfort simulate: warning: {line}", file=sys.stderr)
        written = output.write(
            result, stage, command=_common.command_line(), plots=cfg.plots, staged=False
        )
    print(f"wrote {args.out}/: {', '.join(written)}")
    return 0


_CONFIG_KEYS = (
    "road road_coherence speed duration seed steer_step_deg steer_step_time speed_hold seat "
    "mode strict neck_deflection"
).split()
