"""``ridecomfort study sweep-r|sweep-preload|sweep-comfort``: the active-seat sweeps of issue 12.

Each point is a run of the study runner (parallel, resumable under ``--out/runs``) and
records the ARC reduction at the end and at 5 s, by direction, peak and r.m.s. force and
power per actuator, every standard's reading passive and active, the observer's
convergence and return difference, bump survival and the delay at which active becomes
worse than passive. Each command writes ``<name>.json`` (rows, failed runs, provenance),
``<name>.csv`` (the table) and ``<name>_pareto.png`` (ARC reduction against peak power and
against the change in ISO a_w,z).

* ``study sweep-r --roads A,B,C,bump --R-values 1e-6,...,1e-2 --out DIR``
* ``study sweep-preload --preloads-n 5,20,50,100 --out DIR`` (backrest preload → q0)
* ``study sweep-comfort --rhos 0,0.1,...,3 --out DIR`` (the comfort-aware design's front
  and the recommended design)

Every sweep takes ``--passenger PRESET|FILE`` (default the default preset; the points are
rebuilt from it in every worker) and records ``passenger_preset`` and ``parameters``.
"""

from __future__ import annotations

import argparse
import csv
import io as _io
import time
from pathlib import Path

from ridecomfort_mj.cli import _common
from ridecomfort_mj.cli.control_options import (
    add_observer_argument as _observer_arg,
)
from ridecomfort_mj.cli.control_options import (
    check_study_arguments as _check,
)
from ridecomfort_mj.cli.control_options import (
    floats as _floats,
)
from ridecomfort_mj.cli.control_options import (
    meta as _meta,
)
from ridecomfort_mj.cli.options import (
    add_executor_options,
    add_passenger_argument,
    add_road_argument,
    add_seed_argument,
    executor_from_args,
    passenger_parameters_from_args,
)
from ridecomfort_mj.errors import ParameterError
from ridecomfort_mj.plotting.core import pyplot


def register_study(sub) -> None:
    F = argparse.ArgumentDefaultsHelpFormatter
    p = sub.add_parser(
        "sweep-r",
        formatter_class=F,
        help="control weight R (1e-6..1e-2) x road (A, B, C, bump): table + Pareto plot",
    )
    add_road_argument(p, "A,B,C,bump", many=True)
    p.add_argument(
        "--R-values",
        default="1e-6,3e-6,1e-5,3e-5,1e-4,3e-4,1e-3,3e-3,1e-2",
        dest="R_values",
        help="comma-separated R [1/N^2]",
    )
    _sweep_common(p)
    p.set_defaults(func=run_sweep_r)

    p = sub.add_parser(
        "sweep-preload",
        formatter_class=F,
        help="backrest minimum preload (changes q0): table + Pareto plot",
    )
    add_road_argument(p, "B")
    p.add_argument("--preloads-n", default="5,20,50,100", help="comma-separated preloads [N]")
    _sweep_common(p)
    p.set_defaults(func=run_sweep_preload)

    p = sub.add_parser(
        "sweep-comfort",
        formatter_class=F,
        help="comfort-aware design: front over the weight rho, recommended design",
    )
    add_road_argument(p, "B")
    p.add_argument(
        "--rhos",
        default="0,0.03,0.1,0.2,0.3,0.5,1,2,3",
        help="comma-separated comfort weights rho [s^4/m^2] on every channel (0 = ARC design)",
    )
    _sweep_common(p)
    p.set_defaults(func=run_sweep_comfort)


def _sweep_common(p) -> None:
    p.add_argument("--duration", type=float, default=10.0, help="simulated time [s] (> 0)")
    p.add_argument("--speed", type=float, default=25.0, help="car speed [m/s]")
    add_seed_argument(p)
    p.add_argument("--out", type=Path, required=True, metavar="DIR", help="output directory")
    _observer_arg(p)
    p.add_argument(
        "--no-crossover",
        action="store_true",
        help="skip the delay-crossover search (several runs per point)",
    )
    add_passenger_argument(p)
    add_executor_options(p, what="sweep points")


