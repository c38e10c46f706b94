"""Seat-track *accelerations* of a test record -> the seat-track velocities the passenger takes.

A test gives accelerations at the seat track (floor below the seat); the passenger model
is driven with seat-track velocities W_s (heave, up), U_s (cruise, forward) and ω_p (pitch
rate, nose down positive) (Section 2.2, :class:`~ridecomfort_mj.passenger.drive.SeatTrackInput`).
:func:`velocities_from_accelerations` integrates them in three written-down steps:

1. **Offset removal.** The record's mean acceleration is subtracted: an accelerometer's
   offset (bias, a small tilt putting part of g on the axis) integrates to a ramp in
   velocity, and a vehicle on a level road at (near) constant speed has zero mean
   acceleration. (A record of a braking or accelerating run loses its mean manoeuvre
   acceleration here; that is a component far below the comfort band anyway.)
2. **Integration** by the trapezoidal rule (:func:`scipy.integrate.cumulative_trapezoid`),
   exact for piecewise-linear acceleration, then the least-squares line through the
   velocity is subtracted (:func:`scipy.signal.detrend`): the unknown initial velocity
   becomes the one that makes the record's mean velocity zero, and what is left of an
   offset ramp goes too.
3. **High-pass** of the velocity: Butterworth of order :data:`HIGHPASS_ORDER` at
   :data:`HIGHPASS_HZ`, run forward and backward (``sosfiltfilt``: zero phase, so the
   velocity is not delayed against the acceleration; the magnitude is the filter's
   squared). It removes the residual drift (sensor noise integrates to a random walk) and
   the unknown constant initial velocity, which a passenger in an inertial frame does not
   feel. Its cut-off, 0.1 Hz (assumed), lies below every band a standard rates (ISO
   2631-1 motion sickness starts at 0.1 Hz, comfort/health Wk/Wd at 0.4/0.5 Hz): the
   velocity gain at 0.5 Hz is 1 / (1 + (0.1/0.5)^4) = 0.9984 (-0.16 %), at 1 Hz 0.9999.

The high-pass pads the record with its mirror image (``padtype="even"``, the whole record
long), so the filter's start-up transient decays in the padding; a mirror, unlike scipy's
default odd reflection, adds no step where the velocity does not start at zero.

A channel that is absent drives nothing (zero velocity). Tested against the closed form:
a sine acceleration A sin(2πft + φ) on 30 s at 500 Hz gives the velocity
−A/(2πf) cos(2πft + φ); measured error (f = 2 Hz) 0.01-0.1 % of the amplitude in the
middle half, up to 2.4 % at the record's ends (tests/test_records.py).
"""

from __future__ import annotations

import math

import numpy as np
from scipy import integrate, signal

from ridecomfort_mj.errors import ParameterError
from ridecomfort_mj.metrics import passenger_response
from ridecomfort_mj.passenger.drive import SeatTrackInput
from ridecomfort_mj.passenger.model import DEFAULT_NECK_READING, neck_deflections

#: High-pass cut-off for the integrated velocities [Hz] (assumed; see module docstring).
HIGHPASS_HZ = 0.1
#: Butterworth order of that high-pass (forward-backward: the effective order is twice).
HIGHPASS_ORDER = 2


def integrate_acceleration(t, a, *, highpass_hz: float = HIGHPASS_HZ) -> np.ndarray:
    """Velocity [m/s or rad/s] of acceleration `a` [m/s² or rad/s²] on the uniform time `t` [s].

    The three steps of the module docstring: mean removed, trapezoidal integral with its
    least-squares line removed, zero-phase Butterworth high-pass at `highpass_hz`.

    Parameters
    ----------
    t : array_like, shape (n,)
        Uniform time [s], n >= 2 (the sampling rate is 1 / median step).
    a : array_like, shape (n,)
        Acceleration [m/s² or rad/s²].
    highpass_hz : float
        Cut-off of the velocity high-pass [Hz], > 0 and below Nyquist.

    Returns
    -------
    numpy.ndarray, shape (n,)
        Velocity [m/s or rad/s], zero-mean.

    Raises
    ------
    ParameterError
        If the shapes differ or are not 1-D of >= 2 samples, or the cut-off is not positive
        or not below Nyquist.

    Examples
    --------
    A 2 Hz sine of 1 m/s² integrates to -cos(2πft) / (2πf), amplitude 0.0796 m/s; a
    0.3 m/s² accelerometer offset is removed. In the middle half of a 30 s record at
    500 Hz the error is below 0.01 % of that amplitude:

    >>> import numpy as np
    >>> from ridecomfort_mj.passenger import measured_input
    >>> t = np.arange(0.0, 30.0, 1 / 500)
    >>> w = 2 * np.pi * 2.0
    >>> v = measured_input.integrate_acceleration(t, 0.3 + np.sin(w * t))
    >>> mid = slice(t.size // 4, 3 * t.size // 4)
    >>> bool(np.max(np.abs(v + np.cos(w * t) / w)[mid]) < 1e-4 / w)
    True
    >>> measured_input.integrate_acceleration(t, np.sin(w * t), highpass_hz=300.0)
    Traceback (most recent call last):
    ...
    ridecomfort_mj.errors.ParameterError: high-pass cut-off 300.0 Hz must be below Nyquist 250 Hz
    """
    t = np.asarray(t, dtype=float)
    a = np.asarray(a, dtype=float)
    if a.shape != t.shape or t.ndim != 1 or t.size < 2:
        raise ParameterError(
            f"acceleration shape {a.shape} must equal the time base's {t.shape} (1-D, >= 2)"
        )
    if not (math.isfinite(highpass_hz) and highpass_hz > 0):
        raise ParameterError(f"high-pass cut-off must be positive [Hz], got {highpass_hz}")
    fs = 1.0 / float(np.median(np.diff(t)))
    if highpass_hz >= 0.5 * fs:
        raise ParameterError(
            f"high-pass cut-off {highpass_hz} Hz must be below Nyquist {0.5 * fs:g} Hz"
        )
    v = signal.detrend(integrate.cumulative_trapezoid(a - a.mean(), t, initial=0.0), type="linear")
    sos = signal.butter(HIGHPASS_ORDER, highpass_hz, btype="highpass", fs=fs, output="sos")
    # pad with the even (mirror) reflection of the whole record (scipy's maximum, n - 1 samples)
    # so the filter's start-up transient (time constant ~ 1 / (2 pi f_c)) decays inside the padding
    return signal.sosfiltfilt(sos, v, padtype="even", padlen=v.size - 1)


