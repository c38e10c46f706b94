"""Saved runs, magnified rendering, mp4 writing and ``ridecomfort render``.

Tests that need off-screen GL or ffmpeg are skipped with the reason (never passed
silently) when :func:`ridecomfort_mj.render.gl_available` / ``ffmpeg_path`` fail.
"""

from __future__ import annotations

import dataclasses
import json
import math

import mujoco
import numpy as np
import pytest

from ridecomfort_mj import cli, passenger, render, scene
from ridecomfort_mj import io as rio
from ridecomfort_mj.errors import ParameterError
from ridecomfort_mj.studies.transmissibility import RoughRide, rough_ride_input

DURATION = 1.0  # s of simulated passenger ride (short: tests run in seconds)


# ---------------------------------------------------------------------------------------
# fixtures
# ---------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def pm():
    return passenger.load()


@pytest.fixture(scope="module")
def driven(pm):
    return passenger.drive(pm, rough_ride_input(RoughRide(duration=DURATION, seed=3)))


@pytest.fixture(scope="module")
def passenger_dir(tmp_path_factory, pm, driven):
    d = tmp_path_factory.mktemp("runs") / "passive"
    passenger.save_passenger_run(d, pm, driven, label="passive")
    return d


@pytest.fixture(scope="module")
def gl():
    ok, reason = render.gl_available()
    if not ok:
        pytest.skip(f"no off-screen OpenGL: {reason}")
    return reason


@pytest.fixture(scope="module")
def ffmpeg():
    try:
        return render.ffmpeg_path()
    except render.RenderUnavailable as exc:
        pytest.skip(str(exc))


def _car_run(duration=0.5, speed=20.0):
    """A short car run with qpos recorded (vehicle.CarRun does not expose qpos)."""
    from ridecomfort_mj import road as road_mod
    from ridecomfort_mj import vehicle
    from ridecomfort_mj.vehicle.tyre import TyreForces

    p = vehicle.VehicleParameters()
    length = vehicle.required_road_length(speed, duration, p)
    rd = road_mod.make("C", length, seed=1)
    m = vehicle.load_model(p, scene=False)
    d = mujoco.MjData(m)
    x0 = max(0.0, float(rd.x[0]) + p.b + 1.0)
    vehicle.set_initial_state(m, d, p, speed=speed, x=x0)
    n = round(duration / m.opt.timestep)
    t, q = np.empty(n), np.empty((n, m.nq))
    with TyreForces(m, p.tyres(), rd.height):
        for i in range(n):
            t[i], q[i] = d.time, d.qpos
            mujoco.mj_step(m, d)
    meta = {
        "vehicle_parameters": p,
        "seat_track_positions": vehicle.SeatTrackPositions(),
        "road": {"spec": "C", "length": length, "seed": 1},
        "label": "car",
    }
    return t, q, meta


@pytest.fixture(scope="module")
def car_dir(tmp_path_factory):
    t, q, meta = _car_run()
    d = tmp_path_factory.mktemp("runs") / "car"
    rio.save_run(d, kind="car", t=t, qpos=q, signals={"x": q[:, 0]}, meta=meta)
    return d


def _cli(argv, capsys):
    code = cli.main(argv)
    out = capsys.readouterr()
    return code, out.out, out.err


# ---------------------------------------------------------------------------------------
# runs.py: round trip and corrupt / partial files (no GL needed)
# ---------------------------------------------------------------------------------------


def test_run_round_trip(passenger_dir, pm, driven):
    r = rio.load_run(passenger_dir)
    assert r.kind == "passenger"
    np.testing.assert_array_equal(r.t, driven.t)
    # realigned: row k is the state after step k-1, row 0 the equilibrium start
    np.testing.assert_array_equal(r.qpos[0], pm.equilibrium.qpos)
    np.testing.assert_array_equal(r.qpos[1:], driven.qpos[:-1])
    np.testing.assert_array_equal(r.reference_qpos, pm.equilibrium.qpos)
    assert set(r.signals) == set(driven.signals)
    for k, v in driven.signals.items():
        np.testing.assert_array_equal(r.signals[k], v)
    assert passenger.passenger_parameters(r) == pm.params
    assert r.meta["label"] == "passive" and r.meta["timestep"] == driven.timestep
    assert r.versions["mujoco"] == mujoco.__version__
    info = json.loads((passenger_dir / "run.json").read_text())
    assert info["n"] == driven.t.size and info["nq"] == pm.model.nq
    assert math.isclose(r.duration, driven.t[-1] - driven.t[0])


def test_non_default_parameters_rebuild(tmp_path, pm):
    params = pm.params.with_backrest_angle(math.radians(12.0))
    params = dataclasses.replace(params, stiffness_set="initial")
    q = np.tile(pm.model.qpos0, (3, 1))
    rio.save_run(
        tmp_path, kind="passenger", t=[0.0, 0.1, 0.2], qpos=q, meta={"passenger_parameters": params}
    )
    r = rio.load_run(tmp_path)
    assert passenger.passenger_parameters(r) == params
    m = scene.model_for_run(r, solve_equilibrium=False)
    # the rebuilt model holds the saved backrest angle: its plate is tilted by beta
    # about y (quat = (cos b/2, 0, sin b/2, 0))
    quat = m.geom("backrest").quat
    assert math.isclose(2 * math.atan2(quat[2], quat[0]), math.radians(12.0), abs_tol=1e-9)


