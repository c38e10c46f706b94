"""The self-contained HTML report: closed forms of its spectral estimates, the demo's and
study control's report.html (verdict = summary numbers, everything inline), and a real
browser (Debian's headless chromium): a non-blank screenshot and no external request."""

from __future__ import annotations

import ast
import inspect
import json
import re
import shutil
import subprocess

import numpy as np
import pytest
from scipy import signal

from ridecomfort_mj import report
from ridecomfort_mj.cli import main
from ridecomfort_mj.metrics import spectra
from ridecomfort_mj.plotting import ride as ride_plots

CHROMIUM = next(
    (shutil.which(b) for b in ("chromium", "chromium-browser", "google-chrome") if shutil.which(b)),
    None,
)
PROBE = (
    "<script>window.addEventListener('load',function(){var r=performance"
    ".getEntriesByType('resource').map(function(e){return e.name});var p=document"
    ".createElement('pre');p.id='rc-resources';p.textContent=JSON.stringify(r);"
    "document.body.appendChild(p);});</script>"
)


def _sdof(fs=1000.0, T=60.0, m=40.0, fn=5.0, zeta=0.3, seed=1):
    """Base-excited mass-spring-damper: random base acceleration a, body acceleration y,
    and the base force F = m y (massless spring and damper). Closed forms (ω = 2πf):
    T(f) = (k + icω)/(k − mω² + icω), M(f) = m T(f)."""
    k = m * (2 * np.pi * fn) ** 2
    c = 2 * zeta * np.sqrt(k * m)
    t = np.arange(0, T, 1 / fs)
    rng = np.random.default_rng(seed)
    sos = signal.butter(4, 30.0, fs=fs, output="sos")
    a = signal.sosfilt(sos, rng.standard_normal(t.size))
    # relative coordinate r = x_body − x_base: m r'' + c r' + k r = −m a, and the body's
    # acceleration y = a + r'' = −(k r + c r') / m
    sys = signal.StateSpace([[0, 1], [-k / m, -c / m]], [[0], [-1]], [[-k / m, -c / m]], [[0]])
    _, y, _ = signal.lsim(sys, a, t)
    return t, a, y, m * y, (m, k, c)


def _closed_form(f, m, k, c):
    w = 2 * np.pi * f
    return (k + 1j * c * w) / (k - m * w**2 + 1j * c * w)


def test_transmissibility_and_apparent_mass_match_the_sdof_closed_form():
    t, a, y, F, (m, k, c) = _sdof()
    f, h, coh = spectra.transmissibility(t, a, y)
    band = (f >= 1) & (f <= 15)
    # 2 s segments (0.5 Hz) smear the 5 Hz peak (resolution bias, coherence 0.97 there):
    # 7 % within 1.5 Hz of it, 2 % elsewhere
    tol = np.where(np.abs(f[band] - 5.0) <= 1.5, 0.07, 0.02)
    exact = np.abs(_closed_form(f[band], m, k, c))
    assert np.all(np.abs(h[band] / exact - 1) <= tol)
    assert coh[band].min() > 0.95
    f, M, _ = spectra.apparent_mass(t, a, F)
    exact = m * _closed_form(f[band], m, k, c)
    assert np.all(np.abs(np.abs(M[band]) / np.abs(exact) - 1) <= tol)
    # phase: the force leads the base acceleration below resonance (damper), lags above
    np.testing.assert_allclose(np.angle(M[band]), np.angle(exact), atol=0.06)


def test_apparent_mass_of_a_rigid_body_is_its_mass():
    t = np.arange(0, 20, 1e-3)
    a = np.random.default_rng(0).standard_normal(t.size)
    _f, M, coh = spectra.apparent_mass(t, a, 39.14 * a + 5.0)  # a static load does not count
    assert np.allclose(M[1:], 39.14, rtol=1e-9) and np.allclose(coh[1:], 1.0)


