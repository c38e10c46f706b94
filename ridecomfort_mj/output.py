"""The one writer of a typed result: its JSON, its figures, its extra files, its summary.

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

import os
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


__all__ = ["write"]
