"""The active-seat sweeps of issue 12 as one call each: ``study sweep-r|sweep-preload|
sweep-comfort``.

:func:`run` rides the car over the first road, runs the sweep of
:mod:`ridecomfort_mj.studies.control` (:func:`~ridecomfort_mj.studies.control.r_sweep`,
``preload_sweep`` or ``comfort_sweep``) on the given execution and returns a
:class:`ControlSweepResult` (:class:`ComfortSweepResult` for the comfort sweep, with the
recommended design). The result writes ``<name>.json`` (rows, failed runs, provenance),
``<name>.csv`` (:func:`table_csv`) and ``<name>_pareto.png``
(:func:`ridecomfort_mj.plotting.sweeps.pareto_figure`).

The options of each sweep as its command gives them: :class:`RSweepOptions`,
:class:`PreloadSweepOptions`, :class:`ComfortSweepOptions` (:data:`OPTIONS`; their
``keywords()`` are those of :func:`run`).

Every row is the record of one point (:func:`ridecomfort_mj.studies.control.sweep_point`,
``record="full"``); its keys name their units (``arc_reduction_pct`` [%],
``peak_power_w`` [W], ``peak_force_n`` [N], ``delay_crossover_s`` [s], ...).
"""

from __future__ import annotations

import csv
import io as _io
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, ClassVar

from ridecomfort_mj import io
from ridecomfort_mj import road as road_mod
from ridecomfort_mj.errors import ParameterError
from ridecomfort_mj.io import atomic_write_bytes
from ridecomfort_mj.passenger.parameters import PassengerParameters, preset_name
from ridecomfort_mj.plotting import sweeps as plots
from ridecomfort_mj.progress import ProgressCallback
from ridecomfort_mj.results import Result, value
from ridecomfort_mj.settings import parse_texts, setting
from ridecomfort_mj.studies import control as S

#: The sweeps: name -> (its function in studies.control, the swept row key, the legend's
#: grouping key).
KINDS = {
    "sweep_r": ("R", "road"),
    "sweep_preload": ("backrest_min_preload_n", "observer"),
    "sweep_comfort": ("rho", "observer"),
}

#: Columns of the CSV table: (row key, dotted for nested dicts; header with unit).
COLUMNS = (
    ("road", "road"),
    ("R", "R [1/N^2]"),
    ("rho", "rho [s^4/m^2]"),
    ("backrest_min_preload_n", "preload [N]"),
    ("arc_reduction_pct", "ARC red. [%]"),
    ("arc_reduction_pct_5s", "ARC red. 5 s [%]"),
    ("arc_reduction_by_direction.axial", "axial [%]"),
    ("arc_reduction_by_direction.shear", "shear [%]"),
    ("arc_reduction_by_direction.rotary", "rotary [%]"),
    ("peak_force_n.hip", "peak F hip [N]"),
    ("peak_force_n.lumbar", "peak F lumbar [N]"),
    ("peak_force_n.thorax", "peak F thorax [N]"),
    ("rms_force_n.hip", "rms F hip [N]"),
    ("rms_force_n.lumbar", "rms F lumbar [N]"),
    ("rms_force_n.thorax", "rms F thorax [N]"),
    ("peak_power_w.hip", "peak P hip [W]"),
    ("peak_power_w.lumbar", "peak P lumbar [W]"),
    ("peak_power_w.thorax", "peak P thorax [W]"),
    ("peak_power_w.total", "peak P total [W]"),
    ("rms_power_w.total", "rms P total [W]"),
    ("iso_a_w_x_passive", "a_w,x pas"),
    ("iso_a_w_x_active", "a_w,x act"),
    ("iso_a_w_z_passive", "a_w,z pas"),
    ("iso_a_w_z_active", "a_w,z act"),
    ("iso_vdv_z_passive", "VDV z pas"),
    ("iso_vdv_z_active", "VDV z act"),
    ("bs6841_vdv_passive", "BS VDV pas"),
    ("bs6841_vdv_active", "BS VDV act"),
    ("vdi2057_k_passive", "VDI87 K pas"),
    ("vdi2057_k_active", "VDI87 K act"),
    ("absorbed_power_w_passive", "abs. P pas [W]"),
    ("absorbed_power_w_active", "abs. P act [W]"),
    ("head_a_w_z_passive", "head a_w,z pas"),
    ("head_a_w_z_active", "head a_w,z act"),
    ("observer_convergence_s", "obs. conv. 2 % [s]"),
    ("observer_convergence_10pct_s", "obs. conv. 10 % [s]"),
    ("return_difference_min", "min sv(I-L)"),
    ("bump_survives", "bump survives"),
    ("delay_crossover_s", "delay crossover [s]"),
    ("delay_diverged_at_s", "diverges at delay [s]"),
    ("diverged", "diverged"),
)

