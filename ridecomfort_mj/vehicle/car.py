"""The full car of the spec (Chapter 3): parameters, model, start, runs, checks.

* :class:`VehicleParameters` - Table 13 as a frozen dataclass with the derived quantities of
  Eq. 65-70 as properties; :class:`SeatTrackPositions` - the four seat-track sites.
* :func:`build_spec` / :func:`load_model` - ``mjcf/car/car.xml`` or ``scene.xml`` as an
  ``MjSpec`` with the parameters written in by MjSpec edits (so ``dataclasses.replace``
  sweeps need no XML), optionally with the road as a visual height field.
* :func:`set_initial_state` - Eq. 72 static deflections (built into the model's spring
  references and tyre free radii) and the Eq. 71 constant-speed start;
  :func:`solve_static_equilibrium` - the same solved numerically on any road.
* :func:`run` - one run with tyre forces from :class:`ridecomfort_mj.vehicle.tyre.TyreForces`,
  optional speed hold, steering delta(t) and wheel torques, recording named signals in a
  frozen :class:`CarRun`.
* :func:`natural_frequencies` - modes of the ``mjd_transitionFD`` linearisation.
* :class:`BicycleModel` - linear single-track model from the same parameters.

Frames: ISO 8855, x forward, y left, z up; world x is the distance along the road.
"""

from __future__ import annotations

import contextlib
import copy
import dataclasses
import math
import os
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import mujoco
import numpy as np
from mujoco import rollout as mj_rollout

from ridecomfort_mj import road as road_mod
from ridecomfort_mj.errors import DivergenceError, ParameterError
from ridecomfort_mj.progress import ProgressCallback
from ridecomfort_mj.simcheck import check_warnings
from ridecomfort_mj.vehicle import native
from ridecomfort_mj.vehicle.parameters import (
    SEATS,
    SeatTrackPositions,
    VehicleParameters,
)
from ridecomfort_mj.vehicle.tyre import CORNERS, TyreForces

MJCF_DIR = Path(__file__).resolve().parents[2] / "mjcf" / "car"


CAR_XML = MJCF_DIR / "car.xml"


SCENE_XML = MJCF_DIR / "scene.xml"


def build_spec(
    params: VehicleParameters | None = None,
    seats: SeatTrackPositions | None = None,
    *,
    scene: bool = True,
    road: road_mod.RoadProfile | None = None,
    road_x_range: tuple[float, float] | None = None,
) -> mujoco.MjSpec:
    """The car (``scene=False``: ``car.xml``; else ``scene.xml``) as an ``MjSpec``.

    All parameters are written in by MjSpec edits, so the result reflects ``params``
    and ``seats`` whatever the XML holds. ``road`` adds a visual height field.

    Parameters
    ----------
    params : VehicleParameters, optional
        Table 13 (default :class:`VehicleParameters()`).
    seats : SeatTrackPositions, optional
        Seat-track sites in the chassis frame [m] (default the four seats of Table 13).
    scene : bool
        With floor, light and cameras (``scene.xml``) or the car alone.
    road : RoadProfile, optional
        Drawn as a visual height field (no collision).
    road_x_range : (float, float), optional
        Extent of that height field along x [m].

    Returns
    -------
    mujoco.MjSpec
        Not compiled; :func:`load_model` compiles it.
    """
    p = VehicleParameters() if params is None else params
    st = SeatTrackPositions() if seats is None else seats
    spec = mujoco.MjSpec.from_file(str(SCENE_XML if scene else CAR_XML))
    spec.option.gravity = [0.0, 0.0, -p.gravity]
    ch = spec.body("chassis")
    ch.pos = [0.0, 0.0, p.cg_height]
    ch.mass = p.sprung_mass
    ch.inertia = [p.roll_inertia, p.pitch_inertia, p.yaw_inertia]
    for c in CORNERS:
        kn = spec.body(f"knuckle_{c}")
        kn.pos = p.wheel_centre(c).tolist()
        kn.mass = p.unsprung_mass - p.wheel_mass
        kn.inertia = [p.knuckle_inertia] * 3
        wh = spec.body(f"wheel_{c}")
        wh.mass = p.wheel_mass
        wh.inertia = [p.wheel_diametral_inertia, p.wheel_inertia, p.wheel_diametral_inertia]
        j = spec.joint(f"susp_{c}")
        j.stiffness = [p.spring(c), 0.0, 0.0]
        j.damping = [p.damper(c), 0.0, 0.0]
        j.springref = -p.suspension_preload(c)
        spec.geom(f"tyre_{c}").size = [p.wheel_radius, 0.1, 0.0]
        spec.site(f"seat_track_{c}").pos = list(getattr(st, c))
    _add_pose_sensors(spec)
    spec.tendon("arb_front").stiffness = [p.arb_rate_front, 0.0, 0.0]
    spec.tendon("arb_rear").stiffness = [p.arb_rate_rear, 0.0, 0.0]
    if road is not None:
        if scene:
            spec.delete(spec.geom("road_flat"))  # the flat placeholder strip
        road_mod.add_heightfield(spec, road, x_range=road_x_range)
    return spec


