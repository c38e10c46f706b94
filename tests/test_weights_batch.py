"""The weight study's passenger stepper (ETD where its check passes, else RK4) and its
one-process batches (cars through ``vehicle.run_many``); the typed WeightsResult."""

from __future__ import annotations

import dataclasses
import json

import pytest

from ridecomfort_mj import output, vehicle
from ridecomfort_mj.errors import DivergenceError
from ridecomfort_mj.metrics import arc
from ridecomfort_mj.studies import runner, weights

RK4 = weights.WeightsParameters(duration=2.0, stepper="rk4")
ETD = dataclasses.replace(RK4, stepper="etd")
#: The keys of weights.json on main before the typed result (a 3-run study, 2 s runs).
KEYS_BEFORE = set(
    """command complete conditions cv_pct energies_stats failed_runs mean
    min_energy_term_counts missing_runs n_runs n_used neck_deflection note parameter_files
    parameters per_run provenance q0 relative_to_L5S1_axial seed std terms versions
    wall_s_total weights_stats""".split()
)


def test_etd_weights_agree_with_rk4_and_never_share_run_files(tmp_path):
    """ETD at 2 ms against RK4 at the model's step, the same roads: every run's Eq. 83
    weights within the study's 0.3 % accept rule (measured <= 0.21 % on these 2 s runs,
    energies from t = 0); the runs are keyed by the stepper, so an RK4 call on the same
    folder computes its own runs instead of reusing the ETD ones."""
    e = weights.run(3, out=tmp_path, params=ETD)
    r = weights.run(3, out=tmp_path, params=RK4)
    assert e.stepper["stepper"] == "etd" and e.stepper["timestep_s"] == weights.ETD_TIMESTEP
    assert e.parameters["stepper"] == "etd" and r.parameters["stepper"] == "rk4"
    assert r.provenance["n_computed_this_call"] == 3 and r.provenance["n_reused"] == 0
    for a, b in zip(e.per_run, r.per_run):
        for k in arc.ARC_TERMS_9:
            assert a["weights"][k] == pytest.approx(b["weights"][k], rel=3e-3), k
            assert a["energies"][k] != b["energies"][k]  # another stepper, other numbers


def test_auto_takes_etd_on_class_b_and_rk4_on_class_e():
    """The check on the study's own road (class B: 0.058 % on ARC at 2 ms measured; class E:
    ETD 25 % off at 2 ms in docs/speed.md section 6) picks the stepper."""
    pb, rec_b = weights.resolve_stepper(weights.WeightsParameters(road_class="B"))
    assert (pb.stepper, pb.timestep) == ("etd", weights.ETD_TIMESTEP)
    assert rec_b["chosen_by"] == "check" and rec_b["check"]["passes"]
    assert rec_b["check"]["worst_change"] < 3e-3 and "class B" in rec_b["check"]["model"]
    pe, rec_e = weights.resolve_stepper(weights.WeightsParameters(road_class="E"))
    assert (pe.stepper, pe.timestep) == ("rk4", None) and rec_e["stepper"] == "rk4"
    assert not rec_e["check"]["passes"] and rec_e["check"]["worst_change"] > 3e-3
    # the stepper asked for explicitly is kept, its check recorded
    pf, rec_f = weights.resolve_stepper(weights.WeightsParameters(road_class="E", stepper="etd"))
    assert pf.stepper == "etd" and rec_f["chosen_by"] == "option"
    assert weights.resolve_stepper(RK4)[1]["check"] is None


def test_auto_is_not_a_run_stepper():
    with pytest.raises(runner.StudyInputError, match=r"resolved by weights\.run"):
        weights.weights_run(dataclasses.asdict(weights.WeightsParameters()), 0, 1)


