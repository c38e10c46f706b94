"""The standards compared at their thresholds of discomfort (spec Section 4.1, Table 16).

For each of 20 random roads and each standard, the road roughness is scaled until that
standard reads its threshold of discomfort — ISO 2631 and BS 6841 a_net ≈ 1.2 m/s²,
VDI 2057:1987 K ≈ 4 (spec Section 4.1.3, last paragraph) — and the other two standards'
readings and their verbal interpretations (Tables 14 and 15) are recorded there, with the
passenger's ARC (Eq. 84) at that roughness (the spec's purpose: "the passenger model's
response would be recorded and later employed in choosing the range of the new metric").

Which acceleration
------------------
The seat-track acceleration of the rear-right seat from the car run, x (forward), y (left),
z (up) in the chassis frame: spec Section 3.14, "to compare the information coming from
the passenger model with the currently established ride comfort metrics, the acceleration
of the seat track should also be investigated" (Eq. 73). In the one-way model the seat
track is the passenger's seat base: the cushion sits on it, so this is the acceleration of
the seat under the cushion (the passenger-only model is planar; its seat-track x and z
equal the car's, and y comes from the car alone).

Which forms (``variant``)
-------------------------
* ``"dissertation"`` (default, to reproduce Table 16): ISO = Eq. 75 (Eq. 74 filters,
  1.4 on x and y, r.m.s.); BS = Eq. 77 (Eq. 76 filters, 1.15 on z, quartic mean);
  VDI = Eq. 78-79 (Wk-weighted, K curve), its integral read per ``vdi_form``: the spectral
  integral of the amplitude spectral density with its Δf (``"spectral"``, default,
  independent of the record length) or the plain sum of DFT-line amplitudes
  (``"line_sum"``, earlier releases; it grows like √T for a random signal, so its threshold
  depends on the duration). See :mod:`ridecomfort_mj.metrics.vdi2057`.
* ``"standard"``: ISO = ISO 2631-1 vibration total value for comfort on the seat surface
  (Wd, Wd, Wk, factors 1); BS = root sum of squares of the BS 6841 weighted r.m.s.
  (Wd, Wd, Wb, seat factors 1; our reading of BS 6841's r.m.s. comfort evaluation);
  VDI = the K of the withdrawn VDI 2057:1987 (K curve on the unweighted spectrum,
  quadrature sum; VDI 2057 Blatt 1:2002/2017 define no K).
Both variants are recorded for every threshold found; ``variant`` picks the ones that are
brought to the thresholds.

Roughness scale
---------------
The road of run i is the ISO 8608 class-``road_class`` profile of the run's seed with its
heights scaled by s (G_d(n0) scaled by s²; :func:`~ridecomfort_mj.studies.weights.scaled_iso8608`).
Every metric is homogeneous of degree 1 in s for a linear system, so the root of
log(metric(s) / threshold) in log s is found by a safeguarded secant (first step assumes
degree 1, then secant, bisection once bracketed), typically in 2-4 car runs; evaluations
are shared between the three standards of a road.
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, ClassVar

import numpy as np

from ridecomfort_mj import road as road_mod
from ridecomfort_mj import vehicle
from ridecomfort_mj.io import atomic_write_bytes
from ridecomfort_mj.metrics import arc, bs6841, iso2631, measured, vdi2057
from ridecomfort_mj.metrics.vdi2057 import DEFAULT_K_FORM, EDITION, K_FORMS
from ridecomfort_mj.passenger.parameters import DEFAULT_PRESET
from ridecomfort_mj.results import Result, value
from ridecomfort_mj.settings import setting
from ridecomfort_mj.studies import runner
from ridecomfort_mj.studies.weights import (
    WeightsParameters,
    car_run,
    passenger_run,
    scaled_iso8608,
    vehicle_parameters,
)

STUDY = "standards"
WORKER_PRELOAD = runner.RIDE_WORKER_PRELOAD
STANDARDS = ("ISO2631", "BS6841", "VDI2057")
#: Thresholds of discomfort; spec Section 4.1.3 (a_net ≈ 1.2 m/s², K_VDI ≈ 4).
THRESHOLDS = {"ISO2631": 1.2, "BS6841": 1.2, "VDI2057": 4.0}
UNITS = {"ISO2631": "m/s^2", "BS6841": "m/s^2", "VDI2057": "-"}
#: Keys of ``measured.evaluate``'s metrics for each reading of spec Eq. 79.
VDI_FORM_KEYS = {
    "spectral": "vdi2057_k_dissertation_eq79",
    "line_sum": "vdi2057_k_dissertation_eq79_line_sum",
}
VARIANTS = ("dissertation", "standard")


@dataclass(frozen=True)
class StandardsParameters:
    """Conditions of the standards comparison (spec where stated, else assumed).

    Attributes
    ----------
    speed : float
        Car speed [m/s]; 25, spec Section 3.12.
    duration : float
        Simulated time per car run [s]; assumed 10, as the weight study.
    road_class : str
        ISO 8608 class A..H of the base road before scaling.
    seat : {"fl", "fr", "rl", "rr"}
        Seat track rated; rear right, as spec Chapter 5.
    variant : {"dissertation", "standard"}
        The forms brought to the thresholds.
    vdi_form : {"spectral", "line_sum"}
        The reading of spec Eq. 79 in the dissertation variant.
    rtol : float
        Relative tolerance on the metric at its threshold [-], in [1e-6, 0.2]; assumed.
    max_evaluations : int
        Car runs per standard and road before giving up, in [2, 50].
    arc : bool
        Run the passenger at each threshold and record its ARC (Eq. 84).
    passenger : str or dict
        A preset name or PassengerParameters fields.
    vehicle : dict or None
        VehicleParameters fields; None = Table 13.

    The fields with a setting are the options of ``study standards`` (``road_class`` is
    ``--road``, ``arc`` is ``--no-arc``).
    """

    #: m/s; spec Section 3.12 random-road run (U_0 = 25 m/s)
    speed: float = setting(25.0, unit="m/s", doc="car speed")
    #: s per run; assumed, as the weight study
    duration: float = setting(10.0, unit="s", doc="simulated time per run")
    #: base class of the scaled roads (the scale makes it continuous)
    road_class: str = setting(
        "B",
        flag="--road",
        old="--road-class",
        metavar="ROAD",
        doc="ISO 8608 base class A..H (then scaled)",
    )
    seat: str = "rr"  #: rear right; spec Chapter 5 (LQR run over a random road)
    #: forms brought to the thresholds (module docstring)
    variant: str = setting(
        "dissertation",
        choices=VARIANTS,
        doc="forms brought to the thresholds: the spec's Eq. 75/77/79 or the standards' own "
        "(both are recorded)",
    )
    #: reading of Eq. 79 in the dissertation variant
    vdi_form: str = setting(
        DEFAULT_K_FORM,
        choices=K_FORMS,
        doc="reading of spec Eq. 79 (VDI 2057:1987 K) in the dissertation variant: the "
        "spectral integral with its df (independent of the record length) or the plain sum "
        "of DFT-line amplitudes (grows like the square root of the duration)",
    )
    rtol: float = 0.005  #: relative tolerance on the metric at its threshold [-]; assumed
    max_evaluations: int = 12  #: car runs per standard and road before giving up
    #: run the passenger at each threshold and record its ARC (Eq. 84)
    arc: bool = setting(
        True, flag="--no-arc", doc="skip the passenger runs (ARC at the thresholds)"
    )
    passenger: str | dict = (
        DEFAULT_PRESET  #: preset name or PassengerParameters fields (weights.WeightsParameters)
    )
    vehicle: dict | None = None  #: None = Table 13, or VehicleParameters fields

    def validate(self) -> StandardsParameters:
        """Check every field (raises StudyInputError saying what is allowed); returns self."""

        WeightsParameters(
            speed=self.speed,
            duration=self.duration,
            road_class=self.road_class,
            seat=self.seat,
            passenger=self.passenger,
            vehicle=self.vehicle,
        ).validate()
        if self.variant not in VARIANTS:
            raise runner.StudyInputError(
                f"variant must be one of {', '.join(VARIANTS)}, got {self.variant!r}"
            )
        if self.vdi_form not in K_FORMS:
            raise runner.StudyInputError(
                f"vdi_form must be one of {', '.join(K_FORMS)}, got {self.vdi_form!r}"
            )
        if not (isinstance(self.rtol, (int, float)) and 1e-6 <= self.rtol <= 0.2):
            raise runner.StudyInputError(f"rtol must be a number in [1e-6, 0.2], got {self.rtol!r}")
        if (
            isinstance(self.max_evaluations, bool)
            or not isinstance(self.max_evaluations, int)
            or not 2 <= self.max_evaluations <= 50
        ):
            raise runner.StudyInputError(
                f"max_evaluations must be an integer in [2, 50], got {self.max_evaluations!r}"
            )
        return dataclasses.replace(
            self,
            speed=float(self.speed),
            duration=float(self.duration),
            road_class=str(self.road_class).upper(),
            rtol=float(self.rtol),
        )


def readings(t: np.ndarray, acc: np.ndarray, vdi_form: str = DEFAULT_K_FORM) -> dict:
    """Every standard's reading of a seat acceleration, both variants, with interpretations.

    Returns ``{"dissertation": {std: {"value", "interpretation"}}, "standard": {...},
    "dissertation_vdi_forms": {"spectral": K, "line_sum": K}}`` with values in [m/s^2]
    (ISO, BS) or [-] (VDI K).

    Parameters
    ----------
    t : (n,) array
        Uniform time base [s].
    acc : (n, 3) array
        Seat acceleration x, y, z [m/s²].
    vdi_form : {"spectral", "line_sum"}
        Reading of spec Eq. 79 used as the dissertation variant's VDI value; the other
        reading is recorded too, as ``"dissertation_vdi_other_forms"``.
    """

    acc = np.asarray(acc, float)
    ch = {"ax": acc[:, 0], "ay": acc[:, 1], "az": acc[:, 2]}
    m = measured.evaluate(t, ch).metrics
    fs = 1.0 / float(np.median(np.diff(t)))
    bw = bs6841.weighted_signals(
        {"x": ch["ax"], "y": ch["ay"], "z": ch["az"]}, fs, variant="bs6841"
    )
    bs_rms = math.sqrt(sum(iso2631.weighted_rms(v) ** 2 for v in bw.values()))
    values = {
        "dissertation": {
            "ISO2631": m["dissertation_a_net_eq75"],
            "BS6841": m["dissertation_quartic_mean_eq77"],
            "VDI2057": m[VDI_FORM_KEYS[vdi_form]],
        },
        "standard": {"ISO2631": m["a_v_comfort"], "BS6841": bs_rms, "VDI2057": m["vdi2057_k"]},
    }
    out: dict[str, dict[str, Any]] = {
        v: {s: {"value": float(x), "interpretation": interpret(s, float(x))} for s, x in d.items()}
        for v, d in values.items()
    }
    out["dissertation_vdi_forms"] = {f: float(m[k]) for f, k in VDI_FORM_KEYS.items()}
    return out


def interpret(standard: str, value: float) -> str:
    """Verbal interpretation: spec Table 14 (ISO 2631, BS 6841; overlapping bands joined
    by ' / ') or Table 15 (VDI 2057).

    Parameters
    ----------
    standard : {"ISO2631", "BS6841", "VDI2057"}
        The standard the value is read by.
    value : float
        The reading: a_net [m/s^2] (ISO, BS) or K [-] (VDI).

    Returns
    -------
    str
        The table's words for the band(s) holding `value`.

    Examples
    --------
    Table 14's bands overlap between 0.5 and 0.63 m/s^2 (ISO 2631-1 Annex C):

    >>> interpret("ISO2631", 0.2)
    'not uncomfortable'
    >>> interpret("ISO2631", 0.5)
    'a little uncomfortable / fairly uncomfortable'
    """

    if standard == "VDI2057":
        return vdi2057.interpret_k(value)
    return " / ".join(iso2631.comfort_reactions(value))


class _Road:
    """Evaluations of one road at several roughness scales (shared by the standards)."""

    def __init__(self, p: StandardsParameters, seed: int):

        self.p, self.seed = p, seed
        self.length = vehicle.required_road_length(
            p.speed, p.duration, vehicle_parameters(p.vehicle)
        )
        self.evals: dict[float, dict] = {}  # log s -> readings
        self.cars: dict[float, object] = {}
        self.n_car_runs = 0

    def road(self, log_s: float):
        """The scaled road profile."""
        return scaled_iso8608(
            self.p.road_class, self.length, seed=self.seed, psd_scale=math.exp(2.0 * log_s)
        )

    def __call__(self, log_s: float) -> dict:
        log_s = float(log_s)
        if log_s not in self.evals:
            car = car_run(
                self.road(log_s),
                speed=self.p.speed,
                duration=self.p.duration,
                vehicle_spec=self.p.vehicle,
            )
            self.n_car_runs += 1
            self.evals[log_s] = readings(
                car.t, car.seat_track_acc[self.p.seat], vdi_form=self.p.vdi_form
            )
            self.cars = {log_s: car}  # keep only the latest car run (memory)
        return self.evals[log_s]

    def car(self, log_s: float):
        """The car run over it."""
        if log_s not in self.cars:
            self.cars = {
                log_s: car_run(
                    self.road(log_s),
                    speed=self.p.speed,
                    duration=self.p.duration,
                    vehicle_spec=self.p.vehicle,
                )
            }
        return self.cars[log_s]


def find_threshold(
    f: Callable[[float], float],
    *,
    tol: float,
    max_evaluations: int,
    start: Sequence[tuple[float, float]] = (),
) -> tuple[float, float, int]:
    """Root of f(x) = log(metric / threshold) in x = log s by a safeguarded secant.

    `start`: already known (x, f(x)) pairs; without any, f(0) is evaluated first. The first
    new step assumes f has slope 1 (degree-1 homogeneity), steps are limited to a factor
    e² per iteration, and once a sign change is known the iterate stays inside the
    bracket (bisection when the secant leaves it). Returns (x, f(x), evaluations).
    Raises RuntimeError if |f| > tol after `max_evaluations` new evaluations.

    Parameters
    ----------
    f : callable
        ``f(x) = log(metric(e^x) / threshold)`` [-], x the log of the amplitude scale s.
    tol : float
        Accept x when ``|f(x)| <= tol`` (``log1p(rtol)`` in the study) [-].
    max_evaluations : int
        New evaluations of `f` allowed before giving up.
    start : sequence of (float, float)
        Already known ``(x, f(x))`` pairs (shared between the standards of a road).

    Returns
    -------
    tuple of (float, float, int)
        The root x [-], f there [-], and the number of new evaluations.

    Raises
    ------
    RuntimeError
        If no x with ``|f| <= tol`` is found in `max_evaluations` new evaluations.

    Examples
    --------
    A metric of degree 1 in s (a linear system), 0.6 s against a threshold of 1.2, has
    its root at s = 2 and is found by the first step (f(0), then the slope-1 step):

    >>> import math
    >>> x, fx, n = find_threshold(
    ...     lambda x: math.log(0.6 * math.exp(x) / 1.2), tol=1e-9, max_evaluations=5
    ... )
    >>> round(math.exp(x), 12), n
    (2.0, 2)

    Of degree 2 (0.3 s^2), the secant still reaches s = 2:

    >>> x, fx, n = find_threshold(
    ...     lambda x: math.log(0.3 * math.exp(2 * x) / 1.2), tol=1e-9, max_evaluations=8
    ... )
    >>> round(math.exp(x), 9)
    2.0
    """
    pts = sorted(start, key=lambda p: abs(p[1]))
    n = 0
    if not pts:
        pts = [(0.0, f(0.0))]
        n += 1
    while True:
        x0, f0 = min(pts, key=lambda p: abs(p[1]))
        if abs(f0) <= tol:
            return x0, f0, n
        if n >= max_evaluations:
            raise RuntimeError(
                f"no convergence after {n} evaluations: best log-ratio {f0:.3g} "
                f"at scale {math.exp(x0):.4g}"
            )
        lo = max((p for p in pts if p[1] < 0), default=None, key=lambda p: p[1])
        hi = min((p for p in pts if p[1] > 0), default=None, key=lambda p: p[1])
        others = [p for p in pts if p[0] != x0]
        slope = 1.0
        if others:
            x1, f1 = min(others, key=lambda p: abs(p[1]))
            if x1 != x0 and (f1 - f0) / (x1 - x0) > 0.05:
                slope = (f1 - f0) / (x1 - x0)
        x_new = x0 - f0 / slope
        x_new = float(np.clip(x_new, x0 - 2.0, x0 + 2.0))
        if lo is not None and hi is not None:
            a, b = sorted((lo[0], hi[0]))
            if not (a < x_new < b):
                x_new = 0.5 * (a + b)
        if any(abs(x_new - p[0]) < 1e-12 for p in pts):
            x_new += 1e-6
        pts.append((x_new, f(x_new)))
        n += 1


def standards_run(params: dict, index: int, seed: int) -> dict:
    """One road (runner entry point): each standard brought to its threshold."""

    p = StandardsParameters(**params)
    road = _Road(p, seed)
    out: dict[str, Any] = {"road_seed": seed, "base": road(0.0), "thresholds": {}}
    tol = math.log1p(p.rtol)
    for std in STANDARDS:
        thr = THRESHOLDS[std]

        def f(x, std=std, thr=thr):
            return math.log(road(x)[p.variant][std]["value"] / thr)

        known = [(x, f(x)) for x in road.evals]
        try:
            x, fx, n = find_threshold(f, tol=tol, max_evaluations=p.max_evaluations, start=known)
        except RuntimeError as exc:
            raise RuntimeError(f"{std} threshold {thr} not reached: {exc}") from None
        rec: dict[str, Any] = {
            "psd_scale": math.exp(2 * x),
            "amplitude_scale": math.exp(x),
            "log_ratio_at_root": fx,
            "car_runs": n,
            "readings": road(x),
        }
        if p.arc:
            car = road.car(x)
            pm, dr = passenger_run(car, p.seat, p.passenger)
            rec["arc_eq84"] = arc.arc_total(dr.t, dr.signals, pm.q0)
            rec["arc_eq84_per_second"] = rec["arc_eq84"] / p.duration
        out["thresholds"][std] = rec
    out["car_runs_total"] = road.n_car_runs
    return out


def summarize(result: runner.StudyResult, p: StandardsParameters) -> dict:
    """Table 16: per standard at its threshold, the others' readings over the roads."""
    from collections import Counter

    vals = result.values()
    rows = {}
    for std in STANDARDS:
        recs = [v["thresholds"][std] for v in vals]
        row: dict[str, Any] = {
            "threshold": THRESHOLDS[std],
            "unit": UNITS[std],
            "variant": p.variant,
            "readings": {},
            "readings_other_variant": {},
        }
        other = next(v for v in VARIANTS if v != p.variant)
        for variant, key in ((p.variant, "readings"), (other, "readings_other_variant")):
            for s2 in STANDARDS:
                xs = [r["readings"][variant][s2]["value"] for r in recs]
                st = runner.summary_stats(xs)
                labels = Counter(r["readings"][variant][s2]["interpretation"] for r in recs)
                st["interpretation_of_mean"] = interpret(s2, st["mean"]) if xs else None
                st["interpretations"] = dict(labels.most_common())
                row[key][s2] = st
        sc = runner.summary_stats([r["psd_scale"] for r in recs])
        gd0 = road_mod.class_gd0(p.road_class)
        row["psd_scale"] = sc
        row["gd0_m3"] = {
            k: (v * gd0 if isinstance(v, float) and k in ("mean", "std", "min", "max") else v)
            for k, v in sc.items()
            if k != "cv_pct"
        }
        row["iso8608_class_of_mean"] = road_mod.classify(sc["mean"] * gd0) if recs else None
        if p.arc and recs:
            row["arc_eq84"] = runner.summary_stats([r["arc_eq84"] for r in recs])
        row["car_runs"] = runner.summary_stats([r["car_runs"] for r in recs])
        rows[std] = row
    return {
        "standards": list(STANDARDS),
        "thresholds": THRESHOLDS,
        "units": UNITS,
        "variant": p.variant,
        "vdi_form": p.vdi_form,
        "vdi_edition": f"K of {EDITION}; dissertation variant: spec Eq. 78-79 read as "
        + (
            "a spectral integral (independent of the record length)"
            if p.vdi_form == "spectral"
            else "a sum of DFT-line amplitudes (grows like the square root of the duration)"
        ),
        "rows": rows,
        "n_runs": result.n_runs,
        "n_used": len(vals),
        "failed_runs": result.failed_runs(),
        "note": (
            "statistics over the successful roads only; failed roads are listed in failed_runs"
            if result.failed
            else "all roads succeeded"
        ),
        "acceleration": f"seat-track acceleration x, y, z of seat {p.seat!r} from the car "
        "run, chassis frame (spec Section 3.14, Eq. 73)",
        "per_road": [{"index": r.index, **(r.value or {})} for r in result.succeeded],
    }


