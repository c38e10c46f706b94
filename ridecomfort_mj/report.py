"""A self-contained HTML report of a ride: the verdict first, then the evidence.

:func:`ride_report` writes one HTML file with everything inline (figures as base64 PNG,
video frames as base64 PNG, the video itself as a base64 ``data:`` URI when it is small
enough): no file beside it is needed and the page loads nothing from anywhere (its
Content-Security-Policy forbids it). It leads with the verdict: each standard's rating
of the seat surface, the spine's ARC, and what the active seat gains and costs. Then:

* PSDs of the seat-surface accelerations with the ISO 2631-1 weighting curves;
* transmissibility seat track -> cushion, L3, head (vertical, H1 estimate from the ride);
* the passenger's apparent mass at the seat surface (vertical), with a hook for a
  published corridor (:class:`Corridor`) when the data module provides one;
* the caller's own figures and video frames.

Spectral estimates (Notes)
--------------------------
All from :mod:`ridecomfort_mj.metrics.spectra` (Welch, Hann, 50 % overlap, segments of
2 s, 0.5 Hz bins, or half a record shorter than 4 s). Transmissibility
``H1(f) = G_xy / G_xx`` with x the seat-track vertical acceleration and y the body's;
coherence ``γ² = |G_xy|² / (G_xx G_yy)`` is drawn beside it (the ride excites x, pitch
and z together, so γ² < 1 marks where z alone does not explain the response). Apparent
mass ``M(f) = G_aF / G_aa`` with a the cushion (seat-surface) vertical acceleration and F
the dynamic force the cushion exerts on the passenger,
``F = F_cushion − m_cushion a_cushion`` (Newton on the cushion mass; the hip actuator, in
parallel with the cushion, adds its force for an active seat). Its low-frequency limit is
the passenger's mass above the seat (39.14 kg, Table 1) when the backrest carries no
vertical load (β = 0: its contacts push along x).
"""

from __future__ import annotations

import base64
import html
import io as _io
import math
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ridecomfort_mj import __version__
from ridecomfort_mj.io import atomic_write_bytes
from ridecomfort_mj.metrics import arc, measured, record_evaluation
from ridecomfort_mj.plotting import ride as ride_plots
from ridecomfort_mj.plotting.ride import SEAT_AXES

#: Largest video embedded as a data: URI [bytes]; larger ones are shown by frames only.
MAX_INLINE_VIDEO_BYTES = 12 * 2**20
#: Axes of the seat surface (ISO 2631-1 basicentric: x forward, y left, z up).
CSP = "default-src 'none'; img-src data:; media-src data:; style-src 'unsafe-inline'"


@dataclass(frozen=True)
class RideRecord:
    """One ride, as the report reads it (arrays on the time base ``t``).

    Attributes
    ----------
    label : str
        E.g. ``"passive"``, ``"active"``.
    t : (n,) array
        Uniform time base [s].
    seat_surface : dict
        ``ax``, ``ay``, ``az`` seat-surface accelerations [m/s²] (ISO axes).
    signals : dict
        The passenger's named signals (:class:`ridecomfort_mj.passenger.DrivenRun` keys):
        disc deflections [m, rad], ``acc_<site>_z`` [m/s²], ``force_cushion`` [N].
    force : (n, 3) array, optional
        Actuator forces F_cH, F_cL, F_cT [N] (None: passive seat).
    power : (n, 3) array, optional
        Actuator power, force x relative velocity [W] (positive: the actuator does work
        on the passenger-seat system).
    """

    label: str
    t: np.ndarray
    seat_surface: Mapping[str, np.ndarray]
    signals: Mapping[str, np.ndarray]
    force: np.ndarray | None = None
    power: np.ndarray | None = None


@dataclass(frozen=True)
class Corridor:
    """A published corridor to draw behind a curve (e.g. seated-human apparent mass).

    Attributes
    ----------
    f : (m,) array
        Frequencies [Hz].
    lower, upper : (m,) arrays
        Bounds, in the unit of the curve (apparent mass: kg; normalised: -).
    label : str
    source : str
        Author, title, year, table or figure.
    normalised : bool
        True if the bounds are apparent mass divided by its value near 0 Hz.
    """

    f: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    label: str
    source: str
    normalised: bool = False


@dataclass
class Section:
    """A titled block of the report: text paragraphs, figures, images, raw HTML."""

    title: str
    paragraphs: list[str] = field(default_factory=list)
    figures: list[tuple[object, str]] = field(
        default_factory=list
    )  # (Figure or PNG bytes, caption)
    images: list[tuple[np.ndarray, str]] = field(default_factory=list)  # (RGB frame, caption)
    html: str = ""


# ---------------------------------------------------------------------------------------
# numbers
# ---------------------------------------------------------------------------------------


def _after(rec: RideRecord, t_start: float):
    sel = np.asarray(rec.t) >= t_start
    return sel, np.asarray(rec.t)[sel]


