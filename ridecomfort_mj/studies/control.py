"""Active-seat studies of Chapter 5 (Sections 5.3-5.10), one-way coupling.

The car (``ridecomfort_mj.vehicle``) runs over the road first; its rear-right seat-track
velocities (heave W_s, cruise U_s, pitch rate ω_p; Section 5.4: "the passenger is sitting
in the rear right seat") then drive the passenger-only model, passive and with the
observer-based LQR in the loop (:func:`ridecomfort_mj.control.run_closed_loop`).

* :func:`ride` — the seat-track input of a car run over an ISO 8608 road or the bump.
* :func:`control_study` — passive vs active (Figs. 41-47, 49 data, control.json).
* :func:`actuator_sweep` — delay and first-order-lag sweeps (Fig. 54) with the crossover.
* :func:`backrest_sweep` — β sweep with a new equilibrium, linearization and design per β.
* :func:`limits_study` — force limits and push-only actuators (Section 5.10).
* :func:`linear_vs_nonlinear` — Fig. 40: linear subsystem vs nonlinear model.
* :class:`RideOptions` — a study's ride and observer as a command's options give them;
  :func:`number_list` reads a comma list given as text.
"""

from __future__ import annotations

import dataclasses
import functools
import json
import math
import os
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import control as ct
import numpy as np

from ridecomfort_mj import control as ctl
from ridecomfort_mj import io, scene, vehicle
from ridecomfort_mj import passenger as psg
from ridecomfort_mj import road as road_mod
from ridecomfort_mj.errors import ParameterError
from ridecomfort_mj.passenger.parameters import PassengerParameters
from ridecomfort_mj.progress import ProgressCallback, Stages
from ridecomfort_mj.settings import Setting, parse_texts, setting
from ridecomfort_mj.settings import check as check_settings
from ridecomfort_mj.studies import runner
from ridecomfort_mj.studies.benchmark import closed_loop_benchmark  # noqa: F401  (moved there)

SEAT = "rr"
"""Section 5.4: the passenger sits in the rear right seat."""
SPEED = 25.0
"""m/s. Section 3 runs the car at U0 = 25 m/s (Fig. 31); the same speed is assumed here."""
DEFAULT_DELAYS = (
    0.0,
    0.002,
    0.005,
    0.01,
    0.02,
    0.03,
    0.04,
    0.05,
    0.06,
    0.07,
    0.08,
    0.09,
    0.1,
    0.12,
)
"""s. Assumed sweep range: from ideal to a slow pneumatic bladder."""
DEFAULT_PADE_DELAYS = (*DEFAULT_DELAYS, 0.14, 0.16, 0.2, 0.25, 0.3)
"""s. The Padé delay sweep: the pure-delay range and beyond (its crossover lies near
0.15-0.22 s)."""
DEFAULT_BANDWIDTHS = (0.1, 0.2, 0.5, 1.0, 2.0, 3.0, 5.0, 8.0, 12.0, 20.0, 35.0, 60.0, 100.0)
"""Hz. Assumed sweep range around the passenger's 1-20 Hz modes."""


@dataclass(frozen=True)
class Ride:
    """A car run and the seat-track input it gives the passenger.

    ``spec`` holds the arguments of :func:`ride` that rebuild it (in study workers)."""

    car: vehicle.CarRun
    seat_track: psg.SeatTrackInput
    road: str
    spec: dict | None = None


@dataclass(frozen=True)
class Execution:
    """How a sweep runs its points (:mod:`ridecomfort_mj.studies.runner`).

    ``out=None``: in this process, one point after the other, nothing stored. Otherwise
    every point is a run of :func:`ridecomfort_mj.studies.runner.run_study` stored under
    ``out/runs/`` (resumable; failed points reported), on ``backend`` "processes"
    (default, all cores), "dask" (``workers`` local workers or ``scheduler``) or "serial".
    """

    out: str | os.PathLike | None = None
    backend: str = "processes"
    workers: int | None = None
    scheduler: str | None = None
    progress: ProgressCallback | None = None


# ---------------------------------------------------------------------------------------
# the options of the active-seat studies, as a command gives them
# ---------------------------------------------------------------------------------------


def number_list(
    text: str,
    flag: str,
    *,
    lo: float | None = None,
    hi: float | None = None,
    lo_open: bool = False,
    unit: str = "",
) -> tuple[float, ...]:
    """The numbers of comma-separated option `text`, each in the range `lo`..`hi`.

    Parameters
    ----------
    text : str
        What the user wrote (``"0,10,20"``).
    flag : str
        The option named in the error.
    lo, hi, lo_open, unit
        The allowed range of each number, as :class:`~ridecomfort_mj.settings.Setting`'s.

    Returns
    -------
    tuple of float

    Raises
    ------
    ParameterError
        Not numbers, none, or one out of the range (one line naming `flag`).

    Examples
    --------
    >>> number_list("0, 10,20", "--angles")
    (0.0, 10.0, 20.0)
    >>> number_list("1e-4,-1", "--R-values", lo=0.0, lo_open=True, unit="1/N^2")
    Traceback (most recent call last):
    ...
    ridecomfort_mj.errors.ParameterError: --R-values must be > 0 1/N^2 each, got -1
    """
    try:
        values = tuple(float(v) for v in str(text).split(",") if v.strip())
    except ValueError:
        values = ()
    if not values:
        raise ParameterError(f"{flag} must be comma-separated numbers, got {text!r}")
    rule = Setting(doc="", lo=lo, hi=hi, lo_open=lo_open, unit=unit)
    for v in values:
        try:
            rule.check(flag, v)
        except ParameterError:
            allowed = rule.allowed().removeprefix("a finite number ")
            raise ParameterError(f"{flag} must be {allowed} each, got {v:g}") from None
    return values


def numbers(**rule) -> Callable[[str, str], tuple[float, ...]]:
    """The ``parse(text, flag)`` of a comma list whose numbers keep `rule` (the keywords of
    :func:`number_list`: lo, hi, lo_open, unit)."""
    return functools.partial(number_list, **rule)


def observer_setting():
    """A configuration's ``observer`` field (``--observer spec|seat-track-input``)."""
    return setting(
        "spec",
        choices=ctl.OBSERVERS,
        doc="spec: the three seat displacement sensors, disturbances as noise (Eq. 88-89); "
        "seat-track-input: an extension that also measures the seat-track motion "
        "(accelerometer + rate gyro)",
    )


