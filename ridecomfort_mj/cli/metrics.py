"""``ridecomfort metrics FILE.csv --out DIR``: the rating options of
:class:`~ridecomfort_mj.studies.evaluation.EvaluateConfig` and the Annex C history, one call
of :func:`~ridecomfort_mj.studies.evaluation.measure`, ``DIR/metrics.json`` and the figures
written by :func:`ridecomfort_mj.output.write` (other file types: ``ridecomfort evaluate``)."""

from __future__ import annotations

import sys

from ridecomfort_mj import output
from ridecomfort_mj.cli import _common
from ridecomfort_mj.cli.options import add_settings, from_args
from ridecomfort_mj.io import resultdir
from ridecomfort_mj.metrics import record_evaluation
from ridecomfort_mj.metrics.iso2631_5 import SpinalHistory
from ridecomfort_mj.studies import evaluation


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "metrics",
        help="comfort metrics (ISO 2631-1, BS 6841, VDI 2057) of a measured CSV record",
        description="Read a CSV with a header, 't' in s and any of ax, ay, az in m/s^2 "
        "(optionally rx, ry, rz in rad/s^2; seat back back_ax, back_ay, back_az; feet "
        "feet_ax, feet_ay, feet_az; floor floor_ax, floor_ay, floor_az for SEAT %%) and "
        "write metrics.json and plots to --out.",
    )
    p.add_argument("file", metavar="FILE.csv", help="measured acceleration record")
    p.add_argument("--out", required=True, metavar="DIR", help="output directory (created)")
    add_settings(p, evaluation.EvaluateConfig, only=evaluation.RATING)
    add_settings(p, SpinalHistory, title="ISO 2631-5 exposure history (Annex C)")
    _common.add_force(p)
    p.set_defaults(func=run)


def run(args) -> int:
    history = from_args(SpinalHistory, args).keywords()
    cfg = from_args(evaluation.EvaluateConfig, args, files=(args.file,), spinal_history=history)
    record_evaluation.check_csv_file(args.file)
    resultdir.check_out_dir(args.out, force=args.force)
    result = evaluation.measure(args.file, **cfg.rating())
    for line in result.warning_lines:
        print(f"ridecomfort metrics: warning: {line}", file=sys.stderr)
    output.write(result, args.out, command=_common.command_line(), force=args.force)
    return 0
