"""Speed figures that survive a shared machine: each run interleaved with its bare twin.

A *twin* is a pair of timed functions on the same model: the **run** (inputs, callbacks,
recording: what a user calls) and the **bare** ``mujoco.mj_step(model, data, nstep)`` from
the same start, without any callback. :func:`measure_twins` times them alternately,
run/bare then bare/run, ``repeat`` times (best of N, N >= 5 from the CLI), so load from
other processes falls on both members of a pair alike. The ratio run/bare is then robust
to load; the real-time factors (simulated s per wall s, ``time.perf_counter``) are not, and
are reported as measured, with the machine's load average before and after.

Every row carries the keys of :data:`ROW_KEYS` (stable; documented in docs/speed.md);
the car and scene rows add ``tyre_path`` ("native" or "python") and
``tyre_mj_step_wall_s`` (``mj_step`` with that tyre callback installed, no recording),
so that run - tyre_mj_step is the recording cost and tyre_mj_step - bare the callback's.
The closed-loop LQG rows (one per passenger preset and loop path) add ``loop_path``
("native": ``mujoco.rollout`` chunks with the C ``mjcb_control`` compensator; "python":
the per-step reference loop) and ``preset``.
"""

from __future__ import annotations

import os
import platform
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np

from ridecomfort_mj import control, io, passenger, road, scene, vehicle
from ridecomfort_mj.control import closed_loop
from ridecomfort_mj.control import native as control_native
from ridecomfort_mj.passenger import native as etd_native
from ridecomfort_mj.settings import setting
from ridecomfort_mj.studies import timestep as timestep_check
from ridecomfort_mj.studies.throughput import study_throughput
from ridecomfort_mj.studies.transmissibility import RoughRide, rough_ride_input
from ridecomfort_mj.timing import best_of

#: Keys of every benchmark row (bench.json ``rows``), in this order.
ROW_KEYS = (
    "model",
    "sim_seconds",
    "timestep_s",
    "integrator",
    "nv",
    "run_wall_s",
    "bare_mj_step_wall_s",
    "real_time_factor",
    "bare_real_time_factor",
    "run_over_bare",
    "build_and_equilibrium_s",
)
#: Keys of issue 21 on every row: ``stepper`` ("rk4", "etd", or MuJoCo's integrator in
#: lower case), ``rtf`` (= ``real_time_factor``) and ``error_vs_reference_pct`` (largest
#: change of ARC, disc r.m.s. and a_w against RK4 at h / 8 [%], None if not measured).
STEPPER_KEYS = ("stepper", "rtf", "error_vs_reference_pct")
#: Passenger rows, one per stepper: (stepper, step [s]; None = the model's RK4 step,
#: "margin" = the step of the previous default rule, ``passenger_timestep(params,
#: rule="margin")`` (0.5 ms for the initial set), skipped where it is the model's).
PASSENGER_STEPPERS = (("rk4", None), ("rk4", "margin"), ("etd", 1e-3), ("etd", 2e-3))
#: Closed-loop rows (active seat, spec LQG, default passenger), one per stepper, as
#: :data:`PASSENGER_STEPPERS`.
CLOSED_LOOP_STEPPERS = PASSENGER_STEPPERS
#: Scene rows (car + passenger, native tyres), one per stepper: RK4 at the scene's step
#: (:func:`ridecomfort_mj.scene.scene_timestep`) and at its step under the "margin" rule
#: where different. No ETD row: the scene's ETD is not offered (docs/speed.md, section 6).
SCENE_STEPPERS = (("rk4", None), ("rk4", "margin"))
#: Keys added by interleaved rows.
SPREAD_KEYS = (
    "repeats",
    "interleaved",
    "run_over_bare_min",
    "run_over_bare_median",
    "run_over_bare_max",
    "run_over_bare_spread",
)
#: The bench.json schema name; bump it when a key changes meaning or disappears.
SCHEMA = "ridecomfort-bench/2"

#: Fewest rounds ``ridecomfort bench`` accepts (best of N; the ratios' spread needs several).
MIN_REPEAT = 5


