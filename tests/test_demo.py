"""`ridecomfort demo` end to end on a short scenario: every artefact exists and is valid."""

from __future__ import annotations

import json

import pytest

from ridecomfort_mj import render
from ridecomfort_mj.cli import main

KEYS = (
    "passive",
    "active",
    "arc_passive",
    "arc_active",
    "arc_reduction_pct",
    "peak_force_n",
    "rms_force_n",
    "peak_power_w",
    "cg_heave_acc_rms",
    "parameters",
    "versions",
    "config",
)


@pytest.fixture(scope="module")
def demo_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("demo")
    assert (
        main(
            ["demo", "--out", str(out), "--duration", "3", "--video-size", "160x120", "--fps", "10"]
        )
        == 0
    )
    return out


def test_demo_summary_holds_every_key_and_consistent_numbers(demo_dir):
    s = json.loads((demo_dir / "summary.json").read_text())
    for k in KEYS:
        assert k in s, k
    for mode in ("passive", "active"):
        for k in (
            "a_w_rms",
            "a_v_comfort",
            "comfort_reaction",
            "bs6841_vdv",
            "vdi2057_k",
            "absorbed_power_w",
            "arc",
        ):
            assert k in s[mode], (mode, k)
        assert set(s[mode]["a_w_rms"]) == {"x", "y", "z"}
    assert s["arc_reduction_pct"] == pytest.approx(100 * (1 - s["arc_active"] / s["arc_passive"]))
    assert s["arc_active"] < s["arc_passive"]  # the active seat lowers ARC
    assert set(s["peak_force_n"]) == {"hip", "lumbar", "thorax"}
    assert s["versions"]["mujoco"]
    report = (demo_dir / "report.md").read_text()
    for png in ("seat_accelerations", "arc_growth", "disc_deflections", "actuator_forces"):
        assert (demo_dir / f"{png}.png").stat().st_size > 1000
        assert f"({png}.png)" in report


def test_demo_videos_decode_with_the_right_frame_count_and_size(demo_dir):
    ok, why = render.gl_available()
    if not ok:
        pytest.skip(f"no off-screen GL: {why}")
    import mediapy

    s = json.loads((demo_dir / "summary.json").read_text())
    v = mediapy.read_video(str(demo_dir / "passenger_passive_vs_active.mp4"))
    assert abs(len(v) - 30) <= 1  # 3 s at 10 fps
    # passive | active | overlay, 4 px apart, over the 60 px strip (max(60, 120 // 4))
    assert v.shape[1:3] == (120 + 60, 3 * 160 + 2 * render.SIDE_BY_SIDE_GAP)
    assert s["videos"]["passenger"]["magnify"] >= 1
    c = mediapy.read_video(str(demo_dir / "car.mp4"))
    # 2W x 9W/8 = 320 x 180 over the road-profile strip (180 / 3 = 60 px)
    assert abs(len(c) - 30) <= 1 and c.shape[1:3] == (180 + 60, 320)


