"""The native (C) closed loop: ``closed_loop.c`` as an ``mjcb_control`` callback.

Built, cached and loaded by the machinery of :mod:`ridecomfort_mj.vehicle.native` (same
compiler flags, cache directory, naming by mujoco version and source hash, one-line
:class:`~ridecomfort_mj.vehicle.native.NativeUnavailableWarning` when it cannot be built,
``RIDECOMFORT_MJ_NATIVE=0`` to switch it off). :func:`library` returns the loaded library
or ``None``; :class:`FilterEntry` mirrors the C struct ``rc_filter``.

The two matrix-vector products go through NumPy's own ``cblas_dgemv`` (:func:`numpy_gemv`:
the scipy-openblas64 library NumPy wheels bundle), called as NumPy's matmul calls it, so
they round exactly as the Python loop's ``K @ x̂`` and ``M @ z``; a NumPy linked to another
BLAS has no such pointer and the closed loop runs in Python.
"""

from __future__ import annotations

import ctypes
from pathlib import Path

from ridecomfort_mj import native_build as _nb
from ridecomfort_mj.vehicle import native as _native

SOURCE = Path(__file__).with_name("closed_loop.c")
ABI_VERSION = 3

_P = ctypes.c_void_p
_D = ctypes.c_double
_I = ctypes.c_int
_L = ctypes.c_longlong


class FilterEntry(ctypes.Structure):
    """Mirror of ``rc_filter`` in closed_loop.c (checked against ``rc_entry_size``)."""

    _fields_ = [
        ("model", _P),
        ("data", _P),
        ("nx", _I),
        ("nw", _I),
        ("gemv", _P),
        ("M", _P),
        ("K", _P),
        ("y_eq", _P),
        ("act", _I * 3),
        ("meas", _I * 3),
        ("w_src", _P),
        ("w_idx", _P),
        ("use_applied", _I),
        ("calls_per_step", _I),
        ("nd", _I),
        ("dbuf", _P),
        ("has_pade", _I),
        ("pade_c", _D),
        ("pade_u", _D * 3),
        ("pade_f", _D * 3),
        ("has_lag", _I),
        ("lag_a", _D),
        ("lag_y", _D * 3),
        ("has_lim", _I),
        ("lim", _D * 3),
        ("push", _I),
        ("xh", _P),
        ("z", _P),
        ("calls", _L),
        ("steps", _L),
        ("n", _L),
        ("rec_xh", _P),
        ("rec_cmd", _P),
        ("rec_app", _P),
        ("gate", _I * 3),
    ]


CONTROL = ctypes.CFUNCTYPE(None, ctypes.c_void_p, ctypes.c_void_p)


def _load(path: Path):
    lib = _native.open_library(path, ABI_VERSION, FilterEntry, "ridecomfort_mj.control.native")
    lib.control = CONTROL(("rc_control", lib))  # the function pointer for set_mjcb_control
    return lib


def numpy_gemv() -> int | None:
    """Address of the ``cblas_dgemv`` (64-bit integers) NumPy's matmul uses, or None
    (:func:`ridecomfort_mj.native_build.numpy_gemv`)."""
    return _nb.numpy_gemv()


def library():
    """The loaded native closed-loop library, or ``None`` (see the module docstring)."""
    return _native.cached_library(
        SOURCE, _load, "native closed loop unavailable ({exc}); using the Python loop"
    )
