"""Tidy outputs: one time base, one column per signal with its unit in the name.

:func:`signal_table` turns a run into ordered columns ``"name [unit]"`` -> 1-D array, all
on one time base ``"t [s]"``: a 2-D signal becomes one column per label
(``tyre_normal_force_fl [N]``), the passenger's signals get the prefix ``passenger_``.
:func:`to_dataframe` gives the same table as a pandas DataFrame (optional extra
``tables``), :func:`write_signals` writes it as ``signals.csv`` or ``signals.parquet`` and
:func:`write_mat` as a MATLAB file with the linear model (A, B, C, D, K, L) when given.

The runs are read by their attributes, so this module (in ``io/``, below the models)
does not import them: a car run (``vehicle.CarRun``: ``t``, ``corners``,
``seat_track_acc``...), a ride-scene run (``scene.SceneRun``: ``car`` and ``passenger``),
or a passenger run (``passenger.DrivenRun``: ``t`` and ``signals``). A one-way run pairs a
car run with a passenger run (:func:`signal_table`'s ``passenger`` argument).

One time base: the one-way passenger is driven over ``[t_0, t_end]`` of the car run in
``(t_end - t_0) / dt`` steps, so it has one sample fewer than the car (the car's last
sample has no passenger value). The table keeps the samples both have (the car's last
sample is dropped) and checks that the passenger's times are the car's (to 1e-9 s).
"""

from __future__ import annotations

import importlib.util
import os
import re
from collections.abc import Mapping

import numpy as np

from ridecomfort_mj.errors import ParameterError
from ridecomfort_mj.io.atomic import atomic_path

#: Car-run fields exported, with unit and the labels of their columns.
CAR_FIELDS: Mapping[str, tuple[str, tuple[str, ...] | str | None]] = {
    "cg_acc": ("m/s^2", ("x", "y", "z")),
    "cg_vel": ("m/s", ("x", "y", "z")),
    "angvel": ("rad/s", ("x", "y", "z")),
    "angacc": ("rad/s^2", ("x", "y", "z")),
    "tyre_normal_force": ("N", "corners"),
    "tyre_fx": ("N", "corners"),
    "tyre_fy": ("N", "corners"),
    "tyre_slip": ("1", "corners"),
    "tyre_slip_angle": ("rad", "corners"),
    "suspension_travel": ("m", "corners"),
    "road_height": ("m", "corners"),
    "wheel_torque": ("N m", "corners"),
    "position": ("m", ("x", "y", "z")),
    "yaw": ("rad", None),
    "yaw_rate": ("rad/s", None),
    "speed": ("m/s", None),
    "lateral_acc": ("m/s^2", None),
    "steer": ("rad", None),
}
#: What the car-run columns mean (frames), for the JSON/MAT side files.
CAR_NOTES = {
    "cg_acc": "sprung CG, chassis frame, kinematic (no gravity)",
    "seat_track_acc": "seat-track site, chassis frame (x forward, y left, z up), kinematic",
    "suspension_travel": "compression from static equilibrium",
    "tyre_fx": "wheel frame",
    "tyre_fy": "wheel frame",
}


def passenger_unit(name: str) -> str:
    """SI unit of a passenger signal name (``passenger.DrivenRun.signals`` keys).

    Examples
    --------
    >>> [passenger_unit(n) for n in ("force_cushion", "acc_head_z", "L5S1_rotary", "L5S1_axial")]
    ['N', 'm/s^2', 'rad', 'm']
    """
    if name.startswith("force_"):
        return "N"
    if name.startswith("acc_"):
        return "m/s^2"
    if name in ("W_s", "U_s"):
        return "m/s"
    if name == "omega_p":
        return "rad/s"
    if name.endswith("_rotary") or name == "seat_track_pitch":
        return "rad"
    return "m"  # axial/shear deflections, seat compliances, muscle stretches, positions


def _column(name: str, unit: str) -> str:
    return f"{name} [{unit}]"


def _car_columns(car, n: int) -> dict[str, np.ndarray]:
    cols: dict[str, np.ndarray] = {}
    corners = tuple(car.corners)
    for name, (unit, labels) in CAR_FIELDS.items():
        a = np.asarray(getattr(car, name))[:n]
        if labels is None:
            cols[_column(name, unit)] = a
            continue
        labels = corners if labels == "corners" else labels
        if a.ndim != 2 or a.shape[1] != len(labels):
            raise ParameterError(
                f"car signal {name} has shape {a.shape}, expected (n, {len(labels)})"
            )
        for i, lab in enumerate(labels):
            cols[_column(f"{name}_{lab}", unit)] = a[:, i]
    for kind, unit in (("seat_track_acc", "m/s^2"), ("seat_track_vel", "m/s")):
        for seat, a in getattr(car, kind).items():
            for i, lab in enumerate(("x", "y", "z")):
                cols[_column(f"{kind}_{seat}_{lab}", unit)] = np.asarray(a)[:n, i]
    return cols


