"""Study runner: many independent runs, in parallel or distributed, resumable, never silent.

Every multi-run study hands its runs to :func:`run_study`::

    result = run_study("weights", run_one, params, n_runs=100, seed=0, out="OUT",
                       backend="processes", workers=2, progress=None)

``run_one(params, index, seed) -> dict`` must be a module-level (picklable) function
returning a JSON-ready dict; it is called once per run index with the study's parameters
and that run's own seed.

Backends
--------
* ``"processes"`` (default): :class:`concurrent.futures.ProcessPoolExecutor` with the
  ``forkserver`` start method (``spawn`` where forkserver does not exist), ``workers``
  processes (default all cores). MuJoCo callbacks (the car's tyre forces) are
  process-global, so runs never share a process concurrently (no threads).
* ``"dask"``: a Dask distributed cluster (:mod:`ridecomfort_mj.studies.distributed`),
  ``scheduler="tcp://HOST:PORT"`` for an existing one or ``workers=N`` for a
  :class:`distributed.LocalCluster` on loopback (N processes, one thread each), closed at
  the end. Each task holds a per-process lock while it runs, so a worker started with
  several threads still runs one MuJoCo run at a time (start remote workers with
  ``--nthreads 1`` to use their cores as processes instead). Before submitting, every
  worker's :func:`code_version` must equal this process's, otherwise
  :class:`StudyInputError` (results are keyed by the caller's code version).
* ``"serial"``: in this process, one run after the other.

Distributed trust (docs/studies.md): a Dask scheduler can run code in every client and
worker, so only connect to one you trust, over TLS; ``security`` (default
:func:`~ridecomfort_mj.studies.distributed.config_security`) is handed to the client and
a local cluster. The TLS settings, the scheduler checks and the Dask run itself live in
:mod:`ridecomfort_mj.studies.distributed`; their names (:func:`configure_tls`,
:func:`tls_config`, :func:`check_scheduler_security`, :class:`InsecureSchedulerWarning`
...) are importable from here too.

No orphans: pool workers exit when the study's process dies, even by SIGKILL
(:func:`_die_with`).

Seeds
-----
Run ``i`` gets ``numpy.random.SeedSequence(seed, spawn_key=(i,))`` — the i-th child of
``SeedSequence(seed).spawn(...)`` — reduced to one 63-bit integer (:func:`run_seed`). It
depends only on the study seed and the index, so results are identical whatever the
backend, the number of workers and the order in which runs finish.

Results on disk
---------------
Each finished run is written at once, atomically (temporary file + ``os.replace``), by the
calling process as ``OUT/runs/<key>.json``. The key is the first 24 hex digits of the
SHA-256 of the canonical JSON of (study name, parameters, run index, run seed, code
version) (:func:`run_key`): a changed parameter, seed or code gives other keys and never
reuses old results. The file holds the key's inputs, ``status`` (``"ok"`` or
``"failed"``), the result or the error, the wall time and a SHA-256 ``checksum`` of all
of that. On a rerun a file is reused only if it parses, its checksum matches and its
inputs equal the requested ones; otherwise it is reported in ``StudyResult.corrupted``
and the run is computed again. Failed runs are reused (they are deterministic) unless
``retry_failed=True``.

The code version (:func:`code_version`) is the package version plus the SHA-256 of the
package's source files (``ridecomfort_mj/**/*.py`` without the command-line layer
``ridecomfort_mj/cli/``, and every file under ``mjcf/``) and the
MuJoCo version: any change to the physics or the metrics invalidates stored runs.

Failures
--------
An exception in a run (e.g. :class:`DivergenceError` from :func:`check_signals` or
:func:`check_warnings`, MuJoCo warnings, non-finite or runaway signals) ends that run
only. It is recorded with a message naming the study, the run index, its seed and
parameters, and listed in ``StudyResult.failed``; studies report failed runs and
aggregate only the successful ones, saying so. ``KeyboardInterrupt`` stops the study;
finished runs stay on disk, and the next call resumes.
"""

from __future__ import annotations

