"""Passenger validation studies of Sections 2.8-2.9 (Figs. 13-17).

* :func:`model_transmissibility` — vertical seat -> L5, L3, head (and head fore-aft) vibration
  transmissibility, from the linearized model and from small-amplitude nonlinear sine
  sweeps (Fig. 13).
* :func:`disc_frequency_responses` — non-dimensional disc-deflection responses to heave,
  cruise and pitch seat-track inputs (Figs. 15-17, Eq. 40).
* :func:`heave_impulse` — axial deflection at every level after a heave impulse (Fig. 14).
* :func:`chain_vs_curvilinear` — how our fixed-axis joint deflections differ from the
  spec's curvilinear ones (axial direction along the current CG-CG line, Eq. 4-9).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any, ClassVar

import mujoco
import numpy as np
from mujoco import rollout as mj_rollout

from ridecomfort_mj import io
from ridecomfort_mj import linearize as lin
from ridecomfort_mj import passenger as psg
from ridecomfort_mj.errors import ParameterError
from ridecomfort_mj.passenger import human_data
from ridecomfort_mj.passenger.parameters import (
    DEG,
    DISC_DIRECTIONS,
    DISCS,
    SEGMENTS,
    PassengerParameters,
)
from ridecomfort_mj.plotting import passenger as plots
from ridecomfort_mj.progress import ProgressCallback
from ridecomfort_mj.progress import check as check_progress
from ridecomfort_mj.results import Result, value
from ridecomfort_mj.settings import setting

CHANNELS = {"L5_z": "acc_L5_z", "L3_z": "acc_L3_z", "head_z": "acc_head_z", "head_x": "acc_head_x"}
"""Transmissibility channels -> sensor entries (world-frame acceleration, gravity excluded).
``head_x`` is the fore-aft head acceleration in the passenger frame (+x posterior)."""
SEAT_Z = "acc_seat_track_z"
#: Simulated time between two progress calls of the nonlinear sine runs [s] (assumed: a
#: few tenths of a second of every run per call, ~40 calls per batch, small overhead).
PROGRESS_CHUNK_S = 0.5
INPUTS = {"heave": "drive_W_s", "cruise": "drive_U_s", "pitch": "drive_omega_p"}


def default_frequencies(n: int = 80) -> np.ndarray:
    """0.5-20 Hz, logarithmic [Hz].

    Parameters
    ----------
    n : int
        Number of frequencies.

    Returns
    -------
    (n,) array
        Frequencies [Hz], a constant ratio apart.

    Examples
    --------
    >>> f = default_frequencies(3)
    >>> f.round(6).tolist()
    [0.5, 3.162278, 20.0]
    """
    return np.geomspace(0.5, 20.0, n)


def passenger_linearization(pm: psg.PassengerModel) -> lin.Linearization:
    """Continuous linearization of the passenger at equilibrium, inputs = seat-track
    velocity servos (W_s, U_s, ω_p) and the seat actuators (F_cH, F_cL, F_cT)."""
    return lin.linearize_continuous(
        pm.model,
        pm.solved_equilibrium().qpos,
        inputs=list(psg.DRIVE_ACTUATORS + psg.SEAT_ACTUATORS),
    )


def linear_transmissibility(L: lin.Linearization, freqs: np.ndarray) -> dict[str, np.ndarray]:
    """Complex acceleration transmissibility of every channel to the seat-track heave."""
    seat = lin.frequency_response(L, freqs, SEAT_Z, INPUTS["heave"])
    return {
        ch: lin.frequency_response(L, freqs, s, INPUTS["heave"]) / seat
        for ch, s in CHANNELS.items()
    }


def _fit_phasor(t: np.ndarray, y: np.ndarray, f: float) -> complex:
    """Least-squares complex amplitude of the f [Hz] component of y (with a constant)."""
    w = 2 * np.pi * f
    M = np.column_stack([np.cos(w * t), np.sin(w * t), np.ones_like(t)])
    c = np.linalg.lstsq(M, y, rcond=None)[0]
    return complex(c[0], -c[1])  # y ≈ Re{(c0 - i c1) e^{iωt}}


def nonlinear_transmissibility(
    pm: psg.PassengerModel,
    freqs: np.ndarray,
    *,
    acc_amplitude: float = 0.05,
    periods_settle: int = 6,
    periods_fit: int = 6,
    min_settle: float = 2.0,
    nthread: int | None = None,
    progress: ProgressCallback | None = None,
) -> dict[str, np.ndarray]:
    """Transmissibility from nonlinear sine runs (one per frequency, batched in rollout).

    Each run drives the seat-track heave with W_s = (a/ω) sin(ωt) behind a smooth
    one-period ramp, a = `acc_amplitude` [m/s^2] (small: deflections stay in the linear
    range), settles for ``max(min_settle, periods_settle/f)`` s and fits the steady-state
    phasors of every channel and of the seat-track acceleration over `periods_fit`
    periods.

    With `progress`, the batch is stepped in chunks of :data:`PROGRESS_CHUNK_S` simulated
    seconds, each continued from the previous chunk's last state (the same numbers as
    one call), and ``progress(steps done, steps, "sine-run steps")`` follows each chunk:
    steps are simulated time (every run advances by the same step).
    """
    progress = check_progress(progress)
    m = pm.model
    dt = m.opt.timestep
    freqs = np.asarray(freqs, float)
    settle = np.maximum(min_settle, periods_settle / freqs)
    dur = settle + periods_fit / freqs
    nstep = int(np.ceil(dur.max() / dt))
    t = dt * np.arange(nstep)
    ctrl = np.zeros((freqs.size, nstep, m.nu))
    iw = m.actuator(INPUTS["heave"]).id
    for k, f in enumerate(freqs):
        w = 2 * np.pi * f
        ramp = np.clip(t * f, 0, 1)
        ramp = 0.5 - 0.5 * np.cos(np.pi * ramp)
        ctrl[k, :, iw] = ramp * (acc_amplitude / w) * np.sin(w * t)
    data = mujoco.MjData(m)
    data.qpos[:] = pm.solved_equilibrium().qpos
    mujoco.mj_forward(m, data)
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    s0 = np.empty(mujoco.mj_stateSize(m, spec))
    mujoco.mj_getState(m, data, s0, spec)
    nthread = nthread or max(1, min(freqs.size, _cpu_count()))
    datas = [mujoco.MjData(m) for _ in range(nthread)]
    if progress is None:
        _, sens = mj_rollout.rollout(m, datas, np.tile(s0, (freqs.size, 1)), ctrl)
    else:
        chunk = max(1, round(PROGRESS_CHUNK_S / dt))
        state, parts, done = np.tile(s0, (freqs.size, 1)), [], 0
        progress(0, nstep, "sine-run steps")
        while done < nstep:
            k = min(chunk, nstep - done)
            st, se = mj_rollout.rollout(m, datas, state, ctrl[:, done : done + k])
            state, done = st[:, -1], done + k
            parts.append(se)
            progress(done, nstep, "sine-run steps")
        sens = np.concatenate(parts, axis=1)
    names = lin.sensor_names(m)
    col = {n: i for i, n in enumerate(names)}
    out = {ch: np.empty(freqs.size, complex) for ch in CHANNELS}
    for k, f in enumerate(freqs):
        sel = (t >= settle[k]) & (t < dur[k])
        ts = t[sel]
        # the drive's acceleration command a_k = (v_{k+1} - v_k)/dt is the mean over step k,
        # centred half a step after the state at which the body accelerations are sensed
        seat = _fit_phasor(ts + 0.5 * dt, sens[k, sel, col[SEAT_Z]], f)
        for ch, s in CHANNELS.items():
            out[ch][k] = _fit_phasor(ts, sens[k, sel, col[s]], f) / seat
    return out


def _cpu_count() -> int:
    import os

    return (
        len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)
    )


def peak(freqs: np.ndarray, H: np.ndarray) -> tuple[float, float]:
    """(frequency [Hz], magnitude) of the largest |H|, refined by a parabola in log f.

    Parameters
    ----------
    freqs : (n,) array
        Increasing frequencies [Hz] (> 0).
    H : (n,) array
        A frequency response (complex or magnitude; its unit is kept).

    Returns
    -------
    tuple of (float, float)
        The peak's frequency [Hz] and |H| there; the grid point itself at an end of the
        grid or where the parabola does not open downwards.

    Examples
    --------
    A single-degree-of-freedom resonance H = 1 / (1 - r^2 + 2 i zeta r), r = f / f_n, peaks
    at f_n sqrt(1 - 2 zeta^2) with |H| = 1 / (2 zeta sqrt(1 - zeta^2)): 4.950 Hz and 5.025
    for f_n = 5 Hz and zeta = 0.1, found on a 200-point grid to within 0.1 %:

    >>> import numpy as np
    >>> f = np.geomspace(1.0, 20.0, 200)
    >>> r = f / 5.0
    >>> f_peak, h_peak = peak(f, 1.0 / (1.0 - r**2 + 2j * 0.1 * r))
    >>> round(f_peak, 2), round(h_peak, 2)
    (4.95, 5.02)
    """
    mag = np.abs(H)
    i = int(np.argmax(mag))
    if 0 < i < mag.size - 1:
        x = np.log(freqs[i - 1 : i + 2])
        y = mag[i - 1 : i + 2]
        a, b, c = np.polyfit(x, y, 2)
        if a < 0:
            xv = -b / (2 * a)
            return float(np.exp(xv)), float(np.polyval([a, b, c], xv))
    return float(freqs[i]), float(mag[i])


def model_transmissibility(
    pm: psg.PassengerModel | None = None,
    *,
    freqs=None,
    n_nonlinear: int = 16,
    acc_amplitude: float = 0.05,
    progress: ProgressCallback | None = None,
) -> dict:
    """The transmissibility study: linear curves, nonlinear check points, peaks.

    Returns a JSON-ready dict with ``frequencies_hz`` and per channel ``magnitude``,
    ``phase_deg``, ``peak_frequency_hz``, ``peak_magnitude`` (linear model) and
    ``nonlinear`` {``frequencies_hz``, ``magnitude``, ``phase_deg``} plus the largest
    relative magnitude difference and phase difference between the two.
    """
    pm = pm or psg.load()
    freqs = default_frequencies() if freqs is None else np.asarray(freqs, float)
    L = passenger_linearization(pm)
    Hl = linear_transmissibility(L, freqs)
    fn = np.geomspace(freqs[0], freqs[-1], n_nonlinear)
    Hn = nonlinear_transmissibility(pm, fn, acc_amplitude=acc_amplitude, progress=progress)
    Hl_at_n = linear_transmissibility(L, fn)
    out = {
        "frequencies_hz": freqs.tolist(),
        "input": "seat-track heave acceleration",
        "nonlinear_acc_amplitude_m_s2": acc_amplitude,
    }
    for ch in CHANNELS:
        pf, pmag = peak(freqs, Hl[ch])
        rel = np.abs(np.abs(Hn[ch]) - np.abs(Hl_at_n[ch])) / np.maximum(np.abs(Hl_at_n[ch]), 1e-12)
        dph = np.degrees(np.abs(np.angle(Hn[ch] / Hl_at_n[ch])))
        out[ch] = {
            "magnitude": np.abs(Hl[ch]).tolist(),
            "phase_deg": np.degrees(np.unwrap(np.angle(Hl[ch]))).tolist(),
            "peak_frequency_hz": pf,
            "peak_magnitude": pmag,
            "nonlinear": {
                "frequencies_hz": fn.tolist(),
                "magnitude": np.abs(Hn[ch]).tolist(),
                "phase_deg": np.degrees(np.angle(Hn[ch])).tolist(),
            },
            "linear_vs_nonlinear_max_rel_magnitude_diff": float(rel.max()),
            "linear_vs_nonlinear_max_phase_diff_deg": float(dph.max()),
        }
    return out


def _state_response(A, B, C, D, freqs) -> np.ndarray:
    """Complex H(jω) = C (jωI - A)⁻¹ B + D for one input column and one output row."""
    n = A.shape[0]
    return np.array(
        [(C @ np.linalg.solve(2j * np.pi * f * np.eye(n) - A, B) + D).item() for f in freqs]
    )


def model_apparent_mass(pm: psg.PassengerModel, freqs: np.ndarray) -> dict:
    """Seated vertical apparent mass M(f) = F_z(f) / a_seat(f) of the passenger [kg].

    F_z is the vertical dynamic force the seat cushion puts into the body, Σ m_i a_z,i
    over the eight segments (Newton's second law; at β = 0 the backrest pushes
    horizontally), and a_seat the seat-track heave acceleration; both from the
    linearization at equilibrium, a_i = J_com,i q̈ (q̇ = 0 there). The body is excited
    through the hip cushion of Table 5 (a compliant seat, not ISO 5982's rigid one).
    ``normalised`` divides by the static supported mass Σ m_i (39.1 kg), so that
    |M|/m → 1 as f → 0.

    Returns ``{"magnitude_kg", "normalised", "phase_deg", "static_mass_kg"}``.
    """
    m = pm.model
    L = passenger_linearization(pm)
    A = np.asarray(L.sys.A)
    B = np.asarray(L.sys.B)
    nv = m.nv
    iu = list(L.input_names).index(INPUTS["heave"])
    data = mujoco.MjData(m)
    data.qpos[:] = pm.solved_equilibrium().qpos
    mujoco.mj_forward(m, data)
    row = np.zeros(nv)
    jacp = np.zeros((3, nv))
    mass = 0.0
    for seg in SEGMENTS:
        b = m.body(seg).id
        mujoco.mj_jacBodyCom(m, data, jacp, None, b)
        row += m.body_mass[b] * jacp[2]
        mass += float(m.body_mass[b])
    track = m.joint("seat_track_z").dofadr[0]
    F = _state_response(A, B[:, [iu]], (row @ A[nv:])[None], (row @ B[nv:, [iu]]), freqs)
    a = _state_response(A, B[:, [iu]], A[nv + track][None], B[nv + track, [iu]], freqs)
    M = F / a
    return {
        "frequencies_hz": np.asarray(freqs, float).tolist(),
        "magnitude_kg": np.abs(M).tolist(),
        "normalised": (np.abs(M) / mass).tolist(),
        "phase_deg": np.degrees(np.unwrap(np.angle(M))).tolist(),
        "static_mass_kg": mass,
    }


def modes(pm: psg.PassengerModel) -> list[dict]:
    """Damped modes of the linearized passenger (seat track held): frequency [Hz] and
    damping ratio ζ = -Re λ / |λ|, for the underdamped pairs, lowest first."""
    L = passenger_linearization(pm)
    keep = [
        i for i, n in enumerate(L.state_names) if not any(j in n for j in psg.SEAT_TRACK_JOINTS)
    ]
    A = np.asarray(L.sys.A)[np.ix_(keep, keep)]
    lam = np.linalg.eigvals(A)
    lam = lam[lam.imag > 1e-6]
    lam = lam[np.argsort(np.abs(lam))]
    return [
        {
            "frequency_hz": float(np.abs(x) / (2 * np.pi) * np.sqrt(1 - (x.real / np.abs(x)) ** 2)),
            "damping_ratio": float(-x.real / np.abs(x)),
        }
        for x in lam
    ]


def validation(pm: psg.PassengerModel, tr: dict, freqs=None) -> dict:
    """Per channel: peak frequency and |T| (from `tr`), the damping ratio of the mode
    nearest the peak; the apparent mass and its peak; the published ranges they are
    compared with (:mod:`ridecomfort_mj.passenger.human_data`) and whether they lie in them."""
    freqs = np.asarray(tr["frequencies_hz"] if freqs is None else freqs, float)
    md = modes(pm)
    out: dict[str, Any] = {"modes": md[:6]}
    for ch in CHANNELS:
        pf = tr[ch]["peak_frequency_hz"]
        near = min(md, key=lambda x: abs(x["frequency_hz"] - pf)) if md else None
        out[ch] = {
            "peak_frequency_hz": pf,
            "peak_magnitude": tr[ch]["peak_magnitude"],
            "damping_ratio": None if near is None else near["damping_ratio"],
            "mode_frequency_hz": None if near is None else near["frequency_hz"],
        }
    am = model_apparent_mass(pm, freqs)
    pf, pn = peak(freqs, np.asarray(am["normalised"]))
    am.update(peak_frequency_hz=pf, peak_normalised=pn)
    am["in_published_peak_frequency_range"] = human_data.in_range(
        pf, human_data.APPARENT_MASS_PEAK_FREQUENCY_HZ
    )
    out["apparent_mass"] = am
    out["published"] = human_data.as_dict()
    out["label"] = psg.preset_name(pm.params) or "custom parameters"
    return out


def disc_frequency_responses(
    pm: psg.PassengerModel, freqs=None, discs=("L5S1", "L4L5", "Neck")
) -> dict:
    """Non-dimensional disc-deflection responses q(s)/q_in(s) (Eq. 40, Figs. 15-17).

    q_in is the seat-track displacement (heave, cruise [m]) or pitch angle [rad]; the
    response to the velocity input times jω. Returns ``{disc_direction: {input: |H|}}``.
    """
    freqs = default_frequencies() if freqs is None else np.asarray(freqs, float)
    L = passenger_linearization(pm)
    jw = 2j * np.pi * freqs
    out = {"frequencies_hz": freqs.tolist()}
    for d in discs:
        for k in DISC_DIRECTIONS:
            out[f"{d}_{k}"] = {
                name: np.abs(jw * lin.frequency_response(L, freqs, f"q_{d}_{k}", a)).tolist()
                for name, a in INPUTS.items()
            }
    return out


def heave_impulse(
    pm: psg.PassengerModel,
    *,
    displacement: float = 1e-3,
    pulse: float = 0.01,
    duration: float = 0.6,
) -> dict:
    """Axial deflection deviation q - q0 at every level after a heave pulse (Fig. 14).

    The seat track rises by `displacement` [m] in a `pulse` [s] constant-velocity move
    (an impulse of the velocity input, of area `displacement`).
    """
    dt = pm.model.opt.timestep
    t = np.arange(0.0, duration + dt, dt)
    W = np.where((t > 0.05) & (t <= 0.05 + pulse), displacement / pulse, 0.0)
    z = np.zeros_like(t)
    run = psg.drive(pm, psg.SeatTrackInput(t, W, z, z.copy()))
    return {
        "t": run.t.tolist(),
        "displacement_m": displacement,
        "pulse_s": pulse,
        **{f"{d}_axial": (run.signals[f"{d}_axial"] - pm.q0[f"{d}_axial"]).tolist() for d in DISCS},
    }


def chain_vs_curvilinear(pm: psg.PassengerModel, run: psg.DrivenRun) -> dict:
    """Compare our joint deflections with the spec's curvilinear ones over a run.

    The spec's axial/shear deflections (Eq. 4-9, 18) integrate the relative velocity of
    the two interface points projected on the *current* CG-CG line e_a(t) and its normal;
    ours are slides along axes fixed in the lower body. For each disc, the spec's values
    are integrated from the recorded motion (midpoint rule) and compared with ours:
    returns the r.m.s. of the difference relative to the r.m.s. of the dynamic deflection.
    """
    m = pm.model
    data = mujoco.MjData(m)
    n = run.qpos.shape[0]
    res = {}
    P = {}
    for d in DISCS:
        b, t_ = (
            psg.PassengerGeometry(pm.params).discs[d].bottom,
            psg.PassengerGeometry(pm.params).discs[d].top,
        )
        P[d] = (b, t_)
    rel = {d: np.empty((n, 2)) for d in DISCS}
    ea = {d: np.empty((n, 2)) for d in DISCS}
    for i in range(n):
        data.qpos[:] = run.qpos[i]
        mujoco.mj_kinematics(m, data)
        for d, (b, t_) in P.items():
            pb = data.site(f"disc_{d}_bottom").xpos[[0, 2]]
            pt = data.site(f"disc_{d}_top").xpos[[0, 2]]
            rel[d][i] = pb - pt
            cb = data.body(b).xipos[[0, 2]] if b != "cushion" else data.body("cushion").xpos[[0, 2]]
            ct_ = data.body(t_).xipos[[0, 2]]
            v = ct_ - cb
            ea[d][i] = v / np.linalg.norm(v)
    for d in DISCS:
        dr = np.diff(rel[d], axis=0)
        e_mid = 0.5 * (ea[d][1:] + ea[d][:-1])
        e_mid /= np.linalg.norm(e_mid, axis=1, keepdims=True)
        es_mid = np.column_stack([-e_mid[:, 1], e_mid[:, 0]])
        for k, e in (("axial", e_mid), ("shear", es_mid)):
            q_spec = np.concatenate([[0.0], np.cumsum(np.sum(dr * e, axis=1))])
            ours = run.signals[f"{d}_{k}"][:n] - run.signals[f"{d}_{k}"][0]
            # run.signals are sampled during the step; qpos after it: align by one sample
            ours = np.concatenate([[0.0], ours[1:]])
            dyn = np.sqrt(np.mean((ours - ours.mean()) ** 2))
            diff = np.sqrt(np.mean((q_spec - ours) ** 2))
            res[f"{d}_{k}"] = {
                "rms_dynamic_m": float(dyn),
                "rms_difference_m": float(diff),
                "relative": float(diff / dyn) if dyn > 0 else 0.0,
            }
    return res


@dataclass(frozen=True)
class RoughRide:
    """Band-limited random seat-track excitation for model checks.

    Attributes
    ----------
    duration : float
        Length of the excitation [s].
    acc_rms_heave : float
        R.m.s. of the seat-track heave acceleration [m/s^2].
    acc_rms_cruise : float
        R.m.s. of the fore-aft (cruise) acceleration [m/s^2].
    pitch_acc_rms : float
        R.m.s. of the pitch acceleration [rad/s^2].
    band : tuple of (float, float)
        The excitation's frequency band [Hz].
    seed : int
        Seed of the random signals.
    """

    duration: float = 5.0
    acc_rms_heave: float = 1.0  # m/s^2
    acc_rms_cruise: float = 0.3  # m/s^2
    pitch_acc_rms: float = 0.3  # rad/s^2
    band: tuple[float, float] = (1.0, 20.0)  # Hz
    seed: int = 0


def rough_ride_input(spec: RoughRide = RoughRide(), dt: float = 1e-3) -> psg.SeatTrackInput:
    """Random seat-track velocities whose accelerations are band-limited white noise."""
    rng = np.random.default_rng(spec.seed)
    n = round(spec.duration / dt) + 1
    t = dt * np.arange(n)
    f = np.fft.rfftfreq(n, dt)
    band = (f >= spec.band[0]) & (f <= spec.band[1])
    out = []
    for rms in (spec.acc_rms_heave, spec.acc_rms_cruise, spec.pitch_acc_rms):
        X = np.zeros(f.size, complex)
        X[band] = rng.normal(size=band.sum()) + 1j * rng.normal(size=band.sum())
        a = np.fft.irfft(X, n)
        a *= rms / np.sqrt(np.mean(a**2))
        # velocity with zero start: integrate acceleration (band excludes DC)
        Xv = np.zeros(f.size, complex)
        Xv[band] = np.fft.rfft(a)[band] / (2j * np.pi * f[band])
        v = np.fft.irfft(Xv, n)
        ramp = np.clip(t / 0.5, 0, 1)
        out.append((0.5 - 0.5 * np.cos(np.pi * ramp)) * v)
    W, U, P = out
    return psg.SeatTrackInput(t, W, U, P)


# ---------------------------------------------------------------------------------------
# the study of ``ridecomfort transmissibility``: every part above, one result
# ---------------------------------------------------------------------------------------

#: The parts of the study: JSON file -> the result field that holds it.
PARTS = {
    "transmissibility.json": "transmissibility",
    "disc_responses.json": "disc_responses",
    "heave_impulse.json": "heave_impulse",
    "chain_vs_curvilinear.json": "chain_vs_curvilinear",
    "equilibrium.json": "equilibrium",
    "validation.json": "validation",
}

#: Share of the progress bar of each stage [%] (assumed from their usual cost: the
#: nonlinear sine runs and the rough ride are the simulations).
STAGE_SHARES = (
    ("static equilibrium", 5),
    ("nonlinear sine runs", 60),
    ("disc responses", 5),
    ("heave impulse", 10),
    ("rough ride", 20),
)


@dataclass(frozen=True, eq=False)
class TransmissibilityResult(Result):
    """The passenger validation of Sections 2.8-2.9 (``ridecomfort transmissibility``).

    ``transmissibility_study.json`` holds the six parts and the provenance once; each part
    is also written as its own file with the provenance merged in, as before
    (:data:`PARTS`: ``transmissibility.json``, ``disc_responses.json``, ...), with the
    figures ``transmissibility.png``, ``apparent_mass.png``, ``disc_responses.png`` and
    ``heave_impulse.png``.

    Each field is written under its own name in ``transmissibility_study.json`` and, merged
    with ``meta``, as the part file named in :data:`PARTS`.

    Attributes
    ----------
    transmissibility : dict
        :func:`model_transmissibility` (part file ``transmissibility.json``): per channel
        the transmissibility from the seat-track heave acceleration, ``magnitude`` [-] and
        ``phase_deg`` [deg] over ``frequencies_hz`` [Hz], linear (with ``nonlinear`` check
        points), its ``peak_frequency_hz`` [Hz] and ``peak_magnitude`` [-].
    disc_responses : dict
        :func:`disc_frequency_responses` (``disc_responses.json``): the non-dimensional
        disc-deflection responses q/q_in [-] over ``frequencies_hz`` [Hz] (Eq. 40,
        Figs. 15-17).
    heave_impulse : dict
        :func:`heave_impulse` (``heave_impulse.json``): time [s] and responses [m] to a
        seat-heave impulse.
    chain_vs_curvilinear : dict
        :func:`chain_vs_curvilinear` (``chain_vs_curvilinear.json``): the joint chain's
        disc deflections against the spec's curvilinear ones on a rough ride [m; rad].
    equilibrium : dict
        The static equilibrium (``equilibrium.json``): ``q0`` [m, rad], pad ``forces_N``
        [N], ``residual`` [N], ``stiffness_eigenvalues_min``, ``timestep_s`` [s], the
        method and preset.
    validation : dict
        :func:`validation` (``validation.json``): the peaks [Hz] and modes against the
        published data, the vertical apparent mass and its ``peak_frequency_hz`` [Hz].
    meta : dict
        The passenger record, parameters and versions (merged into every part file).
    """

    json_name: ClassVar[str] = "transmissibility_study.json"

    transmissibility: dict[str, Any] = value(
        unit="", doc=":func:`model_transmissibility`: |T| [1], phase [deg], peaks [Hz]"
    )
    disc_responses: dict[str, Any] = value(unit="", doc=":func:`disc_frequency_responses`")
    heave_impulse: dict[str, Any] = value(unit="", doc=":func:`heave_impulse`: t [s], [m]")
    chain_vs_curvilinear: dict[str, Any] = value(unit="", doc="ride and discs [m]")
    equilibrium: dict[str, Any] = value(unit="", doc="q0 [m, rad], forces_N [N], residual [N]")
    validation: dict[str, Any] = value(unit="", doc=":func:`validation`: peaks [Hz], modes")
    meta: dict[str, Any] = value(unit="", doc="passenger record, parameters, versions")

    @property
    def apparent_mass_peak_hz(self) -> float:
        """Hz: the vertical apparent mass's peak frequency."""
        return float(self.validation["apparent_mass"]["peak_frequency_hz"])

    @property
    def peaks_hz(self) -> dict[str, float]:
        """Hz: the peak frequency of the seat-heave transmissibility per channel."""
        return {ch: float(self.transmissibility[ch]["peak_frequency_hz"]) for ch in CHANNELS}

    def part(self, name: str) -> dict[str, Any]:
        """The content of part file `name` (a key of :data:`PARTS`): the part and the
        provenance."""
        return {**getattr(self, PARTS[name]), **self.meta}

    def write_files(self, folder) -> list[Path]:
        """The six part files (:data:`PARTS`)."""
        return [io.atomic_write_json(Path(folder) / name, self.part(name)) for name in PARTS]

    def plot(self, folder) -> list[Path]:
        """The apparent mass, transmissibility, disc-response and heave-impulse figures."""
        folder = Path(folder)
        figures = {
            "apparent_mass.png": plots.apparent_mass_figure(self.validation),
            "transmissibility.png": plots.transmissibility_figure(self.transmissibility),
            "disc_responses.png": plots.disc_response_figure(self.disc_responses),
            "heave_impulse.png": plots.heave_impulse_figure(self.heave_impulse),
        }
        return [io.save_figure(fig, folder / name) for name, fig in figures.items()]

    def summary(self) -> str:
        """The equilibrium, the peaks table and the apparent mass against published data."""
        eq, tr = self.equilibrium, self.transmissibility
        lines = [
            f"static equilibrium ({eq['method']}, preset {eq['preset']}): residual "
            f"{eq['residual']:.2e} N, min tangent stiffness eigenvalue "
            f"{eq['stiffness_eigenvalues_min'][0]:.1f}, step {eq['timestep_s']:g} s; static "
            f"pad forces lumbar {eq['forces_N']['backrest_lumbar']:.2f} N, thorax "
            f"{eq['forces_N']['backrest_thorax']:.2f} N",
            "",
            f"{'channel':8s} {'peak [Hz]':>10s} {'peak |T|':>9s} {'lin-vs-nonlin |T|':>18s}",
        ]
        for ch in CHANNELS:
            c = tr[ch]
            lines.append(
                f"{ch:8s} {c['peak_frequency_hz']:10.2f} {c['peak_magnitude']:9.3f} "
                f"{100 * c['linear_vs_nonlinear_max_rel_magnitude_diff']:17.2f}%"
            )
        am = self.validation["apparent_mass"]
        band = human_data.APPARENT_MASS_PEAK_FREQUENCY_HZ
        lines.append(
            f"apparent mass: peak {am['peak_frequency_hz']:.2f} Hz, |M|/m = "
            f"{am['peak_normalised']:.2f} (published peak range {band.low:g}-{band.high:g} "
            f"Hz: {'inside' if am['in_published_peak_frequency_range'] else 'outside'})"
        )
        return "\n".join(lines)


def run(
    params: PassengerParameters | None = None,
    *,
    n_nonlinear: int = 16,
    progress: ProgressCallback | None = None,
) -> TransmissibilityResult:
    """The passenger validation study of Sections 2.8-2.9: the static equilibrium, the
    transmissibility (linear and nonlinear), the disc responses, the heave impulse and
    the joint chain against the spec's curvilinear deflections on a rough ride.

    Parameters
    ----------
    params : PassengerParameters, optional
        The passenger (default: the default preset).
    n_nonlinear : int
        Nonlinear sine-run frequencies (>= 2).
    progress : callable, optional
        ``progress(done, 100, what)``: the per cent done (:data:`STAGE_SHARES`).

    Returns
    -------
    TransmissibilityResult
        What ``transmissibility_study.json`` and the part files hold (not written).

    Raises
    ------
    ParameterError
        `n_nonlinear` < 2.
    """
    if n_nonlinear < 2:
        raise ParameterError(f"--n-nonlinear must be at least 2, got {n_nonlinear}")
    progress = check_progress(progress)
    starts, acc = {}, 0
    for name, share in STAGE_SHARES:
        starts[name], acc = (acc, share), acc + share

    def stage(name: str):
        lo, share = starts[name]

        def report(done: int, total: int, what: str) -> None:
            if progress is not None:
                progress(lo + (share * done) // max(total, 1), 100, name)

        report(0, 1, name)
        return report

    params = params if params is not None else PassengerParameters()
    stage("static equilibrium")
    pm = psg.load(params)
    eq = pm.solved_equilibrium()
    tr = model_transmissibility(pm, n_nonlinear=n_nonlinear, progress=stage("nonlinear sine runs"))
    stage("disc responses")
    disc = disc_frequency_responses(pm)
    stage("heave impulse")
    imp = heave_impulse(pm)
    ride = RoughRide()
    rough = psg.drive(
        pm, rough_ride_input(ride, pm.model.opt.timestep), progress=stage("rough ride")
    )
    curv = chain_vs_curvilinear(pm, rough)
    equilibrium = {
        **psg.equilibrium_record(pm),
        "forces_N": eq.forces,
        "residual": eq.residual,
        "stiffness_eigenvalues_min": eq.stiffness_eigenvalues[:5].tolist(),
        # each seat contact on the rough ride of chain_vs_curvilinear.json
        "rough_ride_seat_contacts": psg.contact_summary(rough.signals, eq.forces),
    }
    meta = {
        **psg.passenger_record(pm),
        "parameters": io.params_dict(params),
        "versions": io.versions(),
    }
    val = validation(pm, tr)
    if progress is not None:
        progress(100, 100, "done")
    plain = io.params_dict  # JSON-ready (arrays to lists), as the files hold them
    return TransmissibilityResult(
        transmissibility=plain(tr),
        disc_responses=plain(disc),
        heave_impulse=plain(imp),
        chain_vs_curvilinear=plain({"ride": ride, "discs": curv}),
        equilibrium=plain(equilibrium),
        validation=plain(val),
        meta=plain(meta),
    )


@dataclass(frozen=True)
class TransmissibilityOptions:
    """The study's settings (each field the ``transmissibility`` option of its name; its
    doc: its setting); :meth:`run` runs :func:`run` with them.

    Examples
    --------
    >>> from ridecomfort_mj.settings import check
    >>> check(TransmissibilityOptions(n_nonlinear=1))
    Traceback (most recent call last):
    ...
    ridecomfort_mj.errors.ParameterError: n_nonlinear must be a finite number >= 2, got 1
    """

    backrest_angle_deg: float = setting(
        0.0,
        unit="deg",
        lo=-10.0,  # the range of Seat.backrest_angle (passenger.parameters)
        hi=45.0,
        doc="backrest inclination β (0 upright, positive reclined)",
    )
    n_nonlinear: int = setting(16, lo=2, doc="number of nonlinear sine-run frequencies")

    def run(
        self,
        params: PassengerParameters | None = None,
        progress: ProgressCallback | None = None,
    ) -> TransmissibilityResult:
        """:func:`run` of the passenger `params` (default: the default preset) with the
        backrest at ``backrest_angle_deg``.

        Parameters
        ----------
        params : PassengerParameters, optional
        progress : callable, optional
            As :func:`run`'s.

        Returns
        -------
        TransmissibilityResult
        """
        params = params if params is not None else PassengerParameters()
        beta = self.backrest_angle_deg * DEG
        return run(
            params.with_backrest_angle(beta), n_nonlinear=self.n_nonlinear, progress=progress
        )
