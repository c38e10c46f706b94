"""Measured records in: CSV, MATLAB ``.mat``, TDMS and MDF, with a channel map and units.

A test record names its channels as the logger did (``Time``, ``SeatPad_Z``, ...) and in
the logger's units (often g). :func:`read_record` turns it into a :class:`Record` whose
channels carry this package's *logical* names in SI units, on one uniform time base:

========================  ===============================================================
logical name              meaning [SI unit]
========================  ===============================================================
``t``                     time [s]
``ax``, ``ay``, ``az``    seat pad (seat surface under the ischial tuberosities) [m/s²]
``rx``, ``ry``, ``rz``    seat pad rotation (roll, pitch, yaw) [rad/s²]
``back_ax`` ... ``_az``   seat back [m/s²]
``feet_ax`` ... ``_az``   floor under the feet [m/s²]
``floor_ax`` ... ``_az``  seat base / seat track (the floor below the seat) [m/s²]
``floor_ry``              seat-track pitch acceleration (nose down positive) [rad/s²]
========================  ===============================================================

Axes are those of ISO 2631-1:1997 Figure 1 (basicentric: x back-to-chest, y right-to-left,
z buttocks-to-head); the signs do not change any r.m.s. value, but ``--drive`` integrates
the floor channels, so there the sign matters (z up, x forward, pitch nose down).

The channel map (``{"t": "Time", "az": "SeatPad_Z"}``) says which record column holds
which logical channel; without a map, columns that already carry logical names (case-
insensitive) are used as they are, so the CSV of ``ridecomfort metrics`` reads unchanged.
Units per logical channel (``{"az": "g"}``) default to SI. A record without a time column
needs ``fs`` [Hz]. Readers:

* CSV: a header line, comma-separated (``;`` or tab also accepted), ``#`` comments;
* ``.mat`` (MATLAB v4-v7.2, :func:`scipy.io.loadmat`): top-level vectors, and the fields of
  top-level scalar structs as ``Struct.field``; v7.3 files are HDF5 and are refused with
  the fix named;
* ``.tdms`` (NI LabVIEW, optional extra ``tdms``: ``nptdms``): channels as
  ``Group/Channel``; without a time column the first mapped channel's ``wf_increment``
  gives the sampling interval;
* ``.mf4`` / ``.mdf`` (ASAM MDF, optional extra ``mdf``: ``asammdf``; an MDF 3 ``.dat``
  file needs ``--format mdf``): channels
  by name, the time base from the first mapped channel's time stamps (other channels are
  linearly interpolated onto it when their stamps differ).
"""

from __future__ import annotations

import dataclasses
import io
import math
import os
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from ridecomfort_mj.errors import ParameterError
from ridecomfort_mj.io import inputs

#: Logical channel names a record may provide (besides ``t``), with their SI unit kind.
SEAT_CHANNELS = ("ax", "ay", "az", "rx", "ry", "rz")
BACK_CHANNELS = ("back_ax", "back_ay", "back_az")
FEET_CHANNELS = ("feet_ax", "feet_ay", "feet_az")
FLOOR_CHANNELS = ("floor_ax", "floor_ay", "floor_az", "floor_ry")
LOGICAL_CHANNELS = (*SEAT_CHANNELS, *BACK_CHANNELS, *FEET_CHANNELS, *FLOOR_CHANNELS)
TIME = "t"

#: Standard acceleration of gravity g_n [m/s²] (3rd CGPM 1901; ISO 80000-3:2019 3-9.2),
#: the "g" of accelerometers.
STANDARD_GRAVITY = 9.80665

#: Unit name -> factor to SI, per kind. Names are matched case-sensitively after
#: normalising "²" to "^2" and removing "^" (so m/s², m/s^2 and m/s2 are one unit).
LINEAR_UNITS: Mapping[str, float] = {
    "m/s2": 1.0,
    "g": STANDARD_GRAVITY,
    "mg": 1e-3 * STANDARD_GRAVITY,
    "mm/s2": 1e-3,
    "cm/s2": 1e-2,
    "gal": 1e-2,
    "ft/s2": 0.3048,
    "in/s2": 0.0254,
}
ANGULAR_UNITS: Mapping[str, float] = {"rad/s2": 1.0, "deg/s2": math.pi / 180.0}
TIME_UNITS: Mapping[str, float] = {"s": 1.0, "ms": 1e-3, "us": 1e-6, "min": 60.0}

#: Allowed deviation of a time step from the median step (as ``ridecomfort metrics``).
TIME_STEP_RTOL = 0.01
#: Shortest time window [s]: one ISO 2631-1 running r.m.s. window (6.3.1, tau = 1 s).
MIN_WINDOW = 1.0


