"""Fault injection, third pass (issue 22): one test per failure found, named after what it
protects.

Each reproduces the fault (a hostile file, a FIFO, a device, a peer that never answers, a
signal, a name with glob characters) and checks the exit code, the one-line message and
what is (not) left on disk. Timeouts are hang guards only, never a speed requirement.
"""

from __future__ import annotations

import contextlib
import json
import os
import signal
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest
from cli_helpers import one_line_error

import ridecomfort_mj
from ridecomfort_mj.cli.main import main
from ridecomfort_mj.io import resultdir

#: The tree whose package is imported (a subprocess runs the same code as the test).
ROOT = Path(ridecomfort_mj.__file__).resolve().parents[1]

#: Hang guard for the commands below [s]; generous, not a speed requirement.
HANG_GUARD = 120


#: Address-space cap of a command that could read without end (/dev/zero) [bytes]: a
#: fault that is not fixed then ends in a MemoryError, not in the machine's OOM killer.
MEMORY_CAP = 6 << 30


def _cap_memory():
    import resource

    resource.setrlimit(resource.RLIMIT_AS, (MEMORY_CAP, MEMORY_CAP))


def cli_subprocess(*argv, timeout=HANG_GUARD, capped=False, **kw):
    """Run the CLI of the tree under test in a subprocess (hang guard `timeout`; `capped`:
    its memory bounded by MEMORY_CAP)."""
    return subprocess.run(
        [sys.executable, "-m", "ridecomfort_mj.cli", *argv],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=timeout,
        env=dict(os.environ, PYTHONPATH=str(ROOT)),
        preexec_fn=_cap_memory if capped else None,
        **kw,
    )


def write_record(path: Path, fs=1000.0, T=4.0, t_scale=1.0, sep=",", header=None, amp=0.8):
    """A seat record: az = g + amp sin(2 pi 5 t) [m/s^2], ax small; t printed with %.7f."""
    t = np.arange(round(T * fs)) / fs
    az = 9.81 + amp * np.sin(2 * np.pi * 5.0 * t)
    ax = 0.2 * np.sin(2 * np.pi * 1.25 * t)
    head = header or sep.join(("t", "ax", "az"))
    path.write_text(
        head
        + "\n"
        + "".join(f"{a * t_scale:.7f}{sep}{b:.7f}{sep}{c:.7f}\n" for a, b, c in zip(t, ax, az))
    )
    return path


# ---------------------------------------------------------------------------------------
# 2. litter cleanup matches names literally
# ---------------------------------------------------------------------------------------


@pytest.mark.parametrize("other", ["r[1]", "r?", "r*"])
def test_litter_cleanup_of_a_glob_like_name_spares_a_live_run(tmp_path, other):
    r1 = tmp_path / "r1"
    with resultdir.result_folder(r1, command=["A"]) as stage_a:
        (stage_a / "early.json").write_text("{}")
        with resultdir.result_folder(tmp_path / other, command=["B"]) as stage_b:
            (stage_b / "b.json").write_text("{}")
        assert stage_a.is_dir() and (stage_a / "early.json").is_file()
        (stage_a / "late.json").write_text("{}")
    assert resultdir.verify(r1)["command"] == ["A"]
    assert sorted(p.name for p in r1.iterdir()) == ["early.json", "late.json", "manifest.json"]


# ---------------------------------------------------------------------------------------
# 4, 5 and weaker: one input opener (FIFO, devices, folders, size)
# ---------------------------------------------------------------------------------------


@pytest.fixture
def fifo(tmp_path):
    path = tmp_path / "rec.csv"
    os.mkfifo(path)
    return path


def test_metrics_on_a_fifo_is_refused_at_once(fifo, tmp_path):
    res = cli_subprocess("metrics", str(fifo), "--out", str(tmp_path / "o"))
    assert res.returncode == 2
    assert "named pipe (FIFO)" in one_line_error(res.stderr)
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize("device", ["/dev/zero", "/dev/urandom"])
def test_metrics_on_a_symlink_to_a_device_is_refused(tmp_path, device):
    link = tmp_path / "rec.csv"
    link.symlink_to(device)
    res = cli_subprocess("metrics", str(link), "--out", str(tmp_path / "o"), capped=True)
    assert res.returncode == 2, res.stderr
    line = one_line_error(res.stderr)
    assert "character device" in line and device in line
    assert not (tmp_path / "o").exists()


