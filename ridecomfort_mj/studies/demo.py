"""The main demo: the ride scene, passive and with the active seat, rated every way.

The car (Chapter 3) drives over a smooth ISO 8608 road with the passenger (Chapter 2) in
the rear-right seat, in one two-way coupled MuJoCo model; once with the passive seat and
once with the observer-based LQR of Chapter 5 driving F_cH, F_cL, F_cT from the three
seat-compliance sensors. The seat-surface accelerations are rated by ISO 2631-1, BS 6841,
VDI 2057 and absorbed power (Chapter 4), the spine by ARC (Eq. 84).
"""

from __future__ import annotations

import json
import shutil
import tempfile
import time
import weakref
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path
from types import SimpleNamespace
from typing import Any, ClassVar

import numpy as np

from ridecomfort_mj import control, passenger, render, report, scene, vehicle
from ridecomfort_mj import road as road_mod
from ridecomfort_mj.errors import ParameterError
from ridecomfort_mj.io import atomic_write_bytes, save_figure, versions
from ridecomfort_mj.io.atomic import json_default
from ridecomfort_mj.metrics import arc, iso2631, measured, weighting
from ridecomfort_mj.parameter_files import (
    ParameterChoice,
    copy_parameter_files,
    parameter_record,
)
from ridecomfort_mj.passenger.parameters import DEFAULT_PRESET, Seat
from ridecomfort_mj.plotting import demo as demo_plots
from ridecomfort_mj.plotting.demo import deflection_title
from ridecomfort_mj.progress import ProgressCallback
from ridecomfort_mj.progress import check as check_progress
from ridecomfort_mj.render import Strip, StripPanel
from ridecomfort_mj.results import Result, side, value
from ridecomfort_mj.scene import SceneRun
from ridecomfort_mj.settings import check as check_settings
from ridecomfort_mj.settings import setting
from ridecomfort_mj.studies.simulate import seat_surface_channels


@dataclass(frozen=True)
class DemoConfig:
    """The embedded default scenario (issue 6): 10 s at 25 m/s over ISO 8608 class A.

    ``road``, ``speed``, ``duration`` and ``seed`` are the ``demo`` options of their names
    (their docs: their settings).

    Attributes
    ----------
    seat : {"fl", "fr", "rl", "rr"}
        The passenger's seat track.
    t_start : float
        Ratings and ARC over t >= t_start [s] (skips the start transient; assumed 1 s).
    passenger : str
        Passenger preset (docs/passenger.md, "Presets").

    Raises
    ------
    ParameterError
        A road that is no ISO 8608 class, a speed not > 0, a duration not > t_start + 1 s.

    Examples
    --------
    >>> DemoConfig(road="c").road
    'C'
    >>> DemoConfig(duration=1.5)
    Traceback (most recent call last):
    ...
    ridecomfort_mj.errors.ParameterError: duration must exceed t_start + 1 s = 2.0 s, got 1.5
    """

    road: str = setting("A", metavar="A..H", doc="ISO 8608 class A-H")
    speed: float = setting(25.0, unit="m/s", lo=0.0, lo_open=True, doc="speed")
    duration: float = setting(10.0, unit="s", lo=0.0, lo_open=True, doc="simulated time (> 2)")
    seed: int = setting(0, lo=0, old="--road-seed", doc="road seed")
    seat: str = "rr"
    t_start: float = 1.0  # s: metrics and ARC skip the start transient (assumed)
    passenger: str = DEFAULT_PRESET  # passenger preset (docs/passenger.md, "Presets")

    def __post_init__(self):
        road = road_mod.road_name(self.road, road_mod.ISO8608_CLASSES, what="road")
        object.__setattr__(self, "road", road)
        check_settings(self)
        if not self.duration > self.t_start + 1.0:
            raise ParameterError(
                f"duration must exceed t_start + 1 s = {self.t_start + 1:.1f} s, "
                f"got {self.duration}"
            )


