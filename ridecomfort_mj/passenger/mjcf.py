"""Build the passenger-and-seat MuJoCo model (Chapter 2) from the parameter tables.

The model is built with :class:`mujoco.MjSpec` from :mod:`ridecomfort_mj.passenger.parameters`
(the single source of every number) and written to ``mjcf/passenger/passenger.xml`` by
``python -m ridecomfort_mj.passenger_model`` (a test checks the file is current).
Variants (backrest angle β, the "initial" stiffness set, other seat values) are built the
same way from ``dataclasses.replace``-d parameters.

Structure (names in the model)::

    world
     └ seat_track     joints seat_track_x (axis -x: qvel = U_s), seat_track_z (qvel = W_s),
        │             seat_track_pitch (axis -y: qvel = ω_p); a heavy base driven by
        │             drive_U_s, drive_W_s, drive_omega_p (ctrl = commanded acceleration)
        │             carries the seat pan, the backrest and the backrest anchors
        └ cushion     joint seat_cushion: slide along -z of the seat, qpos = q_RH (compression)
           └ pelvis   disc_PelvisSeat_{axial,shear,rotary}
              └ L5    disc_L5S1_*   └ L4 disc_L4L5_*  └ L3 disc_L3L4_*  └ L2 disc_L2L3_*
                 └ L1 disc_L1L2_*   └ thorax disc_TL1_*  └ head disc_Neck_*

Each disc joint triple sits in the top body: an axial slide along -e_a (so qpos is the
compression, Eq. 8), a shear slide along -e_s (qpos = (u_B - u_T)·e_s), and a hinge about
+y at the disc centre (qpos = q_r = ∫(ω_B - ω_T) dt, Eq. 9), with the stiffness and damping
of Tables 2-4 (exact SI joint springs). 1 + 8 x 3 = 25 passenger DOF.

Unilateral elements are affine-bias actuators with a clamped force range (exact:
F = max(0, k q + b q̇), see docs/passenger.md for how this relates to Eq. 20 and 31):
``muscle_<name>`` (tension only, tendon ``<name>``), ``cushion_contact`` (joint
seat_cushion, compression only), ``backrest_<lumbar|thorax>_contact`` (tendons
``backrest_lumbar`` / ``backrest_thorax`` along the backrest normal, compression only).
Control actuators ``F_cH``, ``F_cL``, ``F_cT`` act along the same three seat directions;
positive force pushes the passenger away from the seat (expands the seat compliance).
"""

from __future__ import annotations

import math
from pathlib import Path

import mujoco
import numpy as np

from ridecomfort_mj.passenger.geometry import (
    BACKREST_ANCHOR_DISTANCE,
    PassengerGeometry,
    backrest_normal,
)
from ridecomfort_mj.passenger.parameters import (
    BACKRESTS,
    DISC_DIRECTIONS,
    DISCS,
    HALF_THICKNESS_MM,
    INACTIVE_GAP,
    MM,
    MUSCLES,
    SEGMENTS,
    PassengerParameters,
)

MJCF_DIR = Path(__file__).resolve().parents[2] / "mjcf"


PASSENGER_XML = MJCF_DIR / "passenger" / "passenger.xml"


TIMESTEP = 1e-3


"""s. With RK4: the small-amplitude nonlinear transmissibility matches the continuous
linear model to 0.16 % at 1 ms (0.3 % at 2 ms), whereas semi-implicit Euler / implicitfast
is first order (14 % at 1 ms, 3.5 % at 0.25 ms on seat->L5 at 4.6 Hz). The fastest
eigenvalue of the modified set is |λ| ≈ 1080 1/s, so RK4 (stable for |λ|dt < 2.8) has a
2.6x margin at 1 ms (the initial set: |λ| = 2421 1/s, 2599 1/s with every one-sided
element engaged; :func:`ridecomfort_mj.passenger.passenger_timestep` chooses each set's
step). See docs/passenger.md, "Timestep"."""


