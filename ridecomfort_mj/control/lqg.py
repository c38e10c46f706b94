"""LQR (Eq. 86-87, Table 18), Kalman observer (Eq. 88-89), noise model and the LQG design."""

from __future__ import annotations

import math
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import control as ct
import numpy as np

from ridecomfort_mj import passenger as psg
from ridecomfort_mj.control.comfort import ComfortFilter, augmented_problem, comfort_filter
from ridecomfort_mj.control.plant import (
    ACCELERATIONS,
    ARC_TERMS,
    CONTROL_INPUTS,
    DISTURBANCE_INPUTS,
    MEASUREMENTS,
    PassengerSubsystem,
    passenger_subsystem,
)
from ridecomfort_mj.errors import ControlDesignError
from ridecomfort_mj.metrics import arc as arc_mod

R_TABLE18 = 1e-4


"""N⁻². Table 18: R_1 = R_2 = R_3 = 0.0001 (unit: Eq. 87's integrand is dimensionless,
so R F² is dimensionless with F in N)."""


# ---------------------------------------------------------------------------------------
# checks
# ---------------------------------------------------------------------------------------


def _unstable(eig: np.ndarray, dt: float, tol: float) -> np.ndarray:
    return (np.abs(eig) >= 1.0 - tol) if dt else (eig.real >= -tol)


def uncontrollable_unstable_modes(
    A, B, dt: float = 0.0, *, tol: float = 1e-9, rank_tol: float = 1e-8
) -> np.ndarray:
    """Eigenvalues of A that are not stable and not controllable by B (PBH test).

    (A, B) is stabilizable iff the result is empty. A mode λ is uncontrollable when
    ``[λI - A, B]`` loses rank (smallest singular value below ``rank_tol`` times the
    largest).

    Parameters
    ----------
    A : array_like (n, n)
        State matrix.
    B : array_like (n, m)
        Input matrix.
    dt : float
        0 for continuous time (not stable: Re λ >= -tol), else the sample time [s]
        (not stable: |λ| >= 1 - tol).
    tol : float
        Stability margin of the test [-].
    rank_tol : float
        Relative singular-value threshold of the rank test [-].

    Returns
    -------
    ndarray
        The offending eigenvalues (empty when (A, B) is stabilizable).

    Examples
    --------
    The unstable mode λ = 1 of a diagonal system is not reached by an input on the stable
    mode only:

    >>> from ridecomfort_mj.control.lqg import uncontrollable_unstable_modes
    >>> uncontrollable_unstable_modes([[1.0, 0.0], [0.0, -1.0]], [[0.0], [1.0]])
    array([1.])
    """
    A = np.asarray(A, float)
    B = np.asarray(B, float)
    eig = np.linalg.eigvals(A)
    bad = []
    n = A.shape[0]
    for lam in eig[_unstable(eig, dt, tol)]:
        M = np.hstack([lam * np.eye(n) - A, B.astype(complex)])
        s = np.linalg.svd(M, compute_uv=False)
        if s[-1] <= rank_tol * max(s[0], 1.0):
            bad.append(lam)
    return np.array(bad)


def is_stabilizable(A, B, dt: float = 0.0) -> bool:
    """PBH stabilizability of (A, B) (continuous: Re λ < 0; discrete: |λ| < 1).

    Parameters
    ----------
    A, B : array_like
        State (n, n) and input (n, m) matrices.
    dt : float
        0 (continuous) or the sample time [s].

    Returns
    -------
    bool
        True when every not-stable mode is controllable.

    Examples
    --------
    >>> from ridecomfort_mj.control.lqg import is_stabilizable
    >>> is_stabilizable([[1.0, 0.0], [0.0, -1.0]], [[0.0], [1.0]])
    False
    >>> is_stabilizable([[-1.0, 0.0], [0.0, 1.0]], [[0.0], [1.0]])
    True
    """
    return uncontrollable_unstable_modes(A, B, dt).size == 0


