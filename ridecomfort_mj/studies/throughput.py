"""Study throughput: runs per minute on 1 and all workers, scaling, and mujoco.rollout threads.

:func:`study_throughput` returns a JSON-ready dict for ``ridecomfort bench``:

* ``workers_1`` / ``workers_all``: the weight study's runs (car + one-way passenger + ARC
  energies, :func:`ridecomfort_mj.studies.weights.weights_run`) through the study runner's
  process pool with 1 and with all cores: wall time, runs per minute; worker start-up is
  included (it is part of what a user waits for).
* ``parallel_efficiency`` = T_1 / (N · T_N) [-] (1 = perfect; issue 7 goal ≥ 0.85 on 2 cores).
  These runs keep the passenger on RK4 (``stepper="rk4"``), the figures of before.
* ``one_process``: the same N runs as the study's default executor does them
  (:func:`ridecomfort_mj.studies.weights.run`, ``backend="batch"``: one process, cars
  through ``vehicle.run_many``, the passenger stepper its check picks), stepper check
  included; its speed-up over the N-worker pool and its mean weights' largest relative
  difference from the pool's (RK4).
* ``cost_vs_duration``: in-process (serial) wall time per run for several simulated
  durations, with a least-squares line (s per simulated s, fixed cost) and its R².
* ``cost_vs_runs``: process-pool wall time for several numbers of runs, with its line
  (s per run, start-up cost) and R².
* ``rollout``: the passenger-only driven run has no Python callbacks, so a batch of them
  can go through one :func:`mujoco.rollout.rollout` call on several threads; measured
  against the same batch on one thread and against ``passenger.drive`` one by one.
* ``scene_rollout``: scene runs over different roads with the native tyre callback (no
  GIL), :func:`ridecomfort_mj.scene.run_scenes` on 1 and on all threads, against
  :func:`ridecomfort_mj.scene.run_scene` one by one.

Every wall time is ``time.perf_counter`` in this process, after one warm-up run that
starts the runner's forkserver (a one-off ~1-2 s per calling process, paid by the first
study of a CLI call); result files go to temporary
directories removed afterwards.
"""

from __future__ import annotations

import dataclasses
import tempfile
import time

import mujoco
import numpy as np
from mujoco import rollout as mj_rollout

from ridecomfort_mj import passenger, road, scene, vehicle
from ridecomfort_mj.studies import runner, weights
from ridecomfort_mj.timing import best_of


def _line(x, y) -> dict:
    x, y = np.asarray(x, float), np.asarray(y, float)
    A = np.column_stack([x, np.ones_like(x)])
    (slope, icpt), *_ = np.linalg.lstsq(A, y, rcond=None)
    pred = A @ [slope, icpt]
    ss = float(np.sum((y - y.mean()) ** 2))
    r2 = 1.0 - float(np.sum((y - pred) ** 2)) / ss if ss > 0 else 1.0
    return {"slope": float(slope), "intercept": float(icpt), "r2": r2}


def _timed_study(
    n_runs: int, p: weights.WeightsParameters, *, backend: str, workers: int | None, seed: int
) -> float:
    return _timed_study_result(n_runs, p, backend=backend, workers=workers, seed=seed)[0]


def _timed_study_result(
    n_runs: int, p: weights.WeightsParameters, *, backend: str, workers: int | None, seed: int
) -> tuple[float, runner.StudyResult]:
    with tempfile.TemporaryDirectory(prefix="ridecomfort_throughput_") as tmp:
        t0 = time.perf_counter()
        res = runner.run_study(
            weights.STUDY,
            weights.weights_run,
            dataclasses.asdict(p),
            n_runs,
            seed=seed,
            out=tmp,
            backend=backend,
            workers=workers,
        )
        wall = time.perf_counter() - t0
    if res.failed:
        raise RuntimeError(f"throughput runs failed: {res.failed_runs()}")
    return wall, res


