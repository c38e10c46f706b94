"""The exponential-Euler (ETD1) stepper of the passenger-only model (issue 21).

One step of size h from the state x_k = (qpos_k, qvel_k) with the control u_k held over
the step::

    f_k     = (qvel_k, qacc(x_k, u_k))          one mj_forward (MuJoCo's full model)
    x_{k+1} = x_k + P f_k,   P = h φ₁(hA),   φ₁(Z) = Z⁻¹(e^Z − I) = Σ Z^j / (j+1)!

with A the continuous-time linearization ∂f/∂x at the static equilibrium
(:func:`ridecomfort_mj.linearize.linearize_continuous`, central differences of
``mj_forward``). The only linear object is the propagator P; every force (discs,
muscles, pads, the cushion's one-sided contact, the drives and the seat actuators) is
MuJoCo's own, evaluated at x_k. For a linear system with u constant over the step the
update is exact (the zero-order-hold solution), so the stiff, heavily damped modes that
limit RK4 (|λ| h <= 2.785) are integrated without a stability limit; the error comes
from the nonlinear remainder f(x) − A x only, held constant over the step.

The position part of P f is a displacement in velocity coordinates, applied with
``mj_integratePos(model, qpos, dq, 1)`` (a plain addition for the passenger's hinges and
slides; correct for any joint type).

φ₁ is read off the exponential of the augmented matrix
``expm([[Z, I], [0, 0]]) = [[e^Z, φ₁(Z)], [0, I]]`` (no inverse of Z, which is singular
here: the seat track's position does not feed back).

Sensors are recorded as :func:`mujoco.rollout.rollout` records them for RK4: those of
the step's mj_forward at x_k, so a run has the same layout whichever stepper made it.
"""

from __future__ import annotations

import copy

import mujoco
import numpy as np
from scipy.linalg import expm

from ridecomfort_mj.errors import ParameterError
from ridecomfort_mj.linearize import linearize_continuous
from ridecomfort_mj.native_build import one_blas_thread

#: Stepper names accepted by :func:`ridecomfort_mj.passenger.drive`.
STEPPERS = ("rk4", "etd", "etd_fixed")


def check_stepper(stepper: str) -> str:
    """Check a stepper's name.

    Parameters
    ----------
    stepper : str
        One of :data:`STEPPERS`: ``"rk4"`` (MuJoCo's RK4), ``"etd"`` (the switched ETD1
        propagators) or ``"etd_fixed"`` (one propagator at the equilibrium).

    Returns
    -------
    str
        `stepper`, unchanged.

    Raises
    ------
    ParameterError
        If `stepper` is not in :data:`STEPPERS`.

    Examples
    --------
    >>> from ridecomfort_mj.passenger import etd
    >>> etd.check_stepper("etd")
    'etd'
    >>> etd.check_stepper("euler")
    Traceback (most recent call last):
    ...
    ridecomfort_mj.errors.ParameterError: stepper must be one of rk4, etd, etd_fixed, got 'euler'
    """
    if stepper not in STEPPERS:
        raise ParameterError(f"stepper must be one of {', '.join(STEPPERS)}, got {stepper!r}")
    return stepper


