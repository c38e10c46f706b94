"""The ARC weight study (spec Section 4.2.2, Eq. 82-83, Table 17).

N runs, each over its own ISO 8608 random road; per run the normalized energies
E*_i = ∫ q*_i² dt of the nine ARC displacements (Eq. 80, 82) and the weights
w_i = E*_i / min_j E*_j (Eq. 83); over the runs the mean, standard deviation and
coefficient of variation of every weight, and which term had the minimum energy how often.

Conditions (:class:`WeightsParameters`)
--------------------------------------
From the spec: 25 m/s (its random-road run, Section 3.12: U_0 = 25 m/s), the
rear-right passenger (Section 5.4: "the passenger is sitting in the rear right seat"),
one-way coupling (the passenger driven by the seat-track motion of
a car run, as the dissertation did), a new random road per run (Section 4.2.2).
Where the spec is silent (assumed, configurable):

* road class B (ISO 8608 "good", the usual class of a highway driven at 90 km/h);
  the weights are ratios and barely depend on the class for a near-linear model;
* 10 s per run (250 m of road at 25 m/s; ten periods of the ~1 Hz body bounce, so that
  E* is dominated by the ride and not by the 0.4-0.8 s fade-in of the road);
* one road per run, both tracks, seeded with the runner's per-run seed (study seed 0);
* energies from t = 0 (the spec integrates from 0, Eq. 81-82), time-domain sums
  (identical to Parseval's frequency-domain form, tests/test_arc.py).

Each run raises :class:`~ridecomfort_mj.studies.runner.DivergenceError` on MuJoCo
warnings in the car, non-finite signals, or a disc deflection beyond
:data:`DEFLECTION_LIMITS`.

Stepper and executor (issue 21, docs/speed.md "One-process weight batches")
--------------------------------------------------------------------------
The passenger is stepped by RK4 at the model's step (``stepper="rk4"``) or by the
exponential-Euler stepper at :data:`ETD_TIMESTEP` (``"etd"``). ``"auto"`` (default) runs
:func:`stepper_check` (ETD against RK4 at h / 8 on the study's own road: its class and
PSD scale, a :data:`STEPPER_CHECK_DURATION` s record) and takes ETD only if it passes
(largest change <= 0.3 %), RK4 otherwise. The runs are keyed by the resolved stepper, so
RK4 and ETD runs never mix in a run folder. The default executor ``backend="batch"`` is
one process: the cars of :data:`BATCH_SIZE` runs at a time through
:func:`ridecomfort_mj.vehicle.run_many` (one ``mujoco.rollout`` call on threads, each car
bit-identical to :func:`ridecomfort_mj.vehicle.run`), then their passengers one by one;
the process pool and Dask (``"processes"``, ``"dask"``, ``scheduler=``) stay for
clusters and give the same numbers.
"""

from __future__ import annotations

import dataclasses
import functools
import json
import math
import numbers
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, ClassVar

from ridecomfort_mj import passenger, scene, vehicle
from ridecomfort_mj import road as road_mod
from ridecomfort_mj.errors import DivergenceError
from ridecomfort_mj.io import dataclass_from_dict
from ridecomfort_mj.metrics import arc
from ridecomfort_mj.passenger.model import (
    NECK_READINGS,
    neck_deflections,
    neck_setting,
)
from ridecomfort_mj.passenger.parameters import (
    DEFAULT_PRESET,
    PassengerParameters,
    passenger_preset,
)
from ridecomfort_mj.plotting import weights as weights_plot
from ridecomfort_mj.results import Result, value
from ridecomfort_mj.settings import setting
from ridecomfort_mj.studies import runner
from ridecomfort_mj.studies import timestep as timestep_check

STUDY = "weights"
#: Modules a worker process imports before its first run (see runner._preload_of).
WORKER_PRELOAD = runner.RIDE_WORKER_PRELOAD
SEATS = ("fl", "fr", "rl", "rr")
#: Largest |q| accepted for the disc deflections (absolute, static part included) before a
#: run counts as runaway. Assumed: the lumbar discs are ~9-11 mm thick (ARCHITECTURE,
#: Tables 10-11), so 10 mm of axial compression (or extension), 50 mm of shear or 1 rad of
#: bending lies outside anything the small-motion disc model can describe.
DEFLECTION_LIMITS = {"axial": 0.010, "shear": 0.050, "rotary": 1.0}
#: Passenger steppers of the study (module docstring).
STEPPERS = ("auto", "rk4", "etd")
#: ETD step [s]: 2 ms, where ETD stays within 0.25 % of RK4 at h / 8 on classes A-D
#: (docs/speed.md section 6; 152x real time in the issue's C prototype).
ETD_TIMESTEP = 2e-3
#: Record of the stepper check [s]: the 6 s of docs/speed.md's validation table.
STEPPER_CHECK_DURATION = 6.0
#: Seed of the stepper check's road (any seed draws the same G_d(n0); the phases differ).
STEPPER_CHECK_SEED = 0
#: Executors of :func:`run`: the one-process batch and the runner's backends.
BACKENDS = ("batch", *runner.BACKENDS)
#: Runs whose cars go through one ``vehicle.run_many`` call (assumed: enough to keep two
#: rollout threads busy, few enough that the car records of a batch stay ~100 MB).
BATCH_SIZE = 8


