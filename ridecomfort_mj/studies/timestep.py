"""The timestep convergence check: each model at the largest step that changes its ride
figures by less than :data:`TOLERANCE` against a step four times smaller.

A run over an ISO 8608 road is simulated at a candidate step h and at h/4 from the same
start; its figures are compared after the start transient (t >= ``t_start``):

* **car alone**: it has neither discs nor a passenger, so its figures are what it hands
  to the passenger: r.m.s. of the rear-right seat-track vertical velocity and
  acceleration (within :data:`ACC_BAND`), and of each suspension travel (dynamic parts).
  A road-to-seat-track transmissibility was tried and dropped: the rear-right road is
  one of four correlated inputs, so S_xy/S_xx is ill-conditioned at low coherence and
  changed by ~47 % of its peak between steps whose signals differ by 0.1 %;
* **scene** (RK4, car + seat + passenger): r.m.s. of every disc deflection's dynamic part
  (:data:`ridecomfort_mj.passenger.DEFLECTIONS`), of the head's vertical acceleration
  (within :data:`ACC_BAND`), and the seat-track-to-head vertical acceleration
  transmissibility over :data:`BAND`;
* **passenger alone** (RK4, driven by the rough-ride seat input): the disc r.m.s. and the
  same seat-to-head transmissibility; measured and reported only (its step is chosen by
  ``passenger.load``, which this module does not change);
* **closed loop** (:func:`closed_loop_convergence`: the passenger alone with the default LQG
  designed and sampled at each step): the passenger figures of the active seat, its ARC,
  the ARC reduction and the seat forces' r.m.s.

The change of a figure is ``|x_h - x_{h/4}| / |x_{h/4}|``; the r.m.s. figures are
compared one by one, a transmissibility by its largest difference over the band relative
to its largest value.
A model passes at h when the largest change of all its figures is below the tolerance.
"""

from __future__ import annotations

import copy
import dataclasses
from typing import Any

import mujoco
import numpy as np

from ridecomfort_mj import control, passenger, road, scene, vehicle
from ridecomfort_mj.control import closed_loop
from ridecomfort_mj.errors import DivergenceError, ParameterError
from ridecomfort_mj.metrics import arc, iso2631, spectra, weighting
from ridecomfort_mj.studies.transmissibility import RoughRide, rough_ride_input

#: Largest allowed change of a ride figure between h and h/4 [-] (issue 13).
TOLERANCE = 3e-3
#: Frequency band of the transmissibility comparison [Hz] (the ride band of ISO 2631-1's
#: weightings, where the spectra carry their energy; 0.5-20 Hz).
BAND = (0.5, 20.0)
#: Band of the acceleration r.m.s. figures [Hz]: ISO 2631-1:1997's 0.5-80 Hz range of
#: health and comfort evaluation. Without it the r.m.s. would include content up to the
#: Nyquist frequency of each step (500 Hz at 1 ms, 2 kHz at 0.25 ms: the kinks of the
#: linearly interpolated road), which differs between the two steps by construction.
ACC_BAND = (0.5, 80.0)


