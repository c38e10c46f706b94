"""The ``--vehicle FILE`` / ``--seat-params FILE`` options, now in
:mod:`ridecomfort_mj.cli.options` (this name kept for one release)."""

from ridecomfort_mj.cli.options import (
    add_param_options,
    copy_param_files,
    seat_from_args,
    study_parameter_specs,
    vehicle_from_args,
)
from ridecomfort_mj.parameter_files import PARAMETERS_DIR

__all__ = [
    "PARAMETERS_DIR",
    "add_param_options",
    "copy_param_files",
    "seat_from_args",
    "study_parameter_specs",
    "vehicle_from_args",
]