def phi1(Z: np.ndarray) -> np.ndarray:
    """φ₁(Z) = Z⁻¹(e^Z − I) = Σ Z^j / (j+1)!, read off the exponential of ``[[Z, I], [0, 0]]``.

    No inverse of Z is formed, so a singular Z is fine (φ₁(0) = I).

    Parameters
    ----------
    Z : array_like, shape (n, n)
        Any square matrix [-] (in :func:`propagator`, h A: step [s] times the Jacobian
        [1/s]).

    Returns
    -------
    numpy.ndarray, shape (n, n)
        φ₁(Z) [-].

    Examples
    --------
    For a scalar, φ₁(z) = (e^z − 1)/z, e.g. e − 1 = 1.71828 at z = 1, and 1 at z = 0:

    >>> import numpy as np
    >>> from ridecomfort_mj.passenger import etd
    >>> etd.phi1(np.array([[1.0]])).round(5), round(float(np.expm1(1.0)), 5)
    (array([[1.71828]]), 1.71828)
    >>> etd.phi1(np.zeros((2, 2)))
    array([[1., 0.],
           [0., 1.]])

    A diagonal Z acts entry by entry: (e^-2 − 1)/(-2) = 0.43233:

    >>> etd.phi1(np.diag([1.0, -2.0])).round(5)
    array([[1.71828, 0.     ],
           [0.     , 0.43233]])
    """
    Z = np.asarray(Z, float)
    n = Z.shape[0]
    M = np.zeros((2 * n, 2 * n))
    M[:n, :n] = Z
    M[:n, n:] = np.eye(n)
    with one_blas_thread():
        return expm(M)[:n, n:]


def one_sided_actuators(model: mujoco.MjModel) -> np.ndarray:
    """Indices of the actuators clamped to one sign (force range [0, F] or [-F, 0]): the
    passenger's muscles, cushion and backrest pads (``mjcf._unilateral``).

    Parameters
    ----------
    model : mujoco.MjModel
        Any MuJoCo model.

    Returns
    -------
    numpy.ndarray of int
        The actuator indices whose force is limited and whose range has exactly one bound
        at 0 N, in index order.

    Examples
    --------
    A push-only actuator (0 to 10 N) counts, a two-sided one (-10 to 10 N) and an
    unlimited one do not:

    >>> import mujoco
    >>> from ridecomfort_mj.passenger import etd
    >>> m = mujoco.MjModel.from_xml_string('''<mujoco><worldbody><body>
    ...   <joint name="z" type="slide" axis="0 0 1"/><geom size="0.1" mass="1"/>
    ...   </body></worldbody><actuator>
    ...   <motor joint="z" forcelimited="true" forcerange="-10 10"/>
    ...   <motor joint="z" forcelimited="true" forcerange="0 10"/>
    ...   <motor joint="z"/></actuator></mujoco>''')
    >>> etd.one_sided_actuators(m)
    array([1])
    """
    out = []
    for i in range(model.nu):
        lo, hi = model.actuator_forcerange[i]
        if model.actuator_forcelimited[i] and (lo == 0.0) != (hi == 0.0):
            out.append(i)
    return np.array(out, dtype=int)


def engagement(model: mujoco.MjModel, data: mujoco.MjData, one_sided: np.ndarray) -> int:
    """Bit i set when one-sided actuator ``one_sided[i]`` carries force in `data` (after
    mj_forward): the mode key of the switched propagator.

    Parameters
    ----------
    model : mujoco.MjModel
        The model `data` belongs to.
    data : mujoco.MjData
        State after ``mj_forward`` (``actuator_force`` [N] is read).
    one_sided : numpy.ndarray of int
        Actuator indices, as :func:`one_sided_actuators` returns them.

    Returns
    -------
    int
        Σ 2^i over the i whose actuator force is non-zero.

    Examples
    --------
    A push-only motor pushed carries force (bit 0), pulled it is clamped to 0 N:

    >>> import mujoco
    >>> from ridecomfort_mj.passenger import etd
    >>> m = mujoco.MjModel.from_xml_string('''<mujoco><worldbody><body>
    ...   <joint name="z" type="slide" axis="0 0 1"/><geom size="0.1" mass="1"/>
    ...   </body></worldbody><actuator>
    ...   <motor joint="z" forcelimited="true" forcerange="0 10"/></actuator></mujoco>''')
    >>> d = mujoco.MjData(m)
    >>> one = etd.one_sided_actuators(m)
    >>> d.ctrl[0] = 5.0; mujoco.mj_forward(m, d); etd.engagement(m, d, one)
    1
    >>> d.ctrl[0] = -5.0; mujoco.mj_forward(m, d); etd.engagement(m, d, one)
    0
    """
    key = 0
    for i, a in enumerate(one_sided):
        if data.actuator_force[a] != 0.0:
            key |= 1 << i
    return key