@dataclasses.dataclass(frozen=True)
class Convergence:
    """One model at one step: the figures at h and h/4 and the largest relative change.

    Attributes
    ----------
    model : str
        The model checked (car, scene, passenger, closed loop).
    timestep : float
        The step h checked [s].
    reference_timestep : float
        The reference step h/4 [s].
    changes : dict of str to float
        Per figure, its relative change between h and h/4 [-].
    diverged : str or None
        The DivergenceError message if a run diverged.

    :meth:`to_json` writes them as ``timestep_s``, ``reference_timestep_s``, ``changes``
    and ``diverged``, with ``worst_figure``, ``worst_change``, ``passes`` and
    ``tolerance``.

    Examples
    --------
    The step passes when its largest change is below :data:`TOLERANCE`:

    >>> c = Convergence("car", 1e-3, 2.5e-4, {"acc_z": 0.2 * TOLERANCE, "travel": 0.5 * TOLERANCE})
    >>> c.worst == ("travel", 0.5 * TOLERANCE), c.passes
    (True, True)
    >>> Convergence("car", 1e-3, 2.5e-4, {}, diverged="non-finite").worst
    ('diverged', inf)
    """

    model: str
    timestep: float  # h [s]
    reference_timestep: float  # h / 4 [s]
    changes: dict  # figure -> relative change [-]
    diverged: str | None = None  # the DivergenceError message, if a run diverged

    @property
    def worst(self) -> tuple[str, float]:
        """(figure, change) with the largest change (inf if a run diverged)."""
        if self.diverged is not None:
            return "diverged", float("inf")
        k = max(self.changes, key=lambda c: self.changes[c])
        return k, self.changes[k]

    @property
    def passes(self) -> bool:
        return self.worst[1] < TOLERANCE

    def bench_fields(self) -> dict:
        """The bench row's fields of this check (docs/speed.md): the largest change in
        percent (None if a run diverged), its figure and the reference step [s]."""
        name, worst = self.worst
        return {
            "error_vs_reference_pct": None if self.diverged else 100.0 * worst,
            "error_figure": name,
            "reference_timestep_s": self.reference_timestep,
        }

    def to_json(self) -> dict:
        name, worst = self.worst
        return {
            "model": self.model,
            "timestep_s": self.timestep,
            "reference_timestep_s": self.reference_timestep,
            "worst_figure": name,
            "worst_change": worst,
            "passes": self.passes,
            "tolerance": TOLERANCE,
            "changes": dict(self.changes),
            "diverged": self.diverged,
        }


def _rms(x: np.ndarray) -> float:
    x = np.asarray(x, float)
    return float(np.sqrt(np.mean((x - x.mean()) ** 2)))


def _band_rms(t: np.ndarray, x: np.ndarray, band=ACC_BAND) -> float:
    """R.m.s. of `x` within `band` [Hz]: the square root of its Welch PSD integrated
    (:func:`ridecomfort_mj.metrics.spectra.psd`, the one segment rule)."""
    f, pxx = spectra.psd(t, x)
    # bins by a relative tolerance: the step's rounding moves fs by ~1e-12, enough to move
    # the 0.5 Hz or the 80 Hz bin across a band edge between two runs
    sel = (f >= band[0] * (1 - 1e-9)) & (f <= band[1] * (1 + 1e-9))
    return float(np.sqrt(np.sum(pxx[sel]) * (f[1] - f[0])))


def _changes(a: dict, b: dict) -> dict:
    """Relative change of each figure; a transmissibility's is its largest difference over
    the band relative to its largest value (a relative change at a notch, e.g. the
    wheelbase filter's, would measure nothing but the notch's depth)."""
    out = {}
    for k in a:
        va, vb = np.atleast_1d(a[k]), np.atleast_1d(b[k])
        out[k] = float(np.max(np.abs(va - vb)) / max(float(np.max(np.abs(vb))), 1e-300))
    return out


_FREQS = np.linspace(BAND[0], BAND[1], 40)


def _after(t: np.ndarray, t_start: float) -> slice:
    """Samples from `t_start` on, chosen by index: ``t >= t_start`` on accumulated float
    times keeps or drops the first sample depending on the step, and one sample less
    makes Welch drop a whole segment (the first version of this check measured exactly
    that: 5-7 % "changes" of the head acceleration between runs equal to 1e-6)."""
    h = float(t[1] - t[0])
    return slice(round((t_start - t[0]) / h), len(t))


def car_figures(run: vehicle.CarRun, t_start: float) -> dict:
    """R.m.s. of the rear-right seat-track vertical velocity (the one-way passenger's
    input) and acceleration (within :data:`ACC_BAND`), and of each suspension travel."""
    sel = _after(run.t, t_start)
    t = run.t[sel]
    out = {
        "seat_track_rr_vel_z_rms": _rms(run.seat_track_vel["rr"][sel, 2]),
        "seat_track_rr_acc_z_rms": _band_rms(t, run.seat_track_acc["rr"][sel, 2]),
    }
    for i, c in enumerate(run.corners):
        out[f"suspension_travel_{c}_rms"] = _rms(run.suspension_travel[sel, i])
    return out


