"""The one way an input file is opened: a regular file, of bounded size, or a one-line error.

Every file the user names (a measured record, a parameter or channel-map TOML, a road CSV,
a Dask config, a TLS certificate) is read through :func:`read_bytes` / :func:`read_text`,
or checked by :func:`regular_file` first where a third-party reader wants a path. That
refuses, before anything is read:

* a missing path (:class:`MissingInputError`, also a ``FileNotFoundError``);
* a folder, a named pipe (FIFO: ``open()`` would block until a writer comes), a character
  or block device (``/dev/zero`` and ``/dev/urandom`` never end, so reading them fills the
  memory), a socket, and a symlink to any of these (the message names the target);
* a symlink loop or a path the system cannot resolve (too long);
* a file larger than its limit (:data:`MAX_RECORD_BYTES`, :data:`MAX_SMALL_FILE_BYTES`).

The file is opened with ``O_NONBLOCK`` and checked again on the open descriptor
(``fstat``), so a FIFO put in place between the check and the open cannot block either,
and at most ``limit + 1`` bytes are read, so a file that grows (or lies about its size,
as some ``/proc`` files do) is still bounded.
"""

from __future__ import annotations

import errno
import os
import stat
from pathlib import Path

from ridecomfort_mj.errors import ParameterError

#: Largest measured record or road profile read [bytes]: 1 GiB. assumed: a 1 kHz CSV of
#: 8 channels at ~10 characters a value holds about 3.7 h in 1 GiB, past any test drive
#: evaluated at once; the CSV text, its lines and the parsed arrays need several times
#: the file size in memory, so a larger file is cut into parts or converted first.
MAX_RECORD_BYTES = 1 << 30

#: Largest parameter file, channel map, Dask config or PEM certificate read [bytes]:
#: 1 MiB. assumed: the templates (`ridecomfort params show`) are a few kB; a megabyte of
#: TOML or PEM is not a parameter file.
MAX_SMALL_FILE_BYTES = 1 << 20

_KINDS = (
    (stat.S_ISDIR, "a folder"),
    (stat.S_ISFIFO, "a named pipe (FIFO)"),
    (stat.S_ISCHR, "a character device"),
    (stat.S_ISBLK, "a block device"),
    (stat.S_ISSOCK, "a socket"),
)


class MissingInputError(ParameterError, FileNotFoundError):
    """The named input file does not exist (exit 2, as every bad input)."""


class InputFileError(ParameterError):
    """The named input is not a regular file, cannot be read or is too large."""


def _size(n: int) -> str:
    for unit, k in (("GiB", 1 << 30), ("MiB", 1 << 20), ("kiB", 1 << 10)):
        if n >= k:
            return f"{n / k:.3g} {unit}"
    return f"{n} bytes"


def _kind(mode: int) -> str | None:
    for test, name in _KINDS:
        if test(mode):
            return name
    return None if stat.S_ISREG(mode) else "not a regular file"


def _stat(path: str, what: str) -> os.stat_result:
    try:
        return os.stat(path)
    except FileNotFoundError:
        if os.path.islink(path):
            raise MissingInputError(
                f"{what} {path}: a symlink to {os.readlink(path)}, which does not exist"
            ) from None
        if what.endswith("file"):  # "parameter file" -> "x.toml: no such parameter file"
            raise MissingInputError(f"{path}: no such {what}") from None
        raise MissingInputError(f"{what} {path}: no such file") from None
    except OSError as exc:
        reason = {
            errno.ELOOP: "a symlink loop",
            errno.ENAMETOOLONG: "a path or name longer than the system allows",
            errno.ENOTDIR: "a part of the path is not a folder",
            errno.EACCES: "permission denied",
        }.get(exc.errno or 0, exc.strerror or str(exc))
        raise InputFileError(f"{what} {path}: cannot be read ({reason})") from None