def test_car_run_model(car_dir):
    r = rio.load_run(car_dir)
    m = scene.model_for_run(r)
    assert m.nq == r.qpos.shape[1]
    assert m.geom("road_geom").type == mujoco.mjtGeom.mjGEOM_HFIELD  # the visible road


def test_save_run_validates(tmp_path):
    q = np.zeros((3, 2))
    with pytest.raises(ValueError, match="unknown run kind"):
        rio.save_run(tmp_path, kind="bike", t=[0, 1, 2], qpos=q)
    with pytest.raises(ValueError, match="shape \\(n, nq\\)"):
        rio.save_run(tmp_path, kind="car", t=[0, 1], qpos=q)
    with pytest.raises(ValueError, match="strictly increasing"):
        rio.save_run(tmp_path, kind="car", t=[0, 2, 1], qpos=q)
    with pytest.raises(ValueError, match="not finite at t = 1 s"):
        rio.save_run(tmp_path, kind="car", t=[0, 1, 2], qpos=[[0, 0], [np.nan, 0], [0, 0]])
    with pytest.raises(ValueError, match="signal 'a' must have first dimension"):
        rio.save_run(tmp_path, kind="car", t=[0, 1, 2], qpos=q, signals={"a": [1, 2]})
    with pytest.raises(ValueError, match="reference_qpos must have shape"):
        rio.save_run(tmp_path, kind="car", t=[0, 1, 2], qpos=q, reference_qpos=[0, 0, 0])
    assert not (tmp_path / "run.json").exists()


@pytest.fixture
def small_run(tmp_path):
    d = tmp_path / "r"
    rio.save_run(
        d, kind="car", t=np.arange(5) * 0.1, qpos=np.zeros((5, 3)), signals={"s": np.arange(5.0)}
    )
    return d


def test_missing_files(small_run, tmp_path):
    with pytest.raises(FileNotFoundError, match="run directory not found"):
        rio.load_run(tmp_path / "nowhere")
    (small_run / "run.npz").unlink()
    with pytest.raises(FileNotFoundError, match=r"run\.npz is missing"):
        rio.load_run(small_run)
    (small_run / "run.json").unlink()
    with pytest.raises(FileNotFoundError, match=r"has no run\.json"):
        rio.load_run(small_run)


def test_truncated_npz(small_run):
    p = small_run / "run.npz"
    p.write_bytes(p.read_bytes()[:-40])
    with pytest.raises(rio.RunFormatError, match="truncated, corrupt or from another run"):
        rio.load_run(small_run)


def test_npz_from_another_run(small_run, tmp_path):
    other = tmp_path / "other"
    rio.save_run(other, kind="car", t=np.arange(5) * 0.2, qpos=np.ones((5, 3)))
    (small_run / "run.npz").write_bytes((other / "run.npz").read_bytes())
    with pytest.raises(rio.RunFormatError, match=r"does not match run\.json"):
        rio.load_run(small_run)


def test_corrupt_json(small_run):
    p = small_run / "run.json"
    p.write_text(p.read_text()[:50])
    with pytest.raises(rio.RunFormatError, match="not valid JSON"):
        rio.load_run(small_run)
    p.write_text(json.dumps({"format": "something else"}))
    with pytest.raises(rio.RunFormatError, match="not a ridecomfort_mj run file"):
        rio.load_run(small_run)


def test_inconsistent_json(small_run):
    p = small_run / "run.json"
    info = json.loads(p.read_text())
    p.write_text(json.dumps(dict(info, nq=7)))
    with pytest.raises(rio.RunFormatError, match=r"differ from run\.json"):
        rio.load_run(small_run)
    p.write_text(json.dumps(dict(info, format_version=99)))
    with pytest.raises(rio.RunFormatError, match="version 99 is not supported"):
        rio.load_run(small_run)


def test_simulate_output_is_named(tmp_path):
    (tmp_path / "summary.json").write_text("{}")
    (tmp_path / "signals.npz").write_bytes(b"")
    with pytest.raises(FileNotFoundError, match=r"ridecomfort simulate.*does not record qpos"):
        rio.load_run(tmp_path)


def test_unknown_parameter_field(tmp_path):
    rio.save_run(
        tmp_path,
        kind="passenger",
        t=[0.0, 0.1],
        qpos=np.zeros((2, 28)),
        meta={"passenger_parameters": {"stiffness_set": "modified", "colour": 3}},
    )
    with pytest.raises(ValueError, match="no field\\(s\\) colour"):
        passenger.passenger_parameters(rio.load_run(tmp_path))


# ---------------------------------------------------------------------------------------
# magnification and frame timing (no GL needed)
# ---------------------------------------------------------------------------------------


def test_magnify_qpos_exact(pm, driven):
    m, ref = pm.model, pm.equilibrium.qpos
    joints = passenger.passenger_dof_joints()
    q = driven.qpos[::100]
    q50 = render.magnify_qpos(m, q, ref, 50.0, joints)
    adr = np.array([m.joint(j).qposadr[0] for j in joints])
    other = np.setdiff1d(np.arange(m.nq), adr)
    assert adr.size == 25 and other.size == 3  # the 3 seat-track joints are not magnified
    np.testing.assert_allclose(
        q50[:, adr] - ref[adr], 50.0 * (q[:, adr] - ref[adr]), rtol=1e-12, atol=1e-15
    )
    np.testing.assert_array_equal(q50[:, other], q[:, other])
    # k = 1: q to round-off (ref + (q - ref) need not be q bit for bit for a settled ref):
    # each of the two roundings errs by at most eps/2 of |ref| + |q| (a relative bound on q
    # alone fails where |q| << |ref|, as on the default since issue 19: 7e-15 of a 1.3e-6 q)
    q1 = render.magnify_qpos(m, q, ref, 1.0, joints)
    assert np.all(np.abs(q1 - q) <= np.finfo(float).eps * (np.abs(ref) + np.abs(q)))


