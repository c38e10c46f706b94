"""Fault injection (issue 15): one test per failure the red team found, named after what it protects.

Each reproduces the fault (a bad option, a killed or concurrent run, a hostile file, a
dead parent, a plaintext scheduler) and checks the exit code, the one-line message and
what is (not) left on disk.
"""

from __future__ import annotations

import json
import math
import os
import shutil
import signal
import subprocess
import sys
import textwrap
import threading
import time
import warnings
from pathlib import Path

import numpy as np
import pytest
from cli_helpers import one_line_error

from ridecomfort_mj import plausibility
from ridecomfort_mj.cli import main
from ridecomfort_mj.errors import DivergenceError, ParameterError, StudyInputError
from ridecomfort_mj.io import resultdir, runfile
from ridecomfort_mj.studies import runner

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent


def cli_subprocess(*argv, env=None, timeout=300):
    return subprocess.run(
        [sys.executable, "-m", "ridecomfort_mj.cli", *argv],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=timeout,
        env=dict(os.environ, **(env or {})),
    )


def write_road(path: Path, bump_height: float, length: float = 200.0):
    """A road CSV 'x, z_left, z_right' [m] with a 2 m long bump of `bump_height` at x = 20 m."""
    x = np.arange(-12.0, length, 0.05)
    z = np.where((x > 20.0) & (x < 22.0), bump_height, 0.0)
    path.write_text(
        "x,z_left,z_right\n" + "".join(f"{a:.3f},{b:.4f},{b:.4f}\n" for a, b in zip(x, z))
    )
    return path


def write_record(path: Path, scale: float = 1.0, t_scale: float = 1.0, fs=200.0, T=12.0):
    t = np.arange(int(T * fs)) / fs
    az = 9.81 + 0.8 * np.sin(2 * np.pi * 5.0 * t)
    ax = 0.2 * np.sin(2 * np.pi * 1.25 * t)
    path.write_text(
        "t,ax,az\n"
        + "".join(
            f"{a * t_scale:.7f},{b * scale:.7f},{c * scale:.7f}\n" for a, b, c in zip(t, ax, az)
        )
    )
    return path


# ---------------------------------------------------------------------------------------
# 1. wrong numbers, exit 0
# ---------------------------------------------------------------------------------------


def test_diverged_run_exits_1_with_one_line_and_writes_nothing(tmp_path, monkeypatch, capsys):
    """Whatever raises DivergenceError inside simulate: exit 1, one line, no --out."""
    from ridecomfort_mj import vehicle

    def diverge(*a, **k):
        raise DivergenceError("car run diverged at t = 1.3370 s: MuJoCo warnings mjWARN_BADQACC x1")

    monkeypatch.setattr(vehicle, "run", diverge)
    out = tmp_path / "out"
    assert main(["simulate", "--mode", "car", "--duration", "1", "--out", str(out)]) == 1
    line = one_line_error(capsys.readouterr().err, "failed")
    assert "diverged at t = 1.3370 s" in line
    assert not out.exists()
    assert not list(tmp_path.glob(".out.staging-*"))


def test_unstable_one_way_run_on_road_h_exits_1(tmp_path):
    """Issue 15 item 1: `simulate --road H --speed 30 --duration 3 --mode one-way` exit 1,
    one line, nothing written (today MuJoCo resets the state and the run ends with exit 0,
    flagged only by the plausibility warnings)."""
    out = tmp_path / "h"
    res = cli_subprocess(
        "simulate",
        "--road",
        "H",
        "--speed",
        "30",
        "--duration",
        "3",
        "--mode",
        "one-way",
        "--no-plots",
        "--out",
        str(out),
    )
    assert res.returncode == 1, res.stderr
    assert "diverged" in one_line_error(res.stderr, "failed")
    assert not out.exists()


def test_runaway_response_is_named_in_summary_and_strict_fails(tmp_path, capsys):
    """A 1 m bump (or heights typed in mm) finishes but is flagged; --strict makes it exit 1."""
    road = write_road(tmp_path / "bump1m.csv", 1.0)
    out = tmp_path / "out"
    argv = [
        "simulate",
        "--mode",
        "car",
        "--road",
        str(road),
        "--speed",
        "10",
        "--duration",
        "3",
        "--no-plots",
        "--out",
        str(out),
    ]
    assert main(argv) == 0
    err = capsys.readouterr().err
    summary = json.loads((out / "summary.json").read_text())
    names = {w["name"] for w in summary["plausibility_warnings"]}
    assert "suspension_travel" in names and "suspension_travel" in err
    for w in summary["plausibility_warnings"]:
        assert w["value"] > w["limit"]
    before = resultdir.verify(out)["files"]
    assert main([*argv, "--strict"]) == 1
    assert "implausible (--strict)" in one_line_error(capsys.readouterr().err, "failed")
    assert resultdir.verify(out)["files"] == before  # the old result is left whole


