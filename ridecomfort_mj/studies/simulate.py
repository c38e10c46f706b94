"""One full-car run over a road (Chapter 3 of the spec), rated at the seat it simulated.

:func:`run` drives the car (``mode="car"``), the car with the passenger in one two-way
coupled model (``"scene"``) or the car and then the passenger driven by its seat motion
(``"one-way"``, the dissertation's way), checks plausibility and returns a
:class:`SimulateResult`: the numbers of ``summary.json`` (SI units), with

* :meth:`SimulateResult.write_files` - ``signals.npz`` (every recorded time history on
  one time base), ``run.json`` + ``run.npz`` (what ``ridecomfort render DIR`` rebuilds the
  model from), the ``--export`` files (``signals.csv|parquet|mat``) and the copies of the
  parameter files;
* :meth:`SimulateResult.plot` - the PNG plots (:mod:`ridecomfort_mj.plotting.simulate`);
* :meth:`SimulateResult.summary` - the one-screen console summary.

All physics lives in :mod:`ridecomfort_mj.vehicle`, :mod:`ridecomfort_mj.scene` and
:mod:`ridecomfort_mj.passenger`; this module orchestrates and summarizes.
"""

from __future__ import annotations

import dataclasses
import io
import json
import math
import types
from collections.abc import Mapping
from pathlib import Path
from typing import Any, ClassVar

import numpy as np

from ridecomfort_mj import control, passenger, plausibility, scene, vehicle
from ridecomfort_mj import road as road_mod
from ridecomfort_mj.errors import ParameterError
from ridecomfort_mj.io import atomic_write_bytes, export, versions
from ridecomfort_mj.io.atomic import json_default
from ridecomfort_mj.metrics import locations, passenger_response, record_evaluation
from ridecomfort_mj.parameter_files import (
    ParameterChoice,
    copy_parameter_files,
    parameter_record,
)
from ridecomfort_mj.passenger.model import neck_setting
from ridecomfort_mj.plotting import simulate as plots
from ridecomfort_mj.progress import ProgressCallback
from ridecomfort_mj.results import Result, side, value
from ridecomfort_mj.settings import check as check_settings
from ridecomfort_mj.settings import setting

#: Largest speed [m/s]. assumed: 100 m/s = 360 km/h, above any road car; the ISO 8608
#: roads and the Dugoff tyres describe road driving, and a faster run only builds a road
#: of speed x duration metres.
SPEED_MAX = 100.0

#: Shortest duration [s]: ten steps of the 1 ms car timestep (a run needs samples).
DURATION_MIN = 0.01

#: Largest |steer step| [deg]: the steer actuators' ctrlrange +-0.6 rad (mjcf/car/car.xml).
STEER_MAX_DEG = math.degrees(0.6)

#: Peak memory per simulated second [bytes], by mode. Measured as the slope of the peak
#: resident set size (``/usr/bin/time -f %M``) of ``ridecomfort simulate --no-plots`` over
#: durations of 2 and 30 s (car) and 1 and 4 s (scene, one-way) on ridecomfort_mj 0.1.0,
#: MuJoCo 3: every step keeps qpos, sensors, body positions and tyre states, then derived
#: arrays (the road at 25 m/s is ~1 % of it); rounded up.
BYTES_PER_SECOND = {
    "car": 2.2e6,
    "scene": 5.0e6,
    "one-way": 3.8e6,
}  # 2.13e6, 4.90e6, 3.67e6 measured

#: Peak memory of the road profile per metre [bytes] (``tracemalloc`` of ``road.make`` over
#: 100 km): ISO 8608 classes 1750 (dx 5 cm, FFT synthesis), bump 4100 (dx 1 cm), flat 660.
ROAD_BYTES_PER_METRE = {"iso": 1.8e3, "bump": 4.2e3, "flat": 0.7e3}

#: Resident memory of the process before the run [bytes] (measured: 171 MB for car 2 s).
BASE_BYTES = 2.5e8

#: Start transient left out of the comfort metrics and ARC [s] (as the demo; assumed).
T_START = 1.0

#: Where a result folder keeps the copies of the parameter files it was run with.

MODES = ("scene", "one-way", "car")

_atomic_write = atomic_write_bytes  # every file this module writes goes through it


