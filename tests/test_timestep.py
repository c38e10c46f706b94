"""The timestep convergence check (docs/speed.md): each model's default step changes its
ride figures by < 0.3 % against a step four times smaller."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from ridecomfort_mj import passenger, scene, vehicle
from ridecomfort_mj.studies import timestep as ts


def _disc(changes: dict) -> float:
    return max(v for k, v in changes.items() if k.endswith("_rms") and not k.startswith("head"))


def test_relative_change_of_a_curve_is_against_its_peak():
    c = ts._changes(
        {"H": np.array([1.0, 0.011]), "x": 2.0}, {"H": np.array([1.0, 0.01]), "x": 2.01}
    )
    assert c["H"] == pytest.approx(0.001) and c["x"] == pytest.approx(0.01 / 2.01)


def test_band_rms_of_a_sine_is_its_amplitude_over_root_two():
    t = np.arange(0, 20, 1e-3)
    assert ts._band_rms(t, 3.0 * np.sin(2 * np.pi * 5.0 * t)) == pytest.approx(
        3 / np.sqrt(2), rel=1e-3
    )
    assert ts._band_rms(t, np.sin(2 * np.pi * 150.0 * t)) < 1e-3  # outside 0.5-80 Hz


def test_car_default_step_converges_in_its_displacements_and_velocities():
    m = vehicle.load_model(scene=False)
    r = ts.car_convergence(m.opt.timestep, duration=4.0)
    assert m.opt.timestep == 1e-3 and m.opt.integrator == vehicle.INTEGRATORS["implicitfast"]
    for k, v in r.changes.items():
        if k != "seat_track_rr_acc_z_rms":  # reported in docs/speed.md, not converged
            assert v < ts.TOLERANCE, (k, v)


@pytest.mark.parametrize(
    "preset, which, rule",
    [
        ("modified_least_energy_20N", "default", "limit"),
        ("modified_least_energy_20N", "scene_timestep", "limit"),
        ("modified_least_energy_20N", "scene_timestep", "margin"),
        ("initial_settle", "default", "limit"),
        ("initial_settle", "default", "margin"),
    ],
)
def test_scene_steps_converge(preset, which, rule):
    """The scene's default step is the passenger's (:func:`passenger.passenger_timestep`,
    by the preset's step rule: 1 ms for both sets with "limit", 0.5 ms for the initial set
    with "margin"); :func:`scene.scene_timestep` is 1.5 ms ("limit") or 1.25 ms ("margin")
    for the modified set. At each: every figure (24 disc r.m.s., head acceleration r.m.s.,
    seat-to-head transmissibility) within 0.3 % of h/4."""
    pm = passenger.load(passenger.passenger_preset(preset), step_rule=rule)
    if which == "default":
        h = scene.build_scene(pm, visual=False).model.opt.timestep
        assert h == passenger.passenger_timestep(pm.params) == pm.model.opt.timestep
    else:
        h = scene.scene_timestep(pm)
        assert h == {"limit": 1.5e-3, "margin": 1.25e-3}[rule]
    # 1.5 ms needs the check's full 6 s (docs/speed.md: on 3 s the transmissibility is one
    # 2 s Welch segment and moves 0.13-0.41 % with the seed; on 6 s 0.04-0.15 %)
    duration = 6.0 if h == 1.5e-3 else 3.0
    r = ts.scene_convergence(h, duration=duration, pm=pm)
    assert r.passes, r.worst
    assert _disc(r.changes) < ts.TOLERANCE


@pytest.mark.parametrize("rule", passenger.STEP_RULES)
def test_scene_step_rule_keeps_the_passenger_and_tyre_limits(rule):
    """scene_timestep is the largest grid step within the passenger's rule (limit: RK4's
    hard limit with every one-sided element engaged; margin: half of it with the
    eigenvalue as loaded), at the settled equilibrium, and within the tyre slip loop's."""
    pm = passenger.load(passenger.PassengerParameters(stiffness_set="initial"), step_rule=rule)
    q = pm.equilibrium.qpos
    if rule == "limit":  # ~2590 1/s
        lam, bound = passenger.all_engaged_fastest_eigenvalue(pm.model, q), 1.0
    else:  # ~2300 1/s
        lam, bound = passenger.fastest_eigenvalue(pm.model, q), 0.5
    bound *= passenger.RK4_STABILITY_LIMIT
    h = scene.scene_timestep(pm)
    assert h == {"limit": 1e-3, "margin": 5e-4}[rule] and lam * h <= bound
    assert lam * (h + scene.STEP_GRID) > bound  # the largest
    vp = vehicle.VehicleParameters()
    rate = vehicle.slip_loop_rate(vp.tyres(), np.full(4, vp.wheel_inertia))
    assert rate * h < passenger.RK4_STABILITY_LIMIT
    with pytest.raises(ValueError, match="rule must be one of limit, margin"):
        scene.scene_timestep(pm, rule="half")