def test_demo_passive_and_active_panels_differ_visibly(demo_dir):
    """Issue 23: the two panels must not look alike. Measured twice: by the renderer on
    the frames before any text is drawn (summary.json), and here on the decoded mp4 with
    the text bands (top quarter: labels; bottom fifth: time and factor) left out. A pixel
    differs when its luma differs by more than 10 gray levels (render.DIFFERENCE_THRESHOLD);
    fewer than 1 % such pixels on average would be panels a viewer cannot tell apart."""
    ok, why = render.gl_available()
    if not ok:
        pytest.skip(f"no off-screen GL: {why}")
    import mediapy
    import numpy as np

    s = json.loads((demo_dir / "summary.json").read_text())
    d = s["videos"]["passenger"]["panel_difference"]
    assert d["threshold"] == render.DIFFERENCE_THRESHOLD == 10.0
    assert d["panels"] == ["passive seat", "active seat"]
    assert d["mean"] > 0.01, d
    v = mediapy.read_video(str(demo_dir / "passenger_passive_vs_active.mp4"))
    h = 120
    rows = slice(h // 4, h - h // 5)
    shares = []
    for frame in v:
        passive, active, overlay = render.split_panels(frame, 3, height=h)
        shares.append(render.panel_difference(passive[rows], active[rows]))
        # the overlay's solid body is the active panel's; the ghost adds to it
        assert render.panel_difference(overlay[rows], active[rows]) >= 0.0
    assert float(np.mean(shares)) > 0.01, shares
    # the measure itself: a panel against itself is 0; blacking out a quarter changes the
    # pixels of that quarter brighter than the threshold, and only those
    p = render.split_panels(v[len(v) // 2], 3, height=h)[0]
    assert render.panel_difference(p, p) == 0.0
    q = p.copy()
    q[: h // 2, :80] = 0
    luma = p.astype(float) @ np.array([0.299, 0.587, 0.114])
    assert render.panel_difference(p, q) == np.count_nonzero(luma[: h // 2, :80] > 10) / luma.size


def test_demo_completes_without_gl_and_says_why(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(render, "gl_available", lambda: (False, "no off-screen OpenGL (test)"))
    assert main(["demo", "--out", str(tmp_path), "--duration", "2.5"]) == 0
    s = json.loads((tmp_path / "summary.json").read_text())
    assert s["videos"] == {} and "no off-screen OpenGL (test)" in s["video_note"]
    assert "videos skipped" in capsys.readouterr().out
    assert not list(tmp_path.glob("*.mp4"))
    assert (tmp_path / "arc_growth.png").exists() and (tmp_path / "report.md").exists()


def test_demo_bad_road_exits_2_naming_the_value_and_the_classes(tmp_path, capsys):
    assert main(["demo", "--out", str(tmp_path), "--road", "bump"]) == 2
    err = capsys.readouterr().err
    assert "road must be one of A, B, C, D, E, F, G, H, got 'bump'" in err
    assert not (tmp_path / "summary.json").exists()


#: summary.json's keys as `demo` wrote them before the typed result (main, --no-video run).
FILE_KEYS = [
    "config", "passive", "active", "arc_passive", "arc_active", "arc_reduction_pct",
    "observer", "design", "comfort_change_pct", "tradeoff", "peak_force_n", "rms_force_n",
    "peak_power_w", "cg_heave_acc_rms", "units", "videos", "parameters", "versions",
    "timings_s", "parameter_files",
]  # fmt: skip


def test_demo_result_reads_and_writes_its_file_byte_for_byte(demo_dir):
    """The typed DemoResult read from summary.json writes the same text back (every key in
    its place, every number to the last digit), equals itself after to_json/from_json, and
    carries the headline numbers typed with their units."""
    from ridecomfort_mj.errors import ParameterError
    from ridecomfort_mj.studies.demo import DemoResult

    text = (demo_dir / "summary.json").read_text()
    r = DemoResult.from_json(text)
    assert r.to_json() + "\n" == text
    assert DemoResult.from_json(r.to_json()) == r
    assert [k for k in json.loads(text) if k != "video_note"] == FILE_KEYS
    assert r.arc_reduction_pct == pytest.approx(100 * (1 - r.arc_active / r.arc_passive))
    assert (r.passive.arc, r.active.arc) == (r.arc_passive, r.arc_active)
    u = r.field_units()
    assert (u["arc_passive"], u["arc_reduction_pct"], u["peak_force_n"]) == ("s", "%", "N")
    assert r.passive.field_units()["bs6841_vdv"] == "m/s^1.75"
    with pytest.raises(ParameterError, match="no runs"):
        r.plot(demo_dir)
    assert r.summary().splitlines()[0].startswith("Trade-off")


def test_demo_study_without_videos_writes_through_the_one_writer(tmp_path):
    """studies.demo.study + output.write (as the command does): the files of the demo, no
    video, and the JSON equal to the result."""
    from ridecomfort_mj import output
    from ridecomfort_mj.studies import demo

    r = demo.study(demo.DemoConfig(duration=2.2))
    written = output.write(r, tmp_path / "d", command=["test"], plots=False, echo=None)
    for name in ("summary.json", "arc_growth.png", "report.md", "report.html", "runs"):
        assert name in written, name
    assert not list((tmp_path / "d").glob("*.mp4")) and r.videos == {}
    back = demo.DemoResult.from_json((tmp_path / "d" / "summary.json").read_text())
    assert back == r
    assert {p.name for p in (tmp_path / "d" / "runs").iterdir()} == {"passive", "active"}
