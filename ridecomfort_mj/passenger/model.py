"""The compiled passenger model and what is read from it: joint names and addresses, the
:class:`Equilibrium` and :class:`PassengerModel` records, element deflections (the joint
reading and the spec's interface-point reading of a disc), the fastest eigenvalue that
bounds the RK4 step.

Deflection names are ``<disc>_<direction>`` with disc in
:data:`~ridecomfort_mj.passenger.parameters.DISCS` and direction axial (compression
positive), shear, rotary (see docs/passenger.md).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import mujoco
import numpy as np

from ridecomfort_mj.errors import ParameterError
from ridecomfort_mj.linearize import linearize_continuous
from ridecomfort_mj.passenger.geometry import PassengerGeometry
from ridecomfort_mj.passenger.parameters import (  # noqa: F401  (INACTIVE_GAP re-exported)
    BACKRESTS,
    DISC_DIRECTIONS,
    DISCS,
    INACTIVE_GAP,
    MUSCLES,
    PassengerParameters,
)
from ridecomfort_mj.settings import Setting
from ridecomfort_mj.simcheck import RK4_STABILITY_LIMIT  # noqa: F401  (re-exported)

SEAT_TRACK_JOINTS = ("seat_track_x", "seat_track_z", "seat_track_pitch")


DRIVE_ACTUATORS = ("drive_U_s", "drive_W_s", "drive_omega_p")


SEAT_ACTUATORS = ("F_cH", "F_cL", "F_cT")


DEFLECTIONS: tuple[str, ...] = tuple(f"{d}_{k}" for d in DISCS for k in DISC_DIRECTIONS)


SEAT_COMPLIANCES = ("cushion", "backrest_lumbar", "backrest_thorax")


EQUILIBRIUM_TOLERANCE = 1e-9  # N (N m for hinges): largest residual generalized force

#: Readings of a disc's deflection (:func:`neck_deflections`): ``"interface"``, the
#: relative displacement of the two bodies' interface points (spec Eq. 6-8, 18; Tables
#: 10-11), and ``"joint"``, the chain's joint coordinates. The first is the default.
NECK_READINGS = ("interface", "joint")
DEFAULT_NECK_READING = NECK_READINGS[0]
#: The setting of a configuration's ``neck_deflection`` field (and its option).
NECK_SETTING = Setting(
    doc="reading of the neck's axial/shear deflection for ARC's Neck terms and the disc "
    "outputs: between the thorax's and the head's interface points (Tables 10-11, the "
    "spec's) or the chain's joint coordinates (docs/metrics.md, ARC)",
    choices=NECK_READINGS,
)


def neck_setting():
    """A configuration's ``neck_deflection`` field: :data:`NECK_SETTING`, default interface."""
    return dataclasses.field(default=DEFAULT_NECK_READING, metadata={"setting": NECK_SETTING})


def passenger_dof_joints() -> list[str]:
    """The 25 passenger DOF joints: the cushion, then each disc's axial, shear, rotary.

    Returns
    -------
    list of str
        Joint names (unprefixed), in the model's DOF order.

    Examples
    --------
    One cushion DOF and eight discs of three DOF each:

    >>> from ridecomfort_mj.passenger import model
    >>> joints = model.passenger_dof_joints()
    >>> len(joints), joints[:3]
    (25, ['seat_cushion', 'disc_PelvisSeat_axial', 'disc_PelvisSeat_shear'])
    """
    return ["seat_cushion"] + [f"disc_{d}_{k}" for d in DISCS for k in DISC_DIRECTIONS]


def dof_addresses(model: mujoco.MjModel, joints) -> np.ndarray:
    """DOF addresses (``dofadr``) of `joints` in `model`.

    Parameters
    ----------
    model : mujoco.MjModel
        The model.
    joints : iterable of str
        Joint names (prefixed in a scene).

    Returns
    -------
    ndarray of int
        One address into qvel / qacc per joint.
    """
    return np.array([model.joint(j).dofadr[0] for j in joints])


