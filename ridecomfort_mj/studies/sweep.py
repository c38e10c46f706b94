"""Parameter sweeps: speed x road class x seat position x backrest angle x parameter fields.

Every combination of the swept values (:class:`SweepSpec`, a full factorial grid) is one
point; each point is one run of the study runner (:func:`ridecomfort_mj.studies.runner.run_study`:
processes or Dask, resumable, failed points reported, never averaged). The result is one
tidy table, one row per point: the point's coordinates, then its ratings at the seat surface
(ISO 2631-1, BS 6841, VDI 2057, absorbed power), the spine's ARC (Eq. 84) and the car's CG
heave acceleration.

The ride of a point
-------------------
* road: ISO 8608 class ``road`` with the fixed seed ``road_seed`` for every point (common
  random numbers: two points differ only by what is swept, not by the road's realisation);
  length from :func:`ridecomfort_mj.vehicle.required_road_length`;
* car (Chapter 3) with the point's vehicle parameters at ``speed`` for ``duration``;
* passenger (Chapter 2) in seat ``seat`` with the point's seat parameters and backrest
  angle β, at its static equilibrium; ``mode="one-way"`` (default, as the dissertation:
  the car's seat-track motion drives the passenger-only model) or ``"scene"`` (car + seat +
  passenger in one two-way coupled model);
* passive seat (no controller);
* ratings over ``t >= t_start`` (the start transient is skipped, as in the demo).

Seat-surface axes (ISO 2631-1 basicentric, x forward, y left, z up): x and z are the hip
cushion mass's accelerations (passenger −x is forward, so x = −acc_cushion_x); y, which the
sagittal passenger does not have, is the seat track's lateral acceleration (chassis y,
interpolated onto the passenger's time base in one-way mode).
"""

from __future__ import annotations

import dataclasses
import functools
import itertools
import math
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, ClassVar

import numpy as np

from ridecomfort_mj import io, passenger, plausibility, scene, vehicle
from ridecomfort_mj import road as road_mod
from ridecomfort_mj.errors import StudyInputError
from ridecomfort_mj.io import atomic_path, atomic_write_bytes, save_figure
from ridecomfort_mj.metrics import arc, measured
from ridecomfort_mj.parameter_files import apply_values, to_si
from ridecomfort_mj.passenger.parameters import DEG, PassengerParameters, Seat
from ridecomfort_mj.plotting import sweeps as plots
from ridecomfort_mj.results import Result, value
from ridecomfort_mj.settings import parse_texts, setting
from ridecomfort_mj.studies import runner
from ridecomfort_mj.vehicle.parameters import VehicleParameters

STUDY = "sweep"
WORKER_PRELOAD = runner.RIDE_WORKER_PRELOAD
MODES = ("one-way", "scene")
#: Time a run must go on past t_start + 1 s [s]. A run's samples stop one step before its
#: end (the car's 1 ms step measured: --duration 2 rated 0.999 s after t_start = 1 s, less
#: than the 1 s running r.m.s. window), so the last step is added; 10 ms covers any step
#: of the models (the car's and the passenger's are at most a few ms).
RATING_MARGIN = 0.01
#: Axes of the grid, in the table's column order; parameter fields follow as
#: ``vehicle.<field>`` / ``seat.<field>`` columns.
AXES = ("speed", "road", "seat", "backrest_deg")
#: Unit of every column of the table (parameter-field columns: their field's SI unit).
UNITS = {
    "point": "-",
    "speed": "m/s",
    "road": "ISO 8608 class",
    "seat": "seat track",
    "backrest_deg": "deg",
    "status": "ok | failed",
    "error": "-",
    "plausibility": "-",
    "a_wx": "m/s^2",
    "a_wy": "m/s^2",
    "a_wz": "m/s^2",
    "a_v": "m/s^2",
    "comfort_reaction": "ISO 2631-1 Annex C",
    "bs6841_vdv": "m/s^1.75",
    "vdi2057_k": "-",
    "absorbed_power_w": "W",
    "arc": "s",
    "cg_heave_acc_rms": "m/s^2",
}
#: Metric columns, in order; any one can be drawn by :func:`carpet_plot`.
METRICS = (
    "a_wx",
    "a_wy",
    "a_wz",
    "a_v",
    "bs6841_vdv",
    "vdi2057_k",
    "absorbed_power_w",
    "arc",
    "cg_heave_acc_rms",
)
PARAM_GROUPS = {"vehicle": VehicleParameters, "seat": Seat}


