"""The ``--vehicle FILE`` / ``--seat-params FILE`` options, now in
:mod:`ridecomfort_mj.cli.options` (this name kept for one release)."""

from ridecomfort_mj.cli.options import (
    PARAMETERS_DIR,
    add_param_options,
    copy_param_files,
    seat_from_args,
    study_parameter_specs,
    vehicle_from_args,
)

__all__ = [
    "PARAMETERS_DIR",
    "add_param_options",
    "copy_param_files",
    "seat_from_args",
    "study_parameter_specs",
    "vehicle_from_args",
]