INTEGRATOR = mujoco.mjtIntegrator.mjINT_RK4


SEAT_TRACK_MASS = 1e5


"""kg. Assumed: the seat track is a very heavy base (gravity-compensated) driven by a
force M·a: its acceleration follows the command to within (passenger reaction)/M
(~500 N / 1e5 kg = 5 mm/s^2, 0.05 % of a 1 m/s^2 ride). A stiff velocity servo would
track as well, but MuJoCo integrates its damping implicitly while reporting the explicit
acceleration in qacc, which would corrupt every acceleration sensor."""


SEAT_TRACK_INERTIA = (
    1e5  # kg m^2, assumed: the same for pitch (passenger ~10 kg m^2 about the seat base)
)


CUSHION_INERTIA = 1e-3  # kg m^2, assumed: the cushion mass only slides; any value works


UNILATERAL_FORCE_LIMIT = 1e9  # N, the open end of the clamped force range


ACTUATOR_FORCE_LIMIT = 1e5  # N, assumed default range of F_cH, F_cL, F_cT (no limit in the spec)


SEGMENT_RGBA = {
    "pelvis": (0.85, 0.75, 0.6, 1),
    "thorax": (0.8, 0.6, 0.55, 1),
    "head": (0.9, 0.75, 0.65, 1),
}


VERTEBRA_RGBA = (0.95, 0.93, 0.85, 1)


SEAT_RGBA = (0.2, 0.25, 0.35, 1)


def _v3(p2) -> list[float]:
    """(x, z) -> [x, 0, z]."""
    return [float(p2[0]), 0.0, float(p2[1])]


def _quat_z_to_et(theta: float) -> list[float]:
    """Quaternion turning local +z onto e_t(θ) = (cos θ, 0, sin θ) (rotation about +y)."""
    a = math.pi / 2 - theta
    return [math.cos(a / 2), 0.0, math.sin(a / 2), 0.0]


def _quat_about_y(angle: float) -> list[float]:
    return [math.cos(angle / 2), 0.0, math.sin(angle / 2), 0.0]


def _inertial(body, mass: float, diag) -> None:
    """Explicit inertial at the body origin (the CG); MjSpec's ipos default is NaN."""
    body.explicitinertial = True
    body.mass = mass
    body.inertia = list(diag)
    body.ipos = [0.0, 0.0, 0.0]
    body.iquat = [1.0, 0.0, 0.0, 0.0]


ROLE_CLASSES = ("visual", "unilateral", "seat_actuator")
"""Default classes of the generated MJCF, each role's shared attributes written once:
``visual`` geoms (no collision, group 1, massless), ``unilateral`` passive elements
(affine bias, zero gain, clamped force, group 3) and the ``seat_actuator`` forces F_cH,
F_cL, F_cT (unit gain, ctrl = force [N] within ±ACTUATOR_FORCE_LIMIT, group 1)."""


def _add_role_classes(spec: mujoco.MjSpec) -> dict:
    root = spec.default
    visual = spec.add_default("visual", root)
    visual.geom.contype = 0
    visual.geom.conaffinity = 0
    visual.geom.group = 1
    visual.geom.mass = 0
    uni = spec.add_default("unilateral", root)
    a = uni.actuator
    a.gaintype = mujoco.mjtGain.mjGAIN_FIXED
    a.gainprm[0] = 0.0
    a.biastype = mujoco.mjtBias.mjBIAS_AFFINE
    a.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
    a.ctrllimited = mujoco.mjtLimited.mjLIMITED_FALSE  # inert slot: gain 0, ctrl unused
    a.group = 3
    seat = spec.add_default("seat_actuator", root)
    a = seat.actuator
    a.gaintype = mujoco.mjtGain.mjGAIN_FIXED
    a.gainprm[0] = 1.0
    a.biastype = mujoco.mjtBias.mjBIAS_NONE
    a.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
    a.ctrlrange = [-ACTUATOR_FORCE_LIMIT, ACTUATOR_FORCE_LIMIT]
    a.group = 1
    return {"visual": visual, "unilateral": uni, "seat_actuator": seat}