def _site_positions(m, q, names):
    d = mujoco.MjData(m)
    d.qpos[:] = q
    mujoco.mj_kinematics(m, d)
    return np.array([d.site(n).xpos for n in names])


def test_magnification_scales_the_pose(pm, driven):
    """Site displacements from the equilibrium scale with k.

    Exact in the linear regime: the pose at q_ref + (q - q_ref)/50 magnified 50x is the
    recorded pose, and its site displacements are 50x those of the small pose to within
    the kinematics' second-order terms (measured < 0.8 % at the head for this run: hinge
    deflections of ~10 mrad; tolerance 2 %). (Magnifying the recorded pose itself turns
    rotary deflections into ~0.1-0.5 rad, no longer small: there the displacement
    magnitudes were measured at 41-60x for k = 50, so the video's factor is exact on the
    joint coordinates and approximate, +-20 %, on the drawn displacements.)
    """
    m, ref = pm.model, pm.equilibrium.qpos
    joints = passenger.passenger_dof_joints()
    names = ["acc_head", "acc_L3", "acc_L5", "disc_Neck_center", "disc_TL1_center"]
    x_ref = _site_positions(m, ref, names)
    track = [m.joint(j).qposadr[0] for j in passenger.SEAT_TRACK_JOINTS]
    for signal in ("Neck_rotary", "L5S1_shear"):
        i = int(np.argmax(np.abs(driven.signals[signal])))
        q = driven.qpos[i].copy()
        q[track] = ref[track]  # the seat track's own motion is not magnified: keep it still
        small = ref + (q - ref) / 50.0
        np.testing.assert_allclose(render.magnify_qpos(m, small, ref, 50.0, joints), q, atol=1e-15)
        d_small = _site_positions(m, small, names) - x_ref
        d_rec = _site_positions(m, q, names) - x_ref
        assert np.all(np.linalg.norm(d_small, axis=1) > 1e-6)  # the sites really moved
        err = np.linalg.norm(d_rec - 50.0 * d_small, axis=1) / np.linalg.norm(d_rec, axis=1)
        assert err.max() < 0.02, (signal, err)


def _slider(amplitude):
    """A body on one slide joint (x) and the trajectory q = amplitude sin(2 pi t)."""
    m = mujoco.MjModel.from_xml_string(
        '<mujoco><worldbody><body name="b"><joint name="s" type="slide" axis="1 0 0"/>'
        '<geom size="0.1"/></body></worldbody></mujoco>'
    )
    t = np.linspace(0, 1, 101)
    return m, t, amplitude * np.sin(2 * np.pi * t)[:, None]


@pytest.mark.parametrize(
    "amplitude, k",
    [
        (3e-3, 20.0),  # 0.10 m / 3 mm = 33 -> 20
        (1e-2, 10.0),  # exactly 10: the bound is inclusive
        (1e-6, 50.0),  # capped at AUTO_MAGNIFY_MAX
        (0.2, 1.0),  # already larger than the target: never below 1
        (0.0, 1.0),  # no motion
    ],
)
def test_auto_magnification_closed_form(amplitude, k):
    m, _t, q = _slider(amplitude)
    assert render.AUTO_MAGNIFY_DISPLACEMENT == 0.10 and render.AUTO_MAGNIFY_MAX == 50
    assert render.auto_magnification(m, q, np.zeros(1), ["s"]) == k


def test_nice_floor():
    assert [render.nice_floor(x) for x in (0.3, 1, 1.99, 2, 4.9, 5, 33, 100, 999)] == [
        1,
        1,
        1,
        2,
        2,
        5,
        20,
        100,
        500,
    ]


def test_auto_magnification_passenger(pm, driven):
    """The automatic factor keeps the magnified bodies within the 0.10 m target."""
    joints = passenger.passenger_dof_joints()
    ref = pm.equilibrium.qpos
    k = render.auto_magnification(pm.model, driven.qpos, ref, joints)
    track = [pm.model.joint(j).qposadr[0] for j in passenger.SEAT_TRACK_JOINTS]
    q = driven.qpos.copy()
    q[:, track] = ref[track]
    x_ref = mujoco.MjData(pm.model)
    x_ref.qpos[:] = ref
    mujoco.mj_kinematics(pm.model, x_ref)
    d = mujoco.MjData(pm.model)
    worst = 0.0
    for row in render.magnify_qpos(pm.model, q[::10], ref, k, joints):
        d.qpos[:] = row
        mujoco.mj_kinematics(pm.model, d)
        worst = max(worst, np.linalg.norm(d.xpos - x_ref.xpos, axis=1).max())
    # linear estimate k d <= 0.10 m; the magnified kinematics add < 10 % (second order)
    assert 1 <= k <= 50 and worst < 1.1 * render.AUTO_MAGNIFY_DISPLACEMENT, (k, worst)
    assert worst > 0.2 * render.AUTO_MAGNIFY_DISPLACEMENT  # ... and the motion is visible


