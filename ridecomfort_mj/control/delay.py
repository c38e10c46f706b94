"""Stability of the sampled loop with a pure actuator delay: the delay as extra states.

The linear loop of a discrete design (plant ``x⁺ = A x + B a``, measurements ``y = C x``,
compensator ``x̂⁺ = Φ x̂ + Γ_u u_o + Γ_y y``, command ``c = −K x̂``) with the applied force
``a_k = c_{k−d}`` (a pure delay of d whole steps, as :class:`~ridecomfort_mj.control.Actuators`
realizes it) is the linear time-invariant system ``z⁺ = M z`` on
``z_k = [x_k; x̂_k; c_{k−1}; …; c_{k−d}]`` (n + n_c + 3d states). The observer is told the
commanded force ``u_o = c_k`` (Eq. 89, the spec's observer unaware of the actuator) or the
applied one ``u_o = a_k`` (force sensors). The loop is asymptotically stable iff the
spectral radius of ``M`` is below 1 (:func:`delayed_spectral_radius`); the smallest delay
that makes it reach 1 is :func:`destabilising_delay`.

This is the linear loop at the equilibrium: a contact that opens on a rough road or the
bump is not in it, so a design it passes is confirmed on nonlinear runs
(:mod:`ridecomfort_mj.studies.effort`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from ridecomfort_mj.control.closed_loop import compensator
from ridecomfort_mj.control.lqg import LQGDesign
from ridecomfort_mj.errors import ControlDesignError
from ridecomfort_mj.native_build import one_blas_thread

OBSERVER_INPUTS = ("commanded", "applied")
"""The force the observer's ``Γ_u u`` uses (as :attr:`Actuators.observer_input`)."""

DEFAULT_DELAY_GRID = (0.0, 0.005, 0.01, 0.02, 0.03, 0.04, 0.06, 0.08, 0.1, 0.13, 0.16, 0.2)
"""s. Delays scanned upwards by :func:`destabilising_delay` before it bisects the first
unstable bracket (assumed grid: from ideal to a slow pneumatic actuator)."""


def _radius(M: np.ndarray) -> float:
    with one_blas_thread():
        return float(np.abs(np.linalg.eigvals(M)).max())


def _discrete(lqg: LQGDesign) -> float:
    if not lqg.dt:
        raise ControlDesignError(
            "the delay check needs a discrete design (kind='discrete'): the loop is sampled "
            "at the design's dt"
        )
    return lqg.dt


def delay_steps(delay: float, h: float) -> int:
    """A delay [s] in whole steps of `h` [s], rounded as :meth:`Actuators.delay_steps`.

    Parameters
    ----------
    delay : float
        Pure delay [s], finite, >= 0.
    h : float
        Sample time [s], > 0.

    Returns
    -------
    int
        ``round(delay / h)``.

    Raises
    ------
    ControlDesignError
        A negative or non-finite delay.

    Examples
    --------
    >>> from ridecomfort_mj.control.delay import delay_steps
    >>> delay_steps(0.0304, 0.001), delay_steps(0.0, 0.001)
    (30, 0)
    >>> delay_steps(-0.01, 0.001)
    Traceback (most recent call last):
    ...
    ridecomfort_mj.errors.ControlDesignError: actuator delay must be a finite number >= 0 s, ...
    """
    if not (math.isfinite(delay) and delay >= 0):
        raise ControlDesignError(f"actuator delay must be a finite number >= 0 s, got {delay!r}")
    return round(delay / h)


