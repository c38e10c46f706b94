"""Welch spectra, the one home: PSD, cross-spectrum, H1 transfer function and coherence.

Every spectral estimate of the package (the evaluation's seat transmissibility, the ride
report's PSD, transmissibility and apparent-mass figures, the metrics figures' PSDs, the
timestep check's transmissibility and band r.m.s.) is computed here with one rule: Welch
averaging, Hann window, 50 % overlap, mean removed, one-sided densities.

Segment rule (:func:`segment_length`)
-------------------------------------
A segment is :data:`SEGMENT_S` = 2 s, or half the record when the record is shorter than
4 s (then 3 segments with the 50 % overlap). Reason: the lowest frequency the package
reads off a spectrum is 0.5 Hz (the lower edge of the ISO 2631-1 Wk/Wd/Wc range and of the
transmissibility bands, ``BAND = (0.5, 20)`` Hz), so the bin spacing ``1/T_seg`` must be
0.5 Hz: a 2 s segment. Longer records only add averages (variance falls as 1/n_avg).

Decided by measurement (``/tmp`` script in the helper report of issue 20): H1 of a known
base-excited single-degree-of-freedom seat (f_n = 4 Hz, ζ = 0.3, exact peak |H| = 1.995)
from white noise with 20 % output noise, 200 records per length at 500 Hz. Largest error
of |H1| over 0.5-20 Hz relative to the peak (mean of 200), peak |H1| (mean ± s.d.):

=========  ==========================  ===========================
record     this rule (2 s or half)     runner-up (2 s or a quarter)
=========  ==========================  ===========================
3 s        0.143, peak 1.92 ± 0.16     0.223, peak 1.64 ± 0.15
5 s        0.101, peak 1.94 ± 0.10     0.130, peak 1.83 ± 0.11
≥ 8 s      same segments (2 s): identical numbers
=========  ==========================  ===========================

The runner-up (at least 7 averages; used by ``metrics/spectral.py`` and ``report.py``
before) widens the bins of a short record (1.33 Hz at 3 s), which smears the resonance
(peak 18 % low at 3 s) and biases the coherence low (0.910 against 0.981 at 3 s; this
rule 0.971); with 100 % output noise (true coherence about 0.88 over 1-10 Hz) this
rule's coherence at 3 s is 0.885 (3 averages, biased high by 0.007), the runner-up's
0.832. The runner-up is :func:`segment_length` with ``min_averages=7``.

``H1(f) = G_xy / G_xx`` with x the input (floor, seat track) and y the output (seat, body):
the H1 form rejects noise on the output channel; coherence ``γ² = |G_xy|² / (G_xx G_yy)``.
This is the estimate of ISO 10326-1:2016's seat transmissibility (seat-pad over platform
acceleration spectra). scipy's ``csd(x, y)`` is ``conj(X) Y``, so ``G_xy / G_xx = Y / X``.

Examples
--------
>>> import numpy as np
>>> t = np.arange(2000) / 100.0
>>> x = np.sin(2 * np.pi * 5 * t) + 0.1 * np.cos(2 * np.pi * 13 * t)
>>> f, h, coh = transmissibility(t, x, 2.0 * x)
>>> k = int(np.argmin(np.abs(f - 5.0)))  # the 5 Hz bin
>>> round(float(f[1]), 9), round(float(h[k]), 6), round(float(coh[k]), 6)
(0.5, 2.0, 1.0)
"""

from __future__ import annotations

import numpy as np
from scipy import signal

from ridecomfort_mj.errors import ParameterError

#: Welch segment length [s]: 0.5 Hz bins (module docstring).
SEGMENT_S = 2.0
#: Fewest samples per segment: below it a spectrum is refused (too short a record).
MIN_SEGMENT = 8


def sampling_rate(t) -> float:
    """Sampling rate [Hz] of the time base `t` [s] (median step: robust to rounding)."""
    t = np.asarray(t, float)
    if t.size < 2:
        raise ParameterError(f"a spectrum needs a time base of 2 samples or more, got {t.size}")
    return 1.0 / float(np.median(np.diff(t)))


