"""Off-screen rendering of ``qpos`` trajectories into frames and mp4 videos.

Generic over (``MjModel``, ``qpos`` trajectory, camera): the passenger model, the car scene
and the combined scene all go through :func:`render_frames` / :func:`iter_frames`.

* GL: :func:`gl_backend` picks ``MUJOCO_GL`` (default ``egl``, falling back to ``osmesa``)
  by probing each in a subprocess, so a broken driver cannot take this process down and
  the choice does not depend on what was imported first; failure raises
  :class:`RenderUnavailable` with the reasons and the Debian packages to install.
* Magnification (the passenger's internal motion is millimetres): the configuration drawn
  is ``q_ref + k (q - q_ref)`` on the chosen hinge/slide joints (:func:`magnify_qpos`),
  every other joint as recorded; the factor ``k`` and the time stamp are drawn on each
  frame (Pillow).
* Cameras: a named model camera, or :class:`CameraSpec` (a free camera, optionally
  following a body along chosen world axes and turning with its heading, e.g. the car's
  chassis along x, y).
* Speed: shadows and reflections are off by default (software GL; shadows measured at
  ~2x the cost on the car scene at 640x480).
* :func:`render_runs` renders saved runs (:mod:`ridecomfort_mj.io.runfile`) to an mp4; it is
  what ``ridecomfort render`` calls. :func:`auto_magnification` picks the factor.
* :func:`side_by_side` composes labelled panels (passive | active); :func:`write_mp4`
  encodes with mediapy + Debian's ffmpeg, atomically (temporary file + ``os.replace``).
* Comparing two runs (:func:`render_runs`): the second run's difference from the first
  magnified (``difference_gain``), an overlay panel with the first run as a translucent
  ghost (``overlay``), a :class:`~ridecomfort_mj.render.strip.Strip` of plots with a
  moving cursor under the video, and the share of pixels that differ between the first
  two panels (:func:`panel_difference`) measured on every frame.
* Car view: the road heights magnified with the ride motion (:func:`magnify_road`), the
  road profile strip (:func:`road_strip`), sub-frame motion blur of the wheels when they
  turn too fast for the frame rate (:func:`auto_subframes`).

The frame times are ``t[0] + i / fps`` for ``i < round((t[-1] - t[0]) fps)`` (at least
one frame); each frame shows the recorded sample nearest that time.
"""

from __future__ import annotations

import functools
import time
from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ridecomfort_mj import io as rio
from ridecomfort_mj import passenger, scene
from ridecomfort_mj.errors import ParameterError
from ridecomfort_mj.io import atomic_path
from ridecomfort_mj.progress import ProgressCallback
from ridecomfort_mj.progress import check as check_progress
from ridecomfort_mj.render.backend import ffmpeg_path, gl_backend
from ridecomfort_mj.render.cameras import (
    CAR_FOLLOW,
    PASSENGER_LOOK,
    PASSENGER_SIDE,
    CameraSpec,
    auto_car_magnification,
    auto_difference_gain,
    auto_magnification,
    auto_subframes,
    check_frames,
    frame_indices,
    magnify_chassis,
    magnify_qpos,
    magnify_road,
    nearest_samples,
    scalar_joint_addresses,
    subframe_indices,
)
from ridecomfort_mj.render.renderer import OffscreenRenderer, check_frame_size
from ridecomfort_mj.render.strip import Strip, StripPanel

# ---------------------------------------------------------------------------------------
# text overlay and composition
# ---------------------------------------------------------------------------------------


@functools.lru_cache(maxsize=8)
def _font(size: int):
    from PIL import ImageFont

    try:
        import matplotlib

        path = Path(matplotlib.get_data_path()) / "fonts" / "ttf" / "DejaVuSans.ttf"
        return ImageFont.truetype(str(path), size)
    except (ImportError, OSError):
        return ImageFont.load_default()


