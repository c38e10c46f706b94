"""``ridecomfort study presets``: the evidence that chooses the default passenger.

``ridecomfort study presets [--presets A,B,...] [--lumbar-preloads 60,100] [--duration 10]
--out DIR`` → ``DIR/presets.json`` (one :func:`ridecomfort_mj.studies.presets.preset_evidence`
row per passenger) and ``DIR/presets.md`` (the table of docs/passenger.md, "Choice of the
default").
"""

from __future__ import annotations

from pathlib import Path

from ridecomfort_mj.cli import _common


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
    p.add_argument(
        "--presets",
        default=None,
        help="comma-separated preset names (default: the six initial_settle variants of "
        "docs/passenger.md, studies.presets.DEFAULT_PRESETS)",
    )
    p.add_argument(
        "--lumbar-preloads",
        default="",
        metavar="N,N",
        help="also the default settled passenger with the lumbar support moved to these "
        "preloads [N] (not presets)",
    )
    p.add_argument("--duration", type=float, default=10.0, help="simulated time per road [s]")
    _common.add_force(p)
    p.set_defaults(func=run_presets)


def run_presets(args) -> int:
    import dataclasses

    from ridecomfort_mj import output
    from ridecomfort_mj.studies import presets as S

    _common.number("duration", args.duration, lo=0.0, lo_open=True, unit="s")
    names = S.DEFAULT_PRESETS if args.presets is None else args.presets.split(",")
    passengers = S.passengers(names, args.lumbar_preloads.split(","))
    bar = _common.ProgressBar("study presets", unit="passenger")
    result = S.run(passengers, duration=args.duration, progress=bar)
    result = dataclasses.replace(result, command=_common.command_line())
    output.write(result, args.out, command=_common.command_line(), force=args.force)
    return 0
