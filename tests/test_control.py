"""Control design and closed loop (Chapter 5): closed-form LQR cost and Kalman gains,
closed-loop eigenvalues, active vs passive ARC on the nonlinear model, actuator power
against a hand case, actuator dynamics, bad configurations, the CLI."""

from __future__ import annotations

import dataclasses
import json
import math
import re
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg as sla

from ridecomfort_mj import cli
from ridecomfort_mj import control as ctl
from ridecomfort_mj import passenger as psg
from ridecomfort_mj.studies import control as S
from ridecomfort_mj.studies.control_results import ControlResult
from ridecomfort_mj.studies.transmissibility import RoughRide, rough_ride_input


@pytest.fixture(scope="module")
def pm():
    return psg.load()


@pytest.fixture(scope="module")
def lqg_d(pm):
    return ctl.design(pm, "discrete")


@pytest.fixture(scope="module")
def lqg_c(pm):
    return ctl.design(pm, "continuous")


@pytest.fixture(scope="module")
def short_ride():
    return rough_ride_input(RoughRide(duration=2.0, seed=3))


# -- closed-form LQR / Kalman ------------------------------------------------------------

A2 = np.array([[0.0, 1.0], [-4.0, -0.4]])  # lightly damped oscillator, 2 rad/s
B2 = np.array([[0.0], [1.0]])
Q2 = np.diag([3.0, 0.5])
R2 = np.array([[0.2]])


def test_continuous_lqr_simulated_cost_equals_riccati():
    d = ctl.lqr(A2, B2, Q2, R2)
    x0 = np.array([0.7, -0.3])
    Acl = A2 - B2 @ d.K
    # J = ∫ xᵀ(Q + KᵀRK)x dt = x0ᵀ W x0 with W from the Lyapunov equation, and by
    # simulation (fine RK-exact steps, trapezoid sum) — both equal x0ᵀ P x0
    h, T = 1e-3, 40.0
    E = sla.expm(Acl * h)
    x = x0.copy()
    J = 0.0
    Mq = Q2 + d.K.T @ R2 @ d.K
    f_prev = x @ Mq @ x
    for _ in range(int(T / h)):
        x = E @ x
        f = x @ Mq @ x
        J += 0.5 * h * (f + f_prev)
        f_prev = f
    assert J == pytest.approx(x0 @ d.P @ x0, rel=1e-6)
    assert np.all(d.poles.real < 0)


def test_discrete_lqr_cost_equals_riccati():
    h = 0.01
    Ad, Bd = ctl.rk4_discretization(A2, B2, h)
    d = ctl.lqr(Ad, Bd, Q2 * h, R2 * h, dt=h)
    x = np.array([0.7, -0.3])
    x0 = x.copy()
    J = 0.0
    for _ in range(20000):
        u = -d.K @ x
        J += x @ (Q2 * h) @ x + u @ (R2 * h) @ u
        x = Ad @ x + Bd @ u
    assert J == pytest.approx(x0 @ d.P @ x0, rel=1e-10)
    assert np.abs(d.poles).max() < 1
    # same problem, continuous: P and K agree to O(h)
    c = ctl.lqr(A2, B2, Q2, R2)
    assert np.abs(d.K - c.K).max() / np.abs(c.K).max() < 0.05


def test_kalman_gain_of_scalar_systems():
    # continuous ẋ = a x + w, y = x + v: 2aP - P²/r + q = 0 -> P = r (a + sqrt(a² + q/r)), L = P/r
    a, q, r = -0.5, 2.0, 0.1
    k = ctl.kalman([[a]], [[1.0]], [[1.0]], [[q]], [[r]])
    P = r * (a + math.sqrt(a * a + q / r))
    assert k.P[0, 0] == pytest.approx(P, rel=1e-9)
    assert k.L[0, 0] == pytest.approx(P / r, rel=1e-9)
    # discrete prediction form x+ = a x + w: P = a²P - a²P²/(P+r) + q, L = aP/(P+r)
    a = 0.9
    kd = ctl.kalman([[a]], [[1.0]], [[1.0]], [[q]], [[r]], dt=0.01)
    # P² + P(r - a² r - q) - q r = 0
    bq = r - a * a * r - q
    P = (-bq + math.sqrt(bq * bq + 4 * q * r)) / 2
    assert kd.P[0, 0] == pytest.approx(P, rel=1e-9)
    assert kd.L[0, 0] == pytest.approx(a * P / (P + r), rel=1e-9)