def segment_length(fs: float, n: int, *, min_averages: int = 3) -> int:
    """Welch segment [samples] for `n` samples at `fs` [Hz] (module docstring).

    Parameters
    ----------
    fs : float
        Sampling rate [Hz].
    n : int
        Record length [samples].
    min_averages : int
        Fewest 50 %-overlapping segments: 3 (the rule: half the record), or 7 (the
        runner-up: a quarter of the record).

    Returns
    -------
    int
        ``min(round(SEGMENT_S * fs), 2 n / (min_averages + 1))``.

    Examples
    --------
    >>> segment_length(400.0, 4800), segment_length(400.0, 1200)
    (800, 600)
    >>> segment_length(400.0, 1200, min_averages=7)
    300
    """
    m = min(round(SEGMENT_S * fs), (2 * int(n)) // (min_averages + 1))
    if m < MIN_SEGMENT:
        raise ParameterError(
            f"record too short for a spectrum: {n} samples at {fs:g} Hz give a Welch "
            f"segment of {m} samples; need at least {MIN_SEGMENT} ({MIN_SEGMENT * 2} samples)"
        )
    return m


def psd(t, x) -> tuple[np.ndarray, np.ndarray]:
    """(f [Hz], one-sided PSD G_xx [unit²/Hz]) of the mean-removed `x` on time base `t`.

    Examples
    --------
    >>> import numpy as np
    >>> t = np.arange(4000) / 200.0
    >>> f, g = psd(t, np.sqrt(2) * np.sin(2 * np.pi * 10 * t))
    >>> round(float(np.sum(g) * (f[1] - f[0])), 3)  # the variance, 1
    1.0
    """
    fs = sampling_rate(t)
    x = np.asarray(x, float)
    return signal.welch(x - np.mean(x), fs=fs, nperseg=segment_length(fs, x.size))


def cross_spectra(t, x, y):
    """(f [Hz], G_xx, G_xy, coherence γ²) of the mean-removed `x`, `y` on time base `t`."""
    fs = sampling_rate(t)
    n = segment_length(fs, np.size(x))
    x = np.asarray(x, float) - np.mean(x)
    y = np.asarray(y, float) - np.mean(y)
    f, gxx = signal.welch(x, fs=fs, nperseg=n)
    _, gxy = signal.csd(x, y, fs=fs, nperseg=n)
    _, coh = signal.coherence(x, y, fs=fs, nperseg=n)
    return f, gxx, gxy, coh


def transmissibility(t, x, y) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(f [Hz], |H1| [-], coherence [-]) of output `y` over input `x`."""
    f, gxx, gxy, coh = cross_spectra(t, x, y)
    with np.errstate(divide="ignore", invalid="ignore"):
        h = np.abs(gxy) / gxx
    return f, h, coh


def transfer_magnitude(t, x, y, freqs) -> np.ndarray:
    """|H1| of `y` over `x` interpolated (linearly) at `freqs` [Hz]: the timestep check's
    transmissibility on a fixed frequency grid.

    Examples
    --------
    >>> import numpy as np
    >>> t = np.arange(1000) / 100.0
    >>> x = np.random.default_rng(0).standard_normal(t.size)
    >>> np.round(transfer_magnitude(t, x, 3.0 * x, [1.0, 2.25]), 9).tolist()
    [3.0, 3.0]
    """
    f, h, _coh = transmissibility(t, x, y)
    return np.interp(np.asarray(freqs, float), f, h)


def apparent_mass(t, acc, force) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(f [Hz], M(f) complex [kg], coherence [-]) of `force` [N] over `acc` [m/s²]."""
    f, gaa, gaf, coh = cross_spectra(t, acc, force)
    with np.errstate(divide="ignore", invalid="ignore"):
        m = gaf / gaa  # csd(x, y) is conj(X) Y: M = G_aF / G_aa = F / a
    return f, m, coh


__all__ = [
    "MIN_SEGMENT",
    "SEGMENT_S",
    "apparent_mass",
    "cross_spectra",
    "psd",
    "sampling_rate",
    "segment_length",
    "transfer_magnitude",
    "transmissibility",
]
