"""``ridecomfort bench`` and the interleaved twin timing behind it."""

from __future__ import annotations

import json

import pytest

from ridecomfort_mj import passenger
from ridecomfort_mj.cli import main
from ridecomfort_mj.studies import benchmark, throughput
from ridecomfort_mj.studies import timestep as timestep_check
from ridecomfort_mj.vehicle import native


def test_twins_are_interleaved_and_alternate_their_order(monkeypatch):
    calls = []
    twins = [
        benchmark.Twin(
            model=benchmark.vehicle.load_model(scene=False),
            label=name,
            run=lambda n=name: calls.append(f"{n}.run"),
            bare=lambda n=name: calls.append(f"{n}.bare"),
            sim_seconds=1.0,
            build_s=0.0,
            extra={},
        )
        for name in ("a", "b")
    ]
    benchmark.measure_twins(twins, 3)
    assert calls == [
        "a.run",
        "a.bare",
        "b.run",
        "b.bare",
        "a.bare",
        "a.run",
        "b.bare",
        "b.run",
        "a.run",
        "a.bare",
        "b.run",
        "b.bare",
    ]


def test_ratio_is_best_over_best_and_spread_is_of_per_round_ratios(monkeypatch):
    # scripted wall times (s): run, bare per round (round 1 is bare first)
    times = iter([2.0, 1.0, 1.0, 3.0, 4.0, 2.0, 1.0, 2.5, 1.2, 1.0])
    monkeypatch.setattr(benchmark, "_timed", lambda fn: next(times))
    tw = benchmark.Twin(
        model=benchmark.vehicle.load_model(scene=False),
        label="x",
        run=lambda: None,
        bare=lambda: None,
        sim_seconds=10.0,
        build_s=0.0,
        extra={"tyre_path": "native"},
    )
    (row,) = benchmark.measure_twins([tw], 5)
    runs, bares = [2.0, 3.0, 4.0, 2.5, 1.2], [1.0, 1.0, 2.0, 1.0, 1.0]
    ratios = sorted(r / b for r, b in zip(runs, bares))
    assert row["run_wall_s"] == 1.2 and row["bare_mj_step_wall_s"] == 1.0
    assert row["run_over_bare"] == pytest.approx(1.2)
    assert row["run_over_bare_min"] == pytest.approx(ratios[0])
    assert row["run_over_bare_median"] == pytest.approx(ratios[2])
    assert row["run_over_bare_max"] == pytest.approx(ratios[-1])
    assert row["run_over_bare_spread"] == pytest.approx((ratios[-1] - ratios[0]) / ratios[2])
    assert row["real_time_factor"] == pytest.approx(10.0 / 1.2)
    assert set(benchmark.ROW_KEYS) | set(benchmark.SPREAD_KEYS) <= set(row)


