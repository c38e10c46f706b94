"""The ride scene (car + seat + passenger) and the one-way mode."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from ridecomfort_mj import passenger, scene, vehicle
from ridecomfort_mj import road as road_mod


@pytest.fixture(scope="module")
def pm():
    return passenger.load()


@pytest.fixture(scope="module")
def sc(pm):
    return scene.build_scene(pm, visual=False)


@pytest.fixture(scope="module")
def ride(sc):
    rd = road_mod.make("B", vehicle.required_road_length(25.0, 2.0), seed=3)
    return rd, scene.run_scene(sc, rd, speed=25.0, duration=2.0)


def test_scene_holds_the_car_and_the_25_dof_passenger(sc):
    car = vehicle.load_model(scene=False)
    assert sc.model.nv == car.nv + 25
    assert sc.model.body(scene.PREFIX + "pelvis").mass[0] == pytest.approx(8.1541)
    # the passenger sits turned 180 deg about z: its posterior +x is the car's rearward
    d = mujoco.MjData(sc.model)
    mujoco.mj_kinematics(sc.model, d)
    xm = d.body(scene.PREFIX + "seat_track").xmat.reshape(3, 3)
    np.testing.assert_allclose(xm[:, 0], [-1, 0, 0], atol=1e-12)
    np.testing.assert_allclose(xm[:, 2], [0, 0, 1], atol=1e-12)


def test_scene_steps_under_random_inputs_without_warnings(sc):
    m = sc.model
    d = mujoco.MjData(m)
    vehicle.set_initial_state(m, d, sc.vparams, speed=10.0)
    rd = road_mod.flat(400.0)
    rng = np.random.default_rng(0)
    ids = [m.actuator(scene.PREFIX + a).id for a in passenger.SEAT_ACTUATORS]
    with vehicle.TyreForces(m, sc.vparams.tyres(), rd.height):
        for _ in range(1500):
            d.ctrl[ids] = rng.normal(0, 100.0, 3)
            mujoco.mj_step(m, d)
    assert np.all(np.isfinite(d.qpos))
    assert all(w.number == 0 for w in d.warning)


def test_static_scene_keeps_the_passenger_equilibrium_and_carries_its_weight(sc, pm):
    m = sc.model
    d = mujoco.MjData(m)
    vehicle.set_initial_state(m, d, sc.vparams)
    rd = road_mod.flat(50.0)
    with vehicle.TyreForces(m, sc.vparams.tyres(), rd.height) as tf:
        res = vehicle.solve_static_equilibrium(m, d, tf, extra_dofs=sc.passenger_dofs)
        mujoco.mj_forward(m, d)
        normal = tf.state.normal_force.copy()
    assert res < 1e-8
    q = passenger.element_deflections(m, d, prefix=scene.PREFIX)
    for k in ("L5S1_axial", "L5S1_shear", "L3L4_rotary", "cushion"):
        # the car pitches -4.6 mrad; the settled passenger answers with up to +0.44 % (L3L4
        # rotary; measured on initial_settle, the default before issue 19, with its soft
        # 1 Hz trunk pitch mode), the legacy preset within 0.2 %
        assert q[k] == pytest.approx(pm.q0[k], rel=6e-3), k
    total = (
        sc.vparams.total_mass
        + sum(s.mass for s in pm.params.segments.values())
        + pm.params.seat.cushion_mass
    )
    assert normal.sum() == pytest.approx(total * sc.vparams.gravity, rel=1e-6)
    assert normal[3] > normal[2]  # the passenger sits rear right: that tyre carries more


def test_seat_motion_matches_mujoco_site_kinematics(ride, sc):
    """Eq. 47 at the seat base (one-way input) vs MuJoCo's own velocity of the attached seat."""
    _rd, sr = ride
    inp = scene.seat_motion(sr.car, "rr")
    m = sc.model
    d = mujoco.MjData(m)
    dt = sr.car.dt  # velocities are not stored: central differences of the recorded poses
    pos = np.empty((sr.t.size, 3))
    for i in range(sr.t.size):
        d.qpos[:] = sr.car.qpos[i]
        mujoco.mj_kinematics(m, d)
        pos[i] = d.site(scene.PREFIX + "seat_base").xpos
    v_fd = np.gradient(pos, dt, axis=0)
    sel = slice(100, -100)
    np.testing.assert_allclose(
        inp.W_s[sel], v_fd[sel, 2], atol=2e-3 * np.abs(v_fd[sel, 2]).max() + 1e-4
    )
    assert np.mean(inp.U_s[sel]) == pytest.approx(np.mean(v_fd[sel, 0]), rel=1e-3)


