"""``ridecomfort demo``: the main job (what ``make demo`` runs)."""

from __future__ import annotations

import argparse
import time
from pathlib import Path
from typing import Any

from ridecomfort_mj import road as road_mod
from ridecomfort_mj.cli import _common
from ridecomfort_mj.cli.options import (
    add_passenger_argument,
    add_road_argument,
    add_seed_argument,
    passenger_parameters_from_args,
)
from ridecomfort_mj.cli.param_options import (
    add_param_options,
    copy_param_files,
    seat_from_args,
    vehicle_from_args,
)
from ridecomfort_mj.errors import ParameterError

#: What marks a demo folder written before manifests (replaced without --force).
LEGACY_OUTPUT = ("summary.json", "report.md")


def register(sub) -> None:
    p = sub.add_parser(
        "demo",
        help="the main demo: the ride scene passive vs active, metrics, plots, videos, report",
        description=(
            "The embedded default scenario: the car with the passenger in the rear-right "
            "seat (one two-way coupled MuJoCo model) drives 10 s at 25 m/s over a smooth "
            "ISO 8608 road, once with the passive seat and once with the active seat "
            "(observer-based LQR). Prints the comfort table (ISO 2631-1, BS 6841, "
            "VDI 2057, absorbed power, ARC) and writes summary.json, PNG plots, two videos "
            "(passenger side view passive | active, magnified; the car over the road) and "
            "report.md into --out."
        ),
        formatter_class=argparse.ArgumentDefaultsHelpFormatter,
    )
    p.add_argument("--out", type=Path, default=Path("results/demo"), help="output directory")
    add_road_argument(p, "A", help="ISO 8608 class A-H")
    p.add_argument("--speed", type=float, default=25.0, help="speed [m/s] (> 0)")
    p.add_argument("--duration", type=float, default=10.0, help="simulated time [s] (> 2)")
    add_seed_argument(p, help="road seed")
    p.add_argument("--no-video", action="store_true", help="skip the videos")
    p.add_argument(
        "--video-size",
        default="480x640",
        help="passenger panel size WxH [px] (portrait: the seated passenger is tall); the car "
        "video is 2W x 9W/8",
    )
    p.add_argument("--fps", type=float, default=30.0, help="video frame rate")
    add_param_options(p)
    _common.add_force(p)
    add_passenger_argument(p)
    p.set_defaults(func=run)


def _size(text: str) -> tuple[int, int]:
    try:
        w, h = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise ParameterError(f"--video-size must look like 480x360, got {text!r}") from None
    if w < 16 or h < 16:
        raise ParameterError(f"--video-size must be at least 16x16 px, got {text!r}")
    return w, h


def _even(n: int) -> int:
    return n + (n % 2)


def run(args) -> int:
    with _common.out_folder(args, legacy=LEGACY_OUTPUT) as stage:
        return _run(args, stage)


#: The parts of the demo after :data:`ridecomfort_mj.studies.demo.STAGES`.
STAGE_OUTPUTS = "metrics, plots, report"
STAGE_PASSENGER_VIDEO = "video: passenger passive | active"
STAGE_CAR_VIDEO = "video: the car"

# The cost of each part of the demo in wall seconds (per simulated second, per frame): the
# weights of its progress bar, so that its ETA counts work rather than parts. MEASURED once
# (never asserted) with the defaults (class A, 25 m/s, 10 s, 480x640 px panels, 30 fps: 300
# frames a video, car subframes 1) on the project's shared 2-core machine (load ~3),
# studies.demo.run's timings and render_runs timed around each call: build 0.30 s, design
# 0.90 s, passive ride 1.25 s, active ride 1.63 s, metrics/figures/runs 3.74 s, passenger
# video 63.0 s, car video 32.6 s. The videos are ~95 % of the demo.
COST_SCENE_S = 0.30  # passenger equilibrium and the ride scene
COST_DESIGN_S = 0.90  # LQR + Kalman design
COST_PASSIVE_PER_S = 0.125  # passive ride, per simulated second
COST_ACTIVE_PER_S = 0.163  # active ride (controller in Python per step), per simulated s
COST_OUTPUTS_S = 3.7  # metrics, figures and the saved runs
COST_PASSENGER_FRAME_S = 0.21  # passenger video (3 panels + strip), per frame
COST_CAR_FRAME_S = 0.109  # car video (2W x 9W/8 + road strip), per frame