def qpos_addresses(model: mujoco.MjModel, joints) -> np.ndarray:
    """Position addresses (``qposadr``) of `joints` in `model`.

    Parameters
    ----------
    model : mujoco.MjModel
        The model.
    joints : iterable of str
        Joint names (prefixed in a scene).

    Returns
    -------
    ndarray of int
        One address into qpos per joint.
    """
    return np.array([model.joint(j).qposadr[0] for j in joints])


@dataclass(frozen=True)
class Equilibrium:
    """A solved static equilibrium of the passenger on a fixed seat track.

    Attributes
    ----------
    qpos : (nq,) array
        Full configuration at equilibrium (seat track at zero).
    q0 : dict
        Static deflection of every element by name [m or rad]: the 24 disc deflections
        (``L5S1_axial``...), ``cushion`` (compression), ``backrest_lumbar`` and
        ``backrest_thorax`` (compression), and each muscle's stretch ``multifidus_L5``...
    forces : dict
        Static forces [N] of the unilateral elements (muscle tension, seat contact push).
    residual : float
        Largest absolute residual generalized force over the 25 DOF [N or N m].
    stiffness_eigenvalues : (25,) array
        Eigenvalues of the symmetric part of the tangent stiffness -∂Q/∂q (all > 0: stable).
    iterations : int
    """

    qpos: np.ndarray
    q0: dict[str, float]
    forces: dict[str, float]
    residual: float
    stiffness_eigenvalues: np.ndarray
    iterations: int
    seat_track_load: np.ndarray  # generalized force on the seat-track joints [N, N, N m]


@dataclass
class PassengerModel:
    """A compiled passenger model with its parameters and (optionally) its equilibrium.

    ``preload`` and ``reference_qpos`` rebuild the same model with
    ``build_passenger_spec(params, preload=preload, reference_qpos=reference_qpos)``:
    a settled preset's model is re-referenced at its equilibrium (``qpos0`` is the
    equilibrium, so a reset starts there); None for least-energy presets, whose reference
    pose (Table 12) is the equilibrium."""

    model: mujoco.MjModel
    params: PassengerParameters
    equilibrium: Equilibrium | None = None
    preload: dict[str, float] | None = None
    reference_qpos: np.ndarray | None = None

    @property
    def q0(self) -> dict[str, float]:
        """Static deflection of every element by name [m, rad] (ARC's q0, Eq. 80)."""
        return self.solved_equilibrium().q0

    def solved_equilibrium(self) -> Equilibrium:
        """:attr:`equilibrium`; a RuntimeError for a model loaded without one."""
        if self.equilibrium is None:
            raise RuntimeError("the model was loaded without equilibrium; call solve_equilibrium")
        return self.equilibrium

    def geometry(self) -> PassengerGeometry:
        """The reference geometry of this model's parameters."""
        return PassengerGeometry(self.params)

    def make_data(self) -> mujoco.MjData:
        """MjData at the static equilibrium (or the reference pose if none)."""
        data = mujoco.MjData(self.model)
        if self.equilibrium is not None:
            data.qpos[:] = self.equilibrium.qpos
        mujoco.mj_forward(self.model, data)
        return data


def rest_length(model, actuator: str) -> float:  # (prefixed name in a scene)
    """Rest length (or preload) encoded in a unilateral actuator's bias: b0 / -b1.

    Parameters
    ----------
    model : mujoco.MjModel
        The model.
    actuator : str
        Actuator name (prefixed in a scene).

    Returns
    -------
    float
        Rest length [m] (of a tendon or slide the actuator acts on).
    """
    b = model.actuator(actuator).biasprm
    return float(b[0] / -b[1])