@dataclass(frozen=True)
class WeightsParameters:
    """Conditions of the weight study (see the module docstring for sources).

    Attributes
    ----------
    speed : float
        Car speed [m/s], in (0, 70]; 25, spec Section 3.12.
    duration : float
        Simulated time per run [s], in [1, 600]; assumed 10.
    road_class : str
        ISO 8608 class A..H; assumed B.
    psd_scale : float
        Multiplier on the class's G_d(n0) [-]; 1 = the class mean.
    seat : {"fl", "fr", "rl", "rr"}
        Seat track of the passenger; rear right, spec Chapter 5.
    passenger : str or dict
        A preset name or PassengerParameters fields.
    vehicle : dict or None
        VehicleParameters fields; None = Table 13.
    neck_deflection : {"interface", "joint"}
        Reading of the ARC neck terms' deflections.
    stepper : {"auto", "rk4", "etd"}
        Passenger stepper (module docstring).
    timestep : float or None
        ETD step [s]; None = :data:`ETD_TIMESTEP`.

    The fields with a setting are the options of ``study weights`` (``road_class`` is
    ``--road``).
    """

    #: m/s; spec Section 3.12 random-road run (U_0 = 25 m/s)
    speed: float = setting(25.0, unit="m/s", doc="car speed")
    #: s per run; assumed (module docstring)
    duration: float = setting(10.0, unit="s", doc="simulated time per run")
    #: ISO 8608 class; assumed
    road_class: str = setting(
        "B", flag="--road", old="--road-class", metavar="ROAD", doc="ISO 8608 class A..H"
    )
    psd_scale: float = 1.0  #: multiplier on the class's G_d(n0) [-]; 1 = the class mean
    seat: str = "rr"  #: rear right; spec Chapter 5 (LQR run over a random road)
    #: passenger preset name (docs/passenger.md, "Presets"), or the fields of a
    #: PassengerParameters (``io.params_dict``, from a ``--passenger FILE`` /
    #: ``--seat-params FILE``)
    passenger: str | dict = DEFAULT_PRESET
    #: None = Table 13, or the fields of a VehicleParameters (from ``--vehicle FILE``)
    vehicle: dict | None = None
    #: reading of the neck's deflections (ARC's Neck terms): "interface" (the spec's,
    #: between the Table 11 interface points) or "joint" (the chain's joint coordinates)
    neck_deflection: str = neck_setting()
    #: passenger stepper: "auto" (ETD where :func:`stepper_check` passes, else RK4),
    #: "rk4" (the model's step) or "etd" (module docstring)
    stepper: str = setting(
        "auto",
        choices=STEPPERS,
        doc="passenger stepper; auto: ETD at 2 ms where its check on the study's road passes",
    )
    #: ETD step [s] (None: :data:`ETD_TIMESTEP`); not used by RK4
    timestep: float | None = None

    def validate(self) -> WeightsParameters:
        """Check every field (raises StudyInputError saying what is allowed); returns self."""
        if not (
            isinstance(self.speed, (int, float))
            and math.isfinite(self.speed)
            and 0 < self.speed <= 70
        ):
            raise runner.StudyInputError(
                f"speed must be a number in (0, 70] m/s, got {self.speed!r}"
            )
        if not (
            isinstance(self.duration, (int, float))
            and math.isfinite(self.duration)
            and 1.0 <= self.duration <= 600
        ):
            raise runner.StudyInputError(
                f"duration must be a number of seconds in [1, 600] "
                f"(at least one running-r.m.s. window), got {self.duration!r}"
            )
        road_mod.road_name(
            self.road_class,
            road_mod.ISO8608_CLASSES,
            what="road class",
            error=runner.StudyInputError,
        )
        if not (
            isinstance(self.psd_scale, (int, float))
            and math.isfinite(self.psd_scale)
            and self.psd_scale > 0
        ):
            raise runner.StudyInputError(
                f"psd_scale must be a positive number, got {self.psd_scale!r}"
            )
        if self.seat not in SEATS:
            raise runner.StudyInputError(
                f"seat must be one of {', '.join(SEATS)}, got {self.seat!r}"
            )
        if self.neck_deflection not in NECK_READINGS:
            raise runner.StudyInputError(
                f"neck_deflection must be one of {', '.join(NECK_READINGS)}, "
                f"got {self.neck_deflection!r}"
            )
        if self.stepper not in STEPPERS:
            raise runner.StudyInputError(
                f"stepper must be one of {', '.join(STEPPERS)}, got {self.stepper!r}"
            )
        if self.timestep is not None and not (
            isinstance(self.timestep, (int, float))
            and math.isfinite(self.timestep)
            and 0 < self.timestep <= 0.01
        ):
            raise runner.StudyInputError(
                f"timestep must be a number of seconds in (0, 0.01] (the ETD step), "
                f"got {self.timestep!r}"
            )
        passenger_parameters(self.passenger)  # ParameterError listing the valid presets
        vehicle_parameters(self.vehicle)
        return dataclasses.replace(
            self,
            speed=float(self.speed),
            duration=float(self.duration),
            road_class=str(self.road_class).upper(),
            psd_scale=float(self.psd_scale),
            timestep=None if self.timestep is None else float(self.timestep),
        )


# ---------------------------------------------------------------------------------------
# shared by the Chapter 4 studies: a scaled road and one ride (car, then passenger)
# ---------------------------------------------------------------------------------------


