"""Figures of the seated passenger (Chapter 2): transmissibility, apparent mass, disc
responses, heave impulse.
"""

from __future__ import annotations

import numpy as np

from ridecomfort_mj.plotting.core import phase_on_branch, pyplot

CHANNEL_LABELS = {
    "L5_z": "seat → L5 (vertical)",
    "L3_z": "seat → L3 (vertical)",
    "head_z": "seat → head (vertical)",
    "head_x": "seat vertical → head fore-aft",
}


def transmissibility_figure(result: dict):
    """Fig. 13 analogue: magnitude and phase per channel, linear curve + nonlinear points."""
    plt = pyplot()
    f = np.asarray(result["frequencies_hz"])
    fig, axes = plt.subplots(
        2, 4, figsize=(16, 6.5), sharex=True, gridspec_kw={"height_ratios": [2, 1]}
    )
    for k, ch in enumerate(CHANNEL_LABELS):
        c = result[ch]
        ax, axp = axes[0, k], axes[1, k]
        ax.plot(f, c["magnitude"], lw=2, label="linearized model")
        nl = c["nonlinear"]
        ax.plot(
            nl["frequencies_hz"],
            nl["magnitude"],
            "o",
            mfc="none",
            ms=6,
            label=f"nonlinear sine runs ({result['nonlinear_acc_amplitude_m_s2']} m/s²)",
        )
        ax.axvline(c["peak_frequency_hz"], color="0.6", ls=":", lw=1)
        ax.set_title(
            f"{CHANNEL_LABELS[ch]}\npeak {c['peak_magnitude']:.2f} at "
            f"{c['peak_frequency_hz']:.2f} Hz"
        )
        ax.set_ylabel("|T| [-]")
        ax.grid(True, which="both", alpha=0.3)
        axp.plot(f, c["phase_deg"], lw=1.5)
        axp.plot(
            nl["frequencies_hz"],
            phase_on_branch(nl["frequencies_hz"], nl["phase_deg"], f, c["phase_deg"]),
            "o",
            mfc="none",
            ms=5,
        )
        axp.set_ylabel("phase [deg]")
        axp.set_xlabel("frequency [Hz]")
        axp.grid(True, which="both", alpha=0.3)
        ax.set_xscale("log")
    axes[0, 0].legend(fontsize=8)
    fig.suptitle("Vibration transmissibility of the seated passenger (acceleration ratio)")
    fig.tight_layout()
    return fig


def apparent_mass_figure(validation: dict, others: dict | None = None):
    """Seated apparent mass |M|/m and phase, 0.5-20 Hz, with the published peak-frequency
    ranges of :mod:`ridecomfort_mj.passenger.human_data` shaded (no ISO 5982 magnitude
    corridor: its values could not be sourced, see docs/passenger.md).

    `validation` is :func:`ridecomfort_mj.studies.transmissibility.validation`'s dict
    (with ``frequencies_hz`` in its apparent mass or passed alongside); `others` maps a
    label to more such dicts (e.g. other presets) drawn thinner."""
    plt = pyplot()
    fig, (ax, axp) = plt.subplots(
        2, 1, figsize=(8, 6.5), sharex=True, gridspec_kw={"height_ratios": [2, 1]}
    )
    pub = validation["published"]
    colours = ("tab:green", "tab:olive")
    for (_q, r), c in zip(((q, r) for q, r in pub.items() if "apparent-mass" in q), colours):
        ax.axvspan(
            r["low"],
            r["high"],
            color=c,
            alpha=0.15,
            label=f"published peak {r['low']:g}-{r['high']:g} Hz ({r['citation']})",
        )
    series = [(validation.get("label", "model"), validation, 2.0)]
    series += [(k, v, 1.0) for k, v in (others or {}).items()]
    for label, v, lw in series:
        am = v["apparent_mass"]
        f = np.asarray(am["frequencies_hz"])
        ax.plot(
            f,
            am["normalised"],
            lw=lw,
            label=f"{label}: peak {am['peak_normalised']:.2f} at {am['peak_frequency_hz']:.2f} Hz",
        )
        axp.plot(f, am["phase_deg"], lw=lw)
    ax.set_xscale("log")
    m0 = validation["apparent_mass"].get("static_mass_kg")
    ax.set_ylabel(
        "|M| / m_static [-]" + (f"\n(m_static = {m0:.2f} kg above the seat)" if m0 else "")
    )
    # the report's apparent mass divides by the cushion-surface acceleration instead: say
    # which acceleration this one divides by, so the two figures' peaks can be told apart
    ax.set_title(
        "Seated vertical apparent mass, linearized model: force into the body Σ m_i a_z,i\n"
        "over the seat-track acceleration (below the cushion), divided by m_static",
        fontsize=10,
    )
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    axp.set_ylabel("phase [deg]")
    axp.set_xlabel("frequency [Hz]")
    axp.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    return fig


def disc_response_figure(result: dict, discs=("L5S1", "L4L5", "Neck")):
    """Figs. 15-17 analogue: |q/q_in| of axial, shear, rotary deflections per input."""
    plt = pyplot()
    f = np.asarray(result["frequencies_hz"])
    fig, axes = plt.subplots(3, 3, figsize=(14, 10), sharex=True)
    for i, kind in enumerate(("axial", "shear", "rotary")):
        for j, inp in enumerate(("heave", "cruise", "pitch")):
            ax = axes[i, j]
            for d in discs:
                ax.loglog(f, result[f"{d}_{kind}"][inp], lw=1.8, label=d)
            unit = {
                "heave": "m/m" if kind != "rotary" else "rad/m",
                "cruise": "m/m" if kind != "rotary" else "rad/m",
                "pitch": "m/rad" if kind != "rotary" else "rad/rad",
            }[inp]
            ax.set_title(f"{kind} deflection / {inp} input [{unit}]", fontsize=10)
            ax.grid(True, which="both", alpha=0.3)
            if i == 2:
                ax.set_xlabel("frequency [Hz]")
    axes[0, 0].legend()
    fig.suptitle("Disc-deflection frequency responses q(s)/q_in(s) (Eq. 40)")
    fig.tight_layout()
    return fig


def heave_impulse_figure(result: dict):
    """Fig. 14 analogue: axial deflection deviation at every level after a heave pulse."""
    plt = pyplot()
    t = np.asarray(result["t"])
    fig, ax = plt.subplots(figsize=(9, 5))
    keys = [k for k in result if k.endswith("_axial")]
    for k in keys:
        ax.plot(t, 1e3 * np.asarray(result[k]), lw=1.5, label=k.replace("_axial", ""))
    ax.set_xlabel("time [s]")
    ax.set_ylabel("axial deflection q − q0 [mm] (compression +)")
    ax.set_title(
        f"Heave pulse: seat track rises {1e3 * result['displacement_m']:.1f} mm in "
        f"{1e3 * result['pulse_s']:.0f} ms"
    )
    ax.grid(True, alpha=0.3)
    ax.legend(ncol=2, fontsize=9)
    fig.tight_layout()
    return fig


# --------------------------------------------------------------------- Chapter 3: the car
