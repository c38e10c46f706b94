"""Table 13 vehicle parameters with the derived quantities of Eq. 65-70, and the seat-track
positions."""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from ridecomfort_mj.errors import ParameterError
from ridecomfort_mj.provenance import check_fields, param
from ridecomfort_mj.vehicle.tyre import CORNERS, TyreSet

SEATS: tuple[str, ...] = CORNERS  # seat-track names: seat_track_<seat>


@dataclasses.dataclass(frozen=True)
class VehicleParameters:
    """Vehicle parameters, Table 13 of the spec unless marked assumed. SI units.

    Every field carries its unit, source and allowed range
    (:func:`ridecomfort_mj.provenance.param`); :func:`ridecomfort_mj.provenance.provenance_table`
    prints them. A value outside its range raises ParameterError naming the field.

    Attributes
    ----------
    gravity : float
        g [m/s^2].
    total_mass, mass_ratio : float
        M [kg] and m_s / (4 m_t) [-] (Eq. 65 splits M into sprung and unsprung mass).
    wheelbase, a_over_b, track, cg_height : float
        L [m], a/b [-] (sprung CG position), w [m], h [m].
    arb_lever : float
        l_a [m] (not used by the model).
    pitch_inertia, yaw_inertia, roll_inertia : float
        J_p, J_y, J_r [kg m^2].
    wheel_radius, wheel_inertia : float
        R_t [m] and spin inertia J_t [kg m^2].
    ride_frequency_front, ride_frequency_rear, wheel_hop_frequency : float
        Design frequencies nu_ride,f, nu_ride,r, nu_W.H. [Hz] (Eq. 67-68 turn them into
        stiffnesses).
    roll_stiffness_front_per_deg, roll_stiffness_rear_per_deg : float
        Total roll stiffness per axle [N m/deg] (Eq. 70).
    damping_ratio_front, damping_ratio_rear : float
        zeta_f, zeta_r [-] (Eq. 69).
    friction : float
        Tyre-road friction mu [-].
    cx_front, cy_front, cx_rear, cy_rear : float
        Dugoff coefficients C_x [N], C_y [N/rad] (Eq. 43).
    wheel_mass, wheel_diametral_inertia, knuckle_inertia : float
        Assumed split of the unsprung mass: wheel [kg], wheel inertia about a diameter
        [kg m^2], knuckle inertia about each axis [kg m^2].

    Raises
    ------
    ParameterError
        A field outside its range, or an unsprung mass per corner not above
        ``wheel_mass``.

    Examples
    --------
    Table 13's car: M = 1372.97 kg with m_s / (4 m_t) = 6 gives m_s = 6/7 M (Eq. 65);
    the stiffnesses of Eq. 67-68 give back the design frequencies, and the static tyre
    loads carry the whole weight M g:

    >>> import math
    >>> from ridecomfort_mj.vehicle.parameters import VehicleParameters
    >>> p = VehicleParameters()
    >>> round(p.sprung_mass, 2), round(p.unsprung_mass, 3)
    (1176.83, 49.035)
    >>> round(math.sqrt(p.spring_front / p.corner_sprung_mass_front) / (2 * math.pi), 6)
    1.120485
    >>> round(math.sqrt(p.tyre_stiffness / p.unsprung_mass) / (2 * math.pi), 6)
    10.5
    >>> total = sum(p.static_normal_force(c) for c in ("fl", "fr", "rl", "rr"))
    >>> round(total / (p.total_mass * p.gravity), 12)
    1.0
    >>> VehicleParameters(friction=-1.0)
    Traceback (most recent call last):
    ...
    ridecomfort_mj.errors.ParameterError: friction = -1 - is outside the allowed range (0, 2]...
    """

    gravity: float = param(9.81, "m/s^2", "Table 13 (g)", low=0.0)
    total_mass: float = param(
        1372.97, "kg", "Table 13 (M)", low=0.0, rule="> 4 wheel_mass (1 + mass_ratio)"
    )
    mass_ratio: float = param(
        6.0, "-", "Table 13 (m_s / (4 m_t))", low=0.0, rule="< total_mass / (4 wheel_mass) - 1"
    )
    wheelbase: float = param(2.805, "m", "Table 13 (L)", low=0.0)
    arb_lever: float = param(
        0.4572, "m", "Table 13 (l_a; not used, see mjcf/car/README.md)", low=0.0
    )
    a_over_b: float = param(0.676, "-", "Table 13 (a/b)", low=0.0)
    track: float = param(1.615, "m", "Table 13 (w)", low=0.0)
    cg_height: float = param(0.54, "m", "Table 13 (h)", low=0.0)
    pitch_inertia: float = param(3235.0, "kg m^2", "Table 13 (J_p)", low=0.0)
    yaw_inertia: float = param(3832.0, "kg m^2", "Table 13 (J_y)", low=0.0)
    roll_inertia: float = param(663.0, "kg m^2", "Table 13 (J_r)", low=0.0)
    wheel_radius: float = param(0.313, "m", "Table 13 (R_t)", low=0.0)
    wheel_inertia: float = param(1.965, "kg m^2", "Table 13 (J_t)", low=0.0)
    ride_frequency_front: float = param(1.120485, "Hz", "Table 13 (nu_ride_f)", low=0.0)
    ride_frequency_rear: float = param(1.167136, "Hz", "Table 13 (nu_ride_r)", low=0.0)
    wheel_hop_frequency: float = param(10.5, "Hz", "Table 13 (nu_W.H.)", low=0.0)
    roll_stiffness_front_per_deg: float = param(
        1468.785, "N m/deg", "Table 13 (k_tau_f, total)", low=0.0
    )
    roll_stiffness_rear_per_deg: float = param(
        1089.494, "N m/deg", "Table 13 (k_tau_r, total)", low=0.0
    )
    damping_ratio_front: float = param(0.42, "-", "Table 13 (zeta_f)", low=0.0, high=2.0)
    damping_ratio_rear: float = param(0.47, "-", "Table 13 (zeta_r)", low=0.0, high=2.0)
    friction: float = param(0.75, "-", "Table 13 (mu, dry asphalt)", low=0.0, high=2.0)
    cx_front: float = param(166050.0, "N", "Table 13 (C_x_f)", low=0.0)
    cy_front: float = param(68000.0, "N/rad", "Table 13 (C_y_f)", low=0.0)
    cx_rear: float = param(119350.0, "N", "Table 13 (C_x_r)", low=0.0)
    cy_rear: float = param(48000.0, "N/rad", "Table 13 (C_y_r)", low=0.0)
    wheel_mass: float = param(22.0, "kg", "assumed: spinning part of m_t (tyre + rim)", low=0.0)
    wheel_diametral_inertia: float = param(1.05, "kg m^2", "assumed: ~J_t/2 (thin ring)", low=0.0)
    knuckle_inertia: float = param(
        0.2, "kg m^2", "assumed: each axis of the steering knuckle", low=0.0
    )

    def __post_init__(self):
        check_fields(self)
        self._check_masses()

    def _check_masses(self) -> None:
        """The unsprung mass per corner m_t (Eq. 65) must exceed `wheel_mass`: the model
        splits m_t into the wheel (`wheel_mass`) and the steering knuckle (the rest), and
        MuJoCo refuses a moving body without mass. Measured (defaults otherwise): total_mass
        610 kg fails to compile ("mass and inertia of moving bodies must be larger than
        mjMINVAL", body knuckle), 620 kg runs; mass_ratio 14.5 runs, 14.7 fails; the bound
        4 wheel_mass (1 + mass_ratio) = 616 kg, total_mass / (4 wheel_mass) - 1 = 14.60."""
        if not self.unsprung_mass > self.wheel_mass:
            lowest_mass = 4.0 * self.wheel_mass * (1.0 + self.mass_ratio)
            highest_ratio = self.total_mass / (4.0 * self.wheel_mass) - 1.0
            raise ParameterError(
                f"total_mass = {self.total_mass:g} kg with mass_ratio = {self.mass_ratio:g} "
                f"leaves an unsprung mass per corner M / (1 + mass_ratio) / 4 = "
                f"{self.unsprung_mass:.4g} kg, not more than wheel_mass = {self.wheel_mass:g} "
                f"kg (the knuckle would have no mass): allowed are total_mass > 4 wheel_mass "
                f"(1 + mass_ratio) = {lowest_mass:.4g} kg, or mass_ratio < total_mass / "
                f"(4 wheel_mass) - 1 = {highest_ratio:.4g}"
            )

    # ---- derived, Eq. 65-70 ----
    @property
    def sprung_mass(self) -> float:
        """m_s = M m_ratio / (1 + m_ratio) [kg], Eq. 65."""
        return self.total_mass * self.mass_ratio / (1.0 + self.mass_ratio)

    @property
    def unsprung_mass(self) -> float:
        """m_t = (M - m_s) / 4 [kg] per corner, Eq. 65."""
        return (self.total_mass - self.sprung_mass) / 4.0

    @property
    def a(self) -> float:
        """Front axle to sprung CG [m]: a = L (a/b) / (1 + a/b)."""
        return self.wheelbase * self.a_over_b / (1.0 + self.a_over_b)

    @property
    def b(self) -> float:
        """Rear axle to sprung CG [m]: b = L - a."""
        return self.wheelbase - self.a

    @property
    def corner_sprung_mass_front(self) -> float:
        """m_sf = (1/2) b/(a+b) m_s [kg], Eq. 66."""
        return 0.5 * self.b / self.wheelbase * self.sprung_mass

    @property
    def corner_sprung_mass_rear(self) -> float:
        """m_sr = (1/2) a/(a+b) m_s [kg], Eq. 66."""
        return 0.5 * self.a / self.wheelbase * self.sprung_mass

    @property
    def tyre_stiffness(self) -> float:
        """k_t = m_t (2 pi nu_WH)^2 [N/m], Eq. 67."""
        return self.unsprung_mass * (2 * math.pi * self.wheel_hop_frequency) ** 2

    @property
    def spring_front(self) -> float:
        """k_f = m_sf (2 pi nu_ride_f)^2 [N/m], Eq. 68."""
        return self.corner_sprung_mass_front * (2 * math.pi * self.ride_frequency_front) ** 2

    @property
    def spring_rear(self) -> float:
        """k_r = m_sr (2 pi nu_ride_r)^2 [N/m], Eq. 68."""
        return self.corner_sprung_mass_rear * (2 * math.pi * self.ride_frequency_rear) ** 2

    @property
    def damper_front(self) -> float:
        """b_f = 2 zeta_f m_sf omega_ride_f [N s/m], Eq. 69."""
        return (
            2
            * self.damping_ratio_front
            * self.corner_sprung_mass_front
            * 2
            * math.pi
            * self.ride_frequency_front
        )

    @property
    def damper_rear(self) -> float:
        """b_r = 2 zeta_r m_sr omega_ride_r [N s/m], Eq. 69."""
        return (
            2
            * self.damping_ratio_rear
            * self.corner_sprung_mass_rear
            * 2
            * math.pi
            * self.ride_frequency_rear
        )

    @property
    def roll_stiffness_front(self) -> float:
        """Total front roll stiffness [N m/rad] (Table 13's per-degree value x 180/pi)."""
        return self.roll_stiffness_front_per_deg * 180.0 / math.pi

    @property
    def roll_stiffness_rear(self) -> float:
        """Total rear roll stiffness [N m/rad]."""
        return self.roll_stiffness_rear_per_deg * 180.0 / math.pi

    @property
    def arb_roll_stiffness_front(self) -> float:
        """k_tau_f = k_tau_f,total - 2 k_f (w/2)^2 [N m/rad], Eq. 70."""
        return self.roll_stiffness_front - 2 * self.spring_front * (self.track / 2) ** 2

    @property
    def arb_roll_stiffness_rear(self) -> float:
        """k_tau_r = k_tau_r,total - 2 k_r (w/2)^2 [N m/rad], Eq. 70."""
        return self.roll_stiffness_rear - 2 * self.spring_rear * (self.track / 2) ** 2

    @property
    def arb_rate_front(self) -> float:
        """Linear rate on the left-right travel difference, k_tau_f / w^2 [N/m]."""
        return self.arb_roll_stiffness_front / self.track**2

    @property
    def arb_rate_rear(self) -> float:
        """Linear rate on the left-right travel difference, k_tau_r / w^2 [N/m]."""
        return self.arb_roll_stiffness_rear / self.track**2

    def corner_sprung_mass(self, corner: str) -> float:
        """Sprung mass carried by `corner` [kg] (Eq. 66 static distribution).

        Parameters
        ----------
        corner : str
            One of ``"fl"``, ``"fr"``, ``"rl"``, ``"rr"`` (only the axle letter is read).

        Returns
        -------
        float
            m_sf or m_sr [kg].
        """
        return self.corner_sprung_mass_front if corner[0] == "f" else self.corner_sprung_mass_rear

    def spring(self, corner: str) -> float:
        """Suspension spring rate of `corner` [N/m] (Eq. 68).

        Parameters
        ----------
        corner : str
            One of ``"fl"``, ``"fr"``, ``"rl"``, ``"rr"`` (only the axle letter is read).

        Returns
        -------
        float
            k_f or k_r [N/m].
        """
        return self.spring_front if corner[0] == "f" else self.spring_rear

    def damper(self, corner: str) -> float:
        """Suspension damping of `corner` [N s/m] (Eq. 69).

        Parameters
        ----------
        corner : str
            One of ``"fl"``, ``"fr"``, ``"rl"``, ``"rr"`` (only the axle letter is read).

        Returns
        -------
        float
            b_f or b_r [N s/m].

        Examples
        --------
        Eq. 69: b_r = 2 zeta_r m_sr (2 pi nu_ride,r) with zeta_r = 0.47, nu = 1.167136 Hz:

        >>> import math
        >>> from ridecomfort_mj.vehicle.parameters import VehicleParameters
        >>> p = VehicleParameters()
        >>> b = 2 * 0.47 * p.corner_sprung_mass_rear * 2 * math.pi * 1.167136
        >>> bool(math.isclose(p.damper("rr"), b))
        True
        """
        return self.damper_front if corner[0] == "f" else self.damper_rear

    def suspension_preload(self, corner: str) -> float:
        """Static spring compression q_c(0) = m_c g / k_c [m], Eq. 72.

        Parameters
        ----------
        corner : str
            One of ``"fl"``, ``"fr"``, ``"rl"``, ``"rr"`` (only the axle letter is read).

        Returns
        -------
        float
            Compression [m], positive.

        Examples
        --------
        With k = m (2 pi nu)^2 (Eq. 68) the sag is g / (2 pi nu)^2, 0.198 m at 1.12 Hz:

        >>> from ridecomfort_mj.vehicle.parameters import VehicleParameters
        >>> round(VehicleParameters().suspension_preload("fl"), 4)
        0.1979
        """
        return self.corner_sprung_mass(corner) * self.gravity / self.spring(corner)

    def tyre_preload(self, corner: str) -> float:
        """Static tyre compression q_tc(0) = (m_t + m_c) g / k_t [m], Eq. 72.

        Parameters
        ----------
        corner : str
            One of ``"fl"``, ``"fr"``, ``"rl"``, ``"rr"`` (only the axle letter is read).

        Returns
        -------
        float
            Compression [m], positive.
        """
        return (
            (self.unsprung_mass + self.corner_sprung_mass(corner))
            * self.gravity
            / self.tyre_stiffness
        )

    def static_normal_force(self, corner: str) -> float:
        """Static tyre load (m_t + m_c) g [N], Eq. 66 plus the unsprung weight.

        Parameters
        ----------
        corner : str
            One of ``"fl"``, ``"fr"``, ``"rl"``, ``"rr"`` (only the axle letter is read).

        Returns
        -------
        float
            Normal force [N].
        """
        return (self.unsprung_mass + self.corner_sprung_mass(corner)) * self.gravity

    def wheel_centre(self, corner: str) -> np.ndarray:
        """Wheel centre from the sprung CG in the chassis frame [m], Eq. 49.

        Parameters
        ----------
        corner : str
            ``"fl"``, ``"fr"``, ``"rl"`` or ``"rr"`` (axle letter, then side letter).

        Returns
        -------
        ndarray (3,)
            (x forward, y left, z up) [m].

        Examples
        --------
        The rear right wheel is b behind, w/2 to the right of and h - R_t below the CG:

        >>> from ridecomfort_mj.vehicle.parameters import VehicleParameters
        >>> VehicleParameters().wheel_centre("rr").round(4)
        array([-1.6736, -0.8075, -0.227 ])
        """
        x = self.a if corner[0] == "f" else -self.b
        y = self.track / 2 if corner[1] == "l" else -self.track / 2
        return np.array([x, y, -(self.cg_height - self.wheel_radius)])

    def tyres(self) -> TyreSet:
        """Per-corner tyre parameters for :class:`ridecomfort_mj.vehicle.tyre.TyreForces`.

        Returns
        -------
        TyreSet
            k_t (Eq. 67), free radius R_t + q_tc(0) (Eq. 72), R_t, C_x, C_y and mu of
            Table 13, in the order fl, fr, rl, rr.
        """
        front = [c[0] == "f" for c in CORNERS]
        return TyreSet(
            vertical_stiffness=np.full(4, self.tyre_stiffness),
            free_radius=np.array([self.wheel_radius + self.tyre_preload(c) for c in CORNERS]),
            rolling_radius=np.full(4, self.wheel_radius),
            cx=np.where(front, self.cx_front, self.cx_rear),
            cy=np.where(front, self.cy_front, self.cy_rear),
            mu=np.full(4, self.friction),
        )


@dataclasses.dataclass(frozen=True)
class SeatTrackPositions:
    """Seat-track sites from the sprung CG, chassis frame [m] (Fig. 34 is missing).

    assumed sedan package: front seat tracks 1.25 m behind the front axle, rear ones 0.90 m
    further back (0.65 m ahead of the rear axle), seat centrelines +-0.37 m from the car's
    centre, floor 0.29 m above the road (z = 0.29 - h).

    Attributes
    ----------
    fl, fr, rl, rr : tuple of float
        (x forward, y left, z up) of each seat track from the sprung CG [m].

    Examples
    --------
    The front tracks are 1.25 m behind the front axle (a = 1.1314 m ahead of the CG):

    >>> from ridecomfort_mj.vehicle.parameters import SeatTrackPositions, VehicleParameters
    >>> round(VehicleParameters().a - SeatTrackPositions().fl[0], 3)
    1.25
    """

    fl: tuple[float, float, float] = (-0.1186, 0.37, -0.25)
    fr: tuple[float, float, float] = (-0.1186, -0.37, -0.25)
    rl: tuple[float, float, float] = (-1.0186, 0.37, -0.25)
    rr: tuple[float, float, float] = (-1.0186, -0.37, -0.25)