def scaled_iso8608(road_class: str, length: float, *, seed: int, psd_scale: float = 1.0):
    """ISO 8608 road of `road_class` with its PSD level G_d(n0) multiplied by `psd_scale`.

    The synthesis is linear in the amplitudes, so scaling the heights of
    :func:`ridecomfort_mj.road.iso8608` by sqrt(psd_scale) gives exactly the profile of
    G_d(n0) = psd_scale · G_d,class(n0) with the same phases: a continuous roughness scale
    (psd_scale = 4 is one ISO class up).

    Parameters
    ----------
    road_class : str
        ISO 8608 class A..H (case-insensitive).
    length : float
        Road length [m].
    seed : int
        Seed of the random phases (the same seed gives the same phases at every scale).
    psd_scale : float
        Multiplier on the class's G_d(n0) [-]; the heights scale by its square root.

    Returns
    -------
    RoadProfile
        The scaled profile, named with its G_d(n0) [m^3] and the ISO class that holds it.

    Raises
    ------
    ParameterError
        An unknown road class.

    Examples
    --------
    Four times the PSD doubles every height, and class B's G_d(n0) = 64e-6 m^3 (ISO 8608)
    becomes 256e-6 m^3, class C's:

    >>> import numpy as np
    >>> a = scaled_iso8608("B", 50.0, seed=1)
    >>> b = scaled_iso8608("B", 50.0, seed=1, psd_scale=4.0)
    >>> bool(np.allclose(b.z_left, 2 * a.z_left))
    True
    >>> b.name
    'ISO 8608 class B x 4 (G_d(n0) = 0.000256 m^3, class C), seed 1'
    """
    road_class = road_mod.road_name(road_class, road_mod.ISO8608_CLASSES, what="road class")
    base = road_mod.iso8608(road_class, length, seed=seed)
    a = math.sqrt(psd_scale)
    gd0 = psd_scale * road_mod.class_gd0(road_class)
    return dataclasses.replace(
        base,
        z_left=base.z_left * a,
        z_right=base.z_right * a,
        name=f"ISO 8608 class {road_class} x {psd_scale:.6g} (G_d(n0) = {gd0:.4g} m^3, "
        f"class {road_mod.classify(gd0)}), seed {seed}",
    )


def passenger_parameters(spec: str | dict = DEFAULT_PRESET):
    """The PassengerParameters of a study's ``passenger`` field: a preset name or the
    fields of a PassengerParameters (ParameterError for an unknown name or field)."""
    if isinstance(spec, dict):
        return dataclass_from_dict(PassengerParameters, spec)
    return passenger_preset(spec)


def vehicle_parameters(spec: dict | None = None):
    """The VehicleParameters of a study's ``vehicle`` field (None: Table 13).

    Parameters
    ----------
    spec : dict or None
        VehicleParameters fields in SI (fields left out keep Table 13's values).

    Returns
    -------
    VehicleParameters

    Raises
    ------
    ParameterError
        An unknown field (the message lists the known ones) or a value out of range.

    Examples
    --------
    >>> v = vehicle_parameters({"total_mass": 1500.0})
    >>> v.total_mass, v.wheelbase == vehicle_parameters().wheelbase
    (1500.0, True)
    """
    return (
        vehicle.VehicleParameters()
        if spec is None
        else dataclass_from_dict(vehicle.VehicleParameters, spec)
    )


@functools.lru_cache(maxsize=4)
def _passenger_model(key: str):
    return passenger.load(passenger_parameters(json.loads(key)))


def passenger_model(spec: str | dict = DEFAULT_PRESET):
    """The passenger of `spec` (see :func:`passenger_parameters`) at equilibrium, loaded once
    per process."""
    return _passenger_model(json.dumps(spec, sort_keys=True))


def check_car(car) -> None:
    """DivergenceError if a car run's signals are not finite."""
    runner.check_signals(
        {
            "cg_acc": car.cg_acc,
            "angvel": car.angvel,
            **{f"seat_track_acc_{s}": a for s, a in car.seat_track_acc.items()},
        },
        t=car.t,
        what="car signal",
    )


def car_run(road, *, speed: float, duration: float, vehicle_spec: dict | None = None):
    """Car alone over `road` (`vehicle_spec`: see :func:`vehicle_parameters`);
    DivergenceError on MuJoCo warnings or non-finite signals.

    Parameters
    ----------
    road : RoadProfile
        The road.
    speed : float
        Car speed [m/s].
    duration : float
        Simulated time [s].
    vehicle_spec : dict or None
        VehicleParameters fields (None: Table 13).

    Returns
    -------
    CarRun

    Raises
    ------
    DivergenceError
        MuJoCo warnings or non-finite signals in the car run.
    """
    # vehicle.run checks MuJoCo's warnings after every chunk (DivergenceError); without a
    # per-step hook it steps in C (mujoco.rollout with the native tyre callback)
    car = vehicle.run(road, speed=speed, duration=duration, params=vehicle_parameters(vehicle_spec))
    check_car(car)
    return car


def stepper_options(stepper: str = "rk4", timestep: float | None = None) -> dict:
    """The keyword arguments of ``passenger.drive`` for a resolved stepper.

    Parameters
    ----------
    stepper : {"rk4", "etd"}
    timestep : float, optional
        The ETD step [s] (default :data:`ETD_TIMESTEP`).

    Returns
    -------
    dict
        None for RK4 (the call of before), ``stepper`` and ``timestep`` for ETD.

    Examples
    --------
    >>> stepper_options("rk4")
    {}
    >>> stepper_options("etd")
    {'stepper': 'etd', 'timestep': 0.002}
    """
    if stepper == "rk4":
        return {}
    return {"stepper": stepper, "timestep": ETD_TIMESTEP if timestep is None else timestep}