def element_deflections(
    model: mujoco.MjModel, data: mujoco.MjData, *, prefix: str = ""
) -> dict[str, float]:
    """Current deflection of every element by name (signs as in docs/passenger.md).

    Parameters
    ----------
    model : mujoco.MjModel
        The passenger model, or a scene holding it.
    data : mujoco.MjData
        Its state (after ``mj_forward`` or ``mj_kinematics``).
    prefix : str
        The passenger's name prefix in a scene.

    Returns
    -------
    dict name -> float
        The 24 disc deflections ``<disc>_<direction>`` (joint position minus its spring
        reference) [m, rad], ``cushion``, ``backrest_lumbar``, ``backrest_thorax``
        (compression) [m] and each muscle's stretch [m].
    """
    P = prefix
    q = {}
    for d in DISCS:
        for k in DISC_DIRECTIONS:
            j = model.joint(f"{P}disc_{d}_{k}")
            q[f"{d}_{k}"] = float(data.qpos[j.qposadr[0]] - model.qpos_spring[j.qposadr[0]])
    q["cushion"] = float(data.joint(f"{P}seat_cushion").qpos[0]) - rest_length(
        model, f"{P}cushion_contact"
    )
    for which in BACKRESTS:
        q[f"backrest_{which}"] = rest_length(model, f"{P}backrest_{which}_contact") - float(
            data.tendon(f"{P}backrest_{which}").length[0]
        )
    for mname in MUSCLES:
        q[mname] = float(data.tendon(f"{P}{mname}").length[0]) - rest_length(
            model, f"{P}muscle_{mname}"
        )
    return q


def static_readout(model, data):
    """Deflections and unilateral forces of the current state, by element name.

    Parameters
    ----------
    model : mujoco.MjModel
        The passenger model (unprefixed names).
    data : mujoco.MjData
        Its state.

    Returns
    -------
    deflections : dict name -> float
        As :func:`element_deflections` [m, rad].
    forces : dict name -> float
        Muscle tensions and seat contact pushes, positive when acting [N].
    """
    q0 = element_deflections(model, data)
    forces = {}
    for mname in MUSCLES:
        forces[mname] = -float(data.actuator(f"muscle_{mname}").force[0])  # tension > 0
    forces["cushion"] = -float(data.actuator("cushion_contact").force[0])  # push > 0
    for which in BACKRESTS:
        forces[f"backrest_{which}"] = float(data.actuator(f"backrest_{which}_contact").force[0])
    return q0, forces


def fastest_eigenvalue(model: mujoco.MjModel, qpos: np.ndarray) -> float:
    """Largest |λ| of the passenger's linearized dynamics about `qpos`.

    Parameters
    ----------
    model : mujoco.MjModel
        The passenger model (nq == nv).
    qpos : (nq,) array
        Linearization point (the equilibrium).

    Returns
    -------
    float
        max |λ(A)| [1/s]; RK4 is stable for h |λ| below
        :data:`~ridecomfort_mj.simcheck.RK4_STABILITY_LIMIT`.
    """
    L = linearize_continuous(model, qpos, inputs=[])
    return float(np.abs(np.linalg.eigvals(L.A)).max())


# -- the spec's interface-point reading of a disc deflection (Eq. 6-8, 18) ---------------


