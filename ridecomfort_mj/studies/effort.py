"""Control at equal effort: R chosen from an actuator-effort budget, robustness as a constraint.

R of Table 18 (1e-4) is not comparable across passenger models: Q (Eq. 87) is built from
each model's static deflections q0, so the same R buys a different effort. This module
picks R from a stated budget instead.

The rule (:func:`choose_R`)
---------------------------
1. **Budget.** On the reference road of :class:`EffortBudget` (ISO 8608 class B at the
   study's speed, seed 0, the stated duration) the closed-loop nonlinear run of the design
   with ideal actuators has a peak actuator force (max over hip, lumbar, thorax of max |F|)
   and a mean absolute power (mean over time of Σ |F v|, no energy recovered). Both fall
   as R grows; a run that diverges counts as over budget. Bisection on log R gives the
   smallest R that meets the budget (the largest effort within it) to a ratio ``1 + rtol``.
2. **Robustness.** The design must be stable with the assumed actuator delay on the linear
   loop (:func:`ridecomfort_mj.control.is_delay_stable`, the delay as extra states) and
   survive (no divergence, no runaway) nonlinear runs on classes A, B, C and the bump, each
   with ideal actuators and with the delay. If the budget's R fails, R is raised (bisection
   on log R again) to the smallest R that passes.
3. The chosen R is the larger of the two: the largest effort that meets the budget *and*
   the robustness check.

Numbers and their sources are in :data:`DEFAULT_PEAK_FORCE_N`, :data:`ASSUMED_DELAY_S`
and docs/control.md ("Control at equal effort").
"""

from __future__ import annotations

import csv
import io as _io
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, ClassVar

import numpy as np

from ridecomfort_mj import control as ctl
from ridecomfort_mj import io as rio
from ridecomfort_mj import passenger as psg
from ridecomfort_mj import road as road_mod
from ridecomfort_mj.errors import ControlDesignError, ParameterError
from ridecomfort_mj.passenger.parameters import PassengerParameters, passenger_preset
from ridecomfort_mj.plotting import effort as plots
from ridecomfort_mj.progress import ProgressCallback, Stages, check
from ridecomfort_mj.results import Result, value
from ridecomfort_mj.settings import check as check_settings
from ridecomfort_mj.settings import parse_texts, setting
from ridecomfort_mj.studies import control as S

DEFAULT_PEAK_FORCE_N = 30.0
"""N. Assumed peak-force budget per actuator: three quarters of the 40 N preload of the
lumbar support of issue 19's touching-pad reading, so that a push-only pad driven within
the budget need not lift off its static load; it is also the order of the forces the issue
measured for its R = 1e-5 designs (27-45 N). No published active-backrest actuator rating
was found (docs/control.md); change it with ``--effort-budget-n``."""

DEFAULT_MEAN_POWER_W = None
"""W. No mean-power budget by default: the designs of the measured front use at most
0.27 W mean |power| (docs/control.md), small for any seat actuator, so the force is the
binding hardware figure; ``--effort-budget-w`` adds one."""

ASSUMED_DELAY_S = 0.020
"""s. Assumed pure actuator delay the chosen design must tolerate: a pneumatic bladder's
valve switching (several ms) plus the pressure wave's transport along ~1 m of line at the
speed of sound (~3 ms) plus sensing and computing at 1-2 kHz; an electric actuator is
faster. 20 ms covers either with margin (assumed; docs/control.md)."""

REFERENCE_ROAD = "B"
"""ISO 8608 class of the reference road on which the effort is measured."""

ROBUSTNESS_ROADS = ("A", "B", "C", "bump")
"""Roads on which the chosen design must survive, with and without the delay."""

R_BOUNDS = (1e-8, 1.0)
"""1/N². The range :func:`choose_R` searches."""