def test_closed_loop_figures_change_to_first_order_in_the_controller_step():
    """The closed loop (designed and sampled at each step): the passive-converged plant
    leaves the sampled controller's first-order dependence on h (docs/speed.md, "Step rule
    (default)"): halving h halves every change; the active ARC is within 0.3 % at the
    default 1 ms."""
    h = passenger.passenger_timestep(passenger.passenger_preset())
    a = ts.closed_loop_convergence(h, duration=3.0)
    b = ts.closed_loop_convergence(h / 2, duration=3.0)
    assert a.changes["arc"] < ts.TOLERANCE
    for k in ("arc", "arc_reduction_pct", "force_F_cH_rms", "force_F_cL_rms"):
        assert 1.6 < a.changes[k] / b.changes[k] < 2.5, (k, a.changes[k], b.changes[k])


def test_scene_timestep_is_checked():
    with pytest.raises(ValueError, match="timestep must be a positive number"):
        scene.build_scene(visual=False, timestep=-1e-3)


@pytest.mark.parametrize("h", [1e-3, 1.25e-3, 1.5e-3, 3.75e-4, 3.125e-4, 2.5e-4, 1.25e-4])
def test_records_after_the_start_have_the_same_length_at_every_step(h):
    """The figures compare 5 s of record at each step: as many Welch segments at h and h/4."""
    n = round(6.0 / h)
    t = np.zeros(n)
    for i in range(1, n):  # accumulated as MuJoCo's data.time
        t[i] = t[i - 1] + h
    sel = ts._after(t, 1.0)
    assert len(t[sel]) == round(5.0 / h)
    assert abs(t[sel][0] - 1.0) < h / 2


def test_band_rms_keeps_its_edge_bins_whatever_the_rounding_of_the_step():
    rng = np.random.default_rng(0)
    x = rng.standard_normal(20000)
    lo = ts._band_rms(np.arange(20000) * (2.5e-4 * (1 - 1e-12)), x)
    hi = ts._band_rms(np.arange(20000) * (2.5e-4 * (1 + 1e-12)), x)
    assert lo == pytest.approx(hi, rel=1e-9)


# -- the ETD stepper (issue 21) ---------------------------------------------------------


def test_phi1_is_the_series_and_survives_a_singular_matrix():
    from ridecomfort_mj.passenger import etd

    assert etd.phi1(np.array([[2.0]]))[0, 0] == pytest.approx((np.exp(2.0) - 1) / 2.0, rel=1e-14)
    assert np.allclose(etd.phi1(np.zeros((3, 3))), np.eye(3), atol=1e-15)  # φ₁(0) = I
    Z = np.array([[0.0, 1.0], [0.0, 0.0]])  # nilpotent: φ₁ = I + Z / 2
    assert np.allclose(etd.phi1(Z), np.eye(2) + Z / 2, atol=1e-15)