# -- passenger designs ---------------------------------------------------------------------


def test_table18_weights(lqg_d, pm):
    sub = lqg_d.subsystem
    Q = ctl.arc_state_weight(sub)
    names = sub.sys.state_labels
    i = names.index("q:disc_L4L5_shear")
    assert Q[i, i] == pytest.approx(8.30 / pm.q0["L4L5_shear"] ** 2)
    assert np.count_nonzero(np.diag(Q)) == 6 and np.count_nonzero(Q) == 6
    assert lqg_d.R == 1e-4


def test_discrete_closed_loop_eigenvalues_inside_unit_circle(lqg_d):
    sub = lqg_d.subsystem
    A, B, C = sub.A, sub.B_control, sub.C_measure
    K, L = lqg_d.lqr.K, lqg_d.kalman.L
    assert np.abs(np.linalg.eigvals(A - B @ K)).max() < 1
    assert np.abs(np.linalg.eigvals(A - L @ C)).max() < 1
    # the whole LQG loop (plant + prediction observer), separation principle
    n = A.shape[0]
    big = np.block([[A, -B @ K], [L @ C, A - L @ C - B @ K]])
    ev = np.linalg.eigvals(big)
    assert np.abs(ev).max() < 1
    sep = np.concatenate([np.linalg.eigvals(A - B @ K), np.linalg.eigvals(A - L @ C)])
    assert np.sort(np.abs(ev)) == pytest.approx(np.sort(np.abs(sep)), abs=1e-6)
    assert big.shape == (2 * n, 2 * n)


def test_continuous_closed_loop_eigenvalues_left_half_plane(lqg_c):
    sub = lqg_c.subsystem
    assert lqg_c.dt == 0
    assert np.linalg.eigvals(sub.A - sub.B_control @ lqg_c.lqr.K).real.max() < 0
    assert np.linalg.eigvals(sub.A - lqg_c.kalman.L @ sub.C_measure).real.max() < 0


def test_continuous_and_discrete_gains_agree(pm, lqg_c, lqg_d):
    """Same cost, O(h) apart (rectangle-rule cost, sampling): 11 % of the largest gain at
    the default 1 ms, half of it at h / 2 (measured 11.3 / 5.8 / 2.9 % at 1 / 0.5 /
    0.25 ms)."""
    h = pm.model.opt.timestep
    Kc = lqg_c.lqr.K

    def err(K):
        return np.abs(Kc - K).max() / np.abs(Kc).max()

    e1 = err(lqg_d.lqr.K)
    e2 = err(ctl.design(psg.load(timestep=h / 2), "discrete").lqr.K)
    assert e1 < 0.15 and 1.7 < e1 / e2 < 2.3, (e1, e2)


def test_active_arc_lower_than_passive_on_nonlinear_model(pm, lqg_d, lqg_c, short_ride):
    plant = ctl.one_way_plant(pm, short_ride)
    passive = ctl.run_closed_loop(plant, None)
    active = ctl.run_closed_loop(plant, lqg_d)
    assert active.arc() < 0.95 * passive.arc()
    cont = ctl.run_closed_loop(plant, lqg_c)  # continuous design via ZOH observer
    assert cont.arc() < 0.95 * passive.arc()
    assert np.all(passive.force == 0)
    # speed is measured by `ridecomfort bench`, never asserted in a test (shared machines)


def test_observer_converges_from_wrong_estimate(lqg_d):
    x0 = np.zeros(50)
    x0[:25] = 1e-4
    r = ctl.observer_convergence(lqg_d, x0, duration=8.0)
    assert 0 < r["convergence_s"] < 8.0
    assert np.abs(r["error"][-1]).max() < 0.02 * np.abs(r["error"]).max()


# -- power against a hand case -------------------------------------------------------------


def _const_force(F):
    """A compensator whose command is the constant F (x̂ stays at e_0, u = -K e_0 = F)."""
    K = np.zeros((3, 50))
    K[:, 0] = -np.asarray(F, float)
    z = np.zeros((50, 3))
    return ctl.Compensator(K, np.eye(50), z, z, np.zeros(3), 1e-3)  # h unused by the runner