def is_detectable(A, C, dt: float = 0.0) -> bool:
    """PBH detectability of (A, C): duality with stabilizability of (Aᵀ, Cᵀ).

    Parameters
    ----------
    A, C : array_like
        State (n, n) and output (p, n) matrices.
    dt : float
        0 (continuous) or the sample time [s].

    Returns
    -------
    bool
        True when every not-stable mode is observable.

    Examples
    --------
    A double integrator is detectable from its position, not from its velocity (the
    position's offset never shows):

    >>> from ridecomfort_mj.control.lqg import is_detectable
    >>> A = [[0.0, 1.0], [0.0, 0.0]]
    >>> is_detectable(A, [[1.0, 0.0]]), is_detectable(A, [[0.0, 1.0]])
    (True, False)
    """
    return uncontrollable_unstable_modes(np.asarray(A).T, np.asarray(C).T, dt).size == 0


def _square_psd(name: str, M, n: int, *, strict: bool) -> np.ndarray:
    M = np.atleast_2d(np.asarray(M, float))
    if M.shape != (n, n):
        raise ControlDesignError(f"{name} must have shape ({n}, {n}), got {M.shape}")
    if not np.all(np.isfinite(M)):
        raise ControlDesignError(f"{name} contains NaN or inf")
    if not np.allclose(M, M.T, rtol=1e-10, atol=1e-12 * max(1.0, np.abs(M).max())):
        raise ControlDesignError(f"{name} must be symmetric")
    w = np.linalg.eigvalsh(M)
    scale = max(1.0, float(np.abs(w).max()))
    if strict and w.min() <= 0:
        raise ControlDesignError(
            f"{name} must be positive definite (smallest eigenvalue {w.min():.3g})"
        )
    if not strict and w.min() < -1e-10 * scale:
        raise ControlDesignError(
            f"{name} must be positive semi-definite (smallest eigenvalue {w.min():.3g})"
        )
    return M


# ---------------------------------------------------------------------------------------
# LQR (Eq. 86-87) and Kalman filter (Eq. 88-89)
# ---------------------------------------------------------------------------------------


@dataclass(frozen=True)
class LQRDesign:
    """State feedback ``u = -K x`` minimizing Eq. 86.

    Attributes
    ----------
    K : ndarray (nu, nx)
        Feedback gain [units of u per unit of x; N/m, N/rad, N s/m for the passenger].
    P : ndarray (nx, nx)
        Riccati solution: the optimal cost from x0 is ``x0ᵀ P x0`` (units of J).
    poles : ndarray
        Closed-loop eigenvalues of ``A - B K`` [1/s] (continuous) or [-] (discrete).
    Q, R : ndarray
        The weights as used (discrete designs: already times dt).
    dt : float
        0 (continuous) or the sample time [s].
    """

    K: np.ndarray
    P: np.ndarray
    poles: np.ndarray
    Q: np.ndarray
    R: np.ndarray
    dt: float


