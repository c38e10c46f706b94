"""``ridecomfort bench``: interleaved run/bare speed figures
(:func:`ridecomfort_mj.studies.benchmark.run`; options: its ``BenchOptions``), written to
``bench.json`` with the summary printed."""

from __future__ import annotations

from pathlib import Path

from ridecomfort_mj.cli.options import add_settings, from_args
from ridecomfort_mj.studies.benchmark import BenchOptions


def register(sub) -> None:
    p = sub.add_parser(
        "bench",
        help="benchmark: run/bare ratios and real-time factors, interleaved",
        description="Time each model's run (inputs, callbacks, recording) interleaved with "
        "its bare twin mujoco.mj_step(model, data, nstep) on the same model, best of N rounds; "
        "print run/bare ratios with their spread and the real-time factors, and write "
        "bench.json (keys: docs/speed.md). The car and the scene are measured with the native "
        "(C) and the Python tyre callback. Ratios are robust to other load on the machine; "
        "absolute real-time factors are not (the load average is recorded).",
    )
    p.add_argument("--out", type=Path, default=Path("results/bench"), help="output directory")
    add_settings(p, BenchOptions)
    p.set_defaults(func=run)


def run(args) -> int:
    from ridecomfort_mj import io
    from ridecomfort_mj.studies import benchmark

    options = from_args(BenchOptions, args)
    result = benchmark.run(options, echo=lambda line: print(line, flush=True))
    print("\n".join(benchmark.summary_lines(result)))
    io.atomic_write_json(args.out / "bench.json", result)
    print(f"wrote {args.out / 'bench.json'}")
    return 0