def memory_estimate(cfg, road_length: float) -> float:
    """Peak memory a run needs [bytes] (see :data:`BYTES_PER_SECOND`).

    Parameters
    ----------
    cfg : SimulateConfig or any object with ``road``, ``mode`` and ``duration`` [s]
    road_length : float
        Length of the road profile [m].

    Returns
    -------
    float
        Bytes.

    Examples
    --------
    >>> import types
    >>> cfg = types.SimpleNamespace(road="A", mode="car", duration=10.0)
    >>> memory_estimate(cfg, 0.0) == BASE_BYTES + 10.0 * BYTES_PER_SECOND["car"]
    True
    """
    spec = str(cfg.road).strip().lower()
    kind = "bump" if spec == "bump" else "flat" if spec == "flat" else "iso"
    kind = "csv" if spec.endswith(".csv") else kind
    road = ROAD_BYTES_PER_METRE.get(kind, 0.0) * road_length
    return BASE_BYTES + road + BYTES_PER_SECOND[cfg.mode] * cfg.duration


def available_memory() -> float | None:
    """``MemAvailable`` of ``/proc/meminfo`` [bytes] (None where there is none)."""
    try:
        with open("/proc/meminfo") as fh:
            for line in fh:
                if line.startswith("MemAvailable:"):
                    return float(line.split()[1]) * 1024.0
    except OSError:  # pragma: no cover - not Linux
        pass
    return None


def check_memory(cfg) -> None:
    """ParameterError if the run would need more memory than is available."""
    need = memory_estimate(cfg, vehicle.required_road_length(cfg.speed, cfg.duration))
    have = available_memory()
    if have is not None and need > have:
        raise ParameterError(
            f"this run would need about {need / 1e9:.3g} GB of memory ({cfg.mode} mode, "
            f"{cfg.duration:g} s at {cfg.speed:g} m/s) but {have / 1e9:.3g} GB are available; "
            f"shorten --duration or lower --speed"
        )


@dataclasses.dataclass(frozen=True)
class SimulateConfig:
    """What one ``simulate`` run drives; :func:`run` checks it.

    Each field with a setting is the ``simulate`` option of its name (its doc, unit and
    range: :func:`ridecomfort_mj.settings.describe`). ``vehicle``, ``seat_params``,
    ``passenger``: the parameters (Table 13; Tables 5 and 9; the passenger of the scene and
    one-way modes), from a :class:`~ridecomfort_mj.parameter_files.ParameterChoice` with
    :meth:`with_parameters`; ``parameter_files``: the parameter files by kind (copied into
    the result folder); ``arguments``: the command's arguments, recorded as they are.

    Examples
    --------
    >>> from ridecomfort_mj.settings import check
    >>> check(SimulateConfig(speed=150.0))  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ridecomfort_mj.errors.ParameterError: speed must be a finite number >= 0 m/s and <= 100 ...
    """

    road: str = setting(
        "A",
        metavar="A..H|bump|flat|FILE.csv",
        doc="ISO 8608 class A-H, 'bump', 'flat' or a CSV 'x, z_left, z_right' [m]",
    )
    road_coherence: str = setting(
        "independent",
        choices=("independent", "isotropic"),
        doc="left/right tracks of an ISO 8608 road: independent (as the spec) or coherent "
        "by the isotropic-surface model (Kamash & Robson 1978; road.isotropic_coherence)",
    )
    speed: float = setting(25.0, unit="m/s", lo=0.0, hi=SPEED_MAX, doc="initial speed")
    duration: float = setting(10.0, unit="s", lo=DURATION_MIN, doc="simulated time")
    seed: int = setting(0, lo=0, old="--road-seed", doc="random-road seed")
    steer_step_deg: float = setting(
        0.0,
        unit="deg",
        lo=-STEER_MAX_DEG,
        hi=STEER_MAX_DEG,
        metavar="DEG",
        doc="front steer step applied at --steer-step-time",
    )
    steer_step_time: float = setting(
        1.0, unit="s", lo=0.0, metavar="S", doc="time of the steer step (Sec. 3.13)"
    )
    speed_hold: bool = setting(
        False, doc="hold the initial speed with a PI controller on the wheel torques"
    )
    seat: str = setting(
        "rr",
        doc="seat track to report (and, in the scene and one-way modes, where the passenger "
        "sits): " + ", ".join(vehicle.SEATS),
    )
    mode: str = setting(
        "scene",
        choices=MODES,
        doc="scene: car + seat + passenger in one model, two-way coupled; one-way: the car "
        "alone, its seat motion then drives the passenger-only model (the dissertation's "
        "way); car: the car alone",
    )
    export: tuple[str, ...] = setting(
        (),
        append=True,
        choices=("csv", "parquet", "mat"),
        doc="also write signals.csv / signals.parquet (units in the column names) or "
        "signals.mat (signals and the linear model A, B, C, D, K, L); repeat for several",
    )
    strict: bool = setting(False, doc="fail (exit 1, nothing written) on a plausibility warning")
    neck_deflection: str = neck_setting()
    plots: bool = setting(True, flag="--no-plots", old="--no-plot", doc="skip the PNG plots")
    vehicle: vehicle.VehicleParameters = dataclasses.field(
        default_factory=vehicle.VehicleParameters
    )
    seat_params: Any = None
    passenger: Any = None  # PassengerParameters (scene, one-way)
    parameter_files: Mapping[str, Any] = dataclasses.field(default_factory=dict)
    arguments: Mapping[str, Any] = dataclasses.field(default_factory=dict)

    def with_parameters(self, choice: ParameterChoice) -> SimulateConfig:
        """This run with the vehicle, seat and passenger `choice` names (files or presets;
        no passenger in the car mode) and its parameter files recorded.

        Parameters
        ----------
        choice : ParameterChoice

        Returns
        -------
        SimulateConfig

        Raises
        ------
        ParameterError
            A missing or bad parameter file, an unknown preset.
        """
        return dataclasses.replace(
            self,
            vehicle=choice.vehicle_parameters(),
            seat_params=choice.seat(),
            passenger=None if self.mode == "car" else choice.passenger_parameters(),
            parameter_files=choice.sources(),
        )

    def __post_init__(self):
        if self.mode not in MODES:
            raise ParameterError(f"unknown mode {self.mode!r}; allowed: {', '.join(MODES)}")
        if self.seat not in vehicle.SEATS:
            raise ParameterError(f"unknown seat {self.seat!r}; allowed: {', '.join(vehicle.SEATS)}")