def lqr(A, B, Q, R, dt: float = 0.0, N=None) -> LQRDesign:
    """LQR on a continuous (``dt == 0``: ``ct.lqr``, J = ∫ xᵀQx + uᵀRu + 2xᵀNu dt) or
    discrete (``dt > 0``: ``ct.dlqr``, J = Σ_k xᵀQx + uᵀRu + 2xᵀNu) model; N (nx, nu) is
    the cross weight (default 0).

    Parameters
    ----------
    A : array_like (nx, nx)
        State matrix.
    B : array_like (nx, nu) or (nx,)
        Input matrix.
    Q : array_like (nx, nx)
        State weight, symmetric positive semi-definite.
    R : array_like (nu, nu) or float
        Input weight, symmetric positive definite.
    dt : float
        0 for continuous time, else the sample time [s], >= 0.
    N : array_like (nx, nu), optional
        Cross weight.

    Returns
    -------
    LQRDesign
        Gain, Riccati solution and closed-loop poles.

    Raises
    ------
    ControlDesignError
        Wrong shapes, Q not symmetric PSD, R not symmetric PD, or (A, B) not stabilizable
        (the message lists the offending eigenvalues).

    Examples
    --------
    The double integrator with Q = I, R = 1 has the Riccati solution
    P = [[√3, 1], [1, √3]] and K = [1, √3]; the closed loop s² + √3 s + 1 has
    ω_n = 1 rad/s and ζ = √3/2:

    >>> import numpy as np
    >>> from ridecomfort_mj.control import lqg
    >>> d = lqg.lqr([[0.0, 1.0], [0.0, 0.0]], [[0.0], [1.0]], np.eye(2), 1.0)
    >>> bool(np.allclose(d.P, [[3**0.5, 1.0], [1.0, 3**0.5]]))
    True
    >>> bool(np.allclose(d.K, [[1.0, 3**0.5]]))
    True
    >>> bool(np.allclose(np.abs(d.poles), 1.0)), bool(np.allclose(-d.poles.real, 3**0.5 / 2))
    (True, True)

    Discrete: ``x⁺ = x + h u`` with q = r = 1 solves ``h² P² − h² P − 1 = 0``:

    >>> h = 0.01
    >>> d = lqg.lqr([[1.0]], [[h]], [[1.0]], [[1.0]], dt=h)
    >>> P = (h**2 + (h**4 + 4 * h**2) ** 0.5) / (2 * h**2)
    >>> bool(np.isclose(d.P[0, 0], P)), bool(np.isclose(d.K[0, 0], P * h / (1 + h**2 * P)))
    (True, True)
    >>> lqg.lqr([[1.0, 0.0], [0.0, -1.0]], [[0.0], [1.0]], np.eye(2), 1.0)
    Traceback (most recent call last):
    ...
    ridecomfort_mj.errors.ControlDesignError: (A, B) is not stabilizable: 1 unstable mode(s)...
    """
    A = np.atleast_2d(np.asarray(A, float))
    B = np.asarray(B, float)
    n = A.shape[0]
    if A.shape != (n, n):
        raise ControlDesignError(f"A must be square, got {A.shape}")
    if B.ndim == 1:
        B = B[:, None]
    if B.ndim != 2 or B.shape[0] != n:
        raise ControlDesignError(f"B must have shape ({n}, nu), got {B.shape}")
    Q = _square_psd("Q", Q, n, strict=False)
    R = _square_psd("R", R, B.shape[1], strict=True)
    if dt < 0:
        raise ControlDesignError(f"dt must be >= 0, got {dt}")
    bad = uncontrollable_unstable_modes(A, B, dt)
    if bad.size:
        raise ControlDesignError(
            f"(A, B) is not stabilizable: {bad.size} unstable mode(s) not reachable by the "
            f"chosen actuators, eigenvalues {np.array2string(bad, precision=4)}"
        )
    args: tuple[np.ndarray, ...] = (A, B, Q, R)
    if N is not None:
        N = np.asarray(N, float)
        if N.shape != B.shape:
            raise ControlDesignError(f"N must have shape {B.shape}, got {N.shape}")
        args += (N,)
    if dt:
        K, P, E = ct.dlqr(*args)
    else:
        K, P, E = ct.lqr(*args)
    return LQRDesign(np.asarray(K), np.asarray(P), np.asarray(E), Q, R, float(dt))


@dataclass(frozen=True)
class KalmanDesign:
    """Stationary Kalman filter. Continuous: ``x̂' = A x̂ + B u + L (y - C x̂)``;
    discrete (prediction form): ``x̂[k+1] = A x̂[k] + B u[k] + L (y[k] - C x̂[k])``.
    ``poles``: eigenvalues of ``A - L C``.

    Attributes
    ----------
    L : ndarray (nx, ny)
        Observer gain [units of x per unit of y].
    P : ndarray (nx, nx)
        Stationary estimation-error covariance (units of x²).
    poles : ndarray
        Eigenvalues of ``A - L C``.
    QN, RN : ndarray
        Process- and sensor-noise intensities as used (see :func:`kalman`).
    dt : float
        0 (continuous) or the sample time [s].
    """

    L: np.ndarray
    P: np.ndarray
    poles: np.ndarray
    QN: np.ndarray
    RN: np.ndarray
    dt: float