def _visual(body, visual_class, **kw):
    """A visual geom of class ``visual`` (no collision, massless, group 1 unless given)."""
    return body.add_geom(default=visual_class, **kw)


def _unilateral(
    spec, name, *, tendon=None, joint=None, k, b, q0_length, compression, two_sided=False
):
    """Affine-bias actuator of class ``unilateral`` giving F = max(0, k·q + b·q̇)."""
    """Affine-bias actuator giving F = max(0, k·q + b·q̇) on a tendon or joint.

    For a tendon of length L: compression q = L0 - L (positive force lengthens, pushes);
    tension q = L - L0 (negative force shortens, pulls). For the cushion joint, whose qpos
    measures the compression from the reference pose, pass ``joint`` and the preload
    compression as ``q0_length``.
    """
    act = spec.add_actuator(name=name, default=spec.find_default("unilateral"))
    if tendon is not None:
        act.trntype = mujoco.mjtTrn.mjTRN_TENDON
        act.target = tendon
        # force = k L0 - k L - b L'   (compression: clamp to >= 0; tension: clamp to <= 0)
        bias = [k * q0_length, -k, -b]
        rng = [0.0, UNILATERAL_FORCE_LIMIT] if compression else [-UNILATERAL_FORCE_LIMIT, 0.0]
        if two_sided:  # the small-amplitude limit of a pad: F = k q + b q' (it may pull)
            rng = [-UNILATERAL_FORCE_LIMIT, UNILATERAL_FORCE_LIMIT]
    else:
        act.trntype = mujoco.mjtTrn.mjTRN_JOINT
        act.target = joint
        # compression q = qpos + q0; force along the joint axis is -(k q + b q'), <= 0
        bias = [-k * q0_length, -k, -b]
        rng = [-UNILATERAL_FORCE_LIMIT, 0.0]
    act.biasprm[:3] = bias
    act.forcerange = rng
    return act


