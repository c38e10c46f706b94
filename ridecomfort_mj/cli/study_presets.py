"""``ridecomfort study presets [--presets A,B] [--lumbar-preloads 60,100] --out DIR``: the
options of :class:`~ridecomfort_mj.studies.presets.PresetsOptions`, its run, and
``DIR/presets.json`` and ``presets.md`` (docs/passenger.md, "Choice of the default")."""

from __future__ import annotations

import dataclasses
from pathlib import Path

from ridecomfort_mj import output
from ridecomfort_mj.cli import _common
from ridecomfort_mj.cli.options import add_settings, from_args
from ridecomfort_mj.studies.presets import PresetsOptions


def register_study(sub) -> None:
    p = sub.add_parser(
        "presets",
        help="the default passenger's evidence: validation, Chapter 2 statements and seat "
        "contacts on roads A-C and the bump, per preset",
        description="For each passenger: apparent-mass and transmissibility peaks, the "
        "Chapter 2 disc rankings, static pad forces, and each seat contact on passive "
        "one-way rides over ISO 8608 A, B, C and the bump.",
    )
    p.add_argument("--out", required=True, type=Path, help="output directory")
    add_settings(p, PresetsOptions)
    _common.add_force(p)
    p.set_defaults(func=run_presets)


def run_presets(args) -> int:
    opts, cmd = from_args(PresetsOptions, args), _common.command_line()
    result = opts.run(progress=_common.ProgressBar("study presets", unit="passenger"))
    output.write(dataclasses.replace(result, command=cmd), args.out, command=cmd, force=args.force)
    return 0
