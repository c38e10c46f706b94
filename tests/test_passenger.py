"""Physics of the passenger model: equilibrium, statics, energy, unilateral elements, inputs."""

from __future__ import annotations

import copy
import dataclasses
import re

import mujoco
import numpy as np
import pytest

from ridecomfort_mj import passenger
from ridecomfort_mj.passenger.geometry import PassengerGeometry
from ridecomfort_mj.passenger.mjcf import MJCF_DIR, PASSENGER_XML
from ridecomfort_mj.passenger.parameters import DEG, DISCS, MUSCLES, PassengerParameters
from ridecomfort_mj.studies.transmissibility import RoughRide, rough_ride_input


@pytest.fixture(scope="module")
def pm():
    return passenger.load()


def total_mass(p: PassengerParameters) -> float:
    return sum(s.mass for s in p.segments.values())


def test_dof_count_is_25_plus_the_seat_track(pm):
    m = pm.model
    joints = [m.joint(i).name for i in range(m.njnt)]
    assert len(passenger.passenger_dof_joints()) == 25
    assert sorted(joints) == sorted(
        passenger.passenger_dof_joints() + list(passenger.SEAT_TRACK_JOINTS)
    )
    assert m.nv == 28 and m.nq == 28


@pytest.mark.parametrize("name", ["passenger/passenger.xml", "passenger/scene.xml"])
def test_mjcf_files_load_alone_and_step_without_warnings(name):
    m = mujoco.MjModel.from_xml_path(str(MJCF_DIR / name))
    d = mujoco.MjData(m)
    rng = np.random.default_rng(1)
    for _ in range(2000):
        d.ctrl[:3] = rng.normal(0, 2.0, 3)  # random seat-track accelerations [m/s^2, rad/s^2]
        d.ctrl[3:6] = rng.normal(0, 50.0, 3)  # random seat actuator forces [N]
        mujoco.mj_step(m, d)
    assert np.all(np.isfinite(d.qpos))
    assert all(w.number == 0 for w in d.warning), [
        (i, w.number) for i, w in enumerate(d.warning) if w.number
    ]


@pytest.mark.parametrize("beta_deg", [0.0, 10.0, 20.0, 30.0])
def test_equilibrium_residual_and_stability_for_any_backrest_angle(beta_deg):
    p = PassengerParameters().with_backrest_angle(beta_deg * DEG)
    eq = passenger.load(p).equilibrium
    assert eq.residual < passenger.EQUILIBRIUM_TOLERANCE
    assert eq.stiffness_eigenvalues[0] > 0.0, "the seated equilibrium must be stable"
    # vertical balance in closed form: the cushion carries everything above it less the
    # backrest pads' vertical push, along each pad tendon's current direction (anchor ->
    # contact: along e_R to within the contact's slide / BACKREST_ANCHOR_DISTANCE)
    w = (total_mass(p) + p.seat.cushion_mass) * p.gravity
    d = mujoco.MjData(pm_model := passenger.load(p).model)
    d.qpos[:] = eq.qpos
    mujoco.mj_kinematics(pm_model, d)
    backrest_vertical = 0.0
    for b in ("lumbar", "thorax"):
        v = d.site(f"backrest_{b}_contact").xpos - d.site(f"backrest_{b}_anchor").xpos
        backrest_vertical += eq.forces[f"backrest_{b}"] * v[2] / np.linalg.norm(v)
    assert eq.forces["cushion"] == pytest.approx(w - backrest_vertical, rel=1e-9)
    assert eq.q0["cushion"] == pytest.approx(
        eq.forces["cushion"] / p.seat.cushion_stiffness, rel=1e-9
    )


def test_static_deflection_signs_are_physical(pm):
    q0, f = pm.equilibrium.q0, pm.equilibrium.forces
    g = PassengerGeometry(pm.params)
    for d in DISCS:  # every disc carries weight: compressed
        assert q0[f"{d}_axial"] > 0, d
    # shear: the weight above a disc pushes its top body along e_s by (weight . e_s),
    # so q_s = (u_B - u_T).e_s has the opposite sign where that component is large
    for d in ("L5S1", "L4L5", "L3L4"):
        es = g.discs[d].e_s
        assert np.sign(q0[f"{d}_shear"]) == -np.sign(np.dot([0, -1], es)), d
    # seat contacts push, muscles never push
    assert f["cushion"] > 0
    for b in ("lumbar", "thorax"):
        assert f[f"backrest_{b}"] >= 0.0
    for mname in MUSCLES:
        assert f[mname] >= 0.0


