"""Natural frequencies of the car from the mjd_transitionFD linearisation, and Table 13's
expected values."""

from __future__ import annotations

import dataclasses
import math

import mujoco
import numpy as np

from ridecomfort_mj import road as road_mod
from ridecomfort_mj.vehicle.car import (
    load_model,
    set_initial_state,
    solve_static_equilibrium,
)
from ridecomfort_mj.vehicle.parameters import VehicleParameters
from ridecomfort_mj.vehicle.tyre import TyreForces

# ---------------------------------------------------------------- linearisation


@dataclasses.dataclass(frozen=True)
class Mode:
    """One oscillatory mode of the linearised car.

    Attributes
    ----------
    frequency : float
        Undamped natural frequency |s| / 2π [Hz].
    damping_ratio : float
        −Re(s) / |s| [-].
    dominant : tuple of str
        DOF names (:func:`dof_names`) carrying at least 10 % of the largest kinetic-energy
        share of the mode, at most three, largest first.
    """

    frequency: float  #: undamped natural frequency |s| / 2 pi [Hz]
    damping_ratio: float  #: -Re(s) / |s| [-]
    dominant: tuple[str, ...]  #: DOFs carrying most of the mode's kinetic energy


def dof_names(model: mujoco.MjModel) -> list[str]:
    """A name for every DOF (free joint: x, y, z, roll, pitch, yaw).

    Parameters
    ----------
    model : mujoco.MjModel
        Any model.

    Returns
    -------
    list of str
        ``nv`` names: ``<joint>:<axis>`` for free and ball joints, the joint name for
        hinges and slides.

    Examples
    --------
    >>> import mujoco
    >>> from ridecomfort_mj.vehicle.modes import dof_names
    >>> m = mujoco.MjModel.from_xml_string(
    ...     "<mujoco><worldbody><body name='b'><freejoint name='f'/><geom size='.1'/>"
    ...     "<body><joint name='h'/><geom size='.1'/></body></body></worldbody></mujoco>")
    >>> dof_names(m)
    ['f:x', 'f:y', 'f:z', 'f:roll', 'f:pitch', 'f:yaw', 'h']
    """
    names = []
    for j in range(model.njnt):
        nm = model.joint(j).name
        if model.jnt_type[j] == mujoco.mjtJoint.mjJNT_FREE:
            names += [f"{nm}:{a}" for a in ("x", "y", "z", "roll", "pitch", "yaw")]
        elif model.jnt_type[j] == mujoco.mjtJoint.mjJNT_BALL:
            names += [f"{nm}:{a}" for a in ("rx", "ry", "rz")]
        else:
            names.append(nm)
    return names


