"""ISO 2631-5:2018: the spinal dose of vibration containing multiple shocks.

Edition: ISO 2631-5:2018 (second edition, corrected version 2022-01), Clause 5 (the
seat-to-spine response and its dose) and the informative Annex C (the daily compressive
stress and the risk factor R). The first edition (2004) is withdrawn; its names S_ed and
its horizontal (x, y) model are not this edition's.

The chain, seat-pad vertical acceleration a_z(t) [m/s²] in, a risk factor out:

1. Spinal response (Clause 5.2, Formulae 1 and 2):
   ``A_z(t) = F⁻¹[H(ω) F[a_z(t)]]`` with the seat-to-spine transfer function of one
   complex zero and six complex poles, ``H(s) = (1 + 2ζ₀ s/ω₀ + (s/ω₀)²) /
   Π_k (1 + 2ζ_k s/ω_k + (s/ω_k)²)``, ω in rad/s: zero (ω₀, ζ₀) = (34, 0.35); poles
   (31, 0.21), (230, 0.88), (260, 0.80), (320, 0.40), (380, 0.75), (420, 0.65). H(0) = 1.
2. Response peaks (Clause 5.3): the maximum of A_z between two consecutive zero
   crossings, positive peaks only.
3. Acceleration dose (Formula 3): ``D_z = 1.07 (Σ_i A_z,i⁶)^(1/6)`` [m/s²].
4. Daily dose (Formula 4): ``D_zd = D_z (t_d / t_m)^(1/6)``, t_d the daily exposure, t_m
   the measured duration.
5. Daily compressive stress (Annex C, Formula C.1): ``S_d = m_z D_zd`` [MPa], m_z = 0.029
   MPa/(m/s²) for the 82 kg male and 0.025 for the 64 kg female of Annex C (Formula C.2).
   This module calls it ``S_ed`` in its output (the daily equivalent static compression
   dose, the name the engineer knows from the 2004 edition) and states that the 2018
   text writes S_d.
6. Risk factor (Formulae C.3, C.4): ``R = [Σ_{i=0}^{n-1} (S_d N^(1/6) /
   (S_u,i − S_stat))⁶]^(1/6)`` with N exposure days per year, n years of exposure from age
   b, the ultimate strength ``S_u,i = 6.75 − S_age (b + i)`` [MPa] (S_age = 0.052 male,
   0.039 female, MPa/year) and the static stress ``S_stat = m_z · 9.81`` [MPa].
7. Probability of a lumbar injury (Formula C.5, Table C.1): ``P = 1 − exp(−(R/α)^β)``,
   (α, β) = (1.613, 2.799) male, (0.959, 3.709) female; Table C.2 puts R at 10 / 50 / 90 %
   risk at 0.72 / 1.42 / 2.17 (male) and 0.52 / 0.87 / 1.20 (female).

Sources: the 2018 text itself is not public. Every coefficient above was read from the
public implementation phonometry (J. M. Requena Plens,
``src/phonometry/vibration/human/multiple_shock.py`` and its test data
``tests/reference_data/vibration.py``, 2026), which transcribes them from the standard;
this module is our own code. The Annex C worked example (five response peaks of 40 m/s²,
82 kg male, b = 20, n = 20, N = 120: D_zd = 55.97 m/s², S_d = 1.62 MPa, R = 1.22, P = 0.37;
NOTE 5 for the 64 kg female: S_d = 1.40 MPa, R = 0.97) is in ``tests/test_iso2631_5.py``.

Where this module differs from the standard, or chooses
-------------------------------------------------------
* **Index of the year in Formula C.3**: i runs 0 … n−1 (age b in the first year). This
  reproduces the male worked example (R = 1.2200; i = 1 … n gives 1.2333, which rounds to
  1.23, not the printed 1.22). The female NOTE 5 then gives 0.9621 against the printed
  0.97 (i = 1 … n would give 0.9693): the standard's two printed values are not consistent
  with one index; we follow the male example, as phonometry does.
* **Horizontal axes**: the 2018 edition is vertical only (its model neglects the x and y
  contributions to spinal compression, as phonometry's reading of Clause 4 a) says; we
  have not the clause text). x and y records are therefore not used by this method; the
  ISO 2631-1 VDV and the A(8) of :mod:`~ridecomfort_mj.metrics.daily_exposure` rate them.
* **Conditioning**: H(0) = 1, so a constant offset (gravity in a DC-coupled sensor) would
  pass into A_z and bias every peak: the record's mean is removed first.
* **The transfer function is applied by FFT** over the whole record (Formula 2 as written;
  the record is treated as one period, so a record that does not start and end at rest
  wraps its end onto its start for the first few tens of ms of response). Annex D's
  256 Hz IIR realisation is used only as a check of the coefficients (the test compares
  the magnitudes).
* **Annexes A and E** (the model without loss of contact and its finite-element forces)
  are not implemented: they need a model the standard distributes separately.
* **Defaults of the exposure history** (b = 20 years, n = 20 years, N = 120 days a year)
  are the Annex C worked example's (assumed: the standard gives no default; they make the
  default output the standard's own example scenario). Pass the operator's own.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from ridecomfort_mj.errors import ParameterError
from ridecomfort_mj.settings import setting

EDITION = "ISO 2631-5:2018"

#: Formula 1: the complex zero (ω₀ [rad/s], ζ₀) and the six complex poles (ω_k, ζ_k).
TRANSFER_ZERO = (34.0, 0.35)
TRANSFER_POLES = (
    (31.0, 0.21),
    (230.0, 0.88),
    (260.0, 0.80),
    (320.0, 0.40),
    (380.0, 0.75),
    (420.0, 0.65),
)
#: Formula 3: the factor 1.07 and the exponent 6 of the dose.
DOSE_FACTOR = 1.07
DOSE_EXPONENT = 6.0
#: Annex C: acceleration of gravity in S_stat [m/s²] (the standard writes 9.81).
GRAVITY = 9.81
#: Annex C, Formula C.2: m_z [MPa per m/s²]; Formula C.4: intercept [MPa] and S_age
#: [MPa/year]; Table C.1: Weibull (α, β); Table C.2: R at 10, 50, 90 % risk.
SEXES = ("male", "female")
M_Z = {"male": 0.029, "female": 0.025}
ULTIMATE_STRENGTH_INTERCEPT = 6.75
STRENGTH_AGE_SLOPE = {"male": 0.052, "female": 0.039}
WEIBULL = {"male": (1.613, 2.799), "female": (0.959, 3.709)}
RISK_LEVELS = {"male": (0.72, 1.42, 2.17), "female": (0.52, 0.87, 1.20)}
#: Default exposure history: the Annex C worked example (module docstring, assumed).
DEFAULT_START_AGE = 20.0
DEFAULT_YEARS = 20
DEFAULT_DAYS_PER_YEAR = 120.0
#: Highest pole frequency 420 rad/s = 66.8 Hz; below 2 x 80 Hz sampling the response
#: loses the top of the band the standard's tolerance covers (Annex D samples at 256 Hz).
MIN_SAMPLING_RATE = 160.0


def transfer_function(f) -> np.ndarray:
    """The seat-to-spine transfer function H at frequencies `f` (Formula 1).

    Parameters
    ----------
    f : array_like
        Frequencies [Hz].

    Returns
    -------
    ndarray of complex
        H [-], shape of `f`.

    Examples
    --------
    H(0) = 1 (a static load passes unchanged); the resonance of the pole at 31 rad/s
    (4.9 Hz, ζ = 0.21) lifts |H| to about 1.54 at 5 Hz:

    >>> import numpy as np
    >>> from ridecomfort_mj.metrics import iso2631_5
    >>> np.abs(iso2631_5.transfer_function([0.0, 5.0])).round(2)
    array([1.  , 1.54])
    """
    s = 2j * np.pi * np.asarray(f, dtype=float)
    w0, z0 = TRANSFER_ZERO
    h = 1.0 + 2.0 * z0 * s / w0 + (s / w0) ** 2
    for wk, zk in TRANSFER_POLES:
        h = h / (1.0 + 2.0 * zk * s / wk + (s / wk) ** 2)
    return h


def spinal_response(a_z, fs: float) -> np.ndarray:
    """The vertical spinal response A_z(t) of a seat-pad record (Formula 2).

    The mean is removed first (module docstring, "Conditioning"); H is applied by FFT.

    Parameters
    ----------
    a_z : array_like, shape (n,)
        Seat-pad vertical acceleration [m/s²].
    fs : float
        Sampling rate [Hz].

    Returns
    -------
    ndarray, shape (n,)
        A_z(t) [m/s²].

    Raises
    ------
    ParameterError
        A record that is not 1-D with at least 2 samples, or a bad sampling rate.

    Examples
    --------
    A 2 Hz sine of whole periods comes out scaled by |H(2 Hz)|:

    >>> import numpy as np
    >>> from ridecomfort_mj.metrics import iso2631_5
    >>> fs = 256.0
    >>> t = np.arange(int(10 * fs)) / fs
    >>> response = iso2631_5.spinal_response(np.sin(2 * np.pi * 2.0 * t), fs)
    >>> round(float(response.max()), 3), round(float(abs(iso2631_5.transfer_function(2.0))), 3)
    (1.056, 1.056)
    """
    a = np.asarray(a_z, dtype=float)
    if a.ndim != 1 or a.size < 2:
        raise ParameterError("ISO 2631-5: the seat acceleration must be 1-D, at least 2 samples")
    if not (math.isfinite(fs) and fs > 0):
        raise ParameterError(f"ISO 2631-5: sampling rate must be positive, got {fs!r} Hz")
    a = a - a.mean()
    spec = np.fft.rfft(a)
    f = np.fft.rfftfreq(a.size, d=1.0 / fs)
    return np.fft.irfft(spec * transfer_function(f), n=a.size)


def response_peaks(response) -> np.ndarray:
    """Positive peaks: the maximum between consecutive zero crossings (Clause 5.3).

    Parameters
    ----------
    response : array_like, shape (n,)
        Spinal response A_z(t) [m/s²].

    Returns
    -------
    ndarray
        One peak per positive excursion [m/s²], in time order.

    Examples
    --------
    >>> from ridecomfort_mj.metrics import iso2631_5
    >>> iso2631_5.response_peaks([0.0, 1.0, 3.0, 2.0, -1.0, -2.0, 0.5, 0.0])
    array([3. , 0.5])
    """
    x = np.asarray(response, dtype=float)
    pos = np.concatenate(([False], x > 0.0, [False]))
    edges = np.flatnonzero(np.diff(pos.astype(np.int8)))
    starts, ends = edges[0::2], edges[1::2]
    return np.array([x[s:e].max() for s, e in zip(starts, ends)], dtype=float)


def acceleration_dose(peaks) -> float:
    """D_z = 1.07 (Σ A_i⁶)^(1/6) of the positive response peaks (Formula 3).

    Parameters
    ----------
    peaks : array_like
        Positive response peaks A_i [m/s²].

    Returns
    -------
    float
        D_z [m/s²]; 0 without peaks.

    Examples
    --------
    Annex C's worked example: five response peaks of 40 m/s², an 82 kg male, 20 years of
    120 days from age 20, the daily exposure equal to the measurement: D_zd = 55.97 m/s²,
    S_d = 1.62 MPa, R = 1.22, P = 0.37:

    >>> from ridecomfort_mj.metrics import iso2631_5
    >>> dose = iso2631_5.acceleration_dose([40.0] * 5)
    >>> stress = iso2631_5.compressive_stress(iso2631_5.daily_dose(dose, 3600.0, 3600.0))
    >>> risk = iso2631_5.risk_factor(stress)
    >>> round(dose, 2)
    55.97
    """
    p = np.asarray(peaks, dtype=float)
    if p.size == 0:
        return 0.0
    scale = float(p.max())
    if scale <= 0:
        return 0.0
    # scaled sum: A^6 of peaks of 1e3 m/s^2 would be 1e18, fine, but keep it exact anyway
    return DOSE_FACTOR * scale * float(np.sum((p / scale) ** DOSE_EXPONENT)) ** (1 / DOSE_EXPONENT)


def daily_dose(dose: float, exposure_duration: float, measured_duration: float) -> float:
    """D_zd = D_z (t_d / t_m)^(1/6) (Formula 4).

    Parameters
    ----------
    dose : float
        D_z over the record [m/s²].
    exposure_duration : float
        Daily exposure t_d (same unit as `measured_duration`), > 0.
    measured_duration : float
        The record's duration t_m, > 0.

    Returns
    -------
    float
        D_zd [m/s²].

    Raises
    ------
    ParameterError
        A duration that is not positive.

    Examples
    --------
    64 times the exposure doubles the dose (64^(1/6) = 2):

    >>> from ridecomfort_mj.metrics import iso2631_5
    >>> iso2631_5.daily_dose(1.0, 64.0, 1.0)
    2.0
    """
    if not (exposure_duration > 0 and measured_duration > 0):
        raise ParameterError(
            f"ISO 2631-5: durations must be positive (daily exposure {exposure_duration!r}, "
            f"measured {measured_duration!r})"
        )
    return dose * (exposure_duration / measured_duration) ** (1 / DOSE_EXPONENT)


def _sex(sex: str) -> str:
    if sex not in SEXES:
        raise ParameterError(f"ISO 2631-5: sex {sex!r} is not one of {', '.join(SEXES)}")
    return sex


def compressive_stress(daily: float, sex: str = "male") -> float:
    """S_d = m_z D_zd (Annex C, Formula C.1): the daily compressive stress.

    Parameters
    ----------
    daily : float
        Daily dose D_zd [m/s²].
    sex : {"male", "female"}
        m_z = 0.029 (82 kg male) or 0.025 (64 kg female) MPa/(m/s²).

    Returns
    -------
    float
        S_d [MPa].

    Examples
    --------
    Annex C's worked example: five response peaks of 40 m/s², an 82 kg male, 20 years of
    120 days from age 20, the daily exposure equal to the measurement: D_zd = 55.97 m/s²,
    S_d = 1.62 MPa, R = 1.22, P = 0.37:

    >>> from ridecomfort_mj.metrics import iso2631_5
    >>> dose = iso2631_5.acceleration_dose([40.0] * 5)
    >>> stress = iso2631_5.compressive_stress(iso2631_5.daily_dose(dose, 3600.0, 3600.0))
    >>> risk = iso2631_5.risk_factor(stress)
    >>> round(stress, 2)
    1.62
    """
    return M_Z[_sex(sex)] * daily


def risk_factor(
    stress: float,
    *,
    start_age: float = DEFAULT_START_AGE,
    years: int = DEFAULT_YEARS,
    days_per_year: float = DEFAULT_DAYS_PER_YEAR,
    sex: str = "male",
) -> float:
    """R of Annex C, Formulae C.3-C.4 (year index i = 0 ... n-1; module docstring).

    Parameters
    ----------
    stress : float
        Daily compressive stress S_d [MPa].
    start_age : float
        Age b at the first year of exposure [years].
    years : int
        Years of exposure n, >= 1.
    days_per_year : float
        Exposure days a year N, in (0, 366].
    sex : {"male", "female"}
        Sets S_age and m_z.

    Returns
    -------
    float
        R [-].

    Raises
    ------
    ParameterError
        Years not a whole number >= 1, days per year outside (0, 366], or an age at which
        the ultimate strength no longer exceeds the static stress (the model ends there).

    Examples
    --------
    Annex C's worked example: five response peaks of 40 m/s², an 82 kg male, 20 years of
    120 days from age 20, the daily exposure equal to the measurement: D_zd = 55.97 m/s²,
    S_d = 1.62 MPa, R = 1.22, P = 0.37:

    >>> from ridecomfort_mj.metrics import iso2631_5
    >>> dose = iso2631_5.acceleration_dose([40.0] * 5)
    >>> stress = iso2631_5.compressive_stress(iso2631_5.daily_dose(dose, 3600.0, 3600.0))
    >>> risk = iso2631_5.risk_factor(stress)
    >>> round(risk, 2), round(iso2631_5.injury_probability(risk), 2), iso2631_5.risk_level(risk)
    (1.22, 0.37, 'moderate')
    """
    sex = _sex(sex)
    if isinstance(years, bool) or int(years) != years or years < 1:
        raise ParameterError(
            f"ISO 2631-5: years of exposure must be a whole number >= 1, got {years!r}"
        )
    if not (0 < days_per_year <= 366):
        raise ParameterError(
            f"ISO 2631-5: exposure days per year must be in (0, 366], got {days_per_year!r}"
        )
    if not (math.isfinite(start_age) and start_age >= 0):
        raise ParameterError(f"ISO 2631-5: start age must be >= 0 years, got {start_age!r}")
    ages = start_age + np.arange(int(years), dtype=float)
    margin = ULTIMATE_STRENGTH_INTERCEPT - STRENGTH_AGE_SLOPE[sex] * ages - M_Z[sex] * GRAVITY
    if np.any(margin <= 0):
        raise ParameterError(
            f"ISO 2631-5: at age {ages[np.argmax(margin <= 0)]:g} the ultimate strength no "
            f"longer exceeds the static stress; lower the start age or the years"
        )
    term = stress * days_per_year ** (1 / DOSE_EXPONENT) / margin
    return float(np.sum(term**DOSE_EXPONENT) ** (1 / DOSE_EXPONENT))


def injury_probability(risk: float, sex: str = "male") -> float:
    """P = 1 − exp(−(R/α)^β) (Annex C, Formula C.5, Table C.1).

    Parameters
    ----------
    risk : float
        Risk factor R [-].
    sex : {"male", "female"}
        Weibull (α, β) of Table C.1.

    Returns
    -------
    float
        Probability of a lumbar injury, 0-1.

    Examples
    --------
    At R = α the Weibull probability is 1 − 1/e whatever β:

    >>> from ridecomfort_mj.metrics import iso2631_5
    >>> round(iso2631_5.injury_probability(1.613), 4)
    0.6321
    """
    alpha, beta = WEIBULL[_sex(sex)]
    return float(1.0 - math.exp(-((max(risk, 0.0) / alpha) ** beta)))


def risk_level(risk: float, sex: str = "male") -> str:
    """Where R lies among Table C.2's 10/50/90 % risk values.

    Parameters
    ----------
    risk : float
        Risk factor R [-].
    sex : {"male", "female"}
        Table C.2's column.

    Returns
    -------
    str
        ``"low"`` (below the 10 % value), ``"moderate"``, ``"high"`` or ``"very high"``
        (at or above the 90 % value).

    Examples
    --------
    Male values 0.72 / 1.42 / 2.17:

    >>> from ridecomfort_mj.metrics import iso2631_5
    >>> [iso2631_5.risk_level(r) for r in (0.5, 1.0, 2.0, 3.0)]
    ['low', 'moderate', 'high', 'very high']
    """
    r10, r50, r90 = RISK_LEVELS[_sex(sex)]
    if risk < r10:
        return "low"
    if risk < r50:
        return "moderate"
    return "high" if risk < r90 else "very high"


@dataclass(frozen=True)
class SpinalDose:
    """The ISO 2631-5:2018 assessment of one record.

    Attributes
    ----------
    dose : float
        D_z over the record [m/s²].
    daily_dose : float
        D_zd over the daily exposure [m/s²].
    s_ed : float
        Daily compressive stress [MPa] (S_d in the 2018 text, Formula C.1).
    risk_factor : float
        R [-] (Formula C.3).
    probability : float
        Probability of a lumbar injury [-] (Formula C.5).
    n_peaks : int
        Positive response peaks counted.
    peak_max : float
        Largest response peak [m/s²].
    """

    dose: float
    daily_dose: float
    s_ed: float
    risk_factor: float
    probability: float
    risk_level: str
    n_peaks: int
    peak_max: float
    measured_duration: float
    exposure_duration: float
    start_age: float
    years: int
    days_per_year: float
    sex: str
    fs: float

    def to_json(self) -> dict:
        """JSON-ready dict with the edition, units and what this method leaves out."""
        return {
            "edition": EDITION,
            "axis": "z",
            "acceleration_dose_D_z": self.dose,
            "daily_dose_D_zd": self.daily_dose,
            "S_ed_mpa": self.s_ed,
            "S_ed_note": "S_d in the 2018 text (Annex C, Formula C.1), m_z D_zd",
            "risk_factor_R": self.risk_factor,
            "injury_probability": self.probability,
            "risk_level": self.risk_level,
            "risk_levels_10_50_90": list(RISK_LEVELS[self.sex]),
            "n_peaks": self.n_peaks,
            "peak_max_m_s2": self.peak_max,
            "measured_duration_s": self.measured_duration,
            "exposure_duration_s": self.exposure_duration,
            "start_age_years": self.start_age,
            "years": self.years,
            "days_per_year": self.days_per_year,
            "sex": self.sex,
            "sampled_below_min_rate": bool(self.fs < MIN_SAMPLING_RATE),
            "horizontal_axes": "not assessed: the 2018 edition's model is vertical only",
        }


def assess(
    a_z,
    fs: float,
    *,
    exposure_duration: float,
    start_age: float = DEFAULT_START_AGE,
    years: int = DEFAULT_YEARS,
    days_per_year: float = DEFAULT_DAYS_PER_YEAR,
    sex: str = "male",
) -> SpinalDose:
    """ISO 2631-5:2018 dose, S_ed, R and P of a seat-pad vertical record.

    Parameters
    ----------
    a_z : array_like, shape (n,)
        Seat-pad vertical acceleration [m/s²], unweighted (measured or simulated).
    fs : float
        Sampling rate [Hz].
    exposure_duration : float
        Daily exposure t_d [s]; the record's duration n / fs is t_m.
    start_age, years, days_per_year, sex
        The exposure history of Annex C (defaults: its worked example).

    Returns
    -------
    SpinalDose
        Doses [m/s²], stress [MPa], R, P and the peaks counted.

    Raises
    ------
    ParameterError
        A bad record, sampling rate, duration or exposure history.

    Examples
    --------
    A 2 Hz sine for 10 s has one positive response peak per period:

    >>> import numpy as np
    >>> fs = 256.0
    >>> t = np.arange(int(10 * fs)) / fs
    >>> r = assess(np.sin(2 * np.pi * 2.0 * t), fs, exposure_duration=8 * 3600)
    >>> r.n_peaks
    20
    """
    a = np.asarray(a_z, dtype=float)
    response = spinal_response(a, fs)
    peaks = response_peaks(response)
    d = acceleration_dose(peaks)
    t_m = a.size / fs
    dd = daily_dose(d, exposure_duration, t_m)
    s = compressive_stress(dd, sex)
    r = risk_factor(s, start_age=start_age, years=years, days_per_year=days_per_year, sex=sex)
    return SpinalDose(
        dose=d,
        daily_dose=dd,
        s_ed=s,
        risk_factor=r,
        probability=injury_probability(r, sex),
        risk_level=risk_level(r, sex),
        n_peaks=int(peaks.size),
        peak_max=float(peaks.max()) if peaks.size else 0.0,
        measured_duration=t_m,
        exposure_duration=float(exposure_duration),
        start_age=float(start_age),
        years=int(years),
        days_per_year=float(days_per_year),
        sex=sex,
        fs=float(fs),
    )


def assess_channels(channels: Mapping[str, np.ndarray], fs: float, **kwargs) -> dict | None:
    """:func:`assess` of the ``az`` channel as JSON (None without ``az``).

    Parameters
    ----------
    channels : mapping name -> ndarray
        Seat-pad channels (``"az"`` [m/s²] is used).
    fs : float
        Sampling rate [Hz].
    **kwargs
        Passed to :func:`assess` (``exposure_duration`` required).

    Returns
    -------
    dict or None
        :meth:`SpinalDose.to_json`, or None if there is no ``az`` channel.
    """
    if "az" not in channels:
        return None
    return assess(channels["az"], fs, **kwargs).to_json()


@dataclass(frozen=True)
class SpinalHistory:
    """The exposure history of Annex C (Formulae C.3-C.5): when the exposure started, how
    many years, how many days a year, whose spine (each field is the option of its name;
    defaults: the worked example, module docstring).

    Examples
    --------
    >>> SpinalHistory(years=30).keywords()
    {'start_age': 20.0, 'years': 30, 'days_per_year': 120.0, 'sex': 'male'}
    >>> SpinalHistory(years=0).keywords()  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ridecomfort_mj.errors.ParameterError: ISO 2631-5: years of exposure must be a whole ...
    """

    start_age: float = setting(
        DEFAULT_START_AGE, unit="years", metavar="YEARS", doc="age at which the exposure started"
    )
    years: int = setting(
        DEFAULT_YEARS, flag="--exposure-years", metavar="N", doc="years of exposure"
    )
    days_per_year: float = setting(DEFAULT_DAYS_PER_YEAR, metavar="N", doc="exposure days a year")
    sex: str = setting("male", choices=SEXES, doc="Annex C's 82 kg male or 64 kg female spine")

    def keywords(self) -> dict:
        """The keyword arguments of :func:`assess` (and :func:`risk_factor`), checked by
        :func:`risk_factor` (a ParameterError before any work)."""
        kw: dict[str, Any] = {
            "start_age": self.start_age,
            "years": self.years,
            "days_per_year": self.days_per_year,
            "sex": self.sex,
        }
        risk_factor(1.0, **kw)
        return kw


__all__ = [
    "DEFAULT_DAYS_PER_YEAR",
    "DEFAULT_START_AGE",
    "DEFAULT_YEARS",
    "EDITION",
    "M_Z",
    "RISK_LEVELS",
    "SpinalDose",
    "SpinalHistory",
    "acceleration_dose",
    "assess",
    "assess_channels",
    "compressive_stress",
    "daily_dose",
    "injury_probability",
    "response_peaks",
    "risk_factor",
    "risk_level",
    "spinal_response",
    "transfer_function",
]
