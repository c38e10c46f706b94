"""The main demo: the ride scene, passive and with the active seat, rated every way.

The car (Chapter 3) drives over a smooth ISO 8608 road with the passenger (Chapter 2) in
the rear-right seat, in one two-way coupled MuJoCo model; once with the passive seat and
once with the observer-based LQR of Chapter 5 driving F_cH, F_cL, F_cT from the three
seat-compliance sensors. The seat-surface accelerations are rated by ISO 2631-1, BS 6841,
VDI 2057 and absorbed power (Chapter 4), the spine by ARC (Eq. 84).
"""

from __future__ import annotations

import time
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np

from ridecomfort_mj import control, passenger, scene, vehicle
from ridecomfort_mj import road as road_mod
from ridecomfort_mj.errors import ParameterError
from ridecomfort_mj.metrics import arc, iso2631, measured, weighting
from ridecomfort_mj.passenger.parameters import DEFAULT_PRESET
from ridecomfort_mj.plotting.core import pyplot
from ridecomfort_mj.progress import ProgressCallback
from ridecomfort_mj.progress import check as check_progress
from ridecomfort_mj.render import Strip, StripPanel
from ridecomfort_mj.scene import SceneRun


@dataclass(frozen=True)
class DemoConfig:
    """The embedded default scenario (issue 6): 10 s at 25 m/s over ISO 8608 class A."""

    road: str = "A"
    speed: float = 25.0  # m/s
    duration: float = 10.0  # s
    seed: int = 0
    seat: str = "rr"
    t_start: float = 1.0  # s: metrics and ARC skip the start transient (assumed)
    passenger: str = DEFAULT_PRESET  # passenger preset (docs/passenger.md, "Presets")

    def __post_init__(self):
        if not (np.isfinite(self.speed) and self.speed > 0):
            raise ParameterError(f"speed must be > 0 m/s, got {self.speed}")
        if not (np.isfinite(self.duration) and self.duration > self.t_start + 1.0):
            raise ParameterError(
                f"duration must exceed t_start + 1 s = {self.t_start + 1:.1f} s, "
                f"got {self.duration}"
            )


@dataclass
class DemoResult:
    """Runs, scene, road and summary of one demo."""

    config: DemoConfig
    scene: scene.Scene
    road: road_mod.RoadProfile
    road_spec: dict
    passive: SceneRun
    active: SceneRun
    loop: control.SceneLoop
    summary: dict = field(default_factory=dict)
    timings: dict = field(default_factory=dict)


def seat_surface_channels(run: scene.SceneRun, seat: str) -> dict[str, np.ndarray]:
    """ISO 2631-1 seat-surface accelerations [m/s²] in the ISO basicentric axes of the
    seated person: x forward (= passenger −x), y left, z up. x and z are the hip-cushion
    mass (the seat surface under the buttocks); y, which the sagittal passenger model does
    not have, is the seat track's lateral acceleration (chassis y, assumed)."""
    p = run.passenger
    return {
        "ax": -p["acc_cushion_x"],
        "ay": run.car.seat_track_acc[seat][:, 1],
        "az": p["acc_cushion_z"],
    }


def comfort_metrics(run: scene.SceneRun, seat: str, t_start: float) -> dict:
    """ISO 2631-1, BS 6841, VDI 2057 and absorbed power at the seat surface over t >= t_start."""
    sel = run.t >= t_start
    ch = {k: v[sel] for k, v in seat_surface_channels(run, seat).items()}
    m = measured.evaluate(run.t[sel], ch).metrics
    return {
        "a_w_rms": {ax[1]: m["per_axis"][ax]["a_w_rms"] for ax in ("ax", "ay", "az")},
        "a_v_comfort": m["a_v_comfort"],
        "comfort_reaction": m["comfort_reaction"],
        "bs6841_vdv": m["bs6841_vdv"],
        "vdi2057_k": m["vdi2057_k"],
        "vdi2057_interpretation": m.get("vdi2057_interpretation"),
        "absorbed_power_w": m["absorbed_power_w"],
    }


def arc_of(run: scene.SceneRun, q0: dict, t_start: float) -> tuple[np.ndarray, np.ndarray, float]:
    """(time [s], running ARC [s], total ARC [s]) of a scene run over t >= t_start (Eq. 84)."""
    sel = run.t >= t_start
    q = {k: v[sel] for k, v in run.passenger.items()}
    t_end, a = arc.arc_running(run.t[sel], q, q0)
    return t_end, a, float(a[-1])


