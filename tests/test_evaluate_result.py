"""The typed results of ``ridecomfort evaluate`` and ``ridecomfort metrics``
(:mod:`ridecomfort_mj.studies.evaluation`): they round-trip through their JSON, the files
keep the keys main wrote, and the one Welch segment rule of
:mod:`ridecomfort_mj.metrics.spectra`."""

from __future__ import annotations

import json

import numpy as np
import pytest

from ridecomfort_mj import output
from ridecomfort_mj.errors import ParameterError
from ridecomfort_mj.metrics import locations, spectra
from ridecomfort_mj.studies import evaluation

FS = 400.0

#: Top-level keys of evaluation.json / metrics.json written by main before the typed
#: results (measured on the same kind of record: seat pad, back, feet and floor channels).
EVALUATION_KEYS = {
    "seat_pad",
    "seat_back",
    "feet",
    "overall_a_v_comfort",
    "overall_comfort_reaction",
    "point_a_v_comfort",
    "seat",
    "third_octave",
    "record",
    "plausibility_warnings",
    "produced_by",
}
METRICS_KEYS = {
    "per_axis",
    "a_v_comfort",
    "a_v_health",
    "comfort_reaction",
    "health_guidance",
    "health_vdv",
    "bs6841_vdv",
    "bs6841_vdv_per_axis",
    "dissertation_a_net_eq75",
    "dissertation_quartic_mean_eq77",
    "absorbed_power_w",
    "vdi2057_k",
    "vdi2057_interpretation",
    "vdi2057_edition",
    "vdi2057_k_dissertation_eq79",
    "vdi2057_k_dissertation_eq79_line_sum",
    "msdv",
    "absorbed_power_exceeds_6w",
    "absorbed_power_source",
    "daily_exposure",
    "iso2631_5",
    "record",
    "produced_by",
    "plausibility_warnings",
}


def write_record(path, T=4.0, floor=True, seed=3):
    """Seat z 0.8 m/s² at 5 Hz + noise, x 0.2 m/s² at 1.25 Hz, back x, feet z; the floor
    z twice the seat's sine (SEAT 50 %)."""
    t = np.arange(int(T * FS)) / FS
    rng = np.random.default_rng(seed)
    s5 = np.sin(2 * np.pi * 5 * t)
    cols = {
        "ax": 0.2 * np.sin(2 * np.pi * 1.25 * t),
        "az": 0.8 * s5 + 0.05 * rng.standard_normal(t.size),
        "back_ax": 0.5 * np.sin(2 * np.pi * 2 * t),
        "feet_az": 0.3 * np.sin(2 * np.pi * 8 * t),
    }
    if floor:
        cols["floor_az"] = 1.6 * s5
    with open(path, "w") as fh:
        fh.write(",".join(["t", *cols]) + "\n")
        for i in range(t.size):
            fh.write(",".join([repr(float(t[i]))] + [repr(float(v[i])) for v in cols.values()]))
            fh.write("\n")
    return str(path)


def test_evaluation_round_trips_and_keeps_main_keys(tmp_path):
    rec = write_record(tmp_path / "r.csv")
    r = evaluation.evaluate(evaluation.EvaluateConfig(files=(rec,), plots=False))
    assert isinstance(r, evaluation.EvaluationResult)
    back = evaluation.EvaluationResult.from_json(r.to_json())
    assert back == r and back.to_dict() == r.to_dict()
    assert set(r.to_dict()) == EVALUATION_KEYS  # no plots, no drive: neither key
    # the typed headline is the file's number, with its unit
    assert r.overall_a_v_comfort == r.to_dict()["overall_a_v_comfort"] > 0
    assert evaluation.EvaluationResult.field_units()["overall_a_v_comfort"] == "m/s^2"
    # SEAT % of a floor twice the seat's 5 Hz sine: 50 %
    assert r.extra["seat"]["z"]["seat_rms_percent"] == pytest.approx(50.0, abs=0.5)
    assert r.arc_eq84 is None


def test_evaluation_files_figures_and_a_result_read_back_cannot_plot(tmp_path):
    rec = write_record(tmp_path / "r.csv")
    r = evaluation.evaluate(evaluation.EvaluateConfig(files=(rec,)))
    assert r.plots == ("third_octave.png", "running_rms.png", "seat_transmissibility.png")
    written = output.write(r, tmp_path / "out", command=["test"], echo=None)
    assert written == ["evaluation.json", "report.html", *r.plots]
    on_disk = json.loads((tmp_path / "out" / "evaluation.json").read_text())
    assert set(on_disk) == EVALUATION_KEYS | {"plots"}
    assert evaluation.EvaluationResult.from_dict(on_disk) == r
    page = (tmp_path / "out" / "report.html").read_text()
    assert page.count("data:image/png;base64,") == 3
    with pytest.raises(ParameterError, match="read from a file"):
        evaluation.EvaluationResult.from_dict(on_disk).plot(tmp_path)


