"""Measured records in, typed results out: what ``ridecomfort evaluate`` and
``ridecomfort metrics`` compute, as two library calls.

:func:`evaluate` reads every record of an :class:`EvaluateConfig` (channel map, units,
window: :mod:`ridecomfort_mj.metrics.record_evaluation`), checks each is plausible
(:func:`ridecomfort_mj.plausibility.check_record`; with ``strict`` a warning is a
:class:`~ridecomfort_mj.errors.ParameterError` before any rating), rates it
(:func:`~ridecomfort_mj.metrics.record_evaluation.evaluate_record`) and, with ``drive``,
drives the passenger with the floor accelerations
(:mod:`ridecomfort_mj.passenger.measured_input`). One record gives an
:class:`EvaluationResult` (``evaluation.json``, ``report.html``, figures); several give an
:class:`EvaluationTableResult` (each record's files in its own sub-folder, ``table.csv``,
``table.html`` and ``table.json``).

:func:`measure` rates one CSV the way ``ridecomfort metrics`` does and returns a
:class:`MetricsResult` (``metrics.json`` and its figures).

The JSON files keep the keys they had: a result's typed fields are written under their
keys, the keys not yet typed sit in its ``extra`` dict and are written beside them at the
top level; arrays for the figures are kept on the result (``figures``) but never written.
"""

from __future__ import annotations

import dataclasses
import io
import os
from collections.abc import Mapping
from functools import cached_property
from pathlib import Path
from typing import Any, ClassVar

import numpy
import scipy

from ridecomfort_mj import __version__, passenger, plausibility, report
from ridecomfort_mj.errors import ParameterError
from ridecomfort_mj.io import atomic_write_bytes, records, versions
from ridecomfort_mj.metrics import locations, measured, record_evaluation
from ridecomfort_mj.passenger import measured_input
from ridecomfort_mj.passenger.model import neck_setting
from ridecomfort_mj.plotting import evaluation as evaluation_plots
from ridecomfort_mj.plotting import metrics as metrics_plots
from ridecomfort_mj.results import Result, side, value
from ridecomfort_mj.settings import Setting, check, setting

clean_json = record_evaluation.clean_json


def _optional(unit: str = "", doc: str = ""):
    """A field left out of the file when None (the key was absent before)."""
    return value(default=None, omit_none=True, unit=unit, doc=doc)


@dataclasses.dataclass(frozen=True, eq=False)
class _FileResult(Result):
    """A result whose file has more keys than its typed fields (module docstring): the
    others in ``extra``, written as strict JSON (NaN as null)."""

    rest: ClassVar[str | None] = "extra"

    @staticmethod
    def encode(v: Any) -> Any:
        """Strict JSON: NaN and infinities as null (:func:`record_evaluation.clean_json`)."""
        return clean_json(v)


# ---------------------------------------------------------------------------------------
# evaluate
# ---------------------------------------------------------------------------------------

#: The ``--drive`` option: :attr:`EvaluateConfig.drive` is then the passenger chosen.
DRIVE_SETTING = Setting(
    doc="drive the passenger model with the floor (seat-track) accelerations floor_az, "
    "floor_ax, floor_ry and report ARC and disc deflections"
)


#: The fields of :class:`EvaluateConfig` that rate one record (``ridecomfort metrics``'s
#: options; with ``spinal_history`` the keywords of :func:`measure`).
RATING = ("exposure_hours", "method", "f_max", "strict", "plots")