@dataclass(frozen=True)
class RideOptions:
    """The ride of an active-seat study and its observer, as a command's options give them
    (each field is the option of its name; an error names the option).

    The road's name is made canonical (``"b"`` -> ``"B"``); a field given as text (the
    command line's) is read by its setting's ``parse`` (``settings.parse_texts``).

    Examples
    --------
    >>> RideOptions(road="b", duration=2.0).road
    'B'
    >>> RideOptions(duration=0.0)
    Traceback (most recent call last):
    ...
    ridecomfort_mj.errors.ParameterError: --duration must be a finite number > 0 s, got 0.0
    """

    road: str = setting("A", doc="ISO 8608 class A..H or 'bump'")
    duration: float = setting(10.0, unit="s", lo=0.0, lo_open=True, doc="simulated time")
    speed: float = setting(SPEED, unit="m/s", lo=0.0, lo_open=True, doc="car speed")
    seed: int = setting(0, lo=0, old="--road-seed", doc="random-road seed")
    observer: str = observer_setting()

    def __post_init__(self) -> None:
        parse_texts(self)
        check_settings(self, flags=True)
        object.__setattr__(self, "road", road_mod.road_name(self.road, what="--road"))

    def ride(self) -> dict[str, Any]:
        """The ride's and the observer's keywords of the study functions."""
        return dict(
            road=self.road,
            duration=self.duration,
            speed=self.speed,
            seed=self.seed,
            observer=self.observer,
        )


def seat_track_input(car: vehicle.CarRun, seat: str = SEAT) -> psg.SeatTrackInput:
    """Seat-base velocities of a car run (:func:`ridecomfort_mj.scene.seat_motion`, Eq. 47
    at the seat base): W_s world vertical, U_s along the heading, ω_p the chassis pitch
    rate (nose down positive), on a time base starting at 0."""
    st = scene.seat_motion(car, seat)
    return psg.SeatTrackInput(st.t - st.t[0], st.W_s, st.U_s, st.omega_p)


def road_profile(
    road: str,
    duration: float,
    speed: float = SPEED,
    seed: int = 0,
    vehicle_params: vehicle.VehicleParameters | None = None,
):
    """The road of a study: "A".."H" ISO 8608 (seeded) or "bump" (road.py's default)."""
    key = road_mod.road_name(road, road_mod.STUDY_ROADS)
    length = vehicle.required_road_length(speed, duration, vehicle_params)
    if key == "bump":
        return road_mod.bump(length=max(length, 40.0))
    return road_mod.iso8608(key, length, seed=seed)


def ride(
    road: str = "A",
    duration: float = 10.0,
    *,
    speed: float = SPEED,
    seed: int = 0,
    seat: str = SEAT,
    vehicle_params: dict | None = None,
) -> Ride:
    """Run the car over ``road`` ("A".."H" ISO 8608 or "bump", road.py's default
    0.10 m x 0.5 m bump which makes the tyres lose contact at 25 m/s) and return its
    seat-track input. ``vehicle_params``: the fields of a VehicleParameters (JSON-ready,
    so that study workers rebuild the ride from ``spec``; default Table 13)."""
    if not (math.isfinite(duration) and duration > 0):
        raise ParameterError(f"duration must be a positive number of seconds, got {duration!r}")
    vp = None if vehicle_params is None else vehicle.VehicleParameters(**vehicle_params)
    rd = road_profile(road, duration, speed, seed, vp)
    car = vehicle.run(rd, speed=speed, duration=duration, params=vp)
    spec = {
        "road": road,
        "duration": float(duration),
        "speed": float(speed),
        "seed": int(seed),
        "seat": seat,
    }
    if vehicle_params is not None:
        spec["vehicle_params"] = dict(vehicle_params)
    return Ride(car, seat_track_input(car, seat), rd.name, spec)


def _passenger_state(pm: psg.PassengerModel, qpos: np.ndarray, qvel: np.ndarray) -> np.ndarray:
    m = pm.model
    j = psg.passenger_dof_joints()
    qa = [m.joint(n).qposadr[0] for n in j]
    da = [m.joint(n).dofadr[0] for n in j]
    return np.concatenate([qpos[qa] - pm.solved_equilibrium().qpos[qa], qvel[da]])


def passenger_model(
    passenger: psg.PassengerModel | PassengerParameters | None = None,
) -> psg.PassengerModel:
    """The passenger of a study: a loaded model as is, parameters loaded at their
    equilibrium, None = today's default (:func:`ridecomfort_mj.passenger.load`)."""
    if passenger is None or isinstance(passenger, PassengerParameters):
        return psg.load(passenger)
    if isinstance(passenger, psg.PassengerModel):
        return passenger
    raise ParameterError(
        f"passenger must be a PassengerModel, PassengerParameters or None, "
        f"got {type(passenger).__name__}"
    )


DEFAULT_CROSSOVER_DELAYS = (0.0, 0.005, 0.01, 0.02, 0.04, 0.06, 0.08, 0.10, 0.12, 0.15, 0.2, 0.3)
"""s. Delays scanned for the delay at which active becomes worse than passive (assumed grid;
the crossover is interpolated linearly between the bracketing points)."""


def delay_crossover(
    plant,
    lqg: ctl.LQGDesign,
    passive_arc: float,
    *,
    delays: Sequence[float] = DEFAULT_CROSSOVER_DELAYS,
) -> dict:
    """The pure actuator delay [s] beyond which the active seat's ARC exceeds the passive
    one, scanning `delays` upwards until the reduction is <= 0 or the loop diverges. The
    controller is the ideal-actuator design, the observer told the commanded force (Eq. 89).

    Returns ``{"delay_crossover_s", "delay_crossover_bracket_s", "delay_diverged_at_s"}``:
    the crossover interpolated linearly between the bracketing delays when the worse run
    is finite; when the first worse run diverges, no interpolation is possible, the
    crossover is None and the bracket [last better delay, diverging delay] is the answer;
    all None (bracket [last delay, None]) if it stays better over the scan."""
    xs: list[float] = []
    rs: list[float] = []
    for d in delays:
        try:
            run = ctl.run_closed_loop(
                plant, lqg, actuators=ctl.Actuators(delay=d, observer_input="commanded")
            )
            r = 100.0 * (passive_arc - run.arc()) / passive_arc
        except psg.DivergenceError:
            last = xs[-1] if xs else None
            return {
                "delay_crossover_s": None,
                "delay_crossover_bracket_s": [last, float(d)],
                "delay_diverged_at_s": float(d),
            }
        xs.append(float(d))
        rs.append(r)
        if r <= 0:
            return {
                "delay_crossover_s": crossover(xs, rs, decreasing_is_worse=False),
                "delay_crossover_bracket_s": [xs[-2] if len(xs) > 1 else None, xs[-1]],
                "delay_diverged_at_s": None,
            }
    return {
        "delay_crossover_s": None,
        "delay_crossover_bracket_s": [xs[-1], None],
        "delay_diverged_at_s": None,
    }