def test_one_way_mode_is_close_to_the_scene_with_the_same_car_motion(ride, pm):
    _rd, sr = ride
    ow = scene.run_one_way(pm, sr.car, "rr")
    cmp = scene.compare_modes(sr, ow, t_start=0.5)
    rel = np.array([v["relative"] for v in cmp.values()])
    assert np.median(rel) < 0.05
    assert rel.max() < 0.15
    # and the passenger moved: deflections are far above round-off
    assert cmp["L5S1_shear"]["rms_scene"] > 1e-5


def test_bad_seat_is_rejected(pm):
    with pytest.raises(ValueError, match="allowed are fl, fr, rl, rr"):
        scene.build_scene(pm, seat="middle")
    with pytest.raises(ValueError, match="allowed are 'RK4', 'implicitfast'"):
        scene.build_scene(pm, integrator="euler")


@pytest.mark.skipif(vehicle.native.library() is None, reason="no C compiler")
@pytest.mark.parametrize(
    "steer",
    [vehicle.steer_step(0.02, 0.2), 0.01],
    ids=["steer step: Python loop", "constant steer: stepped in C"],
)
def test_scene_native_and_python_tyres_bit_identical(sc, steer):
    """RK4 scene (four tyre evaluations per step), class C road, both native step paths."""
    rd = road_mod.make("C", vehicle.required_road_length(20.0, 0.6), seed=5)
    kw = dict(speed=20.0, duration=0.6, steer=steer)
    a = scene.run_scene(sc, rd, native=True, **kw)
    b = scene.run_scene(sc, rd, native=False, **kw)
    for f in (
        "t",
        "qpos",
        "sensordata",
        "tyre_normal_force",
        "tyre_fy",
        "tyre_slip",
        "road_height",
        "wheel_position",
    ):
        np.testing.assert_array_equal(getattr(a.car, f), getattr(b.car, f), err_msg=f)
    for k in passenger.DEFLECTIONS:
        np.testing.assert_array_equal(a.passenger[k], b.passenger[k])


@pytest.mark.skipif(vehicle.native.library() is None, reason="no C compiler")
def test_scene_batch_on_threads_equals_run_scene(sc):
    """Three roads on two rollout threads (native tyres, no GIL): each run as run_scene."""
    rds = [road_mod.make("B", vehicle.required_road_length(25.0, 0.4), seed=k) for k in range(3)]
    many = scene.run_scenes(sc, rds, speed=25.0, duration=0.4, nthread=2)
    for rd, a in zip(rds, many):
        b = scene.run_scene(sc, rd, speed=25.0, duration=0.4)
        np.testing.assert_array_equal(a.car.qpos, b.car.qpos)
        np.testing.assert_array_equal(a.car.tyre_normal_force, b.car.tyre_normal_force)
        np.testing.assert_array_equal(a.passenger["L5S1_axial"], b.passenger["L5S1_axial"])
    assert not np.array_equal(many[0].car.qpos, many[1].car.qpos)  # the roads differ


def test_the_seated_passenger_fits_under_the_roof(pm):
    """The car's visual shell (car.xml) holds the settled passenger: the top of the head
    (its ellipsoid) at the scene's equilibrium sits at least 5 cm under the cabin roof and
    inside the cabin's length and width, so the videos never show the head through it."""
    sc = scene.build_scene(pm)  # with the visuals
    m, d = sc.model, mujoco.MjData(sc.model)
    mujoco.mj_forward(m, d)
    head = m.geom(scene.PREFIX + "head_geom").id
    cabin = m.geom("body_cabin").id
    top_head = d.geom_xpos[head][2] + m.geom_size[head][2]
    roof = d.geom_xpos[cabin][2] + m.geom_size[cabin][2]
    assert roof - top_head >= 0.05
    rel = d.geom_xpos[head] - d.geom_xpos[cabin]
    assert abs(rel[0]) < m.geom_size[cabin][0] and abs(rel[1]) < m.geom_size[cabin][1]