def test_actuator_power_is_force_times_relative_velocity():
    # a 10 µs step: the rigid initial motion changes by < 0.1 % over the differencing window
    # the legacy preset: all three pads touch the back, so all three actuators act (the
    # open-pad preset initial_settle's lumbar pad stands open and its actuator has gain 0,
    # docs/passenger.md)
    pm = psg.load(
        psg.passenger_preset(psg.LEGACY_PRESET).with_backrest_angle(math.radians(20)), timestep=1e-5
    )
    m = pm.model
    w = 0.5  # m/s: the whole passenger rises rigidly relative to the seat (cushion extends)
    inp = psg.SeatTrackInput.zeros(1e-4, dt=1e-5)
    plant = ctl.one_way_plant(pm, inp)
    reset0 = plant.reset

    def reset():
        d = reset0()
        d.qvel[m.joint("seat_cushion").dofadr[0]] = -w  # q_cushion is the compression
        return d

    plant.reset = reset
    # at this rigid motion the pads' dampers pull them open (contact force 0), and an open
    # pad passes no active force (actuators.contact_gate, tested below): the power
    # formula is checked on the ungated actuators
    plant = dataclasses.replace(plant, pad_force_adr=None)
    F = np.array([10.0, 7.0, 5.0])
    x0 = np.zeros(50)
    x0[0] = 1.0
    run = ctl.run_closed_loop(plant, _const_force(F), x_hat0=x0)
    np.testing.assert_allclose(run.force[1], F)
    d = reset()
    e = {}
    for which in ("lumbar", "thorax"):
        a = d.site(f"backrest_{which}_anchor").xpos
        c = d.site(f"backrest_{which}_contact").xpos
        e[which] = (c - a) / np.linalg.norm(c - a)
    # hand: hip power = F w; backrest tendon length rate = (rigid velocity w e_z)·e
    hand = np.array([F[0] * w, F[1] * w * e["lumbar"][2], F[2] * w * e["thorax"][2]])
    assert abs(e["lumbar"][2]) > 0.2  # the tilt makes the hand case non-trivial
    np.testing.assert_allclose(run.power[1], hand, rtol=2e-3)


# -- the step rule (issue 21) ----------------------------------------------------------------


@pytest.mark.parametrize("rule, h", [("limit", 1e-3), ("margin", 5e-4)])
def test_controllers_are_discretised_at_the_step_rules_step(rule, h):
    """The discrete LQR / Kalman design, the one-way loop and the scene loop all run at
    the passenger's step (the rule's: 1 ms "limit", 0.5 ms "margin"), and the design's
    transition is over that step: its slow eigenvalues are exp(λ h) of the continuous
    model's (RK4's error there is O((|λ| h)^5)); a compensator at another step is refused."""
    from ridecomfort_mj import scene

    pm = psg.load(step_rule=rule)
    assert pm.model.opt.timestep == psg.passenger_timestep(pm.params) == h
    lqg = ctl.design(pm, "discrete")
    assert lqg.dt == h and lqg.lqr.dt == h and lqg.kalman.dt == h
    lam_c = np.linalg.eigvals(ctl.passenger_subsystem(pm, "continuous").A)
    lam_d = np.linalg.eigvals(lqg.subsystem.A)
    slow = sorted(lam_c[np.abs(lam_c) > 1e-6], key=abs)[:6]  # |λ| h <= ~0.1
    for lam in slow:
        assert np.min(np.abs(lam_d - np.exp(lam * h))) < 1e-4 * abs(lam * h), lam
    run = ctl.run_closed_loop(ctl.one_way_plant(pm, psg.SeatTrackInput.zeros(0.05)), lqg)
    assert len(run.t) == round(0.05 / h) and np.allclose(np.diff(run.t), h)
    sc = scene.build_scene(pm, visual=False)
    assert sc.model.opt.timestep == h
    assert ctl.SceneLoop(sc.model, lqg).comp.h == h
    with pytest.raises(ctl.ControlDesignError, match="cannot run at h"):
        ctl.compensator(lqg, 2 * h)


# -- actuator dynamics -----------------------------------------------------------------------


