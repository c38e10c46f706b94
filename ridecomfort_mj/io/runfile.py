"""Saved runs: a time history of ``qpos`` plus named signals and what rebuilds the model.

A run directory holds two files, each written atomically (:mod:`ridecomfort_mj.io`):

* ``run.npz`` - ``t`` (n,) [s], ``qpos`` (n, nq) [model units: m, rad, quaternions],
  optionally ``reference_qpos`` (nq,) (e.g. the passenger's static equilibrium, the
  reference of magnified rendering) and every signal as ``signals/<name>`` (first
  dimension n, SI units);
* ``run.json`` - ``format``/``format_version``, ``kind`` (:data:`KINDS`), ``n``, ``nq``,
  the signal names, ``meta`` (the parameters that rebuild the model, see
  :func:`model_for_run`), the software versions, the SHA-256 of ``run.npz`` and
  ``run_sha256``, the SHA-256 of the canonical JSON of everything else in ``run.json``
  (meta included): the hash covers meta and data.

``run.npz`` is written first and ``run.json`` last, naming the hash of the ``run.npz``
it belongs to: a directory whose ``run.json`` is missing, whose ``run.npz`` does not
match, or whose ``run.json`` was edited (a meta field changed by hand) was interrupted,
mixed up or tampered with, and :func:`load_run` says so.

Paths in meta: a road given as a file (``meta.road.spec`` = ``FILE.csv``) is copied into
the run folder by :func:`save_run` and named relative to it; :func:`load_run` resolves
it inside the run folder only and refuses an absolute path or one that leaves the folder
(``../``, a symlink out), so a run folder never makes the reader open another file.

``meta`` keys read by :func:`model_for_run`:

* ``kind="passenger"``: ``passenger_parameters`` (``dataclasses.asdict`` of a
  :class:`~ridecomfort_mj.passenger.parameters.PassengerParameters`; default parameters if absent),
  optional ``timestep`` [s];
* ``kind="car"``: ``vehicle_parameters`` (of :class:`~ridecomfort_mj.vehicle.VehicleParameters`),
  ``seat_track_positions`` (of :class:`~ridecomfort_mj.vehicle.SeatTrackPositions`) and
  ``road`` = ``{"spec": "A".."H"|"bump"|"flat"|"FILE.csv", "length": m, "seed": int}``
  (the arguments of :func:`ridecomfort_mj.road.make`) for the visible road;
* ``kind="scene"``: handed to ``ridecomfort_mj.scene.model_from_meta(meta)``.

Any other JSON-ready entries (labels, arguments, the controller used...) are kept as is.
"""

from __future__ import annotations

import dataclasses
import hashlib
import io
import json
import typing
import zipfile
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ridecomfort_mj.errors import ParameterError, RunFormatError
from ridecomfort_mj.io import inputs
from ridecomfort_mj.io.atomic import (
    atomic_write_bytes,
    atomic_write_json,
    params_dict,
    versions,
)

KINDS: tuple[str, ...] = ("passenger", "car", "scene")


FORMAT = "ridecomfort_mj.run"


FORMAT_VERSION = 2  # 2: run_sha256 over run.json (meta included); road files inside the run


NPZ_NAME = "run.npz"
#: Largest run.npz read back [bytes]: 64 GiB, past any run that fits in memory (a 600 s
#: scene run at 1 kHz is about 0.5 GB); the bound is there so that a device never is read.
RUN_DATA_MAX_BYTES = 64 << 30


JSON_NAME = "run.json"


ROAD_FILE_NAME = "road.csv"


_SIGNAL_PREFIX = "signals/"

#: Road specs that are not files (``ridecomfort_mj.road.make``): ISO 8608 classes, bump, flat.
_ROAD_WORDS = frozenset("abcdefgh") | {"bump", "flat"}


def _canonical(obj) -> bytes:
    return json.dumps(obj, sort_keys=True, separators=(",", ":"), allow_nan=True).encode()


def _is_road_file(spec) -> bool:
    return isinstance(spec, str) and spec.strip().lower() not in _ROAD_WORDS