import concurrent.futures as cf
import contextlib
import functools
import hashlib
import json
import math
import multiprocessing
import os
import select
import signal
import threading
import time
import traceback
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ridecomfort_mj.errors import (
    DivergenceError,
    ParameterError,
    StudyInputError,
    signals_deferred,
)
from ridecomfort_mj.io import atomic_write_json, json_default, resultdir, versions
from ridecomfort_mj.progress import ProgressCallback
from ridecomfort_mj.progress import check as check_progress
from ridecomfort_mj.simcheck import check_warnings  # noqa: F401  (re-exported: runner.check_warnings)
from ridecomfort_mj.studies.distributed import (  # noqa: F401  (re-exported from runner)
    LOOPBACK_NAMES,
    SCHEDULER_TIMEOUT,
    InsecureSchedulerWarning,
    check_pem,
    check_scheduler_security,
    config_security,
    configure_tls,
    is_loopback,
    probe_scheduler,
    run_dask,
    scheduler_host,
    tls_config,
)

BACKENDS = ("processes", "dask", "serial")

#: How often a worker's watchdog looks for its parent where pidfd is missing [s] (assumed).
PARENT_POLL_INTERVAL = 0.5


RUN_FORMAT = "ridecomfort_mj.study_run"
RUN_FORMAT_VERSION = 1
RUNS_DIR = "runs"
KEY_HEX_DIGITS = 24  # 96 bits: collisions are not a concern for any study size


# ---------------------------------------------------------------------------------------
# keys, seeds, code version
# ---------------------------------------------------------------------------------------


def canonical_json(obj: Any) -> str:
    """Canonical JSON (sorted keys, no whitespace, floats by repr) used for hashing.

    Parameters
    ----------
    obj : Any
        A JSON-able tree (NumPy scalars and arrays are converted by ``json_default``).

    Returns
    -------
    str
        The one text of ``obj`` that does not depend on the order keys were inserted in.

    Examples
    --------
    Key order does not change the text (so it does not change a run's key):

    >>> canonical_json({"b": 1, "a": [1.5, None]})
    '{"a":[1.5,null],"b":1}'
    >>> canonical_json({"a": [1.5, None], "b": 1}) == canonical_json({"b": 1, "a": [1.5, None]})
    True
    """
    return json.dumps(
        obj, sort_keys=True, separators=(",", ":"), allow_nan=True, default=json_default
    )


def run_seed(seed: int, index: int) -> int:
    """Seed of run `index` of a study seeded `seed`: ``SeedSequence(seed, spawn_key=(index,))``
    reduced to a non-negative 63-bit integer (the i-th child of ``SeedSequence(seed).spawn``).

    Parameters
    ----------
    seed : int
        The study's seed (non-negative).
    index : int
        The run's index in the study (0-based).

    Returns
    -------
    int
        The run's seed, in ``[0, 2**63)``; the same on every machine and worker.

    Examples
    --------
    It is the ``index``-th child of the study's seed sequence, and runs differ:

    >>> import numpy as np
    >>> child = np.random.SeedSequence(7).spawn(3)[2]
    >>> run_seed(7, 2) == int(child.generate_state(1, np.uint64)[0] >> np.uint64(1))
    True
    >>> run_seed(7, 0) != run_seed(7, 1)
    True
    >>> 0 <= run_seed(7, 2) < 2**63
    True
    """
    ss = np.random.SeedSequence(int(seed), spawn_key=(int(index),))
    return int(ss.generate_state(1, np.uint64)[0] >> np.uint64(1))


def run_key(study: str, params: Mapping, index: int, seed: int, code: str) -> str:
    """Hash naming a run's result file (see module docstring).

    The first :data:`KEY_HEX_DIGITS` hex digits of the SHA-256 of the :func:`canonical_json`
    of ``{study, params, index, seed, code_version}``.

    Parameters
    ----------
    study : str
        The study's name.
    params : Mapping
        The study's parameters (JSON-able; key order does not matter).
    index : int
        The run's index in the study.
    seed : int
        The study's seed.
    code : str
        The code version (:func:`code_version`); a change of code gives new keys.

    Returns
    -------
    str
        ``KEY_HEX_DIGITS`` (24) lowercase hex digits.

    Examples
    --------
    Deterministic, blind to key order, and changed by every input:

    >>> k = run_key("standards", {"speed": 20.0, "road": "B"}, 3, 1, "0.1+abc")
    >>> len(k), k == run_key("standards", {"road": "B", "speed": 20.0}, 3, 1, "0.1+abc")
    (24, True)
    >>> k == run_key("standards", {"speed": 20.0, "road": "B"}, 4, 1, "0.1+abc")
    False
    >>> k == run_key("standards", {"speed": 20.0, "road": "B"}, 3, 1, "0.1+abd")
    False
    """
    blob = canonical_json(
        {
            "study": study,
            "params": params,
            "index": int(index),
            "seed": int(seed),
            "code_version": code,
        }
    )
    return hashlib.sha256(blob.encode()).hexdigest()[:KEY_HEX_DIGITS]


