"""The sampled compensator and the closed loop on the nonlinear passenger model (one-way plant)."""

from __future__ import annotations

import copy
import ctypes
import dataclasses
import time
from dataclasses import dataclass

import control as ct
import mujoco
import numpy as np
import scipy.linalg as sla
from mujoco import rollout as mj_rollout

from ridecomfort_mj import passenger as psg
from ridecomfort_mj.control import native as native_mod
from ridecomfort_mj.control.actuators import IDEAL, Actuators, contact_gate
from ridecomfort_mj.control.lqg import LQGDesign
from ridecomfort_mj.control.lqg import design as lqg_design
from ridecomfort_mj.control.plant import (
    ACTUATOR_LABELS,
    ARC_TERMS,
    PassengerSubsystem,
    Plant,
    passenger_subsystem,
)
from ridecomfort_mj.errors import ControlDesignError, DivergenceError, ParameterError
from ridecomfort_mj.metrics import arc as arc_mod
from ridecomfort_mj.metrics import iso2631, measured
from ridecomfort_mj.metrics.weighting import apply_weighting
from ridecomfort_mj.passenger import etd
from ridecomfort_mj.passenger import native as etd_native
from ridecomfort_mj.passenger.drive import RUNAWAY_ROTATION, RUNAWAY_TRANSLATION, check_runaway  # noqa: F401
from ridecomfort_mj.progress import ProgressCallback
from ridecomfort_mj.simcheck import check_warnings

# ---------------------------------------------------------------------------------------
# sampled compensator and actuator dynamics
# ---------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Compensator:
    """Sampled observer-based controller at step ``h``:
    ``x̂[k+1] = Φ x̂[k] + Γ_u u[k] + Γ_y (y[k] - y_eq)``, ``u_cmd[k] = -K x̂[k]``.

    Discrete designs: Φ = A - L C, Γ_u = B, Γ_y = L (Kalman prediction form).
    Continuous designs: the zero-order-hold discretization of the continuous observer
    ``x̂' = (A - L C) x̂ + B u + L y``. Comfort designs append the weighting filters'
    states, driven by the estimated acceleration: ``x_f⁺ = A_f x_f + B_f (C_a x̂ + D_a u)``
    (plus ``D_w w`` with the seat-track-input observer); ``x̂`` then is ``[x̂; x_f]``.
    ``n_plant``: the number of passenger states at the front of x̂.

    Attributes
    ----------
    K : ndarray (3, n_c)
        Feedback gain [N per unit of x̂].
    Phi : ndarray (n_c, n_c)
        Estimate transition (without the feedback).
    Gamma_u : ndarray (n_c, 3)
        Force input [per N].
    Gamma_y : ndarray (n_c, 3)
        Measurement input [per m].
    y_eq : ndarray (3,)
        Measurements at equilibrium [m].
    h : float
        Sample time [s].
    Gamma_w : ndarray (n_c, 4) or None
        Measured seat-track disturbances (``seat-track-input`` observer).
    n_plant : int
        Passenger states at the front of x̂.
    """

    K: np.ndarray
    Phi: np.ndarray
    Gamma_u: np.ndarray
    Gamma_y: np.ndarray
    y_eq: np.ndarray
    h: float
    Gamma_w: np.ndarray | None = None  # measured seat-track disturbances (optional)
    n_plant: int = 50

    @property
    def nstates(self) -> int:
        """Number of compensator states."""
        return self.Phi.shape[0]


def compensator(lqg: LQGDesign, h: float) -> Compensator:
    """The sampled compensator of a design (see :class:`Compensator`).

    Parameters
    ----------
    lqg : LQGDesign
        Discrete (run at its own dt) or continuous (sampled at `h`).
    h : float
        Sample time [s].

    Returns
    -------
    Compensator
        The observer-based controller at `h`.

    Raises
    ------
    ControlDesignError
        A discrete design asked to run at another step.

    Examples
    --------
    A one-state loop (``x⁺ = x + h u``, h = 0.01 s, measured directly and seen as the
    first ARC deflection; observer gain L = 1, ``K h = 0.5``):

    >>> import numpy as np
    >>> from ridecomfort_mj.control import closed_loop, lqg
    >>> h = 0.01
    >>> toy = lqg.integrator_loop(h, 0.5, arc_output=True)

    The Kalman prediction form: Φ = A − L C = 0 (deadbeat), Γ_u = B, Γ_y = L:

    >>> c = closed_loop.compensator(toy, h)
    >>> c.Phi, c.Gamma_u[0, 0], c.nstates
    (array([[0.]]), np.float64(0.01), 1)
    >>> closed_loop.compensator(toy, 0.001)
    Traceback (most recent call last):
    ...
    ridecomfort_mj.errors.ControlDesignError: discrete design at dt = 0.01 s cannot run at h = ...
    """
    sub, K, L = lqg.subsystem, lqg.lqr.K, lqg.kalman.L
    A, B, C = sub.A, sub.B_control, sub.C_measure
    n = A.shape[0]
    if lqg.dt:
        if abs(lqg.dt - h) > 1e-12:
            raise ControlDesignError(f"discrete design at dt = {lqg.dt} s cannot run at h = {h} s")
        Gw = sub.B_disturbance if lqg.measured_disturbance else None
        cf = lqg.comfort
        if cf is None:
            return Compensator(K, A - L @ C, B, L, sub.y_eq, h, Gw, n)
        nf = cf.nstates
        Phi = np.block([[A - L @ C, np.zeros((n, nf))], [cf.B @ cf.Ca, cf.A]])
        Gu = np.vstack([B, cf.B @ cf.Da])
        Gy = np.vstack([L, np.zeros((nf, L.shape[1]))])
        if Gw is not None:
            Gw = np.vstack([Gw, cf.B @ cf.Dw])
        return Compensator(K, Phi, Gu, Gy, sub.y_eq, h, Gw, n)
    Bo = np.hstack([B, L, sub.B_disturbance])
    M = np.zeros((n + Bo.shape[1], n + Bo.shape[1]))
    M[:n, :n] = A - L @ C
    M[:n, n:] = Bo
    E = sla.expm(M * h)
    return Compensator(
        K,
        E[:n, :n],
        E[:n, n : n + 3],
        E[:n, n + 3 : n + 6],
        sub.y_eq,
        h,
        E[:n, n + 6 :] if lqg.measured_disturbance else None,
        n,
    )


