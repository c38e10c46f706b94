"""The linear passenger subsystem (inputs, states, outputs by name) and the one-way plant the
closed loop drives."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import control as ct
import mujoco
import numpy as np

from ridecomfort_mj import linearize as lin
from ridecomfort_mj import passenger as psg
from ridecomfort_mj.errors import ControlDesignError, ParameterError
from ridecomfort_mj.linearize import FD_EPS, transition_fd
from ridecomfort_mj.metrics import arc as arc_mod

CONTROL_INPUTS = ("F_cH", "F_cL", "F_cT")


ACTUATOR_LABELS = ("hip", "lumbar", "thorax")


DISTURBANCE_INPUTS = ("a_U_s", "a_W_s", "alpha_p", "theta_p")


DISTURBANCE_UNITS = ("m/s^2", "m/s^2", "rad/s^2", "rad")


MEASUREMENTS = ("q_seat_cushion", "length_backrest_lumbar", "length_backrest_thorax")


ARC_TERMS = arc_mod.ARC_TERMS_6


ACCELERATIONS = ("acc_cushion_x", "acc_cushion_z", "acc_head_z")
"""Acceleration outputs of the linear subsystem [m/s²]: kinematic accelerations in the
world frame, named as :func:`ridecomfort_mj.passenger.signals_from_sensordata` names them
(x horizontal, the passenger faces −x, so ISO 2631-1 x = −acc_x; z up): the hip-cushion
mass (the seat surface) and the head."""


def passenger_state_names() -> list[str]:
    """The 50 passenger-subsystem states: ``q:<joint>`` then ``v:<joint>``, 25 DOF each.

    Returns
    -------
    list of str
        Positions [m, rad] first, then the velocities [m/s, rad/s] of the same joints.

    Examples
    --------
    >>> from ridecomfort_mj.control.plant import passenger_state_names
    >>> names = passenger_state_names()
    >>> len(names), names[0], names[25]
    (50, 'q:seat_cushion', 'v:seat_cushion')
    """
    j = psg.passenger_dof_joints()
    return [f"q:{n}" for n in j] + [f"v:{n}" for n in j]


@dataclass(frozen=True)
class PassengerSubsystem:
    """The linear passenger subsystem at one equilibrium (see the module docstring).

    Attributes
    ----------
    sys : control.StateSpace
        50 states, inputs ``F_cH, F_cL, F_cT, a_U_s, a_W_s, alpha_p, theta_p``, outputs
        the six ARC deflections, the three measurements and the three accelerations
        (:data:`ACCELERATIONS`, with feed-through D from forces and seat-track
        accelerations); ``dt`` 0 or the timestep. Read it by name
        (``sys.find_inputs``, ``sys.find_outputs``).
    q0 : dict
        Static deflections of the equilibrium [m, rad] (for Q and ARC).
    y_eq : (3,) array
        Measurement values at equilibrium [m].
    x_eq : (56,) array
        Full (qpos, qvel) linearization point.
    dropped_coupling : float
        Largest |entry| of the dropped seat-track columns of A (positions x, z and the
        three velocities) [1/s², 1/s] (continuous) or per step (discrete).
    """

    sys: ct.StateSpace
    q0: dict
    y_eq: np.ndarray
    x_eq: np.ndarray
    dropped_coupling: float

    @property
    def dt(self) -> float:
        """Sample time [s] (0 for the continuous model)."""
        return float(self.sys.dt)

    @property
    def n_control(self) -> int:
        """Number of control inputs (F_cH, F_cL, F_cT)."""
        return len(CONTROL_INPUTS)

    @property
    def A(self):
        """State matrix of the 50-state passenger subsystem."""
        return self.sys.A

    def _in(self, names) -> list[int]:
        return self.sys.find_inputs(list(names))

    def _out(self, names) -> list[int]:
        return self.sys.find_outputs(list(names))

    @property
    def B_control(self):
        """Columns of the seat actuator forces [per N]."""
        return self.sys.B[:, self._in(CONTROL_INPUTS)]

    @property
    def B_disturbance(self):
        """Columns of the seat-track disturbances (a_U_s, a_W_s, alpha_p, theta_p)."""
        return self.sys.B[:, self._in(DISTURBANCE_INPUTS)]

    @property
    def C_measure(self):
        """Rows of the three seat-compliance measurements (Eq. 88)."""
        return self.sys.C[self._out(MEASUREMENTS)]

    @property
    def C_arc(self):
        """Rows of the six ARC deflections (Eq. 84)."""
        return self.sys.C[self._out(ARC_TERMS)]

    def acceleration(self, names=ACCELERATIONS) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(C, D_control, D_disturbance) of acceleration outputs `names` [m/s²]:
        ``a = C x + D_control u + D_disturbance w``.

        Parameters
        ----------
        names : sequence of str
            Acceleration outputs (default :data:`ACCELERATIONS`).

        Returns
        -------
        tuple of ndarray
            C (k, 50), D_control (k, 3) [m/s² per N], D_disturbance (k, 4).
        """
        rows = self._out(names)
        D = self.sys.D[rows]
        return (
            self.sys.C[rows],
            D[:, self._in(CONTROL_INPUTS)],
            D[:, self._in(DISTURBANCE_INPUTS)],
        )


