"""Issue 12, the active seat: the spec observer's structure, the comfort-aware cost with the
ISO weighting filter in the design model, the Padé actuator, the python-control systems
and the report that states every standard's change."""

from __future__ import annotations

import dataclasses
import json

import control as ct
import numpy as np
import pytest
import scipy.linalg as sla

from ridecomfort_mj import cli
from ridecomfort_mj import control as ctl
from ridecomfort_mj import passenger as psg
from ridecomfort_mj.metrics.weighting import apply_weighting
from ridecomfort_mj.studies import control as S
from ridecomfort_mj.studies import control_results as C
from ridecomfort_mj.studies import demo
from ridecomfort_mj.studies.transmissibility import RoughRide, rough_ride_input


@pytest.fixture(scope="module")
def pm():
    return psg.load()


@pytest.fixture(scope="module")
def spec(pm):
    return ctl.design(pm)


@pytest.fixture(scope="module")
def track(pm, spec):
    return ctl.design(pm, subsystem=spec.subsystem, observer="seat-track-input")


# -- 1. the spec observer sees only the three collocated displacement sensors -------------


def test_spec_observer_sees_only_the_three_seat_displacement_sensors(spec, track):
    assert spec.observer == "spec" and not spec.measured_disturbance
    c = ctl.controller_system(spec)
    assert list(c.input_labels) == list(ctl.MEASUREMENTS)
    assert list(c.output_labels) == list(ctl.CONTROL_INPUTS)
    assert ctl.compensator(spec, spec.dt).Gamma_w is None
    assert spec.kalman.L.shape == (spec.subsystem.sys.nstates, 3)
    # the measurements are the seat compliances: position rows, no feed-through
    sub = spec.subsystem
    rows = sub.sys.find_outputs(list(ctl.MEASUREMENTS))
    assert np.all(sub.sys.D[rows] == 0)
    assert np.all(sub.C_measure[:, sub.sys.nstates // 2 :] == 0)  # no velocity sensed
    # the extension also takes the four seat-track disturbances
    ce = ctl.controller_system(track)
    assert list(ce.input_labels) == list(ctl.MEASUREMENTS) + list(ctl.DISTURBANCE_INPUTS)
    # spec noise model: disturbances as process noise, larger than the extension's
    assert spec.noise == ctl.SPEC_NOISE and track.noise == ctl.SEAT_TRACK_INPUT_NOISE
    assert min(ctl.SPEC_NOISE.process_std[:3]) > max(ctl.SEAT_TRACK_INPUT_NOISE.process_std[:3])


def test_spec_observer_runs_on_a_plant_without_disturbance_sensors(pm, spec, track):
    plant = ctl.one_way_plant(pm, rough_ride_input(RoughRide(duration=1.0, seed=1)))
    plant.disturbance = None  # no seat-track accelerometer / gyro
    run = ctl.run_closed_loop(plant, spec)
    assert np.all(np.isfinite(run.force))
    with pytest.raises(ctl.ControlDesignError, match="measured disturbances"):
        ctl.run_closed_loop(plant, track)


def test_separation_principle_in_the_interconnected_closed_loop(spec):
    cl = ctl.closed_loop_system(spec)
    assert cl.nstates == 2 * spec.subsystem.sys.nstates
    assert list(cl.input_labels) == list(ctl.DISTURBANCE_INPUTS)
    eig = np.sort_complex(np.linalg.eigvals(cl.A))
    expect = np.sort_complex(np.concatenate([spec.lqr.poles, spec.kalman.poles]))
    assert np.max(np.abs(eig - expect)) < 1e-6


def test_seat_acceleration_transmissibility_is_one_at_dc(spec):
    # rigid-body limit: at low frequency the cushion moves with the seat track, with
    # and without the controller (its integral-free feedback cannot hold a static offset)
    r = S.frequency_responses(spec, [0.02, 3.45])
    for key in ("passive", "active"):
        assert r["outputs"]["acc_cushion_z"][key][0] == pytest.approx(1.0, abs=2e-3)
    assert r["outputs"]["acc_cushion_z"]["passive"][1] > 1.3  # the seat resonance


def test_return_difference_agrees_with_python_control(spec):
    f = np.array([0.3, 1.35, 7.0])
    rd = ctl.return_difference(spec, f)
    sub = spec.subsystem.sys
    P = sub[sub.find_outputs(list(ctl.MEASUREMENTS)), sub.find_inputs(list(ctl.CONTROL_INPUTS))]
    L = ctl.controller_system(spec) * P  # y -> u after u -> y
    for fi, s in zip(f, rd["sigma_min"]):
        z = np.exp(2j * np.pi * fi * spec.dt)
        assert np.linalg.svd(np.eye(3) - L(z), compute_uv=False)[-1] == pytest.approx(s, rel=1e-6)
    assert 0 < rd["min"] < 1.5


def test_observer_convergence_reports_2_and_10_percent(spec, pm):
    k = spec.subsystem.sys.nstates
    x0 = np.zeros(k)
    x0[k // 2 :] = 1e-3  # velocities
    obs = ctl.observer_convergence(spec, x0, duration=3.0)
    c = obs["convergence_by_threshold"]
    assert 0 < c["10%"] <= c["2%"] < 3.0


# -- 2. the comfort cost contains the weighting filter -----------------------------------


@pytest.mark.parametrize("name", ["Wk", "Wd"])
def test_weighting_filter_state_space_is_the_iso_weighting(name):
    from ridecomfort_mj.metrics import weighting as wt

    sys = ctl.weighting_system(name)
    f = np.array([0.1, 0.5, 1.0, 4.0, 8.0, 16.0, 50.0, 200.0])
    H = np.array([complex(np.squeeze(sys(2j * np.pi * fi))) for fi in f])
    np.testing.assert_allclose(H, wt.analog_response(name, f), rtol=1e-8)
    d = ct.c2d(sys, 1e-3, method="zoh")
    assert np.abs(d.A).max() < 10 and np.all(np.abs(np.linalg.eigvals(d.A)) < 1)


def _pure_acceleration_problem(rho, h=1e-3):
    """v⁺ = v + h u, a = u: the acceleration is the input (Ca = 0, Da = 1)."""
    Wd = ct.c2d(ctl.weighting_system("Wk"), h, method="zoh")
    cf = ctl.ComfortFilter(
        ("seat_z",),
        {"seat_z": rho},
        Wd.A,
        Wd.B,
        Wd.C,
        Wd.D,
        np.zeros((1, 1)),
        np.ones((1, 1)),
        np.zeros((1, 4)),
    )
    A = np.eye(1)
    B = np.array([[h]])
    q, r = 100.0, 1.0
    return cf, A, B, q, r, ctl.augmented_problem(A, B, q * np.eye(1), r * np.eye(1), cf, h)


def _cost(Aa, Ba, Qa, Ra, Na, K, x0):
    """Exact x0ᵀ P_K x0 of u = -K x (discrete Lyapunov)."""
    Acl = Aa - Ba @ K
    if np.abs(np.linalg.eigvals(Acl)).max() >= 1:
        return np.inf
    M = Qa - Na @ K - K.T @ Na.T + K.T @ Ra @ K
    P = sla.solve_discrete_lyapunov(Acl.T, M)
    return float(x0 @ P @ x0)


def test_comfort_lqr_gain_is_optimal_for_the_weighted_cost_by_brute_force():
    h = 1e-3
    cf, A, B, q, r, (Aa, Ba, Qa, Ra, Na) = _pure_acceleration_problem(5.0, h)
    des = ctl.lqr(Aa, Ba, Qa, Ra, h, Na)
    x0 = np.zeros(Aa.shape[0])
    x0[0] = 1.0
    J = _cost(Aa, Ba, Qa, Ra, Na, des.K, x0)
    assert J == pytest.approx(float(x0 @ des.P @ x0), rel=1e-6)
    rng = np.random.default_rng(0)
    n_stable = 0
    for _ in range(40):  # brute force: every perturbed gain costs more
        d = rng.normal(size=des.K.shape) * 0.05 * np.abs(des.K)
        Jd = _cost(Aa, Ba, Qa, Ra, Na, des.K + d, x0)
        assert Jd > J
        n_stable += np.isfinite(Jd)
    assert n_stable >= 30
    # without the filter (the ARC-only closed form k = sqrt(q/r) for v' = u) the comfort
    # cost is higher, and the filter changes the gain on v
    k0 = ctl.lqr(A, B, q * h * np.eye(1), r * h * np.eye(1), h).K
    K0 = np.hstack([k0, np.zeros((1, cf.nstates))])
    assert k0[0, 0] == pytest.approx(np.sqrt(q / r), rel=0.01)
    assert _cost(Aa, Ba, Qa, Ra, Na, K0, x0) > 1.05 * J
    assert abs(des.K[0, 0] - k0[0, 0]) > 0.05 * k0[0, 0]


def test_comfort_cost_equals_simulated_cost_with_the_metrics_weighting():
    # the closed loop's q v² + r u² plus rho (Wk a)², Wk applied by the metrics module's
    # FFT weighting (an independent implementation) to the simulated acceleration a = u
    h, rho = 1e-3, 5.0
    _cf, _A, _B, q, r, (Aa, Ba, Qa, Ra, Na) = _pure_acceleration_problem(rho, h)
    des = ctl.lqr(Aa, Ba, Qa, Ra, h, Na)
    n = 20000
    x = np.zeros(Aa.shape[0])
    x[0] = 1.0
    v = np.empty(n)
    u = np.empty(n)
    for k in range(n):
        u[k] = -(des.K @ x)[0]
        v[k] = x[0]
        x = Aa @ x + Ba[:, 0] * u[k]
    aw = apply_weighting(np.concatenate([u, np.zeros(n)]), 1 / h, "Wk", remove_mean=False)[:n]
    J_sim = h * np.sum(q * v**2 + r * u**2) + rho * h * np.sum(aw**2)
    assert J_sim == pytest.approx(des.P[0, 0], rel=0.02)
    J_no_filter = h * np.sum(q * v**2 + r * u**2)
    assert J_sim > 1.2 * J_no_filter  # the filter term is a sizeable part of the cost


def test_comfort_design_on_the_passenger(pm, spec):
    d = ctl.design(pm, subsystem=spec.subsystem, cost="comfort")
    assert d.comfort is not None and d.comfort.channels == ("seat_z", "seat_x", "head_z")
    assert d.lqr.K.shape == (3, spec.subsystem.sys.nstates + d.comfort.nstates)
    assert np.all(np.abs(d.lqr.poles) < 1)
    comp = ctl.compensator(d, d.dt)
    assert comp.nstates == d.lqr.K.shape[1] and comp.n_plant == spec.subsystem.sys.nstates


@pytest.mark.parametrize(
    "kw, match",
    [
        (dict(cost="comfort", comfort_weights={"seat_q": 1.0}), "unknown comfort channel"),
        (dict(cost="comfort", comfort_weights={"seat_z": -1.0}), "must be a finite number >= 0"),
        (dict(cost="comfort", comfort_weights={"seat_z": 0.0}), "at least one comfort weight"),
        (dict(comfort_weights={"seat_z": 1.0}), "needs cost='comfort'"),
        (dict(observer="gyro"), "observer must be one of"),
        (dict(cost="h2"), "cost must be one of"),
    ],
)
def test_bad_design_options(pm, spec, kw, match):
    with pytest.raises(ctl.ControlDesignError, match=match):
        ctl.design(pm, subsystem=spec.subsystem, **kw)


# -- 3. actuators: first-order Padé ------------------------------------------------------


def _phase_gain(act: ctl.Actuators, f: float, h: float = 1e-3):
    dyn = act.dynamics(h)
    n_per = round(1 / (f * h))
    t = h * np.arange(6 * n_per)
    u = np.sin(2 * np.pi * f * t)
    y = np.array([dyn.step(np.full(3, ui))[0] for ui in u])
    sl = slice(3 * n_per, 6 * n_per)  # steady state, whole periods
    c = np.exp(-2j * np.pi * f * t[sl])
    H = (y[sl] @ c) / (u[sl] @ c)
    return np.angle(H), np.abs(H)


@pytest.mark.parametrize("f", [0.5, 2.0, 5.0, 10.0])
def test_pade_phase_matches_its_closed_form(f):
    T = 0.05
    ph, g = _phase_gain(ctl.Actuators(pade_delay=T), f)
    assert g == pytest.approx(1.0, abs=0.01)  # all-pass
    assert ph == pytest.approx(float(ctl.pade_phase(f, T)), abs=0.01)
    # and a pure delay of the same T lags by 2π f T (whole steps)
    phd, _ = _phase_gain(ctl.Actuators(delay=T), f)
    assert np.angle(np.exp(1j * (phd + 2 * np.pi * f * T))) == pytest.approx(0.0, abs=1e-6)


def test_pade_closed_form_and_convention():
    # -2 atan(π f T): -π/2 at f = 1/(π T); the spec's f = 1/T convention (0.2 s ≈ 5 Hz)
    T = 0.2
    assert float(ctl.pade_phase(1 / (np.pi * T), T)) == pytest.approx(-np.pi / 2)
    assert 1 / T == pytest.approx(5.0)
    with pytest.raises(ctl.ControlDesignError, match="pade_delay"):
        ctl.Actuators(pade_delay=-0.1)


# -- 4. the report states every standard's change ----------------------------------------


@pytest.fixture(scope="module")
def short_study():
    return S.control_study("A", 2.0, crossover_delay=False, check_bump=False)


def test_control_study_keys_and_report_state_every_standard(short_study):
    from ridecomfort_mj.studies.control_results import report_text

    res = short_study
    assert res["observer"] == "spec" and res["observer_is_extension"] is False
    for k in (
        "observer_convergence_s",
        "observer_convergence_10pct_s",
        "arc_reduction_pct",
        "arc_reduction_pct_5s",
        "return_difference_min",
        "iso_a_w_z_passive",
        "iso_a_w_z_active",
    ):
        assert isinstance(res[k], float), k
    assert set(res["arc_reduction_by_direction"]) == {"axial", "shear", "rotary"}
    for k in ("peak_force_n", "peak_power_w", "rms_force_n", "rms_power_w"):
        assert set(res[k]) >= {"hip", "lumbar", "thorax"}
    text = report_text(res)
    first = text.splitlines()[0]
    assert first.startswith("Trade-off: ARC")
    for k, (_unit, what) in ctl.COMFORT_READINGS.items():
        line = next(ln for ln in text.splitlines() if ln.startswith(what))
        assert f"{res[k + '_passive']:.4g}" in line and f"{res[k + '_active']:.4g}" in line
        change = 100 * (res[k + "_active"] - res[k + "_passive"]) / res[k + "_passive"]
        assert f"{change:+.1f}%" in line
        assert what in first and k not in first  # every reading, by its name, no key


def test_comfort_readings_are_the_metrics_of_the_signals(short_study):
    run = short_study["runs"]["passive"]
    r = ctl.comfort_readings(run)
    aw = apply_weighting(run.signals["acc_cushion_z"], 1.0 / (run.t[1] - run.t[0]), "Wk")
    assert r["iso_a_w_z"] == pytest.approx(np.sqrt(np.mean(aw**2)), rel=1e-9)
    assert short_study["iso_a_w_z_passive"] == pytest.approx(r["iso_a_w_z"])


def test_demo_report_leads_with_the_tradeoff():
    def m(z, head):
        return {
            "a_w_rms": {"x": 0.1, "y": 0.05, "z": z},
            "a_v_comfort": z,
            "bs6841_vdv": 2 * z,
            "vdi2057_k": 10 * z,
            "absorbed_power_w": z / 2,
            "head_a_w_z": head,
            "comfort_reaction": ["not uncomfortable"],
        }

    s = {
        "passive": m(0.2, 0.3),
        "active": m(0.22, 0.27),
        "arc_passive": 1.0,
        "arc_active": 0.7,
        "arc_reduction_pct": 30.0,
        "peak_force_n": {"hip": 1.0},
        "peak_power_w": {"hip": 0.1},
    }
    s["comfort_change_pct"] = {
        k: 100 * (g(s["active"]) - g(s["passive"])) / g(s["passive"])
        for k, g in demo.READINGS.items()
    }
    lines = demo.format_table(s).splitlines()
    assert lines[0].startswith("Trade-off") and "ARC by -30.0 %" in lines[0]
    assert "ISO 2631-1 a_w,z by +10.0 %" in lines[0] and "head a_w,z by -10.0 %" in lines[0]
    assert not any(k in lines[0] for k in demo.READINGS)  # no internal key in the sentence
    assert "makes 5 of 8 readings worse" in lines[0]
    assert any(ln.startswith("ISO 2631-1 a_w,z") and ln.endswith("+10.0%") for ln in lines)


# -- CLI ----------------------------------------------------------------------------------


def test_cli_comfort_design_writes_the_same_keys(tmp_path):
    rc = cli.main(
        [
            "study",
            "control",
            "--design",
            "comfort",
            "--road",
            "B",
            "--duration",
            "2",
            "--no-plots",
            "--no-crossover",
            "--no-effort-budget",
            "--out",
            str(tmp_path),
        ]
    )
    assert rc == 0
    res = json.loads((tmp_path / "control.json").read_text())
    assert res["design"] == "comfort" and res["observer"] == "spec"
    assert res["comfort_weights"] == ctl.DEFAULT_COMFORT_WEIGHTS
    for k in (
        "observer_convergence_s",
        "arc_reduction_pct",
        "arc_reduction_pct_5s",
        "iso_a_w_z_passive",
        "iso_a_w_z_active",
    ):
        assert isinstance(res[k], float), k
    assert set(res["arc_reduction_by_direction"]) == {"axial", "shear", "rotary"}
    fr = json.loads((tmp_path / "frequency_response.json").read_text())
    assert len(fr["outputs"]["acc_cushion_z"]["active"]) == len(fr["freqs_hz"])


@pytest.mark.parametrize(
    "argv, match",
    [
        (["study", "control", "--comfort-weights", "seat_z=1"], "needs --design comfort"),
        (
            ["study", "control", "--design", "comfort", "--comfort-weights", "seat=1"],
            "channel=rho pairs",
        ),
        (["study", "control", "--R", "-1"], "--R must be a finite number > 0 1/N^2, got -1.0"),
        (["study", "sweep-r", "--R-values", "0"], "--R-values must be > 0"),
        (
            ["study", "sweep-r", "--roads", "A,Q"],
            "--roads must be one of A, B, C, D, E, F, G, H, bump, got 'Q'",
        ),
        (["study", "sweep-comfort", "--rhos", "-1"], "--rhos must be >= 0"),
    ],
)
def test_cli_bad_active_seat_arguments_exit_2(tmp_path, capsys, argv, match):
    assert cli.main([*argv, "--out", str(tmp_path)]) == 2
    assert match in capsys.readouterr().err


def test_sweep_table_and_pareto_front():
    from ridecomfort_mj.plotting.sweeps import pareto_front
    from ridecomfort_mj.studies.control_sweeps import table_csv

    assert pareto_front([(10, 1.0), (20, 2.0), (15, 3.0), (20, 1.5)]) == [0, 3]
    rows = [
        {"road": "A", "R": 1e-4, "arc_reduction_pct": 30.0, "peak_force_n": {"hip": 8.0}},
        {"road": "A", "R": 1e-3, "diverged": True},
    ]
    text = table_csv(rows).splitlines()
    assert text[0].split(",")[:3] == ["road", "R [1/N^2]", "ARC red. [%]"]
    assert text[1].startswith("A,0.0001,30")


def test_runaway_deflection_ends_a_run(pm):
    q0 = {k: pm.q0[k] for k in ctl.ARC_TERMS}
    ok = {k: np.full(10, v) + 1e-3 for k, v in q0.items()}
    ctl.check_runaway(ok, q0, "test")
    bad = dict(ok)
    bad["L5S1_rotary"] = ok["L5S1_rotary"] + np.r_[np.zeros(9), 1.2]
    with pytest.raises(psg.DivergenceError, match=r"L5S1_rotary deviates 1\.2"):
        ctl.check_runaway(bad, q0, "test")


def test_crossover_does_not_interpolate_into_a_diverged_point():
    assert S.crossover(
        [0.0, 0.1, 0.2], [20.0, 10.0, -10.0], decreasing_is_worse=False
    ) == pytest.approx(0.15)
    assert S.crossover([0.0, 0.01, 0.02], [50.0, None, None], decreasing_is_worse=False) is None
    assert (
        S.first_diverged([0.0, 0.01, 0.02], [50.0, None, None], decreasing_is_worse=False) == 0.01
    )
    assert S.first_diverged([100.0, 1.0, 0.1], [20.0, 5.0, None], decreasing_is_worse=True) == 0.1


def test_recommendation_rule():
    base = {k + s: 1.0 for k in S.COMFORT_GUARD for s in ("_passive", "_active")}
    a = {**base, "arc_reduction_pct": 30.0, "bump_survives": True, "iso_a_w_z_active": 1.1}
    b = {**base, "arc_reduction_pct": 20.0, "bump_survives": True, "iso_a_w_z_active": 0.9}
    c = {**base, "arc_reduction_pct": 25.0, "bump_survives": False}
    assert S.recommend([a, b, c]) is b  # a raises a_w,z, c diverges on the bump
    assert S.recommend([a, c]) is None


def test_cli_sweep_r_writes_table_and_pareto_plot(tmp_path, capsys):
    rc = cli.main(
        [
            "study",
            "sweep-r",
            "--roads",
            "A",
            "--R-values",
            "1e-4,1e-3",
            "--duration",
            "2",
            "--no-crossover",
            "--serial",
            "--out",
            str(tmp_path),
        ]
    )
    assert rc == 0
    res = json.loads((tmp_path / "sweep_r.json").read_text())
    rows = res["rows"]
    assert [r["R"] for r in rows] == [1e-4, 1e-3] and res["failed_runs"] == []
    for r in rows:
        for k in (
            "arc_reduction_pct",
            "arc_reduction_pct_5s",
            "iso_a_w_z_passive",
            "iso_a_w_z_active",
            "head_a_w_z_active",
            "absorbed_power_w_active",
            "bs6841_vdv_active",
            "observer_convergence_s",
            "return_difference_min",
        ):
            assert isinstance(r[k], float), k
        assert set(r["peak_power_w"]) == {"hip", "lumbar", "thorax", "total"}
        assert isinstance(r["bump_survives"], bool)
    # a larger R gives smaller forces and a smaller ARC reduction
    assert rows[1]["peak_force_n"]["hip"] < rows[0]["peak_force_n"]["hip"]
    assert 0 < rows[1]["arc_reduction_pct"] < rows[0]["arc_reduction_pct"]
    table = (tmp_path / "sweep_r.csv").read_text().splitlines()
    assert len(table) == 3 and "ARC red. [%]" in table[0]
    assert (tmp_path / "sweep_r_pareto.png").stat().st_size > 5000
    # the default passenger (issue 19): its lumbar support pushes 40 N, so F_cL acts on L3
    # through a closed pad (before issue 19 the default's pad stood open and F_cL was 0 N;
    # that passenger is --passenger initial_settle, tests/test_passenger.py)
    assert res["passenger_preset"] == psg.DEFAULT_PRESET
    assert all(r["peak_force_n"]["lumbar"] > 0.0 for r in rows)


def test_preload_sweep_needs_a_least_energy_passenger(tmp_path, capsys):
    # the settled default starts stress-free: its q0 does not depend on the backrest
    # preload bound (measured: identical q0 at 20 and 100 N), so a preload sweep on it
    # would repeat one point
    p = psg.passenger_preset(psg.DEFAULT_PRESET)
    assert p.equilibrium == "settle"
    q100 = psg.load(
        dataclasses.replace(p, seat=dataclasses.replace(p.seat, backrest_min_preload=100.0))
    ).q0
    assert q100 == psg.load(p).q0
    assert cli.main(["study", "sweep-preload", "--out", str(tmp_path)]) == 2
    assert "only enters the least-energy equilibrium" in capsys.readouterr().err


@pytest.mark.parametrize(
    "argv, name",
    [
        (
            ["actuator", "--delays-ms", "0", "--pade-delays-ms", "0", "--bandwidths-hz", "100"],
            "actuator_summary.json",
        ),
        (["backrest", "--angles", "0"], "backrest.json"),
        (["limits", "--limits-n", "50"], "limits.json"),
    ],
)
def test_study_files_record_the_passenger_they_ran_on(tmp_path, argv, name):
    # the provenance is the --passenger preset, not the default's parameters
    rc = cli.main(
        [
            "study",
            *argv,
            "--duration",
            "1",
            "--serial",
            "--passenger",
            psg.LEGACY_PRESET,
            "--out",
            str(tmp_path),
        ]
    )
    assert rc == 0
    text = (tmp_path / name).read_text()
    res = json.loads(text)
    assert res["passenger_preset"] == psg.LEGACY_PRESET
    # the typed result reads the file back whole and writes the same keys and numbers
    cls = {"actuator": C.ActuatorResult, "backrest": C.BackrestResult, "limits": C.LimitsResult}
    typed = cls[argv[0]].from_json(text)
    assert typed.to_dict() == res and type(typed).from_json(typed.to_json()) == typed
    assert typed.summary()  # a line per point (or crossover)
    p = res["parameters"]
    assert (p["stiffness_set"], p["equilibrium"], p["seat"]["backrest_min_preload"]) == (
        "modified",
        "least_energy",
        20.0,
    )


def test_cli_sweep_takes_the_passenger_preset(tmp_path):
    # --passenger reaches the sweep points: the legacy preset's pads are closed by its
    # 20 N preload, so its lumbar actuator pushes (the open pad of initial_settle gets gain 0)
    rc = cli.main(
        [
            "study",
            "sweep-r",
            "--roads",
            "A",
            "--R-values",
            "1e-4",
            "--duration",
            "2",
            "--no-crossover",
            "--serial",
            "--passenger",
            psg.LEGACY_PRESET,
            "--out",
            str(tmp_path),
        ]
    )
    assert rc == 0
    res = json.loads((tmp_path / "sweep_r.json").read_text())
    assert res["passenger_preset"] == psg.LEGACY_PRESET
    assert res["parameters"]["stiffness_set"] == "modified"
    assert res["rows"][0]["peak_force_n"]["lumbar"] > 0.1
