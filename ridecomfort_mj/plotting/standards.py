"""Figures of the comfort standards (Chapter 4): the frequency weightings."""

from __future__ import annotations

import numpy as np

from ridecomfort_mj.metrics import weighting
from ridecomfort_mj.plotting.core import pyplot


def weighting_figure(names=("Wk", "Wd", "Wf", "Wc", "We", "Wj"), variants=("iso",)):
    """Fig. 36 / 38 analogue: |W(f)| of the frequency weightings, one line per (variant, name)."""
    plt = pyplot()
    f = np.geomspace(0.1, 400, 600)
    fig, ax = plt.subplots(figsize=(9, 5.5))
    styles = {"iso": "-", "bs6841": "--", "dissertation": ":"}
    for v in variants:
        for n in names:
            try:
                H = weighting.analog_response(n, f, variant=v)
            except ValueError:
                continue
            ax.loglog(f, np.abs(H), styles.get(v, "-"), lw=1.6, label=f"{n} ({v})")
    ax.set_ylim(1e-3, 2)
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("|W(f)|")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(ncol=2, fontsize=8)
    fig.tight_layout()
    return fig