def passenger_run(
    car,
    seat: str,
    preset: str | dict = DEFAULT_PRESET,
    *,
    stepper: str = "rk4",
    timestep: float | None = None,
):
    """One-way passenger run from a car run, stepped by `stepper` ("rk4" or "etd" at
    `timestep` [s], see :func:`stepper_options`); DivergenceError on non-finite or runaway.

    Parameters
    ----------
    car : CarRun
        The car run whose seat-track motion drives the passenger.
    seat : {"fl", "fr", "rl", "rr"}
        The seat track.
    preset : str or dict
        A passenger preset name or PassengerParameters fields.
    stepper : {"rk4", "etd"}
        The passenger's stepper.
    timestep : float or None
        The ETD step [s] (None: :data:`ETD_TIMESTEP`).

    Returns
    -------
    tuple of (PassengerModel, DrivenRun)
        The passenger at equilibrium and its run.

    Raises
    ------
    DivergenceError
        A non-finite disc deflection, or one beyond :data:`DEFLECTION_LIMITS`.
    """
    pm = passenger_model(preset)
    dr = scene.run_one_way(pm, car, seat, **stepper_options(stepper, timestep))
    defl = {
        f"{d}_{k}": dr.signals[f"{d}_{k}"]
        for d in passenger.DISCS
        for k in passenger.DISC_DIRECTIONS
    }
    limits = {name: DEFLECTION_LIMITS[name.rsplit("_", 1)[1]] for name in defl}
    runner.check_signals(defl, limits=limits, t=dr.t, what="disc deflection")
    return pm, dr


def study_road(p: WeightsParameters, seed: int, duration: float | None = None):
    """The seeded road of one run (long enough for `duration` [s], default the run's)."""
    d = p.duration if duration is None else duration
    length = vehicle.required_road_length(p.speed, d, vehicle_parameters(p.vehicle))
    return scaled_iso8608(p.road_class, length, seed=seed, psd_scale=p.psd_scale)


def _resolved(p: WeightsParameters) -> tuple[str, float | None]:
    """(stepper, timestep) of resolved parameters ("auto" is resolved by :func:`run`)."""
    if p.stepper == "auto":
        raise runner.StudyInputError(
            'stepper "auto" is resolved by weights.run (stepper_check); a run needs "rk4" or "etd"'
        )
    return p.stepper, p.timestep


def ride(p: WeightsParameters, seed: int):
    """Road (seeded), car, one-way passenger: returns (road, car run, passenger model, driven
    run)."""
    stepper, h = _resolved(p)
    road = study_road(p, seed)
    car = car_run(road, speed=p.speed, duration=p.duration, vehicle_spec=p.vehicle)
    pm, dr = passenger_run(car, p.seat, p.passenger, stepper=stepper, timestep=h)
    return road, car, pm, dr


# ---------------------------------------------------------------------------------------
# the stepper check
# ---------------------------------------------------------------------------------------


@functools.lru_cache(maxsize=8)
def _stepper_check(key: str, h: float) -> timestep_check.Convergence:
    p = WeightsParameters(**json.loads(key))
    road = study_road(p, STEPPER_CHECK_SEED, STEPPER_CHECK_DURATION)
    label = f"weights: ETD on {road.name}, {p.seat} seat, {STEPPER_CHECK_DURATION:g} s"
    try:
        car = car_run(road, speed=p.speed, duration=STEPPER_CHECK_DURATION, vehicle_spec=p.vehicle)
        st = scene.seat_motion(car, p.seat)
        inp = passenger.SeatTrackInput(st.t - st.t[0], st.W_s, st.U_s, st.omega_p)
        return timestep_check.check_stepper_against_reference(
            h, inp, passenger_model(p.passenger), stepper="etd", label=label
        )
    except DivergenceError as exc:  # the car or the RK4 reference diverged
        return timestep_check.Convergence(
            label, h, h / timestep_check.ETD_REFERENCE_DIVISOR, {}, diverged=str(exc)
        )


def stepper_check(p: WeightsParameters, timestep: float = ETD_TIMESTEP):
    """ETD at `timestep` [s] against RK4 at `timestep` / 8 on the study's own road.

    The road is the study's (its class times its PSD scale: every run draws this
    G_d(n0), only the phases differ), seed :data:`STEPPER_CHECK_SEED`, a
    :data:`STEPPER_CHECK_DURATION` s record at the study's speed, seat, passenger and
    vehicle (:func:`ridecomfort_mj.studies.timestep.check_stepper_against_reference`:
    ARC, the 24 disc r.m.s. and two a_w, after 1 s). Computed once per process and
    conditions.

    Parameters
    ----------
    p : WeightsParameters
    timestep : float
        The ETD step [s].

    Returns
    -------
    ridecomfort_mj.studies.timestep.Convergence
        ``.passes`` when the largest change is below 0.3 %; ``.diverged`` names a failure.
    """
    p = p.validate()
    fields = dataclasses.asdict(dataclasses.replace(p, stepper="rk4", timestep=None))
    return _stepper_check(json.dumps(fields, sort_keys=True), float(timestep))


