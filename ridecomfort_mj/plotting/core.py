"""What every figure module shares: the Agg pyplot, a figure on the Agg canvas without
pyplot (``figure``), and the phase-branch helper of the transmissibility plots.
"""

from __future__ import annotations

import numpy as np


def pyplot():
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    return plt


def phase_on_branch(f_points, phase_points_deg, f_curve, phase_curve_deg) -> np.ndarray:
    """Phase points [deg] moved by whole turns (360° k) onto the branch of an unwrapped
    curve: each point gets the k that brings it nearest the curve interpolated at its
    frequency. Only the drawing changes: a phase and that phase ± 360° k are the same."""
    fp = np.asarray(f_points, float)
    p = np.asarray(phase_points_deg, float)
    ref = np.interp(fp, np.asarray(f_curve, float), np.asarray(phase_curve_deg, float))
    return p + 360.0 * np.round((ref - p) / 360.0)


def figure(
    nrows: int = 1, width: float = 9.0, height_per_row: float = 2.4, min_height: float = 2.8
):
    """A matplotlib ``Figure`` on the Agg canvas, without pyplot (no global state): the
    factory of the object-API figure modules. Size [in]: `width` by
    ``max(min_height, height_per_row * nrows)``."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width, max(min_height, height_per_row * nrows)), constrained_layout=True)
    FigureCanvasAgg(fig)
    return fig