def kalman(A, G, C, QN, RN, dt: float = 0.0) -> KalmanDesign:
    """Kalman gain (``ct.lqe`` continuous, ``ct.dlqe`` discrete) with process noise
    ``G w`` (E wwᵀ = QN) and sensor noise v (E vvᵀ = RN).

    Continuous QN, RN are spectral densities (white noise); discrete ones are per-sample
    covariances. Raises :class:`ControlDesignError` for wrong shapes, QN not PSD, RN not
    PD or (A, C) not detectable.

    Parameters
    ----------
    A : array_like (nx, nx)
        State matrix.
    G : array_like (nx, nw) or (nx,)
        Process-noise input matrix.
    C : array_like (ny, nx)
        Measurement matrix.
    QN : array_like (nw, nw)
        Process-noise intensity (continuous) or covariance (discrete), PSD.
    RN : array_like (ny, ny)
        Sensor-noise intensity or covariance, PD.
    dt : float
        0 (continuous) or the sample time [s].

    Returns
    -------
    KalmanDesign
        Gain, error covariance and observer poles.

    Raises
    ------
    ControlDesignError
        As above.

    Examples
    --------
    A double integrator measured in position, unit white noise on its acceleration and on
    the sensor (the dual of the LQR example of :func:`lqr`): P = [[√2, 1], [1, √2]],
    L = [√2, 1]ᵀ and observer poles (−1 ± j)/√2:

    >>> import numpy as np
    >>> from ridecomfort_mj.control import lqg
    >>> k = lqg.kalman([[0.0, 1.0], [0.0, 0.0]], [[0.0], [1.0]], [[1.0, 0.0]], 1.0, 1.0)
    >>> bool(np.allclose(k.L, [[2**0.5], [1.0]])), bool(np.allclose(np.abs(k.poles), 1.0))
    (True, True)
    """
    A = np.atleast_2d(np.asarray(A, float))
    n = A.shape[0]
    G = np.asarray(G, float)
    C = np.atleast_2d(np.asarray(C, float))
    if G.ndim == 1:
        G = G[:, None]
    if G.shape[0] != n:
        raise ControlDesignError(f"G must have shape ({n}, nw), got {G.shape}")
    if C.shape[1] != n:
        raise ControlDesignError(f"C must have shape (ny, {n}), got {C.shape}")
    QN = _square_psd("QN", QN, G.shape[1], strict=False)
    RN = _square_psd("RN", RN, C.shape[0], strict=True)
    bad = uncontrollable_unstable_modes(A.T, C.T, dt)
    if bad.size:
        raise ControlDesignError(
            f"(A, C) is not detectable: {bad.size} unstable mode(s) invisible to the chosen "
            f"sensors, eigenvalues {np.array2string(bad, precision=4)}"
        )
    # python-control forms G QN Gᵀ and rejects round-off asymmetry: pass it symmetric
    W = G @ QN @ G.T
    W = 0.5 * (W + W.T)
    I = np.eye(n)
    if dt:
        L, P, E = ct.dlqe(A, I, C, W, RN)
    else:
        L, P, E = ct.lqe(A, I, C, W, RN)
    return KalmanDesign(np.asarray(L), np.asarray(P), np.asarray(E), QN, RN, float(dt))