def design_summary(
    lqg: ctl.LQGDesign, pm: psg.PassengerModel, passive: ctl.ClosedLoopRun
) -> tuple[dict, dict]:
    """Observer and loop properties of a design: convergence (2 %, 10 %; Fig. 41: true
    state = the passive run's at 1 s, estimate 0), the return difference at the plant input
    (observer loop and full-state LQR), the slowest poles, stabilizability/detectability.
    Returns (JSON-ready dict, the convergence record of
    :func:`ridecomfort_mj.control.observer_convergence` for Fig. 41)."""
    k1 = min(round(1.0 / pm.model.opt.timestep), passive.t.size - 1)
    x0 = _passenger_state(pm, passive.qpos[k1], passive.qvel[k1])
    obs = ctl.observer_convergence(lqg, x0)
    out = {
        "observer": lqg.observer,
        "design": lqg.cost,
        "observer_is_extension": lqg.observer != "spec",
        "observer_convergence_s": obs["convergence_by_threshold"]["2%"],
        "observer_convergence_10pct_s": obs["convergence_by_threshold"]["10%"],
        "observer_convergence_threshold": obs["threshold"],
    }
    if lqg.dt:
        rd = ctl.return_difference(lqg)
        out.update({"return_difference_min": rd["min"], "return_difference_min_at_hz": rd["at_hz"]})
        if lqg.cost == "arc":
            rs = ctl.return_difference(lqg, state_feedback=True)
            out["return_difference_min_lqr"] = rs["min"]
    out.update(
        {
            "lqr_slowest_pole": _slowest(lqg.lqr.poles, lqg.dt),
            "kalman_slowest_pole": _slowest(lqg.kalman.poles, lqg.dt),
            "open_loop_slowest_pole": _slowest(np.linalg.eigvals(lqg.subsystem.A), lqg.dt),
            "stabilizable": ctl.is_stabilizable(lqg.subsystem.A, lqg.subsystem.B_control, lqg.dt),
            "detectable": ctl.is_detectable(lqg.subsystem.A, lqg.subsystem.C_measure, lqg.dt),
            "R_per_N2": lqg.R,
            "noise": lqg.noise.to_json(),
            "comfort_weights": None if lqg.comfort is None else lqg.comfort.weights,
        }
    )
    return out, obs


@functools.lru_cache(maxsize=4)
def _bump_ride(speed: float, duration: float) -> Ride:
    """The car's ride over the bump, cached per (speed, duration): a study designs many
    controllers and checks each on the same bump (bounded: 4 rides of a few MB)."""
    return ride("bump", duration, speed=speed)


def bump_survives(
    pm: psg.PassengerModel,
    lqg: ctl.LQGDesign,
    *,
    speed: float = SPEED,
    duration: float = 5.0,
    actuators: ctl.Actuators = ctl.IDEAL,
) -> dict:
    """Run the design on the bump (road.py's default; the backrest contacts separate) and
    report whether the loop survives (no MuJoCo warning, finite state) and its ARC
    reduction there."""
    plant = ctl.one_way_plant(pm, _bump_ride(float(speed), float(duration)).seat_track)
    passive = ctl.run_closed_loop(plant, None).arc()
    try:
        a = ctl.run_closed_loop(plant, lqg, actuators=actuators).arc()
    except psg.DivergenceError as e:
        return {"bump_survives": False, "bump_error": str(e), "bump_arc_reduction_pct": None}
    return {"bump_survives": True, "bump_arc_reduction_pct": 100 * (passive - a) / passive}


def seat_contacts(pm: psg.PassengerModel, **runs) -> dict:
    """``{"backrest_pads": ..., "seat_contacts": {run: ...}}`` for control.json: each pad at
    equilibrium (:func:`ridecomfort_mj.passenger.backrest_record`) and each seat contact
    in each of `runs` (name -> ClosedLoopRun or None; static force, share of time in
    contact, minimum force, the share of time an actuator acts or pulls through air:
    :func:`ridecomfort_mj.passenger.contact_summary`)."""
    return {
        "backrest_pads": psg.backrest_record(pm),
        "seat_contacts": {
            name: psg.contact_summary(run.signals, pm.solved_equilibrium().forces)
            for name, run in runs.items()
            if run is not None
        },
    }


def control_study(
    road: str = "A",
    duration: float = 10.0,
    *,
    speed: float = SPEED,
    seed: int = 0,
    kind: str = "discrete",
    actuators: ctl.Actuators = ctl.IDEAL,
    passenger: psg.PassengerModel | PassengerParameters | None = None,
    observer: str = "spec",
    design: str = "arc",
    R: float = ctl.R_TABLE18,
    comfort_weights: dict | None = None,
    the_ride: Ride | None = None,
    crossover_delay: bool = True,
    check_bump: bool = True,
    progress: ProgressCallback | None = None,
) -> dict:
    """Passive vs active seat on one ride (Sections 5.4-5.7).

    Parameters
    ----------
    passenger : PassengerModel, PassengerParameters or None
        The passenger (None: :func:`ridecomfort_mj.passenger.load`, today's default).
    observer : {"spec", "seat-track-input"}
        The spec's observer (default) or the extension fed the seat-track motion.
    design : {"arc", "comfort"}
        The LQR cost (:data:`ridecomfort_mj.control.COSTS`).
    R : float
        Control weight [1/N²] (Table 18: 1e-4).
    crossover_delay, check_bump : bool
        Also find the delay at which active becomes worse than passive
        (:func:`delay_crossover`) and run the design on the bump (:func:`bump_survives`).

    Returns a dict with the summary numbers (:func:`ridecomfort_mj.control.summarize`:
    ARC at the end and at 5 s, by direction, forces, powers, every standard's reading
    passive and active), the design's observer/loop properties (:func:`design_summary`),
    the reduction with the other observer, the full-state LQR reduction (ARC design), the
    timings, and the runs under ``"runs"`` (not JSON) for plotting.
    """
    say = Stages(progress, 7)
    say("car run")
    rd = the_ride or ride(road, duration, speed=speed, seed=seed)
    say("equilibrium, linearization and design")
    pm = passenger_model(passenger)
    lqg = ctl.design(pm, kind, observer=observer, cost=design, R=R, comfort_weights=comfort_weights)
    plant = ctl.one_way_plant(pm, rd.seat_track)
    say("passive run")
    passive = ctl.run_closed_loop(plant, None)
    say("active run")
    active = ctl.run_closed_loop(plant, lqg, actuators=actuators)
    out = ctl.summarize(active, passive)
    full = None
    say("full-state LQR run")
    if design == "arc":
        full = ctl.run_closed_loop(plant, lqg, actuators=actuators, state_feedback=True)
        out["arc_reduction_full_state_pct"] = 100 * (passive.arc() - full.arc()) / passive.arc()
    out.update(seat_contacts(pm, passive=passive, active=active, full_state=full))
    say("the other observer")
    other = next(o for o in ctl.OBSERVERS if o != observer)
    try:
        lo = ctl.design(
            pm,
            kind,
            subsystem=lqg.subsystem,
            observer=other,
            cost=design,
            R=R,
            comfort_weights=comfort_weights,
        )
        red_other = (
            100
            * (passive.arc() - ctl.run_closed_loop(plant, lo, actuators=actuators).arc())
            / passive.arc()
        )
    except psg.DivergenceError:
        red_other = None
    props, obs = design_summary(lqg, pm, passive)
    out.update(props)
    out.update({"other_observer": other, "arc_reduction_other_observer_pct": red_other})
    say("delay crossover and bump check")
    if crossover_delay:
        out.update(delay_crossover(plant, lqg, passive.arc()))
    if check_bump:
        out.update(
            bump_survives(pm, lqg, speed=speed)
            if rd.road != "bump" and not road.strip().lower() == "bump"
            else {"bump_survives": True, "bump_arc_reduction_pct": out["arc_reduction_pct"]}
        )
    out.update(
        {
            "linearize_time_s": lqg.linearize_time,
            "design_time_s": lqg.design_time,
            "real_time_factor_active": active.real_time_factor,
            "real_time_factor_passive": passive.real_time_factor,
            "road": rd.road,
            "speed_m_s": speed,
            "duration_s": duration,
            "seat": SEAT,
            "design_kind": kind,
            "actuators": actuators,
            "tyre_min_normal_force_n": float(np.min(rd.car.tyre_normal_force)),
            "tyre_contact_lost": bool(np.min(rd.car.tyre_normal_force) <= 0.0),
            "cg_heave_acc_peak_m_s2": float(np.abs(rd.car.cg_heave_acc).max()),
        }
    )
    out["runs"] = {
        "passive": passive,
        "active": active,
        "full_state": full,
        "observer": obs,
        "ride": rd,
        "design": lqg,
        "passenger": pm,
    }
    return out


