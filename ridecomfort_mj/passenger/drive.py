"""Driven runs of the passenger on a prescribed seat-track motion (Section 2.2), and its named
signals."""

from __future__ import annotations

import csv
import io
import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import mujoco
import numpy as np
from mujoco import rollout as mj_rollout

from ridecomfort_mj.errors import DivergenceError, ParameterError
from ridecomfort_mj.io import inputs
from ridecomfort_mj.io.runfile import SavedRun, dataclass_from_dict, save_run
from ridecomfort_mj.metrics.arc import ARC_TERMS_6
from ridecomfort_mj.passenger import etd
from ridecomfort_mj.passenger import native as etd_native
from ridecomfort_mj.passenger.etd import check_stepper
from ridecomfort_mj.passenger.model import (
    DRIVE_ACTUATORS,
    SEAT_ACTUATORS,
    SEAT_TRACK_JOINTS,
    PassengerModel,
    dof_addresses,
    rest_length,
)
from ridecomfort_mj.passenger.parameters import (
    BACKRESTS,
    DISC_DIRECTIONS,
    DISCS,
    LEGACY_PRESET,
    MUSCLES,
    SEGMENTS,
    PassengerParameters,
    passenger_preset,
    preset_name,
)
from ridecomfort_mj.progress import ProgressCallback
from ridecomfort_mj.progress import check as check_progress
from ridecomfort_mj.simcheck import check_warnings

# ---------------------------------------------------------------------------------------
# driven runs
# ---------------------------------------------------------------------------------------


@dataclass(frozen=True)
class SeatTrackInput:
    """Seat-track velocity time series [s, m/s, m/s, rad/s] (Section 2.2).

    ``W_s`` heave (up), ``U_s`` cruise (forward, = passenger -x), ``omega_p`` pitch rate
    (positive nose-down, ISO 8855 pitch about the vehicle's left axis).

    Attributes
    ----------
    t : numpy.ndarray, shape (n,)
        Time [s], strictly increasing, n >= 2.
    W_s : numpy.ndarray, shape (n,)
        Heave velocity, up positive [m/s].
    U_s : numpy.ndarray, shape (n,)
        Cruise velocity, forward positive [m/s].
    omega_p : numpy.ndarray, shape (n,)
        Pitch rate, nose-down positive [rad/s].

    Raises
    ------
    ParameterError
        For a `t` that is not 1-D of >= 2 finite, strictly increasing samples, or a series
        of another shape or with NaN/inf.

    Examples
    --------
    >>> import numpy as np
    >>> from ridecomfort_mj.passenger.drive import SeatTrackInput
    >>> u = SeatTrackInput(np.array([0.0, 0.5, 1.0]), [0.0, 0.1, 0.0], np.zeros(3), np.zeros(3))
    >>> float(u.W_s.max())
    0.1
    >>> SeatTrackInput(np.array([0.0, 1.0, 1.0]), np.zeros(3), np.zeros(3), np.zeros(3))
    Traceback (most recent call last):
    ...
    ridecomfort_mj.errors.ParameterError: t must be strictly increasing (first violation at index 2)
    """

    t: np.ndarray
    W_s: np.ndarray
    U_s: np.ndarray
    omega_p: np.ndarray

    def __post_init__(self):
        t = np.asarray(self.t, dtype=float)
        if t.ndim != 1 or t.size < 2:
            raise ParameterError(
                f"t must be a 1-D array of at least 2 samples, got shape {t.shape}"
            )
        if not np.all(np.isfinite(t)):
            raise ParameterError(
                f"t contains NaN or inf at index {int(np.flatnonzero(~np.isfinite(t))[0])}"
            )
        if np.any(np.diff(t) <= 0):
            raise ParameterError(
                f"t must be strictly increasing (first violation at index "
                f"{int(np.flatnonzero(np.diff(t) <= 0)[0]) + 1})"
            )
        object.__setattr__(self, "t", t)
        for name in ("W_s", "U_s", "omega_p"):
            v = np.asarray(getattr(self, name), dtype=float)
            if v.shape != t.shape:
                raise ParameterError(
                    f"{name} has shape {v.shape}, but t has shape {t.shape}: "
                    "every input needs one value per time sample"
                )
            bad = np.flatnonzero(~np.isfinite(v))
            if bad.size:
                raise ParameterError(
                    f"{name} contains NaN or inf at index {int(bad[0])} (t = {t[bad[0]]:.6g} s)"
                )
            object.__setattr__(self, name, v)

    @classmethod
    def zeros(cls, duration: float, dt: float = 1e-3) -> SeatTrackInput:
        """A seat track at rest for `duration` [s] sampled every `dt` [s].

        Parameters
        ----------
        duration : float
            [s], the last sample is at `duration`.
        dt : float
            Sampling interval [s].

        Returns
        -------
        SeatTrackInput
            All three velocities zero.

        Examples
        --------
        One second at 1 ms: 1001 samples, 0 to 1 s:

        >>> from ridecomfort_mj.passenger.drive import SeatTrackInput
        >>> u = SeatTrackInput.zeros(1.0)
        >>> u.t.size, float(u.t[-1]), float(abs(u.W_s).max())
        (1001, 1.0, 0.0)
        """
        t = np.arange(0.0, duration + 0.5 * dt, dt)
        z = np.zeros_like(t)
        return cls(t, z, z.copy(), z.copy())

    @classmethod
    def from_csv(cls, path: str | Path) -> SeatTrackInput:
        """Read a CSV with header ``t, W_s, U_s, omega_p`` (SI units); see
        :func:`read_seat_track_csv`.

        Parameters
        ----------
        path : str or pathlib.Path
            The CSV file.

        Returns
        -------
        SeatTrackInput
        """
        return read_seat_track_csv(path)


