"""ARC ride-comfort index from disc deflections (spec Eq. 80–84).

Independent of the passenger model: functions take a uniform time base ``t`` [s], a dict
``q`` of deflection histories (name -> array; axial and shear in m, rotary in rad) and a
dict ``q0`` of static (equilibrium) deflections in the same units.

Term names are ``"<joint>_<direction>"`` with joint in L5S1, L4L5, Neck and direction in
axial, shear, rotary (:data:`ARC_TERMS_9`).

* Eq. 80  q*_i(t) = (q_i(t) − q0_i) / q0_i                                  [-]
* Eq. 82  E*_i = ∫ q*_i² dt = 1/(2π) ∫ |Q*_i(ω)|² dω                       [s]
* Eq. 83  w_i = E*_i / min_j E*_j                                            [-]
* Eq. 81  ARC = ∫ Σ_{9 terms} w_i q*_i² dt                                  [s]
* Eq. 84  ARC = ∫ {q*²_aL5S1 + 2.06 q*²_sL5S1 + 2.33 q*²_rL5S1 + 1.27 q*²_aL4L5
                   + 8.30 q*²_sL4L5 + 5 q*²_rL4L5} dt                       [s]

Integrals over samples are rectangle sums Σ f_k Δt; the frequency-domain energy uses the
DFT as the sampled Fourier transform, Q(ω_k) ≈ Δt · DFT(q*)_k, which satisfies Parseval's
identity with the rectangle sum exactly (to rounding).
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
from scipy import fft as sp_fft

from ridecomfort_mj.errors import ParameterError

JOINTS = ("L5S1", "L4L5", "Neck")
DIRECTIONS = ("axial", "shear", "rotary")
#: The nine ARC displacements of Eq. 80, in the spec's order.
ARC_TERMS_9 = tuple(f"{j}_{d}" for j in JOINTS for d in DIRECTIONS)
#: The six terms of the finalized ARC, Eq. 84 (neck excluded, Section 4.2.2).
ARC_TERMS_6 = ARC_TERMS_9[:6]
#: Weights of the finalized ARC [-]; spec Eq. 84.
EQ84_WEIGHTS = {
    "L5S1_axial": 1.0,
    "L5S1_shear": 2.06,
    "L5S1_rotary": 2.33,
    "L4L5_axial": 1.27,
    "L4L5_shear": 8.30,
    "L4L5_rotary": 5.0,
}
#: Relative tolerance for a uniform time base; assumed: simulator and logger jitter are
#: far below 1e-6 of a step.
UNIFORM_RTOL = 1e-6


def time_step(t) -> float:
    """Uniform time step of `t` (relative tolerance :data:`UNIFORM_RTOL`).

    Parameters
    ----------
    t : array_like, shape (n,)
        Time base [s], n >= 2.

    Returns
    -------
    float
        The median step Δt [s].

    Raises
    ------
    ParameterError
        Fewer than 2 samples, a time base that does not increase, or a step that differs
        from the median (the message names the first one).

    Examples
    --------
    >>> from ridecomfort_mj.metrics import arc
    >>> arc.time_step([0.0, 0.5, 1.0, 1.5])
    0.5
    >>> arc.time_step([0.0, 0.1, 0.3])
    Traceback (most recent call last):
    ...
    ridecomfort_mj.errors.ParameterError: time base is not uniform: step 0 (0 s -> 0.1 s) is...
    """
    t = np.asarray(t, dtype=float)
    if t.ndim != 1 or t.size < 2:
        raise ParameterError("time base must be a 1-D array with at least 2 samples")
    dt = np.diff(t)
    h = float(np.median(dt))
    if not h > 0:
        raise ParameterError("time base must be strictly increasing")
    bad = np.nonzero(np.abs(dt - h) > UNIFORM_RTOL * h)[0]
    if bad.size:
        k = int(bad[0])
        raise ParameterError(
            f"time base is not uniform: step {k} ({t[k]:.9g} s -> {t[k + 1]:.9g} s) is "
            f"{dt[k]:.9g} s, median step {h:.9g} s"
        )
    return h


def _check(t, q: Mapping[str, np.ndarray], names) -> tuple[float, dict[str, np.ndarray]]:
    h = time_step(t)
    n = len(t)
    out = {}
    missing = [k for k in names if k not in q]
    if missing:
        raise ParameterError(f"missing deflections {missing}; given: {sorted(q)}")
    for k in names:
        a = np.asarray(q[k], dtype=float)
        if a.shape != (n,):
            raise ParameterError(f"deflection {k!r} has shape {a.shape}, time base has {n} samples")
        if not np.all(np.isfinite(a)):
            raise ParameterError(f"deflection {k!r} contains NaN or infinite values")
        out[k] = a
    return h, out


def normalized_deflections(
    q: Mapping[str, np.ndarray], q0: Mapping[str, float], names=None
) -> dict[str, np.ndarray]:
    """Eq. 80: q*_i = (q_i − q0_i) / q0_i for each name (default: all of `q`).

    Parameters
    ----------
    q : mapping name -> array
        Deflection histories [m; rad].
    q0 : mapping name -> float
        Static deflections, same units.
    names : sequence of str, optional
        Terms to normalize (default every key of `q`).

    Returns
    -------
    dict name -> ndarray
        q*_i [-].

    Raises
    ------
    ParameterError
        A missing, zero or non-finite static deflection (Eq. 80 is undefined there).

    Examples
    --------
    Every term oscillating 10 % about its static deflection, q* = 0.1 sin(2π 2 t), gives
    E* = 0.1² T / 2 = 0.05 s over T = 10 s of whole periods:

    >>> import numpy as np
    >>> from ridecomfort_mj.metrics import arc
    >>> t = np.arange(0.0, 10.0, 0.01)
    >>> q0 = {k: -1e-3 for k in arc.ARC_TERMS_9}  # static deflections [m or rad]
    >>> q = {k: q0[k] * (1 + 0.1 * np.sin(2 * np.pi * 2.0 * t)) for k in q0}
    >>> q_star = arc.normalized_deflections(q, q0, ["L5S1_axial"])["L5S1_axial"]
    >>> round(float(q_star.max()), 2)
    0.1
    """
    names = tuple(q) if names is None else tuple(names)
    out = {}
    for k in names:
        if k not in q0:
            raise ParameterError(f"no static deflection q0 for {k!r}; given: {sorted(q0)}")
        ref = float(q0[k])
        if ref == 0.0 or not np.isfinite(ref):
            raise ParameterError(
                f"static deflection q0[{k!r}] = {ref!r}: Eq. 80 needs a finite non-zero q0"
            )
        out[k] = (np.asarray(q[k], dtype=float) - ref) / ref
    return out


def energy_time(q_star, dt: float) -> float:
    """E* = ∫ q*² dt ≈ Σ q*_k² Δt (Eq. 82, time domain).

    Parameters
    ----------
    q_star : array_like, shape (n,)
        Normalized deflection q* [-].
    dt : float
        Time step [s].

    Returns
    -------
    float
        E* [s].

    Examples
    --------
    Every term oscillating 10 % about its static deflection, q* = 0.1 sin(2π 2 t), gives
    E* = 0.1² T / 2 = 0.05 s over T = 10 s of whole periods:

    >>> import numpy as np
    >>> from ridecomfort_mj.metrics import arc
    >>> t = np.arange(0.0, 10.0, 0.01)
    >>> q0 = {k: -1e-3 for k in arc.ARC_TERMS_9}  # static deflections [m or rad]
    >>> q = {k: q0[k] * (1 + 0.1 * np.sin(2 * np.pi * 2.0 * t)) for k in q0}
    >>> q_star = arc.normalized_deflections(q, q0)["L5S1_axial"]
    >>> round(arc.energy_time(q_star, 0.01), 6), round(arc.energy_frequency(q_star, 0.01), 6)
    (0.05, 0.05)
    """
    q_star = np.asarray(q_star, dtype=float)
    return float(np.sum(q_star * q_star) * dt)


def energy_frequency(q_star, dt: float) -> float:
    """E* = 1/(2π) ∫ |Q*(ω)|² dω (Eq. 82, frequency domain, Parseval).

    Q*(ω_k) = Δt · Σ_n q*_n e^{−iω_k nΔt} on the DFT grid ω_k = 2πk/(NΔt), so
    dω = 2π/(NΔt); the one-sided spectrum counts every line except DC (and Nyquist for
    even N) twice. It equals :func:`energy_time` to rounding (see its example).

    Parameters
    ----------
    q_star : array_like, shape (n,)
        Normalized deflection q* [-].
    dt : float
        Time step [s].

    Returns
    -------
    float
        E* [s].
    """
    x = np.asarray(q_star, dtype=float)
    n = x.size
    Q = dt * sp_fft.rfft(x)
    p = np.abs(Q) ** 2
    p[1:] *= 2.0
    if n % 2 == 0:
        p[-1] /= 2.0
    d_omega = 2 * np.pi / (n * dt)
    return float(np.sum(p) * d_omega / (2 * np.pi))


def energies(
    t,
    q: Mapping[str, np.ndarray],
    q0: Mapping[str, float],
    *,
    names=ARC_TERMS_9,
    method: str = "time",
) -> dict[str, float]:
    """Normalized energies E*_i of Eq. 82 for each term.

    Parameters
    ----------
    t : array_like, shape (n,)
        Uniform time base [s].
    q : mapping name -> array, shape (n,)
        Deflection histories [m; rad for rotary terms].
    q0 : mapping name -> float
        Static (equilibrium) deflections, same units, non-zero.
    names : sequence of str
        Terms, default the nine of Eq. 80.
    method : {"time", "frequency"}
        Time-domain integral or Parseval's frequency-domain integral.

    Returns
    -------
    dict name -> float
        E*_i [s].

    Raises
    ------
    ParameterError
        A non-uniform time base, a missing or non-finite deflection, a zero static
        deflection, an unknown method.

    Examples
    --------
    Every term oscillating 10 % about its static deflection, q* = 0.1 sin(2π 2 t), gives
    E* = 0.1² T / 2 = 0.05 s over T = 10 s of whole periods:

    >>> import numpy as np
    >>> from ridecomfort_mj.metrics import arc
    >>> t = np.arange(0.0, 10.0, 0.01)
    >>> q0 = {k: -1e-3 for k in arc.ARC_TERMS_9}  # static deflections [m or rad]
    >>> q = {k: q0[k] * (1 + 0.1 * np.sin(2 * np.pi * 2.0 * t)) for k in q0}
    >>> round(arc.energies(t, q, q0)["Neck_rotary"], 6)
    0.05
    """
    dt, qq = _check(t, q, names)
    qs = normalized_deflections(qq, q0, names)
    if method == "time":
        f = energy_time
    elif method == "frequency":
        f = energy_frequency
    else:
        raise ParameterError(f"unknown method {method!r}; available: ['time', 'frequency']")
    return {k: f(qs[k], dt) for k in names}


def arc_weights(energy: Mapping[str, float]) -> tuple[dict[str, float], str]:
    """Eq. 83: w_i = E*_i / min_j E*_j.

    Parameters
    ----------
    energy : mapping name -> float
        E*_i [s], positive.

    Returns
    -------
    weights : dict name -> float
        w_i [-] (1 for the minimum-energy term).
    k_min : str
        The minimum-energy term.

    Raises
    ------
    ParameterError
        No energies, or a minimum that is not positive.

    Examples
    --------
    >>> from ridecomfort_mj.metrics import arc
    >>> arc.arc_weights({"L5S1_axial": 0.05, "L4L5_shear": 0.2})
    ({'L5S1_axial': 1.0, 'L4L5_shear': 4.0}, 'L5S1_axial')
    """
    if not energy:
        raise ParameterError("no energies given")
    k_min = min(energy, key=lambda k: energy[k])
    e_min = energy[k_min]
    if not e_min > 0:
        raise ParameterError(
            f"minimum energy is {e_min!r} ({k_min}); weights need positive energies"
        )
    return {k: float(v / e_min) for k, v in energy.items()}, k_min


def arc_running(
    t,
    q: Mapping[str, np.ndarray],
    q0: Mapping[str, float],
    weights: Mapping[str, float] = EQ84_WEIGHTS,
) -> tuple[np.ndarray, np.ndarray]:
    """Running ARC(t) = ∫_0^t Σ_i w_i q*_i² dt' (Eq. 81/84; Fig. 42 plots its growth).

    Parameters
    ----------
    t : array_like, shape (n,)
        Uniform time base [s].
    q : mapping name -> array, shape (n,)
        Deflection histories [m; rad for rotary terms].
    q0 : mapping name -> float
        Static (equilibrium) deflections, same units, non-zero.
    weights : mapping
        Term weights; default Eq. 84's six terms. For the nine-term Eq. 81 pass the
        weights of :func:`arc_weights`.

    Returns
    -------
    t_end : ndarray, shape (n,)
        Time at the end of each sample interval, t_k + Δt [s].
    arc : ndarray, shape (n,)
        Running integral [s]; ``arc[-1]`` equals :func:`arc_total`.

    Examples
    --------
    Every term oscillating 10 % about its static deflection, q* = 0.1 sin(2π 2 t), gives
    E* = 0.1² T / 2 = 0.05 s over T = 10 s of whole periods:

    >>> import numpy as np
    >>> from ridecomfort_mj.metrics import arc
    >>> t = np.arange(0.0, 10.0, 0.01)
    >>> q0 = {k: -1e-3 for k in arc.ARC_TERMS_9}  # static deflections [m or rad]
    >>> q = {k: q0[k] * (1 + 0.1 * np.sin(2 * np.pi * 2.0 * t)) for k in q0}

    Eq. 84's weights sum to 19.96, so ARC ends at 19.96 · 0.05 = 0.998 s:

    >>> t_end, running = arc.arc_running(t, q, q0)
    >>> round(float(t_end[-1]), 6), round(float(running[-1]), 6)
    (10.0, 0.998)
    """
    names = tuple(weights)
    dt, qq = _check(t, q, names)
    qs = normalized_deflections(qq, q0, names)
    integrand = sum(float(weights[k]) * qs[k] ** 2 for k in names)
    t = np.asarray(t, dtype=float)
    return t + dt, np.cumsum(integrand) * dt


def running_energies(
    t,
    q: Mapping[str, np.ndarray],
    q0: Mapping[str, float],
    weights: Mapping[str, float] = EQ84_WEIGHTS,
) -> dict[str, np.ndarray]:
    """Running weighted energy of each ARC term, w_i ∫_0^t q*_i² dt' [s] (Eq. 82 times the
    term's weight; Figs. 43-44 plot their growth; their sum is :func:`arc_running`).

    Parameters
    ----------
    t : array_like, shape (n,)
        Uniform time base [s].
    q, q0 : mappings
        Deflections and static deflections (m or rad) for every term of ``weights``.
    weights : mapping
        Term weights w_i [-]; default Eq. 84's six terms.

    Returns
    -------
    dict of str to ndarray, shape (n,)
        Per term, the running integral at the end of each sample interval [s].

    Examples
    --------
    >>> t = np.arange(4) * 0.5
    >>> e = running_energies(t, {"L5S1_axial": np.full(4, 2.0)}, {"L5S1_axial": 1.0},
    ...                      weights={"L5S1_axial": 1.0})
    >>> e["L5S1_axial"].tolist()
    [0.5, 1.0, 1.5, 2.0]
    """
    names = tuple(weights)
    dt, qq = _check(t, q, names)
    qs = normalized_deflections(qq, q0, names)
    return {k: np.cumsum(float(weights[k]) * qs[k] ** 2) * dt for k in names}


def arc_total(
    t,
    q: Mapping[str, np.ndarray],
    q0: Mapping[str, float],
    weights: Mapping[str, float] = EQ84_WEIGHTS,
) -> float:
    """Total ARC = Σ_i w_i E*_i (Eq. 81/84 over the whole record).

    Parameters
    ----------
    t : array_like, shape (n,)
        Uniform time base [s].
    q : mapping name -> array, shape (n,)
        Deflection histories [m; rad for rotary terms].
    q0 : mapping name -> float
        Static (equilibrium) deflections, same units, non-zero.
    weights : mapping
        Term weights; default Eq. 84's six terms.

    Returns
    -------
    float
        ARC [s].

    Examples
    --------
    Every term oscillating 10 % about its static deflection, q* = 0.1 sin(2π 2 t), gives
    E* = 0.1² T / 2 = 0.05 s over T = 10 s of whole periods:

    >>> import numpy as np
    >>> from ridecomfort_mj.metrics import arc
    >>> t = np.arange(0.0, 10.0, 0.01)
    >>> q0 = {k: -1e-3 for k in arc.ARC_TERMS_9}  # static deflections [m or rad]
    >>> q = {k: q0[k] * (1 + 0.1 * np.sin(2 * np.pi * 2.0 * t)) for k in q0}
    >>> round(arc.arc_total(t, q, q0), 6)
    0.998
    """
    return float(arc_running(t, q, q0, weights)[1][-1])


def arc_nine_term(t, q: Mapping[str, np.ndarray], q0: Mapping[str, float]) -> dict:
    """Eq. 81 with its own Eq. 83 weights: energies, weights, minimum term and ARC total.

    Parameters
    ----------
    t : array_like, shape (n,)
        Uniform time base [s].
    q : mapping name -> array, shape (n,)
        Deflection histories [m; rad for rotary terms].
    q0 : mapping name -> float
        Static (equilibrium) deflections, same units, non-zero.
        All nine terms of :data:`ARC_TERMS_9`.

    Returns
    -------
    dict
        ``energies`` (E*_i [s]), ``weights`` (w_i [-]), ``min_energy_term`` and ``arc`` [s].

    Examples
    --------
    Every term oscillating 10 % about its static deflection, q* = 0.1 sin(2π 2 t), gives
    E* = 0.1² T / 2 = 0.05 s over T = 10 s of whole periods:

    >>> import numpy as np
    >>> from ridecomfort_mj.metrics import arc
    >>> t = np.arange(0.0, 10.0, 0.01)
    >>> q0 = {k: -1e-3 for k in arc.ARC_TERMS_9}  # static deflections [m or rad]
    >>> q = {k: q0[k] * (1 + 0.1 * np.sin(2 * np.pi * 2.0 * t)) for k in q0}

    With L4L5 shear at twice the amplitude its energy, hence its weight, is 4 times the
    others': ARC = 8 · 1 · 0.05 + 4 · 0.2 = 1.2 s.

    >>> q["L4L5_shear"] = q0["L4L5_shear"] * (1 + 0.2 * np.sin(2 * np.pi * 2.0 * t))
    >>> r = arc.arc_nine_term(t, q, q0)
    >>> round(r["weights"]["L4L5_shear"], 6), r["min_energy_term"], round(r["arc"], 6)
    (4.0, 'L5S1_axial', 1.2)
    """
    e = energies(t, q, q0, names=ARC_TERMS_9)
    w, k_min = arc_weights(e)
    return {
        "energies": e,
        "weights": w,
        "min_energy_term": k_min,
        "arc": float(sum(w[k] * e[k] for k in ARC_TERMS_9)),
    }