@dataclass(frozen=True)
class SweepSpec:
    """The grid and the ride conditions of a sweep (SI units unless the name says deg).

    Attributes
    ----------
    speed : tuple of float
        Car speeds [m/s], each in (0, 70].
    road : tuple of str
        ISO 8608 classes A..H.
    seat : tuple of str
        Seat tracks fl, fr, rl, rr.
    backrest_deg : tuple of float
        Backrest angles β [deg] (0 = upright, positive reclined; -10..45).
    fields : tuple of (str, tuple)
        Swept parameter fields, ``("vehicle.total_mass", (1200.0, 1500.0))``; values as in a
        parameter file (a number in the field's SI unit or ``"<number> <unit>"``).
    vehicle, seat_params : dataclass
        The base vehicle and seat parameters (``--vehicle`` / ``--seat-params`` files).
    passenger : PassengerParameters
        The base passenger (``--passenger PRESET|FILE``); its seat is ``seat_params``.
    duration : float
        Simulated time per point [s].
    t_start : float
        Ratings and ARC over t >= t_start [s] (assumed 1 s, as the demo).
    road_seed : int
        Seed of every point's road (common random numbers).
    mode : {"one-way", "scene"}

    The fields with a setting are the options of ``ridecomfort sweep`` (``road`` is
    ``--roads``, ``backrest_deg`` ``--backrest``, ``fields`` ``--vary``); an axis may be
    given as the option's text, a swept field as ``"GROUP.FIELD=V1,V2"``.

    Examples
    --------
    >>> spec = SweepSpec(speed="10:20:5", road="A,B", fields=("vehicle.total_mass=1200",))
    >>> spec.speed, spec.road, spec.fields
    ((10.0, 15.0, 20.0), ('A', 'B'), (('vehicle.total_mass', (1200.0,)),))
    """

    speed: tuple[float, ...] = setting(
        (25.0,), unit="m/s", doc="speeds: a,b,c or start:stop:step", parse=lambda t, f: _range(t, f)
    )
    road: tuple[str, ...] = setting(
        ("A",),
        flag="--roads",
        old="--road",
        metavar="ROADS",
        doc="ISO 8608 classes, comma-separated (A..H)",
        parse=lambda t, f: _values(t, f),
    )
    seat: tuple[str, ...] = setting(
        ("rr",),
        doc="seat positions, comma-separated (fl, fr, rl, rr)",
        parse=lambda t, f: _values(t, f),
    )
    backrest_deg: tuple[float, ...] = setting(
        (0.0,),
        flag="--backrest",
        metavar="BACKREST",
        unit="deg",
        doc="backrest angles (-10..45): a,b or start:stop:step",
        parse=lambda t, f: _range(t, f),
    )
    fields: tuple[tuple[str, tuple[Any, ...]], ...] = setting(
        (),
        flag="--vary",
        append=True,
        metavar="GROUP.FIELD=V1,V2",
        doc="sweep a parameter-file field too, e.g. vehicle.total_mass=1200,1500 or "
        "'seat.cushion_stiffness=60 kN/m,80 kN/m' (repeatable; fields: "
        "`ridecomfort params show vehicle|seat`)",
    )
    vehicle: VehicleParameters = field(default_factory=VehicleParameters)
    seat_params: Seat = field(default_factory=Seat)
    #: the base passenger (a preset or a ``--passenger FILE``); ``seat_params`` replaces its seat
    passenger: PassengerParameters = field(default_factory=PassengerParameters)
    duration: float = setting(10.0, unit="s", doc="simulated time per point")
    t_start: float = 1.0
    road_seed: int = 0
    mode: str = setting(
        "one-way",
        metavar="one-way|scene",
        doc="one-way: the car's seat motion drives the passenger (the dissertation's way); "
        "scene: car + seat + passenger in one two-way coupled model",
    )

    def __post_init__(self) -> None:
        """An axis given as its option's text (``"10:40:5"``, ``"A,B"``) and a swept field
        as ``"GROUP.FIELD=V1,V2"`` become their tuples (StudyInputError naming the option)."""
        parse_texts(self)
        fields = tuple(parse_field_sweep(v) if isinstance(v, str) else v for v in self.fields)
        object.__setattr__(self, "fields", fields)

    def validate(self) -> SweepSpec:
        """Check every axis and value (StudyInputError / ParameterError say what is allowed)."""
        for name in AXES:
            if not getattr(self, name):
                raise StudyInputError(f"sweep axis {name!r} has no values")
        for v in self.speed:
            if not (isinstance(v, (int, float)) and math.isfinite(v) and 0 < v <= 70):
                raise StudyInputError(f"speed {v!r} m/s is outside the allowed range (0, 70] m/s")
        for r in self.road:
            road_mod.road_name(r, road_mod.ISO8608_CLASSES, error=StudyInputError)
        for s in self.seat:
            if s not in vehicle.SEATS:
                raise StudyInputError(f"seat {s!r}: allowed are {', '.join(vehicle.SEATS)}")
        for b in self.backrest_deg:
            if not (isinstance(b, (int, float)) and -10 <= b <= 45):
                raise StudyInputError(
                    f"backrest angle {b!r} deg is outside the allowed range "
                    "-10..45 deg (0 = upright, positive = reclined)"
                )
        if self.mode not in MODES:
            raise StudyInputError(f"mode {self.mode!r}: allowed are {', '.join(MODES)}")
        if not (math.isfinite(self.t_start) and self.t_start >= 0):
            raise StudyInputError(f"t_start must be >= 0 s, got {self.t_start!r}")
        shortest = self.t_start + measured.MIN_DURATION + RATING_MARGIN
        if not (
            math.isfinite(self.duration) and self.duration >= shortest and self.duration <= 600
        ):
            raise StudyInputError(
                f"duration must be in [t_start + {measured.MIN_DURATION + RATING_MARGIN:g}, "
                f"600] s = [{shortest:g}, 600] s, got {self.duration!r}: the ratings need "
                f"{measured.MIN_DURATION:g} s of samples after t_start (ISO 2631-1 running "
                f"r.m.s.) and a run's last sample lies a step before its end"
            )
        seen = set()
        for name, values in self.fields:
            group, _, fname = name.partition(".")
            if group not in PARAM_GROUPS or not fname:
                raise StudyInputError(
                    f"swept field {name!r}: write it as vehicle.<field> or "
                    "seat.<field> (fields: `ridecomfort params show vehicle|seat`)"
                )
            if name in seen:
                raise StudyInputError(f"swept field {name!r} is given twice")
            seen.add(name)
            if not values:
                raise StudyInputError(f"swept field {name!r} has no values")
            base = self.vehicle if group == "vehicle" else self.seat_params
            for v in values:
                apply_values(base, {fname: v}, where=f"--vary {group}.")
        return dataclasses.replace(
            self,
            road=tuple(str(r).upper() for r in self.road),
            speed=tuple(float(v) for v in self.speed),
            backrest_deg=tuple(float(v) for v in self.backrest_deg),
        )

    def describe(self, backend: str) -> str:
        """``sweep: 4 points (2 speed x 2 road x 1 seat x 1 backrest_deg), serial``."""
        n = len(self.points())
        return (
            f"sweep: {n} points ({' x '.join(f'{len(getattr(self, a))} {a}' for a in AXES)}"
            + "".join(f" x {len(v)} {k}" for k, v in self.fields)
            + f"), {backend}"
        )

    def points(self) -> list[dict]:
        """Every grid point as a dict of its coordinates (speed slowest ... fields fastest)."""
        names = list(AXES) + [n for n, _ in self.fields]
        values = [getattr(self, a) for a in AXES] + [tuple(v) for _, v in self.fields]
        return [dict(zip(names, combo)) for combo in itertools.product(*values)]


