"""Frequency weightings for human response to whole-body vibration.

Every weighting is the product of four analog sections (ISO 2631-1:1997 Annex A,
ISO 8041:2005 Table 3.1 as reproduced in the Larson Davis HVM200 manual, Table 3.1):

* band-limiting high pass   H_h(s) = s² / (s² + ω1 s/Q1 + ω1²)
* band-limiting low pass    H_l(s) = ω2² / (s² + ω2 s/Q2 + ω2²)
* a-v transition            H_t(s) = (1 + s/ω3) / (1 + s/(Q4 ω4) + s²/ω4²)
* upward step               H_s(s) = (1 + s/(Q5 ω5) + s²/ω5²) / (1 + s/(Q6 ω6) + s²/ω6²) · (ω5/ω6)²

and a gain K:  W(s) = K · H_h · H_l · H_t · H_s, with ω_i = 2π f_i. An infinite corner
frequency removes the corresponding factor (f3 = ∞: no zero in H_t; f4 = ∞: no a-v
transition; f5 = f6 = ∞: no upward step).

Three parameter sets ("variants") are provided:

``"iso"``
    ISO 2631-1:1997 Table A.2 (Wk, Wd, Wf, Wc, We, Wj) and ISO 8041:2005 (Wb, as in
    ISO 2631-4:2001 with the exact Q1 = 1/√2 and K = 1.024).
``"bs6841"``
    BS 6841:1987 (Wb, Wc, Wd, We, Wf, Wg). BS 6841 states the gain at low frequency
    (K = 0.4 for Wb and Wf, 0.42 for Wg); here it is converted to the ISO form above, so
    BS Wb is identical to ISO 8041 Wb, and BS Wf is 1.024 × ISO Wf (+0.21 dB).
``"dissertation"``
    The spec's Eq. 74 (ISO, "after Rimell") and Eq. 76 (BS 6841), typed as in the spec.
    Differences from the standards: Eq. 74's Wk has f6 = 3.3 Hz (ISO: 3.35 Hz) and
    Q5 = Q6 = 1/1.1 = 0.909 (ISO: 0.91), which raises the gain below ~3 Hz by 0.26 dB;
    Eq. 76's Wb omits the gain K = 1.024 (−0.21 dB at all frequencies) and uses
    Q4 = 1/1.82, Q5 = 1/1.11, Q6 = 1/1.05 (ISO 8041: 0.55, 0.90, 0.95). Eq. 74/76's x, y
    filter equals ISO Wd with Q4 = 1/1.59 (ISO 0.63). Names in this variant: "Wk"
    (Eq. 74 z), "Wd" (Eq. 74/76 x, y), "Wb" (Eq. 76 z).

Digital implementation
----------------------
``method="fft"`` (default) multiplies the zero-padded discrete Fourier transform of the
signal by the analog response W(j2πf) at every bin. Magnitude and phase are then exact up
to the top of the weighting's band at any sampling rate; above the band (and above 0.8 of
the Nyquist frequency) the response is rolled off to zero at Nyquist with a raised cosine
(:func:`nyquist_taper`), so that the equivalent impulse response stays short and does not
ring ahead of the record's end. The zero padding (longer than the decay time of the
slowest pole, to 1e-8) makes the result equal to a causal filter started from rest (no
wrap-around). ``method="iir"`` is a cascade of second-order sections from the
bilinear transform with each section pre-warped at its own corner frequency; it is causal
and streamable but needs fs ≥ 10 f2 (1000 Hz for the whole-body weightings) to stay within
0.15 dB of the analog response over the band (see docs/metrics.md for measured figures).

The weighting's nominal frequency band (ISO 2631-1:1997 clause 1: 0.5–80 Hz for health,
comfort and perception, 0.1–0.5 Hz for motion sickness) must lie below the Nyquist
frequency; otherwise a ValueError explains what to do (``f_max`` narrows the band that
must be covered, for data recorded at a low rate).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import fft as sp_fft
from scipy import signal

from ridecomfort_mj.errors import ParameterError

INF = math.inf

#: Butterworth band-limiting quality factor, ISO 2631-1:1997 Table A.2 and ISO 8041:2005
#: Table 3.1 note 1 ("the exact value" 1/√2).
Q_BUTTERWORTH = 1.0 / math.sqrt(2.0)

#: Nominal frequency band of whole-body weightings [Hz]; ISO 2631-1:1997 clause 1.
BAND_WHOLE_BODY = (0.5, 80.0)
#: Nominal frequency band of the motion-sickness weighting Wf [Hz]; ISO 2631-1:1997 clause 1.
BAND_MOTION_SICKNESS = (0.1, 0.5)

#: Minimum ratio fs / f2 for the bilinear IIR implementation; assumed: the measured in-band
#: deviation at fs = 10 f2 is ≤ 0.15 dB (tests/test_weighting.py, docs/metrics.md).
IIR_MIN_FS_OVER_F2 = 10.0

#: Fraction of the Nyquist frequency below which the FFT method never tapers [-]; assumed:
#: leaves the top 20 % of the spectrum (above every weighting's band) for the roll-off.
FFT_TAPER_START = 0.8

#: Residual amplitude of the slowest pole's decay that the FFT method's zero padding
#: allows to wrap around; assumed: 1e-8 is far below any measurement resolution.
FFT_WRAP_TOLERANCE = 1e-8


@dataclass(frozen=True)
class Weighting:
    """Parameters of one frequency weighting (ISO 2631-1 Annex A form).

    Attributes
    ----------
    name : str
        Weighting name, e.g. ``"Wk"``.
    variant : str
        Parameter set: ``"iso"``, ``"bs6841"`` or ``"dissertation"``.
    f1, Q1 : float
        High-pass band-limiting corner [Hz] and quality factor [-].
    f2, Q2 : float
        Low-pass band-limiting corner [Hz] and quality factor [-].
    f3 : float
        a-v transition zero [Hz] (``inf``: none).
    f4, Q4 : float
        a-v transition pole pair [Hz], quality factor [-] (``inf``: no transition).
    f5, Q5, f6, Q6 : float
        Upward-step zero pair and pole pair [Hz], quality factors [-] (``inf``: no step).
    K : float
        Gain [-].
    band : tuple of float
        Nominal frequency range [Hz] over which the weighting is specified.
    source : str
        Where the numbers come from.
    """

    name: str
    variant: str
    f1: float
    Q1: float
    f2: float
    Q2: float
    f3: float
    f4: float
    Q4: float
    f5: float
    Q5: float
    f6: float
    Q6: float
    K: float
    band: tuple[float, float]
    source: str

    def analog_sections(self) -> list[tuple[np.ndarray, np.ndarray]]:
        """Second-order analog sections ``(b, a)`` in descending powers of s [rad/s].

        Returns
        -------
        list of (ndarray, ndarray)
            Numerator and denominator coefficients of each section; the gain K is folded
            into the first section. The product of the sections is W(s).
        """
        sections: list[tuple[np.ndarray, np.ndarray]] = []
        w1 = 2 * math.pi * self.f1
        sections.append((np.array([1.0, 0.0, 0.0]), np.array([1.0, w1 / self.Q1, w1**2])))
        if math.isfinite(self.f2):
            w2 = 2 * math.pi * self.f2
            sections.append((np.array([0.0, 0.0, w2**2]), np.array([1.0, w2 / self.Q2, w2**2])))
        if math.isfinite(self.f4):
            w4 = 2 * math.pi * self.f4
            if math.isfinite(self.f3):
                w3 = 2 * math.pi * self.f3
                b = np.array([0.0, w4**2 / w3, w4**2])
            else:
                b = np.array([0.0, 0.0, w4**2])
            sections.append((b, np.array([1.0, w4 / self.Q4, w4**2])))
        if math.isfinite(self.f5) and math.isfinite(self.f6):
            w5 = 2 * math.pi * self.f5
            w6 = 2 * math.pi * self.f6
            # (1 + s/(Q5 w5) + s²/w5²)(w5/w6)² / (1 + s/(Q6 w6) + s²/w6²)
            # = (s² + w5 s/Q5 + w5²) / (s² + w6 s/Q6 + w6²)
            sections.append(
                (np.array([1.0, w5 / self.Q5, w5**2]), np.array([1.0, w6 / self.Q6, w6**2]))
            )
        b0, a0 = sections[0]
        sections[0] = (b0 * self.K, a0)
        return sections

    def slowest_decay_rate(self) -> float:
        """Smallest real part magnitude of the poles, σ_min [1/s] (ω / (2Q) per section)."""
        rates = []
        for _, a in self.analog_sections():
            roots = np.roots(a)
            rates.append(float(np.min(-roots.real)))
        return min(rates)


def _w(name, variant, f1, Q1, f2, Q2, f3, f4, Q4, f5, Q5, f6, Q6, K, band, source) -> Weighting:
    return Weighting(name, variant, f1, Q1, f2, Q2, f3, f4, Q4, f5, Q5, f6, Q6, K, band, source)


_Qb = Q_BUTTERWORTH
_ISO = "ISO 2631-1:1997 Table A.2 (= ISO 8041:2005 Table 3.1)"
_ISO8041 = "ISO 8041:2005 Table 3.1 (= ISO 2631-4:2001 Table A.1 with exact Q1)"
_BS = (
    "BS 6841:1987 Table 3 parameters (as transcribed in public code bs6841freqweight.m, "
    "PY 2002); low-frequency gain converted to the ISO form"
)

#: All weightings, by variant then name.
WEIGHTINGS: dict[str, dict[str, Weighting]] = {
    "iso": {
        # name       f1    Q1   f2     Q2   f3    f4    Q4    f5      Q5    f6    Q6    K
        "Wk": _w(
            "Wk",
            "iso",
            0.4,
            _Qb,
            100.0,
            _Qb,
            12.5,
            12.5,
            0.63,
            2.37,
            0.91,
            3.35,
            0.91,
            1.0,
            BAND_WHOLE_BODY,
            _ISO,
        ),
        "Wd": _w(
            "Wd",
            "iso",
            0.4,
            _Qb,
            100.0,
            _Qb,
            2.0,
            2.0,
            0.63,
            INF,
            1.0,
            INF,
            1.0,
            1.0,
            BAND_WHOLE_BODY,
            _ISO,
        ),
        "Wf": _w(
            "Wf",
            "iso",
            0.08,
            _Qb,
            0.63,
            _Qb,
            INF,
            0.25,
            0.86,
            0.0625,
            0.80,
            0.10,
            0.80,
            1.0,
            BAND_MOTION_SICKNESS,
            _ISO,
        ),
        "Wc": _w(
            "Wc",
            "iso",
            0.4,
            _Qb,
            100.0,
            _Qb,
            8.0,
            8.0,
            0.63,
            INF,
            1.0,
            INF,
            1.0,
            1.0,
            BAND_WHOLE_BODY,
            _ISO,
        ),
        "We": _w(
            "We",
            "iso",
            0.4,
            _Qb,
            100.0,
            _Qb,
            1.0,
            1.0,
            0.63,
            INF,
            1.0,
            INF,
            1.0,
            1.0,
            BAND_WHOLE_BODY,
            _ISO,
        ),
        "Wj": _w(
            "Wj",
            "iso",
            0.4,
            _Qb,
            100.0,
            _Qb,
            INF,
            INF,
            1.0,
            3.75,
            0.91,
            5.32,
            0.91,
            1.0,
            BAND_WHOLE_BODY,
            _ISO,
        ),
        "Wb": _w(
            "Wb",
            "iso",
            0.4,
            _Qb,
            100.0,
            _Qb,
            16.0,
            16.0,
            0.55,
            2.5,
            0.90,
            4.0,
            0.95,
            1.024,
            BAND_WHOLE_BODY,
            _ISO8041,
        ),
    },
    "bs6841": {
        # BS 6841 K at low frequency: Wb 0.4 -> 0.4 (4/2.5)^2 = 1.024 in ISO form.
        "Wb": _w(
            "Wb",
            "bs6841",
            0.4,
            _Qb,
            100.0,
            _Qb,
            16.0,
            16.0,
            0.55,
            2.5,
            0.90,
            4.0,
            0.95,
            0.4 * (4.0 / 2.5) ** 2,
            BAND_WHOLE_BODY,
            _BS,
        ),
        "Wc": _w(
            "Wc",
            "bs6841",
            0.4,
            _Qb,
            100.0,
            _Qb,
            8.0,
            8.0,
            0.63,
            INF,
            1.0,
            INF,
            1.0,
            1.0,
            BAND_WHOLE_BODY,
            _BS,
        ),
        "Wd": _w(
            "Wd",
            "bs6841",
            0.4,
            _Qb,
            100.0,
            _Qb,
            2.0,
            2.0,
            0.63,
            INF,
            1.0,
            INF,
            1.0,
            1.0,
            BAND_WHOLE_BODY,
            _BS,
        ),
        "We": _w(
            "We",
            "bs6841",
            0.4,
            _Qb,
            100.0,
            _Qb,
            1.0,
            1.0,
            0.63,
            INF,
            1.0,
            INF,
            1.0,
            1.0,
            BAND_WHOLE_BODY,
            _BS,
        ),
        # BS 6841 Wf K = 0.4 at low frequency -> 0.4 (0.1/0.0625)^2 = 1.024 in ISO form.
        "Wf": _w(
            "Wf",
            "bs6841",
            0.08,
            _Qb,
            0.63,
            _Qb,
            INF,
            0.25,
            0.86,
            0.0625,
            0.80,
            0.10,
            0.80,
            0.4 * (0.1 / 0.0625) ** 2,
            BAND_MOTION_SICKNESS,
            _BS,
        ),
        # BS 6841 Wg (vision / manual control): band 0.8-100 Hz, K = 0.42.
        "Wg": _w(
            "Wg",
            "bs6841",
            0.8,
            _Qb,
            100.0,
            _Qb,
            1.5,
            5.3,
            0.68,
            INF,
            1.0,
            INF,
            1.0,
            0.42,
            BAND_WHOLE_BODY,
            _BS,
        ),
    },
    "dissertation": {
        # Eq. 74 z: transition 12.5 Hz damping term 1.59 (Q4 = 1/1.59), step 2.37/3.3 Hz, 1.1.
        "Wk": _w(
            "Wk",
            "dissertation",
            0.4,
            _Qb,
            100.0,
            _Qb,
            12.5,
            12.5,
            1 / 1.59,
            2.37,
            1 / 1.1,
            3.3,
            1 / 1.1,
            1.0,
            BAND_WHOLE_BODY,
            "spec Eq. 74 (z), after Rimell et al.",
        ),
        # Eq. 74 / Eq. 76 x, y: transition 2 Hz, damping term 1.59.
        "Wd": _w(
            "Wd",
            "dissertation",
            0.4,
            _Qb,
            100.0,
            _Qb,
            2.0,
            2.0,
            1 / 1.59,
            INF,
            1.0,
            INF,
            1.0,
            1.0,
            BAND_WHOLE_BODY,
            "spec Eq. 74/76 (x, y), after Rimell et al.",
        ),
        # Eq. 76 z: transition 16 Hz (1.82), step 2.5 Hz (1.11) / 4 Hz (1.05), no gain K.
        "Wb": _w(
            "Wb",
            "dissertation",
            0.4,
            _Qb,
            100.0,
            _Qb,
            16.0,
            16.0,
            1 / 1.82,
            2.5,
            1 / 1.11,
            4.0,
            1 / 1.05,
            1.0,
            BAND_WHOLE_BODY,
            "spec Eq. 76 (z), after Rimell et al.",
        ),
    },
}


def get_weighting(name: str | Weighting, variant: str = "iso") -> Weighting:
    """Look up a weighting by name and variant.

    Parameters
    ----------
    name : str or Weighting
        ``"Wk"``, ``"Wd"``, ... (a :class:`Weighting` is returned unchanged).
    variant : str
        ``"iso"`` (default), ``"bs6841"`` or ``"dissertation"``.

    Returns
    -------
    Weighting
        Its corner frequencies [Hz], quality factors [-], gain [-], band [Hz] and source.

    Raises
    ------
    ParameterError
        Unknown variant or name; the message lists the valid choices.

    Examples
    --------
    ISO 2631-1:1997 Table A.2 gives Wk's band limits f1 = 0.4 Hz and f2 = 100 Hz:

    >>> from ridecomfort_mj.metrics import weighting
    >>> wk = weighting.get_weighting("Wk")
    >>> wk.f1, wk.f2, wk.band
    (0.4, 100.0, (0.5, 80.0))
    >>> weighting.get_weighting("Wz")
    Traceback (most recent call last):
    ...
    ridecomfort_mj.errors.ParameterError: unknown weighting 'Wz' in variant 'iso'; available: [...]
    """
    if isinstance(name, Weighting):
        return name
    if variant not in WEIGHTINGS:
        raise ParameterError(
            f"unknown weighting variant {variant!r}; available: {sorted(WEIGHTINGS)}"
        )
    table = WEIGHTINGS[variant]
    if name not in table:
        raise ParameterError(
            f"unknown weighting {name!r} in variant {variant!r}; available: {sorted(table)}"
        )
    return table[name]


def analog_response(weighting: str | Weighting, f, variant: str = "iso") -> np.ndarray:
    """Complex analog response W(j 2π f).

    Parameters
    ----------
    weighting : str or Weighting
        Weighting or its name.
    f : array_like
        Frequencies [Hz].
    variant : str
        Variant used when ``weighting`` is a name.

    Returns
    -------
    ndarray of complex
        W(j2πf) [-] (acceleration in, weighted acceleration out), shape of `f`.

    Examples
    --------
    ISO 2631-1:1997 Table 3 lists Wk as 0.482 at 1 Hz, 1.039 at 5 Hz and 0.768 at 16 Hz, and
    Wd as 1.011 at 1 Hz and 0.253 at 8 Hz (factors x 1000). The table's three digits are
    rounded, so a value may differ by one in the last digit (16 Hz: 0.7687 here;
    tests/test_weighting.py allows half a unit plus 0.3 %):

    >>> import numpy as np
    >>> from ridecomfort_mj.metrics import weighting
    >>> np.abs(weighting.analog_response("Wk", [1.0, 5.0, 16.0])).round(3)
    array([0.482, 1.039, 0.769])
    >>> np.abs(weighting.analog_response("Wd", [1.0, 8.0])).round(3)
    array([1.011, 0.253])
    """
    w = get_weighting(weighting, variant)
    s = 2j * math.pi * np.asarray(f, dtype=float)
    h = np.ones_like(s)
    for b, a in w.analog_sections():
        h = h * np.polyval(b, s) / np.polyval(a, s)
    return h


def _section_corner(b: np.ndarray, a: np.ndarray) -> float:
    """Natural frequency of a section's denominator [rad/s] (pre-warping frequency)."""
    return math.sqrt(a[2] / a[0])