def resolve_inside(directory: str | Path, name: str, what: str = "path") -> Path:
    """`name` (from a run's meta) as a path inside `directory`, or RunFormatError.

    Refuses an absolute path and any path that, with symlinks resolved, leaves the folder.

    Parameters
    ----------
    directory : path-like
        The run folder.
    name : str
        A relative file name from the run's ``run.json``.
    what : str
        What the name is, quoted in the error.

    Returns
    -------
    Path
        The resolved path inside `directory`.

    Raises
    ------
    RunFormatError
        An empty or absolute name, or one that leaves the folder (``..``, a symlink).

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> folder = Path(tempfile.mkdtemp())
    >>> resolve_inside(folder, "road.csv") == folder.resolve() / "road.csv"
    True
    >>> resolve_inside(folder, "../elsewhere.csv", "road file")
    Traceback (most recent call last):
    ...
    ridecomfort_mj.errors.RunFormatError: ...: meta road file '../elsewhere.csv' leaves the run ...
    >>> folder.rmdir()
    """
    directory = Path(directory).resolve()
    if not isinstance(name, str) or not name or Path(name).is_absolute():
        raise RunFormatError(
            f"{directory}: meta {what} {name!r} must be a file name inside the "
            f"run folder (absolute paths are refused)"
        )
    p = (directory / name).resolve()
    if p != directory and directory not in p.parents:
        raise RunFormatError(f"{directory}: meta {what} {name!r} leaves the run folder (refused)")
    return p


@dataclass(frozen=True)
class SavedRun:
    """A run as read back by :func:`load_run`.

    Attributes
    ----------
    path : Path
        The run directory.
    kind : {"passenger", "car", "scene"}
    t : (n,) array
        Sample times [s], strictly increasing.
    qpos : (n, nq) array
        Configuration at each sample.
    signals : dict of str -> (n, ...) array
    meta : dict
        Parameters that rebuild the model, plus free-form entries.
    reference_qpos : (nq,) array or None
        Reference configuration (static equilibrium) if saved.
    versions : dict
        Software versions that wrote the run.
    """

    path: Path
    kind: str
    t: np.ndarray
    qpos: np.ndarray
    signals: dict[str, np.ndarray]
    meta: dict[str, Any]
    reference_qpos: np.ndarray | None
    versions: dict[str, str]

    @property
    def duration(self) -> float:
        """t[-1] - t[0] [s]."""
        return float(self.t[-1] - self.t[0])


def _check_arrays(t, qpos, signals, reference_qpos, where: str):
    t = np.asarray(t, dtype=float)
    qpos = np.asarray(qpos, dtype=float)
    if t.ndim != 1 or t.size < 1:
        raise RunFormatError(f"{where}: t must be a non-empty 1-D array [s], got shape {t.shape}")
    if not np.all(np.isfinite(t)) or np.any(np.diff(t) <= 0):
        raise RunFormatError(f"{where}: t must be finite and strictly increasing")
    if qpos.ndim != 2 or qpos.shape[0] != t.size:
        raise RunFormatError(
            f"{where}: qpos must have shape (n, nq) with n = len(t) = {t.size}, got {qpos.shape}"
        )
    if not np.all(np.isfinite(qpos)):
        row = int(np.flatnonzero(~np.all(np.isfinite(qpos), axis=1))[0])
        raise RunFormatError(f"{where}: qpos is not finite at t = {t[row]:.6g} s")
    out = {}
    for name, v in dict(signals or {}).items():
        if not isinstance(name, str) or not name or "/" in name:
            raise RunFormatError(
                f"{where}: signal names must be non-empty strings without '/', got {name!r}"
            )
        v = np.asarray(v)
        if v.dtype == object:
            raise RunFormatError(f"{where}: signal {name!r} is not a numeric or string array")
        if v.ndim == 0 or v.shape[0] != t.size:
            raise RunFormatError(
                f"{where}: signal {name!r} must have first dimension "
                f"n = {t.size}, got shape {v.shape}"
            )
        out[name] = v
    if reference_qpos is not None:
        reference_qpos = np.asarray(reference_qpos, dtype=float)
        if reference_qpos.shape != (qpos.shape[1],):
            raise RunFormatError(
                f"{where}: reference_qpos must have shape ({qpos.shape[1]},),"
                f" got {reference_qpos.shape}"
            )
    return t, qpos, out, reference_qpos