def parse_window(text: str | None) -> tuple[float, float] | None:
    """``"T0:T1"`` [s] (``--window``) as (t0, t1); an empty side is the record's end.

    Parameters
    ----------
    text : str or None
        ``"T0:T1"`` in seconds, either side may be empty; None for the whole record.

    Returns
    -------
    tuple of (float, float) or None
        (t0, t1) [s], ``-inf`` / ``inf`` for an empty side; None for None.

    Raises
    ------
    ParameterError
        No colon, a side that is not a number, or not T0 < T1.

    Examples
    --------
    >>> parse_window("5:65"), parse_window("5:")
    ((5.0, 65.0), (5.0, inf))
    >>> parse_window("65:5")
    Traceback (most recent call last):
    ...
    ridecomfort_mj.errors.ParameterError: --window '65:5': needs T0 < T1 [s]
    """
    if text is None:
        return None
    a, sep, b = text.partition(":")
    try:
        if not sep:
            raise ValueError
        t0 = float(a) if a.strip() else -math.inf
        t1 = float(b) if b.strip() else math.inf
    except ValueError:
        raise ParameterError(
            f"--window {text!r} is not T0:T1 in seconds (example: 5:65, or 5: for 5 s to the end)"
        ) from None
    if math.isnan(t0) or math.isnan(t1) or not t0 < t1:
        raise ParameterError(f"--window {text!r}: needs T0 < T1 [s]")
    return t0, t1


FORMATS = ("csv", "mat", "tdms", "mdf")
_EXTENSIONS = {
    ".csv": "csv",
    ".txt": "csv",
    ".mat": "mat",
    ".tdms": "tdms",
    ".mf4": "mdf",
    ".mdf": "mdf",
}


def unit_kind(channel: str) -> str:
    """``"time"``, ``"angular"`` (rad/s²) or ``"linear"`` (m/s²) for a logical channel.

    Examples
    --------
    >>> unit_kind("t"), unit_kind("back_rx"), unit_kind("feet_az")
    ('time', 'angular', 'linear')
    """
    if channel == TIME:
        return "time"
    return "angular" if channel.rsplit("_", 1)[-1].startswith("r") else "linear"


def _normalise_unit(unit: str) -> str:
    return unit.strip().replace("²", "2").replace("^", "").replace(" ", "")


def unit_factor(channel: str, unit: str) -> float:
    """Factor that turns `channel` samples in `unit` into SI; errors name the allowed units.

    Parameters
    ----------
    channel : str
        A logical channel (``t``, ``ax``..``az`` linear, ``rx``..``rz`` angular, with a
        location prefix such as ``back_``).
    unit : str
        The record's unit (``^``, ``²`` and blanks ignored; ``g`` and ``gal`` in any case).

    Returns
    -------
    float
        SI value per recorded unit: [s], [m/s^2] or [rad/s^2] per unit.

    Raises
    ------
    ParameterError
        A unit not known for the channel's kind (the message lists the allowed ones).

    Examples
    --------
    Standard gravity (9.80665 m/s^2, the CGPM's value), milliseconds, and degrees:

    >>> unit_factor("az", "g"), unit_factor("t", "ms")
    (9.80665, 0.001)
    >>> import math
    >>> math.isclose(unit_factor("rx", "deg/s^2"), math.pi / 180)
    True
    """
    kind = unit_kind(channel)
    table = {"time": TIME_UNITS, "angular": ANGULAR_UNITS, "linear": LINEAR_UNITS}[kind]
    key = _normalise_unit(unit)
    if key not in table and key.lower() in ("g", "gal"):
        key = key.lower()
    if key not in table:
        shown = ", ".join(k.replace("2", "^2") if k.endswith("2") else k for k in table)
        raise ParameterError(
            f"unit {unit!r} for channel {channel!r} is not known; allowed {kind} units: {shown}"
        )
    return table[key]


def parse_assignments(text: str | None, what: str) -> dict[str, str]:
    """Parse ``"a=X,b=Y"`` (``--map``, ``--units``) into ``{"a": "X", "b": "Y"}``.

    Parameters
    ----------
    text : str or None
        The option's value (empty items are skipped).
    what : str
        The option's name, quoted in the error.

    Returns
    -------
    dict of str to str
        The assignments, blanks stripped.

    Raises
    ------
    ParameterError
        An item that is not NAME=VALUE, or a name given twice.

    Examples
    --------
    >>> parse_assignments("t=Time, az=SeatPad_Z,", "--map")
    {'t': 'Time', 'az': 'SeatPad_Z'}
    >>> parse_assignments("az=g,az=m/s^2", "--units")
    Traceback (most recent call last):
    ...
    ridecomfort_mj.errors.ParameterError: --units: 'az' is given twice
    """
    out: dict[str, str] = {}
    if not text:
        return out
    for item in text.split(","):
        item = item.strip()
        if not item:
            continue
        key, sep, value = item.partition("=")
        key, value = key.strip(), value.strip()
        if not sep or not key or not value:
            raise ParameterError(
                f"{what}: {item!r} is not NAME=VALUE (example: "
                f"{'t=Time,az=SeatPad_Z' if what == '--map' else 'az=g,ax=g'})"
            )
        if key in out:
            raise ParameterError(f"{what}: {key!r} is given twice")
        out[key] = value
    return out