def test_magnify_refuses_free_joint(car_dir):
    r = rio.load_run(car_dir)
    m = scene.model_for_run(r)
    with pytest.raises(ValueError, match="not a hinge or slide"):
        render.magnify_qpos(m, r.qpos[0], r.qpos[0], 2.0, ["chassis_free"])
    with pytest.raises(ValueError, match="no joint 'nope'"):
        render.magnify_qpos(m, r.qpos[0], r.qpos[0], 2.0, ["nope"])


def test_frame_indices():
    t = np.arange(0, 2.0, 1e-3)  # 0 .. 1.999 s
    idx = render.frame_indices(t, 30)
    assert idx.size == round(1.999 * 30) == 60
    np.testing.assert_allclose(t[idx], np.arange(60) / 30, atol=0.5e-3 + 1e-12)
    assert render.frame_indices(t[:1], 30).tolist() == [0]
    with pytest.raises(ValueError, match="fps must be a number in"):
        render.frame_indices(t, 0)


def test_no_gl_gives_the_packages(monkeypatch, capsys, passenger_dir, tmp_path):
    monkeypatch.setattr(
        render.backend, "probe_backend", lambda b: f"lib{b.upper()}.so: cannot open"
    )
    monkeypatch.delenv("MUJOCO_GL", raising=False)
    render.gl_backend.cache_clear()
    try:
        with pytest.raises(
            render.RenderUnavailable,
            match=r"libegl1 libegl-mesa0 libgl1 libgl1-mesa-dri.*libosmesa6",
        ):
            render.gl_backend()
        ok, reason = render.gl_available()
        assert not ok and "egl: libEGL.so: cannot open" in reason
        code, _, err = _cli(
            ["render", str(passenger_dir), "--out", str(tmp_path / "x.mp4")], capsys
        )
        assert code == 3 and "no off-screen OpenGL" in err and len(err.strip().splitlines()) == 1
    finally:
        render.gl_backend.cache_clear()


def test_no_ffmpeg(monkeypatch, tmp_path):
    import mediapy

    monkeypatch.setattr(mediapy._config, "ffmpeg_name_or_path", "no-such-ffmpeg-here")
    with pytest.raises(render.RenderUnavailable, match="apt-get install ffmpeg"):
        render.write_mp4(np.zeros((2, 8, 8, 3), np.uint8), tmp_path / "a.mp4", 10)
    assert not list(tmp_path.iterdir())


# ---------------------------------------------------------------------------------------
# rendering (skipped without GL / ffmpeg)
# ---------------------------------------------------------------------------------------


def test_frames_count_size_and_visible_passenger(gl, pm, driven):
    fps, w, h = 24, 160, 120
    frames = render.render_frames(
        pm.model,
        driven.qpos,
        driven.t + driven.timestep,
        camera=render.PASSENGER_SIDE,
        width=w,
        height=h,
        fps=fps,
        magnify=50,
        magnify_dofs=passenger.passenger_dof_joints(),
        reference_qpos=pm.equilibrium.qpos,
        label="passive",
        **render.PASSENGER_LOOK,
    )
    duration = driven.t[-1] - driven.t[0]
    assert frames.shape == (round(duration * fps), h, w, 3) and frames.dtype == np.uint8
    # the passenger and seat (groups 0-2) cover a tall region of the side view: compare
    # with the backdrop alone (all groups hidden), away from the text rows
    with render.OffscreenRenderer(
        pm.model, w, h, hide_groups=range(6), **render.PASSENGER_LOOK
    ) as r:
        empty = r.render(pm.equilibrium.qpos, render.PASSENGER_SIDE)
    with render.OffscreenRenderer(pm.model, w, h, **render.PASSENGER_LOOK) as r:
        full = r.render(pm.equilibrium.qpos, render.PASSENGER_SIDE)
    rows, cols = np.nonzero(np.abs(full.astype(int) - empty).sum(2) > 30)
    assert rows.size > 0.05 * w * h
    assert rows.max() - rows.min() > 0.6 * h  # seat pan to head: most of the height
    assert rows.min() > 0 and rows.max() < h - 1  # ... but not clipped
    assert 0 < cols.min() and cols.max() < w - 1


def test_a_closed_renderer_refuses_to_render(gl, pm):
    """render() after close() is a one-line error, not an AttributeError from the freed
    GL context (the unguarded Optional mypy found)."""
    r = render.OffscreenRenderer(pm.model, 32, 24)
    r.close()
    with pytest.raises(RuntimeError, match="closed OffscreenRenderer"):
        r.render(pm.model.qpos0, render.PASSENGER_SIDE)