@functools.lru_cache(maxsize=1)
def code_version() -> str:
    """``<package version>+<12 hex of SHA-256 of the sources>`` (see module docstring)."""
    import mujoco

    import ridecomfort_mj

    root = Path(ridecomfort_mj.__file__).resolve().parent
    files = [
        p
        for p in root.rglob("*.py")
        if "cli" not in p.relative_to(root).parts and "__pycache__" not in p.parts
    ]
    mjcf = root.parent / "mjcf"
    if mjcf.is_dir():
        files += [p for p in mjcf.rglob("*") if p.is_file()]
    h = hashlib.sha256()
    base = root.parent
    for p in sorted(files):
        h.update(str(p.relative_to(base)).encode())
        h.update(b"\0")
        h.update(p.read_bytes())
        h.update(b"\0")
    h.update(f"mujoco={mujoco.__version__}".encode())
    return f"{ridecomfort_mj.__version__}+{h.hexdigest()[:12]}"


# ---------------------------------------------------------------------------------------
# divergence checks used by run functions
# ---------------------------------------------------------------------------------------


def check_signals(
    signals: Mapping[str, np.ndarray],
    *,
    limits: Mapping[str, float] | None = None,
    t: np.ndarray | None = None,
    what: str = "signal",
) -> None:
    """Raise :class:`DivergenceError` for a non-finite signal or one beyond its limit.

    Parameters
    ----------
    signals : mapping name -> array
    limits : mapping name -> float, optional
        Largest allowed absolute value per signal (same unit as the signal); a run
        beyond it is "runaway" (e.g. a disc deflection of centimetres).
    t : (n,) array, optional
        Time base, to name the first bad sample's time [s].
    """
    for name, arr in signals.items():
        a = np.asarray(arr, float)
        bad = ~np.isfinite(a)
        if bad.any():
            i = int(np.flatnonzero(bad.reshape(a.shape[0], -1).any(axis=1))[0]) if a.ndim else 0
            when = f" at t = {t[i]:.4f} s" if t is not None and a.ndim else ""
            raise DivergenceError(f"non-finite {what} {name!r}{when}")
    for name, lim in (limits or {}).items():
        if name not in signals:
            continue
        a = np.abs(np.asarray(signals[name], float))
        if a.size and a.max() > lim:
            i = int(np.argmax(a.reshape(a.shape[0], -1).max(axis=1))) if a.ndim else 0
            when = f" at t = {t[i]:.4f} s" if t is not None and a.ndim else ""
            raise DivergenceError(
                f"runaway {what} {name!r}: |value| = {a.max():.4g} exceeds "
                f"the limit {lim:.4g}{when}"
            )


# ---------------------------------------------------------------------------------------
# results
# ---------------------------------------------------------------------------------------


@dataclass(frozen=True)
class RunResult:
    """One run of a study.

    Attributes
    ----------
    index : int
        The run's index in the study (0-based).
    seed : int
        The run's own seed (:func:`run_seed`).
    key : str
        Name of its file ``runs/<key>.json``.
    ok : bool
        True if the run function returned a finite result.
    value : dict or None
        What the run function returned (None if it failed).
    error : str or None
        The failure message (naming the run) if it failed.
    wall_s : float
        Wall time of the run where it was computed [s].
    reused : bool
        True if read back from disk instead of computed in this call.
    """

    index: int
    seed: int
    key: str
    ok: bool
    value: dict | None
    error: str | None
    wall_s: float
    reused: bool


