"""VDI 2057:1987 K value (spec Eq. 78–79, Table 15).

Edition
-------
The K value with the vertical-seated weighting K_z = 10 √f · a (1–4 Hz), 20 a (4–8 Hz),
160 a / f (8–80 Hz) and the verbal scale 0.1 / 0.25 / 0.63 / 1.6 / 4 / 10 / 25 / 63 belongs
to the **withdrawn** guideline VDI 2057 Blatt 1–3:1987 (first published 1963). VDI 2057
Blatt 1:2002 replaced the 1987 edition and dropped K in favour of ISO 2631-1's weighted
r.m.s. a_w ("der Wegfall des K-Wertes zugunsten des Effektivwertes der frequenzbewerteten
Beschleunigung awT", Landesamt für Arbeitsschutz Brandenburg on VDI 2057 Blatt 1:2002);
its revision VDI 2057 Blatt 1:2017 kept the 2002 method and defines no K either. Every K
printed by this package is therefore labelled :data:`EDITION`. In the 1987 guideline the
K curve *is* the frequency weighting: it multiplies the r.m.s. acceleration of each
frequency component of the unweighted signal, and components combine as a root sum of
squares.

Forms
-----
:func:`k_value` follows that guideline reading: K = [Σ_k (W_K(f_k) a_rms,k)²]^½ over the
components between 1 and 80 Hz, with a_rms,k the r.m.s. of the k-th Fourier component of
the *unweighted* acceleration. For a sinusoid of amplitude A at f: K = W_K(f) A/√2.

:func:`k_value_dissertation` is spec Eq. 78–79: the signal is first weighted with Wk
(Eq. 74 filter by default), then K_z(f) = W_K(f) A_z(f) is integrated over 1–80 Hz. Two
readings of that integral (:data:`K_FORMS`):

* ``"spectral"`` (default): A_z(f) is the amplitude spectral density √G(f) of the weighted
  signal [m s⁻² Hz^-½] and the integral a spectral integral with its Δf,
  K = Σ_k W_K(f_k) √G(f_k) Δf ≈ ∫ W_K √G df [m s⁻² Hz^½], with G the one-sided
  periodogram on the record's DFT grid (Δf = 1/T). For a stationary random signal it does
  not depend on the record length T (its expectation is √(π/4) ∫ W_K √G_true df for a
  Gaussian record: a periodogram line's amplitude is Rayleigh distributed). A pure
  sinusoid, whose spectrum is a line, reads W_K a_rms √Δf and falls like 1/√T.
* ``"line_sum"``: A_z(f) is the r.m.s. amplitude of each DFT line and the integral their
  plain sum, K = Σ_k W_K(f_k) a_rms,k (the reading of earlier releases). A sinusoid reads
  W_K(f) a_rms whatever T, but for a broadband random signal the number of lines grows like
  T while each line's amplitude falls like 1/√T, so K grows like √T. The two are tied:
  K_spectral = K_line_sum · √Δf.

Both double-weight (Wk and the K curve), as the spec writes.
"""

from __future__ import annotations

import numpy as np
from scipy import fft as sp_fft

from ridecomfort_mj.errors import ParameterError
from ridecomfort_mj.metrics.weighting import apply_weighting

#: Frequency range of the K weighting [Hz]; spec Eq. 78–79 (VDI 2057:1987).
K_BAND = (1.0, 80.0)

#: The edition whose K value (weighting and Table 15 scale) is computed here: withdrawn,
#: replaced by VDI 2057 Blatt 1:2002 (and its 2017 revision), which define no K.
EDITION = "VDI 2057:1987 (withdrawn)"

#: Readings of spec Eq. 79's integral (module docstring); the first is the default.
K_FORMS = ("spectral", "line_sum")
DEFAULT_K_FORM = K_FORMS[0]

#: Units of the readings: the guideline K and the line sum are r.m.s.-like [m/s²] read as
#: a number; the spectral integral carries the √Hz of its density and its Δf.
K_UNITS = {"guideline": "-", "spectral": "m s^-2 Hz^0.5", "line_sum": "-"}

#: Verbal scale of spec Table 15: K up to each bound -> description. The spec's English
#: labels are kept verbatim; "It feels good" at 1.6 reads like a mistranslation of the old
#: guideline's "gut spürbar" (easily perceptible) — noted, not changed.
TABLE_15 = (
    (0.1, "There is no oscillation"),
    (0.25, "The first sensations appear"),
    (0.63, "Minimum level of sensations"),
    (1.6, "It feels good"),
    (4.0, 'Oscillations feel "strong"'),
    (10.0, "Very strong level of perception"),
    (25.0, "Very strong level of perception"),
    (63.0, "Very strong level of perception"),
)


