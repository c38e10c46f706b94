"""ridecomfort sweep: the grid, the tidy table (CSV = Parquet), resuming, the physics of
road-class scaling, parameter-field sweeps, the carpet plot and bad input."""

from __future__ import annotations

import csv
import dataclasses
import json

import pytest

from ridecomfort_mj import passenger
from ridecomfort_mj.cli.main import main
from ridecomfort_mj.errors import ParameterError, StudyInputError
from ridecomfort_mj.studies import runner
from ridecomfort_mj.studies import sweep as S


def test_parse_range_and_lists():
    assert S.parse_range("10:40:5", "--speed") == [10, 15, 20, 25, 30, 35, 40]
    assert S.parse_range("0:1:0.3", "--x") == [0, 0.3, 0.6, 0.9]
    assert S.parse_range("15, 25", "--speed") == [15, 25]
    assert S.parse_field_sweep("seat.cushion_stiffness=60 kN/m,80000") == (
        "seat.cushion_stiffness",
        ("60 kN/m", 80000.0),
    )
    for bad, match in (
        ("10:5:1", "stop >= start"),
        ("1:2", "start:stop:step"),
        ("a,b", "must be numbers"),
        ("1:2:0", "step > 0"),
        (",", "no values"),
    ):
        with pytest.raises(StudyInputError, match=match):
            S.parse_range(bad, "--speed")


def test_grid_is_full_factorial_in_column_order():
    spec = S.SweepSpec(
        speed=(10.0, 20.0),
        road=("a", "B"),
        seat=("fl", "rr"),
        fields=(("vehicle.total_mass", (1200.0, 1500.0)),),
    ).validate()
    pts = spec.points()
    assert len(pts) == 2 * 2 * 2 * 1 * 2
    assert list(pts[0]) == ["speed", "road", "seat", "backrest_deg", "vehicle.total_mass"]
    assert pts[0] == {
        "speed": 10.0,
        "road": "A",
        "seat": "fl",
        "backrest_deg": 0.0,
        "vehicle.total_mass": 1200.0,
    }
    assert len({json.dumps(p, sort_keys=True) for p in pts}) == len(pts)


@pytest.mark.parametrize(
    "kw, err, match",
    [
        (
            {"speed": (0.0,)},
            StudyInputError,
            r"speed 0.0 m/s is outside the allowed range \(0, 70\]",
        ),
        ({"road": ("Z",)}, StudyInputError, "road must be one of A, B, C, D, E, F, G, H, got 'Z'"),
        ({"seat": ("xx",)}, StudyInputError, "seat 'xx': allowed are fl, fr, rl, rr"),
        ({"backrest_deg": (60.0,)}, StudyInputError, "backrest angle 60.0 deg is outside"),
        ({"duration": 1.5}, StudyInputError, r"duration must be in \[t_start \+ 1.01, 600\]"),
        ({"fields": (("car.mass", (1.0,)),)}, StudyInputError, "write it as vehicle.<field>"),
        ({"fields": (("vehicle.mass", (1.0,)),)}, ParameterError, "unknown field 'mass'"),
        (
            {"fields": (("vehicle.total_mass", (-1.0,)),)},
            ParameterError,
            r"--vary vehicle.total_mass = -1 kg is outside the allowed range \(0, inf\) kg",
        ),
    ],
)
def test_bad_sweeps_say_what_is_allowed(kw, err, match):
    with pytest.raises(err, match=match):
        S.SweepSpec(**kw).validate()