#: Steppers of :func:`run_closed_loop`: the plant's own step (``"rk4"``: ``mj_step``, the
#: model's integrator) or the passenger's exponential-Euler step (``"etd"``,
#: :mod:`ridecomfort_mj.passenger.etd`; issue 21).
STEPPERS = ("rk4", "etd")


def zoh_subsystem(sub: PassengerSubsystem, h: float) -> PassengerSubsystem:
    """The continuous passenger subsystem `sub` sampled at `h` [s] with a zero-order hold
    on every input (forces, seat-track accelerations, pitch angle).

    This is the exact discrete model of what the ETD stepper does to the linear plant
    (u held over the step, x_{k+1} = e^{hA} x_k + h φ₁(hA) B u_k), so a controller
    designed on it is discretised at the ETD step, as the default discrete design
    (differences of ``mj_step``, :func:`ridecomfort_mj.control.plant.passenger_subsystem`)
    is discretised at the model's RK4 step. ``dropped_coupling`` keeps the continuous
    value [1/s², 1/s].

    Parameters
    ----------
    sub : PassengerSubsystem
        Continuous (``passenger_subsystem(pm, "continuous")``).
    h : float
        Sample time [s], > 0.

    Returns
    -------
    PassengerSubsystem
        The same states, inputs and outputs, ``dt`` = h.

    Raises
    ------
    ControlDesignError
        A discrete `sub`.
    ParameterError
        `h` not a positive number.

    Examples
    --------
    The zero-order hold of ``ẋ = u`` is exactly ``x⁺ = x + h u``:

    >>> import control as ct
    >>> import numpy as np
    >>> from ridecomfort_mj.control import closed_loop, plant
    >>> B = np.zeros((1, 7))
    >>> B[0, 0] = 1.0
    >>> sys = ct.ss([[0.0]], B, np.zeros((12, 1)), np.zeros((12, 7)), 0,
    ...             inputs=list(plant.CONTROL_INPUTS + plant.DISTURBANCE_INPUTS),
    ...             outputs=list(plant.ARC_TERMS + plant.MEASUREMENTS + plant.ACCELERATIONS),
    ...             name="passenger_continuous")
    >>> sub = plant.PassengerSubsystem(sys, {}, np.zeros(3), np.zeros(1), 0.0)
    >>> d = closed_loop.zoh_subsystem(sub, 0.01)
    >>> d.dt, d.A, float(d.B_control[0, 0]), d.sys.name
    (0.01, array([[1.]]), 0.01, 'passenger_zoh')
    """
    if sub.dt:
        raise ControlDesignError("zoh_subsystem needs a continuous subsystem (kind='continuous')")
    if not (np.isfinite(h) and h > 0):
        raise ParameterError(f"the sample time must be a positive number of seconds, got {h}")
    sys_d = ct.c2d(sub.sys, float(h), method="zoh")
    sys_d = ct.ss(
        sys_d.A,
        sys_d.B,
        sys_d.C,
        sys_d.D,
        float(h),
        states=sub.sys.state_labels,
        inputs=sub.sys.input_labels,
        outputs=sub.sys.output_labels,
        name=sub.sys.name.replace("continuous", "zoh"),
    )
    return dataclasses.replace(sub, sys=sys_d)


def at_timestep(pm: psg.PassengerModel, h: float) -> psg.PassengerModel:
    """The same passenger (same equilibrium, same parameters) with model timestep `h` [s]:
    the plant of an ETD closed loop at h (``one_way_plant(at_timestep(pm, h), inp)``). Its
    RK4 stability limit is not checked: only the ETD stepper may run it beyond that.

    Parameters
    ----------
    pm : PassengerModel
        The passenger model.
    h : float
        New timestep [s], > 0.

    Returns
    -------
    PassengerModel
        A copy with its own MjModel; `pm` is unchanged.

    Raises
    ------
    ParameterError
        `h` not a positive number.
    """
    if not (np.isfinite(h) and h > 0):
        raise ParameterError(f"timestep must be a positive number of seconds, got {h}")
    m = copy.deepcopy(pm.model)
    m.opt.timestep = float(h)
    return dataclasses.replace(pm, model=m)


def etd_design(pm: psg.PassengerModel, h: float, **design_kwargs) -> LQGDesign:
    """The LQG design (:func:`ridecomfort_mj.control.design`, any of its keywords) on the
    passenger subsystem linearized in continuous time and sampled at the ETD step `h` [s]
    with a zero-order hold (:func:`zoh_subsystem`): the LQR and the Kalman observer run at
    the ETD step's sample rate. Use it with ``run_closed_loop(..., stepper="etd")`` on a
    plant whose model timestep is `h` (:func:`at_timestep`).

    Parameters
    ----------
    pm : PassengerModel
        Loaded at equilibrium.
    h : float
        ETD step [s], > 0.
    **design_kwargs
        Keywords of :func:`ridecomfort_mj.control.design` (not ``kind`` or
        ``subsystem``).

    Returns
    -------
    LQGDesign
        A discrete design with ``dt`` = h.
    """
    sub = zoh_subsystem(passenger_subsystem(pm, "continuous"), h)
    return lqg_design(pm, "discrete", subsystem=sub, **design_kwargs)