@dataclass(frozen=True)
class EffortBudget:
    """An actuator-effort budget on a stated reference road, and the robustness demanded.

    Attributes
    ----------
    peak_force_n : float or None
        Peak |F| of the strongest actuator [N] (None: no force budget).
    mean_power_w : float or None
        Mean over time of Σ_i |F_i v_i| [W] (None: no power budget). At least one is set.
    road, duration, seed, speed
        The reference road: ISO 8608 class (default B), duration [s], seed, speed [m/s].
    delay : float
        Pure actuator delay [s] the design must be stable with (:data:`ASSUMED_DELAY_S`).
    robustness_roads : tuple of str
        Roads of the nonlinear survival runs (:data:`ROBUSTNESS_ROADS`); () skips them.
    observer_input : {"commanded", "applied"}
        The force the observer is told in the delayed runs (Eq. 89: the command).
    rtol : float
        Bisection stops when the bracket's R ratio is at most 1 + rtol.

    :meth:`to_json` writes ``mean_power_w`` under ``mean_abs_power_w`` and the road under
    ``reference_road`` (``duration_s``, ``speed_m_s``), the delay under ``assumed_delay_s``.

    Raises
    ------
    ParameterError
        Neither budget set, a budget not > 0, a duration not > 0, a delay outside
        0..0.5 s, an unknown observer input or road, or rtol outside (0, 1).

    Examples
    --------
    A force budget alone: a run within it passes, a stronger or a diverged one does not:

    >>> b = EffortBudget(peak_force_n=30.0, mean_power_w=None, robustness_roads=())
    >>> b.meets({"peak_force_n": 25.0, "mean_abs_power_w": 5.0})
    True
    >>> b.meets({"peak_force_n": 31.0, "mean_abs_power_w": 0.1})
    False
    >>> b.meets({"peak_force_n": 1.0, "mean_abs_power_w": 0.1, "diverged": True})
    False
    """

    peak_force_n: float | None = DEFAULT_PEAK_FORCE_N
    mean_power_w: float | None = DEFAULT_MEAN_POWER_W
    road: str = REFERENCE_ROAD
    duration: float = 10.0
    seed: int = 0
    speed: float = S.SPEED
    delay: float = ASSUMED_DELAY_S
    robustness_roads: tuple[str, ...] = ROBUSTNESS_ROADS
    observer_input: str = "commanded"
    rtol: float = 0.02

    def __post_init__(self):
        if self.peak_force_n is None and self.mean_power_w is None:
            raise ParameterError(
                "an effort budget needs a peak force [N] or a mean power [W] (or both)"
            )
        for name, v in (("peak force", self.peak_force_n), ("mean power", self.mean_power_w)):
            if v is not None and not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise ParameterError(f"the effort budget's {name} must be > 0, got {v!r}")
        if not (math.isfinite(self.duration) and self.duration > 0):
            raise ParameterError(f"the reference duration must be > 0 s, got {self.duration!r}")
        if not (math.isfinite(self.delay) and 0 <= self.delay <= 0.5):
            raise ParameterError(
                f"the assumed actuator delay must lie in 0..500 ms, got {1e3 * self.delay!r} ms"
            )
        if self.observer_input not in ("commanded", "applied"):
            raise ParameterError(
                f"observer_input must be 'commanded' or 'applied', got {self.observer_input!r}"
            )
        if not (0 < self.rtol < 1):
            raise ParameterError(f"rtol must lie in (0, 1), got {self.rtol!r}")
        for r in (self.road, *self.robustness_roads):
            road_mod.road_name(r)  # a ParameterError names the allowed roads

    def meets(self, effort: dict) -> bool:
        """True if an :func:`effort_of` record lies within the budget (a diverged run never)."""
        if effort.get("diverged"):
            return False
        ok = True
        if self.peak_force_n is not None:
            ok &= effort["peak_force_n"] <= self.peak_force_n
        if self.mean_power_w is not None:
            ok &= effort["mean_abs_power_w"] <= self.mean_power_w
        return bool(ok)

    def to_json(self) -> dict:
        """The budget, the reference road, the delay and where the numbers come from."""
        return {
            "peak_force_n": self.peak_force_n,
            "mean_abs_power_w": self.mean_power_w,
            "reference_road": {
                "road": self.road,
                "duration_s": self.duration,
                "seed": self.seed,
                "speed_m_s": self.speed,
                "actuators": "ideal",
            },
            "assumed_delay_s": self.delay,
            "robustness_roads": list(self.robustness_roads),
            "delay_observer_input": self.observer_input,
            "rtol": self.rtol,
            "peak_force_source": "assumed: 3/4 of the lumbar support's 40 N preload (issue 19), "
            "so a push-only pad within the budget need not lift off; order of the issue's "
            "R = 1e-5 designs (27-45 N); no published active-backrest actuator rating found",
            "mean_power_source": "assumed (no default: the measured front uses <= 0.27 W)",
            "delay_source": "assumed: pneumatic valve switching + ~1 m line transport at the "
            "speed of sound + sensing/computing; an electric actuator is faster",
            "rule": "largest effort (smallest R, bisection on log R) whose nonlinear run on "
            "the reference road meets the budget AND whose linear loop is stable with the "
            "assumed delay AND which survives classes A-C and the bump, ideal and delayed",
        }


def effort_of(run: ctl.ClosedLoopRun) -> dict:
    """Peak actuator force [N] (strongest actuator and per actuator) and mean absolute
    power [W] (mean over time of Σ_i |F_i v_i|) of a closed-loop run."""
    f = np.abs(np.asarray(run.force))
    p = np.abs(np.asarray(run.power))
    per = {lab: float(f[:, i].max()) for i, lab in enumerate(ctl.ACTUATOR_LABELS)}
    return {
        "diverged": False,
        "peak_force_n": float(f.max()),
        "peak_force_by_actuator_n": per,
        "mean_abs_power_w": float(p.sum(axis=1).mean()),
    }


DIVERGED = {
    "diverged": True,
    "peak_force_n": math.inf,
    "peak_force_by_actuator_n": None,
    "mean_abs_power_w": math.inf,
}