def summarize(res, seat: str) -> dict:
    """Summary values of a :class:`ridecomfort_mj.vehicle.CarRun` (SI units).

    Parameters
    ----------
    res : ridecomfort_mj.vehicle.CarRun
    seat : str
        The seat track whose accelerations are summarized.

    Returns
    -------
    dict
        r.m.s. and extreme values with their ``units``.
    """

    def rms(x):
        return float(np.sqrt(np.mean(np.square(x))))

    acc = res.seat_track_acc[seat]
    corners = res.corners
    return {
        "cg_heave_acc_rms": rms(res.cg_heave_acc),
        "seat": seat,
        "seat_track_acc_rms": {"x": rms(acc[:, 0]), "y": rms(acc[:, 1]), "z": rms(acc[:, 2])},
        "tyre_normal_force_min": dict(zip(corners, res.tyre_normal_force.min(0).tolist())),
        "tyre_normal_force_max": dict(zip(corners, res.tyre_normal_force.max(0).tolist())),
        "suspension_travel_min": dict(zip(corners, res.suspension_travel.min(0).tolist())),
        "suspension_travel_max": dict(zip(corners, res.suspension_travel.max(0).tolist())),
        "yaw_rate_final": float(res.yaw_rate[-1]),
        "lateral_acc_final": float(res.lateral_acc[-1]),
        "speed_final": float(res.speed[-1]),
        "units": {
            "cg_heave_acc_rms": "m/s^2 (sprung CG, chassis z, whole run)",
            "seat_track_acc_rms": "m/s^2 (chassis axes, kinematic, whole run)",
            "tyre_normal_force_min/max": "N",
            "suspension_travel_min/max": "m (compression from static equilibrium)",
            "yaw_rate_final": "rad/s",
            "lateral_acc_final": "m/s^2",
            "speed_final": "m/s",
        },
    }


def passenger_summary(sig: Mapping[str, Any]) -> dict:
    """R.m.s. of the passenger's dynamic disc deflections and seat accelerations (SI).

    Parameters
    ----------
    sig : mapping
        The passenger's signals (``passenger.DEFLECTIONS``, ``acc_*``, ``force_*``).

    Returns
    -------
    dict
        ``deflection_rms``, ``acc_rms`` (about the run mean), ``seat_contact_force_min``.
    """

    def rms0(x):
        x = np.asarray(x)
        return float(np.sqrt(np.mean((x - x.mean()) ** 2)))

    return {
        "deflection_rms": {k: rms0(sig[k]) for k in passenger.DEFLECTIONS},
        "acc_rms": {k: rms0(sig[k]) for k in sig if k.startswith("acc_")},
        "seat_contact_force_min": {
            k: float(np.min(sig[f"force_{k}"]))
            for k in ("cushion", "backrest_lumbar", "backrest_thorax")
        },
        "units": {
            "deflection_rms": "m or rad, about the run mean",
            "acc_rms": "m/s^2, passenger frame (x posterior, z up), kinematic",
            "seat_contact_force_min": "N",
        },
    }