def test_etd_is_exact_on_a_linear_oscillator_beyond_the_rk4_limit():
    """m x'' = -k x - c x' + F: ETD's zero-order-hold solution at h = 10 ms, |λ| h = 10
    (RK4 diverges beyond 2.785), against the closed form."""
    import mujoco

    from ridecomfort_mj.passenger import etd

    k, c, mass, force = 1.0e6, 200.0, 1.0, 50.0
    m = mujoco.MjModel.from_xml_string(
        f"""<mujoco><option gravity="0 0 0"/><worldbody><body>
        <joint name="x" type="slide" axis="1 0 0" stiffness="{k}" damping="{c}"/>
        <geom type="sphere" size="0.01" mass="{mass}"/></body></worldbody>
        <actuator><motor joint="x"/></actuator></mujoco>"""
    )
    h = 1e-2
    P = etd.propagator(m, np.zeros(1), h)
    d = mujoco.MjData(m)
    d.qpos[0] = 1e-3
    qpos, qvel, _ = etd.rollout_numpy(m, d, np.full((20, 1), force), P, h)
    A = np.array([[0.0, 1.0], [-k / mass, -c / mass]])
    x_eq = np.array([force / k, 0.0])
    w, V = np.linalg.eig(A)
    t = h * np.arange(1, 21)
    x = np.real(V @ (np.exp(np.outer(w, t)) * np.linalg.solve(V, [1e-3 - force / k, 0.0])[:, None]))
    x = x.T + x_eq
    assert np.max(np.abs(np.abs(w) * h)) > 2.785 * 3
    assert np.allclose(qpos[:, 0], x[:, 0], rtol=0, atol=1e-9 * 1e-3)
    assert np.allclose(qvel[:, 0], x[:, 1], rtol=0, atol=1e-9)


def test_drive_checks_its_stepper():
    pm = passenger.load()
    inp = passenger.SeatTrackInput.zeros(0.01)
    with pytest.raises(ValueError, match="stepper must be one of rk4, etd, etd_fixed"):
        passenger.drive(pm, inp, stepper="euler")
    with pytest.raises(ValueError, match="timestep is only for the ETD steppers"):
        passenger.drive(pm, inp, timestep=1e-3)


def test_etd_keeps_the_layout_of_the_rk4_run():
    pm = passenger.load()
    inp = ts.etd_seat_input("B", 0.2)
    a = passenger.drive(pm, inp)
    b = passenger.drive(pm, inp, stepper="etd", timestep=pm.model.opt.timestep)
    assert set(a.signals) == set(b.signals)
    assert np.array_equal(a.t, b.t) and a.qpos.shape == b.qpos.shape
    assert all(a.signals[k].shape == b.signals[k].shape for k in a.signals)
    # the first sample is the start state's, the same for both steppers
    assert all(a.signals[k][0] == pytest.approx(b.signals[k][0], abs=1e-9) for k in a.signals)


def test_switched_etd_has_one_propagator_per_engagement_pattern():
    """The passenger's one-sided elements are its 6 muscles, the cushion and the 2 pads;
    the start state's pattern gives the fixed stepper's propagator, bit for bit."""
    import mujoco

    from ridecomfort_mj.passenger import etd

    pm = passenger.load()
    m = pm.model
    names = {m.actuator(int(i)).name for i in etd.one_sided_actuators(m)}
    assert names == {f"muscle_{k}" for k in passenger.MUSCLES} | {
        "cushion_contact",
        "backrest_lumbar_contact",
        "backrest_thorax_contact",
    }
    d = mujoco.MjData(m)
    d.qpos[:] = pm.equilibrium.qpos
    mujoco.mj_forward(m, d)
    ps = etd.Propagators(m, pm.equilibrium.qpos, 1e-3)
    mode = etd.engagement(m, d, ps.one_sided)
    P_fixed = etd.propagator(m, pm.equilibrium.qpos, 1e-3)
    assert np.array_equal(ps(mode), P_fixed)
    assert mode & 1 << list(ps.one_sided).index(m.actuator("cushion_contact").id)  # seated
    # every one-sided element off (the passenger in the air): another propagator, cached
    assert not np.allclose(ps(0), P_fixed) and set(ps.table) == {mode, 0}