def test_delay_lag_limits_push_only(pm, lqg_d, short_ride):
    plant = ctl.one_way_plant(pm, short_ride)
    ideal = ctl.run_closed_loop(plant, lqg_d, actuators=ctl.Actuators(observer_input="commanded"))
    delayed = ctl.run_closed_loop(
        plant, lqg_d, actuators=ctl.Actuators(delay=0.005, observer_input="commanded")
    )
    # with the observer told the command (not the applied force), the commands of the
    # first n steps agree and the applied force is the command n = 5 ms / dt steps late
    n = round(0.005 / pm.model.opt.timestep)
    np.testing.assert_allclose(delayed.force[n:50], delayed.force_cmd[: 50 - n], atol=1e-9)
    np.testing.assert_allclose(delayed.force[:n], 0.0)
    assert ideal.force_cmd.shape == delayed.force.shape
    lim = ctl.run_closed_loop(plant, lqg_d, actuators=ctl.Actuators(force_limit=1.0))
    assert np.abs(lim.force).max() <= 1.0 + 1e-12
    push = ctl.run_closed_loop(plant, lqg_d, actuators=ctl.Actuators(push_only=True))
    assert push.force.min() >= 0.0


def test_first_order_lag_step_response():
    # constant command through the lag: F(t_k) = F (1 - a^k), a = exp(-2π f_b h)
    pm = psg.load()
    plant = ctl.one_way_plant(pm, psg.SeatTrackInput.zeros(0.2))
    x0 = np.zeros(50)
    x0[0] = 1.0
    fb = 5.0
    run = ctl.run_closed_loop(
        plant, _const_force([10.0, 0, 0]), x_hat0=x0, actuators=ctl.Actuators(bandwidth_hz=fb)
    )
    k = np.arange(run.t.size) + 1
    h = pm.model.opt.timestep
    np.testing.assert_allclose(
        run.force[:, 0], 10 * (1 - np.exp(-2 * np.pi * fb * h * k)), rtol=1e-9
    )


# -- bad configurations ---------------------------------------------------------------------


def test_unstabilizable_choice_is_rejected():
    A = np.diag([0.5, -1.0])  # unstable first mode
    B = np.array([[0.0], [1.0]])  # ... that the actuator cannot reach
    with pytest.raises(ctl.ControlDesignError, match="not stabilizable"):
        ctl.lqr(A, B, np.eye(2), np.eye(1))
    with pytest.raises(ctl.ControlDesignError, match="not stabilizable"):
        ctl.lqr(np.diag([1.5, 0.5]), B, np.eye(2), np.eye(1), dt=0.01)
    assert ctl.is_stabilizable(np.diag([-0.5, -1.0]), B)
    with pytest.raises(ctl.ControlDesignError, match="not detectable"):
        ctl.kalman(A, np.eye(2), [[0.0, 1.0]], np.eye(2), np.eye(1))


def test_wrong_shapes_and_values_are_rejected(pm, lqg_d):
    with pytest.raises(ctl.ControlDesignError, match=r"Q must have shape \(2, 2\)"):
        ctl.lqr(A2, B2, np.eye(3), R2)
    with pytest.raises(ctl.ControlDesignError, match=r"B must have shape \(2, nu\)"):
        ctl.lqr(A2, np.ones((3, 1)), Q2, R2)
    with pytest.raises(ctl.ControlDesignError, match="R must be positive definite"):
        ctl.lqr(A2, B2, Q2, [[0.0]])
    with pytest.raises(ctl.ControlDesignError, match="symmetric"):
        ctl.lqr(A2, B2, [[1.0, 2.0], [0.0, 1.0]], R2)
    with pytest.raises(ctl.ControlDesignError, match=r"C must have shape \(ny, 2\)"):
        ctl.kalman(A2, np.eye(2), np.ones((1, 3)), np.eye(2), np.eye(1))
    with pytest.raises(ctl.ControlDesignError, match="R must be a positive number"):
        ctl.design(pm, R=-1.0, subsystem=lqg_d.subsystem)
    with pytest.raises(ctl.ControlDesignError, match="subset of"):
        ctl.design(pm, actuators=["F_cX"], subsystem=lqg_d.subsystem)
    with pytest.raises(ctl.ControlDesignError, match="kind must be"):
        ctl.passenger_subsystem(pm, "hybrid")
    with pytest.raises(ctl.ControlDesignError, match="x_hat0 must have shape"):
        ctl.run_closed_loop(
            ctl.one_way_plant(pm, psg.SeatTrackInput.zeros(0.01)), lqg_d, x_hat0=np.zeros(3)
        )


