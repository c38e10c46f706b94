"""``ridecomfort study weights --runs 100 --out DIR``: the ARC weight study (Section 4.2.2)
with the options of :class:`~ridecomfort_mj.studies.weights.WeightsParameters` ->
``weights.json``, ``weights.png``, resumable runs in ``DIR/runs/``; without an executor
option the runs go in one process (cars batched through ``vehicle.run_many``)."""

from __future__ import annotations

import dataclasses
from pathlib import Path

from ridecomfort_mj import output
from ridecomfort_mj.cli import _common
from ridecomfort_mj.cli import options as opt
from ridecomfort_mj.studies import distributed, weights


def register_study(sub) -> None:
    p = sub.add_parser(
        "weights",
        help="ARC weights over N random roads (Section 4.2.2, Table 17)",
        description="N car runs over ISO 8608 roads, the rear-right passenger driven one-way "
        "by each; ARC energies and Eq. 83 weights, their mean, std and coefficient of variation.",
    )
    p.add_argument("--runs", type=int, default=100, help="number of random roads (>= 1)")
    p.add_argument("--out", required=True, type=Path, help="output directory")
    opt.add_settings(p, weights.WeightsParameters)
    opt.add_plots_argument(p, help="skip weights.png")
    opt.add_settings(p, opt.ParameterChoice, only=opt.PASSENGER + opt.FILES)
    opt.add_executor_arguments(p)
    p.set_defaults(func=run_weights)


def run_weights(args) -> int:
    passenger, vehicle = opt.study_parameter_specs(args)
    params = opt.from_args(weights.WeightsParameters, args, passenger=passenger, vehicle=vehicle)
    ex = opt.executor_kwargs(args)
    if not opt.from_args(distributed.ExecutorOptions, args).chosen:
        ex["backend"] = "batch"  # one machine, no executor option: one process
    result = weights.run(args.runs, out=args.out, seed=args.seed, params=params, **ex)
    files = opt.copy_param_files(args, Path(args.out))
    cmd = _common.command_line()
    result = dataclasses.replace(result, command=" ".join(cmd), parameter_files=files)
    output.write(result, args.out, command=cmd, plots=not args.no_plots, staged=False)
    return result.exit_code
