"""Road profiles: ISO 8608 random roads, a bump, measured profiles; height under a point.

A road is two tracks, ``z_left(x)`` and ``z_right(x)``, on a uniform grid in the world x
direction (the road's length), centred at ``y = +track/2`` and ``y = -track/2``
(ISO 8855: y to the left). :meth:`RoadProfile.height` gives the height under any point
(x, y): linear in x along each track, linear in y between the tracks and constant beyond
them. Each wheel samples the road at its own current position, so the rear wheels run
over the front wheels' tracks with the delay L/U of Eq. 46 by construction, also when
steering (then with the small lateral offset of the real path).

ISO 8608:2016 displacement PSD (one-sided, spatial frequency n in cycles/m)::

    G_d(n) = G_d(n0) (n / n0)^-w,   n0 = 0.1 cycles/m,   w = 2

Classes A-H are bands of G_d(n0) a factor 4 wide; we use each class's geometric mean
(the value ISO 8608 Table 1 and Annex tabulate as the class "mean"), because it is the
one representative level per class the standard itself names:
A 16, B 64, C 256, D 1024, E 4096, F 16384, G 65536, H 262144 (x 1e-6 m^3).
The class limits (lower, upper) are the geometric means times 1/2 and 2.

Left/right coherence. The spec's roads have independent left and right tracks (the
default here, ``coherence="independent"``). ``coherence="isotropic"`` correlates them with
the isotropic road-surface model of Kamash & Robson (J. Sound Vib. 57(1), 89-100, 1978):
if the surface is statistically isotropic, the 2-D spectrum S(κ) of a profile PSD
G_d(n) ∝ n^-2 (w = 2) is ∝ κ^-3, and integrating it across the road gives the cross-
spectral density of two parallel tracks B apart as a real multiple of the track PSD:

    G_LR(n) / G_d(n) = γ(n) = 2π n B · K1(2π n B)

(K1 the modified Bessel function of the second kind, order 1; from
∫ cos(bm) (n² + m²)^-3/2 dm = 2 (b/n) K1(b n) over the whole line, b = 2πB). γ → 1 for
long waves (n B → 0) and falls to 0.5 at n B = 0.200: with B = 1.615 m the tracks are
half coherent at n = 0.124 cycles/m (8.1 m waves) and at 1 cycle/m γ = 1.6e-4.
:func:`isotropic_coherence` computes γ, ``tests/test_road.py`` checks the integral and the
coherence of synthesised tracks.
"""

from __future__ import annotations

import bisect
import dataclasses
import functools
import os
from collections.abc import Mapping

import numpy as np
from scipy import special

from ridecomfort_mj.errors import ParameterError, did_you_mean
from ridecomfort_mj.io import inputs

#: ISO 8608 reference spatial frequency n0 [cycles/m].
N0 = 0.1
#: ISO 8608 waviness w [-] (the standard's fixed exponent for the classification).
WAVINESS = 2.0
#: ISO 8608 Table 1, geometric mean of G_d(n0) per class [m^3].
ISO8608_CLASS_GD0: Mapping[str, float] = {
    "A": 16e-6,
    "B": 64e-6,
    "C": 256e-6,
    "D": 1024e-6,
    "E": 4096e-6,
    "F": 16384e-6,
    "G": 65536e-6,
    "H": 262144e-6,
}
#: The ISO 8608 class names, "A".."H".
ISO8608_CLASSES: tuple[str, ...] = tuple(ISO8608_CLASS_GD0)
#: The named roads of :func:`make` (the one registry of road names: every command and
#: study checks a road name with :func:`road_name`): name -> what it is. Besides these,
#: :func:`make` reads a measured profile from a path ending in ``.csv``.
ROADS: Mapping[str, str] = {
    **{
        k: f"ISO 8608 class {k} random road, G_d(n0) = {v * 1e6:g}e-6 m^3 (seeded)"
        for k, v in ISO8608_CLASS_GD0.items()
    },
    "bump": "one raised-cosine bump, 0.10 m high and 0.5 m long, across both tracks",
    "flat": "a flat road, z = 0",
}
#: The roads the studies run over: the ISO 8608 classes and the bump.
STUDY_ROADS: tuple[str, ...] = (*ISO8608_CLASSES, "bump")
#: What a road file is, in the errors that allow one.
_FILE_CHOICE = "a FILE.csv with columns x, z_left, z_right [m]"
#: ISO 8608 spatial-frequency band of the classification [cycles/m]
#: (0.011 to 2.83 cycles/m, i.e. wavelengths 90 m down to 0.35 m).
ISO8608_BAND = (0.011, 2.83)
#: Track width used for the two tracks by default [m] (Table 13, w).
DEFAULT_TRACK = 1.615

