"""ISO 2631-1:1997 evaluation of whole-body vibration.

All functions take frequency-*weighted* signals a_w(t) (see
:func:`ridecomfort_mj.metrics.weighting.apply_weighting`) sampled uniformly at ``fs``;
integrals over sampled signals are rectangle sums Σ x_k Δt.

Implemented
-----------
* weighted r.m.s. a_w = [1/T ∫ a_w² dt]^½                        (clause 6.1, Eq. 1)
* running r.m.s., linear and exponential, and MTVV = max a_w(t0)  (6.3.1, Eq. 2, 3, 4)
* VDV = [∫ a_w⁴ dt]^¼                                             (6.3.2, Eq. 5)
* crest factor = max|a_w| / a_w                                   (6.2.1)
* vibration total value a_v = [Σ k_j² a_wj²]^½                   (6.5, Eq. 9)
* MSDV = [∫ a_w² dt]^½ with Wf                                    (9.2.2, Eq. 11)
* comfort reactions of Annex C.2.3 (= spec Table 14), overlapping bands
* health guidance caution zone of Annex B.3.1 (Eq. B.1 and B.2)
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from ridecomfort_mj.errors import ParameterError

#: Running r.m.s. integration time τ [s]; ISO 2631-1:1997 6.3.1 ("τ = 1 s recommended").
TAU_MTVV = 1.0

#: Multiplying factors k [-] (rotational: [m/rad]) and the axis weightings.
#: Comfort, seated, seat surface: ISO 2631-1:1997 8.2.2.2 / 8.2.3 (x, y, z: k = 1;
#: rotational rx 0.63, ry 0.4, rz 0.2 m/rad).
FACTORS_COMFORT_SEAT_SURFACE = {"x": 1.0, "y": 1.0, "z": 1.0, "rx": 0.63, "ry": 0.4, "rz": 0.2}
#: Comfort, seat back: ISO 2631-1:1997 8.2.2.2 (x 0.8, y 0.5, z 0.4).
FACTORS_COMFORT_SEAT_BACK = {"x": 0.8, "y": 0.5, "z": 0.4}
#: Comfort, feet: ISO 2631-1:1997 8.2.2.2 (x 0.25, y 0.25, z 0.4).
FACTORS_COMFORT_FEET = {"x": 0.25, "y": 0.25, "z": 0.4}
#: Health, seat surface: ISO 2631-1:1997 7.2.3 (x 1.4, y 1.4, z 1.0).
FACTORS_HEALTH_SEAT = {"x": 1.4, "y": 1.4, "z": 1.0}

#: Frequency weighting per axis (ISO 2631-1:1997 Table 1 / 8.2.2.2).
WEIGHTINGS_SEAT_SURFACE = {"x": "Wd", "y": "Wd", "z": "Wk", "rx": "We", "ry": "We", "rz": "We"}
WEIGHTINGS_SEAT_BACK = {"x": "Wc", "y": "Wd", "z": "Wd"}
WEIGHTINGS_FEET = {"x": "Wd", "y": "Wd", "z": "Wk"}

#: Comfort reactions, ISO 2631-1:1997 Annex C.2.3 (= spec Table 14): (label, lower, upper)
#: in m/s² and which bounds are inclusive; the bands overlap on purpose ("the overlap reflects
#: the variation of individual reactions").
COMFORT_REACTIONS = (
    # label                      lower   upper     bounds included (lower, upper)
    ("not uncomfortable", 0.0, 0.315, (True, False)),  # a_v < 0.315
    ("a little uncomfortable", 0.315, 0.63, (True, True)),
    ("fairly uncomfortable", 0.5, 1.0, (True, True)),
    ("uncomfortable", 0.8, 1.6, (True, True)),
    ("very uncomfortable", 1.25, 2.5, (True, True)),
    ("extremely uncomfortable", 2.0, math.inf, (False, False)),  # a_v > 2
)

#: Health guidance caution zone, ISO 2631-1:1997 Annex B.3.1, Figure B.1: zone bounds of
#: the weighted r.m.s. at a daily exposure of 8 h [m/s²], as read from Figure B.1 and quoted
#: in the secondary literature (0.45 and 0.90 m/s²; not verified against the standard's
#: text here). Eq. B.1: a_w1 T1^½ = a_w2 T2^½; Eq. B.2: a_w1 T1^¼ = a_w2 T2^¼.
HGCZ_8H_LOWER = 0.45
HGCZ_8H_UPPER = 0.90
#: Caution zone in VDV [m/s^1.75], ISO 2631-1:1997 Annex B.3.2 (8.5 and 17 m/s^1.75).
HGCZ_VDV_LOWER = 8.5
HGCZ_VDV_UPPER = 17.0
#: Figure B.1 covers daily exposures from 10 min to 24 h [s].
HGCZ_T_MIN = 600.0
HGCZ_T_MAX = 86400.0
_T_8H = 8 * 3600.0

#: Thresholds that call for the additional methods, ISO 2631-1:1997 6.2.1 and 6.3.3.
CREST_FACTOR_LIMIT = 9.0
MTVV_RATIO_LIMIT = 1.5
VDV_RATIO_LIMIT = 1.75


def _as_signal(a_w) -> np.ndarray:
    a = np.asarray(a_w, dtype=float)
    if a.ndim != 1 or a.size == 0:
        raise ParameterError(f"signal must be a non-empty 1-D array, got shape {a.shape}")
    if not np.all(np.isfinite(a)):
        raise ParameterError("signal contains NaN or infinite values")
    return a


def weighted_rms(a_w) -> float:
    """Weighted r.m.s. acceleration a_w = [1/T ∫ a_w² dt]^½ (ISO 2631-1:1997 Eq. 1).

    Parameters
    ----------
    a_w : array_like, shape (n,)
        Frequency-weighted acceleration [m/s²] (rotational: [rad/s²]).

    Returns
    -------
    float
        a_w [m/s²].

    Raises
    ------
    ParameterError
        An empty, multi-dimensional or non-finite signal.

    Examples
    --------
    A sine of amplitude 1 m/s² over whole periods has an r.m.s. of 1/√2:

    >>> import numpy as np
    >>> from ridecomfort_mj.metrics import iso2631
    >>> fs = 100.0
    >>> t = np.arange(0.0, 10.0, 1.0 / fs)
    >>> a_w = np.sin(2 * np.pi * 2.5 * t)
    >>> round(iso2631.weighted_rms(a_w), 4)
    0.7071
    """
    a = _as_signal(a_w)
    return float(np.sqrt(np.mean(a * a)))


def running_rms(a_w, fs: float, *, tau: float = TAU_MTVV, mode: str = "linear"):
    """Running r.m.s. of a weighted signal (ISO 2631-1:1997 6.3.1).

    Parameters
    ----------
    a_w : array_like, shape (n,)
        Weighted acceleration [m/s²].
    fs : float
        Sampling rate [Hz].
    tau : float
        Integration time τ [s].
    mode : {"linear", "exponential"}
        ``"linear"``: a_w(t0) = [1/τ ∫_{t0−τ}^{t0} a_w² dt]^½ (Eq. 2), evaluated only where
        the window lies inside the record (t0 ≥ τ). ``"exponential"``:
        a_w(t0) = [1/τ ∫_{−∞}^{t0} a_w² e^{(t−t0)/τ} dt]^½ (Eq. 3), the signal being zero
        before the record; the recursion is exact for a sample-and-hold signal.

    Returns
    -------
    t0 : ndarray
        Times at the end of each window [s] (sample k ends at (k + 1)/fs).
    value : ndarray
        Running r.m.s. [m/s²].

    Raises
    ------
    ParameterError
        τ shorter than one sample, a record shorter than τ (linear), an unknown mode.

    Examples
    --------
    Every 1 s window of the 2.5 Hz sine holds whole periods, so the running r.m.s. is 1/√2
    throughout; the first window ends at t0 = τ = 1 s:

    >>> import numpy as np
    >>> from ridecomfort_mj.metrics import iso2631
    >>> fs = 100.0
    >>> t = np.arange(0.0, 10.0, 1.0 / fs)
    >>> a_w = np.sin(2 * np.pi * 2.5 * t)
    >>> t0, value = iso2631.running_rms(a_w, fs)
    >>> float(t0[0]), round(float(value.min()), 4), round(float(value.max()), 4)
    (1.0, 0.7071, 0.7071)
    """
    a = _as_signal(a_w)
    dt = 1.0 / fs
    sq = a * a
    if mode == "linear":
        m = round(tau * fs)
        if m < 1:
            raise ParameterError(f"tau = {tau} s is shorter than one sample at fs = {fs} Hz")
        if a.size < m:
            raise ParameterError(
                f"record of {a.size / fs:.3g} s is shorter than the running r.m.s. window "
                f"tau = {tau} s"
            )
        c = np.concatenate([[0.0], np.cumsum(sq)])
        ms = (c[m:] - c[:-m]) / m
        t0 = (np.arange(m, a.size + 1)) * dt
        return t0, np.sqrt(np.maximum(ms, 0.0))
    if mode == "exponential":
        from scipy.signal import lfilter

        decay = math.exp(-dt / tau)
        # y_k = decay y_{k-1} + (1 - decay) x_k : exact integral of a held x over one step.
        ms = lfilter([1.0 - decay], [1.0, -decay], sq)
        t0 = (np.arange(1, a.size + 1)) * dt
        return t0, np.sqrt(np.maximum(ms, 0.0))
    raise ParameterError(
        f"unknown running r.m.s. mode {mode!r}; available: ['linear', 'exponential']"
    )


def mtvv(a_w, fs: float, *, tau: float = TAU_MTVV, mode: str = "linear") -> float:
    """Maximum transient vibration value MTVV = max a_w(t0) (ISO 2631-1:1997 Eq. 4).

    Parameters
    ----------
    a_w : array_like, shape (n,)
        Weighted acceleration [m/s²].
    fs : float
        Sampling rate [Hz].
    tau, mode
        As :func:`running_rms` (τ = 1 s, linear, by default).

    Returns
    -------
    float
        MTVV [m/s²].

    Examples
    --------
    >>> import numpy as np
    >>> from ridecomfort_mj.metrics import iso2631
    >>> fs = 100.0
    >>> t = np.arange(0.0, 10.0, 1.0 / fs)
    >>> a_w = np.sin(2 * np.pi * 2.5 * t)
    >>> round(iso2631.mtvv(a_w, fs), 4)
    0.7071
    """
    return float(np.max(running_rms(a_w, fs, tau=tau, mode=mode)[1]))


def vdv(a_w, fs: float) -> float:
    """Vibration dose value VDV = [∫_0^T a_w⁴ dt]^¼ (ISO 2631-1:1997 Eq. 5).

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
    For a unit sine over whole periods ∫ sin⁴ dt = 3T/8, so 10 s give (3.75)^¼ = 1.3916:

    >>> import numpy as np
    >>> from ridecomfort_mj.metrics import iso2631
    >>> fs = 100.0
    >>> t = np.arange(0.0, 10.0, 1.0 / fs)
    >>> a_w = np.sin(2 * np.pi * 2.5 * t)
    >>> round(iso2631.vdv(a_w, fs), 4)
    1.3916
    """
    a = _as_signal(a_w)
    return float(np.sum(a**4) / fs) ** 0.25


def crest_factor(a_w) -> float:
    """Crest factor max|a_w| / a_w,rms (ISO 2631-1:1997 6.2.1).

    Parameters
    ----------
    a_w : array_like, shape (n,)
        Weighted acceleration [m/s²].

    Returns
    -------
    float
        Crest factor [-]; 0 for a zero signal.

    Examples
    --------
    A sine's crest factor is √2 (its samples hit the peak here):

    >>> import numpy as np
    >>> from ridecomfort_mj.metrics import iso2631
    >>> fs = 100.0
    >>> t = np.arange(0.0, 10.0, 1.0 / fs)
    >>> a_w = np.sin(2 * np.pi * 2.5 * t)
    >>> round(iso2631.crest_factor(a_w), 4)
    1.4142
    """
    a = _as_signal(a_w)
    r = weighted_rms(a)
    return float(np.max(np.abs(a)) / r) if r > 0 else 0.0


def msdv(a_w_f, fs: float) -> float:
    """Motion sickness dose value MSDV = [∫ a_w² dt]^½ (ISO 2631-1:1997 Eq. 11).

    Parameters
    ----------
    a_w_f : array_like, shape (n,)
        Acceleration weighted with Wf [m/s²].
    fs : float
        Sampling rate [Hz].

    Returns
    -------
    float
        MSDV [m/s^1.5].

    Examples
    --------
    ∫ sin² dt = T/2, so 10 s of a unit sine give √5 = 2.2361:

    >>> import numpy as np
    >>> from ridecomfort_mj.metrics import iso2631
    >>> fs = 100.0
    >>> t = np.arange(0.0, 10.0, 1.0 / fs)
    >>> a_w = np.sin(2 * np.pi * 2.5 * t)
    >>> round(iso2631.msdv(a_w, fs), 4)
    2.2361
    """
    a = _as_signal(a_w_f)
    return float(math.sqrt(np.sum(a * a) / fs))


def vibration_total_value(values: Mapping[str, float], factors: Mapping[str, float]) -> float:
    """Vibration total value a_v = [Σ_j (k_j a_wj)²]^½ (ISO 2631-1:1997 Eq. 9).

    Parameters
    ----------
    values : mapping
        Weighted r.m.s. per axis, e.g. ``{"x": 0.2, "z": 0.5}`` [m/s²; rad/s² for rx, ry, rz].
    factors : mapping
        Multiplying factors k per axis, e.g. :data:`FACTORS_HEALTH_SEAT`. Axes present in
        ``values`` but not in ``factors`` raise ParameterError; absent axes count as zero.

    Returns
    -------
    float
        a_v [m/s²].

    Examples
    --------
    Comfort at the seat surface (k = 1 on x, y, z): 0.3 and 0.4 m/s² add to 0.5 m/s²; for
    health x counts 1.4 times: [(1.4 · 0.3)² + 0.4²]^½ = 0.58 m/s²:

    >>> from ridecomfort_mj.metrics import iso2631
    >>> iso2631.vibration_total_value({"x": 0.3, "z": 0.4}, iso2631.FACTORS_COMFORT_SEAT_SURFACE)
    0.5
    >>> round(iso2631.vibration_total_value({"x": 0.3, "z": 0.4}, iso2631.FACTORS_HEALTH_SEAT), 4)
    0.58
    """
    unknown = set(values) - set(factors)
    if unknown:
        raise ParameterError(
            f"no multiplying factor for axes {sorted(unknown)}; available: {sorted(factors)}"
        )
    return float(math.sqrt(sum((factors[k] * v) ** 2 for k, v in values.items())))


def comfort_reactions(a_v: float) -> list[str]:
    """Likely comfort reactions to a vibration total value (ISO 2631-1:1997 Annex C.2.3).

    The standard's bands overlap; every band containing ``a_v`` (bounds inclusive) is
    returned, from the mildest.

    Parameters
    ----------
    a_v : float
        Vibration total value [m/s²], finite and >= 0.

    Returns
    -------
    list of str
        The reactions of :data:`COMFORT_REACTIONS` whose band holds `a_v`.

    Examples
    --------
    >>> from ridecomfort_mj.metrics import iso2631
    >>> iso2631.comfort_reactions(0.55)
    ['a little uncomfortable', 'fairly uncomfortable']
    >>> iso2631.comfort_reactions(0.2)
    ['not uncomfortable']
    """
    if not (a_v >= 0 and math.isfinite(a_v)):
        raise ParameterError(f"a_v must be finite and non-negative, got {a_v!r}")
    out = []
    for label, lo, hi, (lo_in, hi_in) in COMFORT_REACTIONS:
        above = a_v >= lo if lo_in else a_v > lo
        below = a_v <= hi if hi_in else a_v < hi
        if above and below:
            out.append(label)
    return out


def health_guidance_zone(a_w: float, exposure_duration: float, *, equation: str = "B.1") -> dict:
    """Locate a weighted r.m.s. in the health guidance caution zone (Annex B.3.1).

    Parameters
    ----------
    a_w : float
        Weighted r.m.s. acceleration of the dominant axis (with the health factors) [m/s²].
    exposure_duration : float
        Daily exposure duration T [s], 600 s ≤ T ≤ 86400 s (Figure B.1's range).
    equation : {"B.1", "B.2"}
        Time dependence a_w T^½ = const (B.1) or a_w T^¼ = const (B.2).

    Returns
    -------
    dict
        ``lower``, ``upper`` zone bounds [m/s²] at T, and ``zone``: ``"below"`` (health
        effects not clearly documented), ``"caution"`` or ``"above"`` (health risks likely).

    Raises
    ------
    ParameterError
        T outside 10 min to 24 h, or an unknown equation.

    Examples
    --------
    At 4 h the 8 h bounds 0.45 and 0.90 m/s² scale by √2 (Eq. B.1):

    >>> from ridecomfort_mj.metrics import iso2631
    >>> z = iso2631.health_guidance_zone(0.7, 4 * 3600.0)
    >>> round(z["lower"], 3), round(z["upper"], 3), z["zone"]
    (0.636, 1.273, 'caution')
    """
    if not (HGCZ_T_MIN <= exposure_duration <= HGCZ_T_MAX):
        raise ParameterError(
            f"exposure duration {exposure_duration:g} s is outside the caution zone's range "
            f"{HGCZ_T_MIN:g}-{HGCZ_T_MAX:g} s (ISO 2631-1 Figure B.1: 10 min to 24 h)"
        )
    p = {"B.1": 0.5, "B.2": 0.25}.get(equation)
    if p is None:
        raise ParameterError(f"unknown equation {equation!r}; available: ['B.1', 'B.2']")
    scale = (_T_8H / exposure_duration) ** p
    lower, upper = HGCZ_8H_LOWER * scale, HGCZ_8H_UPPER * scale
    zone = "below" if a_w < lower else ("caution" if a_w <= upper else "above")
    return {
        "lower": lower,
        "upper": upper,
        "zone": zone,
        "equation": equation,
        "exposure_duration_s": exposure_duration,
    }


def vdv_guidance_zone(vdv_value: float) -> str:
    """Where a VDV lies against the caution zone of ISO 2631-1:1997 Annex B.3.2.

    Parameters
    ----------
    vdv_value : float
        Daily vibration dose value [m/s^1.75].

    Returns
    -------
    str
        ``"below"`` 8.5, ``"caution"`` from 8.5 to 17, ``"above"`` 17 m/s^1.75.

    Examples
    --------
    >>> from ridecomfort_mj.metrics import iso2631
    >>> iso2631.vdv_guidance_zone(5.0), iso2631.vdv_guidance_zone(10.0)
    ('below', 'caution')
    """
    if vdv_value < HGCZ_VDV_LOWER:
        return "below"
    return "caution" if vdv_value <= HGCZ_VDV_UPPER else "above"


def additional_method_flags(a_w, fs: float) -> dict:
    """Whether the basic r.m.s. method may underestimate (ISO 2631-1:1997 6.2.1, 6.3.3).

    Parameters
    ----------
    a_w : array_like, shape (n,)
        Weighted acceleration [m/s²].
    fs : float
        Sampling rate [Hz].

    Returns
    -------
    dict
        ``crest_factor`` [-] and ``crest_factor_exceeds_9``; ``mtvv_ratio`` = MTVV / a_w [-]
        and ``mtvv_ratio_exceeds_1_5``; ``vdv_ratio`` = VDV / (a_w T^¼) [-] and
        ``vdv_ratio_exceeds_1_75``. MTVV is NaN for a record shorter than τ = 1 s.

    Examples
    --------
    A steady sine needs no additional method; its VDV ratio is (3/8)^¼ √2 = 1.1067:

    >>> import numpy as np
    >>> from ridecomfort_mj.metrics import iso2631
    >>> fs = 100.0
    >>> t = np.arange(0.0, 10.0, 1.0 / fs)
    >>> a_w = np.sin(2 * np.pi * 2.5 * t)
    >>> flags = iso2631.additional_method_flags(a_w, fs)
    >>> round(flags["vdv_ratio"], 4), flags["vdv_ratio_exceeds_1_75"]
    (1.1067, False)
    """
    a = _as_signal(a_w)
    r = weighted_rms(a)
    T = a.size / fs
    cf = crest_factor(a)
    m = mtvv(a, fs) if T >= TAU_MTVV else float("nan")
    v = vdv(a, fs)
    mr = m / r if r > 0 else 0.0
    vr = v / (r * T**0.25) if r > 0 else 0.0
    return {
        "crest_factor": cf,
        "crest_factor_exceeds_9": bool(cf > CREST_FACTOR_LIMIT),
        "mtvv_ratio": mr,
        "mtvv_ratio_exceeds_1_5": bool(mr > MTVV_RATIO_LIMIT),
        "vdv_ratio": vr,
        "vdv_ratio_exceeds_1_75": bool(vr > VDV_RATIO_LIMIT),
    }
