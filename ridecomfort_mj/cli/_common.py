"""What every command shares: the command line being run, option checks, the result folder.

Checks run before any computing, so a bad option costs nothing: :func:`number` checks that
a numeric option is finite and inside its range and names the option, its value and
what is allowed; :func:`out_folder` stages ``--out`` as one unit
(:func:`ridecomfort_mj.io.resultdir.result_folder`).
"""

from __future__ import annotations

import math
import sys

from ridecomfort_mj.errors import ParameterError
from ridecomfort_mj.io import resultdir
from ridecomfort_mj.output import ProgressBar  # noqa: F401  (the commands' bar)

#: The command line being run (set by ``cli.main.main``; sys.argv when called otherwise).
COMMAND_LINE: list[str] = []


def command_line() -> list[str]:
    """The producing command, for manifests: ``["ridecomfort", "simulate", ...]``."""
    return list(COMMAND_LINE) if COMMAND_LINE else ["ridecomfort", *sys.argv[1:]]


def number(
    name: str,
    value,
    *,
    lo: float | None = None,
    hi: float | None = None,
    lo_open: bool = False,
    unit: str = "",
    allow_none: bool = False,
):
    """Check that option ``--name`` is finite and within [lo, hi] (``lo_open``: > lo).

    Raises
    ------
    ParameterError
        ``--f-max must be a finite number > 0 Hz, got nan``.
    """
    if value is None and allow_none:
        return value
    opt = "--" + name.replace("_", "-")
    u = f" {unit}" if unit else ""
    rng = []
    if lo is not None:
        rng.append(f"{'>' if lo_open else '>='} {lo:g}{u}")
    if hi is not None:
        rng.append(f"<= {hi:g}{u}")
    allowed = f"a finite number {' and '.join(rng)}" if rng else "a finite number"
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ParameterError(f"{opt} must be {allowed}, got {value!r}") from None
    if (
        not math.isfinite(v)
        or (lo is not None and (v <= lo if lo_open else v < lo))
        or (hi is not None and v > hi)
    ):
        raise ParameterError(f"{opt} must be {allowed}, got {value!r}")
    return value


def needs_action(command: str, actions, what: str):
    """The ``func`` of a command that needs a sub-command (`actions`: its subparsers):
    raises a one-line ParameterError (exit 2) naming the ones there are."""

    def fail(args):
        raise ParameterError(
            f"{command} needs {what}: one of {', '.join(sorted(actions.choices))} "
            f"(see {command} --help)"
        )

    return fail


def add_force(p) -> None:
    """The ``--force`` option of commands that write an ``--out`` folder."""
    p.add_argument(
        "--force",
        action="store_true",
        help="replace a non-empty --out folder that is not a ridecomfort result",
    )


def writable_out(out) -> None:
    """``--out`` of a resumable study folder: a folder that can be written (ParameterError)."""
    resultdir.check_writable(out)


def out_folder(args, legacy=()):
    """``with out_folder(args) as stage:`` write the result into `stage`; swapped in whole.
    `legacy`: the files that mark this command's output from before manifests."""
    return resultdir.result_folder(
        args.out, command=command_line(), force=getattr(args, "force", False), legacy=legacy
    )


def add_rating_arguments(parser) -> None:
    """The options of how a record is rated, shared by ``metrics`` and ``evaluate``:
    --exposure-hours, --method, --f-max (checked by :func:`check_rating_arguments`)."""
    parser.add_argument(
        "--exposure-hours",
        type=float,
        default=8.0,
        help="daily exposure [h] for the ISO 2631-1 health guidance zone, A(8) "
        "(Directive 2002/44/EC) and the ISO 2631-5 daily dose (default 8)",
    )
    parser.add_argument(
        "--method",
        choices=("fft", "iir"),
        default="fft",
        help="weighting implementation (default fft: exact to Nyquist)",
    )
    parser.add_argument(
        "--f-max",
        type=float,
        default=None,
        metavar="HZ",
        help="highest frequency to evaluate, for records sampled below 160 Hz",
    )


def check_rating_arguments(args) -> None:
    """A one-line :class:`ParameterError` for a non-positive --exposure-hours or --f-max."""
    if not (args.exposure_hours > 0 and math.isfinite(args.exposure_hours)):
        raise ParameterError(f"--exposure-hours must be positive, got {args.exposure_hours}")
    number("f_max", args.f_max, lo=0.0, lo_open=True, unit="Hz", allow_none=True)


def add_spinal_history_arguments(parser) -> None:
    """The ISO 2631-5:2018 Annex C exposure history: --start-age, --exposure-years,
    --days-per-year, --sex (defaults: the Annex C worked example)."""
    from ridecomfort_mj.metrics import iso2631_5 as s5

    g = parser.add_argument_group("ISO 2631-5 exposure history (Annex C)")
    g.add_argument(
        "--start-age",
        type=float,
        default=s5.DEFAULT_START_AGE,
        metavar="YEARS",
        help=f"age at which the exposure started (default {s5.DEFAULT_START_AGE:g})",
    )
    g.add_argument(
        "--exposure-years",
        type=int,
        default=s5.DEFAULT_YEARS,
        metavar="N",
        help=f"years of exposure (default {s5.DEFAULT_YEARS})",
    )
    g.add_argument(
        "--days-per-year",
        type=float,
        default=s5.DEFAULT_DAYS_PER_YEAR,
        metavar="N",
        help=f"exposure days a year (default {s5.DEFAULT_DAYS_PER_YEAR:g})",
    )
    g.add_argument(
        "--sex",
        choices=s5.SEXES,
        default="male",
        help="Annex C's 82 kg male or 64 kg female spine (default male)",
    )


def spinal_history(args) -> dict:
    """The keyword arguments of :func:`ridecomfort_mj.metrics.iso2631_5.assess`, checked."""
    from ridecomfort_mj.metrics import iso2631_5 as s5

    history = {
        "start_age": args.start_age,
        "years": args.exposure_years,
        "days_per_year": args.days_per_year,
        "sex": args.sex,
    }
    s5.risk_factor(1.0, **history)  # a bad history fails here, before any work
    return history
