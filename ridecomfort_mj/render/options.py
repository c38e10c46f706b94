"""Rendering saved run directories from the options a user typed (``ridecomfort render``).

:func:`render_dirs` reads the options as text where the command line gives text (a factor
or ``"auto"``, comma-separated labels, a frame count or ``"auto"``), checks them against
what the video can be (H.264 yuv420p: even sizes up to 4096 px) and calls
:func:`ridecomfort_mj.render.video.render_runs`. Every refusal is a ParameterError naming
the option and what is allowed. :class:`RenderOptions` declares those options (each
field the ``render`` option of its name) and renders with them.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from pathlib import Path

from ridecomfort_mj.errors import ParameterError
from ridecomfort_mj.progress import ProgressCallback
from ridecomfort_mj.render.cameras import AUTO_MAGNIFY_DISPLACEMENT, AUTO_MAGNIFY_MAX
from ridecomfort_mj.render.video import VIEWS, VideoInfo, render_runs
from ridecomfort_mj.settings import check as check_settings
from ridecomfort_mj.settings import setting

#: Largest frame side [px] (assumed: 4K UHD width, what common H.264 players decode).
MAX_SIDE = 4096
#: Largest number of renders averaged into one frame (``--subframes``).
MAX_SUBFRAMES = 64


def parse_factor(text, option: str = "--magnify") -> float | str:
    """A positive factor or ``"auto"`` from option text.

    Examples
    --------
    >>> parse_factor("5"), parse_factor(" AUTO ")
    (5.0, 'auto')
    """
    if str(text).strip().lower() == "auto":
        return "auto"
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not (math.isfinite(value) and value > 0):
        raise ParameterError(f"{option} must be a positive number or 'auto', got {str(text)!r}")
    return value


def parse_subframes(text) -> int | str:
    """``"auto"`` or an integer from 1 to :data:`MAX_SUBFRAMES` (``--subframes``).

    Examples
    --------
    >>> parse_subframes("4"), parse_subframes("auto")
    (4, 'auto')
    """
    if text == "auto":
        return "auto"
    try:
        n = int(text)
    except ValueError:
        n = 0
    if not 1 <= n <= MAX_SUBFRAMES:
        raise ParameterError(f"--subframes must be 'auto' or an integer from 1 to {MAX_SUBFRAMES}")
    return n


def check_size(name: str, v: int) -> int:
    """A frame side `v` [px]: positive, even (H.264 yuv420p) and at most :data:`MAX_SIDE`."""
    if v <= 0:
        raise ParameterError(f"--{name} must be a positive number of pixels, got {v}")
    if v % 2:
        raise ParameterError(f"--{name} must be even (H.264 yuv420p, playable everywhere), got {v}")
    if v > MAX_SIDE:
        raise ParameterError(f"--{name} must be at most {MAX_SIDE} px, got {v}")
    return v


@dataclasses.dataclass(frozen=True)
class RenderOptions:
    """How :func:`render_dirs` renders saved runs: the keywords of :func:`render_dirs`,
    each field the ``render`` option of its name (its doc: its setting), as text where the
    command line gives text (a factor or ``"auto"``, comma-separated labels).

    Examples
    --------
    >>> RenderOptions(fps=0.0).render(["run"])  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ridecomfort_mj.errors.ParameterError: --fps must be a finite number > 0, got 0.0
    """

    view: str | None = setting(
        None,
        choices=tuple(sorted(VIEWS)),
        doc="passenger (side view, magnified) or car (following camera); default: car for "
        "car runs (simulate --mode car), passenger otherwise",
    )
    magnify: float | str = setting(
        "auto",
        metavar="K|auto",
        doc="magnification k of the passenger's motion about its equilibrium; 'auto': the "
        f"largest of 1, 2, 5, 10, ... up to {AUTO_MAGNIFY_MAX:g} that keeps every body within "
        f"{AUTO_MAGNIFY_DISPLACEMENT:g} m of its equilibrium place, the same for all panels. "
        "The car view is not magnified",
    )
    fps: float = setting(30.0, lo=0.0, lo_open=True, doc="frames per second")
    width: int = setting(640, unit="px", doc="panel width (even)")
    height: int = setting(480, unit="px", doc="panel height (even)")
    labels: str | None = setting(
        None,
        metavar="A,B",
        doc="comma-separated panel labels (default: each run's meta.label or directory name)",
    )
    camera: str | None = setting(
        None, metavar="NAME", doc="use this model camera instead of the view's free camera"
    )
    overlay: bool = setting(
        False,
        doc="two passenger runs: add a panel with the second run solid and the first as a "
        "translucent blue ghost over it",
    )
    difference_gain: float | str | None = setting(
        None,
        metavar="G|auto",
        doc="two passenger runs: draw the second run's difference from the first magnified "
        "by G (written on the panel); 'auto': the largest of 1, 2, 5, ... up to 20 that "
        "moves a body by at most 0.05 m. Default: as recorded",
    )
    subframes: int | str = setting(
        "auto",
        metavar="N|auto",
        doc="car view: renders averaged into each frame (motion blur); 'auto': 1 while the "
        "wheels turn less than 0.45 revolution a frame, more above",
    )
    shadows: bool = setting(False, doc="render shadows (slower)")

    def render(
        self,
        run_dirs: Sequence[str | Path],
        out: str | Path | None = None,
        progress: ProgressCallback | None = None,
    ) -> VideoInfo:
        """:func:`render_dirs` of `run_dirs` into `out` with these options.

        Parameters
        ----------
        run_dirs : sequence of path
        out : path, optional
        progress : callable, optional

        Returns
        -------
        VideoInfo
        """
        kw = {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}
        return render_dirs(run_dirs, out, **kw, progress=progress)


def render_dirs(
    run_dirs: Sequence[str | Path],
    out: str | Path | None = None,
    *,
    view: str | None = None,
    magnify="auto",
    fps: float = 30.0,
    width: int = 640,
    height: int = 480,
    labels: str | None = None,
    camera: str | None = None,
    overlay: bool = False,
    difference_gain=None,
    subframes="auto",
    shadows: bool = False,
    progress: ProgressCallback | None = None,
) -> VideoInfo:
    """Render the run directories `run_dirs` side by side into the mp4 `out`.

    Parameters
    ----------
    run_dirs : sequence of path
        Saved runs (:func:`ridecomfort_mj.io.runfile.save_run`).
    out : path, optional
        An ``.mp4`` file; default ``<view>.mp4`` in the first run's directory.
    magnify, difference_gain : float, str or None
        A positive factor or ``"auto"`` (text allowed, :func:`parse_factor`).
    labels : str, optional
        Comma-separated panel labels, one per run.
    subframes : int or str
        ``"auto"`` or 1 to :data:`MAX_SUBFRAMES` (:func:`parse_subframes`).
    view, fps, width, height, camera, overlay, shadows, progress
        As :func:`ridecomfort_mj.render.video.render_runs` (`width`, `height` checked by
        :func:`check_size`, `fps` > 0).

    Returns
    -------
    VideoInfo

    Raises
    ------
    ParameterError
        A bad option or run file.
    RenderUnavailable
        No off-screen GL or no ffmpeg.
    """
    check_settings(RenderOptions(fps=fps), flags=True)
    check_size("width", width)
    check_size("height", height)
    magnify = parse_factor(magnify)
    if difference_gain is not None:
        difference_gain = parse_factor(difference_gain, "--difference-gain")
    subframes = parse_subframes(subframes)
    if out is not None and Path(out).suffix.lower() != ".mp4":
        raise ParameterError(f"--out must name an .mp4 file, got {str(out)!r}")
    names = None
    if labels is not None:
        names = [s.strip() for s in labels.split(",")]
        if len(names) != len(run_dirs):
            raise ParameterError(
                f"--labels has {len(names)} entries for {len(run_dirs)} run directories"
            )
    return render_runs(
        list(run_dirs),
        out,
        view=view,
        magnify=magnify,
        fps=fps,
        width=width,
        height=height,
        labels=names,
        camera=camera,
        shadows=shadows,
        overlay=overlay,
        difference_gain=difference_gain,
        subframes=subframes,
        progress=progress,
    )


__all__ = ["RenderOptions", "check_size", "parse_factor", "parse_subframes", "render_dirs"]
