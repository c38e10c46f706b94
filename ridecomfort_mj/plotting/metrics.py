"""Plots for the ``ridecomfort metrics`` command (raw and weighted signals, spectra,
running r.m.s.). Uses matplotlib's object API with the Agg canvas inside the functions:
nothing is imported or configured at module import, and pyplot's global state is untouched.
"""

from __future__ import annotations

import os

import numpy as np

from ridecomfort_mj.metrics import spectra
from ridecomfort_mj.plotting.core import figure

#: Decades of PSD shown below the largest value in ``spectra.png`` (1e-6 of the peak PSD is
#: 1e-3 of its amplitude: what carries the r.m.s. is inside).
SPECTRA_DECADES = 6


def new_figure(nrows: int, width: float = 9.0, height_per_row: float = 2.2):
    """The metrics figures' size rule on :func:`ridecomfort_mj.plotting.core.figure`."""
    return figure(nrows, width, height_per_row, min_height=2.5)


def _unit(col: str) -> str:
    return "rad/s²" if col.startswith("r") else "m/s²"


def plot_signals(t, raw: dict, weighted: dict, path) -> str:
    """Raw and ISO 2631-1 weighted time histories, one panel per channel → PNG ``path``."""
    cols = sorted(raw)
    fig = new_figure(len(cols))
    axes = fig.subplots(len(cols), 1, sharex=True, squeeze=False)[:, 0]
    for ax, c in zip(axes, cols):
        ax.plot(t, raw[c] - np.mean(raw[c]), lw=0.6, color="0.6", label=f"{c} raw (mean removed)")
        ax.plot(t, weighted[c], lw=0.8, color="C0", label=f"{c} weighted")
        ax.set_ylabel(f"{c} [{_unit(c)}]")
        ax.legend(loc="upper right", fontsize=7)
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel("t [s]")
    fig.savefig(os.fspath(path), dpi=110)
    return os.fspath(path)


def plot_spectra(fs: float, raw: dict, weighted: dict, path) -> str:
    """Welch power spectral densities (:func:`ridecomfort_mj.metrics.spectra.psd`) of raw
    and weighted signals → PNG ``path``; the y-axis spans :data:`SPECTRA_DECADES` decades
    below the largest PSD."""
    cols = sorted(raw)
    fig = new_figure(len(cols))
    axes = fig.subplots(len(cols), 1, sharex=True, squeeze=False)[:, 0]
    for ax, c in zip(axes, cols):
        t = np.arange(len(raw[c])) / fs
        f, p_raw = spectra.psd(t, raw[c])
        _, p_w = spectra.psd(t, weighted[c])
        keep = f > 0
        ax.loglog(f[keep], p_raw[keep], lw=0.8, color="0.5", label="raw")
        ax.loglog(f[keep], p_w[keep], lw=0.9, color="C0", label="weighted")
        top = max(float(np.max(p_raw[keep], initial=0.0)), float(np.max(p_w[keep], initial=0.0)))
        if top > 0:
            # SPECTRA_DECADES below the peak: the band that carries the r.m.s. (the weighted
            # PSD falls 20 decades toward Nyquist, which hid everything else)
            ax.set_ylim(top * 10.0**-SPECTRA_DECADES, top * 3.0)
        ax.set_ylabel(f"PSD {c} [({_unit(c)})²/Hz]", fontsize=8)
        ax.legend(loc="lower left", fontsize=7)
        ax.grid(alpha=0.3, which="both")
    axes[-1].set_xlabel("f [Hz]")
    fig.savefig(os.fspath(path), dpi=110)
    return os.fspath(path)


def plot_running_rms(running: dict, metrics: dict, path) -> str:
    """Linear 1 s running r.m.s. per channel with its overall a_w → PNG ``path``."""
    cols = sorted(running)
    fig = new_figure(1, height_per_row=3.2)
    ax = fig.subplots()
    for i, c in enumerate(cols):
        t0, v = running[c]
        ax.plot(t0, v, lw=0.9, color=f"C{i}", label=f"{c} running r.m.s. (τ = 1 s)")
        ax.axhline(metrics["per_axis"][c]["a_w_rms"], color=f"C{i}", ls="--", lw=0.7)
    ax.set_xlabel("t [s] (end of the 1 s window)")
    ax.set_ylabel("weighted r.m.s. [m/s² | rad/s²]")
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    fig.savefig(os.fspath(path), dpi=110)
    return os.fspath(path)


def write_metrics_plots(record, evaluation, out_dir) -> list[str]:
    """Write ``signals.png``, ``spectra.png`` and ``running_rms.png`` into ``out_dir``."""
    out_dir = os.fspath(out_dir)
    return [
        plot_signals(
            record.t, record.channels, evaluation.weighted, os.path.join(out_dir, "signals.png")
        ),
        plot_spectra(
            record.fs, record.channels, evaluation.weighted, os.path.join(out_dir, "spectra.png")
        ),
        plot_running_rms(
            evaluation.running_rms, evaluation.metrics, os.path.join(out_dir, "running_rms.png")
        ),
    ]