def build_passenger_spec(
    params: PassengerParameters | None = None,
    *,
    preload: dict[str, float] | None = None,
    drive_feedforward=(0.0, 0.0, 0.0),
    timestep: float = TIMESTEP,
    seated_qpos=None,
    reference_qpos=None,
) -> mujoco.MjSpec:
    """Build the passenger-and-seat :class:`mujoco.MjSpec` from a parameter set.

    Parameters
    ----------
    params : PassengerParameters, optional
        Defaults to :class:`PassengerParameters` () (the default preset's tables: the
        initial stiffness set, upright backrest).
    preload : dict, optional
        Static deflection q0 of each element at the reference pose (Table 12), by name
        (``L5S1_axial``, ``cushion``, ``backrest_lumbar``, ``multifidus_L5``... [m, rad]),
        as solved by :func:`ridecomfort_mj.passenger.solve_preload`. Element deflections are
        then ``q = qpos - springref`` with ``springref = -q0``, so that the reference pose is
        the loaded seated posture. Without it, every element is unstressed at the reference
        pose (the spec's Section 2.6 starting point).
    drive_feedforward : 3 floats
        Static load [N, N, N m] the seat-track servos supply (U_s, W_s, ω_p axes), so that
        the equilibrium holds with zero servo error.
    timestep : float
        [s] simulation step (:func:`ridecomfort_mj.passenger.passenger_timestep` chooses it
        for every model :func:`ridecomfort_mj.passenger.load` builds).
    seated_qpos : (nq,) array, optional
        The static equilibrium, written as the keyframe ``seated``.
    reference_qpos : (nq,) array, optional
        Re-reference the model at this configuration (a settled equilibrium): every body
        is placed where it is at `reference_qpos`, each joint's axis and anchor are
        expressed in that displaced body frame and its ``ref`` is set to the joint's value,
        so ``qpos0 = reference_qpos`` (a reset starts there) while the kinematics, the
        spring references and therefore every force are unchanged (tested). Without it the
        reference is the Table 12 pose. A backrest pad that stands open at
        `reference_qpos` (more than INACTIVE_GAP off the back) gets its seat actuator's
        gain set to 0: the actuator pushes the pad, and a pad that does not
        touch the back puts no force on it (docs/passenger.md, "Backrest fit"), unless
        ``seat.lumbar_actuation == "literal"`` (F_cL then acts on L3 across the gap).
        ``seat.backrest_contact == "two_sided"`` removes the pads' push-only clamp.

    Returns
    -------
    mujoco.MjSpec
        The spec (``.compile()`` gives the model, ``.to_xml()`` the MJCF): 25 passenger
        DOF plus the 3 seat-track joints, RK4 at `timestep`, contacts disabled (every
        force is an element).

    Examples
    --------
    The compiled model carries the tables' values exactly: Table 1's thorax, Tables 2-4's
    L5S1 and neck springs (initial set), and the longissimus' affine bias
    [k L0, -k, -b] of Eq. 39 (k = E A / L0 with the geometric L0, b = 2 ζ √(k m_v)):

    >>> from ridecomfort_mj.passenger import PassengerParameters
    >>> from ridecomfort_mj.passenger.geometry import PassengerGeometry
    >>> from ridecomfort_mj.passenger.mjcf import build_passenger_spec
    >>> p = PassengerParameters()
    >>> m = build_passenger_spec(p).compile()
    >>> m.nv, m.opt.timestep
    (28, 0.001)
    >>> float(m.body("thorax").mass[0]), float(m.body("thorax").inertia[1])
    (16.0746, 0.125)
    >>> j = m.joint("disc_L5S1_axial")
    >>> float(m.jnt_stiffness[j.id]), float(m.dof_damping[j.dofadr[0]])
    (510000.0, 1200.0)
    >>> float(m.jnt_stiffness[m.joint("disc_Neck_rotary").id])
    400.0
    >>> g = PassengerGeometry(p)
    >>> k, b = g.muscle_stiffness("longissimus"), g.muscle_damping("longissimus")
    >>> bias = m.actuator("muscle_longissimus").biasprm[:3]
    >>> bool(abs(bias[0] - k * g.muscle_rest_length("longissimus")) < 1e-9)
    True
    >>> bool(abs(bias[1] + k) < 1e-9 and abs(bias[2] + b) < 1e-9)
    True
    """
    p = params or PassengerParameters()
    pre = dict(preload or {})
    geo = PassengerGeometry(p)
    seat = p.seat
    spec = mujoco.MjSpec()
    spec.modelname = "passenger"
    spec.compiler.degree = False
    spec.compiler.autolimits = True
    spec.compiler.inertiafromgeom = mujoco.mjtInertiaFromGeom.mjINERTIAFROMGEOM_FALSE
    spec.compiler.saveinertial = True  # write the <inertial> elements into the MJCF
    spec.option.timestep = timestep
    spec.option.integrator = INTEGRATOR
    spec.option.gravity = [0.0, 0.0, -p.gravity]
    spec.option.disableflags |= (
        mujoco.mjtDisableBit.mjDSBL_CONTACT
    )  # no collisions: all forces are elements
    spec.visual.global_.offwidth = 1280
    spec.visual.global_.offheight = 720
    spec.stat.center = [0.0, 0.0, 0.4]
    spec.stat.extent = 1.0
    roles = _add_role_classes(spec)
    vis = roles["visual"]

    # -- seat track and seat ----------------------------------------------------------
    track = spec.worldbody.add_body(name="seat_track", pos=[0, 0, 0])
    _inertial(track, SEAT_TRACK_MASS, [SEAT_TRACK_INERTIA] * 3)
    track.gravcomp = 1.0
    track.add_joint(name="seat_track_x", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[-1, 0, 0])
    track.add_joint(name="seat_track_z", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[0, 0, 1])
    track.add_joint(name="seat_track_pitch", type=mujoco.mjtJoint.mjJNT_HINGE, axis=[0, -1, 0])
    track.add_site(name="seat_base", pos=[0, 0, 0], size=[0.01, 0.01, 0.01], rgba=[1, 0, 0, 1])
    _visual(
        track,
        vis,
        name="seat_pan",
        type=mujoco.mjtGeom.mjGEOM_BOX,
        size=[0.24, 0.22, 0.02],
        pos=[-0.16, 0, -0.045],
        rgba=SEAT_RGBA,
    )
    beta = seat.backrest_angle
    nrm = backrest_normal(beta)
    # backrest plate: its front face passes through the thorax contact, tilted by β
    c_th = geo.backrest_contact("thorax")
    tangent = np.array([math.sin(beta), math.cos(beta)])  # along the backrest, upward
    plate_center = c_th - 0.02 * nrm + (0.40 - float(np.dot(c_th, tangent))) * tangent
    _visual(
        track,
        vis,
        name="backrest",
        type=mujoco.mjtGeom.mjGEOM_BOX,
        size=[0.02, 0.22, 0.36],
        pos=_v3(plate_center),
        quat=_quat_about_y(beta),
        rgba=SEAT_RGBA,
    )
    for which in BACKRESTS:
        track.add_site(
            name=f"backrest_{which}_anchor",
            pos=_v3(geo.backrest_anchor(which)),
            size=[0.005, 0.005, 0.005],
            group=4,
        )
        track.add_site(
            name=f"backrest_{which}_surface",
            pos=_v3(geo.backrest_contact(which)),
            size=[0.012, 0.012, 0.012],
            rgba=[0.3, 0.6, 1.0, 1],
            group=2,
        )

    cushion = track.add_body(name="cushion", pos=[0, 0, 0])
    _inertial(cushion, seat.cushion_mass, [CUSHION_INERTIA] * 3)
    cushion.add_joint(name="seat_cushion", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[0, 0, -1])
    _visual(
        cushion,
        vis,
        name="cushion_pad",
        type=mujoco.mjtGeom.mjGEOM_BOX,
        size=[0.22, 0.2, 0.012],
        pos=[-0.14, 0, -0.013],
        rgba=(0.35, 0.4, 0.55, 1),
    )
    cushion.add_site(name="acc_cushion", pos=[0, 0, 0], size=[0.008] * 3)

    # -- the spinal chain -------------------------------------------------------------
    parent, parent_cg = cushion, geo.cg["cushion"]
    bodies = {"cushion": cushion}
    segs = p.segments
    for name, disc_name in zip(SEGMENTS, DISCS):
        s = segs[name]
        dg = geo.discs[disc_name]
        disc = p.discs[disc_name]
        cg = geo.cg[name]
        body = parent.add_body(name=name, pos=_v3(cg - parent_cg))
        # Assumed: only I_yy is given (sagittal model); I_xx = I_zz = I_yy keeps the
        # inertia physical and never matters, the motion being planar.
        _inertial(body, s.mass, [s.inertia_yy] * 3)
        ea, es = dg.e_a, dg.e_s
        center = _v3(dg.center - cg)
        for direction, axis, jtype in (
            ("axial", [-ea[0], 0, -ea[1]], mujoco.mjtJoint.mjJNT_SLIDE),
            ("shear", [-es[0], 0, -es[1]], mujoco.mjtJoint.mjJNT_SLIDE),
            ("rotary", [0, 1, 0], mujoco.mjtJoint.mjJNT_HINGE),
        ):
            j = body.add_joint(
                name=f"disc_{disc_name}_{direction}", type=jtype, axis=axis, pos=center
            )
            j.stiffness = [disc.stiffness(direction), 0, 0]
            j.damping = [disc.damping(direction), 0, 0]
            j.springref = -pre.get(f"{disc_name}_{direction}", 0.0)
        body.add_site(
            name=f"disc_{disc_name}_center",
            pos=center,
            size=[0.006] * 3,
            rgba=[0.9, 0.3, 0.2, 1],
            group=2,
        )
        # the two interface points of Eq. 6 (for the curvilinear comparison)
        body.add_site(
            name=f"disc_{disc_name}_top", pos=_v3(dg.point_top - cg), size=[0.003] * 3, group=5
        )
        parent.add_site(
            name=f"disc_{disc_name}_bottom",
            pos=_v3(dg.point_bottom - parent_cg),
            size=[0.003] * 3,
            group=5,
        )
        body.add_site(name=f"cg_{name}", pos=[0, 0, 0], size=[0.005] * 3, group=4)
        _segment_visual(body, vis, name, s.theta0)
        bodies[name] = body
        parent, parent_cg = body, cg

    for n in ("L5", "L3", "head"):
        bodies[n].add_site(name=f"acc_{n}", pos=[0, 0, 0], size=[0.004] * 3, group=4)
    track.add_site(name="acc_seat_track", pos=[0, 0, 0], size=[0.004] * 3, group=4)

    # -- muscles (Eq. 10-20, 39) --------------------------------------------------------
    for mname in MUSCLES:
        mg = geo.muscles[mname]
        v = mg.vertebra
        bodies[v].add_site(
            name=f"{mname}_vertebra",
            pos=_v3(mg.point_vertebra - geo.cg[v]),
            size=[0.004] * 3,
            group=2,
            rgba=[0.7, 0.1, 0.1, 1],
        )
        bodies["pelvis"].add_site(
            name=f"{mname}_pelvis",
            pos=_v3(mg.point_pelvis - geo.cg["pelvis"]),
            size=[0.004] * 3,
            group=2,
            rgba=[0.7, 0.1, 0.1, 1],
        )
        ten = spec.add_tendon(name=mname, width=0.003, rgba=[0.75, 0.15, 0.15, 1])
        ten.wrap_site(f"{mname}_pelvis")
        ten.wrap_site(f"{mname}_vertebra")

    # -- backrest compliances (Eq. 32-36) -----------------------------------------------
    for br in seat.backrests():
        contact = geo.backrest_contact(br.name)
        bodies[br.segment].add_site(
            name=f"backrest_{br.name}_contact",
            pos=_v3(contact - geo.cg[br.segment]),
            size=[0.008] * 3,
            rgba=[0.2, 0.5, 1.0, 1],
            group=2,
        )
        ten = spec.add_tendon(name=f"backrest_{br.name}", width=0.002, rgba=[0.2, 0.5, 1.0, 0])
        ten.wrap_site(f"backrest_{br.name}_anchor")
        ten.wrap_site(f"backrest_{br.name}_contact")

    # -- actuators: seat-track drive, active seat, unilateral passive elements ----------
    for (jname, aname, mass), ff in zip(
        (
            ("seat_track_x", "drive_U_s", SEAT_TRACK_MASS),
            ("seat_track_z", "drive_W_s", SEAT_TRACK_MASS),
            ("seat_track_pitch", "drive_omega_p", SEAT_TRACK_INERTIA),
        ),
        drive_feedforward,
    ):
        # ctrl = commanded seat-track acceleration [m/s^2, rad/s^2]; force = M ctrl + static load
        a = spec.add_actuator(name=aname, trntype=mujoco.mjtTrn.mjTRN_JOINT, target=jname)
        a.gaintype = mujoco.mjtGain.mjGAIN_FIXED
        a.gainprm[0] = mass
        a.biastype = mujoco.mjtBias.mjBIAS_AFFINE
        a.biasprm[:3] = [float(ff), 0.0, 0.0]
        a.group = 0
    # F_cH along the cushion joint (axis -z): gear -1 so that positive force pushes up
    a = spec.add_actuator(
        name="F_cH",
        trntype=mujoco.mjtTrn.mjTRN_JOINT,
        target="seat_cushion",
        default=roles["seat_actuator"],
    )
    a.gear[0] = -1.0
    for aname, tname in (("F_cL", "backrest_lumbar"), ("F_cT", "backrest_thorax")):
        a = spec.add_actuator(
            name=aname,
            trntype=mujoco.mjtTrn.mjTRN_TENDON,
            target=tname,
            default=roles["seat_actuator"],
        )
    for mname in MUSCLES:
        # stretch q = L - (L_ref - q0): the rest length is the reference length less the
        # preload stretch
        _unilateral(
            spec,
            f"muscle_{mname}",
            tendon=mname,
            k=geo.muscle_stiffness(mname),
            b=geo.muscle_damping(mname),
            q0_length=geo.muscles[mname].length - pre.get(mname, 0.0),
            compression=False,
        )
    _unilateral(
        spec,
        "cushion_contact",
        joint="seat_cushion",
        k=seat.cushion_stiffness,
        b=seat.cushion_damping,
        q0_length=pre.get("cushion", 0.0),
        compression=True,
    )
    for br in seat.backrests():
        _unilateral(
            spec,
            f"backrest_{br.name}_contact",
            tendon=f"backrest_{br.name}",
            k=br.stiffness,
            b=br.damping,
            q0_length=BACKREST_ANCHOR_DISTANCE + pre.get(f"backrest_{br.name}", 0.0),
            compression=True,
            two_sided=seat.backrest_contact == "two_sided",
        )

    # -- sensors ------------------------------------------------------------------------
    def sensor(name, stype, objtype, objname):
        spec.add_sensor(name=name, type=stype, objtype=objtype, objname=objname)

    S, O = mujoco.mjtSensor, mujoco.mjtObj
    for d in DISCS:
        for direction in DISC_DIRECTIONS:
            sensor(f"q_{d}_{direction}", S.mjSENS_JOINTPOS, O.mjOBJ_JOINT, f"disc_{d}_{direction}")
    sensor("q_seat_cushion", S.mjSENS_JOINTPOS, O.mjOBJ_JOINT, "seat_cushion")
    for which in BACKRESTS:
        sensor(f"length_backrest_{which}", S.mjSENS_TENDONPOS, O.mjOBJ_TENDON, f"backrest_{which}")
    for mname in MUSCLES:
        sensor(f"length_{mname}", S.mjSENS_TENDONPOS, O.mjOBJ_TENDON, mname)
    for site in ("acc_seat_track", "acc_cushion", "acc_L5", "acc_L3", "acc_head"):
        sensor(site, S.mjSENS_FRAMELINACC, O.mjOBJ_SITE, site)
    sensor("accelerometer_seat_track", S.mjSENS_ACCELEROMETER, O.mjOBJ_SITE, "acc_seat_track")
    for aname in [f"muscle_{m}" for m in MUSCLES] + [
        "cushion_contact",
        "backrest_lumbar_contact",
        "backrest_thorax_contact",
        "F_cH",
        "F_cL",
        "F_cT",
    ]:
        sensor(f"force_{aname}", S.mjSENS_ACTUATORFRC, O.mjOBJ_ACTUATOR, aname)
    for jname in ("seat_track_x", "seat_track_z", "seat_track_pitch"):
        spec.add_sensor(
            name=f"vel_{jname}", type=S.mjSENS_JOINTVEL, objtype=O.mjOBJ_JOINT, objname=jname
        )

    # camera: side view (from the passenger's left, -y... looking along +y)
    spec.worldbody.add_camera(
        name="side", pos=[-0.12, -2.5, 0.41], xyaxes=[1, 0, 0, 0, 0, 1], fovy=30
    )
    if reference_qpos is not None:
        _rereference(
            spec,
            np.asarray(reference_qpos, float),
            literal_lumbar=seat.lumbar_actuation == "literal",
        )
    if seated_qpos is not None:
        spec.add_key(name="seated", qpos=[float(v) for v in seated_qpos])
    return spec