def test_equilibrium_is_unique_for_the_method(pm):
    """Newton from perturbed starts returns to the same equilibrium."""
    rng = np.random.default_rng(0)
    joints = passenger.passenger_dof_joints()
    qadr = passenger.qpos_addresses(pm.model, joints)
    for _ in range(3):
        start = pm.equilibrium.qpos.copy()
        start[qadr] += rng.normal(0, 1e-4, len(qadr))
        eq = passenger.solve_equilibrium(pm.model, pm.params, start=start)
        np.testing.assert_allclose(eq.qpos, pm.equilibrium.qpos, atol=1e-9)


def test_least_energy_presets_honour_the_backrest_minimum_preload():
    for name in ("modified_least_energy_20N", "initial_least_energy_1N"):
        pm_ = passenger.load(name)
        for b in ("lumbar", "thorax"):
            assert (
                pm_.equilibrium.forces[f"backrest_{b}"]
                >= pm_.params.seat.backrest_min_preload - 1e-9
            )


def test_the_settle_path_of_section_2_6_converges_for_the_initial_set():
    pm_ = passenger.load("initial_settle")
    eq = pm_.equilibrium
    assert eq.residual < passenger.EQUILIBRIUM_TOLERANCE
    assert eq.stiffness_eigenvalues[0] > 0.0
    # the same path in twice as many steps reaches the same equilibrium
    m0 = passenger.load("initial_settle", equilibrium=False).model
    eq80 = passenger.solve_equilibrium(m0, pm_.params, load_steps=80)
    assert np.abs(eq80.qpos - eq.qpos).max() < 1e-9


@pytest.mark.parametrize("steps", [20, 80])
def test_the_stress_free_loading_path_of_the_modified_set_folds(steps):
    """Documented finding: the modified set has no stable equilibrium on the Section 2.6
    path; the error names the fold (0.993 g). With 80 steps the old solver returned an
    unstable equilibrium (smallest eigenvalue -356) without complaint."""
    m0 = passenger.load("modified_settle", equilibrium=False).model
    with pytest.raises(passenger.EquilibriumError, match=r"folds between 0\.99[0-9]* g"):
        passenger.solve_equilibrium(
            m0, passenger.passenger_preset("modified_settle"), load_steps=steps
        )
    with pytest.raises(passenger.EquilibriumError, match="no stable static equilibrium"):
        passenger.load("modified_settle")


def test_an_unstable_equilibrium_is_refused():
    """The old bug: on the stress-free modified model, 80 load steps jump the fold and
    Newton could converge at 1 g to an equilibrium with a negative tangent eigenvalue
    (-356), which used to be returned. Now it is refused, naming why and the fold —
    whichever branch the solver takes (a MuJoCo release or a machine may move Newton
    from "converges to the unstable point" to "does not converge")."""
    m0 = passenger.load("modified_settle", equilibrium=False).model
    with pytest.raises(passenger.EquilibriumError) as err:
        passenger.solve_equilibrium(
            m0, passenger.passenger_preset("modified_settle"), load_steps=80
        )
    msg = str(err.value)
    assert re.search(
        r"unstable \(smallest tangent-stiffness eigenvalue -[0-9.e+]+ <= 0\)"
        r"|Newton did not converge",
        msg,
    ), msg
    fold = re.search(r"folds between ([0-9.]+) g .* and ([0-9.]+) g", msg)
    assert fold, msg
    lo, hi = map(float, fold.groups())
    # the fold of the modified set is below 1 g (docs/passenger.md: about 0.98 g)
    assert 0.5 < lo < hi <= 1.0


@pytest.mark.parametrize("rule", passenger.STEP_RULES)
def test_one_rule_chooses_the_timestep_whatever_the_route(rule):
    """load, load without equilibrium, the generated MJCF's option and the rule agree, for
    the default "limit" and the "margin" rule one flag away."""
    steps = {("initial_settle", "limit"): 1e-3, ("initial_settle", "margin"): 5e-4}
    for name in ("initial_settle", "modified_least_energy_20N"):
        p = dataclasses.replace(passenger.passenger_preset(name), step_rule=rule)
        a = passenger.load(name, step_rule=rule).model.opt.timestep
        b = passenger.load(p, equilibrium=False).model.opt.timestep
        dt = steps.get((name, rule), 1e-3)  # modified set: 1 ms under both rules
        assert a == b == passenger.passenger_timestep(p) == dt