#: The stages of :func:`run`, in order (the ``what`` of its progress calls).
STAGE_SCENE = "passenger equilibrium and the ride scene"
STAGE_DESIGN = "controller design (LQR + Kalman)"
STAGE_PASSIVE = "passive ride"
STAGE_ACTIVE = "active-seat ride (observer-based LQR in the loop)"
STAGES = (STAGE_SCENE, STAGE_DESIGN, STAGE_PASSIVE, STAGE_ACTIVE)


def _ride_progress(progress: ProgressCallback | None, stage: str, ride_ms: int, first: int):
    """The car's ``progress(step, n, "car steps")`` of one ride as milliseconds simulated
    of the two rides: ``progress(first + ride_ms step / n, 2 ride_ms, stage)``."""
    if progress is None:
        return None

    def report(done: int, total: int, what: str) -> None:
        part = ride_ms if total <= 0 else (ride_ms * min(done, total)) // total
        progress(first + part, 2 * ride_ms, stage)

    return report


def run(
    cfg: DemoConfig = DemoConfig(),
    progress: ProgressCallback | None = None,
    *,
    vehicle_params: vehicle.VehicleParameters | None = None,
    passenger_params: passenger.PassengerParameters | None = None,
) -> DemoResult:
    """Run the demo scenario. `vehicle_params` / `passenger_params` (default Table 13 /
    Tables 1-12) come from the ``--vehicle`` / ``--seat-params`` files.

    ``progress(done, total, stage)`` (:mod:`ridecomfort_mj.progress`) counts milliseconds
    simulated of the two rides: ``total`` = 2 x ``cfg.duration`` in ms; ``what`` is the
    stage (:data:`STAGES`). The scene and design stages are reported as they start (done
    0); the passive ride moves done from 0 to total / 2 and the active ride on to total,
    both every :data:`~ridecomfort_mj.progress.STEP_INTERVAL` car steps; the last call is
    ``(total, total, STAGE_ACTIVE)``. It changes no number."""
    progress = check_progress(progress)
    ride_ms = max(1, round(1e3 * cfg.duration))

    def say(stage: str) -> None:
        if progress is not None:
            progress(0, 2 * ride_ms, stage)

    timings = {}
    t0 = time.perf_counter()
    say(STAGE_SCENE)
    pm = passenger.load(cfg.passenger if passenger_params is None else passenger_params)
    length = vehicle.required_road_length(cfg.speed, cfg.duration, vehicle_params)
    road_spec = {"spec": cfg.road, "length": length, "seed": cfg.seed}
    rd = road_mod.make(cfg.road, length, seed=cfg.seed)
    sc = scene.build_scene(pm, vparams=vehicle_params, seat=cfg.seat, road=rd)
    timings["build_s"] = time.perf_counter() - t0
    say(STAGE_DESIGN)
    t1 = time.perf_counter()
    lqg = control.design(pm)
    timings["design_s"] = time.perf_counter() - t1
    t1 = time.perf_counter()
    passive, _ = control.run_scene_closed_loop(
        sc,
        rd,
        None,
        speed=cfg.speed,
        duration=cfg.duration,
        progress=_ride_progress(progress, STAGE_PASSIVE, ride_ms, 0),
    )
    timings["passive_run_s"] = time.perf_counter() - t1
    t1 = time.perf_counter()
    active, loop = control.run_scene_closed_loop(
        sc,
        rd,
        lqg,
        speed=cfg.speed,
        duration=cfg.duration,
        progress=_ride_progress(progress, STAGE_ACTIVE, ride_ms, ride_ms),
    )
    timings["active_run_s"] = time.perf_counter() - t1
    if progress is not None:
        progress(2 * ride_ms, 2 * ride_ms, STAGE_ACTIVE)
    res = DemoResult(cfg, sc, rd, road_spec, passive, active, loop, timings=timings)
    res.summary = summarize(res)
    return res