def _rereference(spec: mujoco.MjSpec, qref: np.ndarray, *, literal_lumbar: bool = False) -> None:
    """Move the reference configuration of the passenger chain to `qref` (see
    :func:`build_passenger_spec`). Exact: a body's frame at ``qref`` becomes its model
    frame; with MuJoCo's joint order (slides along the pre-rotation frame, then the hinge
    about its anchor) the motion for ``qpos = qref + δ`` is the same as before, because
    the new axes are the old world axes at ``qref`` and rotations about parallel +y axes
    compose."""
    model = spec.compile()
    data = mujoco.MjData(model)
    data.qpos[:] = qref
    mujoco.mj_kinematics(model, data)
    names = ["cushion", *SEGMENTS]
    world = {}
    for n in ["seat_track", *names]:
        b = model.body(n).id
        world[n] = (data.xpos[b].copy(), data.xmat[b].reshape(3, 3).copy())
    for n in names:
        body = spec.body(n)
        parent = model.body(model.body(n).parentid[0]).name
        p_pos, p_R = world[parent]
        pos, R = world[n]
        body.pos = (p_R.T @ (pos - p_pos)).tolist()
        quat = np.empty(4)
        mujoco.mju_mat2Quat(quat, (p_R.T @ R).ravel())
        body.quat = quat.tolist()
        for j in range(model.body(n).jntnum[0]):
            jid = model.body(n).jntadr[0] + j
            jnt = spec.joint(model.joint(jid).name)
            jnt.axis = (R.T @ data.xaxis[jid]).tolist()
            jnt.pos = (R.T @ (data.xanchor[jid] - pos)).tolist()
            jnt.ref = float(qref[model.jnt_qposadr[jid]])
    mujoco.mj_forward(model, data)
    for which, act in (("lumbar", "F_cL"), ("thorax", "F_cT")):
        b = model.actuator(f"backrest_{which}_contact").biasprm
        compression = b[0] / -b[1] - data.tendon(f"backrest_{which}").length[0]
        if act == "F_cL" and literal_lumbar:  # Chapter 5 read literally: F_cL acts anyway
            continue
        if compression < -1.5 * INACTIVE_GAP:  # open pad: its actuator has nothing to push
            spec.actuator(act).gainprm[0] = 0.0