def seat_surface_channels(view, seat: str) -> dict[str, np.ndarray]:
    """ISO 2631-1 seat-surface accelerations [m/s²] in the ISO basicentric axes of the
    seated person: x forward (= passenger −x), y left, z up. x and z are the hip-cushion
    mass (the seat surface under the buttocks); y, which the sagittal passenger model does
    not have, is the seat track's lateral acceleration (chassis y, assumed). `view`: a
    scene run or anything with ``.passenger`` and ``.car.seat_track_acc``."""
    p = view.passenger
    return {
        "ax": -p["acc_cushion_x"],
        "ay": view.car.seat_track_acc[seat][:, 1],
        "az": p["acc_cushion_z"],
    }


def seat_comfort(res, pas, seat: str, n: int) -> dict:
    """Comfort metrics at the simulated seat over t >= :data:`T_START`.

    With a passenger: the seat pad is the hip-cushion mass (:func:`seat_surface_channels`)
    and the seat track the floor (SEAT %). Car alone: the seat track is rated as the seat
    pad (a rigid seat).

    Parameters
    ----------
    res : ridecomfort_mj.vehicle.CarRun
    pas : mapping or None
        The passenger's signals on the car's time base (None: car alone).
    seat : str
    n : int
        Samples of the common time base.

    Returns
    -------
    dict
        ``where``, ``t_start``, ``seat_pad`` and ``seat`` metrics with ``units``, or
        ``{"skipped": reason}`` for a run too short to rate.
    """
    t = res.t[:n]
    sel = t >= t[0] + T_START - 0.5 * res.dt  # half a sample: t is accumulated in floats
    if np.count_nonzero(sel) * res.dt < 1.0 - 1e-9:
        return {
            "skipped": f"the run is shorter than {T_START + 1:g} s (t_start {T_START:g} s + "
            "the 1 s ISO 2631-1 running r.m.s.)"
        }
    track = np.asarray(res.seat_track_acc[seat])[:n]
    floor = {f"floor_a{a}": track[:, i] for i, a in enumerate("xyz")}
    if pas is not None:
        view = types.SimpleNamespace(
            passenger=pas, car=types.SimpleNamespace(seat_track_acc={seat: track})
        )
        ch = {**seat_surface_channels(view, seat), **floor}
        where = "seat pad = hip-cushion mass (x, z), seat-track y; floor = seat track " + seat
    else:
        ch = {k[len("floor_") :]: v for k, v in floor.items()}
        where = f"seat track {seat} rated as the seat pad (car alone: rigid seat)"
    ev = locations.evaluate_locations(t[sel], {k: np.asarray(v)[sel] for k, v in ch.items()})
    m = ev.metrics
    return {
        "where": where,
        "t_start": T_START,
        "seat_pad": m["seat_pad"],
        "seat": m["seat"],
        "units": {
            "a_w_rms": "m/s^2",
            "vdv": "m/s^1.75",
            "absorbed_power_w": "W",
            "seat_rms_percent": "%",
        },
    }


def arc_summary(t, pas, q0) -> dict:
    """ARC (Eq. 84) and the disc deflections about `q0` over t >= :data:`T_START`
    (``passenger_response.arc_summary``), or ``{"skipped": reason}``."""
    if t.size < 2 or t[-1] - t[0] <= T_START:
        return {"skipped": f"the run is not longer than t_start = {T_START:g} s"}
    summary, _ = passenger_response.arc_summary(t, pas, q0, t_start=T_START)
    summary["q0"] = dict(q0)
    return summary