def resolve_stepper(p: WeightsParameters) -> tuple[WeightsParameters, dict]:
    """`p` with its stepper resolved ("auto" -> "etd" if :func:`stepper_check` passes, else
    "rk4"), and the JSON record of the choice (``weights.json`` key ``stepper``).

    Parameters
    ----------
    p : WeightsParameters

    Returns
    -------
    (WeightsParameters, dict)
        Parameters with stepper "rk4" (timestep None) or "etd" (its timestep), and
        ``{"stepper", "timestep_s", "chosen_by", "check"}``.
    """
    p = p.validate()
    if p.stepper == "rk4":
        h_rk4 = float(passenger_model(p.passenger).model.opt.timestep)
        return dataclasses.replace(p, timestep=None), {
            "stepper": "rk4",
            "timestep_s": h_rk4,
            "chosen_by": "option",
            "check": None,
        }
    h = ETD_TIMESTEP if p.timestep is None else p.timestep
    check = stepper_check(p, h)
    use_etd = p.stepper == "etd" or check.passes
    chosen = "etd" if use_etd else "rk4"
    q = dataclasses.replace(p, stepper=chosen, timestep=h if use_etd else None)
    return q, {
        "stepper": chosen,
        "timestep_s": h if use_etd else float(passenger_model(p.passenger).model.opt.timestep),
        "chosen_by": "option" if p.stepper == "etd" else "check",
        "check": check.to_json(),
    }


# ---------------------------------------------------------------------------------------
# the runs: one at a time (runner backends) or in batches (one process)
# ---------------------------------------------------------------------------------------


def run_value(p: WeightsParameters, road, car, seed: int) -> dict:
    """What one run stores, from its road (seeded `seed`) and car run: energies, weights,
    minimum term."""
    check_car(car)
    stepper, h = _resolved(p)
    pm, dr = passenger_run(car, p.seat, p.passenger, stepper=stepper, timestep=h)
    signals, q0 = neck_deflections(pm.model, dr.signals, pm.q0, p.neck_deflection)
    e = arc.energies(dr.t, signals, q0, names=arc.ARC_TERMS_9)
    w, k_min = arc.arc_weights(e)
    return {
        "road": road.name,
        "road_seed": seed,
        "energies": e,
        "weights": w,
        "min_energy_term": k_min,
        "neck_deflection": p.neck_deflection,
        "q0": {k: q0[k] for k in arc.ARC_TERMS_9},
    }


def weights_run(params: dict, index: int, seed: int) -> dict:
    """One run of the study (runner entry point): energies, weights, minimum term."""
    p = WeightsParameters(**params)
    _resolved(p)
    road = study_road(p, seed)
    car = car_run(road, speed=p.speed, duration=p.duration, vehicle_spec=p.vehicle)
    return run_value(p, road, car, seed)


class BatchRuns:
    """A runner run function (``fn(params, index, seed)``) that computes the cars of
    :data:`BATCH_SIZE` pending runs at a time through ``vehicle.run_many`` (bit-identical
    to ``vehicle.run``) and each passenger when its run is asked for.

    If a batch's rollout fails (a warning or a reset in any of its runs), its cars are
    made one by one, so that only the failing run fails, with the message of the
    one-at-a-time path. A batch's car wall time is counted in its first run's file.

    Parameters
    ----------
    p : WeightsParameters
        Resolved parameters (stepper "rk4" or "etd").
    pending : sequence of (index, seed)
        The runs to compute, in the order the runner asks for them.
    nthread : int, optional
        Rollout threads (``vehicle.run_many``'s default: the usable CPUs).
    size : int
        Runs per batch.
    """

    def __init__(
        self,
        p: WeightsParameters,
        pending: Sequence[tuple[int, int]],
        *,
        nthread: int | None = None,
        size: int = BATCH_SIZE,
    ):
        self.p, self.nthread, self.size = p, nthread, max(1, int(size))
        self.order = [int(i) for i, _ in pending]
        self.seeds = {int(i): int(s) for i, s in pending}
        self.cars: dict[int, tuple[Any, Any]] = {}
        self.n_batches = 0

    def _load(self, index: int) -> None:
        k = self.order.index(index)
        chunk = [i for i in self.order[k : k + self.size] if i not in self.cars]
        p = self.p
        roads = [study_road(p, self.seeds[i]) for i in chunk]
        vp = vehicle_parameters(p.vehicle)
        try:
            cars: list[Any] = vehicle.run_many(
                roads, speed=p.speed, duration=p.duration, params=vp, nthread=self.nthread
            )
        except DivergenceError:
            cars = []
            for r in roads:
                try:
                    cars.append(
                        car_run(r, speed=p.speed, duration=p.duration, vehicle_spec=p.vehicle)
                    )
                except Exception as exc:  # the run's own failure, raised when it is asked for
                    cars.append(exc)
        self.n_batches += 1
        self.cars.update({i: (r, c) for i, r, c in zip(chunk, roads, cars)})

    def __call__(self, params: dict, index: int, seed: int) -> dict:
        if seed != self.seeds.get(index):  # not foreseen by pending_runs: on its own
            return weights_run(params, index, seed)
        if index not in self.cars:
            self._load(index)
        road, car = self.cars.pop(index)
        if isinstance(car, BaseException):
            raise car
        return run_value(self.p, road, car, seed)