@dataclass(frozen=True)
class NoiseModel:
    """Kalman covariances, as per-sample standard deviations at the model timestep.

    ``process_std`` for ``a_U_s, a_W_s, alpha_p, theta_p`` [m/s², m/s², rad/s², rad];
    assumed: seat-track accelerations of ~1 m/s² r.m.s. (the bump gives 0.8 m/s² r.m.s.
    at the rear seat track, class A 0.3 m/s²) treated as white noise, and a small
    pitch-angle noise; with measured disturbances (the default design) they stand for
    the measurement error and unmodelled response. ``force_std`` [N]: process noise
    entering through the three actuator input columns; assumed 1000 N, a
    loop-transfer-recovery tuning (Doyle & Stein 1979: fictitious noise at the plant
    input makes the LQG loop approach the full-state LQR's robustness). It is needed:
    with ``force_std = 0`` the observer-based loop diverges on the bump, where the
    backrest contacts separate (the plant leaves the linearized mode), while the
    full-state LQR does not (docs/control.md); 100 N is enough with measured
    disturbances, 1000 N leaves a margin.
    ``sensor_std`` [m] per measurement; assumed 10 µm (a displacement transducer's
    resolution). The continuous design uses the equivalent spectral densities
    QN = σ² h, RN = σ_v² h (the white noise whose h-sample average has variance σ²).

    Attributes
    ----------
    process_std : tuple of 4 float
        Per-sample standard deviation of a_U_s [m/s²], a_W_s [m/s²], alpha_p [rad/s²],
        theta_p [rad].
    force_std : float
        Process noise on each actuator input column [N].
    sensor_std : tuple of 3 float
        Measurement noise of each displacement sensor [m].

    Examples
    --------
    The discrete covariances are the squares of the standard deviations; the continuous
    densities are those times h:

    >>> from ridecomfort_mj.control.lqg import NoiseModel
    >>> QN, RN = NoiseModel().matrices(0.001, 0.001)
    >>> QN.diagonal()
    array([1.e+00, 1.e+00, 1.e+00, 1.e-04, 1.e+06, 1.e+06, 1.e+06])
    >>> NoiseModel().matrices(0.0, 0.001)[1].diagonal()
    array([1.e-13, 1.e-13, 1.e-13])
    """

    process_std: tuple[float, float, float, float] = (1.0, 1.0, 1.0, 0.01)
    force_std: float = 1000.0
    sensor_std: tuple[float, float, float] = (1e-5, 1e-5, 1e-5)

    def to_json(self) -> dict:
        """The three fields by name (units in the class docstring).

        Returns
        -------
        dict
            ``process_std`` and ``sensor_std`` as lists, ``force_std`` a float.

        Examples
        --------
        >>> from ridecomfort_mj.control.lqg import SPEC_NOISE
        >>> SPEC_NOISE.to_json()
        {'process_std': [5.0, 5.0, 5.0, 0.01], 'force_std': 100.0,
         'sensor_std': [1e-05, 1e-05, 1e-05]}
        """
        return {
            "process_std": list(self.process_std),
            "force_std": self.force_std,
            "sensor_std": list(self.sensor_std),
        }

    def matrices(self, dt: float, h: float) -> tuple[np.ndarray, np.ndarray]:
        """(QN, RN) for the noise inputs [a_U_s, a_W_s, alpha_p, theta_p, F_cH, F_cL, F_cT].

        Parameters
        ----------
        dt : float
            Design sample time [s]; 0 for a continuous design.
        h : float
            Model timestep [s] (scales the continuous densities).

        Returns
        -------
        QN : ndarray (7, 7)
            Diagonal process-noise covariance [units²] (continuous: density, times h).
        RN : ndarray (3, 3)
            Diagonal sensor-noise covariance [m²] (continuous: density, times h).

        Raises
        ------
        ControlDesignError
            Wrong lengths, negative process or force noise, or a sensor noise not > 0.
        """
        ps = np.asarray(self.process_std, float)
        ss = np.asarray(self.sensor_std, float)
        if ps.shape != (4,) or ss.shape != (3,):
            raise ControlDesignError(
                f"process_std needs 4 values and sensor_std 3, got {ps.size} and {ss.size}"
            )
        if np.any(ps < 0) or np.any(ss <= 0) or not self.force_std >= 0:
            raise ControlDesignError("process_std and force_std must be >= 0 and sensor_std > 0")
        QN = np.diag(np.concatenate([ps**2, [self.force_std**2] * 3]))
        RN = np.diag(ss**2)
        return (QN, RN) if dt else (QN * h, RN * h)


SEAT_TRACK_INPUT_NOISE = NoiseModel()
"""Noise model of the ``seat-track-input`` observer (an extension: the seat-track motion
is measured and fed as a known input, so the process noise stands for its measurement
error): 1 m/s², 1 m/s², 1 rad/s², 0.01 rad; 1000 N on the force columns; 10 µm sensors
(:class:`NoiseModel`)."""

SPEC_NOISE = NoiseModel(process_std=(5.0, 5.0, 5.0, 0.01), force_std=100.0)
"""Noise model of the spec's observer (Eq. 88-89, Section 5.5: the three collocated seat
displacement sensors only, the seat-track motion unknown).

* Disturbances a_U_s, a_W_s, alpha_p as white process noise, per-sample standard deviation
  σ = a_rms / sqrt(2 B h) = 5 m/s² (5 rad/s²): the white noise whose band-limited part
  below B has the r.m.s. a_rms. Assumed a_rms = 1 m/s² (the rear seat track sees
  0.3 m/s² r.m.s. on class A, 0.8 m/s² on the bump, more on class B/C) and B = 20 Hz
  (the passenger's modes lie in 1-20 Hz, docs/control.md), h = 1 ms:
  1/sqrt(2 · 20 · 0.001) = 5. theta_p 0.01 rad (assumed, the car's pitch is small).
* 100 N on the actuator input columns: the loop-transfer-recovery term (Doyle & Stein
  1979) that keeps the loop alive on the bump, where the backrest contacts separate;
  the issue's measured range is 30-100 N (docs/control.md gives the measured sweep).
* Sensors 10 µm (a displacement transducer's resolution, assumed)."""