@dataclass
class EffortProblem:
    """One passenger and one budget: designs, reference runs and robustness checks, cached
    by R. Build it with :func:`effort_problem`."""

    pm: psg.PassengerModel
    budget: EffortBudget
    kind: str = "discrete"
    observer: str = "spec"
    cost: str = "arc"
    comfort_weights: dict | None = None
    reference: S.Ride | None = None
    vehicle_params: dict | None = None
    _sub: Any = None  # the PassengerSubsystem of the first design, reused for every R
    _designs: dict = field(default_factory=dict)
    _efforts: dict = field(default_factory=dict)
    _robust: dict = field(default_factory=dict)
    _plants: dict = field(default_factory=dict)

    @property
    def efforts(self) -> dict:
        """Every reference-road effort measured so far, by R (a copy)."""
        return dict(self._efforts)

    def design(self, R: float) -> ctl.LQGDesign:
        """The LQG design at R (one linearization for all R)."""
        key = float(R)
        if key not in self._designs:
            lqg = ctl.design(
                self.pm,
                self.kind,
                R=key,
                subsystem=self._sub,
                observer=self.observer,
                cost=self.cost,
                comfort_weights=self.comfort_weights,
            )
            self._sub = lqg.subsystem
            self._designs[key] = lqg
        return self._designs[key]

    def plant(self, road: str):
        """The one-way plant on `road` (the budget's duration, seed and speed)."""
        if road not in self._plants:
            b = self.budget
            if road == b.road and self.reference is not None:
                rd = self.reference
            else:
                rd = S.ride(
                    road, b.duration, speed=b.speed, seed=b.seed, vehicle_params=self.vehicle_params
                )
            self._plants[road] = ctl.one_way_plant(self.pm, rd.seat_track)
        return self._plants[road]

    def effort(self, R: float) -> dict:
        """:func:`effort_of` the reference-road run at R (ideal actuators; :data:`DIVERGED`
        if the loop diverges)."""
        key = float(R)
        if key not in self._efforts:
            try:
                run = ctl.run_closed_loop(self.plant(self.budget.road), self.design(key))
                self._efforts[key] = effort_of(run)
            except psg.DivergenceError:
                self._efforts[key] = dict(DIVERGED)
        return self._efforts[key]

    def robustness(self, R: float) -> dict:
        """The robustness record at R: the linear loop's spectral radius with the assumed
        delay (and without), and, only if the linear loop is stable, nonlinear survival on
        every robustness road, ideal and with the delay. ``"robust"``: all of them pass."""
        key = float(R)
        if key in self._robust:
            return self._robust[key]
        b = self.budget
        lqg = self.design(key)
        rho0 = ctl.delayed_spectral_radius(lqg, 0.0, observer_input=b.observer_input)
        rhod = ctl.delayed_spectral_radius(lqg, b.delay, observer_input=b.observer_input)
        out: dict[str, Any] = {
            "spectral_radius_ideal": rho0,
            "spectral_radius_at_delay": rhod,
            "linear_stable_at_delay": bool(rho0 < 1.0 and rhod < 1.0),
            "nonlinear": {},
        }
        if out["linear_stable_at_delay"]:
            acts = {"ideal": ctl.IDEAL}
            if b.delay > 0:
                acts["delayed"] = ctl.Actuators(delay=b.delay, observer_input=b.observer_input)
            for road in b.robustness_roads:
                for name, act in acts.items():
                    try:
                        ctl.run_closed_loop(self.plant(road), lqg, actuators=act)
                        ok = True
                    except psg.DivergenceError:
                        ok = False
                    out["nonlinear"][f"{road}/{name}"] = ok
                    if not ok:
                        break
                if not all(out["nonlinear"].values()):
                    break
        out["robust"] = bool(out["linear_stable_at_delay"] and all(out["nonlinear"].values()))
        self._robust[key] = out
        return out


def effort_problem(
    passenger: psg.PassengerModel | PassengerParameters | str | None,
    budget: EffortBudget = EffortBudget(),
    *,
    kind: str = "discrete",
    observer: str = "spec",
    cost: str = "arc",
    comfort_weights: dict | None = None,
    reference: S.Ride | None = None,
    vehicle_params: dict | None = None,
) -> EffortProblem:
    """An :class:`EffortProblem` for a passenger (model, parameters, preset name or None =
    the default preset). `reference`: the reference ride, if already run (used only if it
    matches the budget's road, duration, seed and speed and `vehicle_params`, the fields
    of a VehicleParameters as :func:`ridecomfort_mj.studies.control.ride` takes them)."""
    if isinstance(passenger, str):
        passenger = passenger_preset(passenger)
    if kind != "discrete":
        raise ParameterError("the effort budget needs --kind discrete (the delay check is sampled)")
    pm = S.passenger_model(passenger)
    if reference is not None:
        want = {
            "road": budget.road,
            "duration": float(budget.duration),
            "seed": int(budget.seed),
            "speed": float(budget.speed),
            "vehicle_params": vehicle_params,
        }
        got = {k: (reference.spec or {}).get(k) for k in want}
        if got != want:
            reference = None
    return EffortProblem(
        pm, budget, kind, observer, cost, comfort_weights, reference, vehicle_params
    )


def _bisect(pred, lo: float, hi: float, rtol: float, log: list, what: str, say) -> tuple:
    """Bisection on log R for a predicate False at `lo` and True at `hi`: returns
    (lo, hi) with hi/lo <= 1 + rtol."""
    while hi / lo > 1.0 + rtol:
        mid = math.sqrt(lo * hi)
        say(f"{what}: R {mid:.3g}")
        ok = pred(mid)
        log.append({"R": mid, "test": what, "pass": bool(ok)})
        if ok:
            hi = mid
        else:
            lo = mid
    return lo, hi


@dataclass(frozen=True)
class EffortChoice:
    """The R chosen by :func:`choose_R`.

    Attributes
    ----------
    R : float
        The chosen control weight [1/N²].
    R_budget : float
        The smallest R that meets the budget (to the bisection's tolerance).
    R_over_budget : float or None
        The R just below ``R_budget`` (ratio <= 1 + rtol) that exceeds it (None: the
        budget is not binding down to :data:`R_BOUNDS`'s lower end).
    binding : {"budget", "robustness"}
        Which constraint fixed R.
    effort, effort_over_budget : dict
        :func:`effort_of` records at ``R`` and at ``R_over_budget``.
    effort_at_R_budget : dict
    robustness : dict
        :meth:`EffortProblem.robustness` at ``R``.
    robustness_at_R_budget : dict
    log : list of dict
        Every R tested, the test and its outcome.
    """

    R: float
    R_budget: float
    R_over_budget: float | None
    binding: str
    effort: dict
    effort_at_R_budget: dict
    effort_over_budget: dict | None
    robustness: dict
    robustness_at_R_budget: dict
    log: list

    def to_json(self) -> dict:
        """JSON-ready record (infinite efforts of diverged runs as None)."""

        def clean(d):
            if d is None:
                return None
            return {
                k: (None if isinstance(v, float) and not math.isfinite(v) else v)
                for k, v in d.items()
            }

        return {
            "R_per_N2": self.R,
            "R_budget_per_N2": self.R_budget,
            "R_over_budget_per_N2": self.R_over_budget,
            "binding": self.binding,
            "effort": clean(self.effort),
            "effort_at_R_budget": clean(self.effort_at_R_budget),
            "effort_over_budget": clean(self.effort_over_budget),
            "robustness": self.robustness,
            "robustness_at_R_budget": self.robustness_at_R_budget,
            "log": self.log,
        }


