"""``ridecomfort metrics`` end to end on generated CSV files."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from ridecomfort_mj import cli
from ridecomfort_mj.metrics.weighting import analog_response

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def write_csv(path, fs=500.0, T=20.0, A=0.8, f=5.0):
    t = np.arange(int(T * fs)) / fs
    az = 9.81 + A * np.sin(2 * np.pi * f * t)  # with gravity, as an accelerometer reads it
    ax = 0.2 * np.sin(2 * np.pi * 1.25 * t)
    ay = 0.1 * np.sin(2 * np.pi * 2.0 * t)
    with open(path, "w") as fh:
        fh.write("t,ax,ay,az\n")
        for row in zip(t, ax, ay, az):
            fh.write(",".join(f"{v:.7f}" for v in row) + "\n")


def test_metrics_command_end_to_end(tmp_path):
    csv = tmp_path / "ride.csv"
    out = tmp_path / "out"
    write_csv(csv)
    assert cli.main(["metrics", str(csv), "--out", str(out)]) == 0
    m = json.loads((out / "metrics.json").read_text())
    for axis in ("ax", "ay", "az"):
        for key in ("a_w_rms", "vdv", "mtvv", "crest_factor"):
            assert m["per_axis"][axis][key] > 0
    for key in (
        "a_v_comfort",
        "a_v_health",
        "comfort_reaction",
        "bs6841_vdv",
        "vdi2057_k",
        "absorbed_power_w",
        "msdv",
    ):
        assert key in m
    wk = abs(analog_response("Wk", 5.0))
    assert m["per_axis"]["az"]["a_w_rms"] == pytest.approx(wk * 0.8 / math.sqrt(2), rel=1e-2)
    assert m["vdi2057_k"] == pytest.approx(20 * 0.8 / math.sqrt(2), rel=1e-3)
    assert m["a_v_health"] > m["a_v_comfort"]  # the 1.4 factors on x and y
    # A(8) over the default 8 h is k a_w (Directive 2002/44/EC Annex B): z governs here
    d = m["daily_exposure"]
    assert d["a8_per_axis"]["z"] == pytest.approx(m["per_axis"]["az"]["a_w_rms"])
    assert d["a8_per_axis"]["x"] == pytest.approx(1.4 * m["per_axis"]["ax"]["a_w_rms"])
    assert d["a8_axis"] == "z" and d["a8_status"] == "above the action value"
    s = m["iso2631_5"]
    assert s["edition"] == "ISO 2631-5:2018" and s["S_ed_mpa"] > 0 and s["risk_factor_R"] > 0
    assert s["n_peaks"] in (100, 101)  # 5 Hz for 20 s, gravity removed: one peak a period
    assert m["produced_by"]["parameters"]["exposure_hours"] == 8.0
    assert m["record"]["fs_hz"] == pytest.approx(500.0)
    for name in m["plots"]:
        assert (out / name).read_bytes()[:8] == PNG_MAGIC
    assert sorted(p.name for p in out.iterdir()) == [
        "manifest.json",
        "metrics.json",
        "running_rms.png",
        "signals.png",
        "spectra.png",
    ]


def test_metrics_exposure_hours_scales_a8_and_spinal_dose(tmp_path):
    """A(8) ~ sqrt(T), the ISO 2631-5 daily dose ~ T^(1/6), S_ed ~ daily dose."""
    csv = tmp_path / "ride.csv"
    write_csv(csv, T=5.0)
    got = {}
    for h in (2.0, 8.0):
        out = tmp_path / f"o{h}"
        argv = ["metrics", str(csv), "--out", str(out), "--no-plots", "--exposure-hours", str(h)]
        assert cli.main(argv) == 0
        got[h] = json.loads((out / "metrics.json").read_text())
    assert got[8.0]["daily_exposure"]["a8"] == pytest.approx(2 * got[2.0]["daily_exposure"]["a8"])
    r = got[8.0]["iso2631_5"]["daily_dose_D_zd"] / got[2.0]["iso2631_5"]["daily_dose_D_zd"]
    assert r == pytest.approx(4 ** (1 / 6))
    assert got[8.0]["iso2631_5"]["S_ed_mpa"] / got[2.0]["iso2631_5"]["S_ed_mpa"] == pytest.approx(r)


def test_metrics_command_bad_input_exits_2_with_one_line(tmp_path, capsys):
    bad = tmp_path / "bad.csv"
    bad.write_text("t,az\n0,1\n0.001,oops\n")
    assert cli.main(["metrics", str(bad), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "line 3" in err and "oops" in err
    assert not (tmp_path / "o" / "metrics.json").exists()
    assert cli.main(["metrics", str(tmp_path / "missing.csv"), "--out", str(tmp_path / "o")]) == 2
    assert "no such file" in capsys.readouterr().err


def test_metrics_command_low_rate_and_f_max(tmp_path, capsys):
    csv = tmp_path / "slow.csv"
    write_csv(csv, fs=100.0, T=10.0)
    assert cli.main(["metrics", str(csv), "--out", str(tmp_path / "a"), "--no-plots"]) == 2
    assert "--f-max" in capsys.readouterr().err
    assert (
        cli.main(["metrics", str(csv), "--out", str(tmp_path / "b"), "--no-plots", "--f-max", "40"])
        == 0
    )
    m = json.loads((tmp_path / "b" / "metrics.json").read_text())
    assert m["record"]["f_max_hz"] == 40.0 and "plots" not in m
