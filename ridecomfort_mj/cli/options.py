"""Arguments shared by several commands: ``--passenger PRESET|FILE``,
``--neck-deflection interface|joint``, the parameter files ``--vehicle FILE`` /
``--seat-params FILE``, the effort budget, the road, seed and plots options and the executor
options (``--workers N | --scheduler ADDR | --serial``, ``--dask``,
``--tls-ca/--tls-cert/--tls-key``, ``--dask-config``) of every command that runs a batch.

``--passenger`` takes a preset name (``PASSENGER_PRESETS``) or a passenger parameter file
(TOML, template: ``ridecomfort params show passenger``). ``--seat-params FILE``, where a
command has it, then replaces the passenger's seat. :func:`copy_param_files` copies the
files used into the result folder (``OUT/parameters/vehicle.toml``, ``seat.toml``,
``passenger.toml``) and returns the record for the result's JSON.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import sys
from pathlib import Path
from typing import Any

from ridecomfort_mj.cli import _common
from ridecomfort_mj.errors import ParameterError
from ridecomfort_mj.io import params_dict
from ridecomfort_mj.parameter_files import (
    copy_parameter_files,
    load_passenger_file,
    load_seat_file,
    load_vehicle_file,
    parameter_record,
)
from ridecomfort_mj.passenger.model import DEFAULT_NECK_READING, NECK_READINGS
from ridecomfort_mj.passenger.parameters import (
    DEFAULT_PRESET,
    LEGACY_PRESET,
    LUMBAR_ACTUATIONS,
    PASSENGER_PRESETS,
    STEP_RULES,
    PassengerParameters,
    Seat,
    passenger_preset,
    preset_name,
)
from ridecomfort_mj.vehicle.parameters import VehicleParameters

#: Folder of a result where the parameter files used are copied.


def add_passenger_argument(parser) -> None:
    """Add ``--passenger PRESET|FILE`` (default the default preset), the seat
    adjustments ``--lumbar-preload N`` and ``--lumbar-actuation contact|literal`` and the
    step rule ``--step-rule limit|margin``, read by :func:`passenger_parameters_from_args`.

    An unknown name is a :class:`~ridecomfort_mj.errors.ParameterError` listing the valid
    ones (exit 2), raised by :func:`passenger_parameters_from_args`."""
    parser.add_argument(
        "--passenger",
        metavar="PRESET|FILE",
        default=DEFAULT_PRESET,
        help=f"passenger preset ({', '.join(PASSENGER_PRESETS)}; {LEGACY_PRESET} reproduces "
        f"results made before the presets existed; docs/passenger.md, 'Presets') or a "
        f"passenger parameter file (.toml; template: `ridecomfort params show passenger`)",
    )
    parser.add_argument(
        "--lumbar-preload",
        dest="lumbar_preload",
        type=float,
        default=None,
        metavar="N",
        help="move the lumbar support along the backrest normal after the passenger has "
        "settled until it pushes N newtons (a settled passenger; 0 = no target; "
        "docs/passenger.md, 'Backrest supports')",
    )
    parser.add_argument(
        "--lumbar-actuation",
        dest="lumbar_actuation",
        choices=LUMBAR_ACTUATIONS,
        default=None,
        help="F_cL through the lumbar pad (contact: nothing while the pad stands open) or on "
        "L3 along the backrest normal whatever the gap (literal: every output then states "
        "the share of time it pulls through air); default: the passenger's",
    )
    parser.add_argument(
        "--step-rule",
        dest="step_rule",
        choices=STEP_RULES,
        default=None,
        help="the RK4 step of the passenger, the scene and the controllers: limit = RK4's "
        "hard stability limit with every one-sided element engaged (1 ms for the initial "
        "stiffness set), margin = a 2x margin on it (0.5 ms; the earlier default); "
        "default: the passenger's (limit; docs/speed.md, 'Step rule (default)')",
    )


def add_neck_argument(parser) -> None:
    """Add ``--neck-deflection interface|joint`` (ARC's neck terms and the neck outputs)."""
    parser.add_argument(
        "--neck-deflection",
        choices=NECK_READINGS,
        default=DEFAULT_NECK_READING,
        help="reading of the neck's axial/shear deflection for ARC's Neck terms and the "
        "disc outputs: between the thorax's and the head's interface points (Tables 10-11, "
        "the spec's) or the chain's joint coordinates (docs/metrics.md, ARC)",
    )


def is_parameter_file(value) -> bool:
    """True if `value` names a file rather than a preset (a .toml name or an existing path)."""
    text = str(value)
    return text.lower().endswith(".toml") or Path(text).is_file()


def passenger_parameters_from_args(args) -> PassengerParameters:
    """The :class:`PassengerParameters` of ``args.passenger`` (preset or file), with the seat
    of ``args.seat_params`` when that option is given."""
    value = getattr(args, "passenger", None)
    if value is not None and is_parameter_file(value):
        if not Path(str(value)).is_file():
            raise ParameterError(
                f"--passenger {value}: no such file (a preset name or an "
                f"existing .toml passenger file is allowed)"
            )
        params = load_passenger_file(value)
    else:
        params = passenger_preset(value)
    seat_file = getattr(args, "seat_params", None)
    if seat_file is not None:
        params = dataclasses.replace(params, seat=load_seat_file(seat_file))
    seat: dict[str, Any] = {}
    preload = getattr(args, "lumbar_preload", None)
    if preload is not None:
        if not (math.isfinite(preload) and 0.0 <= preload <= 1000.0):
            raise ParameterError(f"--lumbar-preload {preload:g}: allowed 0..1000 N (0 = no target)")
        seat.update(backrest_lumbar_preload=float(preload), backrest_lumbar_position=0.0)
    actuation = getattr(args, "lumbar_actuation", None)
    if actuation is not None:
        seat["lumbar_actuation"] = actuation
    if seat:
        params = dataclasses.replace(params, seat=dataclasses.replace(params.seat, **seat))
    rule = getattr(args, "step_rule", None)
    if rule is not None:
        params = dataclasses.replace(params, step_rule=rule)
    return params


def add_effort_arguments(parser, *, duration_help: str) -> None:
    """Add the effort-budget options (:class:`ridecomfort_mj.studies.effort.EffortBudget`):
    ``--effort-budget-n``, ``--effort-budget-w``, ``--delay-ms``, ``--effort-duration``,
    ``--robustness-roads``."""
    from ridecomfort_mj.studies import effort as E

    g = parser.add_argument_group("effort budget (R chosen from it; docs/control.md)")
    g.add_argument(
        "--effort-budget-n",
        type=float,
        default=E.DEFAULT_PEAK_FORCE_N,
        metavar="N",
        help="peak force of the strongest actuator on the reference road [N] (assumed "
        "budget; 0 = no force budget)",
    )
    g.add_argument(
        "--effort-budget-w",
        type=float,
        default=None,
        metavar="W",
        help="mean absolute actuator power on the reference road [W] (default: none)",
    )
    g.add_argument(
        "--delay-ms",
        type=float,
        default=1e3 * E.ASSUMED_DELAY_S,
        metavar="MS",
        help="pure actuator delay the chosen design must be stable with [ms] (assumed)",
    )
    g.add_argument(
        "--effort-duration",
        type=float,
        default=None,
        metavar="S",
        help=f"duration of the reference road (ISO 8608 class B, seed 0) [s]; {duration_help}",
    )
    g.add_argument(
        "--robustness-roads",
        default=",".join(E.ROBUSTNESS_ROADS),
        metavar="ROADS",
        help="comma-separated roads (A..H, bump) the chosen design must survive, with and "
        "without the delay",
    )


def effort_budget_from_args(args, *, duration: float, speed: float):
    """The :class:`~ridecomfort_mj.studies.effort.EffortBudget` of the effort options
    (`duration` [s] when ``--effort-duration`` is not given; `speed` [m/s] the study's).
    A bad value is a one-line :class:`ParameterError` naming the option."""
    import math

    from ridecomfort_mj import road as road_mod
    from ridecomfort_mj.studies import effort as E

    f, w, d = args.effort_budget_n, args.effort_budget_w, args.delay_ms
    if not (math.isfinite(f) and f >= 0):
        raise ParameterError(f"--effort-budget-n must be >= 0 N (0: no force budget), got {f}")
    if w is not None and not (math.isfinite(w) and w > 0):
        raise ParameterError(f"--effort-budget-w must be > 0 W, got {w}")
    if f == 0 and w is None:
        raise ParameterError("--effort-budget-n 0 needs --effort-budget-w (a budget is needed)")
    if not (math.isfinite(d) and 0 <= d <= 500):
        raise ParameterError(f"--delay-ms must lie in 0..500 ms, got {d}")
    dur = duration if args.effort_duration is None else args.effort_duration
    if not (math.isfinite(dur) and dur > 0):
        raise ParameterError(f"--effort-duration must be > 0 s, got {dur}")
    roads = road_mod.road_names(args.robustness_roads, what="--robustness-roads")
    return E.EffortBudget(
        peak_force_n=f or None,
        mean_power_w=w,
        duration=float(dur),
        speed=speed,
        delay=1e-3 * d,
        robustness_roads=roads,
    )


def passenger_spec_from_args(args) -> str | PassengerParameters:
    """The preset name of the passenger the options select, or its parameters when it is
    no preset (a file, ``--seat-params``, ``--lumbar-preload``, ``--lumbar-actuation``,
    ``--step-rule margin``)."""
    params = passenger_parameters_from_args(args)
    name = preset_name(params)
    return params if name is None else name


def add_executor_options(parser, *, what: str = "runs") -> None:
    """The executor options of a command that runs a batch of `what` (runs, points):
    ``--workers N``, ``--scheduler ADDR`` or ``--serial`` (the last two exclusive),
    ``--dask``, and the TLS options ``--tls-ca/--tls-cert/--tls-key`` / ``--dask-config``
    of the Dask backends. :func:`executor_from_args` checks and reads them."""
    g = parser.add_mutually_exclusive_group()
    g.add_argument(
        "--scheduler",
        default=None,
        metavar="tcp://HOST:PORT",
        help=f"run the {what} on an existing Dask distributed scheduler",
    )
    g.add_argument("--serial", action="store_true", help=f"run the {what} in this process")
    parser.add_argument(
        "--workers",
        type=int,
        default=None,
        help=f"local worker processes for the {what} (default: all cores)",
    )
    parser.add_argument(
        "--dask",
        action="store_true",
        help="a local Dask cluster on loopback with --workers processes instead of a "
        "process pool (needs the dask extra: pip install ridecomfort_mj[dask])",
    )
    _common.add_tls_arguments(parser)


def executor_from_args(args) -> dict:
    """``{"backend", "workers", "scheduler"}`` of the options of :func:`add_executor_options`
    (backend "serial", "processes" or "dask"), with the TLS settings applied to the Dask
    config. A bad combination is a one-line :class:`ParameterError` naming the options:
    ``--workers`` < 1, ``--serial`` with ``--workers`` (other than 1) or ``--dask``,
    ``--scheduler`` with ``--workers`` (the scheduler's own workers run the batch), an
    incomplete ``--tls-*`` triple."""
    if args.workers is not None and args.workers < 1:
        raise ParameterError(f"--workers must be >= 1, got {args.workers}")
    if args.serial and (args.workers not in (None, 1) or args.dask):
        raise ParameterError(
            "--serial runs in this process; do not combine it with --workers or --dask"
        )
    if args.scheduler and args.workers is not None:
        raise ParameterError(
            "--workers starts local worker processes; with --scheduler the scheduler's own "
            "workers run the batch: give one of them"
        )
    _common.apply_tls(args)
    backend = "serial" if args.serial else "dask" if (args.scheduler or args.dask) else "processes"
    return {"backend": backend, "workers": args.workers, "scheduler": args.scheduler}


def add_param_options(p) -> None:
    """Add ``--vehicle FILE`` and ``--seat-params FILE`` to parser `p`.

    The seat's file option is ``--seat-params``, not ``--seat``: ``--seat`` already names
    the seat *position* (fl, fr, rl, rr) on simulate and sweep, and a run needs both."""
    p.add_argument(
        "--vehicle",
        type=Path,
        default=None,
        metavar="FILE",
        help="vehicle parameter file (TOML; template: `ridecomfort params show "
        "vehicle`); default Table 13",
    )
    p.add_argument(
        "--seat-params",
        dest="seat_params",
        type=Path,
        default=None,
        metavar="FILE",
        help="seat parameter file (TOML; template: `ridecomfort params show seat`); "
        "default Tables 5 and 9 with the lumbar support moved to push 40 N (docs/passenger.md)",
    )


def vehicle_from_args(args) -> VehicleParameters:
    """The vehicle parameters of ``--vehicle`` (Table 13 without it)."""
    path = getattr(args, "vehicle", None)
    return VehicleParameters() if path is None else load_vehicle_file(path)


def seat_from_args(args) -> Seat:
    """The seat parameters of ``--seat-params`` (Tables 5 and 9 without it)."""
    path = getattr(args, "seat_params", None)
    return Seat() if path is None else load_seat_file(path)


def copy_param_files(args, out: Path, **used) -> dict:
    """Copy the parameter files named on the command line into ``out/parameters/`` and
    return their record for the result JSON (:func:`ridecomfort_mj.parameter_files.
    parameter_record`; `used` maps a kind to the parameter object the run used)."""
    sources = parameter_sources(args)
    copy_parameter_files(sources, Path(out))
    return parameter_record(sources, used)


def parameter_sources(args) -> dict:
    """The parameter files of the options by kind (vehicle, seat, passenger; None: none,
    and a passenger preset name is no file)."""
    out = {}
    for kind, attr in (("vehicle", "vehicle"), ("seat", "seat_params"), ("passenger", "passenger")):
        path = getattr(args, attr, None)
        if kind == "passenger" and (path is None or not is_parameter_file(path)):
            path = None  # a preset name: recorded with the result, nothing to copy
        out[kind] = path
    return out


def study_parameter_specs(args) -> tuple[str | dict, dict | None]:
    """(passenger, vehicle) of a resumable study (``study weights|standards``): the preset
    name when the passenger options select a preset, else the fields of the
    PassengerParameters (a file, ``--seat-params``, ``--lumbar-preload`` ...); None or the
    fields of the ``--vehicle`` file. Both enter the study's parameters, so runs with other
    parameters are never mixed on resume."""
    spec = passenger_spec_from_args(args)
    passenger = spec if isinstance(spec, str) else params_dict(spec)
    vehicle = (
        None if getattr(args, "vehicle", None) is None else params_dict(vehicle_from_args(args))
    )
    return passenger, vehicle


class _OldSpelling(argparse.Action):
    """A hidden old spelling of an option: stores into the new option's dest and says on
    stderr once that the spelling moved (kept for one release)."""

    def __init__(self, option_strings, dest, new: str, **kw):
        self.new = new
        super().__init__(option_strings, dest, **kw)

    def __call__(self, parser, namespace, values, option_string=None):
        print(
            f"ridecomfort: {option_string} is now {self.new} (the old spelling goes in the "
            "next release)",
            file=sys.stderr,
        )
        setattr(namespace, self.dest, True if self.nargs == 0 else values)


def old_spelling(parser, old: str, new: str, dest: str, **kw) -> None:
    """`old` as a hidden alias of option `new` (same `dest`; not in ``--help``)."""
    parser.add_argument(
        old,
        dest=dest,
        action=_OldSpelling,
        new=new,
        default=argparse.SUPPRESS,
        help=argparse.SUPPRESS,
        **kw,
    )


def add_road_argument(
    parser, default: str = "A", *, many: bool = False, help: str = "", old: str | None = None
) -> None:
    """The road option of every command: ``--road NAME`` (one road) or ``--roads A,B,...``
    (several; `many`), a name of :data:`ridecomfort_mj.road.ROADS` (checked by
    :func:`ridecomfort_mj.road.road_name` / ``road_names``). `old`: the command's former
    spelling (``--road-class``; ``--road`` of a list), kept hidden for one release."""
    if many:
        parser.add_argument(
            "--roads", default=default, help=help or "comma-separated roads (A..H, bump)"
        )
        if old:
            old_spelling(parser, old, "--roads", "roads")
    else:
        parser.add_argument("--road", default=default, help=help or "ISO 8608 class A..H or 'bump'")
        if old:
            old_spelling(parser, old, "--road", "road")


def add_seed_argument(parser, help: str = "random-road seed (default 0)") -> None:
    """``--seed N`` (the random road's seed); hidden old spelling ``--road-seed``."""
    parser.add_argument("--seed", type=int, default=0, help=help)
    old_spelling(parser, "--road-seed", "--seed", "seed", type=int)


def add_plots_argument(parser, help: str = "skip the PNG plots") -> None:
    """``--no-plots``; hidden old spelling ``--no-plot``."""
    parser.add_argument("--no-plots", action="store_true", help=help)
    old_spelling(parser, "--no-plot", "--no-plots", "no_plots", nargs=0)


def add_executor_arguments(p) -> None:
    """The executor options (:func:`~ridecomfort_mj.cli.options.add_executor_options`) and
    --seed / --retry-failed / --no-progress of a resumable study."""
    add_executor_options(p, what="runs")
    p.add_argument(
        "--seed",
        type=int,
        default=0,
        help="study seed (>= 0); run i uses SeedSequence(seed, spawn_key=(i,))",
    )
    p.add_argument("--retry-failed", action="store_true", help="recompute runs stored as failed")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")


def executor_kwargs(args) -> dict:
    _common.writable_out(args.out)
    bar = None if args.no_progress else _common.ProgressBar(f"study {args.study}")
    return {**executor_from_args(args), "progress": bar, "retry_failed": args.retry_failed}