@dataclass(frozen=True)
class BenchOptions:
    """What ``ridecomfort bench`` measures (each field the option of its name): :func:`run`.

    Examples
    --------
    >>> from ridecomfort_mj.settings import check
    >>> check(BenchOptions(repeat=4))
    Traceback (most recent call last):
    ...
    ridecomfort_mj.errors.ParameterError: repeat must be a finite number >= 5, got 4
    """

    duration: float = setting(10.0, unit="s", lo=0.0, lo_open=True, doc="simulated time per run")
    repeat: int = setting(
        MIN_REPEAT, lo=MIN_REPEAT, doc="interleaved rounds per figure (the best is kept)"
    )
    throughput: bool = setting(
        True,
        flag="--no-throughput",
        doc="skip the study-throughput part (1 vs all workers, ~2 min)",
    )


def bare_step_seconds(
    model: mujoco.MjModel, qpos: np.ndarray, nstep: int, repeat: int = 3
) -> float:
    """Wall time of ``mj_step(model, data, nstep)`` from `qpos` (no callbacks, no recording)."""
    return best_of(bare_stepper(model, qpos, nstep), repeat)


def bare_stepper(model: mujoco.MjModel, qpos: np.ndarray, nstep: int) -> Callable[[], None]:
    """The bare twin: reset, set `qpos`, ``mj_step(model, data, nstep)``."""
    data = mujoco.MjData(model)

    def go():
        mujoco.mj_resetData(model, data)
        data.qpos[:] = qpos
        mujoco.mj_step(model, data, nstep)

    return go


@dataclass
class Twin:
    """One benchmark row's timed pair and what describes it."""

    model: mujoco.MjModel
    label: str
    run: Callable[[], object]
    bare: Callable[[], None]
    sim_seconds: float
    build_s: float
    extra: dict  # more keys of the row
    tyre: Callable[[], None] | None = None  # mj_step with the tyre callback only


def _timed(fn) -> float:
    t0 = time.perf_counter()
    fn()
    return time.perf_counter() - t0


def measure_twins(twins: list[Twin], repeat: int) -> list[dict]:
    """Time every twin's run and bare step `repeat` times, interleaved; one row each.

    Round r times, for each twin in turn, run then bare (r even) or bare then run (r odd);
    the row keeps the best of each and the spread of the per-round ratios run/bare.
    """
    runs: list[list[float]] = [[] for _ in twins]
    bares: list[list[float]] = [[] for _ in twins]
    tyres: list[list[float]] = [[] for _ in twins]
    for r in range(repeat):
        for k, tw in enumerate(twins):
            if r % 2 == 0:
                runs[k].append(_timed(tw.run))
                bares[k].append(_timed(tw.bare))
            else:
                bares[k].append(_timed(tw.bare))
                runs[k].append(_timed(tw.run))
            if tw.tyre is not None:
                tyres[k].append(_timed(tw.tyre))
    rows = []
    for k, tw in enumerate(twins):
        ratios = np.array(runs[k]) / np.array(bares[k])
        t_run, t_bare = min(runs[k]), min(bares[k])
        med = float(np.median(ratios))
        row = {
            "model": tw.label,
            "sim_seconds": tw.sim_seconds,
            "timestep_s": float(tw.model.opt.timestep),
            "integrator": mujoco.mjtIntegrator(tw.model.opt.integrator).name[6:],
            "nv": int(tw.model.nv),
            "run_wall_s": t_run,
            "bare_mj_step_wall_s": t_bare,
            "real_time_factor": tw.sim_seconds / t_run,
            "bare_real_time_factor": tw.sim_seconds / t_bare,
            "run_over_bare": t_run / t_bare,
            "build_and_equilibrium_s": tw.build_s,
            "repeats": repeat,
            "interleaved": True,
            "run_over_bare_min": float(ratios.min()),
            "run_over_bare_median": med,
            "run_over_bare_max": float(ratios.max()),
            "run_over_bare_spread": float((ratios.max() - ratios.min()) / med),
        }
        if tyres[k]:
            row["tyre_mj_step_wall_s"] = min(tyres[k])
        row.update(tw.extra)
        # issue 21's keys on every row: the stepper (MuJoCo's integrator unless the twin
        # says otherwise), the real-time factor and the error against a finer reference
        # (None where the row does not measure it)
        row.setdefault("stepper", row["integrator"].lower())
        row["rtf"] = row["real_time_factor"]
        row.setdefault("error_vs_reference_pct", None)
        rows.append(row)
    return rows


