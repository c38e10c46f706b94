"""Measured-data CSV reader (clear errors, fuzzed) and the all-metrics evaluation."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from ridecomfort_mj.metrics import measured
from ridecomfort_mj.metrics.weighting import analog_response


def csv_text(fs=200.0, T=2.0, cols=("ax", "az"), f=5.0, A=1.0, fmt="{:.6f}"):
    n = round(T * fs)
    lines = ["t," + ",".join(cols)]
    for k in range(n):
        t = k / fs
        vals = [A * math.sin(2 * math.pi * f * t + i) for i, _ in enumerate(cols)]
        lines.append(",".join(fmt.format(v) for v in [t, *vals]))
    return "\n".join(lines) + "\n"


# ---------------------------------------------------------------- valid input


def test_reads_a_valid_file(tmp_path):
    p = tmp_path / "rec.csv"
    p.write_text("# logger: test\n" + csv_text(cols=("AZ", "ax", "rx")))
    rec = measured.read_measured_csv(p)
    assert rec.fs == pytest.approx(200.0)
    assert sorted(rec.channels) == ["ax", "az", "rx"]
    assert rec.duration == pytest.approx(2.0)
    assert rec.source == str(p)


# ---------------------------------------------------------------- clear errors


@pytest.mark.parametrize(
    "text,pattern",
    [
        ("", "file is empty"),
        ("\n\n# only a comment\n", "file is empty"),
        ("t,az\n", r"only 0 data row\(s\)"),
        (
            "t,az,speed\n0,1,2\n",
            r"line 1: unknown column\(s\) \['speed'\]; valid columns: t, ax, ay, az, rx, ry, rz",
        ),
        ("ax,az\n0,1\n", "line 1: missing time column 't'"),
        ("t,rx\n0,1\n0.1,1\n", "line 1: no acceleration column"),
        ("t,az,az\n0,1,1\n", r"line 1: duplicate column\(s\) \['az'\]"),
        # ';' and tab separate as in `evaluate` (one reader); a mixed row is named by line
        ("t;az\n0;1\n0.001,2\n", "line 3: 1 field"),
        ("t,az\n0,1\n0.001,x1\n", "line 3, column 'az': cannot read 'x1' as a number"),
        ("t,az\n0,1\n0.001,nan\n", "line 3, column 'az': value 'nan' is not finite"),
        ("t,az\n0,1\n0.001,inf\n", "line 3, column 'az': value 'inf' is not finite"),
        ("t,az\n0,1\n0.001\n", r"line 3: 1 field\(s\), the header has 2"),
        ("t,az\n0,1\n0.001,1\n0.001,1\n", "line 4: time 0.001 s does not increase"),
        (
            "t,az\n0,1\n0.001,1\n0.002,1\n0.004,1\n0.005,1\n",
            "line 5: time step 0.002 s differs from the median step",
        ),
        (
            "t,az\n0,1\n0.1,1\n0.2,1\n",
            r"record is 0.3 s long \(3 samples\); at least 1 s is needed",
        ),
    ],
)
def test_clear_errors_with_line_numbers(text, pattern):
    with pytest.raises(ValueError, match=pattern):
        measured.parse_measured_csv(text)


def test_missing_file_and_binary_file(tmp_path):
    with pytest.raises(FileNotFoundError):
        measured.read_measured_csv(tmp_path / "nope.csv")
    p = tmp_path / "bin.csv"
    p.write_bytes(b"\xff\xfe\x00\x81garbage")
    with pytest.raises(ValueError, match="not a UTF-8 text file"):
        measured.read_measured_csv(p)


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.text(alphabet=st.sampled_from(list("t,axyzr0123456789.-+eE \n#;nainf")), max_size=300))
def test_fuzz_random_text_never_crashes(text):
    """Arbitrary text gives a record or a ValueError — never another exception."""
    try:
        rec = measured.parse_measured_csv(text)
    except ValueError as exc:
        assert str(exc)
    else:
        assert rec.t.size >= 2 and rec.duration >= 1.0 and rec.channels


@settings(max_examples=150, deadline=None)
@given(
    row=st.integers(min_value=0, max_value=199),
    col=st.integers(min_value=0, max_value=2),
    junk=st.sampled_from(["", "abc", "nan", "-inf", "1e999", "1,2", "  ", "0x10"]),
)
def test_fuzz_corrupted_cell_reports_its_line(row, col, junk):
    """One corrupted cell in a valid file: ValueError naming the line of that cell."""
    lines = csv_text(fs=100.0, T=2.0, cols=("ax", "az")).splitlines()
    cells = lines[row + 1].split(",")
    cells[col] = junk
    lines[row + 1] = ",".join(cells)
    with pytest.raises(ValueError, match=rf"line {row + 2}\b"):
        measured.parse_measured_csv("\n".join(lines))


# ---------------------------------------------------------------- all metrics


def _eval(fs=500.0, T=30.0, A=0.8, f=5.0, with_xy=True, offset=0.0):
    t = np.arange(int(T * fs)) / fs
    ch = {"az": A * np.sin(2 * np.pi * f * t) + offset}
    if with_xy:
        ch["ax"] = 0.3 * np.sin(2 * np.pi * 1.6 * t)
    return t, ch


def test_metrics_of_sinusoids_match_closed_forms():
    t, ch = _eval()
    m = measured.evaluate(t, ch).metrics
    wk = abs(analog_response("Wk", 5.0))
    wd = abs(analog_response("Wd", 1.6))
    # weighted r.m.s. over the whole record includes the 0.4 Hz high-pass start transient
    assert m["per_axis"]["az"]["a_w_rms"] == pytest.approx(wk * 0.8 / math.sqrt(2), rel=5e-3)
    assert m["per_axis"]["ax"]["a_w_rms"] == pytest.approx(wd * 0.3 / math.sqrt(2), rel=2e-2)
    assert m["per_axis"]["az"]["weighting"] == "Wk" and m["per_axis"]["ax"]["weighting"] == "Wd"
    aw_z, aw_x = m["per_axis"]["az"]["a_w_rms"], m["per_axis"]["ax"]["a_w_rms"]
    assert m["a_v_comfort"] == pytest.approx(math.hypot(aw_x, aw_z))
    assert m["a_v_health"] == pytest.approx(math.hypot(1.4 * aw_x, aw_z))
    assert m["comfort_reaction"] == ["a little uncomfortable", "fairly uncomfortable"]
    assert m["vdi2057_k"] == pytest.approx(20 * 0.8 / math.sqrt(2), rel=1e-3)
    assert m["vdi2057_interpretation"] == "Very strong level of perception"
    assert m["per_axis"]["az"]["vdv"] == pytest.approx(wk * 0.8 * (3 * 30 / 8) ** 0.25, rel=5e-3)
    # the filter start transient overshoots the steady amplitude by a few per cent
    assert m["per_axis"]["az"]["crest_factor"] == pytest.approx(math.sqrt(2), rel=0.05)
    assert m["per_axis"]["az"]["mtvv"] == pytest.approx(wk * 0.8 / math.sqrt(2), rel=0.02)
    # MSDV with Wf: 5 Hz is far above the motion-sickness band (what remains is the
    # switch-on transient of the sinusoid at t = 0)
    assert 0 < m["msdv"] < 0.05
    assert m["bs6841_vdv"] > 0 and set(m["bs6841_vdv_per_axis"]) == {"x", "z"}
    from ridecomfort_mj.metrics.absorbed_power import VERTICAL_FILTER

    K5 = abs(VERTICAL_FILTER.response(5.0)) ** 2
    assert m["absorbed_power_w"] == pytest.approx(K5 * 0.8**2 / 2, rel=1e-6)
    assert m["absorbed_power_exceeds_6w"] is False
    assert m["record"]["fs_hz"] == pytest.approx(500.0)


def test_gravity_offset_does_not_change_the_metrics():
    t, ch = _eval(with_xy=False)
    _, chg = _eval(with_xy=False, offset=9.81)
    a = measured.evaluate(t, ch).metrics
    b = measured.evaluate(t, chg).metrics
    assert b["per_axis"]["az"]["a_w_rms"] == pytest.approx(a["per_axis"]["az"]["a_w_rms"], rel=1e-9)
    assert b["vdi2057_k"] == pytest.approx(a["vdi2057_k"], rel=1e-9)


def test_no_z_means_no_msdv_and_rotations_use_we():
    fs, T = 500.0, 10.0
    t = np.arange(int(T * fs)) / fs
    ch = {"ay": 0.2 * np.sin(2 * np.pi * 2 * t), "rx": 0.5 * np.sin(2 * np.pi * 1.0 * t)}
    m = measured.evaluate(t, ch).metrics
    assert "msdv" not in m and m["vdi2057_k"] is None
    assert m["per_axis"]["rx"]["weighting"] == "We"
    r = m["per_axis"]
    assert m["a_v_comfort"] == pytest.approx(
        math.hypot(r["ay"]["a_w_rms"], 0.63 * r["rx"]["a_w_rms"])
    )
    assert m["a_v_health"] == pytest.approx(1.4 * r["ay"]["a_w_rms"])


def test_low_rate_record_needs_f_max():
    fs = 100.0
    t = np.arange(int(10 * fs)) / fs
    ch = {"az": np.sin(2 * np.pi * 4 * t)}
    with pytest.raises(ValueError, match="too low for Wk"):
        measured.evaluate(t, ch)
    m = measured.evaluate(t, ch, f_max=40.0).metrics
    assert m["record"]["f_max_hz"] == 40.0


def test_compute_metrics_from_record():
    rec = measured.parse_measured_csv(csv_text(fs=250.0, T=4.0, cols=("az",)), source="x.csv")
    m = measured.compute_metrics(rec)
    assert m["record"]["source"] == "x.csv" and m["record"]["n_samples"] == 1000