def scene_control_study(
    road: str = "A",
    duration: float = 10.0,
    *,
    speed: float = SPEED,
    seed: int = 0,
    kind: str = "discrete",
    actuators: ctl.Actuators = ctl.IDEAL,
    passenger: psg.PassengerModel | PassengerParameters | None = None,
    observer: str = "spec",
    design: str = "arc",
    R: float = ctl.R_TABLE18,
    comfort_weights: dict | None = None,
    progress: ProgressCallback | None = None,
    vehicle_params: vehicle.VehicleParameters | None = None,
) -> dict:
    """Passive vs active seat in the two-way coupled ride scene (car + passenger in one
    MuJoCo model, :mod:`ridecomfort_mj.scene`), the controller as a per-step hook
    (:class:`ridecomfort_mj.control.SceneLoop`). Same keys as :func:`control_study`
    where they apply."""
    say = Stages(progress, 3)
    say("scene build, linearization and design")
    pm = passenger_model(passenger)
    sc = scene.build_scene(pm, vparams=vehicle_params, visual=False)
    lqg = ctl.design(pm, kind, observer=observer, cost=design, R=R, comfort_weights=comfort_weights)
    rd = road_profile(road, duration, speed, seed, vehicle_params)
    say("passive scene run")
    t0 = time.perf_counter()
    pas_run, _ = ctl.run_scene_closed_loop(sc, rd, None, speed=speed, duration=duration)
    w_p = time.perf_counter() - t0
    say("active scene run")
    t0 = time.perf_counter()
    act_run, loop = ctl.run_scene_closed_loop(
        sc, rd, lqg, speed=speed, duration=duration, actuators=actuators
    )
    w_a = time.perf_counter() - t0
    passive = ctl.scene_run_as_closed_loop(pas_run, None, pm.q0, w_p)
    active = ctl.scene_run_as_closed_loop(act_run, loop, pm.q0, w_a)
    out = ctl.summarize(active, passive)
    out.update(seat_contacts(pm, passive=passive, active=active))
    out.update(
        {
            "mode": "scene (two-way)",
            "linearize_time_s": lqg.linearize_time,
            "design_time_s": lqg.design_time,
            "real_time_factor_active": active.real_time_factor,
            "real_time_factor_passive": passive.real_time_factor,
            "road": rd.name,
            "speed_m_s": speed,
            "duration_s": duration,
            "seat": SEAT,
            "design_kind": kind,
            "R_per_N2": lqg.R,
            "noise": lqg.noise.to_json(),
            "actuators": actuators,
            "observer": lqg.observer,
            "design": lqg.cost,
            "observer_is_extension": lqg.observer != "spec",
            "tyre_min_normal_force_n": float(np.min(act_run.car.tyre_normal_force)),
            "tyre_contact_lost": bool(np.min(act_run.car.tyre_normal_force) <= 0.0),
            "cg_heave_acc_peak_m_s2": float(np.abs(act_run.car.cg_heave_acc).max()),
        }
    )
    out["runs"] = {
        "passive": passive,
        "active": active,
        "design": lqg,
        "ride": Ride(act_run.car, seat_track_input(act_run.car), rd.name),
    }
    return out


def _slowest(poles, dt) -> dict:
    """The slowest pole as a decay rate [1/s] and time constant [s]."""
    p = np.asarray(poles)
    s = np.log(p.astype(complex)) / dt if dt else p.astype(complex)
    rate = float(-s.real.max())
    return {"decay_rate_1_s": rate, "time_constant_s": 1.0 / rate if rate > 0 else math.inf}