def passenger_subsystem(
    pm: psg.PassengerModel, kind: str = "discrete", *, eps: float = FD_EPS
) -> PassengerSubsystem:
    """Linearize the passenger model at its equilibrium and keep the passenger subsystem.

    Parameters
    ----------
    pm : PassengerModel
        Loaded at equilibrium (:func:`ridecomfort_mj.passenger.load`).
    kind : {"discrete", "continuous"}
        Discrete at the model timestep (differences of ``mj_step``) or continuous
        (differences of ``mj_forward``).
    eps : float
        Finite-difference step of the linearization (:data:`ridecomfort_mj.linearize.FD_EPS`).

    Returns
    -------
    PassengerSubsystem
        The 50-state subsystem with inputs (forces [N], seat-track accelerations [m/s²,
        rad/s²], pitch angle [rad]) and outputs (ARC deflections, measurements,
        accelerations), named.

    Raises
    ------
    ControlDesignError
        An unknown `kind`, or a model without equilibrium.
    """
    if kind not in ("discrete", "continuous"):
        raise ControlDesignError(f"kind must be 'discrete' or 'continuous', got {kind!r}")
    if pm.equilibrium is None:
        raise ControlDesignError(
            "the passenger model has no equilibrium; load it with equilibrium=True"
        )
    m = pm.model
    inputs = list(CONTROL_INPUTS) + list(psg.DRIVE_ACTUATORS)
    qpos = pm.equilibrium.qpos
    L = (
        transition_fd(m, qpos, inputs=inputs, eps=eps)
        if kind == "discrete"
        else lin.linearize_continuous(m, qpos, inputs=inputs, eps=eps)
    )
    names = list(L.state_names)
    keep = [names.index(s) for s in passenger_state_names()]
    A = L.A[np.ix_(keep, keep)]
    Bc = L.B[keep, :3]
    # drive ctrl = seat-track acceleration (drive_U_s, drive_W_s, drive_omega_p)
    Bd = L.B[keep, 3:6]
    theta = L.A[keep, names.index("q:seat_track_pitch")][:, None]
    dropped = [
        names.index(f"{p}:{j}")
        for p in "qv"
        for j in psg.SEAT_TRACK_JOINTS
        if f"{p}:{j}" != "q:seat_track_pitch"
    ]
    dropped_coupling = float(np.abs(L.A[np.ix_(keep, dropped)]).max())
    outputs = list(ARC_TERMS) + list(MEASUREMENTS) + list(ACCELERATIONS)
    C = np.zeros((len(outputs), len(keep)))
    D = np.zeros((len(outputs), 3 + len(DISTURBANCE_INPUTS)))
    Cfull, Dfull = L.C, L.D
    for k, term in enumerate(ARC_TERMS):
        C[k, passenger_state_names().index(f"q:disc_{term}")] = 1.0
    pitch = names.index("q:seat_track_pitch")
    for k, s in enumerate(list(MEASUREMENTS) + list(ACCELERATIONS)):
        r = L.output_names.index(s)
        C[6 + k] = Cfull[r, keep]
        if s in ACCELERATIONS:
            # feed-through: forces and seat-track accelerations (ctrl), pitch angle (a
            # state of the full model, an input here). The measurements are positions:
            # no feed-through (their pitch column is round-off, |entry| < 1e-8).
            D[6 + k] = np.concatenate([Dfull[r, :6], [Cfull[r, pitch]]])
    B = np.hstack([Bc, Bd, theta])
    sys = ct.ss(
        A,
        B,
        C,
        D,
        L.dt,
        states=passenger_state_names(),
        inputs=list(CONTROL_INPUTS) + list(DISTURBANCE_INPUTS),
        outputs=outputs,
        name=f"passenger_{kind}",
    )
    data = pm.make_data()
    y_eq = np.array([data.sensordata[m.sensor(s).adr[0]] for s in MEASUREMENTS])
    return PassengerSubsystem(sys, dict(pm.q0), y_eq, L.x0.copy(), dropped_coupling)


