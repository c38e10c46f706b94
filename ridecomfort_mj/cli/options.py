"""The command line's options, built from the settings of the library's configurations.

:func:`add_settings` adds the options of a configuration's
:func:`~ridecomfort_mj.settings.setting` fields (flag, help, default, choices from the
declaration) and :func:`from_args` makes the checked configuration of the parsed options.
The groups every command shares are configurations of the library:
:class:`~ridecomfort_mj.parameter_files.ParameterChoice` (``--passenger PRESET|FILE``, the
seat adjustments, the step rule, ``--vehicle FILE``, ``--seat-params FILE``),
:class:`~ridecomfort_mj.studies.distributed.ExecutorOptions` (``--workers N | --scheduler
ADDR | --serial``, ``--dask``, ``--tls-*``, ``--dask-config``) and
:class:`~ridecomfort_mj.studies.effort.EffortOptions` (the effort budget).
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
from typing import Any

from ridecomfort_mj import settings as S
from ridecomfort_mj.cli import _common
from ridecomfort_mj.parameter_files import ParameterChoice, is_parameter_file  # noqa: F401

#: The passenger options of :class:`ParameterChoice` and its parameter-file options.
PASSENGER = ("passenger", "lumbar_preload", "lumbar_actuation", "step_rule")
FILES = ("vehicle", "seat_params")


def add_passenger_argument(parser) -> None:
    """``--passenger PRESET|FILE``, ``--lumbar-preload N``, ``--lumbar-actuation``,
    ``--step-rule`` (:class:`ParameterChoice`)."""
    add_settings(parser, ParameterChoice, only=PASSENGER)


def add_param_options(parser) -> None:
    """``--vehicle FILE`` and ``--seat-params FILE`` (:class:`ParameterChoice`; not
    ``--seat``: that names the seat *position* on simulate and sweep)."""
    add_settings(parser, ParameterChoice, only=FILES)


def choice(args) -> ParameterChoice:
    """The :class:`ParameterChoice` of the parsed options (those the command has)."""
    return from_args(ParameterChoice, args)


def passenger_parameters_from_args(args):
    """The passenger's parameters the options choose (``ParameterChoice.passenger_parameters``)."""
    return choice(args).passenger_parameters()


def passenger_spec_from_args(args):
    """The preset name, or the parameters of a passenger that is no preset."""
    return choice(args).passenger_spec()


def vehicle_from_args(args):
    return choice(args).vehicle_parameters()


def copy_param_files(args, out, **used) -> dict:
    return choice(args).copy_into(out, **used)


def study_parameter_specs(args):
    return choice(args).study_specs()


def add_executor_options(parser) -> None:
    """The options of :class:`~ridecomfort_mj.studies.distributed.ExecutorOptions`."""
    from ridecomfort_mj.studies.distributed import ExecutorOptions

    add_settings(parser, ExecutorOptions)


def executor_from_args(args) -> dict:
    """``{"backend", "workers", "scheduler"}`` of the executor options, checked."""
    from ridecomfort_mj.studies.distributed import ExecutorOptions

    return from_args(ExecutorOptions, args).resolve()


def add_effort_arguments(parser) -> None:
    """The options of :class:`~ridecomfort_mj.studies.effort.EffortOptions`."""
    from ridecomfort_mj.studies.effort import EffortOptions

    add_settings(parser, EffortOptions, title="effort budget (R chosen from it; docs/control.md)")


def effort_budget_from_args(args, *, duration: float, speed: float):
    """The :class:`~ridecomfort_mj.studies.effort.EffortBudget` of the effort options."""
    from ridecomfort_mj.studies.effort import EffortOptions

    return from_args(EffortOptions, args).budget(duration=duration, speed=speed)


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
        flag = True if self.const is None else self.const
        setattr(namespace, self.dest, flag if self.nargs == 0 else values)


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


def add_seed_argument(parser, help: str = "random-road seed (default 0)") -> None:
    """``--seed N`` (the random road's seed); hidden old spelling ``--road-seed``."""
    parser.add_argument("--seed", type=int, default=0, help=help)
    old_spelling(parser, "--road-seed", "--seed", "seed", type=int)


def add_plots_argument(parser, help: str = "skip the PNG plots") -> None:
    """``--no-plots``; hidden old spelling ``--no-plot``."""
    parser.add_argument("--no-plots", action="store_true", help=help)
    old_spelling(parser, "--no-plot", "--no-plots", "no_plots", nargs=0)


def add_executor_arguments(p) -> None:
    """The executor options and --seed / --retry-failed / --no-progress of a resumable study."""
    add_executor_options(p)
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


def add_settings(parser, cls, *, only=None, skip=(), defaults=None, title=None) -> None:
    """Add the options of configuration `cls`'s :func:`~ridecomfort_mj.settings.setting`
    fields to `parser` (`only`/`skip`: field names; `defaults`: this command's own
    defaults; `title`: an argument group). :func:`from_args` reads them back."""
    target = parser if title is None else parser.add_argument_group(title)
    groups: dict[str, Any] = {}
    for f, s in S.settings(cls):
        if (only is None or f.name in only) and f.name not in skip:
            default = (defaults or {}).get(f.name, S.default_of(f))
            into = target
            if s.exclusive:
                if s.exclusive not in groups:
                    groups[s.exclusive] = target.add_mutually_exclusive_group()
                into = groups[s.exclusive]
            add_field(into, f.name, s, default, old_into=parser)


def add_field(parser, name: str, s, default: Any = None, *, old_into=None) -> None:
    """Add the option of one :class:`~ridecomfort_mj.settings.Setting` `s` of field `name`."""
    flag = S.flag_of(name, s)
    if not flag:
        return
    kw: dict[str, Any] = {"help": s.help(default), "metavar": s.metavar}
    if isinstance(default, bool):
        kw = {"help": kw["help"], "action": "store_false" if default else "store_true"}
    elif s.append:
        kw.update(action="append", default=list(default or ()), choices=s.choices)
    else:
        kind = s.kind or (type(default) if isinstance(default, (int, float)) else str)
        if s.kind is None and default is None and (s.lo is not None or s.hi is not None):
            kind = float
        if s.parse is not None:
            kind = str  # parsed in from_args: argparse would swallow the parse's error
        kw.update(default=default, type=kind, nargs=s.nargs, choices=s.choices)
    if flag.startswith("-"):
        kw["dest"] = name
    parser.add_argument(flag, **{k: v for k, v in kw.items() if v is not None})
    if s.old:
        kind_kw = (
            {"nargs": 0, "const": not default}
            if isinstance(default, bool)
            else {"type": kw.get("type")}
        )
        old_spelling(old_into or parser, s.old, flag, name, **kind_kw)


def from_args(cls, args, **given):
    """The configuration `cls` of the parsed options (its setting fields found in `args`)
    and `given` (the fields the command sets), checked with the options' names."""
    values = {f.name: getattr(args, f.name) for f, _ in S.settings(cls) if hasattr(args, f.name)}
    for f, s in S.settings(cls):
        if s.parse is not None and isinstance(values.get(f.name), str):
            values[f.name] = s.parse(values[f.name], S.flag_of(f.name, s))
    for f in dataclasses.fields(cls):
        if f.name in values and isinstance(values[f.name], list):
            values[f.name] = tuple(values[f.name])
    return S.check(cls(**{**values, **given}), flags=True)