def test_the_generated_mjcf_carries_the_default_rules_step():
    m = mujoco.MjModel.from_xml_path(str(PASSENGER_XML))
    assert m.opt.timestep == passenger.passenger_timestep(passenger.passenger_preset())


def test_a_model_loaded_without_equilibrium_says_so_where_one_is_needed():
    """Functions that start from the equilibrium refuse a model loaded with
    equilibrium=False by name (it used to be an AttributeError on None)."""
    pm = passenger.load("initial_settle", equilibrium=False)
    with pytest.raises(RuntimeError, match="loaded without equilibrium"):
        passenger.departure_from_reference(pm)
    settled = passenger.load("initial_settle")
    assert settled.solved_equilibrium() is settled.equilibrium


def test_unknown_preset_lists_the_valid_ones():
    from ridecomfort_mj.errors import ParameterError

    with pytest.raises(
        ParameterError,
        match=r"initial_settle.*modified_least_energy_20N|modified_least_energy_20N.*initial_settle",
    ):
        passenger.passenger_preset("soft")


def _energy(m, d, rest):
    """Mechanical energy [J]: kinetic + gravity + joint springs (MuJoCo) + unilateral elements."""
    mujoco.mj_energyPos(m, d)
    mujoco.mj_energyVel(m, d)
    e = d.energy[0] + d.energy[1]
    for a, (k, kind) in rest.items():
        act = m.actuator(a)
        L = d.actuator_length[act.id]
        b0 = act.biasprm[0]
        # push (backrest): compression L0 - L with b0 = k L0; pull (muscle): stretch L - L0;
        # cushion joint: b0 = -k q0 and compression = qpos + q0
        q = (b0 / k - L) if kind == "push" else (L - b0 / k)
        e += 0.5 * k * max(q, 0.0) ** 2
    return e


def test_with_no_input_energy_only_decays(pm):
    m = copy.copy(pm.model)
    m.opt.enableflags |= mujoco.mjtEnableBit.mjENBL_ENERGY
    d = mujoco.MjData(m)
    d.qpos[:] = pm.equilibrium.qpos
    rng = np.random.default_rng(2)
    dofs = passenger.dof_addresses(m, passenger.passenger_dof_joints())
    d.qvel[dofs] = rng.normal(0, 0.05, len(dofs))
    rest = {f"muscle_{n}": (-m.actuator(f"muscle_{n}").biasprm[1], "pull") for n in MUSCLES}
    rest.update(
        {
            f"backrest_{b}_contact": (-m.actuator(f"backrest_{b}_contact").biasprm[1], "push")
            for b in ("lumbar", "thorax")
        }
    )
    rest["cushion_contact"] = (-m.actuator("cushion_contact").biasprm[1], "pull")
    # the static seat-track feed-forward does work only if the track moves: hold it
    track = passenger.dof_addresses(m, passenger.SEAT_TRACK_JOINTS)
    mujoco.mj_forward(m, d)
    energies = []
    for _ in range(1500):
        d.qvel[track] = 0.0
        d.qpos[passenger.qpos_addresses(m, passenger.SEAT_TRACK_JOINTS)] = 0.0
        mujoco.mj_forward(m, d)
        energies.append(_energy(m, d, rest))
        mujoco.mj_step(m, d)
    e = np.array(energies)
    assert e[-1] < 0.2 * (e[0] - e.min()) + e.min()  # it decays substantially
    inc = np.diff(e)
    assert inc.max() < 1e-6 * (e[0] - e[-1]) + 1e-9, f"energy grew by {inc.max():.3e} J in one step"


@pytest.fixture(scope="module")
def rough_run(pm):
    return passenger.drive(
        pm,
        rough_ride_input(
            RoughRide(duration=3.0, acc_rms_heave=3.0, acc_rms_cruise=1.5, pitch_acc_rms=2.0)
        ),
    )


