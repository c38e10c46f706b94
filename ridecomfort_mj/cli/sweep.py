"""``ridecomfort sweep --speed 10:40:5 --roads A,B,C --seat fl,rr --backrest 0,20 [--vary
vehicle.total_mass=1200,1500] --out DIR``: a full-factorial sweep, resumable under
``DIR/runs``; the files (``sweep.json``, ``sweep.csv``, ``sweep.parquet``,
``carpet_<metric>.png``) are :class:`ridecomfort_mj.studies.sweep.SweepResult`'s."""

from __future__ import annotations

import sys
from pathlib import Path

from ridecomfort_mj.cli import _common
from ridecomfort_mj.cli.options import (
    add_executor_options,
    add_param_options,
    add_passenger_argument,
    add_road_argument,
    add_seed_argument,
    copy_param_files,
    executor_from_args,
    passenger_parameters_from_args,
    vehicle_from_args,
)
from ridecomfort_mj.errors import ParameterError


def register(sub) -> None:
    # the study module (and the models behind it) is imported when the command runs, not
    # when the parser is built: every other command starts without it
    p = sub.add_parser(
        "sweep",
        help="sweep speed, road, seat, backrest angle and parameter fields: one table + "
        "carpet plot",
        description="Every combination of the values given is one point, run on the "
        "resumable study runner (processes or Dask). Ranges: start:stop:step "
        "(stop included) or a,b,c.",
    )
    p.add_argument("--speed", default="25", help="speeds [m/s]: a,b,c or start:stop:step")
    add_road_argument(
        p, "A", many=True, help="ISO 8608 classes, comma-separated (A..H)", old="--road"
    )
    p.add_argument("--seat", default="rr", help="seat positions, comma-separated (fl, fr, rl, rr)")
    p.add_argument(
        "--backrest", default="0", help="backrest angles [deg] (-10..45): a,b or start:stop:step"
    )
    p.add_argument(
        "--vary",
        action="append",
        default=[],
        metavar="GROUP.FIELD=V1,V2",
        help="sweep a parameter-file field too, e.g. vehicle.total_mass=1200,1500 or "
        "'seat.cushion_stiffness=60 kN/m,80 kN/m' (repeatable; fields: "
        "`ridecomfort params show vehicle|seat`)",
    )
    add_param_options(p)
    add_passenger_argument(p)
    p.add_argument("--duration", type=float, default=10.0, help="simulated time per point [s]")
    add_seed_argument(p, help="seed of every point's road")
    p.add_argument(
        "--mode",
        default="one-way",
        metavar="one-way|scene",
        help="one-way: the car's seat motion drives the passenger (the dissertation's "
        "way); scene: car + seat + passenger in one two-way coupled model",
    )
    p.add_argument(
        "--metric",
        default="a_v",
        help="metric of the carpet plot: a column of the table (a_wx, a_wy, a_wz, "
        "a_v, bs6841_vdv, vdi2057_k, absorbed_power_w, arc, cg_heave_acc_rms)",
    )
    add_executor_options(p, what="points")
    p.add_argument("--retry-failed", action="store_true", help="recompute points stored as failed")
    p.add_argument("--out", type=Path, required=True, metavar="DIR", help="output directory")
    p.set_defaults(func=run)


def run(args) -> int:
    import dataclasses

    from ridecomfort_mj import output
    from ridecomfort_mj.studies import sweep as S

    executor = executor_from_args(args)
    passenger = passenger_parameters_from_args(args)  # its seat: a preset's or --seat-params
    spec = S.SweepSpec(
        speed=tuple(S.parse_range(args.speed, "--speed")),
        road=tuple(S.parse_values(args.roads, "--roads")),
        seat=tuple(S.parse_values(args.seat, "--seat")),
        backrest_deg=tuple(S.parse_range(args.backrest, "--backrest")),
        fields=tuple(S.parse_field_sweep(v) for v in args.vary),
        vehicle=vehicle_from_args(args),
        seat_params=passenger.seat,
        passenger=passenger,
        duration=args.duration,
        road_seed=args.seed,
        mode=args.mode,
    ).validate()
    if args.metric not in S.METRICS:
        raise ParameterError(f"--metric {args.metric!r}: allowed are {', '.join(S.METRICS)}")
    print(spec.describe(executor["backend"]), file=sys.stderr)
    result = S.run(
        spec,
        out=args.out,
        **executor,
        progress=_common.ProgressBar("sweep points"),
        retry_failed=args.retry_failed,
        metric=args.metric,
    )
    files = copy_param_files(args, args.out, vehicle=spec.vehicle, seat=spec.seat_params)
    result = dataclasses.replace(result, parameter_files=files)
    output.write(result, args.out, command=_common.command_line(), staged=False)
    return result.exit_code