#: Pose sensors added by :func:`build_spec` (name -> (sensor type, body)): the body frames
#: (``xbody``: MuJoCo's xpos/xmat) a run records, so that runs stepped in C
#: (``mujoco.rollout``) need no per-step kinematics afterwards.
POSE_SENSORS = {
    "pos_chassis": ("FRAMEPOS", "chassis"),
    "xmat_chassis": ("FRAMEXAXIS", "chassis"),
    **{f"pos_wheel_{c}": ("FRAMEPOS", f"wheel_{c}") for c in CORNERS},
}


def _add_pose_sensors(spec: mujoco.MjSpec) -> None:
    for name, (kind, body) in POSE_SENSORS.items():
        if kind == "FRAMEXAXIS":  # the rotation matrix's three columns, as x, y, z axes
            for axis in "xyz":
                spec.add_sensor(
                    name=f"{name}_{axis}",
                    type=getattr(mujoco.mjtSensor, f"mjSENS_FRAME{axis.upper()}AXIS"),
                    objtype=mujoco.mjtObj.mjOBJ_XBODY,
                    objname=body,
                )
        else:
            spec.add_sensor(
                name=name,
                type=getattr(mujoco.mjtSensor, f"mjSENS_{kind}"),
                objtype=mujoco.mjtObj.mjOBJ_XBODY,
                objname=body,
            )


def load_model(
    params: VehicleParameters | None = None,
    seats: SeatTrackPositions | None = None,
    *,
    scene: bool = True,
    road: road_mod.RoadProfile | None = None,
    timestep: float | None = None,
    integrator: str | None = None,
) -> mujoco.MjModel:
    """Compiled car model (see :func:`build_spec`).

    Parameters
    ----------
    params, seats, scene, road
        As :func:`build_spec`.
    timestep : float, optional
        Overrides the XML's 1 ms [s].
    integrator : str, optional
        One of :data:`INTEGRATORS`, overriding the XML's implicitfast (docs/speed.md:
        timestep convergence).

    Returns
    -------
    mujoco.MjModel

    Raises
    ------
    ParameterError
        An unknown integrator or a timestep that is not positive.

    Examples
    --------
    A free chassis (7 qpos, 6 DOF), four suspensions, four spins and two steer hinges:

    >>> from ridecomfort_mj.vehicle import car
    >>> model = car.load_model(scene=False)
    >>> model.nq, model.nv, model.opt.timestep
    (17, 16, 0.001)
    """
    spec = build_spec(params, seats, scene=scene, road=road)
    if timestep is not None:
        if not (np.isfinite(timestep) and timestep > 0):
            raise ParameterError(f"timestep must be positive, got {timestep}")
        spec.option.timestep = timestep
    if integrator is not None:
        if integrator not in INTEGRATORS:
            raise ParameterError(
                f"integrator {integrator!r}: allowed are {', '.join(repr(k) for k in INTEGRATORS)}"
            )
        spec.option.integrator = INTEGRATORS[integrator]
    return spec.compile()


#: Integrators :func:`load_model` accepts, by name.
INTEGRATORS = {
    "implicitfast": mujoco.mjtIntegrator.mjINT_IMPLICITFAST,
    "RK4": mujoco.mjtIntegrator.mjINT_RK4,
    "Euler": mujoco.mjtIntegrator.mjINT_EULER,
}


def set_initial_state(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    params: VehicleParameters | None = None,
    *,
    speed: float = 0.0,
    x: float = 0.0,
    prefix: str = "",
) -> None:
    """Reset ``data`` to the static equilibrium on a level road at height 0 and speed U0.

    Eq. 72: the suspension spring references are -q_c(0) and the tyre free radii are
    R_t + q_tc(0), so at the model's reference pose (chassis CG at h above the road,
    suspension joints at 0) every spring carries its static load. Eq. 71: chassis forward
    velocity ``speed`` and wheel spin ``speed / R_t`` (zero slip). ``x`` [m] is the
    chassis CG's position along the road.

    Parameters
    ----------
    model : mujoco.MjModel
        The car (or a scene holding it, names prefixed `prefix`).
    data : mujoco.MjData
        Changed in place.
    params : VehicleParameters, optional
        Those the model was built from.
    speed : float
        Forward speed U0 [m/s].
    x : float
        CG position along the road [m].
    prefix : str
        The car's name prefix in a scene.

    Examples
    --------
    At 10 m/s every wheel spins at U0 / R_t = 10 / 0.313 = 31.95 rad/s (zero slip) and the
    CG sits at its height h = 0.54 m (Table 13):

    >>> import mujoco
    >>> from ridecomfort_mj.vehicle import car
    >>> model = car.load_model(scene=False)
    >>> data = mujoco.MjData(model)
    >>> car.set_initial_state(model, data, speed=10.0)
    >>> round(float(data.joint("spin_rl").qvel[0]), 2), float(data.joint("chassis_free").qpos[2])
    (31.95, 0.54)
    """
    p = VehicleParameters() if params is None else params
    check_speed(speed)
    mujoco.mj_resetData(model, data)
    free = data.joint(f"{prefix}chassis_free")
    free.qpos[:3] = [x, 0.0, p.cg_height]
    free.qpos[3:] = [1.0, 0.0, 0.0, 0.0]
    free.qvel[:] = 0.0
    free.qvel[0] = speed  # free-joint linear velocity is in world coordinates
    for c in CORNERS:
        data.joint(f"{prefix}spin_{c}").qvel = speed / p.wheel_radius
    mujoco.mj_forward(model, data)