def summarize(res: DemoResult) -> dict:
    """The demo's summary dict (metrics passive/active, ARC and its reduction, actuator peaks)."""
    cfg, pm = res.config, res.scene.pm
    out: dict[str, Any] = {"config": asdict(cfg)}
    arcs = {}
    for name, r in (("passive", res.passive), ("active", res.active)):
        out[name] = comfort_metrics(r, cfg.seat, cfg.t_start)
        arcs[name] = arc_of(r, pm.q0, cfg.t_start)[2]
        out[name]["arc"] = arcs[name]
    out["arc_passive"], out["arc_active"] = arcs["passive"], arcs["active"]
    out["arc_reduction_pct"] = 100.0 * (1.0 - arcs["active"] / arcs["passive"])
    for name, r in (("passive", res.passive), ("active", res.active)):
        sel = r.t >= cfg.t_start
        head = weighting.apply_weighting(
            r.passenger["acc_head_z"][sel], 1.0 / float(r.t[1] - r.t[0]), "Wk"
        )
        out[name]["head_a_w_z"] = iso2631.weighted_rms(head)
    out["observer"], out["design"] = res.loop.observer, res.loop.cost
    out["comfort_change_pct"] = {
        label: 100.0 * (get(out["active"]) - get(out["passive"])) / get(out["passive"])
        for label, get in READINGS.items()
    }
    out["tradeoff"] = tradeoff_line(out)
    cl = control.scene_run_as_closed_loop(res.active, res.loop, pm.q0)
    labels = control.ACTUATOR_LABELS
    out["peak_force_n"] = dict(zip(labels, np.abs(cl.force).max(0).tolist()))
    out["rms_force_n"] = dict(zip(labels, np.sqrt(np.mean(cl.force**2, 0)).tolist()))
    out["peak_power_w"] = dict(zip(labels, np.abs(cl.power).max(0).tolist()))
    out["cg_heave_acc_rms"] = float(
        np.sqrt(np.mean(res.passive.car.cg_heave_acc[res.passive.t >= cfg.t_start] ** 2))
    )
    out["units"] = {
        "a_w_rms": "m/s^2 (ISO 2631-1 weighted, seat surface, x fwd y left z up)",
        "a_v_comfort": "m/s^2",
        "bs6841_vdv": "m/s^1.75",
        "vdi2057_k": "-",
        "absorbed_power_w": "W",
        "arc": "s (Eq. 84)",
        "force": "N",
        "power": "W",
    }
    return out


READINGS = {
    "iso_a_w_x": lambda m: m["a_w_rms"]["x"],
    "iso_a_w_y": lambda m: m["a_w_rms"]["y"],
    "iso_a_w_z": lambda m: m["a_w_rms"]["z"],
    "iso_a_v": lambda m: m["a_v_comfort"],
    "bs6841_vdv": lambda m: m["bs6841_vdv"],
    "vdi2057_k": lambda m: m["vdi2057_k"],
    "absorbed_power_w": lambda m: m["absorbed_power_w"],
    "head_a_w_z": lambda m: m["head_a_w_z"],
}
"""Every standard's reading of the demo (summary ``comfort_change_pct`` keys): seat surface
ISO 2631-1 a_w per axis and a_v, BS 6841 VDV, VDI 2057:1987 K, absorbed power, and the head's
Wk-weighted vertical r.m.s."""

#: How the printed summary names each reading of :data:`READINGS`.
READING_LABELS = {
    "iso_a_w_x": "ISO 2631-1 a_w,x",
    "iso_a_w_y": "ISO 2631-1 a_w,y",
    "iso_a_w_z": "ISO 2631-1 a_w,z",
    "iso_a_v": "ISO 2631-1 a_v",
    "bs6841_vdv": "BS 6841 VDV",
    "vdi2057_k": "VDI 2057:1987 K",
    "absorbed_power_w": "absorbed power",
    "head_a_w_z": "head a_w,z",
}


def tradeoff_line(s: dict) -> str:
    """One sentence: the ARC change next to every standard's change (positive = worse)."""
    ch = {READING_LABELS.get(k, k): v for k, v in s["comfort_change_pct"].items()}
    worse = [k for k, v in ch.items() if v > 0]
    return (
        f"Trade-off: the active seat changes ARC by {-s['arc_reduction_pct']:+.1f} % and "
        + ", ".join(f"{k} by {v:+.1f} %" for k, v in ch.items())
        + (
            f"; it makes {len(worse)} of {len(ch)} readings worse ({', '.join(worse)})."
            if worse
            else "; no standard's reading gets worse."
        )
    )


