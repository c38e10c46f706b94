"""One measured record, every rating: what ``ridecomfort evaluate`` computes, and the
table of many records.

:func:`evaluate_record` rates a :class:`~ridecomfort_mj.io.records.Record` at every
ISO 2631-1 location it has (:func:`~ridecomfort_mj.metrics.locations.evaluate_locations`:
seat pad with every metric of ``ridecomfort metrics`` including A(8) and ISO 2631-5, seat
back, feet, SEAT % and the seat/floor transmissibility when floor channels are given,
one-third-octave bands) and describes the record (source, window, units and where each
came from). :func:`table_row` flattens one evaluation into the row of the many-records
table; :data:`TABLE_COLUMNS` names its columns with their units; :func:`table_csv`
writes the table.

The reading side of ``ridecomfort evaluate`` and ``ridecomfort metrics`` lives here too:
:func:`channel_map` (the ``--map``/``--units``/``--fs`` options), :func:`read` (with
``--window``), :func:`check_csv_file` and :func:`has_location_columns` (``metrics``),
:func:`folder_names` (one sub-folder per record of a batch), and the console text of both
commands (:func:`evaluation_summary_lines`, :func:`metrics_summary_lines`,
:func:`exposure_lines`).
"""

from __future__ import annotations

import csv
import io as _io
import math
import os
from collections.abc import Mapping, Sequence
from pathlib import Path

from ridecomfort_mj.errors import ParameterError
from ridecomfort_mj.io import inputs, records
from ridecomfort_mj.io.records import Record
from ridecomfort_mj.metrics import locations
from ridecomfort_mj.metrics.measured import DEFAULT_EXPOSURE_DURATION

#: (column, unit, where in the evaluation dict) of the many-records table.
TABLE_COLUMNS: tuple[tuple[str, str, tuple], ...] = (
    ("record", "", ("record", "name")),
    ("duration", "s", ("record", "duration_s")),
    ("a_w,x", "m/s^2", ("seat_pad", "per_axis", "ax", "a_w_rms")),
    ("a_w,y", "m/s^2", ("seat_pad", "per_axis", "ay", "a_w_rms")),
    ("a_w,z", "m/s^2", ("seat_pad", "per_axis", "az", "a_w_rms")),
    ("a_v comfort", "m/s^2", ("seat_pad", "a_v_comfort")),
    ("VDV,z", "m/s^1.75", ("seat_pad", "per_axis", "az", "vdv")),
    ("MTVV,z", "m/s^2", ("seat_pad", "per_axis", "az", "mtvv")),
    ("crest factor,z", "-", ("seat_pad", "per_axis", "az", "crest_factor")),
    ("health zone", "", ("seat_pad", "health_guidance", "zone")),
    ("A(8)", "m/s^2", ("seat_pad", "daily_exposure", "a8")),
    ("A(8) axis", "", ("seat_pad", "daily_exposure", "a8_axis")),
    ("A(8) status", "", ("seat_pad", "daily_exposure", "a8_status")),
    ("ISO 2631-5 S_ed", "MPa", ("seat_pad", "iso2631_5", "S_ed_mpa")),
    ("ISO 2631-5 R", "-", ("seat_pad", "iso2631_5", "risk_factor_R")),
    ("BS 6841 VDV", "m/s^1.75", ("seat_pad", "bs6841_vdv")),
    ("VDI 2057:1987 K", "-", ("seat_pad", "vdi2057_k")),
    ("SEAT z", "%", ("seat", "z", "seat_rms_percent")),
    ("overall a_v", "m/s^2", ("overall_a_v_comfort",)),
    ("warnings", "", ("plausibility_warnings",)),
)