@dataclasses.dataclass(frozen=True)
class EvaluateConfig:
    """What ``ridecomfort evaluate`` was asked (each field is the option of its name: its
    doc is its setting's; ``ridecomfort metrics`` takes the rating options).

    Attributes
    ----------
    files : tuple of str
        The records (.csv, .mat, .tdms, .mf4/.mdf).
    mapping, units, fs, window, fmt
        ``--map``, ``--units``, ``--fs`` [Hz], ``--window`` and ``--format``
        (:func:`ridecomfort_mj.metrics.record_evaluation.channel_map`, ``read``).
    exposure_hours, method, f_max
        How a record is rated: daily exposure [h] (health zone, A(8), ISO 2631-5),
        weighting implementation, highest frequency evaluated [Hz].
    spinal_history : dict or None
        ISO 2631-5 Annex C exposure history (``iso2631_5.SpinalHistory.keywords``).
    strict : bool
        A plausibility warning fails (nothing written).
    drive : PassengerParameters or None
        Drive this passenger with the floor accelerations (``None``: no drive; the option
        is :data:`DRIVE_SETTING`).
    passenger_label : str or None
        The ``--passenger`` value as given (recorded in ``drive.passenger``).
    neck_deflection : str
        Reading of the neck's deflection for ARC.
    plots : bool
        List (and draw) the figures.

    Examples
    --------
    >>> EvaluateConfig(files=("r.csv",), exposure_hours=2.0).rating()["exposure_hours"]
    2.0
    >>> from ridecomfort_mj import settings
    >>> settings.check(EvaluateConfig(files=("r.csv",), f_max=0.0), flags=True)
    Traceback (most recent call last):
    ...
    ridecomfort_mj.errors.ParameterError: --f-max must be a finite number > 0 Hz, got 0.0
    """

    files: tuple[str, ...] = setting(
        metavar="REC",
        nargs="+",
        doc="record(s): .csv, .mat, .tdms (extra 'tdms'), .mf4/.mdf (extra 'mdf'; other "
        "extensions with --format); several records give one table (table.csv, table.html) "
        "besides each one's results",
    )
    mapping: str | None = setting(
        None,
        flag="--map",
        metavar="t=COL,az=COL,...|FILE.toml",
        doc="logical channel = record column, or a TOML file with [map], [units] and fs "
        "(default: columns already named t, ax, ay, az, ...)",
    )
    units: str | None = setting(
        None,
        metavar="az=g,...",
        doc="unit per logical channel: m/s^2 (default), g, mg, mm/s^2, cm/s^2, ft/s^2, "
        "in/s^2; rad/s^2, deg/s^2; time s, ms, us, min (default for a TDMS or MDF channel: "
        "the unit stored in the file; this option wins)",
    )
    fs: float | None = setting(
        None,
        unit="Hz",
        kind=float,
        metavar="HZ",
        doc="sampling rate, for a record without a time column",
    )
    window: str | None = setting(
        None,
        metavar="T0:T1",
        doc="evaluate only T0 <= t < T1 [s] of each record (T0: or :T1 for an open end)",
    )
    fmt: str | None = setting(
        None,
        flag="--format",
        choices=("csv", "mat", "tdms", "mdf"),
        doc="reader (default: from the file extension)",
    )
    exposure_hours: float = setting(
        8.0,
        unit="h",
        lo=0.0,
        lo_open=True,
        doc="daily exposure for the ISO 2631-1 health guidance zone, A(8) (Directive "
        "2002/44/EC) and the ISO 2631-5 daily dose",
    )
    method: str = setting(
        "fft", choices=("fft", "iir"), doc="weighting implementation (fft: exact to Nyquist)"
    )
    f_max: float | None = setting(
        None,
        unit="Hz",
        lo=0.0,
        lo_open=True,
        metavar="HZ",
        doc="highest frequency to evaluate, for records sampled below 160 Hz",
    )
    spinal_history: Mapping | None = None
    strict: bool = setting(
        False,
        doc="fail (exit 2, nothing written) on a plausibility warning: a record whose values "
        "are not accelerations in the declared unit (metrics: m/s^2)",
    )
    drive: Any = None
    passenger_label: str | None = None
    neck_deflection: str = neck_setting()
    plots: bool = setting(
        True,
        flag="--no-plots",
        old="--no-plot",
        doc="write the JSON (and evaluate's report.html) without figures",
    )

    def rating(self) -> dict[str, Any]:
        """The keywords of :func:`measure`: how a record is rated and what is written."""
        return {n: getattr(self, n) for n in (*RATING, "spinal_history")}

    def channel_map(self) -> records.ChannelMap:
        """The channel map of ``mapping``, ``units``, ``fs``."""
        return record_evaluation.channel_map(self.mapping, self.units, self.fs)

    def parameters(self) -> dict[str, Any]:
        """``produced_by.parameters`` of the evaluation file."""
        cmap = self.channel_map()
        return {
            "map": cmap.columns,
            "units": cmap.units,
            "fs": cmap.fs,
            "window": self.window,
            "exposure_hours": self.exposure_hours,
            "method": self.method,
            "f_max_hz": self.f_max,
            "drive": self.drive is not None,
            "strict": bool(self.strict),
            "iso2631_5_history": dict(self.spinal_history) if self.spinal_history else None,
        }


