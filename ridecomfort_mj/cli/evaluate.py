"""``ridecomfort evaluate REC --out DIR``: a measured record in, every rating out.

``ridecomfort evaluate REC.csv|.mat|.tdms|.mf4 [REC ...] [--map t=Time,az=SeatPad_Z,...|
MAP.toml] [--units az=g,...] [--fs HZ] [--window T0:T1] [--strict] [--drive] --out DIR``
reads each record (:func:`ridecomfort_mj.io.records.read_record`; a TDMS or MDF channel's
own unit is used unless ``--units`` names one), checks it is plausible
(:func:`ridecomfort_mj.plausibility.check_record`: a warning, or with ``--strict`` exit 2),
rates every ISO 2631-1 location it has, A(8), ISO 2631-5, SEAT % and the seat/floor
transmissibility (:func:`ridecomfort_mj.metrics.record_evaluation.evaluate_record`); with
``--drive`` it also drives the passenger with the floor (seat-track) accelerations
(:mod:`ridecomfort_mj.passenger.measured_input`) and reports ARC and the disc deflections.

One record: ``DIR/evaluation.json`` (everything, with the record's channel map, units and
the software versions), ``DIR/report.html``, PNG figures (unless ``--no-plots``). Several
records: the same in ``DIR/<record name>/`` for each, and one table of all of them,
``DIR/table.csv`` and ``DIR/table.html``. Prints a one-screen summary per record.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

from ridecomfort_mj.cli import _common
from ridecomfort_mj.cli.options import (
    add_neck_argument,
    add_passenger_argument,
    add_plots_argument,
    passenger_parameters_from_args,
)
from ridecomfort_mj.errors import ParameterError


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "evaluate",
        help="rate a measured record (CSV, .mat, TDMS, MDF) at every ISO 2631-1 location; "
        "optionally drive the passenger with it",
        description=(
            "Read a test record, map its columns to logical channels (t; seat pad ax ay az "
            "rx ry rz; back_ax..; feet_ax..; floor_ax.. floor_ry), convert units to SI and "
            "write evaluation.json plus figures to --out."
        ),
    )
    p.add_argument(
        "file",
        metavar="REC",
        nargs="+",
        help="record(s): .csv, .mat, .tdms (extra 'tdms'), "
        ".mf4/.mdf (extra 'mdf'; other extensions with --format); several records give "
        "one table (table.csv, table.html) besides each one's results",
    )
    p.add_argument("--out", required=True, metavar="DIR", help="output directory (created)")
    p.add_argument(
        "--map",
        default=None,
        metavar="t=COL,az=COL,...|FILE.toml",
        help="logical channel = record column, or a TOML file with [map], [units] "
        "and fs (default: columns already named t, ax, ay, az, ...)",
    )
    p.add_argument(
        "--units",
        default=None,
        metavar="az=g,...",
        help="unit per logical channel: m/s^2 (default), g, mg, mm/s^2, cm/s^2, "
        "ft/s^2, in/s^2; rad/s^2, deg/s^2; time s, ms, us, min (default for a TDMS or MDF "
        "channel: the unit stored in the file; this option wins)",
    )
    p.add_argument(
        "--window",
        default=None,
        metavar="T0:T1",
        help="evaluate only T0 <= t < T1 [s] of each record (T0: or :T1 for an open end)",
    )
    p.add_argument(
        "--strict",
        action="store_true",
        help="fail (exit 2, nothing written) on a plausibility warning: a record whose "
        "values are not accelerations in the declared unit",
    )
    p.add_argument(
        "--fs",
        type=float,
        default=None,
        metavar="HZ",
        help="sampling rate, for a record without a time column [Hz]",
    )
    p.add_argument(
        "--format",
        default=None,
        choices=("csv", "mat", "tdms", "mdf"),
        help="reader (default: from the file extension)",
    )
    _common.add_rating_arguments(p)
    p.add_argument(
        "--drive",
        action="store_true",
        help="drive the passenger model with the floor (seat-track) accelerations "
        "floor_az, floor_ax, floor_ry and report ARC and disc deflections",
    )
    add_plots_argument(p, help="write evaluation.json and report.html without figures")
    _common.add_spinal_history_arguments(p)
    add_passenger_argument(p)
    add_neck_argument(p)
    p.add_argument(
        "--seat-params",
        dest="seat_params",
        type=Path,
        default=None,
        metavar="FILE",
        help="seat parameter file for --drive (TOML; template: `ridecomfort params show seat`)",
    )
    _common.add_force(p)
    p.set_defaults(func=run)


def channel_map(args):
    """The :class:`~ridecomfort_mj.io.records.ChannelMap` of the command line."""
    from ridecomfort_mj.io import records

    cols, base = {}, records.ChannelMap()
    if args.map and args.map.lower().endswith(".toml"):
        base = records.ChannelMap.from_toml(args.map)
    else:
        cols = records.parse_assignments(args.map, "--map")
    return base.merged(cols, records.parse_assignments(args.units, "--units"), args.fs)


def read(args, path: str):
    """The record at `path` with the command line's map, units, format and window."""
    from ridecomfort_mj.io import records

    rec = records.read_record(path, channel_map(args), fmt=args.format)
    window = records.parse_window(args.window)
    return rec.cut(*window) if window else rec


