"""``ridecomfort evaluate REC [REC ...] --out DIR``: the options of
:class:`~ridecomfort_mj.studies.evaluation.EvaluateConfig` and
:class:`~ridecomfort_mj.metrics.iso2631_5.SpinalHistory`, one call of
:func:`~ridecomfort_mj.studies.evaluation.evaluate`, its result written by
:func:`ridecomfort_mj.output.write` (``evaluation.json``, ``report.html``, the figures; for
several records each in ``DIR/<record name>/`` and ``table.json/.csv/.html``)."""

from __future__ import annotations

import sys

from ridecomfort_mj import output
from ridecomfort_mj.cli import _common
from ridecomfort_mj.cli import options as opt
from ridecomfort_mj.io import resultdir
from ridecomfort_mj.metrics.iso2631_5 import SpinalHistory
from ridecomfort_mj.studies import evaluation


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "evaluate",
        help="rate a measured record (CSV, .mat, TDMS, MDF) at every ISO 2631-1 location; "
        "optionally drive the passenger with it",
        description="Read a test record, map its columns to logical channels (t; seat pad ax "
        "ay az rx ry rz; back_ax..; feet_ax..; floor_ax.. floor_ry), convert units to SI and "
        "write evaluation.json plus figures to --out.",
    )
    p.add_argument("--out", required=True, metavar="DIR", help="output directory (created)")
    opt.add_settings(p, evaluation.EvaluateConfig)
    opt.add_field(p, "drive", evaluation.DRIVE_SETTING, False)
    opt.add_settings(p, SpinalHistory, title="ISO 2631-5 exposure history (Annex C)")
    opt.add_settings(p, opt.ParameterChoice, only=(*opt.PASSENGER, "seat_params"))
    _common.add_force(p)
    p.set_defaults(func=run)


def run(args) -> int:
    history = opt.from_args(SpinalHistory, args).keywords()  # bad options fail before any work
    drive = opt.choice(args).passenger_parameters() if args.drive else None
    label = str(args.passenger) if args.drive else None
    given = {"spinal_history": history, "drive": drive, "passenger_label": label}
    cfg = opt.from_args(evaluation.EvaluateConfig, args, **given)
    resultdir.check_out_dir(args.out, force=args.force)
    bar = _common.ProgressBar("evaluate --drive", unit=None) if args.drive else None
    result = evaluation.evaluate(cfg, progress=bar)  # a failed run's bar: closed by cli.main
    if bar is not None:
        bar.close()
    for line in result.warning_lines:
        print(f"ridecomfort evaluate: warning: {line}", file=sys.stderr)
    written = output.write(
        result, args.out, command=_common.command_line(), plots=cfg.plots, force=args.force
    )
    print(f"wrote {args.out}/: {', '.join(written)}", file=sys.stdout)
    return 0
