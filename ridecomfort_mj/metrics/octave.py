"""One-third-octave band r.m.s. values with IEC 61260-1 band filters (ISO 8041-1).

ISO 8041-1:2017 (human-vibration instruments) asks for one-third-octave band analysis
with filters to IEC 61260-1:2014 class 1. The bands are the base-10 series of IEC 61260-1
Eq. 1-3:

    f_m = 10^(x/10) Hz  (the exact mid-band frequency, x integer),
    f_1, f_2 = f_m · G^(∓1/(2b)),   G = 10^(3/10),  b = 3  (bandwidth designator 1/3)

and their nominal labels (IEC 61260-1 Annex E: 0.5, 0.63, 0.8, 1, 1.25, ... 80 Hz). The
whole-body range of ISO 2631-1:1997 (0.5-80 Hz, 6.4.1) is x = -3 ... 19.

Each band filter is a Butterworth band-pass of order 2 × :data:`BUTTERWORTH_ORDER`
between f_1 and f_2 (−3 dB at the band edges; the usual "order 3" realisation of
fractional-octave filters; we have not checked it point by point against the IEC 61260-1
class 1 tolerance mask, which we do not have at hand), run forward only (``sosfilt``, a
causal instrument filter; filtering forward and back would square the magnitude response).
The band r.m.s. skips the first :data:`SETTLE_PERIODS` periods of the band's lower edge
(the filter's start transient; assumed) when the record is long enough, else none.
Bands whose upper edge lies above 0.8 × Nyquist are not computed (no valid filter).

Checks (tests/test_records.py): a sine at a mid-band frequency reads its r.m.s. A/√2 in
its band within 1 %; the band powers of white noise sum to the power inside the bands.
"""

from __future__ import annotations

import math

import numpy as np
from scipy import signal

from ridecomfort_mj.errors import ParameterError

#: Bandwidth designator b (one-third octave).
BANDS_PER_OCTAVE = 3
#: Octave frequency ratio G, base 10 (IEC 61260-1:2014 Eq. 1).
OCTAVE_RATIO = 10**0.3
#: Band indices x of ISO 2631-1's whole-body range (0.5 Hz ... 80 Hz nominal).
WHOLE_BODY_BANDS = tuple(range(-3, 20))
#: Prototype order of the Butterworth band-pass (the band-pass has twice this order).
BUTTERWORTH_ORDER = 3
#: Start transient skipped, in periods of the band's lower edge (assumed).
SETTLE_PERIODS = 5.0
#: Highest upper band edge allowed, as a fraction of the Nyquist frequency (assumed).
NYQUIST_FRACTION = 0.8

_NOMINAL_DECADE = (1.0, 1.25, 1.6, 2.0, 2.5, 3.15, 4.0, 5.0, 6.3, 8.0)


def mid_band(x: int) -> float:
    """Exact mid-band frequency f_m = 10^(x/10) of band index `x` (IEC 61260-1 Eq. 1).

    Parameters
    ----------
    x : int
        Band index (0: 1 Hz, 10: 10 Hz).

    Returns
    -------
    float
        f_m [Hz].

    Examples
    --------
    >>> from ridecomfort_mj.metrics import octave
    >>> octave.mid_band(10), round(octave.mid_band(5), 3), round(octave.mid_band(19), 3)
    (10.0, 3.162, 79.433)
    """
    return 10.0 ** (x / 10.0)


def nominal(x: int) -> float:
    """Nominal mid-band frequency of band `x` (IEC 61260-1 Annex E).

    Parameters
    ----------
    x : int
        Band index.

    Returns
    -------
    float
        The label [Hz]: 0.5, 0.63, 0.8, 1, 1.25, ... 80.

    Examples
    --------
    The whole-body bands of ISO 2631-1 run from 0.5 to 80 Hz (x = -3 ... 19); 10^0.5 Hz is
    labelled 3.15 Hz:

    >>> from ridecomfort_mj.metrics import octave
    >>> [octave.nominal(x) for x in (-3, 0, 5, 19)]
    [0.5, 1.0, 3.15, 80.0]
    """
    decade, k = divmod(x, 10)
    return round(_NOMINAL_DECADE[k] * 10.0**decade, 6)