RECOMMENDATION_RULE = (
    "largest ARC reduction among the designs that lower ARC, raise "
    "none of " + ", ".join(S.COMFORT_GUARD) + " and survive the bump"
)


def _get(row: dict, key: str):
    v: Any = row
    for part in key.split("."):
        if not isinstance(v, dict) or part not in v:
            return ""
        v = v[part]
    return v


def table_csv(rows: Sequence[dict]) -> str:
    """The sweep table as CSV text: one line per point, the :data:`COLUMNS` some row has.

    Parameters
    ----------
    rows : sequence of dict
        The sweep's rows.

    Returns
    -------
    str
        Header line (names with units), then one line per row (floats to 6 digits).

    Examples
    --------
    >>> print(table_csv([{"road": "A", "R": 1e-4, "arc_reduction_pct": 12.345678}]), end="")
    road,R [1/N^2],ARC red. [%]
    A,0.0001,12.3457
    """
    cols = [(k, h) for k, h in COLUMNS if any(_get(r, k) != "" for r in rows)]
    buf = _io.StringIO()
    w = csv.writer(buf)
    w.writerow([h for _, h in cols])
    for r in rows:
        w.writerow(
            [(f"{v:.6g}") if isinstance(v, float) else v for v in (_get(r, k) for k, _ in cols)]
        )
    return buf.getvalue()


def row_line(r: dict) -> str:
    """One point's console line: ARC reduction, peak power and force, the standards'
    changes, bump survival and the delay crossover (or that the loop diverges)."""
    if r.get("diverged"):
        return (
            "closed loop DIVERGES (min sv(I-L) "
            f"{r.get('return_difference_min', float('nan')):.3f}, "
            f"observer convergence {r.get('observer_convergence_s', float('nan')):.2f} s)"
        )
    ch = r["comfort_change_pct"]
    x = r.get("delay_crossover_s")
    br = r.get("delay_crossover_bracket_s") or [None, None]
    dv = r.get("delay_diverged_at_s")
    return (
        f"ARC {r['arc_reduction_pct']:6.1f} % (5 s {r['arc_reduction_pct_5s']:5.1f} %), "
        f"peak P {r['peak_power_w']['total']:.3g} W, "
        f"peak F {max(r['peak_force_n'].values()):.3g} N, "
        f"a_w,z {ch['iso_a_w_z']:+.1f} %, VDV {ch['bs6841_vdv']:+.1f} %, abs. P "
        f"{ch['absorbed_power_w']:+.1f} %, head {ch['head_a_w_z']:+.1f} %, bump "
        f"{'ok' if r.get('bump_survives') else 'DIVERGES'}"
        + (
            f", delay crossover {1e3 * x:.0f} ms"
            if isinstance(x, float)
            else f", better up to {1e3 * br[0]:.0f} ms, diverges at {1e3 * dv:.0f} ms"
            if dv is not None and br[0] is not None
            else ""
        )
    )


def _point_label(name: str, r: dict) -> str:
    if name == "sweep_r":
        return f"road {r['road']:>6s} R {r['R']:7.0e}"
    if name == "sweep_preload":
        q = r.get("q0", {}).get("L4L5_rotary")
        return (
            f"preload {r['backrest_min_preload_n']:6.1f} N (q0 L4L5_rotary "
            f"{q if q is None else f'{q:.4f}'} rad)"
        )
    return f"rho {r['rho']:6g} s^4/m^2"


