"""``ridecomfort study sweep-effort``: the front of control at equal effort, per preset.

``study sweep-effort [--passenger A,B] [--R-values ...] [--choose] --out DIR`` sweeps R on
the effort budget's reference road (ISO 8608 class B, seed 0) for each passenger preset
and writes ``sweep_effort.json`` (rows, budget, provenance), ``sweep_effort.csv`` (one
line per design) and ``sweep_effort.png`` (ARC reduction against peak force, mean power
and ISO a_w,z, and each design's smallest destabilising delay;
:func:`ridecomfort_mj.plotting.effort.effort_front_figure`). ``--choose`` adds the R chosen from
the budget per preset (:func:`ridecomfort_mj.studies.effort.choose_R`; slower).
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from ridecomfort_mj.cli import _common
from ridecomfort_mj.cli._common import ProgressBar
from ridecomfort_mj.cli.control_options import add_observer_argument as _observer_arg
from ridecomfort_mj.cli.control_options import floats as _floats
from ridecomfort_mj.cli.options import add_effort_arguments, effort_budget_from_args
from ridecomfort_mj.errors import ParameterError
from ridecomfort_mj.passenger.parameters import DEFAULT_PRESET, LEGACY_PRESET


def register_study(sub) -> None:
    p = sub.add_parser(
        "sweep-effort",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter,
        help="control at equal effort: ARC reduction vs peak force, power, ISO a_w,z and "
        "delay crossover per passenger preset (JSON, CSV, PNG)",
    )
    p.add_argument(
        "--passenger",
        default=",".join(dict.fromkeys((DEFAULT_PRESET, LEGACY_PRESET))),
        metavar="PRESET[,PRESET...]",
        help="comma-separated passenger presets (docs/passenger.md, 'Presets')",
    )
    p.add_argument(
        "--R-values",
        dest="R_values",
        default="3e-6,1e-5,3e-5,1e-4,3e-4,1e-3",
        help="comma-separated control weights R [1/N^2]",
    )
    p.add_argument("--duration", type=float, default=10.0, help="reference road duration [s] (> 0)")
    p.add_argument("--speed", type=float, default=25.0, help="car speed [m/s] (> 0)")
    p.add_argument(
        "--max-delay-ms",
        type=float,
        default=100.0,
        help="end of the delay scan for each design's destabilising delay [ms] (longer "
        "scans cost seconds per design)",
    )
    p.add_argument(
        "--choose",
        action="store_true",
        help="also pick R from the budget per preset (bisection; robustness runs on A-C, bump)",
    )
    _observer_arg(p)
    add_effort_arguments(p, duration_help="default: --duration")
    p.add_argument("--out", type=Path, required=True, metavar="DIR", help="output directory")
    p.add_argument("--force", action="store_true", help="replace a non-empty foreign --out")
    p.set_defaults(func=run_sweep_effort)


def _presets(text: str) -> list[str]:
    from ridecomfort_mj.passenger.parameters import passenger_preset

    names = [n.strip() for n in text.split(",") if n.strip()]
    if not names:
        raise ParameterError("--passenger is empty: give one or more preset names")
    for n in names:
        passenger_preset(n)  # an unknown name lists the valid ones
    if len(set(names)) != len(names):
        raise ParameterError(f"--passenger names a preset twice: {text!r}")
    return names


def _grid(max_delay: float) -> list[float]:
    from ridecomfort_mj.studies import effort as E

    if not (max_delay > 0 and max_delay <= 500):
        raise ParameterError(f"--max-delay-ms must lie in (0, 500] ms, got {max_delay}")
    d = 1e-3 * max_delay
    grid = [x for x in E.SWEEP_DELAYS if x < d]
    return [*grid, d]


def run_sweep_effort(args) -> int:
    from ridecomfort_mj import io
    from ridecomfort_mj.io import resultdir
    from ridecomfort_mj.plotting import effort as plots
    from ridecomfort_mj.studies import effort as E

    if not (args.duration > 0 and args.duration < 1e4):
        raise ParameterError(f"--duration must be > 0 s, got {args.duration}")
    if not (args.speed > 0 and args.speed < 1e3):
        raise ParameterError(f"--speed must be > 0 m/s, got {args.speed}")
    presets = _presets(args.passenger)
    Rs = _floats(args.R_values, "--R-values")
    if any(not (r > 0) for r in Rs):
        raise ParameterError(f"--R-values must be > 0 [1/N^2], got {args.R_values!r}")
    delays = _grid(args.max_delay_ms)
    budget = effort_budget_from_args(args, duration=args.duration, speed=args.speed)
    resultdir.check_out_dir(args.out, force=args.force)
    t0 = time.perf_counter()
    prog = ProgressBar("study sweep-effort", total=len(presets) * (len(Rs) + 1 + int(args.choose)))
    res = E.effort_sweep(
        presets,
        Rs,
        budget=budget,
        delays=delays,
        choose=args.choose,
        observer=args.observer,
        progress=prog,
    )
    prog.close()
    rows = E.sweep_rows(res)
    record = {
        **res,
        "command": "study sweep-effort",
        "versions": io.versions(),
        "parameters": {n: io.params_dict(_params(n)) for n in presets},
    }
    with _common.out_folder(args) as stage:
        io.atomic_write_json(stage / "sweep_effort.json", record)
        io.atomic_write_bytes(stage / "sweep_effort.csv", E.effort_csv(rows).encode())
        io.save_figure(plots.effort_front_figure(res), stage / "sweep_effort.png")
    for name, entry in res["presets"].items():
        print(f"{name} (passive ARC {entry['passive_arc']:.4g} s on class {res['road']}):")
        for r in entry["rows"]:
            print("  " + _row_text(r))
        ch = entry.get("choice")
        if ch:
            print(
                "  budget: " + ch["error"]
                if "error" in ch
                else f"  budget: R {ch['R_per_N2']:.3g} ({ch['binding']} binding) -> "
                + _row_text(ch["design"])
            )
    print(
        f"wrote {args.out}/sweep_effort.json, sweep_effort.csv, sweep_effort.png in "
        f"{time.perf_counter() - t0:.0f} s"
    )
    return 0


def _params(name: str):
    from ridecomfort_mj.passenger.parameters import passenger_preset

    return passenger_preset(name)


def _row_text(r: dict) -> str:
    dd = r.get("destabilising_delay_s")
    br = r.get("destabilising_delay_bracket_s") or [None, None]
    delay = (
        f"unstable from {1e3 * dd:.0f} ms"
        if dd is not None
        else f"stable to {1e3 * br[0]:.0f} ms"
        if br[0] is not None
        else ""
    )
    if r.get("diverged"):
        return f"R {r['R_per_N2']:8.2g}: DIVERGES on the reference road; delay {delay}"
    f = r["peak_force_n"]
    return (
        f"R {r['R_per_N2']:8.2g}: ARC {r['arc_reduction_pct']:5.1f} %, a_w,z "
        f"{r['iso_a_w_z_change_pct']:+5.1f} %, peak F {f['hip']:.1f}/{f['lumbar']:.1f}/"
        f"{f['thorax']:.1f} N, mean |P| {r['mean_abs_power_w']:.3g} W, "
        f"{'within' if r['meets_budget'] else 'over'} budget, delay {delay}"
    )