# ---------------------------------------------------------------------------------------
# one point (module level: runs in study workers)
# ---------------------------------------------------------------------------------------


def point_parameters(params: dict, pt: dict) -> tuple[VehicleParameters, PassengerParameters]:
    """The vehicle and passenger parameters of point `pt` of a sweep's runner `params`."""
    vp = VehicleParameters(**params["vehicle"])
    seat = Seat(**params["seat_params"])
    base = (
        io.dataclass_from_dict(PassengerParameters, params["passenger"])
        if params.get("passenger")
        else PassengerParameters()
    )
    vals: dict[str, dict] = {"vehicle": {}, "seat": {}}
    for k, v in pt.items():
        group, dot, fname = k.partition(".")
        if dot and group in vals:
            vals[group][fname] = v
    vp = apply_values(vp, vals["vehicle"])
    seat = apply_values(seat, vals["seat"])
    pp = dataclasses.replace(base, seat=seat).with_backrest_angle(float(pt["backrest_deg"]) * DEG)
    return vp, pp


@functools.lru_cache(maxsize=4)
def _passenger(pp: PassengerParameters):
    return passenger.load(pp)


def seat_surface(t_p: np.ndarray, sig: dict, car: vehicle.CarRun, seat: str) -> dict:
    """ISO 2631-1 seat-surface channels (module docstring) on the passenger time base."""
    ay = np.interp(t_p, car.t, car.seat_track_acc[seat][:, 1])
    return {
        "ax": -np.asarray(sig["acc_cushion_x"]),
        "ay": ay,
        "az": np.asarray(sig["acc_cushion_z"]),
    }