@dataclass(frozen=True)
class ChannelMap:
    """Which record column holds which logical channel, in which unit.

    Attributes
    ----------
    columns : dict
        Logical name (``t``, ``az``, ...) -> record column name.
    units : dict
        Logical name -> unit (default SI).
    fs : float or None
        Sampling rate [Hz] for records without a time column.
    """

    columns: dict[str, str] = field(default_factory=dict)
    units: dict[str, str] = field(default_factory=dict)
    fs: float | None = None

    def __post_init__(self):
        allowed = (TIME, *LOGICAL_CHANNELS)
        for what, d in (("channel map", self.columns), ("units", self.units)):
            bad = [k for k in d if k not in allowed]
            if bad:
                raise ParameterError(
                    f"{what}: unknown logical channel(s) {bad}; allowed: {', '.join(allowed)}"
                )
        for k, u in self.units.items():
            unit_factor(k, u)
        if self.fs is not None and not (math.isfinite(self.fs) and self.fs > 0):
            raise ParameterError(f"--fs must be a positive sampling rate [Hz], got {self.fs}")

    @classmethod
    def from_toml(cls, path: str | os.PathLike) -> ChannelMap:
        """Read ``[map]`` (logical = "column"), ``[units]`` (logical = "unit") and an
        optional top-level ``fs`` [Hz] from a TOML file."""
        path = os.fspath(path)
        text = inputs.read_text(path, "channel map file", inputs.MAX_SMALL_FILE_BYTES, bom=False)
        try:
            doc = tomllib.loads(text)
        except tomllib.TOMLDecodeError as exc:
            raise ParameterError(f"{path}: not valid TOML ({exc})") from None
        extra = sorted(set(doc) - {"map", "units", "fs"})
        if extra:
            raise ParameterError(f"{path}: unknown key(s) {extra}; allowed: [map], [units], fs")
        cols, units = doc.get("map", {}), doc.get("units", {})
        for name, d in (("map", cols), ("units", units)):
            if not isinstance(d, dict) or not all(isinstance(v, str) for v in d.values()):
                raise ParameterError(f'{path}: [{name}] must hold NAME = "text" entries')
        fs = doc.get("fs")
        if fs is not None and not isinstance(fs, (int, float)):
            raise ParameterError(f"{path}: fs must be a number [Hz], got {fs!r}")
        return cls(dict(cols), dict(units), None if fs is None else float(fs))

    def merged(
        self, columns: Mapping[str, str], units: Mapping[str, str], fs: float | None
    ) -> ChannelMap:
        """This map updated with command-line entries (they win)."""
        return ChannelMap(
            {**self.columns, **columns}, {**self.units, **units}, self.fs if fs is None else fs
        )


