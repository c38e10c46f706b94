"""Parameter files (TOML): templates round-trip, units convert, bad input names the field,
and an edited vehicle file changes the physics (static tyre loads sum to M g)."""

from __future__ import annotations

import json
import math

import pytest

from ridecomfort_mj import parameter_files as P
from ridecomfort_mj import passenger, vehicle
from ridecomfort_mj.cli.main import main
from ridecomfort_mj.errors import ParameterError
from ridecomfort_mj.provenance import provenance, provenance_table


@pytest.mark.parametrize("kind", list(P.KINDS))
def test_template_lists_every_field_and_reads_back_equal(kind, tmp_path):
    text = P.template(kind)
    cls = P.KINDS[kind]
    for info in provenance(cls()):
        assert f"\n{info.name} = " in text
        assert info.source in text
    f = tmp_path / f"{kind}.toml"
    f.write_text(text)
    assert P.load_file(f, kind) == cls()


def test_every_vehicle_and_seat_field_has_unit_source_and_range():
    for obj in (vehicle.VehicleParameters(), passenger.PassengerParameters().seat):
        infos = provenance(obj)
        assert len(infos) == len([f for f in obj.__dataclass_fields__])
        for i in infos:
            assert i.unit and i.source and i.allowed
    table = provenance_table(vehicle.VehicleParameters())
    rule = "(0, inf) and > 4 wheel_mass (1 + mass_ratio)"  # measured: docs/parameters.md
    assert f"| total_mass | 1372.97 | kg | {rule} | Table 13 (M) |" in table


def test_units_convert_to_si(tmp_path):
    f = tmp_path / "v.toml"
    f.write_text(
        'total_mass = "1.5 t"\nwheelbase = "2700 mm"\nroll_stiffness_front_per_deg = '
        f'"{180 / math.pi * 1000} N m/rad"\n'
    )
    v = P.load_vehicle_file(f)
    assert v.total_mass == pytest.approx(1500.0, rel=1e-15)
    assert v.wheelbase == pytest.approx(2.7, rel=1e-15)
    assert v.roll_stiffness_front_per_deg == pytest.approx(1000.0, rel=1e-12)
    s = tmp_path / "s.toml"
    s.write_text('backrest_angle = "20 deg"\ncushion_stiffness = "60 kN/m"\n')
    seat = P.load_seat_file(s)
    assert seat.backrest_angle == pytest.approx(math.radians(20), rel=1e-15)
    assert seat.cushion_stiffness == 60e3
    pp = tmp_path / "p.toml"
    pp.write_text('stiffness_set = "initial"\n')
    got = P.load_passenger_file(pp, seat=seat)
    assert got.stiffness_set == "initial" and got.seat == seat


@pytest.mark.parametrize(
    "text, kind, match",
    [
        (
            "total_mass = -5\n",
            "vehicle",
            r"total_mass = -5 kg is outside the allowed range \(0, inf\) kg",
        ),
        (
            'total_mass = "5 lb"\n',
            "vehicle",
            r"total_mass = '5 lb': unit 'lb' is not allowed .*kg, g, t",
        ),
        (
            "totl_mass = 5\n",
            "vehicle",
            r"unknown field 'totl_mass' \(did you mean 'total_mass'\?\)",
        ),
        ('total_mass = "heavy"\n', "vehicle", r"total_mass = 'heavy': must be a number in kg"),
        (
            "damping_ratio_front = 2.5\n",
            "vehicle",
            r"damping_ratio_front = 2.5 - is outside .*\(0, 2\]",
        ),
        (
            'backrest_angle = "60 deg"\n',
            "seat",
            r"backrest_angle = 1.0472 rad is outside the allowed range",
        ),
        (
            'stiffness_set = "soft"\n',
            "passenger",
            r"stiffness_set = 'soft': allowed are modified, initial",
        ),
        ('kind = "seat"\n', "vehicle", r"kind = 'seat', but a 'vehicle' file was expected"),
        (
            "[vehicle]\ntotal_mass = 1\n",
            "vehicle",
            r"\[vehicle\]: a vehicle file is one flat table",
        ),
        ("total_mass = \n", "vehicle", r"not a valid TOML file"),
    ],
)
def test_bad_input_names_the_field_and_what_is_allowed(tmp_path, text, kind, match):
    f = tmp_path / "bad.toml"
    f.write_text(text)
    with pytest.raises(ParameterError, match=match):
        P.load_file(f, kind)


def test_missing_file_is_a_parameter_error(tmp_path):
    with pytest.raises(ParameterError, match="no such parameter file"):
        P.load_vehicle_file(tmp_path / "nope.toml")


def test_vehicle_dataclass_checks_its_ranges():
    with pytest.raises(ParameterError, match=r"wheelbase = 0 m is outside the allowed range"):
        vehicle.VehicleParameters(wheelbase=0.0)


def test_params_show_edit_simulate_reflects_mass_and_bad_value_exits_2(tmp_path, capsys):
    """Issue 14's 'done when': params show > car.toml, edit the mass, simulate uses it."""
    assert main(["params", "show", "vehicle"]) == 0
    text = capsys.readouterr().out
    car = tmp_path / "car.toml"
    car.write_text(text.replace("total_mass = 1372.97", "total_mass = 1600.0"))
    out = tmp_path / "run"
    assert (
        main(
            [
                "simulate",
                "--vehicle",
                str(car),
                "--mode",
                "car",
                "--road",
                "flat",
                "--speed",
                "10",
                "--duration",
                "0.5",
                "--no-plots",
                "--out",
                str(out),
            ]
        )
        == 0
    )
    s = json.loads((out / "summary.json").read_text())
    assert s["parameters"]["total_mass"] == 1600.0
    # static equilibrium on a flat road: the four tyre loads carry M g (Eq. 66, 72)
    for key in ("tyre_normal_force_min", "tyre_normal_force_max"):
        assert sum(s[key].values()) == pytest.approx(1600.0 * 9.81, rel=1e-9)
    assert (out / "parameters" / "vehicle.toml").read_text() == car.read_text()
    assert s["parameter_files"]["vehicle"]["values"]["total_mass"]["value"] == 1600.0
    car.write_text("total_mass = -1\n")
    assert main(["simulate", "--vehicle", str(car), "--mode", "car", "--out", str(out)]) == 2
    assert "total_mass = -1 kg is outside the allowed range" in capsys.readouterr().err