def passenger_figures(t: np.ndarray, sig: dict, t_start: float) -> dict:
    """Disc-deflection r.m.s., head vertical acceleration r.m.s. (within :data:`ACC_BAND`)
    and the seat-track-to-head vertical transmissibility over :data:`BAND`."""
    sel = _after(t, t_start)
    out: dict[str, Any] = {f"{k}_rms": _rms(sig[k][sel]) for k in passenger.DEFLECTIONS}
    out["head_acc_z_rms"] = _band_rms(t[sel], sig["acc_head_z"][sel])
    out["transmissibility_seat_to_head_z"] = spectra.transfer_magnitude(
        t[sel], sig["acc_seat_track_z"][sel], sig["acc_head_z"][sel], _FREQS
    )
    return out


def car_convergence(
    timestep: float,
    *,
    integrator: str = "implicitfast",
    duration: float = 6.0,
    speed: float = 25.0,
    road_class: str = "B",
    seed: int = 0,
    t_start: float = 1.0,
) -> Convergence:
    """The car alone at `timestep` and `timestep` / 4 (see the module docstring).

    Parameters
    ----------
    timestep : float
        The step h checked [s].
    integrator : str
        MuJoCo integrator of the car model.
    duration : float
        Simulated time of each run [s].
    speed : float
        Car speed [m/s].
    road_class : str
        ISO 8608 class of the road (seeded `seed`).
    seed : int
        Seed of the road.
    t_start : float
        Figures over t >= t_start [s] (skips the start transient).

    Returns
    -------
    Convergence
        The figures' relative changes between h and h/4 (:func:`car_figures`).

    See Also
    --------
    scene_convergence, passenger_convergence, closed_loop_convergence : the same check
        of the other models (same keywords where they apply).
    """
    p = vehicle.VehicleParameters()
    rd = road.iso8608(road_class, vehicle.required_road_length(speed, duration, p), seed=seed)
    figs = []
    for h in (timestep, timestep / 4):
        m = vehicle.load_model(p, scene=False, timestep=h, integrator=integrator)
        figs.append(
            car_figures(vehicle.run(rd, speed=speed, duration=duration, params=p, model=m), t_start)
        )
    return Convergence(
        f"car alone ({integrator})", timestep, timestep / 4, _changes(figs[0], figs[1])
    )


def scene_convergence(
    timestep: float,
    *,
    duration: float = 6.0,
    speed: float = 25.0,
    road_class: str = "B",
    seed: int = 0,
    t_start: float = 1.0,
    pm: passenger.PassengerModel | None = None,
) -> Convergence:
    """The ride scene at `timestep` and `timestep` / 4 (see the module docstring)."""
    pm = pm or passenger.load()
    rd = road.iso8608(road_class, vehicle.required_road_length(speed, duration), seed=seed)
    figs = []
    for h in (timestep, timestep / 4):
        sc = scene.build_scene(pm, visual=False, timestep=h)
        sr = scene.run_scene(sc, rd, speed=speed, duration=duration)
        figs.append(passenger_figures(sr.t, sr.passenger, t_start))
    return Convergence("scene (RK4)", timestep, timestep / 4, _changes(figs[0], figs[1]))


def passenger_convergence(
    timestep: float, *, duration: float = 6.0, t_start: float = 1.0, params=None
) -> Convergence:
    """The passenger alone (rough-ride seat input) at `timestep` and `timestep` / 4."""
    inp = rough_ride_input(RoughRide(duration=duration))
    figs = []
    for h in (timestep, timestep / 4):
        pm = passenger.load(params, timestep=h)
        dr = passenger.drive(pm, inp)
        figs.append(passenger_figures(dr.t, dr.signals, t_start))
    return Convergence("passenger alone (RK4)", timestep, timestep / 4, _changes(figs[0], figs[1]))


