"""Passenger frequency-domain validation: linear vs nonlinear, convergence, CLI outputs."""

from __future__ import annotations

import json

import numpy as np
import pytest

from ridecomfort_mj import passenger
from ridecomfort_mj.cli import main
from ridecomfort_mj.studies import transmissibility as T

F_CHECK = np.array([1.0, 3.5, 8.0, 16.0])


def test_the_fitted_lumbar_pad_touches_the_back_and_the_open_one_does_not():
    """backrest_fit='touch_settled' puts the lumbar pad on the back (0.1 mm slack): at
    0.05 m/s^2 and 1 Hz the trunk's fore-aft motion engages it, so the run departs from the
    (pad-free) linearization; with the pad 26 mm away (Table 9 fit, ``initial_settle``, the
    default before issue 19) it stays linear, and so does the default's lumbar pad
    preloaded to 40 N (it stays closed: the linearization holds its stiffness)."""
    f = np.array([1.0])
    dev = {}
    for name in ("initial_settle_touching_lumbar", "initial_settle"):
        pm_ = passenger.load(name)
        Hl = T.linear_transmissibility(T.passenger_linearization(pm_), f)["head_x"]
        Hn = T.nonlinear_transmissibility(pm_, f, acc_amplitude=0.05)["head_x"]
        dev[name] = abs(abs(Hn[0]) / abs(Hl[0]) - 1)
        assert pm_.equilibrium.forces["backrest_lumbar"] == 0.0
    assert pm_.q0["backrest_lumbar"] < -0.02  # the open pad: > 20 mm of air
    assert dev["initial_settle"] < 0.01 < dev["initial_settle_touching_lumbar"]
    pm_ = passenger.load("initial_settle_lumbar_40N")
    Hl = T.linear_transmissibility(T.passenger_linearization(pm_), f)["head_x"]
    Hn = T.nonlinear_transmissibility(pm_, f, acc_amplitude=0.05)["head_x"]
    assert abs(abs(Hn[0]) / abs(Hl[0]) - 1) < 0.01


@pytest.fixture(scope="module")
def pm():
    return passenger.load()


def test_small_amplitude_nonlinear_runs_match_the_linearization(pm):
    L = T.passenger_linearization(pm)
    Hl = T.linear_transmissibility(L, F_CHECK)
    Hn = T.nonlinear_transmissibility(pm, F_CHECK, acc_amplitude=0.05)
    for ch in T.CHANNELS:
        np.testing.assert_allclose(np.abs(Hn[ch]), np.abs(Hl[ch]), rtol=0.01, err_msg=ch)
        np.testing.assert_allclose(np.angle(Hn[ch] / Hl[ch]), 0.0, atol=np.radians(1.0), err_msg=ch)


def test_the_default_timestep_is_converged(pm):
    """RK4 at the default step vs half of it: the nonlinear response changes < 0.3 %."""
    fine = passenger.load(timestep=pm.model.opt.timestep / 2)
    a = T.nonlinear_transmissibility(pm, F_CHECK)
    b = T.nonlinear_transmissibility(fine, F_CHECK)
    for ch in ("L5_z", "head_z"):
        np.testing.assert_allclose(np.abs(a[ch]), np.abs(b[ch]), rtol=3e-3, err_msg=ch)


def test_transmissibility_is_one_at_low_frequency_and_falls_at_high(pm):
    """A body riding on springs follows the seat quasi-statically and is isolated far above
    its resonances: |T(0.1 Hz)| -> 1, |T(40 Hz)| < 1 for the head."""
    L = T.passenger_linearization(pm)
    H = T.linear_transmissibility(L, np.array([0.05, 40.0]))
    for ch in ("L5_z", "L3_z", "head_z"):
        assert abs(H[ch][0]) == pytest.approx(1.0, abs=2e-3), ch
    assert abs(H["head_z"][1]) < 0.2
    assert abs(H["head_x"][0]) < 0.01  # no fore-aft motion from slow heave