def natural_frequencies(
    params: VehicleParameters | None = None,
    *,
    speed: float = 0.0,
    f_min: float = 0.3,
    f_max: float = 50.0,
) -> list[Mode]:
    """Oscillatory modes of the car at static equilibrium on a flat road.

    Linearisation by ``mjd_transitionFD`` (discrete, timestep dt) with the tyre callback
    installed; continuous eigenvalues ``s = log(lambda) / dt``. Modes with
    ``f_min <= |s|/2pi <= f_max`` [Hz] and Im(s) > 0 are returned, sorted by frequency.

    Parameters
    ----------
    params : VehicleParameters, optional
        Default Table 13.
    speed : float
        Forward speed of the linearisation [m/s].
    f_min, f_max : float
        Frequency window [Hz].

    Returns
    -------
    list of Mode
        Sorted by frequency.

    Examples
    --------
    Table 13's car: the bounce mode lies between the front ride frequency with the tyre in
    series (Eq. 68 with k k_t / (k + k_t), 1.077 Hz) and Table 13's rear ride frequency
    (1.167 Hz); the lowest wheel hop between Table 13's 10.5 Hz (Eq. 67, tyre alone) and
    the tyre and spring in parallel (10.92 Hz front):

    >>> from ridecomfort_mj.vehicle import modes
    >>> found = modes.natural_frequencies()
    >>> e = modes.expected_frequencies()
    >>> bounce = next(m for m in found if m.dominant[0] == "chassis_free:z")
    >>> bool(e["ride_front_series_tyre"] < bounce.frequency < e["ride_rear_table13"])
    True
    >>> hop = min(m.frequency for m in found if m.dominant[0].startswith("susp_"))
    >>> bool(e["wheel_hop_table13"] < hop < e["wheel_hop_front_with_spring"])
    True
    """
    p = VehicleParameters() if params is None else params
    m = load_model(p, scene=False)
    d = mujoco.MjData(m)
    road = road_mod.flat(40.0 + speed)
    set_initial_state(m, d, p, speed=speed)
    nv = m.nv
    a_mat = np.zeros((2 * nv + m.na, 2 * nv + m.na))
    with TyreForces(m, p.tyres(), road.height) as tf:
        solve_static_equilibrium(m, d, tf)
        mujoco.mjd_transitionFD(m, d, 1e-6, True, a_mat, None, None, None)
    lam, vec = np.linalg.eig(a_mat)
    s = np.log(lam.astype(complex)) / m.opt.timestep
    mujoco.mj_forward(m, d)
    mass = np.zeros((nv, nv))
    mujoco.mj_fullM(m, d, mass)
    names = dof_names(m)
    modes = []
    for k in np.argsort(np.abs(s)):
        f = abs(s[k]) / (2 * math.pi)
        if s[k].imag <= 0 or not (f_min <= f <= f_max):
            continue
        v = vec[nv : 2 * nv, k]  # velocity part
        e = np.abs(v) ** 2 * np.diag(mass)
        order = np.argsort(e)[::-1]
        dom = tuple(names[i] for i in order[:3] if e[i] > 0.1 * e[order[0]])
        modes.append(Mode(f, float(-s[k].real / abs(s[k])), dom))
    return modes


def expected_frequencies(params: VehicleParameters | None = None) -> dict[str, float]:
    """Table 13's design frequencies and their corrections for the coupling the design
    formulas (Eq. 67-68) leave out [Hz]: the ride mode sees spring and tyre in series,
    the wheel hop sees spring and tyre in parallel.

    Parameters
    ----------
    params : VehicleParameters, optional
        Default Table 13.

    Returns
    -------
    dict of str to float
        ``ride_front_table13``, ``ride_rear_table13``, ``wheel_hop_table13`` and per axle
        ``ride_<axle>_series_tyre``, ``wheel_hop_<axle>_with_spring`` [Hz].

    Examples
    --------
    Springs in series lower the ride frequency, in parallel they raise the wheel hop:
    sqrt(k k_t / (k + k_t) / m_sf) / 2π = 1.0774 Hz < 1.1205 Hz and
    sqrt((k_t + k_f) / m_t) / 2π = 10.920 Hz > 10.5 Hz:

    >>> from ridecomfort_mj.vehicle.modes import expected_frequencies
    >>> e = expected_frequencies()
    >>> round(e["ride_front_series_tyre"], 4), e["ride_front_table13"]
    (1.0774, 1.120485)
    >>> round(e["wheel_hop_front_with_spring"], 3), e["wheel_hop_table13"]
    (10.92, 10.5)
    """
    p = VehicleParameters() if params is None else params
    kt = p.tyre_stiffness
    out = {
        "ride_front_table13": p.ride_frequency_front,
        "ride_rear_table13": p.ride_frequency_rear,
        "wheel_hop_table13": p.wheel_hop_frequency,
    }
    for ax, k, ms in (
        ("front", p.spring_front, p.corner_sprung_mass_front),
        ("rear", p.spring_rear, p.corner_sprung_mass_rear),
    ):
        out[f"ride_{ax}_series_tyre"] = math.sqrt(k * kt / (k + kt) / ms) / (2 * math.pi)
        out[f"wheel_hop_{ax}_with_spring"] = math.sqrt((kt + k) / p.unsprung_mass) / (2 * math.pi)
    return out