def _execution(args):
    """The :class:`~ridecomfort_mj.studies.control.Execution` of the executor options."""
    from ridecomfort_mj.studies import control as S

    return S.Execution(
        out=args.out, **executor_from_args(args), progress=_common.ProgressBar("sweep points")
    )


def _roads(text: str) -> list[str]:
    from ridecomfort_mj import road as road_mod

    return list(road_mod.road_names(text, what="--roads"))


COLUMNS = (
    ("road", "road"),
    ("R", "R [1/N^2]"),
    ("rho", "rho [s^4/m^2]"),
    ("backrest_min_preload_n", "preload [N]"),
    ("arc_reduction_pct", "ARC red. [%]"),
    ("arc_reduction_pct_5s", "ARC red. 5 s [%]"),
    ("arc_reduction_by_direction.axial", "axial [%]"),
    ("arc_reduction_by_direction.shear", "shear [%]"),
    ("arc_reduction_by_direction.rotary", "rotary [%]"),
    ("peak_force_n.hip", "peak F hip [N]"),
    ("peak_force_n.lumbar", "peak F lumbar [N]"),
    ("peak_force_n.thorax", "peak F thorax [N]"),
    ("rms_force_n.hip", "rms F hip [N]"),
    ("rms_force_n.lumbar", "rms F lumbar [N]"),
    ("rms_force_n.thorax", "rms F thorax [N]"),
    ("peak_power_w.hip", "peak P hip [W]"),
    ("peak_power_w.lumbar", "peak P lumbar [W]"),
    ("peak_power_w.thorax", "peak P thorax [W]"),
    ("peak_power_w.total", "peak P total [W]"),
    ("rms_power_w.total", "rms P total [W]"),
    ("iso_a_w_x_passive", "a_w,x pas"),
    ("iso_a_w_x_active", "a_w,x act"),
    ("iso_a_w_z_passive", "a_w,z pas"),
    ("iso_a_w_z_active", "a_w,z act"),
    ("iso_vdv_z_passive", "VDV z pas"),
    ("iso_vdv_z_active", "VDV z act"),
    ("bs6841_vdv_passive", "BS VDV pas"),
    ("bs6841_vdv_active", "BS VDV act"),
    ("vdi2057_k_passive", "VDI87 K pas"),
    ("vdi2057_k_active", "VDI87 K act"),
    ("absorbed_power_w_passive", "abs. P pas [W]"),
    ("absorbed_power_w_active", "abs. P act [W]"),
    ("head_a_w_z_passive", "head a_w,z pas"),
    ("head_a_w_z_active", "head a_w,z act"),
    ("observer_convergence_s", "obs. conv. 2 % [s]"),
    ("observer_convergence_10pct_s", "obs. conv. 10 % [s]"),
    ("return_difference_min", "min sv(I-L)"),
    ("bump_survives", "bump survives"),
    ("delay_crossover_s", "delay crossover [s]"),
    ("delay_diverged_at_s", "diverges at delay [s]"),
    ("diverged", "diverged"),
)


def _get(row: dict, key: str):
    v = row
    for part in key.split("."):
        if not isinstance(v, dict) or part not in v:
            return ""
        v = v[part]
    return v


def table_csv(rows: list[dict]) -> str:
    """The sweep table (one line per point, the columns of :data:`COLUMNS` present)."""
    cols = [(k, h) for k, h in COLUMNS if any(_get(r, k) != "" for r in rows)]
    buf = _io.StringIO()
    w = csv.writer(buf)
    w.writerow([h for _, h in cols])
    for r in rows:
        w.writerow(
            [(f"{v:.6g}") if isinstance(v, float) else v for v in (_get(r, k) for k, _ in cols)]
        )
    return buf.getvalue()