def save_run(
    directory: str | Path,
    *,
    kind: str,
    t,
    qpos,
    signals: Mapping[str, Any] | None = None,
    meta: Mapping[str, Any] | None = None,
    reference_qpos=None,
) -> Path:
    """Write a run to ``directory`` (created) as ``run.npz`` + ``run.json``, atomically.

    Parameters
    ----------
    directory : path
    kind : {"passenger", "car", "scene"}
    t : (n,) array
        Sample times [s], strictly increasing.
    qpos : (n, nq) array
        Configuration of the model at each sample.
    signals : dict, optional
        Named arrays with first dimension n (SI units).
    meta : dict, optional
        JSON-ready parameters (dataclasses allowed) that rebuild the model (see the module
        docstring) and free-form entries.
    reference_qpos : (nq,) array, optional
        Reference configuration, e.g. the static equilibrium.

    Returns
    -------
    Path
        The directory.

    Raises
    ------
    ParameterError
        An unknown kind, inconsistent arrays, or meta that is not JSON-ready.

    Examples
    --------
    The run reads back equal (see :func:`load_run`):

    >>> import shutil, tempfile
    >>> import numpy as np
    >>> from pathlib import Path
    >>> folder = Path(tempfile.mkdtemp())
    >>> t = np.arange(3) * 0.01
    >>> qpos = np.array([[0.0, 0.0], [1e-3, 0.0], [2e-3, 0.0]])
    >>> path = save_run(folder / "run", kind="passenger", t=t, qpos=qpos,
    ...                 signals={"acc_z": np.array([0.0, 1.0, 2.0])}, meta={"note": "toy"})
    >>> sorted(p.name for p in path.iterdir())
    ['run.json', 'run.npz']
    >>> run = load_run(path)
    >>> run.kind, bool(np.array_equal(run.qpos, qpos)), run.meta, round(run.duration, 12)
    ('passenger', True, {'note': 'toy'}, 0.02)
    >>> shutil.rmtree(folder)
    """
    if kind not in KINDS:
        raise ParameterError(f"unknown run kind {kind!r}; allowed: {', '.join(KINDS)}")
    directory = Path(directory)
    t, qpos, signals, reference_qpos = _check_arrays(t, qpos, signals, reference_qpos, "save_run")
    meta_json = params_dict(dict(meta or {}))  # JSON round trip: fails early if not JSON-ready
    road_file = None
    road = meta_json.get("road")
    if isinstance(road, dict) and _is_road_file(road.get("spec")):
        road_file = Path(road["spec"])
        if not road_file.is_file():
            raise ParameterError(f"save_run: meta road file {road_file} not found")
        meta_json["road"] = dict(
            road,
            spec=ROAD_FILE_NAME,
            source=str(road_file),
            sha256=hashlib.sha256(road_file.read_bytes()).hexdigest(),
        )
    arrays = {"t": t, "qpos": qpos}
    if reference_qpos is not None:
        arrays["reference_qpos"] = reference_qpos
    for name, v in signals.items():
        arrays[_SIGNAL_PREFIX + name] = v
    buf = io.BytesIO()
    np.savez_compressed(buf, **arrays)
    blob = buf.getvalue()
    directory.mkdir(parents=True, exist_ok=True)
    if road_file is not None:
        atomic_write_bytes(directory / ROAD_FILE_NAME, road_file.read_bytes())
    atomic_write_bytes(directory / NPZ_NAME, blob)
    info = {
        "format": FORMAT,
        "format_version": FORMAT_VERSION,
        "kind": kind,
        "n": int(t.size),
        "nq": int(qpos.shape[1]),
        "duration": float(t[-1] - t[0]),
        "signals": sorted(signals),
        "has_reference_qpos": reference_qpos is not None,
        "npz_sha256": hashlib.sha256(blob).hexdigest(),
        "meta": meta_json,
        "versions": versions(),
        "units": {
            "t": "s",
            "qpos": "model units (m, rad, unit quaternions)",
            "signals": "SI, see meta",
        },
    }
    info = json.loads(_canonical(info))
    info["run_sha256"] = hashlib.sha256(_canonical(info)).hexdigest()
    atomic_write_json(directory / JSON_NAME, info)
    return directory


