"""The seated passenger and its seat (Chapter 2): parameters, model, equilibrium, driven runs.

Layers inside, each importing only those before it:
``parameters`` (Tables 1-12) → ``geometry`` (Eq. 1-12) → ``mjcf`` (the MjSpec builder) →
``model`` (the compiled model and its readouts) → ``equilibrium`` (Section 2.6) →
``loader`` (:func:`load`: build, compile, settle) → ``drive`` (seat-track runs, signals).

Typical use::

    from ridecomfort_mj import passenger
    pm = passenger.load()                       # at static equilibrium
    pm.q0["L5S1_shear"]                         # static deflection [m]
    run = passenger.drive(pm, seat_track_input)
    run.signals["L4L5_axial"]                   # deflection time history [m]

Deflection names are ``<disc>_<direction>`` with disc in
:data:`~ridecomfort_mj.passenger.parameters.DISCS` and direction axial (compression
positive), shear, rotary (see docs/passenger.md). The runs record the chain's joint
reading; :func:`interface_deflections` gives a disc's deflection between its two
interface points (the spec's, Tables 10-11), and :func:`neck_deflections` puts the chosen
reading of the neck (:data:`NECK_READINGS`) where ARC reads it.
"""

from ridecomfort_mj.errors import DivergenceError, EquilibriumError
from ridecomfort_mj.passenger.drive import (
    SEAT_CONTACT_ACTUATORS,
    SEAT_TRACK_COLUMNS,
    DrivenRun,
    SeatTrackInput,
    backrest_record,
    contact_summary,
    control_sequence,
    departure_from_reference,
    drive,
    equilibrium_record,
    passenger_parameters,
    passenger_record,
    read_seat_track_csv,
    save_passenger_run,
    signals_from_sensordata,
)
from ridecomfort_mj.passenger.equilibrium import (
    SETTLE_LOAD_STEPS,
    SUPPORT_STEP,
    UNILATERAL,
    adjust_supports,
    element_stiffness,
    set_drive_feedforward,
    settle,
    settle_preload,
    solve_equilibrium,
    solve_preload,
)
from ridecomfort_mj.passenger.loader import (
    HEADER,
    STEP_RULES,
    all_engaged_fastest_eigenvalue,
    load,
    passenger_timestep,
    passenger_xml,
    write_passenger_mjcf,
)
from ridecomfort_mj.passenger.model import (
    DEFAULT_NECK_READING,
    DEFLECTIONS,
    DRIVE_ACTUATORS,
    EQUILIBRIUM_TOLERANCE,
    INACTIVE_GAP,
    NECK_READINGS,
    RK4_STABILITY_LIMIT,
    SEAT_ACTUATORS,
    SEAT_COMPLIANCES,
    SEAT_TRACK_JOINTS,
    DiscKinematics,
    Equilibrium,
    PassengerModel,
    dof_addresses,
    element_deflections,
    fastest_eigenvalue,
    interface_deflection,
    interface_deflections,
    interface_deflections_world,
    neck_deflections,
    passenger_dof_joints,
    qpos_addresses,
    rest_length,
    static_readout,
)

__all__ = [
    "DEFAULT_NECK_READING",
    "DEFLECTIONS",
    "DRIVE_ACTUATORS",
    "EQUILIBRIUM_TOLERANCE",
    "HEADER",
    "INACTIVE_GAP",
    "NECK_READINGS",
    "RK4_STABILITY_LIMIT",
    "SEAT_ACTUATORS",
    "SEAT_COMPLIANCES",
    "SEAT_CONTACT_ACTUATORS",
    "SEAT_TRACK_COLUMNS",
    "SEAT_TRACK_JOINTS",
    "SETTLE_LOAD_STEPS",
    "STEP_RULES",
    "SUPPORT_STEP",
    "UNILATERAL",
    "DiscKinematics",
    "DrivenRun",
    "Equilibrium",
    "PassengerModel",
    "SeatTrackInput",
    "all_engaged_fastest_eigenvalue",
    "backrest_record",
    "contact_summary",
    "control_sequence",
    "departure_from_reference",
    "dof_addresses",
    "drive",
    "element_deflections",
    "element_stiffness",
    "equilibrium_record",
    "fastest_eigenvalue",
    "interface_deflection",
    "interface_deflections",
    "interface_deflections_world",
    "load",
    "neck_deflections",
    "passenger_dof_joints",
    "passenger_parameters",
    "passenger_record",
    "passenger_timestep",
    "passenger_xml",
    "qpos_addresses",
    "read_seat_track_csv",
    "rest_length",
    "save_passenger_run",
    "set_drive_feedforward",
    "settle",
    "settle_preload",
    "signals_from_sensordata",
    "solve_equilibrium",
    "solve_preload",
    "static_readout",
    "write_passenger_mjcf",
]

from ridecomfort_mj.passenger.drive import (
    RUNAWAY_ROTATION,
    RUNAWAY_TRANSLATION,
    check_runaway,
)

# The passenger's tables and geometry, as the flat module exposed them.
from ridecomfort_mj.passenger.geometry import PassengerGeometry
from ridecomfort_mj.passenger.mjcf import build_passenger_spec
from ridecomfort_mj.passenger.parameters import (
    BACKRESTS,
    DEFAULT_PRESET,
    DISC_DIRECTIONS,
    DISCS,
    LEGACY_PRESET,
    MUSCLES,
    OPEN_PAD_PRESET,
    PASSENGER_PRESETS,
    PassengerParameters,
    passenger_preset,
    preset_name,
)

__all__ += [
    "BACKRESTS",
    "DEFAULT_PRESET",
    "DISCS",
    "DISC_DIRECTIONS",
    "LEGACY_PRESET",
    "MUSCLES",
    "OPEN_PAD_PRESET",
    "PASSENGER_PRESETS",
    "RUNAWAY_ROTATION",
    "RUNAWAY_TRANSLATION",
    "DivergenceError",
    "EquilibriumError",
    "PassengerGeometry",
    "PassengerParameters",
    "adjust_supports",
    "build_passenger_spec",
    "check_runaway",
    "passenger_preset",
    "preset_name",
]