def test_a_smooth_ride_raises_no_plausibility_warning(tmp_path, capsys):
    """The limits do not fire on an ordinary run (class A at 25 m/s, the default)."""
    out = tmp_path / "out"
    assert (
        main(["simulate", "--mode", "car", "--duration", "2", "--no-plots", "--out", str(out)]) == 0
    )
    assert "warning" not in capsys.readouterr().err
    assert json.loads((out / "summary.json").read_text())["plausibility_warnings"] == []


def test_disc_limits_are_the_cited_ranges_about_equilibrium():
    """20 deg (BMC Musculoskelet. Disord. 2006 7:45 Table 5), 0.16 x 40 mm, 9 mm; about q[0]."""
    assert plausibility.DISC_ROTATION_LIMIT == pytest.approx(math.radians(20.0))
    assert plausibility.DISC_SHEAR_LIMIT == pytest.approx(6.4e-3)
    assert plausibility.DISC_AXIAL_LIMIT == pytest.approx(9e-3)
    n = 50
    static = {"L5S1_shear": np.full(n, 0.010)}  # the spec's ~10 mm static shear: not flagged
    assert plausibility.check_passenger(static) == []
    moving = {
        "L5S1_rotary": np.linspace(0.0, math.radians(25.0), n),
        "L3L4_axial": np.linspace(0.002, 0.0021, n),
    }
    got = plausibility.check_passenger(moving)
    assert [(w.name, w.where) for w in got] == [("disc_rotary", "L5S1")]
    assert got[0].value == pytest.approx(math.radians(25.0))


def test_metrics_warns_on_records_no_vehicle_accelerometer_produces(tmp_path, capsys):
    """Accelerations x1e6 (a_v = 1.6e5 m/s^2) are named; --strict exits 2 (the record is bad
    input) and writes nothing."""
    csv = write_record(tmp_path / "big.csv", scale=1e6)
    out = tmp_path / "m"
    assert main(["metrics", str(csv), "--out", str(out), "--no-plots"]) == 0
    err = capsys.readouterr().err
    assert "record_rms" in err and "no accelerometer on a vehicle" in err
    m = json.loads((out / "metrics.json").read_text())
    assert {w["where"] for w in m["plausibility_warnings"]} == {"ax", "az"}
    assert main(["metrics", str(csv), "--out", str(tmp_path / "m2"), "--strict"]) == 2
    one_line_error(capsys.readouterr().err, "error")
    assert not (tmp_path / "m2").exists()
    ok = write_record(tmp_path / "ok.csv")
    assert main(["metrics", str(ok), "--out", str(tmp_path / "m3"), "--no-plots"]) == 0
    assert "warning" not in capsys.readouterr().err


# ---------------------------------------------------------------------------------------
# 2. mixed result folders
# ---------------------------------------------------------------------------------------


def test_interrupted_rerun_leaves_the_old_result_whole(tmp_path, monkeypatch, capsys):
    """Killed after signals.npz was written: the old summary and signals stay together."""
    from ridecomfort_mj.studies import simulate

    out = tmp_path / "out"
    argv = ["simulate", "--mode", "car", "--duration", "1", "--no-plots", "--out", str(out)]
    assert main(argv) == 0
    old = resultdir.verify(out)
    real = simulate._atomic_write

    def write_then_interrupt(path, data):
        real(path, data)
        if Path(path).name == "signals.npz":
            raise KeyboardInterrupt

    monkeypatch.setattr(simulate, "_atomic_write", write_then_interrupt)
    assert main([*argv[:4], "2", *argv[5:]]) == 130
    assert "interrupted" in one_line_error(capsys.readouterr().err, "interrupted")
    assert resultdir.verify(out)["files"] == old["files"]
    assert not list(tmp_path.glob(".out.staging-*"))


