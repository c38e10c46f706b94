"""Comfort-aware LQR cost (beyond the spec): the ISO 2631-1 weighting filters in the design model.

The ARC cost of Eq. 86-87 weighs spine deflections only; a controller that minimizes it
may move the seat surface more (measured: ISO a_w,z rises, docs/control.md). Here the
frequency-weighted seat-surface (and head) accelerations are added to the cost:

    J = Σ_k h [ xᵀ Q_ARC x + uᵀ R u + Σ_c ρ_c z_c² ],   z_c = W_c(a_c),

where ``a_c = C_c x + D_c u`` is an acceleration output of the linear passenger subsystem
and ``W_c`` its ISO 2631-1 weighting (Wk vertical, Wd fore-aft; ISO 2631-1:1997 Annex A,
the parameters of :mod:`ridecomfort_mj.metrics.weighting`). The weighting filter's states
are appended to the plant's (zero-order-hold discretization at the design step), so the
LQR gain acts on [x; x_f] and the term ``ρ z²`` becomes a state, cross and input weight
(``Q_f = ρ C_zᵀ C_z``, ``N = ρ C_zᵀ D_z``, ``R_f = ρ D_zᵀ D_z``). ρ_c has the unit
s⁴/m² (1/(m/s²)²), so ``ρ ∫ z² dt`` is in seconds like the ARC.

The controller runs the same filters on its own acceleration estimate ``C_c x̂ + D_c u``
(the spec's sensors measure no acceleration), see
:func:`ridecomfort_mj.control.compensator`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import control as ct
import numpy as np
import scipy.linalg as sla

from ridecomfort_mj.control.plant import PassengerSubsystem
from ridecomfort_mj.errors import ControlDesignError
from ridecomfort_mj.metrics import weighting as wt

COMFORT_CHANNELS: dict[str, tuple[str, str]] = {
    "seat_z": ("acc_cushion_z", "Wk"),
    "seat_x": ("acc_cushion_x", "Wd"),
    "head_z": ("acc_head_z", "Wk"),
}
"""Comfort channel → (acceleration output of the subsystem, ISO 2631-1 weighting). Seat
surface z and x use the seat-surface weightings of ISO 2631-1:1997 Table 1 (Wk, Wd); the
head's vertical acceleration is weighted with Wk as well (the issue's "head's weighted
vertical r.m.s."; ISO 2631-1 gives no head weighting, Wk is our choice)."""


def weighting_system(name: str, variant: str = "iso") -> ct.StateSpace:
    """The continuous weighting W(s) (:meth:`Weighting.analog_sections`) as one state space
    (input acceleration [m/s²], output weighted acceleration [m/s²]).

    Parameters
    ----------
    name : str
        Weighting name (``"Wk"``, ``"Wd"``, ...).
    variant : str
        Parameter set of :mod:`ridecomfort_mj.metrics.weighting`.

    Returns
    -------
    control.StateSpace
        Continuous, balanced; two states per analog section.

    Raises
    ------
    ParameterError
        An unknown weighting or variant.

    Examples
    --------
    Wk (four second-order sections) meets ISO 2631-1:1997 Table 3: 0.482 at 1 Hz and 1.039
    at 5 Hz:

    >>> import numpy as np
    >>> from ridecomfort_mj.control.comfort import weighting_system
    >>> wk = weighting_system("Wk")
    >>> wk.nstates
    8
    >>> [round(float(abs(wk(2j * np.pi * f))), 3) for f in (1.0, 5.0)]
    [0.482, 1.039]
    """
    w = wt.get_weighting(name, variant)
    sys = None
    for b, a in w.analog_sections():  # a cascade of second-order sections ...
        sec = ct.ss(ct.tf(b, a))
        sys = sec if sys is None else ct.series(sys, sec)
    assert sys is not None  # every weighting has its high-pass section (analog_sections)
    # ... balanced by a diagonal similarity (the raw cascade spans 1e0..1e5 per entry)
    _, (scale, _) = sla.matrix_balance(sys.A, permute=False, separate=True)
    T = np.diag(scale)
    Ti = np.diag(1.0 / scale)
    return ct.ss(Ti @ sys.A @ T, Ti @ sys.B, sys.C @ T, sys.D)