@dataclass(frozen=True, eq=False)
class StandardsResult(Result):
    """``standards.json``: Table 16, each standard brought to its threshold of discomfort
    over the random roads, the others' readings there (with ``standards.md`` beside it).

    Every field is written under its own name in ``standards.json``.

    Attributes
    ----------
    standards : tuple of str
        ``("ISO2631", "BS6841", "VDI2057")``, the order of the rows.
    thresholds : dict of str to float
        Threshold of discomfort of each standard: 1.2 [m/s^2] for ISO 2631 and BS 6841
        (a_net, spec Section 4.1.3), 4 [-] for the VDI 2057 K.
    units : dict of str to str
        Unit of each standard's reading (``"m/s^2"`` or ``"-"``).
    variant : {"dissertation", "standard"}
        The forms brought to the thresholds (module docstring).
    vdi_form : {"spectral", "line_sum"}
        The reading of spec Eq. 79 in the dissertation variant.
    vdi_edition : str
        Which VDI 2057 K and which reading of Eq. 78-79, in words.
    rows : dict of str to dict
        Table 16, one row per standard at its threshold: ``threshold``, ``unit``,
        ``readings`` (each standard's :func:`~ridecomfort_mj.studies.runner.summary_stats`
        over the roads [m/s^2 or -] with ``interpretation_of_mean`` (Tables 14, 15) and the
        count of each ``interpretations`` label), ``readings_other_variant`` (the same in
        the other variant), ``psd_scale`` (s^2 [-]), ``gd0_m3`` (the road's G_d(n0)
        [m^3]), ``iso8608_class_of_mean``, ``arc_eq84`` (the passenger's ARC, Eq. 84
        [s], if asked) and ``car_runs`` (evaluations per root).
    n_runs : int
        Roads asked for.
    n_used : int
        Roads that succeeded; every statistic is over these only.
    failed_runs : list of dict
        The roads that failed, with their error (never averaged in).
    note : str
        Whether the statistics cover every road.
    acceleration : str
        Which acceleration was rated (seat track, chassis frame; spec Eq. 73).
    per_road : list of dict
        Each road's record: ``road_seed``, the ``base`` readings at scale 1 and, per
        standard, its ``thresholds`` record (``psd_scale``, ``amplitude_scale``,
        ``log_ratio_at_root``, ``car_runs``, ``readings``, ``arc_eq84`` [s],
        ``arc_eq84_per_second`` [-]).
    complete : bool
        True if every road asked for has a result (false after ``max_new_runs``).
    missing_runs : list of int
        Indices of the roads not yet run.
    parameters : dict
        The :class:`StandardsParameters` used (SI).
    seed : int
        The study seed.
    provenance : dict
        The runner's record (code version, backend, runs computed and reused).
    versions : dict
        Versions of the code and its dependencies.
    wall_s_total : float
        Wall time of the call [s].
    command : str or None
        The command line (set by the command).
    parameter_files : dict or None
        The parameter files used and their copies (set by the command).
    """

    json_name: ClassVar[str] = "standards.json"

    standards: tuple[str, ...] = value(unit="")
    thresholds: dict[str, float] = value(unit="m/s^2 (ISO, BS) or 1 (VDI K)")
    units: dict[str, str] = value(unit="")
    variant: str = value(unit="", doc="the forms brought to the thresholds")
    vdi_form: str = value(unit="")
    vdi_edition: str = value(unit="")
    rows: dict[str, dict[str, Any]] = value(
        unit="", doc="per standard at its threshold: readings' statistics, psd_scale, gd0_m3"
    )
    n_runs: int = value(unit="1")
    n_used: int = value(unit="1", doc="the roads that succeeded (statistics over these)")
    failed_runs: list[dict[str, Any]] = value(unit="")
    note: str = value(unit="")
    acceleration: str = value(unit="")
    per_road: list[dict[str, Any]] = value(unit="")
    complete: bool = value(unit="")
    missing_runs: list[int] = value(unit="")
    parameters: dict[str, Any] = value(unit="", doc="StandardsParameters (SI)")
    seed: int = value(unit="")
    provenance: dict[str, Any] = value(unit="")
    versions: dict[str, Any] = value(unit="")
    wall_s_total: float = value(unit="s", default=math.nan, doc="wall time of the call")
    command: str | None = value(unit="", default=None, doc="set by the command")
    parameter_files: dict[str, Any] | None = value(unit="", default=None)

    @property
    def exit_code(self) -> int:
        """1 if a road failed, else 0."""
        return 1 if self.failed_runs else 0

    def write_files(self, folder) -> list[Path]:
        """``standards.md``: :func:`markdown`."""
        path = Path(folder) / "standards.md"
        atomic_write_bytes(path, markdown(self).encode())
        return [path]

    def summary(self) -> str:
        """The Markdown table, the roads computed, reused and failed, the failures."""
        prov = self.provenance
        return "\n".join(
            [
                markdown(self),
                f"{prov['n_computed_this_call']} roads computed, {prov['n_reused']} reused, "
                f"{prov['n_failed']} failed, {len(prov['corrupted_result_files'])} corrupted "
                f"files recomputed; {self.wall_s_total:.1f} s",
                *(f"FAILED: {f['error']}" for f in self.failed_runs),
            ]
        )