OBSERVERS = ("spec", "seat-track-input")
"""Observer choices: ``spec`` (default) three displacement sensors, disturbances as noise;
``seat-track-input`` an extension that also feeds the measured seat-track motion (an
accelerometer and a rate gyro on the seat track) as a known input."""

COSTS = ("arc", "comfort")
"""LQR costs: ``arc`` the spec's Eq. 86-87 (Table 18); ``comfort`` the ARC plus the
ISO-weighted accelerations (:mod:`ridecomfort_mj.control.comfort`, beyond the spec)."""

DEFAULT_COMFORT_WEIGHTS = {"seat_z": 0.1, "seat_x": 0.1, "head_z": 0.1}
"""ρ per channel [s⁴/m²] of the default comfort design, from the measured comfort fronts
(docs/control.md, ``ridecomfort study sweep-comfort --road B``; rule: the largest ARC
reduction among the designs that raise no standard's reading and survive the bump). Per
preset the rule picks 0.1 on the legacy ``modified_least_energy_20N`` (0.2 and above
diverge on the bump there) and 0.2 on the default ``initial_settle`` (9.1 % against 0.1's
9.0 %); applied to both presets at once it picks 0.1, the value kept here."""


def default_noise(observer: str) -> NoiseModel:
    """The noise model that goes with an observer choice (:data:`OBSERVERS`).

    Parameters
    ----------
    observer : {"spec", "seat-track-input"}
        Observer choice.

    Returns
    -------
    NoiseModel
        :data:`SPEC_NOISE` or :data:`SEAT_TRACK_INPUT_NOISE`.

    Raises
    ------
    ControlDesignError
        An unknown observer.

    Examples
    --------
    >>> from ridecomfort_mj.control import lqg
    >>> lqg.default_noise("spec").process_std
    (5.0, 5.0, 5.0, 0.01)
    """
    if observer not in OBSERVERS:
        raise ControlDesignError(f"observer must be one of {OBSERVERS}, got {observer!r}")
    return SPEC_NOISE if observer == "spec" else SEAT_TRACK_INPUT_NOISE


def arc_state_weight(
    sub: PassengerSubsystem, weights: Mapping[str, float] = arc_mod.EQ84_WEIGHTS
) -> np.ndarray:
    """Q of Eq. 87 / Table 18: ``Σ_i (w_i / q0_i²) e_i e_iᵀ`` on the six ARC deflection
    states [1/m², 1/rad²].

    Parameters
    ----------
    sub : PassengerSubsystem
        The linear passenger subsystem (its ``q0`` and ARC output rows are used).
    weights : mapping of str to float
        w_i per ARC term [-] (default Eq. 84's).

    Returns
    -------
    ndarray (n, n)
        State weight Q.

    Raises
    ------
    ControlDesignError
        A static deflection q0 that is 0 or not finite.
    """
    n = sub.sys.nstates
    Q = np.zeros((n, n))
    for i, term in enumerate(ARC_TERMS):
        q0 = float(sub.q0[term])
        if q0 == 0 or not math.isfinite(q0):
            raise ControlDesignError(
                f"static deflection q0[{term!r}] = {q0}: Table 18 needs q0 != 0"
            )
        c = sub.C_arc[i]
        Q += float(weights[term]) / q0**2 * np.outer(c, c)
    return Q


@dataclass(frozen=True)
class LQGDesign:
    """LQR and Kalman designs on one passenger subsystem (both continuous or both
    discrete), with the time it took [s].

    Attributes
    ----------
    subsystem : PassengerSubsystem
        The design model.
    lqr : LQRDesign
        State feedback (comfort cost: on the passenger states plus the filter states).
    kalman : KalmanDesign
        Observer.
    noise : NoiseModel
        Noise model the observer was designed with.
    R : float
        Control weight [1/N²].
    design_time, linearize_time : float
        Wall-clock time of the design and of the linearization [s].
    observer : {"spec", "seat-track-input"}
        Observer choice.
    cost : {"arc", "comfort"}
        LQR cost.
    comfort : ComfortFilter or None
        The comfort design's weighting filters.
    """

    subsystem: PassengerSubsystem
    lqr: LQRDesign
    kalman: KalmanDesign
    noise: NoiseModel
    R: float
    design_time: float
    linearize_time: float
    observer: str = "spec"
    cost: str = "arc"
    comfort: ComfortFilter | None = None

    @property
    def dt(self) -> float:
        """Sample time of the design [s] (0: continuous)."""
        return self.subsystem.dt

    @property
    def measured_disturbance(self) -> bool:
        """Whether the observer takes the seat-track motion as a known input."""
        return self.observer == "seat-track-input"

    @property
    def K_plant(self) -> np.ndarray:
        """The gain on the 50 passenger states (the comfort design's filter states excluded)."""
        return self.lqr.K[:, : self.subsystem.sys.nstates]