@dataclass(frozen=True, eq=False)
class ControlSweepResult(Result):
    """One of the issue-12 sweeps (``sweep_r``, ``sweep_preload``; the comfort sweep is
    :class:`ComfortSweepResult`): ``<command>.json`` with these keys.

    Every field is written under its own name.

    Attributes
    ----------
    rows : list of dict
        One record per point, units in the keys (``_pct`` [%], ``_n`` [N], ``_w`` [W],
        ``_s`` [s]; ``R`` [1/N^2], ``rho`` [s^4/m^2]): the ARC reduction (positive =
        active better), the actuators' forces and powers, every standard's reading
        passive and active, the observer's convergence, the bump check and the delay
        crossover (the columns of :data:`COLUMNS`).
    failed_runs : list
        The points that failed, with their errors.
    study : Any
        The study runner's provenance (None: run in this process).
    road : str
        The road(s), comma-separated.
    observer : str
        The observer's sensor set.
    versions : dict
        Versions of the code and its dependencies.
    parameters : dict
        The passenger's parameters (SI).
    passenger_preset : str or None
        The preset the passenger matches (None: custom).
    command : str
        ``"study sweep_r"`` and so on; its last word names the files.
    """

    rows: list[dict[str, Any]] = value(
        unit="", doc="one record per point; units in the keys (_pct %, _n N, _w W, _s s)"
    )
    failed_runs: list[Any] = value(unit="", doc="the points that failed, with their errors")
    study: Any = value(unit="", doc="the study runner's provenance (None: run in-process)")
    road: str = value(unit="", doc="the road(s), comma-separated")
    observer: str = value(unit="", doc="the observer's sensor set")
    versions: dict[str, Any] = value(unit="")
    parameters: dict[str, Any] = value(unit="", doc="the passenger's parameters (SI)")
    passenger_preset: str | None = value(unit="")
    command: str = value(unit="", doc="'study sweep_r' and so on")

    @property
    def name(self) -> str:
        """``sweep_r``, ``sweep_preload`` or ``sweep_comfort`` (the files' stem)."""
        return self.command.split()[-1]

    @property
    def json_name(self) -> str:  # type: ignore[override]  # per sweep
        return f"{self.name}.json"

    def write_files(self, folder) -> list[Path]:
        """``<name>.csv``: the table of :func:`table_csv`."""
        path = Path(folder) / f"{self.name}.csv"
        atomic_write_bytes(path, table_csv(self.rows).encode())
        return [path]

    def plot(self, folder) -> list[Path]:
        """``<name>_pareto.png`` (nothing when every point diverged)."""
        if not any(not r.get("diverged") for r in self.rows):
            return []
        label, group = KINDS[self.name]
        title = "R sweep" if self.name == "sweep_r" else None
        title = title or (
            f"backrest preload sweep, {self.road}"
            if self.name == "sweep_preload"
            else f"comfort-aware design, {self.road}"
        )
        fig = plots.pareto_figure(self.rows, group, label, title)
        return [io.save_figure(fig, Path(folder) / f"{self.name}_pareto.png")]

    def summary(self) -> str:
        """The failed points, then one line per point."""
        lines = [f"FAILED: {f}" for f in self.failed_runs]
        lines += [f"{_point_label(self.name, r)}: {row_line(r)}" for r in self.rows]
        return "\n".join(lines)


@dataclass(frozen=True, eq=False)
class ComfortSweepResult(ControlSweepResult):
    """``sweep_comfort.json``: the comfort-aware design's front and its recommendation.

    Attributes
    ----------
    recommended : dict or None
        The recommended point (``rho`` [s^4/m^2], ``comfort_weights``,
        ``arc_reduction_pct`` [%], ...); None when no design meets the rule.
    recommendation_rule : str
        The rule, in words (:data:`RECOMMENDATION_RULE`).

    The other attributes are :class:`ControlSweepResult`'s.
    """

    recommended: dict[str, Any] | None = value(
        unit="", default=None, doc="rho [s^4/m^2], comfort_weights, arc_reduction_pct [%], ..."
    )
    recommendation_rule: str = value(unit="", default=RECOMMENDATION_RULE)

    def summary(self) -> str:
        rec = self.recommended
        last = (
            "no design lowers ARC without raising a_w, VDV, absorbed power or the head's a_w,z "
            "(and survives the bump)"
            if rec is None
            else f"recommended: rho = {rec['rho']:g} s^4/m^2 (ARC {rec['arc_reduction_pct']:.1f} "
            "%, no standard's reading rises, bump survives)"
        )
        return super().summary() + "\n" + last


