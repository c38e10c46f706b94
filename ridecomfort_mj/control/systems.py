"""The controller and the closed loop as python-control systems, and the loop's robustness.

:func:`controller_system` and :func:`closed_loop_system` return :class:`control.StateSpace`
objects with named signals (the closed loop is built with :func:`control.interconnect`
from the passenger subsystem and the controller, connected by signal name), so their
frequency responses can be plotted (``control.bode_plot``) or exported.
:func:`return_difference` gives the minimum singular value of the return difference at
the plant input, ``σ_min(I − K_c(z) P(z))`` over frequency (``u = K_c y`` the
controller, ``P`` the plant from the actuator forces to the measurements): the distance
of the loop from instability at the actuators (1 for the ideal full-state LQR of a
continuous design; a multiplicative input perturbation Δ with σ_max(Δ) < σ_min keeps the
loop stable).
"""

from __future__ import annotations

import control as ct
import numpy as np

from ridecomfort_mj.control.closed_loop import compensator
from ridecomfort_mj.control.lqg import LQGDesign
from ridecomfort_mj.control.plant import (
    ACCELERATIONS,
    ARC_TERMS,
    CONTROL_INPUTS,
    DISTURBANCE_INPUTS,
    MEASUREMENTS,
)
from ridecomfort_mj.errors import ControlDesignError


def _discrete(lqg: LQGDesign) -> float:
    if not lqg.dt:
        raise ControlDesignError(
            "the python-control systems are built for discrete designs (kind='discrete')"
        )
    return lqg.dt


def controller_system(lqg: LQGDesign) -> ct.StateSpace:
    """The observer-based controller as a discrete state space.

    Inputs: the three measurement deviations from equilibrium (named as
    :data:`~ridecomfort_mj.control.MEASUREMENTS`) and, for the ``seat-track-input``
    observer only, the four disturbances; outputs the commanded forces ``F_cH, F_cL,
    F_cT`` [N]. ``x̂⁺ = (Φ − Γ_u K) x̂ + Γ_y y (+ Γ_w w)``, ``u = −K x̂``.

    Parameters
    ----------
    lqg : LQGDesign
        A discrete design.

    Returns
    -------
    control.StateSpace
        The controller, sample time the design's dt [s].

    Raises
    ------
    ControlDesignError
        A continuous design.

    Examples
    --------
    The one-state loop of :func:`ridecomfort_mj.control.delay.destabilising_delay`
    (``x⁺ = x + h u``, h = 0.01 s, deadbeat observer L = 1, ``K h = 0.5``):

    >>> import numpy as np
    >>> from ridecomfort_mj.control import lqg, systems
    >>> h = 0.01
    >>> toy = lqg.integrator_loop(h, 0.5)

    Here ``Φ − Γ_u K = (1 − L) − h K = −0.5`` and the controller is −50 / (z + 0.5) [N/m]:

    >>> c = systems.controller_system(toy)
    >>> c.A, c.C[0]
    (array([[-0.5]]), array([-50.]))
    """
    h = _discrete(lqg)
    comp = compensator(lqg, h)
    A = comp.Phi - comp.Gamma_u @ comp.K
    inputs = list(MEASUREMENTS)
    B = comp.Gamma_y
    if comp.Gamma_w is not None:
        B = np.hstack([B, comp.Gamma_w])
        inputs += list(DISTURBANCE_INPUTS)
    C = -comp.K
    D = np.zeros((3, B.shape[1]))
    return ct.ss(
        A,
        B,
        C,
        D,
        h,
        inputs=inputs,
        outputs=list(CONTROL_INPUTS),
        states=[f"xhat{i}" for i in range(A.shape[0])],
        name="controller",
    )


def closed_loop_system(lqg: LQGDesign) -> ct.StateSpace:
    """Passenger subsystem + controller (:func:`control.interconnect`, connected by name).

    Inputs: the seat-track disturbances ``a_U_s, a_W_s, alpha_p, theta_p``; outputs the six
    ARC deflections [m, rad], the accelerations :data:`ACCELERATIONS` [m/s²] and the
    commanded forces [N].

    Parameters
    ----------
    lqg : LQGDesign
        A discrete design.

    Returns
    -------
    control.StateSpace
        The closed loop, sample time the design's dt [s].

    Raises
    ------
    ControlDesignError
        A continuous design.

    Examples
    --------
    The one-state loop of :func:`ridecomfort_mj.control.delay.destabilising_delay`
    (``x⁺ = x + h u``, h = 0.01 s, deadbeat observer L = 1, ``K h = 0.5``):

    >>> import numpy as np
    >>> from ridecomfort_mj.control import lqg, systems
    >>> h = 0.01
    >>> toy = lqg.integrator_loop(h, 0.5)

    Separation principle: the closed-loop poles are the regulator's 1 − K h = 0.5 and the
    deadbeat observer's 0:

    >>> cl = systems.closed_loop_system(toy)
    >>> np.sort(np.abs(np.linalg.eigvals(cl.A))).round(12)
    array([0. , 0.5])
    """
    _discrete(lqg)
    plant = lqg.subsystem.sys
    ctrl = controller_system(lqg)
    return ct.interconnect(
        [plant, ctrl],
        inputs=list(DISTURBANCE_INPUTS),
        outputs=list(ARC_TERMS) + list(ACCELERATIONS) + list(CONTROL_INPUTS),
        name="closed_loop",
    )