def ratings(rec: RideRecord, q0: Mapping[str, float], t_start: float) -> dict:
    """Every standard's reading of `rec`'s seat surface and its ARC over t >= t_start.

    Returns ISO 2631-1 a_w per axis, a_v and the comfort reaction (Annex C), BS 6841 VDV,
    VDI 2057:1987 K and its interpretation, absorbed power, A(8) over an 8 h day (Directive
    2002/44/EC), ISO 2631-5:2018 S_ed [MPa] and R, and ARC (Eq. 84) [SI units]."""
    sel, t = _after(rec, t_start)
    m = measured.evaluate(t, {k: np.asarray(rec.seat_surface[k])[sel] for k in SEAT_AXES}).metrics
    q = {k: np.asarray(rec.signals[k])[sel] for k in arc.ARC_TERMS_6}
    return {
        "a_w_rms": {a[1]: m["per_axis"][a]["a_w_rms"] for a in SEAT_AXES},
        "a_v": m["a_v_comfort"],
        "comfort_reaction": list(m["comfort_reaction"]),
        "bs6841_vdv": m["bs6841_vdv"],
        "vdi2057_k": m["vdi2057_k"],
        "vdi2057_interpretation": m.get("vdi2057_interpretation"),
        "absorbed_power_w": m["absorbed_power_w"],
        "a8": m["daily_exposure"]["a8"],
        "a8_status": m["daily_exposure"]["a8_status"],
        "iso2631_5_s_ed": (m["iso2631_5"] or {}).get("S_ed_mpa"),
        "iso2631_5_r": (m["iso2631_5"] or {}).get("risk_factor_R"),
        "iso2631_5_level": (m["iso2631_5"] or {}).get("risk_level"),
        "arc": arc.arc_total(t, q, q0),
    }


def seat_force_on_passenger(rec: RideRecord, cushion_mass: float) -> np.ndarray:
    """Vertical force of the cushion on the passenger, dynamic part [N] (module docstring)."""
    F = np.asarray(rec.signals["force_cushion"], float)
    if rec.force is not None:
        F = F + np.asarray(rec.force, float)[:, 0]
    a = np.asarray(rec.signals["acc_cushion_z"], float)
    return (F - np.mean(F)) - cushion_mass * (a - np.mean(a))


# ---------------------------------------------------------------------------------------
# HTML
# ---------------------------------------------------------------------------------------


def png_data_uri(png: bytes) -> str:
    """``data:image/png;base64,...`` of PNG bytes."""
    return "data:image/png;base64," + base64.b64encode(png).decode("ascii")


def figure_png(fig, dpi: int = 100) -> bytes:
    """PNG bytes of a matplotlib Figure (Agg canvas)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    if fig.canvas is None or not isinstance(fig.canvas, FigureCanvasAgg):
        FigureCanvasAgg(fig)
    buf = _io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi)
    return buf.getvalue()


def frame_png(frame: np.ndarray) -> bytes:
    """PNG bytes of an (h, w, 3) uint8 frame."""
    from matplotlib.image import imsave

    buf = _io.BytesIO()
    imsave(buf, np.asarray(frame), format="png")
    return buf.getvalue()


def video_frames(path: str | os.PathLike, n: int = 4) -> list[tuple[np.ndarray, float]]:
    """`n` evenly spaced frames of an mp4 with their times [s] (mediapy + ffmpeg)."""
    import mediapy

    # streamed: only the chosen frames are kept (a whole 10 s video at 1448 x 800 px is 1 GB)
    with mediapy.VideoReader(os.fspath(path)) as r:
        count, fps = int(r.num_images), float(r.fps)
        idx = set(np.linspace(0, count - 1, num=min(n, count)).round().astype(int).tolist())
        out = [(np.array(f), i / fps) for i, f in enumerate(r) if i in idx]
    return out


def _fmt(v, digits: int = 4) -> str:
    if v is None:
        return "–"
    if isinstance(v, float):
        return f"{v:.{digits}g}" if math.isfinite(v) else str(v)
    return html.escape(str(v))


def _change(a, b) -> str:
    if not (isinstance(a, (int, float)) and isinstance(b, (int, float))) or a == 0:
        return "–"
    return f"{100.0 * (b - a) / a:+.1f} %"


def verdict_html(rates: Mapping[str, dict], active_cost: dict | None = None) -> str:
    """The verdict table: each standard's reading and rating per ride, and the change."""
    labels = list(rates)
    rows = [
        ("ISO 2631-1 vibration total value a_v", "m/s²", "a_v", "comfort_reaction"),
        ("ISO 2631-1 a_w,z (seat, Wk)", "m/s²", ("a_w_rms", "z"), None),
        ("BS 6841 vibration dose value (z)", "m/s^1.75", "bs6841_vdv", None),
        ("VDI 2057:1987 K", "–", "vdi2057_k", "vdi2057_interpretation"),
        ("absorbed power", "W", "absorbed_power_w", None),
        ("daily exposure A(8), 8 h (Directive 2002/44/EC)", "m/s²", "a8", "a8_status"),
        ("ISO 2631-5:2018 daily compressive stress S_ed, 8 h", "MPa", "iso2631_5_s_ed", None),
        ("ISO 2631-5:2018 risk factor R", "–", "iso2631_5_r", "iso2631_5_level"),
        ("ARC, spine (Eq. 84)", "s", "arc", None),
    ]

    def get(r, key):
        return r[key[0]][key[1]] if isinstance(key, tuple) else r.get(key)

    head = "".join(f"<th>{html.escape(l)}</th><th>rating</th>" for l in labels)
    if len(labels) == 2:
        head += f"<th>{html.escape(labels[1])} vs {html.escape(labels[0])}</th>"
    body = []
    for name, unit, key, rating in rows:
        cells = []
        for l in labels:
            r = rates[l]
            rt = r.get(rating) if rating else None
            rt = "/".join(rt) if isinstance(rt, (list, tuple)) else rt
            cells.append(f"<td class=num>{_fmt(get(r, key))}</td><td>{_fmt(rt) if rt else ''}</td>")
        if len(labels) == 2:
            change = _change(get(rates[labels[0]], key), get(rates[labels[1]], key))
            cells.append(f"<td class=num>{change}</td>")
        body.append(f"<tr><th>{html.escape(name)} [{unit}]</th>{''.join(cells)}</tr>")
    out = [f"<table class=verdict><tr><th>metric</th>{head}</tr>{''.join(body)}</table>"]
    if active_cost:
        items = "".join(
            f"<li>{html.escape(k)}: {html.escape(v)}</li>" for k, v in active_cost.items()
        )
        out.append(f"<ul class=cost>{items}</ul>")
    return "\n".join(out)