def _etd_step(P: etd.Propagators, h: float):
    """One ETD step of :func:`ridecomfort_mj.passenger.etd.rollout_numpy` as a plant step
    ``step(model, data)`` (ctrl already written): afterwards ``data.sensordata`` holds the
    sensors at the step's start state, as after ``mj_step``."""
    nv = P.model.nv
    f = np.empty(2 * nv)

    def step(m, d):
        mujoco.mj_forward(m, d)
        f[:nv] = d.qvel
        f[nv:] = d.qacc
        dx = P(etd.engagement(m, d, P.one_sided)) @ f
        mujoco.mj_integratePos(m, d.qpos, dx[:nv], 1.0)
        d.qvel[:] += dx[nv:]
        d.time += h

    return step


@dataclass(frozen=True)
class ClosedLoopRun:
    """A closed-loop (or passive) run. Arrays are per step k (state x_k at ``t[k]``).

    ``force_cmd``, ``force`` (applied) and ``power`` [W] are (n, 3) for hip (F_cH),
    lumbar (F_cL), thorax (F_cT); power = applied force × relative velocity across the
    actuator (``actuator_force · actuator_velocity``: positive when the actuator does
    work on the passenger-seat system). ``x_hat`` (n, 50) the observer estimate (None
    passive). ``signals`` from :attr:`Plant.signals`. ``wall_time`` [s].

    Attributes
    ----------
    t : ndarray (n,)
        Time of each step [s].
    signals : dict
        Named signals (SI units), including the six ARC deflections [m, rad].
    force_cmd, force : ndarray (n, 3)
        Commanded and applied actuator forces [N].
    power : ndarray (n, 3)
        Actuator power [W].
    x_hat, x_true : ndarray (n, 50) or None
        Observer estimate and true passenger state (if recorded) [m, rad, m/s, rad/s].
    qpos, qvel : ndarray
        Recorded positions and velocities of the model.
    wall_time : float
        Wall-clock time of the run [s].
    q0 : dict
        Static deflections [m, rad] for the ARC.

    Examples
    --------
    1000 steps of 1 ms are 1 s of simulated time:

    >>> import numpy as np
    >>> from ridecomfort_mj.control.closed_loop import ClosedLoopRun
    >>> run = ClosedLoopRun(1e-3 * np.arange(1000), {}, None, None, None, None, None,
    ...                     None, None, wall_time=0.5, q0={})
    >>> run.duration, run.real_time_factor
    (1.0, 2.0)
    """

    t: np.ndarray
    signals: dict
    force_cmd: np.ndarray
    force: np.ndarray
    power: np.ndarray
    x_hat: np.ndarray | None
    x_true: np.ndarray | None
    qpos: np.ndarray
    qvel: np.ndarray
    wall_time: float
    q0: dict

    @property
    def duration(self) -> float:
        """Simulated time [s]."""
        return float(self.t[-1] - self.t[0] + (self.t[1] - self.t[0]))

    @property
    def real_time_factor(self) -> float:
        """Simulated seconds per wall-clock second."""
        return self.duration / self.wall_time

    def arc_running(self, weights=arc_mod.EQ84_WEIGHTS):
        """Running ARC(t) [s] (Eq. 81/84).

        Parameters
        ----------
        weights : mapping of str to float
            w_i per ARC term [-] (default Eq. 84).

        Returns
        -------
        tuple of ndarray
            As :func:`ridecomfort_mj.metrics.arc.arc_running`: time [s] and ARC(t) [s].
        """
        return arc_mod.arc_running(self.t, self.signals, self.q0, weights)

    def arc(self, weights=arc_mod.EQ84_WEIGHTS) -> float:
        """Total ARC of the run [s] (Eq. 84 by default).

        Parameters
        ----------
        weights : mapping of str to float
            w_i per ARC term [-].

        Returns
        -------
        float
            ARC [s].
        """
        return arc_mod.arc_total(self.t, self.signals, self.q0, weights)


def _passenger_state_index(model: mujoco.MjModel) -> tuple[np.ndarray, np.ndarray]:
    j = psg.passenger_dof_joints()
    return (
        np.array([model.joint(n).qposadr[0] for n in j]),
        np.array([model.joint(n).dofadr[0] for n in j]),
    )


#: Steps per ``mujoco.rollout`` call of the native closed loop (warnings and progress
#: are checked after each).
CHUNK = 2000