def regular_file(
    path: str | os.PathLike, what: str = "input file", limit: int | None = None
) -> Path:
    """Check that `path` is a readable regular file of at most `limit` bytes; returns it.

    Parameters
    ----------
    path : path-like
        The file the user named (symlinks are followed).
    what : str
        What it is, for the message (``"record"``, ``"parameter file"``).
    limit : int, optional
        Largest size accepted [bytes]; default :data:`MAX_RECORD_BYTES`.

    Raises
    ------
    MissingInputError
        No such file (also a ``FileNotFoundError``).
    InputFileError
        A folder, FIFO, device or socket (or a symlink to one), a symlink loop, a path the
        system cannot resolve, or a file larger than `limit`; the message says which and
        what is allowed.

    Examples
    --------
    >>> import tempfile
    >>> folder = tempfile.mkdtemp()
    >>> regular_file(folder, "record")
    Traceback (most recent call last):
    ...
    ridecomfort_mj.io.inputs.InputFileError: record ...: is a folder, not a regular file; ...
    >>> import os
    >>> os.rmdir(folder)
    """
    name = os.fspath(path)
    limit = MAX_RECORD_BYTES if limit is None else limit
    if name == "":
        raise MissingInputError(f"{what}: an empty file name")
    st = _stat(name, what)
    kind = _kind(st.st_mode)
    if kind is not None:
        target = f" (a symlink to {os.path.realpath(name)})" if os.path.islink(name) else ""
        raise InputFileError(f"{what} {name}: is {kind}{target}, not a regular file; give a file")
    if st.st_size > limit:
        raise InputFileError(
            f"{what} {name}: {_size(st.st_size)} is larger than the {_size(limit)} allowed; "
            "cut it into parts or convert it first"
        )
    return Path(name)


def read_bytes(
    path: str | os.PathLike, what: str = "input file", limit: int | None = None
) -> bytes:
    """The bytes of a regular file of at most `limit` bytes (see :func:`regular_file`).

    Raises
    ------
    MissingInputError, InputFileError
        As :func:`regular_file`; also when the file grew past `limit` while read.
    """
    limit = MAX_RECORD_BYTES if limit is None else limit
    name = os.fspath(regular_file(path, what, limit))
    try:
        fd = os.open(name, os.O_RDONLY | os.O_NONBLOCK | os.O_CLOEXEC)
    except OSError as exc:
        raise InputFileError(f"{what} {name}: cannot be opened ({exc.strerror})") from None
    try:
        kind = _kind(os.fstat(fd).st_mode)
        if kind is not None:  # swapped between the check and the open
            raise InputFileError(f"{what} {name}: is {kind}, not a regular file; give a file")
        os.set_blocking(fd, True)
        chunks, n = [], 0
        while n <= limit:
            block = os.read(fd, min(1 << 20, limit + 1 - n))
            if not block:
                break
            chunks.append(block)
            n += len(block)
    except OSError as exc:
        raise InputFileError(f"{what} {name}: cannot be read ({exc.strerror})") from None
    finally:
        os.close(fd)
    if n > limit:
        raise InputFileError(
            f"{what} {name}: longer than the {_size(limit)} allowed; cut it into parts first"
        )
    return b"".join(chunks)


def read_text(
    path: str | os.PathLike,
    what: str = "input file",
    limit: int | None = None,
    *,
    bom: bool = True,
) -> str:
    """The UTF-8 text of a regular file (see :func:`read_bytes`).

    Parameters
    ----------
    bom : bool
        Accept (and drop) a leading UTF-8 byte-order mark; with False it is refused by
        name (TOML files: the TOML 1.0 grammar has no BOM).

    Raises
    ------
    InputFileError
        As :func:`read_bytes`; or the bytes are not UTF-8 (the byte offset is named), or a
        BOM where `bom` is False.

    Examples
    --------
    A byte-order mark is dropped, or refused by name for a TOML file:

    >>> import shutil, tempfile
    >>> from pathlib import Path
    >>> folder = Path(tempfile.mkdtemp())
    >>> import codecs
    >>> _ = (folder / "p.toml").write_bytes(codecs.BOM_UTF8 + b"kind = 'seat'")
    >>> read_text(folder / "p.toml")
    "kind = 'seat'"
    >>> read_text(folder / "p.toml", "parameter file", bom=False)
    Traceback (most recent call last):
    ...
    ridecomfort_mj.io.inputs.InputFileError: parameter file ...: starts with a UTF-8 byte-order ...
    >>> shutil.rmtree(folder)
    """
    data = read_bytes(path, what, limit)
    if data.startswith(b"\xef\xbb\xbf"):
        if not bom:
            raise InputFileError(
                f"{what} {os.fspath(path)}: starts with a UTF-8 byte-order mark (BOM), "
                "which TOML does not allow; save it as UTF-8 without BOM"
            )
        data = data[3:]
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise InputFileError(
            f"{what} {os.fspath(path)}: not a UTF-8 text file ({exc.reason} at byte {exc.start})"
        ) from None


__all__ = [
    "MAX_RECORD_BYTES",
    "MAX_SMALL_FILE_BYTES",
    "InputFileError",
    "MissingInputError",
    "read_bytes",
    "read_text",
    "regular_file",
]