def ratings(t: np.ndarray, channels: dict, q: dict, q0: dict, t_start: float) -> dict:
    """Seat-surface ratings and ARC over t >= t_start (the table's metric columns)."""
    sel = t >= t_start
    m = measured.evaluate(t[sel], {k: v[sel] for k, v in channels.items()}).metrics
    arc_total = arc.arc_total(t[sel], {k: np.asarray(v)[sel] for k, v in q.items()}, q0)
    return {
        "a_wx": m["per_axis"]["ax"]["a_w_rms"],
        "a_wy": m["per_axis"]["ay"]["a_w_rms"],
        "a_wz": m["per_axis"]["az"]["a_w_rms"],
        "a_v": m["a_v_comfort"],
        "comfort_reaction": "/".join(m["comfort_reaction"]),
        "bs6841_vdv": m["bs6841_vdv"],
        "vdi2057_k": m["vdi2057_k"],
        "absorbed_power_w": m["absorbed_power_w"],
        "arc": float(arc_total),
    }


def sweep_point(params: dict, index: int, seed: int) -> dict:
    """One point: road, car, passenger, ratings (runner entry point; `seed` unused: the road
    seed is the sweep's ``road_seed``, the same for every point)."""
    pt = params["points"][index]
    vp, pp = point_parameters(params, pt)
    speed, duration, seat = float(pt["speed"]), float(params["duration"]), pt["seat"]
    length = vehicle.required_road_length(speed, duration, vp)
    rd = road_mod.iso8608(pt["road"], length, seed=int(params["road_seed"]))
    x0 = max(0.0, float(rd.x[0]) + vp.b + 1.0)  # rear wheels on the profile, as simulate
    pm = _passenger(pp)
    holder = {}

    def grab(t, data):
        holder["data"] = data

    if params["mode"] == "scene":
        sc = scene.build_scene(pm, vparams=vp, seat=seat, road=rd, visual=False)
        sr = scene.run_scene(sc, rd, speed=speed, duration=duration, x0=x0, on_step=grab)
        car, t_p, sig = sr.car, sr.t, sr.passenger
    else:
        car = vehicle.run(rd, params=vp, speed=speed, duration=duration, x0=x0, on_step=grab)
    runner.check_warnings(holder["data"], float(car.t[-1]), f"sweep point {index} car")
    if params["mode"] != "scene":
        dr = scene.run_one_way(pm, car, seat)
        t_p, sig = dr.t, dr.signals
    defl = {k: sig[k] for k in arc.ARC_TERMS_9}
    runner.check_signals(defl, t=t_p, what="disc deflection")
    # the checks of simulate: a run-away spine fails the point, a limit passed is named
    warnings = plausibility.check_passenger_run(sig, pm.q0, f"sweep point {index}")
    warnings = plausibility.check_car_run(car, seat) + warnings
    out = ratings(t_p, seat_surface(t_p, sig, car, seat), sig, pm.q0, float(params["t_start"]))
    out["plausibility"] = "; ".join(plausibility.lines(warnings))
    sel = car.t >= float(params["t_start"])
    out["cg_heave_acc_rms"] = float(np.sqrt(np.mean(car.cg_heave_acc[sel] ** 2)))
    return out


