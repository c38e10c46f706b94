"""``ridecomfort study sweep-effort``: the front of control at equal effort, per preset:
one call of :func:`ridecomfort_mj.studies.effort.sweep_effort`, its typed result written
by :func:`ridecomfort_mj.output.write` (``sweep_effort.json``, ``.csv``, ``.png``).
"""

from __future__ import annotations

from pathlib import Path

from ridecomfort_mj.cli import _common
from ridecomfort_mj.cli import control_options as co
from ridecomfort_mj.cli.options import add_effort_arguments, effort_budget_from_args
from ridecomfort_mj.errors import ParameterError
from ridecomfort_mj.passenger.parameters import DEFAULT_PRESET, LEGACY_PRESET


def register_study(sub) -> None:
    p = sub.add_parser(
        "sweep-effort",
        help="control at equal effort: ARC reduction vs peak force, power, ISO a_w,z and "
        "delay crossover per passenger preset (JSON, CSV, PNG)",
    )
    p.add_argument(
        "--passenger",
        default=",".join(dict.fromkeys((DEFAULT_PRESET, LEGACY_PRESET))),
        metavar="PRESET[,PRESET...]",
        help="comma-separated passenger presets (docs/passenger.md, 'Presets')",
    )
    p.add_argument(
        "--R-values",
        dest="R_values",
        default="3e-6,1e-5,3e-5,1e-4,3e-4,1e-3",
        help="comma-separated control weights R [1/N^2]",
    )
    p.add_argument("--duration", type=float, default=10.0, help="reference road duration [s] (> 0)")
    p.add_argument("--speed", type=float, default=25.0, help="car speed [m/s] (> 0)")
    p.add_argument(
        "--max-delay-ms",
        type=float,
        default=100.0,
        help="end of the delay scan for each design's destabilising delay [ms] (longer "
        "scans cost seconds per design)",
    )
    p.add_argument(
        "--choose",
        action="store_true",
        help="also pick R from the budget per preset (bisection; robustness runs on A-C, bump)",
    )
    co.add_observer_argument(p)
    add_effort_arguments(p, duration_help="default: --duration")
    p.add_argument("--out", type=Path, required=True, metavar="DIR", help="output directory")
    p.add_argument("--force", action="store_true", help="replace a non-empty foreign --out")
    p.set_defaults(func=run_sweep_effort)


def run_sweep_effort(args) -> int:
    from ridecomfort_mj import output
    from ridecomfort_mj.io import resultdir
    from ridecomfort_mj.studies import effort as E

    if not (args.duration > 0 and args.duration < 1e4):
        raise ParameterError(f"--duration must be > 0 s, got {args.duration}")
    if not (args.speed > 0 and args.speed < 1e3):
        raise ParameterError(f"--speed must be > 0 m/s, got {args.speed}")
    names = [n.strip() for n in args.passenger.split(",") if n.strip()]
    Rs = co.number_list(args.R_values, "--R-values", positive=True)
    if not (args.max_delay_ms > 0 and args.max_delay_ms <= 500):
        raise ParameterError(f"--max-delay-ms must lie in (0, 500] ms, got {args.max_delay_ms}")
    budget = effort_budget_from_args(args, duration=args.duration, speed=args.speed)
    resultdir.check_out_dir(args.out, force=args.force)
    result = E.sweep_effort(  # checks the preset names before any run
        names,
        Rs,
        budget=budget,
        max_delay=1e-3 * args.max_delay_ms,
        choose=args.choose,
        observer=args.observer,
        progress=_common.ProgressBar("study sweep-effort"),
    )
    written = output.write(result, args.out, command=_common.command_line(), force=args.force)
    print(f"wrote {args.out}/: {', '.join(written)}")
    return 0
