"""The evidence that chooses the default passenger (issue 19): one row per preset.

:func:`preset_evidence` measures, for one passenger, what docs/passenger.md ("Choice of
the default") weighs:

* physical consistency: each seat contact on passive one-way rides over ISO 8608 classes
  A-C and the bump (:func:`contacts_on_roads`: share of time in contact, minimum force,
  share of time the seat would pull);
* seated-human data: the vertical apparent-mass peak and the seat-to-head peaks
  (:mod:`ridecomfort_mj.studies.transmissibility`, compared in
  :mod:`ridecomfort_mj.passenger.human_data`);
* the spec's qualitative Chapter 2 statements (:func:`chapter2_statements`);
* the static pad forces (:func:`ridecomfort_mj.passenger.backrest_record`).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, ClassVar

import numpy as np

from ridecomfort_mj import control as ctl
from ridecomfort_mj import io
from ridecomfort_mj import passenger as psg
from ridecomfort_mj.errors import ParameterError
from ridecomfort_mj.passenger import human_data
from ridecomfort_mj.passenger.parameters import PassengerParameters, passenger_preset
from ridecomfort_mj.progress import ProgressCallback, Stages
from ridecomfort_mj.results import Result, value
from ridecomfort_mj.settings import check, setting
from ridecomfort_mj.studies import control as control_study
from ridecomfort_mj.studies import transmissibility as T

DEFAULT_PRESETS: tuple[str, ...] = (
    "initial_settle",
    "initial_settle_touching_lumbar",
    "initial_settle_lumbar_20N",
    "initial_settle_lumbar_40N",
    "initial_settle_lumbar_80N",
    "initial_settle_two_sided",
)
"""The presets ``study presets`` compares by default (docs/passenger.md)."""

ROADS: tuple[str, ...] = ("A", "B", "C", "bump")
"""Roads of the contact check: ISO 8608 classes A-C (seed 0) and road.py's bump."""

CHAPTER2_BAND_HZ = (1.0, 10.0)
"""Hz: "the vehicular frequency range" in which Chapter 2 ranks the discs (Section 2.9)."""

CHAPTER2_DISCS: tuple[str, ...] = ("L5S1", "L4L5", "Neck")
"""The joints Figs. 15-16 compare (Section 2.9: "the L5S1 and L4L5 lumbar discs at the
bottom and the neck at the top of the model")."""

CHAPTER2_STATEMENTS: tuple[tuple[str, str, str, str], ...] = (
    ("heave", "axial", "L4L5", "Fig. 15(a): L4L5 the highest axial transmissibility under heave"),
    ("cruise", "axial", "L5S1", "Fig. 15(b): L5S1 the higher axial under fore-aft input"),
    ("heave", "shear", "L5S1", "Fig. 15(c): L5S1 the highest shear transmissibility under heave"),
    ("cruise", "shear", "Neck", "Fig. 15(d): the neck the highest shear under fore-aft input"),
    ("pitch", "rotary", "Neck", "Fig. 16: the neck the highest rotary under pitch input"),
)
"""(input, direction, disc the spec names, where it says so) of Section 2.9."""


def disc_ranking(
    pm: psg.PassengerModel, band=CHAPTER2_BAND_HZ, n: int = 60, discs=CHAPTER2_DISCS
) -> dict:
    """Per input and direction, `discs` ordered by their largest non-dimensional
    deflection response |q/q_in| (Eq. 40) in `band` [Hz], with that largest value."""
    freqs = np.geomspace(band[0], band[1], n)
    resp = T.disc_frequency_responses(pm, freqs, discs=discs)
    out = {}
    for inp in T.INPUTS:
        for direction in ("axial", "shear", "rotary"):
            peak = {d: float(np.max(resp[f"{d}_{direction}"][inp])) for d in discs}
            order = sorted(peak, key=lambda d: peak[d], reverse=True)
            out[f"{inp}_{direction}"] = {"order": order, "peak": peak}
    return out