def integrator_loop(h: float = 0.01, gain: float = 0.5, *, arc_output: bool = False) -> LQGDesign:
    """A one-state loop whose closed forms the examples of ``control`` check against.

    The plant is the integrator ``x⁺ = x + h u`` driven by the first actuator (F_cH) alone
    and measured directly as ``q_seat_cushion`` (with `arc_output` also seen as the first
    ARC deflection); the regulator is ``K h = gain`` on F_cH, the observer the deadbeat
    L = 1 on that measurement (``x̂ = x`` one step after the force is known). The other
    actuators, measurements and disturbances are idle.

    Parameters
    ----------
    h : float
        Sample time [s].
    gain : float
        Loop gain K h [-].
    arc_output : bool
        Also output the state as the first ARC term.

    Returns
    -------
    LQGDesign
        A discrete design at `h`: the regulator pole 1 − gain, the observer pole 0; P, the
        weights, the noise model, R and the times are placeholders (NaN, defaults, 0).

    Examples
    --------
    >>> toy = integrator_loop()
    >>> toy.dt, float(toy.lqr.K[0, 0]), float(toy.kalman.L[0, 0])
    (0.01, 50.0, 1.0)
    """
    B = np.zeros((1, len(CONTROL_INPUTS) + len(DISTURBANCE_INPUTS)))
    B[0, 0] = h
    outputs = list(ARC_TERMS + MEASUREMENTS + ACCELERATIONS)
    C = np.zeros((len(outputs), 1))
    C[outputs.index("q_seat_cushion"), 0] = 1.0
    if arc_output:
        C[0, 0] = 1.0
    sys = ct.ss(
        [[1.0]],
        B,
        C,
        np.zeros((len(outputs), B.shape[1])),
        h,
        inputs=list(CONTROL_INPUTS + DISTURBANCE_INPUTS),
        outputs=outputs,
    )
    sub = PassengerSubsystem(sys, {}, np.zeros(3), np.zeros(1), 0.0)
    K = np.array([[gain / h], [0.0], [0.0]])
    L = np.array([[1.0, 0.0, 0.0]])
    unset = np.full((1, 1), np.nan)  # chosen gains, not a Riccati solution of weights
    return LQGDesign(
        sub,
        LQRDesign(K, unset, np.array([1.0 - gain]), unset, unset, h),
        KalmanDesign(L, unset, np.array([0.0]), unset, unset, h),
        NoiseModel(),
        1.0,
        0.0,
        0.0,
    )


