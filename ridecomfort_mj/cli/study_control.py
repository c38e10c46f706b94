"""``ridecomfort study control|actuator|backrest|limits``: the active-seat studies of Chapter 5.

Each command parses, makes one call of :mod:`ridecomfort_mj.studies.control_results`
(``control``, ``actuator``, ``backrest``, ``limits``) and hands the typed result to
:func:`ridecomfort_mj.output.write` (``control.json`` and Figs. 40-47, 49;
``actuator_summary.json`` and Fig. 54; ``backrest.json``; ``limits.json``).
"""

from __future__ import annotations

import dataclasses

from ridecomfort_mj.cli import _common as _cli_common
from ridecomfort_mj.cli import control_options as co
from ridecomfort_mj.cli.options import (
    add_effort_arguments,
    add_executor_options,
    add_param_options,
    add_passenger_argument,
    add_plots_argument,
    add_road_argument,
    copy_param_files,
    effort_budget_from_args,
    vehicle_from_args,
)
from ridecomfort_mj.errors import ParameterError


def register_study(sub) -> None:
    p = sub.add_parser(
        "control",
        help="passive vs active seat on a random road or the bump (Figs. 40-47, 49)",
        description="Car run over the road, then the passenger driven by the "
        "rear-right seat track, passive and with the observer-based "
        "LQR on the nonlinear model.",
    )
    add_road_argument(p, "A")
    co.add_study_arguments(p)
    p.add_argument(
        "--mode",
        choices=("one-way", "scene"),
        default="one-way",
        help="one-way: car run, then the passenger driven by its seat motion (as "
        "the dissertation); scene: car + passenger in one model, two-way",
    )
    co.add_design_arguments(p)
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

    for name, (what, options) in _SWEEPS.items():
        p = sub.add_parser(name, help=what)
        add_road_argument(p, "A")
        co.add_study_arguments(p)
        for flag, default, text in options:
            p.add_argument(flag, default=default, help=text)
        co.add_observer_argument(p)
        add_passenger_argument(p)
        add_param_options(p)
        add_executor_options(p, what="sweep points")
        p.set_defaults(
            func={"actuator": run_actuator, "backrest": run_backrest}.get(name, run_limits)
        )


#: The sweeps: help and their own options (flag, default, help).
_SWEEPS: dict[str, tuple[str, list[tuple[str, str | None, str]]]] = {
    "actuator": (
        "ARC reduction vs actuator delay and bandwidth (Fig. 54)",
        [
            ("--delays-ms", None, "comma-separated delays [ms] (default sweep)"),
            (
                "--pade-delays-ms",
                None,
                "comma-separated first-order Pade delays [ms] (default sweep, to 300 ms)",
            ),
            ("--bandwidths-hz", None, "comma-separated break frequencies [Hz]"),
        ],
    ),
    "backrest": (
        "passive and active ARC vs backrest angle (Section 5.9)",
        [("--angles", "0,10,20,30", "comma-separated backrest angles [deg]")],
    ),
    "limits": (
        "force limits and push-only bladders (Section 5.10)",
        [("--limits-n", "50,20,10,5", "comma-separated force limits [N]")],
    ),
}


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

    co.check_study_arguments(args)
    co.check_R(args.R)
    cw = co.comfort_weights_arg(args.comfort_weights, args.design)
    if args.design == "comfort" and args.kind != "discrete":
        raise ParameterError("--design comfort needs --kind discrete")
    budget = None
    if not args.no_effort_budget and args.mode == "one-way":
        budget = effort_budget_from_args(args, duration=args.duration, speed=args.speed)
    kw = co.ride_arguments(args)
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
        progress=_cli_common.ProgressBar(f"study control ({args.mode})", unit="stage"),
        budget_progress=bprog,
    )
    bprog.close()
    return _write(args, result, vehicle=vehicle_from_args(args), seat=kw["passenger"].seat)


def _sweep(args, name: str, **kw) -> int:
    """Run sweep `name` of :mod:`ridecomfort_mj.studies.control_results` and write it."""
    from ridecomfort_mj.studies import control_results as C

    co.check_study_arguments(args)
    result = getattr(C, name)(
        **co.ride_arguments(args),
        **kw,
        execution=co.execution(args),
        progress=_cli_common.ProgressBar(f"study {name}", unit="stage"),
    )
    return _write(args, result)


def run_actuator(args) -> int:
    return _sweep(
        args,
        "actuator",
        delays=co.number_list(args.delays_ms, "--delays-ms", 1e-3),
        pade_delays=co.number_list(args.pade_delays_ms, "--pade-delays-ms", 1e-3),
        bandwidths=co.number_list(args.bandwidths_hz, "--bandwidths-hz", positive=True),
    )


def run_backrest(args) -> int:
    angles = co.floats(args.angles, "--angles")
    if any(not (-10 <= a <= 45) for a in angles):
        raise ParameterError("--angles must lie in -10..45 deg")
    return _sweep(args, "backrest", angles_deg=angles)


def run_limits(args) -> int:
    limits = [None, *co.number_list(args.limits_n, "--limits-n", positive=True)]  # None: no limit
    return _sweep(args, "limits", limits_n=limits)