def test_simulate_vehicle_file_that_is_a_device_is_refused(tmp_path):
    argv = ["simulate", "--vehicle", "/dev/zero", "--duration", "1", "--out", str(tmp_path / "o")]
    res = cli_subprocess(*argv, capped=True)
    assert res.returncode == 2, res.stderr
    assert "/dev/zero: is a character device" in one_line_error(res.stderr)


@pytest.mark.parametrize("kind", ["folder", "fifo", "device", "missing"])
def test_evaluate_names_what_the_record_is(tmp_path, capsys, kind):
    path = {
        "folder": tmp_path,
        "fifo": tmp_path / "p.csv",
        "device": Path("/dev/null"),
        "missing": tmp_path / "none.csv",
    }[kind]
    if kind == "fifo":
        os.mkfifo(path)
    assert main(["evaluate", str(path), "--out", str(tmp_path / "o")]) == 2
    line = one_line_error(capsys.readouterr().err)
    want = {
        "folder": "is a folder",
        "fifo": "is a named pipe (FIFO)",
        "device": "is a character device",
        "missing": "no such file",
    }[kind]
    assert want in line
    assert (kind == "missing") == ("no such file" in line)


def test_a_record_larger_than_the_limit_is_refused_before_reading(tmp_path, monkeypatch, capsys):
    from ridecomfort_mj.io import inputs

    rec = write_record(tmp_path / "r.csv", T=2.0)
    monkeypatch.setattr(inputs, "MAX_RECORD_BYTES", 1000)
    assert main(["metrics", str(rec), "--out", str(tmp_path / "o")]) == 2
    assert "larger than the 1000 bytes allowed" in one_line_error(capsys.readouterr().err)


# ---------------------------------------------------------------------------------------
# 6, 12 and 9 (TLS): schedulers that never answer, tls:// without certificates, non-PEM
# ---------------------------------------------------------------------------------------


class LoopbackPeer:
    """A TCP listener on 127.0.0.1 that accepts and stays silent or answers like HTTP; it
    stops itself (context manager; daemon threads; sockets closed)."""

    def __init__(self, reply: bytes = b""):
        self.reply, self.conns = reply, []
        self.sock = socket.create_server(("127.0.0.1", 0))
        self.sock.settimeout(0.2)
        self.port = self.sock.getsockname()[1]
        self.stop = threading.Event()
        self.thread = threading.Thread(target=self._serve, daemon=True)

    def _serve(self):
        while not self.stop.is_set():
            try:
                conn, _ = self.sock.accept()
            except OSError:
                continue
            self.conns.append(conn)
            if self.reply:
                with contextlib.suppress(OSError):
                    conn.sendall(self.reply)

    def __enter__(self):
        self.thread.start()
        return self

    def __exit__(self, *exc):
        self.stop.set()
        self.thread.join(5)
        for c in self.conns:
            c.close()
        self.sock.close()


HTTP_REPLY = b"HTTP/1.0 200 OK\r\nContent-Type: text/html\r\n\r\n<html>hello</html>\r\n" * 4


@pytest.mark.parametrize("reply", [b"", HTTP_REPLY], ids=["silent", "http"])
def test_a_scheduler_that_is_not_dask_fails_within_its_timeout(tmp_path, reply):
    pytest.importorskip("distributed")
    with LoopbackPeer(reply) as peer:
        res = cli_subprocess(
            "study",
            "weights",
            "--scheduler",
            f"tcp://127.0.0.1:{peer.port}",
            "--out",
            str(tmp_path / "w"),
            "--no-progress",
        )
    assert res.returncode == 2, res.stderr
    line = one_line_error(res.stderr)
    assert f"127.0.0.1:{peer.port}" in line and "Dask scheduler" in line
    assert "allocate" not in line


def test_tls_scheduler_without_certificates_names_the_tls_options(tmp_path, capsys):
    pytest.importorskip("distributed")
    argv = ["study", "weights", "--scheduler", "tls://127.0.0.1:1", "--out", str(tmp_path / "w")]
    assert main([*argv, "--no-progress"]) == 2
    line = one_line_error(capsys.readouterr().err)
    assert "--tls-ca" in line and "--tls-cert" in line and "--tls-key" in line