def test_seat_force_on_passenger_removes_the_cushion_inertia():
    t = np.arange(0, 1, 1e-3)
    a = np.sin(20 * t)
    rec = report.RideRecord("x", t, {}, {"force_cushion": 500 + 53.0 * a, "acc_cushion_z": a})
    np.testing.assert_allclose(
        report.seat_force_on_passenger(rec, 13.6), (53.0 - 13.6) * (a - a.mean()), atol=1e-9
    )


def test_corridor_hook_draws_behind_the_curve(tmp_path):
    t, _a, y, F, (m, _k, _c) = _sdof(T=10)
    sig = {"force_cushion": F, "acc_cushion_z": y}
    rec = report.RideRecord("passive", t, {}, sig)
    cor = report.Corridor(
        np.array([0.5, 20.0]),
        np.array([0.5, 0.5]),
        np.array([1.5, 1.5]),
        "test corridor",
        "synthetic",
        normalised=True,
    )
    fig = ride_plots.ride_apparent_mass_figure(
        rec, report.seat_force_on_passenger(rec, 0.0), 0.0, cor, static_mass=m
    )
    ax = fig.axes[0]
    assert any("test corridor" in t.get_text() for t in ax.get_legend().get_texts())
    assert "no published corridor" not in ax.get_title()


def _external_refs(text: str) -> list[str]:
    refs = re.findall(r'\b(?:src|href|poster|data)\s*=\s*"([^"]*)"', text)
    refs += re.findall(r"url\(([^)]*)\)", text)
    return [r for r in refs if not r.startswith(("data:", "#"))]


@pytest.fixture(scope="module")
def demo_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("demo_report")
    assert (
        main(
            ["demo", "--out", str(out), "--duration", "3", "--video-size", "160x120", "--fps", "10"]
        )
        == 0
    )
    return out


def test_demo_report_is_self_contained_and_leads_with_the_summary_numbers(demo_dir):
    text = (demo_dir / "report.html").read_text()
    assert _external_refs(text) == []
    assert report.CSP in text
    verdict = text[text.index("<h2>Verdict</h2>") : text.index("</table>")]
    s = json.loads((demo_dir / "summary.json").read_text())
    for mode in ("passive", "active"):
        for v in (
            s[mode]["a_v_comfort"],
            s[mode]["bs6841_vdv"],
            s[mode]["vdi2057_k"],
            s[mode]["absorbed_power_w"],
            s[f"arc_{mode}"],
        ):
            assert f"{v:.4g}" in verdict
    assert f"{s['arc_reduction_pct']:.1f} %" in verdict
    assert text.index("<h2>Verdict</h2>") < text.index("Seat-surface spectra")
    for section in ("Transmissibility", "Apparent mass", "Time histories"):
        assert f"<h2>{section}</h2>" in text
    assert text.count("data:image/png;base64,") >= 7  # 3 spectral + 4 demo figures, + frames


def test_study_control_writes_report_and_takes_parameter_files(tmp_path):
    """report.html shows control.json's ARC. With --vehicle (M = 1.6 t) and --seat-params
    the files are copied and used: Table 13 fixes the ride frequencies, damping ratios and
    the mass ratio, so springs, dampers and tyre loads scale with M; the smallest tyre load
    on the same road scales by 1600 / 1372.97 (measured 1.1659 vs 1.1654; 1 % allowed for
    the rotational inertias, which do not scale)."""
    a_dir, b_dir = tmp_path / "a", tmp_path / "b"
    argv = ["study", "control", "--duration", "2", "--no-plots", "--no-effort-budget"]
    assert main([*argv, "--out", str(a_dir)]) == 0
    res = json.loads((a_dir / "control.json").read_text())
    text = (a_dir / "report.html").read_text()
    assert _external_refs(text) == []
    assert f"{res['arc_passive']:.4g}" in text and f"{res['arc_active']:.4g}" in text
    car, seat = tmp_path / "car.toml", tmp_path / "seat.toml"
    car.write_text('total_mass = "1.6 t"\n')
    seat.write_text('cushion_stiffness = "40 kN/m"\n')
    assert (
        main(
            [
                "study",
                "control",
                "--duration",
                "2",
                "--no-plots",
                "--no-effort-budget",
                "--vehicle",
                str(car),
                "--seat-params",
                str(seat),
                "--out",
                str(b_dir),
            ]
        )
        == 0
    )
    b = json.loads((b_dir / "control.json").read_text())
    assert b["tyre_min_normal_force_n"] / res["tyre_min_normal_force_n"] == pytest.approx(
        1600.0 / 1372.97, rel=0.01
    )
    assert b["parameters"]["seat"]["cushion_stiffness"] == 40e3
    assert (b_dir / "parameters" / "seat.toml").read_text() == seat.read_text()
    assert b["arc_passive"] != res["arc_passive"]


