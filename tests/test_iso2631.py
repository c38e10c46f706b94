"""ISO 2631-1, BS 6841, VDI 2057 and absorbed-power evaluation on signals with closed-form answers."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ridecomfort_mj.metrics import absorbed_power as ap
from ridecomfort_mj.metrics import bs6841, iso2631, vdi2057
from ridecomfort_mj.metrics.weighting import analog_response, apply_weighting

FS = 1000.0


def sine(A, f, T, fs=FS, phase=0.0):
    t = np.arange(round(T * fs)) / fs
    return t, A * np.sin(2 * np.pi * f * t + phase)


# ---------------------------------------------------------------- r.m.s., VDV, crest factor


def test_rms_vdv_crest_of_a_sinusoid():
    """Over whole periods: a_rms = A/√2, VDV = A (3T/8)^¼ (∫sin⁴ = 3T/8), crest = √2."""
    A, f, T = 1.3, 4.0, 10.0
    _, x = sine(A, f, T, phase=0.3)
    assert iso2631.weighted_rms(x) == pytest.approx(A / math.sqrt(2), rel=1e-9)
    assert iso2631.vdv(x, FS) == pytest.approx(A * (3 * T / 8) ** 0.25, rel=1e-9)
    assert iso2631.crest_factor(x) == pytest.approx(math.sqrt(2), rel=1e-4)
    assert iso2631.msdv(x, FS) == pytest.approx(A * math.sqrt(T / 2), rel=1e-9)


def test_vdv_of_constant_and_of_a_shock():
    """VDV of a constant c over T is c T^¼; a short shock dominates VDV but not the r.m.s."""
    c, T = 0.7, 16.0
    x = np.full(int(T * FS), c)
    assert iso2631.vdv(x, FS) == pytest.approx(c * T**0.25, rel=1e-12)
    y = np.zeros(int(T * FS))
    y[5000:5100] = 10.0  # 0.1 s at 10 m/s²
    assert iso2631.vdv(y, FS) == pytest.approx(10.0 * 0.1**0.25, rel=1e-12)
    flags = iso2631.additional_method_flags(y, FS)
    assert flags["crest_factor_exceeds_9"] and flags["vdv_ratio_exceeds_1_75"]


def test_running_rms_linear_and_exponential_closed_forms():
    """A 0.5 s burst of constant c: linear MTVV = c (0.5/1)^½; exponential c (1 − e^-0.5)^½."""
    c = 2.0
    x = np.zeros(int(10 * FS))
    x[3000:3500] = c
    assert iso2631.mtvv(x, FS, mode="linear") == pytest.approx(c * math.sqrt(0.5), rel=1e-9)
    assert iso2631.mtvv(x, FS, mode="exponential") == pytest.approx(
        c * math.sqrt(1 - math.exp(-0.5)), rel=1e-9
    )
    # step from rest: exponential running mean square c²(1 − e^{−t/τ})
    step = np.full(int(5 * FS), c)
    t0, v = iso2631.running_rms(step, FS, mode="exponential")
    assert np.allclose(v**2, c**2 * (1 - np.exp(-t0 / 1.0)), rtol=1e-9)


def test_mtvv_of_a_sinusoid():
    """Linear, windows of whole periods: A/√2. Exponential steady state: the mean square
    A²/2 [1 − cos(2ωt − φ)/√(1 + (2ωτ)²)] peaks at A²/2 (1 + 1/√(1 + (2ωτ)²))."""
    A, f = 1.0, 2.0
    _, x = sine(A, f, 30.0)
    assert iso2631.mtvv(x, FS) == pytest.approx(A / math.sqrt(2), rel=1e-9)
    w = 2 * math.pi * f
    expected = A / math.sqrt(2) * math.sqrt(1 + 1 / math.sqrt(1 + (2 * w * 1.0) ** 2))
    assert iso2631.mtvv(x, FS, mode="exponential") == pytest.approx(expected, rel=2e-4)


def test_running_rms_errors():
    with pytest.raises(ValueError, match=r"shorter than the running r\.m\.s\. window"):
        iso2631.running_rms(np.ones(500), FS)
    with pytest.raises(ValueError, match=r"unknown running r\.m\.s\. mode"):
        iso2631.running_rms(np.ones(5000), FS, mode="median")
    with pytest.raises(ValueError, match="NaN"):
        iso2631.weighted_rms([0.0, float("nan")])


def test_weighted_sinusoid_end_to_end_against_table():
    """A = 1 m/s² at 5 Hz through Wk gives a_w = 1.039/√2 (ISO 2631-1 Table 3: Wk(5) = 1039)."""
    t, x = sine(1.0, 5.0, 40.0)
    aw = apply_weighting(x, FS, "Wk")
    steady = aw[t > 15.0]
    assert iso2631.weighted_rms(steady) == pytest.approx(1.039 / math.sqrt(2), rel=1e-3)


def test_msdv_at_the_peak_of_wf():
    """0.16 Hz (Wf = 1.006 in ISO 2631-1 Table 3), A = 1 m/s², 400 s after a 100 s settle:
    MSDV = 1.006 A (T/2)^½."""
    fs = 10.0
    t, x = sine(1.0, 0.16, 500.0, fs=fs)
    aw = apply_weighting(x, fs, "Wf")
    steady = aw[t >= 100.0]
    T = steady.size / fs
    assert iso2631.msdv(steady, fs) == pytest.approx(1.006 * math.sqrt(T / 2), rel=3e-3)


# ---------------------------------------------------------------- combination and guidance


def test_vibration_total_value_factors():
    aw = {"x": 0.3, "y": 0.4, "z": 0.5}
    assert iso2631.vibration_total_value(aw, iso2631.FACTORS_HEALTH_SEAT) == pytest.approx(
        math.sqrt((1.4 * 0.3) ** 2 + (1.4 * 0.4) ** 2 + 0.5**2)
    )
    assert iso2631.vibration_total_value(aw, iso2631.FACTORS_COMFORT_SEAT_SURFACE) == pytest.approx(
        math.sqrt(0.5)
    )
    back = iso2631.vibration_total_value(aw, iso2631.FACTORS_COMFORT_SEAT_BACK)
    assert back == pytest.approx(math.sqrt((0.8 * 0.3) ** 2 + (0.5 * 0.4) ** 2 + (0.4 * 0.5) ** 2))
    with pytest.raises(ValueError, match="no multiplying factor for axes"):
        iso2631.vibration_total_value({"q": 1.0}, iso2631.FACTORS_HEALTH_SEAT)


@pytest.mark.parametrize(
    "a_v,expected",
    [
        (0.0, ["not uncomfortable"]),
        (0.30, ["not uncomfortable"]),
        (0.315, ["a little uncomfortable"]),
        (0.55, ["a little uncomfortable", "fairly uncomfortable"]),
        (0.63, ["a little uncomfortable", "fairly uncomfortable"]),
        (0.9, ["fairly uncomfortable", "uncomfortable"]),
        (1.2, ["uncomfortable"]),
        (1.3, ["uncomfortable", "very uncomfortable"]),
        (2.0, ["very uncomfortable"]),
        (2.2, ["very uncomfortable", "extremely uncomfortable"]),
        (3.0, ["extremely uncomfortable"]),
    ],
)
def test_comfort_reactions_overlapping_bands(a_v, expected):
    """ISO 2631-1 Annex C.2.3 / spec Table 14, bands overlap."""
    assert iso2631.comfort_reactions(a_v) == expected


def test_comfort_reactions_reject_negative():
    with pytest.raises(ValueError):
        iso2631.comfort_reactions(-0.1)


def test_health_guidance_zone_time_dependence():
    z8 = iso2631.health_guidance_zone(0.6, 8 * 3600.0)
    assert (z8["lower"], z8["upper"], z8["zone"]) == (
        pytest.approx(0.45),
        pytest.approx(0.9),
        "caution",
    )
    z2 = iso2631.health_guidance_zone(0.6, 2 * 3600.0)  # Eq. B.1: ×(8/2)^½ = 2
    assert (z2["lower"], z2["upper"], z2["zone"]) == (
        pytest.approx(0.9),
        pytest.approx(1.8),
        "below",
    )
    z2b = iso2631.health_guidance_zone(0.6, 0.5 * 3600.0, equation="B.2")  # ×16^¼ = 2
    assert z2b["upper"] == pytest.approx(1.8)
    assert iso2631.health_guidance_zone(1.0, 8 * 3600.0)["zone"] == "above"
    with pytest.raises(ValueError, match="outside the caution zone's range"):
        iso2631.health_guidance_zone(0.5, 60.0)
    assert iso2631.vdv_guidance_zone(10.0) == "caution"


# ---------------------------------------------------------------- BS 6841


def test_bs6841_vdv_and_eq77_quartic_mean():
    """Eq. 77 divides by T: for a sinusoid it is A (3/8)^¼ whatever T, while the VDV grows as T^¼."""
    A, f = 1.0, 5.0
    for T in (8.0, 32.0):
        _, z = sine(A, f, T)
        zero = np.zeros_like(z)
        qm = bs6841.quartic_mean_eq77(zero, zero, z / bs6841.EQ77_Z_GAIN, FS)
        assert qm == pytest.approx(A * (3 / 8) ** 0.25, rel=1e-9)
        assert bs6841.vdv(z, FS) == pytest.approx(qm * T**0.25, rel=1e-9)
    assert bs6841.combined_vdv({"x": 1.0, "y": 2.0, "z": 3.0}) == pytest.approx(
        (1 + 16 + 81) ** 0.25
    )
    assert bs6841.combined_vdv({"x": 1.0}, bs6841.FACTORS_SEAT_BACK) == pytest.approx(0.8)


def test_bs6841_weighted_signals_use_wb_on_z():
    t, z = sine(1.0, 8.0, 30.0)
    w = bs6841.weighted_signals({"z": z}, FS)
    expected = abs(analog_response("Wb", 8.0, "bs6841")) / math.sqrt(2)
    assert iso2631.weighted_rms(w["z"][t > 15]) == pytest.approx(expected, rel=1e-4)
    with pytest.raises(ValueError, match="no BS 6841 weighting for axis"):
        bs6841.weighted_signals({"w": z}, FS)


# ---------------------------------------------------------------- VDI 2057


@pytest.mark.parametrize(
    "f,W", [(0.5, 0.0), (2.0, 10 * math.sqrt(2)), (5.0, 20.0), (20.0, 8.0), (100.0, 0.0)]
)
def test_vdi2057_k_value_of_a_sinusoid(f, W):
    """Guideline form: K = W_K(f) A/√2 with W_K = 10√f, 20, 160/f (spec Eq. 78)."""
    A = 0.3
    _, x = sine(A, f, 20.0)
    assert vdi2057.k_value(x, FS) == pytest.approx(W * A / math.sqrt(2), rel=1e-6, abs=1e-9)


def test_vdi2057_line_sum_form_double_weights_and_grows_with_record_length():
    """Eq. 78-79, line-sum reading: for a sinusoid ≈ W_K(f)|Wk(f)|A/√2 (start transient
    aside); for white noise the linear sum of line amplitudes grows like √T, the guideline
    K does not."""
    A, f = 0.3, 5.0
    W = abs(analog_response("Wk", f, "dissertation"))
    expected = 20.0 * W * A / math.sqrt(2)
    _, steady = sine(A * W, f, 40.0)  # the weighted signal in steady state, whole periods
    assert vdi2057.k_sum_eq79(steady, FS) == pytest.approx(expected, rel=1e-9)
    # two harmonics add linearly (not as a root sum of squares)
    _, h2 = sine(A, 20.0, 40.0)
    assert vdi2057.k_sum_eq79(steady / W + h2, FS) == pytest.approx(
        20 * A / math.sqrt(2) + 8 * A / math.sqrt(2), rel=1e-9
    )
    # from the raw signal the filter's start transient leaks into every line and adds to it
    _, x = sine(A, f, 40.0)
    assert vdi2057.k_value_dissertation(x, FS, form="line_sum") > expected
    rng = np.random.default_rng(1)
    noise = rng.standard_normal(int(40 * FS))
    short, long_ = noise[: int(10 * FS)], noise
    r_dis = vdi2057.k_value_dissertation(long_, FS, form="line_sum") / vdi2057.k_value_dissertation(
        short, FS, form="line_sum"
    )
    r_k = vdi2057.k_value(long_, FS) / vdi2057.k_value(short, FS)
    assert r_dis == pytest.approx(2.0, rel=0.15)
    assert r_k == pytest.approx(1.0, rel=0.05)


def _band_noise(T: float, seed: int, fs: float = 200.0) -> np.ndarray:
    """Stationary Gaussian noise, 2nd-order Butterworth band 2-15 Hz, T seconds at fs."""
    from scipy import signal

    b, a = signal.butter(2, [2.0, 15.0], "bandpass", fs=fs)
    settle = 2000  # samples dropped: the filter's start transient (its poles decay in < 1 s)
    x = signal.lfilter(b, a, np.random.default_rng(seed).standard_normal(int(T * fs) + settle))
    return x[settle:]


def test_vdi2057_spectral_form_does_not_depend_on_record_length():
    """Spec form of Eq. 79 (spectral integral with its Δf): records of 10 s and 40 s of the
    same stationary random process, different seeds, read the same K within 2 %.

    One record's K scatters (its periodogram lines are Rayleigh distributed): measured
    coefficient of variation 3.5 % at 10 s, 1.6 % at 40 s over 30 seeds. So the expectation
    is compared over the same total duration, 24 x 10 s against 6 x 40 s (standard error of
    the difference ≈ 1 %); the line-sum reading of the same records differs by ×2 = √4."""
    fs = 200.0
    short = [_band_noise(10.0, seed, fs) for seed in range(24)]
    long_ = [_band_noise(40.0, 100 + seed, fs) for seed in range(6)]
    k_short = np.mean([vdi2057.k_value_dissertation(x, fs) for x in short])
    k_long = np.mean([vdi2057.k_value_dissertation(x, fs) for x in long_])
    assert k_long == pytest.approx(k_short, rel=0.02)
    s_short = np.mean([vdi2057.k_value_dissertation(x, fs, form="line_sum") for x in short])
    s_long = np.mean([vdi2057.k_value_dissertation(x, fs, form="line_sum") for x in long_])
    assert s_long / s_short == pytest.approx(2.0, rel=0.05)


def test_vdi2057_spectral_form_is_the_line_sum_times_sqrt_df():
    """K_spectral = Σ W_K √G Δf = Σ W_K a_rms,k √Δf = K_line_sum √Δf, Δf = fs/n; a steady
    sinusoid therefore reads W_K(f) a_rms / √T."""
    A, f, T = 0.3, 5.0, 8.0
    _, x = sine(A, f, T)
    assert vdi2057.k_spectral_eq79(x, FS) == pytest.approx(
        20.0 * A / math.sqrt(2) / math.sqrt(T), rel=1e-9
    )
    rng = np.random.default_rng(3)
    y = rng.standard_normal(5000)
    assert vdi2057.k_spectral_eq79(y, FS) == pytest.approx(
        vdi2057.k_sum_eq79(y, FS) * math.sqrt(FS / y.size), rel=1e-12
    )


def test_vdi2057_unknown_form_is_refused():
    with pytest.raises(ValueError, match=r"unknown VDI 2057 K form 'sum'; available"):
        vdi2057.k_value_dissertation(np.zeros(100), FS, form="sum")


@pytest.mark.parametrize(
    "K,label",
    [
        (0.05, "There is no oscillation"),
        (0.2, "The first sensations appear"),
        (3.0, 'Oscillations feel "strong"'),
        (4.0, 'Oscillations feel "strong"'),
        (5.0, "Very strong level of perception"),
        (100.0, "Above the range of Table 15 (K > 63)"),
    ],
)
def test_vdi2057_table15(K, label):
    assert vdi2057.interpret_k(K) == label


# ---------------------------------------------------------------- absorbed power


def test_absorbed_power_forms():
    """With K(f) = c: P = c · var(a); a unit filter gives P = var(a)."""
    _, x = sine(2.0, 3.0, 10.0)
    assert ap.absorbed_power_spectral(x, FS, lambda f: np.full_like(f, 0.5)) == pytest.approx(
        0.5 * 2.0, rel=1e-9
    )
    unit = ap.AbsorbedPowerFilter(b=(1.0,), a=(1.0,), source="test: unit gain")
    assert ap.absorbed_power(x, FS, unit) == pytest.approx(2.0, rel=1e-9)
    with pytest.raises(ValueError, match="no absorbed-power filter given"):
        ap.absorbed_power(x, FS, None)
    assert ap.exceeds_comfort_limit(6.5) and not ap.exceeds_comfort_limit(5.9)


def _chrono_coefficients(T):
    """Digital coefficients of Project Chrono's ChAbsorbed_Power_Vertical::Config (ChFilters.cpp)
    for step T [s], input in ft/s² — the published numbers our analog form must reproduce."""
    b = [
        29 * T * (22 * T + 1),
        29 * T * (22 * T - 1),
        -29 * T * (22 * T + 1),
        -29 * T * (22 * T - 1),
    ]
    q_plus, q_minus = 375 * T * T + 24 * T + 2, 375 * T * T - 24 * T + 2
    a = [
        (63 * T + 2) * q_plus,
        (63 * T - 2) * q_plus + (63 * T + 2) * (750 * T * T - 4),
        (63 * T + 2) * q_minus + (63 * T - 2) * (750 * T * T - 4),
        (63 * T - 2) * q_minus,
    ]
    return np.array(b) / a[0], np.array(a) / a[0]


@pytest.mark.parametrize("fs", [100.0, 1000.0])
def test_absorbed_power_filter_reproduces_chrono(fs):
    """The bilinear transform of our analog H (converted back to ft/s² input) gives Chrono's
    coefficients exactly."""
    from scipy import signal

    filt = ap.VERTICAL_FILTER
    b_ft = np.array(filt.b) / ap.FT_PER_M
    bz, az = signal.bilinear(b_ft, filt.a, fs=fs)
    bc, ac = _chrono_coefficients(1.0 / fs)
    bz = np.concatenate([bz, np.zeros(4 - bz.size)]) if bz.size < 4 else bz
    assert np.allclose(az, ac, rtol=1e-12, atol=1e-14)
    assert np.allclose(bz, bc, rtol=1e-10, atol=1e-14)


def test_absorbed_power_of_sinusoids_and_the_6w_limit():
    """P = K(f) A²/2 with K = |H|²; at the 4.5 Hz peak (K = 2.24 W/(m/s²)²) 1.64 m/s² r.m.s.
    reaches 6 W."""
    f = 4.5
    K = abs(ap.VERTICAL_FILTER.response(f)) ** 2
    assert K == pytest.approx(2.24, rel=0.01)
    _, x = sine(1.0, f, 20.0)
    assert ap.absorbed_power(x, FS) == pytest.approx(K / 2, rel=1e-6)
    a_rms_6w = math.sqrt(ap.COMFORT_LIMIT_W / K)
    assert a_rms_6w == pytest.approx(1.64, rel=0.01)
    # the body-resonance shape: K peaks between 4 and 5 Hz
    ff = np.linspace(1, 20, 400)
    assert 4.0 < ff[np.argmax(np.abs(ap.VERTICAL_FILTER.response(ff)))] < 5.0