def run(
    n_runs: int = 20,
    *,
    out: str | Path,
    seed: int = 0,
    params: StandardsParameters | None = None,
    backend: str = "processes",
    workers: int | None = None,
    scheduler: str | None = None,
    progress: bool | Callable = False,
    retry_failed: bool = False,
    max_new_runs: int | None = None,
) -> StandardsResult:
    """Run (or resume) the comparison.

    Parameters
    ----------
    n_runs : int
        Random roads (>= 1).
    out : path
        The result folder (runs stored under ``out/runs``, resumable).
    seed : int
        Study seed: run i uses ``SeedSequence(seed, spawn_key=(i,))``.
    params : StandardsParameters, optional
        The ride and the forms (default: the spec's).
    backend, workers, scheduler, progress, retry_failed, max_new_runs
        As :func:`ridecomfort_mj.studies.runner.run_study`.

    Returns
    -------
    StandardsResult
        What ``standards.json`` holds (not written).
    """
    t0 = time.perf_counter()
    p = (params or StandardsParameters()).validate()
    res = runner.run_study(
        STUDY,
        standards_run,
        dataclasses.asdict(p),
        n_runs,
        seed=seed,
        out=out,
        backend=backend,
        workers=workers,
        scheduler=scheduler,
        progress=progress,
        retry_failed=retry_failed,
        max_new_runs=max_new_runs,
    )
    d = summarize(res, p)
    d["complete"] = len(res.runs) == n_runs
    d["missing_runs"] = sorted(set(range(n_runs)) - {r.index for r in res.runs})
    d["parameters"] = dataclasses.asdict(p)
    d["seed"] = seed
    d["provenance"] = res.provenance()
    d["versions"] = res.versions
    d["wall_s_total"] = time.perf_counter() - t0
    return StandardsResult.from_dict(d)