def k_weighting(f) -> np.ndarray:
    """K weighting W_K(f) of spec Eq. 78 (vertical, seated, VDI 2057:1987).

    Parameters
    ----------
    f : array_like
        Frequencies [Hz].

    Returns
    -------
    ndarray
        W_K [-], shape of `f`: 10 √f on 1-4 Hz, 20 on 4-8 Hz, 160 / f on 8-80 Hz, 0 outside.

    Examples
    --------
    The three pieces meet at 4 Hz (10 √4 = 20) and at 8 Hz (160 / 8 = 20):

    >>> from ridecomfort_mj.metrics import vdi2057
    >>> vdi2057.k_weighting([1.0, 4.0, 8.0, 16.0, 100.0])
    array([10., 20., 20., 10.,  0.])
    """
    f = np.asarray(f, dtype=float)
    w = np.zeros_like(f)
    lo = (f >= 1.0) & (f < 4.0)
    mid = (f >= 4.0) & (f <= 8.0)
    hi = (f > 8.0) & (f <= 80.0)
    w[lo] = 10.0 * np.sqrt(f[lo])
    w[mid] = 20.0
    w[hi] = 160.0 / f[hi]
    return w


def _rms_lines(x, fs: float) -> tuple[np.ndarray, np.ndarray]:
    """Frequencies [Hz] and r.m.s. amplitude of each one-sided DFT line [unit of x]."""
    x = np.asarray(x, dtype=float)
    if x.ndim != 1 or x.size < 2:
        raise ParameterError("signal must be a 1-D array with at least 2 samples")
    n = x.size
    X = sp_fft.rfft(x - x.mean())
    f = sp_fft.rfftfreq(n, d=1.0 / fs)
    amp = np.abs(X) / n * np.sqrt(2.0)
    amp[0] = 0.0
    if n % 2 == 0:
        amp[-1] = np.abs(X[-1]) / n
    return f, amp


def k_value(a_z, fs: float) -> float:
    """K value of an unweighted vertical acceleration, guideline form [-].

    K = [Σ_k (W_K(f_k) a_rms,k)²]^½ over DFT lines in 1–80 Hz (the VDI 2057:1987 reading).

    Parameters
    ----------
    a_z : array_like, shape (n,)
        Unweighted vertical seat acceleration [m/s²].
    fs : float
        Sampling rate [Hz].

    Returns
    -------
    float
        K [-] (a weighted r.m.s. acceleration read as a number; :data:`EDITION`).

    Raises
    ------
    ParameterError
        A signal that is not 1-D or has fewer than 2 samples.

    Examples
    --------
    A sinusoid of amplitude A at f reads K = W_K(f) A / √2: 0.1 m/s² at 6 Hz (W_K = 20)
    gives √2 = 1.414, "It feels good" in Table 15:

    >>> import numpy as np
    >>> from ridecomfort_mj.metrics import vdi2057
    >>> fs = 200.0
    >>> t = np.arange(0.0, 10.0, 1.0 / fs)
    >>> a_z = 0.1 * np.sin(2 * np.pi * 6.0 * t)
    >>> K = vdi2057.k_value(a_z, fs)
    >>> round(K, 4), vdi2057.interpret_k(K)
    (1.4142, 'It feels good')
    """
    f, amp = _rms_lines(a_z, fs)
    return float(np.sqrt(np.sum((k_weighting(f) * amp) ** 2)))


def k_value_dissertation(
    a_z,
    fs: float,
    *,
    form: str = DEFAULT_K_FORM,
    variant: str = "dissertation",
    method: str = "fft",
    f_max: float | None = None,
) -> float:
    """Spec Eq. 78–79: Wk-weight ``a_z``, then integrate W_K(f) A_z(f) over 1–80 Hz.

    Parameters
    ----------
    a_z : array_like, shape (n,)
        Unweighted vertical acceleration [m/s²]; it is weighted with Wk of ``variant``.
    fs : float
        Sampling rate [Hz].
    form : {"spectral", "line_sum"}
        Reading of the integral (module docstring): the spectral integral of the amplitude
        spectral density, independent of the record length for a stationary random signal
        (default), or the plain sum of DFT-line r.m.s. amplitudes (grows like √T).
    variant : str
        Wk variant, default the spec's Eq. 74 (``"dissertation"``).
    method, f_max
        See :func:`ridecomfort_mj.metrics.weighting.apply_weighting`.

    Returns
    -------
    float
        K_VDI [m s⁻² Hz^½ for ``"spectral"``, read as a number for ``"line_sum"``].

    Raises
    ------
    ParameterError
        For an unknown ``form``.

    Examples
    --------
    The two readings are tied by K_spectral = K_line_sum · √Δf, with Δf = 1/T = 0.1 Hz here:

    >>> import numpy as np
    >>> from ridecomfort_mj.metrics import vdi2057
    >>> fs = 200.0
    >>> t = np.arange(0.0, 10.0, 1.0 / fs)
    >>> a_z = 0.1 * np.sin(2 * np.pi * 6.0 * t)
    >>> spectral = vdi2057.k_value_dissertation(a_z, fs)
    >>> line_sum = vdi2057.k_value_dissertation(a_z, fs, form="line_sum")
    >>> round(spectral, 4), round(line_sum * 0.1**0.5, 4)
    (0.6052, 0.6052)
    """
    if form not in K_FORMS:
        raise ParameterError(f"unknown VDI 2057 K form {form!r}; available: {list(K_FORMS)}")
    A_z = apply_weighting(a_z, fs, "Wk", variant=variant, method=method, f_max=f_max)
    return k_spectral_eq79(A_z, fs) if form == "spectral" else k_sum_eq79(A_z, fs)