@dataclass(frozen=True)
class Record:
    """A uniformly sampled record with logical channel names in SI units.

    Attributes
    ----------
    t : ndarray, shape (n,)
        Time [s], starting where the record starts.
    fs : float
        Sampling rate [Hz] (:func:`sampling_rate`: the mean over the record, not 1 / the
        median step).
    channels : dict
        Logical name -> samples [m/s² or rad/s²], each shape (n,).
    source : str
        File the record came from.
    columns : dict
        Logical name -> record column it came from.
    factors : dict
        Logical name -> the factor applied to reach SI.
    units : dict
        Logical name -> the unit the record was read in.
    unit_sources : dict
        Logical name -> where that unit came from: ``"option"`` (``--units`` or the map
        file; it wins), ``"file"`` (the channel's unit in a TDMS or MDF file) or
        ``"default"`` (none given: SI).
    window : tuple or None
        (t0, t1) [s] of the record's time base this record was cut to, or None.
    """

    t: np.ndarray
    fs: float
    channels: dict[str, np.ndarray]
    source: str
    columns: dict[str, str]
    factors: dict[str, float]
    units: dict[str, str] = field(default_factory=dict)
    unit_sources: dict[str, str] = field(default_factory=dict)
    window: tuple[float, float] | None = None

    @property
    def duration(self) -> float:
        """n / fs [s]."""
        return self.t.size / self.fs

    def select(self, names) -> dict[str, np.ndarray]:
        """The channels among `names` that the record has."""
        return {n: self.channels[n] for n in names if n in self.channels}

    def describe(self) -> dict:
        """JSON-ready description: source, fs, duration, window, channel -> column, unit
        (and where it came from) and factor."""
        return {
            "source": self.source,
            "fs_hz": self.fs,
            "duration_s": self.duration,
            "n_samples": int(self.t.size),
            "window_s": list(self.window) if self.window else None,
            "channels": {
                k: {
                    "column": self.columns.get(k),
                    "unit": self.units.get(k),
                    "unit_from": self.unit_sources.get(k),
                    "factor_to_si": self.factors.get(k),
                }
                for k in (TIME, *self.channels)
                if k in self.columns or k in self.channels
            },
        }

    def cut(self, t0: float, t1: float) -> Record:
        """The part of the record with t0 <= t < t1 [s], on the record's own time base
        (an infinite bound is the record's start or end).

        Raises
        ------
        ParameterError
            t0 >= t1, a window outside the record, or one shorter than 1 s (the ISO
            2631-1 running r.m.s. needs tau = 1 s).
        """
        lo, hi = float(self.t[0]), float(self.t[-1]) + 1.0 / self.fs
        t0 = lo if t0 == -math.inf else t0
        t1 = hi if t1 == math.inf else t1
        if not (math.isfinite(t0) and math.isfinite(t1) and t0 < t1):
            raise ParameterError(f"--window {t0:g}:{t1:g}: needs T0 < T1 [s]")
        if t0 < lo - 0.5 / self.fs or t1 > hi + 0.5 / self.fs:
            raise ParameterError(
                f"--window {t0:g}:{t1:g} s is outside the record, which runs from "
                f"{lo:g} s to {hi:g} s"
            )
        keep = (self.t >= t0 - 1e-9 / self.fs) & (self.t < t1 - 1e-9 / self.fs)
        if keep.sum() / self.fs < MIN_WINDOW * (1 - 1e-9):
            raise ParameterError(
                f"--window {t0:g}:{t1:g} keeps {keep.sum() / self.fs:g} s; at least "
                f"{MIN_WINDOW:g} s is needed (ISO 2631-1 running r.m.s., tau = 1 s)"
            )
        return dataclasses.replace(
            self,
            t=self.t[keep],
            channels={k: v[keep] for k, v in self.channels.items()},
            window=(float(t0), float(t1)),
        )


# ---------------------------------------------------------------------------------------
# raw readers: file -> {column name: 1-D array}, plus an optional sampling interval
# ---------------------------------------------------------------------------------------


def detect_format(path: str) -> str:
    """The reader for `path` from its extension; errors name the known extensions.

    Examples
    --------
    >>> detect_format("ride.MF4"), detect_format("log.txt")
    ('mdf', 'csv')
    """
    ext = os.path.splitext(path)[1].lower()
    if ext not in _EXTENSIONS:
        raise ParameterError(
            f"{path}: unknown record type {ext or '(no extension)'!r}; "
            f"known: {', '.join(sorted(_EXTENSIONS))}"
        )
    return _EXTENSIONS[ext]


CSV_SEPARATORS = (",", ";", "\t")


def csv_separator(header: str) -> str:
    """The separator of a CSV header line: the first of ``,`` ``;`` tab it holds (default ``,``)."""
    return next((s for s in CSV_SEPARATORS if s in header), ",")


def csv_header_names(header: str) -> list[str]:
    """Column names of a CSV header line: split at its separator, blanks and quotes
    (``"t"``, ``'t'``) stripped.

    Examples
    --------
    A semicolon header (a decimal-comma locale's export):

    >>> header = '"t"; az ;' + "'ax'"
    >>> csv_header_names(header)
    ['t', 'az', 'ax']
    """
    return [h.strip().strip('"').strip("'").strip() for h in header.split(csv_separator(header))]


def split_csv(text: str, source: str = "record") -> tuple[int, list[str], str, list]:
    """The one CSV tokenizer of the package (``ridecomfort metrics`` and ``evaluate``).

    Blank lines and lines starting with ``#`` are skipped; the first other line is the
    header, separated by ``,``, ``;`` or tab (:func:`csv_separator`), names possibly quoted.

    Returns
    -------
    header_line : int
        1-based line number of the header.
    names : list of str
        Column names as written (quotes stripped).
    sep : str
        The separator.
    rows : list of (int, str)
        (line number, text) of every data line.

    Raises
    ------
    ParameterError
        No header line.
    """
    lines = text.splitlines()
    rows = [
        (i + 1, ln) for i, ln in enumerate(lines) if ln.strip() and not ln.lstrip().startswith("#")
    ]
    if not rows:
        raise ParameterError(f"{source}: file is empty (no header and no data)")
    header_no, header = rows[0]
    return header_no, csv_header_names(header), csv_separator(header), rows[1:]