def choose_R(
    problem: EffortProblem,
    *,
    R_start: float = ctl.R_TABLE18,
    progress: ProgressCallback | None = None,
) -> EffortChoice:
    """The largest-effort R that meets the budget and the robustness check (module
    docstring, "The rule").

    Raises
    ------
    ParameterError
        The budget cannot be met inside :data:`R_BOUNDS` (the message gives the effort at
        the largest R).
    ControlDesignError
        No R inside :data:`R_BOUNDS` passes the robustness check.
    """
    progress = check(progress)
    b = problem.budget
    lo_bound, hi_bound = R_BOUNDS
    log: list[dict] = []
    n = 0

    def say(what):
        nonlocal n
        n += 1
        if progress is not None:
            progress(n, n + 1, what)

    def meets(R):
        return b.meets(problem.effort(R))

    # 1. bracket the budget by decades from R_start, then bisect
    R = float(R_start)
    say(f"budget: R {R:.3g}")
    ok = meets(R)
    log.append({"R": R, "test": "budget", "pass": ok})
    lo: float | None
    if ok:
        hi, lo = R, R / 10
        while lo >= lo_bound:
            say(f"budget: R {lo:.3g}")
            ok = meets(lo)
            log.append({"R": lo, "test": "budget", "pass": ok})
            if not ok:
                break
            hi, lo = lo, lo / 10
        else:
            lo = None
    else:
        lo, hi = R, R * 10
        while True:
            if hi > hi_bound:
                e = problem.effort(lo)
                raise ParameterError(
                    f"the effort budget ({_budget_text(b)}) cannot be met for R <= "
                    f"{hi_bound:g} 1/N^2 (R = {lo:g} needs {_effort_text(e)}): raise the budget"
                )
            say(f"budget: R {hi:.3g}")
            ok = meets(hi)
            log.append({"R": hi, "test": "budget", "pass": ok})
            if ok:
                break
            lo, hi = hi, hi * 10
    if lo is not None:
        lo, hi = _bisect(meets, lo, hi, b.rtol, log, "budget", say)
    R_budget, R_over = hi, lo
    # 2. robustness: raise R until the design passes
    say(f"robustness: R {R_budget:.3g}")
    rob = problem.robustness(R_budget)
    log.append({"R": R_budget, "test": "robustness", "pass": rob["robust"]})
    binding = "budget"
    R_chosen = R_budget
    if not rob["robust"]:
        binding = "robustness"
        bad, good = R_budget, R_budget * 10
        while True:
            if good > hi_bound:
                raise ControlDesignError(
                    f"no R in {R_budget:g}..{hi_bound:g} 1/N^2 keeps the loop stable with a "
                    f"{1e3 * b.delay:g} ms delay and on roads {', '.join(b.robustness_roads)}"
                )
            say(f"robustness: R {good:.3g}")
            ok = problem.robustness(good)["robust"]
            log.append({"R": good, "test": "robustness", "pass": ok})
            if ok:
                break
            bad, good = good, good * 10
        _, R_chosen = _bisect(
            lambda r: problem.robustness(r)["robust"], bad, good, b.rtol, log, "robustness", say
        )
    return EffortChoice(
        R=R_chosen,
        R_budget=R_budget,
        R_over_budget=R_over,
        binding=binding,
        effort=problem.effort(R_chosen),
        effort_at_R_budget=problem.effort(R_budget),
        effort_over_budget=None if R_over is None else problem.effort(R_over),
        robustness=problem.robustness(R_chosen),
        robustness_at_R_budget=rob,
        log=log,
    )


def _budget_text(b: EffortBudget) -> str:
    parts = []
    if b.peak_force_n is not None:
        parts.append(f"peak force {b.peak_force_n:g} N")
    if b.mean_power_w is not None:
        parts.append(f"mean power {b.mean_power_w:g} W")
    return " and ".join(parts) + f" on class {b.road}, {b.duration:g} s"


def _effort_text(e: dict) -> str:
    if e.get("diverged"):
        return "a diverging loop"
    return f"{e['peak_force_n']:.3g} N peak, {e['mean_abs_power_w']:.3g} W mean"


