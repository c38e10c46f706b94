"""Every ISO 2631-1 location of a seated person, SEAT %, and one-third-octave bands.

ISO 2631-1:1997 rates comfort at three locations of a seated person (8.2.2, Table 1 and
Annex A): the **seat pad** (supporting seat surface), the **seat back** and the **feet**,
each with its own frequency weightings and multiplying factors k:

=============  ===========================  ===========================
location       weightings x, y, z           comfort factors k_x, k_y, k_z
=============  ===========================  ===========================
seat pad       Wd, Wd, Wk (rot.: We)        1, 1, 1 (rot.: 0.63, 0.4, 0.2)
seat back      Wc, Wd, Wd                   0.8, 0.5, 0.4
feet           Wd, Wd, Wk                   0.25, 0.25, 0.4
=============  ===========================  ===========================

(:mod:`ridecomfort_mj.metrics.iso2631` holds the tables.) The point vibration total value
of each location is ISO 2631-1 Eq. 9, ``a_v = sqrt(Σ k_i² a_wi²)``; the overall value of
several locations is the root sum of squares of the point values, the combination ISO
2631-1 and BS 6841 give for two or more components (as Jang & Griffin, J. Sound Vib.
2000, "Effect of phase, frequency, magnitude and posture on discomfort associated with
differential vertical vibration at the seat and feet", summarise them; we have not the
standard's clause text to quote). The seat-
pad result is exactly :func:`ridecomfort_mj.metrics.measured.evaluate` (the
``ridecomfort metrics`` command), so both commands give one number on one record.

**SEAT** (Seat Effective Amplitude Transmissibility; van Niekerk, Pielemeier & Greenberg,
"The use of seat effective amplitude transmissibility (SEAT) values to predict dynamic
seat comfort", J. Sound Vib. 260, 867-888, 2003; the quantity ISO 10326-1 tests seats
with) is the ratio of the vibration on the seat to the vibration one would get sitting on
the floor, both with the seat-surface weighting, in percent:
``SEAT = 100 · a_w,seat / a_w,floor`` with weighted r.m.s. values, and the same ratio of
VDVs (the paper names both). Below 100 % the seat isolates.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from ridecomfort_mj.errors import ParameterError
from ridecomfort_mj.io import records
from ridecomfort_mj.metrics import iso2631, measured, octave, spectra
from ridecomfort_mj.metrics.weighting import apply_weighting

#: location -> (channel prefix, weightings, comfort factors)
LOCATIONS: Mapping[str, tuple[str, Mapping[str, str], Mapping[str, float]]] = {
    "seat_back": ("back_", iso2631.WEIGHTINGS_SEAT_BACK, iso2631.FACTORS_COMFORT_SEAT_BACK),
    "feet": ("feet_", iso2631.WEIGHTINGS_FEET, iso2631.FACTORS_COMFORT_FEET),
}
SEAT_PAD_CHANNELS = ("ax", "ay", "az", "rx", "ry", "rz")
FLOOR_PREFIX = "floor_"
#: Frequency range of the seat transmissibility curve [Hz]: the whole-body range of ISO
#: 2631-1 (0.5-80 Hz), which covers ISO 10326-1's test inputs.
TRANSFER_BAND = (0.5, 80.0)
#: Relative floor input power below which no transmissibility is given (see
#: :func:`seat_transfer_function`).
INPUT_POWER_FLOOR = 1e-6


@dataclass(frozen=True)
class LocationsEvaluation:
    """Result of :func:`evaluate_locations`.

    Attributes
    ----------
    metrics : dict
        JSON-ready: ``seat_pad`` (every metric of ``ridecomfort metrics``), ``seat_back``,
        ``feet`` (per axis a_w_rms [m/s²], vdv [m/s^1.75], mtvv [m/s²], crest factor, and
        the point a_v_comfort [m/s²]), ``overall_a_v_comfort`` [m/s²], ``seat`` (SEAT %
        per axis) and ``third_octave`` (per channel, unweighted band r.m.s. [m/s²]).
    weighted : dict
        Channel -> weighted signal [m/s² or rad/s²].
    running_rms : dict
        Channel -> (t0 [s], linear 1 s running r.m.s.).
    """

    metrics: dict
    weighted: dict[str, np.ndarray]
    running_rms: dict[str, tuple[np.ndarray, np.ndarray]]


def _axis_metrics(aw: np.ndarray, fs: float, wname: str, k: float) -> dict:
    return {
        "weighting": wname,
        "a_w_rms": iso2631.weighted_rms(aw),
        "vdv": iso2631.vdv(aw, fs),
        "mtvv": iso2631.mtvv(aw, fs, mode="linear"),
        "crest_factor": iso2631.crest_factor(aw),
        "comfort_factor_k": k,
    }


def seat_transmissibility(
    seat: Mapping[str, np.ndarray],
    floor: Mapping[str, np.ndarray],
    fs: float,
    *,
    method: str = "fft",
    f_max: float | None = None,
) -> dict:
    """SEAT % per translational axis present in both (module docstring).

    Both signals get the seat-surface weighting of the axis (Wd for x, y; Wk for z).
    Returns ``{"x": {"seat_rms_percent", "seat_vdv_percent", "weighting",
    "transmissibility"}, ...}``, the last the seat/floor transfer function of the
    unweighted signals (:func:`seat_transfer_function`).
    """
    out = {}
    for c in ("ax", "ay", "az"):
        if c not in seat or FLOOR_PREFIX + c not in floor:
            continue
        w = iso2631.WEIGHTINGS_SEAT_SURFACE[c[1]]
        s = apply_weighting(seat[c], fs, w, method=method, f_max=f_max)
        f = apply_weighting(floor[FLOOR_PREFIX + c], fs, w, method=method, f_max=f_max)
        rf, vf = iso2631.weighted_rms(f), iso2631.vdv(f, fs)
        out[c[1]] = {
            "weighting": w,
            "seat_rms_percent": 100.0 * iso2631.weighted_rms(s) / rf if rf > 0 else None,
            "seat_vdv_percent": 100.0 * iso2631.vdv(s, fs) / vf if vf > 0 else None,
            "transmissibility": seat_transfer_function(seat[c], floor[FLOOR_PREFIX + c], fs)
            if rf > 0
            else None,
        }
    return out


def seat_transfer_function(seat, floor, fs: float, band=TRANSFER_BAND) -> dict:
    """Seat transmissibility |H1(f)| = |G_floor,seat| / G_floor,floor (ISO 10326-1 style).

    Parameters
    ----------
    seat, floor : array_like, shape (n,)
        Seat-pad and floor (seat base, platform) accelerations of one axis [m/s²].
    fs : float
        Sampling rate [Hz].
    band : (float, float)
        Frequencies kept [Hz].

    Returns
    -------
    dict
        ``f_hz``, ``gain`` [-], ``coherence`` [-] (Welch, :mod:`~.spectra`), and the
        resonance ``peak_hz``, ``peak_gain`` among points with coherence >= 0.8 (assumed:
        below it the floor input does not explain the seat response).
    """
    t = np.arange(np.size(floor)) / fs
    f, gxx, gxy, coh = spectra.cross_spectra(t, floor, seat)
    keep = (f >= band[0]) & (f <= band[1])
    f, gxx, gxy, coh = f[keep], gxx[keep], gxy[keep], coh[keep]
    # no floor input at a frequency, no ratio there (None): below 1e-6 of the peak input
    # power (assumed: 60 dB down, the ratio is rounding noise over rounding noise)
    live = gxx > INPUT_POWER_FLOOR * (gxx.max() if gxx.size else 0.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        h = np.where(live, np.abs(gxy) / gxx, np.nan)
    coh = np.where(live, coh, np.nan)
    good = live & (np.nan_to_num(coh) >= 0.8)
    k = int(np.argmax(np.where(good, h, -np.inf))) if good.any() else None
    return {
        "f_hz": f.tolist(),
        "gain": [None if not np.isfinite(v) else float(v) for v in h],
        "coherence": [None if not np.isfinite(v) else float(v) for v in coh],
        "peak_hz": float(f[k]) if k is not None else None,
        "peak_gain": float(h[k]) if k is not None else None,
        "estimate": "H1 = |G_xy| / G_xx, x floor, y seat; Welch, Hann, 50 % overlap",
    }


def evaluate_locations(
    t,
    channels: Mapping[str, np.ndarray],
    *,
    exposure_duration: float = measured.DEFAULT_EXPOSURE_DURATION,
    method: str = "fft",
    f_max: float | None = None,
    bands=octave.WHOLE_BODY_BANDS,
    spinal_history: Mapping | None = None,
) -> LocationsEvaluation:
    """Rate a record at every location it has (logical names of :mod:`ridecomfort_mj.io.records`).

    Parameters
    ----------
    t : array_like, shape (n,)
        Uniform time base [s].
    channels : mapping
        Logical name -> samples [m/s² or rad/s²]: seat pad ``ax``..``rz``, ``back_a*``,
        ``feet_a*``, ``floor_a*`` (the floor is rated for SEAT %, not as a location).
    exposure_duration, method, f_max, spinal_history
        As :func:`ridecomfort_mj.metrics.measured.evaluate`.
    bands : iterable of int
        One-third-octave band indices (:mod:`~ridecomfort_mj.metrics.octave`).

    Raises
    ------
    ParameterError
        No seat-pad, seat-back or feet channel; a channel not of the time base's shape.
    """
    t = np.asarray(t, dtype=float)
    fs = records.sampling_rate(t)
    if t.size / fs < measured.MIN_DURATION * (1 - 1e-9):  # 1e-9: rounding of the time stamps
        raise ParameterError(
            f"record is {t.size / fs:g} s long ({t.size} samples); at least "
            f"{measured.MIN_DURATION:g} s is needed (ISO 2631-1 running r.m.s., tau = 1 s)"
        )
    for c, v in channels.items():
        if np.shape(v) != t.shape:
            raise ParameterError(f"channel {c!r} has shape {np.shape(v)}, time base {t.shape}")
    seat = {c: channels[c] for c in SEAT_PAD_CHANNELS if c in channels}
    has_loc = {
        name: any(prefix + a in channels for a in ("ax", "ay", "az"))
        for name, (prefix, _, _) in LOCATIONS.items()
    }
    if not any(c in seat for c in ("ax", "ay", "az")) and not any(has_loc.values()):
        raise ParameterError(
            "no location to rate: give seat-pad (ax, ay, az), seat-back "
            "(back_ax, ...) or feet (feet_ax, ...) channels (for a rigid seat, "
            "map the seat-track column to az as well as floor_az)"
        )
    metrics: dict = {}
    weighted: dict[str, np.ndarray] = {}
    running: dict[str, tuple[np.ndarray, np.ndarray]] = {}
    point_values: dict[str, float] = {}
    if any(c in seat for c in ("ax", "ay", "az")):
        ev = measured.evaluate(
            t,
            seat,
            exposure_duration=exposure_duration,
            method=method,
            f_max=f_max,
            spinal_history=spinal_history,
        )
        metrics["seat_pad"] = ev.metrics
        weighted.update(ev.weighted)
        running.update(ev.running_rms)
        point_values["seat_pad"] = ev.metrics["a_v_comfort"]
    for name, (prefix, weightings, factors) in LOCATIONS.items():
        if not has_loc[name]:
            continue
        per_axis, rms = {}, {}
        for a in ("x", "y", "z"):
            c = f"{prefix}a{a}"
            if c not in channels:
                continue
            aw = apply_weighting(
                np.asarray(channels[c], float), fs, weightings[a], method=method, f_max=f_max
            )
            weighted[c] = aw
            running[c] = iso2631.running_rms(aw, fs)
            per_axis[a] = _axis_metrics(aw, fs, weightings[a], factors[a])
            rms[a] = per_axis[a]["a_w_rms"]
        a_v = iso2631.vibration_total_value(rms, factors)
        metrics[name] = {
            "per_axis": per_axis,
            "a_v_comfort": a_v,
            "comfort_reaction": iso2631.comfort_reactions(a_v),
        }
        point_values[name] = a_v
    overall = math.sqrt(sum(v * v for v in point_values.values()))
    metrics["overall_a_v_comfort"] = overall
    metrics["overall_comfort_reaction"] = iso2631.comfort_reactions(overall)
    metrics["point_a_v_comfort"] = point_values
    floor = {c: channels[c] for c in channels if c.startswith(FLOOR_PREFIX)}
    metrics["seat"] = (
        seat_transmissibility(seat, floor, fs, method=method, f_max=f_max) if floor else {}
    )
    metrics["third_octave"] = {
        c: octave.third_octave_rms(np.asarray(v, float), fs, bands)
        for c, v in channels.items()
        if not c.rsplit("_", 1)[-1].startswith("r")
    }
    metrics["record"] = {
        "fs_hz": fs,
        "duration_s": t.size / fs,
        "n_samples": int(t.size),
        "channels": sorted(channels),
        "weighting_method": method,
        "f_max_hz": f_max,
        "exposure_duration_s": exposure_duration,
    }
    return LocationsEvaluation(metrics=metrics, weighted=weighted, running_rms=running)