def annotate(
    frame: np.ndarray,
    lines_top_left: Sequence[str] = (),
    lines_top_right: Sequence[str] = (),
    lines_bottom_right: Sequence[str] = (),
) -> np.ndarray:
    """Draw white text with a dark outline on a copy of an RGB frame (Pillow)."""
    from PIL import Image, ImageDraw

    img = Image.fromarray(frame)
    draw = ImageDraw.Draw(img)
    h, w = frame.shape[:2]
    size = max(10, round(h / 22))
    font = _font(size)
    pad = max(3, size // 3)
    kw = dict(
        font=font, fill=(255, 255, 255), stroke_width=max(1, size // 10), stroke_fill=(0, 0, 0)
    )
    y = pad
    for line in lines_top_left:
        draw.text((pad, y), line, **kw)
        y += int(size * 1.25)
    y = pad
    for line in lines_top_right:
        x0, _, x1, _ = draw.textbbox((0, 0), line, font=font)
        draw.text((w - pad - (x1 - x0), y), line, **kw)
        y += int(size * 1.25)
    y = h - pad - int(size * 1.25) * len(lines_bottom_right)
    for line in lines_bottom_right:
        x0, _, x1, _ = draw.textbbox((0, 0), line, font=font)
        draw.text((w - pad - (x1 - x0), y), line, **kw)
        y += int(size * 1.25)
    return np.asarray(img)


SIDE_BY_SIDE_GAP = 4  # px between composed panels (even: keeps even widths even)


def side_by_side(
    *panels: Iterable[np.ndarray], gap: int = SIDE_BY_SIDE_GAP
) -> Iterator[np.ndarray]:
    """Compose frame streams left to right (separated by ``gap`` dark pixels).

    All panels need the same height; a shorter stream repeats its last frame.
    """
    for frames in _zip_longest_hold(panels):
        h = {f.shape[0] for f in frames}
        if len(h) != 1:
            raise ParameterError(f"side-by-side panels need equal heights, got {sorted(h)} px")
        yield _join(frames, gap)


# ---------------------------------------------------------------------------------------
# trajectories -> frames -> mp4
# ---------------------------------------------------------------------------------------


def _text_places(text: tuple[list[str], list[str]]) -> tuple[list[str], list[str], list[str]]:
    """(top left, top right, bottom right) for :func:`annotate`: the label on top, the time
    and the magnification at the bottom, so long labels and the numbers never overlap."""
    return text[0], [], text[1]


def frame_text(
    *,
    label: str | None,
    notes: Sequence[str],
    time: float | None,
    magnify: float | None,
) -> tuple[list[str], list[str]]:
    """(lines top left, lines top right) drawn on a frame: the label and notes; the time
    stamp and the magnification ("motion x10")."""
    left = (label.split("\n") if label else []) + list(notes)
    right = []
    if time is not None:
        right.append(f"t = {time:.2f} s")
    if magnify is not None:
        right.append(f"motion \u00d7{magnify:g}")
    return left, right


def iter_frames(
    model,
    qpos_traj,
    t,
    *,
    camera,
    width: int,
    height: int,
    fps: float,
    magnify: float = 1.0,
    magnify_dofs: Sequence[str] | None = None,
    reference_qpos=None,
    label: str | None = None,
    time_stamp: bool = True,
    shadows: bool = False,
    backdrop: Sequence[float] | None = None,
    headlight: tuple[float, float] | None = None,
    hide_groups: Sequence[int] = (3, 4, 5),
    chassis: str | None = None,
    notes: Sequence[str] = (),
    ghost: tuple[np.ndarray, np.ndarray, Sequence[str], Sequence[int]] | None = None,
    subframes: int = 1,
    text: bool = True,
    magnify_road_heights: bool = False,
    difference: tuple[np.ndarray, np.ndarray, Sequence[str], float] | None = None,
) -> Iterator[np.ndarray]:
    """Frames of a trajectory, one at a time (see :func:`render_frames`).

    ``chassis``: a free joint whose heave and tilt are magnified too
    (:func:`~ridecomfort_mj.render.cameras.magnify_chassis`); ``magnify_road_heights``:
    the road height field is scaled by the same factor (:func:`magnify_road`), so the
    wheels stay on the drawn road; ``notes``: extra lines drawn under the label (e.g.
    speed and road). ``ghost = (t_g, qpos_g, joints, geoms)``: a second run of the same
    model drawn translucent (:data:`GHOST_RGBA`) over this one: at each frame this run's
    configuration with ``joints`` taken from ``qpos_g`` at the nearest ``t_g`` sample
    (magnified alike), only ``geoms`` drawn. ``subframes`` > 1: each frame is the mean of
    that many renders over the frame interval (motion blur, :func:`subframe_indices`).
    ``text=False``: no text drawn (see :func:`frame_text`). ``difference = (t_b, qpos_b,
    joints, g)``: draw ``joints`` at ``q_b + g (q - q_b)``, this run's difference from run b
    (nearest ``t_b`` sample) magnified by g, before the motion's magnification."""
    qpos_traj = np.asarray(qpos_traj, dtype=float)
    t = np.asarray(t, dtype=float)
    if qpos_traj.ndim != 2 or qpos_traj.shape != (t.size, model.nq):
        raise ParameterError(
            f"qpos_traj must have shape (len(t), nq) = ({t.size}, {model.nq}), "
            f"got {qpos_traj.shape}"
        )
    if not (np.isfinite(magnify) and magnify > 0):
        raise ParameterError(f"magnify must be a positive number, got {magnify}")
    idx = subframe_indices(t, fps, subframes)
    if magnify != 1.0:
        if not magnify_dofs and chassis is None:
            raise ParameterError("magnify != 1 needs magnify_dofs (the joints to magnify)")
        if reference_qpos is None:
            raise ParameterError("magnify != 1 needs reference_qpos (e.g. the static equilibrium)")
    if magnify_road_heights and magnify != 1.0:
        model = magnify_road(model, magnify)
    g_adr = None
    if ghost is not None:
        g_t, g_q, g_joints, g_geoms = ghost
        g_t, g_q = np.asarray(g_t, float), np.asarray(g_q, float)
        if g_q.shape != (g_t.size, model.nq):
            raise ParameterError(f"the ghost's qpos must have shape ({g_t.size}, {model.nq})")
        g_adr = scalar_joint_addresses(model, g_joints)
        g_rows = nearest_samples(g_t, t[idx[:, idx.shape[1] // 2]])

    d_adr = None
    if difference is not None:
        d_t, d_q, d_joints, d_gain = difference
        d_q = np.asarray(d_q, float)
        d_adr = scalar_joint_addresses(model, d_joints)
        d_rows = nearest_samples(np.asarray(d_t, float), t[idx])

    def shown(q):
        if magnify != 1.0:
            if chassis is not None:
                q = magnify_chassis(model, q, reference_qpos, magnify, chassis=chassis)
            if magnify_dofs:
                q = magnify_qpos(model, q, reference_qpos, magnify, magnify_dofs)
        return q

    with OffscreenRenderer(
        model,
        width,
        height,
        shadows=shadows,
        backdrop=backdrop,
        headlight=headlight,
        hide_groups=hide_groups,
    ) as r:
        for f, row in enumerate(idx):
            acc = None
            for j, i in enumerate(row):
                q = qpos_traj[i]
                if d_adr is not None:
                    q = q.copy()
                    qb = d_q[d_rows[f, j], d_adr]
                    q[d_adr] = qb + d_gain * (q[d_adr] - qb)
                kw = {}
                if g_adr is not None:
                    qg = q.copy()
                    qg[g_adr] = g_q[g_rows[f], g_adr]
                    kw = dict(ghost_qpos=shown(qg), ghost_geoms=g_geoms)
                img = r.render(shown(q), camera, **kw)
                if len(row) == 1:
                    acc = img
                else:
                    acc = img.astype(np.uint32) if acc is None else acc + img
            assert acc is not None
            frame = acc if len(row) == 1 else (acc / len(row) + 0.5).astype(np.uint8)
            if text:
                left, right = frame_text(
                    label=label,
                    notes=notes,
                    time=t[row[len(row) // 2]] if time_stamp else None,
                    magnify=magnify
                    if (magnify_dofs or chassis) and reference_qpos is not None
                    else None,
                )
                if left or right:
                    frame = annotate(frame, *_text_places((left, right)))
            yield frame


def render_frames(
    model,
    qpos_traj,
    t,
    *,
    camera,
    width: int,
    height: int,
    fps: float,
    magnify: float = 1.0,
    magnify_dofs: Sequence[str] | None = None,
    reference_qpos=None,
    label: str | None = None,
    time_stamp: bool = True,
    shadows: bool = False,
    backdrop: Sequence[float] | None = None,
    headlight: tuple[float, float] | None = None,
) -> np.ndarray:
    """Render a ``qpos`` trajectory off-screen.

    Parameters
    ----------
    model : mujoco.MjModel
    qpos_traj : (n, nq) array
        Recorded configurations at times ``t``.
    t : (n,) array
        [s], increasing.
    camera : str or CameraSpec
        A model camera name, or a free/following camera (:data:`PASSENGER_SIDE`,
        :data:`CAR_FOLLOW`).
    width, height : int
        [px].
    fps : float
        Frames per second of video time (= simulated time); the trajectory is subsampled to
        ``round(duration fps)`` frames (nearest samples).
    magnify : float
        k: draw ``q_ref + k (q - q_ref)`` on ``magnify_dofs`` (hinge/slide joint names,
        e.g. :func:`ridecomfort_mj.passenger.passenger_dof_joints`) about
        ``reference_qpos`` (nq,). The factor is written on each frame ("motion x50").
    label : str, optional
        Drawn top left (e.g. "passive").
    time_stamp : bool
        Draw "t = ... s" top right.
    shadows : bool
    backdrop, headlight
        See :class:`OffscreenRenderer` (:data:`PASSENGER_LOOK` for the passenger alone).

    Returns
    -------
    (n_frames, height, width, 3) uint8 array.
    """
    return np.stack(
        list(
            iter_frames(
                model,
                qpos_traj,
                t,
                camera=camera,
                width=width,
                height=height,
                fps=fps,
                magnify=magnify,
                magnify_dofs=magnify_dofs,
                reference_qpos=reference_qpos,
                label=label,
                time_stamp=time_stamp,
                shadows=shadows,
                backdrop=backdrop,
                headlight=headlight,
            )
        )
    )


def write_mp4(frames: Iterable[np.ndarray], path: str | Path, fps: float) -> Path:
    """Encode RGB frames (an array or any iterable of (h, w, 3) uint8) to an H.264 mp4.

    Streams frame by frame (mediapy.VideoWriter) into a temporary file in the target
    directory, renamed over ``path`` only when complete. Even width and height give
    yuv420p (plays everywhere); odd sizes fall back to mediapy's yuv444p.

    Raises
    ------
    RenderUnavailable
        ffmpeg is not installed.
    ValueError
        No frames, or frames of different sizes.
    """
    import mediapy

    if not (np.isfinite(fps) and fps > 0):
        raise ParameterError(f"fps must be positive, got {fps}")
    ffmpeg_path()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    it = iter(frames)
    try:
        first = np.asarray(next(it))
    except StopIteration:
        raise ParameterError("no frames to write") from None
    if first.ndim != 3 or first.shape[2] != 3 or first.dtype != np.uint8:
        raise ParameterError(f"frames must be (h, w, 3) uint8, got {first.shape} {first.dtype}")

    with atomic_path(path, suffix=".mp4") as tmp:
        with mediapy.VideoWriter(tmp, shape=first.shape[:2], fps=fps) as w:
            w.add_image(first)
            for f in it:
                f = np.asarray(f)
                if f.shape != first.shape:
                    raise ParameterError(f"frame size changed from {first.shape} to {f.shape}")
                w.add_image(f)
    return path


# ---------------------------------------------------------------------------------------
# saved runs -> mp4 (what `ridecomfort render` and the demo call)
# ---------------------------------------------------------------------------------------

#: Which run kinds each view accepts.
VIEWS = {"passenger": ("passenger", "scene"), "car": ("car", "scene")}


def default_view(kinds: Iterable[str]) -> str:
    """The view of runs of these kinds when none is chosen: passenger runs and scene runs
    (the passenger in the car, two-way or one-way) the passenger view, car runs the car
    view; mixed kinds raise ParameterError."""
    kinds = set(kinds)
    if kinds <= {"passenger", "scene"} and kinds:
        return "passenger"
    if kinds == {"car"}:
        return "car"
    raise ParameterError(f"choose the view (passenger or car) for {'/'.join(sorted(kinds))} runs")


@dataclass(frozen=True)
class VideoInfo:
    """What :func:`render_runs` wrote."""

    path: Path
    n_frames: int
    width: int  #: [px] of the whole (composed) frame
    height: int  #: [px]
    fps: float
    magnify: float  #: the factor drawn (passenger view; car view: 1 unless asked)
    wall_time: float  #: [s] rendering + encoding
    #: share of pixels differing between the first two panels (:func:`panel_difference`,
    #: before text is drawn): mean, min and max over the frames, the threshold [gray
    #: levels] and the two panels' labels; None with one panel
    panel_difference: dict | None = None
    subframes: int = 1  #: renders averaged into each frame (motion blur of the wheels)
    difference_gain: float = 1.0  #: g of the second panel's difference from the first
    panels: Sequence[str] = ()  #: the panels' labels, left to right

    @property
    def frames_per_second_rendered(self) -> float:
        """Frames rendered and encoded per wall-clock second."""
        return self.n_frames / self.wall_time if self.wall_time > 0 else float("inf")


def _passenger_panel(saved):
    """(model, camera, reference qpos, joints) of a run for the passenger view."""

    prefix = str(saved.meta.get("passenger_prefix", ""))
    reference = saved.reference_qpos
    if reference is None and saved.kind == "passenger":
        pm = passenger.load(
            passenger.passenger_parameters(saved), timestep=saved.meta.get("timestep")
        )
        model, reference = pm.model, pm.equilibrium.qpos
    else:
        model = scene.model_for_run(saved, solve_equilibrium=False)
    joints = saved.meta.get("magnify_joints") or [
        prefix + j for j in passenger.passenger_dof_joints()
    ]
    camera = PASSENGER_SIDE
    if prefix:
        import dataclasses

        # in a combined scene the seat track rides in the car: follow it in 3-D, in its
        # own heading (the passenger's +y is the car's -y)
        camera = dataclasses.replace(
            camera,
            follow_body=prefix + "seat_track",
            follow_axes="xyz",
            follow_heading=True,
            lookat=(camera.lookat[0], 0.0, camera.lookat[2]),
        )
    return model, camera, reference, joints


def render_runs(
    saved_runs,
    out: str | Path | None,
    *,
    view: str | None = None,
    magnify: float | str | None = None,
    fps: float = 30.0,
    width: int = 640,
    height: int = 480,
    labels: Sequence[str] | None = None,
    camera: str | CameraSpec | None = None,
    shadows: bool = False,
    notes: Sequence[str] = (),
    car_magnify: float | str | None = None,
    overlay: bool = False,
    difference_gain: float | str | None = None,
    strip: Strip | str | None = "auto",
    subframes: int | str = "auto",
    progress: ProgressCallback | None = None,
) -> VideoInfo:
    """Render saved runs (:class:`ridecomfort_mj.io.runfile.SavedRun` or run directories) to an mp4.

    Several runs are composed left to right (e.g. passive | active), each panel
    ``width`` x ``height`` [px] and labelled; a shorter run holds its last frame.

    Parameters
    ----------
    saved_runs : sequence of SavedRun or path
    out : path or None
        The mp4 file; None: ``<view>.mp4`` in the first run's directory.
    view : {"passenger", "car"}, optional
        Default: the runs' kind if they are all passenger or all car runs. The passenger
        view is the side view (:data:`PASSENGER_SIDE`) with the 25 passenger joints
        magnified about the saved ``reference_qpos`` (or the re-solved equilibrium); the
        car view follows the chassis (:data:`CAR_FOLLOW`), its motion as recorded unless
        ``car_magnify`` is given.
    magnify : float or "auto", optional
        k of the passenger view. None or "auto": :func:`auto_magnification` (the largest
        1-2-5 factor up to 50 whose largest body displacement stays within
        :data:`AUTO_MAGNIFY_DISPLACEMENT`), the same for every panel.
    car_magnify : float or "auto", optional
        k of the car view's ride motion (chassis heave, pitch, roll and suspension travel
        about the run's ``reference_qpos``, :func:`magnify_chassis`); "auto":
        :func:`auto_car_magnification`, the same for every panel. None: as recorded.
    notes : sequence of str
        Extra lines drawn top left on every panel (e.g. speed and road).
    labels : sequence of str, optional
        Default: each run's ``meta["label"]`` or directory name (none for a single
        unlabelled run).
    camera : str or CameraSpec, optional
        Overrides the view's camera (a model camera name or a free camera).
    overlay : bool
        Passenger view of two runs: a third panel, the second run solid with the first
        drawn over it as a translucent blue ghost (its passenger joints on the second
        run's seat, magnified alike), so the difference between them is seen in place.
    difference_gain : float, "auto" or None
        Passenger view of two runs: draw the second run's passenger joints at
        ``q_1 + g (q_2 - q_1)`` (its difference from the first run magnified by g, written
        on the panel), before the motion's magnification k. "auto":
        :func:`auto_difference_gain` (the magnified difference moves a body by at most
        :data:`AUTO_DIFFERENCE_DISPLACEMENT`). None: 1 (as recorded).
    strip : Strip, "auto" or None
        Plots drawn under the video with a moving cursor (:class:`Strip`). "auto": the
        road profile under the car for the car view (:func:`road_strip`), none for the
        passenger view.
    subframes : int or "auto"
        Car view: renders averaged into each frame. "auto": :func:`auto_subframes`, 1
        while the wheels' one spoke turns less than 0.45 revolution a frame (no aliasing
        at 30 fps up to ~26 m/s with Table 13's wheels), more above (motion blur).
    progress : callable, optional
        ``progress(done, total, "frames")`` (:mod:`ridecomfort_mj.progress`): once before
        the first frame (done 0) and after every frame composed, ``total`` the video's
        frame count; it changes no pixel.

    The first two panels' difference is measured on every frame before the text is drawn
    (:attr:`VideoInfo.panel_difference`).

    Raises
    ------
    ValueError
        A view that does not fit the run kind, magnification on the car view, bad sizes.
    RenderUnavailable
        No off-screen GL or no ffmpeg.
    """
    report = check_progress(progress)
    saved = [s if isinstance(s, rio.SavedRun) else rio.load_run(s) for s in saved_runs]
    if not saved:
        raise ParameterError("no runs to render")
    check_frame_size(width, height)
    for s in saved:  # the frame rate and count of every run, before any model is built
        check_frames(s.t, fps)
    if (
        magnify is not None
        and magnify != "auto"
        and not (isinstance(magnify, (int, float)) and np.isfinite(magnify) and magnify > 0)
    ):
        raise ParameterError(f"magnify must be a positive number or 'auto', got {magnify!r}")
    if view is None:
        view = default_view(s.kind for s in saved)
    if view not in VIEWS:
        raise ParameterError(f"unknown view {view!r}; allowed: {', '.join(VIEWS)}")
    for s in saved:
        if s.kind not in VIEWS[view]:
            raise ParameterError(
                f"{s.path} is a {s.kind!r} run; the {view!r} view needs a "
                f"{' or '.join(VIEWS[view])} run"
            )
    if view == "car" and magnify not in (None, "auto", 1.0):
        raise ParameterError(
            "magnification applies to the passenger view only (the car view "
            "shows the car's motion as it is)"
        )
    if car_magnify is not None and view != "car":
        raise ParameterError("car_magnify applies to the car view only")
    if car_magnify not in (None, "auto") and not (
        isinstance(car_magnify, (int, float)) and np.isfinite(car_magnify) and car_magnify > 0
    ):
        raise ParameterError(
            f"car_magnify must be a positive number or 'auto', got {car_magnify!r}"
        )
    if labels is None:
        labels = [str(s.meta.get("label") or s.path.name) for s in saved]
        if len(saved) == 1 and "label" not in saved[0].meta:
            labels = [""]
    elif len(labels) != len(saved):
        raise ParameterError(f"{len(labels)} labels for {len(saved)} runs")
    ffmpeg_path()  # fail before rendering if the encoder or GL is missing
    gl_backend()
    panels = []
    if view == "passenger":
        panels = [_passenger_panel(s) for s in saved]
        for s, (_, _, ref, _) in zip(saved, panels):
            if ref is None and magnify != 1.0:
                raise ParameterError(
                    f"{s.path} has no reference_qpos to magnify about; use magnify 1"
                )
        if magnify is None or magnify == "auto":
            # one factor for all panels (a fair comparison): the smallest automatic one
            k = min(
                auto_magnification(m, s.qpos, ref, j) for s, (m, _, ref, j) in zip(saved, panels)
            )
        else:
            k = float(magnify)
    elif car_magnify is None:
        k = 1.0
    else:
        for s in saved:
            if s.reference_qpos is None:
                raise ParameterError(
                    f"{s.path} has no reference_qpos to magnify about; use no magnification"
                )
        k = (
            min(
                auto_car_magnification(scene.model_for_run(s), s.qpos, s.reference_qpos)
                for s in saved
            )
            if car_magnify == "auto"
            else float(car_magnify)
        )
    runs_t = [s.t for s in saved]
    n_frames = max(len(frame_indices(tt, fps)) for tt in runs_t)
    specs = []  # (model, qpos, t, camera, label, iter_frames keywords) per panel
    for i, (s, label) in enumerate(zip(saved, labels)):
        if view == "passenger":
            model, cam, ref, joints = panels[i]
            kw = dict(magnify=k, magnify_dofs=joints, reference_qpos=ref, **PASSENGER_LOOK)
            if s.kind == "scene":  # the car's shell (group 2) would hide the passenger
                kw["hide_groups"] = (2, 3, 4, 5)
        else:
            model, cam = scene.model_for_run(s), CAR_FOLLOW
            kw = {}
            if k != 1.0:
                kw = dict(
                    magnify=k,
                    reference_qpos=s.reference_qpos,
                    chassis="chassis_free",
                    magnify_road_heights=True,
                )
            kw["subframes"] = (
                auto_subframes(model, s.qpos, s.t, fps) if subframes == "auto" else int(subframes)
            )
        specs.append((model, s.qpos, s.t, cam, label, kw))
    gain = 1.0
    if difference_gain is not None:
        if view != "passenger" or len(saved) != 2:
            raise ParameterError(
                "a difference gain needs the passenger view and two runs (first: the reference)"
            )
        model, q, tt, cam, label, kw = specs[1]
        joints = kw["magnify_dofs"]
        if difference_gain == "auto":
            rows = nearest_samples(saved[0].t, tt)
            gain = auto_difference_gain(model, saved[0].qpos[rows], q, joints, k)
        elif (
            isinstance(difference_gain, (int, float))
            and np.isfinite(difference_gain)
            and (difference_gain > 0)
        ):
            gain = float(difference_gain)
        else:
            raise ParameterError(
                f"difference_gain must be a positive number or 'auto', got {difference_gain!r}"
            )
        if gain != 1.0:
            kw = dict(kw, difference=(saved[0].t, saved[0].qpos, joints, gain))
            label = f"{label}\ndifference from {labels[0]} \u00d7{gain:g}"
            specs[1] = (model, q, tt, cam, label, kw)
    if overlay:
        if view != "passenger" or len(saved) != 2:
            raise ParameterError(
                "the overlay needs the passenger view and two runs (the first drawn as the ghost)"
            )
        model, q, tt, cam, label, kw = specs[1]
        joints = kw["magnify_dofs"]
        # the hip cushion is part of the seat, drawn alike in both runs: not ghosted
        segments = [j for j in joints if not j.endswith("seat_cushion")]
        ghost = (saved[0].t, saved[0].qpos, joints, ghost_geoms(model, segments))
        over = overlay_label(labels[1], labels[0])
        if gain != 1.0:
            over += f"\ndifference \u00d7{gain:g}"
        specs.append((model, q, tt, cam, over, dict(kw, ghost=ghost)))
    streams = [
        iter_frames(
            model,
            q,
            tt,
            camera=cam if camera is None else camera,
            width=width,
            height=height,
            fps=fps,
            shadows=shadows,
            text=False,
            **kw,
        )
        for model, q, tt, cam, label, kw in specs
    ]
    texts = [
        (label or None, kw.get("magnify", 1.0) if (view == "passenger" or k != 1.0) else None)
        for _, _, _, _, label, kw in specs
    ]
    times = saved[0].t[frame_indices(saved[0].t, fps)]
    if len(times) < n_frames:  # the first run is the shorter: the others set the clock
        times = np.concatenate([times, times[-1] + np.arange(1, n_frames - len(times) + 1) / fps])
    if strip == "auto":
        strip = road_strip(saved[0], height=strip_height(height)) if view == "car" else None
    if isinstance(strip, str):
        raise ParameterError(f"strip must be a Strip, None or 'auto', got {strip!r}")
    diffs: list[float] = []

    def composed():
        if report is not None:
            report(0, n_frames, "frames")
        for f, frames in enumerate(_zip_longest_hold(streams)):
            if len(frames) >= 2:
                diffs.append(panel_difference(frames[0], frames[1]))
            frames = [
                annotate(
                    fr, *_text_places(frame_text(label=lab, notes=notes, time=times[f], magnify=mk))
                )
                for fr, (lab, mk) in zip(frames, texts)
            ]
            row = frames[0] if len(frames) == 1 else _join(frames, SIDE_BY_SIDE_GAP)
            if strip is not None:
                row = np.concatenate([row, strip.frame(float(times[f]), row.shape[1])], axis=0)
            yield row
            if report is not None:
                report(min(f + 1, n_frames), n_frames, "frames")

    t0 = time.perf_counter()
    if out is None:  # beside the first run
        out = saved[0].path / f"{view}.mp4"
    path = write_mp4(composed(), out, fps)
    wall = time.perf_counter() - t0
    return VideoInfo(
        path=Path(path),
        n_frames=n_frames,
        width=len(specs) * width + SIDE_BY_SIDE_GAP * (len(specs) - 1),
        height=height + (0 if strip is None else strip.height),
        fps=float(fps),
        magnify=k,
        wall_time=wall,
        panel_difference=(
            None
            if not diffs
            else {
                "mean": float(np.mean(diffs)),
                "min": float(np.min(diffs)),
                "max": float(np.max(diffs)),
                "threshold": DIFFERENCE_THRESHOLD,
                "panels": [labels[0], labels[1]],
            }
        ),
        subframes=max(int(kw.get("subframes", 1)) for *_, kw in specs),
        difference_gain=gain,
        panels=[lab for *_, lab, _ in specs],
    )


#: Gray levels (of 255, ITU-R BT.601 luma) by which a pixel must differ between two
#: panels to count in :func:`panel_difference` (assumed: ~4 %, above video-codec noise and
#: anti-aliasing jitter, below what a viewer notices on a moving edge).
DIFFERENCE_THRESHOLD = 10.0


def panel_difference(a: np.ndarray, b: np.ndarray, threshold: float = DIFFERENCE_THRESHOLD):
    """Share [0..1] of pixels whose luma (0.299 R + 0.587 G + 0.114 B) differs by more
    than ``threshold`` gray levels between two equal-size RGB frames."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    if a.shape != b.shape:
        raise ParameterError(f"panels differ in size: {a.shape} vs {b.shape}")
    w = np.array([0.299, 0.587, 0.114])
    return float(np.mean(np.abs(a @ w - b @ w) > threshold))


def split_panels(frame: np.ndarray, n: int, *, gap: int = SIDE_BY_SIDE_GAP, height=None):
    """The ``n`` panels of a composed frame (as :func:`render_runs` lays them out), the
    strip under them left out (``height``: the panels' height, default the whole frame)."""
    frame = np.asarray(frame)
    w = (frame.shape[1] - gap * (n - 1)) // n
    h = frame.shape[0] if height is None else height
    return [frame[:h, i * (w + gap) : i * (w + gap) + w] for i in range(n)]


def overlay_label(solid: str, ghost: str) -> str:
    """Label of an overlay panel (two lines)."""
    return f"{solid or 'second run'}: solid\n{ghost or 'first run'}: blue ghost"


def ghost_geoms(model, joints: Sequence[str]) -> list[int]:
    """Ids of the visible-group geoms (groups 0-2) on bodies that the joints move: the
    passenger's segments, drawn as the ghost (not the seat frame or the car, which the
    two runs share up to the passenger's feedback on them)."""
    moved = set()
    for name in joints:
        moved.add(int(model.joint(name).bodyid[0]))
    out = []
    for g in range(model.ngeom):
        if int(model.geom_group[g]) > 2:
            continue
        b = int(model.geom_bodyid[g])
        while b > 0 and b not in moved:
            b = int(model.body_parentid[b])
        if b in moved:
            out.append(g)
    return out


def _zip_longest_hold(streams):
    """Frames of all streams together; a stream that ends repeats its last frame."""
    iters = [iter(p) for p in streams]
    last: list = [None] * len(iters)
    while True:
        alive = False
        for k, it in enumerate(iters):
            try:
                last[k] = next(it)
                alive = True
            except StopIteration:
                if last[k] is None:
                    raise ParameterError(f"panel {k} has no frames") from None
        if not alive:
            return
        yield list(last)


def _join(frames, gap):
    sep = np.full((frames[0].shape[0], gap, 3), 20, dtype=np.uint8)
    parts = []
    for k, f in enumerate(frames):
        if k:
            parts.append(sep)
        parts.append(f)
    return np.concatenate(parts, axis=1)


def strip_height(video_height: int) -> int:
    """Height [px] of an automatic strip under a video ``video_height`` px high: a third
    of it, at least 60 px (legible ticks), even (H.264)."""
    h = max(60, int(video_height) // 3)
    return h + h % 2


def road_strip(saved, *, height: int = 160) -> Strip | None:
    """The road profile under the car: both wheel tracks' heights [mm] over the distance
    driven, with cursors at the rear axle, the CG and the front axle (a car or scene run
    whose ``meta.road`` rebuilds the road); None without a road."""
    road_meta = saved.meta.get("road")
    if not road_meta:
        return None
    rd = scene.road_from_meta(road_meta, saved.path)
    vp = scene.vehicle_parameters_of(saved.meta)
    # the chassis' free joint is the first joint of the car and scene models: world x of
    # the chassis body origin (the sprung CG, vehicle.build_spec) at qpos[:, 0]
    x_cg = saved.qpos[:, 0]
    lo, hi = float(x_cg.min()) - vp.b - 2.0, float(x_cg.max()) + vp.a + 2.0
    sel = (rd.x >= lo) & (rd.x <= hi)
    if np.count_nonzero(sel) < 2:
        return None
    return Strip(
        [
            StripPanel(
                title=f"road profile ({rd.name}); red: rear axle, CG, front axle",
                ylabel="height [mm]",
                xlabel="distance along the road x [m]",
                x=rd.x[sel],
                series={"left track": 1e3 * rd.z_left[sel], "right track": 1e3 * rd.z_right[sel]},
                cursor_t=saved.t,
                cursor_x=x_cg,
                cursor_offsets=(-vp.b, 0.0, vp.a),
            )
        ],
        height=height,
    )