def linear_model(pm) -> dict:
    """A, B, C, D of the passenger's linearization and the LQR / Kalman gains K, L
    (``control.design``, discrete), with names and the sample time, for MATLAB."""
    d = control.design(pm)
    sys = d.subsystem.sys
    return {
        "A": sys.A,
        "B": sys.B,
        "C": sys.C,
        "D": sys.D,
        "K": d.lqr.K,
        "L": d.kalman.L,
        "C_measure": d.subsystem.C_measure,
        "dt": d.dt,
        "state_names": list(sys.state_labels),
        "input_names": list(sys.input_labels),
        "output_names": list(sys.output_labels),
        "note": "x[k+1] = A x[k] + B u[k], y = C x + D u; u_c = -K x_hat; x_hat[k+1] = "
        "A x_hat + B u + L (y_m - C_measure x_hat) (control.design, Eq. 85-89)",
    }


def summary_lines(s: Mapping) -> list[str]:
    """A one-screen summary of a simulate summary dict (``SimulateResult.to_dict()``)."""
    acc = s["seat_track_acc_rms"]
    lines = [
        f"{s['road']}, {s['mode']} mode, {s['arguments']['speed']:g} m/s for "
        f"{s['arguments']['duration']:g} s ({s['n_samples']} samples at {s['timestep']:g} s)",
        f"CG heave acc. r.m.s. {s['cg_heave_acc_rms']:.4g} m/s^2; seat track {s['seat']} "
        f"r.m.s. x {acc['x']:.4g}, y {acc['y']:.4g}, z {acc['z']:.4g} m/s^2",
        f"tyre normal force min {min(s['tyre_normal_force_min'].values()):.0f} N; final speed "
        f"{s['speed_final']:.3g} m/s, yaw rate {s['yaw_rate_final']:.3g} rad/s",
    ]
    c = s["comfort"]
    if "skipped" in c:
        lines.append(f"comfort: skipped ({c['skipped']})")
    else:
        m = c["seat_pad"]
        aw = ", ".join(f"{k[1]} {v['a_w_rms']:.4g}" for k, v in m["per_axis"].items())
        lines.append(
            f"seat pad a_w r.m.s. [m/s^2]: {aw}; a_v {m['a_v_comfort']:.4g} m/s^2 "
            f"({' / '.join(m['comfort_reaction'])})"
        )
        seat_z = c["seat"].get("z", {}).get("seat_rms_percent")
        lines.append(
            f"BS 6841 VDV {m['bs6841_vdv']:.4g} m/s^1.75; VDI 2057:1987 K {m['vdi2057_k']:.4g}; "
            f"absorbed power {m['absorbed_power_w']:.4g} W"
            + (f"; SEAT z {seat_z:.1f} %" if seat_z is not None else "")
        )
        lines += record_evaluation.exposure_lines(m)
    contacts = (s.get("passenger") or {}).get("seat_contacts", {})
    if contacts:
        lines.append(
            "seat contacts (static N, contact %, min N): "
            + "; ".join(
                f"{k.removeprefix('backrest_')} {v['static_force_N']:.4g}, "
                f"{100 * v['contact_share']:.1f} %, {v['min_force_N']:.4g}"
                for k, v in contacts.items()
            )
        )
        for v in contacts.values():
            if v["actuator_through_air_share"] > 0.0:
                lines.append(
                    f"{v['actuator']} acts through air {100 * v['actuator_through_air_share']:.1f} "
                    f"% of the time (pulls {100 * v['actuator_pull_through_air_share']:.1f} %)"
                )
    a = s.get("arc")
    if a is not None:
        lines.append(
            "ARC: skipped (" + a["skipped"] + ")"
            if "skipped" in a
            else f"ARC (Eq. 84) {a['arc_eq84']:.4g} s over {a['duration']:.3g} s after "
            f"{a['t_start']:g} s; L4L5 shear r.m.s. "
            f"{a['deflection_rms']['L4L5_shear'] * 1e3:.4g} mm"
        )
    return lines


