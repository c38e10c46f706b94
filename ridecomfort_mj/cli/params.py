"""``ridecomfort params show vehicle|seat|passenger``: a complete parameter file
(:class:`ridecomfort_mj.parameter_files.TemplateRequest`) to edit and pass back."""

from __future__ import annotations

import sys
from pathlib import Path

from ridecomfort_mj.cli import _common
from ridecomfort_mj.cli.options import add_settings, from_args
from ridecomfort_mj.io import atomic_write_bytes
from ridecomfort_mj.parameter_files import TemplateRequest


def register(sub) -> None:
    p = sub.add_parser(
        "params",
        help="parameter files: write a complete template",
        description="Parameter files (TOML) for the vehicle, the seat and the passenger.",
    )
    actions = p.add_subparsers(dest="params_action", metavar="ACTION")
    s = actions.add_parser(
        "show",
        help="print a complete template: every field, unit, default, source",
        description="Print the TOML template of KIND (every field with its unit, default, "
        "allowed range and source).",
    )
    add_settings(s, TemplateRequest)
    s.add_argument("--out", type=Path, metavar="FILE", help="write to FILE instead of stdout")
    s.set_defaults(func=run_show)
    p.set_defaults(func=_common.needs_action("ridecomfort params", actions, "an ACTION"))


def run_show(args) -> int:
    text = from_args(TemplateRequest, args).text()
    if args.out is None:
        sys.stdout.write(text)
    else:
        atomic_write_bytes(args.out, text.encode())
        print(f"wrote {args.out}", file=sys.stderr)
    return 0