@dataclass(frozen=True)
class ComfortFilter:
    """The weighting filters of the comfort cost, discretized at the design step.

    Attributes
    ----------
    channels : tuple of str
        Keys of :data:`COMFORT_CHANNELS` with a weight > 0.
    weights : dict
        ρ_c [s⁴/m²] per channel.
    A, B, C, D : arrays
        Block-diagonal discrete filter ``x_f⁺ = A x_f + B a``, ``z = C x_f + D a``
        (one input and one output per channel).
    Ca, Da, Dw : arrays
        Acceleration outputs of the plant: ``a = Ca x + Da u + Dw w`` [m/s²].
    """

    channels: tuple[str, ...]
    weights: dict
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    Ca: np.ndarray
    Da: np.ndarray
    Dw: np.ndarray

    @property
    def nstates(self) -> int:
        """Number of filter states."""
        return self.A.shape[0]


def comfort_filter(sub: PassengerSubsystem, weights: Mapping[str, float]) -> ComfortFilter:
    """The filters for `weights` (channel → ρ [s⁴/m²], channels of :data:`COMFORT_CHANNELS`).

    Parameters
    ----------
    sub : PassengerSubsystem
        A discrete subsystem (its acceleration outputs are read).
    weights : mapping of str to float
        ρ_c per channel [s⁴/m²], >= 0; channels with 0 are left out.

    Returns
    -------
    ComfortFilter
        The zero-order-hold filters at the subsystem's dt.

    Raises
    ------
    ControlDesignError
        Unknown channel, negative or non-finite weight, no positive weight, or a
        continuous subsystem (the comfort design is discrete).

    Examples
    --------
    A one-state stand-in for the passenger subsystem (h = 1 ms) whose ``acc_cushion_z``
    output is the first force divided by 100 kg:

    >>> import control as ct
    >>> import numpy as np
    >>> from ridecomfort_mj.control import comfort, plant
    >>> h = 0.001
    >>> D = np.zeros((12, 7))
    >>> D[10, 0] = 0.01  # acc_cushion_z [m/s^2] per N of F_cH
    >>> sys = ct.ss([[0.5]], np.zeros((1, 7)), np.zeros((12, 1)), D, h,
    ...             inputs=list(plant.CONTROL_INPUTS + plant.DISTURBANCE_INPUTS),
    ...             outputs=list(plant.ARC_TERMS + plant.MEASUREMENTS + plant.ACCELERATIONS))
    >>> sub = plant.PassengerSubsystem(sys, {}, np.zeros(3), np.zeros(1), 0.0)

    The discrete Wk keeps the band-limiting high pass (no DC gain) and 1.039 at 5 Hz
    (ISO 2631-1 Table 3; the zero-order hold at 1 ms changes it by < 0.001):

    >>> cf = comfort.comfort_filter(sub, {"seat_z": 0.1, "head_z": 0.0})
    >>> cf.channels, cf.nstates
    (('seat_z',), 8)
    >>> def gain(z):
    ...     return float(abs((cf.C @ np.linalg.solve(z * np.eye(8) - cf.A, cf.B) + cf.D)[0, 0]))
    >>> round(gain(1.0), 9), round(gain(np.exp(2j * np.pi * 5.0 * h)), 3)
    (0.0, 1.039)
    >>> float(cf.Da[0, 0])
    0.01
    >>> comfort.comfort_filter(sub, {"seat_y": 1.0})
    Traceback (most recent call last):
    ...
    ridecomfort_mj.errors.ControlDesignError: unknown comfort channel(s) ['seat_y']; ...
    """
    unknown = [c for c in weights if c not in COMFORT_CHANNELS]
    if unknown:
        raise ControlDesignError(
            f"unknown comfort channel(s) {unknown}; allowed: {list(COMFORT_CHANNELS)}"
        )
    for c, v in weights.items():
        if not (math.isfinite(v) and v >= 0):
            raise ControlDesignError(
                f"comfort weight {c} must be a finite number >= 0 s^4/m^2, got {v!r}"
            )
    chans = tuple(c for c in COMFORT_CHANNELS if weights.get(c, 0.0) > 0)
    if not chans:
        raise ControlDesignError(
            "the comfort design needs at least one comfort weight > 0 "
            f"(channels {list(COMFORT_CHANNELS)})"
        )
    if not sub.dt:
        raise ControlDesignError(
            "the comfort design is made on the discrete subsystem (kind='discrete')"
        )
    blocks = [ct.c2d(weighting_system(COMFORT_CHANNELS[c][1]), sub.dt, method="zoh") for c in chans]
    nf = sum(b.nstates for b in blocks)
    A = np.zeros((nf, nf))
    B = np.zeros((nf, len(chans)))
    C = np.zeros((len(chans), nf))
    D = np.zeros((len(chans), len(chans)))
    i = 0
    for k, b in enumerate(blocks):
        j = i + b.nstates
        A[i:j, i:j] = b.A
        B[i:j, k] = b.B[:, 0]
        C[k, i:j] = b.C[0]
        D[k, k] = b.D[0, 0]
        i = j
    Ca, Da, Dw = sub.acceleration([COMFORT_CHANNELS[c][0] for c in chans])
    return ComfortFilter(chans, {c: float(weights[c]) for c in chans}, A, B, C, D, Ca, Da, Dw)


