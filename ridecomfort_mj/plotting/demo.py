"""The figures of ``ridecomfort demo``: the ride scene, passive vs active seat.

:func:`figures` draws the seat-surface accelerations, the ARC growth (Fig. 42), the six ARC
deflections (Fig. 45) and the actuator forces and powers (Fig. 47); :func:`deflection_title`
names an ARC term in words (also the video strip's title).
"""

from __future__ import annotations

import numpy as np

from ridecomfort_mj import control
from ridecomfort_mj.metrics import arc
from ridecomfort_mj.plotting.core import pyplot

_DISC_NAMES = {
    "PelvisSeat": "pelvis–seat",
    "L5S1": "L5–S1",
    "L4L5": "L4–L5",
    "L3L4": "L3–L4",
    "L2L3": "L2–L3",
    "L1L2": "L1–L2",
    "TL1": "thorax–L1",
    "Neck": "neck",
}
#: Directions of the disc deflections, with their signs (passenger.parameters.Disc).
_DIRECTION_NAMES = {
    "axial": "axial, compression +",
    "shear": "shear, along e_s +",
    "rotary": "bending, extension +",
}


def deflection_title(term: str) -> str:
    """Readable title of an ARC term: ``L5S1_axial`` -> ``L5–S1 disc: axial, compression +``."""
    disc, direction = term.rsplit("_", 1)
    return f"{_DISC_NAMES.get(disc, disc)} disc: {_DIRECTION_NAMES.get(direction, direction)}"


# passive solid, thicker and underneath; active dashed on top: where the active seat barely
# changes a curve, the passive one still shows on both sides of the dashes
OVERLAY = {
    "passive": dict(color="C0", lw=2.0, ls="-", zorder=2),
    "active": dict(color="C1", lw=1.0, ls="--", zorder=3),
}