def test_tls_files_that_are_not_pem_are_refused(tmp_path, capsys):
    pytest.importorskip("distributed")
    files = []
    for name in ("ca.pem", "cert.pem", "key.pem"):
        (tmp_path / name).write_text("not a certificate\n")
        files.append(str(tmp_path / name))
    argv = ["study", "weights", "--scheduler", "tls://127.0.0.1:1", "--out", str(tmp_path / "w")]
    tls = ["--tls-ca", files[0], "--tls-cert", files[1], "--tls-key", files[2]]
    assert main([*argv, *tls, "--no-progress"]) == 2
    assert "not a PEM CA certificate" in one_line_error(capsys.readouterr().err)


# ---------------------------------------------------------------------------------------
# 9. bad input that raised a raw library exception (exit 1) is exit 2 with one line
# ---------------------------------------------------------------------------------------


def test_text_file_named_mat_is_bad_input(tmp_path, capsys):
    mat = tmp_path / "rec.mat"
    mat.write_text("t,az\n0,1\n0.001,2\n0.002,3\n")
    assert main(["evaluate", str(mat), "--out", str(tmp_path / "o")]) == 2
    assert "not a MATLAB .mat file" in one_line_error(capsys.readouterr().err)
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize("fmt,module,word", [("tdms", "nptdms", "TDMS"), ("mdf", "asammdf", "MDF")])
def test_format_tdms_or_mdf_on_a_csv_is_bad_input(tmp_path, capsys, fmt, module, word):
    pytest.importorskip(module)
    rec = write_record(tmp_path / "r.csv", T=2.0)
    argv = ["evaluate", str(rec), "--format", fmt, "--out", str(tmp_path / "o")]
    if fmt == "mdf":
        argv += ["--map", "az=az"]
    assert main(argv) == 2
    assert f"not a{'n' if word == 'MDF' else ''} {word} file" in one_line_error(
        capsys.readouterr().err
    )


def test_out_symlink_loop_is_bad_input(tmp_path, capsys):
    (tmp_path / "a").symlink_to(tmp_path / "b")
    (tmp_path / "b").symlink_to(tmp_path / "a")
    rec = write_record(tmp_path / "r.csv", T=2.0)
    assert main(["metrics", str(rec), "--out", str(tmp_path / "a")]) == 2
    assert "a symlink loop" in one_line_error(capsys.readouterr().err)


@pytest.mark.parametrize("n", [238, 250, 255])
def test_out_name_whose_staging_name_is_too_long_is_bad_input(tmp_path, capsys, n):
    rec = write_record(tmp_path / "r.csv", T=2.0)
    assert main(["metrics", str(rec), "--out", str(tmp_path / ("n" * n))]) == 2
    line = one_line_error(capsys.readouterr().err)
    assert "at most 237 bytes are allowed" in line
    assert [p.name for p in tmp_path.iterdir()] == ["r.csv"]


def test_out_name_that_fits_with_its_staging_name_works(tmp_path, capsys):
    rec = write_record(tmp_path / "r.csv", T=2.0)
    out = tmp_path / ("n" * 237)
    assert main(["metrics", str(rec), "--no-plots", "--out", str(out)]) == 0
    assert resultdir.verify(out)


def test_out_path_beyond_path_max_is_bad_input(tmp_path, capsys):
    rec = write_record(tmp_path / "r.csv", T=2.0)
    deep = tmp_path.joinpath(*["d" * 200] * 21)  # > 4096 bytes
    assert main(["metrics", str(rec), "--out", str(deep)]) == 2
    assert "bytes are allowed (PATH_MAX" in one_line_error(capsys.readouterr().err)
    assert [p.name for p in tmp_path.iterdir()] == ["r.csv"]


# ---------------------------------------------------------------------------------------
# 13. a command that needs an action says so on stderr
# ---------------------------------------------------------------------------------------


@pytest.mark.parametrize("command,names", [("study", "weights"), ("params", "show")])
def test_study_and_params_without_an_action_are_a_one_line_usage_error(capsys, command, names):
    assert main([command]) == 2
    line = one_line_error(capsys.readouterr().err)
    assert f"ridecomfort {command} needs" in line and names in line


