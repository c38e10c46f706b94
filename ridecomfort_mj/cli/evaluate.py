"""``ridecomfort evaluate REC [REC ...] --out DIR``: measured records in, every rating out.

Parses the options into an :class:`~ridecomfort_mj.studies.evaluation.EvaluateConfig`,
makes the one library call :func:`ridecomfort_mj.studies.evaluation.evaluate` (read, check
plausibility, rate every location, optionally drive the passenger) and hands its result to
:func:`ridecomfort_mj.output.write`. One record: ``DIR/evaluation.json``,
``DIR/report.html`` and the figures; several: the same in ``DIR/<record name>/`` and the
table ``DIR/table.json``, ``table.csv``, ``table.html``.
"""

from __future__ import annotations

import sys
from pathlib import Path

from ridecomfort_mj.cli import _common
from ridecomfort_mj.cli.options import (
    add_neck_argument,
    add_passenger_argument,
    add_plots_argument,
    passenger_parameters_from_args,
)


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "evaluate",
        help="rate a measured record (CSV, .mat, TDMS, MDF) at every ISO 2631-1 location; "
        "optionally drive the passenger with it",
        description=(
            "Read a test record, map its columns to logical channels (t; seat pad ax ay az "
            "rx ry rz; back_ax..; feet_ax..; floor_ax.. floor_ry), convert units to SI and "
            "write evaluation.json plus figures to --out."
        ),
    )
    p.add_argument(
        "file",
        metavar="REC",
        nargs="+",
        help="record(s): .csv, .mat, .tdms (extra 'tdms'), "
        ".mf4/.mdf (extra 'mdf'; other extensions with --format); several records give "
        "one table (table.csv, table.html) besides each one's results",
    )
    p.add_argument("--out", required=True, metavar="DIR", help="output directory (created)")
    p.add_argument(
        "--map",
        default=None,
        metavar="t=COL,az=COL,...|FILE.toml",
        help="logical channel = record column, or a TOML file with [map], [units] "
        "and fs (default: columns already named t, ax, ay, az, ...)",
    )
    p.add_argument(
        "--units",
        default=None,
        metavar="az=g,...",
        help="unit per logical channel: m/s^2 (default), g, mg, mm/s^2, cm/s^2, "
        "ft/s^2, in/s^2; rad/s^2, deg/s^2; time s, ms, us, min (default for a TDMS or MDF "
        "channel: the unit stored in the file; this option wins)",
    )
    p.add_argument(
        "--window",
        default=None,
        metavar="T0:T1",
        help="evaluate only T0 <= t < T1 [s] of each record (T0: or :T1 for an open end)",
    )
    p.add_argument(
        "--strict",
        action="store_true",
        help="fail (exit 2, nothing written) on a plausibility warning: a record whose "
        "values are not accelerations in the declared unit",
    )
    p.add_argument(
        "--fs",
        type=float,
        default=None,
        metavar="HZ",
        help="sampling rate, for a record without a time column [Hz]",
    )
    p.add_argument(
        "--format",
        default=None,
        choices=("csv", "mat", "tdms", "mdf"),
        help="reader (default: from the file extension)",
    )
    _common.add_rating_arguments(p)
    p.add_argument(
        "--drive",
        action="store_true",
        help="drive the passenger model with the floor (seat-track) accelerations "
        "floor_az, floor_ax, floor_ry and report ARC and disc deflections",
    )
    add_plots_argument(p, help="write evaluation.json and report.html without figures")
    _common.add_spinal_history_arguments(p)
    add_passenger_argument(p)
    add_neck_argument(p)
    p.add_argument(
        "--seat-params",
        dest="seat_params",
        type=Path,
        default=None,
        metavar="FILE",
        help="seat parameter file for --drive (TOML; template: `ridecomfort params show seat`)",
    )
    _common.add_force(p)
    p.set_defaults(func=run)


def config(args):
    """The :class:`~ridecomfort_mj.studies.evaluation.EvaluateConfig` of the command line
    (options checked: a bad preset, history or rating option fails before any work)."""
    from ridecomfort_mj.studies import evaluation

    _common.check_rating_arguments(args)
    return evaluation.EvaluateConfig(
        files=tuple(args.file),
        mapping=args.map,
        units=args.units,
        fs=args.fs,
        window=args.window,
        fmt=args.format,
        exposure_hours=args.exposure_hours,
        method=args.method,
        f_max=args.f_max,
        spinal_history=_common.spinal_history(args),
        strict=args.strict,
        drive=passenger_parameters_from_args(args) if args.drive else None,
        passenger_label=str(args.passenger) if args.drive else None,
        neck_deflection=args.neck_deflection,
        plots=not args.no_plots,
    )


def run(args) -> int:
    from ridecomfort_mj import output
    from ridecomfort_mj.io import resultdir
    from ridecomfort_mj.studies import evaluation

    cfg = config(args)
    resultdir.check_out_dir(args.out, force=args.force)
    bar = _common.ProgressBar("evaluate --drive", unit=None) if args.drive else None
    try:
        result = evaluation.evaluate(cfg, progress=bar)
    finally:
        if bar is not None:
            bar.close()
    for line in result.warning_lines:
        print(f"ridecomfort evaluate: warning: {line}", file=sys.stderr)
    written = output.write(
        result, args.out, command=_common.command_line(), plots=cfg.plots, force=args.force
    )
    print(f"wrote {args.out}/: {', '.join(written)}", file=sys.stdout)
    return 0
