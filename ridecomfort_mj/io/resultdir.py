"""A result folder is one unit: staged, swapped in whole, listed in a manifest, locked.

A command that writes an ``--out`` folder does it through :func:`result_folder`::

    with result_folder(args.out, command=argv, force=args.force) as stage:
        write(stage / "summary.json", ...)      # every file goes into the staging folder

* **Staging.** Files are written into a fresh staging folder beside ``--out``
  (``.<name>.staging-<random>`` in the same parent, hence on the same file system).
* **Swap.** On success a manifest is added and the staging folder replaces ``--out`` in
  one ``renameat2(RENAME_EXCHANGE)`` (Linux >= 3.15): a reader sees the old result whole
  or the new one whole, never a mix, and never an old plot beside a new summary. Where
  the exchange is not available, two renames (``--out`` aside, staging in) leave a short
  window in which ``--out`` is missing, but still never mixed.
* **Failure.** On any exception (a diverged run, Ctrl-C) the staging folder is removed
  and ``--out`` is left as it was: the result is not written at all.
* **Manifest.** ``manifest.json`` lists every file with its SHA-256 and size, the
  producing command line, the time and the software versions; :func:`verify` checks it.
* **Lock.** ``.<name>.lock`` beside ``--out`` is held with ``flock`` for the whole
  command: a second run into the same ``--out`` fails at once (:class:`OutputBusyError`).
  The kernel releases it when the process dies, even by SIGKILL.
* **Not ours.** A non-empty ``--out`` without our manifest is refused unless ``force``;
  so is a result folder holding files its manifest does not list (a ``notes.txt`` the
  user added): replacing the folder would delete them (docs/workflow.md).
  The file system root, the home folder and the current folder (or one of its parents)
  are refused even with ``force``, since the swap replaces the folder.
* **Litter.** Staging and old folders of killed runs (``.<name>.staging-*``,
  ``.<name>.old-*``) and the temporary files of :func:`ridecomfort_mj.io.atomic_path`
  inside ``--out`` are removed by the next run, under the lock.
"""

from __future__ import annotations

import contextlib
import ctypes
import ctypes.util
import errno
import fcntl
import hashlib
import json
import os
import shutil
import tempfile
import time
from collections.abc import Iterator, Sequence
from pathlib import Path

from ridecomfort_mj.errors import ParameterError
from ridecomfort_mj.io.atomic import atomic_write_json, versions

MANIFEST_NAME = "manifest.json"
MANIFEST_FORMAT = "ridecomfort_mj.result"
MANIFEST_VERSION = 1

_AT_FDCWD = -100
_RENAME_EXCHANGE = 2


class OutputBusyError(ParameterError):
    """Another process is writing the same ``--out`` folder (its lock is held)."""


