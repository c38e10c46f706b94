"""``ridecomfort transmissibility``: passenger validation of Sections 2.8-2.9."""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from ridecomfort_mj.cli import _common
from ridecomfort_mj.cli.options import add_passenger_argument, passenger_parameters_from_args
from ridecomfort_mj.errors import ParameterError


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
            "ratios, apparent mass against published seated-human ranges) and PNG plots "
            "into --out."
        ),
        formatter_class=argparse.ArgumentDefaultsHelpFormatter,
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
    from ridecomfort_mj import io, passenger
    from ridecomfort_mj.passenger.parameters import DEG
    from ridecomfort_mj.plotting import passenger as plots
    from ridecomfort_mj.studies import transmissibility as T

    if args.n_nonlinear < 2:
        raise ParameterError(f"--n-nonlinear must be at least 2, got {args.n_nonlinear}")
    params = passenger_parameters_from_args(args).with_backrest_angle(args.backrest_angle_deg * DEG)
    t0 = time.perf_counter()
    print(
        f"[1/5] static equilibrium ({params.equilibrium}, preset {args.passenger}) ...", flush=True
    )
    pm = passenger.load(params)
    eq = pm.solved_equilibrium()
    print(
        f"      residual {eq.residual:.2e} N, min tangent stiffness eigenvalue "
        f"{eq.stiffness_eigenvalues[0]:.1f}, step {pm.model.opt.timestep:g} s; static pad "
        f"forces lumbar {eq.forces['backrest_lumbar']:.2f} N, thorax "
        f"{eq.forces['backrest_thorax']:.2f} N",
        flush=True,
    )
    print("[2/5] transmissibility: linearized model + nonlinear sine runs ...", flush=True)
    bar = _common.ProgressBar("      sine runs", None)
    try:
        tr = T.transmissibility(pm, n_nonlinear=args.n_nonlinear, progress=bar)
        bar.finish()
    finally:
        bar.close()
    print("[3/5] disc-deflection responses ...", flush=True)
    disc = T.disc_frequency_responses(pm)
    print("[4/5] heave impulse ...", flush=True)
    imp = T.heave_impulse(pm)
    print("[5/5] joint chain vs the spec's curvilinear deflections on a rough ride ...", flush=True)
    ride = T.RoughRide()
    bar = _common.ProgressBar("      rough ride", duration=ride.duration)
    try:
        rough = passenger.drive(pm, T.rough_ride_input(ride, pm.model.opt.timestep), progress=bar)
        bar.finish()
    finally:
        bar.close()
    curv = T.chain_vs_curvilinear(pm, rough)
    out = args.out
    meta = {
        **passenger.passenger_record(pm),
        "parameters": io.params_dict(params),
        "versions": io.versions(),
    }
    val = T.validation(pm, tr)
    io.atomic_write_json(out / "transmissibility.json", {**tr, **meta})
    io.atomic_write_json(out / "disc_responses.json", {**disc, **meta})
    io.atomic_write_json(out / "heave_impulse.json", {**imp, **meta})
    io.atomic_write_json(out / "chain_vs_curvilinear.json", {"ride": ride, "discs": curv, **meta})
    io.atomic_write_json(
        out / "equilibrium.json",
        {
            **passenger.equilibrium_record(pm),
            "forces_N": eq.forces,
            "residual": eq.residual,
            "stiffness_eigenvalues_min": eq.stiffness_eigenvalues[:5].tolist(),
            # each seat contact on the rough ride of chain_vs_curvilinear.json
            "rough_ride_seat_contacts": passenger.contact_summary(rough.signals, eq.forces),
            **meta,
        },
    )
    io.atomic_write_json(out / "validation.json", {**val, **meta})
    io.save_figure(plots.apparent_mass_figure(val), out / "apparent_mass.png")
    io.save_figure(plots.transmissibility_figure(tr), out / "transmissibility.png")
    io.save_figure(plots.disc_response_figure(disc), out / "disc_responses.png")
    io.save_figure(plots.heave_impulse_figure(imp), out / "heave_impulse.png")
    print(f"\n{'channel':8s} {'peak [Hz]':>10s} {'peak |T|':>9s} {'lin-vs-nonlin |T|':>18s}")
    for ch in T.CHANNELS:
        c = tr[ch]
        print(
            f"{ch:8s} {c['peak_frequency_hz']:10.2f} {c['peak_magnitude']:9.3f} "
            f"{100 * c['linear_vs_nonlinear_max_rel_magnitude_diff']:17.2f}%"
        )
    am = val["apparent_mass"]
    print(
        f"apparent mass: peak {am['peak_frequency_hz']:.2f} Hz, "
        f"|M|/m = {am['peak_normalised']:.2f} "
        f"(published peak range {T.human_data.APPARENT_MASS_PEAK_FREQUENCY_HZ.low:g}-"
        f"{T.human_data.APPARENT_MASS_PEAK_FREQUENCY_HZ.high:g} Hz: "
        f"{'inside' if am['in_published_peak_frequency_range'] else 'outside'})"
    )
    print(
        f"\nwrote {out}/ (transmissibility.json, disc_responses.json, heave_impulse.json, "
        f"chain_vs_curvilinear.json, equilibrium.json, validation.json, *.png) in "
        f"{time.perf_counter() - t0:.1f} s"
    )
    return 0
