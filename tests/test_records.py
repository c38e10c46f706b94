"""``ridecomfort evaluate`` and its readers on records the test synthesises (known answers).

A record in SI, the same record in g, with other column names, as .mat (and TDMS / MDF
when their optional readers are installed) must give the same numbers to 1e-9 relative;
the seat-pad a_w r.m.s. equals ``ridecomfort metrics`` on the same data in m/s².
"""

from __future__ import annotations

import json
import math
import re

import numpy as np
import pytest
import scipy.io

from ridecomfort_mj import cli
from ridecomfort_mj.errors import ParameterError
from ridecomfort_mj.io import records
from ridecomfort_mj.metrics import iso2631, locations, octave
from ridecomfort_mj.metrics.weighting import analog_response
from ridecomfort_mj.passenger import measured_input

G = records.STANDARD_GRAVITY
FS, T = 400.0, 12.0


def synth(fs=FS, T=T):
    """Seat pad z: 0.8 m/s² at 5 Hz + noise; x: 0.2 m/s² at 1.25 Hz; floor z: twice the
    seat's 5 Hz sine; back x 0.5 m/s² at 2 Hz; feet z 0.3 m/s² at 8 Hz."""
    t = np.arange(int(T * fs)) / fs
    rng = np.random.default_rng(7)
    s5 = np.sin(2 * np.pi * 5 * t)
    return t, {
        "az": 0.8 * s5 + 0.05 * rng.standard_normal(t.size),
        "ax": 0.2 * np.sin(2 * np.pi * 1.25 * t),
        "floor_az": 1.6 * s5,
        "back_ax": 0.5 * np.sin(2 * np.pi * 2 * t),
        "feet_az": 0.3 * np.sin(2 * np.pi * 8 * t),
    }


def write_csv(path, t, cols: dict, names: dict, scale: dict | None = None):
    scale = scale or {}
    order = list(cols)
    with open(path, "w") as fh:
        fh.write(",".join([names.get("t", "t")] + [names.get(c, c) for c in order]) + "\n")
        for i in range(t.size):
            fh.write(
                ",".join(
                    [repr(float(t[i]))]
                    + [repr(float(cols[c][i] / scale.get(c, 1.0))) for c in order]
                )
                + "\n"
            )


def numbers(obj, prefix=""):
    """Flatten every number of a JSON dict (path -> value)."""
    out = {}
    if isinstance(obj, dict):
        for k, v in obj.items():
            if k in ("record", "produced_by", "plots"):
                continue
            out.update(numbers(v, f"{prefix}/{k}"))
    elif isinstance(obj, list):
        for i, v in enumerate(obj):
            out.update(numbers(v, f"{prefix}[{i}]"))
    elif isinstance(obj, (int, float)) and not isinstance(obj, bool):
        out[prefix] = float(obj)
    return out


def evaluate(tmp_path, name, *argv):
    out = tmp_path / name
    assert cli.main(["evaluate", *map(str, argv), "--out", str(out), "--no-plots"]) == 0
    return json.loads((out / "evaluation.json").read_text())


def assert_same(a, b, rtol=1e-9):
    na, nb = numbers(a), numbers(b)
    assert na.keys() == nb.keys() and len(na) > 100
    bad = [k for k in na if not math.isclose(na[k], nb[k], rel_tol=rtol, abs_tol=1e-12)]
    assert not bad, [(k, na[k], nb[k]) for k in bad[:5]]