@pytest.mark.parametrize(
    "kw, match",
    [
        ({"delay": -0.01}, "delay must be a finite number >= 0"),
        ({"delay": float("nan")}, "delay must be"),
        ({"bandwidth_hz": 0.0}, "bandwidth_hz must be > 0"),
        ({"force_limit": -5.0}, "force_limit must be a positive"),
        ({"force_limit": [1.0, 2.0]}, "force_limit must be"),
        ({"observer_input": "guess"}, "observer_input must be"),
    ],
)
def test_bad_actuator_options(kw, match):
    with pytest.raises(ctl.ControlDesignError, match=match):
        ctl.Actuators(**kw)


def test_subset_of_actuators(pm, lqg_d):
    d = ctl.design(pm, actuators=["F_cH"], subsystem=lqg_d.subsystem)
    assert np.all(d.lqr.K[1:] == 0) and np.any(d.lqr.K[0] != 0)


# -- studies and CLI ------------------------------------------------------------------------


def test_crossover_interpolation():
    assert S.crossover([0, 0.01, 0.02], [40, 10, -20], decreasing_is_worse=False) == pytest.approx(
        0.04 / 3
    )
    assert S.crossover([1, 5, 20], [-10, 10, 30], decreasing_is_worse=True) == pytest.approx(3.0)
    assert S.crossover([1, 5], [10, 30], decreasing_is_worse=True) is None


def test_study_group_discovers_control_studies():
    parser = cli.build_parser()
    args = parser.parse_args(["study", "control", "--out", "x"])
    assert args.func.__name__ == "run_control" and args.road == "A" and args.duration == 10.0
    for name in ("actuator", "backrest", "limits"):
        assert parser.parse_args(["study", name, "--out", "x"]).func.__name__ == f"run_{name}"


def _listed(v):
    return list(v) if isinstance(v, (list, tuple)) else v


@pytest.mark.parametrize(
    "options, function, differ",
    [
        ("control_results.ControlOptions", "control_results.control", ()),
        ("control_results.ActuatorOptions", "control_results.actuator", ()),
        ("control_results.BackrestOptions", "control_results.backrest", ()),
        ("control_results.LimitsOptions", "control_results.limits", ()),
        # the command sweeps R on four roads; the function's default is the one road B
        ("control_sweeps.RSweepOptions", "control_sweeps.run", ("roads",)),
        ("control_sweeps.ComfortSweepOptions", "control_sweeps.run", ()),
        ("effort.SweepEffortOptions", "effort.sweep_effort", ()),
    ],
)
def test_a_command_and_its_study_function_have_the_same_defaults(options, function, differ):
    """Issue 20: a study's options are library settings whose ``keywords()`` call the study
    function; unset, they give what the function gives without them (SI units: the
    options' ms become the function's s), so the command line and the Python API agree."""
    import importlib
    import inspect

    def get(dotted):
        module, name = dotted.split(".")
        return getattr(importlib.import_module(f"ridecomfort_mj.studies.{module}"), name)

    keywords = get(options)().keywords()
    signature = inspect.signature(get(function)).parameters
    compared = [k for k in keywords if signature[k].default is not inspect.Parameter.empty]
    assert len(compared) >= 4, compared
    for k in compared:
        same = _listed(keywords[k]) == _listed(signature[k].default)
        assert same != (k in differ), (k, keywords[k], signature[k].default)