def test_sigkilled_writer_leaves_old_result_and_next_run_removes_its_litter(tmp_path):
    out = tmp_path / "out"
    with resultdir.result_folder(out, command=["first"]) as st:
        (st / "summary.json").write_text('{"run": 1}')
    code = textwrap.dedent(f"""
        import os, signal
        from ridecomfort_mj.io import resultdir
        with resultdir.result_folder({str(out)!r}, command=["second"]) as st:
            (st / "summary.json").write_text('{{"run": 2}}')
            os.kill(os.getpid(), signal.SIGKILL)
    """)
    res = subprocess.run([sys.executable, "-c", code], timeout=120)
    assert res.returncode == -signal.SIGKILL
    assert json.loads((out / "summary.json").read_text()) == {"run": 1}
    assert resultdir.verify(out)["command"] == ["first"]
    assert len(list(tmp_path.glob(".out.staging-*"))) == 1  # litter of the killed run
    with resultdir.result_folder(out, command=["third"]) as st:
        (st / "summary.json").write_text('{"run": 3}')
    assert not list(tmp_path.glob(".out.staging-*"))
    assert resultdir.verify(out)["command"] == ["third"]


def test_concurrent_run_into_the_same_out_fails_at_once(tmp_path, capsys, monkeypatch):
    out = tmp_path / "out"
    from ridecomfort_mj import vehicle

    def no_simulation(*a, **k):  # "at once": the lock is taken before any simulation
        raise AssertionError("simulated although the result folder was locked")

    monkeypatch.setattr(vehicle, "run", no_simulation)
    code = textwrap.dedent(f"""
        import sys, time
        from ridecomfort_mj.io import resultdir
        with resultdir.result_folder({str(out)!r}, command=["holder"]) as st:
            print("locked", flush=True)
            time.sleep(60)
    """)
    holder = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout.readline().strip() == "locked"
        assert main(["simulate", "--mode", "car", "--duration", "1", "--out", str(out)]) == 2
        assert "another ridecomfort run is writing it" in one_line_error(capsys.readouterr().err)
    finally:
        holder.kill()
        holder.wait()
    assert not out.exists()  # the holder was killed before its swap


def test_rerun_with_other_options_leaves_no_old_files(tmp_path):
    """Old plots (seat_track_fl_acc.png) never sit beside a new summary."""
    out = tmp_path / "out"
    with resultdir.result_folder(out, command=["a"]) as st:
        (st / "summary.json").write_text("{}")
        (st / "seat_track_fl_acc.png").write_bytes(b"old")
    with resultdir.result_folder(out, command=["b"]) as st:
        (st / "summary.json").write_text('{"new": true}')
    assert sorted(p.name for p in out.iterdir()) == ["manifest.json", "summary.json"]


def test_manifest_lists_every_file_with_hash_and_command(tmp_path, capsys):
    out = tmp_path / "out"
    assert (
        main(["simulate", "--mode", "car", "--duration", "1", "--no-plots", "--out", str(out)]) == 0
    )
    info = resultdir.verify(out)
    # the summary, the signals and the saved run that `ridecomfort render` reads
    assert set(info["files"]) == {"summary.json", "signals.npz", "run.json", "run.npz"}
    assert info["command"][:2] == ["ridecomfort", "simulate"] and str(out) in info["command"]
    (out / "signals.npz").write_bytes(b"edited")
    with pytest.raises(ParameterError, match=r"changed \['signals.npz'\]"):
        resultdir.verify(out)


def test_swap_never_leaves_out_missing(tmp_path):
    """The new folder replaces the old in one rename (RENAME_EXCHANGE): out always exists."""
    out = tmp_path / "out"
    with resultdir.result_folder(out, command=["0"]) as st:
        (st / "f").write_text("0")
    seen_missing = []
    stop = threading.Event()

    def watch():
        while not stop.is_set():
            if not (out / "manifest.json").exists():
                seen_missing.append(True)

    th = threading.Thread(target=watch)
    th.start()
    try:
        for i in range(1, 20):
            with resultdir.result_folder(out, command=[str(i)]) as st:
                (st / "f").write_text(str(i))
    finally:
        stop.set()
        th.join()
    assert (out / "f").read_text() == "19"
    assert seen_missing == []


def test_non_empty_foreign_out_is_refused_unless_force(tmp_path, capsys):
    out = tmp_path / "mine"
    out.mkdir()
    (out / "thesis.tex").write_text("precious")
    argv = ["simulate", "--mode", "car", "--duration", "1", "--no-plots", "--out", str(out)]
    assert main(argv) == 2
    assert "not a ridecomfort_mj result" in one_line_error(capsys.readouterr().err)
    assert (out / "thesis.tex").read_text() == "precious"
    assert main([*argv, "--force"]) == 0
    assert not (out / "thesis.tex").exists()
    for danger in (Path.home(), Path("/"), Path.cwd()):
        with pytest.raises(ParameterError, match="refusing to replace"):
            resultdir.check_out_dir(danger, force=True)