def read_csv_columns(path: str) -> dict[str, np.ndarray]:
    """Columns of a CSV with one header line (``,``, ``;`` or tab separated, ``#`` comments)."""
    header_no, names, sep, data_rows = split_csv(inputs.read_text(path, "record"), path)
    rows = [(header_no, ""), *data_rows]
    if len(rows) < 3:
        raise ParameterError(
            f"{path}: needs a header line and at least 2 data rows, found "
            f"{max(len(rows) - 1, 0)} data row(s)"
        )
    dup = sorted({h for h in names if names.count(h) > 1})
    if dup:
        raise ParameterError(f"{path}: line {header_no}: duplicate column(s) {dup}")
    try:  # fast path; on any problem the loop below finds the line and the column
        values = np.loadtxt([ln for _, ln in rows[1:]], delimiter=sep, ndmin=2)
        if values.shape[1] == len(names):
            return {n: values[:, i].copy() for i, n in enumerate(names)}
    except ValueError:
        pass
    values = np.empty((len(rows) - 1, len(names)))
    for r, (line_no, ln) in enumerate(rows[1:]):
        tokens = ln.split(sep)
        if len(tokens) != len(names):
            raise ParameterError(
                f"{path}: line {line_no}: {len(tokens)} field(s), the header has {len(names)}"
            )
        for c, tok in enumerate(tokens):
            try:
                values[r, c] = float(tok)
            except ValueError:
                raise ParameterError(
                    f"{path}: line {line_no}, column {names[c]!r}: cannot read "
                    f"{tok.strip()!r} as a number"
                ) from None
    return {n: values[:, i].copy() for i, n in enumerate(names)}


def read_mat_columns(path: str) -> dict[str, np.ndarray]:
    """Vectors of a MATLAB file: top-level variables and fields of scalar structs (``S.f``)."""
    import scipy.io

    blob = inputs.read_bytes(path, "record")
    try:
        raw = scipy.io.loadmat(io.BytesIO(blob), squeeze_me=True, struct_as_record=False)
    except NotImplementedError:
        raise ParameterError(
            f"{path}: MATLAB v7.3 (HDF5) files are not read; save it with "
            "save(..., '-v7') in MATLAB"
        ) from None
    except Exception as exc:  # scipy raises what its parser hit (IndexError on text, ...)
        raise ParameterError(
            f"{path}: not a MATLAB .mat file ({type(exc).__name__}: {exc}); save it with "
            "save(..., '-v7') in MATLAB, or give a CSV"
        ) from None
    out: dict[str, np.ndarray] = {}

    def add(name, value):
        a = np.asarray(value)
        if a.dtype.kind in "fiu" and a.ndim == 1 and a.size >= 2:
            out[name] = a.astype(float)

    for name, value in raw.items():
        if name.startswith("__"):
            continue
        if isinstance(value, scipy.io.matlab.mat_struct):
            for f in value._fieldnames:
                add(f"{name}.{f}", getattr(value, f))
        else:
            add(name, value)
    if not out:
        raise ParameterError(f"{path}: no numeric vector variables found")
    return out


def read_tdms_columns(
    path: str,
) -> tuple[dict[str, np.ndarray], dict[str, float], dict[str, str]]:
    """Channels ``Group/Channel`` of a TDMS file, their ``wf_increment`` [s] if set and
    their ``unit_string`` (the unit property NI loggers write) if set."""
    try:
        from nptdms import TdmsFile
    except ImportError:
        raise ParameterError(
            "reading .tdms needs the optional extra: pip install 'ridecomfort_mj[tdms]' (nptdms)"
        ) from None
    out, dt, units = {}, {}, {}
    inputs.regular_file(path, "record")
    try:
        f = TdmsFile.read(path)
    except Exception as exc:  # nptdms raises what its parser hit on a file of another kind
        raise ParameterError(
            f"{path}: not a TDMS file ({type(exc).__name__}: {exc}); check --format"
        ) from None
    for g in f.groups():
        for c in g.channels():
            name = f"{g.name}/{c.name}"
            data = np.asarray(c[:])
            if data.dtype.kind in "fiu" and data.ndim == 1:
                out[name] = data.astype(float)
                inc = c.properties.get("wf_increment")
                if inc:
                    dt[name] = float(inc)
                unit = str(c.properties.get("unit_string", "") or "").strip()
                if unit:
                    units[name] = unit
    return out, dt, units


def read_mdf_signals(path: str, names) -> tuple[dict[str, np.ndarray], np.ndarray, dict[str, str]]:
    """Named signals of an MDF file on the first one's time stamps [s], and their units
    (the channel's ``unit`` where the file sets one)."""
    try:
        from asammdf import MDF
    except ImportError:
        raise ParameterError(
            "reading MDF needs the optional extra: pip install 'ridecomfort_mj[mdf]' (asammdf)"
        ) from None
    inputs.regular_file(path, "record")
    try:
        mdf = MDF(path)
    except Exception as exc:  # asammdf raises what its parser hit on a file of another kind
        raise ParameterError(
            f"{path}: not an MDF file ({type(exc).__name__}: {exc}); check --format"
        ) from None
    try:
        known = set(mdf.channels_db)
        missing = [n for n in names if n not in known]
        if missing:
            raise ParameterError(
                f"{path}: channel(s) {missing} not in the file; it has: "
                f"{', '.join(sorted(known)[:30])}"
            )
        sigs = [mdf.get(n) for n in names]
    finally:
        mdf.close()
    t = np.asarray(sigs[0].timestamps, float)
    out, units = {}, {}
    for n, s in zip(names, sigs):
        if str(getattr(s, "unit", "") or "").strip():
            units[n] = str(s.unit).strip()
        ts, x = np.asarray(s.timestamps, float), np.asarray(s.samples, float)
        out[n] = x if ts.shape == t.shape and np.array_equal(ts, t) else np.interp(t, ts, x)
    return out, t, units


