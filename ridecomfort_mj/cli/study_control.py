"""``ridecomfort study control|actuator|backrest|limits``: the active-seat studies of Chapter 5.

* ``study control --road A|..|H|bump --duration 10 [--observer spec|seat-track-input]
  [--design arc|comfort] --out DIR`` → ``control.json`` (every standard's reading passive
  and active next to ARC, ARC at 5 s and by direction, forces and powers per actuator,
  the observer's convergence and return difference, bump survival, delay crossover ...),
  ``linearization.json`` (Fig. 40 check), ``frequency_response.json`` and Figs. 40-47 (+ 49).
* ``study actuator --out DIR`` → ``actuator.json``: ARC reduction vs actuator pure delay,
  first-order Padé delay and first-order-lag bandwidth, with the crossovers (Fig. 54).
* ``study backrest --angles 0,10,20,30 --out DIR`` → ``backrest.json``.
* ``study limits --out DIR`` → ``limits.json``: force limits and push-only bladders.
"""

from __future__ import annotations

import argparse
import dataclasses
import time
from pathlib import Path

import numpy as np

from ridecomfort_mj.cli import _common as _cli_common
from ridecomfort_mj.cli.control_options import add_design_arguments as _design_args
from ridecomfort_mj.cli.control_options import add_observer_argument as _observer_arg
from ridecomfort_mj.cli.control_options import add_study_arguments as _common
from ridecomfort_mj.cli.control_options import check_R as _check_R
from ridecomfort_mj.cli.control_options import check_study_arguments as _check
from ridecomfort_mj.cli.control_options import comfort_weights_arg
from ridecomfort_mj.cli.control_options import floats as _floats
from ridecomfort_mj.cli.control_options import meta as _meta
from ridecomfort_mj.cli.options import (
    add_effort_arguments,
    add_executor_options,
    add_passenger_argument,
    add_plots_argument,
    add_road_argument,
    effort_budget_from_args,
    executor_from_args,
    passenger_parameters_from_args,
)
from ridecomfort_mj.cli.param_options import add_param_options, copy_param_files, vehicle_from_args
from ridecomfort_mj.errors import ParameterError
from ridecomfort_mj.plotting.core import pyplot


def register_study(sub) -> None:
    F = argparse.ArgumentDefaultsHelpFormatter
    p = sub.add_parser(
        "control",
        formatter_class=F,
        help="passive vs active seat on a random road or the bump (Figs. 40-47, 49)",
        description="Car run over the road, then the passenger driven by the "
        "rear-right seat track, passive and with the observer-based "
        "LQR on the nonlinear model.",
    )
    add_road_argument(p, "A")
    _common(p)
    p.add_argument(
        "--mode",
        choices=("one-way", "scene"),
        default="one-way",
        help="one-way: car run, then the passenger driven by its seat motion (as "
        "the dissertation); scene: car + passenger in one model, two-way",
    )
    _design_args(p)
    p.add_argument(
        "--kind",
        choices=("discrete", "continuous"),
        default="discrete",
        help="design on the discrete (dlqr/dlqe) or continuous (lqr/lqe) linearization",
    )
    add_plots_argument(p)
    p.add_argument(
        "--no-crossover",
        action="store_true",
        help="skip the search for the delay at which active becomes worse than passive",
    )
    add_effort_arguments(p, duration_help="default: the study's --duration")
    p.add_argument(
        "--no-effort-budget",
        action="store_true",
        help="skip the design chosen from the effort budget (one-way mode only)",
    )
    add_param_options(p)
    add_passenger_argument(p)
    p.set_defaults(func=run_control)

    p = sub.add_parser(
        "actuator",
        formatter_class=F,
        help="ARC reduction vs actuator delay and bandwidth (Fig. 54)",
    )
    add_road_argument(p, "A")
    _common(p)
    p.add_argument("--delays-ms", default=None, help="comma-separated delays [ms] (default sweep)")
    p.add_argument(
        "--pade-delays-ms",
        default=None,
        help="comma-separated first-order Pade delays [ms] (default sweep, to 300 ms)",
    )
    p.add_argument("--bandwidths-hz", default=None, help="comma-separated break frequencies [Hz]")
    _observer_arg(p)
    add_passenger_argument(p)
    add_param_options(p)
    add_executor_options(p, what="sweep points")
    p.set_defaults(func=run_actuator)

    p = sub.add_parser(
        "backrest", formatter_class=F, help="passive and active ARC vs backrest angle (Section 5.9)"
    )
    p.add_argument("--angles", default="0,10,20,30", help="comma-separated backrest angles [deg]")
    add_road_argument(p, "A")
    _common(p)
    _observer_arg(p)
    add_passenger_argument(p)
    add_param_options(p)
    add_executor_options(p, what="sweep points")
    p.set_defaults(func=run_backrest)

    p = sub.add_parser(
        "limits", formatter_class=F, help="force limits and push-only bladders (Section 5.10)"
    )
    add_road_argument(p, "A")
    _common(p)
    p.add_argument("--limits-n", default="50,20,10,5", help="comma-separated force limits [N]")
    _observer_arg(p)
    add_passenger_argument(p)
    add_param_options(p)
    add_executor_options(p, what="sweep points")
    p.set_defaults(func=run_limits)