def _vertical_dofs(model: mujoco.MjModel, prefix: str = "") -> np.ndarray:
    """DOF addresses of chassis heave, roll, pitch and the four suspensions."""
    adr = model.joint(f"{prefix}chassis_free").dofadr[0]
    dofs = [adr + 2, adr + 3, adr + 4]  # free joint dofs: x y z (world), rx ry rz (body)
    dofs += [model.joint(f"{prefix}susp_{c}").dofadr[0] for c in CORNERS]
    return np.array(dofs)


def solve_static_equilibrium(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    tyre_forces: TyreForces,
    *,
    prefix: str = "",
    extra_dofs: Sequence[int] | np.ndarray = (),
    tol: float = 1e-9,
) -> float:
    """Solve qacc = 0 for heave, roll, pitch and suspension travels on the current road.

    Starts from the current state (e.g. :func:`set_initial_state`); velocities are kept.
    The tyre callback must be installed (inside ``with tyre_forces:``).

    Parameters
    ----------
    model : mujoco.MjModel
        The car (or a scene holding it).
    data : mujoco.MjData
        Its state, changed in place.
    tyre_forces : TyreForces
        The installed tyre callback.
    prefix : str
        The car's name prefix in a scene.
    extra_dofs : sequence of int
        More DOF addresses to solve for (e.g. a passenger attached to a seat track, whose
        weight changes the car's corner loads).
    tol : float
        Tolerance of :func:`scipy.optimize.root` (``method="hybr"``: relative error
        between two iterates) [-].

    Returns
    -------
    float
        The final residual norm of those accelerations [m/s^2 or rad/s^2].
    """
    from scipy.optimize import root

    dofs = np.concatenate(
        [_vertical_dofs(model, prefix), np.asarray(extra_dofs, dtype=int)]
    ).astype(int)
    q0 = data.qpos.copy()
    dq = np.zeros(model.nv)

    def apply(xv):
        dq[:] = 0.0
        dq[dofs] = xv
        data.qpos[:] = q0
        mujoco.mj_integratePos(model, data.qpos, dq, 1.0)
        mujoco.mj_forward(model, data)
        return data.qacc[dofs].copy()

    sol = root(apply, np.zeros(len(dofs)), method="hybr", tol=tol)
    res = apply(sol.x)
    return float(np.linalg.norm(res))


def steer_step(delta: float, t_step: float = 1.0) -> Callable[[float], float]:
    """Step steer: delta from time t_step on (Sec. 3.13: 1 deg after 1 s).

    Parameters
    ----------
    delta : float
        Front steer angle after the step [rad].
    t_step : float
        Time of the step [s].

    Returns
    -------
    callable
        ``steer(t)`` [rad], for :func:`run`'s ``steer``.

    Examples
    --------
    >>> import math
    >>> from ridecomfort_mj.vehicle import car
    >>> steer = car.steer_step(math.radians(1.0))
    >>> steer(0.5), round(steer(1.0), 5)
    (0.0, 0.01745)
    """
    return lambda t: delta if t >= t_step else 0.0