@dataclass
class DemoRuns:
    """Runs, scene, road and summary dict of one demo (what :func:`run` returns).

    Attributes
    ----------
    config : DemoConfig
        The scenario.
    scene : Scene
        The car + passenger model.
    road : RoadProfile
        The road driven.
    road_spec : dict
        The arguments that rebuild the road.
    passive, active : SceneRun
        The runs with the passive and the active seat.
    loop : SceneLoop
        The active seat's controller (design, observer).
    summary : dict
        :func:`summarize` of the runs.
    timings : dict
        Wall time of each stage [s].
    """

    config: DemoConfig
    scene: scene.Scene
    road: road_mod.RoadProfile
    road_spec: dict
    passive: SceneRun
    active: SceneRun
    loop: control.SceneLoop
    summary: dict = field(default_factory=dict)
    timings: dict = field(default_factory=dict)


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
) -> DemoRuns:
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
    res = DemoRuns(cfg, sc, rd, road_spec, passive, active, loop, timings=timings)
    res.summary = summarize(res)
    return res


def summarize(res: DemoRuns) -> dict:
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
    """One sentence: the ARC change next to every standard's change (positive = worse).

    Parameters
    ----------
    s : dict
        A summary with ``arc_reduction_pct`` [%] and ``comfort_change_pct`` [%].

    Returns
    -------
    str
        The sentence; the ARC change is minus the reduction.

    Examples
    --------
    >>> print(tradeoff_line({"arc_reduction_pct": 40.0,
    ...                      "comfort_change_pct": {"iso_a_w_z": 5.0, "bs6841_vdv": -2.0}}))
    Trade-off: the active seat changes ARC by -40.0 % and ISO 2631-1 a_w,z by +5.0 %,
    BS 6841 VDV by -2.0 %; it makes 1 of 2 readings worse (ISO 2631-1 a_w,z).
    """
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


def figures(res: DemoRuns) -> dict:
    """name -> matplotlib figure of the demo's runs (:func:`ridecomfort_mj.plotting.demo.figures`:
    seat accelerations, ARC growth, disc deflections, actuator forces)."""
    runs = (("passive", res.passive), ("active", res.active))
    cfg, q0 = res.config, res.scene.pm.q0
    return demo_plots.figures(
        res,
        channels={name: seat_surface_channels(r, cfg.seat) for name, r in runs},
        arcs={name: arc_of(r, q0, cfg.t_start) for name, r in runs},
        closed_loop=control.scene_run_as_closed_loop(res.active, res.loop, q0),
    )


def strip_deflection(res: DemoRuns) -> str:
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


def video_strip(res: DemoRuns, *, height: int = 180) -> Strip:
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


# ------------------------------------------------------------------ the demo as one study

#: The parts of the demo after :data:`STAGES`: the videos (rendered by :func:`study`) and
#: the outputs (metrics, figures, runs and reports, written by ``DemoResult.write_files``).
STAGE_PASSENGER_VIDEO = "video: passenger passive | active"
STAGE_CAR_VIDEO = "video: the car"
STAGE_OUTPUTS = "metrics, plots, report"

# The cost of each part of the demo in wall seconds (per simulated second, per frame): the
# weights of its progress bar, so that its ETA counts work rather than parts. MEASURED once
# (never asserted) with the defaults (class A, 25 m/s, 10 s, 480x640 px panels, 30 fps: 300
# frames a video, car subframes 1) on the project's shared 2-core machine (load ~3),
# run's timings and render_runs timed around each call: build 0.30 s, design 0.90 s,
# passive ride 1.25 s, active ride 1.63 s, metrics/figures/runs 3.74 s, passenger video
# 63.0 s, car video 32.6 s. The videos are ~95 % of the demo.
COST_SCENE_S = 0.30  # passenger equilibrium and the ride scene
COST_DESIGN_S = 0.90  # LQR + Kalman design
COST_PASSIVE_PER_S = 0.125  # passive ride, per simulated second
COST_ACTIVE_PER_S = 0.163  # active ride (controller in Python per step), per simulated s
COST_OUTPUTS_S = 3.7  # metrics, figures and the saved runs
COST_PASSENGER_FRAME_S = 0.21  # passenger video (3 panels + strip), per frame
COST_CAR_FRAME_S = 0.109  # car video (2W x 9W/8 + road strip), per frame