@dataclasses.dataclass(frozen=True, eq=False)
class EvaluationResult(_FileResult):
    """One measured record rated at every location it has (``evaluation.json``).

    Typed fields are the headline numbers; ``extra`` holds ``seat_back``, ``feet``,
    ``seat`` (SEAT % and transmissibility per axis), ``point_a_v_comfort`` and
    ``third_octave`` as the file has always had them.

    Every field is written under its own name in ``evaluation.json``; ``seat_pad``,
    ``drive`` and ``plots`` are left out when None, the ``extra`` keys are written at the
    top level, and ``figures`` and ``warning_lines`` are never written.

    Attributes
    ----------
    record : dict
        The record's source, window, channels and their units.
    overall_a_v_comfort : float or None
        ISO 2631-1 overall vibration total value of all locations [m/s^2].
    overall_comfort_reaction : tuple of str
        ISO 2631-1 Annex C reactions for it (spec Table 14).
    plausibility_warnings : list of dict
        The implausible values found (``strict`` makes them fail).
    produced_by : dict
        Command, versions and parameters (:meth:`EvaluateConfig.parameters`).
    seat_pad : dict or None
        Every metric of the seat pad (ISO 2631-1 a_w [m/s^2], VDV [m/s^1.75], ...).
    drive : dict or None
        The driven passenger: ``arc_eq84`` [s], disc deflections [m, rad], passenger.
    plots : tuple of str or None
        The figures' file names.
    extra : dict or None
        The file's keys not yet typed (``seat_back``, ``feet``, ``seat``, ...).
    figures : Any
        Arrays for the figures (a fresh evaluation only; never written).
    warning_lines : tuple of str
        The plausibility warnings, one line each (never written).
    """

    json_name: ClassVar[str] = "evaluation.json"

    record: dict[str, Any] = value(doc="source, window, channels and their units")
    overall_a_v_comfort: float | None = value(
        unit="m/s^2", doc="ISO 2631-1 overall vibration total value of all locations"
    )
    overall_comfort_reaction: tuple[str, ...] = value(doc="ISO 2631-1 Annex C reactions")
    plausibility_warnings: list[dict[str, Any]] = value(doc="implausible values found")
    produced_by: dict[str, Any] = value(doc="command, versions and parameters")
    seat_pad: dict[str, Any] | None = _optional(doc="every metric of the seat pad")  # noqa: RUF009
    drive: dict[str, Any] | None = _optional(doc="the driven passenger: ARC, deflections")  # noqa: RUF009
    plots: tuple[str, ...] | None = _optional(doc="the figures' file names")
    extra: dict[str, Any] | None = value(default=None, doc="the keys not yet typed")
    figures: Any = side("arrays of the figures (bands, running r.m.s., drive)")
    warning_lines: tuple[str, ...] = side("plausibility warnings, one line each")

    @property
    def arc_eq84(self) -> float | None:
        """ARC (Eq. 84) of the driven passenger [s], or None without ``drive``."""
        return None if self.drive is None else self.drive.get("arc_eq84")

    @cached_property
    def _pngs(self) -> dict[str, bytes]:
        if self.plots and self.figures is None:
            raise ParameterError(
                "this evaluation was read from a file: its figures need the arrays of a "
                "fresh evaluation (run ridecomfort evaluate again)"
            )
        out = {}
        for name in self.plots or ():
            buf = io.BytesIO()
            evaluation_plots.draw(name, self.to_dict(), self.figures, buf)
            out[name] = buf.getvalue()
        return out

    def plot(self, folder: str | os.PathLike) -> list[Path]:
        """Write the figures named in ``plots`` into `folder`; returns their paths."""
        paths = []
        for name, png in self._pngs.items():
            atomic_write_bytes(Path(folder) / name, png)
            paths.append(Path(folder) / name)
        return paths

    def write_files(self, folder: str | os.PathLike) -> list[Path]:
        """``report.html``: the verdict and the figures inline."""
        path = Path(folder) / "report.html"
        captions = evaluation_plots.CAPTIONS
        report.evaluation_report(
            path, self.to_dict(), [(png, captions.get(n, "")) for n, png in self._pngs.items()]
        )
        return [path]

    def summary(self) -> str:
        """The one-screen console text."""
        return "\n".join(record_evaluation.evaluation_summary_lines(self.to_dict()))