@dataclasses.dataclass(frozen=True)
class CarRun:
    """Signals of one run, sampled every ``dt`` [s]; arrays (n,) or (n, k).

    Chassis-frame quantities are along the chassis x (forward), y (left), z (up) axes.
    Accelerations are kinematic (gravity not included). Corner arrays follow
    ``corners`` = (fl, fr, rl, rr).
    """

    t: np.ndarray  #: time [s]
    corners: tuple[str, ...]
    cg_acc: np.ndarray  #: (n,3) sprung-CG acceleration, chassis frame [m/s^2]
    cg_vel: np.ndarray  #: (n,3) sprung-CG velocity, chassis frame [m/s]
    angvel: np.ndarray  #: (n,3) chassis angular velocity, chassis frame [rad/s]
    angacc: np.ndarray  #: (n,3) chassis angular acceleration, chassis frame [rad/s^2]
    seat_track_acc: Mapping[str, np.ndarray]  #: seat -> (n,3) MuJoCo site, chassis frame
    seat_track_vel: Mapping[str, np.ndarray]  #: seat -> (n,3) MuJoCo site, chassis frame
    tyre_normal_force: np.ndarray  #: (n,4) [N]
    tyre_fx: np.ndarray  #: (n,4) longitudinal force, wheel frame [N]
    tyre_fy: np.ndarray  #: (n,4) lateral force, wheel frame [N]
    tyre_slip: np.ndarray  #: (n,4) fore-aft slip [-]
    tyre_slip_angle: np.ndarray  #: (n,4) [rad]
    suspension_travel: np.ndarray  #: (n,4) compression from static equilibrium [m]
    road_height: np.ndarray  #: (n,4) road height under each wheel [m]
    wheel_position: np.ndarray  #: (n,4,3) wheel centres, world [m]
    position: np.ndarray  #: (n,3) sprung CG, world [m]
    yaw: np.ndarray  #: (n,) heading angle [rad]
    yaw_rate: np.ndarray  #: (n,) world-z angular velocity [rad/s]
    speed: np.ndarray  #: (n,) CG speed along the horizontal heading [m/s]
    lateral_acc: np.ndarray  #: (n,) CG acceleration along the horizontal left normal [m/s^2]
    steer: np.ndarray  #: (n,) front steer angle (mean of the two hinges) [rad]
    wheel_torque: np.ndarray  #: (n,4) [N m]
    road_name: str
    params: VehicleParameters
    seats: SeatTrackPositions
    qpos: np.ndarray | None = None  #: (n, nq) raw configuration at each sample (whole model)
    sensordata: np.ndarray | None = None  #: (n, nsensordata) raw sensor rows (whole model)
    #: (n,3,3) R_chassis_to_world (MuJoCo's ``xmat`` of body ``chassis``) at each sample
    chassis_rotation: np.ndarray | None = None

    @property
    def dt(self) -> float:
        """Sample interval [s]."""
        return float(self.t[1] - self.t[0])

    @property
    def cg_heave_acc(self) -> np.ndarray:
        """(n,) sprung-CG vertical acceleration along chassis z [m/s^2] (Fig. 31)."""
        return self.cg_acc[:, 2]

    def seat_track_from_cg(self, seat: str) -> tuple[np.ndarray, np.ndarray]:
        """Seat-track velocity (Eq. 47) and acceleration (Eq. 73) from the CG signals,
        chassis frame: v = v_CG + w x r, a = a_CG + dw/dt x r + w x (w x r)."""
        r = np.asarray(getattr(self.seats, seat), float)
        w, dw = self.angvel, self.angacc
        v = self.cg_vel + np.cross(w, r)
        a = self.cg_acc + np.cross(dw, r) + np.cross(w, np.cross(w, r))
        return v, a


def check_speed(speed: float) -> None:
    """Refuse a speed that is not a finite number >= 0 m/s (the car drives forward only).

    Parameters
    ----------
    speed : float
        Forward speed [m/s].

    Raises
    ------
    ParameterError
        Naming the value and what is allowed.

    Examples
    --------
    >>> from ridecomfort_mj.vehicle import car
    >>> car.check_speed(-1.0)
    Traceback (most recent call last):
    ...
    ridecomfort_mj.errors.ParameterError: speed must be a finite number >= 0 m/s (forward ...
    """
    if not (np.isfinite(speed) and speed >= 0):
        raise ParameterError(
            f"speed must be a finite number >= 0 m/s (forward driving only), got {speed!r}"
        )


def required_road_length(
    speed: float, duration: float, params: VehicleParameters | None = None
) -> float:
    """Road length from ``x = -10 m`` covering a run starting with the CG at x = 0.

    The 10 m behind the start, the front axle's distance a ahead of the CG, the distance
    driven with a 5 % margin, and 5 m more.

    Parameters
    ----------
    speed : float
        Forward speed [m/s].
    duration : float
        Simulated time [s].
    params : VehicleParameters, optional
        For a (default Table 13).

    Returns
    -------
    float
        Length [m].

    Examples
    --------
    5 s at 20 m/s: 10 + 1.131 + 105 + 5 = 121.13 m:

    >>> from ridecomfort_mj.vehicle import car
    >>> round(car.required_road_length(20.0, 5.0), 2)
    121.13
    """
    p = VehicleParameters() if params is None else params
    return 10.0 + p.a + speed * duration * 1.05 + 5.0