def progress_parts(duration: float, fps: float, *, videos: bool) -> list[tuple[str, float]]:
    """The demo's parts in order and their expected costs [s] (a progress bar's weights).

    Parameters
    ----------
    duration : float
        Simulated time of each ride [s].
    fps : float
        Video frame rate [1/s].
    videos : bool
        Whether the two videos are rendered.

    Returns
    -------
    list of (str, float)
        Part name and expected wall time [s] (assumed, from typical runs).

    Examples
    --------
    >>> [name for name, _ in progress_parts(10.0, 30.0, videos=False)][-1]
    'metrics, plots, report'
    """
    frames = duration * fps
    parts = [
        (STAGE_SCENE, COST_SCENE_S),
        (STAGE_DESIGN, COST_DESIGN_S),
        (STAGE_PASSIVE, COST_PASSIVE_PER_S * duration),
        (STAGE_ACTIVE, COST_ACTIVE_PER_S * duration),
    ]
    if videos:
        parts += [
            (STAGE_PASSENGER_VIDEO, COST_PASSENGER_FRAME_S * frames),
            (STAGE_CAR_VIDEO, COST_CAR_FRAME_S * frames),
        ]
    return [*parts, (STAGE_OUTPUTS, COST_OUTPUTS_S)]


def video_size(text: str) -> tuple[int, int]:
    """(W, H) [px] of a ``WxH`` text (``--video-size``), each at least 16 px.

    Examples
    --------
    >>> video_size("160x120")
    (160, 120)
    """
    try:
        w, h = (int(v) for v in str(text).lower().split("x"))
    except ValueError:
        raise ParameterError(f"--video-size must look like 480x360, got {text!r}") from None
    if w < 16 or h < 16:
        raise ParameterError(f"--video-size must be at least 16x16 px, got {text!r}")
    return w, h


@dataclass(frozen=True)
class VideoOptions:
    """The demo's videos (each field the ``demo`` option of its name; its doc: its setting),
    checked by :func:`ridecomfort_mj.render.render_runs`; the car video is 2W x 9W/8.

    Attributes
    ----------
    size : tuple of (int, int)
        Passenger panel width and height [px] (or its ``WxH`` text, :func:`video_size`).
    fps : float
        Frame rate [1/s].
    videos : bool
        Render them (False: :func:`study` makes none).

    Examples
    --------
    >>> VideoOptions(size="160x120").size
    (160, 120)
    """

    size: tuple[int, int] = setting(
        (480, 640),
        flag="--video-size",
        kind=str,
        metavar="WxH",
        show_default=False,
        doc="passenger panel size WxH [px] (portrait: the seated passenger is tall; default "
        "480x640); the car video is 2W x 9W/8",
    )
    fps: float = setting(30.0, lo=0.0, lo_open=True, doc="video frame rate")
    videos: bool = setting(True, flag="--no-video", doc="skip the videos")

    def __post_init__(self):
        if isinstance(self.size, str):
            object.__setattr__(self, "size", video_size(self.size))


def _even(n: int) -> int:
    return n + (n % 2)


@dataclass(frozen=True, eq=False)
class DemoRide(Result):
    """The ratings of one ride (passive or active) at the seat surface over t >= t_start.

    Written under ``"passive"`` and ``"active"`` in ``summary.json``, each field under its
    own name.

    Attributes
    ----------
    a_w_rms : dict of str to float
        ISO 2631-1 frequency-weighted r.m.s. per axis ``x`` (forward), ``y`` (left),
        ``z`` (up) [m/s^2] (Wd, Wd, Wk).
    a_v_comfort : float
        ISO 2631-1 vibration total value for comfort [m/s^2].
    comfort_reaction : list of str
        ISO 2631-1 Annex C reactions for ``a_v_comfort`` (spec Table 14).
    bs6841_vdv : float
        BS 6841 vibration dose value [m/s^1.75].
    vdi2057_k : float
        VDI 2057:1987 K [-].
    vdi2057_interpretation : str or None
        Spec Table 15's words for ``vdi2057_k``.
    absorbed_power_w : float
        Absorbed power [W].
    arc : float
        The ARC of the passenger, Eq. 84 [s].
    head_a_w_z : float
        Head vertical acceleration, Wk-weighted r.m.s. [m/s^2].
    """

    a_w_rms: dict[str, float] = value(unit="m/s^2", doc="ISO 2631-1 weighted, x fwd y left z up")
    a_v_comfort: float = value(unit="m/s^2", doc="ISO 2631-1 vibration total value")
    comfort_reaction: list[str] = value(doc="ISO 2631-1 Annex C")
    bs6841_vdv: float = value(unit="m/s^1.75")
    vdi2057_k: float = value(unit="1")
    vdi2057_interpretation: str | None = value()
    absorbed_power_w: float = value(unit="W")
    arc: float = value(unit="s", doc="Eq. 84")
    head_a_w_z: float = value(unit="m/s^2", doc="head, Wk-weighted vertical r.m.s.")