def _not_a_run_message(directory: Path) -> str:
    if (directory / "signals.npz").exists() and (directory / "summary.json").exists():
        try:
            with zipfile.ZipFile(directory / "signals.npz") as z:
                has_qpos = "qpos.npy" in z.namelist()
        except (OSError, zipfile.BadZipFile):
            has_qpos = False
        what = (
            "its signals.npz holds qpos but not the parameters that rebuild the model"
            if has_qpos
            else "it does not record qpos"
        )
        return (
            f"{directory} is the output of an older `ridecomfort simulate` (summary.json + "
            f"signals.npz, no saved run {JSON_NAME} + {NPZ_NAME}): {what}; run "
            f"`ridecomfort simulate` again (it now writes the saved run) to render it"
        )
    return (
        f"{directory} has no {JSON_NAME}: not a saved run (write one with "
        f"ridecomfort_mj.io.runfile.save_run), or its writing was interrupted"
    )


def load_run(directory: str | Path) -> SavedRun:
    """Read a run written by :func:`save_run`.

    Raises
    ------
    FileNotFoundError
        The directory, ``run.json`` or ``run.npz`` does not exist.
    RunFormatError (a ValueError)
        A file is corrupt or truncated, ``run.npz`` is not the one ``run.json`` was written
        with, the format is unknown, or the arrays are inconsistent.
    """
    directory = Path(directory)
    if not directory.is_dir():
        raise FileNotFoundError(f"run directory not found: {directory}")
    jpath, npath = directory / JSON_NAME, directory / NPZ_NAME
    if not jpath.exists():
        raise FileNotFoundError(_not_a_run_message(directory))
    try:
        info = json.loads(inputs.read_text(jpath, "run file", inputs.MAX_SMALL_FILE_BYTES * 16))
    except json.JSONDecodeError as exc:
        raise RunFormatError(f"{jpath} is corrupt (not valid JSON: {exc})") from None
    except inputs.InputFileError as exc:
        raise RunFormatError(str(exc)) from None
    if not isinstance(info, dict) or info.get("format") != FORMAT:
        raise RunFormatError(
            f"{jpath} is not a ridecomfort_mj run file "
            f"(format {info.get('format') if isinstance(info, dict) else None!r})"
        )
    if info.get("format_version") != FORMAT_VERSION:
        raise RunFormatError(
            f"{jpath}: run format version {info.get('format_version')!r} is "
            f"not supported (this version reads {FORMAT_VERSION})"
        )
    kind = info.get("kind")
    if kind not in KINDS:
        raise RunFormatError(f"{jpath}: unknown run kind {kind!r}; allowed: {', '.join(KINDS)}")
    if not npath.exists():
        raise FileNotFoundError(
            f"{npath} is missing (run.json is there: the run directory is incomplete)"
        )
    try:  # a regular file (not a FIFO or device); no size bound but the memory's
        blob = inputs.read_bytes(npath, "run file", RUN_DATA_MAX_BYTES)
    except inputs.InputFileError as exc:
        raise RunFormatError(str(exc)) from None
    if hashlib.sha256(blob).hexdigest() != info.get("npz_sha256"):
        raise RunFormatError(
            f"{npath} does not match {JSON_NAME} (SHA-256 differs): the file "
            f"is truncated, corrupt or from another run"
        )
    try:
        with np.load(io.BytesIO(blob), allow_pickle=False) as z:
            arrays = {k: z[k] for k in z.files}
    except (zipfile.BadZipFile, ValueError, OSError, EOFError) as exc:
        raise RunFormatError(f"{npath} is corrupt ({exc})") from None
    for key in ("t", "qpos"):
        if key not in arrays:
            raise RunFormatError(f"{npath} has no {key!r} array")
    signals = {
        k[len(_SIGNAL_PREFIX) :]: v for k, v in arrays.items() if k.startswith(_SIGNAL_PREFIX)
    }
    t, qpos, signals, ref = _check_arrays(
        arrays["t"], arrays["qpos"], signals, arrays.get("reference_qpos"), str(npath)
    )
    if qpos.shape[1] != info.get("nq") or t.size != info.get("n"):
        raise RunFormatError(
            f"{npath}: shapes (n={t.size}, nq={qpos.shape[1]}) differ from "
            f"{JSON_NAME} (n={info.get('n')}, nq={info.get('nq')})"
        )
    body = {k: v for k, v in info.items() if k != "run_sha256"}
    digest = hashlib.sha256(_canonical(body)).hexdigest()
    if digest != info.get("run_sha256"):
        raise RunFormatError(
            f"{jpath} was modified after it was written (its run_sha256 does not "
            f"cover its content: meta or other fields edited); save the run again"
        )
    meta = info.get("meta")
    if not isinstance(meta, dict):
        raise RunFormatError(f"{jpath}: meta must be a JSON object, got {type(meta).__name__}")
    road = meta.get("road")
    if isinstance(road, dict) and _is_road_file(road.get("spec")):
        rpath = resolve_inside(directory, road["spec"], "road file")
        if not rpath.is_file() or hashlib.sha256(rpath.read_bytes()).hexdigest() != road.get(
            "sha256"
        ):
            raise RunFormatError(
                f"{rpath}: the run's road file is missing or differs from the "
                f"one it was saved with (SHA-256)"
            )
        meta = dict(meta, road=dict(road, spec=str(rpath)))
    return SavedRun(
        path=directory,
        kind=kind,
        t=t,
        qpos=qpos,
        signals=signals,
        meta=meta,
        reference_qpos=ref,
        versions=dict(info.get("versions") or {}),
    )


