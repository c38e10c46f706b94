"""Figure wording (issue 23, part 7): what each axis says matches what is plotted."""

from __future__ import annotations

import numpy as np
import pytest
from matplotlib.figure import Figure

from ridecomfort_mj.metrics import iso2631
from ridecomfort_mj.plotting import evaluation as ep
from ridecomfort_mj.plotting import metrics as mp
from ridecomfort_mj.plotting import ride as ride_plots


@pytest.fixture
def captured(monkeypatch):
    """The figures the plot functions save (nothing is written)."""
    figs = []
    monkeypatch.setattr(Figure, "savefig", lambda self, *a, **k: figs.append(self))
    return figs


def test_running_rms_times_are_window_ends_and_the_axis_says_so(captured):
    fs, tau = 100.0, 1.0
    a = np.zeros(500)
    a[0] = 1.0  # an impulse in the first sample: in every window that ends before t = τ + dt
    t, r = iso2631.running_rms(a, fs, tau=tau)
    assert t[0] == pytest.approx(tau)  # the first value belongs to the window (0, τ]
    assert r[0] > 0 and r[1] == 0  # it leaves the window one sample after t = τ
    ep.plot_running_rms({"seat_z": (t, r)}, "unused.png")
    mp.plot_running_rms({"seat_z": (t, r)}, {"per_axis": {"seat_z": {"a_w_rms": 0.1}}}, "u.png")
    for fig in captured:
        label = fig.axes[0].get_xlabel()
        assert "end of" in label and "start" not in label


def test_drive_plot_puts_mm_and_mrad_on_separate_axes(captured):
    t = np.linspace(0, 2, 50)
    d = {"L5S1_axial": 1e-3 * np.sin(t), "L5S1_rotary": 5e-3 * np.cos(t)}
    ep.plot_drive(t, d, t, np.ones_like(t), 0.5, "unused.png")
    (fig,) = captured
    labels = {ax.get_ylabel(): ax for ax in fig.axes}
    mm = next(ax for lab, ax in labels.items() if "[mm]" in lab and "mrad" not in lab)
    mrad = next(ax for lab, ax in labels.items() if "[mrad]" in lab and "mm]" not in lab)
    assert [ln.get_label() for ln in mm.get_lines() if "L5S1" in ln.get_label()] == [
        "L5S1_axial [mm]"
    ]
    (rot,) = [ln for ln in mrad.get_lines() if "L5S1" in ln.get_label()]
    assert rot.get_label() == "L5S1_rotary [mrad]"
    np.testing.assert_allclose(rot.get_ydata(), 5.0 * np.cos(t))  # rad -> mrad


def test_passive_stays_visible_under_active_in_the_seat_spectra():
    """Two identical records (the worst case: active = passive): the first (passive) is solid,
    thicker and below; the second dashed and on top, so both show."""
    from ridecomfort_mj import report

    t = np.arange(0, 8, 1e-3)
    x = np.sin(2 * np.pi * 3 * t) + 0.1 * np.random.default_rng(0).standard_normal(t.size)
    seat = {k: x for k in report.SEAT_AXES}
    recs = [report.RideRecord(n, t, seat, {}) for n in ("passive", "active")]
    fig = ride_plots.psd_figure(recs, 0.0)
    for ax in fig.axes[:3]:  # the three axes; their twins (|W(f)|) come after
        pas, act = (ln for ln in ax.get_lines() if "(unweighted)" in ln.get_label())
        assert pas.get_label().startswith("passive") and act.get_label().startswith("active")
        assert pas.get_linestyle() == "-" and act.get_linestyle() == "--"
        assert pas.get_linewidth() > act.get_linewidth() and pas.get_zorder() < act.get_zorder()
    sig = {f"acc_{s}_z": x for s in ("seat_track", "cushion", "L3", "head")}
    recs = [report.RideRecord(n, t, seat, sig) for n in ("passive", "active")]
    ax = ride_plots.ride_transmissibility_figure(recs, 0.0).axes[0]
    pas, act = (ln for ln in ax.get_lines() if ln.get_label().startswith("head"))
    assert pas.get_label().endswith("passive") and act.get_label().endswith("active")
    assert pas.get_linewidth() > act.get_linewidth() and pas.get_zorder() < act.get_zorder()