def design_record(
    problem: EffortProblem,
    R: float,
    plant,
    passive: ctl.ClosedLoopRun,
    *,
    active: ctl.ClosedLoopRun | None = None,
    delay_crossover: bool = True,
    delays: Sequence[float] = ctl.DEFAULT_DELAY_GRID,
) -> dict:
    """One design's numbers at R: on `plant` (the study's road) the ARC reduction [%], the
    ISO a_w,z change [%] (> 0 worse), per-actuator peak force [N], mean absolute and peak
    power [W]; the effort on the reference road; the smallest destabilising delay of the
    linear loop (:func:`ridecomfort_mj.control.destabilising_delay`). `active`: the run of
    that design on `plant` if already made."""
    lqg = problem.design(R)
    out: dict = {"R_per_N2": float(R)}
    try:
        run = active if active is not None else ctl.run_closed_loop(plant, lqg)
    except psg.DivergenceError as e:
        out.update({"diverged": True, "error": str(e)})
        run = None
    if plant is problem._plants.get(problem.budget.road):
        # the run on the reference road is the effort measurement itself
        problem._efforts.setdefault(float(R), dict(DIVERGED) if run is None else effort_of(run))
    if run is not None:
        s = ctl.summarize(run, passive)
        eff = effort_of(run)
        out.update(
            {
                "diverged": False,
                "arc_reduction_pct": s["arc_reduction_pct"],
                "iso_a_w_z_change_pct": s["comfort_change_pct"]["iso_a_w_z"],
                "head_a_w_z_change_pct": s["comfort_change_pct"]["head_a_w_z"],
                "peak_force_n": s["peak_force_n"],
                "peak_force_max_n": eff["peak_force_n"],
                "mean_abs_power_w": eff["mean_abs_power_w"],
                "peak_power_total_w": s["peak_power_w"]["total"],
            }
        )
    ref = problem.effort(R)
    out["reference_effort"] = {
        k: (None if isinstance(v, float) and not math.isfinite(v) else v) for k, v in ref.items()
    }
    out["meets_budget"] = problem.budget.meets(ref)
    b = problem.budget
    out["linear_stable_at_assumed_delay"] = ctl.is_delay_stable(
        lqg, b.delay, observer_input=b.observer_input
    )
    if delay_crossover:
        dd = ctl.destabilising_delay(lqg, delays=delays, observer_input=b.observer_input)
        out["destabilising_delay_s"] = dd["destabilising_delay_s"]
        out["destabilising_delay_bracket_s"] = dd["bracket_s"]
        out["delay_scan_max_s"] = float(max(delays))
    return out


# ---------------------------------------------------------------------------------------
# the front: R swept per preset
# ---------------------------------------------------------------------------------------

DEFAULT_SWEEP_R = (3e-6, 1e-5, 3e-5, 1e-4, 3e-4, 1e-3)
"""1/N². The default R grid of :func:`effort_sweep` (half-decades around Table 18's 1e-4)."""

SWEEP_DELAYS = (0.0, 0.005, 0.01, 0.02, 0.03, 0.04, 0.06, 0.08, 0.1)
"""s. The delay scan of the sweep's crossovers (to 100 ms: longer scans cost seconds per
design, the matrix grows by 3 states per sample)."""


def effort_sweep(
    presets: Sequence[str],
    R_values: Sequence[float] = DEFAULT_SWEEP_R,
    *,
    budget: EffortBudget = EffortBudget(),
    delays: Sequence[float] = SWEEP_DELAYS,
    choose: bool = False,
    observer: str = "spec",
    progress: ProgressCallback | None = None,
) -> dict:
    """The front of ARC reduction against peak force, power and ISO a_w,z, per preset.

    Every design runs on the budget's reference road (its ARC reduction, a_w,z change,
    forces and power are on that road); each carries its smallest destabilising delay
    (scan `delays`, bisected to 1 ms). ``choose``: also run :func:`choose_R` per preset.

    Returns ``{"presets": {name: {"rows", "passive_arc", "choice"}}, "budget",
    "R_values", "delays_s"}``; rows as :func:`design_record`.
    """
    if not presets:
        raise ParameterError("at least one passenger preset is needed")
    Rs = [float(r) for r in R_values]
    for r in Rs:
        if not (math.isfinite(r) and r > 0):
            raise ParameterError(f"R values must be positive numbers [1/N^2], got {r!r}")
    if not Rs:
        raise ParameterError("the R grid is empty")
    say = Stages(progress, len(presets) * (len(Rs) + 1 + (1 if choose else 0)))
    reference = None
    out: dict[str, Any] = {
        "presets": {},
        "budget": budget.to_json(),
        "R_values": Rs,
        "delays_s": [float(d) for d in delays],
        "road": budget.road,
        "observer": observer,
    }
    for name in presets:
        say(f"{name}: equilibrium and passive run")
        params = passenger_preset(name)
        if reference is None:
            reference = S.ride(budget.road, budget.duration, speed=budget.speed, seed=budget.seed)
        prob = effort_problem(params, budget, observer=observer, reference=reference)
        plant = prob.plant(budget.road)
        passive = ctl.run_closed_loop(plant, None)
        rows = []
        for R in Rs:
            say(f"{name}: R {R:.3g}")
            rows.append({"preset": name, **design_record(prob, R, plant, passive, delays=delays)})
        entry: dict[str, Any] = {"rows": rows, "passive_arc": passive.arc(), "choice": None}
        if choose:
            say(f"{name}: R from the budget")
            try:
                ch = choose_R(prob)
                rec = design_record(prob, ch.R, plant, passive, delays=delays)
                entry["choice"] = {**ch.to_json(), "design": rec}
            except (ParameterError, ControlDesignError) as e:
                entry["choice"] = {"error": str(e)}
        out["presets"][name] = entry
    return out


CSV_COLUMNS = (
    ("preset", "preset"),
    ("R_per_N2", "R [1/N^2]"),
    ("diverged", "diverged"),
    ("arc_reduction_pct", "ARC reduction [%]"),
    ("iso_a_w_z_change_pct", "ISO a_w,z change [%]"),
    ("head_a_w_z_change_pct", "head a_w,z change [%]"),
    ("peak_force_n.hip", "peak force hip [N]"),
    ("peak_force_n.lumbar", "peak force lumbar [N]"),
    ("peak_force_n.thorax", "peak force thorax [N]"),
    ("peak_force_max_n", "peak force max [N]"),
    ("mean_abs_power_w", "mean |power| [W]"),
    ("peak_power_total_w", "peak total power [W]"),
    ("meets_budget", "meets budget"),
    ("linear_stable_at_assumed_delay", "stable at assumed delay"),
    ("destabilising_delay_s", "destabilising delay [s]"),
)
"""The CSV table of :func:`effort_csv`: (row key, dotted for nested; column header)."""