@dataclass(frozen=True)
class DiscKinematics:
    """One disc's geometry in its bottom body's frame, read from a compiled model [m].

    The top body hangs on the bottom body through the disc's axial slide, shear slide and
    hinge (in that order, MuJoCo's kinematics): with δ = qpos − qpos0 per joint, the top
    body's origin sits at ``top_pos + B (δ_a a_a + δ_s a_s)`` and turns by δ_r about the
    hinge axis through ``hinge_pos``. Vectors are 3-D (x, y, z), the motion is in x-z.

    Attributes
    ----------
    top_pos : (3,) array
        Top body origin in the bottom body's frame at qpos0 [m].
    B : (3, 3) array
        Orientation of the top body's frame in the bottom body's at qpos0.
    slide_axes : (2, 3) array
        Axial and shear slide axes in the top body's frame (their directions are the
        compression directions −e_a, −e_s).
    hinge_axis, hinge_pos : (3,) arrays
        Hinge axis and anchor in the top body's frame [-, m].
    point_bottom : (3,) array
        Bottom body's interface point in its own frame (site ``disc_<disc>_bottom``) [m].
    point_top : (3,) array
        Top body's interface point in its own frame (site ``disc_<disc>_top``) [m].
    offset : (3,) array
        qpos_spring − qpos0 of the axial, shear and rotary joints [m, m, rad]: the
        stress-free configuration is δ = deflection + offset.
    """

    disc: str
    top_pos: np.ndarray
    B: np.ndarray
    slide_axes: np.ndarray
    hinge_axis: np.ndarray
    hinge_pos: np.ndarray
    point_bottom: np.ndarray
    point_top: np.ndarray
    offset: np.ndarray

    @classmethod
    def from_model(cls, model: mujoco.MjModel, disc: str, *, prefix: str = "") -> DiscKinematics:
        """Read disc `disc` of a compiled passenger model (or a scene, names prefixed)."""
        if disc not in DISCS:
            raise ParameterError(f"unknown disc {disc!r}; available: {list(DISCS)}")
        P = prefix
        joints = [model.joint(f"{P}disc_{disc}_{k}") for k in DISC_DIRECTIONS]
        top = model.body(int(joints[2].bodyid[0]))
        B = np.empty(9)
        mujoco.mju_quat2Mat(B, top.quat)
        adr = [int(j.qposadr[0]) for j in joints]
        bottom_site = model.site(f"{P}disc_{disc}_bottom")
        top_site = model.site(f"{P}disc_{disc}_top")
        if int(bottom_site.bodyid[0]) != int(top.parentid[0]) or int(top_site.bodyid[0]) != int(
            top.id
        ):
            raise ParameterError(
                f"disc {disc!r}: its interface sites are not on the two bodies its joints join"
            )
        return cls(
            disc=disc,
            top_pos=np.array(top.pos, float),
            B=B.reshape(3, 3),
            slide_axes=np.array([joints[0].axis, joints[1].axis], float),
            hinge_axis=np.array(joints[2].axis, float),
            hinge_pos=np.array(joints[2].pos, float),
            point_bottom=np.array(bottom_site.pos, float),
            point_top=np.array(top_site.pos, float),
            offset=np.array([model.qpos_spring[a] - model.qpos0[a] for a in adr], float),
        )

    @property
    def e_a(self) -> np.ndarray:
        """(3,) axial unit vector in the bottom body's frame (bottom CG → top CG, Eq. 4)."""
        return -self.B @ self.slide_axes[0]

    @property
    def e_s(self) -> np.ndarray:
        """(3,) shear unit vector in the bottom body's frame (e_a turned +90°)."""
        return -self.B @ self.slide_axes[1]

    def gap(self, delta) -> np.ndarray:
        """(n, 3) bottom interface point minus top interface point, bottom body's frame [m].

        `delta`: (n, 3) or (3,) joint coordinates relative to qpos0 (axial, shear [m],
        rotary [rad])."""
        d = np.atleast_2d(np.asarray(delta, float))
        k = self.hinge_axis / np.linalg.norm(self.hinge_axis)
        r = self.point_top - self.hinge_pos
        c, s = np.cos(d[:, 2])[:, None], np.sin(d[:, 2])[:, None]
        # Rodrigues: the top point about the hinge, in the top body's frame
        r_rot = c * r + s * np.cross(k, r) + (1.0 - c) * (k @ r) * k
        local = d[:, :1] * self.slide_axes[0] + d[:, 1:2] * self.slide_axes[1]
        p_top = self.top_pos + (local + self.hinge_pos + r_rot) @ self.B.T
        return self.point_bottom - p_top