def evaluate_record(
    rec: Record,
    *,
    exposure_duration: float = DEFAULT_EXPOSURE_DURATION,
    method: str = "fft",
    f_max: float | None = None,
    spinal_history: Mapping | None = None,
) -> tuple[dict, dict]:
    """(evaluation dict, arrays for figures) of one record; writes nothing.

    The dict is :func:`~ridecomfort_mj.metrics.locations.evaluate_locations`'s with
    ``record`` replaced by the record's description (source, window, per channel its
    column, unit, where the unit came from and the factor to SI). The arrays are
    ``weighted``, ``running_rms`` and ``bands`` (one-third-octave) for the figures.
    """
    ev = locations.evaluate_locations(
        rec.t,
        rec.channels,
        exposure_duration=exposure_duration,
        method=method,
        f_max=f_max,
        spinal_history=spinal_history,
    )
    out = dict(ev.metrics)
    out["record"] = {
        **rec.describe(),
        "name": os.path.basename(rec.source),
        **{
            k: v
            for k, v in ev.metrics["record"].items()
            if k not in ("fs_hz", "duration_s", "n_samples")
        },
        "units": {k: rec.units.get(k, "SI") for k in rec.columns},
    }
    arrays = {
        "weighted": ev.weighted,
        "running_rms": ev.running_rms,
        "bands": ev.metrics["third_octave"],
    }
    return out, arrays


def _get(ev: Mapping, path: tuple):
    v = ev
    for key in path:
        if not isinstance(v, Mapping) or key not in v:
            return None
        v = v[key]
    return v


def table_row(ev: Mapping) -> dict:
    """The many-records table row of one evaluation: column -> value (None if absent)."""
    row = {}
    for name, _unit, path in TABLE_COLUMNS:
        v = _get(ev, path)
        if name == "warnings":
            v = "; ".join(w["name"] + " " + w["where"] for w in v) if v else ""
        row[name] = v
    return row


def table_header() -> list[str]:
    """Column titles with units: ``a_w,z [m/s^2]``."""
    return [f"{n} [{u}]" if u else n for n, u, _ in TABLE_COLUMNS]


def table_csv(rows: Sequence[Mapping]) -> str:
    """The many-records table as CSV text (header with units, one line per record)."""
    buf = _io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(table_header())
    for row in rows:
        w.writerow(
            [
                "" if row[n] is None else (f"{row[n]:.6g}" if isinstance(row[n], float) else row[n])
                for n, _, _ in TABLE_COLUMNS
            ]
        )
    return buf.getvalue()


GZIP_MAGIC = b"\x1f\x8b"


def channel_map(
    mapping: str | None = None, units: str | None = None, fs: float | None = None
) -> records.ChannelMap:
    """The :class:`~ridecomfort_mj.io.records.ChannelMap` of ``--map``, ``--units``, ``--fs``.

    Parameters
    ----------
    mapping : str or None
        ``t=COL,az=COL,...`` or the path of a TOML map file (``[map]``, ``[units]``, ``fs``).
    units : str or None
        ``az=g,...``: the unit per logical channel (wins over the file's).
    fs : float or None
        Sampling rate [Hz] of a record without a time column.

    Returns
    -------
    ridecomfort_mj.io.records.ChannelMap

    Examples
    --------
    >>> m = channel_map("t=Time,az=Seat", "az=g")
    >>> m.columns["az"], m.units["az"]
    ('Seat', 'g')
    """
    cols, base = {}, records.ChannelMap()
    if mapping and mapping.lower().endswith(".toml"):
        base = records.ChannelMap.from_toml(mapping)
    else:
        cols = records.parse_assignments(mapping, "--map")
    return base.merged(cols, records.parse_assignments(units, "--units"), fs)


def read(
    path: str | os.PathLike,
    cmap: records.ChannelMap,
    *,
    fmt: str | None = None,
    window: str | None = None,
) -> Record:
    """The record at `path` read with `cmap` and reader `fmt`, cut to ``T0:T1`` `window`."""
    rec = records.read_record(os.fspath(path), cmap, fmt=fmt)
    cut = records.parse_window(window)
    return rec.cut(*cut) if cut else rec