def test_seat_contacts_never_pull_and_muscles_never_push(rough_run, pm):
    s = rough_run.signals
    for name in ["force_cushion", "force_backrest_lumbar", "force_backrest_thorax"] + [
        f"force_{m}" for m in MUSCLES
    ]:
        assert s[name].min() >= 0.0, name
    # the law is F = max(0, k q + b q') (docs/passenger.md): check it on the cushion
    m = pm.model
    k, b = -m.actuator("cushion_contact").biasprm[1:3]
    v = np.gradient(s["cushion"], rough_run.t)
    expected = np.maximum(0.0, k * s["cushion"] + b * v)
    np.testing.assert_allclose(s["force_cushion"][2:-2], expected[2:-2], atol=0.02 * expected.max())
    # excitation strong enough to unload some element at some time: the law was exercised
    assert (
        any(s[f"force_{mm}"].max() > 0 for mm in MUSCLES) or s["force_backrest_lumbar"].min() == 0.0
    )


def test_rigid_translation_at_constant_velocity_does_not_deform_the_passenger(pm):
    t = np.linspace(0, 1.0, 1001)
    inp = passenger.SeatTrackInput(t, 0.3 * np.ones_like(t), 5.0 * np.ones_like(t), 0 * t)
    run = passenger.drive(pm, inp)
    for d in DISCS:
        assert np.abs(run.signals[f"{d}_axial"] - pm.q0[f"{d}_axial"]).max() < 1e-7
    assert run.signals["U_s"][-1] == pytest.approx(5.0, rel=1e-6)
    for site in ("seat_track", "L5", "head"):  # kinematic accelerations: zero, gravity excluded
        assert np.abs(run.signals[f"acc_{site}_z"]).max() < 1e-6
        assert np.abs(run.signals[f"acc_{site}_x"]).max() < 1e-6


def test_slow_vertical_acceleration_scales_the_static_deflections(pm):
    """A steady seat-track acceleration a acts like gravity g + a: q -> q0 (g + a)/g."""
    a, T = 0.5, 4.0
    t = np.linspace(0, T, 4001)
    ramp = np.clip(t / 1.5, 0, 1)
    acc = a * (0.5 - 0.5 * np.cos(np.pi * ramp))
    W = np.concatenate([[0.0], np.cumsum(0.5 * (acc[1:] + acc[:-1]) * np.diff(t))])
    run = passenger.drive(pm, passenger.SeatTrackInput(t, W, 0 * t, 0 * t))
    g = pm.params.gravity
    # oracle: the static equilibrium at gravity g + a (the settled pose is far from the
    # Table 12 one, so q is not linear in g)
    m = copy.copy(pm.model)
    m.opt.gravity[:] = pm.model.opt.gravity * (g + a) / g
    q_ga = passenger.solve_equilibrium(m, pm.params, start=pm.equilibrium.qpos).q0
    for d in ("PelvisSeat", "L5S1", "L3L4", "TL1"):
        q = run.signals[f"{d}_axial"][-200:].mean()
        assert q == pytest.approx(q_ga[f"{d}_axial"], rel=0.02), d
    assert run.signals["cushion"][-200:].mean() == pytest.approx(q_ga["cushion"], rel=1e-3)


def test_drive_records_every_named_signal(rough_run):
    s = rough_run.signals
    for d in DISCS:
        for k in ("axial", "shear", "rotary"):
            assert s[f"{d}_{k}"].shape == rough_run.t.shape
    for site in ("seat_track", "cushion", "L5", "L3", "head"):
        assert np.all(np.isfinite(s[f"acc_{site}_z"]))
    assert np.std(s["acc_seat_track_z"]) == pytest.approx(3.0, rel=0.15)


def test_bad_inputs_are_rejected_with_clear_messages(pm, tmp_path):
    t = np.linspace(0, 1, 11)
    with pytest.raises(ValueError, match=r"W_s contains NaN or inf at index 3 \(t = 0\.3 s\)"):
        w = np.zeros(11)
        w[3] = np.nan
        passenger.SeatTrackInput(t, w, 0 * t, 0 * t)
    with pytest.raises(ValueError, match="U_s has shape \\(5,\\), but t has shape \\(11,\\)"):
        passenger.SeatTrackInput(t, 0 * t, np.zeros(5), 0 * t)
    with pytest.raises(ValueError, match="strictly increasing"):
        passenger.SeatTrackInput(t[::-1], 0 * t, 0 * t, 0 * t)
    f = tmp_path / "in.csv"
    f.write_text("t,W_s,omega_p\n0,0,0\n1,0,0\n")
    with pytest.raises(ValueError, match="missing column\\(s\\) U_s"):
        passenger.read_seat_track_csv(f)
    f.write_text("t,W_s,U_s,omega_p\n0,0,0,0\n0.1,abc,0,0\n")
    with pytest.raises(ValueError, match="line 3: column 'W_s' is not a number"):
        passenger.read_seat_track_csv(f)
    f.write_text("")
    with pytest.raises(ValueError, match="the file is empty"):
        passenger.read_seat_track_csv(f)
    with pytest.raises(ValueError, match="seat_forces must have shape"):
        passenger.drive(
            pm, passenger.SeatTrackInput(t, 0 * t, 0 * t, 0 * t), seat_forces=np.zeros((3, 3))
        )