#: Most points a CSV road profile is resampled onto: 1e7. assumed: the three arrays (x,
#: z_left, z_right) then take 240 MB; 1e7 points at the 0.05 m of an ISO 8608 profile is
#: 500 km of road, so a file that needs more has a spacing no tyre resolves (1 um).
MAX_PROFILE_POINTS = 10_000_000


@dataclasses.dataclass(frozen=True)
class RoadProfile:
    """Two road tracks on a uniform grid.

    Attributes
    ----------
    x : ndarray (n,)
        Distance along the road, world x [m], uniform spacing, increasing.
    z_left, z_right : ndarray (n,)
        Heights of the left (y = +track/2) and right (y = -track/2) tracks [m].
    track : float
        Distance between the two track centrelines [m].
    name : str
        Description, e.g. ``"ISO 8608 class B, seed 0"``.
    """

    x: np.ndarray
    z_left: np.ndarray
    z_right: np.ndarray
    track: float = DEFAULT_TRACK
    name: str = ""

    def __post_init__(self):
        x = np.asarray(self.x, float)
        if x.ndim != 1 or x.size < 2:
            raise ParameterError("road x must be a 1-D array of at least 2 points")
        for k in ("z_left", "z_right"):
            if np.shape(getattr(self, k)) != x.shape:
                raise ParameterError(f"road {k} must have the shape of x {x.shape}")
        if not np.all(np.diff(x) > 0):
            raise ParameterError("road x must be strictly increasing")
        if not (
            np.all(np.isfinite(x))
            and np.all(np.isfinite(self.z_left))
            and np.all(np.isfinite(self.z_right))
        ):
            raise ParameterError("road profile must be finite (no NaN/inf)")
        if not self.track > 0:
            raise ParameterError(f"track must be positive, got {self.track}")

    @property
    def length(self) -> float:
        """Covered length [m]."""
        return float(self.x[-1] - self.x[0])

    def height(self, x, y):
        """Road height under the point(s) (x, y) in world coordinates [m].

        Linear interpolation along each track (clamped at the ends), linear in y between
        the right (y = -track/2) and left (y = +track/2) tracks, constant beyond them.
        """
        x = np.asarray(x, float)
        zl = np.interp(x, self.x, self.z_left)
        zr = np.interp(x, self.x, self.z_right)
        f = np.clip(np.asarray(y, float) / self.track + 0.5, 0.0, 1.0)
        return zr + f * (zl - zr)

    @functools.cached_property
    def _lists(self):
        return (
            np.asarray(self.x, float).tolist(),
            np.asarray(self.z_left, float).tolist(),
            np.asarray(self.z_right, float).tolist(),
        )

    def height_at(self, x: float, y: float) -> float:
        """:meth:`height` for one point in plain floats (the tyre callback's fast path)."""
        xs, zl, zr = self._lists
        if x <= xs[0]:
            hl, hr = zl[0], zr[0]
        elif x >= xs[-1]:
            hl, hr = zl[-1], zr[-1]
        else:
            i = bisect.bisect_right(xs, x) - 1
            w = (x - xs[i]) / (xs[i + 1] - xs[i])
            hl = zl[i] + w * (zl[i + 1] - zl[i])
            hr = zr[i] + w * (zr[i + 1] - zr[i])
        f = y / self.track + 0.5
        f = 0.0 if f < 0.0 else (1.0 if f > 1.0 else f)
        return hr + f * (hl - hr)

    def covers(self, x_min: float, x_max: float) -> bool:
        """True if [x_min, x_max] lies on the profile."""
        return bool(self.x[0] <= x_min and x_max <= self.x[-1])