@dataclasses.dataclass(frozen=True, eq=False)
class SimulateResult(Result):
    """``summary.json`` of one simulate run (the keys it has always had; SI units).

    The recorded runs travel with the result (``runs``, not written to JSON): what
    :meth:`write_files` and :meth:`plot` need. A result read back with :meth:`from_json`
    has the numbers only.

    Every field is written under its own name in ``summary.json`` except ``unit_notes``
    (key ``"units"``); ``passenger``, ``arc`` and ``plots`` are left out when None.
    Corner dicts have the keys ``fl``, ``fr``, ``rl``, ``rr``.

    Attributes
    ----------
    cg_heave_acc_rms : float
        R.m.s. heave acceleration of the sprung mass's centre of gravity, chassis z, whole
        run [m/s^2].
    seat : {"fl", "fr", "rl", "rr"}
        The seat track rated.
    seat_track_acc_rms : dict of str to float
        R.m.s. seat-track acceleration ``x``, ``y``, ``z`` in chassis axes, whole run
        [m/s^2].
    tyre_normal_force_min, tyre_normal_force_max : dict of str to float
        Extreme tyre normal force per corner [N] (0 = contact lost).
    suspension_travel_min, suspension_travel_max : dict of str to float
        Extreme suspension travel per corner, compression from static equilibrium
        positive [m].
    yaw_rate_final : float
        Yaw rate at the end [rad/s].
    lateral_acc_final : float
        Lateral acceleration at the end [m/s^2].
    speed_final : float
        Forward speed at the end [m/s].
    unit_notes : dict of str to str
        What each unit means (JSON key ``"units"``).
    plausibility_warnings : list of dict
        The implausible values found in the car and passenger runs.
    road : str
        The road's name (class, seed, coherence).
    arguments : dict
        The command's arguments as given (a library call: road, speed, duration, seed).
    parameters : dict
        The vehicle parameters (Table 13 or ``--vehicle``), SI.
    parameter_files : dict
        The parameter files used, their copies and their values.
    seat_track_positions : dict
        The seat tracks' positions in the chassis frame [m].
    timestep : float
        The car's integration step [s].
    start_position : float
        The car's starting position along the road [m].
    versions : dict of str to str
        Versions of the code and its dependencies.
    mode : str
        One of :data:`MODES`.
    n_samples : int
        Samples recorded.
    passenger : dict or None
        The passenger's r.m.s. disc deflections [m, rad] and accelerations [m/s^2], seat
        contact forces [N], preset and pads (scene and one-way modes only).
    comfort : dict
        ISO 2631-1, BS 6841 and VDI 2057 readings over t >= 1 s (:func:`seat_comfort`).
    arc : dict or None
        The passenger's ARC, Eq. 84 [s] (with a passenger only).
    plots : list of str or None
        The plots' file names.
    """

    json_name: ClassVar[str] = "summary.json"

    cg_heave_acc_rms: float = value(unit="m/s^2", doc="sprung CG heave, whole run")
    seat: str = value(doc="seat track rated (fl, fr, rl, rr)")
    seat_track_acc_rms: dict[str, float] = value(unit="m/s^2", doc="x, y, z, whole run")
    tyre_normal_force_min: dict[str, float] = value(unit="N")
    tyre_normal_force_max: dict[str, float] = value(unit="N")
    suspension_travel_min: dict[str, float] = value(unit="m")
    suspension_travel_max: dict[str, float] = value(unit="m")
    yaw_rate_final: float = value(unit="rad/s")
    lateral_acc_final: float = value(unit="m/s^2")
    speed_final: float = value(unit="m/s")
    unit_notes: dict[str, str] = value(key="units", doc="what each unit means")
    plausibility_warnings: list[Any] = value()
    road: str = value()
    arguments: dict[str, Any] = value(doc="the command's arguments")
    parameters: dict[str, Any] = value(doc="the vehicle parameters (Table 13 or --vehicle)")
    parameter_files: dict[str, Any] = value()
    seat_track_positions: dict[str, Any] = value(unit="m")
    timestep: float = value(unit="s")
    start_position: float = value(unit="m")
    versions: dict[str, str] = value()
    mode: str = value()
    n_samples: int = value(unit="1")
    passenger: dict[str, Any] | None = value(
        default=None, omit_none=True, doc="scene and one-way only"
    )
    comfort: dict[str, Any] = value(default=None, doc="ISO 2631-1 etc. over t >= 1 s")
    arc: dict[str, Any] | None = value(
        default=None, omit_none=True, unit="s", doc="Eq. 84, with a passenger"
    )
    plots: list[str] | None = value(default=None, omit_none=True)

    recorded: Any = side(
        "the runs (and videos) this result was made from; None when read from JSON"
    )

    @property
    def runs(self) -> Any:
        """The recorded runs (ParameterError on a result read from JSON)."""
        runs = self.recorded
        if runs is None:
            raise ParameterError("this simulate result was read from JSON: it has no runs")
        return runs

    def summary(self) -> str:
        """The one-screen console summary."""
        return "\n".join(summary_lines(self.to_dict()))

    def warning_lines(self) -> list[str]:
        """The plausibility warnings, one line each."""
        return plausibility.lines(self.runs.warnings)

    def plot(self, folder: str | Path) -> list[Path]:
        """The PNG plots (:func:`ridecomfort_mj.plotting.simulate.plot_run`)."""
        return plots.plot_run(self.runs.car, self.seat, Path(folder))

    def write_files(self, folder: str | Path) -> list[Path]:
        """signals.npz, run.json + run.npz, the ``export`` files and the parameter copies."""
        r, folder = self.runs, Path(folder)
        buf = io.BytesIO()
        np.savez_compressed(buf, **r.signals)
        written = [_atomic_write(folder / "signals.npz", buf.getvalue())]
        # what `ridecomfort render DIR` needs: the configuration that rebuilds the model
        if self.mode == "scene":
            scene.save_scene_run(folder, r.scene, r.scene_run, road_spec=r.road_spec, signals={})
        elif self.mode == "one-way":
            scene.save_one_way_run(
                folder, r.pm, r.car, r.driven, seat=self.seat, road_spec=r.road_spec
            )
        else:
            scene.save_car_run(folder, r.car, road_spec=r.road_spec)
        written += [folder / "run.json", folder / "run.npz"]
        for fmt in dict.fromkeys(r.config.export):
            if fmt in ("csv", "parquet"):
                export.write_signals(folder / f"signals.{fmt}", r.table, fmt)
            else:
                export.write_mat(
                    folder / "signals.mat",
                    r.table,
                    linear_model=None if r.pm is None else linear_model(r.pm),
                    meta={"road": self.road, "mode": self.mode, "seat": self.seat},
                )
            written.append(folder / f"signals.{fmt}")
        return written + copy_parameter_files(r.config.parameter_files, folder)