def test_a_demo_folder_from_before_manifests_is_replaced_without_force(tmp_path):
    from ridecomfort_mj.cli.demo import LEGACY_OUTPUT

    old = tmp_path / "demo"
    old.mkdir()
    for name in LEGACY_OUTPUT:
        (old / name).write_text("old")
    assert resultdir.check_out_dir(old, legacy=LEGACY_OUTPUT) == old.resolve()
    (old / "report.md").unlink()
    with pytest.raises(ParameterError, match="not a ridecomfort_mj result"):
        resultdir.check_out_dir(old, legacy=LEGACY_OUTPUT)


# ---------------------------------------------------------------------------------------
# 3. tracebacks after the compute
# ---------------------------------------------------------------------------------------


@pytest.mark.parametrize("target", ["file", "/dev/null", "/proc/ridecomfort-out"])
def test_bad_out_fails_before_any_simulation(tmp_path, monkeypatch, capsys, target):
    from ridecomfort_mj import vehicle

    def must_not_run(*a, **k):
        raise AssertionError("simulated before checking --out")

    monkeypatch.setattr(vehicle, "run", must_not_run)
    if target == "file":
        target = tmp_path / "existing.txt"
        target.write_text("x")
    assert main(["simulate", "--mode", "car", "--out", str(target)]) == 2
    line = one_line_error(capsys.readouterr().err)
    assert f"--out {target}" in line


@pytest.mark.parametrize(
    "argv",
    [["study", "control"], ["study", "actuator"], ["study", "weights", "--runs", "1", "--serial"]],
)
def test_study_out_is_checked_before_any_run(monkeypatch, capsys, argv):
    from ridecomfort_mj.studies import control, weights

    def must_not_run(*a, **k):
        raise AssertionError("computed before checking --out")

    monkeypatch.setattr(control, "ride", must_not_run)
    monkeypatch.setattr(weights, "run", must_not_run)
    assert main([*argv, "--out", "/dev/null"]) == 2
    assert "--out /dev/null: exists and is not a folder" in one_line_error(capsys.readouterr().err)


def test_metrics_given_a_folder_or_gzip_says_so(tmp_path, capsys):
    assert main(["metrics", str(tmp_path), "--out", str(tmp_path / "o")]) == 2
    assert "is a folder" in one_line_error(capsys.readouterr().err)
    import gzip

    gz = tmp_path / "r.csv.gz"
    gz.write_bytes(gzip.compress(b"t,az\n0,1\n"))
    assert main(["metrics", str(gz), "--out", str(tmp_path / "o")]) == 2
    assert "gzip-compressed" in one_line_error(capsys.readouterr().err)


def test_metrics_with_time_in_ms_asks_about_seconds(tmp_path, capsys):
    csv = write_record(tmp_path / "ms.csv", t_scale=1000.0)
    assert main(["metrics", str(csv), "--out", str(tmp_path / "o")]) == 2
    assert "is t in seconds?" in one_line_error(capsys.readouterr().err)
    assert not (tmp_path / "o").exists()


def test_bogus_mujoco_gl_does_not_break_import_and_render_exits_3(tmp_path):
    run_dir = tmp_path / "run"
    runfile.save_run(run_dir, kind="car", t=np.arange(3) * 0.1, qpos=np.zeros((3, 2)))
    env = {"MUJOCO_GL": "bogus"}
    res = cli_subprocess("--version", env=env)
    assert res.returncode == 0 and "Traceback" not in res.stderr
    res = cli_subprocess("render", "--help", env=env)
    assert res.returncode == 0
    res = cli_subprocess("render", str(run_dir), env=env)
    assert res.returncode == 3, res.stderr
    assert "MUJOCO_GL='bogus'" in one_line_error(res.stderr)


