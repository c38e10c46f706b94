"""Figures of the sweeps: the Pareto plots of the active-seat sweeps (``study sweep-r|
sweep-preload|sweep-comfort``) and the carpet plot of the factorial ``sweep``.

The functions take the results' rows (plain dicts) and return a matplotlib ``Figure``.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence

from ridecomfort_mj.plotting.core import figure, pyplot


def pareto_front(points: Sequence[tuple[float, float]]) -> list[int]:
    """Indices of the non-dominated points when maximizing the first coordinate and
    minimizing the second.

    Parameters
    ----------
    points : sequence of (float, float)
        (benefit, cost) pairs.

    Returns
    -------
    list of int
        The indices of the points no other point beats in both.

    Examples
    --------
    >>> pareto_front([(1.0, 1.0), (2.0, 2.0), (0.5, 2.0)])
    [0, 1]
    """
    idx = []
    for i, (a, c) in enumerate(points):
        if not any(
            (a2 >= a and c2 <= c) and (a2 > a or c2 < c)
            for j, (a2, c2) in enumerate(points)
            if j != i
        ):
            idx.append(i)
    return idx


def pareto_figure(rows: Sequence[dict], group: str, label: str, title: str):
    """ARC reduction against peak total power and against the change in ISO a_w,z, one
    colour per `group` value, the points labelled by `label`, the non-dominated ones circled.

    Parameters
    ----------
    rows : sequence of dict
        Rows of an active-seat sweep (``arc_reduction_pct``, ``peak_power_w.total``,
        ``comfort_change_pct.iso_a_w_z``); diverged rows are left out.
    group, label : str
        Row keys: one line per value of `group`; each point annotated with its `label`.
    title : str
        The figure's title.

    Returns
    -------
    matplotlib.figure.Figure
    """
    plt = pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.5))
    ok = [r for r in rows if not r.get("diverged")]
    groups = sorted({str(r.get(group)) for r in ok}, key=str)
    for gname in groups:
        rs = [r for r in ok if str(r.get(group)) == gname]
        for ax, xkey in zip(axes, ("power", "aw")):
            xs = [
                r["peak_power_w"]["total"]
                if xkey == "power"
                else r["comfort_change_pct"]["iso_a_w_z"]
                for r in rs
            ]
            ys = [r["arc_reduction_pct"] for r in rs]
            (line,) = ax.plot(xs, ys, "o-", label=f"{group} {gname}")
            for r, x, y in zip(rs, xs, ys):
                ax.annotate(
                    f"{r.get(label, ''):g}" if isinstance(r.get(label), (int, float)) else "",
                    (x, y),
                    fontsize=6,
                    xytext=(2, 2),
                    textcoords="offset points",
                )
            front = pareto_front(list(zip(ys, xs)))
            ax.plot(
                [xs[i] for i in front],
                [ys[i] for i in front],
                "o",
                mfc="none",
                ms=11,
                color=line.get_color(),
            )
    axes[0].set(
        xscale="log",
        xlabel="peak total actuator power [W]",
        ylabel="ARC reduction [%]",
        title="ARC reduction vs peak power",
    )
    axes[1].set(
        xlabel="change of ISO 2631-1 a_w,z at the seat surface [%] (> 0: worse)",
        title="ARC reduction vs ISO a_w,z change",
    )
    axes[1].axvline(0, color="k", lw=0.7)
    for ax in axes:
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7)
    fig.suptitle(title + f" (points labelled by {label}; circled: Pareto front)")
    fig.tight_layout()
    return fig


def varying_axes(columns: Sequence[str], rows: Sequence[dict]) -> list[str]:
    """The coordinate columns (between ``point`` and ``status``) that take more than one
    value, in column order."""
    coords = list(columns[1 : list(columns).index("status")])
    return [c for c in coords if len({row[c] for row in rows}) > 1]


def carpet_figure(
    columns: Sequence[str],
    rows: Sequence[dict],
    units: dict,
    metric: str,
    *,
    x: str | None = None,
    family: str | None = None,
):
    """Carpet plot of `metric` over a factorial sweep's table: against axis `x`, one solid
    curve per value of `family`, dashed grey lines joining the points of equal `x`; other
    varying axes make one panel per combination. Defaults: the first two varying axes.
    Failed points (``status`` not ``"ok"``) are left out.

    Parameters
    ----------
    columns : sequence of str
        The table's columns (``point``, coordinates, ``status``, metrics ...).
    rows : sequence of dict
        The table's rows.
    units : dict
        Unit of every column (axis labels).
    metric : str
        The column drawn.
    x, family : str, optional
        The abscissa and the curve family (coordinate columns).

    Returns
    -------
    matplotlib.figure.Figure
    """
    vary = varying_axes(columns, rows)
    x = x or (vary[0] if vary else "speed")
    family = family or next((a for a in vary if a != x), None)
    rest = [a for a in vary if a not in (x, family)]
    ok = [r for r in rows if r["status"] == "ok"]

    def uniq(key, rs):
        return list(dict.fromkeys(r[key] for r in rs))

    panels = list(itertools.product(*[uniq(a, rows) for a in rest])) or [()]
    ncol, nrow = min(len(panels), 3), math.ceil(len(panels) / 3)
    fig = figure(1, width=6.5 * ncol, height_per_row=4.5 * nrow, min_height=0.0)
    fig.set_layout_engine("tight")
    axes = fig.subplots(nrow, ncol, squeeze=False).ravel()
    xs = uniq(x, rows)
    numeric = all(isinstance(v, (int, float)) for v in xs)
    pos = {v: (float(v) if numeric else i) for i, v in enumerate(xs)}
    for ax, combo in zip(axes, panels):
        sel_rows = [r for r in ok if all(r[a] == v for a, v in zip(rest, combo))]
        fams = uniq(family, sel_rows) if family else [None]
        for fv in fams:
            sel = [r for r in sel_rows if family is None or r[family] == fv]
            sel.sort(key=lambda r: pos[r[x]])
            ax.plot(
                [pos[r[x]] for r in sel],
                [r[metric] for r in sel],
                "o-",
                lw=1.6,
                label=f"{family} = {fv}" if family else None,
            )
        if family:
            order = {v: i for i, v in enumerate(fams)}
            for xv in xs:
                sel = [r for r in sel_rows if r[x] == xv]
                sel.sort(key=lambda r: order[r[family]])
                ax.plot([pos[xv]] * len(sel), [r[metric] for r in sel], "--", color="0.6", lw=0.8)
            ax.legend(fontsize=8)
        if not numeric:
            ax.set_xticks(list(pos.values()), [str(v) for v in xs])
        ax.set_xlabel(f"{x} [{units.get(x, '-')}]")
        ax.set_ylabel(f"{metric} [{units.get(metric, '-')}]")
        ax.set_title(
            ", ".join(f"{a} = {v}" for a, v in zip(rest, combo))
            or f"{metric} over the sweep ({len(ok)} of {len(rows)} points)",
            fontsize=9,
        )
        ax.grid(True, alpha=0.3)
    for ax in axes[len(panels) :]:
        ax.set_visible(False)
    return fig


__all__ = ["carpet_figure", "pareto_figure", "pareto_front", "varying_axes"]