def passenger_twin(duration: float) -> Twin:
    """Driven passenger run (inputs, rollout, named recording) vs bare stepping."""
    return passenger_twins(duration, (("rk4", None),), error=False)[0]


def passenger_twins(
    duration: float, steppers=PASSENGER_STEPPERS, *, error: bool = True
) -> list[Twin]:
    """The driven passenger (rough-ride seat input) per stepper of `steppers`, each against
    the same bare twin (``mj_step``, RK4 at the model's step, same simulated time).

    With `error`, each row gets ``error_vs_reference_pct``: the largest change of ARC, the
    disc r.m.s. and a_w against RK4 at h / 8 on the same input
    (:func:`ridecomfort_mj.studies.timestep.check_stepper_against_reference`; start
    transient min(1 s, duration / 5) left out), computed once, outside the timing."""
    t0 = time.perf_counter()
    pm = passenger.load()
    build = time.perf_counter() - t0
    inp = rough_ride_input(RoughRide(duration=duration))
    h0 = pm.model.opt.timestep
    nstep = round(duration / h0)
    bare = bare_stepper(pm.model, pm.solved_equilibrium().qpos, nstep)
    out = []
    for stepper, h in steppers:
        rule = None
        if h in passenger.STEP_RULES:
            rule, h = str(h), passenger.passenger_timestep(pm.params, rule=str(h))
            if h == h0:
                continue
        h = h0 if h is None else float(h)
        extra = {"stepper": stepper, "timestep_s": h}
        if rule is not None:
            extra["step_rule"] = rule
        if stepper != "rk4":
            extra["integrator"] = "ETD1"
            extra["etd_path"] = "native" if etd_native.library() is not None else "python"
        if error:
            c = timestep_check.check_stepper_against_reference(
                h, inp, pm, stepper=stepper, t_start=min(1.0, duration / 5)
            )
            extra.update(c.bench_fields())
        label = "passenger (driven seat track)"
        if stepper != "rk4" or h != h0:
            label += f", {stepper.upper()} {1e3 * h:g} ms"

        pm_h = pm if h == h0 else timestep_check._with_timestep(pm, h)

        def run(stepper=stepper, h=h, pm_h=pm_h):
            if stepper != "rk4":
                return passenger.drive(pm, inp, stepper=stepper, timestep=h)
            return passenger.drive(pm_h, inp)

        out.append(Twin(pm.model, label, run, bare, round(duration / h) * h, build, extra))
    return out


def _road(speed: float, duration: float, road_class: str, params=None):
    return road.iso8608(road_class, vehicle.required_road_length(speed, duration, params), seed=0)


def car_twins(
    duration: float, *, speed: float = 25.0, road_class: str = "B", paths=("native", "python")
) -> list[Twin]:
    """The car alone over an ISO 8608 road, one twin per tyre path (native, python)."""
    t0 = time.perf_counter()
    p = vehicle.VehicleParameters()
    m = vehicle.load_model(p, scene=False)
    rd = _road(speed, duration, road_class, p)
    build = time.perf_counter() - t0
    d = mujoco.MjData(m)
    nstep = round(duration / m.opt.timestep)

    def bare():
        vehicle.set_initial_state(m, d, p, speed=speed)
        mujoco.mj_step(m, d, nstep)

    out = []
    for path in _available(paths):
        nat = path == "native"

        def tyre(nat=nat):
            vehicle.set_initial_state(m, d, p, speed=speed)
            with vehicle.TyreForces(m, p.tyres(), rd.height, native=nat):
                mujoco.mj_step(m, d, nstep)

        out.append(
            Twin(
                m,
                f"car alone, {path} tyres",
                lambda nat=nat: vehicle.run(  # type: ignore[misc]  # nat=nat binds the loop value
                    rd, speed=speed, duration=duration, params=p, model=m, native=nat
                ),
                bare,
                nstep * m.opt.timestep,
                build,
                {"tyre_path": path, "road": rd.name, "speed_m_s": speed},
                tyre,
            )
        )
    return out