def run_closed_loop(
    plant: Plant,
    controller: LQGDesign | Compensator | None,
    *,
    actuators: Actuators = IDEAL,
    x_hat0: np.ndarray | None = None,
    state_feedback: bool = False,
    x_eq: np.ndarray | None = None,
    record_state: bool = False,
    progress: ProgressCallback | None = None,
    native: bool | None = None,
    stepper: str = "rk4",
) -> ClosedLoopRun:
    """Run the nonlinear plant with the observer-based controller in the loop (Eq. 89).

    Each step k: the observer estimate x̂_k (built from measurements up to y_{k-1}, the
    sensors MuJoCo evaluated at the previous step's start state) gives the command
    ``u_cmd = -K x̂_k``; the actuator model turns it into the applied force; the plant
    writes its disturbance inputs and steps; the sensors of x_k are read back and the
    observer advances. ``controller=None`` runs the passive seat (zero active force).

    Parameters
    ----------
    plant : Plant
        The nonlinear model to step (e.g. :func:`ridecomfort_mj.control.one_way_plant`).
    controller : LQGDesign, Compensator or None
        The controller; None is the passive seat.
    actuators : Actuators
        Delay, lag, limits, push-only.
    x_hat0 : (50,) array, optional
        Initial estimate (default 0: equilibrium).
    state_feedback : bool
        Use the true passenger state (from qpos/qvel, relative to `x_eq`) instead of the
        observer: the spec's full-state LQR step of Section 5.4.
    record_state : bool
        Record the true passenger state (needs `x_eq`, default the plant's reset state).
    progress : callable, optional
        ``progress(done, total, "closed-loop steps")`` every 500 steps (every
        :data:`CHUNK` steps on the native path) (:mod:`ridecomfort_mj.progress`).
    native : bool or None
        Step in C: ``mujoco.rollout`` chunks with the compensator and the actuator
        dynamics in the native ``mjcb_control`` callback (``control/native/closed_loop.c``;
        the passive seat needs no callback). ``None`` (default): native when it applies
        (a plant with ``input_ctrl`` and, for measured disturbances, ``disturbance_reads``;
        no ``state_feedback``; no other control callback installed) and the library
        builds, else this Python loop (the reference). ``False``: the Python loop. The
        two agree to round-off (the order of the sums in K x̂ and M z; tested to 1e-12).
    stepper : {"rk4", "etd"}
        ``"rk4"`` (default): the plant's step (``mj_step``). ``"etd"``: the switched
        exponential-Euler step of the passenger (:mod:`ridecomfort_mj.passenger.etd`: one
        ``mj_forward`` per step, so muscles, pads, contacts and the seat actuators are
        MuJoCo's; the applied force u is held over the step) at the plant model's
        timestep h, which may exceed RK4's limit: build the plant at h
        (:func:`at_timestep`) and the controller at h (:func:`etd_design`, or a continuous
        design). Native: the passenger's C ETD loop with the same ``mjcb_control``
        filter, called once per step (bit-identical to the Python loop).
    x_eq : (50,) array, optional
        Equilibrium passenger state for `state_feedback` / `record_state` [m, rad, m/s,
        rad/s].

    Returns
    -------
    ClosedLoopRun
        Signals, forces [N], power [W] and (optionally) the states of every step.

    Raises
    ------
    ParameterError
        An unknown `stepper`.
    ControlDesignError
        ``stepper="etd"`` on a plant with its own step function, a discrete controller at
        another timestep, `x_hat0` of the wrong shape, ``state_feedback`` with a comfort
        design, measured disturbances the plant does not provide, or ``native=True``
        where the native loop does not apply.
    DivergenceError
        A MuJoCo warning, a non-finite state at the end, or a runaway of the passenger.
    """
    if stepper not in STEPPERS:
        raise ParameterError(f"stepper must be one of {', '.join(STEPPERS)}, got {stepper!r}")
    m = plant.model
    data = plant.reset()
    h = m.opt.timestep
    n = plant.n_steps
    P = None
    if stepper == "etd":
        if plant.step is not mujoco.mj_step:
            raise ControlDesignError(
                "stepper='etd' replaces mj_step; this plant steps with its own function"
            )
        P = etd.Propagators(m, data.qpos.copy(), h)
    step = plant.step if P is None else _etd_step(P, h)
    comp = None
    if controller is not None:
        comp = controller if isinstance(controller, Compensator) else compensator(controller, h)
    ids = plant.actuator_ids
    madr = plant.measurement_adr
    need_state = state_feedback or record_state
    # the passenger's joints, only where the true state is used (a plant may be another model)
    qadr, dadr = _passenger_state_index(m) if need_state else (np.zeros(0, int),) * 2
    if x_eq is None:
        x_eq = np.concatenate([data.qpos[qadr], np.zeros(len(dadr))])
    dyn = actuators.dynamics(h)
    use_applied = actuators.observer_input == "applied"

    npx = len(qadr) + len(dadr)
    nx = comp.nstates if comp is not None else npx
    sens = np.empty((n, m.nsensordata))
    qpos = np.empty((n, m.nq))
    qvel = np.empty((n, m.nv))
    f_cmd = np.zeros((n, 3))
    f_app = np.zeros((n, 3))
    power = np.zeros((n, 3))
    xh_rec = np.empty((n, nx)) if comp is not None else None
    xt_rec = np.empty((n, npx)) if record_state else None
    if state_feedback and comp is not None and comp.nstates != npx:
        # the comfort design's filter states are run on the true state's acceleration
        raise ControlDesignError(
            "state_feedback needs a design without extra controller states (cost='arc')"
        )
    if comp is not None:
        xh = np.zeros(nx) if x_hat0 is None else np.asarray(x_hat0, float).copy()
        if xh.shape != (nx,):
            raise ControlDesignError(f"x_hat0 must have shape ({nx},), got {xh.shape}")
        K = comp.K
        # one matrix for the observer update: x̂⁺ = [Φ Γu Γy] [x̂; u; y - y_eq]
        use_w = comp.Gamma_w is not None
        if use_w and plant.disturbance is None:
            raise ControlDesignError(
                "the design uses measured disturbances but the plant "
                "provides no disturbance(data, k)"
            )
        Gw = [] if comp.Gamma_w is None else [comp.Gamma_w]  # the w columns, when use_w
        M = np.hstack([comp.Phi, comp.Gamma_u, comp.Gamma_y, *Gw])
        z = np.zeros(M.shape[1])
        y_eq = comp.y_eq
    what = f"closed loop ({plant.name})"
    gate = plant.pad_force_adr  # the push-only pads' force sensors (-1: not gated)
    if gate is not None and not np.any(gate >= 0):
        gate = None
    lib = None
    if native is not False and _native_applies(
        plant, comp, state_feedback, use_w if comp else False
    ):
        lib = native_mod.library()
        if P is not None and etd_native.library() is None:
            lib = None
    if native and lib is None:
        raise ControlDesignError(
            "native=True: the native closed loop does not apply to this run "
            "(plant without input_ctrl, state_feedback, another control "
            "callback, NumPy without scipy-openblas64's cblas_dgemv) or "
            "its library did not build"
        )
    t_wall = time.perf_counter()
    if lib is not None:
        xh_init = xh if comp is not None else None
        (_step_native if P is None else _step_native_etd)(
            lib,
            plant,
            data,
            comp,
            actuators,
            xh_init,
            use_applied,
            sens,
            qpos,
            qvel,
            f_cmd,
            f_app,
            xh_rec,
            what,
            progress,
            P,
        )
    for k in range(n if lib is None else 0):
        qpos[k] = data.qpos
        qvel[k] = data.qvel
        if need_state:
            xt = np.concatenate([data.qpos[qadr], data.qvel[dadr]]) - x_eq
            if record_state:
                assert xt_rec is not None  # allocated when record_state
                xt_rec[k] = xt
        if comp is not None:
            assert xh_rec is not None  # allocated when comp is set
            xh_rec[k] = xh
            u = -(K @ (xt if state_feedback else xh))
            f_cmd[k] = u
            u = dyn.step(u)
            if gate is not None:  # the pad forces at x_(k-1): the last step's sensors
                u = contact_gate(u, data.sensordata, gate)
            data.ctrl[ids] = u
        plant.set_inputs(data, k)
        if comp is not None and use_w:
            assert plant.disturbance is not None  # checked (ControlDesignError) above
            w_k = plant.disturbance(data, k)
        step(m, data)
        # sensors and actuator quantities were evaluated at the step's start state x_k
        row = data.sensordata
        sens[k] = row
        if comp is not None:
            f_app[k] = u
            z[:nx] = xh
            z[nx : nx + 3] = u if use_applied else f_cmd[k]
            z[nx + 3 : nx + 6] = row[madr] - y_eq
            if use_w:
                z[nx + 6 :] = w_k
            xh = M @ z
        if (k + 1) % 500 == 0:
            check_warnings(data, plant.t0 + (k + 1) * h, what)
            if progress is not None:
                progress(k + 1, n, "closed-loop steps")
    wall = time.perf_counter() - t_wall
    check_warnings(data, plant.t0 + n * h, what)
    if lib is not None and record_state:
        assert xt_rec is not None  # allocated when record_state
        xt_rec[:] = np.concatenate([qpos[:, qadr], qvel[:, dadr]], axis=1) - x_eq
    if not np.all(np.isfinite(qpos[-1])):
        raise DivergenceError(f"{what} diverged: non-finite state at the end of the run")
    t = plant.t0 + h * np.arange(n)
    if plant.force_adr is not None:
        f_app = sens[:, plant.force_adr]  # actuatorfrc sensors at x_k (after ctrlrange clamping)
    if plant.actuator_velocity is not None:
        power = f_app * plant.actuator_velocity(sens, qpos, qvel, h)
    signals = plant.signals(sens, qpos, qvel)
    check_runaway(signals, plant.q0, what)
    return ClosedLoopRun(
        t=t,
        signals=signals,
        force_cmd=f_cmd,
        force=f_app,
        power=power,
        x_hat=xh_rec,
        x_true=xt_rec,
        qpos=qpos,
        qvel=qvel,
        wall_time=wall,
        q0=plant.q0,
    )


