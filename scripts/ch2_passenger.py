"""Chapter 2 (passenger): Figs. 13-17 with our model.

python scripts/ch2_passenger.py --out results/ch2
"""

from _common import Report, parse

from ridecomfort_mj import passenger
from ridecomfort_mj.plotting import passenger as plots
from ridecomfort_mj.studies import transmissibility as T


def main(out, quick=False):
    pm = passenger.load()
    rep = Report(out, "Chapter 2 — the passenger model")
    eq = pm.equilibrium
    rep.compare(
        "passenger preset",
        "modified Tables 2-3 (the spec's validated set)",
        f"{passenger.preset_name(pm.params)} (docs/passenger.md, 'Choice of the default')",
    )
    rep.compare(
        "static equilibrium residual",
        "settled (Sec. 2.6)",
        f"{eq.residual:.1e} N ({pm.params.equilibrium}; smallest tangent eigenvalue "
        f"{eq.stiffness_eigenvalues[0]:.1f})",
    )
    tr = T.model_transmissibility(pm, n_nonlinear=6 if quick else 16)
    am = T.validation(pm, tr)["apparent_mass"]
    rep.compare(
        "apparent-mass peak",
        "— (seated humans: 4-6.5 Hz, Maeda & Mansfield 2005)",
        f"{am['peak_normalised']:.2f} x static mass at {am['peak_frequency_hz']:.2f} Hz",
    )
    for ch in T.CHANNELS:
        c = tr[ch]
        rep.compare(
            f"peak {ch} transmissibility",
            "[withheld] (common peak)",
            f"{c['peak_magnitude']:.2f} at {c['peak_frequency_hz']:.2f} Hz",
        )
    lin_vs_nl = max(tr[c]["linear_vs_nonlinear_max_rel_magnitude_diff"] for c in T.CHANNELS)
    rep.compare(
        "linear vs nonlinear (small amplitude)",
        "virtually identical",
        f"≤ {100 * lin_vs_nl:.2f} % in |T|",
    )
    rep.figure(
        plots.transmissibility_figure(tr),
        "fig13_transmissibility.png",
        "Fig. 13: vibration transmissibility (linear model and nonlinear sine runs)",
    )
    rep.figure(
        plots.heave_impulse_figure(T.heave_impulse(pm)),
        "fig14_heave_impulse.png",
        "Fig. 14: axial deflection after a heave pulse at the seat",
    )
    rep.figure(
        plots.disc_response_figure(T.disc_frequency_responses(pm)),
        "fig15_17_disc_responses.png",
        "Figs. 15-17: disc-deflection frequency responses q/q_in",
    )
    return rep.write()


if __name__ == "__main__":
    a = parse(__doc__, "results/ch2")
    print(main(a.out, a.quick))
