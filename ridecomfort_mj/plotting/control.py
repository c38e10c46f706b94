"""Figures of the active-seat studies (Chapter 5): Figs. 40-47 and 49 of ``study control``,
Fig. 54 of ``study actuator`` and the backrest-angle sweep of ``study backrest``.

The functions take the studies' runs and result dicts duck-typed (the plotting layer sits
below the studies): a run has ``t``, ``signals``, ``q0``, ``force``, ``power`` and
``arc_running()`` (:class:`ridecomfort_mj.control.ClosedLoopRun`); the ride has ``car``
(:class:`ridecomfort_mj.vehicle.CarRun`) and ``road``.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

from ridecomfort_mj.io import save_figure
from ridecomfort_mj.metrics import arc as A
from ridecomfort_mj.plotting.core import pyplot

LABELS = ("hip", "lumbar", "thorax")
#: ARC's six terms (Eq. 84), the order of Figs. 43 and 45.
ARC_TERMS = A.ARC_TERMS_6
# passive solid, thicker and underneath; active dashed on top: where the two coincide the
# passive curve still shows on both sides of the dashes
PASSIVE = dict(color="0.45", lw=2.2, ls="-", zorder=2, label="passive")
ACTIVE = dict(color="tab:blue", lw=1.2, ls="--", zorder=3, label="active")


def save_figures(figs: Mapping[str, Any], folder: str | Path) -> list[Path]:
    """Save figures by file stem as ``folder/<stem>.png`` (closing them); their paths."""
    return [save_figure(fig, Path(folder) / f"{name}.png") for name, fig in figs.items()]


def control_figures(runs: Mapping[str, Any], res: Mapping[str, Any], lvn=None) -> dict:
    """Figs. 40-47 and 49 of the control study, by file name.

    Parameters
    ----------
    runs : mapping
        ``passive``, ``active`` (closed-loop runs), ``ride`` and optionally ``observer``
        (the observer-convergence record: ``t``, ``true``, ``estimate``,
        ``convergence_s``).
    res : mapping
        The study's numbers (``arc_reduction_pct`` [%]).
    lvn : dict, optional
        The Fig. 40 comparison (``studies.control.linear_vs_nonlinear``); None: no Fig. 40.

    Returns
    -------
    dict of str to matplotlib Figure
    """
    plt = pyplot()
    figs = {}
    if lvn is not None:
        figs["fig40_linear_vs_nonlinear"] = _fig40(plt, lvn)
    if runs.get("observer") is not None:
        figs["fig41_observer"] = _fig41(plt, runs["observer"])
    _rest_figures(plt, figs, runs["passive"], runs["active"], runs["ride"], res)
    return figs


def _fig40(plt, lvn):
    fig, axes = plt.subplots(1, 2, figsize=(11, 3.5))
    for ax, term in zip(axes, ("L4L5_shear", "L5S1_rotary")):
        c = lvn["terms"][term]
        ax.plot(lvn["t"], c["nonlinear"], color="0.3", lw=1.5, label="nonlinear MuJoCo")
        ax.plot(lvn["t"], c["linear"], "--", color="tab:red", lw=1, label="linear (discrete)")
        ax.set(
            title=f"{term} deviation (rel. r.m.s. diff {100 * c['relative']:.2f} %)",
            xlabel="t [s]",
            ylabel="[m]" if "rotary" not in term else "[rad]",
        )
        ax.legend(fontsize=8)
    return fig


def _fig41(plt, obs):
    fig, axes = plt.subplots(2, 2, figsize=(11, 6), sharex=True)
    for ax, i in zip(axes.flat, range(4)):
        ax.plot(obs["t"], obs["true"][:, i], color="0.3", lw=1.5, label="linear model")
        ax.plot(obs["t"], obs["estimate"][:, i], "--", color="tab:orange", lw=1.2, label="observer")
        ax.set(title=ARC_TERMS[i], xlabel="t [s]")
        ax.axvline(obs["convergence_s"], color="k", lw=0.6, ls=":")
    axes[0, 0].legend(fontsize=8)
    fig.suptitle(
        f"Fig. 41: observer from a zero estimate; converged (2 %) after "
        f"{obs['convergence_s']:.2f} s"
    )
    return fig


def _rest_figures(plt, figs, pas, act, rd, res):
    t = pas.t
    fig, ax = plt.subplots(figsize=(7, 4))
    for run, sty in ((pas, PASSIVE), (act, ACTIVE)):
        te, arc = run.arc_running()
        ax.plot(te, arc, **sty)
    ax.set(
        xlabel="t [s]",
        ylabel="ARC [s]",
        title=f"Fig. 42: ARC, reduction {res['arc_reduction_pct']:.1f} %",
    )
    ax.legend()
    figs["fig42_arc"] = fig

    energy = {
        label: A.running_energies(run.t, run.signals, run.q0)
        for label, run in (("passive", pas), ("active", act))
    }
    fig, axes = plt.subplots(2, 3, figsize=(13, 6), sharex=True)
    for ax, term in zip(axes.flat, ARC_TERMS):
        ax.plot(t, energy["passive"][term], **PASSIVE)
        ax.plot(t, energy["active"][term], **ACTIVE)
        ax.set(title=f"w E* {term}", xlabel="t [s]")
    axes[0, 0].legend(fontsize=8)
    fig.suptitle("Fig. 43: weighted non-dimensional energies of the six ARC terms [s]")
    figs["fig43_arc_terms"] = fig

    fig, axes = plt.subplots(1, 3, figsize=(13, 3.5))
    for ax, d in zip(axes, ("axial", "shear", "rotary")):
        for label, sty in (("passive", PASSIVE), ("active", ACTIVE)):
            ax.plot(t, sum(energy[label][f"{j}_{d}"] for j in ("L5S1", "L4L5")), **sty)
        ax.set(title=f"{d}", xlabel="t [s]", ylabel="[s]")
    axes[0].legend(fontsize=8)
    fig.suptitle("Fig. 44: per-direction sums of the weighted energies")
    figs["fig44_directions"] = fig

    def deflections(terms, title):
        fig, axes = plt.subplots(2, 3, figsize=(13, 6), sharex=True)
        for ax, term in zip(axes.flat, terms):
            for run, sty in ((pas, PASSIVE), (act, ACTIVE)):
                ax.plot(t, run.signals[term], **sty)
            ax.axhline(pas.q0[term], color="k", lw=0.5, ls=":")
            ax.set(title=term, xlabel="t [s]", ylabel="[rad]" if "rotary" in term else "[m]")
        axes[0, 0].legend(fontsize=8)
        fig.suptitle(title)
        return fig

    figs["fig45_arc_deflections"] = deflections(ARC_TERMS, "Fig. 45: ARC deflections")
    figs["fig46_non_arc_deflections"] = deflections(
        [f"{j}_{d}" for j in ("Neck", "L1L2") for d in ("axial", "shear", "rotary")],
        "Fig. 46: non-ARC deflections (neck, L1L2)",
    )

    fig, axes = plt.subplots(2, 1, figsize=(10, 6), sharex=True)
    for i, lab in enumerate(LABELS):
        axes[0].plot(t, act.power[:, i], lw=0.9, label=lab)
        axes[1].plot(t, act.force[:, i], lw=0.9, label=lab)
    axes[0].plot(t, act.power.sum(axis=1), color="k", lw=0.7, label="total")
    axes[0].set(
        ylabel="power [W]", title="Fig. 47: actuator power (force x relative velocity) and force"
    )
    axes[1].set(ylabel="force [N]", xlabel="t [s]")
    axes[0].legend(fontsize=8, ncol=4)
    figs["fig47_power_force"] = fig

    car = rd.car
    fig, axes = plt.subplots(2, 1, figsize=(10, 6), sharex=True)
    axes[0].plot(car.t, car.cg_heave_acc, lw=0.9)
    axes[0].set(ylabel="CG heave acc. [m/s^2]", title=f"Fig. 49: {rd.road}")
    for i, c in enumerate(car.corners):
        axes[1].plot(car.t, car.tyre_normal_force[:, i], lw=0.9, label=c)
    axes[1].set(ylabel="tyre normal force [N]", xlabel="t [s]")
    axes[1].legend(fontsize=8, ncol=4)
    figs["fig49_car"] = fig


def _nan(v):
    return float("nan") if v is None else v


def actuator_figure(res: Mapping[str, Any]):
    """Fig. 54: ARC reduction vs delay and vs break frequency (diverged points: gaps).

    Parameters
    ----------
    res : mapping
        ``delay``, ``pade``, ``bandwidth`` rows and ``crossovers`` per observer input
        (``studies.control.actuator_sweep``).

    Returns
    -------
    matplotlib Figure
    """
    plt = pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    for oi, color in zip(res["crossovers"], ("tab:blue", "tab:orange")):
        pd = [r for r in res.get("pade", []) if r["observer_input"] == oi]
        if pd:
            axes[0].plot(
                [1e3 * r["pade_delay_s"] for r in pd],
                [_nan(r["arc_reduction_pct"]) for r in pd],
                "s--",
                color=color,
                alpha=0.7,
                label=f"Pade, {oi} force",
            )
        d = [r for r in res["delay"] if r["observer_input"] == oi]
        b = [r for r in res["bandwidth"] if r["observer_input"] == oi]
        lab = f"observer fed the {oi} force"
        axes[0].plot(
            [1e3 * r["delay_s"] for r in d],
            [_nan(r["arc_reduction_pct"]) for r in d],
            "o-",
            color=color,
            label=lab,
        )
        axes[1].semilogx(
            [r["bandwidth_hz"] for r in b],
            [_nan(r["arc_reduction_pct"]) for r in b],
            "o-",
            color=color,
            label=lab,
        )
        c = res["crossovers"][oi]
        if c["delay_s"] is not None:
            axes[0].axvline(1e3 * c["delay_s"], color=color, ls=":")
        if c["bandwidth_hz"] is not None:
            axes[1].axvline(c["bandwidth_hz"], color=color, ls=":")
    axes[0].set(
        xlabel="actuator delay T [ms] (f = 1/T)",
        ylabel="ARC reduction [%]",
        title="pure delay (o) and first-order Pade (s)",
    )
    axes[1].set(xlabel="lag corner frequency 1/(2π τ) [Hz]", title="first-order lag")
    axes[0].legend(fontsize=8)
    for ax in axes:
        ax.axhline(0, color="k", lw=0.7)
        ax.grid(alpha=0.3)
    fig.suptitle("Fig. 54: actuator agility (below 0: active worse than passive)")
    return fig


def backrest_figure(rows: list):
    """Section 5.9: passive and active ARC [s] and the ARC reduction [%] against the
    backrest angle [deg] (rows of ``studies.control.backrest_sweep``; diverged: gaps).

    Parameters
    ----------
    rows : list of dict

    Returns
    -------
    matplotlib Figure
    """
    plt = pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    a = [r["backrest_angle_deg"] for r in rows]
    axes[0].plot(a, [r["arc_passive"] for r in rows], marker="o", ms=7, **PASSIVE)
    axes[0].plot(a, [_nan(r["arc_active"]) for r in rows], marker="o", ms=4, **ACTIVE)
    axes[0].set(xlabel="backrest angle [deg]", ylabel="ARC [s]")
    axes[0].legend()
    axes[1].plot(a, [_nan(r["arc_reduction_pct"]) for r in rows], "o-")
    axes[1].set(xlabel="backrest angle [deg]", ylabel="ARC reduction [%]")
    fig.suptitle("Section 5.9: backrest angle (new equilibrium and design per angle)")
    return fig


__all__ = ["actuator_figure", "backrest_figure", "control_figures", "save_figures"]