def interface_deflection(gap, gap_ref, e_a, e_s) -> tuple[np.ndarray, np.ndarray]:
    """Axial and shear deflection from the vector between a disc's interface points.

    Spec Eq. 6-8 and 18: the deflection is the time integral of the relative velocity of
    the bottom body's interface point minus the top body's, resolved along e_a and e_s,
    positive in compression. With e_a, e_s fixed in the bottom body (as the chain's slide
    axes; the spec's e_a follows the current CG-CG line, Eq. 4, which differs to second
    order in the motion) the integral is the change of that vector in the bottom body's
    frame: q_a = (g − g_ref)·e_a, q_s = (g − g_ref)·e_s.

    Parameters
    ----------
    gap : (n, 3) or (3,) array
        Bottom interface point minus top interface point, in the bottom body's frame [m].
    gap_ref : (3,) array
        The same at the stress-free configuration [m].
    e_a, e_s : (3,) arrays
        Axial and shear unit vectors in the bottom body's frame.

    Returns
    -------
    q_a, q_s : ndarray or float
        Axial and shear deflection [m], compression positive.

    Examples
    --------
    With e_a pointing down (from the bottom point towards the top body's CG) a top point
    that comes 1 mm closer to the bottom one compresses the disc by 1 mm:

    >>> from ridecomfort_mj.passenger import model
    >>> q_a, q_s = model.interface_deflection(
    ...     [0.0, 0.0, -0.001], [0.0, 0.0, 0.0], e_a=[0.0, 0.0, -1.0], e_s=[1.0, 0.0, 0.0])
    >>> float(q_a), float(q_s)
    (0.001, 0.0)
    """
    d = np.asarray(gap, float) - np.asarray(gap_ref, float)
    return d @ np.asarray(e_a, float), d @ np.asarray(e_s, float)


def interface_deflections(
    model: mujoco.MjModel, deflections, *, disc: str = "Neck", prefix: str = ""
) -> dict:
    """A disc's axial, shear, rotary deflection between its interface points (spec form).

    Parameters
    ----------
    model : MjModel
        The passenger model, or a scene holding it with names prefixed `prefix`.
    deflections : mapping
        The disc's joint deflections ``<disc>_axial``, ``<disc>_shear`` [m] and
        ``<disc>_rotary`` [rad] (floats or (n,) arrays), as :func:`element_deflections`
        and the runs' signals give them (joint position minus its spring reference).
    disc : str
        Disc name (:data:`DISCS`), default the neck.

    Returns
    -------
    dict
        ``<disc>_axial``, ``<disc>_shear`` [m]: the relative displacement of the bottom
        body's interface point minus the top body's (Tables 10-11: for the neck the
        thorax's Table 11 point and the head's, 121.4 mm below its CG along its e_t)
        from the stress-free configuration, along e_a and e_s (:func:`interface_deflection`);
        ``<disc>_rotary`` [rad]: the relative rotation, the same in both readings.
        Floats in, floats out.

    Notes
    -----
    The chain's slides sit at the disc centre, midway between the interface points, so a
    rotation q_r moves the top interface point by ≈ q_r · h about the centre (h = half
    the points' distance, 60.7 mm at the neck); the interface reading adds that lever to
    the joint's slides. Exact (no small-angle step) for the chain's kinematics.
    """
    kin = DiscKinematics.from_model(model, disc, prefix=prefix)
    names = [f"{disc}_{k}" for k in DISC_DIRECTIONS]
    missing = [n for n in names if n not in deflections]
    if missing:
        raise ParameterError(f"missing joint deflections {missing} for the {disc} interface")
    scalar = np.ndim(deflections[names[0]]) == 0
    q = np.column_stack([np.atleast_1d(np.asarray(deflections[n], float)) for n in names])
    g = kin.gap(q + kin.offset)
    g_ref = kin.gap(kin.offset)[0]
    qa, qs = interface_deflection(g, g_ref, kin.e_a, kin.e_s)
    out = {names[0]: qa, names[1]: qs, names[2]: q[:, 2].copy()}
    if scalar:
        return {k: float(v[0]) for k, v in out.items()}
    return out