def test_transmissibility_command_writes_the_documented_files(tmp_path):
    out = tmp_path / "tr"
    assert main(["transmissibility", "--out", str(out), "--n-nonlinear", "3"]) == 0
    tr = json.loads((out / "transmissibility.json").read_text())
    assert len(tr["frequencies_hz"]) > 10
    for ch in ("L5_z", "L3_z", "head_z", "head_x"):
        c = tr[ch]
        assert len(c["magnitude"]) == len(c["phase_deg"]) == len(tr["frequencies_hz"])
        assert min(tr["frequencies_hz"]) <= c["peak_frequency_hz"] <= max(tr["frequencies_hz"])
        assert c["peak_magnitude"] == pytest.approx(max(c["magnitude"]), rel=0.02)
    eq = json.loads((out / "equilibrium.json").read_text())
    assert eq["residual"] < 1e-9 and "L5S1_shear" in eq["q0"]
    assert eq["method"] == "settle" and eq["preset"] == passenger.DEFAULT_PRESET
    assert eq["converged"] is True and eq["min_stiffness_eigenvalue"] > 0
    val = json.loads((out / "validation.json").read_text())
    for ch in ("L5_z", "L3_z", "head_z", "head_x"):
        assert val[ch]["peak_frequency_hz"] == pytest.approx(tr[ch]["peak_frequency_hz"])
        assert 0 < val[ch]["damping_ratio"] < 1
    am = val["apparent_mass"]
    assert am["peak_normalised"] == pytest.approx(max(am["normalised"]), rel=0.02)
    assert min(tr["frequencies_hz"]) <= am["peak_frequency_hz"] <= max(tr["frequencies_hz"])
    # every file records the preset and its q0 table
    for f in ("transmissibility.json", "validation.json", "equilibrium.json"):
        d = json.loads((out / f).read_text())
        assert d["passenger_preset"] == passenger.DEFAULT_PRESET
        assert d["passenger_q0"] == pytest.approx(eq["q0"])
    for f in (
        "transmissibility.png",
        "disc_responses.png",
        "heave_impulse.png",
        "apparent_mass.png",
        "chain_vs_curvilinear.json",
        "heave_impulse.json",
        "disc_responses.json",
    ):
        assert (out / f).stat().st_size > 500, f
    # the typed result: the study's file round-trips, and each part file is that part with
    # the provenance merged in (the keys the files always had)
    r = T.TransmissibilityResult.from_json((out / "transmissibility_study.json").read_text())
    assert T.TransmissibilityResult.from_json(r.to_json()) == r
    for name in T.PARTS:
        assert json.loads((out / name).read_text()) == r.part(name), name
    assert set(tr) == {
        "frequencies_hz",
        "input",
        "nonlinear_acc_amplitude_m_s2",
        *T.CHANNELS,
        "passenger_preset",
        "passenger_parameters",
        "passenger_q0",
        "parameters",
        "versions",
    }
    assert r.apparent_mass_peak_hz == am["peak_frequency_hz"]
    assert r.peaks_hz["head_z"] == tr["head_z"]["peak_frequency_hz"]
    assert "apparent mass: peak" in r.summary()


def test_apparent_mass_tends_to_the_static_mass_and_the_default_is_nearer_the_human_data():
    """|M|/m -> 1 as f -> 0 (Newton: the seat carries the static mass; the backrest pushes
    horizontally at β = 0). The default's apparent-mass peak frequency is nearer the
    published 4-6.5 Hz range than the legacy preset's, and its vertical peaks lower."""
    from ridecomfort_mj.passenger import human_data

    f = np.array([0.05, 0.1])
    rng = human_data.APPARENT_MASS_PEAK_FREQUENCY_HZ
    dist, head = {}, {}
    for name in (passenger.DEFAULT_PRESET, passenger.LEGACY_PRESET):
        pm_ = passenger.load(name)
        am = T.model_apparent_mass(pm_, f)
        assert am["normalised"][0] == pytest.approx(1.0, abs=0.01), name
        ff = T.default_frequencies()
        a = T.model_apparent_mass(pm_, ff)
        pf, _ = T.peak(ff, np.asarray(a["normalised"]))
        dist[name] = max(rng.low - pf, pf - rng.high, 0.0)
        head[name] = T.peak(
            ff, T.linear_transmissibility(T.passenger_linearization(pm_), ff)["head_z"]
        )[1]
    assert dist[passenger.DEFAULT_PRESET] < dist[passenger.LEGACY_PRESET]
    assert head[passenger.DEFAULT_PRESET] < head[passenger.LEGACY_PRESET]


def test_transmissibility_command_rejects_bad_arguments(tmp_path, capsys):
    assert main(["transmissibility", "--out", str(tmp_path), "--backrest-angle-deg", "90"]) == 2
    assert "--backrest-angle-deg must be a finite number >= -10 deg and <= 45 deg" in (
        capsys.readouterr().err
    )
    assert main(["transmissibility", "--out", str(tmp_path), "--n-nonlinear", "1"]) == 2
    assert main(["transmissibility", "--out", str(tmp_path), "--passenger", "soft"]) == 2
    assert "valid presets" in capsys.readouterr().err