@dataclasses.dataclass(frozen=True, eq=False)
class EvaluationTableResult(Result):
    """Several records: one :class:`EvaluationResult` each (in its sub-folder) and the
    table of all of them (``table.json``, ``table.csv``, ``table.html``).

    Attributes
    ----------
    columns : tuple of (str, str)
        ``(column, unit)`` of the table (JSON ``columns``, as lists).
    rows : list of dict
        One row per record, column to value in the column's unit, with its ``folder``.
    evaluations : dict of str to EvaluationResult
        Sub-folder name to the record's result (written in its folder; not in
        ``table.json``).
    """

    json_name: ClassVar[str] = "table.json"

    @staticmethod
    def encode(v: Any) -> Any:
        """Strict JSON: NaN and infinities as null (:func:`record_evaluation.clean_json`)."""
        return clean_json(v)

    columns: tuple[tuple[str, str], ...] = value(doc="(column, unit) of the table")
    rows: list[dict[str, Any]] = value(doc="one row per record (column -> value)")
    evaluations: Any = side("folder -> EvaluationResult")

    def write_files(self, folder: str | os.PathLike) -> list[Path]:
        """Each record's folder (its JSON and report), ``table.csv`` and ``table.html``."""
        folder = Path(folder)
        for name, ev in (self.evaluations or {}).items():
            (folder / name).mkdir()
            atomic_write_bytes(folder / name / ev.json_name, (ev.to_json() + "\n").encode())
            ev.write_files(folder / name)
        atomic_write_bytes(folder / "table.csv", record_evaluation.table_csv(self.rows).encode())
        report.evaluation_table_report(folder / "table.html", self.rows)
        return [folder / "table.csv", folder / "table.html"]

    def plot(self, folder: str | os.PathLike) -> list[Path]:
        """Each record's figures in its sub-folder."""
        return [p for n, ev in (self.evaluations or {}).items() for p in ev.plot(Path(folder) / n)]

    @property
    def warning_lines(self) -> tuple[str, ...]:
        return tuple(ln for ev in (self.evaluations or {}).values() for ln in ev.warning_lines)

    def summary(self) -> str:
        """Each record's summary, then where the table is."""
        parts = [f"{n}/:\n{ev.summary()}" for n, ev in (self.evaluations or {}).items()]
        return "\n".join(parts)


def _record_warnings(rec) -> list:
    angular = frozenset(c for c in rec.channels if records.unit_kind(c) == "angular")
    return plausibility.check_record(rec.channels, angular=angular)


def read_records(cfg: EvaluateConfig) -> dict[str, tuple[records.Record, list]]:
    """Every record of `cfg` read and checked before any rating: path -> (record,
    plausibility warnings). With ``strict`` a warning raises :class:`ParameterError`."""
    cmap = cfg.channel_map()
    out = {}
    for path in cfg.files:
        rec = record_evaluation.read(path, cmap, fmt=cfg.fmt, window=cfg.window)
        warnings = _record_warnings(rec)
        name = os.path.basename(path)
        plausibility.raise_if_strict(warnings, cfg.strict, f"record {name}", ParameterError)
        out[path] = (rec, warnings)
    return out


