"""Control at equal effort: the delayed linear loop, R from an effort budget, the front.

Physics and contract: the delay-augmented loop matrix reproduces python-control's closed
loop at zero delay and the step-by-step actuator model at any delay; a design rejected
for delay instability grows at that delay; the bisection meets the budget while an R one
tolerance step smaller exceeds it (effort monotonic in R); the sweep's JSON and CSV agree;
bad flags exit 2 with one line. Short rides (1.5-2 s) keep it cheap.
"""

from __future__ import annotations

import itertools
import json
import math

import numpy as np
import pytest

from ridecomfort_mj import cli
from ridecomfort_mj import control as ctl
from ridecomfort_mj import passenger as psg
from ridecomfort_mj.control.closed_loop import compensator
from ridecomfort_mj.passenger.parameters import DEFAULT_PRESET, passenger_preset
from ridecomfort_mj.studies import effort as E

PRESET = "initial_settle"  # an existing preset (h = 0.5 ms); lumbar open there


@pytest.fixture(scope="module")
def pm():
    return psg.load(passenger_preset(PRESET))


@pytest.fixture(scope="module")
def designs(pm):
    a = ctl.design(pm, R=1e-4)
    b = ctl.design(pm, R=3e-6, subsystem=a.subsystem)
    return {1e-4: a, 3e-6: b}


def _simulate(lqg, steps: int, n: int, observer_input: str, x0) -> np.ndarray:
    """Linear plant + sampled compensator + :class:`ctl.ActuatorDynamics` delay, stepped
    one sample at a time (independent of the augmented matrix); returns |x_k| per step."""
    sub = lqg.subsystem
    h = lqg.dt
    comp = compensator(lqg, h)
    act = ctl.Actuators(delay=steps * h, observer_input=observer_input).dynamics(h)
    x, xh = np.array(x0, float), np.zeros(comp.nstates)
    norms = np.empty(n)
    for k in range(n):
        norms[k] = np.linalg.norm(x)
        c = -comp.K @ xh
        a = act.step(c)
        y = sub.C_measure @ x
        xh = (
            comp.Phi @ xh
            + comp.Gamma_u @ (c if observer_input == "commanded" else a)
            + (comp.Gamma_y @ y)
        )
        x = sub.A @ x + sub.B_control @ a
    return norms


def test_zero_delay_matrix_has_the_closed_loop_eigenvalues(designs):
    """At d = 0 the augmented matrix is the observer-based closed loop: its spectrum equals
    that of python-control's interconnection of plant and controller (built by name)."""
    lqg = designs[1e-4]
    M = ctl.delayed_loop_matrix(lqg, 0)
    cl = ctl.closed_loop_system(lqg)
    a = np.sort_complex(np.linalg.eigvals(M))
    b = np.sort_complex(np.linalg.eigvals(cl.A))
    assert M.shape == cl.A.shape
    assert np.allclose(np.sort(np.abs(a)), np.sort(np.abs(b)), atol=1e-9)
    assert ctl.delayed_spectral_radius(lqg, 0.0) < 1.0


@pytest.mark.parametrize("observer_input", ["commanded", "applied"])
def test_delay_matrix_equals_stepping_the_actuator_model(designs, observer_input):
    """z_N = M^N z_0 equals the loop stepped with the actuator model's delay buffer."""
    lqg = designs[3e-6]
    d, n = 7, 60
    rng = np.random.default_rng(0)
    x0 = 1e-4 * rng.standard_normal(lqg.subsystem.A.shape[0])
    M = ctl.delayed_loop_matrix(lqg, d, observer_input=observer_input)
    z = np.zeros(M.shape[0])
    z[: x0.size] = x0
    ref = _simulate(lqg, d, n, observer_input, x0)
    for k in range(n):
        assert np.linalg.norm(z[: x0.size]) == pytest.approx(ref[k], rel=1e-9, abs=1e-15)
        z = M @ z


