"""The active-seat studies as one call each, with typed results (``study control``,
``study actuator``, ``study backrest``, ``study limits``).

* :func:`control` - passive vs active on one ride, one-way (with Table 18's R and the R
  chosen from the effort budget, :func:`ridecomfort_mj.studies.effort.control_study`, and
  the Fig. 40 linear-vs-nonlinear check) or in the two-way scene
  (:func:`ridecomfort_mj.studies.control.scene_control_study`) -> :class:`ControlResult`
  (``control.json``; ``linearization.json``, ``frequency_response.json``, ``report.html``
  and Figs. 40-47, 49);
* :func:`actuator` - ARC reduction vs actuator delay and bandwidth -> :class:`ActuatorResult`
  (``actuator_summary.json``, ``actuator.json``, Fig. 54);
* :func:`backrest` - passive and active ARC vs backrest angle -> :class:`BackrestResult`;
* :func:`limits` - force limits and push-only bladders -> :class:`LimitsResult`.

Each study's options as a command gives them are a configuration next to it
(:class:`ControlOptions`, :class:`ActuatorOptions`, :class:`BackrestOptions`,
:class:`LimitsOptions`; their ``keywords()`` are the study function's keywords).

Every result has ``to_json()`` / ``from_json()`` (the files' established keys),
``summary()`` (the console text) and, where the study draws figures, ``plot(folder)``.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any, ClassVar

from ridecomfort_mj import control as ctl
from ridecomfort_mj import io, report, vehicle
from ridecomfort_mj import passenger as psg
from ridecomfort_mj.errors import ParameterError
from ridecomfort_mj.passenger.parameters import PassengerParameters, preset_name
from ridecomfort_mj.plotting import control as plots
from ridecomfort_mj.progress import ProgressCallback, Stages, check
from ridecomfort_mj.results import Result, side, value
from ridecomfort_mj.settings import setting
from ridecomfort_mj.studies import control as S
from ridecomfort_mj.studies import effort as E

# ---------------------------------------------------------------------------------------
# provenance and the flat result (typed headline numbers + the file's other keys)
# ---------------------------------------------------------------------------------------


def provenance(params: PassengerParameters | None = None, **extra) -> dict:
    """Provenance of a result file: versions, the passenger's parameters and preset name
    (None for parameters that match no preset), and `extra`.

    Parameters
    ----------
    params : PassengerParameters, optional
        The passenger the study ran on (default: today's default passenger).
    **extra
        More keys (e.g. ``command="study control"``).

    Returns
    -------
    dict
        ``versions``, ``parameters``, ``passenger_preset`` and `extra`.
    """
    params = params if params is not None else PassengerParameters()
    return {
        "versions": io.versions(),
        "parameters": io.params_dict(params),
        "passenger_preset": preset_name(params),
        **extra,
    }


# ---------------------------------------------------------------------------------------
# console text
# ---------------------------------------------------------------------------------------


def _pct(v) -> str:
    return "diverged" if v is None else f"{v:.1f} %"


def report_text(res: dict) -> str:
    """The control study's report: first the trade-off (ARC against every standard), then
    each standard's passive and active reading.

    Parameters
    ----------
    res : dict
        ``control.json``'s keys (``arc_*``, ``comfort_change_pct``, ``<reading>_passive``,
        ``<reading>_active`` of :data:`ridecomfort_mj.control.COMFORT_READINGS`).

    Returns
    -------
    str
    """
    ch = res["comfort_change_pct"]
    readings = ctl.COMFORT_READINGS
    worse = [k for k in readings if ch[k] > 0]
    better = [k for k in readings if ch[k] <= 0]
    lines = [
        f"Trade-off: ARC {-res['arc_reduction_pct']:+.1f} % ({res['arc_passive']:.4g} -> "
        f"{res['arc_active']:.4g} s); "
        + (
            f"worse: {', '.join(f'{readings[k][1]} {ch[k]:+.1f} %' for k in worse)}"
            if worse
            else "no standard's reading rises"
        )
        + (
            f"; better: {', '.join(f'{readings[k][1]} {ch[k]:+.1f} %' for k in better)}"
            if better
            else ""
        ),
        f"{'reading':66s} {'passive':>10s} {'active':>10s} {'change':>8s}",
    ]
    for k, (unit, what) in readings.items():
        lines.append(
            f"{what + ' [' + unit + ']':66s} {res[k + '_passive']:10.4g} "
            f"{res[k + '_active']:10.4g} {ch[k]:+7.1f}%"
        )
    lines.append(
        f"{'ARC (Eq. 84) [s]':66s} {res['arc_passive']:10.4g} {res['arc_active']:10.4g} "
        f"{-res['arc_reduction_pct']:+7.1f}%"
    )
    lines.append(
        f"ARC reduction at 5 s {res['arc_reduction_pct_5s']:.1f} %; by direction "
        + ", ".join(f"{d} {v:.1f} %" for d, v in res["arc_reduction_by_direction"].items())
    )
    return "\n".join(lines)


def contact_lines(res: dict) -> list[str]:
    """Per run and seat contact: the share of time in contact and the minimum force, and
    the share of time an actuator acts or pulls through air: whenever it does, and always
    for F_cL under the literal reading (``lumbar_actuation="literal"``), zero included.

    Parameters
    ----------
    res : dict
        ``control.json``'s ``seat_contacts`` and ``backrest_pads``.

    Returns
    -------
    list of str
    """
    lines = []
    literal = res.get("backrest_pads", {}).get("lumbar", {}).get("actuation") == "literal"
    for run, contacts in res.get("seat_contacts", {}).items():
        lines.append(
            f"  {run} contacts (in contact, min force): "
            + "; ".join(
                f"{k.removeprefix('backrest_')} {100 * v['contact_share']:.1f} %, "
                f"{v['min_force_N']:.1f} N"
                for k, v in contacts.items()
            )
        )
        for v in contacts.values():
            if v["actuator_through_air_share"] > 0.0 or (literal and v["actuator"] == "F_cL"):
                air, pull = v["actuator_through_air_share"], v["actuator_pull_through_air_share"]
                lines.append(
                    f"    {v['actuator']} acts through air {100 * air:.1f} % of the time, "
                    f"pulls through air {100 * pull:.1f} %"
                )
    return lines


def _design_line(label: str, d: dict) -> str:
    dd = d.get("destabilising_delay_s")
    br = d.get("destabilising_delay_bracket_s") or [None, None]
    delay = (
        f"loses stability at a {1e3 * dd:.0f} ms delay"
        if dd is not None
        else f"stable to a {1e3 * br[0]:.0f} ms delay (scan end)"
        if br[0] is not None
        else ""
    )
    if d.get("diverged"):
        return f"  {label}: R {d['R_per_N2']:.3g} 1/N^2: closed loop DIVERGES on this road; {delay}"
    f = d["peak_force_n"]
    return (
        f"  {label}: R {d['R_per_N2']:.3g} 1/N^2: ARC {-d['arc_reduction_pct']:+.1f} %, ISO a_w,z "
        f"{d['iso_a_w_z_change_pct']:+.1f} %, peak force hip/lumbar/thorax {f['hip']:.1f}/"
        f"{f['lumbar']:.1f}/{f['thorax']:.1f} N, mean |power| {d['mean_abs_power_w']:.3g} W "
        f"(peak {d['peak_power_total_w']:.3g} W); {delay}"
    )


def effort_text(res: dict) -> str:
    """The lines on the effort budget: the budget and its reference road, the R chosen and
    why, and both designs' numbers on the study's road.

    Parameters
    ----------
    res : dict
        ``control.json``'s ``effort_budget``, ``effort_choice``, ``at_table18``,
        ``at_budget``.

    Returns
    -------
    str
    """
    b, c = res["effort_budget"], res["effort_choice"]
    parts = []
    if b["peak_force_n"] is not None:
        parts.append(f"peak force {b['peak_force_n']:g} N")
    if b["mean_abs_power_w"] is not None:
        parts.append(f"mean |power| {b['mean_abs_power_w']:g} W")
    ref = b["reference_road"]
    e = c["effort"]
    rob = c["robustness"]
    lines = [
        f"effort budget {' and '.join(parts)} (assumed) on class {ref['road']}, "
        f"{ref['duration_s']:g} s, seed {ref['seed']}, {ref['speed_m_s']:g} m/s; stable with a "
        f"{1e3 * b['assumed_delay_s']:g} ms delay (assumed) and on "
        f"{', '.join(b['robustness_roads'])}: R = {c['R_per_N2']:.3g} 1/N^2 "
        f"(set by the {c['binding']}; budget alone: {c['R_budget_per_N2']:.3g}), reference "
        f"effort {e['peak_force_n']:.1f} N, {e['mean_abs_power_w']:.3g} W; spectral radius "
        f"with the delay {rob['spectral_radius_at_delay']:.6f}",
        _design_line("Table 18", res["at_table18"]),
        _design_line("at the budget", res["at_budget"]),
    ]
    return "\n".join(lines)


def control_text(res: dict) -> str:
    """The console text of ``study control`` (one-way or scene) from ``control.json``'s
    keys: :func:`report_text`, forces and powers, :func:`contact_lines`, then (one-way)
    the observer, the delay crossover, :func:`effort_text`, the other designs and the
    timings.

    Parameters
    ----------
    res : dict

    Returns
    -------
    str
    """
    scene = str(res.get("mode", "")).startswith("scene")
    lines = [("[scene, two-way] " if scene else "") + report_text(res)]
    for lab in plots.LABELS:
        lines.append(
            f"  {lab:7s} peak force {res['peak_force_n'][lab]:8.2f} N, rms "
            f"{res['rms_force_n'][lab]:7.2f} N, peak power {res['peak_power_w'][lab]:9.4f} W"
        )
    lines += contact_lines(res)
    if scene:
        lines.append(f"closed-loop scene {res['real_time_factor_active']:.1f}x real time")
        return "\n".join(lines)
    lines.append(
        f"observer {res['observer']}{' (extension)' if res['observer_is_extension'] else ''}: "
        f"convergence {res['observer_convergence_s']:.2f} s (2 %), "
        f"{res['observer_convergence_10pct_s']:.2f} s (10 %); return difference min "
        f"{res['return_difference_min']:.3f} at {res['return_difference_min_at_hz']:.2f} Hz; "
        f"bump run {'survives' if res.get('bump_survives') else 'DIVERGES'}"
    )
    if "delay_crossover_s" in res:
        x, br = res["delay_crossover_s"], res["delay_crossover_bracket_s"]
        lines.append(
            "active worse than passive beyond a pure delay of "
            + (
                f"{1e3 * x:.0f} ms"
                if x is not None
                else f"{br[0] and 1e3 * br[0]:.0f}..{1e3 * br[1]:.0f} ms "
                f"(the loop diverges at {1e3 * br[1]:.0f} ms)"
                if br[1] is not None
                else "more than the scanned delays"
            )
        )
    if res.get("effort_budget"):
        lines.append(effort_text(res))
    if res.get("arc_reduction_full_state_pct") is not None:
        lines.append(
            f"full-state LQR {res['arc_reduction_full_state_pct']:.1f} %; "
            f"{res['other_observer']} observer {_pct(res['arc_reduction_other_observer_pct'])}"
        )
    lines.append(
        f"linearize {1e3 * res['linearize_time_s']:.0f} ms + design "
        f"{1e3 * res['design_time_s']:.0f} ms; "
        f"closed loop {res['real_time_factor_active']:.1f}x real time"
    )
    return "\n".join(lines)


# ---------------------------------------------------------------------------------------
# study control
# ---------------------------------------------------------------------------------------

_ONE_WAY = "one-way: the car's seat motion drives the passenger (the dissertation's way)"
_SCENE = "scene: car + seat + passenger in one model, two-way coupled"


@dataclasses.dataclass(frozen=True, eq=False)
class ControlResult(Result):
    """``study control``: passive vs active seat on one ride (Sections 5.4-5.7).

    The headline numbers are typed; every other key of ``control.json`` (every
    standard's reading passive and active, the observer's and the loop's properties, the
    delay crossover, the bump check, the effort budget's designs, the pads' contacts, the
    passenger record) is kept under its key in ``other``. Runs and the Fig. 40 data are
    side fields: a result read back from JSON has no figures and no report.

    Reductions are 100 (passive - active) / passive [%] (positive = the active seat is
    better); changes are the opposite sign, 100 (active - passive) / passive [%]
    (positive = worse). Ratings and ARC are over the whole run.

    Attributes
    ----------
    arc_passive, arc_active : float
        ARC (Eq. 84) of the passive and the active seat [s].
    arc_reduction : float
        ARC reduction over the whole run [%] (JSON ``arc_reduction_pct``).
    arc_reduction_5s : float
        ARC reduction over the first 5 s [%] (JSON ``arc_reduction_pct_5s``; the window
        actually used is ``other["arc_early_window_s"]`` [s]).
    arc_reduction_by_direction : dict of str to float
        Reduction of the summed L5S1 and L4L5 weighted energies per direction ``axial``,
        ``shear``, ``rotary`` [%] (Fig. 44).
    peak_power, rms_power : dict of str to float
        Peak and r.m.s. |power| of each actuator ``hip``, ``lumbar``, ``thorax`` and of
        their ``total`` [W] (JSON ``peak_power_w``, ``rms_power_w``).
    peak_force, rms_force : dict of str to float
        Peak and r.m.s. |force| of each actuator [N] (JSON ``peak_force_n``,
        ``rms_force_n``).
    iso_a_w_z_passive, iso_a_w_z_active : float
        ISO 2631-1 Wk-weighted vertical r.m.s. on the seat surface [m/s^2].
    comfort_change : dict of str to float
        Change of every standard's reading, active against passive [%] (JSON
        ``comfort_change_pct``; positive = worse).
    observer : str
        The Kalman observer (``"spec"``: the spec's; others are extensions).
    design : str
        The LQR cost: ``"arc"`` (the spec's Eq. 86-87, Table 18) or ``"comfort"`` (the ARC
        plus ISO-weighted accelerations, beyond the spec).
    observer_is_extension : bool
        True when the observer is not the spec's.
    R : float
        LQR weight on the actuator forces [1/N^2] (JSON ``R_per_N2``; Table 18: 1e-4).
    road : str
        ISO 8608 class or ``"bump"``.
    speed : float
        Car speed [m/s] (JSON ``speed_m_s``).
    duration : float
        Simulated time [s] (JSON ``duration_s``).
    seat : str
        The passenger's seat track.
    design_kind : {"discrete", "continuous"}
        The linearization the design was made on.
    linearize_time, design_time : float
        Wall time of the linearization and of the design [s] (JSON ``linearize_time_s``,
        ``design_time_s``).
    real_time_factor_active, real_time_factor_passive : float
        Simulated time over wall time of each run [-].
    tyre_min_normal_force : float
        Smallest tyre normal force of the car run [N] (JSON ``tyre_min_normal_force_n``).
    tyre_contact_lost : bool
        True if a tyre's normal force reached 0 N.
    cg_heave_acc_peak : float
        Peak |heave acceleration| of the sprung mass's centre of gravity [m/s^2] (JSON
        ``cg_heave_acc_peak_m_s2``).
    versions : dict
        Versions of the code and its dependencies.
    parameters : dict
        The passenger's parameters (SI).
    passenger_preset : str or None
        The preset the passenger matches (None: custom).
    command : str
        The producing command.
    parameter_files : dict or None
        The parameter files used and their copies (set by the command).
    other : dict
        Every other key of ``control.json``, under its own key.
    runs, linear_vs_nonlinear, linearization, frequency_response, passenger
        Side fields (never in ``control.json``): the runs, Fig. 40's data, the contents of
        ``linearization.json`` and ``frequency_response.json``, and the
        PassengerParameters.
    """

    json_name: ClassVar[str] = "control.json"
    rest: ClassVar[str | None] = "other"  # every other key of control.json

    arc_passive: float = value(unit="s", doc="ARC of the passive seat (Eq. 84), whole run")
    arc_active: float = value(unit="s", doc="ARC with the active seat")
    arc_reduction: float = value(unit="%", key="arc_reduction_pct")
    arc_reduction_5s: float = value(unit="%", key="arc_reduction_pct_5s")
    arc_reduction_by_direction: dict[str, float] = value(unit="%")
    peak_power: dict[str, float] = value(unit="W", key="peak_power_w")
    rms_power: dict[str, float] = value(unit="W", key="rms_power_w")
    peak_force: dict[str, float] = value(unit="N", key="peak_force_n")
    rms_force: dict[str, float] = value(unit="N", key="rms_force_n")
    iso_a_w_z_passive: float = value(unit="m/s^2")
    iso_a_w_z_active: float = value(unit="m/s^2")
    comfort_change: dict[str, float] = value(unit="%", key="comfort_change_pct")
    observer: str = value()
    design: str = value()
    observer_is_extension: bool = value()
    R: float = value(unit="1/N^2", key="R_per_N2")
    road: str = value()
    speed: float = value(unit="m/s", key="speed_m_s")
    duration: float = value(unit="s", key="duration_s")
    seat: str = value()
    design_kind: str = value()
    linearize_time: float = value(unit="s", key="linearize_time_s")
    design_time: float = value(unit="s", key="design_time_s")
    real_time_factor_active: float = value(unit="1")
    real_time_factor_passive: float = value(unit="1")
    tyre_min_normal_force: float = value(unit="N", key="tyre_min_normal_force_n")
    tyre_contact_lost: bool = value()
    cg_heave_acc_peak: float = value(unit="m/s^2", key="cg_heave_acc_peak_m_s2")
    versions: dict[str, Any] = value()
    parameters: dict[str, Any] = value()
    passenger_preset: str | None = value()
    command: str = value()
    parameter_files: dict[str, Any] | None = value(default=None)
    other: dict[str, Any] = dataclasses.field(default_factory=dict, metadata={"unit": ""})
    runs: Any = side("the runs (passive, active, ride, design, passenger, observer)")
    linear_vs_nonlinear: Any = side("Fig. 40: studies.control.linear_vs_nonlinear")
    linearization: dict | None = side("linearization.json")
    frequency_response: dict | None = side("frequency_response.json")
    passenger: Any = side("the PassengerParameters the study ran on")

    @property
    def coupling(self) -> str:
        """How car and passenger were coupled (one-way or the two-way scene)."""
        return _SCENE if str(self.other.get("mode", "")).startswith("scene") else _ONE_WAY

    def summary(self) -> str:
        """The console text (:func:`control_text`)."""
        return control_text(self.to_dict())

    def write_files(self, folder: str | Path) -> list[Path]:
        """``linearization.json`` and ``frequency_response.json`` (one-way; the latter for
        discrete designs) and ``report.html`` (when the runs are at hand)."""
        folder = Path(folder)
        out = []
        if self.frequency_response is not None:
            path = folder / "frequency_response.json"
            out.append(io.atomic_write_json(path, self.frequency_response))
        if self.linearization is not None:
            out.append(io.atomic_write_json(folder / "linearization.json", self.linearization))
        if self.runs is not None and self.passenger is not None:
            pp = self.passenger
            report.control_report(
                folder / "report.html",
                passive=self.runs["passive"],
                active=self.runs["active"],
                car=self.runs["ride"].car,
                seat=S.SEAT,
                title=f"ridecomfort_mj study control: passive vs active seat, road {self.road}",
                q0=self.runs["passive"].q0,
                cushion_mass=pp.seat.cushion_mass,
                static_mass=sum(v.mass for v in pp.segments.values()),
                facts=[
                    f"road {self.road}",
                    f"{self.speed:g} m/s",
                    f"{self.duration:g} s",
                    f"seat {S.SEAT}",
                    self.coupling,
                    f"{self.design_kind} LQR ({self.design} cost) + Kalman observer "
                    f"({self.observer})",
                    "ratings and ARC over the whole run (as control.json)",
                ],
            )
            out.append(folder / "report.html")
        return out

    def plot(self, folder: str | Path) -> list[Path]:
        """Figs. 40-47 and 49 (:func:`ridecomfort_mj.plotting.control.control_figures`);
        none for a result read back from JSON (no runs)."""
        if self.runs is None:
            return []
        figs = plots.control_figures(self.runs, self.to_dict(), self.linear_vs_nonlinear)
        return plots.save_figures(figs, folder)


def comfort_weights_text(text: str, flag: str = "--comfort-weights") -> dict[str, float]:
    """The comfort weights rho [s^4/m^2] per channel of option text ``seat_z=RHO,...``.

    Parameters
    ----------
    text : str
        Comma-separated ``channel=rho`` pairs, channels of
        :data:`ridecomfort_mj.control.COMFORT_CHANNELS`.
    flag : str
        The option named in the error.

    Returns
    -------
    dict of str to float

    Raises
    ------
    ParameterError
        An unknown channel, no number, or a negative or non-finite rho.

    Examples
    --------
    >>> comfort_weights_text("seat_z=0.3, head_z=1")
    {'seat_z': 0.3, 'head_z': 1.0}
    """
    out = {}
    for item in text.split(","):
        name, sep, val = item.partition("=")
        name = name.strip()
        if not sep or name not in ctl.COMFORT_CHANNELS:
            raise ParameterError(
                f"{flag} must be channel=rho pairs with channels "
                f"{', '.join(ctl.COMFORT_CHANNELS)}, got {item!r}"
            )
        try:
            v = float(val)
        except ValueError:
            raise ParameterError(f"{flag}: {name} needs a number, got {val!r}") from None
        if not (math.isfinite(v) and v >= 0):
            raise ParameterError(f"{flag}: {name} must be >= 0 s^4/m^2, got {v}")
        out[name] = v
    return out


@dataclasses.dataclass(frozen=True)
class ControlOptions(S.RideOptions):
    """``study control``'s ride and design, as its options give them (each field is the
    option of its name; an error names the option). :meth:`keywords` are those of
    :func:`control`.

    Examples
    --------
    >>> ControlOptions(design="comfort", comfort_weights="seat_z=0.3").comfort_weights
    {'seat_z': 0.3}
    >>> ControlOptions(design="comfort", kind="continuous")
    Traceback (most recent call last):
    ...
    ridecomfort_mj.errors.ParameterError: --design comfort needs --kind discrete
    """

    mode: str = setting(
        "one-way",
        choices=("one-way", "scene"),
        doc="one-way: car run, then the passenger driven by its seat motion (as the "
        "dissertation); scene: car + passenger in one model, two-way",
    )
    kind: str = setting(
        "discrete",
        choices=("discrete", "continuous"),
        doc="design on the discrete (dlqr/dlqe) or continuous (lqr/lqe) linearization",
    )
    design: str = setting(
        "arc",
        choices=("arc", "comfort"),
        doc="arc: the spec's LQR cost (Eq. 86-87); comfort: ARC plus the ISO-weighted seat "
        "and head accelerations (beyond the spec)",
    )
    R: float = setting(
        ctl.R_TABLE18, unit="1/N^2", lo=0.0, lo_open=True, doc="control weight R (Table 18)"
    )
    comfort_weights: dict[str, float] | None = setting(
        None,
        metavar="seat_z=RHO,seat_x=RHO,head_z=RHO",
        doc="comfort weights rho [s^4/m^2] per channel (default: the recommended design of "
        "docs/control.md); only with --design comfort",
        parse=comfort_weights_text,
    )
    crossover_delay: bool = setting(
        True,
        flag="--no-crossover",
        doc="skip the search for the delay at which active becomes worse than passive",
    )
    effort_budget: bool = setting(
        True,
        flag="--no-effort-budget",
        doc="skip the design chosen from the effort budget (one-way mode only)",
    )

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.comfort_weights is not None and self.design != "comfort":
            raise ParameterError("--comfort-weights needs --design comfort")
        if self.design == "comfort" and self.kind != "discrete":
            raise ParameterError("--design comfort needs --kind discrete")

    @property
    def uses_budget(self) -> bool:
        """Whether the study also chooses R from an effort budget (one-way mode only)."""
        return self.effort_budget and self.mode == "one-way"

    def keywords(self) -> dict[str, Any]:
        """The keywords of :func:`control` (without passenger, car, budget, progress)."""
        names = ("mode", "kind", "design", "R", "comfort_weights", "crossover_delay")
        return {**self.ride(), **{n: getattr(self, n) for n in names}}


def _control_result(flat: dict, **sides) -> ControlResult:
    r = ControlResult.from_dict(flat)
    return dataclasses.replace(r, **sides)


def control(
    road: str = "A",
    duration: float = 10.0,
    *,
    mode: str = "one-way",
    speed: float = S.SPEED,
    seed: int = 0,
    kind: str = "discrete",
    observer: str = "spec",
    design: str = "arc",
    R: float = ctl.R_TABLE18,
    comfort_weights: dict | None = None,
    passenger: PassengerParameters | None = None,
    vehicle_params: vehicle.VehicleParameters | None = None,
    budget: E.EffortBudget | None = None,
    crossover_delay: bool = True,
    check_bump: bool = True,
    progress: ProgressCallback | None = None,
    budget_progress: ProgressCallback | None = None,
) -> ControlResult:
    """``study control``: passive vs active seat on one ride, with its files' contents.

    Parameters
    ----------
    road : str
        "A".."H" (ISO 8608) or "bump".
    duration : float
        Simulated time [s].
    mode : {"one-way", "scene"}
        One-way (the car's seat motion drives the passenger, as the dissertation) or the
        two-way scene (car + passenger in one model).
    speed : float
        Car speed [m/s].
    seed : int
        Road seed.
    kind : {"discrete", "continuous"}
        Design on the discrete or the continuous linearization.
    observer, design, R, comfort_weights
        As :func:`ridecomfort_mj.studies.control.control_study` (R in 1/N²).
    passenger : PassengerParameters, optional
        The passenger (default: today's default).
    vehicle_params : VehicleParameters, optional
        The car (default: Table 13).
    budget : EffortBudget, optional
        Also the design chosen from this effort budget (one-way discrete designs only: its
        delay check is sampled; ignored otherwise).
    crossover_delay, check_bump : bool
        Also the delay at which active becomes worse than passive, and the design's run on
        the bump (one-way).
    progress, budget_progress : callable, optional
        ``progress(done, total, what)`` of the study's stages and of the budget's tests.

    Returns
    -------
    ControlResult
        What ``control.json`` holds, with the runs for the figures and the report.

    Raises
    ------
    ParameterError
        An unknown mode or road, or bad ride or design parameters.
    """
    progress = check(progress)
    pp = passenger if passenger is not None else PassengerParameters()
    if mode == "scene":
        res = S.scene_control_study(
            road,
            duration,
            speed=speed,
            seed=seed,
            kind=kind,
            observer=observer,
            design=design,
            R=R,
            comfort_weights=comfort_weights,
            progress=progress,
            passenger=pp,
            vehicle_params=vehicle_params,
        )
        runs = res.pop("runs")
        flat = io.params_dict({**res, **provenance(pp, command="study control --mode scene")})
        return _control_result(flat, runs=runs, passenger=pp)
    if mode != "one-way":
        raise ParameterError(f"mode must be 'one-way' or 'scene', got {mode!r}")
    if kind != "discrete":
        budget = None  # the budget's delay check is sampled: discrete designs only
    say = Stages(progress, 8)
    say(f"car run over {road}")
    vp = None if vehicle_params is None else dataclasses.asdict(vehicle_params)
    rd = S.ride(road, duration, speed=speed, seed=seed, vehicle_params=vp)

    def stages(done: int, total: int, what: str) -> None:
        if what != "car run":
            say(what)

    res = E.control_study(
        budget,
        budget_progress=budget_progress,
        road=road,
        duration=duration,
        speed=speed,
        seed=seed,
        kind=kind,
        the_ride=rd,
        passenger=pp,
        observer=observer,
        design=design,
        R=R,
        comfort_weights=comfort_weights,
        crossover_delay=crossover_delay,
        check_bump=check_bump,
        progress=stages,
    )
    runs = res.pop("runs")
    say("linear vs nonlinear check (Fig. 40)")
    pm, lqg = runs["passenger"], runs["design"]
    lvn = S.linear_vs_nonlinear(pm, rd.seat_track, lqg.subsystem if kind == "discrete" else None)
    command = f"study control --road {road} --observer {observer} --design {design}"
    flat = {**res, **provenance(pp, command=command), **psg.passenger_record(pm)}
    flat = io.params_dict(flat)  # JSON-ready (dataclasses, numpy), as the file has it
    linearization = {
        "terms": {
            k: {kk: vv for kk, vv in v.items() if kk not in ("linear", "nonlinear")}
            for k, v in lvn["terms"].items()
        },
        "dropped_seat_track_coupling": lqg.subsystem.dropped_coupling,
        **provenance(pp, command="study control"),
    }
    freq = (
        {**S.frequency_responses(lqg), **provenance(pp, command=command)}
        if kind == "discrete"
        else None
    )
    return _control_result(
        flat,
        runs=runs,
        linear_vs_nonlinear=lvn,
        linearization=linearization,
        frequency_response=freq,
        passenger=pp,
    )


# ---------------------------------------------------------------------------------------
# the sweeps: actuator, backrest, limits
# ---------------------------------------------------------------------------------------


def _shifted(progress: ProgressCallback | None, before: int) -> ProgressCallback | None:
    """`progress` of a call that follows `before` stages of its caller."""
    if progress is None:
        return None
    return lambda done, total, what: progress(done + before, total + before, what)


def _ride(road, duration, speed, seed, vehicle_params, progress) -> S.Ride:
    if progress is not None:
        progress(0, 1, f"car run over {road}")
    vp = None if vehicle_params is None else dataclasses.asdict(vehicle_params)
    return S.ride(road, duration, speed=speed, seed=seed, vehicle_params=vp)


@dataclasses.dataclass(frozen=True, eq=False)
class ActuatorResult(Result):
    """``study actuator`` (Section 5.8, Fig. 54): ARC reduction against the actuator's pure
    delay, first-order Padé delay and first-order-lag break frequency, and the crossovers
    (where active becomes worse than passive) per observer input. ``actuator_summary.json``;
    the rows alone also go to ``actuator.json``.

    Every field is written under its own name in ``actuator_summary.json``.

    Attributes
    ----------
    arc_passive : float or None
        ARC (Eq. 84) of the passive seat [s], the reference of every reduction.
    observer : str
        The Kalman observer.
    delay : list of dict
        Rows of the pure-delay sweep: ``delay_s`` [s], ``observer_input``,
        ``arc_reduction_pct`` [%] (positive = active better).
    pade : list of dict
        Rows of the Padé-delay sweep: ``pade_delay_s`` [s], ...
    bandwidth : list of dict
        Rows of the first-order-lag sweep: ``bandwidth_hz`` [Hz], ...
    crossovers : dict of str to dict
        Per observer input, where active becomes worse than passive: ``delay_s``,
        ``pade_delay_s`` [s], ``bandwidth_hz`` [Hz], and where the loop diverged
        (``*_diverged_at_s`` [s], ``bandwidth_diverged_at_hz`` [Hz]); None when not
        reached in the sweep.
    failed_runs : list
        The sweep points that failed.
    study : Any
        The study runner's provenance.
    convention : str
        How frequencies relate to delays and lags, in words (f = 1/T; lag corner
        1/(2 pi tau)).
    road : str
        ISO 8608 class or ``"bump"``.
    ride : dict
        The arguments of :func:`ridecomfort_mj.studies.control.ride` (road, duration [s],
        speed [m/s], seed, seat, vehicle_params) that rebuild the ride.
    versions, parameters, passenger_preset, command, parameter_files
        Provenance, as :class:`ControlResult`.
    """

    json_name: ClassVar[str] = "actuator_summary.json"

    arc_passive: float | None = value(unit="s")
    observer: str = value()
    delay: list[dict[str, Any]] = value(doc="rows: delay_s [s], observer_input, arc_reduction_pct")
    pade: list[dict[str, Any]] = value(doc="rows: pade_delay_s [s], ...")
    bandwidth: list[dict[str, Any]] = value(doc="rows: bandwidth_hz [Hz], ...")
    crossovers: dict[str, dict[str, Any]] = value(doc="per observer input; s and Hz")
    failed_runs: list[Any] = value()
    study: Any = value(doc="the study runner's provenance")
    convention: str = value()
    road: str = value()
    ride: dict[str, Any] = value()
    versions: dict[str, Any] = value()
    parameters: dict[str, Any] = value()
    passenger_preset: str | None = value()
    command: str = value()
    parameter_files: dict[str, Any] | None = value(default=None)

    def rows(self) -> list[dict]:
        """Every sweep point's row (``actuator.json``)."""
        return self.delay + self.pade + self.bandwidth

    def write_files(self, folder: str | Path) -> list[Path]:
        """``actuator.json``: the rows."""
        return [io.atomic_write_json(Path(folder) / "actuator.json", self.rows())]

    def plot(self, folder: str | Path) -> list[Path]:
        """Fig. 54 (:func:`ridecomfort_mj.plotting.control.actuator_figure`)."""
        fig = plots.actuator_figure(self.to_dict())
        return [io.save_figure(fig, Path(folder) / "fig54_actuator.png")]

    def summary(self) -> str:
        """Failed runs, then the crossovers per observer input."""

        def ms(d, dv):
            if d:
                return f"{1e3 * d:.1f} ms (f = 1/T = {1 / d:.1f} Hz)"
            return (
                f"(the loop diverges at {1e3 * dv:.0f} ms)"
                if dv is not None
                else "none in the sweep"
            )

        lines = [f"FAILED: {f}" for f in self.failed_runs]
        for oi, c in self.crossovers.items():
            b, bd = c["bandwidth_hz"], c["bandwidth_diverged_at_hz"]
            lag = (
                f"{b:.2f} Hz"
                if b is not None
                else (f"(diverges at {bd:.2f} Hz)" if bd else "none in the sweep")
            )
            lines.append(
                f"observer fed the {oi} force: active worse than passive beyond a pure delay "
                f"of {ms(c['delay_s'], c['delay_diverged_at_s'])}, a Pade delay of "
                f"{ms(c['pade_delay_s'], c['pade_delay_diverged_at_s'])}, and below a lag "
                f"break frequency of {lag}"
            )
        return "\n".join(lines)


@dataclasses.dataclass(frozen=True)
class ActuatorOptions(S.RideOptions):
    """``study actuator``'s ride and sweeps, as its options give them (None: the module's
    sweep; text: comma-separated). :meth:`keywords` are those of :func:`actuator`.

    Examples
    --------
    >>> ActuatorOptions(delays_ms="0,20").keywords()["delays"]
    (0.0, 0.02)
    """

    delays_ms: tuple[float, ...] | None = setting(
        None,
        unit="ms",
        doc="comma-separated delays (default: the study's sweep)",
        parse=S.numbers(lo=0.0, unit="ms"),
    )
    pade_delays_ms: tuple[float, ...] | None = setting(
        None,
        unit="ms",
        doc="comma-separated first-order Pade delays (default: the study's sweep, to 300 ms)",
        parse=S.numbers(lo=0.0, unit="ms"),
    )
    bandwidths_hz: tuple[float, ...] | None = setting(
        None,
        unit="Hz",
        doc="comma-separated break frequencies (default: the study's sweep)",
        parse=S.numbers(lo=0.0, lo_open=True, unit="Hz"),
    )

    def keywords(self) -> dict[str, Any]:
        """The keywords of :func:`actuator` (delays in s)."""

        def s(ms):
            return None if ms is None else tuple(1e-3 * v for v in ms)

        return {
            **self.ride(),
            "delays": s(self.delays_ms),
            "pade_delays": s(self.pade_delays_ms),
            "bandwidths": self.bandwidths_hz,
        }


def actuator(
    road: str = "A",
    duration: float = 10.0,
    *,
    speed: float = S.SPEED,
    seed: int = 0,
    delays: Sequence[float] | None = None,
    pade_delays: Sequence[float] | None = None,
    bandwidths: Sequence[float] | None = None,
    observer: str = "spec",
    passenger: PassengerParameters | None = None,
    vehicle_params: vehicle.VehicleParameters | None = None,
    execution: S.Execution | None = None,
    progress: ProgressCallback | None = None,
) -> ActuatorResult:
    """``study actuator``: the car run, then :func:`ridecomfort_mj.studies.control.actuator_sweep`.

    Parameters
    ----------
    road, duration, speed, seed
        The ride ("A".."H" or "bump"; s; m/s).
    delays, pade_delays : sequence of float, optional
        Pure and first-order Padé delays [s] (default: the module's sweeps).
    bandwidths : sequence of float, optional
        First-order-lag break frequencies [Hz].
    observer : {"spec", "seat-track-input"}
    passenger : PassengerParameters, optional
    vehicle_params : VehicleParameters, optional
    execution : Execution
        How the sweep points run (resumable runs under ``execution.out``).
    progress : callable, optional

    Returns
    -------
    ActuatorResult
        What ``actuator_summary.json`` holds (not written).

    Raises
    ------
    ParameterError
        A bad ride, a negative delay, or a bad observer or passenger.
    """
    progress = check(progress)
    rd = _ride(road, duration, speed, seed, vehicle_params, progress)
    pp = passenger if passenger is not None else PassengerParameters()
    res = S.actuator_sweep(
        rd,
        delays=S.DEFAULT_DELAYS if delays is None else delays,
        pade_delays=S.DEFAULT_PADE_DELAYS if pade_delays is None else pade_delays,
        bandwidths=S.DEFAULT_BANDWIDTHS if bandwidths is None else bandwidths,
        progress=_shifted(progress, 1),
        observer=observer,
        params=pp,
        execution=execution or S.Execution(),
    )
    flat = {**res, "road": rd.road, "ride": rd.spec, **provenance(pp, command="study actuator")}
    return ActuatorResult.from_dict(io.params_dict(flat))


@dataclasses.dataclass(frozen=True, eq=False)
class StudySweepResult(Result):
    """A sweep's rows and failed runs with their provenance (``study backrest``,
    ``study limits``).

    Every field is written under its own name (``backrest.json``, ``limits.json``).

    Attributes
    ----------
    rows : list of dict
        One per point: its coordinate (``backrest_angle_deg`` [deg], or ``force_limit_n``
        [N] and ``push_only``), ``arc_passive`` and ``arc_active`` [s],
        ``arc_reduction_pct`` [%] (positive = active better), ``diverged``.
    road : str
        ISO 8608 class or ``"bump"``.
    ride : dict
        The arguments of :func:`ridecomfort_mj.studies.control.ride` (road, duration [s],
        speed [m/s], seed, seat, vehicle_params) that rebuild the ride.
    failed_runs : list
        The points that failed.
    versions : dict
        Versions of the code and its dependencies.
    parameters : dict
        The passenger's parameters (SI).
    passenger_preset : str or None
        The preset the passenger matches (None: custom).
    command : str
        The producing command.
    parameter_files : dict or None
        The parameter files used and their copies (set by the command).
    """

    rows: list[dict[str, Any]] = value(doc="one per point; ARC in s, reductions in %")
    road: str = value()
    ride: dict[str, Any] = value()
    failed_runs: list[Any] = value()
    versions: dict[str, Any] = value()
    parameters: dict[str, Any] = value()
    passenger_preset: str | None = value()
    command: str = value()
    parameter_files: dict[str, Any] | None = value(default=None)

    def _failed(self) -> list[str]:
        return [f"FAILED: {f}" for f in self.failed_runs]


@dataclasses.dataclass(frozen=True, eq=False)
class BackrestResult(StudySweepResult):
    """``study backrest`` (Section 5.9): passive and active ARC [s] and the reduction [%]
    per backrest angle [deg], each with its own equilibrium and design."""

    json_name: ClassVar[str] = "backrest.json"

    def plot(self, folder: str | Path) -> list[Path]:
        """``backrest.png`` (:func:`ridecomfort_mj.plotting.control.backrest_figure`)."""
        fig = plots.backrest_figure(self.rows)
        return [io.save_figure(fig, Path(folder) / "backrest.png")]

    def summary(self) -> str:
        """Failed runs, then one line per angle."""
        return "\n".join(
            self._failed()
            + [
                f"beta {r['backrest_angle_deg']:5.1f} deg: ARC passive {r['arc_passive']:.4g} s, "
                + (
                    f"active {r['arc_active']:.4g} s, reduction {r['arc_reduction_pct']:.1f} %"
                    if not r.get("diverged")
                    else "active closed loop DIVERGES"
                )
                for r in self.rows
            ]
        )


@dataclasses.dataclass(frozen=True, eq=False)
class LimitsResult(StudySweepResult):
    """``study limits`` (Section 5.10): the ARC reduction [%] per force limit [N] with and
    without push-only bladders."""

    json_name: ClassVar[str] = "limits.json"

    def summary(self) -> str:
        """Failed runs, then one line per (limit, push-only)."""
        return "\n".join(
            self._failed()
            + [
                f"limit {r['force_limit_n']!s:>6s} N push-only {r['push_only']!s:5s}: "
                + (
                    f"reduction {r['arc_reduction_pct']:.1f} %"
                    if not r.get("diverged")
                    else "DIVERGES"
                )
                for r in self.rows
            ]
        )


def _sweep_result(cls, res: dict, rd: S.Ride, pp: PassengerParameters, command: str):
    flat = {
        "rows": res["rows"],
        "road": rd.road,
        "ride": rd.spec,
        "failed_runs": res["failed_runs"],
        **provenance(pp, command=command),
    }
    return cls.from_dict(io.params_dict(flat))


@dataclasses.dataclass(frozen=True)
class BackrestOptions(S.RideOptions):
    """``study backrest``'s ride and angles; :meth:`keywords` are those of :func:`backrest`.

    Examples
    --------
    >>> BackrestOptions(angles_deg="0,50")
    Traceback (most recent call last):
    ...
    ridecomfort_mj.errors.ParameterError: --angles must be >= -10 deg and <= 45 deg each, got 50
    """

    angles_deg: tuple[float, ...] = setting(
        (0.0, 10.0, 20.0, 30.0),
        flag="--angles",
        metavar="ANGLES",
        unit="deg",
        doc="comma-separated backrest angles",
        parse=S.numbers(lo=-10.0, hi=45.0, unit="deg"),
    )

    def keywords(self) -> dict[str, Any]:
        """The keywords of :func:`backrest`."""
        return {**self.ride(), "angles_deg": list(self.angles_deg)}


def backrest(
    road: str = "A",
    duration: float = 10.0,
    *,
    angles_deg: Sequence[float] = (0, 10, 20, 30),
    speed: float = S.SPEED,
    seed: int = 0,
    observer: str = "spec",
    passenger: PassengerParameters | None = None,
    vehicle_params: vehicle.VehicleParameters | None = None,
    execution: S.Execution | None = None,
    progress: ProgressCallback | None = None,
) -> BackrestResult:
    """``study backrest``: the car run, then :func:`ridecomfort_mj.studies.control.backrest_sweep`.

    Parameters
    ----------
    road, duration, speed, seed
        The ride ("A".."H" or "bump"; s; m/s).
    angles_deg : sequence of float
        Backrest angles β [deg].
    observer, passenger, vehicle_params, execution, progress
        As :func:`actuator`.

    Returns
    -------
    BackrestResult
        What ``backrest.json`` holds (not written).

    Raises
    ------
    ParameterError
        A bad ride, angle, observer or passenger.
    """
    progress = check(progress)
    rd = _ride(road, duration, speed, seed, vehicle_params, progress)
    pp = passenger if passenger is not None else PassengerParameters()
    res = S.backrest_sweep(
        rd,
        angles_deg,
        observer=observer,
        progress=_shifted(progress, 1),
        params=pp,
        execution=execution or S.Execution(),
    )
    return _sweep_result(BackrestResult, res, rd, pp, "study backrest")


@dataclasses.dataclass(frozen=True)
class LimitsOptions(S.RideOptions):
    """``study limits``'s ride and force limits; :meth:`keywords` are those of
    :func:`limits` (no limit first, then these).

    Examples
    --------
    >>> LimitsOptions(limits_n="20,5").keywords()["limits_n"]
    [None, 20.0, 5.0]
    """

    limits_n: tuple[float, ...] = setting(
        (50.0, 20.0, 10.0, 5.0),
        flag="--limits-n",
        unit="N",
        doc="comma-separated force limits",
        parse=S.numbers(lo=0.0, lo_open=True, unit="N"),
    )

    def keywords(self) -> dict[str, Any]:
        """The keywords of :func:`limits`."""
        return {**self.ride(), "limits_n": [None, *self.limits_n]}


def limits(
    road: str = "A",
    duration: float = 10.0,
    *,
    limits_n: Sequence[float | None] = (None, 50.0, 20.0, 10.0, 5.0),
    speed: float = S.SPEED,
    seed: int = 0,
    observer: str = "spec",
    passenger: PassengerParameters | None = None,
    vehicle_params: vehicle.VehicleParameters | None = None,
    execution: S.Execution | None = None,
    progress: ProgressCallback | None = None,
) -> LimitsResult:
    """``study limits``: the car run, then :func:`ridecomfort_mj.studies.control.limits_study`.

    Parameters
    ----------
    road, duration, speed, seed
        The ride ("A".."H" or "bump"; s; m/s).
    limits_n : sequence of float or None
        Force limits [N] (None: no limit).
    observer, passenger, vehicle_params, execution, progress
        As :func:`actuator`.

    Returns
    -------
    LimitsResult
        What ``limits.json`` holds (not written).

    Raises
    ------
    ParameterError
        A bad ride, force limit, observer or passenger.
    """
    progress = check(progress)
    rd = _ride(road, duration, speed, seed, vehicle_params, progress)
    pp = passenger if passenger is not None else PassengerParameters()
    res = S.limits_study(
        rd,
        limits=limits_n,
        observer=observer,
        progress=_shifted(progress, 1),
        params=pp,
        execution=execution or S.Execution(),
    )
    return _sweep_result(LimitsResult, res, rd, pp, "study limits")


__all__ = [
    "ActuatorOptions",
    "ActuatorResult",
    "BackrestOptions",
    "BackrestResult",
    "ControlOptions",
    "ControlResult",
    "LimitsOptions",
    "LimitsResult",
    "actuator",
    "backrest",
    "comfort_weights_text",
    "contact_lines",
    "control",
    "control_text",
    "effort_text",
    "limits",
    "provenance",
    "report_text",
]
