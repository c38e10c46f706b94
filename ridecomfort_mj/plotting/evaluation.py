"""Figures of ``ridecomfort evaluate``: one-third-octave spectra and running r.m.s. per
location. matplotlib's object API on the Agg canvas, imported inside the functions (as
:mod:`ridecomfort_mj.plotting.metrics`): nothing is configured at import."""

from __future__ import annotations

import os

import numpy as np

from ridecomfort_mj.plotting.core import figure


def _save(fig, path):
    """PNG of `fig` at 110 dpi to `path` (a file name, or a binary file object such as
    ``io.BytesIO``); returns the file name or the object."""
    if hasattr(path, "write"):
        fig.savefig(path, dpi=110, format="png")
        return path
    fig.savefig(os.fspath(path), dpi=110, format="png")
    return os.fspath(path)


def _figure(nrows: int, width: float = 9.0, height_per_row: float = 2.4):
    return figure(nrows, width, height_per_row)


def plot_third_octave(bands: dict, path) -> str:
    """Unweighted one-third-octave band r.m.s. of every linear channel → PNG ``path``."""
    cols = sorted(bands)
    fig = _figure(1, height_per_row=3.6)
    ax = fig.subplots()
    for c in cols:
        b = bands[c]
        if b["rms"]:
            ax.step(b["nominal_hz"], b["rms"], where="mid", label=c)
    ax.set_xscale("log")
    ax.set_yscale("log")
    top = max((max(b["rms"]) for b in bands.values() if b["rms"]), default=1.0)
    if top > 0:
        ax.set_ylim(top * 1e-4, top * 2)
    ax.set(
        xlabel="one-third-octave band, nominal mid frequency [Hz]",
        ylabel="band r.m.s., unweighted [m/s²]",
        title="One-third-octave bands (IEC 61260-1 base-10 filters), unweighted",
    )
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7, ncol=3)
    return _save(fig, path)


def plot_running_rms(running: dict, path) -> str:
    """ISO 2631-1 1 s running r.m.s. of every weighted channel → PNG ``path``."""
    cols = sorted(running)
    fig = _figure(1, height_per_row=3.6)
    ax = fig.subplots()
    for c in cols:
        t0, r = running[c]
        ax.plot(t0, r, lw=0.8, label=c)
    ax.set(
        xlabel="t [s] (end of the 1 s window)",
        ylabel="running r.m.s., weighted [m/s² or rad/s²]",
        title="ISO 2631-1 running r.m.s. (τ = 1 s, linear), frequency-weighted",
    )
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, ncol=3)
    return _save(fig, path)


def plot_drive(t, deflections: dict, t_arc, arc_running, t_start: float, path) -> str:
    """Disc deflections about q0 of the six ARC terms and the running ARC → PNG ``path``."""
    fig = _figure(2, height_per_row=3.0)
    ax = fig.subplots(2, 1, sharex=True)
    # translations [mm] on the left axis, rotations [mrad] on a twin right axis: one shared
    # scale would flatten whichever has the smaller numbers
    rot = ax[0].twinx()
    lines = []
    for i, (k, v) in enumerate(deflections.items()):
        target = rot if k.endswith("rotary") else ax[0]
        unit = "mrad" if k.endswith("rotary") else "mm"
        ls = "--" if k.endswith("rotary") else "-"
        lines += target.plot(
            t, np.asarray(v) * 1e3, lw=0.7, ls=ls, color=f"C{i}", label=f"{k} [{unit}]"
        )
    ax[0].axvline(t_start, color="0.5", ls=":", lw=0.8)
    ax[0].set(
        ylabel="translation − q0 [mm]",
        title="Passenger driven by the measured seat track: disc deflections",
    )
    rot.set_ylabel("rotation − q0 [mrad] (dashed)")
    # on the twin axis: it is drawn last, so the rotation curves do not cover the legend
    rot.legend(lines, [ln.get_label() for ln in lines], fontsize=7, ncol=3)
    ax[1].plot(t_arc, arc_running, color="C3")
    ax[1].set(xlabel="t [s]", ylabel="running ARC (Eq. 84) [s]")
    for a in ax:
        a.grid(alpha=0.3)
    return _save(fig, path)


def plot_seat_transmissibility(seat: dict, path) -> str:
    """Seat/floor transmissibility |H1| per axis with its coherence → PNG ``path``.

    `seat` is the ``seat`` entry of an evaluation (axis -> SEAT %, ``transmissibility``).
    """
    fig = _figure(2, height_per_row=2.6)
    ax = fig.subplots(2, 1, sharex=True)
    for i, (axis, s) in enumerate(sorted(seat.items())):
        tr = s.get("transmissibility")
        if not tr:
            continue
        label = f"{axis} (SEAT {s['seat_rms_percent']:.0f} %)"
        gain = np.array([np.nan if v is None else v for v in tr["gain"]], float)
        coh = np.array([np.nan if v is None else v for v in tr["coherence"]], float)
        ax[0].plot(tr["f_hz"], gain, color=f"C{i}", lw=1.0, label=label)
        ax[1].plot(tr["f_hz"], coh, color=f"C{i}", lw=0.8)
    ax[0].axhline(1.0, color="0.5", ls=":", lw=0.8)
    ax[0].set(
        xscale="log",
        ylabel="|H1| seat / floor [-]",
        title="Seat transmissibility (ISO 10326-1 style): seat pad over floor",
    )
    ax[0].legend(fontsize=7)
    ax[1].set(xlabel="f [Hz]", ylabel="coherence γ² [-]", ylim=(0, 1.05))
    for a in ax:
        a.grid(alpha=0.3, which="both")
    return _save(fig, path)


#: The figures of one evaluation, in drawing order, with their captions in report.html.
CAPTIONS: dict[str, str] = {
    "third_octave.png": "Unweighted one-third-octave band r.m.s. of every channel",
    "running_rms.png": "ISO 2631-1 running r.m.s. (1 s) of the weighted channels",
    "seat_transmissibility.png": "Seat transmissibility, seat pad over floor (ISO "
    "10326-1 style H1 estimate) with its coherence",
    "drive.png": "The six ARC deflections about q0 and the running ARC (passenger driven "
    "by the floor)",
}


def figure_names(evaluation: dict, drive: bool) -> list[str]:
    """The figures an evaluation dict has data for: bands and running r.m.s. always, the
    seat transmissibility with a floor channel, the drive with ``--drive``."""
    names = ["third_octave.png", "running_rms.png"]
    if any(s.get("transmissibility") for s in evaluation.get("seat", {}).values()):
        names.append("seat_transmissibility.png")
    if drive:
        names.append("drive.png")
    return names


def draw(name: str, evaluation: dict, arrays: dict, target):
    """Draw figure `name` (a key of :data:`CAPTIONS`) of one evaluation into `target` (a
    path or a binary file). `arrays`: ``bands`` (the one-third-octave bands), ``running_rms``
    (channel -> (t, r.m.s.)) and, for
    the drive, ``drive`` = (t, deflections about q0, t of the running ARC, running ARC)."""
    if name == "third_octave.png":
        return plot_third_octave(arrays["bands"], target)
    if name == "running_rms.png":
        return plot_running_rms(arrays["running_rms"], target)
    if name == "seat_transmissibility.png":
        return plot_seat_transmissibility(evaluation["seat"], target)
    if name == "drive.png":
        t, deflections, t_arc, arc_running = arrays["drive"]
        return plot_drive(
            t, deflections, t_arc, arc_running, evaluation["drive"]["t_start"], target
        )
    raise ValueError(f"unknown evaluation figure {name!r}; known: {', '.join(CAPTIONS)}")