def _native_applies(
    plant: Plant, comp: Compensator | None, state_feedback: bool, use_w: bool
) -> bool:
    """True when :func:`_step_native` can run `plant` exactly as the Python loop does."""
    if plant.input_ctrl is None or plant.step is not mujoco.mj_step or state_feedback:
        return False
    if comp is not None and (
        mujoco.get_mjcb_control() is not None
        or comp.K.shape[0] != 3
        or (use_w and plant.disturbance_reads is None)
        or not (comp.K.flags.c_contiguous and comp.K.dtype == np.float64)
        or native_mod.numpy_gemv() is None
    ):
        return False
    return True


def _filter_entry(lib, plant, data, comp, actuators, xh0, use_applied, f_cmd, f_app, xh_rec, cps):
    """The native ``rc_filter`` of one run (registered; `cps` calls of the control callback
    per step) and the arrays C reads, to keep alive while it runs."""
    m = plant.model
    h = m.opt.timestep
    use_w = comp.Gamma_w is not None
    nx = comp.nstates
    Gw = [] if comp.Gamma_w is None else [comp.Gamma_w]  # the w columns, when use_w
    M = np.ascontiguousarray(np.hstack([comp.Phi, comp.Gamma_u, comp.Gamma_y, *Gw]), np.float64)
    K = comp.K  # C-contiguous float64 (_native_applies): as the Python loop's K @ x̂
    y_eq = np.ascontiguousarray(comp.y_eq, float)
    reads = plant.disturbance_reads if use_w else ()
    assert reads is not None  # _native_applies checked disturbance_reads when use_w
    w_src = np.array([1 if s == "qpos" else 0 for s, _ in reads] or [0], np.int32)
    w_idx = np.array([i for _, i in reads] or [0], np.int32)
    dyn = actuators.dynamics(h)
    dbuf = np.zeros((dyn.nd + 1, 3))
    xh = np.array(xh0, float)
    z = np.zeros(M.shape[1])
    keep = (M, K, y_eq, w_src, w_idx, dbuf, xh, z)  # alive while C reads them
    e = native_mod.FilterEntry()
    e.model, e.data = m._address, data._address
    e.nx, e.nw, e.gemv = nx, len(reads), native_mod.numpy_gemv()
    e.M, e.K, e.y_eq = M.ctypes.data, K.ctypes.data, y_eq.ctypes.data
    e.act[:] = [int(i) for i in plant.actuator_ids]
    e.meas[:] = [int(i) for i in plant.measurement_adr]
    e.w_src, e.w_idx = w_src.ctypes.data, w_idx.ctypes.data
    e.use_applied = int(use_applied)
    e.calls_per_step = cps
    e.nd, e.dbuf = dyn.nd, dbuf.ctypes.data
    if dyn.pade_c is not None:
        e.has_pade, e.pade_c = 1, dyn.pade_c
    if dyn.lag_a is not None:
        e.has_lag, e.lag_a = 1, dyn.lag_a
    if dyn.lim is not None:
        e.has_lim = 1
        e.lim[:] = [float(v) for v in dyn.lim]
    e.push = int(dyn.push)
    e.xh, e.z = xh.ctypes.data, z.ctypes.data
    e.n = plant.n_steps
    e.rec_xh, e.rec_cmd, e.rec_app = (xh_rec.ctypes.data, f_cmd.ctypes.data, f_app.ctypes.data)
    gate = plant.pad_force_adr
    e.gate[:] = [-1, -1, -1] if gate is None else [int(a) for a in gate]
    if lib.rc_register(ctypes.byref(e)) < 0:
        raise RuntimeError("native closed loop: too many runs registered at once")
    return e, keep