def pending_runs(
    p: WeightsParameters, n_runs: int, *, seed: int, out: str | Path, retry_failed: bool = False
) -> list[tuple[int, int]]:
    """(index, seed) of the runs that have no valid result file in `out` (those the
    runner will compute), by the runner's keys and checks."""
    params = json.loads(runner.canonical_json(dataclasses.asdict(p)))
    code = runner.code_version()
    runs_dir = Path(out) / runner.RUNS_DIR
    todo = []
    for i in range(n_runs):
        s = runner.run_seed(seed, i)
        path = runs_dir / f"{runner.run_key(STUDY, params, i, s, code)}.json"
        try:
            rec = runner.read_run_file(path, study=STUDY, params=params, index=i, seed=s, code=code)
        except (OSError, ValueError):
            todo.append((i, s))
            continue
        if rec["status"] == "failed" and retry_failed:
            todo.append((i, s))
    return todo


# ---------------------------------------------------------------------------------------
# the result
# ---------------------------------------------------------------------------------------


def summarize(result: runner.StudyResult) -> dict:
    """Statistics of the weights over the successful runs (the Table 17 layout).

    Parameters
    ----------
    result : StudyResult
        The runner's result; each successful run's value holds ``energies`` (E*_i, Eq. 82
        [s]), ``weights`` (w_i = E*_i / min_j E*_j, Eq. 83 [-]) and ``min_energy_term``.

    Returns
    -------
    dict
        The fields of :class:`WeightsResult` that depend on the runs only (``terms``,
        ``mean``, ``std``, ``cv_pct``, ``min_energy_term_counts``, ``n_runs``,
        ``n_used``, ``failed_runs``, ``note``, ``weights_stats``,
        ``relative_to_L5S1_axial``, ``energies_stats``, ``q0``, ``neck_deflection``,
        ``per_run``).

    Examples
    --------
    Two toy runs whose energies are E*_i = c (i + 1), i the term's index: the minimum is
    the first term in both, so every weight is i + 1 whatever c, with zero spread:

    >>> from ridecomfort_mj.metrics import arc
    >>> from ridecomfort_mj.studies import runner
    >>> def toy(index, c):
    ...     e = {k: c * (i + 1) for i, k in enumerate(arc.ARC_TERMS_9)}
    ...     w, k_min = arc.arc_weights(e)
    ...     value = {"energies": e, "weights": w, "min_energy_term": k_min}
    ...     return runner.RunResult(index, 0, "k", True, value, None, 0.0, False)
    >>> res = runner.StudyResult(
    ...     "weights", {}, 0, 2, (toy(0, 1.0), toy(1, 3.0)), "code", "serial", 1, 0.0
    ... )
    >>> s = summarize(res)
    >>> s["mean"]
    [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0]
    >>> s["std"][8], s["min_energy_term_counts"]["L5S1_axial"], s["n_used"]
    (0.0, 2, 2)
    """
    terms = list(arc.ARC_TERMS_9)
    vals = result.values()
    stats = {k: runner.summary_stats([v["weights"][k] for v in vals]) for k in terms}
    # the spec's normalization in Eq. 84 (w_aL5S1 = 1): weights relative to L5S1_axial
    rel = {
        k: runner.summary_stats([v["energies"][k] / v["energies"]["L5S1_axial"] for v in vals])
        for k in terms
    }
    estats = {k: runner.summary_stats([v["energies"][k] for v in vals]) for k in terms}
    counts = {k: 0 for k in terms}
    for v in vals:
        counts[v["min_energy_term"]] += 1
    return {
        "terms": terms,
        "mean": [stats[k]["mean"] for k in terms],
        "std": [stats[k]["std"] for k in terms],
        "cv_pct": [stats[k]["cv_pct"] for k in terms],
        "min_energy_term_counts": counts,
        "n_runs": result.n_runs,
        "n_used": len(vals),
        "failed_runs": result.failed_runs(),
        "note": (
            "statistics over the successful runs only; failed runs are listed in "
            "failed_runs and not averaged"
            if result.failed
            else "all runs succeeded"
        ),
        "weights_stats": stats,
        "relative_to_L5S1_axial": {
            "mean": [rel[k]["mean"] for k in terms],
            "std": [rel[k]["std"] for k in terms],
            "cv_pct": [rel[k]["cv_pct"] for k in terms],
            "eq84_printed": [arc.EQ84_WEIGHTS.get(k) for k in terms],
        },
        "energies_stats": estats,
        # the passenger's static deflections (Eq. 80's q0), the same in every run
        "q0": vals[0].get("q0") if vals else None,
        "neck_deflection": vals[0].get("neck_deflection") if vals else None,
        "per_run": [
            {
                "index": r.index,
                "seed": r.seed,
                "min_energy_term": r.value["min_energy_term"],
                "weights": r.value["weights"],
                "energies": r.value["energies"],
            }
            for r in result.succeeded
            if r.value is not None  # (all: an ok run's value is its dict)
        ],
    }


CONDITIONS = {
    "coupling": "one-way (passenger driven by the car's seat-base motion, spec Ch. 4)",
    "energies": "Eq. 82 time-domain sums from t = 0, Eq. 83 weights",
    "spec_sources": "speed: spec Section 3.12 (U_0 = 25 m/s); seat: Chapter 5 (rear right); "
    "N = 100: Section 4.2.2",
    "assumed": "road class, duration, seeds: ridecomfort_mj/studies/weights.py docstring",
}