def evaluate_one(
    cfg: EvaluateConfig, path: str, rec: records.Record, warnings=None, *, progress=None
) -> EvaluationResult:
    """The :class:`EvaluationResult` of record `rec` (read from `path`) under `cfg`.

    Parameters
    ----------
    cfg : EvaluateConfig
        The options.
    path : str
        The file `rec` was read from (named in the warnings).
    rec : Record
        The record, in SI (:func:`read_records`).
    warnings : list, optional
        Its plausibility warnings, if already checked (default: checked here).
    progress : callable, optional
        The drive's progress, with ``cfg.drive``.

    Returns
    -------
    EvaluationResult
        The ratings at every location, and the drive's ARC [s] with ``cfg.drive``.

    Raises
    ------
    ParameterError
        With ``cfg.strict``, a plausibility warning of the record or of the drive.
    """
    warnings = list(_record_warnings(rec) if warnings is None else warnings)
    lines = [f"{os.path.basename(path)}: {ln}" for ln in plausibility.lines(warnings)]
    ev, arrays = record_evaluation.evaluate_record(
        rec,
        exposure_duration=cfg.exposure_hours * 3600.0,
        method=cfg.method,
        f_max=cfg.f_max,
        spinal_history=cfg.spinal_history,
    )
    figures: dict[str, Any] = {"bands": arrays["bands"], "running_rms": arrays["running_rms"]}
    drive = None
    if cfg.drive is not None:
        inp = measured_input.velocities_from_accelerations(
            rec.t,
            heave=rec.channels.get("floor_az"),
            cruise=rec.channels.get("floor_ax"),
            pitch=rec.channels.get("floor_ry"),
        )
        pm = passenger.load(cfg.drive)
        run = passenger.drive(pm, inp, progress=progress)
        what = f"the passenger driven by {os.path.basename(path)}"
        drive_warnings = plausibility.check_passenger_run(run.signals, pm.q0, what)
        lines += plausibility.lines(drive_warnings)
        warnings += drive_warnings
        drive, (t_arc, arc_run) = measured_input.drive_summary(
            pm, run, neck_deflection=cfg.neck_deflection
        )
        drive["inputs"] = {k: k in rec.channels for k in ("floor_az", "floor_ax", "floor_ry")}
        drive["highpass_hz"] = measured_input.HIGHPASS_HZ
        keys = [f"{d}_{k}" for d in ("L5S1", "L4L5") for k in ("axial", "shear", "rotary")]
        figures["drive"] = (run.t, {k: run.signals[k] - pm.q0[k] for k in keys}, t_arc, arc_run)
        drive["passenger"] = str(cfg.passenger_label)
    plausibility.raise_if_strict(warnings, cfg.strict, "the evaluation")
    ev = clean_json(ev)
    plots = evaluation_plots.figure_names(ev, drive is not None) if cfg.plots else None
    typed = (
        "record",
        "overall_a_v_comfort",
        "overall_comfort_reaction",
        "seat_pad",
    )
    return EvaluationResult(
        record=ev["record"],
        overall_a_v_comfort=ev["overall_a_v_comfort"],
        overall_comfort_reaction=tuple(ev["overall_comfort_reaction"]),
        plausibility_warnings=[w.to_json() for w in warnings],
        produced_by=clean_json(
            {
                "command": "ridecomfort evaluate",
                "ridecomfort_mj": __version__,
                "versions": versions(),
                "parameters": cfg.parameters(),
            }
        ),
        seat_pad=ev.get("seat_pad"),
        drive=clean_json(drive),
        plots=tuple(plots) if plots is not None else None,
        extra={k: v for k, v in ev.items() if k not in typed},
        figures=figures,
        warning_lines=tuple(lines),
    )