def chapter2_statements(ranking: dict) -> list[dict]:
    """Whether each statement of :data:`CHAPTER2_STATEMENTS` holds in `ranking`
    (:func:`disc_ranking`), with the disc that does rank first.

    Parameters
    ----------
    ranking : dict
        ``{"<input>_<direction>": {"order": [disc, ...], ...}}`` as :func:`disc_ranking`.

    Returns
    -------
    list of dict
        Per statement of Section 2.9: ``statement``, ``expected`` (the disc the spec
        names), ``highest``, ``second``, ``holds``.

    Examples
    --------
    A ranking with L4L5 first everywhere holds the one statement that names L4L5
    (Fig. 15(a)) and none of the others:

    >>> order = {"order": ["L4L5", "L5S1", "Neck"]}
    >>> keys = {f"{i}_{d}" for i, d, _, _ in CHAPTER2_STATEMENTS}
    >>> rows = chapter2_statements({k: order for k in keys})
    >>> [r["holds"] for r in rows]
    [True, False, False, False, False]
    """
    rows = []
    for inp, direction, disc, where in CHAPTER2_STATEMENTS:
        order = ranking[f"{inp}_{direction}"]["order"]
        rows.append(
            {
                "statement": where,
                "expected": disc,
                "highest": order[0],
                "second": order[1],
                "holds": order[0] == disc,
            }
        )
    return rows


def contacts_on_roads(
    pm: psg.PassengerModel,
    roads: Sequence[str] = ROADS,
    *,
    duration: float = 10.0,
    speed: float = control_study.SPEED,
    seed: int = 0,
) -> dict:
    """Each seat contact on a passive one-way ride behind the car over each road
    (:func:`ridecomfort_mj.passenger.contact_summary`), ``{road: {contact: ...}}``."""
    out = {}
    for road in roads:
        rd = control_study.ride(road, duration, speed=speed, seed=seed)
        run = ctl.run_closed_loop(ctl.one_way_plant(pm, rd.seat_track), None)
        out[road] = psg.contact_summary(run.signals, pm.solved_equilibrium().forces)
    return out


def preset_evidence(
    passenger: psg.PassengerModel | PassengerParameters | str | None = None,
    *,
    roads: Sequence[str] = ROADS,
    duration: float = 10.0,
    progress: ProgressCallback | None = None,
) -> dict:
    """One row of the default's evidence table (module docstring) for `passenger`.

    Returns
    -------
    dict
        ``preset``; ``equilibrium`` (min tangent eigenvalue, ``backrest_pads``);
        ``apparent_mass_peak_hz`` / ``_normalised`` and whether the peak lies in the
        published 4-6.5 Hz range; per channel (``L5_z``, ``L3_z``, ``head_z``, ``head_x``)
        the peak frequency [Hz] and |T| of the seat-heave transmissibility; the three
        lowest damped modes; ``chapter2`` (:func:`chapter2_statements`) and the ranking;
        ``contacts`` (:func:`contacts_on_roads`).
    """
    say = Stages(progress, 3)
    say("equilibrium and linear validation")
    if isinstance(passenger, psg.PassengerModel):
        pm = passenger
    else:
        pm = psg.load(passenger)
    freqs = T.default_frequencies(160)
    L = T.passenger_linearization(pm)
    H = T.linear_transmissibility(L, freqs)
    peaks = {}
    for ch in T.CHANNELS:
        f, mag = T.peak(freqs, H[ch])
        peaks[ch] = {"peak_frequency_hz": f, "peak_magnitude": mag}
    am = T.model_apparent_mass(pm, freqs)
    am_f, am_n = T.peak(freqs, np.asarray(am["normalised"]))
    say("disc ranking (Chapter 2)")
    ranking = disc_ranking(pm)
    say("seat contacts on the roads")
    contacts = contacts_on_roads(pm, roads, duration=duration)
    eq = pm.solved_equilibrium()
    return {
        "preset": psg.preset_name(pm.params),
        "equilibrium": {
            "min_stiffness_eigenvalue": float(eq.stiffness_eigenvalues[0]),
            "backrest_pads": psg.backrest_record(pm),
            "cushion_N": float(eq.forces["cushion"]),
        },
        "apparent_mass_peak_hz": am_f,
        "apparent_mass_peak_normalised": am_n,
        "apparent_mass_in_published_range": human_data.in_range(
            am_f, human_data.APPARENT_MASS_PEAK_FREQUENCY_HZ
        ),
        "head_z_in_elastic_seat_range": human_data.in_range(
            peaks["head_z"]["peak_frequency_hz"],
            human_data.SEAT_TO_HEAD_PEAK_FREQUENCY_ELASTIC_SEAT_HZ,
        ),
        "transmissibility_peaks": peaks,
        "modes": T.modes(pm)[:3],
        "chapter2": chapter2_statements(ranking),
        "disc_ranking": ranking,
        "contacts": contacts,
        "contact_roads": {"roads": list(roads), "duration_s": duration, "seed": 0},
    }