def _chromium(*args, timeout=90):
    return subprocess.run(
        [
            CHROMIUM,
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--hide-scrollbars",
            "--host-resolver-rules=MAP * ~NOTFOUND",
            *args,
        ],
        capture_output=True,
        text=True,
        timeout=timeout,
    )


def _resources(path) -> list[str]:
    out = _chromium("--virtual-time-budget=5000", "--dump-dom", path.as_uri()).stdout
    m = re.search(r'<pre id="rc-resources">(.*?)</pre>', out)
    assert m, "the probe did not run: chromium did not load the page"
    return json.loads(m.group(1).replace("&quot;", '"'))


@pytest.mark.skipif(
    CHROMIUM is None, reason="no headless chromium (make syslibs installs Debian's chromium)"
)
def test_report_renders_in_a_browser_non_blank_without_external_requests(demo_dir, tmp_path):
    from matplotlib.image import imread

    page = demo_dir / "report.html"
    shot = tmp_path / "shot.png"
    _chromium("--window-size=1200,2000", f"--screenshot={shot}", page.as_uri())
    img = imread(shot)[..., :3]
    assert img.shape[:2] == (2000, 1200)
    non_white = (img < 0.95).any(axis=2).mean()
    assert non_white > 0.05 and img.std() > 0.05  # text, tables and plots, not a blank page
    # what the page itself fetches: the CSP (which would also block it) removed, a probe
    # lists every resource the browser requested (data: URIs are not requests)
    text = re.sub(r'<meta http-equiv="Content-Security-Policy"[^>]*>', "", page.read_text())
    probe = tmp_path / "probe.html"
    probe.write_text(text.replace("</body>", PROBE + "</body>"))
    assert _resources(probe) == []
    # the probe sees external requests when there are some (loopback port 9: refused)
    neg = tmp_path / "neg.html"
    neg.write_text('<html><body><img src="http://127.0.0.1:9/x.png">' + PROBE + "</body></html>")
    assert _resources(neg) == ["http://127.0.0.1:9/x.png"]


def test_metrics_spectra_y_axis_spans_six_decades(tmp_path, monkeypatch):
    """Issue 14: the metrics spectra.png y-axis spanned 20 decades."""
    from ridecomfort_mj.metrics.weighting import apply_weighting
    from ridecomfort_mj.plotting import metrics as plots

    fs = 1000.0
    t = np.arange(0, 8, 1 / fs)
    raw = {"az": np.random.default_rng(0).standard_normal(t.size)}
    w = {"az": apply_weighting(raw["az"], fs, "Wk")}
    made = []
    orig = plots.new_figure
    monkeypatch.setattr(plots, "new_figure", lambda *a, **k: made.append(orig(*a, **k)) or made[-1])
    plots.plot_spectra(fs, raw, w, tmp_path / "s.png")
    lo, hi = made[0].axes[0].get_ylim()
    assert np.log10(hi / lo) == pytest.approx(plots.SPECTRA_DECADES + np.log10(3), abs=1e-9)


