"""Backrest supports as seat parameters (issue 19): the support moved along e_R after the
Section 2.6 settle (a position or a target preload), two-sided pads, the literal lumbar
actuation, and the per-contact report every run writes."""

from __future__ import annotations

import dataclasses
import types

import mujoco
import numpy as np
import pytest

from ridecomfort_mj import passenger
from ridecomfort_mj.errors import EquilibriumError, ParameterError
from ridecomfort_mj.passenger.parameters import PassengerParameters, Seat, passenger_preset


@pytest.fixture(scope="module")
def open_pad():
    return passenger.load("initial_settle")


@pytest.fixture(scope="module")
def lumbar40():
    return passenger.load("initial_settle_lumbar_40N")


def test_the_support_moved_to_a_preload_carries_it_in_a_stable_equilibrium(open_pad, lumbar40):
    eq = lumbar40.equilibrium
    assert eq.forces["backrest_lumbar"] == pytest.approx(40.0, abs=1e-5)
    assert eq.residual < passenger.EQUILIBRIUM_TOLERANCE
    assert eq.stiffness_eigenvalues[0] > 0.0
    # the support had to cross the settled gap first, then press in by 40 N / k_pad at least
    gap = -open_pad.equilibrium.q0["backrest_lumbar"]
    k = lumbar40.params.seat.backrest_lumbar_stiffness
    assert gap > 0.02  # the open pad of the Table 9 seat (26 mm)
    assert lumbar40.preload["backrest_lumbar"] > gap + 40.0 / k
    assert eq.q0["backrest_lumbar"] == pytest.approx(40.0 / k, rel=1e-6)  # F = k q_R at rest
    # the pushed back leans harder on the thorax pad
    assert eq.forces["backrest_thorax"] > open_pad.equilibrium.forces["backrest_thorax"]
    # qpos0 is the equilibrium (the model is re-referenced at it)
    assert np.allclose(lumbar40.model.qpos0, eq.qpos, atol=1e-12)
    # push-only: the pad's force range excludes pulling, and its actuator acts
    a = lumbar40.model.actuator("backrest_lumbar_contact")
    assert a.forcerange[0] == 0.0
    assert lumbar40.model.actuator("F_cL").gainprm[0] == 1.0
    assert open_pad.model.actuator("F_cL").gainprm[0] == 0.0


def test_a_support_position_and_the_preload_it_gives_are_the_same_seat(lumbar40):
    shift = lumbar40.preload["backrest_lumbar"]
    seat = dataclasses.replace(Seat(), backrest_lumbar_position=shift, backrest_lumbar_preload=0.0)
    pm = passenger.load(PassengerParameters(seat=seat))
    assert pm.equilibrium.forces["backrest_lumbar"] == pytest.approx(40.0, abs=1e-4)
    assert np.allclose(pm.equilibrium.qpos, lumbar40.equilibrium.qpos, atol=1e-8)


def test_settling_with_the_support_already_moved_folds(lumbar40):
    """The order matters: sit down on the Table 9 seat, then move the support. Pressing
    the stress-free Table 12 pose onto the moved support folds the loading path early
    (measured 0.348 g)."""
    p = lumbar40.params
    pre = {"backrest_lumbar": lumbar40.preload["backrest_lumbar"]}
    model = passenger.build_passenger_spec(
        p, preload=pre, timestep=lumbar40.model.opt.timestep
    ).compile()
    with pytest.raises(EquilibriumError, match=r"folds between 0\.3\d+ g"):
        passenger.settle(model, p)


def test_two_sided_pads_touch_at_zero_force_and_pull_when_the_back_leaves(open_pad):
    pm = passenger.load("initial_settle_two_sided")
    eq = pm.equilibrium
    assert abs(eq.forces["backrest_lumbar"]) < 1e-6
    assert eq.stiffness_eigenvalues[0] > open_pad.equilibrium.stiffness_eigenvalues[0]
    m = pm.model
    assert m.actuator("backrest_lumbar_contact").forcerange[0] < 0.0
    d = mujoco.MjData(m)
    k = pm.params.seat.backrest_lumbar_stiffness
    forces = []
    for dq in (1e-3, -1e-3):  # L3 sheared toward and away from the pad, at rest
        d.qpos[:] = eq.qpos
        d.qpos[m.joint("disc_L3L4_shear").qposadr[0]] += dq
        mujoco.mj_forward(m, d)
        q = passenger.element_deflections(m, d)["backrest_lumbar"]
        f = float(d.actuator("backrest_lumbar_contact").force[0])
        assert f == pytest.approx(k * q, rel=1e-9, abs=1e-9)  # F = k q_R on both sides
        forces.append(f)
    assert min(forces) < -1.0 < 1.0 < max(forces)  # it pushes one way and pulls the other
    # the same lumbar pad push-only and touching (the zero-force preset) never pulls
    push = passenger.load("initial_settle_touching_lumbar")
    assert push.model.actuator("backrest_lumbar_contact").forcerange[0] == 0.0


