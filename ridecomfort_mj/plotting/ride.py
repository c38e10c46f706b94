"""Figures of a ride's report (:func:`ridecomfort_mj.report.ride_report`): the seat-surface
PSDs with the ISO 2631-1 weightings, the vertical transmissibility estimated from the ride
and the apparent mass at the seat surface. Records are taken duck-typed
(:class:`ridecomfort_mj.report.RideRecord`: ``t``, ``label``, ``signals``,
``seat_surface``). matplotlib's object API, no pyplot state."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, TypeAlias

import numpy as np

from ridecomfort_mj.metrics import iso2631, spectra, weighting

#: A ride record or a corridor of :mod:`ridecomfort_mj.report`, taken duck-typed (the report
#: imports this module, so this module does not import the report).
RideRecord: TypeAlias = Any
Corridor: TypeAlias = Any

#: The seat-surface axes of a ride record (ISO 2631-1: x forward, y left, z up).
SEAT_AXES = ("ax", "ay", "az")


def _after(rec: RideRecord, t_start: float):
    sel = np.asarray(rec.t) >= t_start
    return sel, np.asarray(rec.t)[sel]


def _figure(w: float, h: float):
    from matplotlib.figure import Figure

    return Figure(figsize=(w, h), constrained_layout=True)


def _overlay(i: int) -> dict:
    """Line style of the i-th of several overlaid records (e.g. passive then active): the
    first solid, thicker and underneath, the later ones dashed on top, so that where the
    curves coincide the first still shows."""
    if i == 0:
        return dict(lw=2.0, ls="-", zorder=2)
    return dict(lw=1.0, ls=("--", ":", "-.")[(i - 1) % 3], zorder=2 + i)


def psd_figure(records: Sequence[RideRecord], t_start: float):
    """Seat-surface PSDs (unweighted, mean removed) with the ISO 2631-1 weighting |W(f)|."""
    fig = _figure(10, 7.5)
    axes = fig.subplots(3, 1, sharex=True)
    names = iso2631.WEIGHTINGS_SEAT_SURFACE
    for ax, key in zip(axes, SEAT_AXES):
        top = 0.0
        for i, rec in enumerate(records):
            sel, t = _after(rec, t_start)
            f, g = spectra.psd(t, np.asarray(rec.seat_surface[key])[sel])
            keep = (f >= 0.25) & (f <= 80)
            ax.loglog(
                f[keep], g[keep], color=f"C{i}", label=f"{rec.label} (unweighted)", **_overlay(i)
            )
            top = max(top, float(g[keep].max()) if keep.any() else 0.0)
        if top > 0:
            ax.set_ylim(top * 1e-6, top * 3)  # six decades: the band that carries the r.m.s.
        ax.set_ylabel(f"PSD a_{key[1]} [(m/s²)²/Hz]")
        ax.grid(True, which="both", alpha=0.3)
        w = names[key[1]]
        fw = np.logspace(np.log10(0.25), np.log10(80), 300)
        tw = ax.twinx()
        tw.semilogx(
            fw,
            np.abs(weighting.analog_response(w, fw)),
            "k--",
            lw=1.0,
            label=f"|{w}(f)| (ISO 2631-1 Table A.2)",
        )
        tw.set_ylim(0, 1.25)
        tw.set_ylabel(f"|{w}| [-]")
        h1, l1 = ax.get_legend_handles_labels()
        h2, l2 = tw.get_legend_handles_labels()
        ax.legend(h1 + h2, l1 + l2, fontsize=7, loc="lower left")
    axes[0].set_title(
        f"Seat-surface acceleration PSDs (x forward, y left, z up), t ≥ {t_start:g} s"
    )
    axes[-1].set_xlabel("frequency [Hz]")
    axes[-1].set_xlim(0.25, 80)
    return fig


def ride_transmissibility_figure(
    records: Sequence[RideRecord], t_start: float, sites: Sequence[str] = ("cushion", "L3", "head")
):
    """|H1| seat track z -> site z for each record, with the coherence below."""
    fig = _figure(10, 6.5)
    ax, axc = fig.subplots(2, 1, sharex=True, gridspec_kw={"height_ratios": [3, 1.3]})
    for i, rec in enumerate(records):
        sel, t = _after(rec, t_start)
        x = np.asarray(rec.signals["acc_seat_track_z"])[sel]
        for j, s in enumerate(sites):
            f, h, coh = spectra.transmissibility(t, x, np.asarray(rec.signals[f"acc_{s}_z"])[sel])
            keep = (f >= 0.5) & (f <= 20)
            sty = _overlay(i)
            ax.plot(f[keep], h[keep], color=f"C{j}", label=f"{s}, {rec.label}", **sty)
            axc.plot(f[keep], coh[keep], color=f"C{j}", **{**sty, "lw": 0.6 * sty["lw"]})
    ax.set_ylabel("|H1| seat track z → body z [-]")
    ax.set_title("Vertical transmissibility from the ride (H1 = G_xy/G_xx, Welch 2 s)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, ncol=len(records))
    axc.set_ylabel("coherence γ²")
    axc.set_ylim(0, 1.05)
    axc.set_xlabel("frequency [Hz]")
    axc.grid(True, alpha=0.3)
    return fig


def ride_apparent_mass_figure(
    rec: RideRecord,
    force: np.ndarray,
    t_start: float,
    corridor: Corridor | None = None,
    static_mass: float | None = None,
):
    """|M(f)| of the passenger at the seat surface (vertical), with `corridor` if given;
    `force` [N] is the cushion's vertical force on the passenger, dynamic part
    (:func:`ridecomfort_mj.report.seat_force_on_passenger`), at ``rec.t``."""
    sel, t = _after(rec, t_start)
    F = np.asarray(force, float)[sel]
    f, m, _coh = spectra.apparent_mass(t, np.asarray(rec.signals["acc_cushion_z"])[sel], F)
    keep = (f >= 0.5) & (f <= 20)
    fig = _figure(10, 5.5)
    ax, axp = fig.subplots(2, 1, sharex=True, gridspec_kw={"height_ratios": [3, 1.3]})
    norm = corridor is not None and corridor.normalised
    scale = (1.0 / static_mass) if (norm and static_mass) else 1.0
    if corridor is not None:
        ax.fill_between(
            corridor.f,
            corridor.lower,
            corridor.upper,
            color="0.85",
            label=f"{corridor.label} ({corridor.source})",
        )
    ax.plot(f[keep], np.abs(m[keep]) * scale, "C0", lw=1.5, label=f"model, {rec.label} ride")
    if static_mass and not norm:
        ax.axhline(
            static_mass,
            color="0.4",
            ls=":",
            lw=1,
            label=f"passenger mass above the seat, {static_mass:.2f} kg",
        )
    ax.set_ylabel("|M| / m_static [-]" if (norm and static_mass) else "|M(f)| [kg]")
    # the transmissibility study's apparent mass divides by the seat-track acceleration
    # below the cushion instead: say which acceleration this one divides by
    ax.set_title(
        "Apparent mass at the seat surface, vertical: cushion force on the passenger over "
        "the cushion-surface acceleration\n(G_aF/G_aa from the ride"
        + (f", divided by m_static = {static_mass:.2f} kg" if (norm and static_mass) else "")
        + ("" if corridor else "; no published corridor loaded")
        + ")",
        fontsize=10,
    )
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)
    axp.plot(f[keep], np.degrees(np.angle(m[keep])), "C0", lw=1.0)
    axp.set_ylabel("phase [deg]")
    axp.set_xlabel("frequency [Hz]")
    axp.grid(True, alpha=0.3)
    return fig
