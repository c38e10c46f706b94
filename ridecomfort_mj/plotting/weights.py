"""Figures of the ARC weight study (spec Section 4.2.2, Table 17): ``weights.png``."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from ridecomfort_mj.io import save_figure
from ridecomfort_mj.plotting.core import figure


def weights_figure(result: Any):
    """Bar chart of the mean weights with ±1 std (log scale), each bar labelled with its
    coefficient of variation, and how many runs had each term as the minimum energy.

    Parameters
    ----------
    result : WeightsResult
        Read duck-typed: ``terms``, ``mean``, ``std``, ``cv_pct``, ``n_used``,
        ``min_energy_term_counts`` (None for a term without statistics).

    Returns
    -------
    matplotlib.figure.Figure
    """
    terms = list(result.terms)
    mean = np.array([np.nan if v is None else v for v in result.mean], float)
    std = np.array([np.nan if v is None else v for v in result.std], float)
    fig = figure(1, width=9.0, height_per_row=4.5)
    ax, ax2 = fig.subplots(1, 2, gridspec_kw={"width_ratios": [3, 1.3]})
    x = np.arange(len(terms))
    ax.bar(x, mean, yerr=std, capsize=3, color="tab:blue", alpha=0.8, label="mean ± std")
    ax.set_yscale("log")
    ax.set_xticks(x, [t.replace("_", "\n") for t in terms], fontsize=8)
    ax.set_ylabel("weight w_i = E*_i / min E* [-]")
    ax.set_title(f"ARC weights (Eq. 83) over {result.n_used} runs")
    for i, (m, sd, c) in enumerate(zip(mean, std, result.cv_pct)):
        if np.isfinite(m) and c is not None:
            ax.text(
                i,
                m + (sd if np.isfinite(sd) else 0.0),
                f"CV {c:.0f}%",
                ha="center",
                va="bottom",
                fontsize=7,
            )
    ax.grid(True, which="both", axis="y", alpha=0.3)
    counts = result.min_energy_term_counts
    names = [k for k in terms if counts.get(k)]
    ax2.bar(range(len(names)), [counts[k] for k in names], color="tab:orange")
    ax2.set_xticks(range(len(names)), [k.replace("_", "\n") for k in names], fontsize=8)
    ax2.set_title("minimum-energy term")
    ax2.set_ylabel("runs")
    return fig


def plot_weights(result: Any, path: str | Path) -> Path:
    """Write :func:`weights_figure` of `result` to `path` (PNG, atomically); returns it."""
    return save_figure(weights_figure(result), path)