def scene_twins(
    duration: float,
    *,
    speed: float = 25.0,
    road_class: str = "B",
    paths=("native", "python"),
    timestep: float | None = None,
) -> list[Twin]:
    """The full ride scene (car + seat + passenger, RK4), one twin per tyre path
    (at `timestep`, default :func:`scene.build_scene`'s)."""
    t0 = time.perf_counter()
    pm = passenger.load()
    sc = scene.build_scene(pm, visual=False, timestep=timestep)
    build = time.perf_counter() - t0
    rd = _road(speed, duration, road_class, sc.vparams)
    m = sc.model
    nstep = round(duration / m.opt.timestep)
    d = mujoco.MjData(m)

    def bare():
        vehicle.set_initial_state(m, d, sc.vparams, speed=speed)
        mujoco.mj_step(m, d, nstep)

    out = []
    for path in _available(paths):
        nat = path == "native"

        def tyre(nat=nat):
            vehicle.set_initial_state(m, d, sc.vparams, speed=speed)
            with vehicle.TyreForces(m, sc.vparams.tyres(), rd.height, native=nat):
                mujoco.mj_step(m, d, nstep)

        step = "" if timestep is None else f", {1e3 * m.opt.timestep:g} ms"
        out.append(
            Twin(
                m,
                f"scene (car + passenger), {path} tyres{step}",
                lambda nat=nat: scene.run_scene(sc, rd, speed=speed, duration=duration, native=nat),  # type: ignore[misc]  # nat=nat binds the loop value
                bare,
                nstep * m.opt.timestep,
                build,
                {"tyre_path": path, "road": rd.name, "speed_m_s": speed},
                tyre,
            )
        )
    return out


#: Passenger presets of the closed-loop rows: the default and the legacy (1 ms) one.
CLOSED_LOOP_PRESETS = (None, "modified_least_energy_20N")


def closed_loop_twins(
    duration: float, *, presets=CLOSED_LOOP_PRESETS, paths=("native", "python")
) -> list[Twin]:
    """Closed-loop LQG (spec observer, ideal actuators, one-way rough ride) on each loop
    path vs bare stepping, per passenger preset; ``native`` only when it builds."""
    out = []
    for preset in presets:
        t0 = time.perf_counter()
        pm = passenger.load() if preset is None else passenger.load(preset)
        lqg = control.design(pm, "discrete")
        build = time.perf_counter() - t0
        plant = control.one_way_plant(pm, rough_ride_input(RoughRide(duration=duration)))
        bare = bare_stepper(pm.model, pm.solved_equilibrium().qpos, plant.n_steps)
        h_ms = 1e3 * pm.model.opt.timestep
        for path in paths:
            if path == "native" and (
                control_native.library() is None or control_native.numpy_gemv() is None
            ):
                continue

            def run(nat=path == "native", plant=plant, lqg=lqg):
                return control.run_closed_loop(plant, lqg, native=nat)

            short = (
                "default"
                if preset is None
                else ("legacy" if preset == CLOSED_LOOP_PRESETS[1] else preset)
            )
            out.append(
                Twin(
                    pm.model,
                    f"closed-loop LQG {short} {h_ms:g} ms, {path} loop",
                    run,
                    bare,
                    plant.n_steps * pm.model.opt.timestep,
                    build,
                    {"loop_path": path, "preset": preset or "default"},
                )
            )
    return out