# ---------------------------------------------------------------------------------------
# the sweep
# ---------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class SweepResult(Result):
    """The table and the provenance of a sweep: ``sweep.json`` (with ``sweep.csv``,
    ``sweep.parquet`` and the carpet plot ``carpet_<metric>.png`` beside it).

    Attributes
    ----------
    columns : tuple of str
        Column names in order (coordinates, status, metrics).
    rows : list of dict
        One per point, in grid order; failed points carry ``status="failed"`` and ``error``
        with empty metrics.
    units : dict
        Unit of every column.
    spec : dict
        The sweep's axes and ride conditions (JSON key ``sweep``).
    provenance : dict
        The runner's record (seeds, code version, backend, failed runs).
    parameter_files : dict or None
        The parameter files used and their copies (set by the command).
    versions : dict or None
        The versions of the code and its dependencies.
    files : tuple of str
        The files written beside ``sweep.json``.
    metric : str
        The metric of the carpet plot.
    """

    json_name: ClassVar[str] = "sweep.json"

    columns: tuple[str, ...] = value(unit="")
    rows: list[dict[str, Any]] = value(unit="", doc="units of each column in `units`")
    units: dict[str, str] = value(unit="")
    spec: dict[str, Any] = value(unit="", key="sweep")
    provenance: dict[str, Any] = value(unit="")
    parameter_files: dict[str, Any] | None = value(unit="", default=None)
    versions: dict[str, Any] | None = value(unit="", default=None)
    files: tuple[str, ...] = value(unit="", default=("sweep.csv", "sweep.parquet"))
    metric: str = value(unit="", default="a_v")

    @property
    def failed(self) -> list[dict]:
        """The rows of the failed points."""
        return [r for r in self.rows if r["status"] != "ok"]

    @property
    def exit_code(self) -> int:
        """1 if a point failed, else 0."""
        return 1 if self.failed else 0

    def write_files(self, folder) -> list[Path]:
        """``sweep.csv`` and ``sweep.parquet``."""
        return [
            write_csv(self, Path(folder) / "sweep.csv"),
            write_parquet(self, Path(folder) / "sweep.parquet"),
        ]

    def plot(self, folder) -> list[Path]:
        """``carpet_<metric>.png`` (nothing when every point failed)."""
        path = carpet_plot(self, self.metric, Path(folder) / f"carpet_{self.metric}.png")
        return [] if path is None else [path]

    def summary(self) -> str:
        """The points run, failed and reused, then one line per distinct error."""
        n = len(self.rows)
        plot = [f for f in self.files if f.startswith("carpet_")]
        lines = [
            "wrote sweep.csv, sweep.parquet, sweep.json"
            + (f", {plot[0]}" if plot else " (no carpet plot: every point failed)")
            + f" ({n} points, {len(self.failed)} failed, "
            f"{self.provenance.get('n_reused', 0)} reused)"
        ]
        lines += [f"  {line}" for line in failure_lines(self)]
        if self.failed:
            lines.append("  (the error column of sweep.csv holds each full message)")
        return "\n".join(lines)


def runner_params(spec: SweepSpec) -> dict:
    """The JSON-ready parameters handed to every run (they key the stored results)."""
    return {
        "points": spec.points(),
        "vehicle": dataclasses.asdict(spec.vehicle),
        "seat_params": dataclasses.asdict(spec.seat_params),
        "passenger": io.params_dict(spec.passenger),
        "duration": spec.duration,
        "t_start": spec.t_start,
        "road_seed": spec.road_seed,
        "mode": spec.mode,
    }