def record_warnings(rec) -> list:
    """Plausibility warnings of a record's acceleration channels (as ``metrics``)."""
    from ridecomfort_mj import plausibility
    from ridecomfort_mj.io import records

    angular = frozenset(c for c in rec.channels if records.unit_kind(c) == "angular")
    return plausibility.check_record(rec.channels, angular=angular)


def evaluation(args, path: str | None = None, rec=None) -> tuple[dict, dict]:
    """(evaluation dict, arrays for figures) of one record of the command line; writes
    nothing. `path` defaults to the first record; `rec` skips reading it again."""
    from ridecomfort_mj import __version__, plausibility
    from ridecomfort_mj.io import versions
    from ridecomfort_mj.metrics import record_evaluation

    _common.check_rating_arguments(args)
    path = path or args.file[0]
    cmap = channel_map(args)
    rec = rec or read(args, path)
    out, arrays = record_evaluation.evaluate_record(
        rec,
        exposure_duration=args.exposure_hours * 3600.0,
        method=args.method,
        f_max=args.f_max,
        spinal_history=_common.spinal_history(args),
    )
    warnings = record_warnings(rec)
    if args.drive:
        from ridecomfort_mj import passenger
        from ridecomfort_mj.passenger import measured_input

        inp = measured_input.velocities_from_accelerations(
            rec.t,
            heave=rec.channels.get("floor_az"),
            cruise=rec.channels.get("floor_ax"),
            pitch=rec.channels.get("floor_ry"),
        )
        pm = passenger.load(passenger_parameters_from_args(args))
        bar = _common.ProgressBar("evaluate --drive", duration=rec.duration)
        try:
            run = passenger.drive(pm, inp, progress=bar)
            bar.finish()
        finally:
            bar.close()
        what = f"the passenger driven by {os.path.basename(path)}"
        drive_warnings = plausibility.check_passenger_run(run.signals, pm.q0, what)
        arrays["drive_warnings"] = drive_warnings
        warnings += drive_warnings
        summary, running = measured_input.drive_summary(
            pm, run, neck_deflection=args.neck_deflection
        )
        summary["inputs"] = {k: k in rec.channels for k in ("floor_az", "floor_ax", "floor_ry")}
        summary["highpass_hz"] = measured_input.HIGHPASS_HZ
        out["drive"] = summary
        arrays["drive"] = (run, pm, running)
    plausibility.raise_if_strict(warnings, getattr(args, "strict", False), "the evaluation")
    out["plausibility_warnings"] = [w.to_json() for w in warnings]
    out["produced_by"] = {
        "command": "ridecomfort evaluate",
        "ridecomfort_mj": __version__,
        "versions": versions(),
        "parameters": {
            "map": cmap.columns,
            "units": cmap.units,
            "fs": cmap.fs,
            "window": args.window,
            "exposure_hours": args.exposure_hours,
            "method": args.method,
            "f_max_hz": args.f_max,
            "drive": bool(args.drive),
            "strict": bool(args.strict),
            "iso2631_5_history": _common.spinal_history(args),
        },
    }
    return out, arrays


def summary_lines(ev: dict) -> list[str]:
    """A one-screen text summary of an evaluation dict."""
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
    from ridecomfort_mj.cli.metrics import exposure_lines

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


def run(args) -> int:
    from ridecomfort_mj import plausibility
    from ridecomfort_mj.io import resultdir

    if args.drive:
        passenger_parameters_from_args(args)  # a bad preset or file fails before any work
    _common.spinal_history(args)
    resultdir.check_out_dir(args.out, force=args.force)
    recs = {}
    for path in args.file:  # read and check every record before any work or any file
        rec = read(args, path)
        warnings = record_warnings(rec)
        name = os.path.basename(path)
        plausibility.raise_if_strict(warnings, args.strict, f"record {name}", ParameterError)
        for line in plausibility.lines(warnings):
            print(f"ridecomfort evaluate: warning: {name}: {line}", file=sys.stderr)
        recs[path] = rec
    with _common.out_folder(args) as out:
        if len(args.file) == 1:
            _run(args, str(out), args.file[0], recs[args.file[0]])
            return 0
        return _run_many(args, str(out), recs)