def test_mujoco_warning_text_is_one_warning_line_not_raw_output(tmp_path, capsys):
    """MuJoCo's C warning ("Nan, Inf or huge value in QACC ...") is held back by the CLI
    and printed once as a warning line when the command still succeeds."""
    import importlib

    import mujoco

    cli_main = importlib.import_module("ridecomfort_mj.cli.main")

    def run(args):  # a MuJoCo step on a NaN state: MuJoCo warns (mjWARN_BADQPOS) and resets
        m = mujoco.MjModel.from_xml_string(
            '<mujoco><worldbody><body><freejoint/><geom size="0.1"/></body></worldbody></mujoco>'
        )
        d = mujoco.MjData(m)
        d.qpos[0] = np.nan
        mujoco.mj_step(m, d)
        return 0

    parser_build = cli_main.build_parser

    def build(*a, **k):
        p = parser_build(*a, **k)
        sub = next(a for a in p._actions if a.dest == "command")
        sub.choices["simulate"].set_defaults(func=run)
        return p

    import unittest.mock

    with unittest.mock.patch.object(cli_main, "build_parser", build):
        assert main(["simulate", "--out", str(tmp_path / "o")]) == 0
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [
        "ridecomfort: warning: MuJoCo: Nan, Inf or huge value in QPOS at DOF 0. "
        "The simulation is unstable. Time = 0.0000."
    ]


def test_diverged_control_study_exits_1_with_one_line(tmp_path):
    """`study control --speed 5000`: DivergenceError -> exit 1, one line, no traceback
    (the progress bar, not a terminal here, is switched off)."""
    res = cli_subprocess(
        "study",
        "control",
        "--speed",
        "5000",
        "--duration",
        "1",
        "--out",
        str(tmp_path / "c"),
        env={"TQDM_DISABLE": "1"},
    )
    assert res.returncode == 1, res.stderr
    assert "diverged" in one_line_error(res.stderr, "failed")
    assert not (tmp_path / "c" / "control.json").exists()


def test_keyboard_interrupt_exits_130_with_one_line(tmp_path, monkeypatch, capsys):
    from ridecomfort_mj import vehicle

    def interrupt(*a, **k):
        raise KeyboardInterrupt

    monkeypatch.setattr(vehicle, "run", interrupt)
    assert main(["simulate", "--mode", "car", "--out", str(tmp_path / "o")]) == 130
    one_line_error(capsys.readouterr().err, "interrupted")
    assert not (tmp_path / "o").exists()


def test_internal_error_is_one_line_and_debug_shows_the_traceback(tmp_path, monkeypatch, capsys):
    from ridecomfort_mj import vehicle

    def bug(*a, **k):
        raise TypeError("unsupported operand")

    monkeypatch.setattr(vehicle, "run", bug)
    argv = ["simulate", "--mode", "car", "--out", str(tmp_path / "o")]
    assert main(argv) == 1
    assert "TypeError: unsupported operand" in one_line_error(capsys.readouterr().err, "failed")
    assert main([*argv, "--debug"]) == 1
    err = capsys.readouterr().err
    assert "Traceback" in err and err.strip().splitlines()[-1].startswith(
        "ridecomfort simulate: failed:"
    )


# ---------------------------------------------------------------------------------------
# 4. no bounds
# ---------------------------------------------------------------------------------------


def test_simulate_refuses_runs_that_would_not_fit_in_memory(tmp_path, capsys):
    from ridecomfort_mj.studies import simulate

    assert (
        main(["simulate", "--duration", "1e6", "--mode", "car", "--out", str(tmp_path / "o")]) == 2
    )
    line = one_line_error(capsys.readouterr().err)
    assert "would need about" in line and "GB" in line
    # the estimate grows with duration at the measured rate, and with the road
    a = argparse_ns(mode="car", duration=10.0, road="A")
    b = argparse_ns(mode="car", duration=20.0, road="A")
    per_s = simulate.memory_estimate(b, 0.0) - simulate.memory_estimate(a, 0.0)
    assert per_s == pytest.approx(10.0 * simulate.BYTES_PER_SECOND["car"])
    assert simulate.memory_estimate(a, 1e6) - simulate.memory_estimate(a, 0.0) == pytest.approx(
        1e6 * simulate.ROAD_BYTES_PER_METRE["iso"]
    )


def argparse_ns(**kw):
    import argparse

    return argparse.Namespace(**kw)


@pytest.mark.parametrize(
    "argv, option",
    [
        (["metrics", "REC", "--f-max", "nan"], "--f-max"),
        (["metrics", "REC", "--f-max", "-1"], "--f-max"),
        (["metrics", "REC", "--f-max", "0"], "--f-max"),
        (["simulate", "--speed", "1e6"], "--speed"),
        (["simulate", "--speed", "inf"], "--speed"),
        (["simulate", "--duration", "0.0005"], "--duration"),
        (["simulate", "--seed", "-1"], "--seed"),
        (["simulate", "--steer-step-deg", "90"], "--steer-step-deg"),
    ],
)
def test_numeric_options_are_finite_in_range_and_named(tmp_path, capsys, argv, option):
    rec = write_record(tmp_path / "r.csv")
    argv = [str(rec) if a == "REC" else a for a in argv]
    assert main([*argv, "--out", str(tmp_path / "o")]) == 2
    line = one_line_error(capsys.readouterr().err)
    assert option in line and ("must be" in line)
    assert not (tmp_path / "o").exists()


