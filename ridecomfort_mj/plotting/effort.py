"""Figures of the equal-effort control study: the effort front."""

from __future__ import annotations

from ridecomfort_mj.plotting.core import pyplot


def effort_front_figure(result: dict):
    """The effort front of ``studies.effort.effort_sweep``: ARC reduction against the peak
    force of the strongest actuator, the mean absolute power and the change of ISO a_w,z,
    one colour per passenger preset, each point labelled with its R; the fourth panel gives
    each design's smallest destabilising delay (linear loop) against R, with the assumed
    delay; the budget drawn where it applies. Designs stable over the whole
    delay scan are drawn at the scan's end as open triangles; diverged designs are left out
    of the ARC panels."""
    plt = pyplot()
    fig, axes = plt.subplots(2, 2, figsize=(12, 8.5))
    (a_f, a_p), (a_w, a_d) = axes
    budget = result["budget"]
    scan_max = max(result["delays_s"]) if result.get("delays_s") else None
    n_presets = len(result["presets"])
    for k, (name, entry) in enumerate(result["presets"].items()):
        color = f"C{k}"
        rows = [r for r in entry["rows"] if not r.get("diverged")]
        f = [r["peak_force_max_n"] for r in rows]
        y = [r["arc_reduction_pct"] for r in rows]
        for ax, x in (
            (a_f, f),
            (a_p, [r["mean_abs_power_w"] for r in rows]),
            (a_w, [r["iso_a_w_z_change_pct"] for r in rows]),
        ):
            ax.plot(x, y, "o-", color=color, label=name)
            for r, xi, yi in zip(rows, x, y):
                ax.annotate(
                    f"{r['R_per_N2']:.0e}",
                    (xi, yi),
                    fontsize=6,
                    xytext=(2, 2),
                    textcoords="offset points",
                )
        ch = entry.get("choice") or {}
        d = ch.get("design")
        if d and not d.get("diverged"):
            for ax, x in (
                (a_f, d["peak_force_max_n"]),
                (a_p, d["mean_abs_power_w"]),
                (a_w, d["iso_a_w_z_change_pct"]),
            ):
                ax.plot(x, d["arc_reduction_pct"], "*", ms=14, color=color, mec="k")
        # presets side by side at each R (a log-scale dodge), so that equal delays at one
        # R (every stable design sits at the scan's end) do not hide one another
        dodge = 10 ** (0.035 * (k - (n_presets - 1) / 2))
        fin = [r for r in entry["rows"] if r.get("destabilising_delay_s") is not None]
        inf = [r for r in entry["rows"] if r.get("destabilising_delay_s") is None]
        a_d.plot(
            [dodge * r["R_per_N2"] for r in fin],
            [1e3 * r["destabilising_delay_s"] for r in fin],
            "o",
            color=color,
            label=name,
        )
        if inf and scan_max is not None:
            a_d.plot(
                [dodge * r["R_per_N2"] for r in inf],
                [1e3 * scan_max] * len(inf),
                "^",
                mfc="none",
                color=color,
            )
        for r in entry["rows"]:
            if r.get("diverged"):
                a_d.annotate(
                    "diverges on the road",
                    (
                        dodge * r["R_per_N2"],
                        1e3 * (r.get("destabilising_delay_s") or scan_max or 0),
                    ),
                    fontsize=6,
                    xytext=(4, -3),
                    textcoords="offset points",
                    color=color,
                )
        if d:
            a_d.axvline(d["R_per_N2"], color=color, ls="-.", lw=0.8)
    if budget.get("peak_force_n") is not None:
        a_f.axvline(budget["peak_force_n"], color="k", ls="--", lw=0.8, label="force budget")
    if budget.get("mean_abs_power_w") is not None:
        a_p.axvline(budget["mean_abs_power_w"], color="k", ls="--", lw=0.8, label="power budget")
    a_d.axhline(
        1e3 * budget["assumed_delay_s"], color="tab:red", ls=":", lw=1, label="assumed delay"
    )
    a_f.set(
        xscale="log",
        xlabel="peak force, strongest actuator [N]",
        ylabel="ARC reduction [%]",
        title="ARC reduction vs peak force",
    )
    a_p.set(
        xscale="log",
        xlabel="mean |actuator power| [W]",
        ylabel="ARC reduction [%]",
        title="ARC reduction vs mean power",
    )
    a_w.set(
        xlabel="change of ISO 2631-1 a_w,z at the seat surface [%] (> 0: worse)",
        ylabel="ARC reduction [%]",
        title="ARC reduction vs ISO a_w,z",
    )
    a_w.axvline(0, color="k", lw=0.6)
    a_d.set(
        xscale="log",
        xlabel="control weight R [1/N²] (presets side by side; dash-dot: chosen R)",
        ylabel="smallest destabilising delay [ms]",
        title="destabilising delay (linear loop; triangles: stable to the scan end)",
    )
    for ax in axes.flat:
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=7)
    ref = budget["reference_road"]
    fig.suptitle(
        f"Control at equal effort: class {ref['road']}, {ref['duration_s']:g} s, "
        f"{ref['speed_m_s']:g} m/s, seed {ref['seed']} (points labelled by R [1/N²]; "
        "stars: R chosen from the budget)"
    )
    fig.tight_layout()
    return fig