@dataclass(frozen=True)
class StudyResult:
    """All runs of a study, ordered by index, with what was reused, computed, corrupted.

    Attributes
    ----------
    name : str
        The study's name (part of every run's key).
    params : Mapping
        The study's parameters as passed to every run function.
    seed : int
        The study's seed; run ``i`` is seeded :func:`run_seed` ``(seed, i)``.
    n_runs : int
        Number of runs asked for.
    runs : tuple of RunResult
        One per index, ordered by index.
    code_version : str
        :func:`code_version` of the code that computed the runs.
    backend : str
        ``"serial"``, ``"processes"`` or ``"dask"``.
    workers : int
        Number of workers used.
    wall_s : float
        Wall time of the whole call [s].
    corrupted : tuple of str
        Run files found unreadable or mismatched, and recomputed.
    versions : dict
        Versions of the libraries the runs depend on.
    """

    name: str
    params: Mapping
    seed: int
    n_runs: int
    runs: tuple[RunResult, ...]
    code_version: str
    backend: str
    workers: int
    wall_s: float
    corrupted: tuple[str, ...] = ()
    versions: dict = field(default_factory=dict)

    @property
    def failed(self) -> tuple[RunResult, ...]:
        """Runs that failed (reported, never averaged)."""
        return tuple(r for r in self.runs if not r.ok)

    @property
    def succeeded(self) -> tuple[RunResult, ...]:
        """Runs that succeeded."""
        return tuple(r for r in self.runs if r.ok)

    @property
    def n_computed(self) -> int:
        """Runs computed by this call (not reused from disk)."""
        return sum(not r.reused for r in self.runs)

    @property
    def n_reused(self) -> int:
        """Runs reused from valid result files."""
        return sum(r.reused for r in self.runs)

    def values(self) -> list[dict]:
        """The successful runs' values, by index."""
        return [r.value for r in self.succeeded if r.value is not None]  # (all: ok runs' dicts)

    def failed_runs(self) -> list[dict]:
        """JSON-ready list of the failed runs (index, seed, error)."""
        return [{"index": r.index, "seed": r.seed, "error": r.error} for r in self.failed]

    def provenance(self) -> dict:
        """JSON-ready record of how the study ran (for the study's output file)."""
        return {
            "study": self.name,
            "parameters": self.params,
            "seed": self.seed,
            "n_runs": self.n_runs,
            "n_succeeded": len(self.succeeded),
            "n_failed": len(self.failed),
            "failed_runs": self.failed_runs(),
            "n_computed_this_call": self.n_computed,
            "n_reused": self.n_reused,
            "corrupted_result_files": list(self.corrupted),
            "seed_scheme": "run i: numpy SeedSequence(seed, spawn_key=(i,)), "
            "generate_state(1, uint64) >> 1",
            "code_version": self.code_version,
            "backend": self.backend,
            "workers": self.workers,
            "wall_s": self.wall_s,
            "versions": self.versions,
        }


def _checksum(payload: Mapping) -> str:
    return hashlib.sha256(canonical_json(payload).encode()).hexdigest()


def _record(study, params, index, seed, code, key, status, value, error, wall) -> dict:
    payload = {
        "format": RUN_FORMAT,
        "format_version": RUN_FORMAT_VERSION,
        "key": key,
        "study": study,
        "params": params,
        "index": index,
        "seed": seed,
        "code_version": code,
        "status": status,
        "result": value,
        "error": error,
        "wall_s": wall,
    }
    return {**payload, "checksum": _checksum(payload)}


def read_run_file(
    path: Path, *, study: str, params: Mapping, index: int, seed: int, code: str
) -> dict:
    """Read a run file and verify it; ValueError says what is wrong with it."""
    try:
        rec = json.loads(Path(path).read_text())
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise ParameterError(
            f"{path}: unreadable or partial ({type(exc).__name__}: {exc})"
        ) from None
    if not isinstance(rec, dict) or "checksum" not in rec:
        raise ParameterError(f"{path}: not a study run file (no checksum)")
    payload = {k: v for k, v in rec.items() if k != "checksum"}
    if _checksum(payload) != rec["checksum"]:
        raise ParameterError(f"{path}: checksum mismatch (file modified or corrupted)")
    want = {
        "format": RUN_FORMAT,
        "study": study,
        "index": index,
        "seed": seed,
        "code_version": code,
    }
    for k, v in want.items():
        if rec.get(k) != v:
            raise ParameterError(f"{path}: {k} is {rec.get(k)!r}, expected {v!r}")
    if canonical_json(rec.get("params")) != canonical_json(params):
        raise ParameterError(f"{path}: parameters differ from the requested ones")
    if rec.get("status") not in ("ok", "failed"):
        raise ParameterError(f"{path}: status {rec.get('status')!r}")
    return rec


# ---------------------------------------------------------------------------------------
# execution
# ---------------------------------------------------------------------------------------

_RUN_LOCK = threading.Lock()  # one MuJoCo run per process at a time (callbacks are global)


def _describe(study, index, seed, params) -> str:
    text = canonical_json(params)
    if len(text) > 400:
        text = text[:400] + "..."
    return f"study {study!r} run {index} (seed {seed}, parameters {text})"