def propagator(
    model: mujoco.MjModel,
    qpos: np.ndarray,
    h: float,
    *,
    mode: int | None = None,
    one_sided: np.ndarray | None = None,
) -> np.ndarray:
    """P = h φ₁(hA), (2 nv, 2 nv), with A linearized about (`qpos`, qvel = 0, ctrl = 0).

    With `mode` (bits over `one_sided`, as :func:`engagement`), A is that of the model
    with each one-sided element held in the given state: engaged ones without their clamp
    (linear both ways), the others switched off (force range [0, 0]).

    Parameters
    ----------
    model : mujoco.MjModel
        The model (not changed; a mode works on a copy).
    qpos : numpy.ndarray, shape (nq,)
        Linearization point [m, rad] (the static equilibrium for the passenger).
    h : float
        Step [s], > 0.
    mode : int, optional
        Engagement bits over `one_sided` (see :func:`engagement`); None linearizes the
        model as it is.
    one_sided : numpy.ndarray of int, optional
        Actuator indices the bits of `mode` refer to (required with `mode`).

    Returns
    -------
    numpy.ndarray, shape (2 nv, 2 nv)
        P, acting on f = (qvel [m/s, rad/s], qacc [m/s^2, rad/s^2]); x_{k+1} = x_k + P f_k.

    Raises
    ------
    ParameterError
        If `h` is not a positive finite number.

    Examples
    --------
    For an undamped 1 kg mass on a 100 N/m spring (ω = 10 rad/s), A = [[0, 1], [-100, 0]]
    and P = h φ₁(hA) = [[sin ωh / ω, (1 − cos ωh)/ω²], [-(1 − cos ωh), sin ωh / ω]]; at
    h = 0.01 s: sin(0.1)/10 = 9.9833e-3, (1 − cos 0.1)/100 = 4.9958e-5:

    >>> import mujoco, numpy as np
    >>> from ridecomfort_mj.passenger import etd
    >>> m = mujoco.MjModel.from_xml_string('''<mujoco><option gravity="0 0 0"/>
    ...   <worldbody><body><joint type="slide" axis="0 0 1" stiffness="100"/>
    ...   <geom size="0.1" mass="1"/></body></worldbody></mujoco>''')
    >>> P = etd.propagator(m, np.zeros(1), 0.01)
    >>> print(np.array2string(P, precision=4))
    [[ 9.9833e-03  4.9958e-05]
     [-4.9958e-03  9.9833e-03]]
    >>> etd.propagator(m, np.zeros(1), 0.0)
    Traceback (most recent call last):
    ...
    ridecomfort_mj.errors.ParameterError: the ETD step must be a positive number of seconds, ...
    """
    if not (np.isfinite(h) and h > 0):
        raise ParameterError(f"the ETD step must be a positive number of seconds, got {h}")
    m = model
    if mode is not None:
        assert one_sided is not None, "a mode needs the one-sided elements it indexes"
        m = copy.deepcopy(model)
        for i, a in enumerate(one_sided):
            if mode >> i & 1:
                m.actuator_forcelimited[a] = 0
            else:
                m.actuator_forcerange[a] = 0.0
    A = linearize_continuous(m, qpos, inputs=[], outputs=[]).A
    return np.ascontiguousarray(h * phi1(h * A))