def _segment_visual(body, vis, name: str, theta: float) -> None:
    quat = _quat_z_to_et(theta)
    if name == "pelvis":
        _visual(
            body,
            vis,
            name="pelvis_geom",
            type=mujoco.mjtGeom.mjGEOM_ELLIPSOID,
            size=[0.07, 0.12, 0.045],
            quat=quat,
            rgba=SEGMENT_RGBA["pelvis"],
        )
    elif name == "thorax":
        _visual(
            body,
            vis,
            name="thorax_geom",
            type=mujoco.mjtGeom.mjGEOM_ELLIPSOID,
            size=[0.1, 0.15, 0.19],
            quat=quat,
            pos=[0.0, 0, 0.0],
            rgba=SEGMENT_RGBA["thorax"],
        )
    elif name == "head":
        _visual(
            body,
            vis,
            name="head_geom",
            type=mujoco.mjtGeom.mjGEOM_ELLIPSOID,
            size=[0.085, 0.075, 0.1],
            quat=quat,
            rgba=SEGMENT_RGBA["head"],
        )
    else:  # lumbar vertebra: a cylinder of its half-thickness (Table 10) along e_t
        _visual(
            body,
            vis,
            name=f"{name}_geom",
            type=mujoco.mjtGeom.mjGEOM_CYLINDER,
            size=[0.022, HALF_THICKNESS_MM[name] * MM],
            quat=quat,
            rgba=VERTEBRA_RGBA,
        )