def active_seat_cost(rec: RideRecord, t_start: float, labels=("hip", "lumbar", "thorax")) -> dict:
    """Peak and r.m.s. actuator force [N] and mean and peak power [W] per actuator."""
    sel, _ = _after(rec, t_start)
    f = np.asarray(rec.force)[sel]
    p = np.asarray(rec.power)[sel]
    out = {}
    for i, l in enumerate(labels):
        out[f"{l} actuator"] = (
            f"peak force {np.abs(f[:, i]).max():.1f} N, r.m.s. "
            f"{np.sqrt(np.mean(f[:, i] ** 2)):.1f} N; mean power "
            f"{np.mean(p[:, i]):+.4f} W, peak |power| {np.abs(p[:, i]).max():.3f} W"
        )
    out["sign convention"] = (
        "power = actuator force × relative velocity across it; positive "
        "when the actuator does work on the passenger-seat system"
    )
    return out


_STYLE = """
body{font-family:system-ui,-apple-system,Segoe UI,Roboto,sans-serif;max-width:1100px;
margin:2em auto;padding:0 1em;color:#1a1a1a;background:#fff;line-height:1.45}
h1{font-size:1.6em;margin-bottom:.2em}
h2{border-bottom:2px solid #ddd;padding-bottom:.2em;margin-top:1.6em}
table{border-collapse:collapse;margin:.6em 0}
td,th{border:1px solid #ccc;padding:.3em .6em;text-align:left}
th{background:#f3f5f8}td.num{text-align:right;font-variant-numeric:tabular-nums}
.verdict{font-size:1.05em}.headline{background:#eef6ee;border-left:6px solid #3a7;padding:.6em 1em;
font-size:1.1em}figure{margin:1em 0}figure img{max-width:100%;border:1px solid #eee}
figcaption{color:#444;font-size:.92em}.frames{display:flex;flex-wrap:wrap;gap:.6em}
.frames figure{margin:0}.small{color:#555;font-size:.85em}video{max-width:100%}
"""


def render_html(
    title: str,
    headline: str,
    verdict: str,
    sections: Sequence[Section],
    facts: Sequence[str] = (),
    footer: str = "",
) -> str:
    """The page as text (everything inline; see the module docstring)."""
    parts = [
        "<!DOCTYPE html>",
        "<html lang=en><head><meta charset=utf-8>",
        f'<meta http-equiv="Content-Security-Policy" content="{CSP}">',
        '<meta name=viewport content="width=device-width, initial-scale=1">',
        f"<title>{html.escape(title)}</title><style>{_STYLE}</style></head><body>",
        f"<h1>{html.escape(title)}</h1>",
    ]
    if facts:
        parts.append("<p class=small>" + " · ".join(html.escape(f) for f in facts) + "</p>")
    parts += ["<h2>Verdict</h2>", f"<p class=headline>{html.escape(headline)}</p>", verdict]
    for s in sections:
        parts.append(f"<h2>{html.escape(s.title)}</h2>")
        parts += [f"<p>{html.escape(p)}</p>" for p in s.paragraphs]
        for fig, cap in s.figures:
            png = fig if isinstance(fig, (bytes, bytearray)) else figure_png(fig)
            parts.append(
                f'<figure><img alt="{html.escape(cap)}" src="{png_data_uri(bytes(png))}">'
                f"<figcaption>{html.escape(cap)}</figcaption></figure>"
            )
        if s.images:
            parts.append("<div class=frames>")
            for img, cap in s.images:
                parts.append(
                    f'<figure><img alt="{html.escape(cap)}" src="{png_data_uri(frame_png(img))}">'
                    f"<figcaption>{html.escape(cap)}</figcaption></figure>"
                )
            parts.append("</div>")
        if s.html:
            parts.append(s.html)
    parts.append(f"<p class=small>{html.escape(footer or f'ridecomfort_mj {__version__}')}</p>")
    parts.append("</body></html>")
    return "\n".join(parts)