def _check_filter_calls(entry, n: int) -> None:
    if entry is not None and (entry.steps != n or entry.calls != n * entry.calls_per_step):
        raise RuntimeError(
            f"native closed loop: {entry.steps} filter steps and {entry.calls} "
            f"calls for {n} steps (a MuJoCo call other than the stepper's ran the callback)"
        )


def _drive_ctrl(plant: Plant, data: mujoco.MjData) -> np.ndarray:
    assert plant.input_ctrl is not None  # _native_applies checked it
    ids, values = plant.input_ctrl
    ctrl = np.tile(data.ctrl, (plant.n_steps, 1))
    ctrl[:, ids] = values
    return ctrl


def _step_native(
    lib,
    plant: Plant,
    data: mujoco.MjData,
    comp: Compensator | None,
    actuators: Actuators,
    xh0,
    use_applied: bool,
    sens,
    qpos,
    qvel,
    f_cmd,
    f_app,
    xh_rec,
    what: str,
    progress,
    P=None,
) -> None:
    """The Python loop's steps in C: ``mujoco.rollout`` chunks of :data:`CHUNK` steps from
    the full physics state (and warm start) of `data`, the seat-track inputs as the
    controls, and (active seat) the native ``mjcb_control`` filter writing the seat ctrl
    and the per-step records (x̂_k, commanded and applied force) itself."""
    m = plant.model
    h = m.opt.timestep
    n = plant.n_steps
    ctrl = _drive_ctrl(plant, data)
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    state = np.empty(mujoco.mj_stateSize(m, spec))
    q_at = mujoco.mj_stateSize(m, mujoco.mjtState.mjSTATE_TIME)
    v_at = q_at + m.nq
    entry = keep = None
    if comp is not None:
        cps = 4 if m.opt.integrator == mujoco.mjtIntegrator.mjINT_RK4 else 1
        entry, keep = _filter_entry(
            lib, plant, data, comp, actuators, xh0, use_applied, f_cmd, f_app, xh_rec, cps
        )
        prev = mujoco.get_mjcb_control()
        mujoco.set_mjcb_control(lib.control)
    try:
        for i0 in range(0, n, CHUNK):
            k = min(CHUNK, n - i0)
            mujoco.mj_getState(m, data, state, spec)
            qpos[i0] = state[q_at : q_at + m.nq]
            qvel[i0] = state[v_at : v_at + m.nv]
            after, sd = mj_rollout.rollout(
                m,
                data,
                state,
                ctrl[None, i0 : i0 + k],
                nstep=k,
                initial_warmstart=data.qacc_warmstart[None],
            )
            sens[i0 : i0 + k] = sd[0]
            qpos[i0 + 1 : i0 + k] = after[0, :-1, q_at : q_at + m.nq]
            qvel[i0 + 1 : i0 + k] = after[0, :-1, v_at : v_at + m.nv]
            check_warnings(data, plant.t0 + (i0 + k) * h, what)
            if progress is not None:
                progress(i0 + k, n, "closed-loop steps")
    finally:
        if entry is not None:
            mujoco.set_mjcb_control(prev)
            lib.rc_unregister(ctypes.byref(entry))
    _check_filter_calls(entry, n)
    del keep


