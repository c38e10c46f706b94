"""What the engineer sees: the one writer of a typed result (its JSON, figures, extra
files and summary) and the one progress bar.

Every command hands the result of its one library call to :func:`write`; what it writes
is the result's business:

* ``result.to_json()`` into ``result.json_name`` (the file's established name);
* ``result.plot(folder)`` (if the result has it and `plots`): its PNG figures, returning
  their paths;
* ``result.write_files(folder)`` (if it has it): anything else (``.npz``, ``.html``,
  ``.csv``), returning their paths;
* ``result.summary()`` (if it has it): the console text, printed by `echo` after the
  files are in place.

Files go into a staged result folder swapped in whole at the end
(:func:`ridecomfort_mj.io.result_folder`: written whole or not at all), or with
``staged=False`` atomically one by one into `out` (the resumable studies, whose run files
already live there).
"""

from __future__ import annotations

import math
import os
import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from ridecomfort_mj.errors import ParameterError
from ridecomfort_mj.io.atomic import atomic_write_bytes
from ridecomfort_mj.io.resultdir import result_folder


def _files_of(result: Any, folder: Path, plots: bool) -> list[str]:
    written: list[str] = []
    name = getattr(result, "json_name", None)
    if not name:
        raise ParameterError(f"{type(result).__name__} has no json_name: nowhere to write it")
    atomic_write_bytes(folder / name, (result.to_json() + "\n").encode())
    written.append(name)
    if hasattr(result, "write_files"):
        written += [os.fspath(Path(p).name) for p in result.write_files(folder) or ()]
    if plots and hasattr(result, "plot"):
        written += [os.fspath(Path(p).name) for p in result.plot(folder) or ()]
    return written


def write(
    result: Any,
    out: str | Path,
    *,
    command: Sequence[str],
    plots: bool = True,
    force: bool = False,
    legacy: Sequence[str] = (),
    staged: bool = True,
    echo: Callable[[str], Any] | None = print,
) -> list[str]:
    """Write `result` into folder `out` and print its summary.

    Parameters
    ----------
    result : ridecomfort_mj.results.Result
        A typed result (``json_name``, ``to_json``; optionally ``plot``, ``write_files``,
        ``summary``).
    out : path
        The result folder.
    command : sequence of str
        The producing command line (the manifest records it).
    plots : bool
        Draw the result's figures.
    force, legacy
        As :func:`ridecomfort_mj.io.result_folder`.
    staged : bool
        Stage the folder and swap it in whole (default); ``False`` writes the files
        atomically into `out` itself.
    echo : callable or None
        Prints ``result.summary()`` (``None``: silent).

    Returns
    -------
    list of str
        The names of the files written, the JSON first.

    Raises
    ------
    ParameterError
        A result without ``json_name``; or from
        :func:`ridecomfort_mj.io.result_folder` (a folder that is not ours, or locked).

    Examples
    --------
    A toy result: its JSON (under its key), then its summary, into a manifest-listed folder:

    >>> import dataclasses, shutil, tempfile
    >>> from pathlib import Path
    >>> from ridecomfort_mj.results import Result, value
    >>> @dataclasses.dataclass(frozen=True, eq=False)
    ... class Toy(Result):
    ...     json_name = "toy.json"  # a class attribute (not annotated: not a field)
    ...     speed: float = value(unit="m/s", key="speed_m_s")
    ...     def summary(self):
    ...         return f"{self.speed:g} m/s"
    >>> out = Path(tempfile.mkdtemp()) / "toy"
    >>> write(Toy(speed=25.0), out, command=["toy"])
    25 m/s
    ['toy.json']
    >>> import json
    >>> json.loads((out / "toy.json").read_text()), (out / "manifest.json").is_file()
    ({'speed_m_s': 25.0}, True)
    >>> shutil.rmtree(out.parent)
    """
    if staged:
        with result_folder(out, command=command, force=force, legacy=legacy) as stage:
            written = _files_of(result, Path(stage), plots)
    else:
        Path(out).mkdir(parents=True, exist_ok=True)
        written = _files_of(result, Path(out), plots)
    if echo is not None and hasattr(result, "summary"):
        text = result.summary()
        if text:
            echo(text)
    return written


