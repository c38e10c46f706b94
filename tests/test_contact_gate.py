"""The push-only pads' contact gate (control.actuators.contact_gate): a backrest pad that
stands open passes no active force, and a closed one pulls the back at most by its own
compression force. Checked on a rough fore-aft ride that opens both pads, in the Python
and the native closed loop (which agree bit for bit), and on the literal lumbar reading,
which acts through the gap by design."""

from __future__ import annotations

import numpy as np
import pytest

from ridecomfort_mj import control as ctl
from ridecomfort_mj import passenger as psg
from ridecomfort_mj.control.native import library
from ridecomfort_mj.studies.transmissibility import RoughRide, rough_ride_input

#: Strong enough fore-aft and pitch motion that both pads open part of the time (assumed
#: test input: 2 m/s^2 r.m.s. fore-aft, 1.5 rad/s^2 pitch, 1-20 Hz, 3 s).
RIDE = RoughRide(duration=3.0, acc_rms_heave=2.0, acc_rms_cruise=2.0, pitch_acc_rms=1.5)


def _closed_loop(preset: str, native: bool):
    pm = psg.load(psg.passenger_preset(preset))
    plant = ctl.one_way_plant(pm, rough_ride_input(RIDE, pm.model.opt.timestep))
    return plant, ctl.run_closed_loop(plant, ctl.design(pm), native=native)


@pytest.fixture(scope="module")
def gated():
    return _closed_loop(psg.DEFAULT_PRESET, native=False)


def test_an_open_pad_passes_no_active_force_and_a_closed_one_no_more_pull_than_it_pushes(
    gated,
):
    _, run = gated
    # the pads' contact-force sensors (force_backrest_*_contact) at each step's x_k
    pad = np.column_stack(
        [run.signals["force_backrest_lumbar"], run.signals["force_backrest_thorax"]]
    )
    applied = run.force[1:, 1:]  # F_cL, F_cT at step k, gated by the pads at x_(k-1)
    before = pad[:-1]
    open_ = before <= 0.0
    assert open_[:, 0].mean() > 0.01 and open_[:, 1].mean() > 0.01  # both pads open at times
    assert np.all(applied[open_] == 0.0)
    assert np.all(applied >= -before - 1e-12)
    assert np.any(applied[~open_] != 0.0)  # and the controller acts while they touch


def test_the_native_loop_gates_bit_for_bit_as_the_python_loop(gated):
    if library() is None:
        pytest.skip("the native closed loop did not build here")
    _, py = gated
    _, nat = _closed_loop(psg.DEFAULT_PRESET, native=True)
    np.testing.assert_array_equal(nat.force, py.force)
    np.testing.assert_array_equal(nat.qpos, py.qpos)


def test_the_literal_lumbar_reading_acts_through_the_gap():
    _, run = _closed_loop("initial_settle_literal_lumbar", native=False)
    pad = run.signals["force_backrest_lumbar"][:-1]
    applied = run.force[1:, 1]
    through_air = (pad <= 0.0) & (applied != 0.0)
    assert through_air.mean() > 0.01