def run(
    road: road_mod.RoadProfile,
    *,
    speed: float,
    duration: float,
    params: VehicleParameters | None = None,
    seats: SeatTrackPositions | None = None,
    model: mujoco.MjModel | None = None,
    steer: float | Callable[[float], float] | None = None,
    wheel_torque: Callable[[float], Sequence[float]] | None = None,
    speed_hold: bool = False,
    speed_hold_gain: float = 2000.0,
    x0: float = 0.0,
    solve_equilibrium: bool = True,
    extra_equilibrium_dofs: Sequence[int] | np.ndarray = (),
    on_step: Callable[[float, mujoco.MjData], None] | None = None,
    progress: ProgressCallback | None = None,
    native: bool | None = None,
) -> CarRun:
    """Drive the car over ``road`` at initial speed ``speed`` for ``duration`` seconds.

    Parameters
    ----------
    road : RoadProfile
        Must cover the wheels' path (see :func:`required_road_length`).
    speed : float
        Initial forward speed U0 [m/s], >= 0 (Eq. 71: wheels start at zero slip).
    duration : float
        Simulated time [s], > 0.
    params, seats : optional
        Parameters and seat tracks of the model built here; with ``model`` given, ``params``
        must be the ones it was built from (tyres, start) and the seat tracks are read
        from its sites.
    steer : float or callable, optional
        Front steer angle delta [rad], constant or ``steer(t)``; e.g. :func:`steer_step`.
    wheel_torque : callable, optional
        ``wheel_torque(t) -> 4`` torques [N m] (fl, fr, rl, rr), positive driving.
    speed_hold : bool
        Add a PI speed hold to U0 through equal torques on the four wheels;
        ``speed_hold_gain`` [N per m/s] is the proportional force gain (integral gain
        gain/2 per s; assumed: M / gain ~ 0.7 s time constant for the 1373 kg car).
    x0 : float
        Initial CG position along the road [m].
    solve_equilibrium : bool
        Refine the Eq. 72 start by :func:`solve_static_equilibrium` on this road.
    extra_equilibrium_dofs : sequence of int
        More DOF addresses for that solve (e.g. an attached passenger's).
    on_step : callable, optional
        ``on_step(t, data)`` called before every step after the car's own controls are
        set (e.g. a seat controller writing ``data.ctrl``).
    progress : callable, optional
        ``progress(done, total, "car steps")`` before the first step (done 0) and after
        every 500 steps, the last call done = total (:mod:`ridecomfort_mj.progress`).
    native : bool, optional
        Tyre callback path, see :class:`~ridecomfort_mj.vehicle.tyre.TyreForces`
        (default: the C callback when available; both give identical runs).

    Returns
    -------
    CarRun
        Every signal of the run, sampled at the model's timestep.

    Raises
    ------
    ParameterError
        Bad speed or duration, or a road that does not cover the run.
    DivergenceError
        MuJoCo warned (e.g. a bad acceleration, after which it resets the state), checked
        after every :data:`CHUNK` steps and at the end (:func:`simcheck.check_warnings`).
    """
    setup = _set_up(
        road, speed=speed, duration=duration, params=params, seats=seats, model=model, x0=x0
    )
    controls = _Controls.make(
        setup,
        steer=steer,
        wheel_torque=wheel_torque,
        speed_hold=speed_hold,
        speed_hold_gain=speed_hold_gain,
        on_step=on_step,
    )
    rec = _Recorder(setup.model, setup.n)
    with TyreForces(setup.model, setup.params.tyres(), road.height, native=native) as tf:
        if solve_equilibrium:
            solve_static_equilibrium(setup.model, setup.data, tf, extra_dofs=extra_equilibrium_dofs)
        if tf.is_native and controls.open_loop:
            _step_in_c(setup, controls, rec, tf, progress)
        else:
            _step_loop(setup, controls, rec, tf, progress)
    return _car_run(setup, rec, road)


def run_many(
    roads: Sequence[road_mod.RoadProfile],
    *,
    speed: float,
    duration: float,
    params: VehicleParameters | None = None,
    seats: SeatTrackPositions | None = None,
    model: mujoco.MjModel | None = None,
    steer: float | None = None,
    x0: float = 0.0,
    solve_equilibrium: bool = True,
    extra_equilibrium_dofs: Sequence[int] | np.ndarray = (),
    nthread: int | None = None,
) -> list[CarRun]:
    """One open-loop run per road, stepped together by ``mujoco.rollout`` on threads.

    Each result equals ``run(road, ...)`` with the same arguments bit for bit (a test
    checks it). The native tyre callback runs without the GIL, so the batch uses
    `nthread` cores (default: the usable CPUs, at most ``len(roads)``); each road gets
    its own copy of the model, by which the callback finds its road. Without the native
    callback the runs are made one by one with :func:`run`.

    Parameters are those of :func:`run`; ``steer`` is a constant angle [rad] only (no
    speed hold, torques or ``on_step``: the controls of a rollout are fixed in advance).

    Returns
    -------
    list of CarRun
        One run per road, in the order of `roads`.

    Raises
    ------
    ParameterError
        As :func:`run`; or no roads, or a callable ``steer``.
    DivergenceError
        MuJoCo warned in a thread's data, or reset a run's state (its time went back),
        which is how MuJoCo answers a bad acceleration.
    """
    roads = list(roads)
    if not roads:
        raise ParameterError("run_many needs at least one road")
    if callable(steer):
        raise ParameterError("run_many takes a constant steer angle [rad]; use run() for steer(t)")
    kw: dict[str, Any] = dict(
        speed=speed,
        duration=duration,
        params=params,
        seats=seats,
        x0=x0,
        solve_equilibrium=solve_equilibrium,
        extra_equilibrium_dofs=extra_equilibrium_dofs,
        steer=steer,
    )
    if native.library() is None:
        return [run(r, model=model, **kw) for r in roads]
    p = VehicleParameters() if params is None else params
    base = load_model(p, seats, scene=False) if model is None else model
    setups, recs, forces = [], [], []
    with contextlib.ExitStack() as stack:
        for r in roads:
            s = _set_up(
                r,
                speed=speed,
                duration=duration,
                params=p,
                seats=seats,
                model=copy.copy(base),
                x0=x0,
            )
            tf = stack.enter_context(TyreForces(s.model, p.tyres(), r.height, native=True))
            if solve_equilibrium:
                solve_static_equilibrium(s.model, s.data, tf, extra_dofs=extra_equilibrium_dofs)
            _Controls.make(
                s,
                steer=steer,
                wheel_torque=None,
                speed_hold=False,
                speed_hold_gain=0.0,
                on_step=None,
            ).apply(s.data.time, s.data)
            rec = _Recorder(s.model, s.n)
            tf.record_steps(rec.tyre)
            setups.append(s)
            recs.append(rec)
            forces.append(tf)
        _rollout_batch(setups, recs, nthread)
        for s, tf in zip(setups, forces):
            _check_evaluations(s, tf.record_steps(None))
    return [_car_run(s, rec, r) for s, rec, r in zip(setups, recs, roads)]