SEAT_TRACK_COLUMNS = ("t", "W_s", "U_s", "omega_p")


def read_seat_track_csv(path: str | Path) -> SeatTrackInput:
    """Read seat-track velocities from a CSV file with columns ``t, W_s, U_s, omega_p``.

    Parameters
    ----------
    path : str or pathlib.Path
        CSV with a header naming at least ``t`` [s], ``W_s``, ``U_s`` [m/s] and
        ``omega_p`` [rad/s] (any order; other columns are ignored; blank lines skipped).

    Returns
    -------
    SeatTrackInput

    Raises
    ------
    ParameterError
        Naming the file, line and column, for an empty file, missing columns, unparsable
        or non-finite values and fewer than 2 rows (and as :class:`SeatTrackInput`).

    Examples
    --------
    >>> import pathlib, tempfile
    >>> from ridecomfort_mj.passenger.drive import read_seat_track_csv
    >>> tmp = tempfile.TemporaryDirectory()
    >>> path = pathlib.Path(tmp.name) / "track.csv"
    >>> _ = path.write_text("t,W_s,U_s,omega_p\\n0,0,20,0\\n0.001,0.01,20,0\\n")
    >>> u = read_seat_track_csv(path)
    >>> u.t.tolist(), u.W_s.tolist(), u.U_s.tolist()
    ([0.0, 0.001], [0.0, 0.01], [20.0, 20.0])
    >>> _ = path.write_text("t,W_s,U_s\\n0,0,0\\n")
    >>> read_seat_track_csv(path)
    Traceback (most recent call last):
    ...
    ridecomfort_mj.errors.ParameterError: ...track.csv: missing column(s) omega_p; ...
    >>> tmp.cleanup()
    """
    path = Path(path)
    with io.StringIO(inputs.read_text(path, "seat-track CSV"), newline="") as fh:
        reader = csv.reader(fh)
        try:
            header = [h.strip() for h in next(reader)]
        except StopIteration:
            raise ParameterError(
                f"{path}: the file is empty; expected a header {','.join(SEAT_TRACK_COLUMNS)}"
            ) from None
        missing = [c for c in SEAT_TRACK_COLUMNS if c not in header]
        if missing:
            raise ParameterError(
                f"{path}: missing column(s) {', '.join(missing)}; the header must "
                f"hold {', '.join(SEAT_TRACK_COLUMNS)} (found {', '.join(header)})"
            )
        idx = [header.index(c) for c in SEAT_TRACK_COLUMNS]
        rows = []
        for lineno, row in enumerate(reader, start=2):
            if not row or all(not c.strip() for c in row):
                continue
            vals = []
            for c, i in zip(SEAT_TRACK_COLUMNS, idx):
                try:
                    v = float(row[i])
                except (IndexError, ValueError):
                    raise ParameterError(
                        f"{path}, line {lineno}: column {c!r} is not a number "
                        f"({row[i] if i < len(row) else 'missing'!r})"
                    ) from None
                if not math.isfinite(v):
                    raise ParameterError(f"{path}, line {lineno}: column {c!r} is {v}")
                vals.append(v)
            rows.append(vals)
    if len(rows) < 2:
        raise ParameterError(f"{path}: needs at least 2 data rows, found {len(rows)}")
    a = np.array(rows)
    return SeatTrackInput(a[:, 0], a[:, 1], a[:, 2], a[:, 3])


