"""Arguments of the active-seat studies (``study control|actuator|backrest|limits``,
the sweeps and ``study sweep-effort``): the observer and design options, the common
duration/speed/seed/out, number lists, and their checks."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ridecomfort_mj import road as road_mod
from ridecomfort_mj.cli import _common as _cli_common
from ridecomfort_mj.cli.options import (
    add_seed_argument,
    executor_from_args,
    passenger_parameters_from_args,
    vehicle_from_args,
)
from ridecomfort_mj.errors import ParameterError


def add_observer_argument(p) -> None:
    p.add_argument(
        "--observer",
        choices=("spec", "seat-track-input"),
        default="spec",
        help="spec: the three seat displacement sensors, disturbances as noise "
        "(Eq. 88-89); seat-track-input: an extension that also measures the "
        "seat-track motion (accelerometer + rate gyro)",
    )


def add_design_arguments(p) -> None:
    add_observer_argument(p)
    p.add_argument(
        "--design",
        choices=("arc", "comfort"),
        default="arc",
        help="arc: the spec's LQR cost (Eq. 86-87); comfort: ARC plus the "
        "ISO-weighted seat and head accelerations (beyond the spec)",
    )
    p.add_argument(
        "--R", type=float, default=1e-4, dest="R", help="control weight R [1/N^2] (Table 18: 1e-4)"
    )
    p.add_argument(
        "--comfort-weights",
        default=None,
        metavar="seat_z=RHO,seat_x=RHO,head_z=RHO",
        help="comfort weights rho [s^4/m^2] per channel (default: the recommended "
        "design of docs/control.md); only with --design comfort",
    )


def comfort_weights_arg(text: str | None, design: str) -> dict | None:
    """Parse ``--comfort-weights`` (``None`` keeps the library default)."""
    from ridecomfort_mj.control import COMFORT_CHANNELS

    if text is None:
        return None
    if design != "comfort":
        raise ParameterError("--comfort-weights needs --design comfort")
    out = {}
    for item in text.split(","):
        name, sep, val = item.partition("=")
        name = name.strip()
        if not sep or name not in COMFORT_CHANNELS:
            raise ParameterError(
                f"--comfort-weights must be channel=rho pairs with channels "
                f"{', '.join(COMFORT_CHANNELS)}, got {item!r}"
            )
        try:
            v = float(val)
        except ValueError:
            raise ParameterError(f"--comfort-weights: {name} needs a number, got {val!r}") from None
        if not (np.isfinite(v) and v >= 0):
            raise ParameterError(f"--comfort-weights: {name} must be >= 0 s^4/m^2, got {v}")
        out[name] = v
    return out


def check_R(R: float) -> None:
    if not (np.isfinite(R) and R > 0):
        raise ParameterError(f"--R must be a positive number [1/N^2], got {R}")


def add_study_arguments(p) -> None:
    p.add_argument("--duration", type=float, default=10.0, help="simulated time [s] (> 0)")
    p.add_argument("--speed", type=float, default=25.0, help="car speed [m/s]")
    add_seed_argument(p)
    p.add_argument("--out", type=Path, required=True, metavar="DIR", help="output directory")


def floats(text: str, what: str) -> list[float]:
    try:
        vals = [float(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise ParameterError(f"{what} must be comma-separated numbers, got {text!r}") from None
    if not vals:
        raise ParameterError(f"{what} is empty")
    return vals


def check_study_arguments(args) -> None:
    if not (np.isfinite(args.duration) and args.duration > 0):
        raise ParameterError(f"--duration must be > 0 s, got {args.duration}")
    if not (np.isfinite(args.speed) and args.speed > 0):
        raise ParameterError(f"--speed must be > 0 m/s, got {args.speed}")
    args.road = road_mod.road_name(args.road, what="--road")
    _cli_common.writable_out(args.out)


def execution(args):
    """The :class:`~ridecomfort_mj.studies.control.Execution` of the executor options
    (:func:`~ridecomfort_mj.cli.options.executor_from_args`)."""
    from ridecomfort_mj.studies import control as S

    return S.Execution(
        out=args.out,
        **executor_from_args(args),
        progress=_cli_common.ProgressBar("sweep points"),
    )


def ride_arguments(args) -> dict:
    """The ride and passenger of a study's arguments (keywords of the library calls)."""
    return dict(
        road=args.road,
        duration=args.duration,
        speed=args.speed,
        seed=args.seed,
        observer=args.observer,
        passenger=passenger_parameters_from_args(args),
        vehicle_params=None if getattr(args, "vehicle", None) is None else vehicle_from_args(args),
    )


def number_list(text: str | None, flag: str, scale: float = 1.0, positive: bool = False):
    """A comma-separated option times `scale` (None: the library's default); each >= 0
    (> 0 with `positive`)."""
    if text is None:
        return None
    vals = [scale * v for v in floats(text, flag)]
    if any(not (v > 0 if positive else v >= 0) for v in vals):
        raise ParameterError(f"{flag} must be {'> 0' if positive else '>= 0'}")
    return vals