def _rollout_batch(setups: list[_Setup], recs: list[_Recorder], nthread: int | None) -> None:
    """Step every set-up run ``n`` steps in one rollout call and fill its records."""
    m0 = setups[0].model
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    ns = mujoco.mj_stateSize(m0, spec)
    q_at = mujoco.mj_stateSize(m0, mujoco.mjtState.mjSTATE_TIME)  # time, then qpos
    state0 = np.empty((len(setups), ns))
    for j, s in enumerate(setups):
        mujoco.mj_getState(s.model, s.data, state0[j], spec)
    nth = max(1, min(nthread or _usable_cpus(), len(setups)))
    datas = [mujoco.MjData(m0) for _ in range(nth)]
    after, sens = mj_rollout.rollout(
        [s.model for s in setups],
        datas if nth > 1 else datas[0],
        state0,
        np.stack([s.data.ctrl for s in setups])[:, None, :],
        nstep=setups[0].n,
        initial_warmstart=np.stack([s.data.qacc_warmstart for s in setups]),
    )
    for d in datas:
        check_warnings(d, d.time, "car run (batch)")
    h = m0.opt.timestep
    for j, (_s, rec) in enumerate(zip(setups, recs)):
        t = np.concatenate([[state0[j, 0]], after[j, :, 0]])
        if np.any(np.diff(t) < 0.5 * h):  # MuJoCo reset this run after a warning
            bad = float(t[1:][np.diff(t) < 0.5 * h][0])
            raise DivergenceError(
                f"car run (batch, road {j}) diverged at t = {bad:.4f} s: MuJoCo reset its state"
            )
        rec.t[:] = t[:-1]
        rec.qpos[0] = state0[j, q_at : q_at + m0.nq]
        rec.qpos[1:] = after[j, :-1, q_at : q_at + m0.nq]
        rec.sensordata[:] = sens[j]


def _usable_cpus() -> int:
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - not Linux
        return os.cpu_count() or 1


def _check_evaluations(s: _Setup, evaluations: int) -> None:
    per_step = 4 if s.model.opt.integrator == mujoco.mjtIntegrator.mjINT_RK4 else 1
    if evaluations != per_step * s.n:  # pragma: no cover - a MuJoCo pipeline change
        raise RuntimeError(
            f"tyre callback ran {evaluations} times in {s.n} steps, expected "
            f"{per_step} per step: the per-step tyre records would be wrong"
        )


#: Steps between two checks of the MuJoCo warnings (and ``progress`` calls) in :func:`run`.
CHUNK = 500


@dataclasses.dataclass(frozen=True)
class _Setup:
    """What a run reads from the model once, by name (set-up step of :func:`run`)."""

    model: mujoco.MjModel
    data: mujoco.MjData
    params: VehicleParameters
    seats: SeatTrackPositions  # as compiled (Eq. 47/73 use them)
    speed: float
    n: int  # steps
    chassis: int  # body id
    free_dof: int  # chassis free joint's first DOF (world-frame linear velocity x, y, z)
    steer_act: list[int]  # actuators steer_fl, steer_fr
    drive_act: np.ndarray  # actuators drive_<c>
    sensors: dict[str, slice]  # sensordata slices by sensor name
    susp_q: np.ndarray  # qpos addresses of susp_<c>
    steer_q: np.ndarray  # qpos addresses of steer_fl, steer_fr
    wheel_ids: np.ndarray  # body ids of wheel_<c>


