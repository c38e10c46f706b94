"""The exceptions of ridecomfort_mj: one hierarchy, one meaning per class.

Every error the package raises on purpose is a :class:`RideComfortError`. The command
line maps them to exit codes (``ridecomfort_mj.cli``): :class:`ParameterError` is bad
input (exit 2), :class:`RenderUnavailable` is a missing rendering backend (exit 3), any
other :class:`RideComfortError` is a computation that failed (exit 1); :class:`Terminated`
(SIGTERM) stops a command as Ctrl-C does (exit 143).

The built-in base each class also derives from (``ValueError``, ``RuntimeError``) is kept
so that ``except ValueError`` in user code goes on working.
"""

from __future__ import annotations

import contextlib
import difflib
import signal
import threading


def did_you_mean(value: str, choices) -> str:
    """``" (did you mean 'simulate'?)"`` for the closest of `choices`, or ``""``: the hint
    that a :class:`ParameterError` about a mistyped name (command, option value, road)
    ends with."""
    value = str(value)
    close = difflib.get_close_matches(value, [str(c) for c in choices], n=1, cutoff=0.6)
    if not close and value:
        close = [c for c in map(str, choices) if c.startswith(value) or value.startswith(c)][:1]
    return f" (did you mean {close[0]!r}?)" if close else ""


class RideComfortError(Exception):
    """Base of every error raised on purpose by ridecomfort_mj."""


class ParameterError(RideComfortError, ValueError):
    """An input is invalid: the message names it, its value and what is allowed."""


class RunFormatError(ParameterError):
    """A run directory is not a valid, complete ridecomfort_mj run."""


class StudyInputError(ParameterError):
    """Invalid study arguments; the message says what is allowed."""


class ControlDesignError(RideComfortError, ValueError):
    """A design cannot be made: unstabilizable/undetectable pair, bad shapes or values."""


class DivergenceError(RideComfortError, RuntimeError):
    """A simulation diverged: MuJoCo warnings, non-finite or runaway values."""


class EquilibriumError(RideComfortError, RuntimeError):
    """The static equilibrium could not be found (or is not stable) to the requested tolerance."""


class RenderUnavailable(RideComfortError, RuntimeError):
    """No off-screen OpenGL backend (or no ffmpeg) is available; the message says what to
    install."""


class Terminated(KeyboardInterrupt):
    """The process was asked to stop (SIGTERM): handled as Ctrl-C is (the staging folder of
    ``--out`` is removed, workers are stopped), exit 143 = 128 + SIGTERM at the CLI.

    A ``KeyboardInterrupt`` on purpose: every ``except KeyboardInterrupt`` that cleans up
    after Ctrl-C cleans up after SIGTERM too.
    """

    def __init__(self, signum: int = 15):
        super().__init__(f"stopped by signal {signum}")
        self.signum = signum


_DEFERRED: list[int] = []  # depth of signals_deferred() blocks, then pending signals
_PENDING: list[int] = []


def raise_terminated(signum, frame) -> None:
    """A ``signal.signal`` handler that raises :class:`Terminated` (install it for SIGTERM);
    inside :func:`signals_deferred` it raises when the block ends."""
    if _DEFERRED:
        _PENDING.append(signum)
        return
    raise Terminated(signum)


@contextlib.contextmanager
def sigterm_as_interrupt():
    """SIGTERM raises :class:`Terminated` inside the block (the previous handler comes
    back after it); outside the main thread it does nothing (signals are handled there)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    old = signal.signal(signal.SIGTERM, raise_terminated)
    try:
        yield
    finally:  # None: a handler not set from Python; the default then
        signal.signal(signal.SIGTERM, signal.SIG_DFL if old is None else old)


def _defer_sigint(signum, frame) -> None:
    _PENDING.append(signum)


@contextlib.contextmanager
def signals_deferred():
    """Hold Ctrl-C (SIGINT) and SIGTERM (with :func:`raise_terminated` installed) until the
    block ends, then raise ``KeyboardInterrupt`` / :class:`Terminated`.

    For short sections that must not be cut in the middle, such as starting a pool's
    worker processes: a worker whose start is interrupted half-way outlives the study and
    prints its own traceback. Outside the main thread it does nothing (signals are only
    handled there)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    old_int = signal.signal(signal.SIGINT, _defer_sigint)
    _DEFERRED.append(1)
    try:
        yield
    finally:
        _DEFERRED.pop()
        signal.signal(signal.SIGINT, signal.default_int_handler if old_int is None else old_int)
        if not _DEFERRED and _PENDING:
            signums = list(_PENDING)
            _PENDING.clear()
            if signal.SIGTERM in signums:
                raise Terminated(signal.SIGTERM)
            raise KeyboardInterrupt


__all__ = [
    "ControlDesignError",
    "DivergenceError",
    "EquilibriumError",
    "ParameterError",
    "RenderUnavailable",
    "RideComfortError",
    "RunFormatError",
    "StudyInputError",
    "Terminated",
    "raise_terminated",
    "signals_deferred",
]
