"""``ridecomfort simulate``: the full car over a road (spec Chapter 3). Options: the settings
of :class:`ridecomfort_mj.studies.simulate.SimulateConfig` and the parameter choice; one
:func:`ridecomfort_mj.studies.simulate.run`, written by :func:`ridecomfort_mj.output.write`."""

from __future__ import annotations

import sys

from ridecomfort_mj.cli import _common, options
from ridecomfort_mj.studies import simulate as sim


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "simulate",
        help="drive the full car over an ISO 8608 road, a bump or a measured profile",
        description="Full-car run (spec Chapter 3): Dugoff tyres, ISO 8608 roads (left/right "
        "tracks), optional 1-degree-style step steer. Writes summary.json, run.json + run.npz "
        "(for `ridecomfort render DIR`), signals.npz and PNG plots to --out.",
    )
    options.add_settings(p, sim.SimulateConfig)
    p.add_argument("--out", required=True, metavar="DIR", help="output directory (created)")
    _common.add_force(p)
    options.add_settings(p, options.ParameterChoice)
    p.set_defaults(func=run)


def run(args) -> int:
    from ridecomfort_mj import output
    from ridecomfort_mj.io import resultdir

    arguments = {k: v for k, v in vars(args).items() if k != "func"}
    cfg = options.from_args(sim.SimulateConfig, args, arguments=arguments)
    resultdir.check_out_dir(args.out, force=args.force)
    sim.check_memory(cfg)
    cfg = cfg.with_parameters(options.choice(args))
    # staged from the start: the folder shows the run under way; a stopped run leaves
    # nothing in --out
    with _common.out_folder(args) as stage:
        bar = _common.ProgressBar(f"simulate {cfg.mode}", duration=cfg.duration)
        pbar = _common.ProgressBar("simulate passenger (one-way)", duration=cfg.duration)
        try:
            result = sim.run(cfg, progress=bar, passenger_progress=pbar)
            bar.finish()
            pbar.finish()
        finally:
            bar.close()
            pbar.close()
        for line in result.warning_lines():
            print(f"ridecomfort simulate: warning: {line}", file=sys.stderr)
        written = output.write(
            result, stage, command=_common.command_line(), plots=cfg.plots, staged=False
        )
    print(f"wrote {args.out}/: {', '.join(written)}")
    return 0