def delayed_loop_matrix(
    lqg: LQGDesign, steps: int, *, observer_input: str = "commanded"
) -> np.ndarray:
    """The transition matrix ``M`` of the linear loop with a pure delay of `steps` samples.

    Parameters
    ----------
    lqg : LQGDesign
        A discrete design (ARC or comfort cost; the comfort design's filter states are part
        of the compensator).
    steps : int
        Delay d in samples of the design's dt (>= 0; 0 is the ideal actuator).
    observer_input : {"commanded", "applied"}
        Force the observer's ``Γ_u u`` uses (see the module docstring).

    Returns
    -------
    (n + n_c + 3 d, n + n_c + 3 d) array
        ``z⁺ = M z`` with ``z = [x; x̂; c_{k-1}; …; c_{k-d}]`` (units of the states, N).

    Raises
    ------
    ControlDesignError
        A continuous design, an unknown `observer_input` or a negative or fractional
        `steps`.

    Examples
    --------
    A one-state loop with a closed form: the integrator ``x⁺ = x + h u`` (h = 0.01 s, the
    first actuator only, measured directly), a deadbeat observer (L = 1, so ``x̂ = x`` one
    step after the applied force is known) and ``K h = g = 0.5``. With a delay of d steps
    ``x_{k+1} = x_k − g x_{k−d}``, stable iff ``g < 2 cos(d π / (2 d + 1))`` (1, 0.618,
    0.445 for d = 1, 2, 3): d = 3 (30 ms) is the first unstable delay. At d = 0 the root
    is 1 − g = 0.5, at d = 1 the roots of ``z² − z + g`` have |z| = √g:

    >>> import numpy as np
    >>> from ridecomfort_mj.control import delay, lqg
    >>> h = 0.01
    >>> toy = lqg.integrator_loop(h, 0.5)
    >>> M = delay.delayed_loop_matrix(toy, 1, observer_input="applied")
    >>> M.shape  # x, x̂ and one delayed command per actuator
    (5, 5)
    >>> round(float(np.abs(np.linalg.eigvals(M)).max()), 6) == round(0.5**0.5, 6)
    True
    """
    h = _discrete(lqg)
    if observer_input not in OBSERVER_INPUTS:
        raise ControlDesignError(
            f"observer_input must be one of {OBSERVER_INPUTS}, got {observer_input!r}"
        )
    d = int(steps)
    if d < 0 or d != steps:
        raise ControlDesignError(f"delay steps must be a whole number >= 0, got {steps!r}")
    sub = lqg.subsystem
    comp = compensator(lqg, h)
    A, B, C = sub.A, sub.B_control, sub.C_measure
    n, nc, nu = A.shape[0], comp.nstates, B.shape[1]
    K = comp.K
    N = n + nc + nu * d
    M = np.zeros((N, N))
    ix, ic = slice(0, n), slice(n, n + nc)
    M[ix, ix] = A
    M[ic, ix] = comp.Gamma_y @ C
    M[ic, ic] = comp.Phi
    if d == 0:
        M[ix, ic] = -B @ K
        M[ic, ic] -= comp.Gamma_u @ K
        return M
    last = slice(n + nc + nu * (d - 1), N)  # c_{k-d}: the force applied at step k
    M[ix, last] = B
    if observer_input == "commanded":
        M[ic, ic] -= comp.Gamma_u @ K
    else:
        M[ic, last] = comp.Gamma_u
    M[n + nc : n + nc + nu, ic] = -K  # the new command c_k enters the delay line
    for j in range(1, d):
        r = n + nc + nu * j
        M[r : r + nu, r - nu : r] = np.eye(nu)
    return M


def delayed_spectral_radius(
    lqg: LQGDesign, delay: float, *, observer_input: str = "commanded"
) -> float:
    """Largest |eigenvalue| of :func:`delayed_loop_matrix` at `delay` [s] (< 1: stable).

    Parameters
    ----------
    lqg : LQGDesign
        A discrete design.
    delay : float
        Pure actuator delay [s], rounded to whole samples of the design's dt.
    observer_input : {"commanded", "applied"}
        Force the observer uses.

    Returns
    -------
    float
        Spectral radius [-] of the loop's transition matrix.

    Raises
    ------
    ControlDesignError
        A continuous design, a negative delay or an unknown `observer_input`.
    """
    d = delay_steps(delay, _discrete(lqg))
    return _radius(delayed_loop_matrix(lqg, d, observer_input=observer_input))


def is_delay_stable(lqg: LQGDesign, delay: float, *, observer_input: str = "commanded") -> bool:
    """True if the linear loop with a pure delay of `delay` [s] is asymptotically stable.

    Parameters
    ----------
    lqg : LQGDesign
        A discrete design.
    delay : float
        Pure actuator delay [s].
    observer_input : {"commanded", "applied"}
        Force the observer uses.

    Returns
    -------
    bool
        ``delayed_spectral_radius(...) < 1``.
    """
    return delayed_spectral_radius(lqg, delay, observer_input=observer_input) < 1.0