@dataclass(frozen=True, eq=False)
class DemoResult(Result):
    """``summary.json`` of the demo (its keys as always), with the runs that made it.

    The runs travel with the result (``runs``, never written to JSON): what
    :meth:`write_files` needs. A result read back with :meth:`from_json` has the numbers
    only.

    Every field is written under its own name in ``summary.json`` except ``unit_notes``
    (key ``"units"``); ``video_note`` only when the videos were skipped.

    Attributes
    ----------
    config : DemoConfig
        The scenario (road, speed [m/s], duration [s], seed, seat, t_start [s], passenger).
    passive, active : DemoRide
        The ratings of the passive and the active (LQG) seat.
    arc_passive, arc_active : float
        The passenger's ARC, Eq. 84, over t >= t_start [s].
    arc_reduction_pct : float
        100 (1 - ARC active / ARC passive) [%]; positive = the active seat is better.
    observer : Any
        The Kalman observer's record (the scene loop's ``observer``).
    design : Any
        The LQR design's cost record (the scene loop's ``cost``).
    comfort_change_pct : dict of str to float
        Per reading of :data:`READINGS`, 100 (active - passive) / passive [%]; negative =
        the active seat is better.
    tradeoff : str
        One sentence: the ARC change next to every reading's change (positive = worse).
    peak_force_n, rms_force_n : dict of str to float
        Peak and r.m.s. force of each actuator ``hip``, ``lumbar``, ``thorax`` [N].
    peak_power_w : dict of str to float
        Peak mechanical power of each actuator [W].
    cg_heave_acc_rms : float
        R.m.s. heave acceleration of the sprung mass's centre of gravity, passive run,
        t >= t_start [m/s^2].
    unit_notes : dict of str to str
        What each unit means (JSON key ``"units"``).
    videos : dict
        Per video (``passenger``, ``car``): its file, frames, size [px] and rendering
        options (empty without videos).
    video_note : str or None
        Why the videos were skipped (None: not skipped).
    parameters : dict
        The ``demo`` config, ``passenger``, ``vehicle`` and ``seat_tracks`` used (SI).
    versions : dict of str to str
        Versions of the code and its dependencies.
    timings_s : dict of str to float
        Wall time of each stage [s].
    parameter_files : dict
        The parameter files used and their copies.
    """

    json_name: ClassVar[str] = "summary.json"

    config: DemoConfig = value()
    passive: DemoRide = value()
    active: DemoRide = value()
    arc_passive: float = value(unit="s", doc="Eq. 84, passive seat")
    arc_active: float = value(unit="s", doc="Eq. 84, active seat")
    arc_reduction_pct: float = value(unit="%", doc="100 (1 - ARC active / ARC passive)")
    observer: Any = value()
    design: Any = value()
    comfort_change_pct: dict[str, float] = value(unit="%", doc="active vs passive (READINGS)")
    tradeoff: str = value()
    peak_force_n: dict[str, float] = value(unit="N")
    rms_force_n: dict[str, float] = value(unit="N")
    peak_power_w: dict[str, float] = value(unit="W")
    cg_heave_acc_rms: float = value(unit="m/s^2", doc="sprung CG, passive run, t >= t_start")
    unit_notes: dict[str, str] = value(key="units", doc="what each unit means")
    videos: dict[str, Any] = value()
    video_note: str | None = value(default=None, omit_none=True, doc="why the videos were skipped")
    # after the optional video_note, so with defaults (every demo writes them)
    parameters: dict[str, Any] = value(default=None)
    versions: dict[str, str] = value(default=None)
    timings_s: dict[str, float] = value(default=None, unit="s", doc="wall time")
    parameter_files: dict[str, Any] = value(default=None)

    recorded: Any = side(
        "the runs (and videos) this result was made from; None when read from JSON"
    )

    @property
    def runs(self) -> Any:
        """The demo's runs and rendered videos (ParameterError on a result read from JSON)."""
        runs = self.recorded
        if runs is None:
            raise ParameterError("this demo result was read from JSON: it has no runs")
        return runs

    def summary(self) -> str:
        """The printed comparison (:func:`format_table`) and why videos were skipped."""
        return format_table(self.to_dict()) + (f"\n{self.video_note}" if self.video_note else "")

    def plot(self, folder: str | Path) -> list[Path]:
        """The four figures (:func:`figures`) as PNGs. :meth:`write_files` draws them too
        (the reports embed them): hand the result to ``output.write`` with ``plots=False``."""
        return [
            save_figure(fig, Path(folder) / f"{name}.png")
            for name, fig in figures(self.runs.runs).items()
        ]

    def write_files(self, folder: str | Path) -> list[Path]:
        """The figures, the saved runs (``runs/passive``, ``runs/active``), the videos,
        report.md and report.html (which embed the figures and video frames)."""
        folder, r = Path(folder), self.runs
        res = r.runs
        pngs = self.plot(folder)
        for name, run, label in (
            ("passive", res.passive, "passive seat"),
            ("active", res.active, "active seat"),
        ):
            scene.save_scene_run(
                folder / "runs" / name, res.scene, run, road_spec=res.road_spec, label=label
            )
        videos = []
        for path in r.video_files:
            videos.append(Path(shutil.copyfile(path, folder / Path(path).name)))
        s = self.to_dict()
        md = report.demo_markdown(s, [p.stem for p in pngs], format_table(s))
        atomic_write_bytes(folder / "report.md", md.encode())
        pm, c = res.scene.pm, self.config
        records = []
        for label, run, loop in (("passive", res.passive, None), ("active", res.active, res.loop)):
            cl = control.scene_run_as_closed_loop(run, loop, pm.q0)
            force, power = (None, None) if loop is None else (cl.force, cl.power)
            channels = seat_surface_channels(run, c.seat)
            records.append(report.RideRecord(label, cl.t, channels, cl.signals, force, power))
        report.demo_report(
            folder / "report.html",
            s,
            records,
            pngs,
            q0=pm.q0,
            cushion_mass=pm.params.seat.cushion_mass,
            static_mass=sum(v.mass for v in pm.params.segments.values()),
        )
        copied = copy_parameter_files(r.parameter_files, folder)
        return [
            *pngs,
            folder / "runs",
            *videos,
            folder / "report.md",
            folder / "report.html",
            *copied,
        ]