def check_csv_file(path: str | os.PathLike) -> None:
    """A one-line :class:`ParameterError` unless `path` is a regular, bounded, uncompressed
    file (``ridecomfort metrics`` reads CSV only)."""
    inputs.regular_file(os.fspath(path), "record")  # not a folder, FIFO or device
    with open(path, "rb") as fh:
        if fh.read(2) == GZIP_MAGIC:
            raise ParameterError(
                f"{path} is gzip-compressed; decompress it first (gunzip -k {path}) and pass "
                "the CSV"
            )


def has_location_columns(path: str | os.PathLike) -> bool:
    """True if the CSV header names seat-back, feet or floor columns (then every column must
    be a logical name of :mod:`ridecomfort_mj.io.records`)."""
    with open(path, encoding="utf-8-sig", errors="replace") as fh:
        header = next((ln for ln in fh if ln.strip() and not ln.lstrip().startswith("#")), "")
    names = [h.lower() for h in records.csv_header_names(header)]
    if not any(n.startswith(("back_", "feet_", "floor_")) for n in names):
        return False
    unknown = [n for n in names if n not in (records.TIME, *records.LOGICAL_CHANNELS)]
    if unknown:
        raise ParameterError(
            f"{path}: unknown column(s) {unknown}; valid columns: "
            f"{', '.join((records.TIME, *records.LOGICAL_CHANNELS))}"
        )
    return True


def folder_names(paths: Sequence[str]) -> dict[str, str]:
    """A sub-folder per record: its file name without extension, numbered where two clash.

    Examples
    --------
    >>> folder_names(["a/run.csv", "b/run.csv", "c/other.mat"])
    {'a/run.csv': '01_run', 'b/run.csv': '02_run', 'c/other.mat': 'other'}
    """
    stems = [Path(p).stem or "record" for p in paths]
    return {
        p: s if stems.count(s) == 1 else f"{i + 1:02d}_{s}"
        for i, (p, s) in enumerate(zip(paths, stems))
    }