def flat(
    length: float, *, dx: float = 0.05, x_start: float = -10.0, track: float = DEFAULT_TRACK
) -> RoadProfile:
    """A flat road, z = 0, from `x_start` over `length`.

    Parameters
    ----------
    length : float
        Length [m], > 0.
    dx : float
        Grid spacing [m], > 0.
    x_start : float
        First point [m].
    track : float
        Distance between the two track centrelines [m].

    Returns
    -------
    RoadProfile

    Raises
    ------
    ParameterError
        A length or spacing that is not positive.

    Examples
    --------
    >>> from ridecomfort_mj import road
    >>> r = road.flat(10.0)
    >>> float(r.x[0]), float(r.x[-1]), float(abs(r.z_left).max())
    (-10.0, 0.0, 0.0)
    """
    _check_positive(length=length, dx=dx)
    x = x_start + np.arange(int(np.ceil(length / dx)) + 1) * dx
    z = np.zeros_like(x)
    return RoadProfile(x, z, z.copy(), track, "flat")


def iso8608_psd(n, road_class: str):
    """ISO 8608 displacement PSD G_d(n) = G_d(n0) (n / n0)^-2 of a class.

    Parameters
    ----------
    n : array_like
        Spatial frequency [cycles/m].
    road_class : str
        ``"A"`` .. ``"H"``.

    Returns
    -------
    ndarray
        G_d(n) [m^3] (inf at n = 0).

    Examples
    --------
    Class C: 256e-6 m^3 at n0 = 0.1 cycles/m, a hundred times less a decade higher:

    >>> from ridecomfort_mj import road
    >>> road.iso8608_psd([0.1, 1.0], "C")
    array([2.56e-04, 2.56e-06])
    """
    gd0 = class_gd0(road_class)
    n = np.asarray(n, float)
    with np.errstate(divide="ignore"):
        return gd0 * (n / N0) ** (-WAVINESS)


def road_name(
    text,
    allowed=STUDY_ROADS,
    *,
    what: str = "road",
    files: bool = False,
    error: type[ParameterError] = ParameterError,
) -> str:
    """The canonical name of road `text` among `allowed` (names of :data:`ROADS`).

    An ISO 8608 class comes back in upper case, ``"bump"``/``"flat"`` in lower case; with
    ``files=True`` a path ending in ``.csv`` is returned as given (stripped).

    Parameters
    ----------
    text : str
        What the user wrote.
    allowed : sequence of str
        The names accepted here (default :data:`STUDY_ROADS`).
    what : str
        The option or field named in the error.
    files : bool
        Accept a ``.csv`` path.
    error : type
        The exception raised (a :class:`ParameterError` subclass).

    Returns
    -------
    str
        The canonical name (or the path).

    Raises
    ------
    ParameterError
        Anything else, in one line naming `what`, the bad value, the allowed names and the
        closest of them.

    Examples
    --------
    >>> from ridecomfort_mj import road
    >>> road.road_name(" c "), road.road_name("Bump")
    ('C', 'bump')
    >>> from ridecomfort_mj.errors import ParameterError
    >>> try:
    ...     road.road_name("bmp", what="--road")
    ... except ParameterError as exc:
    ...     print(exc)
    --road must be one of A, B, C, D, E, F, G, H, bump, got 'bmp' (did you mean 'bump'?)
    """
    key = str(text).strip()
    name = key.upper() if key.upper() in ISO8608_CLASS_GD0 else key.lower()
    if name in allowed:
        return name
    if files and key.lower().endswith(".csv"):
        return key
    choices = ", ".join(allowed) + (f" or {_FILE_CHOICE}" if files else "")
    raise error(f"{what} must be one of {choices}, got {text!r}{did_you_mean(key, allowed)}")