def test_study_options_parse_text_and_name_the_option():
    """The comma lists and the comfort weights as the command line gives them: the values
    they stand for, or one ParameterError naming the option and what it allows."""
    from ridecomfort_mj.errors import ParameterError
    from ridecomfort_mj.studies import control_results as C
    from ridecomfort_mj.studies import control_sweeps as CS

    assert C.ActuatorOptions(pade_delays_ms="10, 20").keywords()["pade_delays"] == (0.01, 0.02)
    assert C.LimitsOptions(limits_n="5").keywords()["limits_n"] == [None, 5.0]
    assert CS.RSweepOptions(roads="bump,a").keywords()["roads"] == ["bump", "A"]
    weights = C.ControlOptions(design="comfort", comfort_weights="seat_x=2,head_z=0")
    assert weights.keywords()["comfort_weights"] == {"seat_x": 2.0, "head_z": 0.0}
    for make, match in [
        (lambda: C.ActuatorOptions(bandwidths_hz="5,0"), "--bandwidths-hz must be > 0 Hz each"),
        (lambda: C.BackrestOptions(angles_deg=""), "--angles must be comma-separated numbers"),
        (lambda: CS.ComfortSweepOptions(rhos="1,nan"), "--rhos must be >= 0 s^4/m^2 each"),
        (lambda: C.ControlOptions(comfort_weights="seat_z=1"), "needs --design comfort"),
        (lambda: C.ControlOptions(road="Q"), "--road must be one of A, B, C"),
        (lambda: C.ControlOptions(seed="x"), "--seed must be a finite number >= 0, got 'x'"),
    ]:
        with pytest.raises(ParameterError, match=re.escape(match)):
            make()


def test_cli_study_control_short_run(tmp_path, capsys):
    rc = cli.main(
        [
            "study",
            "control",
            "--road",
            "A",
            "--duration",
            "2",
            "--no-plots",
            "--robustness-roads",
            "bump",
            "--out",
            str(tmp_path),
        ]
    )
    assert rc == 0
    res = json.loads((tmp_path / "control.json").read_text())
    # issue 19: Table 18's R and the R chosen from the effort budget, side by side
    assert res["effort_budget"]["peak_force_n"] == 30.0
    assert res["effort_budget"]["reference_road"]["road"] == "B"
    assert res["at_table18"]["R_per_N2"] == 1e-4
    assert res["at_budget"]["R_per_N2"] == res["effort_choice"]["R_per_N2"]
    assert res["effort_choice"]["effort"]["peak_force_n"] <= 30.0
    assert res["at_table18"]["arc_reduction_pct"] == res["arc_reduction_pct"]
    for d in (res["at_table18"], res["at_budget"]):
        assert set(d["peak_force_n"]) == {"hip", "lumbar", "thorax"}
        assert isinstance(d["iso_a_w_z_change_pct"], float) and d["mean_abs_power_w"] >= 0
    for key in ("arc_passive", "arc_active", "arc_reduction_pct", "observer_convergence_s"):
        assert isinstance(res[key], float)
    for key in ("peak_power_w", "peak_force_n", "rms_force_n"):
        assert set(res[key]) >= {"hip", "lumbar", "thorax"}
    assert res["arc_active"] < res["arc_passive"]
    assert (
        res["observer"] == "spec" and res["design"] == "arc"
    )  # issue 12: the spec's observer by default
    assert set(res["arc_reduction_by_direction"]) == {"axial", "shear", "rotary"}
    for key in ("arc_reduction_pct_5s", "iso_a_w_z_passive", "iso_a_w_z_active"):
        assert isinstance(res[key], float)
    assert res["stabilizable"] is True and res["detectable"] is True
    assert "versions" in res and "parameters" in res
    assert (tmp_path / "linearization.json").exists()
    # the typed result reads control.json back whole (issue 20)
    text = (tmp_path / "control.json").read_text()
    typed = ControlResult.from_json(text)
    assert typed.to_dict() == json.loads(text) and ControlResult.from_json(typed.to_json()) == typed
    assert typed.arc_reduction == res["arc_reduction_pct"] and typed.R == 1e-4


@pytest.mark.parametrize(
    "argv, match",
    [
        (["study", "control", "--road", "Z"], "--road must be one of A, B, C, D, E, F, G, H, bump"),
        (["study", "control", "--road", "Z"], "got 'Z'"),
        (["study", "backrest", "--serial", "--workers", "2"], "--serial runs in this process"),
        (["study", "actuator", "--workers", "0"], "--workers must be a finite number >= 1, got 0"),
        (
            ["study", "control", "--duration", "-1"],
            "--duration must be a finite number > 0 s, got -1.0",
        ),
        (["study", "backrest", "--angles", "0,x"], "--angles must be comma-separated numbers"),
        (["study", "actuator", "--delays-ms", "-3"], "--delays-ms must be >= 0"),
    ],
)
def test_cli_bad_arguments_exit_2(tmp_path, capsys, argv, match):
    assert cli.main([*argv, "--out", str(tmp_path)]) == 2
    assert match in capsys.readouterr().err


