"""``ridecomfort sweep --speed 10:40:5 --roads A,B,C --seat fl,rr --backrest 0,20 [--vary
vehicle.total_mass=1200,1500] --out DIR``: the options of
:class:`~ridecomfort_mj.studies.sweep.SweepSpec`, a full-factorial sweep resumable under
``DIR/runs``; ``sweep.json``, ``.csv``, ``.parquet`` and ``carpet_<metric>.png``."""

from __future__ import annotations

import dataclasses
import sys
from pathlib import Path

from ridecomfort_mj import output
from ridecomfort_mj.cli import _common
from ridecomfort_mj.cli import options as opt
from ridecomfort_mj.errors import ParameterError
from ridecomfort_mj.studies import distributed
from ridecomfort_mj.studies import sweep as S


def register(sub) -> None:
    p = sub.add_parser(
        "sweep",
        help="sweep speed, road, seat, backrest angle and parameter fields: one table + "
        "carpet plot",
        description="Every combination of the values given is one point, run on the "
        "resumable study runner (processes or Dask). Ranges: start:stop:step (stop "
        "included) or a,b,c.",
    )
    opt.add_settings(p, S.SweepSpec)
    opt.add_settings(p, opt.ParameterChoice, only=opt.PASSENGER + opt.FILES)
    opt.add_seed_argument(p, help="seed of every point's road")
    metrics = ", ".join(S.METRICS)
    p.add_argument("--metric", default="a_v", help=f"metric of the carpet plot: {metrics}")
    opt.add_settings(p, distributed.ExecutorOptions)
    p.add_argument("--retry-failed", action="store_true", help="recompute points stored as failed")
    p.add_argument("--out", type=Path, required=True, metavar="DIR", help="output directory")
    p.set_defaults(func=run)


def run(args) -> int:
    executor = opt.from_args(distributed.ExecutorOptions, args).resolve()
    choice = opt.choice(args)
    pas = choice.passenger_parameters()  # its seat: a preset's or --seat-params
    given = {"passenger": pas, "seat_params": pas.seat, "road_seed": args.seed}
    spec = opt.from_args(S.SweepSpec, args, vehicle=choice.vehicle_parameters(), **given)
    spec = spec.validate()
    if args.metric not in S.METRICS:
        raise ParameterError(f"--metric {args.metric!r}: allowed are {', '.join(S.METRICS)}")
    print(spec.describe(executor["backend"]), file=sys.stderr)
    bar = _common.ProgressBar("sweep points")
    kw = {"progress": bar, "retry_failed": args.retry_failed, "metric": args.metric}
    result = S.run(spec, out=args.out, **executor, **kw)
    files = choice.copy_into(args.out, vehicle=spec.vehicle, seat=spec.seat_params)
    result = dataclasses.replace(result, parameter_files=files)
    output.write(result, args.out, command=_common.command_line(), staged=False)
    return result.exit_code