def road_names(
    text: str,
    allowed=STUDY_ROADS,
    *,
    what: str = "roads",
    error: type[ParameterError] = ParameterError,
) -> tuple[str, ...]:
    """The canonical names of the comma-separated roads in `text` (see :func:`road_name`).

    Parameters
    ----------
    text : str
        Comma-separated road names.
    allowed, what, error
        As :func:`road_name`.

    Returns
    -------
    tuple of str
        The canonical names, in order.

    Raises
    ------
    ParameterError
        A bad name, or an empty list.

    Examples
    --------
    >>> from ridecomfort_mj import road
    >>> road.road_names("A, c,bump")
    ('A', 'C', 'bump')
    """
    names = tuple(
        road_name(r, allowed, what=what, error=error) for r in str(text).split(",") if r.strip()
    )
    if not names:
        raise error(f"{what} is empty; give comma-separated roads among {', '.join(allowed)}")
    return names


def class_gd0(road_class: str) -> float:
    """G_d(n0) of an ISO 8608 class (the geometric mean of its band, Table 1).

    Parameters
    ----------
    road_class : str
        ``"A"`` .. ``"H"`` (any case).

    Returns
    -------
    float
        G_d(n0) [m^3].

    Raises
    ------
    ParameterError
        Not an ISO 8608 class.

    Examples
    --------
    Each class is 4 times the one before (ISO 8608 Table 1):

    >>> from ridecomfort_mj import road
    >>> road.class_gd0("A"), road.class_gd0("b")
    (1.6e-05, 6.4e-05)
    """
    return ISO8608_CLASS_GD0[road_name(road_class, ISO8608_CLASSES, what="ISO 8608 road class")]


def classify(gd0: float) -> str:
    """ISO 8608 class whose band [mean/2, 2 mean) contains G_d(n0) = `gd0`.

    Parameters
    ----------
    gd0 : float
        G_d(n0) [m^3].

    Returns
    -------
    str
        ``"A"`` .. ``"H"`` (``"H"`` for anything above G's band).

    Examples
    --------
    Class C's band is [128e-6, 512e-6) m^3:

    >>> from ridecomfort_mj import road
    >>> road.classify(300e-6), road.classify(600e-6)
    ('C', 'D')
    """
    for key, mean in ISO8608_CLASS_GD0.items():
        if gd0 < 2.0 * mean:
            return key
    return "H"


#: Left/right track models of :func:`iso8608` (module docstring).
COHERENCE_MODELS = ("independent", "isotropic")


def isotropic_coherence(n, track: float) -> np.ndarray:
    """γ(n) = 2π n B K1(2π n B): normalised cross-spectrum of two parallel tracks.

    The tracks are `track` = B apart on an isotropic w = 2 surface (Kamash & Robson 1978).

    Parameters
    ----------
    n : array_like
        Spatial frequency [cycles/m].
    track : float
        Distance B between the tracks [m].

    Returns
    -------
    ndarray
        γ [-], 1 at n = 0, falling to 0 for wavelengths much shorter than B.

    Examples
    --------
    >>> from ridecomfort_mj import road
    >>> road.isotropic_coherence([0.0, 0.1, 1.0], 1.615).round(3)
    array([1.   , 0.596, 0.   ])
    """
    x = 2.0 * np.pi * np.abs(np.asarray(n, dtype=float)) * track
    with np.errstate(invalid="ignore"):
        g = x * special.k1(np.where(x > 0, x, 1.0))
    return np.where(x > 0, g, 1.0)


