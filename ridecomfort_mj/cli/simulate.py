"""``ridecomfort simulate``: the full car alone over a road (Chapter 3 of the spec).

``ridecomfort simulate --road A|..|H|bump|flat|FILE.csv --speed 25 --duration 10 --seed 0
[--steer-step-deg 1] [--seat rr] --out DIR`` writes

* ``DIR/summary.json`` - r.m.s. and extreme values in SI units (names carry no unit
  suffix; the ``units`` entry names them), the parameters, seat-track positions, road,
  arguments and software versions that produced them;
  with ``comfort`` (ISO 2631-1 / BS 6841 / VDI 2057 / absorbed power at the seat it
  simulated, over t >= 1 s, and SEAT % seat pad over seat track) and, with a passenger,
  ``arc`` (Eq. 84 and the disc deflections about q0);
* ``DIR/signals.npz`` - the recorded time histories (``t`` [s] and named arrays), every
  array one sample per ``t`` (in one-way mode the car's last sample, which the passenger
  run does not have, is dropped);
* ``--export csv|parquet|mat`` (repeatable) - ``signals.csv`` / ``signals.parquet`` (one
  column per signal, unit in the column name, one time base) and ``signals.mat`` (the same
  signals, and with a passenger the linear model A, B, C, D and the LQR / Kalman gains
  K, L of ``control.design``);
* ``DIR/run.json`` + ``DIR/run.npz`` - a saved run (:mod:`ridecomfort_mj.io.runfile`):
  the configuration ``qpos`` at every sample and the parameters that rebuild the model, so
  ``ridecomfort render DIR`` draws it (scene and one-way: the passenger in the car;
  car: the car over the road);
* ``DIR/*.png`` - plots (unless ``--no-plots``).

It prints a one-screen summary.

All physics lives in :mod:`ridecomfort_mj.vehicle`; this module only does I/O.
"""

from __future__ import annotations

import dataclasses
import io
import json
import math
from pathlib import Path
from typing import Any

from ridecomfort_mj.cli import _common
from ridecomfort_mj.cli.options import (
    add_neck_argument,
    add_passenger_argument,
    add_plots_argument,
    add_seed_argument,
    passenger_parameters_from_args,
)
from ridecomfort_mj.cli.param_options import (
    add_param_options,
    copy_param_files,
    seat_from_args,
    vehicle_from_args,
)
from ridecomfort_mj.errors import ParameterError


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "simulate",
        help="drive the full car over an ISO 8608 road, a bump or a measured profile",
        description=(
            "Full-car run (spec Chapter 3): Dugoff tyres, ISO 8608 roads (left/right "
            "tracks), optional 1-degree-style step steer. Writes summary.json, "
            "run.json + run.npz (for `ridecomfort render DIR`), "
            "signals.npz and PNG plots to --out."
        ),
    )
    p.add_argument(
        "--road",
        default="A",
        metavar="A..H|bump|flat|FILE.csv",
        help="ISO 8608 class A-H, 'bump', 'flat' or a CSV 'x, z_left, z_right' [m] (default A)",
    )
    p.add_argument(
        "--road-coherence",
        default="independent",
        choices=("independent", "isotropic"),
        help="left/right tracks of an ISO 8608 road: independent (as the spec; "
        "default) or coherent by the isotropic-surface model (Kamash & Robson "
        "1978; road.isotropic_coherence)",
    )
    p.add_argument("--speed", type=float, default=25.0, help="initial speed [m/s] (default 25)")
    p.add_argument("--duration", type=float, default=10.0, help="simulated time [s] (default 10)")
    add_seed_argument(p)
    p.add_argument(
        "--steer-step-deg",
        type=float,
        default=0.0,
        metavar="DEG",
        help="front steer step [deg] applied at --steer-step-time (default 0)",
    )
    p.add_argument(
        "--steer-step-time",
        type=float,
        default=1.0,
        metavar="S",
        help="time of the steer step [s] (default 1, Sec. 3.13)",
    )
    p.add_argument(
        "--speed-hold",
        action="store_true",
        help="hold the initial speed with a PI controller on the wheel torques",
    )
    p.add_argument(
        "--seat",
        default="rr",
        help="seat track to report (and, in the scene and "
        "one-way modes, where the passenger sits): fl, fr, rl, rr (default rr)",
    )
    p.add_argument(
        "--mode",
        default="scene",
        choices=("scene", "one-way", "car"),
        help="scene: car + seat + passenger in one model, two-way coupled; "
        "one-way: the car alone, its seat motion then drives the "
        "passenger-only model (the dissertation's way); car: the car alone "
        "(default scene)",
    )
    p.add_argument("--out", required=True, metavar="DIR", help="output directory (created)")
    add_plots_argument(p)
    p.add_argument(
        "--export",
        action="append",
        default=[],
        choices=("csv", "parquet", "mat"),
        help="also write signals.csv / signals.parquet (units in the column names) "
        "or signals.mat (signals and the linear model A, B, C, D, K, L); "
        "repeat for several",
    )
    add_param_options(p)
    p.add_argument(
        "--strict",
        action="store_true",
        help="fail (exit 1, nothing written) on a plausibility warning",
    )
    _common.add_force(p)
    add_passenger_argument(p)
    add_neck_argument(p)
    p.set_defaults(func=run)