def pareto_front(points: list[tuple[float, float]]) -> list[int]:
    """Indices of the non-dominated points when maximizing the first coordinate and
    minimizing the second."""
    idx = []
    for i, (a, c) in enumerate(points):
        if not any(
            (a2 >= a and c2 <= c) and (a2 > a or c2 < c)
            for j, (a2, c2) in enumerate(points)
            if j != i
        ):
            idx.append(i)
    return idx


def pareto_figure(rows: list[dict], group: str, label: str, title: str):
    """ARC reduction against peak total power and against the change in ISO a_w,z, one
    colour per `group` value, the non-dominated points circled."""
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


def _write(
    args, name: str, res: dict, rd_label: str, group: str, label: str, title: str, passenger
) -> list[dict]:
    from ridecomfort_mj import io

    rows = res["rows"]
    extra = {k: v for k, v in res.items() if k not in ("rows", "failed_runs", "study")}
    io.atomic_write_json(
        args.out / f"{name}.json",
        {
            "rows": rows,
            "failed_runs": res["failed_runs"],
            "study": res.get("study"),
            "road": rd_label,
            "observer": args.observer,
            **extra,
            **_meta(passenger, command=f"study {name}"),
        },
    )
    (args.out / f"{name}.csv").write_text(table_csv(rows))
    if any(not r.get("diverged") for r in rows):
        io.save_figure(pareto_figure(rows, group, label, title), args.out / f"{name}_pareto.png")
    for f in res["failed_runs"]:
        print(f"FAILED: {f}")
    return rows


def _line(r: dict) -> str:
    if r.get("diverged"):
        return (
            "closed loop DIVERGES (min sv(I-L) "
            f"{r.get('return_difference_min', float('nan')):.3f}, "
            f"observer convergence {r.get('observer_convergence_s', float('nan')):.2f} s)"
        )
    ch = r["comfort_change_pct"]
    x = r.get("delay_crossover_s")
    br = r.get("delay_crossover_bracket_s") or [None, None]
    dv = r.get("delay_diverged_at_s")
    return (
        f"ARC {r['arc_reduction_pct']:6.1f} % (5 s {r['arc_reduction_pct_5s']:5.1f} %), "
        f"peak P {r['peak_power_w']['total']:.3g} W, "
        f"peak F {max(r['peak_force_n'].values()):.3g} N, "
        f"a_w,z {ch['iso_a_w_z']:+.1f} %, VDV {ch['bs6841_vdv']:+.1f} %, abs. P "
        f"{ch['absorbed_power_w']:+.1f} %, head {ch['head_a_w_z']:+.1f} %, bump "
        f"{'ok' if r.get('bump_survives') else 'DIVERGES'}"
        + (
            f", delay crossover {1e3 * x:.0f} ms"
            if isinstance(x, float)
            else f", better up to {1e3 * br[0]:.0f} ms, diverges at {1e3 * dv:.0f} ms"
            if dv is not None and br[0] is not None
            else ""
        )
    )


def _ride_for(args, road: str, prog):
    from ridecomfort_mj.studies import control as S

    prog.stage(f"car run over {road}")
    return S.ride(road, args.duration, speed=args.speed, seed=args.seed)


def run_sweep_r(args) -> int:
    from ridecomfort_mj.studies import control as S

    roads = _roads(args.roads)
    args.road = roads[0]
    _check(args)
    pp = passenger_parameters_from_args(args)
    Rs = _floats(args.R_values, "--R-values")
    if any(not r > 0 for r in Rs):
        raise ParameterError("--R-values must be > 0 [1/N^2]")
    t0 = time.perf_counter()
    prog = _common.ProgressBar("study sweep-r", total=1 + len(roads) * len(Rs))
    rd = _ride_for(args, roads[0], prog)
    res = S.r_sweep(
        rd,
        Rs,
        roads=roads,
        passenger=pp,
        observer=args.observer,
        crossover=not args.no_crossover,
        progress=prog,
        execution=_execution(args),
    )
    prog.close()
    rows = _write(args, "sweep_r", res, ",".join(roads), "road", "R", "R sweep", pp)
    for r in rows:
        print(f"road {r['road']:>6s} R {r['R']:7.0e}: {_line(r)}")
    print(
        f"wrote {args.out}/sweep_r.json, sweep_r.csv, sweep_r_pareto.png in "
        f"{time.perf_counter() - t0:.0f} s"
    )
    return 0