def interface_deflections_world(
    model: mujoco.MjModel, data: mujoco.MjData, *, disc: str = "Neck", prefix: str = ""
) -> dict[str, float]:
    """The reading of :func:`interface_deflections` from the current world positions.

    It uses the two interface points' world positions and the two bodies' orientations
    (``data`` after ``mj_kinematics``): the spec's definition, independent of the chain's
    coordinates.

    Parameters
    ----------
    model : mujoco.MjModel
        The passenger model, or a scene holding it with names prefixed `prefix`.
    data : mujoco.MjData
        Its state after ``mj_kinematics``.
    disc : str
        Disc name (:data:`DISCS`), default the neck.
    prefix : str
        The passenger's name prefix in a scene.

    Returns
    -------
    dict
        ``<disc>_axial``, ``<disc>_shear`` [m] and ``<disc>_rotary`` [rad] from the
        stress-free configuration.
    """
    kin = DiscKinematics.from_model(model, disc, prefix=prefix)
    P = prefix
    sb, st = data.site(f"{P}disc_{disc}_bottom"), data.site(f"{P}disc_{disc}_top")
    top_id = int(model.joint(f"{P}disc_{disc}_rotary").bodyid[0])
    bottom_id = int(model.body_parentid[top_id])
    Rb = data.xmat[bottom_id].reshape(3, 3)
    Rt = data.xmat[top_id].reshape(3, 3)
    g = Rb.T @ (sb.xpos - st.xpos)
    qa, qs = interface_deflection(g, kin.gap(kin.offset)[0], kin.e_a, kin.e_s)
    rel = Rb.T @ Rt @ kin.B.T  # top's rotation relative to the bottom, beyond qpos0
    k = kin.B @ (kin.hinge_axis / np.linalg.norm(kin.hinge_axis))
    # angle about k of the relative rotation (planar: sin from the skew part along k)
    skew = np.array([rel[2, 1] - rel[1, 2], rel[0, 2] - rel[2, 0], rel[1, 0] - rel[0, 1]])
    angle = float(np.arctan2(0.5 * skew @ k, 0.5 * (np.trace(rel) - 1.0)))
    return {
        f"{disc}_axial": float(qa),
        f"{disc}_shear": float(qs),
        f"{disc}_rotary": angle - float(kin.offset[2]),
    }


def neck_deflections(
    model: mujoco.MjModel,
    signals,
    q0,
    reading: str = DEFAULT_NECK_READING,
    *,
    prefix: str = "",
) -> tuple[dict, dict]:
    """Signals and static deflections with the neck read as `reading` (ARC's neck terms).

    Parameters
    ----------
    model : MjModel
        The passenger model (or a scene, names prefixed `prefix`).
    signals : mapping
        Deflection histories by name (at least ``Neck_axial``, ``Neck_shear``,
        ``Neck_rotary``: the joint reading, as the runs record them) [m, rad].
    q0 : mapping
        Static deflections by name (joint reading) [m, rad].
    reading : {"interface", "joint"}
        Which reading the ``Neck_*`` keys of the result hold.

    Returns
    -------
    signals, q0 : dict, dict
        Copies where ``Neck_*`` hold `reading`, and ``Neck_*_joint`` and
        ``Neck_*_interface`` hold both readings (so outputs can report either).

    Raises
    ------
    ParameterError
        For an unknown `reading`.
    """
    if reading not in NECK_READINGS:
        raise ParameterError(
            f"unknown neck deflection reading {reading!r}; available: {list(NECK_READINGS)}"
        )
    names = [f"Neck_{k}" for k in DISC_DIRECTIONS]
    sig_i = interface_deflections(model, {n: signals[n] for n in names}, prefix=prefix)
    q0_i = interface_deflections(model, {n: q0[n] for n in names}, prefix=prefix)
    sig, stat = dict(signals), dict(q0)
    for n in names:
        sig[f"{n}_joint"], stat[f"{n}_joint"] = np.asarray(signals[n]), float(q0[n])
        sig[f"{n}_interface"], stat[f"{n}_interface"] = sig_i[n], q0_i[n]
        if reading == "interface":
            sig[n], stat[n] = sig_i[n], q0_i[n]
    return sig, stat