def test_bench_refuses_fewer_than_five_rounds(capsys):
    assert main(["bench", "--repeat", "4", "--out", "/tmp/x"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err[-1].startswith("ridecomfort bench: error: --repeat must be a finite number >= 5")


def test_bench_writes_its_documented_keys(tmp_path, capsys):
    assert main(["bench", "--duration", "0.05", "--no-throughput", "--out", str(tmp_path)]) == 0
    res = json.loads((tmp_path / "bench.json").read_text())
    assert res["schema"] == benchmark.SCHEMA
    for k in ("machine_before", "machine_after"):
        assert set(res[k]) >= {
            "cpu_model",
            "logical_cpus",
            "usable_cpus",
            "load_average_1_5_15_min",
            "threads_per_run",
        }
    rows = res["rows"]
    paths = {r["model"]: r.get("tyre_path") for r in rows}
    expected = {"python"} | ({"native"} if native.library() is not None else set())
    assert {p for m, p in paths.items() if m.startswith("car alone")} == expected
    assert {p for m, p in paths.items() if m.startswith("scene")} == expected
    assert any("closed-loop" in r["model"] for r in rows)
    assert {r["stepper"] for r in rows if r["model"].startswith("passenger")} == {"rk4", "etd"}
    PASSENGER = "passenger (driven seat track)"
    # issue 21: one row per stepper for the passenger, the closed loop and the scene, each
    # with the error against RK4 at h / 8 (the scene has no ETD: docs/speed.md 6c)
    steps = {
        kind: {(r["stepper"], r["timestep_s"]) for r in rows if r["model"].startswith(kind)}
        for kind in (PASSENGER, "closed loop (active seat)", "scene (car + passenger), RK4")
    }
    assert steps[PASSENGER] >= {("rk4", 5e-4), ("rk4", 1e-3), ("etd", 1e-3), ("etd", 2e-3)}
    assert steps["closed loop (active seat)"] == {
        ("rk4", 5e-4),
        ("rk4", 1e-3),
        ("etd", 1e-3),
        ("etd", 2e-3),
    }
    assert steps["scene (car + passenger), RK4"] == {("rk4", 5e-4), ("rk4", 1e-3)}
    for r in rows:
        if r["model"].startswith((PASSENGER, "closed loop (", "scene (car + passenger), RK4")):
            assert r["error_vs_reference_pct"] is not None, r["model"]
            assert r["run_over_bare"] > 0 and r["rtf"] > 0
    for r in rows:
        assert set(benchmark.ROW_KEYS) | set(benchmark.STEPPER_KEYS) <= set(r), r["model"]
        assert r["real_time_factor"] > 0 and r["bare_real_time_factor"] > 0
        if r["interleaved"]:
            assert r["repeats"] == 5 and r["run_over_bare_min"] <= r["run_over_bare_max"]
    if native.library() is not None:
        assert set(res["native_over_python_speedup"]) == {"car alone", "scene"}
    out = capsys.readouterr().out
    assert "run/bare" in out and "load average" in out


@pytest.mark.skipif(native.library() is None, reason="no C compiler")
def test_scene_batch_throughput_keys():
    g = throughput.scene_rollout_gain(duration=0.2, batch=2, nthread=2, repeat=1)
    assert g["batch"] == 2 and g["threads"] == 2 and g["repeats"] == 1
    for k in ("run_scenes_1_thread_s", "run_scenes_2_threads_s", "run_scene_each_s"):
        assert g[k] > 0
    assert g["thread_speedup"] == pytest.approx(
        g["run_scenes_1_thread_s"] / g["run_scenes_2_threads_s"]
    )


def test_passenger_rows_one_per_stepper_with_the_error_against_the_reference():
    twins = benchmark.passenger_twins(0.3)
    p = passenger.passenger_preset()
    h0 = passenger.passenger_timestep(p)  # the default passenger's step (its step rule's)
    h_margin = passenger.passenger_timestep(p, rule="margin")  # row skipped where it is h0
    assert (h0, h_margin) == (1e-3, 5e-4)  # the default rule's step and the previous one's
    assert [(t.extra["stepper"], t.extra["timestep_s"]) for t in twins] == [
        ("rk4", h0),
        *([("rk4", h_margin)] if h_margin != h0 else []),
        ("etd", 1e-3),
        ("etd", 2e-3),
    ]
    rows = benchmark.measure_twins(twins, 1)
    for r in rows:
        assert set(benchmark.ROW_KEYS) | set(benchmark.STEPPER_KEYS) <= set(r)
        assert r["rtf"] == r["real_time_factor"]
        # the rough ride: every stepper within the accept bound of RK4 at h / 8
        assert 0 <= r["error_vs_reference_pct"] <= 100 * timestep_check.ETD_TOLERANCE
        assert r["reference_timestep_s"] == pytest.approx(r["timestep_s"] / 8)
    # every row is timed against the same bare RK4 twin (at the model's step)
    assert all(t.bare is twins[0].bare for t in twins)


def test_closed_loop_and_scene_rows_one_per_stepper_with_the_error_against_the_reference():
    """bench.json's issue-21 contract for the closed loop and the scene: one row per
    stepper with stepper, timestep_s, rtf, run_over_bare and error_vs_reference_pct
    (against RK4 at h / 8 on the same input), every row timed against one bare twin."""
    cl = benchmark.closed_loop_stepper_twins(0.3)
    sc = benchmark.scene_stepper_twins(0.3)
    assert [(t.extra["stepper"], t.extra["timestep_s"]) for t in cl] == [
        ("rk4", 1e-3),
        ("rk4", 5e-4),
        ("etd", 1e-3),
        ("etd", 2e-3),
    ]
    assert [(t.extra["stepper"], t.extra["timestep_s"]) for t in sc] == [
        ("rk4", 1e-3),
        ("rk4", 5e-4),
    ]
    for twins in (cl, sc):
        assert all(t.bare is twins[0].bare for t in twins)
        for r in benchmark.measure_twins(twins, 1):
            assert {"stepper", "timestep_s", "rtf", "run_over_bare"} <= set(r)
            assert r["rtf"] == r["real_time_factor"] > 0
            assert 0 <= r["error_vs_reference_pct"] <= 100 * timestep_check.ETD_TOLERANCE
            assert r["reference_timestep_s"] == pytest.approx(r["timestep_s"] / 8)