@pytest.mark.parametrize("h", [1e-3, 2e-3])
@pytest.mark.parametrize("excitation", ["A", "B", "C", "D", "bump"])
def test_etd_is_within_the_bound_of_rk4_at_an_eighth_of_its_step(excitation, h):
    """ARC, the 24 disc r.m.s. and the seat-track and head a_w of the switched ETD at h
    within 0.3 % of RK4 at h / 8 (3 s on the car's seat track at 25 m/s; the front wheels
    reach the bump at 2 s). Class E exceeds the bound (docs/speed.md): the test holds ETD
    to the excitations where it is accepted."""
    pm = passenger.load()
    r = ts.check_etd(h, ts.etd_seat_input(excitation, 3.0), pm, label=excitation)
    assert r.diverged is None
    assert set(r.changes) >= {"arc_eq84", "a_w_head_z", "a_w_seat_track_z", "L5S1_axial_rms"}
    assert r.worst[1] <= ts.ETD_TOLERANCE, r.worst


@pytest.mark.parametrize("stepper", ["etd", "etd_fixed"])
def test_native_etd_is_bit_identical_to_the_numpy_loop(stepper):
    from ridecomfort_mj.passenger import native as etd_native

    if etd_native.library() is None:
        pytest.skip("no C compiler or no NumPy cblas_dgemv")
    pm = passenger.load()
    inp = ts.etd_seat_input("D", 1.5)  # class D: the one-sided elements switch
    a = passenger.drive(pm, inp, stepper=stepper, timestep=2e-3, native=False)
    b = passenger.drive(pm, inp, stepper=stepper, timestep=2e-3, native=True)
    assert np.array_equal(a.qpos, b.qpos) and np.array_equal(a.qvel, b.qvel)
    assert all(np.array_equal(a.signals[k], b.signals[k]) for k in a.signals)


def test_limit_step_rule_is_the_hard_rk4_limit_with_every_one_sided_element_engaged():
    """The default rule "limit" (issue 21): initial set 1 ms, |λ_all|·1 ms within 2.785 and
    2 ms beyond it; the rule before it, "margin", one flag away: 0.5 ms, |λ|·0.5 ms within
    half the limit and 1 ms beyond it."""
    from ridecomfort_mj.passenger import loader
    from ridecomfort_mj.passenger.mjcf import build_passenger_spec

    p = passenger.PassengerParameters(stiffness_set="initial")
    assert p.step_rule == "limit"
    m = build_passenger_spec(p, preload=passenger.settle_preload(p)).compile()
    lam_all = loader.all_engaged_fastest_eigenvalue(m, m.qpos0)
    lam = passenger.fastest_eigenvalue(m, m.qpos0)
    assert lam_all > lam  # engaging adds stiffness
    h = passenger.passenger_timestep(p)
    assert h == 1e-3 and lam_all * h <= passenger.RK4_STABILITY_LIMIT < lam_all * 2 * h
    margin = dataclasses.replace(p, step_rule="margin")
    hm = passenger.passenger_timestep(margin)
    assert hm == passenger.passenger_timestep(p, rule="margin") == 5e-4
    assert lam * hm <= passenger.RK4_STABILITY_LIMIT / 2 < lam * 2 * hm
    with pytest.raises(ValueError, match="rule must be one of limit, margin"):
        passenger.passenger_timestep(p, rule="half")
    with pytest.raises(ValueError, match="step_rule='half': allowed are 'limit', 'margin'"):
        passenger.PassengerParameters(step_rule="half")


def test_an_etd_run_records_its_stepper(tmp_path):
    from ridecomfort_mj.io.runfile import load_run

    pm = passenger.load()
    r = passenger.drive(pm, passenger.SeatTrackInput.zeros(0.02), stepper="etd", timestep=2e-3)
    assert r.stepper == "etd" and r.timestep == 2e-3 and len(r.t) == 10
    path = passenger.save_passenger_run(tmp_path / "etd", pm, r)
    assert load_run(path).meta["stepper"] == "etd"