# ---------------------------------------------------------------------------------------
# 3, 11 and weaker: one sampling-rate and time-unit check, one CSV reader
# ---------------------------------------------------------------------------------------


@pytest.mark.parametrize("fs", [200.0, 1000.0, 2000.0, 20000.0])
@pytest.mark.parametrize("command", ["metrics", "evaluate"])
def test_a_time_column_in_ms_is_refused_at_any_rate(tmp_path, capsys, fs, command):
    rec = write_record(tmp_path / "ms.csv", fs=fs, T=2.0, t_scale=1000.0)
    argv = [command, str(rec), "--out", str(tmp_path / "o"), "--f-max", "0.8", "--no-plots"]
    assert main(argv) == 2
    assert "is t in seconds?" in one_line_error(capsys.readouterr().err)
    assert not (tmp_path / "o").exists()


def test_evaluate_with_the_time_unit_given_rates_the_ms_record_right(tmp_path, capsys):
    rec = write_record(tmp_path / "ms.csv", fs=2000.0, T=4.0, t_scale=1000.0)
    out = tmp_path / "o"
    argv = ["evaluate", str(rec), "--units", "t=ms", "--out", str(out), "--no-plots"]
    assert main(argv) == 0
    ev = json.loads((out / "evaluation.json").read_text())
    assert ev["record"]["fs_hz"] == 2000.0
    # a 0.8 m/s^2 sine at 5 Hz: r.m.s. 0.8/sqrt(2) times Wk(5 Hz) = 1.036 (ISO 2631-1
    # Table 3); 3 %: the 4 s record's ends
    want = 0.8 / 2**0.5 * 1.036
    assert ev["seat_pad"]["per_axis"]["az"]["a_w_rms"] == pytest.approx(want, rel=0.03)


@pytest.mark.parametrize("T", [4.0, 10.0, 60.0])
def test_a_1000_hz_record_is_1000_hz_and_iir_accepts_it(tmp_path, capsys, T):
    rec = write_record(tmp_path / "good.csv", fs=1000.0, T=T)
    out = tmp_path / "o"
    assert main(["metrics", str(rec), "--method", "iir", "--no-plots", "--out", str(out)]) == 0
    assert json.loads((out / "metrics.json").read_text())["record"]["fs_hz"] == 1000.0


def test_the_rate_is_the_stamps_not_a_rounded_integer():
    from ridecomfort_mj.io import records

    t = np.arange(5000) / 999.5
    assert records.sampling_rate(t) == pytest.approx(999.5, rel=1e-12)
    assert records.sampling_rate(np.round(np.arange(10000) / 1000.0, 3)) == 1000.0


@pytest.mark.parametrize(
    "sep,header",
    [(";", "t;ax;az"), ("\t", "t\tax\taz"), (",", '"t","ax","az"'), (",", "'t', 'ax', 'az'")],
    ids=["semicolon", "tab", "double-quoted", "single-quoted"],
)
def test_metrics_reads_every_csv_that_evaluate_reads(tmp_path, capsys, sep, header):
    rec = write_record(tmp_path / "r.csv", T=2.0, sep=sep, header=header)
    a, b = tmp_path / "m", tmp_path / "e"
    assert main(["metrics", str(rec), "--no-plots", "--out", str(a)]) == 0
    assert main(["evaluate", str(rec), "--no-plots", "--out", str(b)]) == 0
    m = json.loads((a / "metrics.json").read_text())
    e = json.loads((b / "evaluation.json").read_text())
    assert m["per_axis"]["az"]["a_w_rms"] == pytest.approx(
        e["seat_pad"]["per_axis"]["az"]["a_w_rms"], rel=1e-9
    )


# ---------------------------------------------------------------------------------------
# 1. evaluate --drive runs the runaway and plausibility checks of simulate
# ---------------------------------------------------------------------------------------


def write_floor(path: Path, peak: float, fs=1000.0, T=4.0) -> Path:
    """A floor record: seat-track heave floor_az = peak sin(2 pi 5 t) [m/s^2] and the same
    on the seat pad (az), so the record has a location to rate."""
    t = np.arange(round(T * fs)) / fs
    a = peak * np.sin(2 * np.pi * 5.0 * t)
    path.write_text("t,az,floor_az\n" + "".join(f"{x:.7f},{y:.7f},{y:.7f}\n" for x, y in zip(t, a)))
    return path