class Propagators:
    """The switched ETD propagators of one model, step and linearization point: one P per
    engagement pattern of the one-sided elements, computed when first met.

    Calling the object with a mode (an int, as :func:`engagement`) returns that mode's
    :func:`propagator`, cached in :attr:`table`.

    Parameters
    ----------
    model : mujoco.MjModel
        The model.
    qpos : numpy.ndarray, shape (nq,)
        Linearization point [m, rad].
    h : float
        Step [s].

    Attributes
    ----------
    model, qpos, h
        As given (`qpos` a float copy, `h` a float [s]).
    one_sided : numpy.ndarray of int
        :func:`one_sided_actuators` of the model.
    table : dict of int to numpy.ndarray
        The propagators computed so far, by mode.
    """

    def __init__(self, model: mujoco.MjModel, qpos: np.ndarray, h: float):
        self.model, self.qpos, self.h = model, np.array(qpos, float), float(h)
        self.one_sided = one_sided_actuators(model)
        self.table: dict[int, np.ndarray] = {}

    def __call__(self, mode: int) -> np.ndarray:
        P = self.table.get(mode)
        if P is None:
            P = propagator(self.model, self.qpos, self.h, mode=mode, one_sided=self.one_sided)
            self.table[mode] = P
        return P


def rollout_numpy(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    ctrl: np.ndarray,
    P: np.ndarray | Propagators,
    h: float,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """ETD steps of `h` [s] (P = :func:`propagator` at h) from `data`'s state, one per row
    of `ctrl`: the reference loop in NumPy.

    Parameters
    ----------
    model : mujoco.MjModel
        The model.
    data : mujoco.MjData
        Initial state (changed: left at the last state, ``time`` advanced by n h).
    ctrl : numpy.ndarray, shape (n, nu)
        Controls, held over each step (units of each actuator's ctrl).
    P : numpy.ndarray, shape (2 nv, 2 nv), or Propagators
        One propagator for every step, or the switched set (chosen per step by
        :func:`engagement`).
    h : float
        Step [s], the one `P` was made for.

    Returns
    -------
    qpos : numpy.ndarray, shape (n, nq)
        Positions after each step [m, rad].
    qvel : numpy.ndarray, shape (n, nv)
        Velocities after each step [m/s, rad/s].
    sensordata : numpy.ndarray, shape (n, nsensordata)
        The sensors of step k's mj_forward (at the state before it), as
        :func:`mujoco.rollout.rollout` records them.

    Examples
    --------
    A linear oscillator (1 kg, 100 N/m) is integrated exactly whatever the step: from
    x0 = 10 mm at rest, 100 steps of 10 ms give x(1 s) = x0 cos(10 rad/s · 1 s) =
    -8.3907 mm:

    >>> import mujoco, numpy as np
    >>> from ridecomfort_mj.passenger import etd
    >>> m = mujoco.MjModel.from_xml_string('''<mujoco><option gravity="0 0 0"/>
    ...   <worldbody><body><joint type="slide" axis="0 0 1" stiffness="100"/>
    ...   <geom size="0.1" mass="1"/></body></worldbody></mujoco>''')
    >>> d = mujoco.MjData(m)
    >>> d.qpos[0] = 0.01
    >>> P = etd.propagator(m, np.zeros(1), 0.01)
    >>> qpos, qvel, _ = etd.rollout_numpy(m, d, np.zeros((100, 0)), P, 0.01)
    >>> round(1e3 * float(qpos[-1, 0]), 4), round(10.0 * float(np.cos(10.0)), 4)
    (-8.3907, -8.3907)
    """
    n, nv = ctrl.shape[0], model.nv
    qpos = np.empty((n, model.nq))
    qvel = np.empty((n, nv))
    sens = np.empty((n, model.nsensordata))
    f = np.empty(2 * nv)
    Pk = P
    for k in range(n):
        data.ctrl[:] = ctrl[k]
        mujoco.mj_forward(model, data)
        sens[k] = data.sensordata
        f[:nv] = data.qvel
        f[nv:] = data.qacc
        if isinstance(P, Propagators):
            Pk = P(engagement(model, data, P.one_sided))
        dx = Pk @ f
        mujoco.mj_integratePos(model, data.qpos, dx[:nv], 1.0)
        data.qvel[:] += dx[nv:]
        data.time += h
        qpos[k] = data.qpos
        qvel[k] = data.qvel
    return qpos, qvel, sens