def dataclass_from_dict(cls, data: Mapping[str, Any]):
    """Rebuild a (nested) frozen parameter dataclass from ``dataclasses.asdict`` output.

    Unknown keys raise ParameterError (a ValueError) naming them and the known fields;
    missing keys take the dataclass defaults. A nested dataclass field is rebuilt from its
    dict; every other list becomes a tuple.

    Parameters
    ----------
    cls : type
        A dataclass.
    data : mapping
        Its fields as ``dataclasses.asdict`` (or JSON) gives them.

    Returns
    -------
    cls
        The rebuilt instance (its own checks run).

    Raises
    ------
    ParameterError
        `data` not a mapping, or an unknown key.

    Examples
    --------
    >>> import dataclasses
    >>> @dataclasses.dataclass(frozen=True)
    ... class Pad:
    ...     stiffness: float = 5e4  # [N/m]
    ...     size: tuple = (0.1, 0.2)  # [m]
    >>> dataclass_from_dict(Pad, {"size": [0.3, 0.4]})
    Pad(stiffness=50000.0, size=(0.3, 0.4))
    """
    if not isinstance(data, Mapping):
        raise ParameterError(f"{cls.__name__}: expected a JSON object, got {type(data).__name__}")
    hints = typing.get_type_hints(cls)
    fields = {f.name: f for f in dataclasses.fields(cls) if f.init}
    unknown = sorted(set(data) - set(fields))
    if unknown:
        raise ParameterError(
            f"{cls.__name__} has no field(s) {', '.join(unknown)}; known: {', '.join(fields)}"
        )
    kwargs = {}
    for name, value in data.items():
        hint = hints.get(name)
        if isinstance(hint, type) and dataclasses.is_dataclass(hint):
            value = dataclass_from_dict(hint, value)
        elif isinstance(value, list):
            value = tuple(value)
        kwargs[name] = value
    return cls(**kwargs)