def iso8608(
    road_class: str,
    length: float,
    *,
    seed: int = 0,
    dx: float = 0.05,
    x_start: float = -10.0,
    lead_in: float = 10.0,
    fade: float = 10.0,
    n_min: float = 0.01,
    n_max: float | None = None,
    track: float = DEFAULT_TRACK,
    coherence: str = "independent",
) -> RoadProfile:
    """ISO 8608 random road, two independent tracks, seeded and reproducible.

    Each track is a sum of harmonics on the FFT grid of the profile (spacing
    ``dn = 1 / (N dx)``), amplitude ``sqrt(2 G_d(n) dn)`` and independent uniform random
    phases (the "sinusoidal approximation" of ISO 8608 Annex / Cebon's synthesis),
    for ``n_min <= n <= n_max``. Left and right use independent phases by default (as
    the spec; see docs/vehicle.md), so the car is excited in roll and warp too; or the
    isotropic coherence model (``coherence``).

    Parameters
    ----------
    road_class : str
        One of A..H.
    length : float
        Length of the road after ``x_start`` [m]; at least speed x duration + wheelbase.
    seed : int
        Seed of ``numpy.random.default_rng``; the same seed gives the same road.
    dx : float
        Grid spacing [m]; assumed 0.05 m, 7 points per shortest ISO wavelength (0.35 m).
    x_start, lead_in, fade : float
        The road starts at ``x_start`` [m], is flat for ``lead_in`` [m] (the car starts
        in static equilibrium on it) and blends in over ``fade`` [m] with a raised cosine.
    n_min, n_max : float
        Band of the synthesis [cycles/m]; ``n_max`` defaults to the grid's Nyquist
        frequency ``1 / (2 dx)``. assumed n_min = 0.01 (wavelength 100 m, just below the
        ISO band's 0.011).
    track : float
        Distance between the two track centrelines [m].
    coherence : {"independent", "isotropic"}
        Left/right model. ``"isotropic"``: the right track's harmonic k is
        ``γ_k e^{iφ_L,k} + sqrt(1 - γ_k²) e^{iφ_R,k}`` times the amplitude, with γ from
        :func:`isotropic_coherence`; the PSD of each track is unchanged, their cross-
        spectrum is γ G_d. The left track and the random draws are those of
        ``"independent"`` (same seed, same left track).

    Returns
    -------
    RoadProfile

    Raises
    ------
    ParameterError
        An unknown class or coherence model, a length, spacing or band that is not
        positive, a negative lead-in or fade, a seed that is not an integer.

    Examples
    --------
    The PSD of a synthesised class C road, fitted over the ISO band, lands in class C:

    >>> from ridecomfort_mj import road
    >>> r = road.iso8608("C", 400.0, seed=1)
    >>> n, g = road.psd_welch(r, nperseg=1024)
    >>> road.classify(road.fit_gd0(n, g))
    'C'
    """
    if coherence not in COHERENCE_MODELS:
        raise ParameterError(
            f"unknown road coherence {coherence!r}; allowed: {', '.join(COHERENCE_MODELS)}"
        )
    gd0 = class_gd0(road_class)
    _check_positive(length=length, dx=dx, n_min=n_min)
    if lead_in < 0 or fade < 0:
        raise ParameterError("lead_in and fade must be >= 0")
    if not isinstance(seed, (int, np.integer)):
        raise ParameterError(f"seed must be an integer, got {seed!r}")
    npts = int(np.ceil(length / dx)) + 1
    nfft = int(2 ** np.ceil(np.log2(npts)))
    n = np.fft.rfftfreq(nfft, dx)
    dn = n[1] - n[0]
    nmax = 1.0 / (2.0 * dx) if n_max is None else n_max
    band = (n >= n_min) & (n <= nmax)
    amp = np.zeros_like(n)
    amp[band] = np.sqrt(2.0 * gd0 * (n[band] / N0) ** (-WAVINESS) * dn)
    rng = np.random.default_rng(seed)
    phases = [rng.uniform(0.0, 2.0 * np.pi, n.size) for _ in range(2)]
    unit = [np.exp(1j * p) for p in phases]
    if coherence == "isotropic":
        g = isotropic_coherence(n, track)
        unit[1] = g * unit[0] + np.sqrt(np.clip(1.0 - g * g, 0.0, None)) * unit[1]
    tracks = []
    for u in unit:
        spec = amp * u * (nfft / 2.0)
        z = np.fft.irfft(spec, nfft)[:npts]
        tracks.append(z - z.mean())
    x = x_start + np.arange(npts) * dx
    ramp = _ramp(x - x_start, lead_in, fade)
    label = "" if coherence == "independent" else f", {coherence} left/right coherence"
    return RoadProfile(
        x,
        tracks[0] * ramp,
        tracks[1] * ramp,
        track,
        f"ISO 8608 class {road_class.strip().upper()}, seed {seed}{label}",
    )