# ---------------------------------------------------------------------------------------
# the record
# ---------------------------------------------------------------------------------------


def _resolve(cmap: ChannelMap, available) -> dict[str, str]:
    """Logical name -> column: the map, or columns already named logically."""
    if cmap.columns:
        return dict(cmap.columns)
    lower = {c.lower(): c for c in available}
    return {k: lower[k] for k in (TIME, *LOGICAL_CHANNELS) if k in lower}


def read_record(
    path: str | os.PathLike, cmap: ChannelMap | None = None, *, fmt: str | None = None
) -> Record:
    """Read a record and return its logical channels in SI units on one time base.

    Parameters
    ----------
    path : str or path
        CSV, ``.mat``, ``.tdms`` or MDF file.
    cmap : ChannelMap, optional
        Channel map, units and ``fs``; default: logical column names, SI units.
    fmt : {"csv", "mat", "tdms", "mdf"}, optional
        Reader; default from the extension.

    Raises
    ------
    FileNotFoundError
        No such file (:class:`~ridecomfort_mj.io.inputs.MissingInputError`).
    ParameterError
        Not a regular file (a folder, FIFO, device) or larger than
        :data:`~ridecomfort_mj.io.inputs.MAX_RECORD_BYTES`; the file is not of `fmt`.
        An unknown channel or unit, a missing column (the message lists the columns the
        file has), a time base that is not increasing and uniform, no acceleration channel.
    """
    path = os.fspath(path)
    cmap = cmap or ChannelMap()
    inputs.regular_file(path, "record")
    fmt = fmt or detect_format(path)
    if fmt not in FORMATS:
        raise ParameterError(f"unknown record format {fmt!r}; allowed: {', '.join(FORMATS)}")
    increments: dict[str, float] = {}
    file_units: dict[str, str] = {}
    if fmt == "mdf":
        if not cmap.columns:
            raise ParameterError(f"{path}: an MDF record needs a channel map (--map az=NAME,...)")
        names = [v for k, v in cmap.columns.items() if k != TIME]
        cols, t_mdf, file_units = read_mdf_signals(path, names)
        if TIME in cmap.columns:
            raise ParameterError("an MDF record carries its own time stamps; drop t= from the map")
        cols[TIME] = t_mdf
        mapping = {TIME: TIME, **{k: v for k, v in cmap.columns.items()}}
    else:
        if fmt == "csv":
            cols = read_csv_columns(path)
        elif fmt == "mat":
            cols = read_mat_columns(path)
        else:
            cols, increments, file_units = read_tdms_columns(path)
        mapping = _resolve(cmap, cols)
    missing = [f"{k}={v}" for k, v in mapping.items() if v not in cols]
    if missing:
        raise ParameterError(
            f"{path}: column(s) not found: {', '.join(missing)}; the file has: "
            f"{', '.join(list(cols)[:40])}"
        )
    acc = [k for k in mapping if k != TIME]
    if not acc:
        raise ParameterError(
            f"{path}: no acceleration channel mapped; map at least one of "
            f"{', '.join(LOGICAL_CHANNELS)} (the file has: {', '.join(list(cols)[:40])})"
        )
    n = {k: cols[mapping[k]].size for k in mapping}
    if len(set(n.values())) != 1:
        raise ParameterError(
            f"{path}: channels have different lengths {n}; resample them onto one time base"
        )
    units, unit_sources = {}, {}
    for k in mapping:
        if k in cmap.units:
            units[k], unit_sources[k] = cmap.units[k], "option"
        elif mapping[k] in file_units:
            units[k], unit_sources[k] = file_units[mapping[k]], "file"
        else:
            units[k], unit_sources[k] = _si(k), "default"
    factors = {}
    for k in mapping:
        try:
            factors[k] = unit_factor(k, units[k])
        except ParameterError as exc:
            if unit_sources[k] != "file":
                raise
            raise ParameterError(
                f"{path}: column {mapping[k]!r} ({k}) carries the unit {units[k]!r} in the "
                f"file, which is not a {unit_kind(k)} unit this reader knows; give its unit "
                f"with --units {k}=UNIT ({exc})"
            ) from None
    for k in cmap.units:
        if k not in mapping and not (k == TIME and fmt == "mdf"):
            raise ParameterError(f"--units names {k!r}, which is not mapped to a column")
    data = {}
    for k in acc:
        x = cols[mapping[k]] * factors[k]
        bad = np.flatnonzero(~np.isfinite(x))
        if bad.size:
            raise ParameterError(
                f"{path}: channel {k} ({mapping[k]}) is not finite at sample "
                f"{int(bad[0])}; fill or cut out gaps first"
            )
        data[k] = x
    size = next(iter(n.values()))
    if TIME in mapping:
        if cmap.fs is not None:
            raise ParameterError(
                f"give either a time column or --fs, not both (the record has t={mapping[TIME]})"
            )
        t = cols[mapping[TIME]] * factors[TIME]
    else:
        fs = cmap.fs
        if fs is None and increments:
            first = mapping[acc[0]]
            fs = 1.0 / increments[first] if first in increments else None
        if fs is None:
            raise ParameterError(
                f"{path}: no time column; map one (--map t=NAME) or give the sampling rate --fs HZ"
            )
        t = np.arange(size) / fs
        factors[TIME] = 1.0
        units[TIME], unit_sources[TIME] = "s", "default"
    t = np.asarray(t, float)
    check_time_base(t, path)
    fs = sampling_rate(t)
    check_time_unit(t, data, path, fix=TIME_UNIT_FIX)
    return Record(
        t=t,
        fs=fs,
        channels=data,
        source=os.path.abspath(path),
        columns={k: mapping[k] for k in mapping},
        factors=factors,
        units=units,
        unit_sources=unit_sources,
    )