@dataclass(frozen=True, eq=False)
class WeightsResult(Result):
    """The weight study (``weights.json``; the keys of before, plus ``stepper``).

    Statistics over the successful runs (Table 17 layout: one entry per ARC term of
    ``terms``); weights are ratios of energies (Eq. 83), dimensionless.

    Every field is written under its own name in ``weights.json``.

    Attributes
    ----------
    terms : list of str
        The nine ARC terms (``arc.ARC_TERMS_9``), the order of ``mean``, ``std``, ``cv_pct``.
    mean : list of float or None
        Mean weight w_i = E*_i / min_j E*_j per term (Eq. 83) [-]; None with no run.
    std : list of float or None
        Sample standard deviation (ddof=1) of each weight [-].
    cv_pct : list of float or None
        Coefficient of variation of each weight [%].
    min_energy_term_counts : dict of str to int
        Per term, the runs in which its E*_i was the minimum (its weight 1).
    n_runs : int
        Runs asked for.
    n_used : int
        Runs that succeeded; every statistic is over these only.
    failed_runs : list of dict
        Index, seed and error of each failed run (never averaged in).
    note : str
        Whether the statistics cover every run.
    weights_stats : dict of str to dict
        Per term, :func:`~ridecomfort_mj.studies.runner.summary_stats` of w_i [-].
    relative_to_L5S1_axial : dict
        ``mean``, ``std``, ``cv_pct`` of E*_i / E*_L5S1_axial (Eq. 84's normalization,
        w_aL5S1 = 1) [-], with ``eq84_printed`` the spec's printed weights.
    energies_stats : dict of str to dict
        Per term, the statistics of E*_i = ∫ q*_i² dt (Eq. 82) [s].
    q0 : dict of str to float or None
        The static deflections of Eq. 80 [m; rad for rotary terms], the same in every run.
    neck_deflection : {"interface", "joint"} or None
        The reading of the neck terms.
    per_run : list of dict
        Per successful run: index, seed, minimum term, weights [-], energies [s].
    complete : bool
        True if every run asked for has a result (false after ``max_new_runs``).
    missing_runs : list of int
        Indices of the runs not yet run.
    parameters : dict
        The :class:`WeightsParameters` used (SI), its stepper resolved.
    seed : int
        The study seed.
    provenance : dict
        The runner's record (code version, backend, runs computed and reused).
    versions : dict
        Versions of the code and its dependencies.
    conditions : dict
        The study's conditions and their sources (:data:`CONDITIONS`).
    stepper : dict
        The passenger stepper, its step ``timestep_s`` [s], how it was chosen and its check.
    wall_s_total : float
        Wall time of the call [s].
    command : str or None
        The command line (set by the command).
    parameter_files : dict or None
        The parameter files used and their copies (set by the command).
    """

    json_name: ClassVar[str] = "weights.json"

    terms: list[str] = value(doc="the nine ARC terms (arc.ARC_TERMS_9)")
    mean: list[float | None] = value(unit="1", doc="mean weight w_i per term")
    std: list[float | None] = value(unit="1", doc="sample standard deviation per term")
    cv_pct: list[float | None] = value(unit="%", doc="coefficient of variation per term")
    min_energy_term_counts: dict[str, int] = value(unit="1", doc="runs with E*_i the minimum")
    n_runs: int = value(unit="1")
    n_used: int = value(unit="1", doc="successful runs, the ones averaged")
    failed_runs: list[Any] = value(doc="index, seed and error of each failed run")
    note: str = value()
    weights_stats: dict[str, Any] = value(unit="1")
    relative_to_L5S1_axial: dict[str, Any] = value(unit="1", doc="E*_i / E*_L5S1_axial")
    energies_stats: dict[str, Any] = value(unit="s", doc="E* of Eq. 82 (normalised by q0^2)")
    q0: dict[str, float] | None = value(unit="m, rad", doc="static deflections (Eq. 80)")
    neck_deflection: str | None = value()
    per_run: list[Any] = value()
    complete: bool = value()
    missing_runs: list[int] = value()
    parameters: dict[str, Any] = value(doc="WeightsParameters, stepper resolved")
    seed: int = value()
    provenance: dict[str, Any] = value()
    versions: dict[str, Any] = value()
    conditions: dict[str, Any] = value()
    stepper: dict[str, Any] = value(doc="the passenger stepper, its step and its check")
    wall_s_total: float = value(unit="s", doc="wall time of the study call")
    command: str | None = value(default=None)
    parameter_files: dict[str, Any] | None = value(default=None)

    def plot(self, folder: str | Path) -> list[Path]:
        """``weights.png`` (:func:`ridecomfort_mj.plotting.weights.plot_weights`) when a
        run succeeded; returns the paths written."""
        if not self.n_used:
            return []
        return [weights_plot.plot_weights(self, Path(folder) / "weights.png")]

    def summary(self) -> str:
        """The console text: the weights table, what was computed and the failures."""
        prov = self.provenance
        st = self.stepper
        lines = [weights_table(self)]
        lines.append(
            f"passenger stepper {st['stepper']} at {1e3 * st['timestep_s']:g} ms ({st['chosen_by']}"
            + (
                f": ETD vs RK4 at h/8 {100 * st['check']['worst_change']:.3g} % on "
                f"{st['check']['worst_figure']}"
                if st.get("check")
                else ""
            )
            + f"); backend {prov['backend']}"
        )
        lines.append(
            f"{prov['n_computed_this_call']} runs computed, {prov['n_reused']} reused, "
            f"{prov['n_failed']} failed, {len(prov['corrupted_result_files'])} corrupted "
            f"files recomputed; {self.wall_s_total:.1f} s"
        )
        lines += [f"FAILED: {f['error']}" for f in self.failed_runs]
        return "\n".join(lines)

    @property
    def exit_code(self) -> int:
        """1 if a run failed, else 0."""
        return 1 if self.failed_runs else 0


