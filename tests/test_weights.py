"""The ARC weight study (Section 4.2.2): backends agree, physics of the weights, CLI, failures.

The stepper (ETD / RK4 choice) and the one-process batches: tests/test_weights_batch.py."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest

from ridecomfort_mj.metrics import arc
from ridecomfort_mj.studies import runner, weights

#: RK4 (the stepper of before): these tests are about the study, not the stepper
SHORT = weights.WeightsParameters(duration=2.0, stepper="rk4")


def test_same_seed_same_results_serial_batch_processes_dask(tmp_path, monkeypatch):
    """Identical per-run energies on 1 process (one by one and batched), 2 processes and a
    real local Dask cluster; a cluster whose workers run other code is refused."""
    from distributed import LocalCluster

    a = weights.run(3, out=tmp_path / "serial", params=SHORT, backend="serial")
    b = weights.run(3, out=tmp_path / "procs", params=SHORT, backend="processes", workers=2)
    e = weights.run(3, out=tmp_path / "batch", params=SHORT)  # the default: batch
    with LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None
    ) as cluster:
        c = weights.run(3, out=tmp_path / "dask", params=SHORT, scheduler=cluster.scheduler_address)
        with monkeypatch.context() as mp:
            mp.setattr(runner, "code_version", lambda: "0.1.0+notthesame")
            with pytest.raises(runner.StudyInputError, match="other ridecomfort_mj code"):
                weights.run(
                    1, out=tmp_path / "dask2", params=SHORT, scheduler=cluster.scheduler_address
                )
    assert c.provenance["backend"] == "dask" and c.provenance["workers"] == 2
    assert e.provenance["backend"] == "batch"
    for other in (b, c, e):
        assert other.per_run == a.per_run  # bit-identical energies and weights
        assert other.mean == a.mean and other.std == a.std
    assert a.complete and not a.failed_runs and a.n_used == 3


def test_weights_follow_eq83_and_table17_layout(tmp_path):
    d = weights.run(2, out=tmp_path, params=SHORT, backend="serial")
    assert d.terms == list(arc.ARC_TERMS_9)
    for key in ("mean", "std", "cv_pct"):
        assert len(getattr(d, key)) == 9
    assert sum(d.min_energy_term_counts.values()) == 2
    for r in d.per_run:
        e, w = r["energies"], r["weights"]
        k = r["min_energy_term"]
        assert w[k] == 1.0 and min(w.values()) == 1.0
        for name in arc.ARC_TERMS_9:  # Eq. 83: w_i = E_i / min E
            assert w[name] == pytest.approx(e[name] / e[k], rel=1e-12)
    assert d.parameters["speed"] == 25.0 and d.parameters["seat"] == "rr"
    assert d.provenance["seed"] == 0 and "mujoco" in d.versions


def test_energies_scale_with_road_psd_in_the_small_motion_regime(tmp_path):
    """Small road amplitudes (seat contacts stay closed): the model is linear, q* ∝ road
    amplitude, so E* ∝ G_d(n0) and the Eq. 83 weights do not depend on the roughness.
    4x the PSD (one ISO class, here from A/25 to A/6) -> 4x every energy."""
    seed = runner.run_seed(0, 0)
    lo = dataclasses.replace(SHORT, road_class="A", psd_scale=0.04)
    r1 = weights.weights_run(dataclasses.asdict(lo), 0, seed)
    r4 = weights.weights_run(dataclasses.asdict(dataclasses.replace(lo, psd_scale=0.16)), 0, seed)
    for k in arc.ARC_TERMS_9:
        # tolerance: measured within 4 % (the road fade-in and tyre slip are not exactly
        # linear); at class B -> C the ratios reach 0.84-4.8 (contacts open), see docs/studies.md
        assert r4["energies"][k] / r1["energies"][k] == pytest.approx(4.0, rel=0.05), k
        assert r4["weights"][k] == pytest.approx(r1["weights"][k], rel=0.05), k


def test_scaled_road_is_the_class_road_times_sqrt_scale():
    from ridecomfort_mj import road

    base = road.iso8608("B", 80.0, seed=3)
    s = weights.scaled_iso8608("B", 80.0, seed=3, psd_scale=4.0)
    assert np.allclose(s.z_left, 2.0 * base.z_left) and np.allclose(s.z_right, 2.0 * base.z_right)
    assert "class C" in s.name  # 4 x class B mean = class C mean (ISO 8608 Table 1)


@pytest.mark.parametrize("backend", ["serial", "batch"])
def test_forced_divergence_is_reported_not_averaged(tmp_path, monkeypatch, backend):
    """A run whose passenger signals blow up (NaN injected; one by one or batched) fails with
    its index and parameters named; the statistics use the other runs and say so."""
    from ridecomfort_mj import scene

    bad_seed = runner.run_seed(0, 1)
    real = scene.run_one_way

    def blowing_up(pm, car, seat="rr", **kw):
        dr = real(pm, car, seat, **kw)
        if car.road_name.endswith(f"seed {bad_seed}"):
            dr.signals["L4L5_shear"][len(dr.t) // 2] = np.nan
        return dr

    monkeypatch.setattr(scene, "run_one_way", blowing_up)
    d = weights.run(3, out=tmp_path, params=SHORT, backend=backend)
    assert [f["index"] for f in d.failed_runs] == [1]
    msg = d.failed_runs[0]["error"]
    assert (
        "run 1" in msg
        and "DivergenceError" in msg
        and "L4L5_shear" in msg
        and '"duration":2.0' in msg
    )
    assert d.n_used == 2 and "not averaged" in d.note and d.exit_code == 1
    assert sum(d.min_energy_term_counts.values()) == 2


def test_runaway_deflection_is_a_divergence(tmp_path, monkeypatch):
    monkeypatch.setattr(weights, "DEFLECTION_LIMITS", {"axial": 1e-6, "shear": 1.0, "rotary": 10.0})
    d = weights.run(1, out=tmp_path, params=SHORT, backend="serial")
    assert d.n_used == 0 and "runaway disc deflection" in d.failed_runs[0]["error"]
    assert d.mean[0] is None
    assert d.plot(tmp_path) == []  # nothing to draw
    assert weights.WeightsResult.from_json(d.to_json()) == d  # None statistics round-trip


@pytest.mark.parametrize(
    "kw, match",
    [
        ({"speed": -1.0}, "speed must be"),
        ({"duration": 0.1}, "duration must be"),
        ({"road_class": "Z"}, "road class must be one of A, B"),
        ({"seat": "back"}, "seat must be one of"),
        ({"psd_scale": 0.0}, "psd_scale must be"),
        ({"stepper": "euler"}, "stepper must be one of auto, rk4, etd"),
        ({"timestep": 0.0}, "timestep must be"),
    ],
)
def test_parameter_validation(kw, match):
    with pytest.raises(ValueError, match=match):
        weights.WeightsParameters(**kw).validate()


def test_cli_end_to_end_and_resume(tmp_path, capsys):
    from ridecomfort_mj import cli

    argv = [
        "study",
        "weights",
        "--runs",
        "2",
        "--duration",
        "2",
        "--out",
        str(tmp_path),
        "--serial",
        "--stepper",
        "rk4",
        "--no-progress",
    ]
    assert cli.main(argv) == 0
    d = json.loads((tmp_path / "weights.json").read_text())
    for key in (
        "terms",
        "mean",
        "std",
        "cv_pct",
        "min_energy_term_counts",
        "parameters",
        "seed",
        "versions",
        "failed_runs",
    ):
        assert key in d
    assert (tmp_path / "weights.png").stat().st_size > 1000
    assert "2 runs computed, 0 reused" in capsys.readouterr().out
    assert cli.main(argv) == 0
    assert "0 runs computed, 2 reused" in capsys.readouterr().out
    assert cli.main(["study", "weights", "--runs", "0", "--out", str(tmp_path)]) == 2
    assert (
        cli.main(["study", "weights", "--runs", "2", "--out", str(tmp_path), "--workers", "0"]) == 2
    )


@pytest.mark.slow
def test_hundred_roads_two_workers(tmp_path):
    d = weights.run(100, out=tmp_path, backend="processes", workers=2)
    assert d.n_used == 100