def _si(channel: str) -> str:
    return {"time": "s", "angular": "rad/s2", "linear": "m/s2"}[unit_kind(channel)]


def check_time_base(t: np.ndarray, source: str = "record") -> None:
    """Raise ParameterError unless `t` [s] is finite, increasing and uniform within 1 %."""
    if t.ndim != 1 or t.size < 2:
        raise ParameterError(f"{source}: the time base needs at least 2 samples")
    if not np.all(np.isfinite(t)):
        raise ParameterError(
            f"{source}: the time column holds NaN or inf at sample "
            f"{int(np.flatnonzero(~np.isfinite(t))[0])}"
        )
    dt = np.diff(t)
    bad = np.flatnonzero(dt <= 0)
    if bad.size:
        k = int(bad[0])
        raise ParameterError(
            f"{source}: time {t[k + 1]:g} s at sample {k + 1} does not "
            f"increase (previous {t[k]:g} s)"
        )
    h = float(np.median(dt))
    bad = np.flatnonzero(np.abs(dt - h) > TIME_STEP_RTOL * h)
    if bad.size:
        k = int(bad[0])
        raise ParameterError(
            f"{source}: time step {dt[k]:g} s at sample {k + 1} differs from "
            f"the median step {h:g} s by more than {TIME_STEP_RTOL:.0%}; "
            "resample the record onto a uniform time base"
        )


def sampling_rate(t: np.ndarray) -> float:
    """The sampling rate [Hz] of a uniform time base `t` [s], as exact as its stamps allow.

    The rate is (n - 1) / (t[-1] - t[0]), the mean over the whole record, not 1 / the
    median step: printed time stamps (``0.001``, ``0.002`` ...) make every step differ
    from 1/fs in its last bits, and the median of those puts a 1000 Hz record at
    999.9999999999991 Hz, below a 1000 Hz requirement it meets. When an integer rate lies
    within what the stamps can resolve (twice their largest deviation from the straight
    line, over the span) the rate is that integer.

    Parameters
    ----------
    t : (n,) array
        Uniform time stamps [s], n >= 2.

    Returns
    -------
    float
        The sampling rate [Hz].

    Examples
    --------
    Stamps printed to 1 ms give exactly 1000 Hz, where 1 / the median step does not:

    >>> import numpy as np
    >>> t = np.array([float(f"{k * 0.001:.3f}") for k in range(5001)])
    >>> sampling_rate(t), bool(1.0 / np.median(np.diff(t)) < 1000.0)
    (1000.0, True)
    """
    t = np.asarray(t, float)
    span = float(t[-1] - t[0])
    fs = (t.size - 1) / span
    k = np.arange(t.size)
    resid = float(np.max(np.abs(t - (t[0] + k * (span / (t.size - 1))))))
    tol = fs * (2.0 * resid / span + 8.0 * np.finfo(float).eps)
    near = float(round(fs))
    return near if near > 0 and abs(near - fs) <= tol else fs


#: Lowest sampling rate accepted [Hz]. assumed: ride-comfort records are sampled at tens to
#: hundreds of Hz (ISO 2631-1 weightings span 0.1-80 Hz, motion sickness from 0.1 Hz, so
#: even that needs 0.2 Hz); a rate below 1 Hz is a time base in ms (or another unit).
FS_MIN = 1.0

