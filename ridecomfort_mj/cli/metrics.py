"""``ridecomfort metrics FILE.csv --out DIR``: comfort metrics of a measured CSV record.

One library call, :func:`ridecomfort_mj.studies.evaluation.measure` (every seat-pad metric,
the seat back, feet and SEAT % when the file has their columns), written by
:func:`ridecomfort_mj.output.write`: ``DIR/metrics.json`` and the figures (signals,
spectra, running r.m.s.). For other file types, column names and units use
``ridecomfort evaluate``.
"""

from __future__ import annotations

from ridecomfort_mj.cli import _common
from ridecomfort_mj.cli.options import add_plots_argument


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "metrics",
        help="comfort metrics (ISO 2631-1, BS 6841, VDI 2057) of a measured CSV record",
        description=(
            "Read a CSV with a header, 't' in s and any of ax, ay, az in m/s^2 (optionally "
            "rx, ry, rz in rad/s^2; seat back back_ax, back_ay, back_az; feet feet_ax, "
            "feet_ay, feet_az; floor floor_ax, floor_ay, floor_az for SEAT %%) and write "
            "metrics.json and plots to --out."
        ),
    )
    p.add_argument("file", metavar="FILE.csv", help="measured acceleration record")
    p.add_argument("--out", required=True, metavar="DIR", help="output directory (created)")
    _common.add_rating_arguments(p)
    add_plots_argument(p, help="write metrics.json only")
    p.add_argument(
        "--strict",
        action="store_true",
        help="fail (exit 2, nothing written) on a plausibility warning: the record's "
        "values are not accelerations in m/s^2",
    )
    _common.add_spinal_history_arguments(p)
    _common.add_force(p)
    p.set_defaults(func=run)


def run(args) -> int:
    import sys

    from ridecomfort_mj import output
    from ridecomfort_mj.io import resultdir
    from ridecomfort_mj.metrics import record_evaluation
    from ridecomfort_mj.studies import evaluation

    _common.check_rating_arguments(args)
    history = _common.spinal_history(args)
    record_evaluation.check_csv_file(args.file)
    resultdir.check_out_dir(args.out, force=args.force)
    result = evaluation.measure(
        args.file,
        exposure_hours=args.exposure_hours,
        method=args.method,
        f_max=args.f_max,
        spinal_history=history,
        strict=args.strict,
        plots=not args.no_plots,
    )
    for line in result.warning_lines:
        print(f"ridecomfort metrics: warning: {line}", file=sys.stderr)
    output.write(result, args.out, command=_common.command_line(), force=args.force)
    return 0