def crossover(
    x: Sequence[float] | np.ndarray,
    reduction: Sequence[float | None],
    *,
    decreasing_is_worse: bool,
) -> float | None:
    """Where the ARC reduction crosses 0 (active as good as passive), linear interpolation
    between the bracketing sweep points; None if it does not cross in the sweep, or if the
    first point past the crossing diverged (``None`` reduction: no value to interpolate
    to; :func:`first_diverged` then gives the bracket).

    ``decreasing_is_worse``: for bandwidth the reduction falls as x falls (scan from the
    fast end down); for delay it falls as x grows (scan up).

    Parameters
    ----------
    x : sequence of float
        The sweep's values (delays [s] or bandwidths [Hz]), in any order.
    reduction : sequence of float or None
        The ARC reduction at each [%] (positive = active better); None where the loop
        diverged.
    decreasing_is_worse : bool
        True for bandwidths, False for delays.

    Returns
    -------
    float or None
        The crossing, in the unit of `x`.

    Examples
    --------
    A delay sweep whose reduction falls from 10 % to -10 % between 0.1 and 0.2 s crosses
    at 0.15 s; a bandwidth sweep from 15 % at 5 Hz to -5 % at 2 Hz, at 2.75 Hz:

    >>> round(crossover([0.0, 0.1, 0.2], [30.0, 10.0, -10.0], decreasing_is_worse=False), 12)
    0.15
    >>> crossover([1.0, 2.0, 5.0, 10.0], [-20.0, -5.0, 15.0, 25.0], decreasing_is_worse=True)
    2.75
    >>> crossover([0.0, 0.1, 0.2], [30.0, 10.0, None], decreasing_is_worse=False) is None
    True
    """
    x = np.asarray(x, float)
    order = np.argsort(x)[::-1] if decreasing_is_worse else np.argsort(x)
    xs = x[order]
    rs = [reduction[i] for i in order]
    for i in range(1, xs.size):
        if rs[i] is None:
            return None
        if rs[i - 1] is not None and rs[i - 1] > 0 >= rs[i]:
            return float(xs[i - 1] + (xs[i] - xs[i - 1]) * rs[i - 1] / (rs[i - 1] - rs[i]))
    return None


def first_diverged(
    x: Sequence[float], reduction: Sequence[float | None], *, decreasing_is_worse: bool
) -> float | None:
    """The first sweep value (in the worsening direction) whose closed loop diverged.

    Parameters
    ----------
    x, reduction, decreasing_is_worse
        As :func:`crossover`.

    Returns
    -------
    float or None
        The value, in the unit of `x`; None if no point diverged.

    Examples
    --------
    >>> first_diverged([0.3, 0.1, 0.2], [None, 10.0, None], decreasing_is_worse=False)
    0.2
    """
    order = np.argsort(np.asarray(x, float))
    if decreasing_is_worse:
        order = order[::-1]
    for i in order:
        if reduction[i] is None:
            return float(x[i])
    return None


# ---------------------------------------------------------------------------------------
# sweeps: each point is one run of the study runner (parallel, resumable, never silent)
# ---------------------------------------------------------------------------------------

_CACHE: dict = {"ride": {}, "pm": {}, "design": {}, "passive": {}}
_CACHE_MAX = 8


def _cached(kind: str, key, make):
    c = _CACHE[kind]
    if key not in c:
        if len(c) >= _CACHE_MAX:
            c.clear()
        c[key] = make()
    return c[key]


def _key(*parts) -> str:
    return json.dumps(parts, sort_keys=True, default=str)


def point_passenger(base: dict, pt: dict) -> PassengerParameters:
    """The passenger parameters of a sweep point: `base` (``io.params_dict`` of a
    :class:`PassengerParameters`) with the point's ``backrest_angle_deg`` and
    ``backrest_min_preload_n`` [N] applied."""
    p = io.dataclass_from_dict(PassengerParameters, base)
    if "backrest_angle_deg" in pt:
        p = p.with_backrest_angle(math.radians(float(pt["backrest_angle_deg"])))
    if "backrest_min_preload_n" in pt:
        v = float(pt["backrest_min_preload_n"])
        if not v > 0:
            raise ParameterError(f"backrest_min_preload_n must be > 0 N, got {v}")
        p = dataclasses.replace(p, seat=dataclasses.replace(p.seat, backrest_min_preload=v))
    return p


_DESIGN_KEYS = ("R", "observer", "design", "comfort_weights")


def _point_context(params: dict, pt: dict, the_ride: Ride | None = None):
    """(ride, pm, lqg, plant, passive run) of a sweep point, cached per process."""
    ride_spec = {**params["ride"], **({"road": pt["road"]} if "road" in pt else {})}
    rd = _cached(
        "ride",
        _key(ride_spec),
        lambda: (
            the_ride if (the_ride is not None and ride_spec == the_ride.spec) else ride(**ride_spec)
        ),
    )
    pkey = _key(params["passenger"], pt.get("backrest_angle_deg"), pt.get("backrest_min_preload_n"))
    pm = _cached("pm", pkey, lambda: psg.load(point_passenger(params["passenger"], pt)))
    dspec = {k: pt.get(k, params.get(k)) for k in _DESIGN_KEYS}
    lqg = _cached(
        "design",
        _key(pkey, params["kind"], dspec),
        lambda: ctl.design(
            pm,
            params["kind"],
            R=float(dspec["R"] or ctl.R_TABLE18),
            observer=dspec["observer"] or "spec",
            cost=dspec["design"] or "arc",
            comfort_weights=dspec["comfort_weights"],
        ),
    )
    plant = ctl.one_way_plant(pm, rd.seat_track)
    passive = _cached("passive", _key(ride_spec, pkey), lambda: ctl.run_closed_loop(plant, None))
    return rd, pm, lqg, plant, passive


def point_actuators(pt: dict) -> ctl.Actuators:
    """The actuator model of a sweep point (``delay_s``, ``pade_delay_s``,
    ``bandwidth_hz``, ``force_limit_n``, ``push_only``, ``observer_input``)."""
    return ctl.Actuators(
        delay=float(pt.get("delay_s", 0.0)),
        pade_delay=float(pt.get("pade_delay_s", 0.0)),
        bandwidth_hz=pt.get("bandwidth_hz"),
        force_limit=pt.get("force_limit_n"),
        push_only=bool(pt.get("push_only", False)),
        observer_input=pt.get("observer_input", "commanded"),
    )