def video_section(title: str, path: str | os.PathLike, caption: str, n_frames: int = 4) -> Section:
    """Frames of an mp4 inline, and the video itself if at most MAX_INLINE_VIDEO_BYTES."""
    p = Path(path)
    sec = Section(
        title, images=[(fr, f"{caption}, t = {ts:.1f} s") for fr, ts in video_frames(p, n_frames)]
    )
    size = p.stat().st_size
    if size <= MAX_INLINE_VIDEO_BYTES:
        uri = "data:video/mp4;base64," + base64.b64encode(p.read_bytes()).decode("ascii")
        sec.html = (
            f'<video controls muted loop src="{uri}"></video>'
            f"<p class=small>{html.escape(p.name)} embedded ({size / 1e6:.2f} MB).</p>"
        )
    else:
        sec.paragraphs.append(
            f"{p.name} ({size / 1e6:.1f} MB) is too large to embed; frames above."
        )
    return sec


def ride_report(
    path: str | os.PathLike,
    *,
    title: str,
    records: Sequence[RideRecord],
    q0: Mapping[str, float],
    cushion_mass: float,
    t_start: float,
    facts: Sequence[str] = (),
    extra: Sequence[Section] = (),
    corridor: Corridor | None = None,
    static_mass: float | None = None,
) -> dict:
    """Write the report of `records` (first: the passive seat; second, if any: active) to `path`.

    Parameters
    ----------
    path : path-like
        The HTML file (written atomically).
    title : str
    records : sequence of RideRecord
    q0 : mapping
        Static deflections for ARC [m, rad].
    cushion_mass : float
        Hip-cushion mass [kg] (Table 5), for the force on the passenger.
    t_start : float
        Ratings and spectra over t >= t_start [s].
    facts : sequence of str
        One-line facts under the title (road, speed, seat, duration).
    extra : sequence of Section
        The caller's figures and videos, after the standard sections.
    corridor : Corridor, optional
        Published apparent-mass corridor (the hook for the fidelity data module).
    static_mass : float, optional
        Passenger mass above the seat [kg], drawn as the low-frequency limit.

    Returns
    -------
    dict
        The ratings per record label (as the verdict shows them).
    """
    rates = {r.label: ratings(r, q0, t_start) for r in records}
    active = records[1] if len(records) > 1 and records[1].force is not None else None
    p0 = rates[records[0].label]
    if active is not None:
        pa = rates[active.label]
        red = 100.0 * (1.0 - pa["arc"] / p0["arc"])
        headline = (
            f"The {records[0].label} seat rates '{'/'.join(p0['comfort_reaction'])}' by "
            f"ISO 2631-1 (a_v = {p0['a_v']:.3g} m/s²); the {active.label} seat "
            f"{'lowers' if red > 0 else 'raises'} the spine's ARC by {abs(red):.1f} % "
            f"({p0['arc']:.4g} → {pa['arc']:.4g} s) and changes a_v by "
            f"{_change(p0['a_v'], pa['a_v'])}."
        )
        cost = active_seat_cost(active, t_start)
    else:
        headline = (
            f"ISO 2631-1: '{'/'.join(p0['comfort_reaction'])}' (a_v = {p0['a_v']:.3g} "
            f"m/s²); ARC {p0['arc']:.4g} s."
        )
        cost = None
    sections = [
        Section(
            "Seat-surface spectra and the weightings",
            figures=[
                (
                    ride_plots.psd_figure(records, t_start),
                    "PSDs of the unweighted seat-surface accelerations; dashed: the ISO 2631-1 "
                    "weighting of each axis (Wd for x and y, Wk for z), right axis.",
                )
            ],
        ),
        Section(
            "Transmissibility",
            figures=[
                (
                    ride_plots.ride_transmissibility_figure(records, t_start),
                    "Seat track to cushion, L3 and head, vertical; solid/dashed: "
                    + " / ".join(r.label for r in records)
                    + ".",
                )
            ],
        ),
        Section(
            "Apparent mass",
            figures=[
                (
                    ride_plots.ride_apparent_mass_figure(
                        records[0],
                        seat_force_on_passenger(records[0], cushion_mass),
                        t_start,
                        corridor,
                        static_mass,
                    ),
                    "Vertical apparent mass of the passenger at the seat surface, "
                    f"{records[0].label} ride."
                    + (
                        ""
                        if corridor
                        else " No published seated-human corridor is drawn here; "
                        "`ridecomfort transmissibility` checks the apparent-mass peak against "
                        "published ranges (validation.json)."
                    ),
                )
            ],
        ),
        *extra,
    ]
    text = render_html(title, headline, verdict_html(rates, cost), sections, facts)
    atomic_write_bytes(path, text.encode("utf-8"))
    return rates