def evidence_table(rows: Sequence[dict]) -> str:
    """A markdown table of :func:`preset_evidence` rows (what docs/passenger.md shows)."""
    roads = ", ".join(rows[0]["contact_roads"]["roads"]) if rows else ""
    head = (
        "| preset | AM peak Hz / \\|M\\|/m | L5, L3, head z peak Hz (\\|T\\|) | head x peak Hz "
        f"(\\|T\\|) | lumbar / thorax static N | lumbar contact % {roads} | thorax "
        f"contact % {roads} | lumbar min N (B) | pull % (any pad, any road) | Ch. 2 "
        "statements held |\n|---|---|---|---|---|---|---|---|---|---|\n"
    )
    lines = []
    for r in rows:
        p = r["transmissibility_peaks"]
        pads = r["equilibrium"]["backrest_pads"]
        c = r["contacts"]

        def share(pad, c=c):
            return ", ".join(f"{100 * c[road][pad]['contact_share']:.1f}" for road in c)

        pull = max(
            100 * c[road][k]["pull_share"]
            for road in c
            for k in ("backrest_lumbar", "backrest_thorax")
        )
        min_b = f"{c['B']['backrest_lumbar']['min_force_N']:.1f}" if "B" in c else "-"
        vertical = ", ".join(
            f"{p[ch]['peak_frequency_hz']:.2f} ({p[ch]['peak_magnitude']:.2f})"
            for ch in ("L5_z", "L3_z", "head_z")
        )
        lines.append(
            f"| {r['preset']} | {r['apparent_mass_peak_hz']:.2f} / "
            f"{r['apparent_mass_peak_normalised']:.2f} | {vertical} | "
            f"{p['head_x']['peak_frequency_hz']:.2f} ({p['head_x']['peak_magnitude']:.2f}) | "
            f"{pads['lumbar']['static_force_N']:.1f} / {pads['thorax']['static_force_N']:.1f} | "
            f"{share('backrest_lumbar')} | {share('backrest_thorax')} | {min_b} | {pull:.1f} | "
            f"{sum(s['holds'] for s in r['chapter2'])}/{len(r['chapter2'])} |"
        )
    return head + "\n".join(lines) + "\n"


def passengers(
    presets: Sequence[str] = DEFAULT_PRESETS, lumbar_preloads: Sequence[str | float] = ()
) -> list[str | PassengerParameters]:
    """The passengers of the study: the `presets` by name, then the default settled
    passenger (``initial_settle``) with its lumbar support moved to each of
    `lumbar_preloads` [N] (not presets).

    Parameters
    ----------
    presets : sequence of str
        Preset names (an unknown one is a ParameterError naming the valid ones).
    lumbar_preloads : sequence of str or float
        Lumbar support preloads [N].

    Returns
    -------
    list
        Preset names and PassengerParameters, in that order.

    Examples
    --------
    >>> [getattr(p, "seat", p) for p in passengers(["initial_settle"])]
    ['initial_settle']
    """
    out: list[str | PassengerParameters] = [str(n).strip() for n in presets if str(n).strip()]
    for name in out:
        passenger_preset(str(name))  # an unknown name fails before any work
    base = passenger_preset("initial_settle")
    for text in (str(v).strip() for v in lumbar_preloads):
        if not text:
            continue
        try:
            preload = float(text)
        except ValueError:
            raise ParameterError(
                f"--lumbar-preloads: {text!r} is not a number of newtons"
            ) from None
        out.append(
            dataclasses.replace(
                base, seat=dataclasses.replace(base.seat, backrest_lumbar_preload=preload)
            )
        )
    if not out:
        raise ParameterError("--presets and --lumbar-preloads select no passenger")
    return out


