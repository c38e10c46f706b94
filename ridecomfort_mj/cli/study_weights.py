"""``ridecomfort study weights``: the ARC weight study (spec Section 4.2.2, Table 17).

``ridecomfort study weights --runs 100 --out DIR [--workers N | --scheduler tcp://H:P |
--serial] [--seed S] [--duration D] [--road-class B]`` → ``DIR/weights.json``
(``terms``, ``mean``, ``std``, ``cv_pct``, ``min_energy_term_counts``, ``failed_runs``,
parameters, seed, versions), ``DIR/weights.png`` and one result file per run in
``DIR/runs/`` (rerun the same command to resume).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ridecomfort_mj.cli import _common
from ridecomfort_mj.cli.options import (
    add_executor_options,
    add_neck_argument,
    add_passenger_argument,
    add_plots_argument,
    add_road_argument,
    executor_from_args,
)
from ridecomfort_mj.cli.param_options import (
    add_param_options,
    copy_param_files,
    study_parameter_specs,
)


def add_executor_arguments(p: argparse.ArgumentParser) -> None:
    """The executor options (:func:`~ridecomfort_mj.cli.options.add_executor_options`) and
    --seed / --retry-failed / --no-progress of a resumable study."""
    add_executor_options(p, what="runs")
    p.add_argument(
        "--seed",
        type=int,
        default=0,
        help="study seed (>= 0); run i uses SeedSequence(seed, spawn_key=(i,))",
    )
    p.add_argument("--retry-failed", action="store_true", help="recompute runs stored as failed")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")


def executor_kwargs(args) -> dict:
    _common.writable_out(args.out)
    return {
        **executor_from_args(args),
        "progress": None if args.no_progress else _common.ProgressBar(f"study {args.study}"),
        "retry_failed": args.retry_failed,
    }


def register_study(sub) -> None:
    F = argparse.ArgumentDefaultsHelpFormatter
    p = sub.add_parser(
        "weights",
        formatter_class=F,
        help="ARC weights over N random roads (Section 4.2.2, Table 17)",
        description="N car runs over ISO 8608 roads, the rear-right passenger "
        "driven one-way by each; ARC energies and Eq. 83 weights, "
        "their mean, std and coefficient of variation.",
    )
    p.add_argument("--runs", type=int, default=100, help="number of random roads (>= 1)")
    p.add_argument("--out", required=True, type=Path, help="output directory")
    p.add_argument("--duration", type=float, default=10.0, help="simulated time per run [s]")
    p.add_argument("--speed", type=float, default=25.0, help="car speed [m/s]")
    add_road_argument(p, "B", help="ISO 8608 class A..H", old="--road-class")
    add_plots_argument(p, help="skip weights.png")
    add_passenger_argument(p)
    add_neck_argument(p)
    add_param_options(p)
    add_executor_arguments(p)
    p.set_defaults(func=run_weights)


def run_weights(args) -> int:
    import time

    from ridecomfort_mj.io import atomic_write_json
    from ridecomfort_mj.studies import weights

    passenger_spec, vehicle_spec = study_parameter_specs(args)
    params = weights.WeightsParameters(
        speed=args.speed,
        duration=args.duration,
        road_class=args.road,
        passenger=passenger_spec,
        vehicle=vehicle_spec,
        neck_deflection=args.neck_deflection,
    ).validate()
    t0 = time.perf_counter()
    result = weights.run(
        args.runs, out=args.out, seed=args.seed, params=params, **executor_kwargs(args)
    )
    result["wall_s_total"] = time.perf_counter() - t0
    result["command"] = " ".join(["ridecomfort", *sys.argv[1:]]) if sys.argv else None
    result["parameter_files"] = copy_param_files(args, Path(args.out))
    path = atomic_write_json(Path(args.out) / "weights.json", result)
    if not args.no_plots and result["n_used"]:
        weights.plot(result, Path(args.out) / "weights.png")
    print(format_table(result))
    prov = result["provenance"]
    print(
        f"{prov['n_computed_this_call']} runs computed, {prov['n_reused']} reused, "
        f"{prov['n_failed']} failed, {len(prov['corrupted_result_files'])} corrupted files "
        f"recomputed; {result['wall_s_total']:.1f} s; wrote {path}"
    )
    for f in result["failed_runs"]:
        print(f"FAILED: {f['error']}", file=sys.stderr)
    return 1 if result["failed_runs"] else 0


def format_table(result: dict) -> str:
    head = f"{'term':12s} {'mean':>10s} {'std':>10s} {'CV %':>7s} {'min-E runs':>10s}"
    lines = [head, "-" * len(head)]
    for k, m, s, c in zip(result["terms"], result["mean"], result["std"], result["cv_pct"]):

        def f(v, fmt):
            return format(v, fmt) if v is not None else "-"

        lines.append(
            f"{k:12s} {f(m, '10.3f')} {f(s, '10.3f')} {f(c, '7.1f')} "
            f"{result['min_energy_term_counts'][k]:10d}"
        )
    return "\n".join(lines)