def test_known_answers_and_every_form_gives_the_same_numbers(tmp_path):
    t, cols = synth()
    si = tmp_path / "si.csv"
    write_csv(si, t, cols, {})
    base = evaluate(tmp_path, "si", si)
    # known answers: Wk at 5 Hz on the seat z sine (noise adds 0.05²), SEAT = 50 % exactly
    wk = abs(analog_response("Wk", 5.0))
    assert base["seat_pad"]["per_axis"]["az"]["a_w_rms"] == pytest.approx(
        wk * math.hypot(0.8 / math.sqrt(2), 0.05 * 0.8), rel=2e-2
    )
    assert base["seat"]["z"]["seat_rms_percent"] == pytest.approx(50.0, rel=2e-2)
    wc = abs(analog_response("Wc", 2.0))
    assert base["seat_back"]["per_axis"]["x"]["a_w_rms"] == pytest.approx(
        wc * 0.5 / math.sqrt(2), rel=1e-2
    )
    assert base["seat_back"]["a_v_comfort"] == pytest.approx(
        0.8 * wc * 0.5 / math.sqrt(2), rel=1e-2
    )
    feet = base["feet"]["per_axis"]["z"]["a_w_rms"]
    assert base["feet"]["a_v_comfort"] == pytest.approx(0.4 * feet, rel=1e-12)
    assert base["overall_a_v_comfort"] == pytest.approx(
        math.sqrt(
            base["seat_pad"]["a_v_comfort"] ** 2
            + base["seat_back"]["a_v_comfort"] ** 2
            + base["feet"]["a_v_comfort"] ** 2
        ),
        rel=1e-12,
    )
    bands = base["third_octave"]["feet_az"]
    i8 = bands["nominal_hz"].index(8.0)
    assert bands["rms"][i8] == pytest.approx(0.3 / math.sqrt(2), rel=1e-2)

    # the same record in g, under logger names, and as .mat: the same numbers
    names = {
        "t": "Time",
        "az": "SeatPad_Z",
        "ax": "SeatPad_X",
        "floor_az": "Rail_Z",
        "back_ax": "Back_X",
        "feet_az": "Floor_Z",
    }
    gcsv = tmp_path / "g.csv"
    write_csv(gcsv, t, cols, names, scale={c: G for c in cols})
    mapping = ",".join(f"{k}={v}" for k, v in names.items())
    units = ",".join(f"{c}=g" for c in cols)
    assert_same(base, evaluate(tmp_path, "g", gcsv, "--map", mapping, "--units", units))
    renamed = tmp_path / "renamed.csv"
    write_csv(renamed, t, cols, names)
    assert_same(base, evaluate(tmp_path, "renamed", renamed, "--map", mapping))
    mat = tmp_path / "rec.mat"
    scipy.io.savemat(mat, {"Time": t, **{names[c]: v for c, v in cols.items()}})
    assert_same(base, evaluate(tmp_path, "mat", mat, "--map", mapping))
    # mm/s² in a TOML map, no time column (--fs)
    toml = tmp_path / "map.toml"
    toml.write_text(
        "fs = 400.0\n[map]\n"
        + "\n".join(f'{c} = "{names[c]}"' for c in cols)
        + "\n[units]\n"
        + "\n".join(f'{c} = "mm/s^2"' for c in cols)
        + "\n"
    )
    scipy.io.savemat(tmp_path / "mm.mat", {names[c]: v * 1e3 for c, v in cols.items()})
    assert_same(base, evaluate(tmp_path, "mm", tmp_path / "mm.mat", "--map", toml), rtol=1e-9)


def test_seat_pad_equals_the_metrics_command(tmp_path):
    t, cols = synth()
    seat = {c: cols[c] for c in ("ax", "az")}
    csv = tmp_path / "seat.csv"
    write_csv(csv, t, seat, {})
    assert cli.main(["metrics", str(csv), "--out", str(tmp_path / "m"), "--no-plots"]) == 0
    m = json.loads((tmp_path / "m" / "metrics.json").read_text())
    g = tmp_path / "seat_g.csv"
    write_csv(g, t, seat, {"t": "Time", "az": "Z", "ax": "X"}, scale={"az": G, "ax": G})
    e = evaluate(tmp_path, "e", g, "--map", "t=Time,az=Z,ax=X", "--units", "az=g,ax=g")
    for c in ("ax", "az"):
        assert e["seat_pad"]["per_axis"][c]["a_w_rms"] == pytest.approx(
            m["per_axis"][c]["a_w_rms"], rel=1e-9
        )
    assert e["seat_pad"]["vdi2057_k"] == pytest.approx(m["vdi2057_k"], rel=1e-9)
    mat = tmp_path / "seat.mat"
    scipy.io.savemat(mat, {"rec": {"Time": t, "Z": seat["az"] / G, "X": seat["ax"] / G}})
    e2 = evaluate(
        tmp_path, "e2", mat, "--map", "t=rec.Time,az=rec.Z,ax=rec.X", "--units", "az=g,ax=g"
    )
    assert e2["seat_pad"]["per_axis"]["az"]["a_w_rms"] == pytest.approx(
        m["per_axis"]["az"]["a_w_rms"], rel=1e-9
    )