def _execution(args):
    """The :class:`~ridecomfort_mj.studies.control.Execution` of the executor options
    (:func:`~ridecomfort_mj.cli.options.executor_from_args`)."""
    from ridecomfort_mj.studies import control as S

    return S.Execution(
        out=args.out,
        **executor_from_args(args),
        progress=_cli_common.ProgressBar("sweep points"),
    )


def _ride(args, prog):
    from ridecomfort_mj.studies import control as S

    prog.stage(f"car run over {args.road}")
    vp = (
        None
        if getattr(args, "vehicle", None) is None
        else dataclasses.asdict(vehicle_from_args(args))
    )
    return S.ride(args.road, args.duration, speed=args.speed, seed=args.seed, vehicle_params=vp)


def run_control(args) -> int:
    from ridecomfort_mj import io
    from ridecomfort_mj.studies import control as S

    _check(args)
    _check_R(args.R)
    cw = comfort_weights_arg(args.comfort_weights, args.design)
    if args.design == "comfort" and args.kind != "discrete":
        raise ParameterError("--design comfort needs --kind discrete")
    from ridecomfort_mj import passenger as psg
    from ridecomfort_mj.studies import effort as E

    budget = effort_budget_from_args(args, duration=args.duration, speed=args.speed)
    if args.no_effort_budget or args.mode == "scene" or args.kind != "discrete":
        budget = None  # the budget's delay check is sampled: discrete, one-way designs only
    t0 = time.perf_counter()
    pp = passenger_parameters_from_args(args)
    if args.mode == "scene":
        return _run_control_scene(args, t0, cw, pp)
    prog = _cli_common.ProgressBar("study control", total=10)
    rd = _ride(args, prog)
    bprog = _cli_common.ProgressBar("R from the effort budget", unit="test")
    res = E.control_study(
        budget,
        budget_progress=bprog,
        road=args.road,
        duration=args.duration,
        speed=args.speed,
        seed=args.seed,
        kind=args.kind,
        the_ride=rd,
        passenger=pp,
        observer=args.observer,
        design=args.design,
        R=args.R,
        comfort_weights=cw,
        crossover_delay=not args.no_crossover,
        progress=lambda d, n, s: prog.stage(s) if s != "car run" else None,
    )
    bprog.close()
    runs = res.pop("runs")
    prog.stage("linear vs nonlinear check (Fig. 40)")
    pm = runs["passenger"]
    lvn = S.linear_vs_nonlinear(
        pm, rd.seat_track, runs["design"].subsystem if args.kind == "discrete" else None
    )
    prog.close()
    out = args.out
    files = copy_param_files(args, out, vehicle=vehicle_from_args(args), seat=pp.seat)
    command = (
        "study control " + f"--road {args.road} --observer {args.observer} --design {args.design}"
    )
    io.atomic_write_json(
        out / "control.json",
        {**res, **_meta(pp, command=command), "parameter_files": files, **psg.passenger_record(pm)},
    )
    if args.kind == "discrete":
        io.atomic_write_json(
            out / "frequency_response.json",
            {**S.frequency_responses(runs["design"]), **_meta(pp, command=command)},
        )
    io.atomic_write_json(
        out / "linearization.json",
        {
            "terms": {
                k: {kk: vv for kk, vv in v.items() if kk not in ("linear", "nonlinear")}
                for k, v in lvn["terms"].items()
            },
            "dropped_seat_track_coupling": runs["design"].subsystem.dropped_coupling,
            **_meta(pp, command="study control"),
        },
    )
    if not args.no_plots:
        for name, fig in control_figures(runs, res, lvn).items():
            io.save_figure(fig, out / f"{name}.png")
    print(report_text(res))
    for lab in ("hip", "lumbar", "thorax"):
        print(
            f"  {lab:7s} peak force {res['peak_force_n'][lab]:8.2f} N, rms "
            f"{res['rms_force_n'][lab]:7.2f} N, peak power {res['peak_power_w'][lab]:9.4f} W"
        )
    print("\n".join(contact_lines(res)))
    print(
        f"observer {res['observer']}{' (extension)' if res['observer_is_extension'] else ''}: "
        f"convergence {res['observer_convergence_s']:.2f} s (2 %), "
        f"{res['observer_convergence_10pct_s']:.2f} s (10 %); return difference min "
        f"{res['return_difference_min']:.3f} at {res['return_difference_min_at_hz']:.2f} Hz; "
        f"bump run {'survives' if res.get('bump_survives') else 'DIVERGES'}"
    )
    if "delay_crossover_s" in res:
        x, br = res["delay_crossover_s"], res["delay_crossover_bracket_s"]
        print(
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
        print(effort_text(res))
    if res.get("arc_reduction_full_state_pct") is not None:
        print(
            f"full-state LQR {res['arc_reduction_full_state_pct']:.1f} %; "
            f"{res['other_observer']} observer {_pct(res['arc_reduction_other_observer_pct'])}"
        )
    print(
        f"linearize {1e3 * res['linearize_time_s']:.0f} ms + design "
        f"{1e3 * res['design_time_s']:.0f} ms; "
        f"closed loop {res['real_time_factor_active']:.1f}x real time"
    )
    _html_report(
        out / "report.html",
        runs,
        res,
        args,
        "one-way: the car's seat motion drives the passenger (the dissertation's way)",
        pp,
    )
    print(
        f"wrote {out}/control.json, linearization.json, report.html and plots in "
        f"{time.perf_counter() - t0:.1f} s"
    )
    return 0


def _html_report(path: Path, runs: dict, res: dict, args, coupling: str, pp) -> None:
    """``report.html`` (ridecomfort_mj.report): verdict, spectra, transmissibility, apparent
    mass."""
    from ridecomfort_mj import report
    from ridecomfort_mj.studies import control as S

    car = runs["ride"].car
    records = []
    for label in ("passive", "active"):
        r = runs[label]
        ay = np.interp(r.t, car.t, car.seat_track_acc[S.SEAT][:, 1])
        chans = {
            "ax": -np.asarray(r.signals["acc_cushion_x"]),
            "ay": ay,
            "az": np.asarray(r.signals["acc_cushion_z"]),
        }
        active = label == "active"
        records.append(
            report.RideRecord(
                label,
                r.t,
                chans,
                r.signals,
                r.force if active else None,
                r.power if active else None,
            )
        )
    report.ride_report(
        path,
        title=f"ridecomfort_mj study control: passive vs active seat, road {res['road']}",
        records=records,
        q0=runs["passive"].q0,
        cushion_mass=pp.seat.cushion_mass,
        t_start=float(runs["passive"].t[0]),  # the whole run, as control.json's ARC
        static_mass=sum(v.mass for v in pp.segments.values()),
        facts=[
            f"road {res['road']}",
            f"{args.speed:g} m/s",
            f"{args.duration:g} s",
            f"seat {S.SEAT}",
            coupling,
            f"{args.kind} LQR ({args.design} cost) + Kalman observer ({args.observer})",
            "ratings and ARC over the whole run (as control.json)",
        ],
    )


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
    why, and both designs' numbers on the study's road."""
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


def _pct(v) -> str:
    return "diverged" if v is None else f"{v:.1f} %"


def report_text(res: dict) -> str:
    """The study's report: first the trade-off (ARC against every standard), then each
    standard's passive and active reading."""
    from ridecomfort_mj.control import COMFORT_READINGS

    ch = res["comfort_change_pct"]
    worse = [k for k in COMFORT_READINGS if ch[k] > 0]
    better = [k for k in COMFORT_READINGS if ch[k] <= 0]
    lines = [
        f"Trade-off: ARC {-res['arc_reduction_pct']:+.1f} % ({res['arc_passive']:.4g} -> "
        f"{res['arc_active']:.4g} s); "
        + (
            f"worse: {', '.join(f'{COMFORT_READINGS[k][1]} {ch[k]:+.1f} %' for k in worse)}"
            if worse
            else "no standard's reading rises"
        )
        + (
            f"; better: {', '.join(f'{COMFORT_READINGS[k][1]} {ch[k]:+.1f} %' for k in better)}"
            if better
            else ""
        ),
        f"{'reading':66s} {'passive':>10s} {'active':>10s} {'change':>8s}",
    ]
    for k, (unit, what) in COMFORT_READINGS.items():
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
    for F_cL under the literal reading (``lumbar_actuation="literal"``), zero included."""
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


def _run_control_scene(args, t0, cw, pp) -> int:
    from ridecomfort_mj import io
    from ridecomfort_mj.studies import control as S

    prog = _cli_common.ProgressBar("study control (scene)", total=3)
    vp = vehicle_from_args(args)
    res = S.scene_control_study(
        args.road,
        args.duration,
        speed=args.speed,
        seed=args.seed,
        kind=args.kind,
        observer=args.observer,
        design=args.design,
        R=args.R,
        comfort_weights=cw,
        progress=prog,
        passenger=pp,
        vehicle_params=vp,
    )
    prog.close()
    runs = res.pop("runs")
    out = args.out
    files = copy_param_files(args, out, vehicle=vp, seat=pp.seat)
    io.atomic_write_json(
        out / "control.json",
        {**res, **_meta(pp, command="study control --mode scene"), "parameter_files": files},
    )
    if not args.no_plots:
        for name, fig in control_figures(runs, res, None).items():
            io.save_figure(fig, out / f"{name}.png")
    print("[scene, two-way] " + report_text(res))
    for lab in ("hip", "lumbar", "thorax"):
        print(
            f"  {lab:7s} peak force {res['peak_force_n'][lab]:8.2f} N, rms "
            f"{res['rms_force_n'][lab]:7.2f} N, peak power {res['peak_power_w'][lab]:9.4f} W"
        )
    print("\n".join(contact_lines(res)))
    _html_report(
        out / "report.html",
        runs,
        res,
        args,
        "scene: car + seat + passenger in one model, two-way coupled",
        pp,
    )
    print(
        f"closed-loop scene {res['real_time_factor_active']:.1f}x real time; wrote "
        f"{out}/control.json, report.html and plots in {time.perf_counter() - t0:.1f} s"
    )
    return 0


def run_actuator(args) -> int:
    from ridecomfort_mj import io
    from ridecomfort_mj.studies import control as S

    _check(args)
    delays = (
        S.DEFAULT_DELAYS
        if args.delays_ms is None
        else [1e-3 * v for v in _floats(args.delays_ms, "--delays-ms")]
    )
    if any(d < 0 for d in delays):
        raise ParameterError("--delays-ms must be >= 0")
    pades = (
        S.DEFAULT_PADE_DELAYS
        if args.pade_delays_ms is None
        else [1e-3 * v for v in _floats(args.pade_delays_ms, "--pade-delays-ms")]
    )
    if any(d < 0 for d in pades):
        raise ParameterError("--pade-delays-ms must be >= 0")
    bws = (
        S.DEFAULT_BANDWIDTHS
        if args.bandwidths_hz is None
        else _floats(args.bandwidths_hz, "--bandwidths-hz")
    )
    if any(b <= 0 for b in bws):
        raise ParameterError("--bandwidths-hz must be > 0")
    prog = _cli_common.ProgressBar(
        "study actuator", total=1 + 2 * (len(delays) + len(pades) + len(bws))
    )
    rd = _ride(args, prog)
    pp = passenger_parameters_from_args(args)
    res = S.actuator_sweep(
        rd,
        delays=delays,
        pade_delays=pades,
        bandwidths=bws,
        progress=prog,
        observer=args.observer,
        params=pp,
        execution=_execution(args),
    )
    prog.close()
    rows = res["delay"] + res["pade"] + res["bandwidth"]
    for f in res.get("failed_runs", []):
        print(f"FAILED: {f}")
    io.atomic_write_json(args.out / "actuator.json", rows)
    io.atomic_write_json(
        args.out / "actuator_summary.json",
        {
            **res,
            "road": rd.road,
            "ride": rd.spec,
            **_meta(pp, command="study actuator"),
            "parameter_files": copy_param_files(args, args.out),
        },
    )
    io.save_figure(actuator_figure(res), args.out / "fig54_actuator.png")

    def ms(d, dv):
        if d:
            return f"{1e3 * d:.1f} ms (f = 1/T = {1 / d:.1f} Hz)"
        return (
            f"(the loop diverges at {1e3 * dv:.0f} ms)" if dv is not None else "none in the sweep"
        )

    for oi, c in res["crossovers"].items():
        b, bd = c["bandwidth_hz"], c["bandwidth_diverged_at_hz"]
        lag = (
            f"{b:.2f} Hz"
            if b is not None
            else (f"(diverges at {bd:.2f} Hz)" if bd else "none in the sweep")
        )
        print(
            f"observer fed the {oi} force: active worse than passive beyond a pure delay of "
            f"{ms(c['delay_s'], c['delay_diverged_at_s'])}, a Pade delay of "
            f"{ms(c['pade_delay_s'], c['pade_delay_diverged_at_s'])}, and below a lag break "
            f"frequency of {lag}"
        )
    print(f"wrote {args.out}/actuator.json, actuator_summary.json, fig54_actuator.png")
    return 0


def run_backrest(args) -> int:
    from ridecomfort_mj import io
    from ridecomfort_mj.studies import control as S

    _check(args)
    angles = _floats(args.angles, "--angles")
    if any(not (-10 <= a <= 45) for a in angles):
        raise ParameterError("--angles must lie in -10..45 deg")
    prog = _cli_common.ProgressBar("study backrest", total=1 + len(angles))
    rd = _ride(args, prog)
    pp = passenger_parameters_from_args(args)
    res = S.backrest_sweep(
        rd, angles, observer=args.observer, progress=prog, params=pp, execution=_execution(args)
    )
    prog.close()
    rows = _write_sweep(
        args.out / "backrest.json", res, rd, "study backrest", pp, copy_param_files(args, args.out)
    )
    io.save_figure(backrest_figure(rows), args.out / "backrest.png")
    for r in rows:
        print(
            f"beta {r['backrest_angle_deg']:5.1f} deg: ARC passive {r['arc_passive']:.4g} s, "
            + (
                f"active {r['arc_active']:.4g} s, reduction {r['arc_reduction_pct']:.1f} %"
                if not r.get("diverged")
                else "active closed loop DIVERGES"
            )
        )
    print(f"wrote {args.out}/backrest.json, backrest.png")
    return 0


def _write_sweep(path, res: dict, rd, command: str, params, files: dict) -> list[dict]:
    """Write a sweep's rows and failed runs (with provenance: the passenger `params` the
    sweep ran on, the ride with its vehicle, the parameter files); report failures; the rows."""
    from ridecomfort_mj import io

    io.atomic_write_json(
        path,
        {
            "rows": res["rows"],
            "road": rd.road,
            "ride": rd.spec,
            "failed_runs": res["failed_runs"],
            **_meta(params, command=command),
            "parameter_files": files,
        },
    )
    for f in res["failed_runs"]:
        print(f"FAILED: {f}")
    return res["rows"]


def run_limits(args) -> int:
    from ridecomfort_mj.studies import control as S

    _check(args)
    limits = [None, *_floats(args.limits_n, "--limits-n")]
    if any(v is not None and v <= 0 for v in limits):  # (limits[0] is None: no limit)
        raise ParameterError("--limits-n must be > 0")
    prog = _cli_common.ProgressBar("study limits", total=1 + 2 * len(limits))
    rd = _ride(args, prog)
    pp = passenger_parameters_from_args(args)
    res = S.limits_study(
        rd,
        limits=limits,
        observer=args.observer,
        progress=prog,
        params=pp,
        execution=_execution(args),
    )
    prog.close()
    rows = _write_sweep(
        args.out / "limits.json", res, rd, "study limits", pp, copy_param_files(args, args.out)
    )
    for r in rows:
        print(
            f"limit {r['force_limit_n']!s:>6s} N push-only {r['push_only']!s:5s}: "
            + (f"reduction {r['arc_reduction_pct']:.1f} %" if not r.get("diverged") else "DIVERGES")
        )
    print(f"wrote {args.out}/limits.json")
    return 0


# ---------------------------------------------------------------------------------------
# figures (matplotlib, Agg; saved by the commands through io.save_figure)
# ---------------------------------------------------------------------------------------


LABELS = ("hip", "lumbar", "thorax")
# passive solid, thicker and underneath; active dashed on top: where the two coincide the
# passive curve still shows on both sides of the dashes
PASSIVE = dict(color="0.45", lw=2.2, ls="-", zorder=2, label="passive")
ACTIVE = dict(color="tab:blue", lw=1.2, ls="--", zorder=3, label="active")


def control_figures(runs: dict, res: dict, lvn: dict | None) -> dict:
    """Figs. 40-47 and 49 of the control study, by file name."""
    from ridecomfort_mj.control import ARC_TERMS
    from ridecomfort_mj.metrics import arc as A

    plt = pyplot()
    pas, act, obs, rd = runs["passive"], runs["active"], runs.get("observer"), runs["ride"]
    figs = {}
    t = pas.t
    if lvn is not None:
        figs["fig40_linear_vs_nonlinear"] = _fig40(plt, lvn)
    if obs is not None:
        figs["fig41_observer"] = _fig41(plt, obs)
    _rest_figures(plt, figs, pas, act, rd, res, t, ARC_TERMS, A)
    return figs


def _fig40(plt, lvn):
    fig, axes = plt.subplots(1, 2, figsize=(11, 3.5))
    for ax, term in zip(axes, ("L4L5_shear", "L5S1_rotary")):
        c = lvn["terms"][term]
        ax.plot(lvn["t"], c["nonlinear"], color="0.3", lw=1.5, label="nonlinear MuJoCo")
        ax.plot(lvn["t"], c["linear"], "--", color="tab:red", lw=1, label="linear (discrete)")
        ax.set(
            title=f"{term} deviation (rel. r.m.s. diff {100 * c['relative']:.2f} %)",
            xlabel="t [s]",
            ylabel="[m]" if "rotary" not in term else "[rad]",
        )
        ax.legend(fontsize=8)
    return fig


def _fig41(plt, obs):
    from ridecomfort_mj.control import ARC_TERMS

    fig, axes = plt.subplots(2, 2, figsize=(11, 6), sharex=True)
    for ax, i in zip(axes.flat, range(4)):
        ax.plot(obs["t"], obs["true"][:, i], color="0.3", lw=1.5, label="linear model")
        ax.plot(obs["t"], obs["estimate"][:, i], "--", color="tab:orange", lw=1.2, label="observer")
        ax.set(title=ARC_TERMS[i], xlabel="t [s]")
        ax.axvline(obs["convergence_s"], color="k", lw=0.6, ls=":")
    axes[0, 0].legend(fontsize=8)
    fig.suptitle(
        f"Fig. 41: observer from a zero estimate; converged (2 %) after "
        f"{obs['convergence_s']:.2f} s"
    )
    return fig


def _rest_figures(plt, figs, pas, act, rd, res, t, ARC_TERMS, A):
    fig, ax = plt.subplots(figsize=(7, 4))
    for run, sty in ((pas, PASSIVE), (act, ACTIVE)):
        te, arc = run.arc_running()
        ax.plot(te, arc, **sty)
    ax.set(
        xlabel="t [s]",
        ylabel="ARC [s]",
        title=f"Fig. 42: ARC, reduction {res['arc_reduction_pct']:.1f} %",
    )
    ax.legend()
    figs["fig42_arc"] = fig

    def running(run, term):
        q = A.normalized_deflections(run.signals, run.q0, [term])[term]
        return np.cumsum(A.EQ84_WEIGHTS[term] * q**2) * (t[1] - t[0])

    fig, axes = plt.subplots(2, 3, figsize=(13, 6), sharex=True)
    for ax, term in zip(axes.flat, ARC_TERMS):
        ax.plot(t, running(pas, term), **PASSIVE)
        ax.plot(t, running(act, term), **ACTIVE)
        ax.set(title=f"w E* {term}", xlabel="t [s]")
    axes[0, 0].legend(fontsize=8)
    fig.suptitle("Fig. 43: weighted non-dimensional energies of the six ARC terms [s]")
    figs["fig43_arc_terms"] = fig

    fig, axes = plt.subplots(1, 3, figsize=(13, 3.5))
    for ax, d in zip(axes, ("axial", "shear", "rotary")):
        for run, sty in ((pas, PASSIVE), (act, ACTIVE)):
            ax.plot(t, sum(running(run, f"{j}_{d}") for j in ("L5S1", "L4L5")), **sty)
        ax.set(title=f"{d}", xlabel="t [s]", ylabel="[s]")
    axes[0].legend(fontsize=8)
    fig.suptitle("Fig. 44: per-direction sums of the weighted energies")
    figs["fig44_directions"] = fig

    def deflections(terms, title):
        fig, axes = plt.subplots(2, 3, figsize=(13, 6), sharex=True)
        for ax, term in zip(axes.flat, terms):
            for run, sty in ((pas, PASSIVE), (act, ACTIVE)):
                ax.plot(t, run.signals[term], **sty)
            ax.axhline(pas.q0[term], color="k", lw=0.5, ls=":")
            ax.set(title=term, xlabel="t [s]", ylabel="[rad]" if "rotary" in term else "[m]")
        axes[0, 0].legend(fontsize=8)
        fig.suptitle(title)
        return fig

    figs["fig45_arc_deflections"] = deflections(ARC_TERMS, "Fig. 45: ARC deflections")
    figs["fig46_non_arc_deflections"] = deflections(
        [f"{j}_{d}" for j in ("Neck", "L1L2") for d in ("axial", "shear", "rotary")],
        "Fig. 46: non-ARC deflections (neck, L1L2)",
    )

    fig, axes = plt.subplots(2, 1, figsize=(10, 6), sharex=True)
    for i, lab in enumerate(LABELS):
        axes[0].plot(t, act.power[:, i], lw=0.9, label=lab)
        axes[1].plot(t, act.force[:, i], lw=0.9, label=lab)
    axes[0].plot(t, act.power.sum(axis=1), color="k", lw=0.7, label="total")
    axes[0].set(
        ylabel="power [W]", title="Fig. 47: actuator power (force x relative velocity) and force"
    )
    axes[1].set(ylabel="force [N]", xlabel="t [s]")
    axes[0].legend(fontsize=8, ncol=4)
    figs["fig47_power_force"] = fig

    car = rd.car
    fig, axes = plt.subplots(2, 1, figsize=(10, 6), sharex=True)
    axes[0].plot(car.t, car.cg_heave_acc, lw=0.9)
    axes[0].set(ylabel="CG heave acc. [m/s^2]", title=f"Fig. 49: {rd.road}")
    for i, c in enumerate(car.corners):
        axes[1].plot(car.t, car.tyre_normal_force[:, i], lw=0.9, label=c)
    axes[1].set(ylabel="tyre normal force [N]", xlabel="t [s]")
    axes[1].legend(fontsize=8, ncol=4)
    figs["fig49_car"] = fig


def _nan(v):
    return float("nan") if v is None else v


def actuator_figure(res: dict):
    """Fig. 54: ARC reduction vs delay and vs break frequency (diverged points: gaps)."""
    plt = pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    for oi, color in zip(res["crossovers"], ("tab:blue", "tab:orange")):
        pd = [r for r in res.get("pade", []) if r["observer_input"] == oi]
        if pd:
            axes[0].plot(
                [1e3 * r["pade_delay_s"] for r in pd],
                [_nan(r["arc_reduction_pct"]) for r in pd],
                "s--",
                color=color,
                alpha=0.7,
                label=f"Pade, {oi} force",
            )
        d = [r for r in res["delay"] if r["observer_input"] == oi]
        b = [r for r in res["bandwidth"] if r["observer_input"] == oi]
        lab = f"observer fed the {oi} force"
        axes[0].plot(
            [1e3 * r["delay_s"] for r in d],
            [_nan(r["arc_reduction_pct"]) for r in d],
            "o-",
            color=color,
            label=lab,
        )
        axes[1].semilogx(
            [r["bandwidth_hz"] for r in b],
            [_nan(r["arc_reduction_pct"]) for r in b],
            "o-",
            color=color,
            label=lab,
        )
        c = res["crossovers"][oi]
        if c["delay_s"] is not None:
            axes[0].axvline(1e3 * c["delay_s"], color=color, ls=":")
        if c["bandwidth_hz"] is not None:
            axes[1].axvline(c["bandwidth_hz"], color=color, ls=":")
    axes[0].set(
        xlabel="actuator delay T [ms] (f = 1/T)",
        ylabel="ARC reduction [%]",
        title="pure delay (o) and first-order Pade (s)",
    )
    axes[1].set(xlabel="lag corner frequency 1/(2π τ) [Hz]", title="first-order lag")
    axes[0].legend(fontsize=8)
    for ax in axes:
        ax.axhline(0, color="k", lw=0.7)
        ax.grid(alpha=0.3)
    fig.suptitle("Fig. 54: actuator agility (below 0: active worse than passive)")
    return fig


def backrest_figure(rows: list):
    plt = pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    a = [r["backrest_angle_deg"] for r in rows]
    axes[0].plot(a, [r["arc_passive"] for r in rows], marker="o", ms=7, **PASSIVE)
    axes[0].plot(a, [_nan(r["arc_active"]) for r in rows], marker="o", ms=4, **ACTIVE)
    axes[0].set(xlabel="backrest angle [deg]", ylabel="ARC [s]")
    axes[0].legend()
    axes[1].plot(a, [_nan(r["arc_reduction_pct"]) for r in rows], "o-")
    axes[1].set(xlabel="backrest angle [deg]", ylabel="ARC reduction [%]")
    fig.suptitle("Section 5.9: backrest angle (new equilibrium and design per angle)")
    return fig