def figures(res, channels: dict, arcs: dict, closed_loop) -> dict:
    """name -> matplotlib figure.

    * ``seat_accelerations``: the unweighted seat-surface accelerations, passive and active
      in side-by-side columns (same scale per axis), each panel with its ISO 2631-1
      weighted r.m.s.; the start transient that the ratings skip is shaded.
    * ``arc_growth``: running ARC (Eq. 84) from t_start.
    * ``disc_deflections``: the six ARC deflections about their static values over the
      ARC window t >= t_start, titled by disc and direction with the sign convention.
    * ``actuator_forces``: the active seat's forces and powers; power = force x relative
      velocity across the actuator, positive when the actuator does work on the
      passenger-seat system, negative when it absorbs energy (it acts as a damper).

    Parameters
    ----------
    res : ridecomfort_mj.studies.demo.DemoRuns
        The demo's runs (read: ``config``, ``scene.pm.q0``, ``passive``, ``active``,
        ``summary``).
    channels : dict
        Per run name, its seat-surface channels ``ax``, ``ay``, ``az`` [m/s²].
    arcs : dict
        Per run name, (time [s], running ARC [s], total ARC [s]) over t >= t_start.
    closed_loop : ridecomfort_mj.control.ClosedLoopRun
        The active run as a closed-loop run (``force`` [N], ``power`` [W]).

    Returns
    -------
    dict
        name -> matplotlib figure.
    """
    plt = pyplot()
    cfg, pm = res.config, res.scene.pm
    figs = {}
    t = res.passive.t
    runs = (("passive", res.passive), ("active", res.active))
    fig, axes = plt.subplots(3, 2, figsize=(12, 7.5), sharex=True, sharey="row")
    for row, (k, lab) in enumerate((("ax", "x (forward)"), ("ay", "y (left)"), ("az", "z (up)"))):
        for col, (name, _r) in enumerate(runs):
            ax = axes[row, col]
            ax.plot(t, channels[name][k], lw=0.6, color=f"C{col}")
            ax.axvspan(t[0], cfg.t_start, color="0.9", zorder=0)
            aw = res.summary.get(name, {}).get("a_w_rms", {}).get(k[1])
            if aw is not None:
                ax.text(
                    0.99,
                    0.95,
                    f"a_w = {aw:.3g} m/s² (weighted r.m.s., t ≥ {cfg.t_start:g} s)",
                    transform=ax.transAxes,
                    ha="right",
                    va="top",
                    fontsize=8,
                    bbox=dict(facecolor="white", alpha=0.8, lw=0),
                )
            ax.grid(True, alpha=0.3)
            if col == 0:
                ax.set_ylabel(f"a_{lab[0]} [m/s²]\n{lab[2:]}")
            if row == 0:
                ax.set_title(f"{name} seat")
    for ax in axes[-1]:
        ax.set_xlabel("time [s]")
    fig.suptitle(
        f"Seat-surface accelerations, unweighted, {cfg.seat} seat, ISO 8608 class "
        f"{cfg.road}, {cfg.speed:g} m/s (shaded: before t_start, not rated)"
    )
    fig.tight_layout()
    figs["seat_accelerations"] = fig

    fig, ax = plt.subplots(figsize=(9, 5))
    for name, _r in runs:
        te, a, tot = arcs[name]
        ax.plot(te, a, label=f"{name}: {tot:.4g} s", **OVERLAY[name])
    ax.set_xlabel("time [s]")
    ax.set_ylabel("ARC(t) [s] (Eq. 84)")
    ax.set_title(
        f"ARC growth from t = {cfg.t_start:g} s: the active seat lowers it by "
        f"{res.summary['arc_reduction_pct']:.1f} %"
    )
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    figs["arc_growth"] = fig

    sel = t >= cfg.t_start
    fig, axes = plt.subplots(2, 3, figsize=(14, 6.5), sharex=True)
    for ax, term in zip(axes.ravel(), arc.ARC_TERMS_6):
        unit = "mrad" if term.endswith("rotary") else "mm"
        for name, r in runs:
            ax.plot(
                t[sel], 1e3 * (r.passenger[term][sel] - pm.q0[term]), label=name, **OVERLAY[name]
            )
        ax.set_title(deflection_title(term), fontsize=10)
        ax.set_ylabel(f"q − q0 [{unit}]")
        ax.grid(True, alpha=0.3)
    axes[0, 0].legend()
    for ax in axes[1]:
        ax.set_xlabel("time [s]")
    fig.suptitle(
        f"Disc deflections entering ARC (Eq. 84), about the static deflection q0, "
        f"over the ARC window t ≥ {cfg.t_start:g} s"
    )
    fig.tight_layout()
    figs["disc_deflections"] = fig

    cl = closed_loop
    fig, axes = plt.subplots(2, 1, figsize=(10, 6.5), sharex=True)
    for i, lab in enumerate(control.ACTUATOR_LABELS):
        axes[0].plot(t, cl.force[:, i], lw=0.7, label=lab)
        axes[1].plot(
            t, cl.power[:, i], lw=0.7, label=f"{lab} (mean {np.mean(cl.power[sel, i]):+.2g} W)"
        )
    axes[0].set_ylabel("actuator force [N]")
    axes[1].set_ylabel("actuator power [W]\n(+ does work, − absorbs)")
    axes[1].axhline(0.0, color="k", lw=0.6)
    axes[1].set_xlabel("time [s]")
    for ax in axes:
        ax.grid(True, alpha=0.3)
        ax.legend(ncol=3, fontsize=8)
    axes[0].set_title("Active seat: F_cH (hip), F_cL (lumbar), F_cT (thorax)")
    axes[1].set_title(
        "power = force × relative velocity across the actuator: positive when "
        "it does work on the passenger-seat system, negative when it absorbs "
        "energy (mean over t ≥ t_start)",
        fontsize=8,
    )
    fig.tight_layout()
    figs["actuator_forces"] = fig
    return figs
