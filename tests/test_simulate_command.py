"""`ridecomfort simulate` (car alone): files, summary values, errors."""

import json

import numpy as np
import pytest

from ridecomfort_mj import vehicle
from ridecomfort_mj.cli import main


def test_simulate_writes_summary_signals_and_plots(tmp_path, capsys):
    out = tmp_path / "run"
    assert (
        main(
            [
                "simulate",
                "--road",
                "B",
                "--speed",
                "20",
                "--duration",
                "2",
                "--seed",
                "1",
                "--steer-step-deg",
                "0.2",
                "--out",
                str(out),
            ]
        )
        == 0
    )
    text = (out / "summary.json").read_text()
    summary = json.loads(text)
    # the typed result reads the file and writes it back to the byte
    from ridecomfort_mj.studies.simulate import SimulateResult

    assert SimulateResult.from_json(text).to_json() + "\n" == text
    sig = np.load(out / "signals.npz")
    rms = np.sqrt(np.mean(sig["cg_heave_acc"] ** 2))
    assert summary["cg_heave_acc_rms"] == pytest.approx(rms)
    assert set(summary["seat_track_acc_rms"]) == {"x", "y", "z"}
    for key in (
        "tyre_normal_force_min",
        "tyre_normal_force_max",
        "suspension_travel_min",
        "suspension_travel_max",
    ):
        assert set(summary[key]) == set(vehicle.SEATS)
    assert summary["tyre_normal_force_min"]["fl"] <= summary["tyre_normal_force_max"]["fl"]
    assert summary["yaw_rate_final"] > 0.0  # left step steer turns left
    assert summary["parameters"]["total_mass"] == 1372.97
    assert (out / "cg_heave_acc.png").stat().st_size > 1000
    # the seat it simulated: comfort over t >= 1 s and ARC; a one-screen summary printed
    assert summary["comfort"]["seat_pad"]["per_axis"]["az"]["a_w_rms"] > 0
    assert summary["arc"]["arc_eq84"] > 0 and summary["arc"]["t_start"] == 1.0
    assert all(sig[k].shape[0] == sig["t"].size for k in sig.files if k != "corners")
    printed = capsys.readouterr().out
    assert (
        "seat pad a_w r.m.s." in printed
        and "ARC (Eq. 84)" in printed
        and len(printed.splitlines()) < 20
    )


@pytest.mark.parametrize(
    "argv, message",
    [
        (["--road", "Z"], "road must be one of A, B, C, D, E, F, G, H, bump, flat or a FILE.csv"),
        (["--speed", "-3"], "--speed must be a finite number >= 0 m/s"),
        (["--seat", "middle"], "allowed: fl, fr, rl, rr"),
        (["--duration", "0"], "--duration must be a finite number >= 0.01 s"),
    ],
)
def test_simulate_rejects_bad_input(tmp_path, capsys, argv, message):
    assert main(["simulate", *argv, "--out", str(tmp_path / "x")]) == 2
    assert message in capsys.readouterr().err


#: summary.json's keys as `simulate` wrote them before the typed result (main, 2 s runs).
CAR_KEYS = [
    "cg_heave_acc_rms", "seat", "seat_track_acc_rms", "tyre_normal_force_min",
    "tyre_normal_force_max", "suspension_travel_min", "suspension_travel_max",
    "yaw_rate_final", "lateral_acc_final", "speed_final", "units", "plausibility_warnings",
    "road", "arguments", "parameters", "parameter_files", "seat_track_positions", "timestep",
    "start_position", "versions", "mode", "n_samples", "comfort", "plots",
]  # fmt: skip


def test_simulate_result_round_trips_and_keeps_the_file_keys(tmp_path):
    """The typed result of a short car run: to_json -> from_json gives it back field by
    field; the file keeps its keys in their order; plots written are the names it records."""
    from ridecomfort_mj import output
    from ridecomfort_mj.studies import simulate as sim

    r = sim.run(sim.SimulateConfig(mode="car", duration=2.1))
    back = sim.SimulateResult.from_json(r.to_json())
    assert back == r and back is not r
    assert list(r.to_dict()) == CAR_KEYS
    assert r.field_units()["tyre_normal_force_min"] == "N" and r.field_units()["timestep"] == "s"
    # the comfort ratings start at T_START: 2.1 s leaves 1.1 s, rated
    assert r.comfort["t_start"] == sim.T_START and r.comfort["seat_pad"]["per_axis"]
    with pytest.raises(Exception, match="no runs"):
        back.plot(tmp_path)
    written = output.write(r, tmp_path / "out", command=["test"], echo=None)
    assert "car mode, 25 m/s for 2.1 s" in r.summary()
    assert written[0] == "summary.json" and set(r.plots) <= set(written)
    assert {"signals.npz", "run.json", "run.npz"} <= set(written)
    sig = np.load(tmp_path / "out" / "signals.npz")
    assert sig["t"].size == r.n_samples
    assert np.sqrt(np.mean(sig["cg_heave_acc"] ** 2)) == pytest.approx(r.cg_heave_acc_rms)


def test_memory_estimate_grows_at_the_measured_rates():
    """Duck-typed config: the per-second slope is BYTES_PER_SECOND of the mode, the
    per-metre one ROAD_BYTES_PER_METRE of the road kind (a CSV road adds nothing)."""
    import types

    from ridecomfort_mj.studies import simulate as sim

    def cfg(**kw):
        return types.SimpleNamespace(**{"road": "A", "mode": "scene", "duration": 1.0, **kw})

    assert sim.memory_estimate(cfg(duration=3.0), 0) - sim.memory_estimate(cfg(), 0) == (
        pytest.approx(2.0 * sim.BYTES_PER_SECOND["scene"])
    )
    for road, kind in (("bump", "bump"), ("flat", "flat"), ("C", "iso")):
        extra = sim.memory_estimate(cfg(road=road), 1e3) - sim.memory_estimate(cfg(road=road), 0)
        assert extra == pytest.approx(1e3 * sim.ROAD_BYTES_PER_METRE[kind])
    assert sim.memory_estimate(cfg(road="x.csv"), 1e3) == sim.memory_estimate(cfg(), 0)