def _versions() -> dict:
    from ridecomfort_mj.io import versions

    return versions()


def _atomic_write(path: Path, data: bytes) -> None:
    from ridecomfort_mj.io import atomic_write_bytes

    atomic_write_bytes(path, data)


def summarize(res, seat: str) -> dict:
    """Summary values of a :class:`ridecomfort_mj.vehicle.CarRun` (SI units)."""
    import numpy as np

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


def passenger_summary(sig: dict) -> dict:
    """R.m.s. of the passenger's dynamic disc deflections and seat accelerations (SI)."""
    import numpy as np

    from ridecomfort_mj.passenger import DEFLECTIONS

    def rms0(x):
        x = np.asarray(x)
        return float(np.sqrt(np.mean((x - x.mean()) ** 2)))

    return {
        "deflection_rms": {k: rms0(sig[k]) for k in DEFLECTIONS},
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


def _plots(res, seat: str, out: Path) -> list[str]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from scipy.signal import welch

    written = []

    def save(fig, name):
        buf = io.BytesIO()
        fig.savefig(buf, format="png", dpi=110, bbox_inches="tight")
        plt.close(fig)
        _atomic_write(out / name, buf.getvalue())
        written.append(name)

    t = res.t
    fig, ax = plt.subplots(2, 1, figsize=(8, 6))
    ax[0].plot(t, res.cg_heave_acc, lw=0.6)
    ax[0].set(xlabel="t [s]", ylabel="CG heave acc. [m/s²]", title=res.road_name)
    f, g = welch(res.cg_heave_acc, fs=1 / res.dt, nperseg=min(4096, t.size))
    band = (f > 0) & (f <= 50)
    ax[1].loglog(f[band], g[band])
    top = float(g[band].max()) if band.any() and g[band].max() > 0 else 1.0
    ax[1].set(
        xlabel="f [Hz]", ylabel="PSD [(m/s²)²/Hz]", xlim=(0.1, 50), ylim=(top * 1e-6, top * 3)
    )
    fig.tight_layout()
    save(fig, "cg_heave_acc.png")

    fig, ax = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    for i, c in enumerate(res.corners):
        ax[0].plot(t, res.suspension_travel[:, i] * 1e3, lw=0.6, label=c)
        ax[1].plot(t, res.tyre_normal_force[:, i], lw=0.6, label=c)
    ax[0].set(ylabel="suspension travel [mm]")
    ax[1].set(xlabel="t [s]", ylabel="tyre normal force [N]")
    ax[0].legend(ncol=4)
    save(fig, "suspension_and_tyres.png")

    fig, ax = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
    for k, name in enumerate("xyz"):
        ax[k].plot(t, res.seat_track_acc[seat][:, k], lw=0.6)
        ax[k].set(ylabel=f"a_{name} [m/s²]")
    ax[0].set(title=f"seat track {seat}")
    ax[2].set(xlabel="t [s]")
    save(fig, f"seat_track_{seat}_acc.png")

    fig, ax = plt.subplots(1, 3, figsize=(12, 3.5))
    ax[0].plot(t, res.yaw_rate)
    ax[0].set(xlabel="t [s]", ylabel="yaw rate [rad/s]")
    ax[1].plot(t, res.lateral_acc)
    ax[1].set(xlabel="t [s]", ylabel="lateral acc. [m/s²]")
    ax[2].plot(res.position[:, 0], res.position[:, 1])
    ax[2].set(xlabel="x [m]", ylabel="y [m]", title="path")
    ax[2].axis("equal")
    save(fig, "handling.png")
    return written


#: Largest --speed [m/s]. assumed: 100 m/s = 360 km/h, above any road car; the ISO 8608
#: roads and the Dugoff tyres describe road driving, and a faster run only builds a road
#: of speed x duration metres.
SPEED_MAX = 100.0

#: Shortest --duration [s]: ten steps of the 1 ms car timestep (a run needs samples).
DURATION_MIN = 0.01

#: Largest |--steer-step-deg|: the steer actuators' ctrlrange +-0.6 rad (mjcf/car/car.xml).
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


def memory_estimate(args, road_length: float) -> float:
    """Peak memory a simulate run needs [bytes] (see :data:`BYTES_PER_SECOND`)."""
    spec = str(args.road).strip().lower()
    kind = (
        "bump"
        if spec == "bump"
        else "flat"
        if spec == "flat"
        else ("csv" if spec.endswith(".csv") else "iso")
    )
    road = ROAD_BYTES_PER_METRE.get(kind, 0.0) * road_length
    return BASE_BYTES + road + BYTES_PER_SECOND[args.mode] * args.duration


def _available_memory() -> float | None:
    try:
        with open("/proc/meminfo") as fh:
            for line in fh:
                if line.startswith("MemAvailable:"):
                    return float(line.split()[1]) * 1024.0
    except OSError:  # pragma: no cover - not Linux
        pass
    return None


def check_arguments(args) -> None:
    """Every option of ``simulate`` checked before any computing (ParameterError)."""
    from ridecomfort_mj import vehicle
    from ridecomfort_mj.io import resultdir

    if args.seat not in vehicle.SEATS:
        raise ParameterError(f"unknown seat {args.seat!r}; allowed: {', '.join(vehicle.SEATS)}")
    _common.number("speed", args.speed, lo=0.0, hi=SPEED_MAX, unit="m/s")
    _common.number("duration", args.duration, lo=DURATION_MIN, unit="s")
    _common.number(
        "steer_step_deg", args.steer_step_deg, lo=-STEER_MAX_DEG, hi=STEER_MAX_DEG, unit="deg"
    )
    _common.number("steer_step_time", args.steer_step_time, lo=0.0, unit="s")
    if args.seed < 0:
        raise ParameterError(f"--seed must be an integer >= 0, got {args.seed}")
    resultdir.check_out_dir(args.out, force=args.force)
    need = memory_estimate(args, vehicle.required_road_length(args.speed, args.duration))
    have = _available_memory()
    if have is not None and need > have:
        raise ParameterError(
            f"this run would need about {need / 1e9:.3g} GB of memory ({args.mode} mode, "
            f"{args.duration:g} s at {args.speed:g} m/s) but {have / 1e9:.3g} GB are available; "
            f"shorten --duration or lower --speed"
        )


def run(args) -> int:
    check_arguments(args)
    with _common.out_folder(args) as out:
        return _run(args, out)


def _run(args, out: Path) -> int:
    import sys

    import numpy as np

    from ridecomfort_mj import passenger, plausibility, scene, vehicle
    from ridecomfort_mj import road as road_mod

    params = vehicle_from_args(args)
    seat_params = seat_from_args(args)
    length = vehicle.required_road_length(args.speed, args.duration, params)
    road_kw = {}
    if args.road_coherence != "independent":
        if str(args.road).strip().upper() not in road_mod.ISO8608_CLASSES:
            raise ParameterError(
                f"--road-coherence {args.road_coherence} applies to ISO 8608 roads "
                f"(A..H) only, not to --road {args.road}"
            )
        road_kw["coherence"] = args.road_coherence
    rd = road_mod.make(args.road, length, seed=args.seed, **road_kw)
    steer = None
    if args.steer_step_deg:
        steer = vehicle.steer_step(math.radians(args.steer_step_deg), args.steer_step_time)
    x0 = max(0.0, float(rd.x[0]) + params.b + 1.0)  # rear wheels on the profile
    kw = dict(
        speed=args.speed, duration=args.duration, steer=steer, speed_hold=args.speed_hold, x0=x0
    )
    pas = None
    pm = None
    table_run: scene.SceneRun | vehicle.CarRun
    bar = _common.ProgressBar(f"simulate {args.mode}", duration=args.duration)
    if args.mode == "scene":
        pm = passenger.load(passenger_parameters_from_args(args))
        sc = scene.build_scene(pm, vparams=params, seat=args.seat, visual=False)
        try:
            sr = scene.run_scene(sc, rd, progress=bar, **kw)
            bar.finish()
        finally:
            bar.close()
        res, pas = sr.car, sr.passenger
        table_run, table_passenger = sr, None
    else:
        try:
            res = vehicle.run(rd, params=params, progress=bar, **kw)
            bar.finish()
        finally:
            bar.close()
        table_run, table_passenger = res, None
        if args.mode == "one-way":
            pm = passenger.load(passenger_parameters_from_args(args))
            # the passenger may step finer than the car (0.5 ms for the initial set):
            # its samples at the car's sample times, so every signal shares one time base
            bar = _common.ProgressBar("simulate passenger (one-way)", duration=args.duration)
            try:
                driven = scene.run_one_way(pm, res, args.seat, progress=bar)
                bar.finish()
            finally:
                bar.close()
            driven_full, driven = driven, driven.on_time_base(res.dt)
            pas = driven.signals
            table_passenger = driven
    from ridecomfort_mj.io import export

    table = export.signal_table(table_run, table_passenger)
    n = table["t [s]"].size  # one time base: the samples car and passenger both have

    warnings = []
    if pas is not None:  # a folded spine is a failed run (exit 1), not a warning
        assert pm is not None  # loaded with every passenger run
        what = f"the passenger run ({args.mode}, road {rd.name})"
        warnings += plausibility.check_passenger_run(pas, pm.q0, what)
    warnings = plausibility.check_car_run(res, args.seat) + warnings
    plausibility.raise_if_strict(warnings, args.strict, "the run")
    for line in plausibility.lines(warnings):
        print(f"ridecomfort simulate: warning: {line}", file=sys.stderr)
    summary = summarize(res, args.seat)
    summary["plausibility_warnings"] = [w.to_json() for w in warnings]
    summary["road"] = rd.name
    summary["arguments"] = {
        k: str(v) if isinstance(v, Path) else v for k, v in vars(args).items() if k != "func"
    }
    summary["parameters"] = dataclasses.asdict(params)
    summary["parameter_files"] = copy_param_files(
        args, out, vehicle=params, **({"seat": seat_params} if args.mode != "car" else {})
    )
    summary["seat_track_positions"] = dataclasses.asdict(res.seats)
    summary["timestep"] = res.dt
    summary["start_position"] = x0
    summary["versions"] = _versions()
    summary["mode"] = args.mode
    summary["n_samples"] = n
    pas_n = None if pas is None else {k: np.asarray(v)[:n] for k, v in pas.items()}
    if pas_n is not None:  # the neck read as --neck-deflection in every passenger output
        assert pm is not None and pm.equilibrium is not None  # loaded with every passenger run
        pas_neck, q0_neck = passenger.neck_deflections(pm.model, pas_n, pm.q0, args.neck_deflection)
        summary["passenger"] = passenger_summary(pas_neck)
        summary["passenger"]["neck_deflection"] = args.neck_deflection
        summary["passenger"]["preset"] = passenger.preset_name(pm.params)
        summary["passenger"]["backrest_pads"] = passenger.backrest_record(pm)
        summary["passenger"]["seat_contacts"] = passenger.contact_summary(
            pas_n, pm.equilibrium.forces
        )
    summary["comfort"] = seat_comfort(res, pas_n, args.seat, n)
    if pas_n is not None:
        from ridecomfort_mj.metrics import passenger_response

        summary["arc"] = _arc(passenger_response, res.t[:n], pas_neck, q0_neck)
        summary["arc"]["neck_deflection"] = args.neck_deflection
    signals: dict[str, Any] = {
        "t": res.t,
        "cg_acc": res.cg_acc,
        "cg_heave_acc": res.cg_heave_acc,
        "angvel": res.angvel,
        "tyre_normal_force": res.tyre_normal_force,
        "tyre_fx": res.tyre_fx,
        "tyre_fy": res.tyre_fy,
        "suspension_travel": res.suspension_travel,
        "road_height": res.road_height,
        "position": res.position,
        "yaw_rate": res.yaw_rate,
        "lateral_acc": res.lateral_acc,
        "speed": res.speed,
        "steer": res.steer,
    }
    for s in vehicle.SEATS:
        signals[f"seat_track_acc_{s}"] = res.seat_track_acc[s]
        signals[f"seat_track_vel_{s}"] = res.seat_track_vel[s]
    if pas_n is not None:
        signals.update({f"passenger_{k}": v for k, v in pas_n.items()})
        if args.mode == "scene":
            signals["qpos"] = res.qpos
    signals = {k: np.asarray(v)[:n] for k, v in signals.items()}
    signals["corners"] = np.array(res.corners)
    buf = io.BytesIO()
    np.savez_compressed(buf, **signals)
    _atomic_write(out / "signals.npz", buf.getvalue())
    written = ["summary.json", "signals.npz"]
    # what `ridecomfort render DIR` needs: the configuration that rebuilds the model and qpos
    road_spec = {"spec": str(args.road), "length": length, "seed": args.seed, **road_kw}
    if args.mode == "scene":
        scene.save_scene_run(out, sc, sr, road_spec=road_spec, signals={})
    elif args.mode == "one-way":
        assert pm is not None  # loaded for the one-way passenger run
        scene.save_one_way_run(out, pm, res, driven_full, seat=args.seat, road_spec=road_spec)
    else:
        scene.save_car_run(out, res, road_spec=road_spec)
    written += ["run.json", "run.npz"]
    for fmt in dict.fromkeys(args.export):
        if fmt in ("csv", "parquet"):
            export.write_signals(out / f"signals.{fmt}", table, fmt)
        else:
            export.write_mat(
                out / "signals.mat",
                table,
                linear_model=None if pm is None else _linear_model(pm),
                meta={"road": rd.name, "mode": args.mode, "seat": args.seat},
            )
        written.append(f"signals.{fmt}")
    if not args.no_plots:
        summary["plots"] = _plots(res, args.seat, out)
        written += summary["plots"]
    _atomic_write(out / "summary.json", (json.dumps(summary, indent=2) + "\n").encode())
    print("\n".join(summary_lines(summary)))
    print(f"wrote {args.out}/: {', '.join(written)}")
    return 0


#: Start transient left out of the comfort metrics and ARC [s] (as the demo; assumed).
T_START = 1.0


def seat_comfort(res, pas, seat: str, n: int) -> dict:
    """Comfort metrics at the simulated seat over t >= T_START.

    With a passenger: the seat pad is the hip-cushion mass (``studies.demo``'s
    ISO-axes reading) and the seat track the floor (SEAT %). Car alone: the seat track
    is rated as the seat pad (a rigid seat)."""
    import types

    import numpy as np

    from ridecomfort_mj.metrics import locations
    from ridecomfort_mj.studies import demo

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
        ch = {**demo.seat_surface_channels(view, seat), **floor}  # type: ignore[arg-type]  # duck-typed: it reads .passenger and .car.seat_track_acc only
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


def _arc(passenger_response, t, pas, q0) -> dict:
    if t.size < 2 or t[-1] - t[0] <= T_START:
        return {"skipped": f"the run is not longer than t_start = {T_START:g} s"}
    summary, _ = passenger_response.arc_summary(t, pas, q0, t_start=T_START)
    summary["q0"] = dict(q0)
    return summary


def _linear_model(pm) -> dict:
    """A, B, C, D of the passenger's linearization and the LQR / Kalman gains K, L
    (``control.design``, discrete), with names and the sample time, for MATLAB."""
    from ridecomfort_mj import control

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


def summary_lines(s: dict) -> list[str]:
    """A one-screen summary of a simulate summary dict."""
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
        lines.append(
            f"BS 6841 VDV {m['bs6841_vdv']:.4g} m/s^1.75; VDI 2057:1987 K {m['vdi2057_k']:.4g}; "
            f"absorbed power {m['absorbed_power_w']:.4g} W"
            + (
                f"; SEAT z {c['seat']['z']['seat_rms_percent']:.1f} %"
                if c["seat"].get("z", {}).get("seat_rms_percent") is not None
                else ""
            )
        )
        from ridecomfort_mj.cli.metrics import exposure_lines

        lines += exposure_lines(m)
    contacts = s.get("passenger", {}).get("seat_contacts", {})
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
    if "arc" in s:
        a = s["arc"]
        lines.append(
            "ARC: skipped (" + a["skipped"] + ")"
            if "skipped" in a
            else f"ARC (Eq. 84) {a['arc_eq84']:.4g} s over {a['duration']:.3g} s after "
            f"{a['t_start']:g} s; L4L5 shear r.m.s. "
            f"{a['deflection_rms']['L4L5_shear'] * 1e3:.4g} mm"
        )
    return lines