def clean_json(obj):
    """JSON-safe copy: numpy scalars to float, non-finite floats to None.

    Examples
    --------
    >>> clean_json({"a": float("nan"), "b": (1, 2.5), "c": True})
    {'a': None, 'b': [1, 2.5], 'c': True}
    """
    if isinstance(obj, dict):
        return {str(k): clean_json(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [clean_json(v) for v in obj]
    if isinstance(obj, bool) or obj is None or isinstance(obj, str):
        return obj
    if isinstance(obj, int):
        return obj
    try:
        v = float(obj)
    except (TypeError, ValueError):
        return str(obj)
    return v if math.isfinite(v) else None


def exposure_lines(m: Mapping) -> list[str]:
    """A(8) against Directive 2002/44/EC and the ISO 2631-5 spinal dose, one line each, of a
    seat-pad metrics dict (``ridecomfort metrics``' top level, ``evaluate``'s ``seat_pad``)."""
    out = []
    d = m.get("daily_exposure")
    if d:
        out.append(
            f"A(8) {d['a8']:.3g} m/s^2 ({d['a8_axis']}, {d['a8_status']} "
            f"{d['a8_action_value']:g}/{d['a8_limit_value']:g}; Directive 2002/44/EC) over "
            f"{d['exposure_duration_s'] / 3600:g} h"
        )
    s = m.get("iso2631_5")
    if s:
        out.append(
            f"ISO 2631-5:2018 S_ed {s['S_ed_mpa']:.3g} MPa, R {s['risk_factor_R']:.3g} "
            f"({s['risk_level']} risk; {s['n_peaks']} response peaks)"
        )
    return out


def metrics_summary_lines(m: Mapping) -> list[str]:
    """``ridecomfort metrics``' console text: the record, seat-pad a_w per axis, a_v and the
    other standards, the other locations' a_v and SEAT %."""
    r = m["record"]
    lines = [
        f"{os.path.basename(r.get('source', ''))}: {r['duration_s']:.2f} s at {r['fs_hz']:.6g} Hz"
    ]
    if "per_axis" in m:
        aw = ", ".join(f"{c} {v['a_w_rms']:.4g}" for c, v in m["per_axis"].items())
        lines.append(f"seat pad a_w r.m.s. [m/s^2]: {aw}")
        lines.append(
            f"a_v comfort {m['a_v_comfort']:.4g} m/s^2 ({' / '.join(m['comfort_reaction'])}); "
            f"BS 6841 VDV {m['bs6841_vdv']:.4g} m/s^1.75"
            + (f"; VDI 2057:1987 K {m['vdi2057_k']:.4g}" if m.get("vdi2057_k") is not None else "")
        )
    lines += exposure_lines(m)
    for loc in ("seat_back", "feet"):
        if loc in m:
            lines.append(f"{loc}: a_v comfort {m[loc]['a_v_comfort']:.4g} m/s^2")
    for a, s in m.get("seat", {}).items():
        if s["seat_rms_percent"] is not None:
            lines.append(f"SEAT {a}: {s['seat_rms_percent']:.1f} % (r.m.s.)")
    return lines


def evaluation_summary_lines(ev: Mapping) -> list[str]:
    """``ridecomfort evaluate``'s one-screen text of one evaluation dict."""
    r = ev["record"]
    lines = [
        f"record {os.path.basename(r['source'])}: {r['duration_s']:.2f} s at "
        f"{r['fs_hz']:.6g} Hz, channels {', '.join(r['channels'])}"
    ]
    seat = ev.get("seat_pad")
    if seat:
        aw = ", ".join(f"{c} {v['a_w_rms']:.4g}" for c, v in seat["per_axis"].items())
        lines.append(f"seat pad   a_w r.m.s. [m/s^2]: {aw}")
        lines.append(
            f"           a_v comfort {seat['a_v_comfort']:.4g} m/s^2 "
            f"({' / '.join(seat['comfort_reaction'])}); health zone "
            f"{seat['health_guidance'].get('zone')}; BS 6841 VDV {seat['bs6841_vdv']:.4g} m/s^1.75"
        )
        if seat.get("vdi2057_k") is not None:
            lines.append(
                f"           VDI 2057:1987 K {seat['vdi2057_k']:.4g} "
                f"({seat['vdi2057_interpretation']}); "
                f"absorbed power {seat['absorbed_power_w']:.4g} W"
            )
    for loc in ("seat_back", "feet"):
        if loc in ev:
            aw = ", ".join(f"{a} {v['a_w_rms']:.4g}" for a, v in ev[loc]["per_axis"].items())
            lines.append(
                f"{loc:<10} a_w r.m.s. [m/s^2]: {aw}; a_v {ev[loc]['a_v_comfort']:.4g} m/s^2"
            )
    lines.append(
        f"overall    a_v {ev['overall_a_v_comfort']:.4g} m/s^2 "
        f"({' / '.join(ev['overall_comfort_reaction'])})"
    )
    lines += ["           " + ln for ln in exposure_lines(seat or {})]
    for a, s in ev.get("seat", {}).items():
        if s["seat_rms_percent"] is not None:
            lines.append(
                f"SEAT {a}     {s['seat_rms_percent']:.1f} % (r.m.s.), "
                f"{s['seat_vdv_percent']:.1f} % (VDV)"
            )
        else:
            lines.append(f"SEAT {a}     not defined: the floor {a} channel is zero")
    if "drive" in ev:
        d = ev["drive"]
        lines.append(
            f"passenger  ARC (Eq. 84) {d['arc_eq84']:.4g} s over {d['duration']:.2f} s "
            f"after {d['t_start']:g} s; L4L5 shear r.m.s. "
            f"{d['deflection_rms']['L4L5_shear'] * 1e3:.4g} mm"
        )
    return lines


__all__ = [
    "GZIP_MAGIC",
    "TABLE_COLUMNS",
    "channel_map",
    "check_csv_file",
    "clean_json",
    "evaluate_record",
    "evaluation_summary_lines",
    "exposure_lines",
    "folder_names",
    "has_location_columns",
    "metrics_summary_lines",
    "read",
    "table_csv",
    "table_header",
    "table_row",
]