def test_design_rejected_for_delay_is_unstable_at_that_delay(pm, designs):
    """R = 3e-6 on the default preset fails the robustness check at a 20 ms delay: the
    eigenvalue check says unstable, and the free response of the loop stepped with the
    actuator model grows at the rate the spectral radius gives, while without the delay
    the same loop decays."""
    budget = E.EffortBudget(duration=1.5, delay=0.02, robustness_roads=())
    prob = E.effort_problem(pm, budget)
    rob = prob.robustness(3e-6)
    assert rob["linear_stable_at_delay"] is False and rob["robust"] is False
    assert rob["nonlinear"] == {}  # the nonlinear runs are skipped once the linear one fails
    rho = rob["spectral_radius_at_delay"]
    assert rho > 1.0
    lqg = designs[3e-6]
    x0 = np.random.default_rng(1).standard_normal(lqg.subsystem.A.shape[0]) * 1e-6
    n = 6000  # 3 s
    grown = _simulate(lqg, 40, n, "commanded", x0)
    rate = math.log(grown[-1] / grown[-2001]) / 2000  # per step over the last second
    assert grown[-1] > 10 * grown[0]
    assert rate == pytest.approx(math.log(rho), rel=0.2)
    ideal = _simulate(lqg, 0, n, "commanded", x0)
    assert ideal[-1] < ideal[0]
    # the destabilising delay lies below 20 ms and is bracketed by a stable delay
    dd = ctl.destabilising_delay(lqg, delays=(0.0, 0.005, 0.01, 0.02), resolution=0.0005)
    lo, hi = dd["bracket_s"]
    assert dd["destabilising_delay_s"] == hi and hi <= 0.02
    assert ctl.delayed_spectral_radius(lqg, hi) >= 1.0 > ctl.delayed_spectral_radius(lqg, lo)


def test_bisection_meets_the_budget_and_a_slightly_smaller_R_exceeds_it(pm):
    budget = E.EffortBudget(peak_force_n=10.0, duration=2.0, robustness_roads=(), rtol=0.02)
    prob = E.effort_problem(pm, budget)
    ch = E.choose_R(prob)
    assert ch.binding == "budget" and ch.R == ch.R_budget
    assert ch.R / ch.R_over_budget <= 1.02 + 1e-12
    assert ch.effort["peak_force_n"] <= 10.0 < ch.effort_over_budget["peak_force_n"]
    assert ch.effort["peak_force_n"] > 9.5  # within the tolerance: peak force ~ R^-1/2
    assert ch.robustness["linear_stable_at_delay"]
    # effort falls monotonically with R over every R the search evaluated
    eff = prob.efforts
    Rs = sorted(eff)
    f = [eff[r]["peak_force_n"] for r in Rs]
    assert all(a >= b for a, b in itertools.pairwise(f)), list(zip(Rs, f))
    js = ch.to_json()
    json.dumps(js, allow_nan=False)  # diverged efforts are null, not Infinity
    assert js["R_per_N2"] == ch.R and js["binding"] == "budget"


def test_robustness_raises_R_when_the_budget_design_fails_the_delay(pm):
    """A loose budget (200 N) lets R fall until the 40 ms delay destabilises the loop: the
    rule raises R to the smallest R (within rtol) whose delayed loop is stable."""
    budget = E.EffortBudget(
        peak_force_n=200.0, duration=1.5, delay=0.04, robustness_roads=(), rtol=0.1
    )
    prob = E.effort_problem(pm, budget)
    ch = E.choose_R(prob)
    assert ch.binding == "robustness" and ch.R > ch.R_budget
    assert ch.robustness["robust"] and not ch.robustness_at_R_budget["robust"]
    assert ch.effort["peak_force_n"] <= 200.0
    failed = [e["R"] for e in ch.log if e["test"] == "robustness" and not e["pass"]]
    assert max(failed) < ch.R <= 1.1 * max(failed) * (1 + 1e-12)


def test_budget_and_flags_are_checked():
    with pytest.raises(ValueError, match="needs a peak force"):
        E.EffortBudget(peak_force_n=None, mean_power_w=None)
    with pytest.raises(ValueError, match="peak force must be > 0"):
        E.EffortBudget(peak_force_n=-1.0)
    with pytest.raises(ValueError, match=r"road must be one of A, B, .*H, bump, got 'Q'"):
        E.EffortBudget(robustness_roads=("Q",))
    assert E.EffortBudget().meets({"diverged": True}) is False
    power = E.EffortBudget(peak_force_n=None, mean_power_w=0.1)
    run = {"diverged": False, "peak_force_n": 1e3, "mean_abs_power_w": 0.05}
    assert power.meets(run) and not power.meets({**run, "mean_abs_power_w": 0.2})
    both = E.EffortBudget(peak_force_n=30.0, mean_power_w=0.1)
    assert not both.meets(run) and both.meets({**run, "peak_force_n": 29.0})


