"""The one progress protocol: ``progress(done, total, what)``.

Every long library call that reports progress takes ``progress=None`` or a callable
``progress(done: int, total: int, what: str) -> None``:

* ``done`` - units finished so far (0 <= done <= total);
* ``total`` - units in the call (runs of a study, stages of a study, simulation steps);
* ``what`` - the latest event in words: the stage now starting (``"passive run"``), the
  run just finished (``"run 3 ok"``, ``"run 4 failed: ..."``), the kind of step.

When it is called (the documented interval):

* study runs (:func:`ridecomfort_mj.studies.runner.run_study`) - once at the start (with
  the runs reused from disk counted as done) and after every run;
* named stages (:class:`Stages`: the control studies) - as each stage starts;
* simulation steps (``vehicle.run``, the closed loop) - at the start and every
  :data:`STEP_INTERVAL` steps, the last call at the total;
* simulated time (the demo, ``studies.demo.run``: milliseconds of its two rides, the
  stage in ``what``);
* frames (``render.render_runs``) - at the start and after every frame.

The computations never print and never build a bar: the caller passes one. The one bar is
:class:`ridecomfort_mj.output.ProgressBar` (tqdm on stderr, on a terminal), which the
commands pass and Python users can pass too::

    from ridecomfort_mj.output import ProgressBar
    weights.run(100, out="w", progress=ProgressBar("weights"))
"""

from __future__ import annotations

from collections.abc import Callable

from ridecomfort_mj.errors import ParameterError

ProgressCallback = Callable[[int, int, str], None]

#: Steps between two progress calls of a simulation loop.
STEP_INTERVAL = 500


def check(progress) -> ProgressCallback | None:
    """`progress` if it is None or callable; ParameterError for anything else (e.g. True).

    Parameters
    ----------
    progress : callable, None or False
        A ``progress(done, total, what)`` callable; None or False for no progress.

    Returns
    -------
    callable or None
        `progress`, or None for None and False.

    Raises
    ------
    ParameterError
        For anything else, True included (the library draws no bar itself).

    Examples
    --------
    >>> check(False) is None, check(print) is print
    (True, True)
    >>> check(True)
    Traceback (most recent call last):
    ...
    ridecomfort_mj.errors.ParameterError: progress must be None or a callable ...
    """
    if progress is None or progress is False:
        return None
    if isinstance(progress, bool) or not callable(progress):
        raise ParameterError(
            f"progress must be None or a callable progress(done, total, what), "
            f"got {progress!r} (the library draws no bar: the command line does)"
        )
    return progress


class Stages:
    """``say("stage")`` for a call made of `total` named stages: ``progress(k, total, stage)``
    with k the number of stages started before this one.

    Parameters
    ----------
    progress : callable or None
        The caller's ``progress(done, total, what)`` (checked by :func:`check`).
    total : int
        Number of stages; ``done`` never exceeds it.

    Examples
    --------
    Each stage reports the stages finished before it:

    >>> calls = []
    >>> say = Stages(lambda d, t, w: calls.append((d, t, w)), 2)
    >>> say("passive run"); say("active run"); say("extra")
    >>> calls
    [(0, 2, 'passive run'), (1, 2, 'active run'), (2, 2, 'extra')]
    """

    def __init__(self, progress: ProgressCallback | None, total: int):
        self.progress = check(progress)
        self.total = int(total)
        self.started = 0

    def __call__(self, what: str) -> None:
        if self.progress is not None:
            self.progress(min(self.started, self.total), self.total, what)
        self.started += 1


__all__ = ["STEP_INTERVAL", "ProgressCallback", "Stages", "check"]