# ---------------------------------------------------------------------------------------
# 5. orphans and litter
# ---------------------------------------------------------------------------------------


def _descendants(pid: int) -> list[int]:
    children: dict[int, list[int]] = {}
    for e in os.listdir("/proc"):
        if e.isdigit():
            try:
                ppid = int(Path(f"/proc/{e}/stat").read_text().rsplit(")", 1)[1].split()[1])
            except (OSError, IndexError, ValueError):
                continue
            children.setdefault(ppid, []).append(int(e))
    out, todo = [], [pid]
    while todo:
        for c in children.get(todo.pop(), []):
            out.append(c)
            todo.append(c)
    return out


def _alive(pid: int) -> bool:
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="/proc and prctl")
def test_sigkill_of_the_study_leaves_no_worker(tmp_path):
    mod = tmp_path / "slow_study.py"
    mod.write_text(
        textwrap.dedent("""
        import os, time
        def run_one(params, index, seed):
            open(os.path.join(params["dir"], f"worker-{os.getpid()}"), "w").close()
            time.sleep(300)
            return {"x": 1.0}
    """)
    )
    code = textwrap.dedent(f"""
        import sys
        sys.path.insert(0, {str(tmp_path)!r})
        from ridecomfort_mj.studies.runner import run_study
        import slow_study
        if __name__ == "__main__":
            run_study("slow", slow_study.run_one, {{"dir": {str(tmp_path)!r}}}, 2,
                      out={str(tmp_path / "out")!r}, backend="processes", workers=2)
    """)
    parent = subprocess.Popen([sys.executable, "-c", code])
    kids = []
    try:
        t0 = time.time()
        while len(list(tmp_path.glob("worker-*"))) < 2:
            assert time.time() - t0 < 120, "workers did not start"
            assert parent.poll() is None, "the study ended early"
            time.sleep(0.2)
        kids = _descendants(parent.pid)
        workers = [int(p.name.split("-")[1]) for p in tmp_path.glob("worker-*")]
        assert set(workers) <= set(kids)
        parent.send_signal(signal.SIGKILL)
        parent.wait()
        deadline = time.time() + 15.0
        while any(_alive(k) for k in kids) and time.time() < deadline:
            time.sleep(0.2)
        survivors = [k for k in kids if _alive(k)]
        assert survivors == [], f"alive after the parent's SIGKILL: {survivors}"
    finally:
        for k in kids:
            if _alive(k):
                os.kill(k, signal.SIGKILL)
        if parent.poll() is None:
            parent.kill()


def test_stale_temp_files_are_removed_on_the_next_run(tmp_path):
    out = tmp_path / "out"
    with resultdir.result_folder(out, command=["a"]) as st:
        (st / "summary.json").write_text("{}")
    (tmp_path / ".out.staging-dead1").mkdir()
    (tmp_path / ".out.staging-dead1" / "signals.npz").write_bytes(b"partial")
    (out / ".summary.json.abcd.tmp").write_bytes(b"partial")  # an old atomic_path temp file
    with resultdir.result_folder(out, command=["b"]) as st:
        (st / "summary.json").write_text("{}")
    assert not (tmp_path / ".out.staging-dead1").exists()
    assert not list(out.rglob("*.tmp"))


def test_study_folder_is_locked_and_its_temp_files_removed(tmp_path):
    sys.path.insert(0, str(HERE))
    import test_runner as tr

    out = tmp_path / "study"
    (out / runner.RUNS_DIR).mkdir(parents=True)
    litter = out / runner.RUNS_DIR / ".0123abcd.json.k9x.tmp"
    litter.write_bytes(b"partial")
    with resultdir.locked(out.resolve()):
        with pytest.raises(resultdir.OutputBusyError, match="another ridecomfort run"):
            runner.run_study("toy", tr.toy_run, {"a": 1}, 2, out=out, backend="serial")
    assert litter.exists()
    res = runner.run_study("toy", tr.toy_run, {"a": 1}, 2, out=out, backend="serial")
    assert len(res.succeeded) == 2 and not litter.exists()