def test_params_show_table_and_out(tmp_path, capsys):
    assert main(["params", "show", "seat", "--table"]) == 0
    assert (
        "| cushion_stiffness | 80000 | N/m | (0, inf) | Table 5 (80 kN/m) |"
        in capsys.readouterr().out
    )
    f = tmp_path / "p.toml"
    assert main(["params", "show", "passenger", "--out", str(f)]) == 0
    assert P.load_passenger_file(f) == passenger.PassengerParameters()


def test_docs_show_the_provenance_tables_as_printed():
    from pathlib import Path

    text = (Path(__file__).resolve().parents[1] / "docs" / "parameters.md").read_text()
    for kind, cls in P.KINDS.items():
        assert provenance_table(cls()) in text, f"docs/parameters.md: regenerate the {kind} table"


def test_study_weights_takes_vehicle_and_passenger_files_and_keeps_them_apart(tmp_path, capsys):
    """A heavier car (``--vehicle FILE``) changes the study's runs; the file is copied into the
    result and enters the study parameters (so a resumed folder never mixes the two cars);
    ``--passenger FILE`` is a passenger file, a bad field exits 2 before any run."""
    car = tmp_path / "car.toml"
    assert main(["params", "show", "vehicle", "--out", str(car)]) == 0
    car.write_text(car.read_text().replace("total_mass = 1372.97", "total_mass = 1900.0"))
    base = ["study", "weights", "--runs", "2", "--duration", "2", "--serial"]
    assert main([*base, "--out", str(tmp_path / "d")]) == 0
    assert main([*base, "--vehicle", str(car), "--out", str(tmp_path / "h")]) == 0
    d = json.loads((tmp_path / "d" / "weights.json").read_text())
    h = json.loads((tmp_path / "h" / "weights.json").read_text())
    assert h["parameters"]["vehicle"]["total_mass"] == 1900.0 and d["parameters"]["vehicle"] is None
    assert h["parameter_files"]["vehicle"]["copy"] == "parameters/vehicle.toml"
    assert (tmp_path / "h" / "parameters" / "vehicle.toml").read_text() == car.read_text()
    e_d = d["energies_stats"]["L4L5_shear"]["mean"]
    e_h = h["energies_stats"]["L4L5_shear"]["mean"]
    assert e_d > 0 and e_h > 0 and e_h != pytest.approx(e_d, rel=1e-6)  # another car, another ride
    # the same folder with the other car: new runs, not the reused ones of the first car
    assert main([*base, "--vehicle", str(car), "--out", str(tmp_path / "d")]) == 0
    assert "2 runs computed, 0 reused" in capsys.readouterr().out
    pfile = tmp_path / "p.toml"
    assert main(["params", "show", "passenger", "--out", str(pfile)]) == 0
    pfile.write_text(
        pfile.read_text().replace('stiffness_set = "initial"', 'stiffness_set = "soft"')
    )
    assert main([*base, "--passenger", str(pfile), "--out", str(tmp_path / "p")]) == 2
    assert "stiffness_set" in capsys.readouterr().err


def test_study_backrest_runs_on_the_vehicle_file_and_records_it(tmp_path):
    car = tmp_path / "car.toml"
    assert main(["params", "show", "vehicle", "--out", str(car)]) == 0
    car.write_text(car.read_text().replace("total_mass = 1372.97", "total_mass = 1700.0"))
    out = tmp_path / "b"
    assert (
        main(
            [
                "study",
                "backrest",
                "--angles",
                "0",
                "--duration",
                "2",
                "--serial",
                "--vehicle",
                str(car),
                "--out",
                str(out),
            ]
        )
        == 0
    )
    r = json.loads((out / "backrest.json").read_text())
    assert r["ride"]["vehicle_params"]["total_mass"] == 1700.0
    assert r["parameter_files"]["vehicle"]["copy"] == "parameters/vehicle.toml"
    assert r["rows"][0]["arc_reduction_pct"] > 0


def test_template_and_kind_error_name_the_option_that_reads_the_file(tmp_path):
    """The seat template says --seat-params (the option), not --seat (the seat position)."""
    from ridecomfort_mj import parameter_files as P
    from ridecomfort_mj.errors import ParameterError

    assert "# Use it with --seat-params FILE." in P.template("seat")
    assert "# Use it with --vehicle FILE." in P.template("vehicle")
    assert "# Use it with --passenger FILE." in P.template("passenger")
    f = tmp_path / "seat.toml"
    f.write_text(P.template("seat"))
    with pytest.raises(ParameterError, match=r"use it with --seat-params FILE"):
        P.load_file(f, "vehicle")


def test_old_module_path_re_exports_the_same_objects():
    """``ridecomfort_mj.io.params`` (named in docs/parameters.md) is the moved module's names."""
    from ridecomfort_mj.io import params as old

    assert old.__all__ == P.__all__
    for name in P.__all__:
        assert getattr(old, name) is getattr(P, name)
