"""Moved to :mod:`ridecomfort_mj.plotting` (kept one release for scripts that import
``ridecomfort_mj.plots``)."""

from ridecomfort_mj.plotting.core import phase_on_branch, pyplot
from ridecomfort_mj.plotting.effort import effort_front_figure
from ridecomfort_mj.plotting.passenger import (
    CHANNEL_LABELS,
    apparent_mass_figure,
    disc_response_figure,
    heave_impulse_figure,
    transmissibility_figure,
)
from ridecomfort_mj.plotting.standards import weighting_figure
from ridecomfort_mj.plotting.vehicle import (
    cg_heave_figure,
    road_figure,
    step_steer_figure,
    suspension_figure,
)

__all__ = [
    "CHANNEL_LABELS",
    "apparent_mass_figure",
    "cg_heave_figure",
    "disc_response_figure",
    "effort_front_figure",
    "heave_impulse_figure",
    "phase_on_branch",
    "pyplot",
    "road_figure",
    "step_steer_figure",
    "suspension_figure",
    "transmissibility_figure",
    "weighting_figure",
]