# ---------------------------------------------------------------------------------------
# 6. distributed trust
# ---------------------------------------------------------------------------------------


def test_plaintext_scheduler_off_loopback_warns_loudly_and_tls_needs_tls_address(tmp_path):
    with pytest.warns(runner.InsecureSchedulerWarning, match="INSECURE"):
        runner.check_scheduler_security("tcp://10.1.2.3:8786", None)
    with pytest.warns(runner.InsecureSchedulerWarning):
        runner.check_scheduler_security("tcp://scheduler.example.org:8786", None)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        runner.check_scheduler_security("tcp://127.0.0.1:8786", None)
        runner.check_scheduler_security("tcp://[::1]:8786", None)
        runner.check_scheduler_security("tcp://localhost:8786", None)
    with pytest.raises(StudyInputError, match="together; missing --tls-key"):
        runner.tls_config(tls_ca=__file__, tls_cert=__file__)
    with pytest.raises(StudyInputError, match="no such file"):
        runner.tls_config(config_file=tmp_path / "none.yaml")


@pytest.fixture
def own_dask_config():
    """configure_tls changes the process's Dask config: restore it after the test."""
    import copy

    import dask.config
    import distributed  # noqa: F401  (its defaults join the config at import: snapshot them too)

    saved = copy.deepcopy(dask.config.config)
    yield
    dask.config.config.clear()
    dask.config.config.update(saved)


def _make_certificates(d: Path) -> tuple[Path, Path, Path]:
    """A test CA and one certificate for 127.0.0.1 signed by it (openssl)."""

    def ossl(*a):
        subprocess.run(["openssl", *a], check=True, capture_output=True, timeout=60)

    ossl(
        "req",
        "-x509",
        "-newkey",
        "rsa:2048",
        "-nodes",
        "-keyout",
        str(d / "ca.key"),
        "-out",
        str(d / "ca.pem"),
        "-days",
        "1",
        "-subj",
        "/CN=ridecomfort test CA",
    )
    (d / "ext.cnf").write_text(
        "subjectAltName=IP:127.0.0.1,DNS:localhost\n"
        "basicConstraints=CA:FALSE\n"
        "extendedKeyUsage=serverAuth,clientAuth\n"
    )
    ossl(
        "req",
        "-newkey",
        "rsa:2048",
        "-nodes",
        "-keyout",
        str(d / "node.key"),
        "-out",
        str(d / "node.csr"),
        "-subj",
        "/CN=127.0.0.1",
    )
    ossl(
        "x509",
        "-req",
        "-in",
        str(d / "node.csr"),
        "-CA",
        str(d / "ca.pem"),
        "-CAkey",
        str(d / "ca.key"),
        "-CAcreateserial",
        "-out",
        str(d / "node.pem"),
        "-days",
        "1",
        "-extfile",
        str(d / "ext.cnf"),
    )
    return d / "ca.pem", d / "node.pem", d / "node.key"


@pytest.mark.skipif(shutil.which("openssl") is None, reason="needs the openssl command")
def test_local_dask_cluster_runs_over_tls_on_loopback(tmp_path, monkeypatch, own_dask_config):
    import distributed

    sys.path.insert(0, str(HERE))
    import test_runner as tr

    ca, cert, key = _make_certificates(tmp_path)
    made = []
    real = distributed.LocalCluster

    def spy(*a, **k):
        cluster = real(*a, **k)
        made.append((k, cluster.scheduler_address))
        return cluster

    monkeypatch.setattr(distributed, "LocalCluster", spy)
    assert runner.configure_tls(tls_ca=ca, tls_cert=cert, tls_key=key)
    res = runner.run_study(
        "toy", tr.toy_run, {"a": 1}, 3, out=tmp_path / "tls", backend="dask", workers=1
    )
    kwargs, address = made[0]
    assert kwargs["host"] == "127.0.0.1" and address.startswith("tls://127.0.0.1:")
    assert kwargs["security"].require_encryption
    ref = runner.run_study(
        "toy", tr.toy_run, {"a": 1}, 3, out=tmp_path / "serial", backend="serial"
    )
    assert [r.value for r in res.runs] == [r.value for r in ref.runs] and not res.failed


def test_study_cli_takes_tls_options_and_refuses_them_with_tcp(tmp_path, capsys, own_dask_config):
    ca, cert, key = _make_certificates(tmp_path)  # PEM files: they are loaded before the check
    code = main(
        [
            "study",
            "weights",
            "--runs",
            "1",
            "--out",
            str(tmp_path / "o"),
            "--scheduler",
            "tcp://127.0.0.1:1",
            "--tls-ca",
            str(ca),
            "--tls-cert",
            str(cert),
            "--tls-key",
            str(key),
        ]
    )
    assert code == 2
    assert "use tls://HOST:PORT" in one_line_error(capsys.readouterr().err)