def _folder_names(paths) -> dict[str, str]:
    """A sub-folder per record: its file name without extension, numbered where two clash."""
    stems = [Path(p).stem or "record" for p in paths]
    out = {}
    for i, (p, s) in enumerate(zip(paths, stems)):
        out[p] = s if stems.count(s) == 1 else f"{i + 1:02d}_{s}"
    return out


def _run_many(args, out: str, recs: dict) -> int:
    from ridecomfort_mj import report
    from ridecomfort_mj.io import atomic_write_bytes
    from ridecomfort_mj.metrics import record_evaluation

    rows = []
    names = _folder_names(list(recs))
    for path, rec in recs.items():
        sub = os.path.join(out, names[path])
        os.makedirs(sub)
        ev = _run(args, sub, path, rec, shown=os.path.join(args.out, names[path]))
        row = record_evaluation.table_row(ev)
        row["folder"] = names[path]
        rows.append(row)
    atomic_write_bytes(
        os.path.join(out, "table.csv"), record_evaluation.table_csv(rows).encode("utf-8")
    )
    report.evaluation_table_report(os.path.join(out, "table.html"), rows)
    print(f"wrote {os.path.join(args.out, 'table.csv')}, table.html", file=sys.stdout)
    return 0


def _run(args, out: str, path: str, rec, shown: str | None = None) -> dict:
    """Evaluate one record into the folder `out`; returns the evaluation as written."""
    from ridecomfort_mj import plausibility, report
    from ridecomfort_mj.cli.metrics import clean_json
    from ridecomfort_mj.io import atomic_write_json
    from ridecomfort_mj.plotting import evaluation as ep

    ev, arrays = evaluation(args, path, rec)
    for line in plausibility.lines(arrays.get("drive_warnings", [])):
        print(f"ridecomfort evaluate: warning: {line}", file=sys.stderr)
    plots = []
    if not args.no_plots:
        plots = [
            ep.plot_third_octave(arrays["bands"], os.path.join(out, "third_octave.png")),
            ep.plot_running_rms(arrays["running_rms"], os.path.join(out, "running_rms.png")),
        ]
        if any(s.get("transmissibility") for s in ev.get("seat", {}).values()):
            plots.append(
                ep.plot_seat_transmissibility(
                    ev["seat"], os.path.join(out, "seat_transmissibility.png")
                )
            )
        if "drive" in arrays:
            run_, pm, (t_arc, arc_run) = arrays["drive"]
            keys = (
                "L5S1_axial",
                "L5S1_shear",
                "L5S1_rotary",
                "L4L5_axial",
                "L4L5_shear",
                "L4L5_rotary",
            )
            plots.append(
                ep.plot_drive(
                    run_.t,
                    {k: run_.signals[k] - pm.q0[k] for k in keys},
                    t_arc,
                    arc_run,
                    ev["drive"]["t_start"],
                    os.path.join(out, "drive.png"),
                )
            )
        ev["plots"] = [os.path.basename(p) for p in plots]
    if args.drive:
        ev["drive"]["passenger"] = str(args.passenger)
    atomic_write_json(os.path.join(out, "evaluation.json"), clean_json(ev))
    captions = {
        "third_octave.png": "Unweighted one-third-octave band r.m.s. of every channel",
        "running_rms.png": "ISO 2631-1 running r.m.s. (1 s) of the weighted channels",
        "seat_transmissibility.png": "Seat transmissibility, seat pad over floor (ISO "
        "10326-1 style H1 estimate) with its coherence",
        "drive.png": "The six ARC deflections about q0 and the running ARC (passenger driven "
        "by the floor)",
    }
    report.evaluation_report(
        os.path.join(out, "report.html"),
        clean_json(ev),
        [(Path(p).read_bytes(), captions.get(os.path.basename(p), "")) for p in plots],
    )
    print("\n".join(summary_lines(ev)), file=sys.stdout)
    shown = shown or args.out
    print(
        f"wrote {os.path.join(shown, 'evaluation.json')}, report.html"
        + (", " + ", ".join(os.path.basename(p) for p in plots) if plots else ""),
        file=sys.stdout,
    )
    return clean_json(ev)
