"""``ridecomfort study standards --runs 20 --out DIR``: the standards at their thresholds
(spec Table 16), one resumable run per road in ``DIR/runs/``; ``standards.json`` and
``standards.md`` are :class:`ridecomfort_mj.studies.standards.StandardsResult`'s."""

from __future__ import annotations

from pathlib import Path

from ridecomfort_mj.cli import _common
from ridecomfort_mj.cli.options import (
    add_executor_arguments,
    add_param_options,
    add_passenger_argument,
    add_road_argument,
    copy_param_files,
    executor_kwargs,
    study_parameter_specs,
)
from ridecomfort_mj.metrics import vdi2057


def register_study(sub) -> None:
    p = sub.add_parser(
        "standards",
        help="ISO 2631, BS 6841, VDI 2057 at each one's threshold of discomfort (Table 16)",
        description="Scale the road roughness until each standard reads its "
        "threshold (a_net 1.2 m/s², K 4) on the rear-right seat "
        "track; record the other standards and the passenger's ARC.",
    )
    p.add_argument("--runs", type=int, default=20, help="number of random roads (>= 1)")
    p.add_argument("--out", required=True, type=Path, help="output directory")
    p.add_argument("--duration", type=float, default=10.0, help="simulated time per run [s]")
    p.add_argument("--speed", type=float, default=25.0, help="car speed [m/s]")
    add_road_argument(p, "B", help="ISO 8608 base class A..H (then scaled)", old="--road-class")
    p.add_argument(
        "--variant",
        choices=("dissertation", "standard"),
        default="dissertation",
        help="forms brought to the thresholds: the spec's Eq. 75/77/79 or the "
        "standards' own (both are recorded)",
    )
    p.add_argument(
        "--vdi-form",
        choices=vdi2057.K_FORMS,
        default=vdi2057.DEFAULT_K_FORM,
        help="reading of spec Eq. 79 (VDI 2057:1987 K) in the dissertation variant: the "
        "spectral integral with its df (independent of the record length) or the plain "
        "sum of DFT-line amplitudes (grows like the square root of the duration)",
    )
    p.add_argument(
        "--no-arc", action="store_true", help="skip the passenger runs (ARC at the thresholds)"
    )
    add_passenger_argument(p)
    add_param_options(p)
    add_executor_arguments(p)
    p.set_defaults(func=run_standards)


def run_standards(args) -> int:
    import dataclasses

    from ridecomfort_mj import output
    from ridecomfort_mj.studies import standards

    passenger_spec, vehicle_spec = study_parameter_specs(args)
    params = standards.StandardsParameters(
        speed=args.speed,
        duration=args.duration,
        road_class=args.road,
        variant=args.variant,
        vdi_form=args.vdi_form,
        arc=not args.no_arc,
        passenger=passenger_spec,
        vehicle=vehicle_spec,
    ).validate()
    result = standards.run(
        args.runs, out=args.out, seed=args.seed, params=params, **executor_kwargs(args)
    )
    result = dataclasses.replace(
        result,
        command=" ".join(_common.command_line()),
        parameter_files=copy_param_files(args, Path(args.out)),
    )
    output.write(result, args.out, command=_common.command_line(), staged=False)
    return result.exit_code
