"""``ridecomfort study sweep-effort``: the front of control at equal effort, per preset:
one call of :func:`ridecomfort_mj.studies.effort.sweep_effort` with the options of
:class:`~ridecomfort_mj.studies.effort.SweepEffortOptions` and
:class:`~ridecomfort_mj.studies.effort.EffortOptions`, its typed result written by
:func:`ridecomfort_mj.output.write` (``sweep_effort.json``, ``.csv``, ``.png``).
"""

from __future__ import annotations

from pathlib import Path

from ridecomfort_mj import output
from ridecomfort_mj.cli import _common
from ridecomfort_mj.cli import options as opt
from ridecomfort_mj.io import resultdir
from ridecomfort_mj.studies import effort as E


def register_study(sub) -> None:
    p = sub.add_parser(
        "sweep-effort",
        help="control at equal effort: ARC reduction vs peak force, power, ISO a_w,z and "
        "delay crossover per passenger preset (JSON, CSV, PNG)",
    )
    opt.add_settings(p, E.SweepEffortOptions)
    opt.add_effort_arguments(p)
    p.add_argument("--out", type=Path, required=True, metavar="DIR", help="output directory")
    p.add_argument("--force", action="store_true", help="replace a non-empty foreign --out")
    p.set_defaults(func=run_sweep_effort)


def run_sweep_effort(args) -> int:
    options = opt.from_args(E.SweepEffortOptions, args)
    budget = opt.effort_budget_from_args(args, duration=options.duration, speed=options.speed)
    resultdir.check_out_dir(args.out, force=args.force)
    result = E.sweep_effort(  # checks the preset names before any run
        **options.keywords(), budget=budget, progress=_common.ProgressBar("study sweep-effort")
    )
    written = output.write(result, args.out, command=_common.command_line(), force=args.force)
    print(f"wrote {args.out}/: {', '.join(written)}")
    return 0