@dataclass(frozen=True)
class DrivenRun:
    """Recorded signals of a driven run; every signal is sampled at ``t`` [s].

    ``signals`` keys: the 24 disc deflections (``L5S1_axial``... [m, rad]); ``cushion``,
    ``backrest_lumbar``, ``backrest_thorax`` (seat compliance compression [m]); muscle
    stretches ``multifidus_L5``... [m]; forces ``force_<element>`` [N] (muscle tension,
    seat push, actuator force); accelerations ``acc_<site>_{x,z}`` [m/s^2] in the world
    (passenger) frame without gravity at the seat track, cushion, L5, L3, head;
    ``seat_track_{x,z,pitch}`` positions and ``W_s``, ``U_s``, ``omega_p`` realised
    seat-track velocities.

    Attributes
    ----------
    t : numpy.ndarray, shape (n,)
        Sample times [s] (signals of step k at the state before it).
    signals : dict of str to numpy.ndarray
        The named signals above, each shape (n,).
    qpos : numpy.ndarray, shape (n, nq)
        State after each step [m, rad].
    qvel : numpy.ndarray, shape (n, nv)
        Velocities after each step [m/s, rad/s].
    timestep : float
        The step [s].
    stepper : {"rk4", "etd", "etd_fixed"}
        Which stepper made the run.
    """

    t: np.ndarray
    signals: dict[str, np.ndarray]
    qpos: np.ndarray  # (n, nq)
    qvel: np.ndarray  # (n, nv)
    timestep: float
    stepper: str = "rk4"  # "rk4", "etd" or "etd_fixed" (drive's `stepper`)

    def deflection(self, name: str) -> np.ndarray:
        """Deflection history of element `name` [m or rad].

        Parameters
        ----------
        name : str
            A key of :attr:`signals` (e.g. ``"L5S1_axial"``).

        Returns
        -------
        numpy.ndarray, shape (n,)
        """
        return self.signals[name]

    def on_time_base(self, dt: float) -> DrivenRun:
        """The same run sampled every `dt` [s] (every k-th sample, k = dt / timestep).

        A passenger stepped finer than a car recorded at 1 ms (e.g. 0.5 ms: the initial
        stiffness set with ``step_rule="margin"``): this puts both on the car's samples
        without interpolation.

        Parameters
        ----------
        dt : float
            The new sampling interval [s], a whole multiple of :attr:`timestep`.

        Returns
        -------
        DrivenRun
            `self` if ``dt == timestep``, else every k-th sample with ``timestep = dt``.

        Raises
        ------
        ParameterError
            Unless `dt` is a whole multiple (>= 1) of the run's timestep.

        Examples
        --------
        A 0.5 ms run put on a 1 ms base keeps every second sample:

        >>> import numpy as np
        >>> from ridecomfort_mj.passenger.drive import DrivenRun
        >>> t = np.arange(5) * 5e-4
        >>> run = DrivenRun(t, {"L5S1_axial": 2 * t}, np.zeros((5, 1)), np.zeros((5, 1)), 5e-4)
        >>> slow = run.on_time_base(1e-3)
        >>> slow.t.tolist(), slow.timestep
        ([0.0, 0.001, 0.002], 0.001)
        >>> run.on_time_base(7.5e-4)
        Traceback (most recent call last):
        ...
        ridecomfort_mj.errors.ParameterError: time base 0.00075 s is not a whole multiple ...
        """
        k = dt / self.timestep
        if not (k >= 1 and abs(k - round(k)) < 1e-9):
            raise ParameterError(
                f"time base {dt:g} s is not a whole multiple of the run's "
                f"timestep {self.timestep:g} s"
            )
        k = round(k)
        if k == 1:
            return self
        return DrivenRun(
            t=self.t[::k],
            signals={n: v[::k] for n, v in self.signals.items()},
            qpos=self.qpos[::k],
            qvel=self.qvel[::k],
            timestep=self.timestep * k,
            stepper=self.stepper,
        )