def row_value(row: dict, key: str):
    """The value of a (dotted, for nested) :data:`CSV_COLUMNS` key in a row, or None."""
    v = row
    for part in key.split("."):
        if not isinstance(v, dict) or part not in v:
            return None
        v = v[part]
    return v


def sweep_rows(result: dict) -> list[dict]:
    """Every preset's rows of an :func:`effort_sweep` result, in order."""
    return [r for p in result["presets"].values() for r in p["rows"]]


def effort_csv(rows: list[dict]) -> str:
    """The sweep table as CSV text (:data:`CSV_COLUMNS`; empty cell = None; floats with
    repr precision, so that :func:`read_effort_csv` gives back the JSON values)."""
    buf = _io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow([h for _, h in CSV_COLUMNS])
    for r in rows:
        cells = []
        for k, _ in CSV_COLUMNS:
            v = row_value(r, k)
            cells.append("" if v is None else repr(v) if isinstance(v, float) else v)
        w.writerow(cells)
    return buf.getvalue()


def read_effort_csv(text: str) -> list[dict]:
    """Parse :func:`effort_csv` back into flat dicts keyed by :data:`CSV_COLUMNS`' row
    keys (numbers as float, booleans as bool, empty as None).

    Parameters
    ----------
    text : str
        The CSV text of :func:`effort_csv`.

    Returns
    -------
    list of dict
        One per line, keyed by the dotted row keys (units as in the headers).

    Raises
    ------
    ParameterError
        A column that is not one of :data:`CSV_COLUMNS`.

    Examples
    --------
    Floats are written with repr precision, so the values come back exactly:

    >>> row = {"preset": "p", "R_per_N2": 1e-5, "arc_reduction_pct": 100 / 3,
    ...        "peak_force_n": {"lumbar": 27.5}, "meets_budget": True}
    >>> back = read_effort_csv(effort_csv([row]))[0]
    >>> back["arc_reduction_pct"] == 100 / 3, back["peak_force_n.lumbar"], back["meets_budget"]
    (True, 27.5, True)
    >>> back["diverged"] is None
    True
    """
    rd = csv.reader(_io.StringIO(text))
    header = next(rd)
    keys = {h: k for k, h in CSV_COLUMNS}
    unknown = [h for h in header if h not in keys]
    if unknown:
        raise ParameterError(f"not an effort-sweep table: unknown columns {unknown}")
    out = []
    for cells in rd:
        row: dict[str, object] = {}
        for h, c in zip(header, cells):
            k = keys[h]
            if c == "":
                row[k] = None
            elif c in ("True", "False"):
                row[k] = c == "True"
            elif k == "preset":
                row[k] = c
            else:
                row[k] = float(c)
        out.append(row)
    return out


def _row_text(r: dict) -> str:
    dd = r.get("destabilising_delay_s")
    br = r.get("destabilising_delay_bracket_s") or [None, None]
    delay = (
        f"unstable from {1e3 * dd:.0f} ms"
        if dd is not None
        else f"stable to {1e3 * br[0]:.0f} ms"
        if br[0] is not None
        else ""
    )
    if r.get("diverged"):
        return f"R {r['R_per_N2']:8.2g}: DIVERGES on the reference road; delay {delay}"
    f = r["peak_force_n"]
    return (
        f"R {r['R_per_N2']:8.2g}: ARC {r['arc_reduction_pct']:5.1f} %, a_w,z "
        f"{r['iso_a_w_z_change_pct']:+5.1f} %, peak F {f['hip']:.1f}/{f['lumbar']:.1f}/"
        f"{f['thorax']:.1f} N, mean |P| {r['mean_abs_power_w']:.3g} W, "
        f"{'within' if r['meets_budget'] else 'over'} budget, delay {delay}"
    )