def _set_up(road, *, speed, duration, params, seats, model, x0) -> _Setup:
    """Check the inputs, build or take the model, start it at Eq. 71-72, read names."""
    p = VehicleParameters() if params is None else params
    st = SeatTrackPositions() if seats is None else seats
    check_speed(speed)
    if not (np.isfinite(duration) and duration > 0):
        raise ParameterError(f"duration must be a positive number of seconds, got {duration!r}")
    x_end = x0 + p.a + speed * duration * 1.05 + 1.0
    if not road.covers(x0 - p.b - 1.0, x_end):
        raise ParameterError(
            f"road {road.name!r} covers x = {road.x[0]:.1f}..{road.x[-1]:.1f} m, "
            f"the run needs {x0 - p.b - 1.0:.1f}..{x_end:.1f} m"
        )
    m = load_model(p, st, scene=False) if model is None else model
    d = mujoco.MjData(m)
    set_initial_state(m, d, p, speed=speed, x=x0)
    names = (
        "acc_cg",
        "vel_cg",
        "angvel_chassis",
        "angacc_chassis",
        *[f"acc_seat_track_{s}" for s in SEATS],
        *[f"vel_seat_track_{s}" for s in SEATS],
        "pos_chassis",
        *[f"xmat_chassis_{a}" for a in "xyz"],
        *[f"pos_wheel_{c}" for c in CORNERS],
    )
    return _Setup(
        model=m,
        data=d,
        params=p,
        seats=SeatTrackPositions(
            **{c: tuple(float(v) for v in m.site(f"seat_track_{c}").pos) for c in SEATS}  # type: ignore[arg-type]  # a site's pos has three components
        ),
        speed=float(speed),
        n=round(duration / m.opt.timestep),
        chassis=m.body("chassis").id,
        free_dof=int(m.joint("chassis_free").dofadr[0]),
        steer_act=[m.actuator(f"steer_{c}").id for c in ("fl", "fr")],
        drive_act=np.array([m.actuator(f"drive_{c}").id for c in CORNERS]),
        sensors={k: _sensor_slice(m, k) for k in names},
        susp_q=np.array([m.joint(f"susp_{c}").qposadr[0] for c in CORNERS]),
        steer_q=np.array([m.joint(f"steer_{c}").qposadr[0] for c in ("fl", "fr")]),
        wheel_ids=np.array([m.body(f"wheel_{c}").id for c in CORNERS]),
    )


@dataclasses.dataclass
class _Controls:
    """The car's own controls before each step: steering, PI speed hold, wheel torques."""

    setup: _Setup
    steer: Callable[[float], float] | None
    wheel_torque: Callable[[float], Sequence[float]] | None
    speed_hold: bool
    gain: float
    on_step: Callable[[float, mujoco.MjData], None] | None
    _steer_in: float | Callable[[float], float] | None = None  # as passed to run()
    integral: float = 0.0  # speed-hold integral of the speed error [m]

    @classmethod
    def make(cls, setup, *, steer, wheel_torque, speed_hold, speed_hold_gain, on_step):
        fn = (
            None if steer is None else (steer if callable(steer) else (lambda t, s=float(steer): s))
        )
        return cls(
            setup, fn, wheel_torque, bool(speed_hold), float(speed_hold_gain), on_step, steer
        )

    @property
    def open_loop(self) -> bool:
        """True when the controls are constant in time (no torques, no per-step callback)."""
        return (
            not self.torques
            and self.on_step is None
            and (self.steer is None or not callable(self._steer_in))
        )

    @property
    def torques(self) -> bool:
        return self.speed_hold or self.wheel_torque is not None

    def apply(self, t: float, d: mujoco.MjData) -> np.ndarray | None:
        """Write ``d.ctrl`` for time `t`; returns the wheel torques [N m] if any are set."""
        s = self.setup
        if self.steer is not None:
            d.ctrl[s.steer_act] = self.steer(t)
        tau = None
        if self.torques:
            tau = np.zeros(4)
            if self.speed_hold:
                xm = d.xmat[s.chassis]
                hn = math.hypot(xm[0], xm[3])
                u = float(d.qvel[s.free_dof] * xm[0] + d.qvel[s.free_dof + 1] * xm[3]) / hn
                err = s.speed - u
                self.integral += err * s.model.opt.timestep
                tau += self.gain * (err + 0.5 * self.integral) * s.params.wheel_radius / 4.0
            if self.wheel_torque is not None:
                tau += np.asarray(self.wheel_torque(t), float)
            d.ctrl[s.drive_act] = tau
        if self.on_step is not None:
            self.on_step(t, d)
        return tau


class _Recorder:
    """Per-step records of a run (the recording step of :func:`run`)."""

    def __init__(self, m: mujoco.MjModel, n: int):
        self.t = np.empty(n)
        self.qpos = np.empty((n, m.nq))
        self.sensordata = np.empty((n, m.nsensordata))
        self.tyre = np.empty((n, 7, 4))  # TyreState.values
        self.torque = np.zeros((n, 4))


def _step_loop(s: _Setup, controls: _Controls, rec: _Recorder, tf: TyreForces, progress) -> None:
    """Step ``s.n`` times; the records of step i are those at its start time t_i.

    After ``mj_step`` the sensors hold the values computed at t_i; the tyre record is
    the first evaluation of each step, also at t_i (:meth:`TyreForces.record_steps`,
    marked before each step, so ``on_step`` may call MuJoCo). MuJoCo's warnings are
    checked every :data:`CHUNK` steps and at the end.
    """
    m, d = s.model, s.data
    t, qpos, sdata, torque = rec.t, rec.qpos, rec.sensordata, rec.torque
    step = mujoco.mj_step
    mark = tf.mark_step
    tf.record_steps(rec.tyre)
    if progress is not None:
        progress(0, s.n, "car steps")
    for i0 in range(0, s.n, CHUNK):
        for i in range(i0, min(i0 + CHUNK, s.n)):
            ti = d.time
            t[i] = ti
            qpos[i] = d.qpos
            tau = controls.apply(ti, d)
            if tau is not None:
                torque[i] = tau
            mark(i)
            step(m, d)
            sdata[i] = d.sensordata
        # the chunk's end time as stepped (after a reset MuJoCo's data.time restarts)
        check_warnings(d, t[i] + m.opt.timestep, "car run")
        if progress is not None:
            progress(min(i0 + CHUNK, s.n), s.n, "car steps")
    # counted from the last mark, (n - 1) steps' worth, on: n per-step evaluations in all
    _check_evaluations(s, tf.record_steps(None))