def test_rendered_pose_is_magnified(gl, pm, driven):
    """The renderer draws q_ref + k (q - q_ref): a 1/50-scaled motion rendered at k = 50
    puts every site where the recorded pose has it, 50x as far from the equilibrium as
    unmagnified (linear regime, see test_magnification_scales_the_pose)."""
    joints = passenger.passenger_dof_joints()
    m, ref = pm.model, pm.equilibrium.qpos
    i = int(np.argmax(np.abs(driven.signals["L5S1_shear"])))
    q = driven.qpos[i].copy()
    track = [m.joint(j).qposadr[0] for j in passenger.SEAT_TRACK_JOINTS]
    q[track] = ref[track]  # isolate the passenger's own (magnified) motion
    small = ref + (q - ref) / 50.0
    x_rec = _site_positions(m, q, ["acc_head"])[0]
    with render.OffscreenRenderer(m, 64, 48) as r:
        img1 = r.render(small, render.PASSENGER_SIDE)
        head1 = r.data.site("acc_head").xpos.copy()
        img50 = r.render(render.magnify_qpos(m, small, ref, 50.0, joints), render.PASSENGER_SIDE)
        head50 = r.data.site("acc_head").xpos.copy()
        r.render(ref, render.PASSENGER_SIDE)
        head0 = r.data.site("acc_head").xpos.copy()
    np.testing.assert_allclose(head50, x_rec, atol=1e-12)
    np.testing.assert_allclose(
        head50 - head0, 50.0 * (head1 - head0), atol=0.02 * np.linalg.norm(head50 - head0)
    )
    assert np.abs(img50.astype(int) - img1).sum() > 0  # and the picture changed


def test_write_mp4_round_trip(ffmpeg, tmp_path):
    import mediapy

    rng = np.random.default_rng(0)
    frames = [np.full((48, 64, 3), 40 * k, np.uint8) for k in range(6)]
    frames[3] = rng.integers(0, 255, (48, 64, 3), dtype=np.uint8)
    path = render.write_mp4(iter(frames), tmp_path / "sub" / "v.mp4", fps=12)
    video = mediapy.read_video(path)
    assert video.shape == (6, 48, 64, 3) and video.metadata.fps == 12
    assert abs(float(video[5].mean()) - 200) < 3  # flat grey frames survive the codec
    assert [p.name for p in path.parent.iterdir()] == ["v.mp4"]  # no temporary file left
    with pytest.raises(ValueError, match="frame size changed"):
        render.write_mp4([frames[0], frames[0][:24]], path, fps=12)
    assert mediapy.read_video(path).shape[0] == 6  # the old file is untouched
    assert [p.name for p in path.parent.iterdir()] == ["v.mp4"]
    # the report's stills are streamed out of the file: evenly spaced frames, their times
    from ridecomfort_mj import report

    stills = report.video_frames(path, 3)
    assert [ts for _, ts in stills] == [0.0, 2 / 12, 5 / 12]  # frames 0, round(2.5) = 2, 5
    assert abs(float(stills[2][0].mean()) - 200) < 3
    np.testing.assert_array_equal(stills[1][0], video[2])


def test_cli_passenger_end_to_end(gl, ffmpeg, passenger_dir, tmp_path, capsys):
    import mediapy

    out = tmp_path / "p.mp4"
    code, so, err = _cli(
        [
            "render",
            str(passenger_dir),
            "--fps",
            "20",
            "--width",
            "160",
            "--height",
            "120",
            "--out",
            str(out),
        ],
        capsys,
    )
    assert code == 0, err
    assert "wrote" in so and "motion x" in so
    video = mediapy.read_video(out)
    duration = rio.load_run(passenger_dir).duration
    assert abs(video.shape[0] - round(duration * 20)) <= 1
    assert video.shape[1:] == (120, 160, 3)


def test_cli_side_by_side(gl, ffmpeg, passenger_dir, pm, tmp_path, capsys):
    import mediapy

    inp = rough_ride_input(RoughRide(duration=0.5, seed=4))
    run = passenger.drive(pm, inp)
    passenger.save_passenger_run(tmp_path / "active", pm, run, label="active")
    out = tmp_path / "pa.mp4"
    code, _, err = _cli(
        [
            "render",
            str(passenger_dir),
            str(tmp_path / "active"),
            "--fps",
            "10",
            "--width",
            "96",
            "--height",
            "80",
            "--magnify",
            "20",
            "--out",
            str(out),
        ],
        capsys,
    )
    assert code == 0, err
    video = mediapy.read_video(out)
    # the longer run sets the length; the shorter panel holds its last frame
    assert abs(video.shape[0] - round(rio.load_run(passenger_dir).duration * 10)) <= 1
    assert video.shape[1:] == (80, 2 * 96 + 4, 3)


def test_cli_car_end_to_end(gl, ffmpeg, car_dir, tmp_path, capsys):
    import mediapy

    out = tmp_path / "car.mp4"
    code, _, err = _cli(
        [
            "render",
            str(car_dir),
            "--view",
            "car",
            "--fps",
            "20",
            "--width",
            "128",
            "--height",
            "72",
            "--out",
            str(out),
        ],
        capsys,
    )
    assert code == 0, err
    video = mediapy.read_video(out)
    assert abs(video.shape[0] - round(rio.load_run(car_dir).duration * 20)) <= 1
    # the road profile strip under the car (a third of the height, at least 60 px)
    assert render.strip_height(72) == 60
    assert video.shape[1:] == (72 + 60, 128, 3)


def test_car_camera_follows_chassis(gl, car_dir):
    r = rio.load_run(car_dir)
    m = scene.model_for_run(r)
    with render.OffscreenRenderer(m, 32, 24) as rr:
        for q in (r.qpos[0], r.qpos[-1]):
            rr.render(q, render.CAR_FOLLOW)
            chassis = rr.data.body("chassis").xpos
            np.testing.assert_allclose(rr.camera.lookat[:2], chassis[:2], atol=1e-12)
            assert rr.camera.lookat[2] == render.CAR_FOLLOW.lookat[2]  # z not followed
    assert r.qpos[-1, 0] - r.qpos[0, 0] > 5.0  # the car really travelled (20 m/s x 0.5 s)