@dataclass(frozen=True, eq=False)
class EffortSweepResult(Result):
    """``study sweep-effort``: the front of control at equal effort, per preset
    (:func:`effort_sweep`): ``sweep_effort.json``, ``sweep_effort.csv`` (one line per
    design, :func:`effort_csv`) and ``sweep_effort.png``
    (:func:`ridecomfort_mj.plotting.effort.effort_front_figure`).

    Every field is written under its own name in ``sweep_effort.json``.

    Attributes
    ----------
    presets : dict of str to dict
        Per preset: its ``rows`` (one per R, :func:`design_record`: ARC reduction [%],
        ISO a_w,z change [%] (> 0 worse), per-actuator peak force [N], mean absolute and
        peak power [W], the effort on the reference road, the smallest destabilising
        delay [s]), ``passive_arc`` (Eq. 84 [s]) and,
        with ``choose``, the budget's ``choice`` (``R_per_N2`` [1/N^2], the binding
        limit, the design).
    budget : dict
        :meth:`EffortBudget.to_json`: the budget [N, W], its reference road, the assumed
        delay [s] and the sources.
    R_values : list of float
        The control weights swept [1/N^2].
    delays_s : list of float
        The delay scan of the crossovers [s].
    road : str
        The budget's reference road (ISO 8608 class).
    observer : str
        The observer's sensor set.
    command : str
        ``"study sweep-effort"``.
    versions : dict
        Versions of the code and its dependencies.
    parameters : dict
        Per preset, its PassengerParameters (SI).
    """

    json_name: ClassVar[str] = "sweep_effort.json"

    presets: dict[str, Any] = value(doc="per preset: rows, passive_arc [s], choice")
    budget: dict[str, Any] = value(doc="EffortBudget.to_json: N, W, s")
    R_values: list[float] = value(unit="1/N^2")
    delays_s: list[float] = value(unit="s", doc="the delay scan of the crossovers")
    road: str = value(doc="the budget's reference road")
    observer: str = value()
    command: str = value()
    versions: dict[str, Any] = value()
    parameters: dict[str, Any] = value(doc="per preset: its PassengerParameters")

    def rows(self) -> list[dict]:
        """Every preset's rows, in order (:func:`sweep_rows`)."""
        return sweep_rows(self.to_dict())

    def write_files(self, folder: str | Path) -> list[Path]:
        """``sweep_effort.csv``."""
        path = Path(folder) / "sweep_effort.csv"
        return [rio.atomic_write_bytes(path, effort_csv(self.rows()).encode())]

    def plot(self, folder: str | Path) -> list[Path]:
        """``sweep_effort.png``."""
        fig = plots.effort_front_figure(self.to_dict())
        return [rio.save_figure(fig, Path(folder) / "sweep_effort.png")]

    def summary(self) -> str:
        """Per preset: its passive ARC, one line per design and the budget's choice."""
        lines = []
        for name, entry in self.presets.items():
            lines.append(f"{name} (passive ARC {entry['passive_arc']:.4g} s on class {self.road}):")
            lines += ["  " + _row_text(r) for r in entry["rows"]]
            ch = entry.get("choice")
            if ch:
                lines.append(
                    "  budget: " + ch["error"]
                    if "error" in ch
                    else f"  budget: R {ch['R_per_N2']:.3g} ({ch['binding']} binding) -> "
                    + _row_text(ch["design"])
                )
        return "\n".join(lines)


def sweep_effort(
    presets: Sequence[str],
    R_values: Sequence[float] = DEFAULT_SWEEP_R,
    *,
    budget: EffortBudget = EffortBudget(),
    max_delay: float = max(SWEEP_DELAYS),
    choose: bool = False,
    observer: str = "spec",
    progress: ProgressCallback | None = None,
) -> EffortSweepResult:
    """``study sweep-effort``: :func:`effort_sweep` with a delay scan to `max_delay`, as a
    typed result with its provenance.

    Parameters
    ----------
    presets : sequence of str
        Passenger preset names (each once; checked before any run).
    R_values : sequence of float
        Control weights R [1/N²].
    budget : EffortBudget
    max_delay : float
        End of the delay scan [s] (in (0, 0.5]): :data:`SWEEP_DELAYS` below it, then it.
    choose : bool
        Also the R chosen from the budget per preset (:func:`choose_R`; slower).
    observer : {"spec", "seat-track-input"}
    progress : callable, optional

    Returns
    -------
    EffortSweepResult
        What ``sweep_effort.json`` holds (not written).

    Raises
    ------
    ParameterError
        No preset, an unknown or repeated preset, or `max_delay` outside (0, 0.5] s.
    """
    if not (max_delay > 0 and max_delay <= 0.5):
        raise ParameterError(f"the delay scan must end in (0, 500] ms, got {1e3 * max_delay} ms")
    names = list(presets)
    if not names:
        raise ParameterError("no passenger preset given: name one or more presets")
    for n in names:
        passenger_preset(n)  # an unknown name lists the valid ones, before any run
    if len(set(names)) != len(names):
        raise ParameterError(f"a passenger preset is named twice: {', '.join(names)}")
    delays = [*(x for x in SWEEP_DELAYS if x < max_delay), max_delay]
    res = effort_sweep(
        names,
        R_values,
        budget=budget,
        delays=delays,
        choose=choose,
        observer=observer,
        progress=progress,
    )
    record = {
        **res,
        "command": "study sweep-effort",
        "versions": rio.versions(),
        "parameters": {n: rio.params_dict(passenger_preset(n)) for n in names},
    }
    return EffortSweepResult.from_dict(rio.params_dict(record))


# ---------------------------------------------------------------------------------------
# study control with the budget: Table 18's R and the R chosen from the budget
# ---------------------------------------------------------------------------------------


def control_study(
    budget: EffortBudget | None = EffortBudget(),
    *,
    budget_progress: ProgressCallback | None = None,
    delays: Sequence[float] = SWEEP_DELAYS,
    **kw,
) -> dict:
    """:func:`ridecomfort_mj.studies.control.control_study` (every key kept; `kw` are its
    arguments) plus, when `budget` is given, the design chosen from the budget.

    Adds ``effort_budget`` (:meth:`EffortBudget.to_json`), ``effort_choice``
    (:meth:`EffortChoice.to_json`), and ``at_table18`` and ``at_budget``
    (:func:`design_record` on the study's road at R = 1e-4 and at the chosen R), and the
    chosen design's runs under ``runs["budget_design"]``.
    """
    res = S.control_study(**kw)
    if budget is None:
        res["effort_budget"] = None
        return res
    runs = res["runs"]
    pm, lqg, rd = runs["passenger"], runs["design"], runs["ride"]
    prob = effort_problem(
        pm,
        budget,
        kind=kw.get("kind", "discrete"),
        observer=lqg.observer,
        cost=lqg.cost,
        comfort_weights=kw.get("comfort_weights"),
        reference=rd,
        vehicle_params=(rd.spec or {}).get("vehicle_params"),
    )
    prob._sub = lqg.subsystem
    prob._designs[float(lqg.R)] = lqg
    choice = choose_R(prob, progress=budget_progress)
    plant = ctl.one_way_plant(pm, rd.seat_track)
    passive = runs["passive"]
    same = float(lqg.R) == ctl.R_TABLE18
    at18 = design_record(
        prob, ctl.R_TABLE18, plant, passive, active=runs["active"] if same else None, delays=delays
    )
    at_b = design_record(prob, choice.R, plant, passive, delays=delays)
    res.update(
        {
            "effort_budget": budget.to_json(),
            "effort_choice": choice.to_json(),
            "at_table18": at18,
            "at_budget": at_b,
        }
    )
    runs["budget_design"] = prob.design(choice.R)
    return res


