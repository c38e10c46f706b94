"""What every command shares: the command line being run, ``--force`` and the result folder.

An option's range and choices are checked by its setting (:mod:`ridecomfort_mj.settings`)
before any computing; :func:`out_folder` stages ``--out`` as one unit
(:func:`ridecomfort_mj.io.resultdir.result_folder`).
"""

from __future__ import annotations

import sys

from ridecomfort_mj.errors import ParameterError
from ridecomfort_mj.io import resultdir
from ridecomfort_mj.output import ProgressBar  # noqa: F401  (the commands' bar)

#: The command line being run (set by ``cli.main.main``; sys.argv when called otherwise).
COMMAND_LINE: list[str] = []


def command_line() -> list[str]:
    """The producing command, for manifests: ``["ridecomfort", "simulate", ...]``."""
    return list(COMMAND_LINE) if COMMAND_LINE else ["ridecomfort", *sys.argv[1:]]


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
