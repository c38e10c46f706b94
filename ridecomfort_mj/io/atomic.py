"""Result files: atomic writes and provenance (parameters and versions)."""

from __future__ import annotations

import contextlib
import dataclasses
import json
import os
import platform
import tempfile
from pathlib import Path

import numpy as np


def versions() -> dict[str, str]:
    """Versions of the software that produced a result."""
    import control
    import mujoco
    import scipy

    import ridecomfort_mj

    return {
        "ridecomfort_mj": ridecomfort_mj.__version__,
        "mujoco": mujoco.__version__,
        "numpy": np.__version__,
        "scipy": scipy.__version__,
        "control": control.__version__,
        "python": platform.python_version(),
    }


def json_default(o):
    """``json.dumps(default=...)`` for numpy arrays and scalars, dataclasses and paths.

    Parameters
    ----------
    o : object
        What :func:`json.dumps` could not write.

    Returns
    -------
    object
        A list (array), a Python scalar, a dict (dataclass) or a str (path).

    Raises
    ------
    TypeError
        For any other type (as :func:`json.dumps` expects).

    Examples
    --------
    >>> import json
    >>> import numpy as np
    >>> json.dumps({"z": np.array([0.5, 1.0]), "n": np.int64(3)}, default=json_default)
    '{"z": [0.5, 1.0], "n": 3}'
    """
    if isinstance(o, np.ndarray):
        return o.tolist()
    if isinstance(o, (np.floating, np.integer, np.bool_)):
        return o.item()
    if dataclasses.is_dataclass(o):
        return dataclasses.asdict(o)
    if isinstance(o, Path):
        return str(o)
    raise TypeError(f"not JSON serializable: {type(o).__name__}")


_default = json_default


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike[str], suffix: str = ".tmp"):
    """Yield a temporary path beside `path`; on success it replaces `path` (with the usual
    file mode, 0666 less the umask), on any error it is removed: written whole or not at all.

    Parameters
    ----------
    path : path-like
        The file to write; its folder is created if missing.
    suffix : str
        Suffix of the temporary file's name.

    Yields
    ------
    Path
        The temporary file to write to (in the same folder, so the replace is atomic).

    Examples
    --------
    An error while writing leaves the old file untouched and no temporary file behind:

    >>> import tempfile
    >>> from pathlib import Path
    >>> folder = Path(tempfile.mkdtemp())
    >>> _ = atomic_write_bytes(folder / "r.json", b"old")
    >>> try:
    ...     with atomic_path(folder / "r.json") as tmp:
    ...         _ = tmp.write_bytes(b"half")
    ...         raise RuntimeError("interrupted")
    ... except RuntimeError:
    ...     pass
    >>> (folder / "r.json").read_bytes(), sorted(p.name for p in folder.iterdir())
    (b'old', ['r.json'])
    >>> import shutil
    >>> shutil.rmtree(folder)
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=suffix)
    os.close(fd)
    try:
        yield Path(tmp)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # mkstemp makes 0600
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise


def atomic_write_bytes(path: str | os.PathLike[str], data: bytes) -> Path:
    """Write `data` to `path` whole or not at all (temporary file + os.replace).

    Parameters
    ----------
    path : path-like
        The file to write (replaced if it exists; its folder is created if missing).
    data : bytes
        The whole content.

    Returns
    -------
    Path
        `path`.

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> folder = Path(tempfile.mkdtemp())
    >>> p = atomic_write_bytes(folder / "sub" / "a.txt", b"abc")
    >>> p.read_bytes(), p.name
    (b'abc', 'a.txt')
    >>> import shutil
    >>> shutil.rmtree(folder)
    """
    with atomic_path(path) as tmp:
        with open(tmp, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
    return Path(path)


def atomic_write_json(path: str | Path, obj) -> Path:
    """Write `obj` as indented JSON atomically (numpy arrays and dataclasses allowed).

    Parameters
    ----------
    path : path-like
        The file to write.
    obj : object
        JSON-able, with NumPy values, dataclasses and paths converted (:func:`json_default`).

    Returns
    -------
    Path
        `path`.

    Examples
    --------
    The file reads back equal, arrays as lists:

    >>> import json, tempfile
    >>> import numpy as np
    >>> from pathlib import Path
    >>> folder = Path(tempfile.mkdtemp())
    >>> p = atomic_write_json(folder / "r.json", {"a": np.arange(3)})
    >>> json.loads(p.read_text())
    {'a': [0, 1, 2]}
    >>> import shutil
    >>> shutil.rmtree(folder)
    """
    return atomic_write_bytes(path, (json.dumps(obj, indent=2, default=_default) + "\n").encode())


def save_figure(fig, path: str | Path, dpi: int = 120) -> Path:
    """Save a matplotlib figure atomically as PNG and close it."""
    import io

    import matplotlib.pyplot as plt

    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi, bbox_inches="tight")
    plt.close(fig)
    return atomic_write_bytes(path, buf.getvalue())


def params_dict(params) -> dict:
    """A JSON-ready dict of a parameter dataclass.

    Parameters
    ----------
    params : dataclass
        Parameters (NumPy values become Python numbers and lists).

    Returns
    -------
    dict
        Its fields, nested dataclasses as dicts.

    Examples
    --------
    >>> import dataclasses
    >>> import numpy as np
    >>> @dataclasses.dataclass
    ... class P:
    ...     mass: float = 75.0  # [kg]
    ...     k: np.ndarray = dataclasses.field(default_factory=lambda: np.array([1e4, 2e4]))
    >>> params_dict(P())
    {'mass': 75.0, 'k': [10000.0, 20000.0]}
    """
    return json.loads(json.dumps(params, default=_default))