def test_table_of_several_records_round_trips(tmp_path):
    a = write_record(tmp_path / "a.csv", seed=1)
    b = write_record(tmp_path / "b.csv", floor=False, seed=2)
    r = evaluation.evaluate(evaluation.EvaluateConfig(files=(a, b), plots=False))
    assert isinstance(r, evaluation.EvaluationTableResult)
    assert evaluation.EvaluationTableResult.from_json(r.to_json()) == r
    assert [row["folder"] for row in r.rows] == ["a", "b"]
    assert r.rows[0]["SEAT z"] == pytest.approx(50.0, abs=0.5) and r.rows[1]["SEAT z"] is None
    written = output.write(r, tmp_path / "out", command=["test"], plots=False, echo=None)
    assert written == ["table.json", "table.csv", "table.html"]
    for name in ("a", "b"):
        ev = json.loads((tmp_path / "out" / name / "evaluation.json").read_text())
        assert ev == r.evaluations[name].to_dict()
        assert (tmp_path / "out" / name / "report.html").is_file()


def test_metrics_round_trips_and_keeps_main_keys(tmp_path):
    rec = write_record(tmp_path / "seat.csv", T=12.0, floor=False)
    lines = open(rec).read().splitlines()  # seat-pad columns only: t, ax, az
    (tmp_path / "s.csv").write_text("\n".join(",".join(ln.split(",")[:3]) for ln in lines) + "\n")
    r = evaluation.measure(tmp_path / "s.csv", plots=False)
    assert evaluation.MetricsResult.from_json(r.to_json()) == r
    assert set(r.to_dict()) == METRICS_KEYS
    assert r.a_v_comfort == r.to_dict()["a_v_comfort"] > 0
    # with back/feet columns the other locations come too
    r2 = evaluation.measure(rec, plots=False)
    assert {"seat_back", "feet", "overall_a_v_comfort"} <= set(r2.to_dict())
    assert evaluation.MetricsResult.from_json(r2.to_json()) == r2


def test_segment_rule_two_seconds_or_half_the_record():
    """0.5 Hz bins (2 s) when the record has 4 s or more; half the record below; the
    runner-up (a quarter) one keyword away; a record too short for 8-sample segments is
    refused by name."""
    assert spectra.segment_length(400.0, 4000) == 800  # 10 s: 2 s segments
    assert spectra.segment_length(400.0, 1600) == 800  # 4 s: still 2 s (3 segments)
    assert spectra.segment_length(400.0, 1200) == 600  # 3 s: half
    assert spectra.segment_length(400.0, 1200, min_averages=7) == 300
    with pytest.raises(ParameterError, match="too short for a spectrum"):
        spectra.segment_length(400.0, 15)
    t = np.arange(1600) / 400.0
    f, _g = spectra.psd(t, np.sin(2 * np.pi * 5 * t))
    assert f[1] == pytest.approx(0.5)
    # the evaluation's seat transmissibility uses the same rule: 0.5 Hz apart for 4 s
    f_tr = np.asarray(
        locations.seat_transfer_function(
            np.sin(2 * np.pi * 5 * t), 2 * np.sin(2 * np.pi * 5 * t), 400.0
        )["f_hz"]
    )
    assert np.allclose(np.diff(f_tr), 0.5)


def test_h1_of_a_short_record_keeps_the_resonance():
    """A base-excited SDOF seat (f_n = 4 Hz, ζ = 0.3) from 3 s of white noise: the rule's
    peak |H1| is nearer the exact 1.995 than the runner-up's (measured mean over 200
    records 1.92 vs 1.64; here averaged over 20 records so one seed cannot decide)."""
    from scipy import signal

    fs, wn, z = 500.0, 2 * np.pi * 4.0, 0.3
    b, a = signal.bilinear([2 * z * wn, wn**2], [1, 2 * z * wn, wn**2], fs)
    rng = np.random.default_rng(5)
    t = np.arange(int(3 * fs)) / fs
    peaks = {3: [], 7: []}
    for _ in range(20):
        x = rng.standard_normal(t.size + 2000)
        y = signal.lfilter(b, a, x)[2000:]
        x = x[2000:]
        for m in peaks:
            n = spectra.segment_length(fs, t.size, min_averages=m)
            f, gxx = signal.welch(x, fs=fs, nperseg=n)
            _, gxy = signal.csd(x, y, fs=fs, nperseg=n)
            peaks[m].append(np.max(np.abs(gxy / gxx)[(f >= 0.5) & (f <= 20)]))
    exact = 1.995
    assert abs(np.mean(peaks[3]) - exact) < abs(np.mean(peaks[7]) - exact)
    assert np.mean(peaks[3]) == pytest.approx(exact, rel=0.1)