def velocities_from_accelerations(
    t, *, heave=None, cruise=None, pitch=None, highpass_hz: float = HIGHPASS_HZ
) -> SeatTrackInput:
    """Seat-track input from seat-track accelerations (module docstring).

    Parameters
    ----------
    t : array_like, shape (n,)
        Uniform time [s].
    heave, cruise : array_like, shape (n,), optional
        Vertical (up) and forward accelerations of the seat track [m/s²].
    pitch : array_like, shape (n,), optional
        Pitch acceleration, nose down positive [rad/s²].
    highpass_hz : float
        Cut-off of the velocity high-pass [Hz].

    Returns
    -------
    SeatTrackInput
        ``W_s``, ``U_s`` [m/s], ``omega_p`` [rad/s] at the record's samples, ``t`` from 0.

    Raises
    ------
    ParameterError
        If no channel is given, or as :func:`integrate_acceleration`.

    Examples
    --------
    A heave-only record drives no cruise or pitch, and its time base starts at 0 s:

    >>> import numpy as np
    >>> from ridecomfort_mj.passenger import measured_input
    >>> t = np.arange(5.0, 15.0, 1 / 200)
    >>> u = measured_input.velocities_from_accelerations(t, heave=np.sin(2 * np.pi * t))
    >>> float(u.t[0]), float(np.abs(u.U_s).max()), float(np.abs(u.omega_p).max())
    (0.0, 0.0, 0.0)
    >>> measured_input.velocities_from_accelerations(t)
    Traceback (most recent call last):
    ...
    ridecomfort_mj.errors.ParameterError: --drive needs at least one seat-track acceleration: ...
    """
    t = np.asarray(t, dtype=float)
    if heave is None and cruise is None and pitch is None:
        raise ParameterError(
            "--drive needs at least one seat-track acceleration: floor_az "
            "(heave), floor_ax (cruise) or floor_ry (pitch)"
        )
    zero = np.zeros_like(t)
    vel = [
        zero if a is None else integrate_acceleration(t, a, highpass_hz=highpass_hz)
        for a in (heave, cruise, pitch)
    ]
    return SeatTrackInput(t - t[0], vel[0], vel[1], vel[2])


def drive_summary(
    pm,
    run,
    *,
    t_start: float = passenger_response.T_START,
    neck_deflection: str = DEFAULT_NECK_READING,
):
    """:func:`ridecomfort_mj.metrics.passenger_response.arc_summary` of a driven run
    (``run.t``, ``run.signals``) about the model's static deflections ``pm.q0``, the neck
    read as `neck_deflection` (:func:`~ridecomfort_mj.passenger.model.neck_deflections`:
    ``"interface"`` or ``"joint"``; both readings appear in the deflection outputs).

    Parameters
    ----------
    pm : ridecomfort_mj.passenger.model.PassengerModel
        The loaded passenger (``model``, ``q0``: static deflections [m, rad]).
    run : object
        A driven run with ``t`` [s] and ``signals`` (:func:`ridecomfort_mj.passenger.drive`).
    t_start : float
        Start of the rated window [s] (the transient before it is left out).
    neck_deflection : {"interface", "joint"}
        How the neck's deflection is read.

    Returns
    -------
    summary : dict
        ``arc_summary``'s summary (ARC index and its parts), plus ``"neck_deflection"``.
    running : dict
        ``arc_summary``'s running values.
    """
    signals, q0 = neck_deflections(pm.model, run.signals, pm.q0, neck_deflection)
    summary, running = passenger_response.arc_summary(run.t, signals, q0, t_start=t_start)
    summary["neck_deflection"] = neck_deflection
    return summary, running
