"""``ridecomfort transmissibility``: passenger validation of Sections 2.8-2.9; the options
are the settings of :class:`ridecomfort_mj.studies.transmissibility.TransmissibilityOptions`
and the passenger's."""

from __future__ import annotations

from pathlib import Path

from ridecomfort_mj.cli import _common, options
from ridecomfort_mj.studies.transmissibility import TransmissibilityOptions


def register(sub) -> None:
    p = sub.add_parser(
        "transmissibility",
        help="passenger transmissibility, disc responses and heave impulse (Figs. 13-17)",
        description="Linearize the passenger at its static equilibrium, compute the vertical "
        "transmissibility seat->L5, L3, head and seat vertical->head fore-aft over 0.5-20 Hz, "
        "check it against small-amplitude nonlinear sine runs, and write transmissibility.json, "
        "disc_responses.json, heave_impulse.json, chain_vs_curvilinear.json, equilibrium.json, "
        "validation.json (peaks, damping ratios, apparent mass against published seated-human "
        "ranges), all of them in transmissibility_study.json, and PNG plots into --out.",
    )
    p.add_argument(
        "--out", type=Path, default=Path("results/transmissibility"), help="output directory"
    )
    options.add_settings(p, TransmissibilityOptions)
    options.add_passenger_argument(p)
    p.set_defaults(func=run)


def run(args) -> int:
    from ridecomfort_mj import output

    study = options.from_args(TransmissibilityOptions, args)
    bar = _common.ProgressBar("transmissibility", unit="%")
    try:
        result = study.run(options.passenger_parameters_from_args(args), progress=bar)
    finally:
        bar.close()
    output.write(result, args.out, command=_common.command_line(), staged=False)
    return 0