def digital_sos(weighting: str | Weighting, fs: float, variant: str = "iso") -> np.ndarray:
    """Second-order sections of the bilinear-transform implementation.

    Each analog section is mapped with s = ω_c / tan(ω_c / (2 fs)) · (z − 1)/(z + 1), i.e.
    pre-warped at its own natural frequency ω_c, so every corner is exact.

    Parameters
    ----------
    weighting : str or Weighting
        Weighting or its name.
    fs : float
        Sampling rate [Hz].
    variant : str
        Variant used when ``weighting`` is a name.

    Returns
    -------
    ndarray, shape (n_sections, 6)
        ``scipy.signal.sosfilt`` coefficients.

    Raises
    ------
    ParameterError
        A section's corner lies above the Nyquist frequency ``fs / 2``.

    Examples
    --------
    Wk has four sections (high pass, low pass, a-v transition, upward step); at 1000 Hz the
    digital filter meets Table 3's 0.482 at 1 Hz and 1.039 at 5 Hz:

    >>> import numpy as np
    >>> from ridecomfort_mj.metrics import weighting
    >>> weighting.digital_sos("Wk", 1000.0).shape
    (4, 6)
    >>> np.abs(weighting.digital_response("Wk", [1.0, 5.0], 1000.0)).round(3)
    array([0.482, 1.039])
    """
    w = get_weighting(weighting, variant)
    sos = []
    for b, a in w.analog_sections():
        wc = _section_corner(b, a)
        if wc >= math.pi * fs:
            raise ParameterError(
                f"{w.name}: section corner {wc / (2 * math.pi):.3g} Hz is above the Nyquist "
                f"frequency {fs / 2:.3g} Hz; use a higher sampling rate or method='fft'"
            )
        fs_warp = wc / (2.0 * math.tan(wc / (2.0 * fs)))
        bz, az = signal.bilinear(b, a, fs=fs_warp)
        bz = np.concatenate([np.zeros(3 - len(bz)), bz]) if len(bz) < 3 else bz
        sos.append(np.concatenate([bz / az[0], az / az[0]]))
    return np.array(sos)