def study_throughput(
    n_runs: int | None = None,
    *,
    duration: float = 10.0,
    workers: int | None = None,
    durations=(2.0, 5.0, 10.0),
    run_counts: tuple[int, ...] | None = None,
    rollout: bool = True,
    one_process: bool = True,
    seed: int = 12345,
) -> dict:
    """Measure study throughput (see the module docstring).

    Parameters
    ----------
    n_runs : int, optional
        Runs for the 1-worker / all-worker comparison (default 8 per worker, at least 16).
    duration : float
        Simulated time per run [s] (the weight study's default 10 s).
    workers : int, optional
        "All workers" (default all cores).
    durations : sequence of float
        Simulated durations for the cost-vs-duration line [s].
    run_counts : sequence of int, optional
        Numbers of runs for the cost-vs-runs line (default N, 2N, 4N for N workers).
    rollout : bool
        Also measure mujoco.rollout threading on passenger-only runs.
    one_process : bool
        Also time the study's one-process batches (``one_process``).
    seed : int
        Study seed of the timed runs.

    Returns
    -------
    dict
        JSON-ready (see the module docstring).
    """
    nw = workers or runner.default_workers()
    n = n_runs or max(16, 8 * nw)
    p = weights.WeightsParameters(duration=duration, stepper="rk4").validate()
    # start the runner's forkserver (imports preloaded once per calling process) outside
    # the timings, so that neither the 1-worker nor the N-worker figure carries it alone
    _timed_study(1, dataclasses.replace(p, duration=1.0), backend="processes", workers=1, seed=seed)
    t1 = _timed_study(n, p, backend="processes", workers=1, seed=seed)
    tn, res_n = _timed_study_result(n, p, backend="processes", workers=nw, seed=seed)
    out = {
        "study": "weights (car + one-way passenger + ARC energies per run)",
        "run_duration_s": duration,
        "n_runs": n,
        "workers_all": nw,
        "workers_1": {"wall_s": t1, "runs_per_min": 60.0 * n / t1},
        "workers_n": {"wall_s": tn, "runs_per_min": 60.0 * n / tn},
        "speedup": t1 / tn,
        "parallel_efficiency": t1 / (nw * tn),
        "projected_100_runs_s": {"workers_1": 100.0 * t1 / n, f"workers_{nw}": 100.0 * tn / n},
    }
    # cost vs simulated duration: in process, no start-up
    weights.passenger_model()  # load once, outside the timing
    per = []
    for d in durations:
        pd = dataclasses.replace(p, duration=float(d)).validate()
        reps = 2
        t0 = time.perf_counter()
        for i in range(reps):
            weights.weights_run(dataclasses.asdict(pd), i, runner.run_seed(seed, i))
        per.append((time.perf_counter() - t0) / reps)
    out["cost_vs_duration"] = {
        "durations_s": list(map(float, durations)),
        "wall_s_per_run": per,
        "fit": _line(durations, per),
        "note": "serial, in process; slope = wall s per simulated s",
    }
    counts = run_counts or (nw, 2 * nw, 4 * nw)
    walls = [_timed_study(int(k), p, backend="processes", workers=nw, seed=seed) for k in counts]
    out["cost_vs_runs"] = {
        "n_runs": list(map(int, counts)),
        "wall_s": walls,
        "fit": _line(counts, walls),
        "note": f"process pool, {nw} workers; intercept = start-up cost",
    }
    if one_process:
        out["one_process"] = one_process_batches(
            n,
            duration=duration,
            seed=seed,
            pool_wall_s=tn,
            pool_mean=weights.summarize(res_n)["mean"],
        )
    if rollout:
        out["rollout"] = rollout_gain(duration=duration)
        if vehicle.native.library() is not None:
            out["scene_rollout"] = scene_rollout_gain(duration=duration)
    return out


def one_process_batches(
    n_runs: int,
    *,
    duration: float = 10.0,
    seed: int = 12345,
    pool_wall_s: float | None = None,
    pool_mean: list | None = None,
) -> dict:
    """Wall time of `n_runs` weight-study runs in one process (``backend="batch"``, the
    default stepper ``"auto"``, its check included), against the process pool's figures
    for the same runs when given.

    Parameters
    ----------
    n_runs : int
    duration : float
        Simulated time per run [s].
    seed : int
    pool_wall_s : float, optional
        The process pool's wall time for the same runs (RK4) [s].
    pool_mean : list of float, optional
        Its mean weights (``WeightsResult.mean``), for the agreement.

    Returns
    -------
    dict
        ``stepper``, ``timestep_s``, ``wall_s``, ``runs_per_min``; with the pool's figures
        ``speedup_over_pool`` and ``mean_weights_max_rel_diff`` [-].
    """
    p = weights.WeightsParameters(duration=duration)
    with tempfile.TemporaryDirectory(prefix="ridecomfort_throughput_") as tmp:
        t0 = time.perf_counter()
        res = weights.run(n_runs, out=tmp, seed=seed, params=p, backend="batch")
        wall = time.perf_counter() - t0
    if res.failed_runs:
        raise RuntimeError(f"throughput runs failed: {res.failed_runs}")
    out: dict = {
        "n_runs": int(n_runs),
        "run_duration_s": float(duration),
        "stepper": res.stepper["stepper"],
        "timestep_s": res.stepper["timestep_s"],
        "wall_s": wall,
        "runs_per_min": 60.0 * n_runs / wall,
    }
    if pool_wall_s is not None:
        out["speedup_over_pool"] = pool_wall_s / wall
    if pool_mean is not None:
        a, b = np.asarray(res.mean, float), np.asarray(pool_mean, float)
        out["mean_weights_max_rel_diff"] = float(np.max(np.abs(a - b) / np.abs(b)))
    return out