def markdown(summary: StandardsResult | dict) -> str:
    """Table 16 in Markdown: rows = standard at its threshold, columns = readings.

    Parameters
    ----------
    summary : StandardsResult or dict
        The result (or its ``standards.json`` dict).

    Returns
    -------
    str
    """
    if isinstance(summary, Result):
        summary = summary.to_dict()
    names = {
        "ISO2631": "ISO 2631 (m/s²)",
        "BS6841": "BS 6841 (m/s²)",
        "VDI2057": "VDI 2057:1987 K",
    }
    v = summary["variant"]
    lines = [
        f"Standards at their thresholds of discomfort, {summary['n_used']} roads "
        f"(forms: {v}; mean ± std, most frequent interpretation)",
        f"VDI 2057: {summary.get('vdi_edition', EDITION)}",
        "",
        "| at threshold | "
        + " | ".join(names[s] for s in summary["standards"])
        + " | road G_d(n0) [m³] | ARC Eq. 84 [s] |",
        "|---" * (len(summary["standards"]) + 3) + "|",
    ]
    for std in summary["standards"]:
        row = summary["rows"][std]
        cells = []
        for s2 in summary["standards"]:
            st = row["readings"][s2]
            if st["n"] == 0:
                cells.append("-")
                continue
            top = next(iter(st["interpretations"]), "")
            mark = " (target)" if s2 == std else ""
            cells.append(f"{st['mean']:.3g} ± {st['std']:.2g}{mark} — {top}")
        g = row["gd0_m3"]
        gd = (
            f"{g['mean']:.3g} ± {g['std']:.2g} (class {row['iso8608_class_of_mean']})"
            if g.get("mean")
            else "-"
        )
        arc_cell = (
            f"{row['arc_eq84']['mean']:.3g} ± {row['arc_eq84']['std']:.2g}"
            if row.get("arc_eq84") and row["arc_eq84"]["n"]
            else "-"
        )
        label = {
            "ISO2631": "ISO 2631 a_net",
            "BS6841": "BS 6841 a_net",
            "VDI2057": "VDI 2057:1987 K",
        }[std]
        unit = " m/s²" if row["unit"] == "m/s^2" else ""
        lines.append(
            f"| {label} ≈ {row['threshold']:g}{unit} | "
            + " | ".join(cells)
            + f" | {gd} | {arc_cell} |"
        )
    if summary["failed_runs"]:
        lines += ["", f"Failed roads (not averaged): {len(summary['failed_runs'])}"]
        lines += [f"- {f['error']}" for f in summary["failed_runs"]]
    return "\n".join(lines) + "\n"