def test_sweep_cli_table_parquet_resume_and_road_class_scaling(tmp_path, capsys):
    """Issue 14's 'done when': ``sweep --speed 15,25 --road A,B --duration 3`` writes
    sweep.csv with one row per point. Physics: the road classes share their phases (same
    seed) and class B has 4x the PSD of class A (ISO 8608: G_d(n0) doubles in amplitude
    per class), so a near-linear ride doubles every weighted r.m.s. and quadruples ARC
    (quadratic in the deflections, Eq. 84). Tolerances: 2 % on r.m.s., 4 % on ARC, for the
    nonlinear tyre and unilateral seat contacts."""
    out = tmp_path / "sw"
    argv = [
        "sweep",
        "--speed",
        "15,25",
        "--roads",
        "A,B",
        "--duration",
        "3",
        "--serial",
        "--out",
        str(out),
    ]
    assert main(argv) == 0
    rows = list(csv.DictReader((out / "sweep.csv").open()))
    assert len(rows) == 4 and [r["point"] for r in rows] == ["0", "1", "2", "3"]
    assert [(r["speed"], r["road"]) for r in rows] == [
        ("15.0", "A"),
        ("15.0", "B"),
        ("25.0", "A"),
        ("25.0", "B"),
    ]
    assert all(r["status"] == "ok" for r in rows)
    for a, b in ((rows[0], rows[1]), (rows[2], rows[3])):
        for m in ("a_wz", "a_v", "cg_heave_acc_rms"):
            assert float(b[m]) / float(a[m]) == pytest.approx(2.0, rel=0.02), m
        assert float(b["arc"]) / float(a["arc"]) == pytest.approx(4.0, rel=0.04)
    assert float(rows[2]["a_v"]) > float(rows[0]["a_v"])  # faster over the same road: rougher
    import pyarrow.parquet as pq

    table = pq.read_table(out / "sweep.parquet")
    assert table.column_names == list(rows[0])
    assert table.column("a_v").to_pylist() == [float(r["a_v"]) for r in rows]
    assert table.schema.field("a_v").metadata[b"unit"] == b"m/s^2"
    meta = json.loads((out / "sweep.json").read_text())
    assert meta["units"]["arc"] == "s" and meta["provenance"]["n_computed_this_call"] == 4
    assert (out / "carpet_a_v.png").stat().st_size > 10_000
    # the typed result: sweep.json reads back into the same SweepResult; its keys are the
    # file's old ones plus the table itself (rows) and the carpet plot's metric
    from ridecomfort_mj.studies import sweep as S

    res = S.SweepResult.from_json((out / "sweep.json").read_text())
    assert S.SweepResult.from_json(res.to_json()) == res
    assert set(meta) == {
        *("columns", "units", "sweep", "parameter_files", "provenance", "versions", "files"),
        *("rows", "metric"),
    }
    assert meta["files"] == ["sweep.csv", "sweep.parquet", "carpet_a_v.png"]
    assert [r["a_v"] for r in res.rows] == [float(r["a_v"]) for r in rows]
    assert res.exit_code == 0
    capsys.readouterr()
    assert main(argv) == 0  # resumes: nothing recomputed, same table
    assert "4 reused" in capsys.readouterr().out
    assert list(csv.DictReader((out / "sweep.csv").open())) == rows


def test_field_sweep_applies_the_values_and_files(tmp_path):
    """A swept seat field reaches the passenger (softer cushion: lower cushion-mode
    frequency, different a_wz) and the point's parameters carry the value in SI."""
    params = S.runner_params(
        S.SweepSpec(
            fields=(("seat.cushion_stiffness", ("40 kN/m",)), ("vehicle.total_mass", ("1.5 t",)))
        ).validate()
    )
    vp, pp = S.point_parameters(params, params["points"][0])
    assert pp.seat.cushion_stiffness == 40e3 and vp.total_mass == 1500.0
    res = S.run(
        S.SweepSpec(
            road=("B",), duration=2.5, fields=(("seat.cushion_stiffness", ("40 kN/m", 80e3)),)
        ),
        out=tmp_path,
        backend="serial",
    )
    a, b = (r["a_wz"] for r in res.rows)
    assert res.units["seat.cushion_stiffness"] == "N/m"
    assert [r["seat.cushion_stiffness"] for r in res.rows] == [40e3, 80e3]  # SI in the table
    assert a != b and all(r["status"] == "ok" for r in res.rows)
    S.write_parquet(res, tmp_path / "t.parquet")
    import pyarrow.parquet as pq

    assert pq.read_table(tmp_path / "t.parquet").column("seat.cushion_stiffness").to_pylist() == [
        40e3,
        80e3,
    ]


def test_dask_backend_without_the_extra_says_how_to_install(tmp_path, monkeypatch):
    import sys

    monkeypatch.setitem(sys.modules, "distributed", None)
    with pytest.raises(StudyInputError, match=r"pip install 'ridecomfort_mj\[dask\]'"):
        runner.run_study("x", S.sweep_point, {}, 1, out=tmp_path, backend="dask", workers=1)


def test_sweep_on_a_dask_cluster_equals_serial(tmp_path):
    """The distributed path (the optional Dask extra, installed by `make test`)."""
    pytest.importorskip("distributed", reason="the dask extra is not installed")
    spec = S.SweepSpec(speed=(15.0,), road=("A", "B"), duration=2.5)
    a = S.run(spec, out=tmp_path / "serial", backend="serial")
    b = S.run(spec, out=tmp_path / "dask", backend="dask", workers=1)
    assert b.provenance["backend"] == "dask"
    assert b.rows == a.rows  # bit-identical metrics, whatever the backend