def test_camera_turns_with_heading(gl, car_dir):
    r = rio.load_run(car_dir)
    m = scene.model_for_run(r)
    q = r.qpos[0].copy()
    free = m.joint("chassis_free").qposadr[0]
    yaw = math.radians(90.0)
    q[free + 3 : free + 7] = [math.cos(yaw / 2), 0, 0, math.sin(yaw / 2)]  # heading +y
    cam = render.CameraSpec(
        lookat=(1.0, 0.0, 0.5),
        distance=5,
        azimuth=30,
        elevation=-10,
        follow_body="chassis",
        follow_axes="xy",
        follow_heading=True,
    )
    with render.OffscreenRenderer(m, 32, 24) as rr:
        rr.render(q, cam)
        chassis = rr.data.body("chassis").xpos.copy()
        # the 1 m offset along the car's x now points along world +y; azimuth turned 90 deg
        np.testing.assert_allclose(rr.camera.lookat, [chassis[0], chassis[1] + 1.0, 0.5], atol=1e-9)
        assert math.isclose(rr.camera.azimuth, 120.0, abs_tol=1e-9)


@pytest.mark.parametrize(
    "extra, message",
    [
        (["--width", "0"], "--width must be a positive number of pixels"),
        (["--height", "-4"], "--height must be a positive number of pixels"),
        (["--width", "161"], "--width must be even"),
        (["--fps", "0"], "--fps must be a finite number > 0"),
        (["--magnify", "-1"], "--magnify must be a positive number or 'auto'"),
        (["--magnify", "lots"], "--magnify must be a positive number or 'auto', got 'lots'"),
        (["--view", "car"], "is a 'passenger' run; the 'car' view needs a car or scene run"),
        (["--out", "x.gif"], "--out must name an .mp4 file"),
        (["--labels", "a,b"], "--labels has 2 entries for 1 run directories"),
    ],
)
def test_cli_bad_arguments(passenger_dir, capsys, extra, message):
    code, _, err = _cli(["render", str(passenger_dir), *extra], capsys)
    assert code == 2
    assert message in err and len(err.strip().splitlines()) == 1


def test_cli_magnify_on_car_view(car_dir, capsys):
    code, _, err = _cli(["render", str(car_dir), "--magnify", "5"], capsys)
    assert code == 2 and "magnification applies to the passenger view only" in err


def test_cli_not_a_run(tmp_path, capsys):
    code, _, err = _cli(["render", str(tmp_path)], capsys)
    assert code == 2 and "has no run.json" in err


def test_cli_model_camera(gl, ffmpeg, passenger_dir, tmp_path, capsys):
    import mediapy

    out = tmp_path / "cam.mp4"
    code, _, err = _cli(
        [
            "render",
            str(passenger_dir),
            "--camera",
            "side",
            "--fps",
            "5",
            "--width",
            "64",
            "--height",
            "48",
            "--out",
            str(out),
        ],
        capsys,
    )
    assert code == 0, err
    assert mediapy.read_video(out).shape[1:] == (48, 64, 3)
    code, _, err = _cli(
        [
            "render",
            str(passenger_dir),
            "--camera",
            "nope",
            "--fps",
            "5",
            "--width",
            "64",
            "--height",
            "48",
            "--out",
            str(out),
        ],
        capsys,
    )
    assert code == 2 and "no camera 'nope' in the model; cameras: side" in err
    assert [p.name for p in tmp_path.iterdir()] == ["cam.mp4"]  # no temporary file left


# ---------------------------------------------------------------------------------------
# `simulate` output renders (issue 23): the run holds the configuration and qpos
# ---------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "mode, view, nq_passenger",
    [("scene", "passenger", 25), ("one-way", "passenger", 25), ("car", "car", 0)],
)
def test_simulate_output_renders(gl, ffmpeg, tmp_path, capsys, mode, view, nq_passenger):
    import mediapy

    out = tmp_path / "R"
    assert cli.main(["simulate", "--mode", mode, "--duration", "1", "--no-plots",
                     "--out", str(out)]) == 0  # fmt: skip
    saved = rio.load_run(out)
    assert saved.kind == ("car" if mode == "car" else "scene")
    model = scene.model_for_run(saved, solve_equilibrium=False)
    # the saved qpos is the model's: a passenger run carries the 25 passenger joints
    assert saved.qpos.shape[1] == model.nq
    n_pass = sum(model.joint(j).name.startswith(scene.PREFIX) for j in range(model.njnt))
    assert n_pass == nq_passenger
    summary = json.loads((out / "summary.json").read_text())
    assert saved.t.size == summary["n_samples"]
    np.testing.assert_allclose(saved.t, np.load(out / "signals.npz")["t"])
    video = tmp_path / "v.mp4"
    assert cli.main(["render", str(out), "--out", str(video), "--width", "160",
                     "--height", "120", "--fps", "10"]) == 0  # fmt: skip
    h = 120 + (render.strip_height(120) if view == "car" else 0)  # car: the road strip
    assert f"10 frames, 160x{h} px" in capsys.readouterr().out
    v = mediapy.read_video(str(video))
    assert v.shape == (10, h, 160, 3)
    assert render.default_view([saved.kind]) == view
    # the picture moves (the car drives, the passenger is shaken): frames differ
    assert np.abs(v[-1].astype(int) - v[0].astype(int)).max() > 10


