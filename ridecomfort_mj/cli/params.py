"""``ridecomfort params show vehicle|seat|passenger``: a complete parameter-file template.

Prints (or writes with ``--out FILE``) the TOML file of one kind with every field, its SI
unit, other units allowed, default, allowed range and source; ``--table`` prints the
Markdown provenance table the READMEs show instead. Edit the file and pass it back with
``--vehicle FILE`` / ``--seat-params FILE`` (simulate, demo, sweep). The format is described in
:mod:`ridecomfort_mj.parameter_files`.
"""

from __future__ import annotations

import sys
from pathlib import Path

from ridecomfort_mj.cli import _common
from ridecomfort_mj.io import atomic_write_bytes
from ridecomfort_mj.parameter_files import KINDS, template
from ridecomfort_mj.provenance import provenance_table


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
        description="Print the TOML template of KIND (every field with "
        "its unit, default, allowed range and source).",
    )
    s.add_argument("kind", choices=tuple(KINDS), metavar="KIND", help="one of " + ", ".join(KINDS))
    s.add_argument(
        "--table",
        action="store_true",
        help="print the Markdown provenance table instead of the TOML file",
    )
    s.add_argument(
        "--out",
        type=Path,
        default=None,
        metavar="FILE",
        help="write to FILE instead of standard output",
    )
    s.set_defaults(func=run_show)
    p.set_defaults(func=_common.needs_action("ridecomfort params", actions, "an ACTION"))


def run_show(args) -> int:
    text = (provenance_table(KINDS[args.kind]()) if args.table else template(args.kind)) + "\n"
    if args.out is None:
        sys.stdout.write(text)
    else:
        atomic_write_bytes(args.out, text.encode())
        print(f"wrote {args.out}", file=sys.stderr)
    return 0