def closed_loop_convergence(
    timestep: float, *, duration: float = 6.0, t_start: float = 1.0, params=None
) -> Convergence:
    """The closed loop (passenger alone, the rough-ride seat input, the default discrete
    LQG design) at `timestep` and `timestep` / 4, each with its controller designed and
    sampled at its own step, as every closed loop of the package is.

    What changes with the step is therefore the digital controller's sample rate as well
    as the integration (docs/speed.md, "Step rule (default)"). Figures: those of
    :func:`passenger_figures` for the active seat, its ARC (Eq. 84), the ARC reduction
    against the passive seat (%, what the control study reports) and the r.m.s. of the
    three applied seat forces' dynamic parts.
    """
    inp = rough_ride_input(RoughRide(duration=duration))
    figs = []
    for h in (timestep, timestep / 4):
        pm = passenger.load(params, timestep=h)
        plant = control.one_way_plant(pm, inp)
        run = control.run_closed_loop(plant, control.design(pm))
        passive = control.run_closed_loop(plant, None)
        sel = _after(run.t, t_start)
        f = passenger_figures(run.t, run.signals, t_start)
        f["arc"] = float(run.arc())
        f["arc_reduction_pct"] = 100.0 * (1.0 - f["arc"] / float(passive.arc()))
        for i, name in enumerate(control.CONTROL_INPUTS):
            f[f"force_{name}_rms"] = _rms(run.force[sel, i])
        figs.append(f)
    return Convergence("closed loop (RK4, LQG)", timestep, timestep / 4, _changes(figs[0], figs[1]))


def convergence_table(rows: list[Convergence]) -> str:
    """Markdown table of the checks (the one in docs/speed.md).

    Parameters
    ----------
    rows : list of Convergence
        The checks.

    Returns
    -------
    str
        One line per check: model, h and h/4 [ms], the largest change [%], its figure
        (or the divergence) and whether it is below :data:`TOLERANCE` (0.3 %).

    Examples
    --------
    >>> rows = [Convergence("car alone (RK4)", 1e-3, 2.5e-4, {"acc_z": 1e-3}),
    ...         Convergence("scene (RK4)", 2e-3, 5e-4, {}, diverged="non-finite qacc")]
    >>> print(convergence_table(rows))
    | model | h [ms] | reference [ms] | largest change | figure | < 0.3 % |
    |---|---|---|---|---|---|
    | car alone (RK4) | 1 | 0.25 | 0.100 % | acc_z | yes |
    | scene (RK4) | 2 | 0.5 | diverged | non-finite qacc | no |
    """
    lines = [
        "| model | h [ms] | reference [ms] | largest change | figure | < 0.3 % |",
        "|---|---|---|---|---|---|",
    ]
    for r in rows:
        name, worst = r.worst
        change = "diverged" if r.diverged else f"{100 * worst:.3f} %"
        lines.append(
            f"| {r.model} | {1e3 * r.timestep:g} | {1e3 * r.reference_timestep:g} | "
            f"{change} | {name if not r.diverged else r.diverged} | "
            f"{'yes' if r.passes else 'no'} |"
        )
    return "\n".join(lines)


#: The rows of docs/speed.md's table: (model, integrator or stiffness set, step [s]).
DEFAULT_CHECKS = (
    ("car", "implicitfast", 1e-3),
    ("car", "implicitfast", 5e-4),
    ("car", "RK4", 1e-3),
    ("car", "RK4", 1.5e-3),
    ("scene", "modified", 1e-3),
    ("scene", "modified", 1.25e-3),
    ("scene", "modified", 1.5e-3),
    ("scene", "initial", 5e-4),
    ("scene", "initial", 1e-3),
    ("scene", "initial", 1.5e-3),
    ("passenger", "modified", 1e-3),
    ("passenger", "modified", 2e-3),
    ("passenger", "initial", 1e-3),
    ("passenger", "initial", 2e-3),
)