def design(
    pm: psg.PassengerModel,
    kind: str = "discrete",
    *,
    R: float = R_TABLE18,
    noise: NoiseModel | None = None,
    weights: Mapping[str, float] = arc_mod.EQ84_WEIGHTS,
    actuators: Sequence[str] = CONTROL_INPUTS,
    subsystem: PassengerSubsystem | None = None,
    observer: str = "spec",
    cost: str = "arc",
    comfort_weights: Mapping[str, float] | None = None,
) -> LQGDesign:
    """Linearize (unless `subsystem` is given) and design LQR (Eq. 87, Table 18) and the
    Kalman observer (Eq. 88) on the three seat-compliance measurements.

    Parameters
    ----------
    kind : {"discrete", "continuous"}
    R : float
        Control weight R_1 = R_2 = R_3 [1/N²] (Table 18: 1e-4), > 0.
    actuators : subset of ``("F_cH", "F_cL", "F_cT")``
        The actuators the controller may use (the others get zero gain rows). With a
        stable plant every choice is stabilizable; the check still runs.
    noise : NoiseModel, optional
        Default :func:`default_noise` of the observer.
    observer : {"spec", "seat-track-input"}
        ``spec`` (default, Eq. 88-89 and Section 5.5): only the three collocated seat
        displacement sensors; the disturbances are process noise (:data:`SPEC_NOISE`).
        ``seat-track-input`` (an extension): the observer also takes the seat-track
        disturbances as a known input (``x̂⁺ = ... + B_w w``), which needs an
        accelerometer and a rate gyro on the seat track; the plant must provide
        ``disturbance``.
    cost : {"arc", "comfort"}
        ``arc`` Eq. 86-87; ``comfort`` adds ``Σ ρ_c (W_c a_c)²`` with the ISO weighting
        filters' states in the design model (:mod:`ridecomfort_mj.control.comfort`);
        discrete designs only.
    comfort_weights : dict, optional
        ρ per comfort channel [s⁴/m²] (default :data:`DEFAULT_COMFORT_WEIGHTS`); only
        with ``cost="comfort"``.
    pm : PassengerModel
        The passenger model (linearized unless `subsystem` is given).
    weights : mapping of str to float
        ARC weights w_i of Eq. 84 [-].
    subsystem : PassengerSubsystem, optional
        A linearization to reuse (its ``dt`` decides discrete or continuous).

    Returns
    -------
    LQGDesign
        The LQR, the observer and the noise model they were designed with.

    Raises
    ------
    ControlDesignError
        An unknown observer or cost, ``comfort_weights`` without ``cost="comfort"``, R not
        a positive number, actuators not a non-empty subset of :data:`CONTROL_INPUTS`,
        or a failed LQR / Kalman check (:func:`lqr`, :func:`kalman`).
    """
    if observer not in OBSERVERS:
        raise ControlDesignError(f"observer must be one of {OBSERVERS}, got {observer!r}")
    if cost not in COSTS:
        raise ControlDesignError(f"cost must be one of {COSTS}, got {cost!r}")
    if comfort_weights is not None and cost != "comfort":
        raise ControlDesignError("comfort_weights needs cost='comfort'")
    noise = default_noise(observer) if noise is None else noise
    if not (isinstance(R, (int, float)) and R > 0 and math.isfinite(R)):
        raise ControlDesignError(f"R must be a positive number [1/N^2], got {R!r}")
    unknown = [a for a in actuators if a not in CONTROL_INPUTS]
    if unknown or not actuators:
        raise ControlDesignError(
            f"actuators must be a non-empty subset of {CONTROL_INPUTS}, got {list(actuators)}"
        )
    t0 = time.perf_counter()
    sub = passenger_subsystem(pm, kind) if subsystem is None else subsystem
    t1 = time.perf_counter()
    dt = sub.dt
    h = dt if dt else pm.model.opt.timestep
    Q = arc_state_weight(sub, weights)
    cols = [CONTROL_INPUTS.index(a) for a in actuators]
    Bc = sub.B_control[:, cols]
    scale = dt if dt else 1.0
    cf = None
    if cost == "comfort":
        cf = comfort_filter(
            sub, DEFAULT_COMFORT_WEIGHTS if comfort_weights is None else comfort_weights
        )
        sub_cols = type(cf)(
            cf.channels, cf.weights, cf.A, cf.B, cf.C, cf.D, cf.Ca, cf.Da[:, cols], cf.Dw
        )
        Aa, Ba, Qa, Ra, Na = augmented_problem(sub.A, Bc, Q, R * np.eye(len(cols)), sub_cols, scale)
        L = lqr(Aa, Ba, Qa, Ra, dt, Na)
    else:
        L = lqr(sub.A, Bc, Q * scale, R * scale * np.eye(len(cols)), dt)
    K = np.zeros((3, L.K.shape[1]))
    K[cols] = L.K
    L = LQRDesign(K, L.P, L.poles, L.Q, L.R, L.dt)
    QN, RN = noise.matrices(dt, h)
    G = np.hstack([sub.B_disturbance, sub.B_control])
    kf = kalman(sub.A, G, sub.C_measure, QN, RN, dt)
    t2 = time.perf_counter()
    return LQGDesign(
        sub,
        L,
        kf,
        noise,
        float(R),
        design_time=t2 - t1,
        linearize_time=t1 - t0,
        observer=observer,
        cost=cost,
        comfort=cf,
    )