def format_table(s: dict) -> str:
    """The printed summary: first the trade-off, then every reading passive vs active."""
    rows = [
        ("ISO 2631-1 a_w,x [m/s²]", s["passive"]["a_w_rms"]["x"], s["active"]["a_w_rms"]["x"]),
        ("ISO 2631-1 a_w,y [m/s²]", s["passive"]["a_w_rms"]["y"], s["active"]["a_w_rms"]["y"]),
        ("ISO 2631-1 a_w,z [m/s²]", s["passive"]["a_w_rms"]["z"], s["active"]["a_w_rms"]["z"]),
        (
            "vibration total value a_v [m/s²]",
            s["passive"]["a_v_comfort"],
            s["active"]["a_v_comfort"],
        ),
        ("BS 6841 VDV [m/s^1.75]", s["passive"]["bs6841_vdv"], s["active"]["bs6841_vdv"]),
        ("VDI 2057:1987 K [-]", s["passive"]["vdi2057_k"], s["active"]["vdi2057_k"]),
        ("absorbed power [W]", s["passive"]["absorbed_power_w"], s["active"]["absorbed_power_w"]),
        ("head a_w,z (Wk) [m/s²]", s["passive"]["head_a_w_z"], s["active"]["head_a_w_z"]),
        ("ARC (Eq. 84) [s]", s["arc_passive"], s["arc_active"]),
    ]
    lines = [
        tradeoff_line(s),
        "",
        f"{'metric':36s} {'passive':>10s} {'active':>10s} {'change':>8s}",
        "-" * 67,
    ]
    lines += [f"{a:36s} {b:10.4g} {c:10.4g} {100 * (c - b) / b:+7.1f}%" for a, b, c in rows]
    lines.append(
        f"{'comfort reaction (ISO 2631-1)':36s} {'/'.join(s['passive']['comfort_reaction'])}"
        f"  |  {'/'.join(s['active']['comfort_reaction'])}"
    )
    lines.append(f"ARC reduction by the active seat: {s['arc_reduction_pct']:.1f} %")
    pf, pp = s["peak_force_n"], s["peak_power_w"]
    lines.append("peak actuator force [N]: " + ", ".join(f"{k} {v:.1f}" for k, v in pf.items()))
    lines.append("peak actuator power [W]: " + ", ".join(f"{k} {v:.3f}" for k, v in pp.items()))
    return "\n".join(lines)


# ---------------------------------------------------------------------------- figures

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


def figures(res: DemoResult) -> dict:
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
    """
    plt = pyplot()
    cfg, pm = res.config, res.scene.pm
    figs = {}
    t = res.passive.t
    runs = (("passive", res.passive), ("active", res.active))
    fig, axes = plt.subplots(3, 2, figsize=(12, 7.5), sharex=True, sharey="row")
    for row, (k, lab) in enumerate((("ax", "x (forward)"), ("ay", "y (left)"), ("az", "z (up)"))):
        for col, (name, r) in enumerate(runs):
            ax = axes[row, col]
            ax.plot(t, seat_surface_channels(r, cfg.seat)[k], lw=0.6, color=f"C{col}")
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
    for name, r in runs:
        te, a, tot = arc_of(r, pm.q0, cfg.t_start)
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

    cl = control.scene_run_as_closed_loop(res.active, res.loop, pm.q0)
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


def strip_deflection(res: DemoResult) -> str:
    """The ARC term (Eq. 84) whose dynamic r.m.s. about q0 differs most, relatively,
    between the passive and the active run over t >= t_start: the disc deflection the
    video strip shows."""
    sel = res.passive.t >= res.config.t_start
    q0 = res.scene.pm.q0

    def rms(r, k):
        return float(np.sqrt(np.mean((r.passenger[k][sel] - q0[k]) ** 2)))

    return max(
        arc.ARC_TERMS_6,
        key=lambda k: (
            abs(rms(res.active, k) - rms(res.passive, k)) / max(rms(res.passive, k), 1e-300)
        ),
    )


def video_strip(res: DemoResult, *, height: int = 180) -> Strip:
    """The strip under the passenger video: the running ARC (Eq. 84) of both runs from
    t_start (0 before it) and the disc deflection of :func:`strip_deflection` about its
    static value, passive and active, over the whole run; a cursor marks the video time."""
    cfg, q0 = res.config, res.scene.pm.q0
    t = res.passive.t
    arcs = {}
    for name, r in (("passive", res.passive), ("active", res.active)):
        te, a, _ = arc_of(r, q0, cfg.t_start)
        arcs[name] = np.interp(t, te, a, left=0.0)
    term = strip_deflection(res)
    unit, scale = ("mrad", 1e3) if term.endswith("rotary") else ("mm", 1e3)
    return Strip(
        [
            StripPanel(
                title=f"running ARC (Eq. 84) from t = {cfg.t_start:g} s",
                ylabel="ARC(t) [s]",
                xlabel="t [s]",
                x=t,
                series=arcs,
            ),
            StripPanel(
                title=deflection_title(term) + " (about q0)",
                ylabel=f"q − q0 [{unit}]",
                xlabel="t [s]",
                x=t,
                series={
                    name: scale * (r.passenger[term] - q0[term])
                    for name, r in (("passive", res.passive), ("active", res.active))
                },
            ),
        ],
        height=height,
    )
