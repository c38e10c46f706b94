"""Reference-pose geometry of the passenger derived from Tables 8-12 (Eq. 2-5, 10-14).

All points are in the passenger frame (x posterior, z up, origin at the seat base), in m,
as ``(x, z)`` numpy arrays. Pure functions of
:class:`~ridecomfort_mj.passenger.parameters.PassengerParameters`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ridecomfort_mj.passenger.parameters import (
    DISCS,
    HALF_THICKNESS_MM,
    INTERFACE_OFFSET_MM,
    MM,
    MUSCLES,
    PassengerParameters,
)

BACKREST_ANCHOR_DISTANCE = 10.0
"""m. Assumed: each backrest compliance is a spatial tendon from the spinous-process
contact to an anchor on the seat this far behind it along the backrest normal, so that its
length change is the compression along e_R (Eq. 33-34) to within δ²/(2·10 m) for a
lateral slip δ (5 µm at δ = 1 cm) and its force stays along e_R to within δ/10 m rad."""


def e_t(theta: float) -> np.ndarray:
    """Tangential unit vector of a body at angle θ [rad] (Eq. 2-3).

    Parameters
    ----------
    theta : float
        Angle of the body's tangential axis from +x (posterior) toward +z (up) [rad].

    Returns
    -------
    numpy.ndarray, shape (2,)
        e_t = (cos θ, sin θ) in (x, z) [-].

    Examples
    --------
    Table 12's thorax (θ = 104°) leans its axis 14° forward of vertical (toward -x):

    >>> import math
    >>> from ridecomfort_mj.passenger import geometry
    >>> geometry.e_t(math.radians(104.0)).round(4)
    array([-0.2419,  0.9703])
    """
    return np.array([math.cos(theta), math.sin(theta)])


def e_n(theta: float) -> np.ndarray:
    """Normal unit vector: e_t turned by +90° (Eq. 2-3).

    Parameters
    ----------
    theta : float
        Angle of the body's tangential axis from +x toward +z [rad].

    Returns
    -------
    numpy.ndarray, shape (2,)
        e_n = (-sin θ, cos θ) in (x, z) [-], orthogonal to :func:`e_t`.

    Examples
    --------
    >>> from ridecomfort_mj.passenger import geometry
    >>> geometry.e_n(0.0) + 0.0, float(geometry.e_n(0.7) @ geometry.e_t(0.7))
    (array([0., 1.]), 0.0)
    """
    return np.array([-math.sin(theta), math.cos(theta)])


def backrest_normal(beta: float) -> np.ndarray:
    """Unit vector e_R from the backrest into the passenger for inclination β [rad].

    From Eq. 35 resolved in x-z: F_SBR (cos(π-(θ+β)) e_t + sin(π-(θ+β)) e_n) =
    F_SBR (-cos β, sin β): at β = 0 the backrest pushes toward -x (anterior).

    Parameters
    ----------
    beta : float
        Backrest inclination [rad], 0 upright, positive reclined.

    Returns
    -------
    numpy.ndarray, shape (2,)
        e_R = (-cos β, sin β) in (x, z) [-].

    Examples
    --------
    Upright, the pad pushes straight forward; reclined by 90° it would push up:

    >>> import math
    >>> from ridecomfort_mj.passenger import geometry
    >>> geometry.backrest_normal(0.0)
    array([-1.,  0.])
    >>> geometry.backrest_normal(math.pi / 2).round(12) + 0.0
    array([0., 1.])
    """
    return np.array([-math.cos(beta), math.sin(beta)])


@dataclass(frozen=True)
class DiscGeometry:
    """Reference geometry of one disc element (Eq. 4, 6).

    Attributes
    ----------
    name : str
        Disc name (:data:`~ridecomfort_mj.passenger.parameters.DISCS`).
    bottom, top : str
        The bodies it joins (Fig. 2), bottom B and top T.
    phi : float
        Angle of the CG-CG line (bottom -> top) from +x toward +z [rad] (Eq. 4).
    point_bottom, point_top : numpy.ndarray, shape (2,)
        The bottom and top bodies' interface points (x, z) [m] (Eq. 6, Tables 10-11).
    """

    name: str
    bottom: str
    top: str
    phi: float  # rad, Eq. 4: angle of the CG-CG line (bottom -> top) from +x
    point_bottom: np.ndarray  # m: the bottom body's interface point (Eq. 6)
    point_top: np.ndarray  # m: the top body's interface point (Eq. 6)

    @property
    def center(self) -> np.ndarray:
        """m: the joint location (x, z), assumed midway between the two interface points."""
        return 0.5 * (self.point_bottom + self.point_top)

    @property
    def e_a(self) -> np.ndarray:
        """Axial unit vector (bottom CG -> top CG at the reference pose, Eq. 4)."""
        return np.array([math.cos(self.phi), math.sin(self.phi)])

    @property
    def e_s(self) -> np.ndarray:
        """Shear unit vector: e_a turned by +90°."""
        return np.array([-math.sin(self.phi), math.cos(self.phi)])


@dataclass(frozen=True)
class MuscleGeometry:
    """Reference-pose attachment points of one muscle (Eq. 10-12) [m].

    Attributes
    ----------
    name : str
        Muscle name (:data:`~ridecomfort_mj.passenger.parameters.MUSCLES`).
    vertebra : str
        The body the muscle pulls toward the pelvis.
    point_vertebra, point_pelvis : numpy.ndarray, shape (2,)
        Attachment points (x, z) [m] on the vertebra and on the pelvis (Eq. 10-12,
        Table 8).
    """

    name: str
    vertebra: str
    point_vertebra: np.ndarray  # m, Eq. 11-12 on the vertebra
    point_pelvis: np.ndarray  # m, Eq. 11-12 on the pelvis

    @property
    def length(self) -> float:
        """m, Eq. 14: length at the reference pose."""
        return float(np.linalg.norm(self.point_vertebra - self.point_pelvis))


class PassengerGeometry:
    """Derived reference geometry for a parameter set (Tables 8-12, Eq. 2-14, 39).

    Parameters
    ----------
    params : PassengerParameters
        The parameter set (Table 12 pose, Tables 8, 10, 11 offsets).

    Attributes
    ----------
    params : PassengerParameters
        As given.
    cg : dict of str to numpy.ndarray
        Centre of gravity (x, z) [m] of every segment (Table 12) and of the hip cushion
        (``"cushion"``, at the seat-base origin).
    theta : dict of str to float
        Reference angle θ of every segment [rad] (Table 12).
    discs : dict of str to DiscGeometry
        The eight discs' geometry.
    muscles : dict of str to MuscleGeometry
        The six muscles' attachment points.

    Examples
    --------
    Table 12 places L3's CG at x = -63.8 mm, z = 231.8 mm. The L4L5 disc's bottom
    interface is L5's CG (-50.5, 155.8) mm plus Table 10's 13.9 mm along e_t(107.6°):

    >>> from ridecomfort_mj.passenger.geometry import PassengerGeometry
    >>> from ridecomfort_mj.passenger.parameters import PassengerParameters
    >>> g = PassengerGeometry(PassengerParameters())
    >>> (1e3 * g.cg["L3"]).round(1)
    array([-63.8, 231.8])
    >>> (1e3 * g.discs["L4L5"].point_bottom).round(1)
    array([-54.7, 169. ])

    The longissimus' length between its Table 8 attachments (Eq. 14) is 265.5 mm, against
    Table 7's tabulated 265.7 mm:

    >>> round(1e3 * g.muscles["longissimus"].length, 1)
    265.5
    """

    def __init__(self, params: PassengerParameters):
        self.params = params
        seg = params.segments
        self.cg = {n: np.array([s.x0, s.z0]) for n, s in seg.items()}
        self.cg["cushion"] = np.zeros(2)  # the hip-cushion mass sits at the seat base origin
        self.theta = {n: s.theta0 for n, s in seg.items()}
        self.discs = {d: self._disc(d) for d in DISCS}
        self.muscles = {m: self._muscle(m) for m in MUSCLES}

    # interface point of body `body` toward disc `disc` (Tables 10-11, Eq. 6)
    def _interface(self, body: str, disc: str, side: str) -> np.ndarray:
        if body == "cushion":
            return np.zeros(2)
        key = (body, disc)
        th, cg = self.theta[body], self.cg[body]
        if key in INTERFACE_OFFSET_MM:
            dt, dn = (v * MM for v in INTERFACE_OFFSET_MM[key])
            return cg + dt * e_t(th) + dn * e_n(th)
        d = HALF_THICKNESS_MM[body] * MM
        sign = 1.0 if side == "bottom" else -1.0  # bottom body: its top face is at +D e_t
        return cg + sign * d * e_t(th)

    def _disc(self, name: str) -> DiscGeometry:
        disc = self.params.discs[name]
        b, t = disc.bottom, disc.top
        d = self.cg[t] - self.cg[b]
        return DiscGeometry(
            name,
            b,
            t,
            math.atan2(d[1], d[0]),
            self._interface(b, name, "bottom"),
            self._interface(t, name, "top"),
        )

    def _muscle(self, name: str) -> MuscleGeometry:
        m = self.params.muscles[name]

        def attach(body, alpha, lam):  # Eq. 10-12: rho = alpha - theta
            rho = alpha - self.theta[body]
            return self.cg[body] + lam * np.array([math.cos(rho), -math.sin(rho)])

        return MuscleGeometry(
            name,
            m.vertebra,
            attach(m.vertebra, m.alpha_v, m.lambda_v),
            attach("pelvis", m.alpha_p, m.lambda_p),
        )

    def muscle_rest_length(self, name: str) -> float:
        """m: the L0 of Eq. 39 for muscle `name`: its reference-pose length (Eq. 14) or
        Table 7's value, per ``params.muscle_rest_length``.

        Parameters
        ----------
        name : str
            A muscle of :data:`~ridecomfort_mj.passenger.parameters.MUSCLES`.

        Returns
        -------
        float
            L0 [m].

        Examples
        --------
        Table 7 gives the longissimus 26.57 cm:

        >>> from ridecomfort_mj.passenger.geometry import PassengerGeometry
        >>> from ridecomfort_mj.passenger.parameters import PassengerParameters
        >>> p = PassengerParameters(muscle_rest_length="table7")
        >>> round(PassengerGeometry(p).muscle_rest_length("longissimus"), 4)
        0.2657
        """
        if self.params.muscle_rest_length == "geometric":
            return self.muscles[name].length
        return self.params.muscles[name].rest_length_table7

    def muscle_stiffness(self, name: str) -> float:
        """N/m, Eq. 39: k_m = E_m A_m / L0.

        Parameters
        ----------
        name : str
            A muscle of :data:`~ridecomfort_mj.passenger.parameters.MUSCLES`.

        Returns
        -------
        float
            k_m [N/m].

        Examples
        --------
        Longissimus with Table 7's L0: 62.85 kPa x 18.5 cm² / 0.2657 m = 437.6 N/m (Tables
        6-7):

        >>> from ridecomfort_mj.passenger.geometry import PassengerGeometry
        >>> from ridecomfort_mj.passenger.parameters import PassengerParameters
        >>> g = PassengerGeometry(PassengerParameters(muscle_rest_length="table7"))
        >>> round(g.muscle_stiffness("longissimus"), 1), round(62.85e3 * 18.5e-4 / 0.2657, 1)
        (437.6, 437.6)
        """
        m = self.params.muscles[name]
        return m.youngs_modulus * m.area / self.muscle_rest_length(name)

    def muscle_damping(self, name: str) -> float:
        """N s/m, Eq. 39: b_m = 2 ζ_m sqrt(k_m m_v).

        Parameters
        ----------
        name : str
            A muscle of :data:`~ridecomfort_mj.passenger.parameters.MUSCLES`.

        Returns
        -------
        float
            b_m [N s/m], with m_v the mass of the vertebra it pulls (Table 1).

        Examples
        --------
        Longissimus (ζ = 0.58, Table 6) on the 16.0746 kg thorax (Table 1):

        >>> import math
        >>> from ridecomfort_mj.passenger.geometry import PassengerGeometry
        >>> from ridecomfort_mj.passenger.parameters import PassengerParameters
        >>> g = PassengerGeometry(PassengerParameters())
        >>> k = g.muscle_stiffness("longissimus")
        >>> round(g.muscle_damping("longissimus") - 2 * 0.58 * math.sqrt(k * 16.0746), 9)
        0.0
        """
        m = self.params.muscles[name]
        mv = self.params.segments[m.vertebra].mass
        return 2.0 * m.damping_ratio * math.sqrt(self.muscle_stiffness(name) * mv)

    def backrest_contact(self, which: str) -> np.ndarray:
        """m: spinous-process contact point at the reference pose, (x_CG + D_x, z_CG - D_z).

        Parameters
        ----------
        which : {"lumbar", "thorax"}
            The backrest contact (Table 9).

        Returns
        -------
        numpy.ndarray, shape (2,)
            (x, z) [m].

        Examples
        --------
        The lumbar contact on L3: x = -63.8 + 69.9 = 6.1 mm, z = 231.8 - 19.3 = 212.5 mm,
        which is Table 9's height d = 212.5 mm (Tables 9 and 12 agree):

        >>> from ridecomfort_mj.passenger.geometry import PassengerGeometry
        >>> from ridecomfort_mj.passenger.parameters import PassengerParameters
        >>> (1e3 * PassengerGeometry(PassengerParameters()).backrest_contact("lumbar")).round(1)
        array([  6.1, 212.5])
        """
        br = {b.name: b for b in self.params.seat.backrests()}[which]
        return self.cg[br.segment] + np.array([br.D_x, -br.D_z])

    def backrest_anchor(self, which: str) -> np.ndarray:
        """m: the seat-side anchor of the backrest compliance, behind the contact along -e_R.

        Parameters
        ----------
        which : {"lumbar", "thorax"}
            The backrest contact (Table 9).

        Returns
        -------
        numpy.ndarray, shape (2,)
            (x, z) [m]: :meth:`backrest_contact` - :data:`BACKREST_ANCHOR_DISTANCE` e_R.

        Examples
        --------
        Upright (β = 0) the anchor is 10 m posterior (+x) of the contact, at its height:

        >>> from ridecomfort_mj.passenger.geometry import PassengerGeometry
        >>> from ridecomfort_mj.passenger.parameters import PassengerParameters
        >>> g = PassengerGeometry(PassengerParameters())
        >>> (g.backrest_anchor("lumbar") - g.backrest_contact("lumbar")).round(9) + 0.0
        array([10.,  0.])
        """
        n = backrest_normal(self.params.seat.backrest_angle)
        return self.backrest_contact(which) - BACKREST_ANCHOR_DISTANCE * n
