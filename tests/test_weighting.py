"""Frequency weightings against the standards' own tables and the analog definitions.

Reference values
----------------
ISO 2631-1:1997 Table 3 (principal weightings Wk, Wd, Wf) and Table 4 (additional
weightings Wc, We, Wj), weighting factors × 1000 at nominal one-third-octave
frequencies. We do not hold the standard's text; the values come from two independent
public transcriptions (a Python "ISO2631Analyzer" table of all six weightings, and a table
of Wk and Wd from 0.1 to 400 Hz in another repository), which agree wherever they overlap.

Tolerances
----------
ISO 8041 allows of the order of ±1 dB on a vibration meter's frequency weighting inside
the nominal band (the standard's text was not available to us; see docs/metrics.md). The
checks here are much tighter: the analog definition must reproduce every printed table
value to within half a unit of its last printed digit plus 0.3 % (assumed slack for the
standard's own rounding of the parameters), and the digital implementations must follow
the analog definition to 0.01 dB (FFT) or 0.15 dB (bilinear IIR at 1000 Hz).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from ridecomfort_mj.metrics import weighting as wt

# ISO 2631-1:1997 Tables 3 and 4, factors x 1000 as printed (strings keep the printed
# precision, which sets the rounding tolerance).
F_NOMINAL = [
    "0.1",
    "0.125",
    "0.16",
    "0.2",
    "0.25",
    "0.315",
    "0.4",
    "0.5",
    "0.63",
    "0.8",
    "1",
    "1.25",
    "1.6",
    "2",
    "2.5",
    "3.15",
    "4",
    "5",
    "6.3",
    "8",
    "10",
    "12.5",
    "16",
    "20",
    "25",
    "31.5",
    "40",
    "50",
    "63",
    "80",
]
TABLE = {
    "Wk": "31.2 48.6 79.0 121 182 263 352 418 459 477 482 484 494 531 631 804 967 1039 1054 "
    "1036 988 902 768 636 513 405 314 246 186 132",
    "Wd": "62.4 97.3 158 243 365 530 713 853 944 992 1011 1008 968 890 776 642 512 409 323 "
    "253 212 161 125 100 80.0 63.2 49.4 38.8 29.5 21.1",
    "Wc": "62.4 97.2 158 243 364 527 708 843 929 972 991 1000 1007 1012 1017 1022 1024 1013 "
    "974 891 776 647 512 409 325 256 199 156 118 84.4",
    "We": "62.5 97.5 159 245 368 536 723 862 939 941 880 772 632 512 409 323 253 202 160 125 "
    "100 80.1 62.5 50.0 39.9 31.6 24.7 19.4 14.8 10.5",
    "Wj": "31.0 48.3 78.5 120 181 262 351 417 458 478 484 485 483 482 489 524 528 793 946 "
    "1017 1030 1026 1018 1012 1007 1001 991 972 931 843",
}
# Wf (ISO 2631-1 Table 3) from 0.02 Hz to 4 Hz.
F_WF = [
    "0.02",
    "0.025",
    "0.0315",
    "0.04",
    "0.05",
    "0.063",
    "0.08",
    "0.1",
    "0.125",
    "0.16",
    "0.2",
    "0.25",
    "0.315",
    "0.4",
    "0.5",
    "0.63",
    "0.8",
    "1",
    "1.25",
    "1.6",
    "2",
    "2.5",
    "3.15",
    "4",
]
TABLE_WF = (
    "24.2 37.7 59.7 97.1 157 267 461 695 895 1006 992 854 619 384 224 116 53.0 23.5 "
    "9.98 3.77 1.55 0.64 0.25 0.097"
)
# Wk and Wd above 80 Hz (second transcription), 100 ... 400 Hz.
F_HIGH = ["100", "125", "160", "200", "250", "315", "400"]
TABLE_HIGH = {
    "Wk": "88.7 54.0 28.5 15.2 7.90 3.98 1.95",
    "Wd": "14.1 8.63 4.55 2.43 1.26 0.64 0.31",
}

#: Printed values that contradict both the Annex A formula and their own neighbours (see
#: test_table_misprints): Wd at 10 Hz (212; the 1/f trend from 8 and 12.5 Hz gives 202)
#: and Wj at 4 Hz (528 between 524 and 793; the formula gives 627).
MISPRINTS = {("Wd", "10"), ("Wj", "4")}

#: Assumed slack on top of the printing resolution for the table comparison [-].
TABLE_SLACK = 0.003


def _half_unit(s: str) -> float:
    decimals = len(s.split(".")[1]) if "." in s else 0
    return 0.5 * 10.0**-decimals


def _rows():
    for name, vals in TABLE.items():
        for f, v in zip(F_NOMINAL, vals.split()):
            yield name, f, v
    for f, v in zip(F_WF, TABLE_WF.split()):
        yield "Wf", f, v
    for name, vals in TABLE_HIGH.items():
        for f, v in zip(F_HIGH, vals.split()):
            yield name, f, v


TABLE_ROWS = list(_rows())


def _db(x):
    return 20.0 * np.log10(x)


@pytest.mark.parametrize("name,f,v", [r for r in TABLE_ROWS if (r[0], r[1]) not in MISPRINTS])
def test_analog_definition_reproduces_iso2631_table(name, f, v):
    """|W(j2πf)| equals the printed ISO 2631-1 factor within its rounding."""
    expected = float(v) / 1000.0
    got = abs(wt.analog_response(name, float(f)))
    tol = _half_unit(v) / float(v) + TABLE_SLACK
    assert got == pytest.approx(expected, rel=tol), (
        f"{name} at {f} Hz: {_db(got / expected):+.3f} dB"
    )


@pytest.mark.parametrize("name,f", sorted(MISPRINTS))
def test_table_misprints(name, f):
    """The two excluded table entries disagree with the formula *and* with the log-log
    interpolation of their own neighbours, while the formula agrees with that interpolation."""
    i = F_NOMINAL.index(f)
    vals = [float(x) / 1000 for x in TABLE[name].split()]
    fl, fr = float(F_NOMINAL[i - 1]), float(F_NOMINAL[i + 1])
    x = float(f)
    interp = math.exp(
        np.interp(
            math.log(x),
            [math.log(fl), math.log(fr)],
            [math.log(vals[i - 1]), math.log(vals[i + 1])],
        )
    )
    formula = abs(wt.analog_response(name, x))
    printed = vals[i]
    assert abs(_db(printed / formula)) > 0.4
    assert abs(_db(formula / interp)) < abs(_db(printed / interp))


def test_table_agreement_summary():
    """Maximum deviation of the analog definition from the table, per weighting [dB]."""
    worst = {}
    for name, f, v in TABLE_ROWS:
        if (name, f) in MISPRINTS:
            continue
        d = abs(_db(abs(wt.analog_response(name, float(f))) / (float(v) / 1000)))
        worst[name] = max(worst.get(name, 0.0), d)
    # Measured: Wk 0.024, Wd 0.053, Wf 0.079 (a 2-digit entry), Wc 0.034, We 0.031, Wj 0.032.
    assert max(worst.values()) < 0.1, worst


# ----------------------------------------------------------------------------------------
# Digital implementations against the analog definition


def _steady_state_error(name, fs, f, method, variant="iso", amplitude=1.7):
    """Max error of the weighted sinusoid against A|W| sin(ωt + ∠W) after the transient."""
    w = wt.get_weighting(name, variant)
    settle = 14.0 / w.slowest_decay_rate()  # e^-14 ≈ 1e-6 of the start transient left
    n_per = max(2, math.ceil(4.0 * f))  # evaluate over ≥ 4 s or ≥ 2 periods
    T = settle + max(4.0, n_per / f) + _edge(w, fs)
    t = np.arange(int(T * fs)) / fs
    x = amplitude * np.sin(2 * np.pi * f * t)
    y = wt.apply_weighting(x, fs, name, variant=variant, method=method, remove_mean=False)
    H = wt.analog_response(w, f)
    ref = amplitude * abs(H) * np.sin(2 * np.pi * f * t + np.angle(H))
    keep = (t >= settle) & (t <= t[-1] - _edge(w, fs))
    rms_ratio = np.sqrt(np.mean(y[keep] ** 2) / np.mean(ref[keep] ** 2))
    return float(np.max(np.abs(y[keep] - ref[keep])) / (amplitude * abs(H))), float(rms_ratio)


def _edge(w, fs):
    """Duration at the record's end affected by the FFT method's Nyquist taper [s]:
    five inverse taper widths (the taper is a zero-phase roll-off above the band)."""
    nyq = fs / 2
    f_t = max(w.band[1], wt.FFT_TAPER_START * nyq)
    return 5.0 / (nyq - f_t)


WHOLE_BODY = ["Wk", "Wd", "Wc", "We", "Wj", "Wb"]
F_TEST = [0.5, 1.0, 2.0, 4.0, 8.0, 16.0, 31.5, 63.0, 80.0]


@pytest.mark.parametrize("fs", [200.0, 500.0, 1000.0])
@pytest.mark.parametrize("name", WHOLE_BODY)
def test_fft_method_sinusoid_gives_W_times_amplitude(name, fs):
    """A sinusoid of amplitude A at f gives a_w = |W(f)| A/√2, in phase with W(f)."""
    for f in F_TEST:
        err, ratio = _steady_state_error(name, fs, f, "fft")
        assert err < 5e-4, (name, fs, f, err)
        assert abs(_db(ratio)) < 0.01, (name, fs, f, _db(ratio))


def test_fft_method_wf_motion_sickness():
    for fs in (5.0, 100.0):
        for f in (0.1, 0.16, 0.25, 0.4, 0.5):
            err, ratio = _steady_state_error("Wf", fs, f, "fft")
            assert err < 2e-4 and abs(_db(ratio)) < 0.01, (fs, f, err)


#: Measured maximum in-band (0.5-80 Hz) deviation of the bilinear IIR from the analog
#: response [dB, degrees] by sampling rate; asserted with a small margin.
IIR_LIMITS = {1000.0: (0.13, 1.3), 2000.0: (0.035, 0.35), 4000.0: (0.009, 0.09)}


@pytest.mark.parametrize("fs", sorted(IIR_LIMITS))
@pytest.mark.parametrize("name", WHOLE_BODY)
def test_iir_method_within_limits(name, fs):
    f = 10 ** (np.arange(-3, 20) / 10)  # 0.5 ... 80 Hz, one-third octaves
    hd = wt.digital_response(name, f, fs)
    ha = wt.analog_response(name, f)
    db_lim, deg_lim = IIR_LIMITS[fs]
    assert np.max(np.abs(_db(np.abs(hd) / np.abs(ha)))) < db_lim
    assert np.max(np.abs(np.angle(hd / ha, deg=True))) < deg_lim


def test_iir_time_domain_matches_its_response():
    _err, ratio = _steady_state_error("Wk", 1000.0, 8.0, "iir")
    hd = abs(wt.digital_response("Wk", [8.0], 1000.0)[0])
    ha = abs(wt.analog_response("Wk", 8.0))
    assert ratio == pytest.approx(hd / ha, rel=1e-4)


def test_low_sampling_rate_is_refused_with_a_clear_message():
    x = np.zeros(1000)
    with pytest.raises(ValueError, match=r"sampling rate 100 Hz is too low for Wk.*f_max"):
        wt.apply_weighting(x, 100.0, "Wk")
    # narrowing the band accepts it, and the band below Nyquist is still exact
    err, _ = _steady_state_error_fmax()
    assert err < 2e-4
    with pytest.raises(ValueError, match=r"method='iir' needs fs >= 1000 Hz"):
        wt.apply_weighting(x, 500.0, "Wk", method="iir")
    with pytest.raises(ValueError, match=r"unknown weighting 'Wz'.*available"):
        wt.get_weighting("Wz")
    with pytest.raises(ValueError, match="unknown weighting variant"):
        wt.get_weighting("Wk", "din")


def _steady_state_error_fmax():
    fs, f, A = 100.0, 6.3, 1.0
    t = np.arange(int(20 * fs)) / fs
    y = wt.apply_weighting(A * np.sin(2 * np.pi * f * t), fs, "Wk", f_max=40.0, remove_mean=False)
    H = wt.analog_response("Wk", f)
    ref = A * abs(H) * np.sin(2 * np.pi * f * t + np.angle(H))
    keep = (t > 10) & (t < t[-1] - 5.0 / (fs / 2 - 40.0))
    return float(np.max(np.abs(y[keep] - ref[keep])) / abs(H)), None


def test_fft_method_record_end_artifact_is_bounded():
    """The zero-phase Nyquist taper lets the last few samples see the record's abrupt end;
    the deviation there stays below 2 % of the weighted amplitude (fs = 200 Hz, worst case)."""
    fs, f, A = 200.0, 0.5, 1.0
    w = wt.get_weighting("Wk")
    t = np.arange(int(20 * fs)) / fs
    y = wt.apply_weighting(A * np.sin(2 * np.pi * f * t), fs, "Wk", remove_mean=False)
    H = wt.analog_response(w, f)
    ref = A * abs(H) * np.sin(2 * np.pi * f * t + np.angle(H))
    tail = t > 10
    assert np.max(np.abs(y[tail] - ref[tail])) < 0.02 * abs(H)


def test_causal_start_from_rest_and_mean_removal():
    """FFT method equals a causal filter from rest (compared with the IIR at 4 kHz)."""
    fs = 4000.0
    t = np.arange(int(3 * fs)) / fs
    x = np.sin(2 * np.pi * 3.0 * t) + 0.5 * np.sin(2 * np.pi * 11.0 * t)
    y_fft = wt.apply_weighting(x, fs, "Wk", remove_mean=False)
    y_iir = wt.apply_weighting(x, fs, "Wk", method="iir", remove_mean=False)
    assert np.max(np.abs(y_fft - y_iir)) < 2e-3 * np.max(np.abs(y_fft))
    # a gravity offset changes nothing once the mean is removed
    y_g = wt.apply_weighting(x + 9.81, fs, "Wk")
    assert np.allclose(y_g, wt.apply_weighting(x, fs, "Wk"), atol=1e-9)


# ----------------------------------------------------------------------------------------
# Variants: BS 6841 and the dissertation's forms


def test_bs6841_wb_equals_iso8041_wb_and_low_frequency_gain():
    f = np.logspace(-1, 2.5, 50)
    assert np.allclose(wt.analog_response("Wb", f, "bs6841"), wt.analog_response("Wb", f, "iso"))
    # BS 6841 states K = 0.4 as the gain below the upward step: W(f)/(Hh Hl Ht) -> 0.4
    w = wt.get_weighting("Wb")
    assert w.K * (w.f5 / w.f6) ** 2 == pytest.approx(0.4, rel=1e-12)


def test_bs6841_wf_is_1024_times_iso_wf():
    f = np.logspace(-2, 0.6, 30)
    r = np.abs(wt.analog_response("Wf", f, "bs6841") / wt.analog_response("Wf", f, "iso"))
    assert np.allclose(r, 1.024)


def test_dissertation_forms_differ_as_documented():
    """Eq. 74 Wk: +0.26 dB below 1 Hz (f6 3.3 vs 3.35 Hz); Eq. 76 Wb: −0.21 dB (no K)."""
    low = np.array([0.5, 0.63, 0.8, 1.0])
    d_wk = _db(
        np.abs(wt.analog_response("Wk", low, "dissertation") / wt.analog_response("Wk", low))
    )
    assert np.allclose(d_wk, _db((3.35 / 3.3) ** 2), atol=0.03)
    band = 10 ** (np.arange(-3, 20) / 10)
    d_all = _db(
        np.abs(wt.analog_response("Wk", band, "dissertation") / wt.analog_response("Wk", band))
    )
    assert np.max(np.abs(d_all)) < 0.3
    d_wb = _db(
        np.abs(wt.analog_response("Wb", band, "dissertation") / wt.analog_response("Wb", band))
    )
    assert np.max(np.abs(d_wb - _db(1 / 1.024))) < 0.12
    d_wd = _db(
        np.abs(wt.analog_response("Wd", band, "dissertation") / wt.analog_response("Wd", band))
    )
    assert np.max(np.abs(d_wd)) < 0.02


def test_weighting_structure():
    """Zero gain at DC, the Wk plateau of ~1.05 near 6.3 Hz, −40 dB/decade roll-off above f2."""
    assert abs(wt.analog_response("Wk", 1e-6)) < 1e-9
    assert abs(wt.analog_response("Wk", 6.3)) == pytest.approx(1.054, rel=0.005)
    r = abs(wt.analog_response("Wd", 4000.0)) / abs(wt.analog_response("Wd", 400.0))
    # Wd above 100 Hz: 1/f from the a-v transition times 1/f² from the low pass: −60 dB/dec
    assert _db(r) == pytest.approx(-60.0, abs=0.5)