def default_checks(checks=DEFAULT_CHECKS, *, progress=None) -> list[Convergence]:
    """Run the checks of :data:`DEFAULT_CHECKS` (about a minute on one core)."""
    rows = []
    models = {}
    for i, (kind, variant, h) in enumerate(checks):
        if progress is not None:
            progress(i, len(checks), f"{kind} {variant} {h:g} s")
        name = (
            f"car alone ({variant})"
            if kind == "car"
            else (
                f"{'scene (RK4)' if kind == 'scene' else 'passenger alone (RK4)'}, "
                f"{variant} stiffness"
            )
        )
        try:
            if kind == "car":
                r = car_convergence(h, integrator=variant)
            else:
                params = passenger.PassengerParameters(stiffness_set=variant)
                if kind == "scene":
                    if variant not in models:
                        models[variant] = passenger.load(params)
                    r = scene_convergence(h, pm=models[variant])
                else:
                    r = passenger_convergence(h, params=params)
        except (DivergenceError, ParameterError) as exc:
            r = Convergence(
                name,
                h,
                h / 4,
                {},
                diverged=str(exc).split(":")[0] + ": " + str(exc).split(":")[-1].strip(),
            )
        rows.append(dataclasses.replace(r, model=name))
    return rows


# ---------------------------------------------------------------------------------------
# the ETD stepper of the passenger alone against RK4 at h / 8 (issue 21)
# ---------------------------------------------------------------------------------------

#: Largest allowed error of an ETD run's figures against RK4 at h / 8 [-] (issue 21).
ETD_TOLERANCE = 3e-3
#: How much finer the RK4 reference steps than the ETD run [-] (issue 21: h / 8).
ETD_REFERENCE_DIVISOR = 8
#: Excitations of the ETD check: ISO 8608 classes A-E and the bump (Sec. 5.7) through the
#: car at 25 m/s, and the backrest study's angles (Section 5.9, class A; docs/control.md).
ETD_ROADS = ("A", "B", "C", "D", "E", "bump")
ETD_BACKREST_DEG = (0.0, 10.0, 20.0, 30.0)
#: When the car reaches the bump of the ETD check [s] (after the 1 s start transient).
BUMP_AFTER = 2.0


def etd_figures(pm: passenger.PassengerModel, t, sig: dict, t_start: float) -> dict:
    """What users read of a passenger run: ARC (Eq. 84, about the static deflections),
    the r.m.s. of the 24 disc deflections' dynamic parts, and the ISO 2631-1 weighted
    r.m.s. a_w (Wk, vertical) of the seat track and the head, over t >= t_start."""
    sel = _after(t, t_start)
    tt = np.asarray(t)[sel]
    fs = 1.0 / float(tt[1] - tt[0])
    out = {"arc_eq84": arc.arc_total(tt, {k: sig[k][sel] for k in arc.ARC_TERMS_6}, pm.q0)}
    out.update({f"{k}_rms": _rms(sig[k][sel]) for k in passenger.DEFLECTIONS})
    for site in ("seat_track", "head"):
        a = weighting.apply_weighting(sig[f"acc_{site}_z"][sel], fs, "Wk")
        out[f"a_w_{site}_z"] = iso2631.weighted_rms(a)
    return out


def etd_seat_input(excitation: str, duration: float, speed: float = 25.0, seed: int = 0):
    """Seat-track input of the rear-right seat from the car alone on `excitation` (an ISO
    8608 class or "bump") at `speed` [m/s] (the one-way route of the studies). The bump
    lies :data:`BUMP_AFTER` s ahead, so that it falls after the 1 s start transient the
    figures leave out."""
    p = vehicle.VehicleParameters()
    length = vehicle.required_road_length(speed, duration, p)
    if excitation == "bump":
        pos = speed * BUMP_AFTER
        rd = road.bump(max(length, pos + 20.0), position=pos)
    else:
        rd = road.iso8608(excitation, length, seed=seed)
    car = vehicle.run(rd, speed=speed, duration=duration, params=p)
    st = scene.seat_motion(car, "rr")
    return passenger.SeatTrackInput(st.t - st.t[0], st.W_s, st.U_s, st.omega_p)