def _step_native_etd(
    lib,
    plant: Plant,
    data: mujoco.MjData,
    comp: Compensator | None,
    actuators: Actuators,
    xh0,
    use_applied: bool,
    sens,
    qpos,
    qvel,
    f_cmd,
    f_app,
    xh_rec,
    what: str,
    progress,
    P=None,
) -> None:
    """The Python loop's ETD steps in C: the passenger's ETD loop
    (:func:`ridecomfort_mj.passenger.native.rollout`, chunks of :data:`CHUNK` steps) with
    the native filter as ``mjcb_control``, called once per step in the step's
    ``mj_forward`` at x_k (after the position sensors, before the actuation)."""
    m = plant.model
    h = m.opt.timestep
    n = plant.n_steps
    ctrl = _drive_ctrl(plant, data)
    entry = keep = None
    q_start, v_start = data.qpos.copy(), data.qvel.copy()
    if comp is not None:
        entry, keep = _filter_entry(
            lib, plant, data, comp, actuators, xh0, use_applied, f_cmd, f_app, xh_rec, 1
        )
        prev = mujoco.get_mjcb_control()
        mujoco.set_mjcb_control(lib.control)

    def on_chunk(done):
        check_warnings(data, plant.t0 + done * h, what)
        if progress is not None:
            progress(done, n, "closed-loop steps")

    try:
        out = etd_native.rollout(m, data, ctrl, P, h, chunk=CHUNK, on_chunk=on_chunk)
    finally:
        if entry is not None:
            mujoco.set_mjcb_control(prev)
            lib.rc_unregister(ctypes.byref(entry))
    assert out is not None  # run_closed_loop checked the library
    q_after, v_after, sd = out
    qpos[0], qvel[0] = q_start, v_start
    qpos[1:], qvel[1:] = q_after[:-1], v_after[:-1]
    sens[:] = sd
    _check_filter_calls(entry, n)
    del keep


# ---------------------------------------------------------------------------------------
# observer convergence (Fig. 41)
# ---------------------------------------------------------------------------------------


def observer_convergence(
    lqg: LQGDesign,
    x0: np.ndarray,
    *,
    duration: float = 5.0,
    threshold: float = 0.02,
    thresholds: tuple[float, ...] = (0.02, 0.10),
) -> dict:
    """Observer from a wrong initial estimate on the linear model (Fig. 41).

    The true linear system starts at `x0`, the estimate at 0, both under the same
    feedback-free input (u = 0, no disturbance). Returns the estimation error histories of
    the six ARC deflections and the convergence time [s]: the last time any of them
    exceeds `threshold` (default 2 %) of its own initial-error peak
    (``convergence_s``), and the same for each of `thresholds` (``convergence_by_threshold``,
    keys "2%", "10%").

    Parameters
    ----------
    lqg : LQGDesign
        The design (continuous ones are sampled at 1 ms).
    x0 : ndarray (n,)
        Initial true state (units of the subsystem's states).
    duration : float
        Simulated time [s].
    threshold : float
        Fraction of the initial-error peak [-] for ``convergence_s``.
    thresholds : tuple of float
        Further fractions [-].

    Returns
    -------
    dict
        ``t`` [s], ``error``/``estimate``/``true`` (n, 6) [m, rad], ``terms``,
        ``convergence_s`` [s], ``threshold``, ``convergence_by_threshold`` [s].

    Examples
    --------
    A one-state loop (``x⁺ = x + h u``, h = 0.01 s, measured directly and seen as the
    first ARC deflection; observer gain L = 1, ``K h = 0.5``):

    >>> import numpy as np
    >>> from ridecomfort_mj.control import closed_loop, lqg
    >>> h = 0.01
    >>> toy = lqg.integrator_loop(h, 0.5, arc_output=True)

    A deadbeat observer (A − L C = 0) has the state after one sample, 0.01 s:

    >>> r = closed_loop.observer_convergence(toy, np.array([0.01]), duration=0.1)
    >>> r["convergence_s"], r["convergence_by_threshold"]
    (0.01, {'2%': 0.01, '10%': 0.01})
    """
    sub = lqg.subsystem
    comp = compensator(lqg, sub.dt if sub.dt else 1e-3)
    A = sub.A if sub.dt else sla.expm(sub.A * comp.h)
    C = sub.C_measure
    n = round(duration / comp.h)
    npl = comp.n_plant
    Phi, Gy = comp.Phi[:npl, :npl], comp.Gamma_y[:npl]  # the estimate of the plant states
    x = np.asarray(x0, float).copy()
    xh = np.zeros_like(x)
    err = np.empty((n, 6))
    est = np.empty((n, 6))
    tru = np.empty((n, 6))
    for k in range(n):
        e = x - xh
        err[k] = sub.C_arc @ e
        est[k] = sub.C_arc @ xh
        tru[k] = sub.C_arc @ x
        y = C @ x
        xh = Phi @ xh + Gy @ y
        x = A @ x
    t = comp.h * np.arange(n)
    peak = np.abs(err).max(axis=0)

    def conv_time(thr):
        conv = 0.0
        for i in range(6):
            above = np.flatnonzero(np.abs(err[:, i]) > thr * peak[i])
            if above.size:
                conv = max(conv, float(t[min(above[-1] + 1, n - 1)]))
        return conv

    return {
        "t": t,
        "error": err,
        "estimate": est,
        "true": tru,
        "terms": ARC_TERMS,
        "convergence_s": conv_time(threshold),
        "threshold": threshold,
        "convergence_by_threshold": {f"{100 * th:g}%": conv_time(th) for th in thresholds},
    }


COMFORT_READINGS: dict[str, tuple[str, str]] = {
    "iso_a_w_x": ("m/s^2", "ISO 2631-1 a_w,x seat surface (Wd)"),
    "iso_a_w_z": ("m/s^2", "ISO 2631-1 a_w,z seat surface (Wk)"),
    "iso_a_v": ("m/s^2", "ISO 2631-1 vibration total value a_v (x, z; comfort factors)"),
    "iso_vdv_z": ("m/s^1.75", "ISO 2631-1 VDV z seat surface (Wk)"),
    "bs6841_vdv": ("m/s^1.75", "BS 6841 VDV seat surface (Wd x, Wb z; 4th-power sum)"),
    "vdi2057_k": ("-", "VDI 2057:1987 K value (z)"),
    "absorbed_power_w": ("W", "absorbed power (vertical)"),
    "head_a_w_z": ("m/s^2", "head vertical acceleration, Wk-weighted r.m.s."),
}
"""Every standard's reading of a run: key → (unit, what). Seat surface = the hip-cushion
mass (``acc_cushion``); ISO x = −world x (the passenger faces −x), z up; the sagittal
passenger model has no lateral (y) channel, so a_v and VDV combine x and z only."""