# ---------------------------------------------------------------------------------------
# 7. integrity gaps
# ---------------------------------------------------------------------------------------


def test_edited_run_meta_is_detected(tmp_path):
    d = tmp_path / "run"
    runfile.save_run(
        d,
        kind="car",
        t=np.arange(3) * 0.1,
        qpos=np.zeros((3, 2)),
        meta={"vehicle_parameters": {"m_s": 1373.0}},
    )
    info = json.loads((d / "run.json").read_text())
    info["meta"]["vehicle_parameters"]["m_s"] = "heavy"
    (d / "run.json").write_text(json.dumps(info))
    with pytest.raises(runfile.RunFormatError, match="modified after it was written"):
        runfile.load_run(d)


def test_road_path_in_meta_is_kept_inside_the_run_folder(tmp_path):
    road = write_road(tmp_path / "measured.csv", 0.01, length=50.0)
    d = tmp_path / "run"
    runfile.save_run(
        d,
        kind="car",
        t=np.arange(3) * 0.1,
        qpos=np.zeros((3, 2)),
        meta={"road": {"spec": str(road), "length": 40.0}},
    )
    road.write_text("x,z_left,z_right\n0,5,5\n1,5,5\n")  # the original changes: not followed
    run = runfile.load_run(d)
    assert Path(run.meta["road"]["spec"]) == (d / runfile.ROAD_FILE_NAME).resolve()
    for hostile in ("/etc/passwd", "../measured.csv"):
        with pytest.raises(
            runfile.RunFormatError, match=r"absolute paths are refused|leaves the run folder"
        ):
            runfile.resolve_inside(d, hostile, "road file")


# ---------------------------------------------------------------------------------------
# 8. unclear messages
# ---------------------------------------------------------------------------------------


def test_render_names_what_a_simulate_scene_output_holds(tmp_path, capsys):
    d = tmp_path / "sim"
    d.mkdir()
    (d / "summary.json").write_text("{}")
    np.savez(d / "signals.npz", t=np.arange(3.0), qpos=np.zeros((3, 4)))
    assert main(["render", str(d)]) == 2
    line = one_line_error(capsys.readouterr().err)
    assert "holds qpos but not the parameters" in line


# ---------------------------------------------------------------------------------------
# one progress protocol: progress(done, total, what); tqdm only in cli/
# ---------------------------------------------------------------------------------------


def test_only_the_output_layer_builds_a_bar():
    """The computations never draw a bar: tqdm is imported by ``output.py`` (the one bar,
    which the commands and Python users pass as ``progress``) and nowhere else."""
    import ast

    pkg = ROOT / "ridecomfort_mj"
    offenders = []
    for path in pkg.rglob("*.py"):
        if path.relative_to(pkg).as_posix() == "output.py":
            continue
        for node in ast.walk(ast.parse(path.read_text())):
            names = (
                [a.name for a in node.names]
                if isinstance(node, ast.Import)
                else [node.module or ""]
                if isinstance(node, ast.ImportFrom)
                else []
            )
            offenders += [
                f"{path.relative_to(ROOT)}: {n}" for n in names if n.split(".")[0] == "tqdm"
            ]
    assert offenders == []


def test_study_progress_is_done_total_what(tmp_path):
    sys.path.insert(0, str(HERE))
    import test_runner as tr

    calls = []
    runner.run_study(
        "toy",
        tr.toy_run,
        {"a": 1},
        3,
        out=tmp_path,
        backend="serial",
        progress=lambda d, n, w: calls.append((d, n, w)),
    )
    assert calls == [(0, 3, "start"), (1, 3, "run 0 ok"), (2, 3, "run 1 ok"), (3, 3, "run 2 ok")]
    calls.clear()
    runner.run_study(
        "toy",
        tr.toy_run,
        {"a": 1},
        3,
        out=tmp_path,
        backend="serial",
        progress=lambda d, n, w: calls.append((d, n, w)),
    )
    assert calls == [(3, 3, "3 runs reused")]
    with pytest.raises(ParameterError, match="the library draws no bar"):
        runner.run_study(
            "toy", tr.toy_run, {"a": 1}, 3, out=tmp_path, backend="serial", progress=True
        )