def _signals(res, pas_n, mode: str, n: int) -> dict[str, np.ndarray]:
    """The arrays of signals.npz, one sample per ``t`` (n samples)."""
    signals: dict[str, Any] = {
        k: getattr(res, k)
        for k in (
            "t cg_acc cg_heave_acc angvel tyre_normal_force tyre_fx tyre_fy suspension_travel "
            "road_height position yaw_rate lateral_acc speed steer"
        ).split()
    }
    for s in vehicle.SEATS:
        signals[f"seat_track_acc_{s}"] = res.seat_track_acc[s]
        signals[f"seat_track_vel_{s}"] = res.seat_track_vel[s]
    if pas_n is not None:
        signals.update({f"passenger_{k}": v for k, v in pas_n.items()})
        if mode == "scene":
            signals["qpos"] = res.qpos
    signals = {k: np.asarray(v)[:n] for k, v in signals.items()}
    signals["corners"] = np.array(res.corners)
    return signals


def run(
    cfg: SimulateConfig,
    progress: ProgressCallback | None = None,
    passenger_progress: ProgressCallback | None = None,
) -> SimulateResult:
    """Drive the run of `cfg` and summarize it.

    Parameters
    ----------
    cfg : SimulateConfig
    progress : callable, optional
        ``progress(done, total, what)`` of the car's (or the scene's) steps.
    passenger_progress : callable, optional
        The same for the passenger run of the one-way mode.

    Returns
    -------
    SimulateResult
        With its runs (for ``write_files`` and ``plot``).

    Raises
    ------
    ParameterError
        A setting out of range, a bad road / coherence pair; with ``cfg.strict``, a
        plausibility warning.
    """
    check_settings(cfg)
    params = cfg.vehicle
    length = vehicle.required_road_length(cfg.speed, cfg.duration, params)
    road_kw = {}
    if cfg.road_coherence != "independent":
        if str(cfg.road).strip().upper() not in road_mod.ISO8608_CLASSES:
            raise ParameterError(
                f"--road-coherence {cfg.road_coherence} applies to ISO 8608 roads "
                f"(A..H) only, not to --road {cfg.road}"
            )
        road_kw["coherence"] = cfg.road_coherence
    rd = road_mod.make(cfg.road, length, seed=cfg.seed, **road_kw)
    steer = None
    if cfg.steer_step_deg:
        steer = vehicle.steer_step(math.radians(cfg.steer_step_deg), cfg.steer_step_time)
    x0 = max(0.0, float(rd.x[0]) + params.b + 1.0)  # rear wheels on the profile
    kw: dict[str, Any] = dict(
        speed=cfg.speed, duration=cfg.duration, steer=steer, speed_hold=cfg.speed_hold, x0=x0
    )
    pas = pm = sc = sr = driven_full = table_passenger = None
    table_run: scene.SceneRun | vehicle.CarRun
    if cfg.mode == "scene":
        pm = passenger.load(cfg.passenger)
        sc = scene.build_scene(pm, vparams=params, seat=cfg.seat, visual=False)
        sr = scene.run_scene(sc, rd, progress=progress, **kw)
        res, pas = sr.car, sr.passenger
        table_run = sr
    else:
        res = table_run = vehicle.run(rd, params=params, progress=progress, **kw)
        if cfg.mode == "one-way":
            pm = passenger.load(cfg.passenger)
            # the passenger may step finer than the car (0.5 ms for the initial set):
            # its samples at the car's sample times, so every signal shares one time base
            driven_full = scene.run_one_way(pm, res, cfg.seat, progress=passenger_progress)
            table_passenger = driven_full.on_time_base(res.dt)
            pas = table_passenger.signals
    table = export.signal_table(table_run, table_passenger)
    n = table["t [s]"].size  # one time base: the samples car and passenger both have

    warnings = []
    if pas is not None:  # a folded spine is a failed run (exit 1), not a warning
        assert pm is not None  # loaded with every passenger run
        warnings += plausibility.check_passenger_run(
            pas, pm.q0, f"the passenger run ({cfg.mode}, road {rd.name})"
        )
    warnings = plausibility.check_car_run(res, cfg.seat) + warnings
    plausibility.raise_if_strict(warnings, cfg.strict, "the run")
    s = summarize(res, cfg.seat)
    # the command's arguments as given; a library call records the run's own settings
    arguments = cfg.arguments or {k: getattr(cfg, k) for k in ("road", "speed", "duration", "seed")}
    used: dict[str, Any] = {"vehicle": params}
    if cfg.mode != "car":
        used["seat"] = cfg.seat_params
    s.update(
        plausibility_warnings=[w.to_json() for w in warnings],
        road=rd.name,
        arguments={k: str(v) if isinstance(v, Path) else v for k, v in arguments.items()},
        parameters=dataclasses.asdict(params),
        parameter_files=parameter_record(cfg.parameter_files, used),
        seat_track_positions=dataclasses.asdict(res.seats),
        timestep=res.dt,
        start_position=x0,
        versions=versions(),
        mode=cfg.mode,
        n_samples=n,
    )
    pas_n = None if pas is None else {k: np.asarray(v)[:n] for k, v in pas.items()}
    if pas_n is not None:  # the neck read as --neck-deflection in every passenger output
        assert pm is not None and pm.equilibrium is not None  # loaded with every passenger run
        pas_neck, q0_neck = passenger.neck_deflections(pm.model, pas_n, pm.q0, cfg.neck_deflection)
        s["passenger"] = {
            **passenger_summary(pas_neck),
            "neck_deflection": cfg.neck_deflection,
            "preset": passenger.preset_name(pm.params),
            "backrest_pads": passenger.backrest_record(pm),
            "seat_contacts": passenger.contact_summary(pas_n, pm.equilibrium.forces),
        }
    s["comfort"] = seat_comfort(res, pas_n, cfg.seat, n)
    if pas_n is not None:
        s["arc"] = {
            **arc_summary(res.t[:n], pas_neck, q0_neck),
            "neck_deflection": cfg.neck_deflection,
        }
    if cfg.plots:
        s["plots"] = plots.plot_names(cfg.seat)
    result = SimulateResult.from_dict(_json_ready(s))
    road_spec = {"spec": str(cfg.road), "length": length, "seed": cfg.seed, **road_kw}
    runs = types.SimpleNamespace(
        config=cfg,
        car=res,
        scene=sc,
        scene_run=sr,
        pm=pm,
        driven=driven_full,
        table=table,
        signals=_signals(res, pas_n, cfg.mode, n),
        road_spec=road_spec,
        warnings=warnings,
    )
    result = dataclasses.replace(result, recorded=runs)
    return result


def _json_ready(d: dict) -> dict:
    """`d` as JSON gives it back (tuples as lists, numpy scalars as Python numbers), so the
    result equals the one read from its file."""
    return json.loads(json.dumps(d, default=json_default))


__all__ = [
    "SimulateConfig",
    "SimulateResult",
    "arc_summary",
    "memory_estimate",
    "passenger_summary",
    "run",
    "seat_comfort",
    "seat_surface_channels",
    "summarize",
    "summary_lines",
]