@dataclass(frozen=True)
class EffortOptions:
    """The effort budget as a command's options give it (each field is the option of its
    name); :meth:`budget` makes the :class:`EffortBudget` of a study's ride.

    Examples
    --------
    >>> EffortOptions(delay_ms=30.0).budget(duration=5.0, speed=20.0).delay
    0.03
    >>> EffortOptions(effort_budget_n=0.0).budget(duration=5.0, speed=20.0)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ridecomfort_mj.errors.ParameterError: --effort-budget-n 0 needs --effort-budget-w ...
    """

    effort_budget_n: float = setting(
        DEFAULT_PEAK_FORCE_N,
        unit="N",
        lo=0.0,
        metavar="N",
        doc="peak force of the strongest actuator on the reference road (assumed budget; "
        "0 = no force budget)",
    )
    effort_budget_w: float | None = setting(
        None,
        unit="W",
        lo=0.0,
        lo_open=True,
        metavar="W",
        doc="mean absolute actuator power on the reference road (default: none)",
    )
    delay_ms: float = setting(
        1e3 * ASSUMED_DELAY_S,
        unit="ms",
        lo=0.0,
        hi=500.0,
        metavar="MS",
        doc="pure actuator delay the chosen design must be stable with (assumed)",
    )
    effort_duration: float | None = setting(
        None,
        unit="s",
        lo=0.0,
        lo_open=True,
        metavar="S",
        doc="duration of the reference road (ISO 8608 class B, seed 0); default: the "
        "study's --duration",
    )
    robustness_roads: str = setting(
        ",".join(ROBUSTNESS_ROADS),
        metavar="ROADS",
        doc="comma-separated roads (A..H, bump) the chosen design must survive, with and "
        "without the delay",
    )

    def budget(self, *, duration: float, speed: float) -> EffortBudget:
        """The budget on the reference road of `duration` [s] (when ``effort_duration`` is
        None) at `speed` [m/s]; a bad value is a one-line ParameterError naming the option."""
        check_settings(self, flags=True)
        if self.effort_budget_n == 0 and self.effort_budget_w is None:
            raise ParameterError("--effort-budget-n 0 needs --effort-budget-w (a budget is needed)")
        dur = duration if self.effort_duration is None else self.effort_duration
        return EffortBudget(
            peak_force_n=self.effort_budget_n or None,
            mean_power_w=self.effort_budget_w,
            duration=float(dur),
            speed=speed,
            delay=1e-3 * self.delay_ms,
            robustness_roads=road_mod.road_names(self.robustness_roads, what="--robustness-roads"),
        )


def _names(text: str, flag: str) -> tuple[str, ...]:
    return tuple(n.strip() for n in text.split(",") if n.strip())


@dataclass(frozen=True)
class SweepEffortOptions:
    """``study sweep-effort``'s presets, R grid, reference ride and delay scan, as its
    options give them (each field is the option of its name; a text field is read as a
    comma list). :meth:`keywords` are those of :func:`sweep_effort` (without the budget).

    Examples
    --------
    >>> SweepEffortOptions(passenger="a, b", R_values="1e-4").keywords()["presets"]
    ('a', 'b')
    >>> SweepEffortOptions(max_delay_ms=0.0)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ridecomfort_mj.errors.ParameterError: --max-delay-ms must be a finite number > 0 ms and ...
    """

    passenger: tuple[str, ...] = setting(
        tuple(dict.fromkeys((psg.DEFAULT_PRESET, psg.LEGACY_PRESET))),
        metavar="PRESET[,PRESET...]",
        doc="comma-separated passenger presets (docs/passenger.md, 'Presets')",
        parse=_names,
    )
    R_values: tuple[float, ...] = setting(
        DEFAULT_SWEEP_R,
        unit="1/N^2",
        doc="comma-separated control weights R",
        parse=S.numbers(lo=0.0, lo_open=True, unit="1/N^2"),
    )
    duration: float = setting(
        10.0, unit="s", lo=0.0, lo_open=True, hi=1e4, doc="reference road duration"
    )
    speed: float = setting(S.SPEED, unit="m/s", lo=0.0, lo_open=True, hi=1e3, doc="car speed")
    max_delay_ms: float = setting(
        100.0,
        unit="ms",
        lo=0.0,
        lo_open=True,
        hi=500.0,
        doc="end of the delay scan for each design's destabilising delay (longer scans cost "
        "seconds per design)",
    )
    choose: bool = setting(
        False,
        doc="also pick R from the budget per preset (bisection; robustness runs on A-C, bump)",
    )
    observer: str = S.observer_setting()

    def __post_init__(self) -> None:
        parse_texts(self)
        check_settings(self, flags=True)

    def keywords(self) -> dict[str, Any]:
        """The keywords of :func:`sweep_effort` (the scan's end in s)."""
        return dict(
            presets=self.passenger,
            R_values=self.R_values,
            max_delay=1e-3 * self.max_delay_ms,
            choose=self.choose,
            observer=self.observer,
        )