def closed_loop_stepper_twins(
    duration: float, steppers=CLOSED_LOOP_STEPPERS, *, error: bool = True
) -> list[Twin]:
    """The closed loop (active seat, spec LQG, ideal actuators, default passenger, the
    rough-ride input) per stepper of `steppers`, each against the same bare twin
    (``mj_step``, RK4 at the model's step, same simulated time). RK4 rows use the default
    discrete design at their step (differences of ``mj_step``), ETD rows
    :func:`ridecomfort_mj.control.closed_loop.etd_design` at theirs.

    With `error`, each row gets ``error_vs_reference_pct``: the largest change of ARC, the
    disc r.m.s., a_w and the actuator force r.m.s. against the same loop with the plant
    stepped by RK4 at h / 8
    (:func:`ridecomfort_mj.studies.timestep.check_closed_loop_against_reference`),
    computed once, outside the timing."""
    t0 = time.perf_counter()
    pm = passenger.load()
    build = time.perf_counter() - t0
    inp = rough_ride_input(RoughRide(duration=duration))
    h0 = pm.model.opt.timestep
    bare = bare_stepper(pm.model, pm.solved_equilibrium().qpos, round(duration / h0))
    out = []
    for stepper, h in steppers:
        rule = None
        if h in passenger.STEP_RULES:
            rule, h = str(h), passenger.passenger_timestep(pm.params, rule=str(h))
            if h == h0:
                continue
        h = h0 if h is None else float(h)
        pm_h = pm if h == h0 else closed_loop.at_timestep(pm, h)
        lqg = closed_loop.etd_design(pm, h) if stepper == "etd" else control.design(pm_h)
        plant = control.one_way_plant(pm_h, inp)
        extra: dict = {"stepper": stepper, "timestep_s": h, "preset": "default"}
        if rule is not None:
            extra["step_rule"] = rule
        if stepper != "rk4":
            extra["integrator"] = "ETD1"
            extra["etd_path"] = "native" if etd_native.library() is not None else "python"
        if error:
            c = timestep_check.check_closed_loop_against_reference(
                h, inp, pm, stepper=stepper, lqg=lqg, t_start=min(1.0, duration / 5)
            )
            extra.update(c.bench_fields())

        def run(plant=plant, lqg=lqg, stepper=stepper):
            return control.run_closed_loop(plant, lqg, stepper=stepper)

        label = f"closed loop (active seat), {stepper.upper()} {1e3 * h:g} ms"
        out.append(Twin(pm.model, label, run, bare, plant.n_steps * h, build, extra))
    return out


def scene_stepper_twins(
    duration: float,
    steppers=SCENE_STEPPERS,
    *,
    speed: float = 25.0,
    road_class: str = "B",
    error: bool = True,
) -> list[Twin]:
    """The scene (car + seat + passenger, native tyres) per stepper of `steppers`, each
    against the same bare twin (``mj_step`` at the scene's step). With `error`,
    ``error_vs_reference_pct``: the largest change of the passenger's ARC, disc r.m.s.
    and a_w against the scene by RK4 at h / 8 on the same road
    (:func:`ridecomfort_mj.studies.timestep.check_scene_against_reference`), untimed."""
    t0 = time.perf_counter()
    pm = passenger.load()
    h0 = scene.scene_timestep(pm)
    sc0 = scene.build_scene(pm, visual=False, timestep=h0)
    build = time.perf_counter() - t0
    rd = _road(speed, duration, road_class, sc0.vparams)
    nstep = round(duration / h0)
    d = mujoco.MjData(sc0.model)

    def bare():
        vehicle.set_initial_state(sc0.model, d, sc0.vparams, speed=speed)
        mujoco.mj_step(sc0.model, d, nstep)

    out = []
    for stepper, h in steppers:
        rule = None
        if h in passenger.STEP_RULES:
            rule, h = str(h), scene.scene_timestep(pm, rule=str(h))
            if h == h0:
                continue
        h = h0 if h is None else float(h)
        sc = sc0 if h == h0 else scene.build_scene(pm, visual=False, timestep=h)
        extra: dict = {"stepper": stepper, "timestep_s": h, "tyre_path": "native"}
        extra.update({"road": rd.name, "speed_m_s": speed})
        if rule is not None:
            extra["step_rule"] = rule
        if error:
            c = timestep_check.check_scene_against_reference(
                h, rd, pm, speed=speed, duration=duration, t_start=min(1.0, duration / 5)
            )
            extra.update(c.bench_fields())

        def run(sc=sc):
            return scene.run_scene(sc, rd, speed=speed, duration=duration)

        label = f"scene (car + passenger), {stepper.upper()} {1e3 * h:g} ms"
        out.append(Twin(sc.model, label, run, bare, round(duration / h) * h, build, extra))
    return out