def test_closed_loop_benchmark_keys():
    r = S.closed_loop_benchmark(duration=0.5, repeat=1)
    # timings are measured by `ridecomfort bench`, not asserted here (the machine is shared)
    assert all(
        r[k] > 0 and math.isfinite(r[k])
        for k in ("real_time_factor", "run_over_bare", "linearize_and_design_s")
    )


def test_scene_closed_loop_two_way():
    # the controller as a per-step hook of the car + passenger scene (two-way coupling)
    from ridecomfort_mj import road, scene, vehicle
    from ridecomfort_mj.metrics import arc

    # the loop's mechanics with all three actuators acting: the legacy preset (with the
    # default the lumbar actuator has no pad to push; its ARC reduction here is 9.7 %)
    sc = scene.build_scene(psg.load(psg.LEGACY_PRESET), visual=False)
    lqg = ctl.design(sc.pm)
    rd = road.iso8608("C", vehicle.required_road_length(25.0, 2.0), seed=1)
    pas, _ = ctl.run_scene_closed_loop(sc, rd, None, speed=25.0, duration=2.0)
    act, loop = ctl.run_scene_closed_loop(sc, rd, lqg, speed=25.0, duration=2.0)
    a_p = arc.arc_total(pas.t, pas.passenger, sc.pm.q0)
    a_a = arc.arc_total(act.t, act.passenger, sc.pm.q0)
    assert a_a < 0.9 * a_p
    f = np.asarray(loop.force)
    assert f.shape == (act.t.size, 3) and np.abs(f).max() > 0
    view = ctl.scene_run_as_closed_loop(act, loop, sc.pm.q0)
    assert view.arc() == pytest.approx(a_a)
    # applied forces reach the model: the actuatorfrc sensors of each step read them back
    adr = sc.model.sensor("passenger_force_F_cH").adr[0]
    np.testing.assert_allclose(act.car.sensordata[1:200, adr], f[1:200, 0], atol=1e-9)


@pytest.mark.slow
def test_actuator_sweep_finds_crossover():
    rd = S.ride("A", 10.0)
    res = S.actuator_sweep(rd)
    red = [r["arc_reduction_pct"] for r in res["delay"] if r["observer_input"] == "commanded"]
    assert red[0] > 0 and red[-1] < red[0]
    assert res["crossovers"]["commanded"]["delay_s"] > 0


@pytest.mark.slow
def test_bump_active_beats_passive():
    res = S.control_study("bump", 4.0)
    assert res["tyre_contact_lost"]
    assert res["arc_reduction_pct"] > 0


def test_study_control_writes_its_folder_whole(tmp_path, capsys, monkeypatch):
    """``study control`` stages --out and swaps it in whole: a run that fails while writing
    leaves the earlier result as it was, and a folder that is not a result is refused
    before any computing (exit 2) unless --force."""
    from ridecomfort_mj import output
    from ridecomfort_mj.io import resultdir

    out = tmp_path / "c"
    argv = ["study", "control", "--duration", "2", "--no-plots", "--no-effort-budget"]
    argv += ["--no-crossover", "--out", str(out)]
    assert cli.main(argv) == 0
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    assert "manifest.json" in before
    resultdir.verify(out)  # exactly the files its manifest lists

    def broken(result, folder, **k):  # writes one file, then the disk is full
        (Path(folder) / "control.json").write_text("{half")
        raise OSError("disk full")

    monkeypatch.setattr(output, "write", broken)
    assert cli.main(argv) == 1
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before
    monkeypatch.undo()

    foreign = tmp_path / "mine"
    foreign.mkdir()
    (foreign / "notes.txt").write_text("keep")
    capsys.readouterr()
    assert cli.main([*argv[:-1], str(foreign)]) == 2
    assert "pass --force" in capsys.readouterr().err
    assert (foreign / "notes.txt").read_text() == "keep"