def sweep_point(params: dict, index: int, seed: int) -> dict:
    """One point of a control sweep (module level: runs in study workers).

    ``params`` holds the ride spec, the base passenger (``io.params_dict``), the design
    kind, default design options (``R``, ``observer``, ``design``, ``comfort_weights``) and
    ``points``; ``params["points"][index]`` may override the road, the design options, the
    passenger (``backrest_angle_deg``, ``backrest_min_preload_n``) and the actuator model
    (:func:`point_actuators`). ``params["record"]``: "full" adds every standard's reading,
    the design's loop properties and (``crossover``) the delay crossover.
    """
    pt = params["points"][index]
    rd, pm, lqg, plant, passive = _point_context(params, pt)
    act = point_actuators(pt)
    full = params.get("record", "arc") == "full"
    out: dict = {}
    if "backrest_angle_deg" in pt or "backrest_min_preload_n" in pt:
        out.update(
            {
                "q0": {k: pm.q0[k] for k in ctl.ARC_TERMS},
                "seat_forces_static_n": {
                    k: pm.equilibrium.forces[k]
                    for k in ("cushion", "backrest_lumbar", "backrest_thorax")
                },
                "design_time_s": lqg.design_time + lqg.linearize_time,
            }
        )
    if full:
        out.update(design_summary(lqg, pm, passive)[0])
        out["road"] = rd.road
    try:
        run = ctl.run_closed_loop(plant, lqg, actuators=act)
    except psg.DivergenceError as e:
        # the point is kept: that the loop diverges is its result
        return {
            **out,
            "diverged": True,
            "error": str(e),
            "arc_passive": passive.arc(),
            "arc_active": None,
            "arc_reduction_pct": None,
        }
    s = ctl.summarize(run, passive, comfort=full)
    keep = (
        "arc_passive",
        "arc_active",
        "arc_reduction_pct",
        "peak_force_n",
        "rms_force_n",
        "peak_power_w",
    )
    out.update(s if full else {k: s[k] for k in keep})
    out["diverged"] = False
    if full:
        out.pop("comfort_units", None)
        if params.get("crossover", True):
            out.update(delay_crossover(plant, lqg, passive.arc()))
        if params.get("bump", True):
            out.update(
                bump_survives(pm, lqg, speed=params["ride"].get("speed", SPEED))
                if pt.get("road", params["ride"]["road"]).strip().lower() != "bump"
                else {"bump_survives": True, "bump_arc_reduction_pct": out["arc_reduction_pct"]}
            )
    return out


def _sweep(
    name: str,
    the_ride: Ride,
    points: list[dict],
    kind: str,
    execution: Execution,
    progress: ProgressCallback | None,
    *,
    passenger: PassengerParameters | None = None,
    record: str = "arc",
    crossover: bool = True,
    design: dict | None = None,
) -> tuple[list[dict], list[dict], dict | None]:
    """Run the points; returns (rows = point | result, failed runs, study provenance)."""
    if the_ride.spec is None:
        raise ParameterError("the ride has no spec (make it with studies.control.ride)")
    if passenger is not None and not isinstance(passenger, PassengerParameters):
        raise ParameterError(
            "a sweep's passenger must be PassengerParameters (it is rebuilt "
            "in every worker) or None"
        )
    params = {
        "ride": the_ride.spec,
        "points": points,
        "kind": kind,
        "passenger": io.params_dict(passenger or PassengerParameters()),
        "record": record,
        "crossover": bool(crossover),
        **{k: (design or {}).get(k) for k in _DESIGN_KEYS},
    }
    say = Stages(progress, len(points))
    if execution.out is None:
        _cached("ride", _key(the_ride.spec), lambda: the_ride)
        rows = []
        for i, pt in enumerate(points):
            say(", ".join(f"{k} {v}" for k, v in pt.items()))
            rows.append({**pt, **sweep_point(params, i, 0)})
        return rows, [], None
    res = runner.run_study(
        name,
        sweep_point,
        params,
        len(points),
        seed=0,
        out=execution.out,
        backend=execution.backend,
        workers=execution.workers,
        scheduler=execution.scheduler,
        progress=execution.progress,
    )
    by_index = {r.index: r for r in res.runs}
    rows = [{**pt, **(by_index[i].value or {})} for i, pt in enumerate(points) if by_index[i].ok]
    return rows, res.failed_runs(), res.provenance()


def actuator_sweep(
    the_ride: Ride,
    *,
    delays: Sequence[float] = DEFAULT_DELAYS,
    bandwidths: Sequence[float] = DEFAULT_BANDWIDTHS,
    pade_delays: Sequence[float] = (),
    observer_inputs: Sequence[str] = ("commanded", "applied"),
    params: PassengerParameters | None = None,
    kind: str = "discrete",
    observer: str = "spec",
    progress: ProgressCallback | None = None,
    execution: Execution = Execution(),
) -> dict:
    """ARC reduction against actuator pure delay, first-order Padé delay and first-order-lag
    break frequency (Section 5.8, Fig. 54). The controller is the ideal-actuator design
    (the spec designs for instantaneous actuators, Section 5.1). ``observer_inputs``:
    "commanded" is the spec's Eq. 89 (the observer's B u uses u = -K x̂, unaware of the
    actuator), "applied" feeds it the measured actuator force (force sensors). Rows carry
    their ``observer_input``; crossovers are given per observer input, for the delays
    also as the spec's frequency f = 1/T. Each sweep point is a study run (`execution`)."""
    for d in list(delays) + list(pade_delays):
        if not d >= 0:
            raise ParameterError(f"actuator delays must be >= 0 s, got {d}")
    points = (
        [{"delay_s": float(d), "observer_input": oi} for oi in observer_inputs for d in delays]
        + [
            {"pade_delay_s": float(d), "observer_input": oi}
            for oi in observer_inputs
            for d in pade_delays
        ]
        + [
            {"bandwidth_hz": float(b), "observer_input": oi}
            for oi in observer_inputs
            for b in bandwidths
        ]
    )
    rows, failed, prov = _sweep(
        "control_actuator",
        the_ride,
        points,
        kind,
        execution,
        progress,
        passenger=params,
        design={"observer": observer},
    )
    out: dict[str, Any] = {
        "arc_passive": rows[0]["arc_passive"] if rows else None,
        "observer": observer,
        "delay": [
            {k: r[k] for k in ("delay_s", "observer_input", "arc_reduction_pct")}
            for r in rows
            if "delay_s" in r
        ],
        "pade": [
            {k: r[k] for k in ("pade_delay_s", "observer_input", "arc_reduction_pct")}
            for r in rows
            if "pade_delay_s" in r
        ],
        "bandwidth": [
            {k: r[k] for k in ("bandwidth_hz", "observer_input", "arc_reduction_pct")}
            for r in rows
            if "bandwidth_hz" in r
        ],
        "crossovers": {},
        "failed_runs": failed,
        "study": prov,
        "convention": "f = 1/T (Section 5.8: 0.2 s = 5 Hz); lag corner = 1/(2 pi tau)",
    }
    for oi in observer_inputs:
        rd = [r for r in out["delay"] if r["observer_input"] == oi]
        rp = [r for r in out["pade"] if r["observer_input"] == oi]
        rb = [r for r in out["bandwidth"] if r["observer_input"] == oi]
        dc = crossover(
            [r["delay_s"] for r in rd],
            [r["arc_reduction_pct"] for r in rd],
            decreasing_is_worse=False,
        )
        dp = (
            crossover(
                [r["pade_delay_s"] for r in rp],
                [r["arc_reduction_pct"] for r in rp],
                decreasing_is_worse=False,
            )
            if rp
            else None
        )
        out["crossovers"][oi] = {
            "delay_s": dc,
            "delay_as_frequency_hz": None if not dc else 1.0 / dc,
            "delay_diverged_at_s": first_diverged(
                [r["delay_s"] for r in rd],
                [r["arc_reduction_pct"] for r in rd],
                decreasing_is_worse=False,
            ),
            "pade_delay_s": dp,
            "pade_delay_as_frequency_hz": None if not dp else 1.0 / dp,
            "pade_delay_diverged_at_s": first_diverged(
                [r["pade_delay_s"] for r in rp],
                [r["arc_reduction_pct"] for r in rp],
                decreasing_is_worse=False,
            )
            if rp
            else None,
            "bandwidth_hz": crossover(
                [r["bandwidth_hz"] for r in rb],
                [r["arc_reduction_pct"] for r in rb],
                decreasing_is_worse=True,
            ),
            "bandwidth_diverged_at_hz": first_diverged(
                [r["bandwidth_hz"] for r in rb],
                [r["arc_reduction_pct"] for r in rb],
                decreasing_is_worse=True,
            ),
        }
    return out