def run(
    spec: SweepSpec,
    *,
    out: str | Path,
    backend: str = "processes",
    workers: int | None = None,
    scheduler: str | None = None,
    progress: bool | Callable = False,
    retry_failed: bool = False,
    metric: str = "a_v",
) -> SweepResult:
    """Run (or resume) the sweep; stored runs go to ``out/runs/`` (see the runner).

    Parameters
    ----------
    spec : SweepSpec
        The grid and the ride conditions.
    out : path
        The result folder (runs stored under ``out/runs``).
    backend, workers, scheduler
        The study runner's executor.
    progress : callable, optional
        ``progress(done, total, what)`` after every point.
    retry_failed : bool
        Recompute points stored as failed.
    metric : str
        The metric of the carpet plot (one of :data:`METRICS`).

    Returns
    -------
    SweepResult
    """
    if metric not in METRICS:
        raise StudyInputError(f"--metric {metric!r}: allowed are {', '.join(METRICS)}")
    spec = spec.validate()
    params = runner_params(spec)
    pts = params["points"]
    res = runner.run_study(
        STUDY,
        sweep_point,
        params,
        len(pts),
        seed=0,
        out=out,
        backend=backend,
        workers=workers,
        scheduler=scheduler,
        progress=progress,
        retry_failed=retry_failed,
    )
    by_index = {r.index: r for r in res.runs}
    coords = list(pts[0])
    columns = tuple(
        ["point", *coords, "status", *METRICS, "comfort_reaction", "plausibility", "error"]
    )
    rows = []
    si = {}  # a swept field's column holds its SI value (the file may write "60 kN/m")
    for name, _ in spec.fields:
        group, _, fname = name.partition(".")
        f = next(f for f in dataclasses.fields(PARAM_GROUPS[group]) if f.name == fname)
        si[name] = functools.partial(to_si, field=f)
    for i, pt in enumerate(pts):
        r = by_index[i]
        pcoords = {k: (si[k](v) if k in si else v) for k, v in pt.items()}
        row: dict[str, Any] = {"point": i, **pcoords, "status": "ok" if r.ok else "failed"}
        vals = (r.value or {}) if r.ok else {}
        row.update({m: vals.get(m) for m in METRICS})
        row["comfort_reaction"] = vals.get("comfort_reaction")
        row["plausibility"] = vals.get("plausibility")
        row["error"] = None if r.ok else r.error
        rows.append(row)
    units = dict(UNITS)
    for name, _ in spec.fields:
        group, _, fname = name.partition(".")
        f = next(f for f in dataclasses.fields(PARAM_GROUPS[group]) if f.name == fname)
        units[name] = f.metadata["unit"]
    spec_record = {
        "axes": {a: list(getattr(spec, a)) for a in AXES},
        "fields": {n: list(v) for n, v in spec.fields},
        "duration": spec.duration,
        "t_start": spec.t_start,
        "road_seed": spec.road_seed,
        "mode": spec.mode,
        "n_points": len(pts),
    }
    ok = any(r["status"] == "ok" for r in rows)
    return SweepResult(
        columns=columns,
        rows=rows,
        units={c: units.get(c, "-") for c in columns},
        spec=spec_record,
        provenance=res.provenance(),
        versions=io.versions(),
        files=("sweep.csv", "sweep.parquet", *([f"carpet_{metric}.png"] if ok else [])),
        metric=metric,
    )


# ---------------------------------------------------------------------------------------
# outputs: CSV, Parquet, carpet plot
# ---------------------------------------------------------------------------------------


def write_csv(result: SweepResult, path: str | Path) -> Path:
    """The table as CSV (header = column names; units in ``sweep.json``)."""
    import csv
    import io as _io

    buf = _io.StringIO()
    w = csv.DictWriter(buf, fieldnames=list(result.columns), lineterminator="\n")
    w.writeheader()
    for row in result.rows:
        w.writerow(
            {
                k: ("" if v is None else repr(v) if isinstance(v, float) else v)
                for k, v in row.items()
            }
        )
    atomic_write_bytes(path, buf.getvalue().encode())
    return Path(path)