def band_edges(x: int) -> tuple[float, float]:
    """Lower and upper band-edge frequencies f_1, f_2 = f_m G^(∓1/6) of band `x`.

    Parameters
    ----------
    x : int
        Band index.

    Returns
    -------
    (float, float)
        f_1, f_2 [Hz]; their ratio is G^(1/3) = 10^0.1 (one third of an octave).

    Examples
    --------
    >>> from ridecomfort_mj.metrics import octave
    >>> f1, f2 = octave.band_edges(0)
    >>> round(f1, 3), round(f2, 3), round(f2 / f1, 4)
    (0.891, 1.122, 1.2589)
    """
    fm = mid_band(x)
    r = OCTAVE_RATIO ** (1.0 / (2 * BANDS_PER_OCTAVE))
    return fm / r, fm * r


def band_sos(x: int, fs: float) -> np.ndarray:
    """Second-order sections of band `x`'s Butterworth band-pass at sampling rate `fs`.

    Parameters
    ----------
    x : int
        Band index.
    fs : float
        Sampling rate [Hz].

    Returns
    -------
    ndarray, shape (BUTTERWORTH_ORDER, 6)
        ``scipy.signal.sosfilt`` coefficients.

    Raises
    ------
    ParameterError
        The band's upper edge lies above 0.8 of the Nyquist frequency.

    Examples
    --------
    >>> from ridecomfort_mj.metrics import octave
    >>> octave.band_sos(10, 200.0).shape
    (3, 6)
    >>> octave.band_sos(19, 200.0)
    Traceback (most recent call last):
    ...
    ridecomfort_mj.errors.ParameterError: one-third-octave band 80 Hz needs fs > 222.8 Hz, ...
    """
    f1, f2 = band_edges(x)
    if f2 > NYQUIST_FRACTION * fs / 2:
        raise ParameterError(
            f"one-third-octave band {nominal(x):g} Hz needs fs > "
            f"{2 * f2 / NYQUIST_FRACTION:.4g} Hz, got {fs:g} Hz"
        )
    return signal.butter(BUTTERWORTH_ORDER, [f1, f2], btype="bandpass", fs=fs, output="sos")


def third_octave_rms(x, fs: float, bands=WHOLE_BODY_BANDS) -> dict:
    """Band r.m.s. of `x` in one-third-octave bands.

    Parameters
    ----------
    x : array_like, shape (n,)
        Signal [any unit, e.g. m/s²].
    fs : float
        Sampling rate [Hz].
    bands : iterable of int
        Band indices x (f_m = 10^(x/10) Hz); default ISO 2631-1's 0.5-80 Hz.

    Returns
    -------
    dict
        ``nominal_hz``, ``mid_band_hz``, ``lower_hz``, ``upper_hz`` and ``rms`` (same unit
        as `x`), lists over the bands that fit below 0.8 × Nyquist; ``skipped_hz`` lists
        the nominal frequencies left out for the sampling rate.

    Raises
    ------
    ParameterError
        A signal that is not 1-D or shorter than 2 samples, or a bad sampling rate.

    Examples
    --------
    A 10 Hz sine of amplitude 1 reads its r.m.s. 1/√2 = 0.707 in the 10 Hz band (within
    1 %), little in its neighbours:

    >>> import numpy as np
    >>> from ridecomfort_mj.metrics import octave
    >>> fs = 400.0
    >>> t = np.arange(0.0, 20.0, 1.0 / fs)
    >>> r = octave.third_octave_rms(np.sin(2 * np.pi * 10.0 * t), fs, bands=(9, 10, 11))
    >>> r["nominal_hz"], [round(v, 2) for v in r["rms"]]
    ([8.0, 10.0, 12.5], [0.09, 0.71, 0.09])
    """
    x = np.asarray(x, dtype=float)
    if x.ndim != 1 or x.size < 2:
        raise ParameterError("third_octave_rms needs a 1-D signal of at least 2 samples")
    if not (math.isfinite(fs) and fs > 0):
        raise ParameterError(f"fs must be a positive sampling rate [Hz], got {fs}")
    out: dict[str, list[float]] = {
        "nominal_hz": [],
        "mid_band_hz": [],
        "lower_hz": [],
        "upper_hz": [],
        "rms": [],
        "skipped_hz": [],
    }
    for b in bands:
        f1, f2 = band_edges(b)
        if f2 > NYQUIST_FRACTION * fs / 2:
            out["skipped_hz"].append(nominal(b))
            continue
        y = signal.sosfilt(band_sos(b, fs), x)
        skip = round(SETTLE_PERIODS / f1 * fs)
        if x.size - skip < x.size // 2:
            skip = 0
        out["nominal_hz"].append(nominal(b))
        out["mid_band_hz"].append(mid_band(b))
        out["lower_hz"].append(f1)
        out["upper_hz"].append(f2)
        out["rms"].append(float(np.sqrt(np.mean(y[skip:] ** 2))))
    return out