def _with_timestep(pm: passenger.PassengerModel, h: float) -> passenger.PassengerModel:
    """The same passenger (same equilibrium) stepped by RK4 at `h` [s]."""
    m = copy.deepcopy(pm.model)
    m.opt.timestep = h
    return dataclasses.replace(pm, model=m)


def check_stepper_against_reference(
    timestep: float,
    inp: passenger.SeatTrackInput,
    pm: passenger.PassengerModel,
    *,
    stepper: str = "etd",
    label: str | None = None,
    t_start: float = 1.0,
) -> Convergence:
    """The passenger stepped by `stepper` ("etd", "etd_fixed" or "rk4") at `timestep` against RK4 at
    `timestep` / 8 on `inp`, the reference sampled at the run's instants (every 8th
    sample); changes are :func:`_changes` of :func:`etd_figures` (``reference_timestep``
    holds h / 8)."""
    label = label or f"passenger alone ({stepper})"
    h_ref = timestep / ETD_REFERENCE_DIVISOR
    ref = passenger.drive(_with_timestep(pm, h_ref), inp).on_time_base(timestep)
    try:
        if stepper != "rk4":
            run = passenger.drive(pm, inp, stepper=stepper, timestep=timestep)
        else:
            run = passenger.drive(_with_timestep(pm, timestep), inp)
    except DivergenceError as exc:
        return Convergence(label, timestep, h_ref, {}, diverged=str(exc))
    n = min(len(run.t), len(ref.t))
    fa = etd_figures(pm, run.t[:n], {k: v[:n] for k, v in run.signals.items()}, t_start)
    fb = etd_figures(pm, ref.t[:n], {k: v[:n] for k, v in ref.signals.items()}, t_start)
    ch = _changes(fa, fb)
    if not all(np.isfinite(v) for v in ch.values()):
        return Convergence(label, timestep, h_ref, {}, diverged="non-finite figures")
    return Convergence(label, timestep, h_ref, ch)


def check_etd(
    timestep: float,
    inp: passenger.SeatTrackInput,
    pm: passenger.PassengerModel,
    *,
    label: str,
    t_start: float = 1.0,
    stepper: str = "etd",
) -> Convergence:
    """ETD at `timestep` against RK4 at `timestep` / 8 on `inp`
    (:func:`check_stepper_against_reference`)."""
    return check_stepper_against_reference(
        timestep, inp, pm, stepper=stepper, label=label, t_start=t_start
    )


def etd_checks(
    timesteps=(1e-3, 2e-3),
    *,
    roads=ETD_ROADS,
    backrest_deg=ETD_BACKREST_DEG,
    duration: float = 6.0,
    params=None,
    steppers=("etd", "etd_fixed"),
    progress=None,
) -> list[Convergence]:
    """Every ETD check (:func:`check_etd`): each of `roads` with the default passenger,
    and the backrest angles on class A, at each of `timesteps` [s]."""
    base = params if params is not None else passenger.passenger_preset(None)
    cases = [(f"class {r}" if r != "bump" else "bump", r, None) for r in roads]
    cases += [(f"backrest {b:g} deg, class A", "A", b) for b in backrest_deg]
    inputs: dict[Any, Any] = {}
    models: dict[Any, Any] = {}
    rows: list[Convergence] = []
    total = len(cases) * len(timesteps) * len(steppers)
    for label, rd, beta in cases:
        if rd not in inputs:
            inputs[rd] = etd_seat_input(rd, duration)
        if beta not in models:
            pp = base if beta is None else base.with_backrest_angle(np.deg2rad(beta))
            models[beta] = passenger.load(pp)
        for stepper in steppers:
            for h in timesteps:
                name = f"passenger {stepper}, {label}"
                if progress is not None:
                    progress(len(rows), total, f"{name} {1e3 * h:g} ms")
                rows.append(check_etd(h, inputs[rd], models[beta], label=name, stepper=stepper))
    return rows