def closed_loop_native_vs_python(rows: list[dict]) -> dict:
    """Python-loop run time over native-loop run time, per preset with both rows [-].

    Parameters
    ----------
    rows : list of dict
        Benchmark rows; those with a ``loop_path`` (``"python"`` or ``"native"``) count,
        by ``preset``, with their ``run_wall_s`` [s].

    Returns
    -------
    dict of str to float
        Per preset with both rows, the speed-up of the native loop [-].

    Examples
    --------
    >>> rows = [{"preset": "p", "loop_path": "python", "run_wall_s": 6.0},
    ...         {"preset": "p", "loop_path": "native", "run_wall_s": 2.0},
    ...         {"preset": "q", "loop_path": "native", "run_wall_s": 1.0}]
    >>> closed_loop_native_vs_python(rows)
    {'p': 3.0}
    """
    t: dict = {}
    for r in rows:
        if r.get("loop_path"):
            t.setdefault(r["preset"], {})[r["loop_path"]] = r["run_wall_s"]
    return {p: v["python"] / v["native"] for p, v in t.items() if {"python", "native"} <= set(v)}


def _available(paths):
    return [p for p in paths if p != "native" or vehicle.native.library() is not None]


def machine() -> dict:
    """CPU model, CPU counts and load average: what the absolute figures depend on."""
    cpu = platform.processor() or ""
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    usable: int | None
    try:
        usable = len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - not Linux
        usable = os.cpu_count()
    return {
        "cpu_model": cpu,
        "logical_cpus": os.cpu_count(),
        "usable_cpus": usable,
        "load_average_1_5_15_min": list(os.getloadavg()),
        "threads_per_run": 1,
        "thread_env": {
            k: os.environ[k]
            for k in ("OMP_NUM_THREADS", "MKL_NUM_THREADS", "OPENBLAS_NUM_THREADS")
            if k in os.environ
        },
    }


def native_vs_python(rows: list[dict]) -> dict:
    """Python-tyre run time over native-tyre run time, per model with both rows [-].

    Parameters
    ----------
    rows : list of dict
        Benchmark rows; those with a ``tyre_path`` of the ``"car alone"`` and ``"scene"``
        models at the default step (no ``" ms"`` in the name) count, with their
        ``run_wall_s`` [s].

    Returns
    -------
    dict of str to float
        Per model kind with both rows, the speed-up of the native tyres [-].

    Examples
    --------
    >>> rows = [{"model": "car alone (python tyres)", "tyre_path": "python", "run_wall_s": 4.0},
    ...         {"model": "car alone (native tyres)", "tyre_path": "native", "run_wall_s": 0.5}]
    >>> native_vs_python(rows)
    {'car alone': 8.0}
    """
    out = {}
    for kind in ("car alone", "scene"):
        t = {
            r["tyre_path"]: r["run_wall_s"]
            for r in rows
            if r.get("tyre_path") and r["model"].startswith(kind) and " ms" not in r["model"]
        }
        if "native" in t and "python" in t:
            out[kind] = t["python"] / t["native"]
    return out


