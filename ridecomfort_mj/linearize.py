"""Linearization of MuJoCo models by finite differences into python-control objects.

Two linearizations of the same model about a state (usually the static equilibrium):

* :func:`linearize_continuous` — continuous time, ``ẋ = A x + B u``, ``y = C x + D u``
  with ``x = [qpos - qpos*, qvel]`` (all joints here are hinges or slides, so nq = nv),
  from central differences of ``mj_forward`` (qacc and sensordata).
* :func:`linearize_discrete` — discrete time at the model timestep, from
  :func:`mujoco.mjd_transitionFD` (what MuJoCo's own integrator does in one step).

They agree through the discretization of the integrator (test_linearize.py checks the
continuous model's ZOH discretization against transitionFD at small dt). Use continuous
designs (``ct.lqr``) on the continuous model and discrete designs (``ct.dlqr``) on the
discrete one, never mixed.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import control as ct
import mujoco
import numpy as np

from ridecomfort_mj.errors import ControlDesignError, ParameterError

#: The examples' model: a 1 kg mass on a 100 N/m spring with 2 N s/m damping
#: (ω_n = 10 rad/s, ζ = 0.1) along z, driven by the force ``force`` [N] and measured by
#: ``z_pos`` [m]; no gravity, 1 ms step.
MASS_SPRING_XML = (
    '<mujoco><option gravity="0 0 0" timestep="0.001"/><worldbody><body>'
    '<joint name="z" type="slide" axis="0 0 1" stiffness="100" damping="2"/>'
    '<geom type="sphere" size="0.1" mass="1"/></body></worldbody>'
    '<actuator><motor name="force" joint="z"/></actuator>'
    '<sensor><jointpos name="z_pos" joint="z"/></sensor></mujoco>'
)


@dataclass(frozen=True)
class Linearization:
    """A linear model with the names of its signals.

    ``sys`` is a :class:`control.StateSpace` (continuous when ``dt == 0``).
    """

    sys: ct.StateSpace
    state_names: tuple[str, ...]
    input_names: tuple[str, ...]
    output_names: tuple[str, ...]
    x0: np.ndarray  # full (qpos, qvel) linearization point
    dt: float

    @property
    def A(self):
        """State matrix."""
        return self.sys.A

    @property
    def B(self):
        """Input matrix."""
        return self.sys.B

    @property
    def C(self):
        """Output matrix."""
        return self.sys.C

    @property
    def D(self):
        """Feed-through matrix."""
        return self.sys.D


def state_names(model: mujoco.MjModel) -> list[str]:
    """``q:<joint>`` then ``v:<joint>`` for every DOF (the linearization's states).

    Parameters
    ----------
    model : mujoco.MjModel
        A model with nq == nv.

    Returns
    -------
    list of str
        2 nv names.

    Examples
    --------
    >>> import mujoco
    >>> import numpy as np
    >>> from ridecomfort_mj import linearize
    >>> model = mujoco.MjModel.from_xml_string(linearize.MASS_SPRING_XML)
    >>> linearize.state_names(model), linearize.sensor_names(model)
    (['q:z', 'v:z'], ['z_pos'])
    """
    names = [f"q:{model.joint(model.dof_jntid[i]).name}" for i in range(model.nv)]
    names += [f"v:{model.joint(model.dof_jntid[i]).name}" for i in range(model.nv)]
    return names


def sensor_names(model: mujoco.MjModel) -> list[str]:
    """One name per sensordata entry: ``name`` for scalar sensors, ``name_x|y|z`` for 3-D.

    Parameters
    ----------
    model : mujoco.MjModel
        The model.

    Returns
    -------
    list of str
        ``model.nsensordata`` names (see :func:`state_names` for an example).
    """
    out = []
    for i in range(model.nsensor):
        s = model.sensor(i)
        dim = int(model.sensor_dim[i])
        out += [s.name] if dim == 1 else [f"{s.name}_{'xyzw'[k]}" for k in range(dim)]
    return out


def _eval(model, data, qpos, qvel, ctrl):
    data.qpos[:] = qpos
    data.qvel[:] = qvel
    data.ctrl[:] = ctrl
    if model.na:
        data.act[:] = 0
    mujoco.mj_forward(model, data)
    return data.qacc.copy(), data.sensordata.copy()


def _check_point(model, qpos, qvel, ctrl):
    if model.nq != model.nv:
        raise ParameterError(
            "linearize_continuous needs nq == nv (no free or ball joints); "
            f"this model has nq={model.nq}, nv={model.nv}"
        )
    if model.na:
        raise ParameterError("models with actuator activation states are not supported")
    for name, v, n in (
        ("qpos", qpos, model.nq),
        ("qvel", qvel, model.nv),
        ("ctrl", ctrl, model.nu),
    ):
        if np.shape(v) != (n,):
            raise ParameterError(f"{name} must have shape ({n},), got {np.shape(v)}")


def _point_and_signals(model, qpos, qvel, ctrl, inputs, outputs):
    """Checked linearization point and the selected input/output indices."""
    qpos = np.asarray(qpos, float)
    qvel = np.zeros(model.nv) if qvel is None else np.asarray(qvel, float)
    ctrl = np.zeros(model.nu) if ctrl is None else np.asarray(ctrl, float)
    _check_point(model, qpos, qvel, ctrl)
    inputs = [model.actuator(i).name for i in range(model.nu)] if inputs is None else list(inputs)
    uidx = [model.actuator(n).id for n in inputs]
    snames = sensor_names(model)
    yidx = list(range(len(snames))) if outputs is None else [snames.index(o) for o in outputs]
    return qpos, qvel, ctrl, inputs, uidx, snames, yidx


def linearize_continuous(
    model: mujoco.MjModel,
    qpos: np.ndarray,
    *,
    qvel=None,
    ctrl=None,
    inputs: list[str] | None = None,
    eps: float = 1e-6,
    outputs: list[str] | None = None,
) -> Linearization:
    """Continuous-time linearization by central differences of ``mj_forward``.

    Parameters
    ----------
    model : MjModel
        A model with nq == nv and no actuator activations.
    qpos : (nq,) array
        Linearization point (e.g. the static equilibrium). ``qvel`` and ``ctrl`` default to 0.
    inputs : list of str, optional
        Actuator names forming the input vector u (default: all actuators).
    eps : float
        Finite-difference step for positions [m, rad], velocities [m/s, rad/s] and
        controls (scaled by max(1, |ctrl|)).
    outputs : list of str, optional
        Sensor entries (names as :func:`sensor_names`) forming y (default: all).

    Returns
    -------
    Linearization
        ``sys`` with dt = 0, states ``q:<joint>`` / ``v:<joint>``.

    Raises
    ------
    ParameterError
        nq != nv, actuator activations, or a point of the wrong shape.

    Examples
    --------
    A 1 kg mass on a 100 N/m spring with 2 N s/m damping (ω_n = 10 rad/s, ζ = 0.1),
    driven by a force:

    >>> import mujoco
    >>> import numpy as np
    >>> from ridecomfort_mj import linearize
    >>> model = mujoco.MjModel.from_xml_string(linearize.MASS_SPRING_XML)
    >>> lin = linearize.linearize_continuous(model, np.zeros(1))
    >>> lin.A.round(6).tolist(), lin.B.round(6).tolist()
    ([[0.0, 1.0], [-100.0, -2.0]], [[0.0], [1.0]])
    """
    qpos, qvel, ctrl, inputs, uidx, snames, yidx = _point_and_signals(
        model, qpos, qvel, ctrl, inputs, outputs
    )
    data = mujoco.MjData(model)
    nv, nu = model.nv, len(uidx)
    ny = len(yidx)
    A = np.zeros((2 * nv, 2 * nv))
    A[:nv, nv:] = np.eye(nv)
    B = np.zeros((2 * nv, nu))
    C = np.zeros((ny, 2 * nv))
    D = np.zeros((ny, nu))

    def diff(qp, qv, u, h):
        a1, s1 = _eval(model, data, qp[0], qv[0], u[0])
        a2, s2 = _eval(model, data, qp[1], qv[1], u[1])
        return (a1 - a2) / (2 * h), (s1[yidx] - s2[yidx]) / (2 * h)

    for i in range(nv):
        dq = np.zeros(model.nq)
        dq[i] = eps
        da, ds = diff((qpos + dq, qpos - dq), (qvel, qvel), (ctrl, ctrl), eps)
        A[nv:, i], C[:, i] = da, ds
        dv = np.zeros(nv)
        dv[i] = eps
        da, ds = diff((qpos, qpos), (qvel + dv, qvel - dv), (ctrl, ctrl), eps)
        A[nv:, nv + i], C[:, nv + i] = da, ds
    for k, j in enumerate(uidx):
        h = eps * max(1.0, abs(ctrl[j]))
        du = np.zeros(model.nu)
        du[j] = h
        da, ds = diff((qpos, qpos), (qvel, qvel), (ctrl + du, ctrl - du), h)
        B[nv:, k], D[:, k] = da, ds
    xn = state_names(model)
    yn = [snames[i] for i in yidx]
    sys = ct.ss(A, B, C, D, states=xn, inputs=inputs, outputs=yn)
    return Linearization(
        sys, tuple(xn), tuple(inputs), tuple(yn), np.concatenate([qpos, qvel]), 0.0
    )


def linearize_discrete(
    model: mujoco.MjModel,
    qpos: np.ndarray,
    *,
    qvel=None,
    ctrl=None,
    inputs: list[str] | None = None,
    outputs: list[str] | None = None,
    eps: float = 1e-6,
    centered: bool = True,
) -> Linearization:
    """Discrete-time linearization at the model timestep by :func:`mujoco.mjd_transitionFD`.

    States are ``[qpos - qpos*, qvel]`` (tangent space; equal to the position difference
    for hinge/slide joints). ``mjd_transitionFD`` refuses the RK4 integrator (the
    passenger's): for RK4 models the same central differencing of one ``mj_step`` is done
    by :func:`transition_fd`.

    Parameters
    ----------
    model : mujoco.MjModel
        A model with nq == nv.
    qpos : (nq,) array
        Linearization point; ``qvel`` and ``ctrl`` default to 0.
    inputs : list of str, optional
        Actuator names forming u (default: all).
    outputs : list of str, optional
        Sensor entries forming y (default: all).
    eps : float
        Finite-difference step.
    centered : bool
        Central (True) or forward differences.

    Returns
    -------
    Linearization
        ``sys`` with ``dt = model.opt.timestep``.

    Examples
    --------
    A 1 kg mass on a 100 N/m spring with 2 N s/m damping (ω_n = 10 rad/s, ζ = 0.1),
    driven by a force:

    >>> import mujoco
    >>> import numpy as np
    >>> from ridecomfort_mj import linearize
    >>> model = mujoco.MjModel.from_xml_string(linearize.MASS_SPRING_XML)

    Its static gain, 1 / k = 0.01 m/N, and its gain at resonance, 1 / (c ω_n) = 0.05 m/N,
    are those of the continuous model:

    >>> lin = linearize.linearize_discrete(model, np.zeros(1))
    >>> f = [0.0, 10.0 / (2 * np.pi)]
    >>> lin.dt, np.abs(linearize.frequency_response(lin, f, "z_pos", "force")).round(4).tolist()
    (0.001, [0.01, 0.05])
    """
    if model.opt.integrator == mujoco.mjtIntegrator.mjINT_RK4:
        L = transition_fd(model, qpos, qvel=qvel, ctrl=ctrl, inputs=inputs, eps=eps)
        if outputs is None:
            return L
        snames = list(L.output_names)
        yidx = [snames.index(o) for o in outputs]
        sys = ct.ss(
            L.A,
            L.B,
            L.C[yidx],
            L.D[yidx],
            L.dt,
            states=list(L.state_names),
            inputs=list(L.input_names),
            outputs=[snames[i] for i in yidx],
        )
        return Linearization(sys, L.state_names, L.input_names, tuple(outputs), L.x0, L.dt)
    qpos, qvel, ctrl, inputs, uidx, snames, yidx = _point_and_signals(
        model, qpos, qvel, ctrl, inputs, outputs
    )
    data = mujoco.MjData(model)
    data.qpos[:] = qpos
    data.qvel[:] = qvel
    data.ctrl[:] = ctrl
    mujoco.mj_forward(model, data)
    nx = 2 * model.nv + model.na
    A = np.zeros((nx, nx))
    B = np.zeros((nx, model.nu))
    C = np.zeros((model.nsensordata, nx))
    D = np.zeros((model.nsensordata, model.nu))
    mujoco.mjd_transitionFD(model, data, eps, centered, A, B, C, D)
    xn = state_names(model)
    sys = ct.ss(
        A,
        B[:, uidx],
        C[yidx],
        D[np.ix_(yidx, uidx)],
        model.opt.timestep,
        states=xn,
        inputs=inputs,
        outputs=[snames[i] for i in yidx],
    )
    return Linearization(
        sys,
        tuple(xn),
        tuple(inputs),
        tuple(snames[i] for i in yidx),
        np.concatenate([qpos, qvel]),
        float(model.opt.timestep),
    )


def frequency_response(
    lin: Linearization, freqs_hz: np.ndarray, output: str, input: str
) -> np.ndarray:
    """Complex frequency response of one output to one input at `freqs_hz`.

    H(s) = C (s I − A)⁻¹ B + D with s = j 2π f for a continuous model, z = e^(j 2π f dt) for
    a discrete one.

    Parameters
    ----------
    lin : Linearization
        The linear model.
    freqs_hz : array_like
        Frequencies [Hz].
    output : str
        Output name (of ``lin.output_names``).
    input : str
        Input name (of ``lin.input_names``).

    Returns
    -------
    ndarray of complex
        H [output unit / input unit], shape of `freqs_hz`.

    Examples
    --------
    A 1 kg mass on a 100 N/m spring with 2 N s/m damping (ω_n = 10 rad/s, ζ = 0.1),
    driven by a force:

    >>> import mujoco
    >>> import numpy as np
    >>> from ridecomfort_mj import linearize
    >>> model = mujoco.MjModel.from_xml_string(linearize.MASS_SPRING_XML)

    Static gain 1 / k = 0.01 m/N; at ω_n the gain is 1 / (c ω_n) = 0.05 m/N:

    >>> lin = linearize.linearize_continuous(model, np.zeros(1))
    >>> h = linearize.frequency_response(lin, [0.0, 10.0 / (2 * np.pi)], "z_pos", "force")
    >>> np.abs(h).round(4).tolist()
    [0.01, 0.05]
    """
    i = lin.output_names.index(output)
    j = lin.input_names.index(input)
    A, B, C, D = lin.A, lin.B[:, [j]], lin.C[[i]], lin.D[i, j]
    w = 2 * np.pi * np.asarray(freqs_hz, float)
    n = A.shape[0]
    out = np.empty(w.size, complex)
    for k, wk in enumerate(w):
        z = 1j * wk if lin.dt == 0 else np.exp(1j * wk * lin.dt)
        out[k] = (C @ np.linalg.solve(z * np.eye(n) - A, B))[0, 0] + D
    return out


FD_EPS = 1e-6


"""Finite-difference step [m, rad, m/s, rad/s, N]; tests/test_linearize.py: A and B change
by < 1e-5 (relative, Frobenius) between 1e-5 and 1e-7 (step-size study)."""


# ---------------------------------------------------------------------------------------
# linearization
# ---------------------------------------------------------------------------------------


def rk4_discretization(A: np.ndarray, B: np.ndarray, h: float) -> tuple[np.ndarray, np.ndarray]:
    """One classical RK4 step of ``ẋ = A x + B u`` with u held: ``x⁺ = Φ x + Γ u``.

    ``Φ = I + hA + (hA)²/2 + (hA)³/6 + (hA)⁴/24``,
    ``Γ = h (I + hA/2 + (hA)²/6 + (hA)³/24) B``.

    Parameters
    ----------
    A : (n, n) array
        State matrix [1/s].
    B : (n, m) array
        Input matrix.
    h : float
        Step [s].

    Returns
    -------
    Phi : (n, n) ndarray
        State transition over one step.
    Gamma : (n, m) ndarray
        Input matrix over one step.

    Examples
    --------
    RK4 is exact for a double integrator (A² = 0): Φ = [[1, h], [0, 1]], Γ = [h²/2, h]:

    >>> import numpy as np
    >>> from ridecomfort_mj import linearize
    >>> Phi, Gamma = linearize.rk4_discretization([[0.0, 1.0], [0.0, 0.0]], [[0.0], [1.0]], 0.1)
    >>> Phi.round(12).tolist(), Gamma.round(12).tolist()
    ([[1.0, 0.1], [0.0, 1.0]], [[0.005], [0.1]])
    """
    A = np.asarray(A, float)
    n = A.shape[0]
    M = h * A
    I = np.eye(n)
    M2 = M @ M
    M3 = M2 @ M
    Phi = I + M + M2 / 2 + M3 / 6 + M3 @ M / 24
    Gam = h * (I + M / 2 + M2 / 6 + M3 / 24) @ np.asarray(B, float)
    return Phi, Gam


def transition_fd(
    model: mujoco.MjModel,
    qpos: np.ndarray,
    *,
    qvel=None,
    ctrl=None,
    inputs: Sequence[str] | None = None,
    eps: float = FD_EPS,
) -> Linearization:
    """Discrete linearization of one ``mj_step`` by central differences (any integrator).

    The same map as :func:`mujoco.mjd_transitionFD` (which refuses RK4): states
    ``[qpos - qpos*, qvel]`` (nq == nv models), ``x⁺ = A x + B u``, with ``u`` the named
    actuators' ctrl held over the step. Outputs are all sensors at the step's start state
    (C, D from the continuous differencing: sensors are evaluated before integration).

    Parameters
    ----------
    model : mujoco.MjModel
        A model with nq == nv.
    qpos : (nq,) array
        Linearization point; ``qvel`` and ``ctrl`` default to 0.
    inputs : sequence of str, optional
        Actuator names forming u (default: all).
    eps : float
        Finite-difference step [m, rad, m/s, rad/s, N].

    Returns
    -------
    Linearization
        ``sys`` with ``dt = model.opt.timestep``.

    Raises
    ------
    ControlDesignError
        nq != nv.

    Examples
    --------
    A 1 kg mass on a 100 N/m spring with 2 N s/m damping (ω_n = 10 rad/s, ζ = 0.1),
    driven by a force:

    >>> import mujoco
    >>> import numpy as np
    >>> from ridecomfort_mj import linearize
    >>> model = mujoco.MjModel.from_xml_string(linearize.MASS_SPRING_XML)

    With MuJoCo's RK4 integrator one step of the (linear) model is the RK4 step of its
    continuous linearization:

    >>> model.opt.integrator = mujoco.mjtIntegrator.mjINT_RK4
    >>> step = linearize.transition_fd(model, np.zeros(1))
    >>> cont = linearize.linearize_continuous(model, np.zeros(1))
    >>> Phi, Gamma = linearize.rk4_discretization(cont.A, cont.B, model.opt.timestep)
    >>> bool(np.allclose(step.A, Phi, atol=1e-9) and np.allclose(step.B, Gamma, atol=1e-9))
    True
    """
    qpos = np.asarray(qpos, float)
    qvel = np.zeros(model.nv) if qvel is None else np.asarray(qvel, float)
    ctrl = np.zeros(model.nu) if ctrl is None else np.asarray(ctrl, float)
    if model.nq != model.nv:
        raise ControlDesignError(f"transition_fd needs nq == nv, got nq={model.nq}, nv={model.nv}")
    inputs = [model.actuator(i).name for i in range(model.nu)] if inputs is None else list(inputs)
    uidx = [model.actuator(n).id for n in inputs]
    data = mujoco.MjData(model)
    nv = model.nv

    def step(qp, qv, u):
        data.qpos[:] = qp
        data.qvel[:] = qv
        data.ctrl[:] = u
        data.time = 0.0
        data.qacc_warmstart[:] = 0
        mujoco.mj_step(model, data)
        return np.concatenate([data.qpos, data.qvel])

    A = np.zeros((2 * nv, 2 * nv))
    B = np.zeros((2 * nv, len(uidx)))
    for i in range(nv):
        d = np.zeros(nv)
        d[i] = eps
        A[:, i] = (step(qpos + d, qvel, ctrl) - step(qpos - d, qvel, ctrl)) / (2 * eps)
        A[:, nv + i] = (step(qpos, qvel + d, ctrl) - step(qpos, qvel - d, ctrl)) / (2 * eps)
    for k, j in enumerate(uidx):
        h = eps * max(1.0, abs(ctrl[j]))
        du = np.zeros(model.nu)
        du[j] = h
        B[:, k] = (step(qpos, qvel, ctrl + du) - step(qpos, qvel, ctrl - du)) / (2 * h)
    cont = linearize_continuous(model, qpos, qvel=qvel, ctrl=ctrl, inputs=inputs, eps=eps)
    sys = ct.ss(
        A,
        B,
        cont.C,
        cont.D,
        model.opt.timestep,
        states=list(cont.state_names),
        inputs=list(inputs),
        outputs=list(cont.output_names),
    )
    return Linearization(
        sys,
        cont.state_names,
        tuple(inputs),
        cont.output_names,
        np.concatenate([qpos, qvel]),
        float(model.opt.timestep),
    )