def augmented_problem(A, Bu, Q, R, cf: ComfortFilter, scale: float):
    """Augmented LQR problem on [x; x_f]: (A_aug, B_aug, Q_aug, R_aug, N_aug), the weights
    times `scale` (h for discrete designs, as :func:`ridecomfort_mj.control.design`).

    ``z = C x_f + D (Ca x + Da u) = Cz [x; x_f] + Dz u``; cost ``Σ_c ρ_c z_c²``.

    Parameters
    ----------
    A : ndarray (n, n)
        Plant state matrix (discrete).
    Bu : ndarray (n, m)
        Columns of the actuators used.
    Q : ndarray (n, n)
        ARC state weight [1/m², 1/rad²].
    R : ndarray (m, m)
        Control weight [1/N²].
    cf : ComfortFilter
        The filters (its ``Da`` restricted to the same actuators as `Bu`).
    scale : float
        Factor on all weights [s] (h for discrete designs).

    Returns
    -------
    tuple of ndarray
        ``(A_aug, B_aug, Q_aug, R_aug, N_aug)`` on [x; x_f]; Q_aug, R_aug symmetrized.

    Examples
    --------
    A one-state stand-in for the passenger subsystem (h = 1 ms) whose ``acc_cushion_z``
    output is the first force divided by 100 kg:

    >>> import control as ct
    >>> import numpy as np
    >>> from ridecomfort_mj.control import comfort, plant
    >>> h = 0.001
    >>> D = np.zeros((12, 7))
    >>> D[10, 0] = 0.01  # acc_cushion_z [m/s^2] per N of F_cH
    >>> sys = ct.ss([[0.5]], np.zeros((1, 7)), np.zeros((12, 1)), D, h,
    ...             inputs=list(plant.CONTROL_INPUTS + plant.DISTURBANCE_INPUTS),
    ...             outputs=list(plant.ARC_TERMS + plant.MEASUREMENTS + plant.ACCELERATIONS))
    >>> sub = plant.PassengerSubsystem(sys, {}, np.zeros(3), np.zeros(1), 0.0)

    The filter's direct feed-through adds ``ρ (D Da)²`` to each R entry it touches: here
    ρ = 0.1 s⁴/m², D Da = W(∞) · 0.01 = 0 (Wk rolls off), so R is unchanged:

    >>> cf = comfort.comfort_filter(sub, {"seat_z": 0.1})
    >>> Aa, Ba, Qa, Ra, Na = comfort.augmented_problem(
    ...     sub.A, sub.B_control, np.eye(1), 1e-4 * np.eye(3), cf, h)
    >>> Aa.shape, Ba.shape, Na.shape
    ((9, 9), (9, 3), (9, 3))
    >>> bool(np.allclose(Ra, 1e-4 * h * np.eye(3) + 0.1 * h * np.outer(cf.D @ cf.Da, cf.D @ cf.Da)))
    True
    """
    n, nf = A.shape[0], cf.nstates
    Aa = np.block([[A, np.zeros((n, nf))], [cf.B @ cf.Ca, cf.A]])
    Ba = np.vstack([Bu, cf.B @ cf.Da])
    Cz = np.hstack([cf.D @ cf.Ca, cf.C])
    Dz = cf.D @ cf.Da
    rho = np.diag([cf.weights[c] for c in cf.channels])
    Qa = np.zeros((n + nf, n + nf))
    Qa[:n, :n] = Q
    Qa = (Qa + Cz.T @ rho @ Cz) * scale
    Ra = (R + Dz.T @ rho @ Dz) * scale
    Na = (Cz.T @ rho @ Dz) * scale
    return Aa, Ba, 0.5 * (Qa + Qa.T), 0.5 * (Ra + Ra.T), Na