def destabilising_delay(
    lqg: LQGDesign,
    *,
    delays: Sequence[float] = DEFAULT_DELAY_GRID,
    resolution: float = 0.001,
    observer_input: str = "commanded",
) -> dict:
    """The smallest pure actuator delay [s] at which the linear loop loses stability.

    Scans `delays` upwards; at the first unstable one, bisects the delay in whole samples
    between it and the last stable one until the bracket is at most `resolution` [s]
    wide (stability is assumed to be lost once inside the bracket; the scan grid is what
    guards against a stable window above an unstable one).

    Returns ``{"destabilising_delay_s", "bracket_s", "spectral_radius_at_0", "checked",
    "observer_input"}``: the smallest unstable delay found (None if every scanned delay is
    stable: then it lies beyond ``max(delays)``), the bracket ``[last stable, first
    unstable]`` [s], the spectral radius of the ideal-actuator loop, and every delay
    evaluated with its spectral radius ``[[delay_s, radius], ...]``.

    Parameters
    ----------
    lqg : LQGDesign
        A discrete design.
    delays : sequence of float
        Scan grid [s] (default :data:`DEFAULT_DELAY_GRID`, 0-0.2 s).
    resolution : float
        Width of the final bracket [s], > 0 (at least one sample).
    observer_input : {"commanded", "applied"}
        Force the observer uses.

    Returns
    -------
    dict
        As above; delays in s, spectral radii dimensionless.

    Raises
    ------
    ControlDesignError
        A continuous design, a resolution not > 0 or an empty grid.

    Examples
    --------
    A one-state loop with a closed form: the integrator ``x⁺ = x + h u`` (h = 0.01 s, the
    first actuator only, measured directly), a deadbeat observer (L = 1, so ``x̂ = x`` one
    step after the applied force is known) and ``K h = g = 0.5``. With a delay of d steps
    ``x_{k+1} = x_k − g x_{k−d}``, stable iff ``g < 2 cos(d π / (2 d + 1))`` (1, 0.618,
    0.445 for d = 1, 2, 3): d = 3 (30 ms) is the first unstable delay. At d = 0 the root
    is 1 − g = 0.5, at d = 1 the roots of ``z² − z + g`` have |z| = √g:

    >>> import numpy as np
    >>> from ridecomfort_mj.control import delay, lqg
    >>> h = 0.01
    >>> toy = lqg.integrator_loop(h, 0.5)
    >>> r = delay.destabilising_delay(toy, observer_input="applied")
    >>> r["destabilising_delay_s"], r["bracket_s"], r["spectral_radius_at_0"]
    (0.03, [0.02, 0.03], 0.5)
    >>> delay.is_delay_stable(toy, 0.02, observer_input="applied")
    True
    """
    h = _discrete(lqg)
    if not (resolution > 0 and math.isfinite(resolution)):
        raise ControlDesignError(f"resolution must be > 0 s, got {resolution!r}")
    grid = sorted({delay_steps(float(d), h) for d in delays})
    if not grid:
        raise ControlDesignError("delays is empty")
    checked: dict[int, float] = {}

    def rho(k: int) -> float:
        if k not in checked:
            checked[k] = _radius(delayed_loop_matrix(lqg, k, observer_input=observer_input))
        return checked[k]

    lo, hi = None, None
    for k in grid:
        if rho(k) >= 1.0:
            hi = k
            break
        lo = k
    if hi is not None and lo is not None:
        step = max(1, round(resolution / h))
        while hi - lo > step:
            mid = (lo + hi) // 2
            if rho(mid) >= 1.0:
                hi = mid
            else:
                lo = mid
    return {
        "destabilising_delay_s": None if hi is None else hi * h,
        "bracket_s": [None if lo is None else lo * h, None if hi is None else hi * h],
        "spectral_radius_at_0": rho(0),
        "checked": [[k * h, checked[k]] for k in sorted(checked)],
        "observer_input": observer_input,
    }