def _one_road_sweep(args, command: str, sweep, values):
    """The car's ride over ``--road``, then ``sweep(ride, values, ...)`` (a sweep of
    :mod:`ridecomfort_mj.studies.control`) on the executor options: (passenger, ride,
    result, start time)."""
    t0 = time.perf_counter()
    pp = passenger_parameters_from_args(args)
    prog = _common.ProgressBar(f"study {command}", total=1 + len(values))
    rd = _ride_for(args, args.road, prog)
    res = sweep(
        rd,
        values,
        passenger=pp,
        observer=args.observer,
        crossover=not args.no_crossover,
        progress=prog,
        execution=_execution(args),
    )
    prog.close()
    return pp, rd, res, t0


def run_sweep_preload(args) -> int:
    from ridecomfort_mj.studies import control as S

    _check(args)
    passenger_parameters_from_args(args)  # a bad passenger fails before the values
    pre = _floats(args.preloads_n, "--preloads-n")
    if any(not v > 0 for v in pre):
        raise ParameterError("--preloads-n must be > 0 N")
    pp, rd, res, t0 = _one_road_sweep(args, "sweep-preload", S.preload_sweep, pre)
    rows = _write(
        args,
        "sweep_preload",
        res,
        rd.road,
        "observer",
        "backrest_min_preload_n",
        f"backrest preload sweep, {rd.road}",
        pp,
    )
    for r in rows:
        q = r.get("q0", {}).get("L4L5_rotary")
        print(
            f"preload {r['backrest_min_preload_n']:6.1f} N (q0 L4L5_rotary "
            f"{q if q is None else f'{q:.4f}'} rad): {_line(r)}"
        )
    print(
        f"wrote {args.out}/sweep_preload.json, .csv, _pareto.png in "
        f"{time.perf_counter() - t0:.0f} s"
    )
    return 0


def run_sweep_comfort(args) -> int:
    from ridecomfort_mj.studies import control as S

    _check(args)
    passenger_parameters_from_args(args)  # a bad passenger fails before the values
    rhos = _floats(args.rhos, "--rhos")
    if any(not v >= 0 for v in rhos):
        raise ParameterError("--rhos must be >= 0 s^4/m^2")
    pp, rd, res, t0 = _one_road_sweep(args, "sweep-comfort", S.comfort_sweep, rhos)
    rec = S.recommend(res["rows"])
    res["recommended"] = (
        None
        if rec is None
        else {
            "rho": rec["rho"],
            "comfort_weights": rec.get("comfort_weights"),
            "arc_reduction_pct": rec["arc_reduction_pct"],
            "comfort_change_pct": rec["comfort_change_pct"],
        }
    )
    res["recommendation_rule"] = (
        "largest ARC reduction among the designs that lower ARC, raise "
        "none of " + ", ".join(S.COMFORT_GUARD) + " and survive the bump"
    )
    rows = _write(
        args,
        "sweep_comfort",
        res,
        rd.road,
        "observer",
        "rho",
        f"comfort-aware design, {rd.road}",
        pp,
    )
    for r in rows:
        print(f"rho {r['rho']:6g} s^4/m^2: {_line(r)}")
    if rec is None:
        print(
            "no design lowers ARC without raising a_w, VDV, absorbed power or the head's a_w,z "
            "(and survives the bump)"
        )
    else:
        print(
            f"recommended: rho = {rec['rho']:g} s^4/m^2 (ARC {rec['arc_reduction_pct']:.1f} %, no "
            "standard's reading rises, bump survives)"
        )
    print(
        f"wrote {args.out}/sweep_comfort.json, .csv, _pareto.png in "
        f"{time.perf_counter() - t0:.0f} s"
    )
    return 0
