"""``ridecomfort study control|actuator|backrest|limits``: the active-seat studies of Chapter 5.

Each command's options are the settings of its configuration in
:mod:`ridecomfort_mj.studies.control_results` (``ControlOptions``, ``ActuatorOptions``,
``BackrestOptions``, ``LimitsOptions``); it makes one call of the study (``control``,
``actuator``, ``backrest``, ``limits``) and hands the typed result to
:func:`ridecomfort_mj.output.write` (``control.json`` and Figs. 40-47, 49;
``actuator_summary.json`` and Fig. 54; ``backrest.json``; ``limits.json``).
"""

from __future__ import annotations

import dataclasses
from contextlib import nullcontext
from pathlib import Path

from ridecomfort_mj import output
from ridecomfort_mj.cli import _common
from ridecomfort_mj.cli import options as opt
from ridecomfort_mj.io import resultdir
from ridecomfort_mj.studies import control_results as C
from ridecomfort_mj.studies.control import Execution

#: What marks a ``study control`` folder written before it was staged (replaced without
#: --force).
LEGACY = ("control.json",)

#: The sweeps: their options and help.
SWEEPS = {
    "actuator": (C.ActuatorOptions, "ARC reduction vs actuator delay and bandwidth (Fig. 54)"),
    "backrest": (C.BackrestOptions, "passive and active ARC vs backrest angle (Section 5.9)"),
    "limits": (C.LimitsOptions, "force limits and push-only bladders (Section 5.10)"),
}


def register_study(sub) -> None:
    p = sub.add_parser(
        "control",
        help="passive vs active seat on a random road or the bump (Figs. 40-47, 49)",
        description="Car run over the road, then the passenger driven by the rear-right seat "
        "track, passive and with the observer-based LQR on the nonlinear model.",
    )
    opt.add_settings(p, C.ControlOptions)
    opt.add_plots_argument(p)
    opt.add_effort_arguments(p)
    _common.add_force(p)
    _add_common(p, run_control)
    runs = {"actuator": run_actuator, "backrest": run_backrest, "limits": run_limits}
    for name, (cls, what) in SWEEPS.items():
        p = sub.add_parser(name, help=what)
        opt.add_settings(p, cls)
        opt.add_executor_options(p)
        _add_common(p, runs[name])


def _add_common(p, func) -> None:
    """The parameter-file and passenger options, ``--out`` and the command's function."""
    opt.add_param_options(p)
    opt.add_passenger_argument(p)
    p.add_argument("--out", type=Path, required=True, metavar="DIR", help="output directory")
    p.set_defaults(func=func)


def _parameters(args) -> dict:
    """The passenger and the car (None without ``--vehicle``) of the options."""
    choice = opt.choice(args)
    vehicle = None if choice.vehicle is None else choice.vehicle_parameters()
    return {"passenger": choice.passenger_parameters(), "vehicle_params": vehicle}


def _write(args, result, staged: bool = False, **used) -> int:
    """Copy the parameter files and write `result` into --out and print its summary:
    `staged`, a staging folder swapped in whole (``study control``), else into --out
    itself (the sweeps: their resumable run files live there)."""
    plots = not getattr(args, "no_plots", False)
    with _common.out_folder(args, legacy=LEGACY) if staged else nullcontext(args.out) as out:
        result = dataclasses.replace(
            result, parameter_files=opt.copy_param_files(args, out, **used)
        )
        written = output.write(
            result, out, command=_common.command_line(), plots=plots, staged=False
        )
    print(f"wrote {args.out}/: {', '.join(written)}")
    return 0


def run_control(args) -> int:
    options = opt.from_args(C.ControlOptions, args)
    resultdir.check_out_dir(args.out, force=args.force, legacy=LEGACY)
    budget = None
    if options.uses_budget:
        budget = opt.effort_budget_from_args(args, duration=options.duration, speed=options.speed)
    params = _parameters(args)
    bprog = _common.ProgressBar("R from the effort budget", unit="test")
    result = C.control(
        **options.keywords(),
        **params,
        budget=budget,
        progress=_common.ProgressBar(f"study control ({options.mode})", unit="stage"),
        budget_progress=bprog,
    )
    bprog.close()
    vehicle = opt.vehicle_from_args(args)
    return _write(args, result, staged=True, vehicle=vehicle, seat=params["passenger"].seat)


def _sweep(args, name: str) -> int:
    """Run sweep `name` of :mod:`ridecomfort_mj.studies.control_results` and write it."""
    options = opt.from_args(SWEEPS[name][0], args)
    _common.writable_out(args.out)
    params = _parameters(args)
    execution = Execution(
        out=args.out, **opt.executor_from_args(args), progress=_common.ProgressBar("sweep points")
    )
    result = getattr(C, name)(
        **options.keywords(),
        **params,
        execution=execution,
        progress=_common.ProgressBar(f"study {name}", unit="stage"),
    )
    return _write(args, result)


def run_actuator(args) -> int:
    return _sweep(args, "actuator")


def run_backrest(args) -> int:
    return _sweep(args, "backrest")


def run_limits(args) -> int:
    return _sweep(args, "limits")
