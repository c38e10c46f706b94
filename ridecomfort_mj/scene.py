"""The ride scene: the car, the seat and the passenger in one MuJoCo model (Section 3.14).

Two coupling modes share one passenger model (ARCHITECTURE):

* **scene** (two-way): :func:`build_scene` attaches the passenger-and-seat spec to the
  chassis at a seat (default the spec's rear right) with ``MjSpec.attach``; the passenger
  loads the car and the car shakes the passenger. :func:`run_scene` drives it over a road.
* **one-way** (the dissertation's): :func:`seat_motion` extracts the seat-base heave,
  cruise and pitch velocities from a car run (Eq. 47 at the seat base) and
  :func:`run_one_way` drives the passenger-only model with them.

Frames: the car is ISO 8855 (x forward, y left, z up); the passenger frame is x posterior,
y right, z up, so the passenger is attached turned by 180° about z. The passenger's seat
base (the origin of Table 12, in the hip cushion) sits ``SEAT_BASE_HEIGHT`` above the
car's seat-track site.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from ridecomfort_mj import passenger as psg
from ridecomfort_mj import road as road_mod
from ridecomfort_mj import vehicle
from ridecomfort_mj.errors import ParameterError
from ridecomfort_mj.io.runfile import SavedRun, dataclass_from_dict, save_run
from ridecomfort_mj.passenger.drive import passenger_parameters
from ridecomfort_mj.passenger.mjcf import build_passenger_spec

PREFIX = "passenger_"
SEAT_BASE_HEIGHT = 0.30
"""m. Assumed: height of the seat base (hip-cushion origin) above the seat-track site on
the floor; sedan H-points sit ~0.25-0.35 m above the floor (Fig. 34 is missing)."""
SEAT_FRAME_MASS = (
    1e-3  # kg: the seat frame is rigid on the chassis; its mass is in Table 13's sprung mass
)
ONE_WAY_SEATS = ("fl", "fr", "rl", "rr")
STEP_GRID = 2.5e-4
"""s. :func:`scene_timestep` picks a multiple of this (assumed: 25 % increments at 1 ms)."""


def scene_timestep(
    pm: psg.PassengerModel,
    vparams: vehicle.VehicleParameters | None = None,
    *,
    rule: str | None = None,
) -> float:
    """The scene's largest stable RK4 step [s]: the largest multiple of :data:`STEP_GRID` with

    * the passenger within its step rule (``rule``, default ``pm.params.step_rule``; the
      rule :func:`passenger.passenger_timestep` applies to the passenger alone), here with
      the eigenvalue at the passenger's equilibrium: ``"limit"`` (default) RK4's hard limit
      with every one-sided element engaged, ``|lambda_all| h <= 2.78``; ``"margin"`` a 2x
      margin, ``|lambda| h <= 2.78 / 2``;
    * the tyre slip loop inside the RK4 limit: ``rate h < 2.78``
      (:func:`vehicle.slip_loop_rate`, 1656 1/s with Table 13).

    The timestep convergence check (docs/speed.md, "Step rule (default)") confirms the
    ride figures at this step change by < 0.3 % against h/4. Rule "limit": initial set
    1 ms, modified set 1.5 ms; rule "margin": initial 0.5 ms, modified 1.25 ms. Not the
    default of :func:`build_scene` (see there).

    Parameters
    ----------
    pm : PassengerModel
        The passenger at equilibrium.
    vparams : VehicleParameters, optional
        The car (default Table 13).
    rule : {"limit", "margin"}, optional
        Default ``pm.params.step_rule``.

    Returns
    -------
    float
        [s] a multiple of :data:`STEP_GRID`.

    Raises
    ------
    ParameterError
        For an unknown `rule`, or when no step of the grid is stable.

    Examples
    --------
    With the modified set the tyre slip loop (1656 1/s, Table 13) bounds the "limit"
    rule: 2.785 / 1656 = 1.68 ms, on the 0.25 ms grid 1.5 ms; the "margin" rule's
    2.785 / 2 / 1081 1/s = 1.29 ms gives 1.25 ms:

    >>> import numpy as np
    >>> from ridecomfort_mj.passenger import PassengerParameters
    >>> from ridecomfort_mj.passenger.equilibrium import solve_equilibrium, solve_preload
    >>> from ridecomfort_mj.passenger.mjcf import build_passenger_spec
    >>> from ridecomfort_mj.passenger.model import PassengerModel
    >>> p = PassengerParameters(stiffness_set="modified", equilibrium="least_energy")
    >>> pre = solve_preload(p)
    >>> m = build_passenger_spec(p, preload=pre).compile()
    >>> pm = PassengerModel(m, p, solve_equilibrium(m, p), pre)
    >>> from ridecomfort_mj import scene, vehicle
    >>> vp = vehicle.VehicleParameters()
    >>> round(vehicle.slip_loop_rate(vp.tyres(), np.full(4, vp.wheel_inertia)))
    1656
    >>> scene.scene_timestep(pm), scene.scene_timestep(pm, rule="margin")
    (0.0015, 0.00125)
    """
    rule = pm.params.step_rule if rule is None else rule
    if rule not in psg.STEP_RULES:
        raise ParameterError(f"rule must be one of {', '.join(psg.STEP_RULES)}, got {rule!r}")
    vp = vparams or vehicle.VehicleParameters()
    qpos = pm.solved_equilibrium().qpos
    limit = psg.RK4_STABILITY_LIMIT
    if rule == "limit":
        lam, bound = psg.all_engaged_fastest_eigenvalue(pm.model, qpos), limit
    else:
        lam, bound = psg.fastest_eigenvalue(pm.model, qpos), limit / 2
    spin = vp.wheel_inertia
    rate = vehicle.slip_loop_rate(vp.tyres(), np.full(4, spin))
    h_max = min(bound / lam, limit / rate * (1 - 1e-9))
    k = int(np.floor(h_max / STEP_GRID + 1e-9))
    if k < 1:
        raise ParameterError(
            f"no scene step on the {STEP_GRID:g} s grid is stable: "
            f"passenger |lambda| = {lam:.0f} 1/s, tyre slip loop {rate:.0f} 1/s; "
            f"pass timestep= explicitly"
        )
    return k * STEP_GRID


def seat_base_position(seats: vehicle.SeatTrackPositions, seat: str) -> np.ndarray:
    """Seat base relative to the sprung CG, chassis frame [m].

    Parameters
    ----------
    seats : vehicle.SeatTrackPositions
        Seat-track sites relative to the sprung CG, chassis frame (x forward, y left,
        z up) [m].
    seat : {"fl", "fr", "rl", "rr"}
        Which seat.

    Returns
    -------
    numpy.ndarray, shape (3,)
        The seat-track site raised by :data:`SEAT_BASE_HEIGHT` [m].

    Raises
    ------
    ParameterError
        For an unknown seat.

    Examples
    --------
    The rear right seat track is 0.25 m below the sprung CG; the seat base 0.30 m above
    it, 0.05 m above the CG:

    >>> from ridecomfort_mj import scene, vehicle
    >>> st = vehicle.SeatTrackPositions()
    >>> scene.seat_base_position(st, "rr").round(4)
    array([-1.0186, -0.37  ,  0.05  ])
    >>> scene.seat_base_position(st, "back")
    Traceback (most recent call last):
    ...
    ridecomfort_mj.errors.ParameterError: unknown seat 'back'; allowed are fl, fr, rl, rr
    """
    if seat not in ONE_WAY_SEATS:
        raise ParameterError(f"unknown seat {seat!r}; allowed are {', '.join(ONE_WAY_SEATS)}")
    return np.asarray(getattr(seats, seat), float) + np.array([0.0, 0.0, SEAT_BASE_HEIGHT])


@dataclass
class Scene:
    """A compiled car + passenger model with what is needed to run and read it.

    Attributes
    ----------
    model : mujoco.MjModel
        Car and passenger (passenger names prefixed :data:`PREFIX`).
    pm : PassengerModel
        The passenger it was built from.
    vparams : vehicle.VehicleParameters
        The car.
    seats : vehicle.SeatTrackPositions
        Seat-track sites [m].
    seat : str
        The seat the passenger sits on.
    road : RoadProfile or None
        The road drawn as a height field, if any.
    """

    model: mujoco.MjModel
    pm: psg.PassengerModel
    vparams: vehicle.VehicleParameters
    seats: vehicle.SeatTrackPositions
    seat: str
    road: road_mod.RoadProfile | None

    @property
    def passenger_dofs(self) -> np.ndarray:
        """DOF addresses of the 25 passenger joints in the scene model.

        Returns
        -------
        numpy.ndarray of int, shape (25,)
        """
        return np.array(
            [self.model.joint(PREFIX + j).dofadr[0] for j in psg.passenger_dof_joints()]
        )


def _passenger_for_attach(
    pm: psg.PassengerModel, option: mujoco.MjOption | None = None
) -> mujoco.MjSpec:
    ps = build_passenger_spec(
        pm.params,
        preload=pm.preload,
        timestep=pm.model.opt.timestep,
        reference_qpos=pm.reference_qpos,
    )
    for j in psg.SEAT_TRACK_JOINTS:
        ps.delete(ps.joint(j))
    for a in psg.DRIVE_ACTUATORS:
        ps.delete(ps.actuator(a))
    for j in psg.SEAT_TRACK_JOINTS:
        ps.delete(ps.sensor(f"vel_{j}"))
    ps.delete(ps.camera("side"))
    track = ps.body("seat_track")
    track.mass = SEAT_FRAME_MASS
    track.inertia = [SEAT_FRAME_MASS * 1e-2] * 3
    track.gravcomp = 0.0
    return ps


def build_scene(
    pm: psg.PassengerModel | None = None,
    *,
    vparams: vehicle.VehicleParameters | None = None,
    seats: vehicle.SeatTrackPositions | None = None,
    seat: str = "rr",
    road: road_mod.RoadProfile | None = None,
    visual: bool = True,
    integrator: str = "RK4",
    timestep: float | None = None,
) -> Scene:
    """Compose the ride scene (car + seat + passenger at `seat`), two-way coupled.

    Parameters
    ----------
    pm : PassengerModel, optional
        Passenger at equilibrium (default :func:`passenger.load`).
    road : RoadProfile, optional
        Added as a visual height field when `visual`.
    integrator : {"RK4", "implicitfast"}
        RK4 (default) keeps the passenger's 0.2 % accuracy (docs/passenger.md, Timestep);
        implicitfast is ~4x cheaper per step but first order (5-14 % at 1 ms).
    timestep : float, optional
        Step [s]. Default: the passenger model's step, at which the controllers of
        ``control/`` are discretised (a scene loop needs the two equal). Passive rides
        may use :func:`scene_timestep` (docs/speed.md, "Step rule (default)": the
        convergence check passes there; 1.5 ms with the modified set, 1.5x fewer steps).
    vparams : VehicleParameters, optional
        The car (default Table 13).
    seats : SeatTrackPositions, optional
        Seat-track sites (default the spec's).
    seat : {"fl", "fr", "rl", "rr"}
        Where the passenger sits.
    visual : bool
        Build the visual scene (and the road's height field).

    Returns
    -------
    Scene

    Raises
    ------
    ParameterError
        For an unknown seat or integrator, or a non-positive `timestep`.

    Examples
    --------
    The passenger and cushion, 39.1426 + 13.6 kg (Tables 1, 5), ride on the chassis:

    >>> from ridecomfort_mj.passenger import PassengerParameters
    >>> from ridecomfort_mj.passenger.equilibrium import solve_equilibrium, solve_preload
    >>> from ridecomfort_mj.passenger.mjcf import build_passenger_spec
    >>> from ridecomfort_mj.passenger.model import PassengerModel
    >>> p = PassengerParameters(stiffness_set="modified", equilibrium="least_energy")
    >>> pre = solve_preload(p)
    >>> m = build_passenger_spec(p, preload=pre).compile()
    >>> pm = PassengerModel(m, p, solve_equilibrium(m, p), pre)
    >>> from ridecomfort_mj import scene
    >>> sc = scene.build_scene(pm, visual=False)
    >>> names = ["cushion", "pelvis", "L5", "L4", "L3", "L2", "L1", "thorax", "head"]
    >>> round(sum(float(sc.model.body(scene.PREFIX + n).mass[0]) for n in names), 4)
    52.7426
    >>> len(sc.passenger_dofs), sc.model.opt.timestep
    (25, 0.001)
    """
    pm = pm or psg.load()
    vp = vparams or vehicle.VehicleParameters()
    st = seats or vehicle.SeatTrackPositions()
    base = seat_base_position(st, seat)
    if integrator not in ("RK4", "implicitfast"):
        raise ParameterError(f"integrator {integrator!r}: allowed are 'RK4', 'implicitfast'")
    cs = vehicle.build_spec(vp, st, scene=visual, road=road if visual else None)
    cs.option.integrator = (
        mujoco.mjtIntegrator.mjINT_RK4
        if integrator == "RK4"
        else mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    )
    if timestep is not None and not (np.isfinite(timestep) and timestep > 0):
        raise ParameterError(f"timestep must be a positive number of seconds, got {timestep!r}")
    cs.option.timestep = pm.model.opt.timestep if timestep is None else float(timestep)
    ps = _passenger_for_attach(pm)
    # identical options, so that the attach has nothing to reconcile
    ps.option.integrator = cs.option.integrator
    ps.option.timestep = cs.option.timestep
    ps.option.disableflags = cs.option.disableflags
    ps.option.gravity = cs.option.gravity
    frame = cs.body("chassis").add_frame(pos=base.tolist(), quat=[0.0, 0.0, 0.0, 1.0])
    cs.attach(ps, frame=frame, prefix=PREFIX)
    model = cs.compile()
    return Scene(model, pm, vp, st, seat, road)


@dataclass(frozen=True)
class SceneRun:
    """A scene run: the car's signals and the passenger's named signals.

    Attributes
    ----------
    car : vehicle.CarRun
        The car's run (with the scene's sensordata).
    passenger : dict of str to numpy.ndarray
        As :attr:`DrivenRun.signals` [m, rad, N, m/s^2]; accelerations in the passenger
        frame (x posterior, z up).
    t : numpy.ndarray
        Sample times [s].
    """

    car: vehicle.CarRun
    passenger: dict[str, np.ndarray]  # as DrivenRun.signals (accelerations in the passenger frame)
    t: np.ndarray


def _world_to_passenger(R_chassis_to_world: np.ndarray) -> np.ndarray:
    """(n,3,3) rotations world -> passenger inertial frame (heading only: x = -forward).

    The heading psi is that of the chassis x axis projected on the ground,
    ``atan2(R[1, 0], R[0, 0])``; passenger x = -(cos psi, sin psi, 0), y = -(-sin psi,
    cos psi, 0) (right), z = up.
    """
    heading = np.arctan2(R_chassis_to_world[:, 1, 0], R_chassis_to_world[:, 0, 0])
    c, s = np.cos(heading), np.sin(heading)
    R = np.zeros((len(heading), 3, 3))
    R[:, 0, 0], R[:, 0, 1] = -c, -s
    R[:, 1, 0], R[:, 1, 1] = s, -c
    R[:, 2, 2] = 1.0
    return R


def run_scene(
    scene: Scene, road: road_mod.RoadProfile, *, speed: float, duration: float, on_step=None, **kw
) -> SceneRun:
    """Drive the scene over `road` (see :func:`vehicle.run` for the keywords); the static
    equilibrium of car and passenger together is solved first.

    Parameters
    ----------
    scene : Scene
    road : RoadProfile
    speed : float
        [m/s].
    duration : float
        [s].
    on_step : callable, optional
        Passed to :func:`vehicle.run`.

    Returns
    -------
    SceneRun
    """
    car = vehicle.run(
        road,
        speed=speed,
        duration=duration,
        params=scene.vparams,
        model=scene.model,
        extra_equilibrium_dofs=scene.passenger_dofs,
        on_step=on_step,
        **kw,
    )
    return _scene_run(scene, car)


def run_scenes(
    scene: Scene,
    roads,
    *,
    speed: float,
    duration: float,
    steer: float | None = None,
    nthread: int | None = None,
) -> list[SceneRun]:
    """One scene run per road, stepped together on `nthread` threads (``mujoco.rollout``
    with the native tyre callback, :func:`vehicle.run_many`); each equals
    :func:`run_scene` with the same arguments bit for bit.

    Parameters
    ----------
    scene : Scene
    roads : sequence of RoadProfile
    speed : float
        [m/s].
    duration : float
        [s].
    steer : float, optional
        Steering input, as :func:`vehicle.run_many`.
    nthread : int, optional
        Threads (default as :func:`vehicle.run_many`).

    Returns
    -------
    list of SceneRun
        One per road, in order.
    """
    cars = vehicle.run_many(
        roads,
        speed=speed,
        duration=duration,
        params=scene.vparams,
        model=scene.model,
        extra_equilibrium_dofs=scene.passenger_dofs,
        steer=steer,
        nthread=nthread,
    )
    return [_scene_run(scene, car) for car in cars]


def _scene_run(scene: Scene, car: vehicle.CarRun) -> SceneRun:
    assert car.chassis_rotation is not None and car.sensordata is not None  # a run records them
    R = _world_to_passenger(car.chassis_rotation)
    sig = psg.signals_from_sensordata(
        scene.model, car.sensordata, prefix=PREFIX, world_to_passenger=R
    )
    return SceneRun(car=car, passenger=sig, t=car.t)


def seat_motion(car: vehicle.CarRun, seat: str = "rr") -> psg.SeatTrackInput:
    """Seat-base heave W_s, cruise U_s and pitch ω_p velocities of a car run (Eq. 47).

    The velocity of the seat base (seat-track site + SEAT_BASE_HEIGHT) is v_CG + ω × r in
    the chassis frame; W_s is its world-vertical and U_s its horizontal component along
    the heading (the passenger model's seat track moves in an inertial x-z plane), ω_p the
    chassis pitch rate (positive nose-down, about the chassis y axis, left).

    Parameters
    ----------
    car : vehicle.CarRun
        With ``cg_vel`` [m/s], ``angvel`` [rad/s] (chassis frame) and
        ``chassis_rotation``.
    seat : {"fl", "fr", "rl", "rr"}

    Returns
    -------
    SeatTrackInput
        W_s, U_s [m/s], omega_p [rad/s] on the car's samples.

    Raises
    ------
    ParameterError
        If the run holds no chassis rotation, or for an unknown seat.

    Examples
    --------
    A level car pitching nose-down at 0.1 rad/s (about +y, left): the rear right seat
    base, r = (-1.0186, -0.37, 0.05) m from the CG, rises at ω |r_x| = 0.10186 m/s and
    moves forward at ω r_z = 0.005 m/s (v = ω × r):

    >>> import numpy as np
    >>> from types import SimpleNamespace
    >>> from ridecomfort_mj import scene, vehicle
    >>> n = 3
    >>> car = SimpleNamespace(
    ...     t=np.linspace(0.0, 1.0, n), seats=vehicle.SeatTrackPositions(),
    ...     cg_vel=np.zeros((n, 3)), angvel=np.tile([0.0, 0.1, 0.0], (n, 1)),
    ...     chassis_rotation=np.tile(np.eye(3), (n, 1, 1)))
    >>> u = scene.seat_motion(car, "rr")
    >>> u.W_s.round(6).tolist(), u.U_s.round(6).tolist(), u.omega_p.tolist()
    ([0.10186, 0.10186, 0.10186], [0.005, 0.005, 0.005], [0.1, 0.1, 0.1])
    """
    r = seat_base_position(car.seats, seat)
    v_body = car.cg_vel + np.cross(car.angvel, r)
    Rw = car.chassis_rotation  # R_chassis_to_world, MuJoCo's xmat of the chassis body
    if Rw is None:
        raise ParameterError(
            "the car run holds no chassis rotation; run it with this version of vehicle.run"
        )
    v_world = np.einsum("nij,nj->ni", Rw, v_body)
    heading = np.arctan2(Rw[:, 1, 0], Rw[:, 0, 0])
    U = v_world[:, 0] * np.cos(heading) + v_world[:, 1] * np.sin(heading)
    W = v_world[:, 2]
    omega_p = car.angvel[:, 1]
    return psg.SeatTrackInput(car.t, W, U, omega_p)


def run_one_way(
    pm: psg.PassengerModel, car: vehicle.CarRun, seat: str = "rr", **kw
) -> psg.DrivenRun:
    """The dissertation's one-way mode: drive the passenger with a car run's seat motion.

    Parameters
    ----------
    pm : PassengerModel
    car : vehicle.CarRun
    seat : {"fl", "fr", "rl", "rr"}
    **kw
        Passed to :func:`ridecomfort_mj.passenger.drive`.

    Returns
    -------
    DrivenRun
    """
    return psg.drive(pm, seat_motion(car, seat), **kw)


def compare_modes(scene_run: SceneRun, one_way: psg.DrivenRun, *, t_start: float = 1.0) -> dict:
    """R.m.s. of every disc deflection's dynamic part in both modes and their difference.

    Returns ``{name: {"rms_scene", "rms_one_way", "rms_difference", "relative"}}`` [m, rad]
    over t >= `t_start` (after the start transient).

    Parameters
    ----------
    scene_run : SceneRun
        The two-way run.
    one_way : DrivenRun
        The one-way run (interpolated to the scene's samples).
    t_start : float
        Start of the compared window [s].

    Returns
    -------
    dict
        Per deflection: the r.m.s. of the mean-removed signal in each mode, the r.m.s. of
        their difference [m or rad], and that difference relative to the scene's r.m.s.

    Examples
    --------
    A one-way response 10 % smaller than the scene's: r.m.s. 1/√2 and 0.9/√2, the
    difference 0.1/√2, relative 0.1:

    >>> import numpy as np
    >>> from types import SimpleNamespace
    >>> from ridecomfort_mj import passenger, scene
    >>> t = np.arange(0.0, 3.0, 1e-3)
    >>> x = np.sin(2 * np.pi * 2.0 * t)
    >>> two_way = SimpleNamespace(t=t, passenger={k: x for k in passenger.DEFLECTIONS})
    >>> one_way = SimpleNamespace(t=t, signals={k: 0.9 * x for k in passenger.DEFLECTIONS})
    >>> r = scene.compare_modes(two_way, one_way)["L5S1_axial"]
    >>> round(r["rms_scene"], 4), round(r["rms_one_way"], 4), round(r["relative"], 6)
    (0.7071, 0.6364, 0.1)
    """
    out = {}
    t = scene_run.t
    sel = t >= t_start
    for name in psg.DEFLECTIONS:
        a = scene_run.passenger[name][sel]
        b = np.interp(t[sel], one_way.t, one_way.signals[name])
        a0, b0 = a - a.mean(), b - b.mean()
        ra, rb = float(np.sqrt(np.mean(a0**2))), float(np.sqrt(np.mean(b0**2)))
        rd = float(np.sqrt(np.mean((a0 - b0) ** 2)))
        out[name] = {
            "rms_scene": ra,
            "rms_one_way": rb,
            "rms_difference": rd,
            "relative": rd / ra if ra > 0 else 0.0,
        }
    return out


def scene_meta(sc: Scene, road_spec: dict | None = None) -> dict:
    """JSON-ready parameters that rebuild `sc` (see :func:`model_from_meta`).

    Parameters
    ----------
    sc : Scene
    road_spec : dict, optional
        The road's :func:`ridecomfort_mj.road.make` arguments.

    Returns
    -------
    dict
        Passenger and vehicle parameters, seat positions, seat, road, ``timestep`` [s],
        the passenger prefix and the joints to magnify when rendering.
    """
    return {
        "passenger_parameters": sc.pm.params,
        "vehicle_parameters": sc.vparams,
        "seat_track_positions": sc.seats,
        "seat": sc.seat,
        "road": road_spec,
        "timestep": float(sc.model.opt.timestep),
        "passenger_prefix": PREFIX,
        "magnify_joints": [PREFIX + j for j in psg.passenger_dof_joints()],
    }


def model_from_meta(meta: dict) -> mujoco.MjModel:
    """Rebuild a scene model (with its road height field) from :func:`scene_meta` output.

    Parameters
    ----------
    meta : dict
        As :func:`scene_meta` wrote it.

    Returns
    -------
    mujoco.MjModel
        The visual scene (the passenger loaded with :func:`passenger.load`, > 1 s).
    """
    pp = dataclass_from_dict(psg.PassengerParameters, meta.get("passenger_parameters") or {})
    vp = dataclass_from_dict(vehicle.VehicleParameters, meta.get("vehicle_parameters") or {})
    st = dataclass_from_dict(vehicle.SeatTrackPositions, meta.get("seat_track_positions") or {})
    rd = road_from_meta(meta["road"], "scene run") if meta.get("road") else None
    pm = psg.load(pp)
    return build_scene(
        pm, vparams=vp, seats=st, seat=meta.get("seat", "rr"), road=rd, visual=True
    ).model


def save_scene_run(
    directory,
    sc: Scene,
    run: SceneRun,
    *,
    road_spec: dict | None = None,
    label: str | None = None,
    signals: dict | None = None,
):
    """Save a scene run for ``ridecomfort render`` (kind "scene": car and passenger views).

    Parameters
    ----------
    directory : str or pathlib.Path
        The run directory (written whole or not at all).
    sc : Scene
    run : SceneRun
    road_spec : dict, optional
        The road's :func:`ridecomfort_mj.road.make` arguments.
    label : str, optional
    signals : dict, optional
        Signals to store (default ``run.passenger``).

    Returns
    -------
    pathlib.Path
        The run's directory.
    """
    meta = scene_meta(sc, road_spec)
    if label is not None:
        meta["label"] = label
    sig = dict(signals if signals is not None else run.passenger)
    # the run starts at the static equilibrium of car and passenger: magnify about it
    assert run.car.qpos is not None  # a scene run (run_scene) records the configuration
    return save_run(
        directory,
        kind="scene",
        t=run.t,
        qpos=run.car.qpos,
        signals=sig,
        meta=meta,
        reference_qpos=run.car.qpos[0],
    )


def road_from_meta(road_meta: dict, where) -> road_mod.RoadProfile:
    """The road of a run's ``meta.road`` (the arguments of :func:`ridecomfort_mj.road.make`,
    with the optional ISO 8608 ``coherence``).

    Parameters
    ----------
    road_meta : dict
        ``{"spec", "length" [m], "seed"[, "coherence"]}``.
    where : object
        Names the run in the error message.

    Returns
    -------
    RoadProfile

    Raises
    ------
    ParameterError
        If ``spec`` or ``length`` is missing (or as :func:`ridecomfort_mj.road.make`).

    Examples
    --------
    >>> from ridecomfort_mj.scene import road_from_meta
    >>> road_from_meta({"length": 100.0}, "run.npz")
    Traceback (most recent call last):
    ...
    ridecomfort_mj.errors.ParameterError: run.npz: meta.road needs 'spec' and ..., missing 'spec'
    """
    try:
        kw = {"coherence": road_meta["coherence"]} if road_meta.get("coherence") else {}
        return road_mod.make(
            road_meta["spec"], float(road_meta["length"]), seed=int(road_meta.get("seed", 0)), **kw
        )
    except KeyError as exc:
        raise ParameterError(
            f"{where}: meta.road needs 'spec' and 'length', missing {exc}"
        ) from None


def vehicle_parameters_of(meta: dict) -> vehicle.VehicleParameters:
    """The vehicle parameters a run's meta names (Table 13 if absent).

    Parameters
    ----------
    meta : dict
        A run's meta (``vehicle_parameters`` is read).

    Returns
    -------
    vehicle.VehicleParameters

    Examples
    --------
    >>> from ridecomfort_mj import vehicle
    >>> from ridecomfort_mj.scene import vehicle_parameters_of
    >>> vehicle_parameters_of({}) == vehicle.VehicleParameters()
    True
    """
    return dataclass_from_dict(vehicle.VehicleParameters, meta.get("vehicle_parameters") or {})


def save_car_run(
    directory,
    car: vehicle.CarRun,
    *,
    road_spec: dict | None = None,
    label: str | None = None,
    signals: dict | None = None,
):
    """Save a car-alone run (kind "car") for ``ridecomfort render`` (the car view).

    ``road_spec``: ``{"spec", "length", "seed"[, "coherence"]}`` (what
    :func:`ridecomfort_mj.road.make` took) so the rendered road is the one driven over.
    The first sample (the static equilibrium the run starts from) is the reference of the
    car view's magnification.

    Parameters
    ----------
    directory : str or pathlib.Path
    car : vehicle.CarRun
    road_spec : dict, optional
    label : str, optional
    signals : dict, optional

    Returns
    -------
    pathlib.Path
        The run's directory.

    Raises
    ------
    ParameterError
        If the run holds no qpos.
    """
    if car.qpos is None:
        raise ParameterError("the car run holds no qpos; run it with vehicle.run")
    meta = {
        "vehicle_parameters": car.params,
        "seat_track_positions": car.seats,
        "road": road_spec,
        "timestep": car.dt,
    }
    if label is not None:
        meta["label"] = label
    return save_run(
        directory,
        kind="car",
        t=car.t,
        qpos=car.qpos,
        signals=dict(signals or {}),
        meta=meta,
        reference_qpos=car.qpos[0],
    )


def one_way_scene_qpos(
    sc: Scene, car: vehicle.CarRun, pm: psg.PassengerModel, driven: psg.DrivenRun
) -> np.ndarray:
    """The scene configuration of a one-way run, for drawing: (n, nq of ``sc.model``), n
    the samples car and passenger both have.

    The car's joints as the car-alone run recorded them, the passenger's 25 joints as the
    one-way passenger run computed them, matched by joint name, on the car's samples. The
    passenger model's own seat-track joints (the prescribed seat motion) are left out: in
    the scene the seat rides on the chassis, whose motion is that seat motion (Eq. 47), so
    the picture is the one-way run itself; only the passenger's load on the car, which the
    one-way mode leaves out, is absent from the car's motion.

    ``driven.qpos[k]`` is the state after step k; it is realigned to the car's sample
    times (row 0: the passenger's static equilibrium), as ``save_passenger_run`` does.

    Parameters
    ----------
    sc : Scene
        The scene of the same passenger, vehicle and seat.
    car : vehicle.CarRun
        The car-alone run (with ``qpos``).
    pm : PassengerModel
        The passenger with its equilibrium.
    driven : DrivenRun
        The one-way passenger run, stepped at a divisor of the car's sample interval.

    Returns
    -------
    numpy.ndarray, shape (n, sc.model.nq)

    Raises
    ------
    ParameterError
        Without the car's qpos or the passenger's equilibrium, or if the car's interval is
        not a whole multiple of the passenger's step.
    """
    if car.qpos is None or pm.equilibrium is None:
        raise ParameterError("a one-way scene needs the car's qpos and the passenger's equilibrium")
    k = round(car.dt / driven.timestep)
    if k < 1 or abs(k * driven.timestep - car.dt) > 1e-9 * car.dt:
        raise ParameterError(
            f"the car's sample interval {car.dt:g} s is not a multiple of the passenger's "
            f"step {driven.timestep:g} s"
        )
    p_q = np.vstack([pm.equilibrium.qpos[None], np.asarray(driven.qpos)[:-1]])[::k]
    n = min(car.t.size, p_q.shape[0])  # the passenger run may stop a sample short
    car_model = vehicle.load_model(car.params, car.seats, scene=False)
    m = sc.model
    q = np.empty((n, m.nq))
    filled = np.zeros(m.nq, bool)
    for j in range(m.njnt):
        jn = m.joint(j)
        a, width = int(jn.qposadr[0]), _qpos_width(int(jn.type[0]))
        if jn.name.startswith(PREFIX):
            src, rows = pm.model.joint(jn.name[len(PREFIX) :]), p_q
        else:
            src, rows = car_model.joint(jn.name), car.qpos
        b = int(src.qposadr[0])
        q[:, a : a + width] = rows[:n, b : b + width]
        filled[a : a + width] = True
    if not filled.all():  # pragma: no cover - every joint has a source
        raise ParameterError("one_way_scene_qpos: some scene joints have no source")
    return q


def _qpos_width(joint_type: int) -> int:
    return {
        int(mujoco.mjtJoint.mjJNT_FREE): 7,
        int(mujoco.mjtJoint.mjJNT_BALL): 4,
    }.get(joint_type, 1)


def save_one_way_run(
    directory,
    pm: psg.PassengerModel,
    car: vehicle.CarRun,
    driven: psg.DrivenRun,
    *,
    seat: str = "rr",
    road_spec: dict | None = None,
    label: str | None = None,
    signals: dict | None = None,
):
    """Save a one-way run (car alone, then the passenger driven by its seat motion) as a
    scene run for ``ridecomfort render``: :func:`one_way_scene_qpos` on the scene model
    of the same passenger, vehicle and seat; ``meta.coupling`` = "one-way".

    Parameters
    ----------
    directory : str or pathlib.Path
    pm : PassengerModel
    car : vehicle.CarRun
    driven : DrivenRun
    seat : {"fl", "fr", "rl", "rr"}
    road_spec : dict, optional
    label : str, optional
    signals : dict, optional

    Returns
    -------
    pathlib.Path
        The run's directory.
    """
    sc = build_scene(pm, vparams=car.params, seats=car.seats, seat=seat, visual=False)
    q = one_way_scene_qpos(sc, car, pm, driven)
    meta = scene_meta(sc, road_spec)
    meta["coupling"] = "one-way"
    if label is not None:
        meta["label"] = label
    return save_run(
        directory,
        kind="scene",
        t=car.t[: q.shape[0]],
        qpos=q,
        signals=dict(signals or {}),
        meta=meta,
        reference_qpos=q[0],
    )


def model_for_run(run: SavedRun, *, solve_equilibrium: bool = True):
    """Rebuild the compiled :class:`mujoco.MjModel` a run's ``qpos`` belongs to.

    Parameters
    ----------
    run : SavedRun
    solve_equilibrium : bool
        Passenger runs: build with :func:`ridecomfort_mj.passenger.load` (preload and
        equilibrium solved, ~1 s, the model the run was simulated with). ``False`` builds
        the stress-free model (same kinematics and ``qpos`` layout, enough for rendering).

    Returns
    -------
    mujoco.MjModel

    Raises
    ------
    ParameterError
        (a ValueError) The saved parameters cannot be rebuilt, or the model's ``nq``
        differs from the run's.
    """
    meta = run.meta
    if run.kind == "passenger":
        timestep = meta.get("timestep")
        model = psg.load(
            passenger_parameters(run), timestep=timestep, equilibrium=solve_equilibrium
        ).model
    elif run.kind == "car":
        params = dataclass_from_dict(
            vehicle.VehicleParameters, meta.get("vehicle_parameters") or {}
        )
        seats = dataclass_from_dict(
            vehicle.SeatTrackPositions, meta.get("seat_track_positions") or {}
        )
        road_meta = meta.get("road")
        rd = None if road_meta is None else road_from_meta(road_meta, run.path)
        model = vehicle.load_model(params, seats, scene=True, road=rd)
    else:  # scene
        model = model_from_meta(meta)
    if not isinstance(model, mujoco.MjModel):  # pragma: no cover - defensive
        raise TypeError(f"model builder returned {type(model).__name__}")
    if model.nq != run.qpos.shape[1]:
        raise ParameterError(
            f"{run.path}: the rebuilt {run.kind} model has nq = {model.nq}, the "
            f"run's qpos has {run.qpos.shape[1]} columns (saved with different "
            f"parameters or another model version)"
        )
    return model