# The reproductions ran on the open-pad passenger `initial_settle` (the default
# then): with the lumbar support preloaded (today's default) the spine is stiffer and 26 m/s^2
# at 5 Hz no longer runs it away, so those cases name that passenger; 15 g runs away either way.
@pytest.mark.parametrize(
    "peak, passenger",
    [(26.0, "initial_settle"), (147.0, "initial_settle"), (147.0, None)],
    ids=["26 m/s^2 open pad", "15 g open pad", "15 g default"],
)
def test_evaluate_drive_on_a_floor_no_ride_produces_fails_and_writes_nothing(
    tmp_path, capsys, peak, passenger
):
    rec = write_floor(tmp_path / "floor.csv", peak)
    out = tmp_path / "o"
    who = [] if passenger is None else ["--passenger", passenger]
    assert main(["evaluate", str(rec), "--drive", *who, "--no-plots", "--out", str(out)]) == 1
    err = capsys.readouterr().err
    # a 15 g record is also an implausible record: its warning line comes first
    err = "\n".join(ln for ln in err.splitlines() if ": warning: " not in ln)
    assert "ran away" in one_line_error(err, "failed")
    assert not out.exists()


def test_evaluate_drive_warns_past_the_disc_ranges_and_strict_fails(tmp_path, capsys):
    # 13 m/s^2 at 5 Hz: L4L5 shear 6.8 mm, past the 6.4 mm range, inside the runaway range
    rec = write_floor(tmp_path / "floor.csv", 13.0)
    out = tmp_path / "o"
    who = ["--passenger", "initial_settle"]  # the passenger (see above)
    assert main(["evaluate", str(rec), "--drive", *who, "--no-plots", "--out", str(out)]) == 0
    err = capsys.readouterr().err
    assert "warning: disc_shear" in err
    names = {
        w["name"]
        for w in json.loads((out / "evaluation.json").read_text())["plausibility_warnings"]
    }
    assert "disc_shear" in names
    strict = tmp_path / "s"
    argv = ["evaluate", str(rec), "--drive", *who, "--strict", "--no-plots", "--out", str(strict)]
    assert main(argv) == 1
    assert "implausible (--strict)" in one_line_error(capsys.readouterr().err, "failed")
    assert not strict.exists()


def test_evaluate_drive_on_a_plain_ride_has_no_warning(tmp_path, capsys):
    rec = write_floor(tmp_path / "floor.csv", 1.0)
    out = tmp_path / "o"
    assert main(["evaluate", str(rec), "--drive", "--no-plots", "--out", str(out)]) == 0
    assert "warning" not in capsys.readouterr().err
    assert json.loads((out / "evaluation.json").read_text())["plausibility_warnings"] == []


# ---------------------------------------------------------------------------------------
# 10. durations are checked before computing
# ---------------------------------------------------------------------------------------


@pytest.mark.parametrize("duration", ["2", "1.5", "2.005"])
def test_sweep_duration_too_short_for_the_ratings_is_refused_before_computing(
    tmp_path, capsys, monkeypatch, duration
):
    from ridecomfort_mj.studies import sweep

    def no_point(*a, **k):
        raise AssertionError("a point was computed")

    monkeypatch.setattr(sweep, "sweep_point", no_point)
    out = tmp_path / "sw"
    argv = ["sweep", "--speed", "20", "--roads", "B", "--duration", duration, "--serial"]
    assert main([*argv, "--out", str(out)]) == 2
    line = one_line_error(capsys.readouterr().err)
    assert "duration must be in [t_start + 1.01, 600] s" in line
    assert not out.exists()


# ---------------------------------------------------------------------------------------
# 8. SIGTERM is handled like Ctrl-C
# ---------------------------------------------------------------------------------------