def test_scene_mode_close_to_one_way(tmp_path):
    """The two-way scene and the one-way ride differ by the passenger's feedback on a car
    ~35x heavier (52.7 kg on the cushion vs 1373 kg): the seat ratings agree within 10 %
    (measured 3 %: a_v 0.296 vs 0.305 m/s² on class A at 25 m/s)."""
    kw = dict(road=("A",), duration=2.5)
    a = S.run(S.SweepSpec(mode="one-way", **kw), out=tmp_path / "ow", backend="serial").rows[0]
    b = S.run(S.SweepSpec(mode="scene", **kw), out=tmp_path / "sc", backend="serial").rows[0]
    assert a["status"] == b["status"] == "ok"
    for m in ("a_wz", "a_v"):
        assert b[m] == pytest.approx(a[m], rel=0.10)
    assert b["a_v"] != a["a_v"]  # really the other model


@pytest.mark.parametrize(
    "argv, match",
    [
        (["--metric", "comfort"], "--metric 'comfort': allowed are a_wx, a_wy"),
        (["--mode", "twoway"], "mode 'twoway': allowed are one-way, scene"),
        (["--speed", "0:10"], "--speed '0:10': write start:stop:step"),
        (["--vary", "vehicle.total_mass"], "write GROUP.FIELD=V1,V2"),
        (["--workers", "0"], "--workers must be a finite number >= 1"),
        # the executor options of every batch command (cli/options.py), TLS included
        (["--serial", "--dask"], "do not combine it with --workers or --dask"),
        (["--scheduler", "tcp://127.0.0.1:1", "--workers", "2"], "give one of them"),
        (["--tls-ca", "ca.pem"], "TLS needs --tls-ca, --tls-cert and --tls-key together"),
        (["--tls-cert", "c.pem", "--dask-config", "d.yaml"], "--tls-key or --dask-config"),
    ],
)
def test_sweep_cli_bad_arguments_exit_2(tmp_path, capsys, argv, match):
    assert main(["sweep", *argv, "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert match in err and len(err.strip().splitlines()) == 1


def test_sweep_has_the_executor_options_of_the_studies(capsys):
    """``sweep`` takes the same executor options as ``study weights`` (one helper), TLS
    included."""
    helps = {}
    for argv in (["sweep"], ["study", "weights"], ["study", "sweep-r"]):
        with pytest.raises(SystemExit):
            main([*argv, "--help"])
        helps[argv[-1]] = capsys.readouterr().out
    for opt in ("--workers", "--scheduler", "--serial", "--dask", "--tls-ca", "--tls-cert"):
        assert all(opt in h for h in helps.values()), opt
    assert all("--tls-key" in h and "--dask-config" in h for h in helps.values())


def test_sweep_takes_the_passenger_preset_and_keeps_the_seat_file(tmp_path):
    """``--passenger``: the points are built on that passenger (the legacy preset's stiffness
    set and equilibrium reach the worker); the seat of ``seat_params`` replaces its seat."""
    legacy = passenger.passenger_preset(passenger.LEGACY_PRESET)
    seat = dataclasses.replace(legacy.seat, cushion_stiffness=50e3)
    params = S.runner_params(S.SweepSpec(passenger=legacy, seat_params=seat).validate())
    _, pp = S.point_parameters(params, params["points"][0])
    assert pp.stiffness_set == "modified" and pp.equilibrium == "least_energy"
    assert pp.seat.cushion_stiffness == 50e3 and pp.seat.backrest_min_preload == 20.0
    default = S.runner_params(S.SweepSpec().validate())
    _, pd = S.point_parameters(default, default["points"][0])
    assert pd == passenger.PassengerParameters()


def _failed_result(errors):
    from ridecomfort_mj.studies import sweep as S

    rows = [
        {"point": i, "speed": 10.0 + i, "status": "failed", "a_v": None, "error": e}
        for i, e in enumerate(errors)
    ]
    return S.SweepResult(
        columns=("point", "speed", "status", "a_v", "error"),
        rows=rows,
        units={"speed": "m/s", "a_v": "m/s^2"},
        provenance={},
        spec={},
    )


def test_every_point_failed_writes_no_empty_carpet_plot(tmp_path):
    from ridecomfort_mj.studies import sweep as S

    res = _failed_result(["diverged at t = 0.2 s"] * 3)
    assert S.carpet_plot(res, "a_v", tmp_path / "carpet.png") is None
    assert not (tmp_path / "carpet.png").exists()


def test_failure_lines_group_points_and_cut_long_errors():
    """600-character errors print as one line per distinct error, at most 160 characters of
    it, naming the points (the table keeps the whole message)."""
    from ridecomfort_mj.studies import sweep as S

    long = "DivergenceError: " + "the passenger run diverged; " * 22  # ~600 characters
    assert len(long) > 590
    res = _failed_result([long, long, long, "bad road file", long])
    lines = S.failure_lines(res)
    assert lines[0].startswith("points 0-2, 4 failed: DivergenceError: the passenger")
    assert lines[0].endswith("…") and len(lines[0]) <= len("points 0-2, 4 failed: ") + 160
    assert lines[1] == "point 3 failed: bad road file"
    assert len(lines) == 2