def bump(
    length: float = 120.0,
    *,
    height: float = 0.10,
    bump_length: float = 0.5,
    position: float = 20.0,
    dx: float = 0.01,
    x_start: float = -10.0,
    track: float = DEFAULT_TRACK,
) -> RoadProfile:
    """A raised-cosine bump across both tracks on a flat road (Sec. 5.7; Fig. 48 missing).

    ``z = height/2 (1 - cos(2 pi (x - position)/bump_length))`` for
    ``position <= x <= position + bump_length``. The default, 0.10 m over 0.5 m (a sharp
    speed-bump-like obstacle, assumed), makes the tyres lose contact at 25 m/s
    (checked in tests/test_vehicle.py), as Sec. 5.7 requires.

    Parameters
    ----------
    length : float
        Length of the road [m].
    height, bump_length, position : float
        The bump's height, length and start [m].
    dx, x_start, track : float
        Grid spacing, first point and track width [m].

    Returns
    -------
    RoadProfile

    Examples
    --------
    The crest, half-way along the bump, is the full height:

    >>> from ridecomfort_mj import road
    >>> b = road.bump()
    >>> round(float(b.height(20.25, 0.0)), 6), round(float(b.z_left.max()), 6)
    (0.1, 0.1)
    """
    _check_positive(length=length, height=height, bump_length=bump_length, dx=dx)
    x = x_start + np.arange(int(np.ceil(length / dx)) + 1) * dx
    xi = (x - position) / bump_length
    z = np.where((xi >= 0) & (xi <= 1), 0.5 * height * (1 - np.cos(2 * np.pi * xi)), 0.0)
    return RoadProfile(
        x,
        z,
        z.copy(),
        track,
        f"bump {height:g} m high, {bump_length:g} m long at x = {position:g} m",
    )


