"""Vertical absorbed power (Pradko & Lee, US Army ride method).

Method
------
Pradko and Lee (1966, SAE 660139 "Vibration comfort criteria"; and their US Army TACOM
reports) model the seated human as a linear system and rate a ride by the mean power the
body absorbs. For a vertical seat acceleration with r.m.s. spectral components a_k at
frequencies f_k the average absorbed power is

    P = Σ_k K(f_k) a_k²                                                   [W]

with K(f) [W/(m/s²)²] the absorbed-power coefficient curve. The US Army's time-domain
implementation (Lins 1972, US Army TACOM; the ride method of US Army TOP 1-1-014 "Ride
Dynamics", 2005 — both known to us from secondary sources, not read here) realises
K(f) = |H_P(j2πf)|² as an analog filter H_P and takes P = mean(y²), y = H_P · a.
The Army's ride-limiting criterion is P = 6 W at the driver's seat.

Filter used here
----------------
The vertical filter is the one implemented in Project Chrono (BSD-3-Clause),
``src/chrono/utils/ChFilters.cpp``, class ``ChAbsorbed_Power_Vertical``: a third-order
bilinear-transform filter whose input is the vertical acceleration in ft/s² and whose
output squared and time-averaged is the absorbed power in W (``ChISO2631_Vibration_
SeatCushionLogger::GetAbsorbedPowerVertical``). Inverting its bilinear coefficients gives
the analog form

    H_ft(s) = 14.5 s (s + 44) / ((s + 63)(s² + 24 s + 750))      [W^½ / (ft/s²)]

(a body resonance at √750 = 27.4 rad/s = 4.36 Hz with ζ = 0.44; a zero at 0 and 44 rad/s,
a pole at 63 rad/s). With a in m/s², H = 3.2808 · H_ft. The coefficient curve is
K(f) = |H(j2πf)|² peaks at 2.24 W/(m/s²)² near 4.5 Hz, so 6 W is reached by 1.64 m/s² r.m.s.
of a 4.5 Hz sinusoid. Chrono does not cite its source in the code; that it reproduces the Lins /
TOP 1-1-014 filter is our assumption, not verified against those documents.
:func:`absorbed_power` evaluates the steady-state mean square in the frequency domain
(Chrono integrates the filter output from rest; the two differ only by the start transient).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy import fft as sp_fft

from ridecomfort_mj.errors import ParameterError

#: Ride-limiting absorbed power at the seat [W]; Pradko & Lee / US Army ride criterion
#: (the "6 W" limit quoted throughout the vehicle-mobility literature).
COMFORT_LIMIT_W = 6.0


@dataclass(frozen=True)
class AbsorbedPowerFilter:
    """Analog filter H_P(s) with |H_P(j2πf)|² = K(f) [W/(m/s²)²].

    Attributes
    ----------
    b, a : tuple of float
        Numerator and denominator in descending powers of s [rad/s]; input acceleration
        [m/s²], output y with mean(y²) in W.
    source : str
        Publication the coefficients come from (required).
    """

    b: tuple[float, ...]
    a: tuple[float, ...]
    source: str

    def response(self, f) -> np.ndarray:
        """H_P(j2πf) at frequencies ``f`` [Hz]."""
        s = 2j * math.pi * np.asarray(f, dtype=float)
        return np.polyval(self.b, s) / np.polyval(self.a, s)


#: ft -> m, exact (international foot = 0.3048 m).
FT_PER_M = 1.0 / 0.3048

#: Vertical absorbed-power filter for accelerations in m/s² (module docstring):
#: 3.2808 · 14.5 s (s + 44) / ((s + 63)(s² + 24 s + 750)), from Project Chrono
#: ChAbsorbed_Power_Vertical (ChFilters.cpp) with its ft/s² input converted to m/s².
VERTICAL_FILTER = AbsorbedPowerFilter(
    b=(FT_PER_M * 14.5, FT_PER_M * 14.5 * 44.0, 0.0),
    a=tuple(np.polymul([1.0, 63.0], [1.0, 24.0, 750.0]).tolist()),
    source="Project Chrono src/chrono/utils/ChFilters.cpp, ChAbsorbed_Power_Vertical (ft/s² input)",
)
DEFAULT_VERTICAL_FILTER: AbsorbedPowerFilter | None = VERTICAL_FILTER


def absorbed_power(
    a_z, fs: float, filt: AbsorbedPowerFilter | None = DEFAULT_VERTICAL_FILTER
) -> float:
    """Average vertical absorbed power P = mean(y²), y = H_P · a_z.

    Evaluated in the frequency domain (P = Σ_k |H_P(j2πf_k)|² a_rms,k², the steady-state
    value of the filter output's mean square; the mean of a_z is removed).

    Parameters
    ----------
    a_z : array_like, shape (n,)
        Unweighted vertical seat acceleration [m/s²].
    fs : float
        Sampling rate [Hz].
    filt : AbsorbedPowerFilter
        The absorbed-power filter, default :data:`VERTICAL_FILTER`.

    Returns
    -------
    float
        P [W].

    Raises
    ------
    ParameterError
        No filter, or a signal that is not finite, 1-D and at least 2 samples long.

    Examples
    --------
    1 m/s² r.m.s. at 4.5 Hz, near the curve's peak K = 2.24 W/(m/s²)², absorbs 2.24 W; the
    6 W ride limit is passed at 1.64 m/s² (module docstring):

    >>> import numpy as np
    >>> from ridecomfort_mj.metrics import absorbed_power
    >>> fs = 200.0
    >>> t = np.arange(0.0, 10.0, 1.0 / fs)
    >>> a_z = np.sqrt(2.0) * np.sin(2 * np.pi * 4.5 * t)  # 1 m/s² r.m.s. at 4.5 Hz
    >>> round(absorbed_power.absorbed_power(a_z, fs), 2)
    2.24
    >>> absorbed_power.exceeds_comfort_limit(absorbed_power.absorbed_power(1.64 * a_z, fs))
    True
    """
    if filt is None:
        raise ParameterError(
            "no absorbed-power filter given: pass an AbsorbedPowerFilter with its "
            "published source (see ridecomfort_mj.metrics.absorbed_power)"
        )
    return absorbed_power_spectral(a_z, fs, lambda f: np.abs(filt.response(f)) ** 2)


def absorbed_power_spectral(
    a_z, fs: float, coefficient: Callable[[np.ndarray], np.ndarray]
) -> float:
    """P = Σ_k K(f_k) a_rms,k² over the one-sided DFT lines of ``a_z``.

    Parameters
    ----------
    a_z : array_like, shape (n,)
        Vertical acceleration [m/s²].
    fs : float
        Sampling rate [Hz].
    coefficient : callable
        K(f) [W/(m/s²)²] for an array of frequencies [Hz].

    Returns
    -------
    float
        P [W].

    Raises
    ------
    ParameterError
        A signal that is not finite, 1-D and at least 2 samples long.

    Examples
    --------
    With K = 1 the sum is the signal's variance (Parseval), 1 (m/s²)² here:

    >>> import numpy as np
    >>> from ridecomfort_mj.metrics import absorbed_power
    >>> fs = 200.0
    >>> t = np.arange(0.0, 10.0, 1.0 / fs)
    >>> a_z = np.sqrt(2.0) * np.sin(2 * np.pi * 4.5 * t)  # 1 m/s² r.m.s. at 4.5 Hz
    >>> round(absorbed_power.absorbed_power_spectral(a_z, fs, np.ones_like), 6)
    1.0
    """
    x = np.asarray(a_z, dtype=float)
    if x.ndim != 1 or x.size < 2 or not np.all(np.isfinite(x)):
        raise ParameterError("a_z must be a finite 1-D array with at least 2 samples")
    n = x.size
    X = sp_fft.rfft(x - x.mean())
    f = sp_fft.rfftfreq(n, d=1.0 / fs)
    ms = 2.0 * np.abs(X) ** 2 / n**2
    ms[0] = 0.0
    if n % 2 == 0:
        ms[-1] /= 2.0
    return float(np.sum(np.asarray(coefficient(f), dtype=float) * ms))


def exceeds_comfort_limit(power_w: float) -> bool:
    """Whether an absorbed power exceeds the 6 W ride limit (:data:`COMFORT_LIMIT_W`).

    Parameters
    ----------
    power_w : float
        Absorbed power [W].

    Returns
    -------
    bool
        True above 6 W.

    Examples
    --------
    >>> from ridecomfort_mj.metrics import absorbed_power
    >>> absorbed_power.exceeds_comfort_limit(5.9), absorbed_power.exceeds_comfort_limit(6.1)
    (False, True)
    """
    return bool(power_w > COMFORT_LIMIT_W)