# ---------------------------------------------------------------------------------------
# the closed loop (active seat, LQG) with the ETD stepper against RK4 at h / 8 (issue 21)
# ---------------------------------------------------------------------------------------

#: Excitations of the closed-loop check (classes A-D and the bump: where the passenger's
#: ETD check passes; class E fails it already without control, docs/speed.md).
CLOSED_LOOP_ROADS = ("A", "B", "C", "D", "bump")


def closed_loop_figures(pm: passenger.PassengerModel, run, t_start: float) -> dict:
    """:func:`etd_figures` of a closed-loop run plus the r.m.s. of each seat actuator's
    applied force (``force_<hip|lumbar|thorax>_rms``; active runs only) over t >= t_start."""
    out = etd_figures(pm, run.t, run.signals, t_start)
    sel = _after(run.t, t_start)
    if np.any(run.force):
        for i, lab in enumerate(control.ACTUATOR_LABELS):
            out[f"force_{lab}_rms"] = _rms(run.force[sel, i])
    return out


def substep_plant(plant: control.Plant, divisor: int) -> control.Plant:
    """`plant` stepped by `divisor` RK4 steps of h / divisor per step of h, the inputs and
    the applied force held over them (the zero-order hold of the sampled controller); the
    sensors after a step are those at its start state, as after one ``mj_step``. The
    reference of :func:`check_closed_loop_against_reference`: the same sampled-data loop
    (controller, actuator dynamics and input at h), only the plant integrated finer."""
    m_ref = copy.deepcopy(plant.model)
    m_ref.opt.timestep = plant.model.opt.timestep / divisor
    m_ref.opt.integrator = mujoco.mjtIntegrator.mjINT_RK4

    def step(m, d):
        mujoco.mj_forward(m, d)
        s = d.sensordata.copy()
        for _ in range(divisor):
            mujoco.mj_step(m_ref, d)
        d.sensordata[:] = s

    return dataclasses.replace(plant, step=step, name=f"{plant.name}, RK4 at h/{divisor}")


def check_closed_loop_against_reference(
    timestep: float,
    inp: passenger.SeatTrackInput,
    pm: passenger.PassengerModel,
    *,
    stepper: str = "etd",
    lqg=None,
    label: str | None = None,
    t_start: float = 1.0,
) -> Convergence:
    """The active seat (spec LQG) on `inp`, the plant stepped by `stepper` ("etd" or "rk4")
    at `timestep` h, against the same loop with the plant stepped by RK4 at h / 8
    (:func:`substep_plant`). The controller is `lqg` (default
    :func:`ridecomfort_mj.control.closed_loop.etd_design` at h: LQR and Kalman observer
    on the zero-order-hold model at h) in both runs, so the change measures the plant
    integration alone. Figures: :func:`closed_loop_figures` (ARC, 24 disc r.m.s., seat
    track and head a_w, the three actuator force r.m.s.)."""
    label = label or f"closed loop ({stepper})"
    h_ref = timestep / ETD_REFERENCE_DIVISOR
    pm_h = closed_loop.at_timestep(pm, timestep)
    lqg = closed_loop.etd_design(pm, timestep) if lqg is None else lqg
    plant = control.one_way_plant(pm_h, inp)
    try:
        ref = control.run_closed_loop(substep_plant(plant, ETD_REFERENCE_DIVISOR), lqg)
        run = control.run_closed_loop(plant, lqg, stepper=stepper)
    except DivergenceError as exc:  # either run: the reference may run away too (class E)
        return Convergence(label, timestep, h_ref, {}, diverged=str(exc))
    ch = _changes(closed_loop_figures(pm, run, t_start), closed_loop_figures(pm, ref, t_start))
    if not all(np.isfinite(v) for v in ch.values()):
        return Convergence(label, timestep, h_ref, {}, diverged="non-finite figures")
    return Convergence(label, timestep, h_ref, ch)