def backrest_sweep(
    the_ride: Ride,
    angles_deg: Sequence[float] = (0, 10, 20, 30),
    *,
    kind: str = "discrete",
    params: PassengerParameters | None = None,
    observer: str = "spec",
    progress: ProgressCallback | None = None,
    execution: Execution = Execution(),
) -> dict:
    """Per β: new equilibrium (and preload), linearization, LQR and Kalman design; passive
    and active ARC on the same seat-track input (Section 5.9). The ARC of each β is
    normalized by that β's own static deflections (Eq. 80). Each β is a study run.
    Returns ``{"rows": [...], "failed_runs": [...]}``."""
    points = [{"backrest_angle_deg": float(a)} for a in angles_deg]
    rows, failed, _ = _sweep(
        "control_backrest",
        the_ride,
        points,
        kind,
        execution,
        progress,
        passenger=params,
        design={"observer": observer},
    )
    return {"rows": rows, "failed_runs": failed}


def limits_study(
    the_ride: Ride,
    *,
    limits: Sequence[float | None] = (None, 50.0, 20.0, 10.0, 5.0),
    kind: str = "discrete",
    params: PassengerParameters | None = None,
    observer: str = "spec",
    progress: ProgressCallback | None = None,
    execution: Execution = Execution(),
) -> dict:
    """Force limits (|F| <= limit) and push-only bladders (F >= 0, Section 5.10): how much
    of the ARC reduction survives. The observer is fed the applied (limited) force. Each
    (limit, push-only) pair is a study run. Returns ``{"rows": [...], "failed_runs": [...]}``."""
    points = [
        {
            "force_limit_n": None if lim is None else float(lim),
            "push_only": push,
            "observer_input": "applied",
        }
        for push in (False, True)
        for lim in limits
    ]
    rows, failed, _ = _sweep(
        "control_limits",
        the_ride,
        points,
        kind,
        execution,
        progress,
        passenger=params,
        design={"observer": observer},
    )
    rows = [
        {
            k: r.get(k)
            for k in (
                "force_limit_n",
                "push_only",
                "arc_reduction_pct",
                "peak_force_n",
                "rms_force_n",
                "peak_power_w",
                "diverged",
            )
        }
        for r in rows
    ]
    return {"rows": rows, "failed_runs": failed}


# ---------------------------------------------------------------------------------------
# the issue-12 sweeps: every point records ARC (end, 5 s, by direction), forces, powers,
# every standard's reading passive/active, the loop's properties and the delay crossover
# ---------------------------------------------------------------------------------------

DEFAULT_R_VALUES = (1e-6, 3e-6, 1e-5, 3e-5, 1e-4, 3e-4, 1e-3, 3e-3, 1e-2)
"""1/N². R from 1e-6 to 1e-2 (issue 12), half-decades; Table 18's 1e-4 included."""
DEFAULT_PRELOADS = (5.0, 20.0, 50.0, 100.0)
"""N. Backrest minimum preload (assumed range around the default 20 N)."""
DEFAULT_COMFORT_RHOS = (0.0, 0.03, 0.1, 0.2, 0.3, 0.5, 1.0, 2.0, 3.0)
"""s⁴/m². Comfort weights ρ (the same on every channel; 0 = the ARC design)."""


def design_sweep(
    the_ride: Ride,
    points: list[dict],
    *,
    name: str,
    passenger: PassengerParameters | None = None,
    kind: str = "discrete",
    observer: str = "spec",
    design: str = "arc",
    R: float = ctl.R_TABLE18,
    comfort_weights: dict | None = None,
    crossover: bool = True,
    progress: ProgressCallback | None = None,
    execution: Execution = Execution(),
) -> dict:
    """Run `points` (dicts that may set ``road``, ``R``, ``observer``, ``design``,
    ``comfort_weights``, ``backrest_angle_deg``, ``backrest_min_preload_n`` and the actuator
    fields) with every issue-12 record per point (:func:`sweep_point`, ``record="full"``).
    Points whose closed loop diverges are kept as rows with ``"diverged": True``, the
    error and the design's loop properties. Returns ``{"rows", "failed_runs", "study"}``."""
    rows, failed, prov = _sweep(
        name,
        the_ride,
        points,
        kind,
        execution,
        progress,
        passenger=passenger,
        record="full",
        crossover=crossover,
        design={"R": R, "observer": observer, "design": design, "comfort_weights": comfort_weights},
    )
    return {"rows": rows, "failed_runs": failed, "study": prov}


def r_sweep(
    the_ride: Ride,
    R_values: Sequence[float] = DEFAULT_R_VALUES,
    *,
    roads: Sequence[str] = ("A",),
    **kw,
) -> dict:
    """R sweep (issue 12): one point per (road, R)."""
    for r in R_values:
        if not (r > 0 and math.isfinite(r)):
            raise ParameterError(f"R values must be positive numbers [1/N^2], got {r}")
    pts = [{"road": rd, "R": float(r)} for rd in roads for r in R_values]
    return design_sweep(the_ride, pts, name="control_sweep_r", **kw)


def preload_sweep(the_ride: Ride, preloads: Sequence[float] = DEFAULT_PRELOADS, **kw) -> dict:
    """Backrest minimum-preload sweep: how much the result depends on q0 (new equilibrium,
    linearization and design per preload). The preload is a bound of the least-energy
    equilibrium; a passenger settled by Section 2.6 (``equilibrium="settle"``, the default
    preset) starts stress-free and does not use it, so sweeping it there would repeat one
    point: that is a :class:`ParameterError`."""
    base = kw.get("passenger") or PassengerParameters()
    if base.equilibrium != "least_energy":
        raise ParameterError(
            f"the backrest preload only enters the least-energy equilibrium; this passenger's "
            f"equilibrium is {base.equilibrium!r} (q0 does not depend on the preload): use a "
            f"least_energy preset, e.g. --passenger modified_least_energy_20N"
        )
    return design_sweep(
        the_ride,
        [{"backrest_min_preload_n": float(p)} for p in preloads],
        name="control_sweep_preload",
        **kw,
    )