def test_a_two_sided_pad_left_open_is_refused():
    # the Table 9 seat: the lumbar pad stands open
    p = PassengerParameters(seat=Seat(backrest_contact="two_sided", backrest_lumbar_preload=0.0))
    with pytest.raises(ParameterError, match=r"the lumbar pad pulls .* \(it stands open\)"):
        passenger.load(p)


def test_the_literal_lumbar_actuation_acts_across_the_gap(open_pad):
    pm = passenger.load("initial_settle_literal_lumbar")
    assert pm.equilibrium.q0["backrest_lumbar"] < -0.02  # the pad stands open
    assert pm.model.actuator("F_cL").gainprm[0] == 1.0
    # F_cL pushes L3 along e_R: a positive force accelerates L3 away from the seat (-x)
    d = pm.make_data()
    mujoco.mj_forward(pm.model, d)
    a0 = d.qacc.copy()
    d.ctrl[pm.model.actuator("F_cL").id] = 10.0
    mujoco.mj_forward(pm.model, d)
    assert not np.allclose(d.qacc, a0)
    d0 = open_pad.make_data()
    b0 = d0.qacc.copy()
    d0.ctrl[open_pad.model.actuator("F_cL").id] = 10.0
    mujoco.mj_forward(open_pad.model, d0)
    assert np.array_equal(d0.qacc, b0)  # through an open pad: nothing


def test_contact_summary_counts_contact_pulling_and_air():
    n = 10
    sig = {
        "force_backrest_lumbar": np.array([0, 0, 5, 5, 5, 5, 5, 5, 0, 0], float),
        "force_F_cL": np.array([-1, 2, -6, 1, 0, 0, 0, 0, 0, 0], float),
        "force_backrest_thorax": np.full(n, 50.0),
        "force_cushion": np.full(n, 500.0),
    }
    s = passenger.contact_summary(sig, {"backrest_lumbar": 5.0})
    lum = s["backrest_lumbar"]
    assert lum["contact_share"] == pytest.approx(0.6)
    assert lum["min_force_N"] == 0.0 and lum["max_force_N"] == 5.0
    assert lum["static_force_N"] == 5.0
    # net force < 0: sample 0 (-1 through air) and sample 2 (5 - 6): the seat would pull
    assert lum["pull_share"] == pytest.approx(0.2)
    assert lum["min_net_force_N"] == -1.0
    assert lum["actuator_through_air_share"] == pytest.approx(0.2)  # samples 0 and 1
    assert lum["actuator_pull_through_air_share"] == pytest.approx(0.1)  # sample 0
    assert s["backrest_thorax"]["contact_share"] == 1.0
    assert s["backrest_thorax"]["actuator_through_air_share"] == 0.0
    assert s["cushion"]["static_force_N"] is None


def test_bad_support_parameters_name_the_field():
    with pytest.raises(ParameterError, match=r"backrest_lumbar: give its position .* not both"):
        Seat(backrest_lumbar_position=0.03, backrest_lumbar_preload=40.0)
    with pytest.raises(ParameterError, match="backrest_thorax_preload = -1 N: a pad only pushes"):
        Seat(backrest_thorax_preload=-1.0)
    with pytest.raises(ParameterError, match="outside the allowed range"):
        Seat(backrest_lumbar_position=0.2)
    with pytest.raises(ParameterError, match="backrest_contact='glued': allowed are"):
        Seat(backrest_contact="glued")


def test_the_cli_flags_select_the_presets():
    from ridecomfort_mj.cli.options import passenger_parameters_from_args, passenger_spec_from_args

    args = types.SimpleNamespace(passenger="initial_settle", lumbar_preload=40.0)
    assert passenger_parameters_from_args(args) == passenger_preset("initial_settle_lumbar_40N")
    assert passenger_spec_from_args(args) == "initial_settle_lumbar_40N"
    args = types.SimpleNamespace(passenger="initial_settle", lumbar_actuation="literal")
    assert passenger_spec_from_args(args) == "initial_settle_literal_lumbar"
    with pytest.raises(
        ParameterError,
        match=r"--lumbar-preload must be a finite number >= 0 N and <= 1000 N, got -5",
    ):
        passenger_parameters_from_args(
            types.SimpleNamespace(passenger="initial_settle", lumbar_preload=-5.0)
        )