def test_the_two_apparent_mass_figures_say_what_they_divide_by():
    """The study's figure divides the body force by the seat-track acceleration, the
    report's by the cushion-surface one; each title and axis says which, and its mass."""
    from ridecomfort_mj import report
    from ridecomfort_mj.plotting import passenger as plots

    f = np.linspace(0.5, 20, 40)
    am = {
        "frequencies_hz": f,
        "normalised": np.ones_like(f),
        "phase_deg": np.zeros_like(f),
        "peak_normalised": 1.0,
        "peak_frequency_hz": 5.0,
        "static_mass_kg": 39.14,
    }
    fig = plots.apparent_mass_figure({"apparent_mass": am, "published": {}})
    ax = fig.axes[0]
    assert "seat-track acceleration" in ax.get_title() and "m_static" in ax.get_title()
    assert "39.14 kg" in ax.get_ylabel()
    t = np.arange(0, 10, 1e-3)
    a = np.random.default_rng(1).standard_normal(t.size)
    rec = report.RideRecord("passive", t, {}, {"force_cushion": 40.0 * a, "acc_cushion_z": a})
    cor = report.Corridor(f, 0.5 * np.ones_like(f), 1.5 * np.ones_like(f), "c", "s", True)
    ax2 = ride_plots.ride_apparent_mass_figure(
        rec, report.seat_force_on_passenger(rec, 0.0), 0.0, cor, static_mass=40.0
    ).axes[0]
    assert "cushion-surface acceleration" in ax2.get_title()
    assert "m_static = 40.00 kg" in ax2.get_title() and "m_static" in ax2.get_ylabel()
    (line,) = [ln for ln in ax2.get_lines() if ln.get_label().startswith("model")]
    np.testing.assert_allclose(line.get_ydata(), 1.0, rtol=1e-6)  # 40 kg / 40 kg


def test_nonlinear_phase_points_are_drawn_on_the_branch_of_the_linear_curve():
    from ridecomfort_mj.plotting import core, passenger

    f = np.linspace(0.5, 20, 200)
    curve = -30.0 * f  # unwrapped: down to -600°
    fp = np.array([1.0, 7.0, 13.0, 19.0])
    true = -30.0 * fp + np.array([5.0, -8.0, 12.0, -3.0])  # near the curve
    wrapped = (true + 180.0) % 360.0 - 180.0  # what a sine run's phase estimate gives
    assert not np.allclose(wrapped, true)
    moved = core.phase_on_branch(fp, wrapped, f, curve)
    np.testing.assert_allclose(moved, true, atol=1e-9)
    turns = (moved - wrapped) / 360.0
    np.testing.assert_allclose(turns, np.round(turns), atol=1e-12)  # whole turns only
    ch = {
        "magnitude": np.ones_like(f),
        "phase_deg": curve,
        "peak_frequency_hz": 5.0,
        "peak_magnitude": 1.0,
        "nonlinear": {"frequencies_hz": fp, "magnitude": np.ones_like(fp), "phase_deg": wrapped},
    }
    res = {"frequencies_hz": f, "nonlinear_acc_amplitude_m_s2": 0.5}
    res.update({k: ch for k in passenger.CHANNEL_LABELS})
    fig = passenger.transmissibility_figure(res)
    axp = fig.axes[4]  # the first phase panel (row 2 of the 2 x 4 grid)
    pts = next(ln for ln in axp.get_lines() if ln.get_marker() == "o")
    np.testing.assert_allclose(pts.get_ydata(), true, atol=1e-9)
    core.pyplot().close(fig)
