"""Plausibility limits: named warnings for results no real ride can produce.

A run can finish without a MuJoCo warning and still be nonsense: a 1 m bump, heights
typed in mm, 90 degrees of steer or a speed of 1e6 m/s drive the models far outside the
range they were built for (small motions about the static equilibrium, tyres on the
road). :func:`check_car_run`, :func:`check_passenger` (with the runaway check first:
:func:`check_passenger_run`, on every route that drives the passenger) and
:func:`check_record` compare a
result with the limits below and return :class:`Implausible` records; the command line
prints them on stderr and stores them in the summary, and ``--strict`` makes them an
error (:func:`raise_if_strict`).

Limits (each with its source; "assumed" says why it was chosen):

* :data:`SUSPENSION_TRAVEL_LIMIT` 0.10 m from static equilibrium, either way. assumed:
  the car model (spec Table 13) has no bump stops, so no travel is tabulated; 0.10 m is
  the order of a passenger car's jounce/rebound travel each way. Past it a real car
  would be on its bump stops and the linear suspension of the model is no longer it.
* :data:`AIRBORNE_SHARE_LIMIT` 5 % of the run with a tyre's normal force <= 0. assumed:
  the spec's ride cases keep all four tyres on the road; a wheel in the air for more than
  a twentieth of the run is a jump, not a ride, and the comfort metrics do not apply.
* :data:`ACCELERATION_LIMIT` 5 g = 49.0 m/s^2 peak at the seat track or the sprung CG
  (gravity offset removed). assumed: the ISO 2631-1 comfort scale (Annex C) ends at
  2 m/s^2 r.m.s. ("extremely uncomfortable") and ISO 2631-1:1997 clause 6.2.1 limits the
  basic method to crest factors <= 9, i.e. peaks of about 18 m/s^2 at that r.m.s.; a peak
  of 5 g is well past both, a shock rather than a ride.
* Disc deflections about the static equilibrium (the first sample of a run, where every
  run starts), of every disc element. The total deflection is not used: the spec's
  parameters put the static L5S1 shear near 10 mm (docs/ARCHITECTURE.md, "Large static
  shear at L5S1"), itself past the in-vivo range below, so a limit on the total would
  flag every run; the motion a ride adds is what must stay inside the range.
  :data:`DISC_ROTATION_LIMIT` 20 deg = 0.349 rad, the upper end of the reference interval
  (mean + 2 SD) of lumbar segmental flexion-extension rotation in BMC Musculoskeletal
  Disorders 2006, 7:45, Table 5 (L2-3 19.9 deg, L5-S1 19.3 deg): the whole physiological
  range of a level, which a seated passenger's vibration does not reach;
  :data:`DISC_SHEAR_LIMIT` 6.4 mm, the same table's translation limit 0.16 vertebral body
  depths times an assumed lumbar body depth of 40 mm; :data:`DISC_AXIAL_LIMIT` 9 mm, the
  thinnest disc of the spec's geometry (consecutive lumbar CGs 38-40 mm apart against
  half-thicknesses summing to ~29 mm, Tables 10-12): compressed by more, the vertebrae
  would pass through each other. The lumbar limits are applied to every element
  (pelvis-seat, thoracolumbar and neck too), since the spec tabulates no others.
* Measured records (:func:`check_record`): a peak above :data:`RECORD_PEAK_LIMIT` 50 g
  = 490 m/s^2 or an r.m.s. above :data:`RECORD_RMS_LIMIT` 10 g = 98 m/s^2 on an
  acceleration channel. assumed: no accelerometer on a vehicle in service records that
  (the peak is of the order of a crash pulse; the r.m.s. is 50 times the top of the
  ISO 2631-1 comfort scale); such a record has the wrong unit (mm/s^2, g or a scale
  factor) or is not an acceleration.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from ridecomfort_mj.errors import DivergenceError
from ridecomfort_mj.passenger.drive import check_runaway
from ridecomfort_mj.passenger.parameters import DISCS

STANDARD_GRAVITY = 9.80665  # m/s^2, the conventional value (CGPM 1901)

SUSPENSION_TRAVEL_LIMIT = 0.10  # m, assumed (see module docstring)
AIRBORNE_SHARE_LIMIT = 0.05  # -, assumed
ACCELERATION_LIMIT = 5.0 * STANDARD_GRAVITY  # m/s^2, assumed
DISC_ROTATION_LIMIT = math.radians(20.0)  # rad, BMC Musculoskelet. Disord. 2006 7:45 Table 5
DISC_SHEAR_LIMIT = 0.16 * 0.040  # m, same table x assumed 40 mm body depth
DISC_AXIAL_LIMIT = 0.009  # m, thinnest disc of the spec geometry (Tables 10-12)
RECORD_PEAK_LIMIT = 50.0 * STANDARD_GRAVITY  # m/s^2, assumed
RECORD_RMS_LIMIT = 10.0 * STANDARD_GRAVITY  # m/s^2, assumed

_DISC_LIMITS = {
    "axial": (DISC_AXIAL_LIMIT, "m"),
    "shear": (DISC_SHEAR_LIMIT, "m"),
    "rotary": (DISC_ROTATION_LIMIT, "rad"),
}


@dataclass(frozen=True)
class Implausible:
    """One plausibility limit a result went past.

    Attributes
    ----------
    name : str
        Which limit (``suspension_travel``, ``tyre_airborne``, ``acceleration``,
        ``disc_axial``, ``disc_shear``, ``disc_rotary``, ``record_peak``, ``record_rms``).
    where : str
        What went past it (a corner, a disc, a channel).
    value, limit : float
        The value reached and the limit, in `unit`.
    unit : str
    message : str
        One line for the user.

    Examples
    --------
    >>> from ridecomfort_mj.plausibility import Implausible
    >>> w = Implausible("disc_shear", "L5S1", 0.008, 0.0064, "m", "L5S1 shear 8 mm")
    >>> w.to_json()["limit"], w.to_json()["unit"]
    (0.0064, 'm')
    """

    name: str
    where: str
    value: float
    limit: float
    unit: str
    message: str

    def to_json(self) -> dict:
        """The record as a JSON-ready dict.

        Returns
        -------
        dict
            The six attributes by name (``value`` and ``limit`` in ``unit``).
        """
        return {
            "name": self.name,
            "where": self.where,
            "value": self.value,
            "limit": self.limit,
            "unit": self.unit,
            "message": self.message,
        }


def _peak(a) -> float:
    a = np.abs(np.asarray(a, float))
    return float(np.nanmax(a)) if a.size else 0.0


def check_car_run(run, seat: str | None = None) -> list[Implausible]:
    """Warnings for a :class:`ridecomfort_mj.vehicle.CarRun` (travel, airborne, acceleration).

    Parameters
    ----------
    run : ridecomfort_mj.vehicle.CarRun
        Read: ``corners``, ``suspension_travel`` (n, 4) [m] from static equilibrium,
        ``tyre_normal_force`` (n, 4) [N], ``cg_acc`` and ``seat_track_acc[seat]``
        (n, 3) [m/s^2] (the median, i.e. gravity, is removed before the peak is taken).
    seat : str, optional
        The one seat track to check; None checks every seat of the run.

    Returns
    -------
    list of Implausible
        ``suspension_travel`` (peak > :data:`SUSPENSION_TRAVEL_LIMIT`), ``tyre_airborne``
        (share of samples with normal force <= 0 N > :data:`AIRBORNE_SHARE_LIMIT`),
        ``acceleration`` (peak of the norm > :data:`ACCELERATION_LIMIT`); empty if none.

    Examples
    --------
    A synthetic run: the right wheel travels 0.15 m and is off the road for the first
    tenth of a second (10 % of the run); the seat track peaks at 60 m/s² (6.1 g) above
    gravity; the left wheel and the CG stay inside every limit:

    >>> import numpy as np
    >>> from types import SimpleNamespace
    >>> from ridecomfort_mj import plausibility
    >>> t = np.arange(0.0, 1.0, 1e-3)
    >>> sine, g = np.sin(2 * np.pi * t), np.full_like(t, 9.81)
    >>> z = np.zeros_like(t)
    >>> run = SimpleNamespace(
    ...     corners=["fl", "fr"],
    ...     suspension_travel=np.column_stack([0.02 * sine, 0.15 * sine]),
    ...     tyre_normal_force=np.column_stack([3000 + z, np.where(t < 0.1, 0.0, 3000.0)]),
    ...     cg_acc=np.column_stack([z, z, g]),
    ...     seat_track_acc={"driver": np.column_stack([z, z, g + 60.0 * sine])},
    ... )
    >>> for w in plausibility.check_car_run(run):
    ...     print(w.name, w.where, round(w.value, 3), round(w.limit, 3))
    suspension_travel fr 0.15 0.1
    tyre_airborne fr 0.1 0.05
    acceleration seat_track_driver 60.0 49.033
    """
    out = []
    for i, c in enumerate(run.corners):
        v = _peak(run.suspension_travel[:, i])
        if not v <= SUSPENSION_TRAVEL_LIMIT:
            out.append(
                Implausible(
                    "suspension_travel",
                    c,
                    v,
                    SUSPENSION_TRAVEL_LIMIT,
                    "m",
                    f"suspension travel {v:.3g} m at {c} exceeds the bump-stop "
                    f"range +-{SUSPENSION_TRAVEL_LIMIT:g} m",
                )
            )
        share = float(np.mean(~(np.asarray(run.tyre_normal_force[:, i]) > 0.0)))
        if not share <= AIRBORNE_SHARE_LIMIT:
            out.append(
                Implausible(
                    "tyre_airborne",
                    c,
                    share,
                    AIRBORNE_SHARE_LIMIT,
                    "-",
                    f"tyre {c} is off the road for {100 * share:.1f} % of the run "
                    f"(limit {100 * AIRBORNE_SHARE_LIMIT:g} %)",
                )
            )
    channels = {"cg": run.cg_acc}
    for s in [seat] if seat else list(run.seat_track_acc):
        channels[f"seat_track_{s}"] = run.seat_track_acc[s]
    for where, a in channels.items():
        a = np.asarray(a, float)
        dyn = a - np.median(a, axis=0)  # removes the gravity offset of the accelerometer
        v = _peak(np.linalg.norm(dyn, axis=1)) if dyn.ndim == 2 else _peak(dyn)
        if not v <= ACCELERATION_LIMIT:
            out.append(
                Implausible(
                    "acceleration",
                    where,
                    v,
                    ACCELERATION_LIMIT,
                    "m/s^2",
                    f"{where} acceleration peaks at {v:.4g} m/s^2 = "
                    f"{v / STANDARD_GRAVITY:.3g} g (limit "
                    f"{ACCELERATION_LIMIT / STANDARD_GRAVITY:g} g)",
                )
            )
    return out


def check_passenger(signals: Mapping[str, np.ndarray]) -> list[Implausible]:
    """Warnings for the passenger's disc deflections ``<disc>_<axial|shear|rotary>`` [m, rad]
    about their first sample (the static equilibrium).

    Parameters
    ----------
    signals : mapping of str to numpy.ndarray
        Deflection time series, axial and shear [m], rotary [rad]; keys absent are skipped.

    Returns
    -------
    list of Implausible
        ``disc_axial``, ``disc_shear``, ``disc_rotary`` for each disc whose peak deflection
        about its first sample exceeds :data:`DISC_AXIAL_LIMIT` (9 mm),
        :data:`DISC_SHEAR_LIMIT` (6.4 mm) or :data:`DISC_ROTATION_LIMIT` (20°).

    Examples
    --------
    A static L5S1 shear of 10 mm (the spec's parameters give about that) does not count;
    8 mm of motion about it does. 0.1 rad (5.7°) of L4L5 rotation is inside 20°:

    >>> import numpy as np
    >>> from ridecomfort_mj import plausibility
    >>> t = np.linspace(0.0, 1.0, 101)
    >>> signals = {
    ...     "L5S1_shear": 0.010 + 0.008 * np.sin(2 * np.pi * t),
    ...     "L4L5_rotary": 0.1 * np.sin(2 * np.pi * t),
    ... }
    >>> [w.message for w in plausibility.check_passenger(signals)]
    ['L5S1 shear deflection 8 mm is past the physiological range 6.4 mm']
    >>> plausibility.check_passenger({"L5S1_shear": 0.010 + 0.001 * np.sin(2 * np.pi * t)})
    []
    """
    out = []
    for disc in DISCS:
        for direction, (limit, unit) in _DISC_LIMITS.items():
            key = f"{disc}_{direction}"
            if key not in signals:
                continue
            q = np.asarray(signals[key], float)
            v = _peak(q - q[0]) if q.size else 0.0
            if not v <= limit:
                shown = f"{math.degrees(v):.3g} deg" if unit == "rad" else f"{1e3 * v:.3g} mm"
                lim = f"{math.degrees(limit):.3g} deg" if unit == "rad" else f"{1e3 * limit:.3g} mm"
                out.append(
                    Implausible(
                        f"disc_{direction}",
                        disc,
                        v,
                        limit,
                        unit,
                        f"{disc} {direction} deflection {shown} is past the "
                        f"physiological range {lim}",
                    )
                )
    return out


def check_passenger_run(
    signals: Mapping[str, np.ndarray], q0: Mapping[str, float], what: str
) -> list[Implausible]:
    """The checks of every route that drives the passenger (``simulate``, ``evaluate
    --drive``): the runaway check, then the disc ranges.

    Parameters
    ----------
    signals : mapping
        The run's named signals (``<disc>_<axial|shear|rotary>`` [m, rad] among them).
    q0 : mapping
        Their static values (``PassengerModel.q0``).
    what : str
        The run, for the message (``"the passenger driven by rec.csv"``).

    Returns
    -------
    list of Implausible
        :func:`check_passenger` of the run (empty for a ride inside the ranges).

    Raises
    ------
    DivergenceError
        A disc of ARC left the runaway range
        (:func:`ridecomfort_mj.passenger.check_runaway`): the run failed (exit 1).
    """
    check_runaway(signals, q0, what)
    return check_passenger(signals)


def check_record(
    channels: Mapping[str, np.ndarray], *, angular: frozenset[str] = frozenset(("rx", "ry", "rz"))
) -> list[Implausible]:
    """Warnings for a measured record's translational acceleration channels [m/s^2].

    Parameters
    ----------
    channels : mapping of str to numpy.ndarray
        Channel name to samples [m/s^2] (angular channels [rad/s^2] are skipped).
    angular : frozenset of str
        Names of the angular channels, not checked.

    Returns
    -------
    list of Implausible
        Per channel (median removed): ``record_rms`` if its r.m.s. exceeds
        :data:`RECORD_RMS_LIMIT` (10 g), else ``record_peak`` if its peak exceeds
        :data:`RECORD_PEAK_LIMIT` (50 g).

    Examples
    --------
    A 1 m/s² sine written in mm/s² has an r.m.s. of 1000/√2 = 707.1 "m/s²" = 72.1 g and
    is flagged; the same sine in m/s² and a large angular channel are not:

    >>> import numpy as np
    >>> from ridecomfort_mj import plausibility
    >>> t = np.arange(0.0, 1.0, 1e-3)
    >>> rec = {"az": 1e3 * np.sin(2 * np.pi * 5 * t), "ax": np.sin(2 * np.pi * 5 * t),
    ...        "ry": 1e3 * np.sin(2 * np.pi * 5 * t)}
    >>> [(w.name, w.where, round(w.value, 1)) for w in plausibility.check_record(rec)]
    [('record_rms', 'az', 707.1)]
    """
    out = []
    for name, a in channels.items():
        if name in angular:
            continue
        a = np.asarray(a, float)
        dyn = a - np.median(a)
        peak = _peak(dyn)
        rms = float(np.sqrt(np.mean(dyn**2))) if dyn.size else 0.0
        if not rms <= RECORD_RMS_LIMIT:
            out.append(
                Implausible(
                    "record_rms",
                    name,
                    rms,
                    RECORD_RMS_LIMIT,
                    "m/s^2",
                    f"channel {name} has an r.m.s. of {rms:.4g} m/s^2 = "
                    f"{rms / STANDARD_GRAVITY:.3g} g, which no accelerometer on a "
                    f"vehicle records: is it in m/s^2 (not mm/s^2 or g)?",
                )
            )
        elif not peak <= RECORD_PEAK_LIMIT:
            out.append(
                Implausible(
                    "record_peak",
                    name,
                    peak,
                    RECORD_PEAK_LIMIT,
                    "m/s^2",
                    f"channel {name} peaks at {peak:.4g} m/s^2 = "
                    f"{peak / STANDARD_GRAVITY:.3g} g, which no accelerometer on a "
                    f"vehicle records: is it in m/s^2?",
                )
            )
    return out


def lines(warnings: list[Implausible]) -> list[str]:
    """One line per warning name: ``disc_shear: ... at L5S1 (97 mm), L4L5 (149 mm)``.

    Parameters
    ----------
    warnings : list of Implausible

    Returns
    -------
    list of str
        One line per distinct ``name``, in first-seen order; several places of one name
        are listed with the message of the worst (largest value / limit).

    Examples
    --------
    >>> from ridecomfort_mj.plausibility import Implausible, lines
    >>> ws = [Implausible("disc_shear", "L5S1", 0.008, 0.0064, "m", "L5S1 8 mm"),
    ...       Implausible("disc_shear", "L4L5", 0.012, 0.0064, "m", "L4L5 12 mm")]
    >>> lines(ws)
    ['disc_shear: 2 places (L5S1, L4L5); worst: L4L5 12 mm']
    """
    out = []
    for name in dict.fromkeys(w.name for w in warnings):
        ws = [w for w in warnings if w.name == name]
        if len(ws) == 1:
            out.append(f"{name}: {ws[0].message}")
        else:
            worst = max(ws, key=lambda w: w.value / w.limit if w.limit else math.inf)
            out.append(
                f"{name}: {len(ws)} places ({', '.join(w.where for w in ws)}); worst: "
                f"{worst.message}"
            )
    return out


def raise_if_strict(
    warnings: list[Implausible],
    strict: bool,
    what: str = "result",
    error: type[Exception] = DivergenceError,
) -> None:
    """With `strict`, raise `error` naming every warning: :class:`DivergenceError` (exit 1)
    for a computed result, :class:`ParameterError` (exit 2) for an input record, whose
    implausible values are the input's (a unit declared wrongly), not a computation's.

    Parameters
    ----------
    warnings : list of Implausible
        The warnings of the result.
    strict : bool
        ``--strict``: raise if there is any warning.
    what : str
        The result, for the message.
    error : type of Exception
        The exception to raise.

    Raises
    ------
    DivergenceError or `error`
        With `strict` and at least one warning.

    Examples
    --------
    >>> from ridecomfort_mj.plausibility import Implausible, raise_if_strict
    >>> ws = [Implausible("disc_shear", "L5S1", 0.008, 0.0064, "m", "L5S1 8 mm")]
    >>> raise_if_strict(ws, False)
    >>> raise_if_strict(ws, True, "the ride")
    Traceback (most recent call last):
    ...
    ridecomfort_mj.errors.DivergenceError: the ride is implausible (--strict): disc_shear: L5S1 8 mm
    """
    if strict and warnings:
        raise error(f"{what} is implausible (--strict): " + "; ".join(lines(warnings)))


__all__ = [
    "ACCELERATION_LIMIT",
    "AIRBORNE_SHARE_LIMIT",
    "DISC_AXIAL_LIMIT",
    "DISC_ROTATION_LIMIT",
    "DISC_SHEAR_LIMIT",
    "RECORD_PEAK_LIMIT",
    "RECORD_RMS_LIMIT",
    "STANDARD_GRAVITY",
    "SUSPENSION_TRAVEL_LIMIT",
    "Implausible",
    "check_car_run",
    "check_passenger",
    "check_passenger_run",
    "check_record",
    "lines",
    "raise_if_strict",
]