def from_csv(
    path: str | os.PathLike, *, track: float = DEFAULT_TRACK, dx: float | None = None
) -> RoadProfile:
    """Measured profile from a CSV file with columns ``x, z_left, z_right`` in metres.

    An optional first header line (non-numeric) is skipped; ``#`` starts a comment.
    ``x`` must be strictly increasing. The profile is resampled on a uniform grid of
    spacing ``dx`` (default: the median spacing of the file).

    Parameters
    ----------
    path : path
        The CSV file (a regular file of bounded size).
    track : float
        Distance between the two track centrelines [m].
    dx : float, optional
        Spacing of the resampled grid [m].

    Returns
    -------
    RoadProfile

    Raises
    ------
    ParameterError
        A row that is not three finite numbers (naming the file and line), fewer than two
        rows, an x that does not increase, or a grid of more than
        :data:`MAX_PROFILE_POINTS` points.
    """
    path = os.fspath(path)
    rows: list[list[float]] = []
    header_seen = False
    text_lines = inputs.read_text(path, "road profile file").splitlines()
    for lineno, line in enumerate(text_lines, 1):
        text = line.split("#", 1)[0].strip()
        if not text:
            continue
        cells = [c.strip() for c in text.replace(";", ",").split(",")]
        try:
            values = [float(c) for c in cells]
        except ValueError:
            if not rows and not header_seen:
                header_seen = True
                continue  # one header line before the data
            raise ParameterError(
                f"{path}:{lineno}: expected 3 numbers 'x, z_left, z_right' in m, got {text!r}"
            ) from None
        if len(values) != 3:
            raise ParameterError(
                f"{path}:{lineno}: expected 3 columns 'x, z_left, z_right' in m, got {len(values)}"
            )
        if not all(np.isfinite(values)):
            raise ParameterError(f"{path}:{lineno}: non-finite value in {text!r}")
        rows.append(values)
    if len(rows) < 2:
        raise ParameterError(
            f"{path}: need at least 2 rows of 'x, z_left, z_right', got {len(rows)}"
        )
    data = np.array(rows)
    x = data[:, 0]
    if not np.all(np.diff(x) > 0):
        i = int(np.argmin(np.diff(x) > 0))
        raise ParameterError(
            f"{path}: x must be strictly increasing (row {i + 2} has x = {x[i + 1]} after {x[i]})"
        )
    step = float(np.median(np.diff(x))) if dx is None else dx
    _check_positive(dx=step)
    n_points = (x[-1] - x[0]) / step + 1
    if not n_points <= MAX_PROFILE_POINTS:
        raise ParameterError(
            f"{path}: resampling x = {x[0]:g}..{x[-1]:g} m at a spacing of {step:.3g} m gives "
            f"{n_points:.3g} points, more than the {MAX_PROFILE_POINTS:.0e} allowed; give a "
            f"spacing >= {(x[-1] - x[0]) / (MAX_PROFILE_POINTS - 1):.3g} m (resample the file)"
        )
    xu = x[0] + np.arange(int(np.floor((x[-1] - x[0]) / step + 1e-9)) + 1) * step
    return RoadProfile(
        xu,
        np.interp(xu, x, data[:, 1]),
        np.interp(xu, x, data[:, 2]),
        track,
        f"measured profile {os.path.basename(path)}",
    )


def make(spec: str, length: float, *, seed: int = 0, **kwargs) -> RoadProfile:
    """Road from a name of :data:`ROADS` or a path to a ``.csv`` file.

    Parameters
    ----------
    spec : str
        ``"A"``..``"H"`` (ISO 8608), ``"bump"``, ``"flat"`` or ``FILE.csv``.
    length : float
        Length [m] (the bump's road is at least 30 m).
    seed : int
        Seed of an ISO 8608 road.
    **kwargs
        Passed to :func:`iso8608`, :func:`bump`, :func:`flat` or :func:`from_csv`.

    Returns
    -------
    RoadProfile

    Raises
    ------
    ParameterError
        An unknown name; the message lists the allowed choices.

    Examples
    --------
    >>> from ridecomfort_mj import road
    >>> road.make("bump", 10.0).name
    'bump 0.1 m high, 0.5 m long at x = 20 m'
    >>> from ridecomfort_mj.errors import ParameterError
    >>> try:
    ...     road.make("Q", 10.0)
    ... except ParameterError as exc:
    ...     print(exc)
    road must be one of A, B, C, D, E, F, G, H, bump, flat or a FILE.csv with columns ...
    """
    key = road_name(spec, tuple(ROADS), files=True)
    if key in ISO8608_CLASS_GD0:
        return iso8608(key, length, seed=seed, **kwargs)
    if key == "bump":
        return bump(max(length, 30.0), **kwargs)
    if key == "flat":
        return flat(length, **kwargs)
    return from_csv(key, **kwargs)