def control_sequence(
    pm: PassengerModel,
    inp: SeatTrackInput,
    t_sim: np.ndarray,
    seat_forces: np.ndarray | None,
    dt: float | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Per-step ctrl and the initial seat-track velocity (steps of `dt`, default the
    model's timestep).

    The drives take accelerations: a_k = (v(t_k + dt) - v(t_k)) / dt, which MuJoCo's
    RK4 step (constant acceleration over the step) turns back into exactly v(t_k + dt);
    so does the ETD step (exact for a constant acceleration).

    Parameters
    ----------
    pm : PassengerModel
        The passenger (its actuators ``drive_U_s``, ``drive_W_s``, ``drive_omega_p`` and
        F_cH, F_cL, F_cT are set).
    inp : SeatTrackInput
        Seat-track velocities, interpolated linearly to the steps.
    t_sim : numpy.ndarray, shape (n,)
        Step start times [s].
    seat_forces : numpy.ndarray, shape (n, 3), optional
        F_cH, F_cL, F_cT [N] per step (+ pushes the body away from the seat).
    dt : float, optional
        Step [s]; default the model's timestep.

    Returns
    -------
    ctrl : numpy.ndarray, shape (n, nu)
        Per-step controls: drive accelerations [m/s^2, rad/s^2] and seat forces [N].
    v0 : numpy.ndarray, shape (3,)
        Initial (U_s, W_s, omega_p) [m/s, m/s, rad/s].

    Raises
    ------
    ParameterError
        If `seat_forces` is not of shape (n, 3).

    Examples
    --------
    A heave velocity ramp of 0.1 m/s per second is a constant 0.1 m/s^2 heave acceleration
    at every step; the cruise drive starts at its 20 m/s and does not accelerate:

    >>> import numpy as np
    >>> from ridecomfort_mj.passenger import PassengerParameters
    >>> from ridecomfort_mj.passenger.equilibrium import settle_preload
    >>> from ridecomfort_mj.passenger.mjcf import build_passenger_spec
    >>> from ridecomfort_mj.passenger.model import PassengerModel
    >>> p = PassengerParameters()
    >>> pre = settle_preload(p)
    >>> pm = PassengerModel(build_passenger_spec(p, preload=pre).compile(), p, None, pre)
    >>> from ridecomfort_mj.passenger.drive import SeatTrackInput, control_sequence
    >>> inp = SeatTrackInput([0.0, 1.0], [0.0, 0.1], [20.0, 20.0], [0.0, 0.0])
    >>> ctrl, v0 = control_sequence(pm, inp, np.arange(0.0, 0.01, 1e-3), None)
    >>> ctrl[:, pm.model.actuator("drive_W_s").id].round(12).tolist() == [0.1] * 10
    True
    >>> v0.tolist(), float(abs(ctrl[:, pm.model.actuator("drive_U_s").id]).max())
    ([20.0, 0.0, 0.0], 0.0)
    """
    m = pm.model
    dt = m.opt.timestep if dt is None else dt
    ctrl = np.zeros((t_sim.size, m.nu))
    t_next = np.append(t_sim, t_sim[-1] + dt)
    v0 = np.zeros(3)
    for k, (aname, series) in enumerate(zip(DRIVE_ACTUATORS, (inp.U_s, inp.W_s, inp.omega_p))):
        v = np.interp(t_next, inp.t, series)
        ctrl[:, m.actuator(aname).id] = np.diff(v) / dt
        v0[k] = v[0]
    if seat_forces is not None:
        seat_forces = np.asarray(seat_forces, float)
        if seat_forces.shape != (t_sim.size, 3):
            raise ParameterError(
                f"seat_forces must have shape ({t_sim.size}, 3) [N] for "
                f"F_cH, F_cL, F_cT, got {seat_forces.shape}"
            )
        for k, aname in enumerate(SEAT_ACTUATORS):
            ctrl[:, m.actuator(aname).id] = seat_forces[:, k]
    return ctrl, v0


#: Steps between two progress calls of :func:`drive` (10 x the library's STEP_INTERVAL:
#: rollout runs in C, a call per few thousand steps costs nothing).
DRIVE_PROGRESS_STEPS = 5000


def drive(
    pm: PassengerModel,
    inp: SeatTrackInput,
    *,
    seat_forces: np.ndarray | None = None,
    initial_qpos: np.ndarray | None = None,
    progress: ProgressCallback | None = None,
    stepper: str = "rk4",
    timestep: float | None = None,
    native: bool | None = None,
) -> DrivenRun:
    """Drive the seat track with velocity time series and record named signals.

    The inputs are linearly interpolated to the step over ``[t[0], t[-1]]`` and imposed
    on the heavy seat track through its acceleration. The run starts at the static
    equilibrium (or `initial_qpos`) moving rigidly with the initial seat-track velocity.

    Parameters
    ----------
    pm : PassengerModel
    inp : SeatTrackInput
    seat_forces : (n_steps, 3) array, optional
        Open-loop actuator forces F_cH, F_cL, F_cT [N] per simulation step.
    progress : callable, optional
        ``progress(steps done, steps, "passenger steps")`` every
        :data:`ridecomfort_mj.progress.STEP_INTERVAL` x 10 steps; the run is then stepped
        in chunks, each continued from the last state (the same numbers as one call).
    stepper : {"rk4", "etd", "etd_fixed"}
        ``"rk4"`` (default): the model's integrator (RK4) through
        :func:`mujoco.rollout.rollout` (C loop, no Python per step). ``"etd"``: the
        exponential-Euler stepper of :mod:`ridecomfort_mj.passenger.etd` (one
        ``mj_forward`` per step; linear propagator at the start state, one per engagement
        pattern of the one-sided elements; docs/speed.md). ``"etd_fixed"``: the same with
        the one propagator of the start state's pattern (the runner-up: 1-30 % off on
        classes C-E). The signals have the same names, layout and sampling either way.
    timestep : float, optional
        [s] the step; default the model's. Only with the ETD steppers (RK4 steps at the
        model's timestep, which :func:`load` checks against its stability limit).
    native : bool, optional
        ETD only: the C loop (``passenger/native/etd.c``, bit-identical to the NumPy one)
        when True, the NumPy loop when False; None (default): C when it builds.
    initial_qpos : numpy.ndarray, shape (nq,), optional
        Start state [m, rad]; default the static equilibrium.

    Returns
    -------
    DrivenRun
        One sample per step over ``[t[0], t[-1])``.

    Raises
    ------
    ParameterError
        For an unknown stepper, a `timestep` with RK4 or a non-positive one, or bad
        `seat_forces`.
    DivergenceError
        If the state turns non-finite.

    Notes
    -----
    No example here: a drive of the settled passenger needs :func:`load` (> 1 s).
    """
    progress = check_progress(progress)
    m = pm.model
    check_stepper(stepper)
    if timestep is not None and stepper == "rk4":
        raise ParameterError(
            "timestep is only for the ETD steppers; RK4 steps at the model's timestep "
            "(passenger.load(..., timestep=...))"
        )
    dt = m.opt.timestep if timestep is None else float(timestep)
    if not (math.isfinite(dt) and dt > 0):
        raise ParameterError(f"timestep must be a positive number of seconds, got {timestep}")
    n = round((inp.t[-1] - inp.t[0]) / dt)
    if n < 1:
        raise ParameterError(
            f"the input spans {inp.t[-1] - inp.t[0]:.3g} s, shorter than one timestep ({dt} s)"
        )
    t_sim = inp.t[0] + dt * np.arange(n)
    ctrl, v0 = control_sequence(pm, inp, t_sim, seat_forces, dt)
    data = mujoco.MjData(m)
    data.qpos[:] = (
        pm.equilibrium.qpos
        if initial_qpos is None and pm.equilibrium
        else (initial_qpos if initial_qpos is not None else m.qpos0)
    )
    data.qvel[:] = 0
    data.qvel[dof_addresses(m, SEAT_TRACK_JOINTS)] = v0  # the whole passenger moves with the track
    data.ctrl[:] = ctrl[0]
    mujoco.mj_forward(m, data)
    if stepper != "rk4":
        q_lin = data.qpos.copy()
        P = etd.Propagators(m, q_lin, dt) if stepper == "etd" else etd.propagator(m, q_lin, dt)
        if progress is not None:
            progress(0, n, "passenger steps")
        out = etd_native.rollout(m, data, ctrl, P, dt) if native is not False else None
        if out is None and native:
            raise ParameterError(
                "native=True but the native ETD stepper is unavailable (no C compiler, "
                "or RIDECOMFORT_MJ_NATIVE=0); use native=None or False"
            )
        qpos, qvel, sens = out if out is not None else etd.rollout_numpy(m, data, ctrl, P, dt)
        check_warnings(data, float(t_sim[-1] + dt), "passenger drive (ETD)")
        if progress is not None:
            progress(n, n, "passenger steps")
    else:
        spec_full = mujoco.mjtState.mjSTATE_FULLPHYSICS
        state0 = np.empty(mujoco.mj_stateSize(m, spec_full))
        mujoco.mj_getState(m, data, state0, spec_full)
        if progress is None:
            states, sens = mj_rollout.rollout(m, data, state0[None], ctrl[None])
            states, sens = states[0], sens[0]
        else:
            parts_x, parts_s, done, state = [], [], 0, state0[None]
            progress(0, n, "passenger steps")
            while done < n:
                k = min(DRIVE_PROGRESS_STEPS, n - done)
                st, se = mj_rollout.rollout(m, data, state, ctrl[None, done : done + k])
                parts_x.append(st[0])
                parts_s.append(se[0])
                state, done = st[:, -1], done + k
                progress(done, n, "passenger steps")
            states, sens = np.concatenate(parts_x), np.concatenate(parts_s)
        check_warnings(data, float(t_sim[-1] + dt), "passenger drive")
        # rollout records the state *after* each step and the sensors computed during it
        qpos = states[:, 1 + np.arange(m.nq)]
        qvel = states[:, 1 + m.nq + np.arange(m.nv)]
    t_out = t_sim + dt
    _check_finite(qpos, t_out, "qpos")
    signals = _signals_from_sensordata(pm, sens)
    return DrivenRun(t=t_sim, signals=signals, qpos=qpos, qvel=qvel, timestep=dt, stepper=stepper)


def _check_finite(arr, t, what):
    bad = ~np.all(np.isfinite(arr), axis=1)
    if np.any(bad):
        i = int(np.flatnonzero(bad)[0])
        raise DivergenceError(f"simulation diverged: non-finite {what} at t = {t[i]:.4f} s")


def _signals_from_sensordata(pm: PassengerModel, sens: np.ndarray) -> dict[str, np.ndarray]:
    return signals_from_sensordata(pm.model, sens)


def signals_from_sensordata(
    m: mujoco.MjModel,
    sens: np.ndarray,
    *,
    prefix: str = "",
    world_to_passenger: np.ndarray | None = None,
) -> dict[str, np.ndarray]:
    """Named passenger signals (see :class:`DrivenRun`) from recorded sensordata rows.

    Parameters
    ----------
    m : MjModel
        The passenger model, or a scene holding it with element names prefixed `prefix`.
    sens : (n, nsensordata) array
        Recorded sensordata rows.
    prefix : str
        Prefix of the passenger's element names in `m` (``"passenger_"`` in a scene).
    world_to_passenger : (n, 3, 3) array, optional
        Rotation from the world frame into the passenger frame (x posterior, z up) per
        sample; identity in the passenger-only model.

    Returns
    -------
    dict of str to numpy.ndarray
        The signals of :class:`DrivenRun` (deflections about the springs' rest [m, rad],
        forces [N], kinematic accelerations with gravity added back [m/s^2]).
    """

    def col(name, k=0):
        s = m.sensor(prefix + name)
        return sens[:, s.adr[0] + k].copy()

    def rest(name):
        return rest_length(m, prefix + name)

    out: dict[str, np.ndarray] = {}
    for d in DISCS:
        for k in DISC_DIRECTIONS:
            j = m.joint(f"{prefix}disc_{d}_{k}")
            out[f"{d}_{k}"] = col(f"q_{d}_{k}") - m.qpos_spring[j.qposadr[0]]
    out["cushion"] = col("q_seat_cushion") - rest("cushion_contact")
    for which in BACKRESTS:
        out[f"backrest_{which}"] = rest(f"backrest_{which}_contact") - col(
            f"length_backrest_{which}"
        )
    for mname in MUSCLES:
        out[mname] = col(f"length_{mname}") - rest(f"muscle_{mname}")
        out[f"force_{mname}"] = -col(f"force_muscle_{mname}")
    out["force_cushion"] = -col("force_cushion_contact")
    for which in BACKRESTS:
        out[f"force_backrest_{which}"] = col(f"force_backrest_{which}_contact")
    for a in SEAT_ACTUATORS:
        out[f"force_{a}"] = col(f"force_{a}")
    g = np.asarray(m.opt.gravity)
    for site in ("acc_seat_track", "acc_cushion", "acc_L5", "acc_L3", "acc_head"):
        # framelinacc reports the proper acceleration a - g; add g back for the kinematic one
        acc = np.column_stack([col(site, k) for k in range(3)]) + g
        if world_to_passenger is not None:
            acc = np.einsum("nij,nj->ni", world_to_passenger, acc)
        out[f"{site}_x"] = acc[:, 0]
        out[f"{site}_z"] = acc[:, 2]
    for key, jname in (
        ("U_s", "seat_track_x"),
        ("W_s", "seat_track_z"),
        ("omega_p", "seat_track_pitch"),
    ):
        try:
            out[key] = col(f"vel_{jname}")
        except KeyError:  # attached in a scene: the seat track is the car's floor
            pass
    return out


def passenger_parameters(run: SavedRun):
    """The :class:`~ridecomfort_mj.passenger.parameters.PassengerParameters` a passenger run
    was made with.

    Runs saved before a field existed get the value every run then used (before issue
    11: least-energy, Table 9 pads; before 19: supports at Table 9, push-only pads; before
    21: the ``"margin"`` step rule; no parameters at all: :data:`LEGACY_PRESET`).

    Parameters
    ----------
    run : SavedRun
        A saved passenger run (its ``meta["passenger_parameters"]`` is read).

    Returns
    -------
    PassengerParameters

    Examples
    --------
    >>> from types import SimpleNamespace
    >>> from ridecomfort_mj.passenger.drive import passenger_parameters
    >>> passenger_parameters(SimpleNamespace(meta={})).stiffness_set
    'modified'
    """
    d = run.meta.get("passenger_parameters")
    if d is None:  # runs saved before the parameters were recorded: the legacy default
        return passenger_preset(LEGACY_PRESET)
    d = dict(d)
    if "equilibrium" not in d:
        # saved before issue 11: every run then used the least-energy preload, pads per Table 9
        d.setdefault("equilibrium", "least_energy")
        d.setdefault("backrest_fit", "table9")
    # saved before issue 21: every run then used the 2x-margin step rule
    d.setdefault("step_rule", "margin")
    if isinstance(d.get("seat"), Mapping):
        # saved before issue 19: the supports stood where Table 9 puts them, pads push-only
        d["seat"] = {**_SEAT_BEFORE_ISSUE_19, **d["seat"]}
    return dataclass_from_dict(PassengerParameters, d)


_SEAT_BEFORE_ISSUE_19 = {
    "backrest_lumbar_position": 0.0,
    "backrest_thorax_position": 0.0,
    "backrest_lumbar_preload": 0.0,
    "backrest_thorax_preload": 0.0,
    "backrest_contact": "push_only",
    "lumbar_actuation": "contact",
}


def save_passenger_run(
    directory: str | Path,
    pm,
    run,
    *,
    label: str | None = None,
    meta: Mapping[str, Any] | None = None,
    initial_qpos=None,
) -> Path:
    """Save a :class:`ridecomfort_mj.passenger.DrivenRun` of model ``pm`` as a passenger run.

    ``DrivenRun.qpos[k]`` is the state *after* step k (time ``t[k] + dt``), while its
    signals are sampled at ``t[k]``; the saved ``qpos`` is realigned to ``t``: row 0 is the
    start state (``initial_qpos``, default the static equilibrium the run starts from)
    and row k the state after step k - 1. The equilibrium is saved as ``reference_qpos``.

    Parameters
    ----------
    directory : str or pathlib.Path
        The run directory to write (whole or not at all).
    pm : PassengerModel
        The model the run was made with.
    run : DrivenRun
        The run.
    label : str, optional
        Stored as ``meta["label"]``.
    meta : mapping, optional
        Further metadata (overrides the passenger's record).
    initial_qpos : numpy.ndarray, shape (nq,), optional
        Start state [m, rad]; required if `pm` has no equilibrium.

    Returns
    -------
    pathlib.Path
        The run's directory.

    Raises
    ------
    ParameterError
        If `pm` has no equilibrium and no `initial_qpos` is given.
    """
    if pm.equilibrium is None and initial_qpos is None:
        raise ParameterError("the passenger model has no equilibrium: pass initial_qpos")
    q_start = np.asarray(pm.equilibrium.qpos if initial_qpos is None else initial_qpos, float)
    qpos = np.vstack([q_start[None], np.asarray(run.qpos)[:-1]])
    m = {
        **passenger_record(pm),
        "timestep": float(run.timestep),
        "stepper": getattr(run, "stepper", "rk4"),
    }
    if label is not None:
        m["label"] = label
    m.update(dict(meta or {}))
    ref = None if pm.equilibrium is None else pm.equilibrium.qpos
    return save_run(
        directory,
        kind="passenger",
        t=run.t,
        qpos=qpos,
        signals=run.signals,
        meta=m,
        reference_qpos=ref,
    )


# ---------------------------------------------------------------------------------------
# what every result file records about the passenger
# ---------------------------------------------------------------------------------------


def departure_from_reference(pm: PassengerModel) -> dict[str, dict[str, float]]:
    """Each segment's CG displacement [m] and angle change [rad] at the equilibrium
    relative to the Table 12 pose (zero for a least-energy preset, which holds it).

    Parameters
    ----------
    pm : PassengerModel
        A model with its equilibrium.

    Returns
    -------
    dict of str to dict
        Per segment: ``dx_m``, ``dz_m`` (CG displacement, +x posterior, +z up [m]) and
        ``dtheta_rad`` (change of θ, + toward +z from +x [rad]).

    Raises
    ------
    RuntimeError
        If `pm` was loaded without equilibrium.
    """
    m = pm.model
    d0, d1 = mujoco.MjData(m), mujoco.MjData(m)
    d0.qpos[:] = m.qpos0
    d1.qpos[:] = pm.solved_equilibrium().qpos
    mujoco.mj_kinematics(m, d0)
    mujoco.mj_kinematics(m, d1)
    out = {}
    for seg in SEGMENTS:
        b = m.body(seg).id
        R0, R1 = d0.xmat[b].reshape(3, 3), d1.xmat[b].reshape(3, 3)
        dR = R1 @ R0.T  # rotation about +y; θ grows from +x toward +z, i.e. about -y
        out[seg] = {
            "dx_m": float(d1.xipos[b][0] - d0.xipos[b][0]),
            "dz_m": float(d1.xipos[b][2] - d0.xipos[b][2]),
            "dtheta_rad": float(-math.atan2(dR[0, 2], dR[0, 0])),
        }
    return out


def equilibrium_record(pm: PassengerModel) -> dict:
    """The equilibrium as result files record it: ``method``, ``preset``, ``converged``,
    ``min_stiffness_eigenvalue`` and the ``q0`` table [m, rad], the pose's departure from
    Table 12 and which unilateral elements carry load (force > 0.01 N).

    Parameters
    ----------
    pm : PassengerModel

    Returns
    -------
    dict
        JSON-ready; the equilibrium's entries are None for a model without one.
    """
    eq = pm.equilibrium
    return {
        "method": pm.params.equilibrium,
        "preset": preset_name(pm.params),
        "converged": eq is not None,
        "min_stiffness_eigenvalue": None if eq is None else float(eq.stiffness_eigenvalues[0]),
        "q0": None if eq is None else dict(eq.q0),
        "departure_from_table12": None if eq is None else departure_from_reference(pm),
        "loaded_elements_N": None
        if eq is None
        else {k: v for k, v in eq.forces.items() if v > 0.01},
        "timestep_s": float(pm.model.opt.timestep),
        "backrest_pads": backrest_record(pm),
    }


SEAT_CONTACT_ACTUATORS: dict[str, str] = {
    "cushion": "F_cH",
    "backrest_lumbar": "F_cL",
    "backrest_thorax": "F_cT",
}
"""Each seat contact (hip cushion, lumbar pad at L3, thorax pad at T7) and the seat
actuator that acts through it (Chapter 5)."""


def contact_summary(signals: Mapping[str, Any], static_forces: Mapping[str, float] | None = None):
    """How each seat contact behaved in a run: the per-pad report every run writes.

    Parameters
    ----------
    signals : dict
        Named passenger signals (:func:`signals_from_sensordata`): ``force_cushion``,
        ``force_backrest_lumbar``, ``force_backrest_thorax`` (the contact's push on the
        body [N], > 0 pushes) and, where recorded, the seat actuators' applied forces
        ``force_F_cH``, ``force_F_cL``, ``force_F_cT`` [N] (+ pushes the body away from
        the seat).
    static_forces : dict, optional
        The contacts' static forces [N] by the same names (``Equilibrium.forces``).

    Returns
    -------
    dict
        Per contact: ``static_force_N``; ``contact_share`` (fraction of samples with the
        contact pushing, force > 0); ``min_force_N``, ``max_force_N``; ``min_net_force_N``
        (contact + actuator); ``pull_share`` (fraction with the net force of the seat on
        the body < 0: the seat would pull); ``actuator_through_air_share`` (the actuator
        applies a force while the contact pushes nothing: it acts across a gap, the
        literal reading of F_cL) and ``actuator_pull_through_air_share`` (of those, the
        samples where it pulls the body toward the seat).

    Notes
    -----
    A push-only contact (q_R >= 0) never has force < 0; a two-sided pad
    (``seat.backrest_contact="two_sided"``) shows its pulling in ``pull_share``.

    Examples
    --------
    The lumbar pad touches (pushes 10 N) for half the run and stands open for the other
    half, while F_cL applies -5 N throughout: half the samples it acts across the gap, all
    of them pulling; the net force is negative (the seat would pull) whenever the pad is
    open:

    >>> import numpy as np
    >>> from ridecomfort_mj.passenger.drive import contact_summary
    >>> f = np.r_[np.full(5, 10.0), np.zeros(5)]
    >>> c = contact_summary({"force_backrest_lumbar": f, "force_F_cL": np.full(10, -5.0)})
    >>> r = c["backrest_lumbar"]
    >>> r["contact_share"], r["min_net_force_N"], r["pull_share"]
    (0.5, -5.0, 0.5)
    >>> r["actuator_through_air_share"], r["actuator_pull_through_air_share"]
    (0.5, 0.5)
    """
    out = {}
    for contact, actuator in SEAT_CONTACT_ACTUATORS.items():
        key = f"force_{contact}"
        if key not in signals:
            continue
        f = np.asarray(signals[key], float)
        a = np.asarray(signals.get(f"force_{actuator}", np.zeros_like(f)), float)
        net = f + a
        through_air = (f <= 0.0) & (a != 0.0)
        static = None if static_forces is None else static_forces.get(contact)
        out[contact] = {
            "static_force_N": None if static is None else float(static),
            "contact_share": float(np.mean(f > 0.0)),
            "min_force_N": float(f.min()),
            "max_force_N": float(f.max()),
            "min_net_force_N": float(net.min()),
            "pull_share": float(np.mean(net < 0.0)),
            "actuator": actuator,
            "actuator_through_air_share": float(np.mean(through_air)),
            "actuator_pull_through_air_share": float(np.mean(through_air & (a < 0.0))),
        }
    return out


def backrest_record(pm: PassengerModel) -> dict:
    """Each backrest pad at the equilibrium: ``static_force_N``, ``compression_m``, the
    support's ``support_position_m`` along e_R from its Table 9 place (+ toward the
    passenger: the seat adjustment of issue 19, or a least-energy preset's preload
    compression), the seat's ``target_preload_N`` (0 = none; None for a least-energy
    passenger, which does not move its supports), the contact law, and whether
    its actuator acts (``actuator_gain`` 0: the pad stands open and the actuator has
    nothing to push; ``lumbar_actuation="literal"`` keeps F_cL on L3 across the gap).

    Parameters
    ----------
    pm : PassengerModel

    Returns
    -------
    dict
        ``{"lumbar": {...}, "thorax": {...}}``, JSON-ready; the equilibrium's entries are
        None for a model without one.
    """
    eq, seat = pm.equilibrium, pm.params.seat
    out = {}
    for b, act in (("lumbar", "F_cL"), ("thorax", "F_cT")):
        out[b] = {
            "static_force_N": None if eq is None else float(eq.forces[f"backrest_{b}"]),
            "compression_m": None if eq is None else float(eq.q0[f"backrest_{b}"]),
            "support_position_m": float((pm.preload or {}).get(f"backrest_{b}", 0.0)),
            # a least-energy passenger holds Table 12 and does not move its supports
            "target_preload_N": seat.support_preload(b)
            if pm.params.equilibrium == "settle"
            else None,
            "contact": seat.backrest_contact,
            "actuator": act,
            "actuator_gain": float(pm.model.actuator(act).gainprm[0]),
        }
    out["lumbar"]["actuation"] = seat.lumbar_actuation
    return out


def passenger_record(pm: PassengerModel) -> dict:
    """``{"passenger_preset", "passenger_parameters", "passenger_q0"}`` for a result file.

    Parameters
    ----------
    pm : PassengerModel

    Returns
    -------
    dict
        The preset's name (None if the parameters match none), the parameters and the
        static deflections [m, rad] (None without equilibrium).

    Examples
    --------
    >>> from ridecomfort_mj.passenger import PassengerParameters
    >>> from ridecomfort_mj.passenger.equilibrium import settle_preload
    >>> from ridecomfort_mj.passenger.mjcf import build_passenger_spec
    >>> from ridecomfort_mj.passenger.model import PassengerModel
    >>> p = PassengerParameters()
    >>> pre = settle_preload(p)
    >>> pm = PassengerModel(build_passenger_spec(p, preload=pre).compile(), p, None, pre)
    >>> from ridecomfort_mj.passenger.drive import passenger_record
    >>> r = passenger_record(pm)
    >>> r["passenger_preset"], r["passenger_q0"]
    ('initial_settle_lumbar_40N', None)
    """
    return {
        "passenger_preset": preset_name(pm.params),
        "passenger_parameters": pm.params,
        "passenger_q0": None if pm.equilibrium is None else dict(pm.equilibrium.q0),
    }


RUNAWAY_ROTATION = 0.35
"""rad. A disc rotation this far (20°) from equilibrium ends a run as diverged
(assumed: several times the dynamic deflections of the bump, 0.008 rad; the linear design
and the passenger model's discs are meaningless there). Measured runaway: 1.2 rad on the
bump with a 50 N force limit, where MuJoCo raised no warning."""
RUNAWAY_TRANSLATION = 0.02
"""m. The same for the disc's axial and shear deflections (bump: 2.3 mm)."""


def check_runaway(
    signals: Mapping[str, np.ndarray], q0: Mapping[str, float], what: str, terms=ARC_TERMS_6
) -> None:
    """Raise :class:`DivergenceError` if a disc deflection (default: the six of ARC) left the
    range :data:`RUNAWAY_ROTATION` / :data:`RUNAWAY_TRANSLATION` around its static value.

    Beyond it the passenger model is not valid (a lumbar disc rotated 20° or sheared 2 cm),
    whether or not MuJoCo raised a warning: the closed loops and ``simulate`` end such a
    run as failed (exit 1).

    Parameters
    ----------
    signals : mapping of str to numpy.ndarray
        The run's deflections [m, rad] by name.
    q0 : mapping of str to float
        Their static values [m, rad].
    what : str
        The run, for the message.
    terms : sequence of str
        The deflections checked (default ARC's six lumbar terms).

    Raises
    ------
    DivergenceError
        If a rotary term deviates more than 0.35 rad, or an axial/shear term more than
        0.02 m, from its static value.

    Examples
    --------
    >>> import numpy as np
    >>> from ridecomfort_mj.passenger.drive import check_runaway
    >>> check_runaway({"L5S1_rotary": np.array([0.10, 0.40])}, {"L5S1_rotary": 0.10},
    ...               "the run", terms=["L5S1_rotary"])
    >>> check_runaway({"L5S1_rotary": np.array([0.10, 0.50])}, {"L5S1_rotary": 0.10},
    ...               "the run", terms=["L5S1_rotary"])
    Traceback (most recent call last):
    ...
    ridecomfort_mj.errors.DivergenceError: the run diverged (ran away): ... deviates 0.4 rad ...
    """
    for term in terms:
        dev = float(np.max(np.abs(np.asarray(signals[term]) - q0[term])))
        lim = RUNAWAY_ROTATION if term.endswith("rotary") else RUNAWAY_TRANSLATION
        if not dev <= lim:
            raise DivergenceError(
                f"{what} diverged (ran away): {term} deviates {dev:.3g} "
                f"{'rad' if term.endswith('rotary') else 'm'} from equilibrium "
                f"(limit {lim:g}); the passenger model is not valid there"
            )