def test_runs_saved_before_issue_19_reload_with_the_supports_at_table_9():
    old = dataclasses.asdict(passenger_preset("initial_settle"))
    for k in (
        "backrest_lumbar_position",
        "backrest_thorax_position",
        "backrest_lumbar_preload",
        "backrest_thorax_preload",
        "backrest_contact",
        "lumbar_actuation",
    ):
        old["seat"].pop(k)
    run = types.SimpleNamespace(meta={"passenger_parameters": old})
    assert passenger.passenger_parameters(run) == passenger_preset("initial_settle")


def test_equilibrium_record_reports_each_pad(lumbar40, open_pad):
    rec = passenger.equilibrium_record(lumbar40)["backrest_pads"]
    assert rec["lumbar"]["static_force_N"] == pytest.approx(40.0, abs=1e-5)
    assert rec["lumbar"]["target_preload_N"] == 40.0
    assert rec["lumbar"]["support_position_m"] == pytest.approx(lumbar40.preload["backrest_lumbar"])
    assert rec["lumbar"]["actuator_gain"] == 1.0
    rec0 = passenger.equilibrium_record(open_pad)["backrest_pads"]
    assert rec0["lumbar"]["static_force_N"] == 0.0 and rec0["lumbar"]["actuator_gain"] == 0.0
    assert rec0["thorax"]["static_force_N"] > 50.0


def test_a_least_energy_passenger_holds_table_12_whatever_the_supports():
    """The supports move after the Section 2.6 settle; a least-energy passenger holds the
    Table 12 pose with backrest_min_preload on both pads and does not use them (as a
    settled passenger does not use backrest_min_preload)."""
    legacy = passenger_preset("modified_least_energy_20N")
    moved = dataclasses.replace(
        legacy, seat=dataclasses.replace(legacy.seat, backrest_lumbar_preload=40.0)
    )
    pm = passenger.load(moved)
    assert pm.equilibrium.forces["backrest_lumbar"] == pytest.approx(20.0, abs=1e-6)
    assert passenger.equilibrium_record(pm)["backrest_pads"]["lumbar"]["target_preload_N"] is None


def test_the_default_seat_is_the_default_presets_seat():
    assert PassengerParameters() == passenger_preset(passenger.DEFAULT_PRESET)
    assert Seat() == passenger_preset(passenger.DEFAULT_PRESET).seat
    assert passenger_preset("initial_settle").seat.backrest_lumbar_preload == 0.0


def test_the_default_meets_the_evidence_it_was_chosen_by(open_pad):
    """docs/passenger.md, "Choice of the default": the lumbar support pushes, the pad stays
    in contact >= 99 % of the time on a passive class-B ride (10 s, 25 m/s, seed 0) and
    never pulls, and the apparent-mass peak lies in the published 4-6.5 Hz range
    (Maeda & Mansfield 2005) where the open pad's does not."""
    from ridecomfort_mj.passenger import human_data
    from ridecomfort_mj.studies import presets
    from ridecomfort_mj.studies import transmissibility as T

    pm = passenger.load()
    assert passenger.preset_name(pm.params) == passenger.DEFAULT_PRESET
    assert pm.equilibrium.forces["backrest_lumbar"] > 0.0
    lumbar = presets.contacts_on_roads(pm, ("B",), duration=10.0)["B"]["backrest_lumbar"]
    assert lumbar["contact_share"] >= 0.99 and lumbar["pull_share"] == 0.0
    f = T.default_frequencies(160)
    peaks = {}
    for name, p in (("default", pm), ("open", open_pad)):
        peaks[name] = T.peak(f, np.asarray(T.model_apparent_mass(p, f)["normalised"]))[0]
    rng = human_data.APPARENT_MASS_PEAK_FREQUENCY_HZ
    assert human_data.in_range(peaks["default"], rng)
    assert not human_data.in_range(peaks["open"], rng)


def test_study_presets_writes_the_evidence_table(tmp_path, capsys):
    import json

    from ridecomfort_mj.cli import main

    out = tmp_path / "p"
    assert main(["study", "presets", "--presets", "nope", "--out", str(out)]) == 2
    assert "unknown passenger preset 'nope'" in capsys.readouterr().err
    rc = main(
        [
            "study",
            "presets",
            "--presets",
            "initial_settle_lumbar_40N",
            "--duration",
            "0.5",
            "--out",
            str(out),
        ]
    )
    assert rc == 0
    rows = json.loads((out / "presets.json").read_text())["rows"]
    (row,) = rows
    assert row["preset"] == "initial_settle_lumbar_40N"
    assert row["equilibrium"]["backrest_pads"]["lumbar"]["static_force_N"] == pytest.approx(40.0)
    assert set(row["contacts"]) == {"A", "B", "C", "bump"}
    assert len(row["chapter2"]) == 5
    assert "| initial_settle_lumbar_40N | 4.6" in (out / "presets.md").read_text()
