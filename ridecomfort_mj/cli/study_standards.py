"""``ridecomfort study standards --runs 20 --out DIR``: the standards at their thresholds
(Table 16) with the options of :class:`~ridecomfort_mj.studies.standards.StandardsParameters`,
one resumable run per road in ``DIR/runs/``; ``standards.json`` and ``standards.md``."""

from __future__ import annotations

import dataclasses
from pathlib import Path

from ridecomfort_mj import output
from ridecomfort_mj.cli import _common
from ridecomfort_mj.cli import options as opt
from ridecomfort_mj.studies import standards


def register_study(sub) -> None:
    p = sub.add_parser(
        "standards",
        help="ISO 2631, BS 6841, VDI 2057 at each one's threshold of discomfort (Table 16)",
        description="Scale the road roughness until each standard reads its threshold "
        "(a_net 1.2 m/s², K 4) on the rear-right seat track; record the other standards and "
        "the passenger's ARC.",
    )
    p.add_argument("--runs", type=int, default=20, help="number of random roads (>= 1)")
    p.add_argument("--out", required=True, type=Path, help="output directory")
    opt.add_settings(p, standards.StandardsParameters)
    opt.add_settings(p, opt.ParameterChoice, only=opt.PASSENGER + opt.FILES)
    opt.add_executor_arguments(p)
    p.set_defaults(func=run_standards)


def run_standards(args) -> int:
    passenger, vehicle = opt.study_parameter_specs(args)
    given = {"passenger": passenger, "vehicle": vehicle}
    params = opt.from_args(standards.StandardsParameters, args, **given).validate()
    ex = opt.executor_kwargs(args)
    result = standards.run(args.runs, out=args.out, seed=args.seed, params=params, **ex)
    files = opt.copy_param_files(args, Path(args.out))
    cmd = _common.command_line()
    result = dataclasses.replace(result, command=" ".join(cmd), parameter_files=files)
    output.write(result, args.out, command=cmd, staged=False)
    return result.exit_code