def digital_response(weighting: str | Weighting, f, fs: float, variant: str = "iso") -> np.ndarray:
    """Complex response of :func:`digital_sos` at frequencies `f`.

    Parameters
    ----------
    weighting : str or Weighting
        Weighting or its name.
    f : array_like
        Frequencies [Hz], below ``fs / 2``.
    fs : float
        Sampling rate [Hz].
    variant : str
        Variant used when ``weighting`` is a name.

    Returns
    -------
    ndarray of complex
        H(e^{j 2π f / fs}) [-] of the bilinear cascade.
    """
    sos = digital_sos(weighting, fs, variant)
    _, h = signal.sosfreqz(sos, worN=np.asarray(f, dtype=float), fs=fs)
    return h


def check_sampling_rate(
    weighting: str | Weighting,
    fs: float,
    *,
    method: str = "fft",
    f_max: float | None = None,
    variant: str = "iso",
) -> None:
    """Raise ParameterError if `fs` cannot represent the weighting's band.

    Parameters
    ----------
    weighting : str or Weighting
        Weighting or its name.
    fs : float
        Sampling rate [Hz].
    method : {"fft", "iir"}
        The implementation that will be used (``"iir"`` needs fs >= 10 f2).
    f_max : float, optional
        Highest frequency that must be covered [Hz]; default the top of the weighting's
        nominal band (80 Hz for whole-body weightings, 0.5 Hz for Wf).
    variant : str
        Variant used when ``weighting`` is a name.

    Raises
    ------
    ParameterError
        ``fs`` not positive and finite, ``fs <= 2 f_max``, ``"iir"`` below 10 f2, or an
        unknown method; the message says what to do.

    Examples
    --------
    Wk's band reaches 80 Hz, so a record at 100 Hz is refused unless the band is narrowed:

    >>> from ridecomfort_mj.metrics import weighting
    >>> weighting.check_sampling_rate("Wk", 100.0)
    Traceback (most recent call last):
    ...
    ridecomfort_mj.errors.ParameterError: sampling rate 100 Hz is too low for Wk: ...fs > 160 Hz...
    >>> weighting.check_sampling_rate("Wk", 100.0, f_max=40.0)
    """
    w = get_weighting(weighting, variant)
    if not (fs > 0 and math.isfinite(fs)):
        raise ParameterError(f"sampling rate must be positive and finite, got {fs!r} Hz")
    top = w.band[1] if f_max is None else float(f_max)
    if fs <= 2.0 * top:
        raise ParameterError(
            f"sampling rate {fs:g} Hz is too low for {w.name}: its band reaches {top:g} Hz, "
            f"which needs fs > {2 * top:g} Hz (Nyquist); resample the data at a higher rate "
            f"or pass f_max < {fs / 2:g} Hz (CLI: --f-max) to evaluate a narrower band"
        )
    if method == "iir" and math.isfinite(w.f2) and fs < IIR_MIN_FS_OVER_F2 * w.f2:
        raise ParameterError(
            f"method='iir' needs fs >= {IIR_MIN_FS_OVER_F2 * w.f2:g} Hz for {w.name} "
            f"(got {fs:g} Hz); use method='fft', which is exact at any rate"
        )
    if method not in ("fft", "iir"):
        raise ParameterError(f"unknown method {method!r}; available: ['fft', 'iir']")