def comfort_sweep(
    the_ride: Ride,
    rhos: Sequence[float] = DEFAULT_COMFORT_RHOS,
    *,
    channels: Sequence[str] = tuple(ctl.COMFORT_CHANNELS),
    **kw,
) -> dict:
    """The comfort-aware design's front: ρ on `channels` (ρ = 0: the ARC design)."""
    for r in rhos:
        if not (r >= 0 and math.isfinite(r)):
            raise ParameterError(f"comfort weights must be finite numbers >= 0 s^4/m^2, got {r}")
    pts = [
        (
            {"design": "arc", "rho": 0.0}
            if r == 0
            else {
                "design": "comfort",
                "rho": float(r),
                "comfort_weights": {c: float(r) for c in channels},
            }
        )
        for r in rhos
    ]
    return design_sweep(the_ride, pts, name="control_sweep_comfort", **kw)


COMFORT_GUARD = (
    "iso_a_w_x",
    "iso_a_w_z",
    "iso_vdv_z",
    "bs6841_vdv",
    "absorbed_power_w",
    "head_a_w_z",
)
"""The readings a comfort-aware design must not raise (issue 12): a_w, VDV and absorbed
power at the seat surface, and the head's weighted vertical r.m.s."""


def no_worse(row: dict, keys: Sequence[str] = COMFORT_GUARD) -> bool:
    """True if none of `keys` rises from passive to active in a full sweep row."""
    return all(row[f"{k}_active"] <= row[f"{k}_passive"] for k in keys)


def recommend(rows: list[dict]) -> dict | None:
    """The recommended comfort design: the largest ARC reduction among the rows that lower
    ARC, raise none of :data:`COMFORT_GUARD` and survive the bump; None if no row does.

    Parameters
    ----------
    rows : list of dict
        Sweep rows with ``arc_reduction_pct`` [%], ``bump_survives``, ``diverged`` and
        ``<key>_passive`` / ``<key>_active`` for each key of :data:`COMFORT_GUARD`.

    Returns
    -------
    dict or None
        The recommended row.

    Examples
    --------
    The larger reduction raises a reading, so the smaller one is recommended:

    >>> base = {f"{k}_passive": 1.0 for k in COMFORT_GUARD}
    >>> better = {**base, **{f"{k}_active": 0.9 for k in COMFORT_GUARD}}
    >>> rows = [{**better, "rho": 0.1, "arc_reduction_pct": 20.0, "bump_survives": True},
    ...         {**better, "rho": 0.0, "arc_reduction_pct": 30.0, "bump_survives": True,
    ...          "iso_a_w_z_active": 1.1}]
    >>> recommend(rows)["rho"]
    0.1
    """
    ok = [
        r
        for r in rows
        if not r.get("diverged")
        and r["arc_reduction_pct"] > 0
        and no_worse(r)
        and r.get("bump_survives", False)
    ]
    return max(ok, key=lambda r: r["arc_reduction_pct"]) if ok else None


FREQUENCY_RESPONSE_OUTPUTS = ("acc_cushion_z", "acc_head_z", "L4L5_rotary", "L5S1_axial")


def frequency_responses(lqg: ctl.LQGDesign, freqs_hz: Sequence[float] | None = None) -> dict:
    """|H(f)| from the seat-track heave acceleration a_W_s to seat, head and disc outputs,
    passive (the passenger subsystem) and closed loop
    (:func:`ridecomfort_mj.control.closed_loop_system`), discrete designs; units: (m/s²)/(m/s²)
    for accelerations, m/(m/s²) or rad/(m/s²) for deflections."""
    f = np.logspace(-1, 2, 120) if freqs_hz is None else np.asarray(freqs_hz, float)
    cl = ctl.closed_loop_system(lqg)
    pl = lqg.subsystem.sys
    out = {"freqs_hz": f.tolist(), "input": "a_W_s", "outputs": {}}
    for name in FREQUENCY_RESPONSE_OUTPUTS:
        rp = ct.frequency_response(pl[pl.find_output(name), pl.find_input("a_W_s")], 2 * np.pi * f)
        ra = ct.frequency_response(cl[cl.find_output(name), cl.find_input("a_W_s")], 2 * np.pi * f)
        out["outputs"][name] = {
            "passive": np.abs(np.squeeze(rp.complex)).tolist(),
            "active": np.abs(np.squeeze(ra.complex)).tolist(),
        }
    return out


def linear_vs_nonlinear(
    pm: psg.PassengerModel,
    seat_track: psg.SeatTrackInput,
    sub: ctl.PassengerSubsystem | None = None,
) -> dict:
    """Fig. 40: the discrete linear subsystem and the nonlinear model under the same
    seat-track input (heave + pitch), L4L5 shear and L5S1 rotation (and all six ARC
    deflections' relative r.m.s. difference).

    The linear model is driven by the seat-track accelerations and pitch angle
    ``θ_p = Σ ω_p dt`` (its fourth disturbance input)."""
    sub = sub or ctl.passenger_subsystem(pm, "discrete")
    dt = pm.model.opt.timestep
    plant = ctl.one_way_plant(pm, seat_track)
    run = ctl.run_closed_loop(plant, None)
    n = plant.n_steps
    acc, _v0 = ctl.seat_track_accelerations(seat_track, dt, n)
    # theta at the start of step k: the seat track pitch qpos recorded by the run
    theta = run.qpos[:, pm.model.joint("seat_track_pitch").qposadr[0]]
    w = np.column_stack([acc, theta])
    A, Bd = sub.A, sub.B_disturbance
    x = np.zeros(A.shape[0])
    y = np.empty((n, 6))
    for k in range(n):
        y[k] = sub.C_arc @ x
        x = A @ x + Bd @ w[k]
    res: dict[str, Any] = {"t": run.t, "terms": {}}
    for i, term in enumerate(ctl.ARC_TERMS):
        nl = run.signals[term] - pm.q0[term]
        dyn = float(np.sqrt(np.mean(nl**2)))
        diff = float(np.sqrt(np.mean((nl - y[:, i]) ** 2)))
        res["terms"][term] = {
            "nonlinear": nl,
            "linear": y[:, i],
            "rms_dynamic": dyn,
            "rms_difference": diff,
            "relative": diff / dyn if dyn else 0.0,
        }
    return res
