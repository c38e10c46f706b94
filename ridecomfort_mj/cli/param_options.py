"""The ``--vehicle FILE`` and ``--seat-params FILE`` options of simulate, demo, study control
and sweep.

:func:`add_param_options` adds them to a parser; :func:`vehicle_from_args` and
:func:`seat_from_args` read the files (:mod:`ridecomfort_mj.io.params`, ParameterError ->
exit 2 naming the field); :func:`copy_param_files` copies the files used into the result
directory (``OUT/parameters/vehicle.toml``, ``seat.toml``) and returns the record for the
result's JSON.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from ridecomfort_mj.io import atomic_write_bytes
from ridecomfort_mj.parameter_files import as_record, load_seat_file, load_vehicle_file
from ridecomfort_mj.passenger.parameters import Seat
from ridecomfort_mj.vehicle.parameters import VehicleParameters

PARAMETERS_DIR = "parameters"


def add_param_options(p) -> None:
    """Add ``--vehicle FILE`` and ``--seat-params FILE`` to parser `p`.

    The seat's file option is ``--seat-params``, not ``--seat``: ``--seat`` already names
    the seat *position* (fl, fr, rl, rr) on simulate and sweep, and a run needs both."""
    p.add_argument(
        "--vehicle",
        type=Path,
        default=None,
        metavar="FILE",
        help="vehicle parameter file (TOML; template: `ridecomfort params show "
        "vehicle`); default Table 13",
    )
    p.add_argument(
        "--seat-params",
        dest="seat_params",
        type=Path,
        default=None,
        metavar="FILE",
        help="seat parameter file (TOML; template: `ridecomfort params show seat`); "
        "default Tables 5 and 9 with the lumbar support moved to push 40 N (docs/passenger.md)",
    )


def vehicle_from_args(args) -> VehicleParameters:
    """The vehicle parameters of ``--vehicle`` (Table 13 without it)."""
    path = getattr(args, "vehicle", None)
    return VehicleParameters() if path is None else load_vehicle_file(path)


def seat_from_args(args) -> Seat:
    """The seat parameters of ``--seat-params`` (Tables 5 and 9 without it)."""
    path = getattr(args, "seat_params", None)
    return Seat() if path is None else load_seat_file(path)


def copy_param_files(args, out: Path, **used) -> dict:
    """Copy the parameter files named on the command line into ``out/parameters/``.

    `used` maps a kind to the parameter object the run used (e.g. ``vehicle=vp``); the
    returned dict (for the result JSON) records, per kind, the file it came from, its
    copy and every field's value, unit and source."""
    from ridecomfort_mj.cli.options import is_parameter_file

    record = {}
    for kind, attr in (("vehicle", "vehicle"), ("seat", "seat_params"), ("passenger", "passenger")):
        path = getattr(args, attr, None)
        if kind == "passenger" and (path is None or not is_parameter_file(path)):
            path = None  # a preset name: recorded with the result, nothing to copy
        entry: dict[str, Any] = {"file": None, "copy": None}
        if path is not None:
            dest = Path(out) / PARAMETERS_DIR / f"{kind}.toml"
            atomic_write_bytes(dest, Path(path).read_bytes())
            entry = {"file": str(path), "copy": str(dest.relative_to(out))}
        if kind in used:
            entry["values"] = as_record(used[kind])
        record[kind] = entry
    return record


def study_parameter_specs(args) -> tuple[str | dict, dict | None]:
    """(passenger, vehicle) of a resumable study (``study weights|standards``): the preset
    name when the passenger options select a preset, else the fields of the
    PassengerParameters (a file, ``--seat-params``, ``--lumbar-preload`` ...); None or the
    fields of the ``--vehicle`` file. Both enter the study's parameters, so runs with other
    parameters are never mixed on resume."""
    from ridecomfort_mj.cli.options import passenger_spec_from_args
    from ridecomfort_mj.io import params_dict

    spec = passenger_spec_from_args(args)
    passenger = spec if isinstance(spec, str) else params_dict(spec)
    vehicle = (
        None if getattr(args, "vehicle", None) is None else params_dict(vehicle_from_args(args))
    )
    return passenger, vehicle