def apply_weighting(
    x,
    fs: float,
    weighting: str | Weighting,
    *,
    variant: str = "iso",
    method: str = "fft",
    remove_mean: bool = True,
    f_max: float | None = None,
) -> np.ndarray:
    """Frequency-weight a uniformly sampled signal.

    Parameters
    ----------
    x : array_like, shape (n,)
        Acceleration [m/s²] (or angular acceleration [rad/s²] for We).
    fs : float
        Sampling rate [Hz].
    weighting : str or Weighting
        Weighting name (``"Wk"``, ...) or object.
    variant : str
        ``"iso"``, ``"bs6841"`` or ``"dissertation"``.
    method : {"fft", "iir"}
        Frequency-domain multiplication by W(j2πf) (exact to Nyquist), or the bilinear
        cascade of :func:`digital_sos` (causal; needs fs ≥ 10 f2).
    remove_mean : bool
        Subtract the mean first (W(0) = 0, so this only removes the start-up transient a
        constant offset such as gravity would otherwise cause).
    f_max : float, optional
        See :func:`check_sampling_rate`.

    Returns
    -------
    ndarray, shape (n,)
        Weighted signal a_w(t), same unit as ``x``; the filter starts from rest at t = 0.

    Raises
    ------
    ParameterError
        A signal that is not 1-D, empty or not finite, or a rate the band does not fit
        (:func:`check_sampling_rate`).

    Examples
    --------
    A 5 Hz sine of amplitude 1 m/s² comes out scaled by |Wk(5 Hz)| = 1.039 (Table 3): its
    r.m.s. after the start transient is 1.039 / √2 = 0.735 m/s².

    >>> import numpy as np
    >>> from ridecomfort_mj.metrics import weighting
    >>> fs = 200.0
    >>> t = np.arange(0.0, 10.0, 1.0 / fs)
    >>> a_w = weighting.apply_weighting(np.sin(2 * np.pi * 5.0 * t), fs, "Wk")
    >>> round(float(np.sqrt(np.mean(a_w[400:] ** 2))), 3)
    0.735
    """
    w = get_weighting(weighting, variant)
    check_sampling_rate(w, fs, method=method, f_max=f_max)
    x = np.asarray(x, dtype=float)
    if x.ndim != 1:
        raise ParameterError(f"signal must be one-dimensional, got shape {x.shape}")
    if x.size == 0:
        raise ParameterError("signal is empty")
    if not np.all(np.isfinite(x)):
        raise ParameterError("signal contains NaN or infinite values")
    if remove_mean:
        x = x - x.mean()
    if method == "iir":
        return signal.sosfilt(digital_sos(w, fs), x)
    n = x.size
    pad = math.ceil(math.log(1.0 / FFT_WRAP_TOLERANCE) / w.slowest_decay_rate() * fs)
    nfft = sp_fft.next_fast_len(n + pad, real=True)
    spectrum = sp_fft.rfft(x, nfft)
    f = sp_fft.rfftfreq(nfft, d=1.0 / fs)
    h = analog_response(w, f) * nyquist_taper(f, fs, w.band[1] if f_max is None else f_max)
    return sp_fft.irfft(spectrum * h, nfft)[:n]


