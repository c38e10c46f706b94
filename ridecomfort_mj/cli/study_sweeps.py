"""``ridecomfort study sweep-r|sweep-preload|sweep-comfort``: the active-seat sweeps of
issue 12 (:mod:`ridecomfort_mj.studies.control_sweeps`).

* ``study sweep-r --roads A,B,C,bump --R-values 1e-6,...,1e-2 --out DIR``
* ``study sweep-preload --preloads-n 5,20,50,100 --out DIR`` (backrest preload → q0)
* ``study sweep-comfort --rhos 0,0.1,...,3 --out DIR`` (the comfort-aware design's front)

Each writes ``<name>.json``, ``<name>.csv`` and ``<name>_pareto.png`` into ``--out``; the
points are runs of the study runner under ``--out/runs`` (parallel, resumable).
"""

from __future__ import annotations

from ridecomfort_mj.cli import _common
from ridecomfort_mj.cli.control_options import (
    add_observer_argument,
    add_study_arguments,
    check_study_arguments,
    floats,
)
from ridecomfort_mj.cli.options import (
    add_executor_options,
    add_passenger_argument,
    add_road_argument,
    executor_from_args,
    passenger_parameters_from_args,
)

#: command -> (its values option, dest, default, help)
SWEEPS = {
    "sweep-r": (
        "--R-values",
        "R_values",
        "1e-6,3e-6,1e-5,3e-5,1e-4,3e-4,1e-3,3e-3,1e-2",
        "comma-separated R [1/N^2]",
        "control weight R (1e-6..1e-2) x road (A, B, C, bump): table + Pareto plot",
    ),
    "sweep-preload": (
        "--preloads-n",
        "preloads_n",
        "5,20,50,100",
        "comma-separated preloads [N]",
        "backrest minimum preload (changes q0): table + Pareto plot",
    ),
    "sweep-comfort": (
        "--rhos",
        "rhos",
        "0,0.03,0.1,0.2,0.3,0.5,1,2,3",
        "comma-separated comfort weights rho [s^4/m^2] on every channel (0 = ARC design)",
        "comfort-aware design: front over the weight rho, recommended design",
    ),
}


def register_study(sub) -> None:
    for command, (opt, dest, default, vhelp, help_) in SWEEPS.items():
        p = sub.add_parser(command, help=help_)
        if command == "sweep-r":
            add_road_argument(p, "A,B,C,bump", many=True)
        else:
            add_road_argument(p, "B")
        p.add_argument(opt, default=default, dest=dest, help=vhelp)
        add_study_arguments(p)
        add_observer_argument(p)
        p.add_argument(
            "--no-crossover",
            action="store_true",
            help="skip the delay-crossover search (several runs per point)",
        )
        add_passenger_argument(p)
        add_executor_options(p, what="sweep points")
        p.set_defaults(func=run, control_sweep=command)


def run(args) -> int:
    from ridecomfort_mj import output
    from ridecomfort_mj import road as road_mod
    from ridecomfort_mj.studies import control, control_sweeps

    opt, dest, *_ = SWEEPS[args.control_sweep]
    roads = None
    if args.control_sweep == "sweep-r":
        roads = list(road_mod.road_names(args.roads, what="--roads"))
        args.road = roads[0]
    check_study_arguments(args)
    passenger = passenger_parameters_from_args(args)
    execution = control.Execution(
        out=args.out, **executor_from_args(args), progress=_common.ProgressBar("sweep points")
    )
    bar = _common.ProgressBar(f"study {args.control_sweep}")
    try:
        result = control_sweeps.run(
            args.control_sweep.replace("-", "_"),
            floats(getattr(args, dest), opt),
            roads=roads or [args.road],
            duration=args.duration,
            speed=args.speed,
            seed=args.seed,
            passenger=passenger,
            observer=args.observer,
            crossover=not args.no_crossover,
            execution=execution,
            progress=bar,
        )
    finally:
        bar.close()
    output.write(result, args.out, command=_common.command_line(), staged=False)
    return 0