__all__ = [
    "CSP",
    "MAX_INLINE_VIDEO_BYTES",
    "Corridor",
    "RideRecord",
    "Section",
    "active_seat_cost",
    "evaluation_axes_html",
    "evaluation_report",
    "evaluation_table_report",
    "evaluation_verdict_html",
    "figure_png",
    "frame_png",
    "png_data_uri",
    "ratings",
    "render_html",
    "ride_report",
    "seat_force_on_passenger",
    "verdict_html",
    "video_frames",
    "video_section",
]


# ---------------------------------------------------------------------------------------
# measured records (ridecomfort evaluate)
# ---------------------------------------------------------------------------------------

_LOCATIONS = (("seat_pad", "seat pad"), ("seat_back", "seat back"), ("feet", "feet"))
_ZONES = {
    "below": "below the caution zone",
    "caution": "in the caution zone",
    "above": "above the caution zone (health risks likely)",
}


def evaluation_axes_html(ev: Mapping) -> str:
    """Per seat-pad axis: weighting, a_w, VDV, MTVV, crest factor and the ISO 2631-1
    additional-method checks (6.2.1, 6.3.3), each marked where it calls for them."""
    seat = ev.get("seat_pad") or {}
    rows = []
    for c, v in seat.get("per_axis", {}).items():

        def flag(value, over, limit):
            mark = f" &gt; {limit:g}: use the additional methods" if over else ""
            return f"<td class=num>{html.escape(_fmt(value, 3))}{mark}</td>"

        rows.append(
            f"<tr><td>{html.escape(c)}</td><td>{html.escape(str(v.get('weighting', '')))}</td>"
            f"<td class=num>{_fmt(v['a_w_rms'])}</td><td class=num>{_fmt(v['vdv'])}</td>"
            f"<td class=num>{_fmt(v['mtvv'])}</td>"
            + flag(v["crest_factor"], v.get("crest_factor_exceeds_9"), 9)
            + flag(v.get("mtvv_ratio"), v.get("mtvv_ratio_exceeds_1_5"), 1.5)
            + flag(v.get("vdv_ratio"), v.get("vdv_ratio_exceeds_1_75"), 1.75)
            + "</tr>"
        )
    if not rows:
        return ""
    return (
        "<table><tr><th>axis</th><th>weighting</th><th>a_w [m/s²]</th>"
        "<th>VDV [m/s^1.75]</th><th>MTVV [m/s²]</th><th>crest factor</th>"
        "<th>MTVV / a_w</th><th>VDV / (a_w T^¼)</th></tr>" + "".join(rows) + "</table>"
    )


def _warnings_html(ev: Mapping) -> str:
    ws = ev.get("plausibility_warnings") or []
    if not ws:
        return ""
    items = "".join(f"<li>{html.escape(w['message'])}</li>" for w in ws)
    return f"<p><b>Plausibility warnings</b> (the numbers below are suspect):</p><ul>{items}</ul>"


