"""The spec's passenger and seat parameters (Tables 1-12, Eq. 39) as typed, frozen data.

Every value is converted once to SI here and carries its source. Nothing else in the
package types a physical number of the passenger model: the MJCF generator
(:mod:`ridecomfort_mj.passenger.mjcf`) writes these values into ``mjcf/passenger``, and
``tests/test_parameters.py`` ties every value in the compiled MuJoCo model back to them.

Frames and signs (see ``docs/passenger.md``): the passenger's sagittal plane is x-z with
the origin at the seat base in the hip cushion (Table 12); **+x points posterior (toward
the backrest), +z up, +y to the passenger's right**. θ is the angle of a body's tangential
axis e_t from +x toward +z (Eq. 1-3); e_n is e_t turned by +90°.

Spec source: ``shared/spec/ride_comfort_dissertation.txt``, Chapter 2.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Literal

from ridecomfort_mj.errors import ParameterError
from ridecomfort_mj.provenance import param

MM = 1e-3  # m per mm
DEG = math.pi / 180.0  # rad per degree
GRAVITY = 9.81  # m/s^2, assumed: standard value (the spec uses g without a number)

SEGMENTS: tuple[str, ...] = ("pelvis", "L5", "L4", "L3", "L2", "L1", "thorax", "head")
"""The eight inertias of the passenger, bottom to top (Section 2.2)."""

DISCS: tuple[str, ...] = ("PelvisSeat", "L5S1", "L4L5", "L3L4", "L2L3", "L1L2", "TL1", "Neck")
"""The eight three-directional disc elements, bottom to top (Fig. 2, Tables 2-4)."""

DISC_DIRECTIONS: tuple[str, ...] = ("axial", "shear", "rotary")

MUSCLES: tuple[str, ...] = (
    "multifidus_L5",
    "multifidus_L4",
    "multifidus_L3",
    "multifidus_L2",
    "multifidus_L1",
    "longissimus",
)
"""Six passive, tension-only extensor muscles (Section 2.2): one multifidus per lumbar
vertebra and one longissimus on the thorax, each attached to the pelvis."""

BACKRESTS: tuple[str, ...] = ("lumbar", "thorax")

INACTIVE_GAP = 1e-4  # m: slack of zero-force unilateral elements at equilibrium (assumed)

StiffnessSet = Literal["modified", "initial"]
MuscleRestLength = Literal["geometric", "table7"]
EquilibriumMethod = Literal["least_energy", "settle"]
EQUILIBRIUM_METHODS: tuple[str, ...] = ("least_energy", "settle")
BackrestFit = Literal["table9", "touch_settled"]
BACKREST_FITS: tuple[str, ...] = ("table9", "touch_settled")
StepRule = Literal["limit", "margin"]
STEP_RULES: tuple[str, ...] = ("limit", "margin")
"""Rules of the simulation step (:func:`ridecomfort_mj.passenger.passenger_timestep`):
``"limit"`` (default, issue 21) RK4's hard stability limit with every one-sided element
engaged, ``"margin"`` (the rule before issue 21) a 2x margin on it (docs/speed.md)."""
BACKREST_CONTACTS: tuple[str, ...] = ("push_only", "two_sided")
"""How a backrest pad acts: ``push_only`` (F = max(0, k q + b q'), the spec's q_R >= 0) or
``two_sided`` (F = k q + b q', the small-amplitude limit about a touching equilibrium)."""
LUMBAR_ACTUATIONS: tuple[str, ...] = ("contact", "literal")
"""How F_cL acts: ``contact`` (through the lumbar pad: no force on the body while the pad
stands open) or ``literal`` (on L3 along e_R whatever the gap, Chapter 5 read literally)."""
SUPPORT_POSITION_LIMIT = 0.1  # m: |position| of a backrest support along e_R (admissible)


def _p(value: float | str, unit: str, source: str, **allowed):
    """A dataclass field holding an SI value with its unit and provenance
    (:func:`ridecomfort_mj.provenance.param`, the one mechanism for every parameter)."""
    return param(value, unit, source, **allowed)


@dataclass(frozen=True)
class Segment:
    """One rigid inertia of the passenger (Table 1) at its reference pose (Table 12).

    Attributes
    ----------
    name : str
        One of :data:`SEGMENTS`.
    mass : float
        [kg], Table 1.
    inertia_yy : float
        Moment of inertia about the lateral (y) axis through the CG [kg m^2], Table 1.
    theta0 : float
        Reference angle of e_t from +x toward +z [rad], Table 12.
    x0, z0 : float
        Reference CG position [m], Table 12 (+x posterior, +z up, origin at the seat base).

    Examples
    --------
    Table 1's thorax: 16.0746 kg, 1250e-4 kg m^2; Table 12: 104°, (-10.7, 505.7) mm:

    >>> import math
    >>> from ridecomfort_mj.passenger.parameters import PassengerParameters
    >>> t = PassengerParameters().segments["thorax"]
    >>> t.mass, t.inertia_yy, round(math.degrees(t.theta0), 6), t.x0, t.z0
    (16.0746, 0.125, 104.0, -0.0107, 0.5057)
    """

    name: str
    mass: float  # kg, Table 1
    inertia_yy: float  # kg m^2, Table 1 (x1e-4 kg m^2 in the table)
    theta0: float  # rad, Table 12 (deg in the table)
    x0: float  # m, Table 12 (mm in the table)
    z0: float  # m, Table 12 (mm in the table)


# Table 1 (mass kg, Iyy x1e-4 kg m^2) and Table 12 (theta deg, x mm, z mm).
_TABLE_1_12 = {
    #          mass     Iyy(e-4)  theta   x       z
    "pelvis": (8.1541, 300.0, 135.0, -17.3, 109.6),
    "L5": (2.1243, 54.6, 107.6, -50.5, 155.8),
    "L4": (2.0367, 52.0, 98.8, -61.4, 192.0),
    "L3": (1.9710, 54.1, 83.9, -63.8, 231.8),
    "L2": (1.8907, 59.1, 71.3, -58.4, 271.0),
    "L1": (1.8250, 64.0, 65.9, -45.4, 308.4),
    "thorax": (16.0746, 1250.0, 104.0, -10.7, 505.7),
    "head": (5.0662, 293.4, 75.6, -55.9, 767.7),
}

# Table 2 (kN/m) and Table 3 (N s/m): initial and modified translational values.
#               ka_init ka_mod  ks_init ks_mod  ba_init ba_mod bs_init bs_mod
_TABLE_2_3 = {
    "PelvisSeat": (300, 108, 200, 98, 1200, 938, 1200, 894),
    "L5S1": (510, 184, 45, 22.1, 1200, 971, 1200, 337),
    "L4L5": (450, 162, 30, 14.7, 1200, 581, 1200, 175),
    "L3L4": (525, 189, 30, 14.7, 1200, 615, 1200, 172),
    "L2L3": (600, 216, 35, 17.6, 1200, 646, 1200, 182),
    "L1L2": (620, 223.2, 40, 19.6, 1200, 644, 1200, 191),
    "TL1": (640, 230.4, 50, 24.5, 1200, 1436, 1200, 468),
    "Neck": (1250, 450, 30, 14.7, 1200, 2181, 1200, 394),
}
# Table 4: k_r (N m/rad), b_r (N m s/rad).
_TABLE_4 = {
    "PelvisSeat": (700, 1.2),
    "L5S1": (75, 1.2),
    "L4L5": (80, 1.2),
    "L3L4": (100, 1.2),
    "L2L3": (120, 1.2),
    "L1L2": (140, 1.2),
    "TL1": (160, 1.2),
    "Neck": (400, 1.2),
}
# Which inertias each disc joins (Fig. 2): (bottom B, top T). "cushion" is the hip-cushion mass.
DISC_BODIES: dict[str, tuple[str, str]] = {
    "PelvisSeat": ("cushion", "pelvis"),
    "L5S1": ("pelvis", "L5"),
    "L4L5": ("L5", "L4"),
    "L3L4": ("L4", "L3"),
    "L2L3": ("L3", "L2"),
    "L1L2": ("L2", "L1"),
    "TL1": ("L1", "thorax"),
    "Neck": ("thorax", "head"),
}


@dataclass(frozen=True)
class Disc:
    """A three-directional disc element (Tables 2-4), SI units.

    Attributes
    ----------
    name : str
        One of :data:`DISCS`.
    bottom, top : str
        The bodies it joins (Fig. 2; :data:`DISC_BODIES`).
    k_axial, k_shear : float
        Translational stiffnesses [N/m], Table 2 (kN/m in the table).
    b_axial, b_shear : float
        Translational dampings [N s/m], Table 3.
    k_rotary : float
        [N m/rad], Table 4.
    b_rotary : float
        [N m s/rad], Table 4.
    source : str
        Which table columns the values come from.

    Sign convention (Eq. 8, 18): axial and shear deflections are the relative displacement
    of the bottom body's interface point minus the top body's, positive in compression
    (axial) and along e_s = e_a turned +90° (shear); rotary q_r = ∫(ω_B - ω_T) dt, positive
    when the top body extends (tilts toward +x, posterior) relative to the bottom body.
    """

    name: str
    bottom: str
    top: str
    k_axial: float  # N/m, Table 2
    k_shear: float  # N/m, Table 2
    b_axial: float  # N s/m, Table 3
    b_shear: float  # N s/m, Table 3
    k_rotary: float  # N m/rad, Table 4
    b_rotary: float  # N m s/rad, Table 4
    source: str

    def stiffness(self, direction: str) -> float:
        """Stiffness of `direction` (axial, shear [N/m]; rotary [N m/rad]).

        Parameters
        ----------
        direction : {"axial", "shear", "rotary"}
            One of :data:`DISC_DIRECTIONS`.

        Returns
        -------
        float
            The stiffness [N/m or N m/rad].

        Examples
        --------
        L4L5: Table 2 gives k_a = 450 kN/m (initial) and 162 kN/m (modified); Table 4
        gives k_r = 80 N m/rad:

        >>> from ridecomfort_mj.passenger.parameters import PassengerParameters
        >>> PassengerParameters().discs["L4L5"].stiffness("axial")
        450000.0
        >>> PassengerParameters(stiffness_set="modified").discs["L4L5"].stiffness("axial")
        162000.0
        >>> PassengerParameters().discs["L4L5"].stiffness("rotary")
        80.0
        """
        return getattr(self, f"k_{direction}")

    def damping(self, direction: str) -> float:
        """Damping of `direction` (axial, shear [N s/m]; rotary [N m s/rad]).

        Parameters
        ----------
        direction : {"axial", "shear", "rotary"}
            One of :data:`DISC_DIRECTIONS`.

        Returns
        -------
        float
            The damping [N s/m or N m s/rad].

        Examples
        --------
        Table 3's modified TL1 axial damping is 1436 N s/m, Table 4's b_r 1.2 N m s/rad:

        >>> from ridecomfort_mj.passenger.parameters import PassengerParameters
        >>> tl1 = PassengerParameters(stiffness_set="modified").discs["TL1"]
        >>> tl1.damping("axial"), tl1.damping("rotary")
        (1436.0, 1.2)
        """
        return getattr(self, f"b_{direction}")


# Table 10: tangential half-thickness (mm): distance along e_t from a body's CG to its disc
# interface. "Head-Thorax" is the head's half-thickness toward the thorax, "Pelvis-L5" the
# pelvis' toward L5 (read by analogy with the lumbar entries; see docs/passenger.md).
HALF_THICKNESS_MM = {
    "head": 121.4,
    "L1": 13.8,
    "L2": 14.5,
    "L3": 14.6,
    "L4": 15.1,
    "L5": 13.9,
    "pelvis": 37.5,
}
# Table 11: offset (tangential, normal) in mm from a body's CG to a compliance interface,
# in that body's (e_t, e_n) frame.
INTERFACE_OFFSET_MM = {
    ("pelvis", "PelvisSeat"): (-89.8, 65.3),
    ("thorax", "TL1"): (-164.9, 67.4),
    ("thorax", "Neck"): (265.1, -19.6),
}


@dataclass(frozen=True)
class Muscle:
    """A passive tension-only muscle (Tables 6-8, Eq. 10-14, 20, 39), SI units.

    Attributes
    ----------
    name : str
        One of :data:`MUSCLES`.
    vertebra : str
        The body the muscle pulls toward the pelvis.
    youngs_modulus : float
        E_m [Pa], Table 6 (kPa in the table).
    damping_ratio : float
        ζ_m [-], Table 6.
    area : float
        A_m [m^2], Table 7 (cm^2 in the table).
    rest_length_table7 : float
        Table 7's L0 [m] (cm in the table).
    alpha_v, lambda_v : float
        Vertebral attachment: angle from the vertebral axis [rad] and distance from the
        CG [m], Table 8.
    alpha_p, lambda_p : float
        The same on the pelvis, Table 8.

    Examples
    --------
    Tables 6-7's multifidus on L5: E = 91.34 kPa, A = 7.14 cm^2, L0 = 4.81 cm:

    >>> from ridecomfort_mj.passenger.parameters import PassengerParameters
    >>> m = PassengerParameters().muscles["multifidus_L5"]
    >>> m.youngs_modulus, round(m.area, 8), round(m.rest_length_table7, 6)
    (91340.0, 0.000714, 0.0481)
    """

    name: str
    vertebra: str  # the body the muscle pulls toward the pelvis
    youngs_modulus: float  # Pa, Table 6 (kPa in the table)
    damping_ratio: float  # -, Table 6
    area: float  # m^2, Table 7 (cm^2 in the table)
    rest_length_table7: float  # m, Table 7 (cm in the table)
    alpha_v: float  # rad, Table 8: angle of the vertebral attachment from the vertebral axis
    lambda_v: float  # m, Table 8: distance CG -> vertebral attachment
    alpha_p: float  # rad, Table 8: same on the pelvis
    lambda_p: float  # m, Table 8


# Table 6 (E kPa, zeta), Table 7 (L0 cm, A cm^2), Table 8 (alpha_v deg, lambda_v mm,
# alpha_p deg, lambda_p mm).
_MUSCLE_TABLES = {
    #                 vertebra  E(kPa) zeta  L0(cm) A(cm2) a_v   l_v    a_p    l_p
    "longissimus": ("thorax", 62.85, 0.58, 26.57, 18.5, 171.2, 178.3, 178.1, 44.2),
    "multifidus_L1": ("L1", 91.34, 0.58, 14.03, 1.95, 89.8, 68.8, 150.5, 46.9),
    "multifidus_L2": ("L2", 91.34, 0.58, 11.59, 3.18, 89.6, 66.8, 158.0, 51.1),
    "multifidus_L3": ("L3", 91.34, 0.58, 9.14, 4.74, 101.9, 72.6, 165.9, 61.2),
    "multifidus_L4": ("L4", 91.34, 0.58, 7.11, 6.50, 108.1, 68.6, 164.9, 65.2),
    "multifidus_L5": ("L5", 91.34, 0.58, 4.81, 7.14, 105.2, 63.3, 164.8, 67.3),
}


@dataclass(frozen=True)
class Backrest:
    """A backrest contact point (Table 9) on a spinous process of a segment.

    Attributes
    ----------
    name : str
        ``"lumbar"`` or ``"thorax"`` (:data:`BACKRESTS`).
    segment : str
        L3 for the lumbar support, thorax (T7) for the thoracic support.
    d : float
        Height of the contact above the seat base at β = 0 [m], Table 9.
    D_x, D_z : float
        Offsets from the segment's CG to the contact [m], Table 9: the contact sits at
        (x_CG + D_x, z_CG - D_z).
    stiffness : float
        [N/m] (:class:`Seat`).
    damping : float
        [N s/m] (:class:`Seat`).
    """

    name: str
    segment: str  # L3 for the lumbar support, thorax (T7) for the thoracic support
    d: float  # m, Table 9: distance of the contact from the seat base (height at β = 0)
    D_x: float  # m, Table 9: x-distance from the segment's CG to the contact point
    D_z: float  # m, Table 9: z-distance (contact sits at z_CG - D_z)
    stiffness: float  # N/m
    damping: float  # N s/m


@dataclass(frozen=True)
class Seat:
    """Hip cushion (Table 5) and backrest (Table 9) parameters, SI units.

    Every field carries its unit and source (:func:`ridecomfort_mj.provenance.param`).

    Attributes
    ----------
    cushion_mass : float
        [kg], Table 5.
    cushion_stiffness, cushion_damping : float
        k_seat [N/m] and b_seat [N s/m], Table 5.
    backrest_lumbar_stiffness, backrest_thorax_stiffness : float
        [N/m]; assumed equal to Table 5's k_seat (the spec gives no backrest value).
    backrest_lumbar_damping, backrest_thorax_damping : float
        [N s/m]; assumed equal to Table 5's b_seat.
    backrest_angle : float
        β [rad], 0 upright, positive reclined; allowed -10° to 45°.
    backrest_min_preload : float
        Least push of each backrest contact at a least-energy equilibrium [N] (assumed).
    backrest_lumbar_position, backrest_thorax_position : float
        Support moved along e_R after the settle [m] (+ toward the passenger), |.| <= 0.1 m.
    backrest_lumbar_preload, backrest_thorax_preload : float
        Target static push of the support after the settle [N], >= 0 (0 = no target);
        exclusive with a non-zero position.
    backrest_contact : {"push_only", "two_sided"}
        Contact law of the pads (:data:`BACKREST_CONTACTS`).
    lumbar_actuation : {"contact", "literal"}
        How the lumbar actuator's force acts (:data:`LUMBAR_ACTUATIONS`).

    Raises
    ------
    ParameterError
        For a negative preload, a position out of range, both a position and a preload on
        one support, or an unknown contact law or actuation.

    Examples
    --------
    Table 5: m = 13.6 kg, k_seat = 80 kN/m, b_seat = 1350 N s/m:

    >>> from ridecomfort_mj.passenger.parameters import Seat
    >>> s = Seat()
    >>> s.cushion_mass, s.cushion_stiffness, s.cushion_damping
    (13.6, 80000.0, 1350.0)
    >>> Seat(backrest_lumbar_preload=-1.0)
    Traceback (most recent call last):
    ...
    ridecomfort_mj.errors.ParameterError: backrest_lumbar_preload = -1 N: a pad only pushes; ...
    """

    cushion_mass: float = _p(13.6, "kg", "Table 5", low=0.0)
    cushion_stiffness: float = _p(80e3, "N/m", "Table 5 (80 kN/m)", low=0.0)
    cushion_damping: float = _p(1350.0, "N s/m", "Table 5", low=0.0, low_open=False)
    # Assumed: Table 5 gives a single cushion k_seat, b_seat; the spec does not tabulate the
    # backrest compliance, so the same values are used for both backrest contacts
    # (configurable through dataclasses.replace).
    backrest_lumbar_stiffness: float = _p(80e3, "N/m", "assumed = Table 5 k_seat", low=0.0)
    backrest_lumbar_damping: float = _p(
        1350.0, "N s/m", "assumed = Table 5 b_seat", low=0.0, low_open=False
    )
    backrest_thorax_stiffness: float = _p(80e3, "N/m", "assumed = Table 5 k_seat", low=0.0)
    backrest_thorax_damping: float = _p(
        1350.0, "N s/m", "assumed = Table 5 b_seat", low=0.0, low_open=False
    )
    backrest_angle: float = _p(
        0.0,
        "rad",
        "Section 2.2: β = 0 for an upright seat",
        low=-10 * DEG,
        high=45 * DEG,
        low_open=False,
    )
    # Assumed: Section 5.1 has the seat touch the body at both backrest points; each
    # contact carries at least this push at equilibrium (the preload solve may load it more).
    backrest_min_preload: float = _p(
        20.0, "N", "assumed: both backrest contacts engaged (Sec. 5.1)", low=0.0, low_open=False
    )
    # Backrest support adjustment (issue 19), settled passengers only (a least-energy
    # passenger holds Table 12 with backrest_min_preload and does not use them, as a
    # settled one does not use backrest_min_preload): the passenger sits down on the
    # Table 9 seat by the Section 2.6 settle, then each support is moved along e_R
    # (+ toward the passenger) by its position, or until it carries its target preload,
    # and the equilibrium is re-solved (docs/passenger.md, "Backrest supports").
    backrest_lumbar_position: float = _p(
        0.0,
        "m",
        "assumed: 0 = the Table 9 place; + moves the lumbar support along e_R toward the "
        "passenger after the settle",
        low=-SUPPORT_POSITION_LIMIT,
        high=SUPPORT_POSITION_LIMIT,
        low_open=False,
    )
    backrest_thorax_position: float = _p(
        0.0,
        "m",
        "assumed: 0 = the Table 9 place; + moves the thorax support along e_R toward the "
        "passenger after the settle",
        low=-SUPPORT_POSITION_LIMIT,
        high=SUPPORT_POSITION_LIMIT,
        low_open=False,
    )
    backrest_lumbar_preload: float = _p(
        40.0,
        "N",
        "assumed seat adjustment (docs/passenger.md, 'Choice of the default'): static push "
        "the lumbar support is moved to carry after the settle, the smallest 20 N step "
        "that keeps the pad in contact on ISO 8608 A, B and the bump; 0 = no target",
        low=0.0,
        high=1000.0,
        low_open=False,
    )
    backrest_thorax_preload: float = _p(
        0.0,
        "N",
        "seat adjustment: static push the thorax support is moved to carry after the "
        "settle; 0 = no target (the position decides)",
        low=0.0,
        high=1000.0,
        low_open=False,
    )
    backrest_contact: str = _p(
        "push_only",
        "-",
        "Eq. 34 with q_R >= 0 (push_only), or the two-sided small-amplitude limit",
        choices=BACKREST_CONTACTS,
    )
    lumbar_actuation: str = _p(
        "contact",
        "-",
        "F_cL through the lumbar pad (contact) or on L3 along e_R whatever the gap "
        "(literal reading of Chapter 5)",
        choices=LUMBAR_ACTUATIONS,
    )

    def __post_init__(self):
        for which in BACKRESTS:
            pos = getattr(self, f"backrest_{which}_position")
            pre = getattr(self, f"backrest_{which}_preload")
            for name, v in (
                (f"backrest_{which}_position", pos),
                (f"backrest_{which}_preload", pre),
            ):
                if not (isinstance(v, (int, float)) and math.isfinite(v)):
                    raise ParameterError(f"{name} = {v!r} is not a finite number")
            if pre < 0:
                raise ParameterError(
                    f"backrest_{which}_preload = {pre:g} N: a pad only pushes; allowed >= 0 N "
                    "(0 = no target)"
                )
            if abs(pos) > SUPPORT_POSITION_LIMIT:
                raise ParameterError(
                    f"backrest_{which}_position = {pos:g} m is outside the allowed range "
                    f"-{SUPPORT_POSITION_LIMIT:g}..{SUPPORT_POSITION_LIMIT:g} m"
                )
            if pos != 0.0 and pre > 0.0:
                raise ParameterError(
                    f"backrest_{which}: give its position ({pos:g} m) or its target preload "
                    f"({pre:g} N), not both: set the other to 0 (a preload decides where the "
                    "support goes)"
                )
        if self.backrest_contact not in BACKREST_CONTACTS:
            raise ParameterError(
                f"backrest_contact={self.backrest_contact!r}: allowed are "
                + ", ".join(repr(c) for c in BACKREST_CONTACTS)
            )
        if self.lumbar_actuation not in LUMBAR_ACTUATIONS:
            raise ParameterError(
                f"lumbar_actuation={self.lumbar_actuation!r}: allowed are "
                + ", ".join(repr(c) for c in LUMBAR_ACTUATIONS)
            )

    def support_position(self, which: str) -> float:
        """The position [m] of backrest support `which` along e_R (+ toward the passenger).

        Parameters
        ----------
        which : {"lumbar", "thorax"}
            The support.

        Returns
        -------
        float
            [m].
        """
        return float(getattr(self, f"backrest_{which}_position"))

    def support_preload(self, which: str) -> float:
        """The target static push [N] of backrest support `which` (0 = no target).

        Parameters
        ----------
        which : {"lumbar", "thorax"}
            The support.

        Returns
        -------
        float
            [N].

        Examples
        --------
        The default seat moves the lumbar support until it pushes 40 N (issue 19):

        >>> from ridecomfort_mj.passenger.parameters import Seat
        >>> Seat().support_preload("lumbar"), Seat().support_preload("thorax")
        (40.0, 0.0)
        """
        return float(getattr(self, f"backrest_{which}_preload"))

    def adjusts_supports(self) -> bool:
        """True if a support is moved after the settle (a position or a preload is set).

        Returns
        -------
        bool

        Examples
        --------
        >>> from ridecomfort_mj.passenger.parameters import Seat
        >>> Seat().adjusts_supports(), Seat(backrest_lumbar_preload=0.0).adjusts_supports()
        (True, False)
        """
        return any(
            self.support_position(b) != 0.0 or self.support_preload(b) > 0.0 for b in BACKRESTS
        )

    def backrests(self) -> tuple[Backrest, Backrest]:
        """The lumbar (L3) and thorax (T7) contacts of Table 9 with their stiffness and damping.

        Returns
        -------
        tuple of Backrest
            (lumbar, thorax).

        Examples
        --------
        Table 9: the thoracic contact is 438.9 mm above the seat base, 64.8 mm behind and
        66.8 mm below the thorax CG:

        >>> from ridecomfort_mj.passenger.parameters import Seat
        >>> lumbar, thorax = Seat().backrests()
        >>> thorax.segment, round(thorax.d, 4), round(thorax.D_x, 4), round(thorax.D_z, 4)
        ('thorax', 0.4389, 0.0648, 0.0668)
        """
        return (
            Backrest(
                "lumbar",
                "L3",
                212.5 * MM,
                69.9 * MM,
                19.3 * MM,
                self.backrest_lumbar_stiffness,
                self.backrest_lumbar_damping,
            ),
            Backrest(
                "thorax",
                "thorax",
                438.9 * MM,
                64.8 * MM,
                66.8 * MM,
                self.backrest_thorax_stiffness,
                self.backrest_thorax_damping,
            ),
        )


@dataclass(frozen=True)
class PassengerParameters:
    """All passenger and seat parameters (Tables 1-12, Eq. 39) in SI units.

    Parameters
    ----------
    stiffness_set : {"modified", "initial"}
        Which columns of Tables 2-3 to use. The defaults of this class are the default
        preset :data:`DEFAULT_PRESET` ("initial" set, settled, pads touching); the
        configuration before issue 11 is :data:`LEGACY_PRESET`.
    muscle_rest_length : {"geometric", "table7"}
        Which L0 enters Eq. 39 (k_m = E_m A_m / L0). ``"geometric"`` (default): the
        muscle's length at the reference pose (Eq. 14, which defines L0 from the
        geometry). ``"table7"``: Table 7's tabulated L0 (the multifidi's geometric lengths
        are ~4 cm longer than tabulated, so their k_m is 1.3-1.8x higher). The static
        pre-tension of each muscle is solved with the equilibrium (``"least_energy"``);
        with ``equilibrium="settle"`` Table 7's L0 is also the unstretched length, so the
        muscles start the settling with the tension of their stretch at Table 12.
    equilibrium : {"least_energy", "settle"}
        How the static equilibrium is found (docs/passenger.md, "Equilibrium").
        ``"least_energy"``: hold the Table 12 pose and take the element preloads of least
        elastic energy (with ``seat.backrest_min_preload`` on both backrest contacts).
        ``"settle"``: Section 2.6 — start stress-free at the Table 12 pose and continue
        gravity from 0 to 1 g (the backrest preload is not used: the contacts touch at
        zero force at Table 12).
    backrest_fit : {"table9", "touch_settled"}
        Where the backrest pads stand. ``"table9"``: at the Table 9 contact points of the
        Table 12 pose. ``"touch_settled"`` (settle only): after settling, a pad left open
        is moved onto the back so that it touches at the settled posture with zero force
        (the seat-adjustment reading of Section 5.1: the seat touches the body at hip,
        lumbar and thorax); the equilibrium does not change, but the pad and its actuator
        act on the body instead of across an air gap (docs/passenger.md, "Backrest fit").
    step_rule : {"limit", "margin"}
        How :func:`~ridecomfort_mj.passenger.passenger_timestep` picks the RK4 step (one
        source for the passenger, its MJCF, the scene and the closed loop's controllers).
        ``"limit"`` (default): the hard stability limit with every one-sided element
        engaged plus the convergence check (1 ms for the initial set); ``"margin"``: a 2x
        margin on the limit (0.5 ms for the initial set; the rule before issue 21).
    seat : Seat
        Cushion, backrest and backrest angle β.
    gravity : float
        [m/s^2].

    Raises
    ------
    ParameterError
        For a value outside its allowed set, ``backrest_fit="touch_settled"`` without
        ``equilibrium="settle"``, or a backrest angle outside -10..45°.

    Examples
    --------
    >>> from ridecomfort_mj.passenger.parameters import PassengerParameters
    >>> p = PassengerParameters()
    >>> p.stiffness_set, p.equilibrium, p.gravity
    ('initial', 'settle', 9.81)

    Table 1's eight masses add up to 39.14 kg (the upper body above the cushion):

    >>> round(sum(s.mass for s in p.segments.values()), 4)
    39.1426
    >>> PassengerParameters(stiffness_set="soft")
    Traceback (most recent call last):
    ...
    ridecomfort_mj.errors.ParameterError: stiffness_set='soft': allowed are 'modified', 'initial'
    """

    stiffness_set: StiffnessSet = _p(
        "initial",
        "-",
        "Tables 2-3: the initial or the spec's "
        "validated (modified) columns; default initial, the only set "
        "whose Section 2.6 settle converges (docs/passenger.md)",
        choices=("modified", "initial"),
    )
    muscle_rest_length: MuscleRestLength = _p(
        "geometric", "-", "Eq. 14 (geometric L0) or Table 7's L0", choices=("geometric", "table7")
    )
    equilibrium: EquilibriumMethod = _p(
        "settle",
        "-",
        "Section 2.6 (settle: stress-free at "
        "Table 12, gravity 0 -> 1 g) or the least-energy preload "
        "of the Table 12 pose",
        choices=("settle", "least_energy"),
    )
    backrest_fit: BackrestFit = _p(
        "table9",
        "-",
        "backrest pads where Table 9 puts them, or the lumbar pad moved to touch the settled back",
        choices=("table9", "touch_settled"),
    )
    step_rule: StepRule = _p(
        "limit",
        "-",
        "docs/speed.md, 'Step rule (default)': the RK4 step at its hard stability limit "
        "with every one-sided element engaged (limit), or with a 2x margin (margin, the "
        "earlier default)",
        choices=STEP_RULES,
    )
    seat: Seat = field(default_factory=Seat)
    gravity: float = _p(GRAVITY, "m/s^2", "assumed: standard gravity", low=0.0)

    def __post_init__(self):
        if self.stiffness_set not in ("modified", "initial"):
            raise ParameterError(
                f"stiffness_set={self.stiffness_set!r}: allowed are 'modified', 'initial'"
            )
        if self.muscle_rest_length not in ("geometric", "table7"):
            raise ParameterError(
                f"muscle_rest_length={self.muscle_rest_length!r}: allowed are 'geometric', 'table7'"
            )
        if self.equilibrium not in EQUILIBRIUM_METHODS:
            raise ParameterError(
                f"equilibrium={self.equilibrium!r}: allowed are "
                + ", ".join(repr(m) for m in EQUILIBRIUM_METHODS)
            )
        if self.backrest_fit not in BACKREST_FITS:
            raise ParameterError(
                f"backrest_fit={self.backrest_fit!r}: allowed are "
                + ", ".join(repr(m) for m in BACKREST_FITS)
            )
        if self.step_rule not in STEP_RULES:
            raise ParameterError(
                f"step_rule={self.step_rule!r}: allowed are "
                + ", ".join(repr(m) for m in STEP_RULES)
            )
        if self.backrest_fit == "touch_settled" and self.equilibrium != "settle":
            raise ParameterError(
                "backrest_fit='touch_settled' needs equilibrium='settle' "
                "(the least-energy pose holds both pads loaded)"
            )
        beta = self.seat.backrest_angle
        if not (isinstance(beta, (int, float)) and math.isfinite(beta)):
            raise ParameterError(f"backrest angle {beta!r} rad is not a finite number")
        if not (-10 * DEG <= beta <= 45 * DEG):
            raise ParameterError(
                f"backrest angle {beta / DEG:.1f} deg is outside the allowed "
                "range -10..45 deg (0 = upright, positive = reclined)"
            )

    # -- tables ---------------------------------------------------------------------------
    @property
    def segments(self) -> dict[str, Segment]:
        """The eight inertias (Table 1) at the reference pose (Table 12), SI.

        Returns
        -------
        dict of str to Segment
            By name, in :data:`SEGMENTS` order (pelvis up to head).
        """
        return {
            n: Segment(n, m, iyy * 1e-4, th * DEG, x * MM, z * MM)
            for n, (m, iyy, th, x, z) in _TABLE_1_12.items()
        }

    @property
    def discs(self) -> dict[str, Disc]:
        """The eight disc elements with the selected Tables 2-3 column and Table 4, SI.

        Returns
        -------
        dict of str to Disc
            By name, in :data:`DISCS` order.

        Examples
        --------
        Table 2's PelvisSeat axial stiffness: 300 kN/m initial, 108 kN/m modified:

        >>> from ridecomfort_mj.passenger.parameters import PassengerParameters
        >>> PassengerParameters().discs["PelvisSeat"].k_axial
        300000.0
        >>> PassengerParameters(stiffness_set="modified").discs["PelvisSeat"].k_axial
        108000.0
        """
        mod = self.stiffness_set == "modified"
        out = {}
        for n in DISCS:
            ka_i, ka_m, ks_i, ks_m, ba_i, ba_m, bs_i, bs_m = _TABLE_2_3[n]
            kr, br = _TABLE_4[n]
            col = "modified" if mod else "initial"
            out[n] = Disc(
                n,
                *DISC_BODIES[n],
                k_axial=(ka_m if mod else ka_i) * 1e3,
                k_shear=(ks_m if mod else ks_i) * 1e3,
                b_axial=float(ba_m if mod else ba_i),
                b_shear=float(bs_m if mod else bs_i),
                k_rotary=float(kr),
                b_rotary=float(br),
                source=f"Tables 2-3 ({col} columns), Table 4",
            )
        return out

    @property
    def muscles(self) -> dict[str, Muscle]:
        """The six muscles of Tables 6-8, SI.

        Returns
        -------
        dict of str to Muscle
            By name, in :data:`MUSCLES` order.
        """
        out = {}
        for n in MUSCLES:
            v, e, z, l0, a, av, lv, ap, lp = _MUSCLE_TABLES[n]
            out[n] = Muscle(
                n, v, e * 1e3, z, a * 1e-4, l0 * 1e-2, av * DEG, lv * MM, ap * DEG, lp * MM
            )
        return out

    def with_backrest_angle(self, beta: float) -> PassengerParameters:
        """A copy with backrest inclination β [rad] (positive reclines the backrest).

        Parameters
        ----------
        beta : float
            β [rad], in -10°..45°.

        Returns
        -------
        PassengerParameters
            The same parameters with ``seat.backrest_angle = beta``.

        Raises
        ------
        ParameterError
            If β is outside -10..45°.

        Examples
        --------
        >>> import math
        >>> from ridecomfort_mj.passenger.parameters import PassengerParameters
        >>> p = PassengerParameters().with_backrest_angle(math.radians(10.0))
        >>> round(math.degrees(p.seat.backrest_angle), 6)
        10.0
        >>> PassengerParameters().with_backrest_angle(math.radians(60.0))
        Traceback (most recent call last):
        ...
        ridecomfort_mj.errors.ParameterError: backrest angle 60.0 deg is outside the allowed ...
        """
        return dataclasses.replace(
            self, seat=dataclasses.replace(self.seat, backrest_angle=float(beta))
        )


# ---------------------------------------------------------------------------------------
# named presets (pvlib-style registry)
# ---------------------------------------------------------------------------------------


def _preset(
    stiffness_set,
    equilibrium,
    muscle_rest_length="geometric",
    backrest_min_preload=20.0,
    backrest_fit="table9",
    **seat,
):
    seat.setdefault("backrest_lumbar_preload", 0.0)  # the Table 9 seat unless given
    return PassengerParameters(
        stiffness_set=stiffness_set,
        equilibrium=equilibrium,
        muscle_rest_length=muscle_rest_length,
        backrest_fit=backrest_fit,
        seat=Seat(backrest_min_preload=backrest_min_preload, **seat),
    )


LUMBAR_PRELOADS_N: tuple[float, ...] = (20.0, 40.0, 80.0)
"""Target lumbar-support preloads [N] with a preset each (``initial_settle_lumbar_<P>N``)."""

PASSENGER_PRESETS: dict[str, PassengerParameters] = {
    # the configuration of every result before issue 11: modified set, least-energy preload,
    # assumed 20 N minimum push on both backrest contacts
    "modified_least_energy_20N": _preset("modified", "least_energy", backrest_min_preload=20.0),
    "modified_least_energy_1N": _preset("modified", "least_energy", backrest_min_preload=1.0),
    "initial_least_energy_20N": _preset("initial", "least_energy", backrest_min_preload=20.0),
    "initial_least_energy_1N": _preset("initial", "least_energy", backrest_min_preload=1.0),
    # Section 2.6: stress-free at Table 12, gravity continued 0 -> 1 g; the lumbar pad
    # stands open (its actuator has nothing to push)
    "initial_settle": _preset("initial", "settle"),
    # the lumbar pad moved onto the settled back at zero force (push-only)
    "initial_settle_touching_lumbar": _preset("initial", "settle", backrest_fit="touch_settled"),
    # issue 19: the lumbar support moved forward after the settle until it pushes P newtons
    **{
        f"initial_settle_lumbar_{p:g}N": _preset("initial", "settle", backrest_lumbar_preload=p)
        for p in LUMBAR_PRELOADS_N
    },
    # the small-amplitude limit: pads touching at the settled posture, two-sided (they pull)
    "initial_settle_two_sided": _preset(
        "initial", "settle", backrest_fit="touch_settled", backrest_contact="two_sided"
    ),
    # the literal reading of Chapter 5: F_cL on L3 along e_R whatever the gap (pad open)
    "initial_settle_literal_lumbar": _preset("initial", "settle", lumbar_actuation="literal"),
    "initial_settle_table7": _preset("initial", "settle", "table7"),
    "modified_settle": _preset("modified", "settle"),  # no equilibrium: folds (docs/passenger.md)
}
"""Named passenger configurations: stiffness set x equilibrium x muscle rest length x
backrest (least-energy: minimum preload; settle: pad fit, support preload, contact law,
lumbar actuation). Select one with :func:`passenger_preset` or ``--passenger NAME``;
docs/passenger.md, "Presets", has each one's validation and why the default is the
default."""

DEFAULT_PRESET = "initial_settle_lumbar_40N"
"""The default passenger (docs/passenger.md, "Choice of the default"): settled by Section
2.6, then the lumbar support moved forward until it pushes 40 N (issue 19). The default
before issue 19, the open lumbar pad, is :data:`OPEN_PAD_PRESET`."""

OPEN_PAD_PRESET = "initial_settle"
"""The default of issues 11-18, one flag away (``--passenger initial_settle``): the lumbar
pad where Table 9 puts it, 26 mm off the settled back."""

LEGACY_PRESET = "modified_least_energy_20N"
"""Today's configuration before issue 11, one flag away:
``--passenger modified_least_energy_20N``."""


def passenger_preset(name: str | None = None) -> PassengerParameters:
    """The :class:`PassengerParameters` of preset `name` (default :data:`DEFAULT_PRESET`).

    Parameters
    ----------
    name : str, optional
        A key of :data:`PASSENGER_PRESETS`; None for :data:`DEFAULT_PRESET`.

    Returns
    -------
    PassengerParameters

    Raises
    ------
    ParameterError
        For an unknown name, listing the valid ones (:data:`PASSENGER_PRESETS`).

    Examples
    --------
    The legacy preset uses Tables 2-3's modified columns (L5S1 axial 184 kN/m) with a
    20 N least push on each backrest contact; the default, the initial ones (510 kN/m):

    >>> from ridecomfort_mj.passenger.parameters import passenger_preset
    >>> legacy = passenger_preset("modified_least_energy_20N")
    >>> legacy.discs["L5S1"].k_axial, legacy.seat.backrest_min_preload, legacy.equilibrium
    (184000.0, 20.0, 'least_energy')
    >>> default = passenger_preset()
    >>> default.discs["L5S1"].k_axial, default.seat.support_preload("lumbar")
    (510000.0, 40.0)
    >>> passenger_preset("nobody")
    Traceback (most recent call last):
    ...
    ridecomfort_mj.errors.ParameterError: unknown passenger preset 'nobody'; valid presets ...
    """
    name = DEFAULT_PRESET if name is None else name
    try:
        return PASSENGER_PRESETS[name]
    except (KeyError, TypeError):
        raise ParameterError(
            f"unknown passenger preset {name!r}; valid presets "
            f"(ridecomfort_mj.passenger.parameters.PASSENGER_PRESETS): "
            + ", ".join(PASSENGER_PRESETS)
        ) from None


def preset_name(params: PassengerParameters) -> str | None:
    """The name of the preset `params` equals, or None (e.g. a modified backrest angle).

    Parameters
    ----------
    params : PassengerParameters

    Returns
    -------
    str or None

    Examples
    --------
    >>> import math
    >>> from ridecomfort_mj.passenger.parameters import PassengerParameters, preset_name
    >>> preset_name(PassengerParameters())
    'initial_settle_lumbar_40N'
    >>> print(preset_name(PassengerParameters().with_backrest_angle(math.radians(5.0))))
    None
    """
    for name, p in PASSENGER_PRESETS.items():
        if p == params:
            return name
    return None