def signal_table(run, passenger=None, *, tol: float = 1e-9) -> dict[str, np.ndarray]:
    """Ordered columns ``"name [unit]"`` of a run on one time base (module docstring).

    Parameters
    ----------
    run : car run, scene run or passenger run
    passenger : passenger run (``t``, ``signals``), optional
        The one-way passenger driven by the car run `run`.
    tol : float
        Largest accepted difference between the car's and the passenger's times [s].
    """
    t_p: np.ndarray | None
    if hasattr(run, "car") and hasattr(run, "passenger"):  # scene run: one model, one t
        car, signals, t_p = run.car, run.passenger, np.asarray(run.t)
    elif hasattr(run, "corners"):  # car run
        car = run
        signals, t_p = (
            (None, None) if passenger is None else (passenger.signals, np.asarray(passenger.t))
        )
    elif hasattr(run, "signals"):  # passenger run alone
        car, signals, t_p = None, run.signals, np.asarray(run.t)
    else:
        raise ParameterError(
            f"cannot tabulate a {type(run).__name__}: expected a car, scene or passenger run"
        )
    t = np.asarray(car.t if car is not None else t_p, dtype=float)
    n = t.size if t_p is None else min(t.size, t_p.size)
    if t_p is not None and car is not None:
        gap = float(np.max(np.abs(t_p[:n] - t[:n]))) if n else 0.0
        if gap > tol:
            raise ParameterError(
                f"passenger and car time bases differ by {gap:.3g} s; they must "
                "share samples (same timestep and start)"
            )
    cols = {_column("t", "s"): t[:n]}
    if car is not None:
        cols.update(_car_columns(car, n))
    if signals is not None:
        for k in sorted(signals):
            cols[_column(f"passenger_{k}", passenger_unit(k))] = np.asarray(signals[k])[:n]
    for c, v in cols.items():
        if v.shape != (n,):
            raise ParameterError(f"column {c} has shape {v.shape}, the time base ({n},)")
    return cols


def to_dataframe(run, passenger=None):
    """The :func:`signal_table` of a run as a pandas DataFrame (needs the extra ``tables``)."""
    try:
        import pandas as pd
    except ImportError:
        raise ParameterError(
            "to_dataframe needs pandas: pip install 'ridecomfort_mj[tables]'"
        ) from None
    return pd.DataFrame(signal_table(run, passenger))


def write_signals(
    path: str | os.PathLike, table: Mapping[str, np.ndarray], fmt: str = "csv"
) -> str:
    """Write a table as CSV (header of column names, ``%.9g``) or Parquet; returns the path.

    Parameters
    ----------
    path : path-like
        The file (written atomically).
    table : mapping of str to (n,) array
        Columns ``"name [unit]"`` (:func:`signal_table`), all of one length.
    fmt : {"csv", "parquet"}
        The format (Parquet needs pandas and pyarrow).

    Returns
    -------
    str
        `path`.

    Raises
    ------
    ParameterError
        An unknown format, or Parquet without pandas/pyarrow.

    Examples
    --------
    Nine significant digits keep a float's value to 1e-9 relative:

    >>> import shutil, tempfile
    >>> import numpy as np
    >>> from pathlib import Path
    >>> folder = Path(tempfile.mkdtemp())
    >>> table = {"t [s]": np.array([0.0, 0.001]), "az [m/s^2]": np.array([1 / 3, -2.0])}
    >>> print(Path(write_signals(folder / "s.csv", table)).read_text(), end="")
    t [s],az [m/s^2]
    0,0.333333333
    0.001,-2
    >>> shutil.rmtree(folder)
    """
    path = os.fspath(path)
    names = list(table)
    if fmt == "csv":
        data = np.column_stack([table[c] for c in names])
        with atomic_path(path) as tmp:
            with open(tmp, "w", encoding="utf-8", newline="") as fh:
                fh.write(",".join(names) + "\n")
                np.savetxt(fh, data, delimiter=",", fmt="%.9g")
    elif fmt == "parquet":
        try:
            import pandas as pd

            if importlib.util.find_spec("pyarrow") is None:
                raise ImportError("pyarrow")
        except ImportError:
            raise ParameterError(
                "--export parquet needs pandas and pyarrow: pip install 'ridecomfort_mj[tables]'"
            ) from None
        with atomic_path(path) as tmp:
            pd.DataFrame(dict(table)).to_parquet(tmp, index=False)
    else:
        raise ParameterError(f"unknown signal format {fmt!r}; allowed: csv, parquet")
    return path


def matlab_name(column: str) -> str:
    """A MATLAB identifier for a column name: ``"cg_acc_x [m/s^2]"`` -> ``"cg_acc_x"``.

    Examples
    --------
    The unit is dropped, other characters become ``_`` and a name must start with a letter:

    >>> matlab_name("cg_acc_x [m/s^2]"), matlab_name("1st-mode [Hz]")
    ('cg_acc_x', 's_1st_mode')
    """
    base = column.split(" [", 1)[0]
    name = re.sub(r"[^A-Za-z0-9_]", "_", base)
    return name if name[:1].isalpha() else f"s_{name}"


def write_mat(
    path: str | os.PathLike,
    table: Mapping[str, np.ndarray],
    *,
    linear_model: Mapping | None = None,
    meta: Mapping | None = None,
) -> str:
    """MATLAB v5 file: struct ``signals`` (one field per column, column vectors), struct
    ``units`` (same fields, unit strings), and, when given, the linear model's matrices
    ``A``, ``B``, ``C``, ``D``, ``K``, ``L`` with ``dt`` and the state/input/output names."""
    import scipy.io

    signals, units = {}, {}
    for col, v in table.items():
        key = matlab_name(col)
        if key in signals:
            raise ParameterError(f"two columns map to the MATLAB name {key!r}")
        signals[key] = np.asarray(v, float).reshape(-1, 1)
        units[key] = col.split(" [", 1)[1].rstrip("]") if " [" in col else ""
    doc = {"signals": signals, "units": units}
    if linear_model is not None:
        for k, v in linear_model.items():
            doc[k] = np.asarray(v, dtype=object) if isinstance(v, (list, tuple)) else v
    if meta:
        doc["meta"] = {matlab_name(k): str(v) for k, v in meta.items()}
    with atomic_path(path, suffix=".tmp.mat") as tmp:
        scipy.io.savemat(tmp, doc, long_field_names=True, do_compression=True)
    return os.fspath(path)