def _render_videos(res: DemoRuns, video: VideoOptions, work: Path, part) -> tuple[dict, str, list]:
    """The demo's two videos rendered into `work`: (``videos`` record, note, files)."""
    cfg, (w, h) = res.config, video.size
    for name, run in (("passive", res.passive), ("active", res.active)):
        scene.save_scene_run(
            work / "runs" / name, res.scene, run, road_spec=res.road_spec, label=f"{name} seat"
        )
    ok, why = render.gl_available()
    if not ok:
        return {}, f"videos skipped: {why}", []
    videos: dict[str, dict[str, Any]] = {}
    try:
        vi = render.render_runs(
            [work / "runs" / "passive", work / "runs" / "active"],
            work / "passenger_passive_vs_active.mp4",
            view="passenger",
            fps=video.fps,
            width=w,
            height=h,
            overlay=True,
            difference_gain="auto",
            strip=video_strip(res, height=_even(max(60, h // 4))),
            progress=part(STAGE_PASSENGER_VIDEO),
        )
        videos["passenger"] = {
            "file": vi.path.name,
            "magnify": vi.magnify,
            "difference_gain": vi.difference_gain,
            "frames": vi.n_frames,
            "size": [vi.width, vi.height],
            "panels": list(vi.panels),
            "panel_difference": vi.panel_difference,
        }
        vc = render.render_runs(
            [work / "runs" / "passive"],
            work / "car.mp4",
            view="car",
            fps=video.fps,
            width=2 * w,
            height=_even(w * 9 // 8),
            car_magnify="auto",
            notes=[
                f"{cfg.speed:g} m/s ({cfg.speed * 3.6:.0f} km/h)",
                f"ISO 8608 class {cfg.road} road",
            ],
            progress=part(STAGE_CAR_VIDEO),
        )
        videos["car"] = {
            "file": vc.path.name,
            "frames": vc.n_frames,
            "magnify": vc.magnify,
            "subframes": vc.subframes,
            "size": [vc.width, vc.height],
        }
    except render.RenderUnavailable as exc:
        return videos, f"videos skipped: {exc}", [work / v["file"] for v in videos.values()]
    return videos, "", [vi.path, vc.path]


def study(
    cfg: DemoConfig = DemoConfig(),
    part=None,
    *,
    vehicle_params: vehicle.VehicleParameters | None = None,
    passenger_params: passenger.PassengerParameters | None = None,
    seat_params=None,
    parameter_files: dict | None = None,
    video: VideoOptions | None = None,
    choice: ParameterChoice | None = None,
) -> DemoResult:
    """The demo as one call: :func:`run`, its ratings and (with `video`) its two videos.

    Parameters
    ----------
    cfg : DemoConfig
    part : callable, optional
        ``part(name)`` -> the ``progress(done, total, what)`` of part `name` of
        :func:`progress_parts` (e.g. ``ProgressBar.part``).
    vehicle_params, passenger_params, seat_params
        The parameters (default Table 13, the preset of `cfg`, Tables 5 and 9).
    parameter_files : dict, optional
        The parameter files by kind (vehicle, seat, passenger), copied into the result.
    video : VideoOptions, optional
        Render the passenger and the car videos (None or ``videos`` False: no videos).
    choice : ParameterChoice, optional
        The presets and parameter files a command's options name: the vehicle, passenger
        and seat parameters and the parameter files (instead of those four keywords).

    Returns
    -------
    DemoResult
        What ``summary.json`` holds, with the runs (and videos) for its other files.

    Raises
    ------
    ParameterError
        Bad parameters or video options.
    """
    part = part or (lambda name: None)
    if choice is not None:  # the passenger first: an unknown preset fails before any run
        passenger_params = choice.passenger_parameters()
        vehicle_params, seat_params = choice.vehicle_parameters(), choice.seat()
        parameter_files = choice.sources()

    def on_run(done: int, total: int, what: str) -> None:  # run's progress, in parts
        half = total // 2
        cb = part(what)
        if cb is not None:
            first = half if what == STAGE_ACTIVE else 0
            cb(min(max(done - first, 0), half), half, "ms simulated")

    res = run(cfg, on_run, vehicle_params=vehicle_params, passenger_params=passenger_params)
    videos: dict[str, Any] = {}
    files: list[Path] = []
    note, work = "", None
    if video is not None and video.videos:
        work = Path(tempfile.mkdtemp(prefix="ridecomfort-demo-"))
        videos, note, files = _render_videos(res, video, work, part)
    s = {
        **res.summary,
        "videos": videos,
        **({"video_note": note} if note else {}),
        "parameters": {
            "demo": cfg,
            "passenger": res.scene.pm.params,
            "vehicle": res.scene.vparams,
            "seat_tracks": res.scene.seats,
        },
        "versions": versions(),
        "timings_s": res.timings,
        "parameter_files": parameter_record(
            parameter_files or {},
            {
                "vehicle": vehicle_params or vehicle.VehicleParameters(),
                "seat": seat_params or Seat(),
            },
        ),
    }
    result = DemoResult.from_dict(json.loads(json.dumps(s, default=json_default)))
    runs = SimpleNamespace(runs=res, video_files=files, parameter_files=parameter_files or {})
    result = replace(result, recorded=runs)
    if work is not None:  # the videos' working folder goes with the result
        weakref.finalize(result, shutil.rmtree, work, ignore_errors=True)
    return result