def return_difference(lqg: LQGDesign, freqs_hz=None, *, state_feedback: bool = False) -> dict:
    """Minimum singular value of the return difference at the plant input.

    ``state_feedback=False``: the observer-based loop, ``I − K_c(z) P(z)`` with
    ``K_c`` the controller (:func:`controller_system`, y → u) and ``P = C (zI − A)⁻¹ B``
    the plant (forces → measurements); True: the full-state LQR, ``I + K (zI − A)⁻¹ B``.
    ``z = exp(j 2π f h)`` on `freqs_hz` (default 400 points, 0.01 Hz to Nyquist).

    Returns ``{"min": σ_min, "at_hz": f, "freqs_hz", "sigma_min"}``.

    Parameters
    ----------
    lqg : LQGDesign
        A discrete design (``state_feedback=True`` needs ``cost="arc"``).
    freqs_hz : array_like, optional
        Frequencies [Hz].
    state_feedback : bool
        Full-state LQR loop instead of the observer-based one.

    Returns
    -------
    dict
        ``min`` [-], ``at_hz`` [Hz], ``freqs_hz`` [Hz] and ``sigma_min`` [-] per frequency.

    Raises
    ------
    ControlDesignError
        A continuous design, or ``state_feedback`` with a comfort design.

    Examples
    --------
    The one-state loop of :func:`ridecomfort_mj.control.delay.destabilising_delay`
    (``x⁺ = x + h u``, h = 0.01 s, deadbeat observer L = 1, ``K h = 0.5``):

    >>> import numpy as np
    >>> from ridecomfort_mj.control import lqg, systems
    >>> h = 0.01
    >>> toy = lqg.integrator_loop(h, 0.5)

    Full-state loop: ``1 + K h / (z − 1) = (z − 0.5) / (z − 1)``, smallest at Nyquist
    (z = −1, 50 Hz): 1.5 / 2 = 0.75 (the idle actuators contribute 1):

    >>> r = systems.return_difference(toy, state_feedback=True)
    >>> round(r["min"], 12), round(r["at_hz"], 9)
    (0.75, 50.0)

    Observer-based: ``1 − K_c P = z (z − 0.5) / ((z − 1)(z + 0.5))``, e.g. at 10 Hz:

    >>> z = np.exp(2j * np.pi * 10.0 * h)
    >>> r = systems.return_difference(toy, [10.0])
    >>> bool(np.isclose(r["min"], abs(z * (z - 0.5) / ((z - 1) * (z + 0.5)))))
    True
    """
    h = _discrete(lqg)
    f = np.logspace(-2, np.log10(0.5 / h), 400) if freqs_hz is None else np.asarray(freqs_hz, float)
    sub = lqg.subsystem
    A, B, C = sub.A, sub.B_control, sub.C_measure
    n = A.shape[0]
    if state_feedback:
        if lqg.lqr.K.shape[1] != n:
            raise ControlDesignError("state_feedback return difference needs cost='arc'")
        K = lqg.lqr.K
    else:
        ctrl = controller_system(lqg)
        Ac, Bc, Cc = ctrl.A, ctrl.B[:, ctrl.find_inputs(list(MEASUREMENTS))], ctrl.C
        nc = Ac.shape[0]
    I3 = np.eye(3)
    sig = np.empty(f.size)
    for i, fi in enumerate(f):
        z = np.exp(2j * np.pi * fi * h)
        X = np.linalg.solve(z * np.eye(n) - A, B)  # (n, 3)
        if state_feedback:
            Rd = I3 + K @ X
        else:
            P = C @ X
            Kc = Cc @ np.linalg.solve(z * np.eye(nc) - Ac, Bc)
            Rd = I3 - Kc @ P
        sig[i] = np.linalg.svd(Rd, compute_uv=False)[-1]
    j = int(np.argmin(sig))
    return {"min": float(sig[j]), "at_hz": float(f[j]), "freqs_hz": f, "sigma_min": sig}
