"""``ridecomfort bench``: interleaved run/bare speed figures, written to bench.json."""

from __future__ import annotations

from pathlib import Path

from ridecomfort_mj.errors import ParameterError

#: Fewest repeats the command accepts (best of N; the ratios' spread needs several rounds).
MIN_REPEAT = 5


def register(sub) -> None:
    p = sub.add_parser(
        "bench",
        help="benchmark: run/bare ratios and real-time factors, interleaved",
        description="Time each model's run (inputs, callbacks, recording) interleaved with "
        "its bare twin mujoco.mj_step(model, data, nstep) on the same model, best "
        "of N rounds; print run/bare ratios with their spread and the real-time "
        "factors, and write bench.json (keys: docs/speed.md). The car and the "
        "scene are measured with the native (C) and the Python tyre callback. "
        "Ratios are robust to other load on the machine; absolute real-time "
        "factors are not (the load average is recorded).",
    )
    p.add_argument("--out", type=Path, default=Path("results/bench"), help="output directory")
    p.add_argument("--duration", type=float, default=10.0, help="simulated seconds per run (> 0)")
    p.add_argument(
        "--repeat",
        type=int,
        default=MIN_REPEAT,
        help=f"interleaved rounds per figure (>= {MIN_REPEAT}; the best is kept)",
    )
    p.add_argument(
        "--no-throughput",
        action="store_true",
        help="skip the study-throughput part (1 vs all workers, ~2 min)",
    )
    p.set_defaults(func=run)


def run(args) -> int:
    if not args.duration > 0:
        raise ParameterError(f"--duration must be > 0 s, got {args.duration}")
    if args.repeat < MIN_REPEAT:
        raise ParameterError(
            f"--repeat must be >= {MIN_REPEAT} (best of N with a spread), got {args.repeat}"
        )
    from ridecomfort_mj import io
    from ridecomfort_mj.studies import benchmark
    from ridecomfort_mj.studies.control import closed_loop_benchmark

    def progress(done, total, what):
        print(f"[{done}/{total}] {what} ...", flush=True)

    result = benchmark.benchmark(args.duration, args.repeat, progress=progress)
    print("measuring closed loop (its own best-of, not interleaved) ...", flush=True)
    closed = closed_loop_benchmark(args.duration, args.repeat)
    closed.setdefault("interleaved", False)
    closed.setdefault("build_and_equilibrium_s", None)  # not measured by that row
    closed.setdefault("stepper", str(closed.get("integrator") or "rk4").lower())
    closed["rtf"] = closed["real_time_factor"]
    closed.setdefault("error_vs_reference_pct", None)
    result["rows"].append(closed)
    result["versions"] = io.versions()
    print(benchmark.format_table(result["rows"]))
    for r in result["rows"]:
        if r.get("error_vs_reference_pct") is not None:
            print(
                f"{r['model']}: {r['stepper']} at {1e3 * r['timestep_s']:g} ms, largest error "
                f"{r['error_vs_reference_pct']:.3f} % ({r['error_figure']}) against RK4 at "
                f"{1e3 * r['reference_timestep_s']:g} ms"
            )
    for kind, x in result["native_over_python_speedup"].items():
        print(f"{kind}: native tyre callback {x:.2f}x faster than Python (whole run)")
    for preset, x in result.get("closed_loop_native_over_python_speedup", {}).items():
        print(
            f"closed-loop LQG, {preset} preset: native loop {x:.2f}x faster than Python (whole run)"
        )
    m = result["machine_before"]
    print(
        f"machine: {m['cpu_model']}, {m['usable_cpus']} usable CPUs, load average "
        f"{m['load_average_1_5_15_min'][0]:.2f} before, "
        f"{result['machine_after']['load_average_1_5_15_min'][0]:.2f} after "
        f"(real-time factors measured under that load; ratios are robust to it)"
    )
    design = closed.get("linearize_and_design_s")
    if design is not None:
        print(f"linearize + LQR/Kalman design: {design:.3f} s")
    if not args.no_throughput:
        from ridecomfort_mj.studies.throughput import study_throughput

        print("measuring study throughput (weight-study runs, 1 vs all workers) ...", flush=True)
        tp = study_throughput(duration=args.duration)
        result["throughput"] = tp
        print(
            f"study throughput: {tp['workers_1']['runs_per_min']:.1f} runs/min on 1 worker, "
            f"{tp['workers_n']['runs_per_min']:.1f} on {tp['workers_all']} "
            f"(parallel efficiency {100 * tp['parallel_efficiency']:.0f} %); projected 100-run "
            f"weight study {list(tp['projected_100_runs_s'].values())[-1]:.0f} s"
        )
        for key in ("rollout", "scene_rollout"):
            if key in tp:
                print(f"mujoco.rollout, {tp[key]['model']}: {tp[key]}")
    io.atomic_write_json(args.out / "bench.json", result)
    print(f"wrote {args.out / 'bench.json'}")
    return 0