def test_batch_resumes_and_falls_back_to_one_car_at_a_time(tmp_path, monkeypatch):
    """Interrupted after 2 runs and resumed, with a batch whose rollout fails: the cars are
    then made one by one, only the run whose car fails is failed (named), and the other
    runs equal the one-by-one study's bit for bit."""
    ref = weights.run(4, out=tmp_path / "ref", params=RK4, backend="serial")
    part = weights.run(4, out=tmp_path / "b", params=RK4, max_new_runs=2)
    assert len(part.per_run) == 2 and part.missing_runs == [2, 3] and not part.complete

    def failing_batch(*a, **k):
        raise DivergenceError("MuJoCo warning in a thread's data")

    bad = runner.run_seed(0, 3)
    real_car_run = weights.car_run

    def car_run(road, **kw):
        if road.name.endswith(f"seed {bad}"):
            raise DivergenceError("car diverged")
        return real_car_run(road, **kw)

    monkeypatch.setattr(vehicle, "run_many", failing_batch)
    monkeypatch.setattr(weights, "car_run", car_run)
    d = weights.run(4, out=tmp_path / "b", params=RK4)
    assert d.provenance["n_reused"] == 2 and d.provenance["n_computed_this_call"] == 2
    assert [f["index"] for f in d.failed_runs] == [3]
    assert "run 3" in d.failed_runs[0]["error"] and "car diverged" in d.failed_runs[0]["error"]
    assert d.per_run == ref.per_run[:3]


def test_result_round_trips_and_keeps_the_file_keys(tmp_path):
    r = weights.run(2, out=tmp_path, params=RK4)
    r = dataclasses.replace(r, command="ridecomfort study weights", parameter_files={})
    assert weights.WeightsResult.from_json(r.to_json()) == r
    assert weights.WeightsResult.field_units()["wall_s_total"] == "s"
    written = output.write(r, tmp_path, command=["ridecomfort"], staged=False, echo=None)
    assert written == ["weights.json", "weights.png"]
    d = json.loads((tmp_path / "weights.json").read_text())
    assert set(d) == KEYS_BEFORE | {"stepper"}
    assert (tmp_path / "runs").is_dir()  # the run files stay beside it (not staged)
    text = r.summary()
    assert text.splitlines()[0].split() == ["term", "mean", "std", "CV", "%", "min-E", "runs"]
    assert "L5S1_axial" in text and "2 runs computed, 0 reused" in text and "rk4" in text


def test_cli_runs_in_one_process_by_default(tmp_path, capsys):
    from ridecomfort_mj import cli

    argv = ["study", "weights", "--runs", "2", "--duration", "2", "--stepper", "rk4"]
    assert cli.main([*argv, "--no-progress", "--no-plots", "--out", str(tmp_path)]) == 0
    d = json.loads((tmp_path / "weights.json").read_text())
    assert d["provenance"]["backend"] == "batch" and d["stepper"]["stepper"] == "rk4"
    assert d["command"].startswith("ridecomfort") and not (tmp_path / "weights.png").exists()
    assert "backend batch" in capsys.readouterr().out


def test_throughput_times_the_one_process_batches(tmp_path):
    """bench's ``one_process`` entry: the default stepper's batch against given pool figures
    (here the RK4 study's own, so the mean weights differ by the stepper's error only)."""
    from ridecomfort_mj.studies import throughput

    rk4 = weights.run(2, out=tmp_path, seed=5, params=RK4)
    g = throughput.one_process_batches(
        2, duration=2.0, seed=5, pool_wall_s=rk4.wall_s_total, pool_mean=rk4.mean
    )
    assert g["stepper"] == "etd" and g["n_runs"] == 2 and g["wall_s"] > 0
    assert 0 < g["mean_weights_max_rel_diff"] < 3e-3 and g["speedup_over_pool"] > 0


def test_a_run_the_batch_did_not_foresee_is_made_on_its_own():
    seed = runner.run_seed(0, 0)
    fn = weights.BatchRuns(RK4, [])
    params = dataclasses.asdict(RK4)
    assert fn(params, 0, seed) == weights.weights_run(params, 0, seed) and fn.n_batches == 0