def _check_values(name: str, values: Sequence[float]) -> list[float]:
    vals = [float(v) for v in values]
    if not vals:
        raise ParameterError(f"{name}: no values")
    if name == "sweep_comfort":
        if any(not (v >= 0 and math.isfinite(v)) for v in vals):
            raise ParameterError("--rhos must be >= 0 s^4/m^2")
    elif any(not (v > 0 and math.isfinite(v)) for v in vals):
        unit = "[1/N^2]" if name == "sweep_r" else "N"
        opt = "--R-values" if name == "sweep_r" else "--preloads-n"
        raise ParameterError(f"{opt} must be > 0 {unit}")
    return vals


Parsers = dict[str, Callable[[str, str], Any]]


@dataclass(frozen=True)
class SweepOptions(S.RideOptions):
    """A sweep's ride and observer as its command's options give them (each field is the
    option of its name); the subclasses add the swept values (:attr:`values`)."""

    #: The sweep (a name of :data:`KINDS`) and its swept field.
    name: ClassVar[str] = ""
    swept: ClassVar[str] = ""

    road: str = setting("B", doc="ISO 8608 class A..H or 'bump'")
    crossover: bool = setting(
        True,
        flag="--no-crossover",
        doc="skip the delay-crossover search (several runs per point)",
    )

    @property
    def values(self) -> tuple[float, ...]:
        """The swept values."""
        return getattr(self, self.swept)

    def keywords(self) -> dict[str, Any]:
        """The keywords of :func:`run` (name and values among them)."""
        ride = {k: v for k, v in self.ride().items() if k != "road"}
        roads = self._roads()
        return dict(
            name=self.name, values=self.values, roads=roads, **ride, crossover=self.crossover
        )

    def _roads(self) -> list[str]:
        return [self.road]


def _roads(text: str, flag: str) -> tuple[str, ...]:
    return road_mod.road_names(text, what=flag)


@dataclass(frozen=True)
class RSweepOptions(SweepOptions):
    """``study sweep-r``: control weights R x roads.

    Examples
    --------
    >>> o = RSweepOptions(roads="b,bump", R_values="1e-5,1e-4")
    >>> o.keywords()["roads"], o.values
    (['B', 'bump'], (1e-05, 0.0001))
    """

    name: ClassVar[str] = "sweep_r"
    swept: ClassVar[str] = "R_values"

    road: str = setting("A", flag="", doc="the road the car rides: the first of --roads")
    roads: tuple[str, ...] = setting(
        ("A", "B", "C", "bump"), doc="comma-separated roads (A..H, bump)", parse=_roads
    )
    R_values: tuple[float, ...] = setting(
        (1e-6, 3e-6, 1e-5, 3e-5, 1e-4, 3e-4, 1e-3, 3e-3, 1e-2),
        unit="1/N^2",
        doc="comma-separated R",
        parse=S.numbers(lo=0.0, lo_open=True, unit="1/N^2"),
    )

    def __post_init__(self) -> None:
        parse_texts(self)
        object.__setattr__(self, "road", self.roads[0])
        super().__post_init__()

    def _roads(self) -> list[str]:
        return list(self.roads)


@dataclass(frozen=True)
class PreloadSweepOptions(SweepOptions):
    """``study sweep-preload``: the backrest's minimum preload (it changes q0)."""

    name: ClassVar[str] = "sweep_preload"
    swept: ClassVar[str] = "preloads_n"

    preloads_n: tuple[float, ...] = setting(
        (5.0, 20.0, 50.0, 100.0),
        unit="N",
        doc="comma-separated preloads",
        parse=S.numbers(lo=0.0, lo_open=True, unit="N"),
    )


@dataclass(frozen=True)
class ComfortSweepOptions(SweepOptions):
    """``study sweep-comfort``: the comfort-aware design's front over the weight rho."""

    name: ClassVar[str] = "sweep_comfort"
    swept: ClassVar[str] = "rhos"

    rhos: tuple[float, ...] = setting(
        (0.0, 0.03, 0.1, 0.2, 0.3, 0.5, 1.0, 2.0, 3.0),
        unit="s^4/m^2",
        doc="comma-separated comfort weights rho on every channel (0 = ARC design)",
        parse=S.numbers(lo=0.0, unit="s^4/m^2"),
    )