def rollout_gain(
    *, duration: float = 10.0, batch: int | None = None, nthread: int | None = None, repeat: int = 2
) -> dict:
    """Batch of passenger-only driven runs: one rollout call on 1 vs `nthread` threads.

    The batch is `batch` copies of one seat-track input (a class-B car run's rear-right
    seat motion); the cost per run does not depend on the input. ``drive_each_s`` is
    ``passenger.drive`` called run by run (single-threaded rollout + named signals).
    """
    nth = nthread or runner.default_workers()
    nb = batch or 2 * nth
    pm = weights.passenger_model()
    rd = weights.scaled_iso8608("B", vehicle.required_road_length(25.0, duration), seed=1)
    car = vehicle.run(rd, speed=25.0, duration=duration)
    inp = scene.seat_motion(car, "rr")
    m = pm.model
    dt = m.opt.timestep
    nstep = round((inp.t[-1] - inp.t[0]) / dt)
    t_sim = inp.t[0] + dt * np.arange(nstep)
    # the same initial state and controls as passenger.drive builds (its private helpers)
    ctrl, v0 = passenger.control_sequence(pm, inp, t_sim, None)
    d = mujoco.MjData(m)
    d.qpos[:] = pm.equilibrium.qpos
    d.qvel[:] = 0
    d.qvel[passenger.dof_addresses(m, passenger.SEAT_TRACK_JOINTS)] = v0
    d.ctrl[:] = ctrl[0]
    mujoco.mj_forward(m, d)
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    s0 = np.empty(mujoco.mj_stateSize(m, spec))
    mujoco.mj_getState(m, d, s0, spec)
    state0 = np.tile(s0, (nb, 1))
    ctrls = np.tile(ctrl[None], (nb, 1, 1))

    def best(fn):
        return best_of(fn, repeat)

    datas = [mujoco.MjData(m) for _ in range(nth)]
    t_1 = best(lambda: mj_rollout.rollout(m, datas[0], state0, ctrls))
    t_n = best(lambda: mj_rollout.rollout(m, datas, state0, ctrls))
    st1, _ = mj_rollout.rollout(m, datas[0], state0[:2], ctrls[:2])
    stn, _ = mj_rollout.rollout(m, datas, state0[:2], ctrls[:2])
    t_drive = best(lambda: [passenger.drive(pm, inp) for _ in range(nb)])
    return {
        "model": "passenger only (driven seat track), no Python callbacks",
        "batch": nb,
        "threads": nth,
        "sim_seconds_per_run": duration,
        "timestep_s": dt,
        "rollout_1_thread_s": t_1,
        f"rollout_{nth}_threads_s": t_n,
        "thread_speedup": t_1 / t_n,
        "thread_efficiency": t_1 / (nth * t_n),
        "drive_each_s": t_drive,
        "real_time_factor_1_thread": nb * duration / t_1,
        f"real_time_factor_{nth}_threads": nb * duration / t_n,
        "threads_identical_to_1_thread": bool(np.array_equal(st1, stn)),
    }


def scene_rollout_gain(
    *,
    duration: float = 10.0,
    batch: int | None = None,
    nthread: int | None = None,
    repeat: int = 5,
    speed: float = 25.0,
) -> dict:
    """Scene runs over `batch` class-B roads: :func:`scene.run_scenes` on 1 and on `nthread`
    threads and :func:`scene.run_scene` one by one, interleaved (round r runs the three in
    turn, reversed on odd rounds), best of `repeat`. Wall time of the whole call: the
    per-road equilibrium solve and the signals are serial Python, the stepping threaded.
    Thread gains need idle cores: unlike run/bare ratios they are not robust to load.
    """
    nth = nthread or runner.default_workers()
    nb = batch or 2 * nth
    pm = weights.passenger_model()
    sc = scene.build_scene(pm, visual=False)
    rds = [
        road.iso8608("B", vehicle.required_road_length(speed, duration), seed=k) for k in range(nb)
    ]
    modes = {
        "run_scenes_1_thread_s": lambda: scene.run_scenes(
            sc, rds, speed=speed, duration=duration, nthread=1
        ),
        f"run_scenes_{nth}_threads_s": lambda: scene.run_scenes(
            sc, rds, speed=speed, duration=duration, nthread=nth
        ),
        "run_scene_each_s": lambda: [
            scene.run_scene(sc, r, speed=speed, duration=duration) for r in rds
        ],
    }
    times: dict[str, list[float]] = {k: [] for k in modes}
    for r in range(repeat):
        for k in list(modes) if r % 2 == 0 else list(modes)[::-1]:
            t0 = time.perf_counter()
            modes[k]()
            times[k].append(time.perf_counter() - t0)
    best = {k: min(v) for k, v in times.items()}
    t_1, t_n = best["run_scenes_1_thread_s"], best[f"run_scenes_{nth}_threads_s"]
    return {
        "model": "scene (car + passenger, RK4), native tyre callback",
        "batch": nb,
        "threads": nth,
        "sim_seconds_per_run": duration,
        "repeats": repeat,
        "timestep_s": float(sc.model.opt.timestep),
        **best,
        "thread_speedup": t_1 / t_n,
        "thread_efficiency": t_1 / (nth * t_n),
        "speedup_over_run_scene_each": best["run_scene_each_s"] / t_n,
        f"real_time_factor_{nth}_threads": nb * duration / t_n,
    }
