"""The ``ridecomfort`` command line.

Each subcommand lives in its own module under :mod:`ridecomfort_mj.cli` and exposes
``register(subparsers)``, which adds its parser and sets ``func`` (called with the parsed
namespace, returning an exit code).

The command names and their one-line help are listed here (:data:`COMMANDS`), so
``ridecomfort --version`` and ``ridecomfort --help`` import no command module (and so no
numpy, MuJoCo, matplotlib or python-control); a command's module is imported when that
command is named. A mistyped choice (command or option value) says which valid one is
closest ("did you mean ...?").

Exit codes, each with one line on stderr and no traceback (``--debug`` prints it):

* 0 - done;
* 1 - a computation failed (a diverged run, a failed equilibrium, an internal error);
* 2 - bad input (options, files, ``--out``; :class:`ParameterError`), as argparse's own;
* 3 - no rendering backend (:class:`RenderUnavailable`: no off-screen GL or no ffmpeg);
* 130 - interrupted (Ctrl-C); nothing half-written is left in ``--out``;
* 143 - terminated (SIGTERM), handled as Ctrl-C: one line, the staging folder removed.
"""

from __future__ import annotations

import argparse
import importlib
import os
import re
import signal
import sys
import traceback
from pathlib import Path

from ridecomfort_mj import __version__
from ridecomfort_mj.errors import (
    ParameterError,
    RenderUnavailable,
    RideComfortError,
    Terminated,
    did_you_mean,
    sigterm_as_interrupt,
)

COMMANDS_DIR = Path(__file__).resolve().parent

#: Command -> its one-line help: the module ``ridecomfort_mj.cli.<command>`` registers the
#: command with this same text (``tests/test_cli.py`` checks that they agree).
COMMANDS: dict[str, str] = {
    "bench": "benchmark: run/bare ratios and real-time factors, interleaved",
    "demo": "the main demo: the ride scene passive vs active, metrics, plots, videos, report",
    "evaluate": "rate a measured record (CSV, .mat, TDMS, MDF) at every ISO 2631-1 location; "
    "optionally drive the passenger with it",
    "metrics": "comfort metrics (ISO 2631-1, BS 6841, VDI 2057) of a measured CSV record",
    "params": "parameter files: write a complete template",
    "render": "render saved runs off-screen to an mp4 (passenger side view or following car)",
    "simulate": "drive the full car over an ISO 8608 road, a bump or a measured profile",
    "study": "reproducible studies (control, actuator, backrest, ...)",
    "sweep": "sweep speed, road, seat, backrest angle and parameter fields: one table + "
    "carpet plot",
    "transmissibility": "passenger transmissibility, disc responses and heave impulse "
    "(Figs. 13-17)",
}

_INVALID_CHOICE = re.compile(r"invalid choice: '(?P<value>[^']*)' \(choose from (?P<choices>.*)\)")


class Formatter(argparse.ArgumentDefaultsHelpFormatter):
    """Every option's help ends with its default, unless it says it already or has none."""

    def _get_help_string(self, action):
        text = action.help or ""
        none = action.default is None or isinstance(action.default, bool)
        if "default" in text or none or action.default in ("", [], argparse.SUPPRESS):
            return text
        return super()._get_help_string(action)


class Parser(argparse.ArgumentParser):
    """argparse's parser whose invalid-choice errors name the closest valid choice and whose
    help shows every option's default (:class:`Formatter`)."""

    def __init__(self, *args, **kw):
        kw.setdefault("formatter_class", Formatter)
        super().__init__(*args, **kw)

    def error(self, message: str):
        m = _INVALID_CHOICE.search(message)
        if m:
            choices = re.findall(r"'([^']*)'", m.group("choices"))
            message += did_you_mean(m.group("value"), choices)
        super().error(message)


EXIT_FAILED, EXIT_BAD_INPUT, EXIT_NO_RENDERING, EXIT_INTERRUPTED = 1, 2, 3, 130
EXIT_TERMINATED = 128 + signal.SIGTERM  # 143, the shell's code for a SIGTERM

#: OS errors that mean the input named a wrong path (exit 2); other OS errors exit 1.
BAD_PATH_ERRORS = (
    FileNotFoundError,
    IsADirectoryError,
    NotADirectoryError,
    PermissionError,
    FileExistsError,
)