def psd_welch(road: RoadProfile, *, side: str = "left", nperseg: int = 4096):
    """One-sided displacement PSD of a track by Welch's method.

    Parameters
    ----------
    road : RoadProfile
        The road.
    side : {"left", "right"}
        The track.
    nperseg : int
        Welch segment length [points].

    Returns
    -------
    n : ndarray
        Spatial frequency [cycles/m].
    G_d : ndarray
        PSD [m^3].
    """
    from scipy.signal import welch

    z = road.z_left if side == "left" else road.z_right
    dx = float(road.x[1] - road.x[0])
    n, g = welch(z, fs=1.0 / dx, nperseg=min(nperseg, z.size))
    return n, g


def fit_gd0(n, gd):
    """Least-squares fit of G_d(n0) in log space with w = 2 over the ISO band.

    Parameters
    ----------
    n : array_like
        Spatial frequency [cycles/m].
    gd : array_like
        PSD at `n` [m^3].

    Returns
    -------
    float
        G_d(n0) [m^3] (see :func:`iso8608` for an example).
    """
    n = np.asarray(n)
    sel = (n >= ISO8608_BAND[0]) & (n <= ISO8608_BAND[1])
    return float(np.exp(np.mean(np.log(gd[sel] * (n[sel] / N0) ** WAVINESS))))


def add_heightfield(
    spec,
    road: RoadProfile,
    *,
    x_range: tuple[float, float] | None = None,
    half_width: float = 2.0,
    max_cols: int = 4000,
    nrow: int = 41,
    name: str = "road",
    ground: float = -0.25,
) -> None:
    """Add the road as a visual height field (no collision) to an ``MjSpec``.

    The height field spans ``x_range`` (default: the whole profile) and +-``half_width``
    laterally; heights come from :meth:`RoadProfile.height`, subsampled to at most
    ``max_cols`` columns; its base reaches down to ``ground`` [m] (the scene's visual
    ground plane). The element names are ``<name>`` (hfield asset) and ``<name>_geom``.
    Call before ``spec.compile()``.

    Parameters
    ----------
    spec : mujoco.MjSpec
        The model being built (changed in place).
    road : RoadProfile
        The road drawn.
    x_range : (float, float), optional
        Extent along x [m].
    half_width : float
        Lateral half-width [m].
    max_cols, nrow : int
        Grid size of the height field.
    name : str
        Element name prefix.
    ground : float
        Height of the visual ground plane [m].
    """
    import mujoco

    x0, x1 = (road.x[0], road.x[-1]) if x_range is None else x_range
    ncol = int(min(max_cols, max(2, np.ceil((x1 - x0) / (road.x[1] - road.x[0])) + 1)))
    xs = np.linspace(x0, x1, ncol)
    ys = np.linspace(-half_width, half_width, nrow)
    z = road.height(xs[None, :], ys[:, None])  # (nrow, ncol): rows along y
    zmin, zmax = float(z.min()), float(z.max())
    span = max(zmax - zmin, 1e-4)
    base = max(zmin - ground, 0.01)  # slab from the lowest point down to the ground [m]
    spec.add_hfield(
        name=name,
        nrow=nrow,
        ncol=ncol,
        size=[(x1 - x0) / 2, half_width, span, base],
        userdata=((z - zmin) / span).ravel().tolist(),
    )
    spec.worldbody.add_geom(
        name=f"{name}_geom",
        type=mujoco.mjtGeom.mjGEOM_HFIELD,
        hfieldname=name,
        pos=[(x0 + x1) / 2, 0.0, zmin],
        contype=0,
        conaffinity=0,
        group=0,
        rgba=[0.35, 0.35, 0.38, 1],
    )


def _ramp(s, lead_in, fade):
    """0 before ``lead_in``, raised cosine to 1 over ``fade``, then 1."""
    if fade <= 0:
        return (s >= lead_in).astype(float)
    xi = np.clip((s - lead_in) / fade, 0.0, 1.0)
    return 0.5 * (1 - np.cos(np.pi * xi))


def _check_positive(**values):
    for key, val in values.items():
        if not (np.isfinite(val) and val > 0):
            raise ParameterError(f"{key} must be a positive number, got {val!r}")