def evaluate(cfg: EvaluateConfig, *, progress=None) -> EvaluationResult | EvaluationTableResult:
    """Rate every record of `cfg`: one record, its :class:`EvaluationResult`; several, an
    :class:`EvaluationTableResult`.

    Parameters
    ----------
    cfg : EvaluateConfig
        The records and the options.
    progress : callable or None
        The drive's progress (:mod:`ridecomfort_mj.progress`), with ``cfg.drive``.

    Returns
    -------
    EvaluationResult or EvaluationTableResult
        The ratings (not written).

    Raises
    ------
    ParameterError
        A record that cannot be read or mapped, bad options, or (with ``strict``) a
        plausibility warning.
    """
    recs = read_records(check(cfg))
    if len(cfg.files) == 1:
        path = cfg.files[0]
        return evaluate_one(cfg, path, *recs[path], progress=progress)
    names = record_evaluation.folder_names(list(recs))
    evaluations, rows = {}, []
    for path, (rec, warnings) in recs.items():
        ev = evaluate_one(cfg, path, rec, warnings, progress=progress)
        evaluations[names[path]] = ev
        row = record_evaluation.table_row(ev.to_dict())
        row["folder"] = names[path]
        rows.append(row)
    return EvaluationTableResult(
        columns=tuple((n, u) for n, u, _ in record_evaluation.TABLE_COLUMNS),
        rows=rows,
        evaluations=evaluations,
    )


# ---------------------------------------------------------------------------------------
# metrics
# ---------------------------------------------------------------------------------------


@dataclasses.dataclass(frozen=True, eq=False)
class MetricsResult(_FileResult):
    """Every seat-pad metric of one CSV record (``metrics.json``); ``extra`` holds the
    per-axis figures, the other standards and the other locations as the file has them.

    Every field is written under its own name; ``a_v_comfort``, ``bs6841_vdv`` and
    ``plots`` are left out when None, the ``extra`` keys are written at the top level.

    Attributes
    ----------
    record : dict
        The record's source, sampling rate [Hz], duration [s] and samples.
    plausibility_warnings : list of dict
        The implausible values found.
    produced_by : dict
        Command, versions and parameters.
    a_v_comfort : float or None
        ISO 2631-1 seat-pad vibration total value [m/s^2].
    bs6841_vdv : float or None
        BS 6841 seat-pad vibration dose value [m/s^1.75].
    plots : tuple of str or None
        The figures' file names.
    extra : dict or None
        The file's keys not yet typed.
    figures : Any
        ``(MeasuredRecord, measured.Evaluation)`` for the figures (never written).
    warning_lines : tuple of str
        The plausibility warnings, one line each (never written).

    Examples
    --------
    A file's keys survive the round trip, the untyped ones through ``extra``:

    >>> d = {"record": {"fs_hz": 100.0}, "plausibility_warnings": [], "produced_by": {},
    ...      "a_v_comfort": 0.31, "iso2631_4": {"a_v": 0.2}}
    >>> m = MetricsResult.from_dict(d)
    >>> m.a_v_comfort, m.extra, m.to_dict() == d
    (0.31, {'iso2631_4': {'a_v': 0.2}}, True)
    """

    json_name: ClassVar[str] = "metrics.json"

    record: dict[str, Any] = value(doc="source, rate, duration, samples")
    plausibility_warnings: list[dict[str, Any]] = value(doc="implausible values found")
    produced_by: dict[str, Any] = value(doc="command, versions and parameters")
    a_v_comfort: float | None = _optional(unit="m/s^2", doc="ISO 2631-1 seat-pad a_v")
    bs6841_vdv: float | None = _optional(unit="m/s^1.75", doc="BS 6841 seat-pad VDV")
    plots: tuple[str, ...] | None = _optional(doc="the figures' file names")
    extra: dict[str, Any] | None = value(default=None, doc="the keys not yet typed")
    figures: Any = side("(MeasuredRecord, measured.Evaluation) for the figures")
    warning_lines: tuple[str, ...] = side("plausibility warnings, one line each")

    def plot(self, folder: str | os.PathLike) -> list[Path]:
        """``signals.png``, ``spectra.png``, ``running_rms.png`` into `folder`."""
        if not self.plots:
            return []
        if self.figures is None:
            raise ParameterError("these metrics were read from a file: no arrays to plot")
        record, ev = self.figures
        return [Path(p) for p in metrics_plots.write_metrics_plots(record, ev, folder)]

    def summary(self) -> str:
        """The console text."""
        return "\n".join(record_evaluation.metrics_summary_lines(self.to_dict()))