def evaluation_verdict_html(ev: Mapping) -> str:
    """The verdict table of a measured record: per ISO 2631-1 location the weighted r.m.s.
    per axis, the vibration total value and comfort reaction; BS 6841 VDV, VDI 2057:1987 K and
    absorbed power of the seat pad; SEAT %; ARC when the passenger was driven."""
    rows = []
    for key, name in _LOCATIONS:
        loc = ev.get(key)
        if not loc:
            continue
        for axis, v in loc["per_axis"].items():
            rows.append((f"{name}: ISO 2631-1 a_w,{axis[-1]} [m/s²]", _fmt(v["a_w_rms"]), ""))
        rows.append(
            (
                f"{name}: vibration total value a_v [m/s²]",
                _fmt(loc["a_v_comfort"]),
                " / ".join(loc.get("comfort_reaction", ())),
            )
        )
    seat = ev.get("seat_pad") or {}
    if seat.get("bs6841_vdv") is not None:
        rows.append(("seat pad: BS 6841 VDV [m/s^1.75]", _fmt(seat["bs6841_vdv"]), ""))
    if seat.get("vdi2057_k") is not None:
        rows.append(
            (
                "seat pad: VDI 2057:1987 K [-]",
                _fmt(seat["vdi2057_k"]),
                str(seat.get("vdi2057_interpretation", "")),
            )
        )
    if seat.get("absorbed_power_w") is not None:
        rows.append(("seat pad: absorbed power [W]", _fmt(seat["absorbed_power_w"]), ""))
    hg = seat.get("health_guidance")
    if hg:
        rows.append(
            (
                f"seat pad: ISO 2631-1 health guidance, k a_w,{hg.get('dominant_axis')} "
                "[m/s²] (Annex B, Eq. B.1)",
                _fmt(hg.get("dominant_k_a_w")),
                f"{_ZONES.get(hg['zone'], hg['zone'])} (zone {_fmt(hg['lower'], 3)}-"
                f"{_fmt(hg['upper'], 3)} m/s² for {hg['exposure_duration_s'] / 3600:g} h)",
            )
        )
    hv = seat.get("health_vdv")
    if hv:
        rows.append(
            (
                f"seat pad: ISO 2631-1 health guidance, k VDV,{hv['dominant_axis']} "
                "[m/s^1.75] (Annex B.3.2, over the record)",
                _fmt(hv["k_vdv"]),
                _ZONES.get(hv["zone"], str(hv["zone"])),
            )
        )
    d8 = seat.get("daily_exposure")
    if d8:
        rows.append(
            (
                f"seat pad: daily exposure A(8) [m/s²], axis {d8['a8_axis']}",
                _fmt(d8["a8"]),
                f"{d8['a8_status']} (action {d8['a8_action_value']:g}, limit "
                f"{d8['a8_limit_value']:g} m/s²; Directive 2002/44/EC) over "
                f"{d8['exposure_duration_s'] / 3600:g} h",
            )
        )
        if "vdv" in d8:
            rows.append(
                (
                    f"seat pad: daily VDV [m/s^1.75], axis {d8['vdv_axis']}",
                    _fmt(d8["vdv"]),
                    f"{d8['vdv_status']} (action {d8['vdv_action_value']:g}, limit "
                    f"{d8['vdv_limit_value']:g} m/s^1.75)",
                )
            )
    s5 = seat.get("iso2631_5")
    if s5:
        rows.append(
            (
                "seat pad: ISO 2631-5:2018 daily compressive stress S_ed [MPa]",
                _fmt(s5["S_ed_mpa"]),
                f"D_zd {_fmt(s5['daily_dose_D_zd'])} m/s² from {s5['n_peaks']} response peaks",
            )
        )
        rows.append(
            (
                "seat pad: ISO 2631-5:2018 risk factor R [-]",
                _fmt(s5["risk_factor_R"]),
                f"{s5['risk_level']} risk (Table C.2, {s5['sex']}: R "
                + " / ".join(f"{v:g}" for v in s5["risk_levels_10_50_90"])
                + f" at 10/50/90 %); {s5['years']} years from age {s5['start_age_years']:g}, "
                f"{s5['days_per_year']:g} days a year",
            )
        )
    if "overall_a_v_comfort" in ev:
        rows.append(
            (
                "overall a_v (all locations) [m/s²]",
                _fmt(ev["overall_a_v_comfort"]),
                " / ".join(ev.get("overall_comfort_reaction", ())),
            )
        )
    for axis, s in ev.get("seat", {}).items():
        if s.get("seat_rms_percent") is not None:
            tr = s.get("transmissibility") or {}
            rows.append(
                (
                    f"SEAT {axis} (seat over floor, r.m.s.) [%]",
                    _fmt(s["seat_rms_percent"]),
                    f"transmissibility peak {_fmt(tr['peak_gain'], 3)} at "
                    f"{_fmt(tr['peak_hz'], 3)} Hz"
                    if tr.get("peak_hz") is not None
                    else "",
                )
            )
    if "drive" in ev:
        d = ev["drive"]
        rows.append(
            (
                "ARC (Eq. 84), passenger driven by the floor [s]",
                _fmt(d["arc_eq84"]),
                f"over {d['duration']:.2f} s after {d['t_start']:g} s",
            )
        )
    body = "".join(
        f"<tr><td>{html.escape(a)}</td><td>{html.escape(b)}</td><td>{html.escape(c)}</td></tr>"
        for a, b, c in rows
    )
    return (
        f"<table class=verdict><tr><th>metric</th><th>value</th><th>rating</th></tr>{body}</table>"
    )


