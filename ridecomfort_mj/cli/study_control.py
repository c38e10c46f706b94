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

from ridecomfort_mj.cli import _common as _cli_common
from ridecomfort_mj.cli.control_options import add_design_arguments as _design_args
from ridecomfort_mj.cli.control_options import add_observer_argument as _observer_arg
from ridecomfort_mj.cli.control_options import add_study_arguments as _common
from ridecomfort_mj.cli.control_options import check_R as _check_R
from ridecomfort_mj.cli.control_options import check_study_arguments as _check
from ridecomfort_mj.cli.control_options import comfort_weights_arg
from ridecomfort_mj.cli.control_options import floats as _floats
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


def _ride_args(args) -> dict:
    """The ride and passenger of a study's arguments (keywords of the library calls)."""
    return dict(
        road=args.road,
        duration=args.duration,
        speed=args.speed,
        seed=args.seed,
        observer=args.observer,
        passenger=passenger_parameters_from_args(args),
        vehicle_params=None if getattr(args, "vehicle", None) is None else vehicle_from_args(args),
    )


def _write(args, result, **used) -> int:
    """Copy the parameter files into --out, then write `result` there (not staged: the
    sweeps' resumable run files live in --out) and print its summary."""
    from ridecomfort_mj import output

    files = copy_param_files(args, args.out, **used)
    result = dataclasses.replace(result, parameter_files=files)
    written = output.write(
        result,
        args.out,
        command=_cli_common.command_line(),
        plots=not getattr(args, "no_plots", False),
        staged=False,
    )
    print(f"wrote {args.out}/: {', '.join(written)}")
    return 0


def run_control(args) -> int:
    from ridecomfort_mj.studies import control_results as C

    _check(args)
    _check_R(args.R)
    cw = comfort_weights_arg(args.comfort_weights, args.design)
    if args.design == "comfort" and args.kind != "discrete":
        raise ParameterError("--design comfort needs --kind discrete")
    budget = None
    if not args.no_effort_budget and args.mode == "one-way":
        budget = effort_budget_from_args(args, duration=args.duration, speed=args.speed)
    kw = _ride_args(args)
    scene = args.mode == "scene"
    bprog = _cli_common.ProgressBar("R from the effort budget", unit="test")
    result = C.control(
        **kw,
        mode=args.mode,
        kind=args.kind,
        design=args.design,
        R=args.R,
        comfort_weights=cw,
        budget=budget,
        crossover_delay=not args.no_crossover,
        progress=_cli_common.ProgressBar("study control" + (" (scene)" if scene else "")),
        budget_progress=bprog,
    )
    bprog.close()
    return _write(args, result, vehicle=vehicle_from_args(args), seat=kw["passenger"].seat)


def _list(text: str | None, flag: str, scale: float = 1.0, positive: bool = False):
    """A comma-separated option times `scale` (None: the library's default); each >= 0
    (> 0 with `positive`)."""
    if text is None:
        return None
    vals = [scale * v for v in _floats(text, flag)]
    if any(not (v > 0 if positive else v >= 0) for v in vals):
        raise ParameterError(f"{flag} must be {'> 0' if positive else '>= 0'}")
    return vals


def run_actuator(args) -> int:
    from ridecomfort_mj.studies import control_results as C

    _check(args)
    delays = _list(args.delays_ms, "--delays-ms", 1e-3)
    pades = _list(args.pade_delays_ms, "--pade-delays-ms", 1e-3)
    bws = _list(args.bandwidths_hz, "--bandwidths-hz", positive=True)
    result = C.actuator(
        **_ride_args(args),
        delays=delays,
        pade_delays=pades,
        bandwidths=bws,
        execution=_execution(args),
        progress=_cli_common.ProgressBar("study actuator"),
    )
    return _write(args, result)


def run_backrest(args) -> int:
    from ridecomfort_mj.studies import control_results as C

    _check(args)
    angles = _floats(args.angles, "--angles")
    if any(not (-10 <= a <= 45) for a in angles):
        raise ParameterError("--angles must lie in -10..45 deg")
    result = C.backrest(
        **_ride_args(args),
        angles_deg=angles,
        execution=_execution(args),
        progress=_cli_common.ProgressBar("study backrest"),
    )
    return _write(args, result)


def run_limits(args) -> int:
    from ridecomfort_mj.studies import control_results as C

    _check(args)
    limits = [None, *_list(args.limits_n, "--limits-n", positive=True)]  # None: no limit
    result = C.limits(
        **_ride_args(args),
        limits_n=limits,
        execution=_execution(args),
        progress=_cli_common.ProgressBar("study limits"),
    )
    return _write(args, result)