def _execute(fn: Callable, study: str, params: Mapping, index: int, seed: int) -> tuple:
    """Run one index; never raises for a failing run (returns its error)."""
    with _RUN_LOCK:
        t0 = time.perf_counter()
        try:
            value = fn(params, index, seed)
            if not isinstance(value, Mapping):
                raise TypeError(f"run function returned {type(value).__name__}, expected a dict")
            value = json.loads(canonical_json(value))  # JSON-ready, as it will be read back
            check_finite_tree(value)
            return index, "ok", value, None, time.perf_counter() - t0
        except (KeyboardInterrupt, SystemExit):
            raise
        except BaseException as exc:
            tb = traceback.format_exception_only(type(exc), exc)[-1].strip()
            msg = f"{_describe(study, index, seed, params)} failed: {tb}"
            return index, "failed", None, msg, time.perf_counter() - t0


def check_finite_tree(obj, path="result"):
    """DivergenceError naming the first NaN or infinite float in a JSON-like tree.

    Parameters
    ----------
    obj : Any
        A run's result (dicts, lists and scalars).
    path : str
        The name of `obj` in the message.

    Raises
    ------
    DivergenceError
        At the first non-finite float, named by its path.

    Examples
    --------
    >>> check_finite_tree({"arc": 0.05, "terms": [0.01, float("nan")]})
    Traceback (most recent call last):
    ...
    ridecomfort_mj.errors.DivergenceError: non-finite value nan in result['terms'][1]
    """
    if isinstance(obj, float) and not math.isfinite(obj):
        raise DivergenceError(f"non-finite value {obj!r} in {path}")
    if isinstance(obj, dict):
        for k, v in obj.items():
            check_finite_tree(v, f"{path}[{k!r}]")
    elif isinstance(obj, list):
        for i, v in enumerate(obj):
            check_finite_tree(v, f"{path}[{i}]")


def _die_with(parent_pid: int) -> None:
    """Pool-worker initializer: exit as soon as the process `parent_pid` is gone.

    Two mechanisms, as neither suffices alone: ``prctl(PR_SET_PDEATHSIG, SIGKILL)`` kills
    the worker when its direct parent (the forkserver) dies, even while a MuJoCo call holds
    the GIL; a daemon thread waits on a pidfd of the study's process (Linux >= 5.3;
    polling ``kill(pid, 0)`` elsewhere) and ends the worker with ``os._exit`` when that
    process dies, even by SIGKILL, which the forkserver may outlive.
    """
    try:
        import ctypes

        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(1, int(signal.SIGKILL), 0, 0, 0)  # PR_SET_PDEATHSIG = 1
    except (OSError, AttributeError):  # pragma: no cover - not Linux
        pass

    def watch():
        try:
            fd = os.pidfd_open(parent_pid)
        except ProcessLookupError:
            os._exit(1)
        except (AttributeError, OSError):  # pragma: no cover - no pidfd: poll
            while True:
                try:
                    os.kill(parent_pid, 0)
                except ProcessLookupError:
                    os._exit(1)
                except PermissionError:
                    pass
                time.sleep(PARENT_POLL_INTERVAL)
        select.select([fd], [], [])  # readable when the process has exited
        os._exit(1)

    threading.Thread(target=watch, name="ridecomfort-parent-watchdog", daemon=True).start()


def _stop_workers(ex: cf.ProcessPoolExecutor) -> None:
    """Kill the pool's worker processes and reap them (an interrupted or failed study).

    Without it the pool's exit waits for the runs in progress, and a worker the forkserver
    is still starting outlives this process and prints its own traceback when it finds
    the pool's semaphore gone. ``_processes`` is the executor's own record of its workers
    (CPython 3.8-3.13)."""
    procs = list((getattr(ex, "_processes", None) or {}).values())
    for p in procs:
        with contextlib.suppress(OSError, ValueError, AttributeError):
            p.kill()
    for p in procs:
        with contextlib.suppress(OSError, ValueError, AttributeError, AssertionError):
            p.join(5.0)
    ex.shutdown(wait=False, cancel_futures=True)


