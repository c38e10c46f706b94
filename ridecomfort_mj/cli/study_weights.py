"""``ridecomfort study weights``: the ARC weight study (spec Section 4.2.2, Table 17).

``ridecomfort study weights --runs 100 --out DIR [--stepper rk4|etd] [--workers N |
--scheduler tcp://H:P | --serial]`` -> ``DIR/weights.json``, ``DIR/weights.png`` and one
file per run in ``DIR/runs/`` (rerun the same command to resume). Without an executor
option the runs go in one process (cars batched through ``vehicle.run_many``).
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

from ridecomfort_mj.cli import _common
from ridecomfort_mj.cli import options as opt
from ridecomfort_mj.cli.options import add_param_options, copy_param_files
from ridecomfort_mj.cli.options import study_parameter_specs as specs


def register_study(sub) -> None:
    p = sub.add_parser(
        "weights",
        help="ARC weights over N random roads (Section 4.2.2, Table 17)",
        description="N car runs over ISO 8608 roads, the rear-right passenger "
        "driven one-way by each; ARC energies and Eq. 83 weights, their mean, "
        "std and coefficient of variation.",
    )
    p.add_argument("--runs", type=int, default=100, help="number of random roads (>= 1)")
    p.add_argument("--out", required=True, type=Path, help="output directory")
    p.add_argument("--duration", type=float, default=10.0, help="simulated time per run [s]")
    p.add_argument("--speed", type=float, default=25.0, help="car speed [m/s]")
    opt.add_road_argument(p, "B", help="ISO 8608 class A..H", old="--road-class")
    p.add_argument(
        "--stepper",
        choices=("auto", "rk4", "etd"),
        default="auto",
        help="passenger stepper; auto: ETD at 2 ms where its check on the study's road passes",
    )
    opt.add_plots_argument(p, help="skip weights.png")
    opt.add_passenger_argument(p)
    opt.add_neck_argument(p)
    add_param_options(p)
    opt.add_executor_arguments(p)
    p.set_defaults(func=run_weights)


def run_weights(args) -> int:
    from ridecomfort_mj import output
    from ridecomfort_mj.studies import weights

    passenger, vehicle = specs(args)
    params = weights.WeightsParameters(
        speed=args.speed,
        duration=args.duration,
        road_class=args.road,
        passenger=passenger,
        vehicle=vehicle,
        neck_deflection=args.neck_deflection,
        stepper=args.stepper,
    )
    ex = opt.executor_kwargs(args)
    if not (args.serial or args.dask or args.scheduler or args.workers):
        ex["backend"] = "batch"  # one machine, no executor option: one process
    result = weights.run(args.runs, out=args.out, seed=args.seed, params=params, **ex)
    result = dataclasses.replace(
        result,
        command=" ".join(_common.command_line()),
        parameter_files=copy_param_files(args, Path(args.out)),
    )
    output.write(
        result, args.out, command=_common.command_line(), plots=not args.no_plots, staged=False
    )
    return result.exit_code