DIRECTIONS = ("axial", "shear", "rotary")


def comfort_readings(run: ClosedLoopRun) -> dict:
    """The :data:`COMFORT_READINGS` of a run (whole record; needs >= 1 s).

    Parameters
    ----------
    run : ClosedLoopRun
        Its signals must hold ``acc_cushion_x``, ``acc_cushion_z`` and ``acc_head_z``
        [m/s²] at a uniform step.

    Returns
    -------
    dict
        One number per :data:`COMFORT_READINGS` key, in the units listed there.
    """
    sig = run.signals
    t = run.t
    fs = 1.0 / float(t[1] - t[0])
    m = measured.evaluate(
        t, {"ax": -np.asarray(sig["acc_cushion_x"]), "az": np.asarray(sig["acc_cushion_z"])}
    ).metrics
    head = apply_weighting(np.asarray(sig["acc_head_z"]), fs, "Wk")
    return {
        "iso_a_w_x": m["per_axis"]["ax"]["a_w_rms"],
        "iso_a_w_z": m["per_axis"]["az"]["a_w_rms"],
        "iso_a_v": m["a_v_comfort"],
        "iso_vdv_z": m["per_axis"]["az"]["vdv"],
        "bs6841_vdv": m["bs6841_vdv"],
        "vdi2057_k": m["vdi2057_k"],
        "absorbed_power_w": m["absorbed_power_w"],
        "head_a_w_z": iso2631.weighted_rms(head),
    }


def _reduction(p: float, a: float) -> float:
    return 100.0 * (p - a) / p if p else float("nan")


def summarize(
    active: ClosedLoopRun, passive: ClosedLoopRun, *, t_early: float = 5.0, comfort: bool = True
) -> dict:
    """The control.json numbers of one passive/active pair.

    ARC passive/active [s] and the reduction [%] over the whole run and over its first
    `t_early` seconds (``arc_reduction_pct_5s``); the reduction split by direction (the
    sum of the L5S1 and L4L5 weighted energies of each direction, Fig. 44); per actuator
    peak and r.m.s. |force| [N] and power [W] (``total``: of the summed power), mean
    power; the six ARC energies; and (``comfort``) every standard's reading passive and
    active (``<key>_passive``, ``<key>_active`` for each :data:`COMFORT_READINGS` key,
    ``comfort_change_pct``: (active − passive)/passive, positive = worse).

    Parameters
    ----------
    active, passive : ClosedLoopRun
        Runs on the same input.
    t_early : float
        Early window [s].
    comfort : bool
        Add the standards' readings (needs runs of >= 1 s).

    Returns
    -------
    dict
        As above; units in the key names and in ``comfort_units``.
    """
    a_p, a_a = passive.arc(), active.arc()

    def per(arr, f):
        return {lab: float(f(arr[:, i])) for i, lab in enumerate(ACTUATOR_LABELS)}

    def rms(v):
        return np.sqrt(np.mean(v**2))

    tp, rp = passive.arc_running()
    _, ra = active.arc_running()
    k5 = int(np.searchsorted(tp, passive.t[0] + t_early - 1e-9))
    k5 = min(k5, tp.size - 1)
    tp_terms, ta_terms = arc_terms(passive), arc_terms(active)
    by_dir = {}
    for d in DIRECTIONS:
        p = sum(v for k, v in tp_terms.items() if k.endswith(d))
        a = sum(v for k, v in ta_terms.items() if k.endswith(d))
        by_dir[d] = _reduction(p, a)
    tot = active.power.sum(axis=1)
    out = {
        "arc_passive": a_p,
        "arc_active": a_a,
        "arc_reduction_pct": _reduction(a_p, a_a),
        "arc_reduction_pct_5s": _reduction(float(rp[k5]), float(ra[k5])),
        "arc_early_window_s": float(tp[k5] - passive.t[0]),
        "arc_reduction_by_direction": by_dir,
        "peak_power_w": {
            **per(active.power, lambda v: np.abs(v).max()),
            "total": float(np.abs(tot).max()),
        },
        "rms_power_w": {**per(active.power, rms), "total": float(rms(tot))},
        "mean_power_w": {**per(active.power, np.mean), "total": float(tot.mean())},
        "peak_force_n": per(active.force, lambda v: np.abs(v).max()),
        "rms_force_n": per(active.force, rms),
        "arc_terms_passive": tp_terms,
        "arc_terms_active": ta_terms,
    }
    if comfort:
        cp, ca = comfort_readings(passive), comfort_readings(active)
        for k in COMFORT_READINGS:
            out[f"{k}_passive"] = cp[k]
            out[f"{k}_active"] = ca[k]
        out["comfort_change_pct"] = {k: -_reduction(cp[k], ca[k]) for k in COMFORT_READINGS}
        out["comfort_units"] = {k: u for k, (u, _) in COMFORT_READINGS.items()}
    return out


def arc_terms(run: ClosedLoopRun) -> dict:
    """Weighted energies w_i E*_i of the six ARC terms [s] (Fig. 43).

    Parameters
    ----------
    run : ClosedLoopRun
        A run with the six ARC deflections in its signals.

    Returns
    -------
    dict of str to float
        Term name to weighted energy [s] (Eq. 84 weights).
    """
    e = arc_mod.energies(run.t, run.signals, run.q0, names=ARC_TERMS)
    return {k: float(arc_mod.EQ84_WEIGHTS[k] * e[k]) for k in ARC_TERMS}