def _terminate_when(proc, ready, guard=HANG_GUARD):
    """SIGTERM `proc` once ready() is true (polled); then wait for it (hang guard)."""
    deadline = time.monotonic() + guard
    while not ready():
        assert proc.poll() is None, proc.communicate()
        assert time.monotonic() < deadline, "the command never got going"
        time.sleep(0.05)
    time.sleep(0.3)
    proc.send_signal(signal.SIGTERM)
    _out, err = proc.communicate(timeout=guard)
    return proc.returncode, err


def _popen(*argv):
    return subprocess.Popen(
        [sys.executable, "-m", "ridecomfort_mj.cli", *argv],
        cwd=ROOT,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=dict(os.environ, PYTHONPATH=str(ROOT)),
    )


def test_sigterm_during_simulate_exits_143_with_one_line_and_no_staging(tmp_path):
    out = tmp_path / "term"
    proc = _popen("simulate", "--mode", "car", "--duration", "120", "--out", str(out))
    code, err = _terminate_when(proc, lambda: any(tmp_path.glob(".term.staging-*")))
    assert code == 143
    assert "stopped by SIGTERM" in one_line_error(err, "interrupted")
    assert not list(tmp_path.glob(".term.staging-*"))
    assert not out.exists()


def test_sigterm_during_sweep_exits_143_and_keeps_no_half_file(tmp_path):
    out = tmp_path / "sw"
    argv = ["sweep", "--speed", "10:30:5", "--roads", "B", "--duration", "5", "--workers", "1"]
    proc = _popen(*argv, "--out", str(out))
    code, err = _terminate_when(proc, lambda: (out / "runs").is_dir())
    assert code == 143
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert "Traceback" not in err
    assert lines[-1].startswith("ridecomfort sweep: interrupted: stopped by SIGTERM"), err
    assert not list(out.rglob("*.tmp")) and not list(tmp_path.glob(".sw.staging-*"))
    assert not (out / "sweep.csv").exists()


# ---------------------------------------------------------------------------------------
# 7. render frame counts are bounded
# ---------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def passenger_run_dir(tmp_path_factory):
    from ridecomfort_mj import passenger

    pm = passenger.load()
    t = np.arange(0.0, 10.0, 0.01)
    inp = passenger.SeatTrackInput(t, np.zeros_like(t), np.zeros_like(t), np.zeros_like(t))
    d = tmp_path_factory.mktemp("runs") / "still"
    passenger.save_passenger_run(d, pm, passenger.drive(pm, inp), label="still")
    return d


@pytest.mark.parametrize(
    "fps,word", [("1e6", "--fps must be a number in (0, 240]"), ("241", "(0, 240]")]
)
def test_render_fps_past_the_range_is_refused_before_rendering(
    passenger_run_dir, tmp_path, capsys, fps, word
):
    out = tmp_path / "v.mp4"
    argv = ["render", str(passenger_run_dir), "--view", "passenger", "--fps", fps]
    # a subprocess, capped: 1e6 fps must neither hang the test nor fill the memory
    res = cli_subprocess(*argv, "--out", str(out), capped=True)
    assert res.returncode == 2, res.stderr
    assert word in one_line_error(res.stderr)
    assert not out.exists()


def test_render_frame_count_past_the_limit_names_the_allowed_rate(
    passenger_run_dir, tmp_path, capsys, monkeypatch
):
    from ridecomfort_mj.render import cameras

    monkeypatch.setattr(cameras, "MAX_FRAMES", 100)  # the 10 s run at 30 fps has 300
    out = tmp_path / "v.mp4"
    argv = ["render", str(passenger_run_dir), "--view", "passenger", "--out", str(out)]
    assert main(argv) == 2
    line = one_line_error(capsys.readouterr().err)
    assert "300 frames" in line and "at most 100" in line and "lower --fps to" in line
    assert not out.exists()


# ---------------------------------------------------------------------------------------
# 14. a rerun over a result folder holding files not in its manifest
# ---------------------------------------------------------------------------------------


def test_rerun_over_a_result_with_an_added_file_is_refused_unless_force(tmp_path, capsys):
    rec = write_record(tmp_path / "r.csv", T=2.0)
    out = tmp_path / "o"
    argv = ["metrics", str(rec), "--no-plots", "--out", str(out)]
    assert main(argv) == 0
    (out / "notes.txt").write_text("my notes")
    capsys.readouterr()
    assert main(argv) == 2
    line = one_line_error(capsys.readouterr().err)
    assert "notes.txt" in line and "--force" in line
    assert (out / "notes.txt").read_text() == "my notes"  # nothing deleted, nothing swapped
    assert main([*argv, "--force"]) == 0
    assert not (out / "notes.txt").exists()
    assert resultdir.verify(out)