def benchmark(
    duration: float = 10.0,
    repeat: int = 5,
    *,
    progress: Callable[[int, int, str], None] | None = None,
) -> dict:
    """All interleaved rows (passenger, car and scene on both tyre paths) and the machine.

    Returns ``{"schema", "machine_before", "rows", "native_over_python_speedup",
    "closed_loop_native_over_python_speedup", "machine_after"}``; see docs/speed.md for
    every key.

    Parameters
    ----------
    duration : float
        Simulated time of each timed run [s].
    repeat : int
        Interleaved rounds per twin (:func:`measure_twins`).
    progress : callable, optional
        ``progress(done, total, what)`` while the twins are built.

    Returns
    -------
    dict
        The rows (real-time factors [-], wall times [s]) and the machine before and after.
    """
    before = machine()
    builders = (
        ("passenger", lambda: passenger_twins(duration)),
        ("car", lambda: car_twins(duration)),
        ("scene", lambda: scene_twins(duration)),
        (
            "scene at scene_timestep",
            lambda: scene_twins(
                duration, paths=("native",), timestep=scene.scene_timestep(passenger.load())
            ),
        ),
        ("closed loop", lambda: closed_loop_twins(duration)),
        ("closed loop per stepper", lambda: closed_loop_stepper_twins(duration)),
        ("scene per stepper", lambda: scene_stepper_twins(duration)),
    )
    twins = []
    for i, (name, make) in enumerate(builders):
        if progress is not None:
            progress(i, len(builders), f"building {name}")
        twins += make()
    if progress is not None:
        progress(len(builders), len(builders), f"timing {len(twins)} twins x {repeat}")
    rows = measure_twins(twins, repeat)
    return {
        "schema": SCHEMA,
        "machine_before": before,
        "rows": rows,
        "native_over_python_speedup": native_vs_python(rows),
        "closed_loop_native_over_python_speedup": closed_loop_native_vs_python(rows),
        "machine_after": machine(),
    }


def format_table(rows: list[dict]) -> str:
    """The printed table: real-time factors, run/bare (best over best) and its spread."""
    head = f"{'model':48s} {'RTF':>8s} {'bare RTF':>9s} {'run/bare':>9s} {'min-max':>11s}"
    lines = [head, "-" * len(head)]
    for r in rows:
        spread = (
            f"{r['run_over_bare_min']:.2f}-{r['run_over_bare_max']:.2f}"
            if "run_over_bare_min" in r
            else "n/a"
        )
        lines.append(
            f"{r['model']:48s} {r['real_time_factor']:8.1f} "
            f"{r['bare_real_time_factor']:9.1f} {r['run_over_bare']:9.2f} {spread:>11s}"
        )
    return "\n".join(lines)


def closed_loop_benchmark(duration: float = 10.0, repeat: int = 3) -> dict:
    """Closed-loop LQG run on the nonlinear passenger (observer, actuator model, recording)
    vs bare ``mj_step``, plus the linearize + design time; keys as
    :func:`passenger_benchmark` (issue 5 goals: RTF >= 10, design <= 1 s)."""
    pm = passenger.load()
    inp = rough_ride_input(RoughRide(duration=duration))
    design_s = best_of(lambda: control.design(pm), repeat)
    lqg = control.design(pm)
    plant = control.one_way_plant(pm, inp)
    nstep = plant.n_steps
    t_run = best_of(lambda: control.run_closed_loop(plant, lqg), repeat)
    t_bare = bare_step_seconds(pm.model, pm.solved_equilibrium().qpos, nstep, repeat)
    sim = nstep * pm.model.opt.timestep
    return {
        "model": "passenger closed-loop LQG",
        "sim_seconds": sim,
        "timestep_s": pm.model.opt.timestep,
        "integrator": "RK4",
        "nv": pm.model.nv,
        "run_wall_s": t_run,
        "bare_mj_step_wall_s": t_bare,
        "real_time_factor": sim / t_run,
        "bare_real_time_factor": sim / t_bare,
        "run_over_bare": t_run / t_bare,
        "linearize_and_design_s": design_s,
    }