def closed_loop_checks(
    timesteps=(1e-3, 2e-3),
    *,
    roads=CLOSED_LOOP_ROADS,
    duration: float = 6.0,
    steppers=("etd",),
    params=None,
    progress=None,
) -> list[Convergence]:
    """:func:`check_closed_loop_against_reference` on each of `roads` (the car's
    rear-right seat track at 25 m/s, :func:`etd_seat_input`) at each of `timesteps` [s]
    and `steppers`, the default passenger (or `params`). Labels ``closed loop <stepper>,
    <excitation>``."""
    pm = passenger.load(params if params is not None else passenger.passenger_preset(None))
    rows: list[Convergence] = []
    total = len(roads) * len(timesteps) * len(steppers)
    for rd in roads:
        inp = etd_seat_input(rd, duration)
        name = f"class {rd}" if rd != "bump" else "bump"
        for stepper in steppers:
            for h in timesteps:
                label = f"closed loop {stepper}, {name}"
                if progress is not None:
                    progress(len(rows), total, f"{label} {1e3 * h:g} ms")
                rows.append(
                    check_closed_loop_against_reference(h, inp, pm, stepper=stepper, label=label)
                )
    return rows


def stepper_verdicts(rows: list[Convergence], tolerance: float = ETD_TOLERANCE) -> dict:
    """Pass/fail per excitation and stepper from check rows labelled ``<what> <stepper>,
    <excitation>`` (:func:`etd_checks`, :func:`closed_loop_checks`): ``{excitation:
    {"<what> <stepper> <h in ms> ms": bool}}``, True when the largest change is <=
    `tolerance` and no run diverged. Other code decides a default stepper from it: a
    stepper at a step may be the default for a kind of input only where every row passes.

    Examples
    --------
    >>> r = Convergence("closed loop etd, class A", 2e-3, 2.5e-4, {"arc_eq84": 1e-4})
    >>> stepper_verdicts([r])
    {'class A': {'closed loop etd 2 ms': True}}
    """
    out: dict = {}
    for r in rows:
        what, _, excitation = r.model.partition(", ")
        ok = r.diverged is None and r.worst[1] <= tolerance
        out.setdefault(excitation, {})[f"{what} {1e3 * r.timestep:g} ms"] = ok
    return out


def check_scene_against_reference(
    timestep: float,
    rd,
    pm: passenger.PassengerModel,
    *,
    speed: float = 25.0,
    duration: float = 6.0,
    label: str | None = None,
    t_start: float = 1.0,
) -> Convergence:
    """The scene (car + seat + passenger, RK4, native tyres) at `timestep` h against the
    scene at h / 8 on road `rd`, the reference sampled at the run's instants; changes are
    :func:`_changes` of :func:`etd_figures` of the passenger's signals (ARC, 24 disc
    r.m.s., seat-track and head a_w)."""
    label = label or "scene (rk4)"
    h_ref = timestep / ETD_REFERENCE_DIVISOR
    runs = []
    try:
        for h in (timestep, h_ref):
            sc = scene.build_scene(pm, visual=False, timestep=h)
            r = scene.run_scene(sc, rd, speed=speed, duration=duration)
            runs.append(r)
    except DivergenceError as exc:
        return Convergence(label, timestep, h_ref, {}, diverged=str(exc))
    run, ref = runs
    k = ETD_REFERENCE_DIVISOR
    n = min(len(run.t), len(ref.t) // k)
    fa = etd_figures(pm, run.t[:n], {s: v[:n] for s, v in run.passenger.items()}, t_start)
    fb = etd_figures(pm, ref.t[::k][:n], {s: v[::k][:n] for s, v in ref.passenger.items()}, t_start)
    ch = _changes(fa, fb)
    if not all(np.isfinite(v) for v in ch.values()):
        return Convergence(label, timestep, h_ref, {}, diverged="non-finite figures")
    return Convergence(label, timestep, h_ref, ch)