@pytest.mark.parametrize(
    "argv, match",
    [
        (["study", "sweep-effort", "--passenger", "nobody"], "unknown passenger preset 'nobody'"),
        (["study", "sweep-effort", "--R-values", "1e-4,-1"], "--R-values must be > 0"),
        (
            ["study", "sweep-effort", "--effort-budget-n", "-5"],
            "--effort-budget-n must be a finite number >= 0 N",
        ),
        (["study", "sweep-effort", "--effort-budget-n", "0"], "needs --effort-budget-w"),
        (
            ["study", "sweep-effort", "--max-delay-ms", "0"],
            "--max-delay-ms must be a finite number > 0 ms and <= 500 ms",
        ),
        (
            ["study", "control", "--delay-ms", "-1"],
            "--delay-ms must be a finite number >= 0 ms and <= 500 ms",
        ),
        (
            ["study", "control", "--effort-budget-w", "0"],
            "--effort-budget-w must be a finite number > 0 W",
        ),
        (["study", "control", "--robustness-roads", "A,Q"], "--robustness-roads must be"),
    ],
)
def test_bad_effort_flags_exit_2_with_one_line(tmp_path, capsys, argv, match):
    assert cli.main([*argv, "--out", str(tmp_path / "o")]) == 2
    err = [ln for ln in capsys.readouterr().err.strip().splitlines() if ln.strip()]
    assert len(err) == 1 and match in err[0], err
    assert not (tmp_path / "o").exists()


def test_sweep_effort_checks_out_before_any_run(monkeypatch, capsys):
    def must_not_run(*a, **k):
        raise AssertionError("computed before checking --out")

    monkeypatch.setattr(E, "effort_sweep", must_not_run)
    assert cli.main(["study", "sweep-effort", "--out", "/dev/null"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--out /dev/null" in err[0], err


def test_sweep_effort_writes_json_csv_png_that_agree(tmp_path, capsys):
    out = tmp_path / "s"
    rc = cli.main(
        [
            "study",
            "sweep-effort",
            "--passenger",
            DEFAULT_PRESET,
            "--R-values",
            "3e-6,1e-4",
            "--duration",
            "1.5",
            "--max-delay-ms",
            "20",
            "--out",
            str(out),
        ]
    )
    assert rc == 0
    res = json.loads((out / "sweep_effort.json").read_text())
    assert set(res) >= {"presets", "budget", "R_values", "delays_s", "versions", "parameters"}
    assert res["budget"]["peak_force_n"] == E.DEFAULT_PEAK_FORCE_N
    assert res["budget"]["assumed_delay_s"] == E.ASSUMED_DELAY_S
    rows = res["presets"][DEFAULT_PRESET]["rows"]
    assert [r["R_per_N2"] for r in rows] == [3e-6, 1e-4]
    for r in rows:
        assert set(r) >= {
            "arc_reduction_pct",
            "iso_a_w_z_change_pct",
            "peak_force_n",
            "mean_abs_power_w",
            "destabilising_delay_s",
            "meets_budget",
        }
    # the small-R design is the aggressive one: more force, and it loses stability within
    # the 20 ms scan; Table 18's stays stable over it
    assert rows[0]["peak_force_max_n"] > rows[1]["peak_force_max_n"]
    assert rows[0]["destabilising_delay_s"] is not None and rows[1]["destabilising_delay_s"] is None
    typed = E.EffortSweepResult.from_json((out / "sweep_effort.json").read_text())
    assert typed.to_dict() == res and E.EffortSweepResult.from_json(typed.to_json()) == typed
    assert typed.rows() == rows
    back = E.read_effort_csv((out / "sweep_effort.csv").read_text())
    assert len(back) == len(rows)
    for r, b in zip(rows, back):
        for key, _ in E.CSV_COLUMNS:
            want = E.row_value(r, key)
            assert b[key] == want, key
    assert (out / "sweep_effort.png").stat().st_size > 10_000
    assert (out / "manifest.json").exists()
