"""``ridecomfort transmissibility``: passenger validation of Sections 2.8-2.9
(:func:`ridecomfort_mj.studies.transmissibility.run`)."""

from __future__ import annotations

from pathlib import Path

from ridecomfort_mj.cli import _common
from ridecomfort_mj.cli.options import add_passenger_argument, passenger_parameters_from_args


def register(sub) -> None:
    p = sub.add_parser(
        "transmissibility",
        help="passenger transmissibility, disc responses and heave impulse (Figs. 13-17)",
        description=(
            "Linearize the passenger at its static equilibrium, compute the vertical "
            "transmissibility seat->L5, L3, head and seat vertical->head fore-aft over "
            "0.5-20 Hz, check it against small-amplitude nonlinear sine runs, and write "
            "transmissibility.json, disc_responses.json, heave_impulse.json, "
            "chain_vs_curvilinear.json, equilibrium.json, validation.json (peaks, damping "
            "ratios, apparent mass against published seated-human ranges), all of them in "
            "transmissibility_study.json, and PNG plots into --out."
        ),
    )
    p.add_argument(
        "--out", type=Path, default=Path("results/transmissibility"), help="output directory"
    )
    p.add_argument(
        "--backrest-angle-deg",
        type=float,
        default=0.0,
        help="backrest inclination β [deg], allowed -10..45",
    )
    add_passenger_argument(p)
    p.add_argument(
        "--n-nonlinear",
        type=int,
        default=16,
        help="number of nonlinear sine-run frequencies (>= 2)",
    )
    p.set_defaults(func=run)


def run(args) -> int:
    from ridecomfort_mj import output
    from ridecomfort_mj.passenger.parameters import DEG
    from ridecomfort_mj.studies import transmissibility as T

    params = passenger_parameters_from_args(args).with_backrest_angle(args.backrest_angle_deg * DEG)
    bar = _common.ProgressBar("transmissibility", unit="%")
    try:
        result = T.run(params, n_nonlinear=args.n_nonlinear, progress=bar)
    finally:
        bar.close()
    output.write(result, args.out, command=_common.command_line(), staged=False)
    return 0