def run(options: BenchOptions = BenchOptions(), echo: Callable[[str], None] | None = None) -> dict:
    """What ``ridecomfort bench`` writes to ``bench.json`` (keys: docs/speed.md): the
    interleaved rows of :func:`benchmark`, the closed-loop row (its own best-of, not
    interleaved), the versions and, with ``options.throughput``, the study throughput.

    Parameters
    ----------
    options : BenchOptions
    echo : callable, optional
        ``echo(line)`` for each stage begun.

    Returns
    -------
    dict
        JSON-ready; :func:`summary_lines` prints it.
    """
    say = echo or (lambda line: None)
    result = benchmark(
        options.duration,
        options.repeat,
        progress=lambda done, total, what: say(f"[{done}/{total}] {what} ..."),
    )
    say("measuring closed loop (its own best-of, not interleaved) ...")
    closed = closed_loop_benchmark(options.duration, options.repeat)
    closed.setdefault("interleaved", False)
    closed.setdefault("build_and_equilibrium_s", None)  # not measured by that row
    closed.setdefault("stepper", str(closed.get("integrator") or "rk4").lower())
    closed["rtf"] = closed["real_time_factor"]
    closed.setdefault("error_vs_reference_pct", None)
    result["rows"].append(closed)
    result["versions"] = io.versions()
    if options.throughput:
        say("measuring study throughput (weight-study runs, 1 vs all workers) ...")
        result["throughput"] = study_throughput(duration=options.duration)
    return result


def summary_lines(result: dict) -> list[str]:
    """The console summary of a :func:`run` result: the table, each stepper's error, the
    native speed-ups, the machine and its load, the design time and the throughput.

    Parameters
    ----------
    result : dict
        What :func:`run` returns (or ``bench.json`` holds).

    Returns
    -------
    list of str
    """
    lines = format_table(result["rows"]).splitlines()
    for r in result["rows"]:
        if r.get("error_vs_reference_pct") is not None:
            lines.append(
                f"{r['model']}: {r['stepper']} at {1e3 * r['timestep_s']:g} ms, largest error "
                f"{r['error_vs_reference_pct']:.3f} % ({r['error_figure']}) against RK4 at "
                f"{1e3 * r['reference_timestep_s']:g} ms"
            )
    for kind, x in result["native_over_python_speedup"].items():
        lines.append(f"{kind}: native tyre callback {x:.2f}x faster than Python (whole run)")
    for preset, x in result.get("closed_loop_native_over_python_speedup", {}).items():
        lines.append(
            f"closed-loop LQG, {preset} preset: native loop {x:.2f}x faster than Python (whole run)"
        )
    m = result["machine_before"]
    lines.append(
        f"machine: {m['cpu_model']}, {m['usable_cpus']} usable CPUs, load average "
        f"{m['load_average_1_5_15_min'][0]:.2f} before, "
        f"{result['machine_after']['load_average_1_5_15_min'][0]:.2f} after "
        f"(real-time factors measured under that load; ratios are robust to it)"
    )
    design = next(
        (r["linearize_and_design_s"] for r in result["rows"] if "linearize_and_design_s" in r),
        None,
    )
    if design is not None:
        lines.append(f"linearize + LQR/Kalman design: {design:.3f} s")
    tp: Any = result.get("throughput")
    if tp is not None:
        lines.append(
            f"study throughput: {tp['workers_1']['runs_per_min']:.1f} runs/min on 1 worker, "
            f"{tp['workers_n']['runs_per_min']:.1f} on {tp['workers_all']} "
            f"(parallel efficiency {100 * tp['parallel_efficiency']:.0f} %); projected 100-run "
            f"weight study {list(tp['projected_100_runs_s'].values())[-1]:.0f} s"
        )
        for key in ("rollout", "scene_rollout"):
            if key in tp:
                lines.append(f"mujoco.rollout, {tp[key]['model']}: {tp[key]}")
    return lines


# the previous one-row entry points, kept for callers (each now interleaved)
def passenger_benchmark(duration: float = 10.0, repeat: int = 5) -> dict:
    """One interleaved row: the driven passenger run vs bare stepping."""
    return measure_twins([passenger_twin(duration)], repeat)[0]


def car_benchmark(duration: float = 10.0, repeat: int = 5) -> dict:
    """One interleaved row: the car alone with the default (native if built) tyres."""
    return measure_twins(
        car_twins(duration, paths=("native",)) or car_twins(duration, paths=("python",)), repeat
    )[0]


def scene_benchmark(duration: float = 10.0, repeat: int = 5) -> dict:
    """One interleaved row: the scene with the default (native if built) tyres."""
    return measure_twins(
        scene_twins(duration, paths=("native",)) or scene_twins(duration, paths=("python",)), repeat
    )[0]