#: Command -> the options of its sweep.
OPTIONS: dict[str, type[SweepOptions]] = {
    "sweep-r": RSweepOptions,
    "sweep-preload": PreloadSweepOptions,
    "sweep-comfort": ComfortSweepOptions,
}


def run(
    name: str,
    values: Sequence[float],
    *,
    roads: Sequence[str] = ("B",),
    duration: float = 10.0,
    speed: float = 25.0,
    seed: int = 0,
    passenger: PassengerParameters | None = None,
    observer: str = "spec",
    crossover: bool = True,
    execution: S.Execution | None = None,
    progress: ProgressCallback | None = None,
) -> ControlSweepResult:
    """Run one of the issue-12 sweeps.

    Parameters
    ----------
    name : {"sweep_r", "sweep_preload", "sweep_comfort"}
        The sweep.
    values : sequence of float
        R [1/N^2] (> 0), backrest preloads [N] (> 0) or comfort weights rho [s^4/m^2] (>= 0).
    roads : sequence of str
        Roads of the R sweep (the others use the first); the car rides the first.
    duration, speed, seed
        The car's ride: simulated time [s], speed [m/s], the random road's seed.
    passenger : PassengerParameters, optional
        Default: the default preset.
    observer : {"spec", "seat-track-input"}
    crossover : bool
        Search the delay at which active becomes worse than passive.
    execution : studies.control.Execution, optional
        Where the points run (stored under ``execution.out/runs``, resumable); default
        in this process, nothing stored.
    progress : callable, optional
        ``progress(done, total, what)``: the car's ride, then one stage per point.

    Returns
    -------
    ControlSweepResult
        :class:`ComfortSweepResult` for ``"sweep_comfort"``.

    Raises
    ------
    ParameterError
        An unknown sweep, no values, or a value out of its range (R and preloads > 0, rho
        >= 0 and finite).
    """
    if name not in KINDS:
        raise ParameterError(f"sweep {name!r}: allowed are {', '.join(KINDS)}")
    vals = _check_values(name, values)
    pp = passenger if passenger is not None else PassengerParameters()
    roads = list(roads)
    n = len(vals) * (len(roads) if name == "sweep_r" else 1)
    if progress is not None:
        progress(0, 1 + n, f"car run over {roads[0]}")
    rd = S.ride(roads[0], duration, speed=speed, seed=seed)

    def shifted(done: int, total: int, what: str) -> None:
        if progress is not None:
            progress(done + 1, total + 1, what)

    kw: dict[str, Any] = dict(
        passenger=pp,
        observer=observer,
        crossover=crossover,
        progress=shifted,
        execution=execution if execution is not None else S.Execution(),
    )
    if name == "sweep_r":
        res = S.r_sweep(rd, vals, roads=roads, **kw)
    elif name == "sweep_preload":
        res = S.preload_sweep(rd, vals, **kw)
    else:
        res = S.comfort_sweep(rd, vals, **kw)
    common: dict[str, Any] = dict(
        rows=res["rows"],
        failed_runs=res["failed_runs"],
        study=res.get("study"),
        road=",".join(roads) if name == "sweep_r" else rd.road,
        observer=observer,
        versions=io.versions(),
        parameters=io.params_dict(pp),
        passenger_preset=preset_name(pp),
        command=f"study {name}",
    )
    if name != "sweep_comfort":
        return ControlSweepResult(**common)
    rec = S.recommend(res["rows"])
    return ComfortSweepResult(
        **common,
        recommended=None
        if rec is None
        else {
            "rho": rec["rho"],
            "comfort_weights": rec.get("comfort_weights"),
            "arc_reduction_pct": rec["arc_reduction_pct"],
            "comfort_change_pct": rec["comfort_change_pct"],
        },
    )


__all__ = [
    "COLUMNS",
    "OPTIONS",
    "ComfortSweepOptions",
    "ComfortSweepResult",
    "ControlSweepResult",
    "PreloadSweepOptions",
    "RSweepOptions",
    "SweepOptions",
    "row_line",
    "run",
    "table_csv",
]