# ---------------------------------------------------------------------------------------
# plants (nonlinear MuJoCo models) and the closed loop
# ---------------------------------------------------------------------------------------


@dataclass
class Plant:
    """A nonlinear MuJoCo model the closed loop can step.

    The runner only needs: ``model``, a fresh ``data`` at the initial state from
    :meth:`reset`, the ids of the three seat actuators and the sensordata addresses of the
    three measurements, ``set_inputs(data, k)`` writing step k's disturbance inputs
    (drive ctrl, road ...), ``n_steps``, and ``signals(sensordata, qpos, qvel)`` turning
    the recorded sensor rows into named signals (must include the six ARC deflections),
    and ``actuator_velocity(sensordata, qpos, qvel, h)`` giving the (n, 3) relative
    velocity across each seat actuator [m/s] (rate of its length; positive force times
    positive velocity is work done on the passenger-seat system).
    For the one-way mode use :func:`one_way_plant`; a car+passenger scene supplies its own.
    ``step`` defaults to :func:`mujoco.mj_step`.

    Attributes
    ----------
    model : mujoco.MjModel
        The model stepped.
    reset : callable
        ``reset() -> MjData`` at the initial state (time ``t0`` [s]).
    actuator_ids : ndarray (3,)
        Actuator ids of F_cH, F_cL, F_cT.
    measurement_adr : ndarray (3,)
        Sensordata addresses of the three measurements [m].
    set_inputs : callable
        ``set_inputs(data, k)`` writes step k's disturbance inputs.
    n_steps : int
        Number of steps of the run.
    signals : callable
        ``signals(sensordata, qpos, qvel) -> dict`` of named signals (SI units).
    q0 : dict
        Static deflections [m, rad] of the six ARC terms.
    actuator_velocity : callable or None
        ``(sensordata, qpos, qvel, h) -> (n, 3)`` actuator velocities [m/s].
    force_adr : ndarray (3,) or None
        Sensordata addresses of the actuator force sensors [N].
    disturbance : callable or None
        ``disturbance(data, k) -> (4,)`` measured a_U_s [m/s²], a_W_s [m/s²],
        alpha_p [rad/s²], theta_p [rad].
    t0 : float
        Start time [s].
    step : callable
        ``step(model, data)`` one timestep.
    name : str
        Label.
    input_ctrl, disturbance_reads : optional
        Tables for the native closed loop (see the field comment).
    """

    model: mujoco.MjModel
    reset: Callable[[], mujoco.MjData]
    actuator_ids: np.ndarray
    measurement_adr: np.ndarray
    set_inputs: Callable[[mujoco.MjData, int], None]
    n_steps: int
    signals: Callable[[np.ndarray, np.ndarray, np.ndarray], dict]
    q0: dict
    actuator_velocity: Callable[[np.ndarray, np.ndarray, np.ndarray, float], np.ndarray] | None = (
        None
    )
    force_adr: np.ndarray | None = None
    disturbance: Callable[[mujoco.MjData, int], np.ndarray] | None = None
    t0: float = 0.0
    step: Callable[[mujoco.MjModel, mujoco.MjData], None] = mujoco.mj_step
    name: str = "plant"
    #: For the native closed loop (optional): ``(ctrl indices, (n_steps, m) values)`` when
    #: ``set_inputs(data, k)`` only writes row k of the values to those ctrl entries, and
    #: ``disturbance(data, k)`` as reads at x_k, one ``("ctrl" | "qpos", index)`` per
    #: entry. Without them the closed loop runs the Python loop.
    input_ctrl: tuple[np.ndarray, np.ndarray] | None = None
    disturbance_reads: tuple[tuple[str, int], ...] | None = None
    #: Sensordata address of the contact-force sensor of each actuator's push-only pad,
    #: -1 for an actuator not gated (:func:`pad_force_sensors`; actuators.contact_gate).
    pad_force_adr: np.ndarray | None = None


