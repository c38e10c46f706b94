"""``ridecomfort study sweep-r|sweep-preload|sweep-comfort``: the active-seat sweeps of
issue 12 (:mod:`ridecomfort_mj.studies.control_sweeps`; each command's options are the
settings of its configuration there, :data:`~ridecomfort_mj.studies.control_sweeps.OPTIONS`).

* ``study sweep-r --roads A,B,C,bump --R-values 1e-6,...,1e-2 --out DIR``
* ``study sweep-preload --preloads-n 5,20,50,100 --out DIR`` (backrest preload → q0)
* ``study sweep-comfort --rhos 0,0.1,...,3 --out DIR`` (the comfort-aware design's front)

Each writes ``<name>.json``, ``<name>.csv`` and ``<name>_pareto.png`` into ``--out``; the
points are runs of the study runner under ``--out/runs`` (parallel, resumable).
"""

from __future__ import annotations

from pathlib import Path

from ridecomfort_mj import output
from ridecomfort_mj.cli import _common
from ridecomfort_mj.cli import options as opt
from ridecomfort_mj.studies import control_sweeps
from ridecomfort_mj.studies.control import Execution

HELP = {
    "sweep-r": "control weight R (1e-6..1e-2) x road (A, B, C, bump): table + Pareto plot",
    "sweep-preload": "backrest minimum preload (changes q0): table + Pareto plot",
    "sweep-comfort": "comfort-aware design: front over the weight rho, recommended design",
}


def register_study(sub) -> None:
    for command, cls in control_sweeps.OPTIONS.items():
        p = sub.add_parser(command, help=HELP[command])
        opt.add_settings(p, cls)
        p.add_argument("--out", type=Path, required=True, metavar="DIR", help="output directory")
        opt.add_passenger_argument(p)
        opt.add_executor_options(p)
        p.set_defaults(func=run, control_sweep=command)


def run(args) -> int:
    options = opt.from_args(control_sweeps.OPTIONS[args.control_sweep], args)
    _common.writable_out(args.out)
    passenger = opt.passenger_parameters_from_args(args)
    execution = Execution(
        out=args.out, **opt.executor_from_args(args), progress=_common.ProgressBar("sweep points")
    )
    bar = _common.ProgressBar(f"study {args.control_sweep}")
    try:
        result = control_sweeps.run(
            **options.keywords(), passenger=passenger, execution=execution, progress=bar
        )
    finally:
        bar.close()
    output.write(result, args.out, command=_common.command_line(), staged=False)
    return 0