def _sha256(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def _listing(folder: Path) -> dict[str, dict]:
    files = {}
    for p in sorted(folder.rglob("*")):
        if p.is_file() and p.name != MANIFEST_NAME:
            files[p.relative_to(folder).as_posix()] = {
                "sha256": _sha256(p),
                "bytes": p.stat().st_size,
            }
    return files


def is_ours(folder: str | Path, legacy: Sequence[str] = ()) -> bool:
    """True if `folder` holds a manifest written by :func:`result_folder`, or every file
    named in `legacy` (the output of the same command before manifests existed).

    Parameters
    ----------
    folder : path-like
        The folder.
    legacy : sequence of str
        File names that mark the command's output from before manifests.

    Returns
    -------
    bool
    """
    if legacy and all((Path(folder) / name).is_file() for name in legacy):
        return True
    try:
        info = json.loads((Path(folder) / MANIFEST_NAME).read_text())
    except (OSError, ValueError):
        return False
    return isinstance(info, dict) and info.get("format") == MANIFEST_FORMAT


def foreign_files(folder: str | Path) -> list[str]:
    """Files in a result `folder` that its manifest does not list (added by someone else),
    as paths relative to it; empty for a folder without a manifest or a missing one. The
    temporary files of killed writers (``.*.tmp``) are litter, removed by the next run,
    not foreign."""
    folder = Path(folder)
    try:
        info = json.loads((folder / MANIFEST_NAME).read_text())
    except (OSError, ValueError):
        return []
    listed = set(info.get("files", {})) if isinstance(info, dict) else set()
    return sorted(
        p.relative_to(folder).as_posix()
        for p in folder.rglob("*")
        if (p.is_file() or p.is_symlink())
        and p.name != MANIFEST_NAME
        and not (p.name.startswith(".") and p.name.endswith(".tmp"))
        and p.relative_to(folder).as_posix() not in listed
    )


def _refuse_foreign(out, path: Path, force: bool) -> None:
    """A rerun would delete files the user added to a result folder: refuse unless force."""
    if force or not path.is_dir():
        return
    extra = foreign_files(path)
    if extra:
        shown = ", ".join(extra[:5]) + (f" and {len(extra) - 5} more" if len(extra) > 5 else "")
        raise ParameterError(
            f"--out {out}: the result folder holds {len(extra)} file(s) its manifest does "
            f"not list ({shown}), which replacing it would delete; move them out, choose "
            f"another folder, or pass --force to replace the folder with them"
        )


def verify(folder: str | Path) -> dict:
    """Check that `folder` is exactly what its manifest lists; returns the manifest.

    Raises
    ------
    ParameterError
        No manifest, or a file is missing, extra or differs from its hash.
    """
    folder = Path(folder)
    if not is_ours(folder):
        raise ParameterError(f"{folder} has no {MANIFEST_NAME}: not a ridecomfort_mj result folder")
    info = json.loads((folder / MANIFEST_NAME).read_text())
    have = _listing(folder)
    want = info.get("files", {})
    missing = sorted(set(want) - set(have))
    extra = sorted(set(have) - set(want))
    changed = sorted(k for k in set(want) & set(have) if want[k].get("sha256") != have[k]["sha256"])
    if missing or extra or changed:
        raise ParameterError(
            f"{folder} does not match its manifest: missing {missing}, "
            f"extra {extra}, changed {changed}"
        )
    return info


def check_writable(out: str | Path) -> Path:
    """Check that a folder `out` can be created or written; returns its resolved path.

    For any ``--out`` folder, also the resumable study folders that are not staged.

    Raises
    ------
    ParameterError
        `out` is empty, is a file (or a device such as /dev/null), or its nearest existing
        parent is not a folder or cannot be written (permission, a read-only file system,
        /proc).

    Examples
    --------
    >>> check_writable("/dev/null")
    Traceback (most recent call last):
    ...
    ridecomfort_mj.errors.ParameterError: --out /dev/null: exists and is not a folder ...
    """
    if str(out).strip() == "":
        raise ParameterError("--out must name a folder, got an empty string")
    try:
        path = Path(out).expanduser().resolve()
    except (RuntimeError, OSError) as exc:  # Python 3.11 raises RuntimeError on a loop
        loop = isinstance(exc, RuntimeError) or getattr(exc, "errno", None) == errno.ELOOP
        raise ParameterError(
            f"--out {_shown(out)}: "
            + (
                "a symlink loop"
                if loop
                else f"cannot be resolved ({getattr(exc, 'strerror', None) or exc})"
            )
            + "; choose another folder"
        ) from None
    _check_name_lengths(path)
    if path.exists() and not path.is_dir():
        raise ParameterError(f"--out {out}: exists and is not a folder (choose a folder path)")
    probe = path if path.is_dir() else path.parent
    while not probe.exists():
        probe = probe.parent
    if not probe.is_dir():
        raise ParameterError(f"--out {out}: {probe} is not a folder")
    try:  # a real write, not os.access: root passes access() but not EROFS or /proc
        fd, tmp = tempfile.mkstemp(dir=probe, prefix=".ridecomfort-probe-", suffix=".tmp")
        os.close(fd)
        os.unlink(tmp)
    except OSError as exc:
        raise ParameterError(
            f"--out {out}: cannot write in {probe} ({exc.strerror or exc}: "
            f"permission denied, a read-only file system or not a real "
            f"folder)"
        ) from None
    return path


#: What the staging folder adds to the ``--out`` name: ``.`` + ``.staging-`` + the 8
#: random characters of :func:`tempfile.mkdtemp`.
_STAGING_EXTRA = len(".") + len(".staging-") + 8
#: Room kept under PATH_MAX for the files a command writes inside ``--out`` [bytes].
#: assumed: the deepest file any command writes (a study's ``runs/<key>/run.npz`` or a
#: figure) is under 160 bytes of relative path.
_INNER_PATH_ROOM = 160


def _shown(out) -> str:
    """`out` for a message: a path of thousands of bytes is cut to its ends."""
    text = str(out)
    return text if len(text) <= 120 else f"{text[:60]}...{text[-40:]}"


def _check_name_lengths(path: Path) -> None:
    """The staging name and the paths inside must fit NAME_MAX and PATH_MAX (ParameterError)."""
    probe = path.parent
    while not probe.exists() and probe != probe.parent:
        probe = probe.parent
    try:
        name_max = os.pathconf(probe, "PC_NAME_MAX")
        path_max = os.pathconf(probe, "PC_PATH_MAX")
    except (OSError, ValueError):
        name_max, path_max = 255, 4096
    n = len(os.fsencode(path.name))
    if n + _STAGING_EXTRA > name_max:
        raise ParameterError(
            f"--out {_shown(path)}: the folder name is {n} bytes long; at most "
            f"{name_max - _STAGING_EXTRA} bytes are allowed (its staging folder beside it "
            f"adds {_STAGING_EXTRA} to the {name_max} of the file system); choose a shorter name"
        )
    total = len(os.fsencode(str(path))) + _STAGING_EXTRA + _INNER_PATH_ROOM
    if total > path_max:
        raise ParameterError(
            f"--out {_shown(path)}: the path is {len(os.fsencode(str(path)))} bytes long; at most "
            f"{path_max - _STAGING_EXTRA - _INNER_PATH_ROOM} bytes are allowed (PATH_MAX "
            f"{path_max} less room for the staging name and the files inside); choose a "
            f"shorter path"
        )


def check_out_dir(out: str | Path, *, force: bool = False, legacy: Sequence[str] = ()) -> Path:
    """Validate an ``--out`` result folder before any computing; returns its resolved path.

    Raises
    ------
    ParameterError
        As :func:`check_writable`; or it is a non-empty folder that is not a
        ridecomfort_mj result (unless `force`), or it is the root, the home folder or the
        current folder or one of its parents (the swap would replace it).

    Examples
    --------
    The current folder is refused even with `force`, since the swap would replace it:

    >>> check_out_dir(".", force=True)
    Traceback (most recent call last):
    ...
    ridecomfort_mj.errors.ParameterError: --out .: refusing to replace ...; choose a subfolder
    """
    path = check_writable(out)
    danger = {Path(path.anchor), Path.home().resolve()}
    cwd = Path.cwd().resolve()
    if path in danger or path == cwd or path in cwd.parents:
        raise ParameterError(
            f"--out {out}: refusing to replace {path} (the root, the home folder "
            f"or the current folder or one of its parents); choose a subfolder"
        )
    if path.is_dir() and not force and any(path.iterdir()) and not is_ours(path, legacy):
        raise ParameterError(
            f"--out {out}: a non-empty folder that is not a ridecomfort_mj "
            f"result (no {MANIFEST_NAME}); choose another folder or pass "
            f"--force to replace it"
        )
    _refuse_foreign(out, path, force)
    return path


def _exchange(a: Path, b: Path) -> bool:
    """Swap two paths atomically with renameat2(RENAME_EXCHANGE); False if unsupported."""
    try:
        libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6", use_errno=True)
        fn = libc.renameat2
    except (OSError, AttributeError):
        return False
    fn.argtypes = [ctypes.c_int, ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p, ctypes.c_uint]
    if fn(_AT_FDCWD, os.fsencode(a), _AT_FDCWD, os.fsencode(b), _RENAME_EXCHANGE) == 0:
        return True
    err = ctypes.get_errno()
    if err in (errno.ENOSYS, errno.EINVAL, errno.EOPNOTSUPP):
        return False
    raise OSError(err, f"renameat2({a}, {b}, RENAME_EXCHANGE): {os.strerror(err)}")


def _remove_litter(path: Path) -> list[str]:
    """Remove staging/old folders of killed runs beside `path` and atomic-write temp files
    inside it (the caller holds the lock). Returns what was removed."""
    removed = []
    # literal prefixes, not glob patterns: an --out named "r[1]" or "r?" must not match
    # the staging folder of a live run into "r1" (whose lock is not ours)
    prefixes = (f".{path.name}.staging-", f".{path.name}.old-")
    with contextlib.suppress(FileNotFoundError):
        for p in path.parent.iterdir():
            if p.name.startswith(prefixes) and p.is_dir() and not p.is_symlink():
                shutil.rmtree(p, ignore_errors=True)
                removed.append(str(p))
    if path.is_dir():
        for p in path.rglob(".*.tmp"):
            if p.is_file():
                p.unlink(missing_ok=True)
                removed.append(str(p))
    return removed


@contextlib.contextmanager
def locked(path: Path) -> Iterator[None]:
    """Hold ``.<name>.lock`` beside `path` (flock, non-blocking) for the ``with`` block.

    Raises
    ------
    OutputBusyError
        Another process holds it.
    """
    path.parent.mkdir(parents=True, exist_ok=True)
    lock = path.parent / f".{path.name}.lock"
    fd = os.open(lock, os.O_RDWR | os.O_CREAT, 0o644)
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            raise OutputBusyError(
                f"--out {path}: another ridecomfort run is writing it (lock "
                f"{lock} is held); wait for it or choose another folder"
            ) from None
        yield
    finally:
        os.close(fd)  # releases the flock


@contextlib.contextmanager
def result_folder(
    out: str | Path, *, command: Sequence[str], force: bool = False, legacy: Sequence[str] = ()
) -> Iterator[Path]:
    """Stage a result folder and swap it in whole at the end (see the module docstring).

    Parameters
    ----------
    out : path
        The ``--out`` folder (created; replaced as a whole on success).
    command : sequence of str
        The producing command line, recorded in the manifest.
    force : bool
        Replace a non-empty folder that is not a ridecomfort_mj result.
    legacy : sequence of str
        File names that mark this command's output from before manifests (accepted as ours).

    Yields
    ------
    Path
        The staging folder: write every file of the result into it.

    Raises
    ------
    ParameterError
        From :func:`check_out_dir`; :class:`OutputBusyError` if the folder is locked.

    Examples
    --------
    A failed run leaves the earlier result whole; a finished one is listed in its manifest,
    which :func:`verify` checks, and a file added by hand is foreign:

    >>> import shutil, tempfile
    >>> from pathlib import Path
    >>> out = Path(tempfile.mkdtemp()) / "result"
    >>> with result_folder(out, command=["demo"]) as stage:
    ...     _ = (stage / "summary.json").write_text("{}")
    >>> try:
    ...     with result_folder(out, command=["demo"]) as stage:
    ...         _ = (stage / "summary.json").write_text('{"half": ')
    ...         raise RuntimeError("diverged")
    ... except RuntimeError:
    ...     pass
    >>> (out / "summary.json").read_text(), sorted(verify(out)["files"])
    ('{}', ['summary.json'])
    >>> _ = (out / "notes.txt").write_text("mine")
    >>> foreign_files(out)
    ['notes.txt']
    >>> shutil.rmtree(out.parent)
    """
    path = check_out_dir(out, force=force, legacy=legacy)
    with locked(path):
        _remove_litter(path)
        if path.is_dir() and not force and any(path.iterdir()) and not is_ours(path, legacy):
            raise ParameterError(
                f"--out {out}: a non-empty folder that is not a ridecomfort_mj "
                f"result; pass --force to replace it"
            )
        _refuse_foreign(out, path, force)  # again under the lock: files added meanwhile
        stage = Path(tempfile.mkdtemp(prefix=f".{path.name}.staging-", dir=path.parent))
        try:
            os.chmod(stage, 0o777 & ~_umask())
            yield stage
            atomic_write_json(
                stage / MANIFEST_NAME,
                {
                    "format": MANIFEST_FORMAT,
                    "format_version": MANIFEST_VERSION,
                    "command": list(command),
                    "created_utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
                    "files": _listing(stage),
                    "versions": versions(),
                },
            )
            if path.is_dir():
                if _exchange(stage, path):
                    shutil.rmtree(stage, ignore_errors=True)  # now holds the old result
                else:  # pragma: no cover - kernels/file systems without RENAME_EXCHANGE
                    old = Path(tempfile.mkdtemp(prefix=f".{path.name}.old-", dir=path.parent))
                    os.rmdir(old)
                    os.rename(path, old)
                    os.rename(stage, path)
                    shutil.rmtree(old, ignore_errors=True)
            else:
                os.rename(stage, path)
        except BaseException:
            shutil.rmtree(stage, ignore_errors=True)
            raise


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


__all__ = [
    "MANIFEST_NAME",
    "OutputBusyError",
    "check_out_dir",
    "check_writable",
    "foreign_files",
    "is_ours",
    "locked",
    "result_folder",
    "verify",
]