def pad_force_sensors(model: mujoco.MjModel, seat, prefix: str = "") -> np.ndarray:
    """Per seat actuator (F_cH, F_cL, F_cT) the sensordata address of the contact force
    of the push-only pad its force goes through, or -1 (:func:`~ridecomfort_mj.control.
    actuators.contact_gate`): F_cH none (it moves the cushion); F_cL the lumbar pad's
    unless ``seat.lumbar_actuation`` is "literal" (the force then acts on L3 across any
    gap); F_cT the thorax pad's; no pad with ``seat.backrest_contact`` "two_sided" (such
    a pad may pull).

    Examples
    --------
    >>> from ridecomfort_mj.passenger.parameters import Seat
    >>> from ridecomfort_mj.passenger.mjcf import build_passenger_spec
    >>> m = build_passenger_spec().compile()
    >>> adr = pad_force_sensors(m, Seat())
    >>> int(adr[0]), bool(adr[1] >= 0 and adr[2] >= 0)
    (-1, True)
    >>> [int(a) for a in pad_force_sensors(m, Seat(lumbar_actuation="literal"))][:2]
    [-1, -1]
    """
    out = np.full(3, -1, dtype=np.int32)
    if seat.backrest_contact == "two_sided":
        return out
    for j, which in ((1, "lumbar"), (2, "thorax")):
        if which == "lumbar" and seat.lumbar_actuation == "literal":
            continue
        out[j] = model.sensor(f"{prefix}force_backrest_{which}_contact").adr[0]
    return out


def seat_track_accelerations(
    inp: psg.SeatTrackInput, dt: float, n: int
) -> tuple[np.ndarray, np.ndarray]:
    """Drive ctrl per step (n, 3) [U_s, W_s, ω_p accelerations] and the initial velocity,
    as :func:`ridecomfort_mj.passenger.drive` builds them (a_k = (v_{k+1} - v_k)/dt).

    Parameters
    ----------
    inp : SeatTrackInput
        Seat-track velocities [m/s, m/s, rad/s] on their time axis [s].
    dt : float
        Timestep [s].
    n : int
        Number of steps.

    Returns
    -------
    acc : ndarray (n, 3)
        Accelerations of U_s [m/s²], W_s [m/s²], ω_p [rad/s²] per step.
    v0 : ndarray (3,)
        Initial velocities [m/s, m/s, rad/s] in the same order.

    Examples
    --------
    Velocities growing linearly in time have a constant acceleration, their slope:

    >>> import numpy as np
    >>> from ridecomfort_mj import passenger as psg
    >>> from ridecomfort_mj.control.plant import seat_track_accelerations
    >>> t = np.linspace(0.0, 1.0, 11)
    >>> inp = psg.SeatTrackInput(t, W_s=0.3 * t, U_s=20.0 + 2.0 * t, omega_p=np.zeros(11))
    >>> acc, v0 = seat_track_accelerations(inp, 0.001, 5)
    >>> acc.round(9)[0], v0
    (array([2. , 0.3, 0. ]), array([20.,  0.,  0.]))
    """
    t_next = inp.t[0] + dt * np.arange(n + 1)
    acc = np.empty((n, 3))
    v0 = np.empty(3)
    for k, series in enumerate((inp.U_s, inp.W_s, inp.omega_p)):
        v = np.interp(t_next, inp.t, series)
        acc[:, k] = np.diff(v) / dt
        v0[k] = v[0]
    return acc, v0