def _parts(duration: float, fps: float, *, videos: bool) -> list[tuple[str, float]]:
    """The demo's parts and their expected costs [s] (the bar's part weights)."""
    from ridecomfort_mj.studies import demo

    frames = duration * fps
    parts = [
        (demo.STAGE_SCENE, COST_SCENE_S),
        (demo.STAGE_DESIGN, COST_DESIGN_S),
        (demo.STAGE_PASSIVE, COST_PASSIVE_PER_S * duration),
        (demo.STAGE_ACTIVE, COST_ACTIVE_PER_S * duration),
        (STAGE_OUTPUTS, COST_OUTPUTS_S),
    ]
    if videos:
        parts += [
            (STAGE_PASSENGER_VIDEO, COST_PASSENGER_FRAME_S * frames),
            (STAGE_CAR_VIDEO, COST_CAR_FRAME_S * frames),
        ]
    return parts


def _run(args, out: Path) -> int:
    from ridecomfort_mj.studies import demo

    road_class = road_mod.road_name(args.road, road_mod.ISO8608_CLASSES, what="--road")
    passenger_parameters_from_args(args)  # an unknown preset fails here, before any run
    cfg = demo.DemoConfig(
        road=road_class,
        speed=args.speed,
        duration=args.duration,
        seed=args.seed,
        passenger=args.passenger,
    )
    size = _size(args.video_size)
    t0 = time.perf_counter()
    bar = _common.ProgressBar(
        "demo", parts=_parts(cfg.duration, args.fps, videos=not args.no_video)
    )

    def on_run(done: int, total: int, what: str) -> None:  # demo.run's progress
        sim = cfg.duration * 2 * done / total if total else 0.0  # s simulated, both rides
        if what == demo.STAGE_PASSIVE:
            bar.at(what, sim / cfg.duration, f"passive ride {sim:.1f}/{cfg.duration:g} s")
        elif what == demo.STAGE_ACTIVE:
            share = sim / cfg.duration - 1.0
            bar.at(what, share, f"active ride {sim - cfg.duration:.1f}/{cfg.duration:g} s")
        else:
            bar.at(what)

    vparams, seat_params = vehicle_from_args(args), seat_from_args(args)
    try:
        return _outputs(args, out, cfg, bar, on_run, vparams, seat_params, size, t0)
    finally:
        bar.close()