def test_csv_input_round_trip(pm, tmp_path):
    f = tmp_path / "in.csv"
    t = np.linspace(0, 0.5, 51)
    w = 0.01 * np.sin(2 * np.pi * 3 * t)
    np.savetxt(
        f,
        np.column_stack([t, w, 0 * t, 0 * t]),
        delimiter=",",
        header="t,W_s,U_s,omega_p",
        comments="",
    )
    inp = passenger.read_seat_track_csv(f)
    np.testing.assert_allclose(inp.W_s, w)
    run = passenger.drive(pm, inp)
    # the heavy base follows the command up to (passenger momentum)/(base mass) ~ 1e-3 relative
    np.testing.assert_allclose(
        run.signals["W_s"], np.interp(run.t, t, w), atol=2e-3 * np.abs(w).max()
    )


def test_the_preset_round_trips_through_a_saved_run(tmp_path):
    from ridecomfort_mj.io.runfile import load_run

    for name in ("modified_least_energy_20N", passenger.DEFAULT_PRESET):
        pm_ = passenger.load(name)
        run = passenger.drive(pm_, passenger.SeatTrackInput.zeros(0.05, pm_.model.opt.timestep))
        d = passenger.save_passenger_run(tmp_path / name, pm_, run)
        saved = load_run(d)
        assert saved.meta["passenger_preset"] == name
        assert saved.meta["passenger_q0"] == pytest.approx(pm_.q0)
        back = passenger.passenger_parameters(saved)
        assert back == pm_.params and passenger.preset_name(back) == name


def test_runs_saved_before_presets_reload_as_the_legacy_configuration(tmp_path):
    import dataclasses
    import types

    old = {
        f: v
        for f, v in dataclasses.asdict(
            passenger.passenger_preset("modified_least_energy_20N")
        ).items()
        if f not in ("equilibrium", "backrest_fit")
    }
    run = types.SimpleNamespace(meta={"passenger_parameters": old})  # all it reads
    assert passenger.passenger_parameters(run) == passenger.passenger_preset(
        "modified_least_energy_20N"
    )


def test_the_open_lumbar_pad_stays_open_and_its_actuator_pushes_nothing():
    """The Table 9 seat (``initial_settle``, settled, the default before issue 19, whose
    default moves the lumbar support onto the back): the lumbar pad stands 26 mm off the
    back; on the rough ride (3 m/s^2 r.m.s. heave, 1.5 m/s^2 cruise, 2 rad/s^2 pitch) it
    never closes, so an actuator that can only push through its pad does nothing: F_cL's
    gain is 0, and a commanded F_cL leaves the run unchanged."""
    pm = passenger.load(passenger.OPEN_PAD_PRESET)
    rough_run = passenger.drive(
        pm,
        rough_ride_input(
            RoughRide(duration=3.0, acc_rms_heave=3.0, acc_rms_cruise=1.5, pitch_acc_rms=2.0)
        ),
    )
    assert pm.q0["backrest_lumbar"] < -0.02
    assert rough_run.signals["backrest_lumbar"].max() < -0.01
    m = pm.model
    assert m.actuator("F_cL").gainprm[0] == 0.0 and m.actuator("F_cT").gainprm[0] == 1.0
    inp = passenger.SeatTrackInput.zeros(0.2, m.opt.timestep)
    n = round((inp.t[-1] - inp.t[0]) / m.opt.timestep)
    push = np.zeros((n, 3))
    push[:, 1] = 100.0
    a = passenger.drive(pm, inp)
    b = passenger.drive(pm, inp, seat_forces=push)
    np.testing.assert_array_equal(a.qpos, b.qpos)
    assert np.all(b.signals["force_F_cL"] == 0.0)