def _step_in_c(s: _Setup, controls: _Controls, rec: _Recorder, tf: TyreForces, progress) -> None:
    """The same steps as :func:`_step_loop` without Python per step (constant controls).

    ``mujoco.rollout`` steps each :data:`CHUNK` in C from the full physics state and
    warm start of ``s.data`` and records the states and sensors after every step; the
    native tyre callback records its state per step (:meth:`TyreForces.record_steps`).
    A test checks the records equal the loop's bit for bit.
    """
    m, d = s.model, s.data
    controls.apply(d.time, d)  # constant: steering only
    ctrl = d.ctrl.copy()[None, None, :]
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    state = np.empty(mujoco.mj_stateSize(m, spec))
    t_at = 0  # offsets in the state vector, by name (mj_stateSize of the parts before)
    q_at = mujoco.mj_stateSize(m, mujoco.mjtState.mjSTATE_TIME)
    tf.record_steps(rec.tyre)
    if progress is not None:
        progress(0, s.n, "car steps")
    for i0 in range(0, s.n, CHUNK):
        k = min(CHUNK, s.n - i0)
        mujoco.mj_getState(m, d, state, spec)
        rec.t[i0] = state[t_at]
        rec.qpos[i0] = state[q_at : q_at + m.nq]
        after, sens = mj_rollout.rollout(
            m, d, state, ctrl, nstep=k, initial_warmstart=d.qacc_warmstart[None]
        )
        rec.sensordata[i0 : i0 + k] = sens[0]
        rec.t[i0 + 1 : i0 + k] = after[0, :-1, t_at]
        rec.qpos[i0 + 1 : i0 + k] = after[0, :-1, q_at : q_at + m.nq]
        check_warnings(d, rec.t[i0] + k * m.opt.timestep, "car run")
        if progress is not None:
            progress(min(i0 + CHUNK, s.n), s.n, "car steps")
    _check_evaluations(s, tf.record_steps(None))


def _car_run(s: _Setup, rec: _Recorder, road: road_mod.RoadProfile) -> CarRun:
    """Named signals from the records (kinematics recomputed from the recorded qpos)."""
    g = np.array([0.0, 0.0, -s.params.gravity])
    raw = {k: rec.sensordata[:, sl] for k, sl in s.sensors.items()}
    # body frames at t_i from the pose sensors (MuJoCo's xpos and xmat columns)
    rot = np.stack([raw[f"xmat_chassis_{a}"] for a in "xyz"], axis=2)  # columns = axes
    position = raw["pos_chassis"]
    wheel_position = np.stack([raw[f"pos_wheel_{c}"] for c in CORNERS], axis=1)
    normal, fx, fy, sl, sa, zr = (rec.tyre[:, k] for k in (0, 1, 2, 3, 4, 6))

    def body(v):  # world -> chassis frame, (n,3)
        return np.einsum("nji,nj->ni", rot, v)

    acc_world = raw["acc_cg"] + g  # framelinacc reports proper acceleration (a - g)
    heading = np.arctan2(rot[:, 1, 0], rot[:, 0, 0])
    hx = np.stack([np.cos(heading), np.sin(heading)], 1)
    vel_world = raw["vel_cg"]
    return CarRun(
        t=rec.t,
        corners=CORNERS,
        cg_acc=body(acc_world),
        cg_vel=body(vel_world),
        angvel=body(raw["angvel_chassis"]),
        angacc=body(raw["angacc_chassis"]),
        seat_track_acc={c: body(raw[f"acc_seat_track_{c}"] + g) for c in SEATS},
        seat_track_vel={c: body(raw[f"vel_seat_track_{c}"]) for c in SEATS},
        tyre_normal_force=normal,
        tyre_fx=fx,
        tyre_fy=fy,
        tyre_slip=sl,
        tyre_slip_angle=sa,
        suspension_travel=rec.qpos[:, s.susp_q],
        road_height=zr,
        wheel_position=wheel_position,
        position=position,
        yaw=np.unwrap(heading),
        yaw_rate=raw["angvel_chassis"][:, 2],
        speed=vel_world[:, 0] * hx[:, 0] + vel_world[:, 1] * hx[:, 1],
        lateral_acc=-acc_world[:, 0] * hx[:, 1] + acc_world[:, 1] * hx[:, 0],
        steer=rec.qpos[:, s.steer_q].mean(1),
        wheel_torque=rec.torque,
        road_name=road.name,
        params=s.params,
        seats=s.seats,
        qpos=rec.qpos,
        sensordata=rec.sensordata,
        chassis_rotation=rot,
    )


def _sensor_slice(m: mujoco.MjModel, name: str) -> slice:
    s = m.sensor(name)
    return slice(int(s.adr[0]), int(s.adr[0] + s.dim[0]))