def test_demo_figures_say_what_they_show():
    """Issue 14, figures: seat accelerations passive | active in separate columns, said to be
    unweighted; disc deflections titled in words over the ARC window; power with its sign."""
    from ridecomfort_mj.studies import demo

    res = demo.run(demo.DemoConfig(duration=2.5))
    figs = demo.figures(res)
    acc = figs["seat_accelerations"]
    assert len(acc.axes) == 6 and "unweighted" in acc._suptitle.get_text()
    assert [acc.axes[i].get_title() for i in (0, 1)] == ["passive seat", "active seat"]
    assert all(len(ax.lines) == 1 for ax in acc.axes)  # one ride per panel, none on top
    defl = figs["disc_deflections"]
    titles = [ax.get_title() for ax in defl.axes]
    from ridecomfort_mj.metrics.arc import ARC_TERMS_6

    assert titles[0] == "L5–S1 disc: axial, compression +"
    assert not any(term in t for term in ARC_TERMS_6 for t in titles)  # no code names
    t0 = min(float(np.min(line.get_xdata())) for line in defl.axes[0].lines)
    assert t0 >= res.config.t_start  # the window ARC integrates over
    pw = figs["actuator_forces"].axes[1]
    assert "+ does work" in pw.get_ylabel() and "absorbs" in pw.get_title()
    for fig in figs.values():
        fig.clf()


def test_passenger_apparent_mass_tends_to_its_mass_above_the_seat():
    """The passenger model driven by a pure vertical random seat-track motion: the mean
    cushion force carries passenger + cushion, (39.14 + 13.6) kg x g (Table 1, Table 5; the
    upright backrest pushes along x only), and the apparent mass at the seat surface tends
    to 39.14 kg at low frequency: |M(1 Hz)| (1 - (1 Hz / f_peak)^2) within 5 % (the
    single-mode asymptote below the body's resonance f_peak). The legacy preset: the open-pad
    preset ``initial_settle`` has a fore-aft/pitch mode at 1.04 Hz and the default
    ``initial_settle_lumbar_40N`` one at 1.63 Hz (docs/passenger.md), so 1 Hz is not clearly
    below every mode there and the single-mode asymptote does not apply."""
    from ridecomfort_mj import passenger as psg

    pm = psg.load(psg.passenger_preset(psg.parameters.LEGACY_PRESET))
    dt = 1e-3
    t = np.arange(0, 12 + dt / 2, dt)
    rng = np.random.default_rng(3)
    sos = signal.butter(4, [0.3, 20], btype="band", fs=1 / dt, output="sos")
    a = signal.sosfilt(sos, rng.standard_normal(t.size))
    a *= 0.5 / np.std(a)  # 0.5 m/s^2 r.m.s.
    w = np.cumsum(a) * dt
    w -= np.linspace(0, 1, t.size) * w[-1]
    zero = np.zeros_like(t)
    dr = psg.drive(pm, psg.SeatTrackInput(t, w, zero, zero.copy()))
    m_above = sum(s.mass for s in pm.params.segments.values())
    assert m_above == pytest.approx(39.1426, abs=1e-4)
    m_c = pm.params.seat.cushion_mass
    assert np.mean(dr.signals["force_cushion"]) == pytest.approx((m_above + m_c) * 9.81, rel=2e-3)
    rec = report.RideRecord("vertical", dr.t, {}, dr.signals)
    sel = dr.t >= 1.0
    f, M, coh = spectra.apparent_mass(
        dr.t[sel],
        np.asarray(dr.signals["acc_cushion_z"])[sel],
        report.seat_force_on_passenger(rec, m_c)[sel],
    )
    band = (f >= 0.75) & (f <= 10)
    f_peak = f[band][np.argmax(np.abs(M[band]))]
    i1 = int(np.argmin(np.abs(f - 1.0)))
    assert coh[i1] > 0.99
    assert abs(M[i1]) * (1 - (1.0 / f_peak) ** 2) == pytest.approx(m_above, rel=0.05)


def test_all_names_every_public_function_and_class_of_the_module():
    tree = ast.parse(inspect.getsource(report))
    public = {
        n.name
        for n in tree.body
        if isinstance(n, (ast.FunctionDef, ast.ClassDef)) and not n.name.startswith("_")
    }
    assert public <= set(report.__all__), sorted(public - set(report.__all__))
    assert all(hasattr(report, n) for n in report.__all__)
