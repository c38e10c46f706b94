"""The spec's curvilinear formulation (Eq. 4-9, 18, 25-26, 38) as a reference for the
joint chain: linear stiffness and undamped modes about an equilibrium, in NumPy/SciPy.

Coordinates are absolute (Section 2.3): the cushion's height and each segment's CG
position (x, z) and angle θ, 1 + 8 x 3 = 25. The disc elements follow the spec: the axial
direction e_a is the *current* CG-CG line of the two bodies (Eq. 4), e_s is e_a turned by
+90°, and the axial/shear deflections integrate the relative velocity of the two interface
points along them (Eq. 5-9); the forces act at the interface points along the current
e_a, e_s, so their moment arms (Eq. 25-26) change with the pose. Our chain instead slides
along axes fixed in the lower body. To first order in the motion both give the same
deflection rates; they differ in the geometric stiffness of the static forces: a
compressed disc whose force follows the CG-CG line acts like a strut between the two CGs,
while the chain's force stays along the lower body's axis.

Muscles and backrest pads are the same lines as in the MJCF model (tendons between the
Eq. 10-12 points; pads toward an anchor 10 m behind the contact), and the cushion slides
vertically, so the two formulations differ in the discs only.

This is a test oracle: it takes the equilibrium configuration and element forces of a
:class:`~ridecomfort_mj.passenger.model.PassengerModel` (MuJoCo kinematics only, to read
the points), optionally re-balances them under its own force directions by Newton
(deflections measured along the directions at the start, a second-order approximation of
the path integral of Eq. 5-9), and returns the undamped natural frequencies.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np
import scipy.linalg

from ridecomfort_mj.errors import EquilibriumError
from ridecomfort_mj.linearize import linearize_continuous
from ridecomfort_mj.passenger.geometry import PassengerGeometry
from ridecomfort_mj.passenger.model import PassengerModel
from ridecomfort_mj.passenger.parameters import (
    BACKRESTS,
    DISC_BODIES,
    DISCS,
    MUSCLES,
    SEGMENTS,
)


def _rot(a: float) -> np.ndarray:
    """2-D rotation by a [rad] from +x toward +z (the θ sense)."""
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s], [s, c]])


def _perp(e: np.ndarray) -> np.ndarray:
    """e turned by +90° (from +x toward +z)."""
    return np.array([-e[1], e[0]])


@dataclass
class CurvilinearModel:
    """The curvilinear passenger about a configuration (see the module docstring).

    The coordinates X (25,) are displacements from the start configuration: the cushion's
    height, then (x, z, θ) of each segment of
    :data:`~ridecomfort_mj.passenger.parameters.SEGMENTS` [m, m, rad]. Build one with
    :func:`from_passenger`.

    Attributes
    ----------
    names : list of str
        ``"cushion"``, then the segments.
    cg0 : dict of str to numpy.ndarray
        CG (x, z) of each body at the start configuration [m].
    points0 : dict
        ``(body, point name)`` -> (x, z) [m]: disc interface points and centres, muscle
        attachments, pad contacts.
    anchors : dict of str to numpy.ndarray
        Backrest anchor (x, z) [m].
    mass : numpy.ndarray, shape (25,)
        Diagonal mass matrix [kg, kg m^2] (Tables 1, 5).
    k : dict of str to float
        Element stiffness [N/m, N m/rad]; 0 for an inactive unilateral element.
    q0 : dict of str to float
        Element deflections at the start [m, rad].
    gravity : float
        [m/s^2].
    direction : {"cg_line", "bottom_body"}
        Disc force directions (see below).
    application : {"interface", "centre"}
        Where the disc forces act (see below).
    """

    names: list[str]  # "cushion", then the segments
    cg0: dict  # (x, z) at the start configuration [m]
    points0: dict  # (body, point name) -> (x, z) [m]
    anchors: dict  # backrest anchor (x, z) [m]
    mass: np.ndarray  # (25,) diagonal mass matrix [kg, kg m^2]
    k: dict  # element stiffness (0 for inactive unilateral elements)
    q0: dict  # element deflections at the start [m, rad]
    gravity: float
    _vertebra: dict  # muscle -> the vertebra it pulls
    _pad_segment: dict  # backrest pad -> the segment it touches
    direction: str = "cg_line"
    """Disc force directions: ``"cg_line"`` (Eq. 4, the spec) or ``"bottom_body"`` (axes
    fixed in the lower body, as the chain's slide joints)."""
    application: str = "interface"
    """Where the disc forces act and deflections are measured: ``"interface"`` (the two
    Eq. 6 points, the spec) or ``"centre"`` (the disc centre carried by the upper body,
    as the chain's joints)."""
    _ea0: dict | None = None  # disc -> e_a at the start configuration

    # -- configuration -----------------------------------------------------------------
    def _unpack(self, X):
        cg, th = {"cushion": self.cg0["cushion"] + np.array([0.0, X[0]])}, {"cushion": 0.0}
        for i, s in enumerate(SEGMENTS):
            cg[s] = self.cg0[s] + X[1 + 3 * i : 3 + 3 * i]
            th[s] = X[3 + 3 * i]
        return cg, th

    def _point(self, cg, th, body, name):
        p0 = self.points0[(body, name)]
        return cg[body] + _rot(th[body]) @ (p0 - self.cg0[body])

    def generalized_force(self, X: np.ndarray) -> np.ndarray:
        """Q(X): gravity plus every element's force, per coordinate [N, N m].

        Parameters
        ----------
        X : numpy.ndarray, shape (25,)
            Displacement from the start configuration [m, rad].

        Returns
        -------
        numpy.ndarray, shape (25,)
            Generalized forces [N for heights and positions, N m for angles]; zero at an
            equilibrium.
        """
        cg, th = self._unpack(X)
        F = {b: np.zeros(2) for b in self.names}
        M = {b: 0.0 for b in self.names}

        def apply(body, point, force):
            F[body] += force
            r = point - cg[body]
            M[body] += r[0] * force[1] - r[1] * force[0]

        for b in self.names:
            m = self.mass[0] if b == "cushion" else self.mass[1 + 3 * SEGMENTS.index(b)]
            F[b] += np.array([0.0, -m * self.gravity])
        X0 = np.zeros_like(X)
        cg0, th0 = self._unpack(X0)
        for d in DISCS:
            B, T = DISC_BODIES[d]
            if self.application == "interface":
                pb, pt = self._point(cg, th, B, f"{d}_bottom"), self._point(cg, th, T, f"{d}_top")
                pb0, pt0 = (
                    self._point(cg0, th0, B, f"{d}_bottom"),
                    self._point(cg0, th0, T, f"{d}_top"),
                )
            else:  # the centre as a point of each body (deflection) and of the top (force)
                pb, pt = (
                    self._point(cg, th, B, f"{d}_centre_B"),
                    self._point(cg, th, T, f"{d}_centre_T"),
                )
                pb0, pt0 = (
                    self._point(cg0, th0, B, f"{d}_centre_B"),
                    self._point(cg0, th0, T, f"{d}_centre_T"),
                )
            assert self._ea0 is not None  # from_passenger (the one constructor) always sets it
            ea0 = self._ea0[d]
            ea = (
                (cg[T] - cg[B]) / np.linalg.norm(cg[T] - cg[B])
                if self.direction == "cg_line"
                else _rot(th[B]) @ ea0
            )
            du = (pb - pb0) - (pt - pt0)
            qa = self.q0[f"{d}_axial"] + du @ ea0
            qs = self.q0[f"{d}_shear"] + du @ _perp(ea0)
            qr = self.q0[f"{d}_rotary"] + th[B] - th[T]
            f = self.k[f"{d}_axial"] * qa * ea + self.k[f"{d}_shear"] * qs * _perp(ea)
            apply(T, pt, f)
            apply(B, pb if self.application == "interface" else pt, -f)
            M[T] += self.k[f"{d}_rotary"] * qr
            M[B] -= self.k[f"{d}_rotary"] * qr
        for mname in MUSCLES:
            vert = self._vertebra[mname]
            pv, pp = (
                self._point(cg, th, vert, f"{mname}_v"),
                self._point(cg, th, "pelvis", f"{mname}_p"),
            )
            pv0, pp0 = (
                self._point(cg0, th0, vert, f"{mname}_v"),
                self._point(cg0, th0, "pelvis", f"{mname}_p"),
            )
            L, L0 = np.linalg.norm(pv - pp), np.linalg.norm(pv0 - pp0)
            tension = self.k[mname] * (self.q0[mname] + L - L0)
            e = (pp - pv) / L
            apply(vert, pv, tension * e)
            apply("pelvis", pp, -tension * e)
        for b in BACKRESTS:
            seg = self._pad_segment[b]
            pc = self._point(cg, th, seg, f"pad_{b}")
            pc0 = self._point(cg0, th0, seg, f"pad_{b}")
            a = self.anchors[b]
            L, L0 = np.linalg.norm(pc - a), np.linalg.norm(pc0 - a)
            push = self.k[f"backrest_{b}"] * (self.q0[f"backrest_{b}"] - (L - L0))
            apply(seg, pc, push * (pc - a) / L)
        F["cushion"][1] += self.k["cushion"] * (self.q0["cushion"] - X[0])
        Q = [F["cushion"][1]]
        for s in SEGMENTS:
            Q += [F[s][0], F[s][1], M[s]]
        return np.array(Q)

    def stiffness(self, X: np.ndarray | None = None, eps: float = 1e-7) -> np.ndarray:
        """Tangent stiffness -∂Q/∂X by central differences [N/m, N, N m/rad].

        Parameters
        ----------
        X : numpy.ndarray, shape (25,), optional
            Where [m, rad]; default the start configuration (X = 0).
        eps : float
            Difference step [m, rad].

        Returns
        -------
        numpy.ndarray, shape (25, 25)
            K (not symmetrized: the static forces' geometric stiffness is included).
        """
        X = np.zeros(self.mass.size) if X is None else X
        K = np.empty((X.size, X.size))
        for i in range(X.size):
            dx = np.zeros(X.size)
            dx[i] = eps
            K[:, i] = -(self.generalized_force(X + dx) - self.generalized_force(X - dx)) / (2 * eps)
        return K

    def equilibrium(self, tol: float = 1e-9, max_iter: int = 30) -> np.ndarray:
        """Newton on Q(X) = 0 from the start configuration; returns X [m, rad].

        Parameters
        ----------
        tol : float
            Residual tolerance [N, N m].
        max_iter : int
            Newton steps.

        Returns
        -------
        numpy.ndarray, shape (25,)
            The equilibrium displacement [m, rad].

        Raises
        ------
        EquilibriumError
            If the residual stays above `tol` after `max_iter` steps.

        Examples
        --------
        The spec's formulation (forces along the CG-CG lines, at the interface points)
        re-balances the chain's equilibrium (modified set, least energy) by at most 3 cm;
        its first mode is 1.17 Hz against the chain's 1.79 Hz (the strut-like geometric
        stiffness of the compressed discs, module docstring):

        >>> import numpy as np
        >>> from ridecomfort_mj.passenger import PassengerParameters, curvilinear
        >>> from ridecomfort_mj.passenger.equilibrium import solve_equilibrium, solve_preload
        >>> from ridecomfort_mj.passenger.mjcf import build_passenger_spec
        >>> from ridecomfort_mj.passenger.model import PassengerModel
        >>> p = PassengerParameters(stiffness_set="modified", equilibrium="least_energy")
        >>> pre = solve_preload(p)
        >>> m = build_passenger_spec(p, preload=pre).compile()
        >>> pm = PassengerModel(m, p, solve_equilibrium(m, p), pre)
        >>> c = curvilinear.from_passenger(pm)
        >>> X = c.equilibrium()
        >>> bool(np.abs(c.generalized_force(X)).max() < 1e-9), bool(np.abs(X).max() < 0.03)
        (True, True)
        >>> round(float(c.natural_frequencies(X)[0]), 2)
        1.17
        """
        X = np.zeros(self.mass.size)
        for _ in range(max_iter):
            r = self.generalized_force(X)
            if np.abs(r).max() < tol:
                return X
            X = X + np.linalg.solve(self.stiffness(X), r)
        raise EquilibriumError(
            f"curvilinear equilibrium: residual {np.abs(r).max():.3e} N after {max_iter} "
            "Newton steps"
        )

    def natural_frequencies(self, X: np.ndarray | None = None) -> np.ndarray:
        """Undamped natural frequencies [Hz], ascending (symmetric part of K).

        Parameters
        ----------
        X : numpy.ndarray, shape (25,), optional
            Where to linearize [m, rad]; default the start configuration.

        Returns
        -------
        numpy.ndarray, shape (25,)
            f_i = √λ_i / 2π of K φ = λ M φ [Hz] (negative λ clipped to 0).
        """
        K = self.stiffness(X)
        w2 = scipy.linalg.eigh(0.5 * (K + K.T), np.diag(self.mass), eigvals_only=True)
        return np.sqrt(np.clip(w2, 0.0, None)) / (2 * np.pi)


def from_passenger(
    pm: PassengerModel, *, direction: str = "cg_line", application: str = "interface"
) -> CurvilinearModel:
    """The curvilinear model at `pm`'s equilibrium, with its element deflections and the
    chain's stiffnesses (inactive unilateral elements: 0). ``direction="bottom_body",
    application="centre"`` is the chain's own kinematics written in absolute coordinates
    (a check of this module: it reproduces the chain's modes).

    Parameters
    ----------
    pm : PassengerModel
        A model with its equilibrium (MuJoCo's kinematics give the points).
    direction : {"cg_line", "bottom_body"}
        Disc force directions: the current CG-CG line (Eq. 4, the spec) or axes fixed in
        the lower body (the chain).
    application : {"interface", "centre"}
        Disc forces at the two Eq. 6 interface points (the spec) or at the disc centre
        (the chain).

    Returns
    -------
    CurvilinearModel
        About `pm`'s equilibrium (X = 0).

    Examples
    --------
    Written with the chain's kinematics, the curvilinear model is balanced at the chain's
    equilibrium and reproduces its modes (1.79 Hz, 3.60 Hz...) to within 0.1 %:

    >>> import numpy as np
    >>> from ridecomfort_mj.passenger import PassengerParameters
    >>> from ridecomfort_mj.passenger.equilibrium import solve_equilibrium, solve_preload
    >>> from ridecomfort_mj.passenger.mjcf import build_passenger_spec
    >>> from ridecomfort_mj.passenger.model import PassengerModel
    >>> p = PassengerParameters(stiffness_set="modified", equilibrium="least_energy")
    >>> pre = solve_preload(p)
    >>> m = build_passenger_spec(p, preload=pre).compile()
    >>> pm = PassengerModel(m, p, solve_equilibrium(m, p), pre)
    >>> from ridecomfort_mj.passenger import curvilinear
    >>> c = curvilinear.from_passenger(pm, direction="bottom_body", application="centre")
    >>> bool(np.abs(c.generalized_force(np.zeros(25))).max() < 1e-6)
    True
    >>> f, f_chain = c.natural_frequencies(), curvilinear.chain_natural_frequencies(pm)
    >>> f[:2].round(2), bool(np.max(np.abs(f / f_chain - 1)) < 1e-3)
    (array([1.79, 3.6 ]), True)
    """
    m = pm.model
    d = mujoco.MjData(m)
    d.qpos[:] = pm.solved_equilibrium().qpos
    mujoco.mj_forward(m, d)
    xz = lambda v: np.array([v[0], v[2]])  # noqa: E731
    names = ["cushion", *SEGMENTS]
    cg0 = {"cushion": xz(d.body("cushion").xpos)}
    cg0.update({s: xz(d.body(s).xipos) for s in SEGMENTS})
    pts, ea0 = {}, {}
    for dname in DISCS:
        B, T = DISC_BODIES[dname]
        pts[(B, f"{dname}_bottom")] = xz(d.site(f"disc_{dname}_bottom").xpos)
        pts[(T, f"{dname}_top")] = xz(d.site(f"disc_{dname}_top").xpos)
        c = xz(d.site(f"disc_{dname}_center").xpos)
        pts[(B, f"{dname}_centre_B")] = c
        pts[(T, f"{dname}_centre_T")] = c
        if direction == "cg_line":
            e = cg0[T] - cg0[B]
        else:  # the chain's axial slide axis at equilibrium (MuJoCo's axis is -e_a)
            jid = m.joint(f"disc_{dname}_axial").id
            e = -np.array([d.xaxis[jid][0], d.xaxis[jid][2]])
        ea0[dname] = e / np.linalg.norm(e)
    vertebra = {}
    for mname in MUSCLES:
        v = pm.params.muscles[mname].vertebra
        vertebra[mname] = v
        pts[(v, f"{mname}_v")] = xz(d.site(f"{mname}_vertebra").xpos)
        pts[("pelvis", f"{mname}_p")] = xz(d.site(f"{mname}_pelvis").xpos)
    pad_segment, anchors = {}, {}
    for br in pm.params.seat.backrests():
        pad_segment[br.name] = br.segment
        pts[(br.segment, f"pad_{br.name}")] = xz(d.site(f"backrest_{br.name}_contact").xpos)
        anchors[br.name] = xz(d.site(f"backrest_{br.name}_anchor").xpos)
    mass = [float(m.body("cushion").mass[0])]
    for s in SEGMENTS:
        seg = pm.params.segments[s]
        mass += [seg.mass, seg.mass, seg.inertia_yy]
    geo = PassengerGeometry(pm.params)
    forces = pm.solved_equilibrium().forces
    k = {}
    for dname in DISCS:
        disc = pm.params.discs[dname]
        for kind in ("axial", "shear", "rotary"):
            k[f"{dname}_{kind}"] = disc.stiffness(kind)
    k["cushion"] = pm.params.seat.cushion_stiffness if forces["cushion"] > 0 else 0.0
    for br in pm.params.seat.backrests():
        k[f"backrest_{br.name}"] = br.stiffness if forces[f"backrest_{br.name}"] > 0 else 0.0
    for mname in MUSCLES:
        k[mname] = geo.muscle_stiffness(mname) if forces[mname] > 0 else 0.0
    return CurvilinearModel(
        names,
        cg0,
        pts,
        anchors,
        np.array(mass),
        k,
        dict(pm.solved_equilibrium().q0),
        pm.params.gravity,
        vertebra,
        pad_segment,
        direction,
        application,
        ea0,
    )


def chain_natural_frequencies(pm: PassengerModel) -> np.ndarray:
    """Undamped natural frequencies [Hz] of the joint chain (MuJoCo), seat track held:
    eigenvalues of M⁻¹K from the linearization at equilibrium.

    Parameters
    ----------
    pm : PassengerModel
        A model with its equilibrium.

    Returns
    -------
    numpy.ndarray
        One frequency per passenger DOF (25) [Hz], ascending.
    """
    L = linearize_continuous(pm.model, pm.solved_equilibrium().qpos, inputs=[])
    A = np.asarray(L.sys.A)
    names = list(L.state_names)
    keep = [i for i, n in enumerate(names) if n.startswith("q:") and "seat_track" not in n]
    vel = [names.index("v:" + names[i][2:]) for i in keep]
    w2 = np.linalg.eigvals(-A[np.ix_(vel, keep)])
    return np.sort(np.sqrt(np.clip(w2.real, 0.0, None)) / (2 * np.pi))