def evaluation_report(
    path: str | os.PathLike,
    ev: Mapping,
    figures: Sequence[tuple[bytes, str]] = (),
    title: str = "ridecomfort_mj evaluate: a measured record",
) -> Path:
    """Write the self-contained report of ``ridecomfort evaluate`` (evaluation dict `ev`,
    PNG `figures` with captions) to `path`, atomically; returns the path."""
    r = ev["record"]
    seat = ev.get("seat_pad") or {}
    if seat:
        headline = (
            f"Seat pad: vibration total value {_fmt(seat['a_v_comfort'])} m/s² "
            f"({' / '.join(seat.get('comfort_reaction', ()))}, ISO 2631-1 Annex C)"
            + (
                f"; ARC {_fmt(ev['drive']['arc_eq84'])} s with the passenger model driven "
                f"by the floor"
                if "drive" in ev
                else ""
            )
            + "."
        )
    else:
        headline = "No seat-pad channel: the locations given are rated below."
    facts = [
        os.path.basename(str(r.get("source", ""))),
        f"{r['duration_s']:.2f} s",
        f"{r['fs_hz']:.6g} Hz",
        "channels " + ", ".join(r.get("channels", ())),
    ]
    if ev.get("plausibility_warnings"):
        headline = (
            f"{len(ev['plausibility_warnings'])} plausibility warning(s): check the record's "
            "units before reading the numbers. " + headline
        )
    if r.get("window_s"):
        facts.append(f"window {r['window_s'][0]:g}-{r['window_s'][1]:g} s")
    sections = []
    axes = evaluation_axes_html(ev)
    if axes:
        sections.append(
            Section(
                "Seat pad per axis (ISO 2631-1)",
                paragraphs=[
                    "The basic r.m.s. method may underestimate shocks when the crest factor "
                    "exceeds 9, MTVV / a_w exceeds 1.5 or VDV / (a_w T^¼) exceeds 1.75 "
                    "(ISO 2631-1:1997 6.2.1, 6.3.3); the VDV and MTVV then rate the record."
                ],
                html=axes,
            )
        )
    s5 = seat.get("iso2631_5")
    if s5:
        par = [
            "ISO 2631-5:2018 (Clause 5, Annex C) rates the vertical seat-pad acceleration "
            "through the standard's seat-to-spine transfer function: the acceleration dose "
            f"D_z {_fmt(s5['acceleration_dose_D_z'])} m/s² over the record, "
            f"{_fmt(s5['daily_dose_D_zd'])} m/s² over the day, the daily compressive stress "
            f"S_ed {_fmt(s5['S_ed_mpa'])} MPa (S_d in the 2018 text) and the risk factor "
            f"R {_fmt(s5['risk_factor_R'])} ({s5['risk_level']} risk). The 2018 edition "
            "rates the vertical axis only."
        ]
        d = ev.get("drive")
        if d:
            par.append(
                "The passenger model's own lumbar discs on the same record: axial deflection "
                "about the static equilibrium, r.m.s. / peak, L5S1 "
                f"{_fmt(d['deflection_rms']['L5S1_axial'] * 1e3, 3)} / "
                f"{_fmt(d['deflection_peak']['L5S1_axial'] * 1e3, 3)} mm, L4L5 "
                f"{_fmt(d['deflection_rms']['L4L5_axial'] * 1e3, 3)} / "
                f"{_fmt(d['deflection_peak']['L4L5_axial'] * 1e3, 3)} mm."
            )
        sections.append(Section("Spinal dose (ISO 2631-5)", paragraphs=par))
    if figures:
        sections.append(Section("Figures", figures=[(png, cap) for png, cap in figures]))
    page = render_html(
        title, headline, _warnings_html(ev) + evaluation_verdict_html(ev), sections, facts=facts
    )
    path = Path(path)
    atomic_write_bytes(path, page.encode("utf-8"))
    return path


def evaluation_table_report(
    path: str | os.PathLike,
    rows: Sequence[Mapping],
    title: str = "ridecomfort_mj evaluate: records compared",
) -> Path:
    """Write the many-records table (rows of
    :func:`ridecomfort_mj.metrics.record_evaluation.table_row`) as a self-contained page."""
    cols = record_evaluation.TABLE_COLUMNS
    head = "".join(
        f"<th>{html.escape(n)}{' [' + html.escape(u) + ']' if u else ''}</th>" for n, u, _ in cols
    )
    body = []
    for row in rows:
        cells = []
        for n, _, _ in cols:
            v = row.get(n)
            text = "" if v is None else (_fmt(v) if isinstance(v, float) else str(v))
            if n == "record" and row.get("folder"):
                text = f'<a href="{html.escape(row["folder"])}/report.html">{html.escape(text)}</a>'
                cells.append(f"<td>{text}</td>")
            else:
                cls = " class=num" if isinstance(v, float) else ""
                cells.append(f"<td{cls}>{html.escape(text)}</td>")
        body.append("<tr>" + "".join(cells) + "</tr>")
    table = f"<table><tr>{head}</tr>{''.join(body)}</table>"
    worst = max(
        (r for r in rows if r.get("A(8)") is not None), key=lambda r: r["A(8)"], default=None
    )
    headline = (
        f"{len(rows)} records; highest A(8) {_fmt(worst['A(8)'])} m/s² in {worst['record']} "
        f"({worst['A(8) status']})."
        if worst
        else f"{len(rows)} records."
    )
    page = render_html(title, headline, table, [], facts=[f"{len(rows)} records"])
    path = Path(path)
    atomic_write_bytes(path, page.encode("utf-8"))
    return path


# ---------------------------------------------------------------------------------------
# study control (passive vs active seat)
# ---------------------------------------------------------------------------------------


def control_report(
    path: str | os.PathLike,
    *,
    passive,
    active,
    car,
    seat: str,
    title: str,
    q0: Mapping[str, float],
    cushion_mass: float,
    static_mass: float,
    facts: Sequence[str] = (),
) -> dict:
    """``report.html`` of ``study control``: the passive and the active seat on one ride
    (:func:`ride_report`), ratings and ARC over the whole run (as ``control.json``).

    Parameters
    ----------
    path : path-like
        The HTML file (written atomically).
    passive, active : ridecomfort_mj.control.ClosedLoopRun
        The two runs (``t``, ``signals``; the active one's ``force`` [N], ``power`` [W]).
    car : ridecomfort_mj.vehicle.CarRun
        The car run whose seat track drove them (its lateral seat-track acceleration
        [m/s²] is the seat surface's ``ay``: the passenger model is planar).
    seat : str
        The seat-track corner (``"rr"``).
    title : str
    q0 : mapping
        Static deflections for ARC [m, rad].
    cushion_mass, static_mass : float
        Hip-cushion mass and the passenger's segment masses [kg].
    facts : sequence of str
        One-line facts under the title.

    Returns
    -------
    dict
        As :func:`ride_report`.
    """
    records = []
    for label, r in (("passive", passive), ("active", active)):
        chans = {
            "ax": -np.asarray(r.signals["acc_cushion_x"]),
            "ay": np.interp(r.t, car.t, car.seat_track_acc[seat][:, 1]),
            "az": np.asarray(r.signals["acc_cushion_z"]),
        }
        is_active = label == "active"
        records.append(
            RideRecord(
                label,
                r.t,
                chans,
                r.signals,
                r.force if is_active else None,
                r.power if is_active else None,
            )
        )
    return ride_report(
        path,
        title=title,
        records=records,
        q0=q0,
        cushion_mass=cushion_mass,
        t_start=float(passive.t[0]),  # the whole run, as control.json's ARC
        static_mass=static_mass,
        facts=facts,
    )