def test_one_way_scene_qpos_takes_each_joint_from_its_run(pm):
    from ridecomfort_mj import road as road_mod
    from ridecomfort_mj import vehicle

    rd = road_mod.make("C", vehicle.required_road_length(20.0, 0.3), seed=1)
    car = vehicle.run(rd, speed=20.0, duration=0.3)
    driven = scene.run_one_way(pm, car, "rr")
    sc = scene.build_scene(pm, visual=False)
    q = scene.one_way_scene_qpos(sc, car, pm, driven)
    k = round(car.dt / driven.timestep)
    n = q.shape[0]
    assert n >= car.t.size - 1
    car_q = car.qpos[:n]
    a = sc.model.joint("chassis_free").qposadr[0]
    b = vehicle.load_model(scene=False).joint("chassis_free").qposadr[0]
    np.testing.assert_array_equal(q[:, a : a + 7], car_q[:, b : b + 7])
    for j in ("disc_L3L4_rotary", "disc_Neck_axial"):
        js, jp = sc.model.joint(scene.PREFIX + j), pm.model.joint(j)
        col = q[:, js.qposadr[0]]
        assert col[0] == pm.equilibrium.qpos[jp.qposadr[0]]  # starts at the equilibrium
        np.testing.assert_array_equal(col[1:], driven.qpos[k - 1 : k * (n - 1) : k, jp.qposadr[0]])


# ---------------------------------------------------------------------------------------
# issue 23: ghost overlay, strips, road heights, wheel sub-frames, difference gain
# ---------------------------------------------------------------------------------------


def test_ghost_hides_where_it_coincides_and_shows_where_it_does_not(gl, pm, driven):
    """A ghost at the solid pose is drawn 3 % smaller, inside the solid body: the picture
    is the plain one. Displaced (the motion x20), it shows as blue where it lies outside."""
    joints = passenger.passenger_dof_joints()
    geoms = render.ghost_geoms(pm.model, joints[1:])  # not the hip cushion
    names = {pm.model.geom(g).name for g in geoms}
    assert "thorax_geom" in names and "head_geom" in names and "seat_pan" not in names
    q0 = pm.equilibrium.qpos
    far = render.magnify_qpos(pm.model, driven.qpos[-1], q0, 20.0, joints)
    with render.OffscreenRenderer(pm.model, 160, 120, **render.PASSENGER_LOOK) as r:
        plain = r.render(q0, render.PASSENGER_SIDE)
        same = r.render(q0, render.PASSENGER_SIDE, ghost_qpos=q0, ghost_geoms=geoms)
        moved = r.render(q0, render.PASSENGER_SIDE, ghost_qpos=far, ghost_geoms=geoms)
    assert render.panel_difference(plain, same) < 1e-3
    assert render.panel_difference(plain, moved) > 0.005

    def bluish(img):
        img = img.astype(int)
        return np.count_nonzero(img[..., 2] - img[..., 0] > 60)

    assert bluish(moved) > bluish(plain) + 50


def test_strip_cursor_stands_at_the_data_position():
    t = np.linspace(0.0, 10.0, 101)
    panel = render.StripPanel("ARC", "s", "t [s]", t, {"a": t, "b": 2 * t})
    strip = render.Strip([panel], height=80)
    bg = strip.draw(400)
    assert bg.shape == (80, 400, 3)
    c0, c10 = strip.column(0, 0.0), strip.column(0, 10.0)
    assert c0 is not None and c10 is not None and 0 < c0 < c10 < 400
    assert strip.column(0, 10.5) is None
    for tc in (2.5, 5.0, 7.5):
        img = strip.frame(tc, 400)
        red = np.all(img == np.array(render.CURSOR_RGB, np.uint8), axis=2)
        cols = np.flatnonzero(red.any(axis=0))
        assert cols.size == 2 * render.CURSOR_HALF_WIDTH + 1
        # linear in the data: the axes' ends at 0 and 10 s
        assert abs(cols.mean() - (c0 + tc / 10.0 * (c10 - c0))) <= 1.0
    # a distance panel: the cursor follows cursor_x(t), one line per offset
    road = render.StripPanel(
        "road", "mm", "x", np.linspace(0, 100, 11), {"z": np.zeros(11)},
        cursor_t=np.array([0.0, 10.0]), cursor_x=np.array([20.0, 80.0]),
        cursor_offsets=(-10.0, 0.0, 10.0),
    )  # fmt: skip
    assert road.cursor_at(5.0) == 50.0
    img = render.Strip([road], height=80).frame(5.0, 400)
    red = np.all(img == np.array(render.CURSOR_RGB, np.uint8), axis=2).any(axis=0)
    assert np.count_nonzero(np.diff(red.astype(int)) == 1) == 3


def test_magnify_road_scales_heights_about_zero_and_leaves_the_model(car_dir):
    saved = rio.load_run(car_dir)
    m = scene.model_for_run(saved)
    k = 5.0
    big = render.magnify_road(m, k)
    assert big.hfield("road").size[2] == k * m.hfield("road").size[2]
    assert big.geom("road_geom").pos[2] == k * m.geom("road_geom").pos[2]
    # a point of the field at z = pos + data * span goes to k z: base level and span scale
    assert m.hfield("road").size[2] != big.hfield("road").size[2]  # the original unchanged
    bare = mujoco.MjModel.from_xml_string("<mujoco><worldbody/></mujoco>")
    assert render.magnify_road(bare, k).nq == 0  # no road: an unchanged copy


