"""``ridecomfort metrics FILE.csv --out DIR``: comfort metrics of a measured record.

Writes ``DIR/metrics.json`` (atomically: temporary file, then ``os.replace``) with every
seat-pad metric of :func:`ridecomfort_mj.metrics.measured.compute_metrics` at its top
level, the seat-back and feet locations (``seat_back``, ``feet``: columns ``back_ax``...,
``feet_ax``...), SEAT % (``seat``: with ``floor_ax``... columns) and the overall
vibration total value when the file has them, the parameters and package versions that
produced it, and PNG plots (signals, spectra, running r.m.s.). Prints a short summary.
For other file types, column names and units use ``ridecomfort evaluate``.
"""

from __future__ import annotations

import json
import math
import os
import uuid

from ridecomfort_mj.cli import _common
from ridecomfort_mj.cli.options import add_plots_argument
from ridecomfort_mj.errors import ParameterError

GZIP_MAGIC = b"\x1f\x8b"


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "metrics",
        help="comfort metrics (ISO 2631-1, BS 6841, VDI 2057) of a measured CSV record",
        description=(
            "Read a CSV with a header, 't' in s and any of ax, ay, az in m/s^2 (optionally "
            "rx, ry, rz in rad/s^2; seat back back_ax, back_ay, back_az; feet feet_ax, "
            "feet_ay, feet_az; floor floor_ax, floor_ay, floor_az for SEAT %%) and write "
            "metrics.json and plots to --out."
        ),
    )
    p.add_argument("file", metavar="FILE.csv", help="measured acceleration record")
    p.add_argument("--out", required=True, metavar="DIR", help="output directory (created)")
    _common.add_rating_arguments(p)
    add_plots_argument(p, help="write metrics.json only")
    p.add_argument(
        "--strict",
        action="store_true",
        help="fail (exit 2, nothing written) on a plausibility warning: the record's "
        "values are not accelerations in m/s^2",
    )
    _common.add_spinal_history_arguments(p)
    _common.add_force(p)
    p.set_defaults(func=run)


def clean_json(obj):
    """JSON-safe copy: numpy scalars to float, non-finite floats to None."""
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


def write_json_atomic(path: str, data) -> None:
    """Write ``data`` as JSON to ``path`` via a temporary file in the same directory,
    then ``os.replace`` (readers never see a partial file; normal file permissions)."""
    tmp = f"{path}.tmp-{os.getpid()}-{uuid.uuid4().hex[:8]}"
    try:
        with open(tmp, "x", encoding="utf-8") as fh:
            json.dump(data, fh, indent=2)
            fh.write("\n")
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def check_arguments(args) -> None:
    """Options, input file and --out checked before any computing (ParameterError)."""
    from ridecomfort_mj.io import inputs, resultdir

    _common.check_rating_arguments(args)
    _common.spinal_history(args)
    inputs.regular_file(args.file, "record")  # not a folder, FIFO or device; bounded size
    with open(args.file, "rb") as fh:
        if fh.read(2) == GZIP_MAGIC:
            raise ParameterError(
                f"{args.file} is gzip-compressed; decompress it first "
                f"(gunzip -k {args.file}) and pass the CSV"
            )
    resultdir.check_out_dir(args.out, force=args.force)


def run(args) -> int:
    check_arguments(args)
    with _common.out_folder(args) as out:
        return _run(args, str(out))


def _run(args, out: str) -> int:
    import sys

    import numpy
    import scipy

    from ridecomfort_mj import __version__, plausibility
    from ridecomfort_mj.io import records
    from ridecomfort_mj.metrics import locations, measured
    from ridecomfort_mj.plotting import metrics as plots

    extra_locations = _has_location_columns(args.file, records)
    if not extra_locations:
        record = measured.read_measured_csv(args.file)  # checks the rate and the time unit
        ev = measured.evaluate(
            record.t,
            record.channels,
            exposure_duration=args.exposure_hours * 3600.0,
            method=args.method,
            f_max=args.f_max,
            spinal_history=_common.spinal_history(args),
        )
        metrics = ev.metrics
    else:
        rec = records.read_record(args.file, fmt="csv")
        lev = locations.evaluate_locations(
            rec.t,
            rec.channels,
            exposure_duration=args.exposure_hours * 3600.0,
            method=args.method,
            f_max=args.f_max,
            spinal_history=_common.spinal_history(args),
        )
        metrics = dict(lev.metrics.get("seat_pad", {}))
        for key in (
            "seat_back",
            "feet",
            "seat",
            "overall_a_v_comfort",
            "overall_comfort_reaction",
            "point_a_v_comfort",
        ):
            if key in lev.metrics:
                metrics[key] = lev.metrics[key]
        metrics["record"] = lev.metrics["record"]
        seat_cols = {c: v for c, v in rec.channels.items() if c in measured.COLUMN_AXIS}
        record = measured.MeasuredRecord(t=rec.t, fs=rec.fs, channels=seat_cols, source=rec.source)
        ev = measured.Evaluation(
            metrics=metrics,
            weighted={c: lev.weighted[c] for c in seat_cols},
            running_rms={c: lev.running_rms[c] for c in seat_cols},
        )
    warnings = plausibility.check_record(record.channels)
    plausibility.raise_if_strict(warnings, args.strict, "the record", ParameterError)
    for line in plausibility.lines(warnings):
        print(f"ridecomfort metrics: warning: {line}", file=sys.stderr)
    metrics["record"]["source"] = os.path.abspath(args.file)
    metrics["produced_by"] = {
        "command": "ridecomfort metrics",
        "ridecomfort_mj": __version__,
        "numpy": numpy.__version__,
        "scipy": scipy.__version__,
        "parameters": {
            "exposure_hours": args.exposure_hours,
            "method": args.method,
            "f_max_hz": args.f_max,
            "iso2631_5_history": _common.spinal_history(args),
        },
    }
    metrics["plausibility_warnings"] = [w.to_json() for w in warnings]
    if not args.no_plots and record.channels:
        metrics["plots"] = [os.path.basename(p) for p in plots.write_metrics_plots(record, ev, out)]
    write_json_atomic(os.path.join(out, "metrics.json"), clean_json(metrics))
    print("\n".join(summary_lines(metrics)))
    return 0


def _has_location_columns(path: str, records) -> bool:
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


def exposure_lines(m: dict) -> list[str]:
    """A(8) against Directive 2002/44/EC and the ISO 2631-5 spinal dose, one line each."""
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


def summary_lines(m: dict) -> list[str]:
    """A few lines: the record, seat-pad a_w per axis, a_v and the other standards."""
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