def nyquist_taper(f, fs: float, f_top: float) -> np.ndarray:
    """Raised-cosine roll-off to zero at Nyquist used by the FFT method [-].

    Unity up to f_t = max(f_top, FFT_TAPER_START · fs/2), then ½(1 + cos(π (f − f_t) /
    (fs/2 − f_t))) to 0 at fs/2. A response that stops abruptly at Nyquist has a
    slowly decaying, two-sided (non-causal) equivalent impulse response, which would ring
    ahead of the record's end; the taper keeps it short. It only acts above the weighting's
    band (and above 0.8 fs/2).

    Parameters
    ----------
    f : array_like
        Frequencies [Hz], 0 to ``fs / 2``.
    fs : float
        Sampling rate [Hz].
    f_top : float
        Top of the band that must stay untouched [Hz].

    Returns
    -------
    ndarray
        Gain [-], shape of `f`: 1 up to f_t, 0 at fs/2.

    Examples
    --------
    At fs = 200 Hz with an 80 Hz band the roll-off starts at 80 Hz and is half-way at 90 Hz:

    >>> from ridecomfort_mj.metrics import weighting
    >>> weighting.nyquist_taper([10.0, 90.0, 100.0], 200.0, 80.0).round(3)
    array([1. , 0.5, 0. ])
    """
    f = np.asarray(f, dtype=float)
    nyq = fs / 2.0
    f_t = max(float(f_top), FFT_TAPER_START * nyq)
    g = np.ones_like(f)
    if f_t < nyq:
        sel = f > f_t
        g[sel] = 0.5 * (1.0 + np.cos(np.pi * np.clip((f[sel] - f_t) / (nyq - f_t), 0.0, 1.0)))
    return g