def test_wheel_subframes_by_revolutions_per_frame(car_dir):
    saved = rio.load_run(car_dir)
    m = scene.model_for_run(saved)
    rev = render.wheel_revolutions_per_frame(m, saved.qpos, saved.t, 30.0)
    # 20 m/s on 0.313 m wheels (a little less: the loaded radius is smaller) ~ 10 rev/s
    assert 20.0 / (2 * math.pi * 0.313) / 30 <= rev <= 20.0 / (2 * math.pi * 0.29) / 30
    assert render.auto_subframes(m, saved.qpos, saved.t, 30.0) == 1  # 0.34 < 0.45
    # 20 fps: 0.51 rev a frame, past the limit: sub-frames 0.1 rev apart
    assert render.auto_subframes(m, saved.qpos, saved.t, 20.0) == math.ceil(1.5 * rev / 0.1)
    assert render.auto_subframes(m, saved.qpos, saved.t, 1.0) == 8  # capped
    idx = render.subframe_indices(saved.t, 10.0, 4)
    assert idx.shape == (len(render.frame_indices(saved.t, 10.0)), 4)
    dt = saved.t[1] - saved.t[0]
    # sub-frames of frame 2 at 0.2 s + (-0.0375, -0.0125, 0.0125, 0.0375) s
    want = np.round((0.2 + np.array([-0.0375, -0.0125, 0.0125, 0.0375])) / dt).astype(int)
    assert np.all(np.abs(idx[2] - want) <= 1)
    np.testing.assert_array_equal(
        render.subframe_indices(saved.t, 10.0, 1)[:, 0], render.frame_indices(saved.t, 10.0)
    )


def test_auto_difference_gain(pm, driven):
    joints = passenger.passenger_dof_joints()
    q = np.asarray(driven.qpos)
    assert render.auto_difference_gain(pm.model, q, q, joints, 10.0) == 1.0  # no difference
    a = pm.model.joint("disc_L3L4_rotary").qposadr[0]
    other = q.copy()
    other[:, a] += 1e-3  # rad
    g = render.auto_difference_gain(pm.model, q, other, joints, 10.0)
    g_half = render.auto_difference_gain(pm.model, q, q + (other - q) * 0.5, joints, 10.0)
    assert 1.0 <= g <= render.AUTO_DIFFERENCE_MAX and g_half >= g
    tiny = q.copy()
    tiny[:, a] += 1e-9
    assert render.auto_difference_gain(pm.model, q, tiny, joints, 10.0) == 20.0  # capped


def test_cli_overlay_and_difference_gain(gl, ffmpeg, passenger_dir, pm, tmp_path, capsys):
    import mediapy

    run = passenger.drive(pm, rough_ride_input(RoughRide(duration=0.5, seed=4)))
    passenger.save_passenger_run(tmp_path / "active", pm, run, label="active")
    out = tmp_path / "pa.mp4"
    argv = ["render", str(passenger_dir), str(tmp_path / "active"), "--fps", "10",
            "--width", "96", "--height", "80", "--magnify", "10", "--overlay",
            "--difference-gain", "2", "--out", str(out)]  # fmt: skip
    code, _, err = _cli(argv, capsys)
    assert code == 0, err
    video = mediapy.read_video(out)
    assert video.shape[1:] == (80, 3 * 96 + 2 * render.SIDE_BY_SIDE_GAP, 3)
    code, _, err = _cli([*argv[:-4], "--difference-gain", "lots", "--out", str(out)], capsys)
    assert code == 2 and "--difference-gain must be a positive number or 'auto'" in err
    code, _, err = _cli(["render", str(passenger_dir), "--overlay"], capsys)
    assert code == 2 and "the overlay needs the passenger view and two runs" in err


def test_render_progress_counts_every_frame_and_changes_no_pixel(
    gl, ffmpeg, passenger_dir, tmp_path
):
    """render_runs(progress=...): (0, n) first, then one call per frame, the last (n, n);
    the video is the same with and without it."""
    import mediapy

    kw = dict(view="passenger", fps=10, width=48, height=48, magnify=10.0)
    plain = render.render_runs([passenger_dir], tmp_path / "plain.mp4", **kw)
    calls = []
    told = render.render_runs(
        [passenger_dir], tmp_path / "told.mp4", progress=lambda *c: calls.append(c), **kw
    )
    n = told.n_frames
    assert n == plain.n_frames and len(calls) == n + 1
    assert calls[0] == (0, n, "frames") and calls[-1] == (n, n, "frames")
    assert [c[0] for c in calls] == list(range(n + 1)) and {c[1] for c in calls} == {n}
    assert np.array_equal(
        mediapy.read_video(tmp_path / "plain.mp4"), mediapy.read_video(tmp_path / "told.mp4")
    )


def test_render_refuses_a_progress_that_is_no_callable(passenger_dir, tmp_path):
    with pytest.raises(ParameterError, match="progress must be None or a callable"):
        render.render_runs([passenger_dir], tmp_path / "x.mp4", progress=True)