__all__ += ["control_report"]


# ------------------------------------------------------------------------- the demo's report

#: Captions of the demo's figures (``plotting.demo.figures``), by file stem.
DEMO_CAPTIONS = {
    "seat_accelerations": "Seat-surface accelerations (ISO axes)",
    "arc_growth": "ARC growth, passive vs active (Fig. 42)",
    "disc_deflections": "The six ARC deflections (Fig. 45)",
    "actuator_forces": "Actuator forces and power (Fig. 47)",
}
DEMO_TITLE = "ridecomfort_mj demo: the rear-right passenger, passive vs active seat"


def passenger_video_caption(v: Mapping) -> str:
    """What the demo's passenger video shows, with the measured difference between its
    panels (`v`: its ``summary.json`` ``videos.passenger`` record)."""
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


def car_video_caption(v: Mapping) -> str:
    """What the demo's car video shows (`v`: its ``videos.car`` record)."""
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


def demo_markdown(s: Mapping, fig_names: Sequence[str], table: str) -> str:
    """``report.md`` of the demo: `s` its ``summary.json`` dict, `fig_names` the figure
    stems (PNG beside it), `table` the printed comparison table."""
    c, videos, note = s["config"], s.get("videos") or {}, s.get("video_note")
    md = [
        f"# {DEMO_TITLE}\n",
        f"Car + seat + passenger in one MuJoCo model, ISO 8608 class {c['road']} road "
        f"(seed {c['seed']}), {c['speed']:g} m/s for {c['duration']:g} s; metrics and ARC "
        f"over t ≥ {c['t_start']:g} s. CG heave acceleration r.m.s. "
        f"{s['cg_heave_acc_rms']:.3f} m/s².\n",
        "```\n" + table + "\n```\n",
    ]
    if videos:
        md.append("## Videos\n")
        for key, caption in (("passenger", passenger_video_caption), ("car", car_video_caption)):
            if key in videos:
                f = videos[key]["file"]
                md.append(f"- [{f}]({f}): " + caption(videos[key]))
        md.append("")
    if note:
        md.append(f"*{note}*\n")
    for name in fig_names:
        md.append(f"## {DEMO_CAPTIONS.get(name, name)}\n\n![{name}]({name}.png)\n")
    v = s["versions"]
    md.append(
        f"Produced by ridecomfort_mj {v['ridecomfort_mj']}, MuJoCo {v['mujoco']}; "
        "parameters in summary.json.\n"
    )
    return "\n".join(md)


def demo_report(
    path: str | os.PathLike,
    s: Mapping,
    records: Sequence[RideRecord],
    figures: Sequence[str | os.PathLike],
    *,
    q0: Mapping[str, float],
    cushion_mass: float,
    static_mass: float,
) -> dict:
    """``report.html`` of the demo (:func:`ride_report`): `s` its ``summary.json`` dict,
    `records` passive then active, `figures` its PNG files (the caption from the stem);
    the videos named in ``s["videos"]`` are read from beside `path`."""
    folder = Path(path).parent
    c, videos, note = s["config"], s.get("videos") or {}, s.get("video_note")
    figs: list[tuple[object, str]] = [
        (Path(p).read_bytes(), DEMO_CAPTIONS.get(Path(p).stem, Path(p).stem)) for p in figures
    ]
    extra = [Section("Time histories", figures=figs)]
    if "passenger" in videos:
        sec = video_section(
            "Video: the passenger, passive | active | both",
            folder / videos["passenger"]["file"],
            "passive | active | overlay",
            n_frames=3,
        )
        sec.paragraphs.insert(0, passenger_video_caption(videos["passenger"]))
        extra.append(sec)
    if "car" in videos:
        sec = video_section(
            "Video: the car over the road", folder / videos["car"]["file"], "the car", n_frames=2
        )
        sec.paragraphs.insert(0, car_video_caption(videos["car"]))
        extra.append(sec)
    if note:
        extra.append(Section("Videos", paragraphs=[note]))
    return ride_report(
        path,
        title=DEMO_TITLE,
        records=records,
        q0=q0,
        cushion_mass=cushion_mass,
        t_start=c["t_start"],
        static_mass=static_mass,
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


__all__ += ["car_video_caption", "demo_markdown", "demo_report", "passenger_video_caption"]
