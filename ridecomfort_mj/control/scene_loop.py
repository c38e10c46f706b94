"""The closed loop inside the two-way ride scene (car + seat + passenger in one model)."""

from __future__ import annotations

import math

import mujoco
import numpy as np

from ridecomfort_mj import passenger as psg
from ridecomfort_mj import scene as scene_mod
from ridecomfort_mj.control.actuators import IDEAL, Actuators, contact_gate
from ridecomfort_mj.control.closed_loop import ClosedLoopRun, Compensator, compensator
from ridecomfort_mj.control.lqg import LQGDesign
from ridecomfort_mj.control.plant import CONTROL_INPUTS, MEASUREMENTS, pad_force_sensors
from ridecomfort_mj.simcheck import check_warnings

# ---------------------------------------------------------------------------------------
# the ride scene (two-way coupled car + passenger): the loop as a per-step hook
# ---------------------------------------------------------------------------------------


class SceneLoop:
    """The observer-based controller as an ``on_step(t, data)`` hook for a model stepped
    elsewhere — :func:`ridecomfort_mj.vehicle.run` / :func:`ridecomfort_mj.scene.run_scene`
    call it before every ``mj_step``.

    At call k, ``data.sensordata`` holds the sensors MuJoCo evaluated at the previous
    step's start state x_{k-1}; the observer advances with them (prediction form, as
    :func:`run_closed_loop`), then the command for step k is written to the seat
    actuators. The first call takes the measurements' equilibrium values (the run starts
    at the solved static equilibrium of car and passenger).

    Measured disturbances (``lqg.measured_disturbance``): the seat-base accelerometer
    (``<prefix>acc_seat_track``, MuJoCo framelinacc = a − g, world frame) gives
    a_U_s (along the heading) and a_W_s (world vertical) at x_{k-1}; the chassis angular
    acceleration sensor ``angacc_chassis`` turned into the chassis frame gives α_p; θ_p
    is the chassis pitch (nose down positive) from its free-joint quaternion, relative to
    the first call.

    Parameters
    ----------
    model : mujoco.MjModel
        The scene model (its timestep is the compensator's sample time).
    controller : LQGDesign or Compensator
        The controller (a discrete design must have dt = the model timestep).
    prefix : str
        Name prefix of the passenger's actuators and sensors in the scene.
    actuators : Actuators
        Actuator dynamics between command and applied force.
    chassis_joint : str
        The car's free joint (measured disturbances only).
    gravity : float, optional
        |g| [m/s²] added back to the accelerometer (default: the model's).
    seat : Seat, optional
        The passenger's seat: its push-only pads gate the lumbar and thorax forces
        (:func:`~ridecomfort_mj.control.actuators.contact_gate`); None: no gate.

    Attributes
    ----------
    force_cmd, force : list of ndarray (3,)
        Commanded and applied forces of every call [N].
    x_hat : list of ndarray
        The estimate used at every call.

    Examples
    --------
    A slide joint stands in for the seat (three motors, three position sensors) with a
    one-state compensator (``Φ = 0``, ``Γ_y = [1, 0, 0]``, ``K = 50 N/m``, h = 0.01 s):
    the first call stores y_eq and commands 0; after the measurement moves by 0.02 m the
    estimate is 0.02 m and the hip force −K x̂ = −1 N:

    >>> import mujoco
    >>> import numpy as np
    >>> from ridecomfort_mj.control import closed_loop, scene_loop
    >>> xml = (
    ...     "<mujoco><option timestep='0.01'/><worldbody><body><joint name='x' type='slide'/>"
    ...     "<geom size='.1' mass='1'/></body></worldbody><actuator>"
    ...     + "".join(f"<motor name='passenger_{a}' joint='x'/>" for a in ("F_cH", "F_cL", "F_cT"))
    ...     + "</actuator><sensor>"
    ...     + "".join(f"<jointpos name='passenger_{s}' joint='x'/>" for s in (
    ...         "q_seat_cushion", "length_backrest_lumbar", "length_backrest_thorax"))
    ...     + "</sensor></mujoco>")
    >>> m = mujoco.MjModel.from_xml_string(xml)
    >>> d = mujoco.MjData(m)
    >>> comp = closed_loop.Compensator(
    ...     K=np.array([[50.0], [0.0], [0.0]]), Phi=np.zeros((1, 1)),
    ...     Gamma_u=np.array([[0.01, 0.0, 0.0]]), Gamma_y=np.array([[1.0, 0.0, 0.0]]),
    ...     y_eq=np.zeros(3), h=0.01, n_plant=1)
    >>> loop = scene_loop.SceneLoop(m, comp)
    >>> mujoco.mj_forward(m, d)
    >>> loop(0.0, d)
    >>> d.qpos[0] = 0.02
    >>> mujoco.mj_forward(m, d)
    >>> loop(0.01, d)
    >>> loop.x_hat[-1], d.ctrl
    (array([0.02]), array([-1., -0., -0.]))
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        controller: LQGDesign | Compensator,
        *,
        prefix: str = "passenger_",
        actuators: Actuators = IDEAL,
        chassis_joint: str = "chassis_free",
        gravity: float | None = None,
        seat=None,
    ):
        h = model.opt.timestep
        self.comp = (
            controller if isinstance(controller, Compensator) else compensator(controller, h)
        )
        #: the design's observer and cost (None for a bare Compensator)
        self.observer = getattr(controller, "observer", None)
        self.cost = getattr(controller, "cost", None)
        self.act = actuators
        self.ids = np.array([model.actuator(prefix + a).id for a in CONTROL_INPUTS])
        # the push-only pads' force sensors (None without a seat: a stand-in model)
        self.pad_force_adr = None if seat is None else pad_force_sensors(model, seat, prefix)
        self.madr = np.array([model.sensor(prefix + s).adr[0] for s in MEASUREMENTS])
        self.use_w = self.comp.Gamma_w is not None
        if self.use_w:
            self.acc_adr = model.sensor(prefix + "acc_seat_track").adr[0]
            self.angacc_adr = model.sensor("angacc_chassis").adr[0]
            self.qadr = model.joint(chassis_joint).qposadr[0]
        self.g = np.array(
            [0.0, 0.0, -float(np.linalg.norm(model.opt.gravity) if gravity is None else gravity)]
        )
        self.dyn = actuators.dynamics(h)
        self.M = np.hstack(
            [self.comp.Phi, self.comp.Gamma_u, self.comp.Gamma_y]
            + ([] if self.comp.Gamma_w is None else [self.comp.Gamma_w])
        )
        self.z = np.zeros(self.M.shape[1])
        self.xh = np.zeros(self.comp.Phi.shape[0])
        self.k = 0
        self.y_eq = None
        self.u_prev = np.zeros(3)
        self.frame_prev: tuple[np.ndarray, float, float] | None = None
        self.theta0 = 0.0
        self.force_cmd: list[np.ndarray] = []
        self.force: list[np.ndarray] = []
        self.x_hat: list[np.ndarray] = []

    def _frame(self, data):
        m = np.empty(9)
        mujoco.mju_quat2Mat(m, data.qpos[self.qadr + 3 : self.qadr + 7])
        R = m.reshape(3, 3)
        theta = math.asin(max(-1.0, min(1.0, -R[2, 0])))
        heading = math.atan2(R[1, 0], R[0, 0])
        return R, theta, heading

    def __call__(self, t: float, data: mujoco.MjData) -> None:
        nx = self.xh.size
        if self.k == 0:
            self.y_eq = data.sensordata[self.madr].copy()
            if self.use_w:
                self.theta0 = self._frame(data)[1]
        else:
            z = self.z
            z[:nx] = self.xh
            z[nx : nx + 3] = (
                self.u_prev if self.act.observer_input == "applied" else self.force_cmd[-1]
            )
            z[nx + 3 : nx + 6] = data.sensordata[self.madr] - self.y_eq
            if self.use_w:
                assert self.frame_prev is not None  # set by every earlier step when use_w
                R, theta, heading = self.frame_prev
                a = data.sensordata[self.acc_adr : self.acc_adr + 3] + self.g
                alpha = R.T @ data.sensordata[self.angacc_adr : self.angacc_adr + 3]
                z[nx + 6 :] = (
                    a[0] * math.cos(heading) + a[1] * math.sin(heading),
                    a[2],
                    alpha[1],
                    theta - self.theta0,
                )
            self.xh = self.M @ z
        if self.use_w:
            self.frame_prev = self._frame(data)
        self.x_hat.append(self.xh.copy())
        u = -(self.comp.K @ self.xh)
        self.force_cmd.append(u)
        u = self.dyn.step(u)
        if self.pad_force_adr is not None:  # pad forces at x_(k-1), the last step's sensors
            u = contact_gate(u, data.sensordata, self.pad_force_adr)
        data.ctrl[self.ids] = u
        self.u_prev = u
        self.force.append(u)
        self.k += 1
        if self.k % 500 == 0:
            check_warnings(data, t, "scene closed loop")


def run_scene_closed_loop(
    sc,
    road,
    controller: LQGDesign | Compensator | None,
    *,
    speed: float,
    duration: float,
    actuators: Actuators = IDEAL,
    **kw,
):
    """Drive the ride scene (:func:`ridecomfort_mj.scene.build_scene`) over `road` with the
    active seat (``controller=None``: passive). Returns ``(SceneRun, SceneLoop | None)``;
    the run's passenger signals give the ARC (``metrics.arc.arc_total(run.t,
    run.passenger, sc.pm.q0)``), the loop holds the commanded and applied forces.

    Parameters
    ----------
    sc : Scene
        The ride scene.
    road : RoadProfile
        Road under the car.
    controller : LQGDesign, Compensator or None
        The active seat's controller; None is passive.
    speed : float
        Forward speed [m/s].
    duration : float
        Simulated time [s].
    actuators : Actuators
        Actuator dynamics.
    **kw
        Further keywords of :func:`ridecomfort_mj.scene.run_scene`.

    Returns
    -------
    tuple
        ``(SceneRun, SceneLoop or None)``.

    Raises
    ------
    DivergenceError
        Non-finite actuator forces (or a divergence detected by the scene run).
    """
    loop = None
    if controller is not None:
        loop = SceneLoop(sc.model, controller, actuators=actuators, seat=sc.pm.params.seat)
    run = scene_mod.run_scene(sc, road, speed=speed, duration=duration, on_step=loop, **kw)
    bad = [0]
    if loop is not None and not np.all(np.isfinite(np.asarray(loop.force))):
        bad[0] = 1
    if bad[0]:
        raise psg.DivergenceError("scene closed loop diverged (non-finite actuator forces)")
    return run, loop


def scene_run_as_closed_loop(
    run, loop: SceneLoop | None, q0: dict, wall_time: float = float("nan")
) -> ClosedLoopRun:
    """A :class:`ClosedLoopRun` view of a scene run (for :func:`summarize` and the plots).

    Applied forces from the loop (zeros for a passive run); the relative velocity across
    each actuator is the rate of its length from the recorded seat-compliance signals
    (cushion: length = -compression; backrest: length = rest - compression), by central
    differences, as :func:`one_way_plant` does for the tendons.

    Parameters
    ----------
    run : SceneRun
        A scene run (``t`` [s], ``passenger`` signals, ``car`` records).
    loop : SceneLoop or None
        Its loop (None: passive run, zero forces).
    q0 : dict
        Static deflections [m, rad] for the ARC.
    wall_time : float
        Wall-clock time of the run [s].

    Returns
    -------
    ClosedLoopRun
        Forces [N], power [W] (applied force times the actuator's length rate) and the
        passenger signals; no true state.
    """
    t = np.asarray(run.t)
    h = float(t[1] - t[0])
    n = t.size
    if loop is None:
        f = np.zeros((n, 3))
        fc = np.zeros((n, 3))
        xh = None
    else:
        f = np.asarray(loop.force)[:n]
        fc = np.asarray(loop.force_cmd)[:n]
        xh = np.asarray(loop.x_hat)[:n]
    sig = run.passenger
    v = np.column_stack(
        [-np.gradient(sig[s], h) for s in ("cushion", "backrest_lumbar", "backrest_thorax")]
    )
    return ClosedLoopRun(
        t=t,
        signals=sig,
        force_cmd=fc,
        force=f,
        power=f * v,
        x_hat=xh,
        x_true=None,
        qpos=run.car.qpos,
        qvel=np.empty((n, 0)),
        wall_time=wall_time,
        q0=q0,
    )