def _outputs(args, out: Path, cfg, bar, on_run, vparams, seat_params, size, t0) -> int:
    from ridecomfort_mj import io, render, scene
    from ridecomfort_mj.studies import demo

    res = demo.run(
        cfg,
        progress=on_run,
        vehicle_params=vparams,
        passenger_params=passenger_parameters_from_args(args),
    )
    bar.at(STAGE_OUTPUTS)
    s = res.summary
    meta = {
        "parameters": {
            "demo": cfg,
            "passenger": res.scene.pm.params,
            "vehicle": res.scene.vparams,
            "seat_tracks": res.scene.seats,
        },
        "versions": io.versions(),
        "timings_s": res.timings,
        "parameter_files": copy_param_files(args, out, vehicle=vparams, seat=seat_params),
    }
    figs = demo.figures(res)
    for name, fig in figs.items():
        io.save_figure(fig, out / f"{name}.png")
    runs_dir = out / "runs"
    scene.save_scene_run(
        runs_dir / "passive", res.scene, res.passive, road_spec=res.road_spec, label="passive seat"
    )
    scene.save_scene_run(
        runs_dir / "active", res.scene, res.active, road_spec=res.road_spec, label="active seat"
    )
    videos: dict[str, dict[str, Any]] = {}
    video_note = ""
    if not args.no_video:
        ok, why = render.gl_available()
        if not ok:
            video_note = f"videos skipped: {why}"
        else:
            try:
                vi = render.render_runs(
                    [runs_dir / "passive", runs_dir / "active"],
                    out / "passenger_passive_vs_active.mp4",
                    view="passenger",
                    fps=args.fps,
                    width=size[0],
                    height=size[1],
                    overlay=True,
                    difference_gain="auto",
                    strip=demo.video_strip(res, height=_even(max(60, size[1] // 4))),
                    progress=bar.part(STAGE_PASSENGER_VIDEO),
                )
                videos["passenger"] = {
                    "file": vi.path.name,
                    "magnify": vi.magnify,
                    "difference_gain": vi.difference_gain,
                    "frames": vi.n_frames,
                    "size": [vi.width, vi.height],
                    "panels": list(vi.panels),
                    "panel_difference": vi.panel_difference,
                }
                vc = render.render_runs(
                    [runs_dir / "passive"],
                    out / "car.mp4",
                    view="car",
                    fps=args.fps,
                    width=2 * size[0],
                    height=_even(size[0] * 9 // 8),
                    car_magnify="auto",
                    notes=[
                        f"{cfg.speed:g} m/s ({cfg.speed * 3.6:.0f} km/h)",
                        f"ISO 8608 class {cfg.road} road",
                    ],
                    progress=bar.part(STAGE_CAR_VIDEO),
                )
                videos["car"] = {
                    "file": vc.path.name,
                    "frames": vc.n_frames,
                    "magnify": vc.magnify,
                    "subframes": vc.subframes,
                    "size": [vc.width, vc.height],
                }
            except render.RenderUnavailable as exc:
                video_note = f"videos skipped: {exc}"
    bar.finish()
    s = {**s, "videos": videos, **({"video_note": video_note} if video_note else {}), **meta}
    io.atomic_write_json(out / "summary.json", s)
    report = _report(s, figs, videos, video_note)
    io.atomic_write_bytes(out / "report.md", report.encode())
    _html_report(out, s, res, list(figs), videos, video_note)
    print()
    print(demo.format_table(s))
    if video_note:
        print(video_note)
    wall = time.perf_counter() - t0
    out = args.out  # where the staged folder goes (swapped in on return)
    print(
        f"\nwrote {out}/: summary.json, report.html, report.md, "
        f"{', '.join(f'{f}.png' for f in figs)}"
        + (", " + ", ".join(v["file"] for v in videos.values()) if videos else "")
        + f", runs/ (render again with `ridecomfort render {out}/runs/passive "
        f"{out}/runs/active --view passenger`) in {wall:.0f} s"
    )
    return 0


def _report(s: dict, figs: dict, videos: dict, note: str) -> str:
    from ridecomfort_mj.studies.demo import format_table

    c = s["config"]
    md = [
        "# ridecomfort_mj demo: the rear-right passenger, passive vs active seat\n",
        f"Car + seat + passenger in one MuJoCo model, ISO 8608 class {c['road']} road "
        f"(seed {c['seed']}), {c['speed']:g} m/s for {c['duration']:g} s; metrics and ARC "
        f"over t ≥ {c['t_start']:g} s. CG heave acceleration r.m.s. "
        f"{s['cg_heave_acc_rms']:.3f} m/s².\n",
        "```\n" + format_table(s) + "\n```\n",
    ]
    if videos:
        md.append("## Videos\n")
        if "passenger" in videos:
            md.append(
                f"- [{videos['passenger']['file']}]({videos['passenger']['file']}): "
                + passenger_video_caption(videos["passenger"])
            )
        if "car" in videos:
            md.append(
                f"- [{videos['car']['file']}]({videos['car']['file']}): "
                + car_video_caption(videos["car"])
            )
        md.append("")
    if note:
        md.append(f"*{note}*\n")
    captions = {
        "seat_accelerations": "Seat-surface accelerations (ISO axes)",
        "arc_growth": "ARC growth, passive vs active (Fig. 42)",
        "disc_deflections": "The six ARC deflections (Fig. 45)",
        "actuator_forces": "Actuator forces and power (Fig. 47)",
    }
    for name in figs:
        md.append(f"## {captions.get(name, name)}\n\n![{name}]({name}.png)\n")
    v = s["versions"]
    md.append(
        "Produced by ridecomfort_mj "
        + v["ridecomfort_mj"]
        + ", MuJoCo "
        + v["mujoco"]
        + "; parameters in summary.json.\n"
    )
    return "\n".join(md)


def _html_report(out: Path, s: dict, res, fig_names: list[str], videos: dict, note: str) -> None:
    """``report.html``: the self-contained report (ridecomfort_mj.report) of the demo."""
    from ridecomfort_mj import control, report
    from ridecomfort_mj.studies.demo import seat_surface_channels

    c, pm = s["config"], res.scene.pm
    records = []
    for label, run, loop in (("passive", res.passive, None), ("active", res.active, res.loop)):
        cl = control.scene_run_as_closed_loop(run, loop, pm.q0)
        records.append(
            report.RideRecord(
                label,
                cl.t,
                seat_surface_channels(run, c["seat"]),
                cl.signals,
                None if loop is None else cl.force,
                None if loop is None else cl.power,
            )
        )
    captions = {
        "seat_accelerations": "Seat-surface accelerations (ISO axes)",
        "arc_growth": "ARC growth, passive vs active (Fig. 42)",
        "disc_deflections": "The six ARC deflections (Fig. 45)",
        "actuator_forces": "Actuator forces and power (Fig. 47)",
    }
    extra = [
        report.Section(
            "Time histories",
            figures=[((out / f"{n}.png").read_bytes(), captions.get(n, n)) for n in fig_names],
        )
    ]
    if "passenger" in videos:
        sec = report.video_section(
            "Video: the passenger, passive | active | both",
            out / videos["passenger"]["file"],
            "passive | active | overlay",
            n_frames=3,
        )
        sec.paragraphs.insert(0, passenger_video_caption(videos["passenger"]))
        extra.append(sec)
    if "car" in videos:
        sec = report.video_section(
            "Video: the car over the road", out / videos["car"]["file"], "the car", n_frames=2
        )
        sec.paragraphs.insert(0, car_video_caption(videos["car"]))
        extra.append(sec)
    if note:
        extra.append(report.Section("Videos", paragraphs=[note]))
    seg = pm.params.segments
    report.ride_report(
        out / "report.html",
        title="ridecomfort_mj demo: the rear-right passenger, passive vs active seat",
        records=records,
        q0=pm.q0,
        cushion_mass=pm.params.seat.cushion_mass,
        t_start=c["t_start"],
        static_mass=sum(v.mass for v in seg.values()),
        facts=[
            f"ISO 8608 class {c['road']} road (seed {c['seed']})",
            f"{c['speed']:g} m/s",
            f"{c['duration']:g} s",
            f"seat {c['seat']}",
            "car + seat + passenger in one MuJoCo model (two-way)",
            f"ratings over t ≥ {c['t_start']:g} s",
        ],
        extra=extra,
    )


def passenger_video_caption(v: dict) -> str:
    """What the passenger video shows, with the measured difference between its panels."""
    text = (
        f"side view of the passenger, internal motion magnified ×{v['magnify']:g} about the "
        f"static equilibrium: passive seat (left) | active seat (middle"
        + (
            f", its difference from the passive run magnified ×{v['difference_gain']:g}"
            if v.get("difference_gain", 1.0) != 1.0
            else ""
        )
        + ") | both in one picture (right: active solid, passive as a translucent blue "
        "ghost, seen where it lies outside the active body). The strip under it: running "
        "ARC and one disc deflection of both runs, the red cursor at the video time. "
        "The drawn segment shapes are visual only: the backrest acts through two point "
        "contacts (springs at the spinous processes, Table 9) and the plate's front face "
        "passes through the thorax contact point, so the thorax and head ellipsoids reach "
        "into the plate (at the default passenger ~56 mm and ~68 mm at equilibrium) and the "
        "lumbar contact point stands ~80 mm in front of it, where the lumbar pad (a spring, "
        "not drawn as a solid) pushes; no force comes from the drawn shapes."
    )
    d = v.get("panel_difference")
    if d:
        text += (
            f" Measured on the rendered frames (before text): {100 * d['mean']:.2g} % of "
            f"the pixels differ between the passive and active panels by more than "
            f"{d['threshold']:g} gray levels (luma), {100 * d['max']:.2g} % at most."
        )
    return text


def car_video_caption(v: dict) -> str:
    """What the car video shows."""
    return (
        f"the car over the road, following camera; ride motion (heave, pitch, roll, "
        f"suspension travel) and the road's heights magnified ×{v['magnify']:g} alike, so "
        f"the wheels stay on the drawn road; the strip: the road profile of both wheel "
        f"tracks, red cursors at the rear axle, the CG and the front axle. Each wheel has "
        f"one spoke (its pattern repeats once a revolution, unambiguous below half a "
        f"revolution per frame)"
        + (
            f"; {v['subframes']} renders averaged per frame (motion blur) keep it so"
            if v.get("subframes", 1) > 1
            else ""
        )
        + "."
    )