def test_rerun_over_its_own_files_needs_no_force(tmp_path, capsys):
    rec = write_record(tmp_path / "r.csv", T=2.0)
    out = tmp_path / "o"
    argv = ["metrics", str(rec), "--no-plots", "--out", str(out)]
    assert main(argv) == 0
    (out / "metrics.json").write_text("{}")  # changed, but listed: the command's own
    assert main(argv) == 0
    assert resultdir.verify(out)


# ---------------------------------------------------------------------------------------
# weaker: real ranges of total_mass / mass_ratio, a BOM in a TOML, a road CSV's size
# ---------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "field,value,allowed",
    [
        ("total_mass", "1.0", "total_mass > 4 wheel_mass (1 + mass_ratio) = 616 kg"),
        ("mass_ratio", "1e6", "mass_ratio < total_mass / (4 wheel_mass) - 1 = 14.6"),
    ],
)
def test_vehicle_masses_outside_the_measured_range_are_bad_input(
    tmp_path, capsys, field, value, allowed
):
    car = tmp_path / "car.toml"
    car.write_text(f'kind = "vehicle"\n{field} = {value}\n')
    argv = ["simulate", "--mode", "car", "--vehicle", str(car), "--duration", "1"]
    assert main([*argv, "--out", str(tmp_path / "o")]) == 2
    assert allowed in one_line_error(capsys.readouterr().err)
    assert not (tmp_path / "o").exists()


def test_vehicle_masses_just_inside_the_range_compile():
    from ridecomfort_mj import vehicle

    for kw in ({"total_mass": 617.0}, {"mass_ratio": 14.5}):
        p = vehicle.VehicleParameters(**kw)
        assert p.unsprung_mass > p.wheel_mass
        vehicle.load_model(p, scene=False)  # compiles: the knuckle keeps a mass


@pytest.mark.parametrize("kind", ["vehicle", "map"])
def test_a_utf8_bom_in_a_toml_is_named(tmp_path, capsys, kind):
    f = tmp_path / "f.toml"
    if kind == "vehicle":
        f.write_bytes(b'\xef\xbb\xbfkind = "vehicle"\ntotal_mass = 1400.0\n')
        argv = ["simulate", "--mode", "car", "--vehicle", str(f), "--duration", "1"]
    else:
        f.write_bytes(b'\xef\xbb\xbf[map]\naz = "az"\n')
        argv = ["evaluate", str(write_record(tmp_path / "r.csv", T=2.0)), "--map", str(f)]
    assert main([*argv, "--out", str(tmp_path / "o")]) == 2
    assert "byte-order mark (BOM)" in one_line_error(capsys.readouterr().err)


def test_a_road_csv_that_would_resample_past_the_size_limit_is_refused(tmp_path):
    f = tmp_path / "road.csv"
    x = np.array([0.0, 1e-6, 2e-6, 95.0])
    f.write_text("x,z_left,z_right\n" + "".join(f"{v:.7g},0,0\n" for v in x))
    argv = ["simulate", "--mode", "car", "--road", str(f), "--duration", "1"]
    res = cli_subprocess(*argv, "--out", str(tmp_path / "o"), capped=True)
    assert res.returncode == 2, res.stderr
    line = one_line_error(res.stderr)
    assert "9.5e+07 points, more than the 1e+07 allowed" in line
    assert not (tmp_path / "o").exists()


def test_a_saved_run_whose_data_file_is_a_fifo_is_refused(passenger_run_dir, tmp_path):
    import shutil

    run = tmp_path / "run"
    shutil.copytree(passenger_run_dir, run)
    (run / "run.npz").unlink()
    os.mkfifo(run / "run.npz")
    res = cli_subprocess(
        "render", str(run), "--view", "passenger", "--out", str(tmp_path / "v.mp4")
    )
    assert res.returncode == 2, res.stderr
    assert "named pipe (FIFO)" in one_line_error(res.stderr)
