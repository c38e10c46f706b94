"""Moved to :mod:`ridecomfort_mj.parameter_files` (it builds the vehicle's and the
passenger's dataclasses, so it sits above them, not in ``io/``); this re-export stays for
one release."""

from ridecomfort_mj.parameter_files import *  # noqa: F403
from ridecomfort_mj.parameter_files import __all__  # noqa: F401