class ProgressBar:
    """The one progress bar of the command line: a tqdm bar on stderr fed by the library's
    ``progress(done, total, what)`` calls (:mod:`ridecomfort_mj.progress`).

    One class, three ways to count:

    * **counts** (``bar(done, total, what)``): runs of a study (`unit`, default ``"run"``;
      ``what`` shown after the bar, a failed run's message written above it) or the steps
      of one simulation: with `duration` [s] the steps are shown as simulated seconds with
      an ETA from the rate so far;
    * **stages** (:meth:`stage`): one step of `total` per named stage;
    * **parts** (`parts` = ``[(name, weight), ...]``, :meth:`at`, :meth:`part`): a job of
      parts of unequal cost, each weight its expected cost; the earlier parts count done.

    `disable`: ``None`` (default) draws only on a terminal (tqdm's rule), ``False`` always,
    ``True`` never. With
    `close_at_end` the bar closes itself when ``done`` reaches ``total``; call
    :meth:`finish` (complete, then close) or :meth:`close` (where it stands) otherwise.

    Parameters
    ----------
    desc : str
        The label before the bar.
    unit : str or None
        What a count counts (``"run"``); None: the steps of one simulation.
    duration : float, optional
        Simulated time of one simulation [s]: its steps are shown as simulated seconds.
    total : int, optional
        Number of stages (:meth:`stage`).
    parts : sequence of (str, float), optional
        Named parts and their expected costs (weights >= 0, any unit).
    file : file-like, optional
        Where to draw (default stderr).
    disable : bool or None
        ``None`` draws on a terminal only, ``False`` always, ``True`` never.
    close_at_end : bool
        Close when ``done`` reaches ``total`` (counts).

    Raises
    ------
    ValueError
        A part's weight negative or not finite.

    Examples
    --------
    Parts of costs 1 and 3: half of the second part is 1 + 1.5 = 2.5 of 4 done, and the
    earlier part counts done:

    >>> import io
    >>> bar = ProgressBar("demo", parts=[("ride", 1.0), ("video", 3.0)], file=io.StringIO(),
    ...                   disable=False)
    >>> bar.part("video")(5, 10, "frames")
    >>> bar.bar.n, bar.bar.total
    (2.5, 4.0)
    >>> bar.finish()

    Counts: a failed run's message is written above the bar, on the bar's stream (stderr
    by default: it does not mix with the summary on stdout), and the bar closes itself at
    the end:

    >>> runs = ProgressBar("weights", file=io.StringIO(), disable=False)
    >>> runs(1, 2, "run 0 failed: diverged")
    >>> "run 0 failed: diverged" in runs.file.getvalue()
    True
    >>> runs(2, 2, "run 1")
    >>> runs.bar is None
    True
    """

    def __init__(
        self,
        desc: str,
        unit: str | None = "run",
        *,
        duration: float | None = None,
        total: int | None = None,
        parts=None,
        file=None,
        disable: bool | None = None,
        close_at_end: bool = True,
    ):
        self.desc, self.unit, self.duration = desc, unit, duration
        self.file, self.disable, self.close_at_end = file, disable, close_at_end
        self.bar: Any = None  # the tqdm bar, from the first call on
        self.stages = total
        self.offset: dict[str, float] = {}
        self.weight: dict[str, float] = {}
        self.total = 0.0
        for name, w in parts or ():
            if not (math.isfinite(w) and w >= 0):
                raise ValueError(f"the weight of part {name!r} must be >= 0, got {w!r}")
            self.offset[name], self.weight[name] = self.total, float(w)
            self.total += float(w)

    def _open(self, total: float, bar_format: str | None = None, unit: str = "it", initial=0):
        from tqdm import tqdm

        self.bar = tqdm(
            total=total,
            initial=initial,
            desc=self.desc,
            unit=unit,
            file=self.file,
            disable=self.disable,
            bar_format=bar_format,
            dynamic_ncols=True,
        )

    def __call__(self, done: int, total: int, what: str) -> None:
        if self.duration is not None or self.unit is None:  # one simulation's steps
            scale = (self.duration / total) if self.duration and total else 1.0
            if self.bar is None:
                unit = "s simulated" if self.duration else what
                self._open(
                    total * scale,
                    "{desc}: {percentage:3.0f}%|{bar}| {n:.4g}/{total:.4g} "
                    + unit
                    + " [{elapsed}<{remaining}]",
                )
            self.bar.n = done * scale
            self.bar.refresh()
            return
        if self.bar is None:
            self._open(total, unit=self.unit, initial=done)
        self.bar.total = total
        self.bar.n = done
        self.bar.set_postfix_str(what[:48], refresh=False)
        if " failed: " in what:
            self.bar.write(what, file=self.file if self.file is not None else sys.stderr)
        self.bar.refresh()
        if done >= total and self.close_at_end:
            self.close()

    def stage(self, what: str) -> None:
        """One more of the `total` stages done; `what` (the stage now starting) shown."""
        if self.bar is None:
            self._open(self.stages or 0, unit="stage")
        self.bar.n += 1
        self.bar.set_postfix_str(what[:48], refresh=False)
        self.bar.refresh()

    def at(self, name: str, share: float = 0.0, what: str | None = None) -> None:
        """Parts: the bar at `share` (0..1) of part `name`; `what` after the bar (default
        the name)."""
        if self.bar is None:
            self._open(
                self.total, "{desc}: {percentage:3.0f}%|{bar}| [{elapsed}<{remaining}{postfix}]"
            )
        share = min(max(float(share), 0.0), 1.0)
        self.bar.n = self.offset[name] + self.weight[name] * share
        self.bar.set_postfix_str((what or name)[:48], refresh=False)
        self.bar.refresh()

    def part(self, name: str):
        """Parts: the library's ``progress(done, total, what)`` as the share done of part
        `name` (shown as ``"name done/total what"``)."""

        def progress(done: int, total: int, what: str) -> None:
            self.at(name, done / total if total > 0 else 1.0, f"{name} {done}/{total} {what}")

        return progress

    def finish(self) -> None:
        """Show the job complete and close the bar."""
        if self.bar is not None:
            self.bar.n = self.bar.total
            self.bar.refresh()
        self.close()

    def close(self) -> None:
        """Close the bar where it stands (a failed job does not show 100 %)."""
        if self.bar is not None:
            self.bar.close()
            self.bar = None


__all__ = ["ProgressBar", "write"]