def _mp_context(preload: Sequence[str] = ()):
    """forkserver (spawn where it does not exist): clean children without threads inherited.
    The forkserver imports `preload` once, so that every worker starts with them loaded."""
    methods = multiprocessing.get_all_start_methods()
    if "forkserver" not in methods:  # pragma: no cover - non-POSIX
        return multiprocessing.get_context("spawn")
    ctx = multiprocessing.get_context("forkserver")
    ctx.set_forkserver_preload(["ridecomfort_mj.studies.runner", *preload])
    return ctx


#: The ``WORKER_PRELOAD`` of the studies whose runs drive the car and the passenger over a
#: road and rate the ride (weights, standards, sweep).
RIDE_WORKER_PRELOAD = (
    "mujoco",
    "scipy.signal",
    "ridecomfort_mj.passenger",
    "ridecomfort_mj.vehicle",
    "ridecomfort_mj.scene",
    "ridecomfort_mj.metrics.arc",
    "ridecomfort_mj.metrics.measured",
)


def _preload_of(fn) -> list[str]:
    """Modules for the forkserver to import: the run function's module and its
    ``WORKER_PRELOAD`` tuple of module names, if it has one."""
    import sys

    mod = sys.modules.get(getattr(fn, "__module__", ""), None)
    if mod is None or mod.__name__ == "__main__":
        return []
    return [mod.__name__, *getattr(mod, "WORKER_PRELOAD", ())]


