"""The native (C) ETD stepper of the passenger: ``etd.c``, a port of
:func:`ridecomfort_mj.passenger.etd.rollout_numpy`.

Built, cached and loaded by :mod:`ridecomfort_mj.native_build` (the machinery of the
tyre and closed-loop libraries: same flags, cache, naming, ABI check). :func:`library`
returns the loaded library or ``None`` (no compiler, the build failed, or
``RIDECOMFORT_MJ_NATIVE=0``; then one
:class:`~ridecomfort_mj.native_build.NativeUnavailableWarning` per process unless switched
off) and :func:`rollout` runs the loop, asking Python for the propagator of each
engagement pattern met for the first time. Its matrix-vector product is NumPy's own
``cblas_dgemv`` (:func:`ridecomfort_mj.native_build.numpy_gemv`), so the runs are
bit-identical to the NumPy loop; without that pointer there is no native path.
"""

from __future__ import annotations

import ctypes
import warnings
from pathlib import Path

import mujoco
import numpy as np

from ridecomfort_mj import native_build
from ridecomfort_mj.passenger import etd

SOURCE = Path(__file__).with_name("etd.c")
ABI_VERSION = 2

_P = ctypes.c_void_p
_L = ctypes.c_longlong
_I = ctypes.c_int


class EtdEntry(ctypes.Structure):
    """Mirror of ``rc_etd`` in etd.c (checked against ``rc_entry_size``)."""

    _fields_ = [
        ("model", _P),
        ("data", _P),
        ("n", _L),
        ("k", _L),
        ("ctrl", _P),
        ("qpos_out", _P),
        ("qvel_out", _P),
        ("sens_out", _P),
        ("h", ctypes.c_double),
        ("gemv", _P),
        ("n_one_sided", _I),
        ("one_sided", _P),
        ("n_modes", _I),
        ("mode_keys", _P),
        ("mode_P", _P),
        ("need_mode", _L),
        ("f", _P),
        ("dx", _P),
        ("n_end", _L),
        ("resume", _I),
    ]


_cache: list = []


def library():
    """The loaded native ETD library, or ``None`` (see the module docstring)."""
    if _cache:
        return _cache[0]
    lib = None
    if native_build.enabled():
        try:
            lib = native_build.open_library(
                native_build.build(SOURCE), ABI_VERSION, EtdEntry, __name__
            )
            lib.rc_etd_run.argtypes = [ctypes.POINTER(EtdEntry)]
            lib.rc_etd_run.restype = _L
            if native_build.numpy_gemv() is None:
                raise RuntimeError("NumPy's cblas_dgemv was not found")
        except (OSError, RuntimeError) as exc:
            warnings.warn(
                f"ridecomfort_mj: native ETD stepper unavailable ({exc}); using the NumPy loop",
                native_build.NativeUnavailableWarning,
                stacklevel=3,
            )
            lib = None
    _cache.append(lib)
    return lib


def rollout(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    ctrl: np.ndarray,
    P: np.ndarray | etd.Propagators,
    h: float,
    *,
    chunk: int | None = None,
    on_chunk=None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
    """:func:`ridecomfort_mj.passenger.etd.rollout_numpy` in C (same arguments, same
    results bit for bit), or ``None`` when the library is unavailable.

    With `chunk`, the C loop returns to Python every `chunk` steps and calls
    ``on_chunk(steps done)`` (warnings, progress); the steps are the same. An installed
    ``mjcb_control`` callback runs once per step, in the step's ``mj_forward`` (the closed
    loop's filter, :func:`ridecomfort_mj.control.closed_loop.run_closed_loop`)."""
    lib = library()
    if lib is None:
        return None
    n, nv = ctrl.shape[0], model.nv
    ctrl = np.ascontiguousarray(ctrl, dtype=float)
    qpos = np.empty((n, model.nq))
    qvel = np.empty((n, nv))
    sens = np.empty((n, model.nsensordata))
    f, dx = np.empty(2 * nv), np.empty(2 * nv)
    switched = isinstance(P, etd.Propagators)
    one_sided = np.ascontiguousarray(
        P.one_sided if isinstance(P, etd.Propagators) else [], dtype=np.intc
    )
    mats: list[np.ndarray] = []
    keys: list[int] = []
    if not switched:
        mats.append(np.ascontiguousarray(P, dtype=float))
        keys.append(0)
    e = EtdEntry()
    e.model, e.data = model._address, data._address
    e.n, e.k, e.h = n, 0, float(h)
    e.ctrl, e.qpos_out, e.qvel_out, e.sens_out = (
        ctrl.ctypes.data,
        qpos.ctypes.data,
        qvel.ctypes.data,
        sens.ctypes.data,
    )
    e.gemv = native_build.numpy_gemv()
    e.n_one_sided, e.one_sided = len(one_sided), one_sided.ctypes.data
    e.f, e.dx = f.ctypes.data, dx.ctypes.data
    e.resume = 0
    step = n if chunk is None else max(1, int(chunk))
    end = min(step, n)
    while True:
        key_arr = np.array(keys, dtype=np.int64)
        ptr_arr = np.array([m.ctypes.data for m in mats], dtype=np.uintp)
        e.n_modes, e.mode_keys, e.mode_P = len(keys), key_arr.ctypes.data, ptr_arr.ctypes.data
        e.n_end = end
        if lib.rc_etd_run(ctypes.byref(e)) >= end:
            if on_chunk is not None:
                on_chunk(end)
            if end >= n:
                break
            end = min(end + step, n)
            continue
        if not isinstance(P, etd.Propagators):  # pragma: no cover - the fixed key is always 0
            raise RuntimeError("ETD: no propagator for the engagement pattern")
        keys.append(int(e.need_mode))
        mats.append(P(int(e.need_mode)))
    return qpos, qvel, sens