def write_parquet(result: SweepResult, path: str | Path) -> Path:
    """The table as Parquet (pyarrow); each column's unit is in its field metadata."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    arrays, fields = [], []
    for c in result.columns:
        col = [row.get(c) for row in result.rows]
        arr = pa.array(col)
        arrays.append(arr)
        fields.append(pa.field(c, arr.type, metadata={"unit": result.units.get(c, "-")}))
    table = pa.Table.from_arrays(arrays, schema=pa.schema(fields))
    with atomic_path(path) as tmp:
        pq.write_table(table, tmp)
    return Path(path)


def varying_axes(result: SweepResult) -> list[str]:
    """Coordinates that take more than one value, in column order."""
    return plots.varying_axes(result.columns, result.rows)


def carpet_plot(
    result: SweepResult,
    metric: str,
    path: str | Path,
    *,
    x: str | None = None,
    family: str | None = None,
) -> Path | None:
    """Carpet plot of `metric` (:func:`ridecomfort_mj.plotting.sweeps.carpet_figure`)
    written to `path`. Failed points are left out; when every point failed there is
    nothing to draw: no file is written, None returned."""
    if metric not in METRICS:
        raise StudyInputError(f"metric {metric!r}: allowed are {', '.join(METRICS)}")
    if not any(r["status"] == "ok" for r in result.rows):
        return None
    fig = plots.carpet_figure(result.columns, result.rows, result.units, metric, x=x, family=family)
    return save_figure(fig, path)


#: Longest error text in a printed failure line [characters] (the table keeps it whole).
ERROR_LINE_WIDTH = 160


def _ranges(points: list[int]) -> str:
    """``[0, 1, 2, 5]`` -> ``"0-2, 5"``."""
    out: list[str] = []
    start: int | None = None
    prev: int | None = None
    for p in [*sorted(points), None]:
        if start is None:
            start = prev = p
        elif p is not None and prev is not None and p == prev + 1:
            prev = p
        else:
            out.append(f"{start}" if start == prev else f"{start}-{prev}")
            start = prev = p
    return ", ".join(out)


def failure_lines(result: SweepResult, width: int = ERROR_LINE_WIDTH) -> list[str]:
    """One line per distinct error of the failed points: which points, and the error on
    one line, cut to `width` characters (the table's ``error`` column holds it whole).

    Parameters
    ----------
    result : SweepResult
        The sweep (its ``rows``: ``point``, ``status``, ``error``).
    width : int
        Longest error text shown [characters].

    Returns
    -------
    list of str
        One line per distinct error, its points as ranges.

    Examples
    --------
    >>> import types
    >>> rows = [{"point": i, "status": "failed", "error": "diverged"} for i in (0, 1, 2, 5)]
    >>> rows += [{"point": 3, "status": "failed", "error": "bad   road  class"},
    ...          {"point": 4, "status": "ok"}]
    >>> lines = failure_lines(types.SimpleNamespace(rows=rows))
    >>> lines == ["points 0-2, 5 failed: diverged", "point 3 failed: bad road class"]
    True
    """
    groups: dict[str, list[int]] = {}
    for r in result.rows:
        if r["status"] != "ok":
            text = " ".join(str(r.get("error") or "unknown error").split())
            groups.setdefault(text, []).append(int(r["point"]))
    lines = []
    for text, points in groups.items():
        short = text if len(text) <= width else text[: width - 1].rstrip() + "…"
        noun = "point" if len(points) == 1 else "points"
        lines.append(f"{noun} {_ranges(points)} failed: {short}")
    return lines


def parse_values(text: str, what: str) -> list[str]:
    """Comma-separated tokens of `text` (empty ones dropped); StudyInputError if none.

    Parameters
    ----------
    text : str
        The option's value, e.g. ``"A, B,,C"``.
    what : str
        The option's name, quoted in the error.

    Returns
    -------
    list of str
        The stripped, non-empty tokens in order.

    Raises
    ------
    StudyInputError
        If `text` holds no token.

    Examples
    --------
    >>> parse_values(" A, B,,C ", "--roads")
    ['A', 'B', 'C']
    >>> parse_values(" , ", "--roads")
    Traceback (most recent call last):
    ...
    ridecomfort_mj.errors.StudyInputError: --roads has no values: ' , '
    """
    vals = [v.strip() for v in text.split(",") if v.strip()]
    if not vals:
        raise StudyInputError(f"{what} has no values: {text!r}")
    return vals


def parse_range(text: str, what: str) -> list[float]:
    """``start:stop:step`` (stop included when on the grid) or comma-separated numbers.

    Parameters
    ----------
    text : str
        ``start:stop:step`` (step > 0, stop >= start, at most 1000 values) or ``a,b,c``;
        the numbers are in the unit of the option (e.g. [m/s] for a speed).
    what : str
        The option's name, quoted in the error.

    Returns
    -------
    list of float
        The values; a grid's values are ``start + i*step`` rounded to 12 decimals (so
        ``0.1`` steps do not accumulate binary error), ``stop`` included when it lies on
        the grid within 1e-9 of a step.

    Raises
    ------
    StudyInputError
        A malformed or non-finite range, step <= 0, stop < start, more than 1000 values,
        or a list entry that is not a number.

    Examples
    --------
    The stop is included when on the grid, and not otherwise:

    >>> parse_range("10:30:10", "--speeds")
    [10.0, 20.0, 30.0]
    >>> parse_range("0:1:0.3", "--speeds")
    [0.0, 0.3, 0.6, 0.9]
    >>> parse_range("0.1:0.3:0.1", "--speeds")
    [0.1, 0.2, 0.3]
    >>> parse_range("5, 7.5", "--speeds")
    [5.0, 7.5]
    >>> parse_range("3:1:1", "--speeds")
    Traceback (most recent call last):
    ...
    ridecomfort_mj.errors.StudyInputError: --speeds '3:1:1': needs step > 0 and stop >= start
    """
    if ":" in text:
        parts = text.split(":")
        try:
            start, stop, step = (float(p) for p in parts) if len(parts) == 3 else (None,) * 3
        except ValueError:
            start = None
        if start is None or not all(math.isfinite(v) for v in (start, stop, step)):  # type: ignore[arg-type]  # start is None exactly when stop and step are
            raise StudyInputError(
                f"{what} {text!r}: write start:stop:step (numbers) or a list a,b,c"
            )
        assert stop is not None and step is not None  # three numbers, as start is
        if step <= 0 or stop < start:
            raise StudyInputError(f"{what} {text!r}: needs step > 0 and stop >= start")
        n = math.floor((stop - start) / step + 1e-9) + 1
        if n > 1000:
            raise StudyInputError(f"{what} {text!r} gives {n} values; at most 1000 are allowed")
        return [round(start + i * step, 12) for i in range(n)]
    tokens = parse_values(text, what)
    try:
        return [float(v) for v in tokens]
    except ValueError:
        raise StudyInputError(
            f"{what} {text!r}: must be numbers (a,b,c or start:stop:step)"
        ) from None


def _range(text: str, flag: str) -> tuple:
    return tuple(parse_range(text, flag))


def _values(text: str, flag: str) -> tuple:
    return tuple(parse_values(text, flag))


def parse_field_sweep(text: str) -> tuple[str, tuple[Any, ...]]:
    """``vehicle.total_mass=1200,1500`` or ``seat.cushion_stiffness=60 kN/m,80 kN/m`` ->
    (name, values); numbers become floats, other tokens stay strings (with units).

    Parameters
    ----------
    text : str
        ``GROUP.FIELD=V1,V2,...``; a bare number is in the field's SI unit, a token with a
        unit (``60 kN/m``) is converted later, by the parameter layer.

    Returns
    -------
    tuple of (str, tuple)
        The field's dotted name and its values.

    Raises
    ------
    StudyInputError
        No ``=``, or no value after it.

    Examples
    --------
    >>> parse_field_sweep("vehicle.total_mass=1200,1500")
    ('vehicle.total_mass', (1200.0, 1500.0))
    >>> parse_field_sweep("seat.cushion_stiffness=60 kN/m, 80 kN/m")
    ('seat.cushion_stiffness', ('60 kN/m', '80 kN/m'))
    """
    name, eq, rhs = text.partition("=")
    if not eq:
        raise StudyInputError(
            f"--vary {text!r}: write GROUP.FIELD=V1,V2 (e.g. vehicle.total_mass=1200,1500)"
        )
    vals: list[Any] = []
    for tok in parse_values(rhs, f"--vary {name.strip()}"):
        try:
            vals.append(float(tok))
        except ValueError:
            vals.append(tok)
    return name.strip(), tuple(vals)


__all__ = [
    "AXES",
    "METRICS",
    "MODES",
    "UNITS",
    "SweepResult",
    "SweepSpec",
    "carpet_plot",
    "failure_lines",
    "parse_field_sweep",
    "parse_range",
    "parse_values",
    "point_parameters",
    "ratings",
    "run",
    "runner_params",
    "seat_surface",
    "sweep_point",
    "varying_axes",
    "write_csv",
    "write_parquet",
]