def build_parser(only: set[str] | frozenset[str] | None = None) -> argparse.ArgumentParser:
    """The ``ridecomfort`` argument parser.

    With `only` None, every command module registers its parser; otherwise only the
    commands in `only` do and the others are listed by name and help text (enough for
    ``--help``), so their modules are not imported.
    """
    parser = Parser(
        prog="ridecomfort",
        description=(
            "Vehicle ride-comfort simulator on MuJoCo: seated-passenger spine model, "
            "full car over ISO 8608 roads, comfort standards (ISO 2631-1, BS 6841, "
            "VDI 2057, absorbed power), the ARC index and an active seat."
        ),
        epilog="Exit codes: 0 done, 1 computation failed, 2 bad input, 3 no rendering "
        "backend, 130 interrupted, 143 terminated (SIGTERM).",
    )
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    parser.add_argument(
        "--debug",
        action="store_true",
        help="print the traceback of an error (also accepted after the command)",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name, text in COMMANDS.items():
        if only is None or name in only:
            importlib.import_module(f"ridecomfort_mj.cli.{name}").register(sub)
        else:
            sub.add_parser(name, help=text, add_help=False)
    return parser


def _command_named(argv: list[str]) -> str | None:
    """The command `argv` names: its first word that is not an option (None if none)."""
    return next((a for a in argv if not a.startswith("-")), None)


def _clear_bars() -> None:
    """Remove the progress bars a failed command left open (they are not the one line)."""
    tqdm = sys.modules.get("tqdm")
    for bar in list(getattr(getattr(tqdm, "tqdm", None), "_instances", ()) or ()):
        bar.leave = False
        bar.close()


def _fail(
    command: str | None,
    code: int,
    kind: str,
    exc: BaseException,
    debug: bool,
    text: str | None = None,
) -> int:
    """Print one line (``ridecomfort CMD: kind: text``) and, with --debug, the traceback first."""
    _clear_bars()
    if debug:
        traceback.print_exception(type(exc), exc, exc.__traceback__, file=sys.stderr)
    text = str(exc) if text is None else text
    text = " ".join(text.split()) if text.strip() else type(exc).__name__
    print(f"ridecomfort{' ' + command if command else ''}: {kind}: {text}", file=sys.stderr)
    return code


def main(argv: list[str] | None = None) -> int:
    """Run the command line with `argv` (default sys.argv); returns the exit code.

    MuJoCo's own warning text (printed by the C library, e.g. "Nan, Inf or huge value in
    QACC ...") is held back: a run it invalidates fails with one line naming it
    (``simcheck.check_warnings``); a command that still succeeds prints it once as a
    warning line at the end. ``--debug`` prints it as it comes.
    """
    argv = list(sys.argv[1:] if argv is None else argv)
    debug = "--debug" in argv
    argv = [a for a in argv if a != "--debug"]
    _COMMAND_LINE[:] = ["ridecomfort", *argv]
    return _dispatch(argv, debug)


#: The command line being run, handed to ``_common.COMMAND_LINE`` when a command runs
#: (``_common`` imports numpy: ``--version`` and ``--help`` do not need it).
_COMMAND_LINE: list[str] = []


def _run_command(args, debug: bool) -> int:
    """Call the parsed command, holding MuJoCo's warning text back (see :func:`main`)."""
    from ridecomfort_mj import simcheck
    from ridecomfort_mj.cli import _common

    _common.COMMAND_LINE[:] = _COMMAND_LINE
    with simcheck.held_warnings(echo=debug) as held, sigterm_as_interrupt():
        code = int(args.func(args) or 0)
    if code == 0:
        for msg in dict.fromkeys(" ".join(m.split()) for m in held):
            print(f"ridecomfort: warning: MuJoCo: {msg}", file=sys.stderr)
    return code


def _dispatch(argv: list[str], debug: bool) -> int:
    command = None
    try:
        name = _command_named(argv)
        if name in COMMANDS and "MUJOCO_GL" in os.environ:
            # before the command's module (which may import mujoco) is: an invalid
            # MUJOCO_GL would make that import raise; the backend sets it aside
            from ridecomfort_mj.render import backend  # noqa: F401
        parser = build_parser(frozenset((name,)) if name in COMMANDS else frozenset())
        args = parser.parse_args(argv)
        args.__dict__.pop("debug", None)
        command = getattr(args, "command", None)
        if getattr(args, "func", None) is None:
            parser.print_help()
            return EXIT_BAD_INPUT
        return _run_command(args, debug)
    except Terminated as exc:
        return _fail(
            command,
            EXIT_TERMINATED,
            "interrupted",
            exc,
            debug,
            "stopped by SIGTERM; nothing partial was written to --out",
        )
    except KeyboardInterrupt as exc:
        return _fail(
            command,
            EXIT_INTERRUPTED,
            "interrupted",
            exc,
            debug,
            "stopped by the user (Ctrl-C); nothing partial was written to --out",
        )
    except (ParameterError, *BAD_PATH_ERRORS) as exc:
        return _fail(command, EXIT_BAD_INPUT, "error", exc, debug)
    except RenderUnavailable as exc:
        return _fail(command, EXIT_NO_RENDERING, "error", exc, debug)
    except RideComfortError as exc:
        return _fail(command, EXIT_FAILED, "failed", exc, debug)
    except MemoryError as exc:
        return _fail(
            command,
            EXIT_FAILED,
            "failed",
            exc,
            debug,
            f"out of memory ({exc or 'MemoryError'}); shorten --duration or lower --speed",
        )
    except Exception as exc:
        return _fail(
            command,
            EXIT_FAILED,
            "failed",
            exc,
            debug,
            f"{type(exc).__name__}: {exc} (rerun with --debug for the traceback)",
        )


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
