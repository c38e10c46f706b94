"""Standards at their thresholds (Table 16): root finder, homogeneity, end to end, CLI."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from ridecomfort_mj.metrics import iso2631, vdi2057
from ridecomfort_mj.studies import standards

SHORT = standards.StandardsParameters(duration=3.0)


@pytest.mark.parametrize("p", [1.0, 0.8, 1.3, 2.0])
def test_find_threshold_power_laws(p):
    """metric = c s^p: the root of log(metric/thr) is log s* = log(thr/c)/p."""
    c, thr = 0.37, 1.2
    calls = []

    def f(x):
        calls.append(x)
        return math.log(c * math.exp(p * x) / thr)

    x, fx, n = standards.find_threshold(f, tol=1e-4, max_evaluations=20)
    assert x == pytest.approx(math.log(thr / c) / p, abs=2e-4)
    assert abs(fx) <= 1e-4 and n == len(calls)
    if p == 1.0:
        assert n == 2  # degree-1 homogeneity: f(0), then exact


def test_find_threshold_gives_up_with_a_message():
    with pytest.raises(RuntimeError, match="no convergence after 5 evaluations"):
        standards.find_threshold(lambda x: 1.0 + 0.0 * x, tol=1e-3, max_evaluations=5)


def test_readings_are_homogeneous_of_degree_one():
    """Every form (Eq. 75, 77, 79, ISO a_v, BS r.m.s., guideline K) scales with the amplitude."""
    rng = np.random.default_rng(0)
    t = np.arange(4000) * 1e-3
    acc = np.column_stack(
        [
            np.sin(2 * np.pi * 1.5 * t),
            0.3 * rng.normal(size=t.size),
            np.sin(2 * np.pi * 5.0 * t) + 0.2 * rng.normal(size=t.size),
        ]
    )
    r1 = standards.readings(t, acc)
    r3 = standards.readings(t, 3.0 * acc)
    for v in standards.VARIANTS:
        for s in standards.STANDARDS:
            assert r3[v][s]["value"] == pytest.approx(3.0 * r1[v][s]["value"], rel=1e-9), (v, s)


def test_vdi_form_picks_the_reading_of_eq79():
    """The dissertation variant's VDI value is the chosen reading of Eq. 79; both are
    recorded, tied by K_spectral = K_line_sum · √Δf with Δf = 1/T."""
    rng = np.random.default_rng(2)
    t = np.arange(5000) * 1e-3
    acc = rng.normal(size=(t.size, 3))
    spec = standards.readings(t, acc)
    lsum = standards.readings(t, acc, vdi_form="line_sum")
    forms = spec["dissertation_vdi_forms"]
    assert spec["dissertation"]["VDI2057"]["value"] == forms["spectral"]
    assert lsum["dissertation"]["VDI2057"]["value"] == forms["line_sum"]
    assert forms["spectral"] == pytest.approx(forms["line_sum"] * math.sqrt(1.0 / 5.0), rel=1e-9)


def test_guideline_k_of_a_sinusoid():
    """Old VDI 2057: a 5 Hz sinusoid of amplitude A gives K = 20 A / sqrt 2 (4-8 Hz band)."""
    t = np.arange(10000) * 1e-3
    acc = np.zeros((t.size, 3))
    acc[:, 2] = 0.5 * np.sin(2 * np.pi * 5.0 * t)
    K = standards.readings(t, acc)["standard"]["VDI2057"]["value"]
    assert K == pytest.approx(20 * 0.5 / math.sqrt(2), rel=1e-6)


def test_interpretations_follow_tables_14_and_15():
    assert standards.interpret("ISO2631", 1.2) == "uncomfortable"
    assert standards.interpret("BS6841", 0.9) == " / ".join(iso2631.comfort_reactions(0.9))
    assert (
        standards.interpret("VDI2057", 3.9)
        == vdi2057.interpret_k(3.9)
        == 'Oscillations feel "strong"'
    )


def test_end_to_end_each_standard_reaches_its_threshold(tmp_path):
    res = standards.run(2, out=tmp_path, params=SHORT, backend="serial")
    d = res.to_dict()
    assert standards.StandardsResult.from_json(res.to_json()) == res
    assert not d["failed_runs"] and d["n_used"] == 2
    for road in d["per_road"]:
        scales = {}
        for std, rec in road["thresholds"].items():
            got = rec["readings"]["dissertation"][std]["value"]
            assert got == pytest.approx(standards.THRESHOLDS[std], rel=SHORT.rtol)
            assert rec["car_runs"] <= 4  # near-homogeneous metrics converge in a few runs
            assert rec["arc_eq84"] > 0
            scales[std] = rec["psd_scale"]
        # rougher road for the standard that reads lower on this seat at equal roughness
        base = road["base"]["dissertation"]
        ratio = base["ISO2631"]["value"] / base["BS6841"]["value"]
        assert scales["ISO2631"] / scales["BS6841"] == pytest.approx(ratio**-2, rel=0.05)
    row = d["rows"]["ISO2631"]
    assert row["readings"]["ISO2631"]["mean"] == pytest.approx(1.2, rel=SHORT.rtol)
    assert set(row["readings"]) == set(standards.STANDARDS)
    md = standards.markdown(d)
    assert md.count("\n|") >= 5 and "ISO 2631 a_net ≈ 1.2 m/s²" in md


def test_parameter_validation():
    with pytest.raises(ValueError, match="variant must be one of dissertation, standard"):
        standards.StandardsParameters(variant="iso").validate()
    with pytest.raises(ValueError, match="vdi_form must be one of spectral, line_sum, got 'sum'"):
        standards.StandardsParameters(vdi_form="sum").validate()
    with pytest.raises(ValueError, match="rtol"):
        standards.StandardsParameters(rtol=0.5).validate()
    with pytest.raises(ValueError, match="duration must be"):
        standards.StandardsParameters(duration=-1).validate()


def test_cli(tmp_path, capsys):
    from ridecomfort_mj import cli

    rc = cli.main(
        [
            "study",
            "standards",
            "--runs",
            "1",
            "--duration",
            "2",
            "--out",
            str(tmp_path),
            "--serial",
            "--no-progress",
            "--no-arc",
            "--variant",
            "standard",
        ]
    )
    assert rc == 0
    d = json.loads((tmp_path / "standards.json").read_text())
    assert d["variant"] == "standard" and d["parameters"]["arc"] is False
    assert "VDI 2057:1987 K ≈ 4" in (tmp_path / "standards.md").read_text()
    assert "1 roads computed" in capsys.readouterr().out