def default_workers() -> int:
    """All cores available to this process."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - non-Linux
        return os.cpu_count() or 1


def validate_backend(
    backend: str, workers: int | None, scheduler: str | None
) -> tuple[str, int | None]:
    """Check the executor arguments; returns (backend, workers).

    Parameters
    ----------
    backend : {"processes", "dask", "serial"}
        The executor asked for.
    workers : int or None
        Number of workers (>= 1), or None for the backend's default.
    scheduler : str or None
        A Dask scheduler address (``tcp://``, ``tls://`` or ``inproc://``); it implies
        ``backend="dask"`` (only ``"dask"`` or the default ``"processes"`` may be given).

    Returns
    -------
    tuple of (str, int or None)
        The backend to use and the workers as an ``int`` (or None).

    Raises
    ------
    StudyInputError
        An unknown backend, a malformed scheduler address, a scheduler with
        ``backend="serial"``, or workers not an integer >= 1.

    Examples
    --------
    >>> validate_backend("processes", 2, "tcp://127.0.0.1:8786")
    ('dask', 2)
    >>> validate_backend("threads", None, None)
    Traceback (most recent call last):
    ...
    ridecomfort_mj.errors.StudyInputError: unknown backend 'threads'; allowed: ...
    """
    if scheduler is not None:
        if not isinstance(scheduler, str) or not scheduler.startswith(
            ("tcp://", "tls://", "inproc://")
        ):
            raise StudyInputError(
                f"scheduler must be an address like 'tcp://HOST:PORT', got {scheduler!r}"
            )
        if backend not in ("dask", "processes"):
            raise StudyInputError(f"a scheduler address needs backend 'dask', got {backend!r}")
        backend = "dask"
    if backend not in BACKENDS:
        raise StudyInputError(f"unknown backend {backend!r}; allowed: {', '.join(BACKENDS)}")
    if workers is not None:
        if isinstance(workers, bool) or not isinstance(workers, (int, np.integer)) or workers < 1:
            raise StudyInputError(f"workers must be an integer >= 1, got {workers!r}")
        workers = int(workers)
    return backend, workers


def run_study(
    name: str,
    fn: Callable[[dict, int, int], dict],
    params: Mapping,
    n_runs: int,
    *,
    seed: int = 0,
    out: str | os.PathLike,
    backend: str = "processes",
    workers: int | None = None,
    scheduler: str | None = None,
    progress: ProgressCallback | bool | None = None,  # False = None, True refused (check)
    retry_failed: bool = False,
    code: str | None = None,
    max_new_runs: int | None = None,
    security=None,
) -> StudyResult:
    """Run (or resume) the `n_runs` runs of a study; see the module docstring.

    Parameters
    ----------
    name : str
        Study name (part of every run's key).
    fn : callable
        Module-level ``fn(params, index, seed) -> dict`` (JSON-ready values).
    params : mapping
        JSON-ready study parameters, identical for every run.
    n_runs : int
        Number of runs (>= 1).
    seed : int
        Study seed (>= 0); run i uses :func:`run_seed` (seed, i).
    out : path
        Study directory; results go to ``out/runs/``.
    backend : {"processes", "dask", "serial"}
    workers : int, optional
        Processes (default all cores) or LocalCluster workers.
    scheduler : str, optional
        ``tcp://HOST:PORT`` of a running Dask scheduler (implies backend "dask").
    progress : callable, optional
        ``progress(done, total, what)`` (:mod:`ridecomfort_mj.progress`): once at the start
        (reused runs counted as done) and after every run, ``what`` = ``"run 3 ok"`` or
        ``"run 3 failed: <error>"``. The runner prints nothing.
    retry_failed : bool
        Recompute runs stored as failed.
    code : str, optional
        Code version for the keys (default :func:`code_version`).
    max_new_runs : int, optional
        Compute at most this many missing runs, then stop (the rest stay missing and
        are computed by a later call); for tests of interruption and for chunked work.
    security : distributed.security.Security, optional
        TLS for the Dask backend, for the client and a local cluster (default
        :func:`config_security`: from the Dask config, see :func:`configure_tls`).
    """
    _check_study(name, n_runs, seed)
    backend, workers = validate_backend(backend, workers, scheduler)
    progress = check_progress(progress)
    if backend == "dask" and security is None:
        security = config_security()
    check_scheduler_security(scheduler, security)
    t_start = time.perf_counter()
    runs = _Runs(name, _json_ready(params), seed, n_runs, Path(out), code, progress)
    corrupted = runs.reuse(retry_failed)
    todo = runs.missing()
    if max_new_runs is not None:
        todo = todo[: max(0, int(max_new_runs))]
    n_workers = 0
    if todo:  # one computing study per folder (OutputBusyError); then the litter of killed writes
        with resultdir.locked(Path(out).resolve()):
            for p in runs.dir.glob(".*.tmp"):
                p.unlink(missing_ok=True)
            runs.report_start()
            n_workers = _compute(runs, fn, todo, backend, workers, scheduler, security, code)
    else:
        runs.report_start()
    return StudyResult(
        name=name,
        params=runs.params,
        seed=int(seed),
        n_runs=int(n_runs),
        runs=tuple(runs.done[i] for i in sorted(runs.done)),
        code_version=runs.code,
        backend=backend,
        workers=n_workers,
        wall_s=time.perf_counter() - t_start,
        corrupted=tuple(corrupted),
        versions=versions(),
    )


def _check_study(name, n_runs, seed) -> None:
    """StudyInputError for a study name that is not a word, or a bad run count or seed."""
    if (
        not isinstance(name, str)
        or not name
        or not name.replace("_", "").replace("-", "").isalnum()
    ):
        raise StudyInputError(
            f"study name must be a non-empty word (letters, digits, _ or -), got {name!r}"
        )
    if isinstance(n_runs, bool) or not isinstance(n_runs, (int, np.integer)) or n_runs < 1:
        raise StudyInputError(f"number of runs must be an integer >= 1, got {n_runs!r}")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise StudyInputError(f"seed must be an integer >= 0, got {seed!r}")


def _json_ready(params: Mapping) -> dict:
    """The parameters as they read back from JSON (StudyInputError if they are not JSON)."""
    try:
        return json.loads(canonical_json(dict(params)))
    except TypeError as exc:
        raise StudyInputError(f"study parameters must be JSON-ready: {exc}") from None


class _Runs:
    """The runs of one call of :func:`run_study`: their seeds, keys and files, those done."""

    def __init__(self, name, params, seed, n_runs, out: Path, code, progress):
        self.name, self.params, self.n_runs, self.progress = name, params, int(n_runs), progress
        self.code = code_version() if code is None else str(code)
        self.dir = out / RUNS_DIR
        self.dir.mkdir(parents=True, exist_ok=True)
        self.seeds = [run_seed(seed, i) for i in range(self.n_runs)]
        self.keys = [run_key(name, params, i, s, self.code) for i, s in enumerate(self.seeds)]
        self.done: dict[int, RunResult] = {}

    def path(self, index: int) -> Path:
        return self.dir / f"{self.keys[index]}.json"

    def reuse(self, retry_failed: bool) -> list[str]:
        """Take every valid stored run (failed ones unless `retry_failed`); returns what
        is wrong with each invalid file (those runs are computed again)."""
        corrupted = []
        for i in range(self.n_runs):
            path = self.path(i)
            if not path.exists():
                continue
            try:
                rec = read_run_file(
                    path,
                    study=self.name,
                    params=self.params,
                    index=i,
                    seed=self.seeds[i],
                    code=self.code,
                )
            except ValueError as exc:
                corrupted.append(str(exc))
                continue
            if rec["status"] == "failed" and retry_failed:
                continue
            self.done[i] = RunResult(
                i,
                self.seeds[i],
                self.keys[i],
                rec["status"] == "ok",
                rec["result"],
                rec["error"],
                float(rec["wall_s"]),
                True,
            )
        return corrupted

    def missing(self) -> list[int]:
        return [i for i in range(self.n_runs) if i not in self.done]

    def task(self, fn, index: int) -> tuple:
        """The arguments of :func:`_execute` for run `index`."""
        return (fn, self.name, self.params, index, self.seeds[index])

    def report_start(self) -> None:
        if self.progress is not None:
            n = len(self.done)
            self.progress(n, self.n_runs, f"{n} runs reused" if n else "start")

    def finish(self, index, status, value, error, wall) -> None:
        """Store a computed run (atomically, at once) and report it."""
        seed, key = self.seeds[index], self.keys[index]
        rec = _record(
            self.name, self.params, index, seed, self.code, key, status, value, error, wall
        )
        atomic_write_json(self.path(index), rec)
        rr = RunResult(index, seed, key, status == "ok", value, error, wall, False)
        self.done[index] = rr
        if self.progress is not None:
            what = f"run {index} ok" if rr.ok else f"run {index} failed: {error}"
            self.progress(len(self.done), self.n_runs, what)


def _compute(runs: _Runs, fn, todo, backend, workers, scheduler, security, code_given) -> int:
    """Compute the runs `todo` on `backend`; returns the number of workers used."""
    if backend == "serial":
        for i in todo:
            runs.finish(*_execute(*runs.task(fn, i)))
        return 1
    if backend == "processes":
        return _run_processes(runs, fn, todo, min(workers or default_workers(), len(todo)))
    return run_dask(
        _execute,
        [(f"{runs.name}-run-{i}-{runs.seeds[i]}", runs.task(fn, i)) for i in todo],
        runs.finish,
        n_local=min(workers or default_workers(), len(todo)),
        scheduler=scheduler,
        security=security,
        # an explicit `code` is the caller's business; otherwise the workers must match
        code_check=(_worker_code_version, runs.code) if code_given is None else None,
    )


def _run_processes(runs: _Runs, fn, todo, n_workers: int) -> int:
    """Compute the runs `todo` in a pool of `n_workers` processes (killed on any error)."""
    with cf.ProcessPoolExecutor(
        max_workers=n_workers,
        mp_context=_mp_context(_preload_of(fn)),
        initializer=_die_with,
        initargs=(os.getpid(),),
    ) as ex:
        try:
            with signals_deferred():  # the first submit starts every worker
                futs = [ex.submit(_execute, *runs.task(fn, i)) for i in todo]
        except BaseException:
            _stop_workers(ex)
            raise
        try:
            for f in cf.as_completed(futs):
                runs.finish(*f.result())
        except BaseException:
            for f in futs:
                f.cancel()
            _stop_workers(ex)
            raise
    return n_workers


def _worker_code_version() -> str:
    """:func:`code_version` looked up where it runs (on a Dask worker)."""
    return code_version()


def summary_stats(samples: Sequence[float]) -> dict:
    """Mean, sample standard deviation (ddof=1), coefficient of variation [%], min, max, n.

    Parameters
    ----------
    samples : sequence of float
        The samples (any unit; the result carries the same unit, ``cv_pct`` in [%]).

    Returns
    -------
    dict
        ``mean``, ``std`` (ddof=1; 0 for one sample), ``cv_pct`` (100 std/mean; None when
        the mean is 0), ``min``, ``max``, ``n``; every value None (n 0) for no samples.

    Examples
    --------
    >>> s = summary_stats([1.0, 2.0, 3.0])
    >>> s["mean"], s["std"], s["cv_pct"], s["n"]
    (2.0, 1.0, 50.0, 3)
    >>> summary_stats([])["mean"] is None
    True
    """
    a = np.asarray(samples, float)
    if a.size == 0:
        return {"mean": None, "std": None, "cv_pct": None, "min": None, "max": None, "n": 0}
    mean = float(a.mean())
    std = float(a.std(ddof=1)) if a.size > 1 else 0.0
    return {
        "mean": mean,
        "std": std,
        "cv_pct": 100.0 * std / mean if mean else None,
        "min": float(a.min()),
        "max": float(a.max()),
        "n": int(a.size),
    }