def one_way_plant(pm: psg.PassengerModel, inp: psg.SeatTrackInput) -> Plant:
    """The passenger-only model driven by recorded seat-track velocities (one-way mode).

    Parameters
    ----------
    pm : PassengerModel
        Loaded at equilibrium.
    inp : SeatTrackInput
        Seat-track velocities [m/s, m/s, rad/s] over time [s]; the run spans it.

    Returns
    -------
    Plant
        Steps ``round((t_end - t_0) / dt)``; disturbances measured from the drive ctrl
        and the seat-track pitch angle.

    Raises
    ------
    ParameterError
        An input shorter than one timestep.
    """
    m = pm.model
    dt = m.opt.timestep
    n = round((inp.t[-1] - inp.t[0]) / dt)
    if n < 1:
        raise ParameterError("the seat-track input is shorter than one timestep")
    acc, v0 = seat_track_accelerations(inp, dt, n)
    drive_ids = np.array([m.actuator(a).id for a in psg.DRIVE_ACTUATORS])
    track_dofs = np.array([m.joint(j).dofadr[0] for j in psg.SEAT_TRACK_JOINTS])

    def reset():
        d = mujoco.MjData(m)
        d.qpos[:] = pm.solved_equilibrium().qpos
        d.qvel[track_dofs] = v0
        d.time = inp.t[0]
        mujoco.mj_forward(m, d)
        return d

    def set_inputs(d, k):
        d.ctrl[drive_ids] = acc[k]

    pitch_q = m.joint("seat_track_pitch").qposadr[0]

    def disturbance(d, k):
        # measured a_U_s, a_W_s, alpha_p of step k and the pitch angle theta_p at x_k
        return np.array([acc[k, 0], acc[k, 1], acc[k, 2], d.qpos[pitch_q]])

    def signals(sens, qpos, qvel):
        return psg.signals_from_sensordata(m, sens)

    cushion_dof = m.joint("seat_cushion").dofadr[0]
    gear_h = float(m.actuator("F_cH").gear[0])
    len_adr = [m.sensor(f"length_backrest_{w}").adr[0] for w in ("lumbar", "thorax")]

    def actuator_velocity(sens, qpos, qvel, h):
        # F_cH: joint transmission, length = gear * q_cushion, exact from qvel.
        # F_cL, F_cT: tendon transmission; rate of the recorded tendon length by
        # second-order central differences (one-sided at the ends).
        v = np.empty((sens.shape[0], 3))
        v[:, 0] = gear_h * qvel[:, cushion_dof]
        for i, a in enumerate(len_adr):
            v[:, 1 + i] = np.gradient(sens[:, a], h)
        return v

    return Plant(
        model=m,
        reset=reset,
        actuator_ids=np.array([m.actuator(a).id for a in CONTROL_INPUTS]),
        measurement_adr=np.array([m.sensor(s).adr[0] for s in MEASUREMENTS]),
        set_inputs=set_inputs,
        n_steps=n,
        signals=signals,
        q0=dict(pm.q0),
        actuator_velocity=actuator_velocity,
        disturbance=disturbance,
        force_adr=np.array([m.sensor(f"force_{a}").adr[0] for a in CONTROL_INPUTS]),
        t0=float(inp.t[0]),
        name="one-way passenger",
        input_ctrl=(drive_ids, acc),
        disturbance_reads=(*tuple(("ctrl", int(i)) for i in drive_ids), ("qpos", int(pitch_q))),
        pad_force_adr=pad_force_sensors(m, pm.params.seat),
    )