def k_spectral_eq79(A_z, fs: float) -> float:
    """Eq. 78–79 on an already weighted signal as a spectral integral.

    K = Σ_k W_K(f_k) √G(f_k) Δf over the DFT lines in 1–80 Hz, with G(f_k) = a_rms,k² / Δf
    the one-sided periodogram [(m/s²)²/Hz] and Δf = fs / n = 1/T the line spacing [Hz].

    Parameters
    ----------
    A_z : array_like, shape (n,)
        Weighted vertical acceleration [m/s²].
    fs : float
        Sampling rate [Hz].

    Returns
    -------
    float
        K [m s⁻² Hz^½].

    Examples
    --------
    A sinusoid, one spectral line, reads W_K a_rms √Δf: 20 · 0.0707 · √0.1 = 0.4472:

    >>> import numpy as np
    >>> from ridecomfort_mj.metrics import vdi2057
    >>> fs = 200.0
    >>> t = np.arange(0.0, 10.0, 1.0 / fs)
    >>> a_z = 0.1 * np.sin(2 * np.pi * 6.0 * t)
    >>> round(vdi2057.k_spectral_eq79(a_z, fs), 4)
    0.4472
    """
    f, amp = _rms_lines(A_z, fs)
    df = fs / np.asarray(A_z).size
    psd = amp**2 / df
    return float(np.sum(k_weighting(f) * np.sqrt(psd)) * df)


def k_sum_eq79(A_z, fs: float) -> float:
    """Eq. 78–79 on an already weighted signal, line-sum reading: Σ_k W_K(f_k) A_z,rms(f_k).

    The sum runs over every DFT line in 1–80 Hz, so spectral leakage (a filter's start
    transient, a frequency between lines) adds to it; for a periodic signal with whole
    periods in the record it equals Σ_i W_K(f_i) A_i/√2 over its harmonics.

    Parameters
    ----------
    A_z : array_like, shape (n,)
        Weighted vertical acceleration [m/s²].
    fs : float
        Sampling rate [Hz].

    Returns
    -------
    float
        K [-].

    Examples
    --------
    One harmonic, 0.1 m/s² at 6 Hz: 20 · 0.1 / √2 = 1.4142:

    >>> import numpy as np
    >>> from ridecomfort_mj.metrics import vdi2057
    >>> fs = 200.0
    >>> t = np.arange(0.0, 10.0, 1.0 / fs)
    >>> a_z = 0.1 * np.sin(2 * np.pi * 6.0 * t)
    >>> round(vdi2057.k_sum_eq79(a_z, fs), 4)
    1.4142
    """
    f, amp = _rms_lines(A_z, fs)
    return float(np.sum(k_weighting(f) * amp))


def interpret_k(K: float) -> str:
    """Verbal description of a K value from spec Table 15 (K up to each listed bound).

    Parameters
    ----------
    K : float
        K value, >= 0.

    Returns
    -------
    str
        The label of the first bound of :data:`TABLE_15` that K does not exceed.

    Raises
    ------
    ParameterError
        A negative or NaN K.

    Examples
    --------
    >>> from ridecomfort_mj.metrics import vdi2057
    >>> vdi2057.interpret_k(0.2), vdi2057.interpret_k(100.0)
    ('The first sensations appear', 'Above the range of Table 15 (K > 63)')
    """
    if not (K >= 0):
        raise ParameterError(f"K must be non-negative, got {K!r}")
    for bound, label in TABLE_15:
        if K <= bound:
            return label
    return "Above the range of Table 15 (K > 63)"