@dataclass(frozen=True)
class PresetsOptions:
    """What ``study presets`` compares and for how long (each field is the option of its
    name: its doc is its setting's); :meth:`run` is :func:`run` of :meth:`passengers`.

    Examples
    --------
    >>> PresetsOptions(presets="initial_settle", lumbar_preloads="60").passengers()[0]
    'initial_settle'
    >>> PresetsOptions(duration=0.0).run()
    Traceback (most recent call last):
    ...
    ridecomfort_mj.errors.ParameterError: duration must be a finite number > 0 s, got 0.0
    """

    presets: str | None = setting(
        None,
        doc="comma-separated preset names (default: the six initial_settle variants of "
        "docs/passenger.md, studies.presets.DEFAULT_PRESETS)",
    )
    lumbar_preloads: str = setting(
        "",
        unit="N",
        metavar="N,N",
        doc="also the default settled passenger with the lumbar support moved to these "
        "preloads (not presets)",
    )
    duration: float = setting(10.0, unit="s", lo=0.0, lo_open=True, doc="simulated time per road")

    def passengers(self) -> list[str | PassengerParameters]:
        """:func:`passengers` of the comma lists (ParameterError for an unknown preset)."""
        names = DEFAULT_PRESETS if self.presets is None else self.presets.split(",")
        return passengers(names, self.lumbar_preloads.split(","))

    def run(self, progress: ProgressCallback | None = None) -> PresetsResult:
        """:func:`run` of the checked options (ParameterError before any work)."""
        check(self)
        return run(self.passengers(), duration=self.duration, progress=progress)


@dataclass(frozen=True, eq=False)
class PresetsResult(Result):
    """``presets.json``: one :func:`preset_evidence` row per passenger (units in the
    keys: ``_hz`` Hz, ``_N`` N, ``_s`` s; shares 0..1), with ``presets.md`` beside it.

    Every field is written under its own name in ``presets.json``.

    Attributes
    ----------
    rows : list of dict
        One :func:`preset_evidence` row per passenger: ``preset``, the equilibrium, the
        apparent-mass peak [Hz] and whether it lies in the published 4-6.5 Hz range, the
        seat-heave transmissibility peaks [Hz] and |T| [-], the lowest modes, the
        Chapter 2 statements (:func:`chapter2_statements`) and the seat contacts on each
        road of :data:`ROADS`.
    versions : dict
        Versions of the code and its dependencies.
    command : list of str or None
        The command line (set by the command).
    """

    json_name: ClassVar[str] = "presets.json"

    rows: list[dict[str, Any]] = value(unit="", doc="preset_evidence rows")
    versions: dict[str, Any] = value(unit="")
    command: list[str] | None = value(unit="", default=None, doc="set by the command")

    def write_files(self, folder) -> list[Path]:
        """``presets.md``: :func:`evidence_table`."""
        path = Path(folder) / "presets.md"
        io.atomic_write_bytes(path, evidence_table(self.rows).encode())
        return [path]

    def summary(self) -> str:
        """The evidence table."""
        return evidence_table(self.rows)


def run(
    passengers: Sequence[str | PassengerParameters],
    *,
    duration: float = 10.0,
    progress: ProgressCallback | None = None,
) -> PresetsResult:
    """The evidence of every passenger (:func:`preset_evidence`).

    Parameters
    ----------
    passengers : sequence of str or PassengerParameters
        As :func:`passengers` returns them.
    duration : float
        Simulated time per contact road [s] (> 0).
    progress : callable, optional
        ``progress(done, total, what)`` after each passenger.

    Returns
    -------
    PresetsResult
        What ``presets.json`` holds (not written).

    Raises
    ------
    ParameterError
        `duration` not > 0, or a passenger that cannot be loaded.
    """
    if not (duration > 0):
        raise ParameterError(f"--duration must be > 0 s, got {duration}")
    rows = []
    for i, p in enumerate(passengers):
        row = preset_evidence(p, duration=duration)
        if row["preset"] is None:
            pre = p.seat.backrest_lumbar_preload  # type: ignore[union-attr]  # not a preset
            row["preset"] = f"lumbar support {pre:g} N (no preset)"
        rows.append(row)
        if progress is not None:
            progress(i + 1, len(passengers), str(row["preset"]))
    return PresetsResult(rows=rows, versions=io.versions())