#: Lowest frequency an ISO 2631-1:1997 weighting rates [Hz]: Wf (motion sickness) starts
#: at 0.1 Hz (Table 2 / Annex A band); Wk, Wd, Wc, We, Wj start at 0.5 Hz.
LOWEST_RATED_FREQUENCY = 0.1

#: Share of a channel's variation (after removing its mean and linear trend) that must lie
#: above :data:`LOWEST_RATED_FREQUENCY` for at least one channel [-]. assumed: a vehicle
#: record has nearly all of it there (its vibration is 0.5-80 Hz, a ship's motion
#: 0.1-0.5 Hz; sensor noise is spread over the whole band); a time base 1000 times too long
#: (ms read as s) moves 0.5-80 Hz to 0.0005-0.08 Hz, which leaves less than this above
#: 0.1 Hz whatever the rate. 10 % leaves room for noise and slow manoeuvres.
RATED_SHARE_MIN = 0.10

#: The fix a time-unit error names (``metrics`` has no ``--units``; ``evaluate`` has).
TIME_UNIT_FIX = "write t in seconds, or give its unit to ridecomfort evaluate (--units t=ms)"


def rated_share(x: np.ndarray, fs: float, f_low: float = LOWEST_RATED_FREQUENCY) -> float:
    """Share of the variance of `x` (mean and linear trend removed) above `f_low` [Hz];
    NaN if `x` does not vary.

    Parameters
    ----------
    x : (n,) array
        A channel's samples (any unit).
    fs : float
        Sampling rate [Hz].
    f_low : float
        The lowest frequency rated [Hz] (ISO 2631-1's Wf starts at 0.1 Hz).

    Returns
    -------
    float
        The share [-] in 0..1 (NaN for a constant or straight channel).

    Examples
    --------
    A 5 Hz vibration lies above 0.1 Hz; the same record read with its time in ms as s
    (5 Hz becomes 0.005 Hz; here a 0.02 Hz sine over 60 s) leaves little there:

    >>> import numpy as np
    >>> t = np.arange(0.0, 60.0, 0.01)
    >>> round(rated_share(np.sin(2 * np.pi * 5.0 * t), 100.0), 3)
    1.0
    >>> bool(rated_share(np.sin(2 * np.pi * 0.02 * t), 100.0) < RATED_SHARE_MIN)
    True
    """
    x = np.asarray(x, float)
    k = np.arange(x.size, dtype=float)
    x = x - np.polyval(np.polyfit(k, x, 1), k)
    power = np.abs(np.fft.rfft(x)) ** 2
    power[0] = 0.0
    total = float(power.sum())
    if not total > 1e-24 * x.size * x.size:  # a constant (or straight) channel: no evidence
        return math.nan
    f = np.fft.rfftfreq(x.size, 1.0 / fs)
    return float(power[f > f_low].sum()) / total


def check_time_unit(
    t: np.ndarray, channels: Mapping[str, np.ndarray], source: str = "record", fix: str = ""
) -> None:
    """Refuse a time base that is not in seconds (ms read as s), whatever the rate.

    Two tests, both on what the record holds:

    * the rate is at least :data:`FS_MIN` (1 Hz);
    * at least one acceleration channel has :data:`RATED_SHARE_MIN` (10 %) of its variation
      above :data:`LOWEST_RATED_FREQUENCY` (0.1 Hz), the lowest frequency ISO 2631-1 rates.
      Read in the wrong unit, every frequency of the record is divided by the same factor
      (1000 for ms), so a ride's 0.5-80 Hz lands below 0.1 Hz at any sampling rate, and
      advice such as ``--f-max`` would rate the wrong band.

    Raises
    ------
    ParameterError
        ``rec.csv: sampled at 2 Hz for 4000 s, and no channel varies above 0.1 Hz ...: is
        t in seconds? ...`` with `fix` appended.
    """
    fs = sampling_rate(t)
    duration = t.size / fs
    end = f"; {fix}" if fix else ""
    if fs < FS_MIN:
        raise ParameterError(
            f"{source}: sampled at {fs:.3g} Hz (time step {1 / fs:.3g} s): is t in "
            f"seconds? A time base in ms gives steps 1000 times too long{end}"
        )
    shares = [rated_share(x, fs) for x in channels.values()]
    shares = [v for v in shares if not math.isnan(v)]
    if shares and max(shares) < RATED_SHARE_MIN:
        raise ParameterError(
            f"{source}: read with t in seconds it is {duration:.4g} s at {fs:.4g} Hz and no "
            f"channel has {RATED_SHARE_MIN:.0%} of its variation above "
            f"{LOWEST_RATED_FREQUENCY:g} Hz (the most: {max(shares):.1%}), where every "
            f"ISO 2631-1 weighting lies: is t in seconds? A time base in ms puts 5 Hz at "
            f"0.005 Hz{end}"
        )