def weights_table(result) -> str:
    """The weights as a text table: term, mean, std, CV and minimum-energy runs.

    Parameters
    ----------
    result : WeightsResult
        Or any object with ``terms``, ``mean``, ``std``, ``cv_pct`` and
        ``min_energy_term_counts``.

    Returns
    -------
    str
        The table; ``-`` where a statistic is None.

    Examples
    --------
    >>> import types
    >>> r = types.SimpleNamespace(terms=["L5S1_axial", "Neck_shear"], mean=[1.0, 2.5],
    ...                           std=[0.0, None], cv_pct=[0.0, None],
    ...                           min_energy_term_counts={"L5S1_axial": 2, "Neck_shear": 0})
    >>> print(weights_table(r))
    term               mean        std    CV % min-E runs
    -----------------------------------------------------
    L5S1_axial        1.000      0.000     0.0          2
    Neck_shear        2.500          -       -          0
    """
    head = f"{'term':12s} {'mean':>10s} {'std':>10s} {'CV %':>7s} {'min-E runs':>10s}"
    lines = [head, "-" * len(head)]

    def f(v, fmt):
        return format(v, fmt) if v is not None else "-"

    for k, m, s, c in zip(result.terms, result.mean, result.std, result.cv_pct):
        lines.append(
            f"{k:12s} {f(m, '10.3f')} {f(s, '10.3f')} {f(c, '7.1f')} "
            f"{result.min_energy_term_counts[k]:10d}"
        )
    return "\n".join(lines)


# ---------------------------------------------------------------------------------------
# the study
# ---------------------------------------------------------------------------------------


def run(
    n_runs: int = 100,
    *,
    out: str | Path,
    seed: int = 0,
    params: WeightsParameters | None = None,
    backend: str = "batch",
    workers: int | None = None,
    scheduler: str | None = None,
    progress: bool | Callable = False,
    retry_failed: bool = False,
    max_new_runs: int | None = None,
) -> WeightsResult:
    """Run (or resume) the weight study; returns its result (not written).

    Parameters
    ----------
    n_runs : int
        Number of random roads (>= 1).
    out : path
        Study folder: the run files go to ``out/runs/`` and are reused by a later call.
    seed : int
        Study seed (run i: :func:`ridecomfort_mj.studies.runner.run_seed`).
    params : WeightsParameters, optional
        Conditions (default :class:`WeightsParameters`: the stepper chosen by its check).
    backend : {"batch", "processes", "dask", "serial"}
        ``"batch"`` (default): this process, cars in batches through ``vehicle.run_many``
        on `workers` rollout threads (default the usable CPUs); the others: the runner's
        (:func:`ridecomfort_mj.studies.runner.run_study`; `workers` processes).
    workers, scheduler, progress, retry_failed, max_new_runs
        As :func:`ridecomfort_mj.studies.runner.run_study`.

    Returns
    -------
    WeightsResult
    """
    t0 = time.perf_counter()
    if backend not in BACKENDS:
        raise runner.StudyInputError(f"unknown backend {backend!r}; allowed: {', '.join(BACKENDS)}")
    if isinstance(n_runs, bool) or not isinstance(n_runs, numbers.Integral) or n_runs < 1:
        raise runner.StudyInputError(f"number of runs must be an integer >= 1, got {n_runs!r}")
    if isinstance(seed, bool) or not isinstance(seed, numbers.Integral) or seed < 0:
        raise runner.StudyInputError(f"seed must be an integer >= 0, got {seed!r}")
    # batch with a scheduler address: its workers run the study (Dask)
    run_backend = {"batch": "serial" if scheduler is None else "dask"}.get(backend, backend)
    runner.validate_backend(run_backend, workers, scheduler)
    p, stepper = resolve_stepper(params or WeightsParameters())  # before keying the runs
    fn: Callable = weights_run
    if backend == "batch" and scheduler is None:
        pending = pending_runs(p, n_runs, seed=seed, out=out, retry_failed=retry_failed)
        if max_new_runs is not None:
            pending = pending[: max(0, int(max_new_runs))]
        fn = BatchRuns(p, pending, nthread=workers)
    res = runner.run_study(
        STUDY,
        fn,
        dataclasses.asdict(p),
        n_runs,
        seed=seed,
        out=out,
        backend=run_backend,
        workers=None if run_backend == "serial" else workers,
        scheduler=scheduler,
        progress=progress,
        retry_failed=retry_failed,
        max_new_runs=max_new_runs,
    )
    if run_backend == "serial" and backend == "batch":
        res = dataclasses.replace(res, backend="batch")
    return WeightsResult.from_dict(
        {
            **summarize(res),
            "complete": len(res.runs) == n_runs,
            "missing_runs": sorted(set(range(n_runs)) - {r.index for r in res.runs}),
            "parameters": dataclasses.asdict(p),
            "seed": seed,
            "provenance": res.provenance(),
            "versions": res.versions,
            "conditions": CONDITIONS,
            "stepper": stepper,
            "wall_s_total": time.perf_counter() - t0,
        }
    )