def test_metrics_command_rates_back_and_feet(tmp_path, capsys):
    t, cols = synth()
    csv = tmp_path / "all.csv"
    write_csv(csv, t, cols, {})
    assert cli.main(["metrics", str(csv), "--out", str(tmp_path / "m"), "--no-plots"]) == 0
    assert "SEAT z" in capsys.readouterr().out
    m = json.loads((tmp_path / "m" / "metrics.json").read_text())
    assert m["seat_back"]["per_axis"]["x"]["weighting"] == "Wc"
    assert m["feet"]["per_axis"]["z"]["comfort_factor_k"] == iso2631.FACTORS_COMFORT_FEET["z"]
    assert m["seat"]["z"]["seat_rms_percent"] == pytest.approx(50.0, rel=2e-2)


@pytest.mark.parametrize(
    "argv, pattern",
    [
        (
            ["--units", "az=furlong"],
            r"unit 'furlong' for channel 'az' is not known; allowed linear units: m/s\^2, g",
        ),
        (["--map", "t=Time,az=Nope"], r"column\(s\) not found: az=Nope; the file has: Time, Z"),
        (["--map", "t=Time,zz=Z"], r"unknown logical channel\(s\) \['zz'\]"),
        (
            ["--map", "az=Z"],
            r"no time column; map one \(--map t=NAME\) or give the sampling rate --fs",
        ),
        (["--map", "t=Time,az=Z", "--fs", "100"], r"either a time column or --fs"),
        (["--map", "t=Time,az"], r"'az' is not NAME=VALUE"),
    ],
)
def test_bad_input_exits_2_naming_what_is_allowed(tmp_path, capsys, argv, pattern):
    t, cols = synth(T=3.0)
    csv = tmp_path / "r.csv"
    write_csv(csv, t, {"az": cols["az"]}, {"t": "Time", "az": "Z"})
    assert cli.main(["evaluate", str(csv), "--out", str(tmp_path / "o"), *argv]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0
    assert re.search(pattern, err), err


def test_uneven_time_base_and_short_record_are_refused(tmp_path):
    t = np.arange(800) / 400.0
    t[100] += 0.001
    with pytest.raises(ParameterError, match="differs from the median step"):
        records.check_time_base(t)
    with pytest.raises(ParameterError, match="at least 1 s is needed"):
        locations.evaluate_locations(np.arange(100) / 400.0, {"az": np.zeros(100)})


def test_third_octave_bands_sine_and_white_noise():
    fs = 512.0
    t = np.arange(int(60 * fs)) / fs
    for x in (0, 6, 12):  # 1, 4, 16 Hz
        b = octave.third_octave_rms(np.sin(2 * np.pi * octave.mid_band(x) * t), fs)
        i = b["mid_band_hz"].index(octave.mid_band(x))
        assert b["rms"][i] == pytest.approx(1 / math.sqrt(2), rel=1e-2)
        assert max(b["rms"][i - 2], b["rms"][i + 2]) < 0.05  # two bands away: < -29 dB
    noise = np.random.default_rng(0).standard_normal(t.size)
    b = octave.third_octave_rms(noise, fs)
    # white noise of variance 1 has density 2/fs per Hz: the bands see 2 (f2 - f1) / fs
    # times the noise bandwidth of an order-n Butterworth over its -3 dB width,
    # (pi / 2n) / sin(pi / 2n) = 1.047 for n = 3 (adjacent bands overlap by that much)
    n = octave.BUTTERWORTH_ORDER
    inside = (
        2
        * (b["upper_hz"][-1] - b["lower_hz"][0])
        / fs
        * (math.pi / (2 * n))
        / math.sin(math.pi / (2 * n))
    )
    assert sum(r * r for r in b["rms"]) == pytest.approx(inside, rel=0.02)
    assert octave.nominal(-3) == 0.5 and octave.nominal(19) == 80.0 and octave.nominal(5) == 3.15
    assert b["skipped_hz"] == []
    assert 80.0 in octave.third_octave_rms(noise[:2000], 200.0)["skipped_hz"]


def test_integrated_velocity_matches_the_closed_form():
    fs, f, A = 500.0, 2.0, 1.5
    t = np.arange(int(30 * fs)) / fs
    for phase in (0.0, 0.7):
        v = measured_input.integrate_acceleration(t, 0.3 + A * np.sin(2 * np.pi * f * t + phase))
        exact = -A / (2 * np.pi * f) * np.cos(2 * np.pi * f * t + phase)
        mid = slice(t.size // 4, 3 * t.size // 4)  # away from the filter's ends
        assert np.max(np.abs(v[mid] - exact[mid])) < 5e-3 * A / (2 * np.pi * f)
        assert np.max(np.abs(v - exact)) < 5e-2 * A / (2 * np.pi * f)
    inp = measured_input.velocities_from_accelerations(t + 5.0, heave=A * np.sin(2 * np.pi * f * t))
    assert inp.t[0] == 0.0 and not np.any(inp.U_s) and not np.any(inp.omega_p)
    with pytest.raises(ParameterError, match="needs at least one seat-track acceleration"):
        measured_input.velocities_from_accelerations(t)


def test_drive_still_floor_gives_zero_arc_and_moving_floor_positive(tmp_path):
    fs = 200.0
    t = np.arange(int(4 * fs)) / fs
    still = tmp_path / "still.csv"
    write_csv(still, t, {"az": np.zeros_like(t), "floor_az": np.zeros_like(t)}, {})
    e0 = evaluate(tmp_path, "still", still, "--drive", "--f-max", "80")
    assert e0["drive"]["arc_eq84"] < 1e-12  # the passenger stays at its equilibrium
    moving = tmp_path / "moving.csv"
    a = 1.0 * np.sin(2 * np.pi * 4 * t)
    write_csv(moving, t, {"az": a, "floor_az": a}, {})
    e1 = evaluate(tmp_path, "moving", moving, "--drive", "--f-max", "80")
    assert e1["drive"]["arc_eq84"] > 1e-3
    assert e1["drive"]["deflection_rms"]["L4L5_shear"] > 0


def test_tdms_and_mdf_readers(tmp_path):
    t, cols = synth(T=4.0)
    base = locations.evaluate_locations(t, {"az": cols["az"]}).metrics
    nptdms = pytest.importorskip("nptdms")
    path = tmp_path / "r.tdms"
    with nptdms.TdmsWriter(str(path)) as w:
        w.write_segment(
            [
                nptdms.ChannelObject(
                    "Seat", "Z", cols["az"] / G, properties={"wf_increment": 1.0 / FS}
                )
            ]
        )
    rec = records.read_record(path, records.ChannelMap({"az": "Seat/Z"}, {"az": "g"}))
    assert rec.fs == pytest.approx(FS, rel=1e-12)
    got = locations.evaluate_locations(rec.t, rec.channels).metrics
    assert got["seat_pad"]["per_axis"]["az"]["a_w_rms"] == pytest.approx(
        base["seat_pad"]["per_axis"]["az"]["a_w_rms"], rel=1e-9
    )
    asammdf = pytest.importorskip("asammdf")
    mdf = asammdf.MDF()
    mdf.append([asammdf.Signal(cols["az"] / G, t, name="SeatPad_Z", unit="g")])
    mpath = tmp_path / "r.mf4"
    mdf.save(str(mpath), overwrite=True)
    rec = records.read_record(mpath, records.ChannelMap({"az": "SeatPad_Z"}, {"az": "g"}))
    got = locations.evaluate_locations(rec.t, rec.channels).metrics
    assert got["seat_pad"]["per_axis"]["az"]["a_w_rms"] == pytest.approx(
        base["seat_pad"]["per_axis"]["az"]["a_w_rms"], rel=1e-9
    )


def test_evaluate_writes_figures_and_prints_a_summary(tmp_path, capsys):
    t, cols = synth(T=4.0)
    csv = tmp_path / "r.csv"
    write_csv(csv, t, cols, {})
    out = tmp_path / "o"
    assert cli.main(["evaluate", str(csv), "--out", str(out), "--drive"]) == 0
    printed = capsys.readouterr().out
    assert "seat pad" in printed and "SEAT z" in printed and "ARC (Eq. 84)" in printed
    assert len(printed.splitlines()) < 20
    e = json.loads((out / "evaluation.json").read_text())
    assert e["plots"] == [
        "third_octave.png",
        "running_rms.png",
        "seat_transmissibility.png",  # the record has floor_az
        "drive.png",
    ]
    for name in e["plots"]:
        assert (out / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_map_file_and_format_errors(tmp_path):
    bad = tmp_path / "m.toml"
    bad.write_text("[map]\naz = 3\n")
    with pytest.raises(ParameterError, match=r"\[map\] must hold NAME = \"text\" entries"):
        records.ChannelMap.from_toml(bad)
    bad.write_text("[mapping]\n")
    with pytest.raises(
        ParameterError, match=r"unknown key\(s\) \['mapping'\]; allowed: \[map\], \[units\], fs"
    ):
        records.ChannelMap.from_toml(bad)
    bad.write_text("[map\n")
    with pytest.raises(ParameterError, match="not valid TOML"):
        records.ChannelMap.from_toml(bad)
    rec = tmp_path / "r.xyz"
    rec.write_text("t,az\n")
    with pytest.raises(
        ParameterError,
        match=r"unknown record type '.xyz'; known: .csv, .mat, .mdf, .mf4, .tdms, .txt",
    ):
        records.read_record(rec)
    with pytest.raises(ParameterError, match="--fs must be a positive sampling rate"):
        records.ChannelMap(fs=-1.0)
    assert records.unit_factor("az", "m/s²") == 1.0 and records.unit_factor(
        "rz", "deg/s^2"
    ) == pytest.approx(math.pi / 180)
    assert records.unit_factor("t", "ms") == 1e-3 and records.unit_factor("ax", "G") == G


def test_evaluate_writes_a_self_contained_report_with_its_verdict(tmp_path):
    """report.html: inline figures only (no src/href to anything but data: URIs), the seat
    pad's a_w as evaluation.json has it, the ARC of the driven passenger; the result folder
    has a manifest; --passenger selects the driven preset and is recorded."""
    import re

    t, cols = synth(T=4.0)
    csv = tmp_path / "r.csv"
    write_csv(csv, t, cols, {})
    out = tmp_path / "o"
    assert (
        cli.main(
            [
                "evaluate",
                str(csv),
                "--out",
                str(out),
                "--drive",
                "--passenger",
                "modified_least_energy_20N",
            ]
        )
        == 0
    )
    e = json.loads((out / "evaluation.json").read_text())
    page = (out / "report.html").read_text()
    refs = re.findall(r'(?:src|href)="([^"]*)"', page)
    assert refs and all(r.startswith("data:") for r in refs)
    assert page.count("data:image/png;base64,") == 4  # the four figures
    aw = e["seat_pad"]["per_axis"]["az"]["a_w_rms"]
    assert f"{aw:.4g}" in page and "ARC (Eq. 84)" in page
    assert e["drive"]["passenger"] == "modified_least_energy_20N"
    assert (out / "manifest.json").is_file()
    # the default preset drives a different passenger: a different ARC
    out2 = tmp_path / "o2"
    assert cli.main(["evaluate", str(csv), "--out", str(out2), "--drive", "--no-plots"]) == 0
    e2 = json.loads((out2 / "evaluation.json").read_text())
    assert e2["drive"]["arc_eq84"] != pytest.approx(e["drive"]["arc_eq84"], rel=1e-3)
    assert "data:image/png" not in (out2 / "report.html").read_text()


def test_evaluate_refuses_an_unknown_passenger_before_any_work(tmp_path, capsys):
    t, cols = synth(T=4.0)
    csv = tmp_path / "r.csv"
    write_csv(csv, t, cols, {})
    assert (
        cli.main(
            ["evaluate", str(csv), "--out", str(tmp_path / "o"), "--drive", "--passenger", "nobody"]
        )
        == 2
    )
    assert "unknown passenger preset 'nobody'" in capsys.readouterr().err
    assert not (tmp_path / "o").exists()
