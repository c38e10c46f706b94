"""BS 6841:1987 evaluation: weighted signals and vibration dose values.

BS 6841 weights seat-surface vertical vibration with Wb (ISO 2631-1 uses Wk), horizontal
with Wd, seat-back fore-and-aft with Wc and rotation with We, and assesses severity by the
vibration dose value VDV = [∫ a_w⁴ dt]^¼ [m/s^1.75], combining axes by the fourth root of
the sum of fourth powers of k_j · VDV_j.

The spec's Eq. 77 instead forms ā(t) = [A_x² + A_y² + (1.15 A_z)²]^½ and reports
[1/T ∫ ā⁴ dt]^¼: because it divides by T this is a *quartic mean* (unit m/s², an
r.m.q. acceleration), not a VDV. Both are provided, under their own names.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from ridecomfort_mj.errors import ParameterError
from ridecomfort_mj.metrics import iso2631
from ridecomfort_mj.metrics.weighting import apply_weighting

#: Axis weightings, seated (BS 6841:1987 Table 3 / 4.1): seat surface, seat back, feet.
WEIGHTINGS_SEAT_SURFACE = {"x": "Wd", "y": "Wd", "z": "Wb", "rx": "We", "ry": "We", "rz": "We"}
WEIGHTINGS_SEAT_BACK = {"x": "Wc", "y": "Wd", "z": "Wd"}
WEIGHTINGS_FEET = {
    "x": "Wb",
    "y": "Wb",
    "z": "Wb",
}  # our reading of BS 6841 Table 3; unused by evaluate

#: Multiplying factors, BS 6841:1987 Table 3 (same values as ISO 2631-1:1997 8.2.2.2):
#: seat x, y, z 1.0; rx 0.63, ry 0.4, rz 0.2 m/rad; back x 0.8, y 0.5, z 0.4; feet 0.25/0.25/0.4.
FACTORS_SEAT_SURFACE = {"x": 1.0, "y": 1.0, "z": 1.0, "rx": 0.63, "ry": 0.4, "rz": 0.2}
FACTORS_SEAT_BACK = {"x": 0.8, "y": 0.5, "z": 0.4}
FACTORS_FEET = {"x": 0.25, "y": 0.25, "z": 0.4}

#: Gain on the vertical axis in spec Eq. 77 (not in BS 6841, whose seat factors are 1).
EQ77_Z_GAIN = 1.15

#: Estimated VDV constant, eVDV = 1.4 a_w T^¼ (BS 6841:1987 Appendix B; ISO 2631-1 6.3.3 note).
EVDV_FACTOR = 1.4


def weighted_signals(
    signals: Mapping[str, np.ndarray],
    fs: float,
    *,
    weightings: Mapping[str, str] = WEIGHTINGS_SEAT_SURFACE,
    variant: str = "bs6841",
    method: str = "fft",
    f_max: float | None = None,
) -> dict[str, np.ndarray]:
    """Frequency-weight each axis with its BS 6841 weighting.

    Parameters
    ----------
    signals : mapping axis -> ndarray
        Accelerations [m/s²] (rx, ry, rz in [rad/s²]) on a common uniform time base.
    fs : float
        Sampling rate [Hz].
    weightings : mapping axis -> weighting name
        Default the seat-surface set (x, y: Wd; z: Wb; rotations: We).
    variant : str
        ``"bs6841"`` (default) or ``"dissertation"`` (spec Eq. 76: Wb and Wd only).
    method, f_max
        As :func:`ridecomfort_mj.metrics.weighting.apply_weighting`.

    Returns
    -------
    dict axis -> ndarray
        Weighted signals [same units].

    Raises
    ------
    ParameterError
        An axis with no weighting in `weightings`.

    Examples
    --------
    A vertical 5 Hz sine of 1 m/s² comes out with the r.m.s. |Wb(5 Hz)| / √2:

    >>> import numpy as np
    >>> from ridecomfort_mj.metrics import bs6841, weighting
    >>> fs = 400.0
    >>> t = np.arange(0.0, 10.0, 1.0 / fs)
    >>> z = bs6841.weighted_signals({"z": np.sin(2 * np.pi * 5.0 * t)}, fs)["z"]
    >>> gain = abs(weighting.analog_response("Wb", [5.0], "bs6841")[0])
    >>> round(float(np.sqrt(np.mean(z[800:] ** 2))), 3), round(float(gain / np.sqrt(2)), 3)
    (0.725, 0.725)
    """
    out = {}
    for axis, x in signals.items():
        if axis not in weightings:
            raise ParameterError(
                f"no BS 6841 weighting for axis {axis!r}; available: {sorted(weightings)}"
            )
        out[axis] = apply_weighting(
            x, fs, weightings[axis], variant=variant, method=method, f_max=f_max
        )
    return out


def vdv(a_w, fs: float) -> float:
    """VDV = [∫ a_w⁴ dt]^¼ of one weighted signal (BS 6841:1987 Eq. 4; as ISO 2631-1 Eq. 5).

    Parameters
    ----------
    a_w : array_like, shape (n,)
        Weighted acceleration [m/s²].
    fs : float
        Sampling rate [Hz].

    Returns
    -------
    float
        VDV [m/s^1.75].

    Examples
    --------
    ∫ sin⁴ dt = 3T/8 over whole periods: 10 s of a unit sine give (3.75)^¼:

    >>> import numpy as np
    >>> from ridecomfort_mj.metrics import bs6841
    >>> fs = 100.0
    >>> t = np.arange(0.0, 10.0, 1.0 / fs)
    >>> a_w = np.sin(2 * np.pi * 2.5 * t)
    >>> round(bs6841.vdv(a_w, fs), 4)
    1.3916
    """
    return iso2631.vdv(a_w, fs)


def combined_vdv(
    vdv_by_axis: Mapping[str, float], factors: Mapping[str, float] = FACTORS_SEAT_SURFACE
) -> float:
    """Overall VDV = [Σ_j (k_j VDV_j)⁴]^¼ (BS 6841:1987 clause 8, fourth-power sum).

    Parameters
    ----------
    vdv_by_axis : mapping axis -> float
        VDV per axis [m/s^1.75].
    factors : mapping axis -> float
        Multiplying factors k_j [-] (default the seat surface: 1 on x, y, z).

    Returns
    -------
    float
        Overall VDV [m/s^1.75].

    Raises
    ------
    ParameterError
        An axis without a factor.

    Examples
    --------
    Two equal axes give 2^¼ = 1.1892 times one:

    >>> from ridecomfort_mj.metrics import bs6841
    >>> round(bs6841.combined_vdv({"x": 1.0, "z": 1.0}), 4)
    1.1892
    """
    unknown = set(vdv_by_axis) - set(factors)
    if unknown:
        raise ParameterError(
            f"no multiplying factor for axes {sorted(unknown)}; available: {sorted(factors)}"
        )
    return float(sum((factors[k] * v) ** 4 for k, v in vdv_by_axis.items()) ** 0.25)


def estimated_vdv(a_w_rms: float, duration: float) -> float:
    """Estimated VDV eVDV = 1.4 a_w T^¼ for a crest factor below 6 (BS 6841:1987 Appendix B).

    Parameters
    ----------
    a_w_rms : float
        Weighted r.m.s. acceleration [m/s²].
    duration : float
        Exposure duration T [s].

    Returns
    -------
    float
        eVDV [m/s^1.75].

    Examples
    --------
    0.5 m/s² for one hour: 1.4 · 0.5 · 3600^¼ = 5.42 m/s^1.75:

    >>> from ridecomfort_mj.metrics import bs6841
    >>> round(bs6841.estimated_vdv(0.5, 3600.0), 2)
    5.42
    """
    return EVDV_FACTOR * a_w_rms * duration**0.25


def quartic_mean_eq77(A_x, A_y, A_z, fs: float) -> float:
    """Spec Eq. 77: [1/T ∫ ā⁴ dt]^¼ with ā = [A_x² + A_y² + (1.15 A_z)²]^½.

    This is a quartic *mean* (it divides by the duration T = n/fs), named after what it
    computes; BS 6841's VDV does not divide by T. Pass zeros for an absent axis.

    Parameters
    ----------
    A_x, A_y, A_z : array_like, shape (n,)
        Weighted accelerations [m/s²] (the spec weights them with Eq. 76).
    fs : float
        Sampling rate [Hz].

    Returns
    -------
    float
        The quartic mean [m/s²].

    Raises
    ------
    ParameterError
        Arrays that are empty, not 1-D or of different lengths.

    Examples
    --------
    Vertical only: 1.15 times the unit sine's quartic mean (3/8)^¼, 0.8999 m/s²:

    >>> import numpy as np
    >>> from ridecomfort_mj.metrics import bs6841
    >>> fs = 100.0
    >>> t = np.arange(0.0, 10.0, 1.0 / fs)
    >>> a_w = np.sin(2 * np.pi * 2.5 * t)
    >>> round(bs6841.quartic_mean_eq77(0 * a_w, 0 * a_w, a_w, fs), 4)
    0.8999
    """
    ax, ay, az = (np.asarray(v, dtype=float) for v in (A_x, A_y, A_z))
    if not (ax.shape == ay.shape == az.shape) or ax.ndim != 1 or ax.size == 0:
        raise ParameterError("A_x, A_y, A_z must be non-empty 1-D arrays of equal length")
    a2 = ax**2 + ay**2 + (EQ77_Z_GAIN * az) ** 2
    T = ax.size / fs
    return float((np.sum(a2**2) / fs / T) ** 0.25)


def quartic_mean(a_w) -> float:
    """Root-mean-quad [1/T ∫ a⁴ dt]^¼ of one signal (the single-axis form of Eq. 77).

    Parameters
    ----------
    a_w : array_like, shape (n,)
        Weighted acceleration [m/s²].

    Returns
    -------
    float
        Root-mean-quad [m/s²].

    Examples
    --------
    A unit sine's root-mean-quad is (3/8)^¼ = 0.7825:

    >>> import numpy as np
    >>> from ridecomfort_mj.metrics import bs6841
    >>> fs = 100.0
    >>> t = np.arange(0.0, 10.0, 1.0 / fs)
    >>> a_w = np.sin(2 * np.pi * 2.5 * t)
    >>> round(bs6841.quartic_mean(a_w), 4)
    0.7825
    """
    a = np.asarray(a_w, dtype=float)
    return float(np.mean(a**4) ** 0.25)


__all__ = [
    "EQ77_Z_GAIN",
    "FACTORS_FEET",
    "FACTORS_SEAT_BACK",
    "FACTORS_SEAT_SURFACE",
    "WEIGHTINGS_FEET",
    "WEIGHTINGS_SEAT_BACK",
    "WEIGHTINGS_SEAT_SURFACE",
    "combined_vdv",
    "estimated_vdv",
    "quartic_mean",
    "quartic_mean_eq77",
    "vdv",
    "weighted_signals",
]