_METRICS_PLOTS = ("signals.png", "spectra.png", "running_rms.png")
_LOCATION_KEYS = (
    "seat_back",
    "feet",
    "seat",
    "overall_a_v_comfort",
    "overall_comfort_reaction",
    "point_a_v_comfort",
)


def measure(
    path: str | os.PathLike,
    *,
    exposure_hours: float = 8.0,
    method: str = "fft",
    f_max: float | None = None,
    spinal_history: Mapping | None = None,
    strict: bool = False,
    plots: bool = True,
) -> MetricsResult:
    """``ridecomfort metrics``: every comfort metric of the CSV record at `path`.

    Parameters
    ----------
    path : path
        CSV with ``t`` [s] and any of ``ax ay az`` [m/s²], ``rx ry rz`` [rad/s²]; with
        ``back_*``, ``feet_*`` or ``floor_*`` columns the other locations and SEAT % too.
    exposure_hours, method, f_max, spinal_history
        As :class:`EvaluateConfig`.
    strict : bool
        A plausibility warning raises :class:`ParameterError`.
    plots : bool
        List (and draw) the figures.

    Returns
    -------
    MetricsResult
        The metrics (not written).

    Raises
    ------
    ParameterError
        A file that cannot be read as a record, bad options, or (with `strict`) a
        plausibility warning.
    """
    rating: dict[str, Any] = {"exposure_hours": exposure_hours, "method": method, "f_max": f_max}
    check(EvaluateConfig(files=(os.fspath(path),), **rating))  # the options' ranges and choices
    record_evaluation.check_csv_file(path)
    kw: dict[str, Any] = dict(
        exposure_duration=exposure_hours * 3600.0,
        method=method,
        f_max=f_max,
        spinal_history=spinal_history,
    )
    if not record_evaluation.has_location_columns(path):
        record = measured.read_measured_csv(path)  # checks the rate and the time unit
        ev = measured.evaluate(record.t, record.channels, **kw)
        metrics = ev.metrics
    else:
        rec = records.read_record(os.fspath(path), fmt="csv")
        lev = locations.evaluate_locations(rec.t, rec.channels, **kw)
        metrics = dict(lev.metrics.get("seat_pad", {}))
        metrics.update({k: lev.metrics[k] for k in _LOCATION_KEYS if k in lev.metrics})
        metrics["record"] = lev.metrics["record"]
        seat_cols = {c: v for c, v in rec.channels.items() if c in measured.COLUMN_AXIS}
        record = measured.MeasuredRecord(t=rec.t, fs=rec.fs, channels=seat_cols, source=rec.source)
        ev = measured.Evaluation(
            metrics=metrics,
            weighted={c: lev.weighted[c] for c in seat_cols},
            running_rms={c: lev.running_rms[c] for c in seat_cols},
        )
    warnings = plausibility.check_record(record.channels)
    plausibility.raise_if_strict(warnings, strict, "the record", ParameterError)
    m = clean_json(metrics)
    m["record"]["source"] = os.path.abspath(path)
    produced_by = {
        "command": "ridecomfort metrics",
        "ridecomfort_mj": __version__,
        "numpy": numpy.__version__,
        "scipy": scipy.__version__,
        "parameters": {
            "exposure_hours": exposure_hours,
            "method": method,
            "f_max_hz": f_max,
            "iso2631_5_history": dict(spinal_history) if spinal_history else None,
        },
    }
    typed = ("record", "a_v_comfort", "bs6841_vdv")
    return MetricsResult(
        record=m["record"],
        plausibility_warnings=[w.to_json() for w in warnings],
        produced_by=clean_json(produced_by),
        a_v_comfort=m.get("a_v_comfort"),
        bs6841_vdv=m.get("bs6841_vdv"),
        plots=_METRICS_PLOTS if (plots and record.channels) else None,
        extra={k: v for k, v in m.items() if k not in typed},
        figures=(record, ev),
        warning_lines=tuple(plausibility.lines(warnings)),
    )


__all__ = [
    "DRIVE_SETTING",
    "RATING",
    "EvaluateConfig",
    "EvaluationResult",
    "EvaluationTableResult",
    "MetricsResult",
    "evaluate",
    "evaluate_one",
    "measure",
    "read_records",
]
