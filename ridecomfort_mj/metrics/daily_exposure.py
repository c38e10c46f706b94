"""Daily exposure A(8) and the daily VDV against Directive 2002/44/EC's values.

Directive 2002/44/EC (Physical Agents (Vibration) Directive), Article 3(2), whole-body
vibration: the daily exposure **limit value** standardised to an eight-hour reference
period is 1.15 m/s² or, at the choice of the Member State, a vibration dose value of
21 m/s^1.75; the daily exposure **action value** is 0.5 m/s² or a VDV of 9.1 m/s^1.75
(text as published on legislation.gov.uk, ``eudr/2002/44``). Annex Part B: the daily
exposure A(8) is the highest of 1.4 a_wx, 1.4 a_wy and a_wz, with the weighted r.m.s.
of ISO 2631-1:1997 (Chapters 5, 6, 7, Annex A and B) of a seated (or standing) worker:

    A(8) = k a_w sqrt(T / T_0),   T_0 = 8 h,   k = 1.4 (x), 1.4 (y), 1.0 (z)

with T the daily exposure and a_w the r.m.s. over the measured record (taken as
representative of the day). The daily VDV of an axis scales with the fourth root of time
(ISO 2631-1:1997 6.3.2 and Annex B.3.2: VDV = [∫ a_w⁴ dt]^¼, so n repetitions of a record
give n^¼ its VDV): ``VDV_day = k VDV_meas (T / T_meas)^¼``, with the same k.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

from ridecomfort_mj.errors import ParameterError
from ridecomfort_mj.metrics.iso2631 import FACTORS_HEALTH_SEAT

#: Reference period of A(8) [s] (Directive 2002/44/EC Article 3).
REFERENCE_PERIOD = 8 * 3600.0
#: Whole-body values of Directive 2002/44/EC Article 3(2): A(8) [m/s²], VDV [m/s^1.75].
A8_ACTION_VALUE = 0.5
A8_LIMIT_VALUE = 1.15
VDV_ACTION_VALUE = 9.1
VDV_LIMIT_VALUE = 21.0
SOURCE = "Directive 2002/44/EC Art. 3(2), Annex B; ISO 2631-1:1997 (k = 1.4, 1.4, 1.0)"


def _status(value: float, action: float, limit: float) -> str:
    if value > limit:
        return "above the limit value"
    if value > action:
        return "above the action value"
    return "below the action value"


def a8(a_w: float, exposure_duration: float, axis: str) -> float:
    """A(8) = k a_w sqrt(T / 8 h) of one axis (k from ISO 2631-1:1997 7.2.3).

    Parameters
    ----------
    a_w : float
        Weighted r.m.s. of the axis over the record [m/s²].
    exposure_duration : float
        Daily exposure T [s], > 0.
    axis : {"x", "y", "z"}
        The axis (k = 1.4, 1.4, 1.0).

    Returns
    -------
    float
        A(8) [m/s²].

    Raises
    ------
    ParameterError
        A daily exposure that is not positive and finite.

    Examples
    --------
    0.5 m/s² for 2 h is a quarter of the reference period: A(8) = 0.5 · √(1/4) = 0.25 m/s²
    vertically and 1.4 times that fore-and-aft:

    >>> from ridecomfort_mj.metrics import daily_exposure
    >>> daily_exposure.a8(0.5, 2 * 3600.0, "z"), round(daily_exposure.a8(0.5, 2 * 3600.0, "x"), 3)
    (0.25, 0.35)
    """
    if not (exposure_duration > 0 and math.isfinite(exposure_duration)):
        raise ParameterError(f"daily exposure must be positive [s], got {exposure_duration!r}")
    return FACTORS_HEALTH_SEAT[axis] * a_w * math.sqrt(exposure_duration / REFERENCE_PERIOD)


def daily_vdv(vdv: float, measured_duration: float, exposure_duration: float, axis: str) -> float:
    """Daily VDV k VDV_meas (T / T_meas)^¼ of one axis.

    Parameters
    ----------
    vdv : float
        VDV of the axis over the record [m/s^1.75].
    measured_duration : float
        The record's duration T_meas [s], > 0.
    exposure_duration : float
        Daily exposure T [s], > 0.
    axis : {"x", "y", "z"}
        The axis (k = 1.4, 1.4, 1.0).

    Returns
    -------
    float
        Daily VDV [m/s^1.75].

    Raises
    ------
    ParameterError
        A duration that is not positive.

    Examples
    --------
    Sixteen repetitions of a record double its VDV (16^¼ = 2):

    >>> from ridecomfort_mj.metrics import daily_exposure
    >>> daily_exposure.daily_vdv(2.0, 60.0, 16 * 60.0, "z")
    4.0
    """
    if not (measured_duration > 0 and exposure_duration > 0):
        raise ParameterError(
            f"durations must be positive [s], got measured {measured_duration!r}, "
            f"daily {exposure_duration!r}"
        )
    return FACTORS_HEALTH_SEAT[axis] * vdv * (exposure_duration / measured_duration) ** 0.25


def daily_exposure(
    a_w: Mapping[str, float],
    vdv: Mapping[str, float],
    *,
    measured_duration: float,
    exposure_duration: float,
) -> dict:
    """A(8) and the daily VDV per axis, the governing axis and the Directive's verdict.

    Parameters
    ----------
    a_w, vdv : mapping
        Axis (``"x"``, ``"y"``, ``"z"``) -> seat-pad weighted r.m.s. [m/s²] / VDV
        [m/s^1.75] over the record (ISO 2631-1 weightings Wd, Wd, Wk).
    measured_duration, exposure_duration : float
        The record's duration and the daily exposure [s].

    Returns
    -------
    dict
        ``a8_per_axis``, ``a8`` (the highest) with ``a8_axis``, ``a8_status``;
        ``vdv_per_axis``, ``vdv`` with ``vdv_axis``, ``vdv_status``; the four values.

    Raises
    ------
    ParameterError
        None of the x, y, z axes, or a duration that is not positive.

    Examples
    --------
    A 10 min record with a_wx = 0.3, a_wz = 0.5 m/s² and VDVs 3 and 4 m/s^1.75, taken as an
    8 h day: A(8) is 1.4 · 0.3 = 0.42 (x) and 0.5 m/s² (z), equal to the action value
    0.5 m/s² (a value counts as above only when it exceeds it); the daily VDV of x is
    1.4 · 3 · 48^¼ = 11.06 m/s^1.75, above the action value of 9.1:

    >>> from ridecomfort_mj.metrics import daily_exposure
    >>> r = daily_exposure.daily_exposure(
    ...     {"x": 0.3, "z": 0.5}, {"x": 3.0, "z": 4.0},
    ...     measured_duration=600.0, exposure_duration=8 * 3600.0)
    >>> r["a8_axis"], round(r["a8"], 2), r["a8_status"]
    ('z', 0.5, 'below the action value')
    >>> r["vdv_axis"], round(r["vdv"], 2), r["vdv_status"]
    ('x', 11.06, 'above the action value')
    """
    axes = [a for a in ("x", "y", "z") if a in a_w]
    if not axes:
        raise ParameterError("A(8) needs at least one of the x, y, z seat-pad axes")
    per_a8 = {a: a8(a_w[a], exposure_duration, a) for a in axes}
    per_vdv = {
        a: daily_vdv(vdv[a], measured_duration, exposure_duration, a) for a in axes if a in vdv
    }
    top = max(per_a8, key=per_a8.__getitem__)
    out = {
        "a8_per_axis": per_a8,
        "a8": per_a8[top],
        "a8_axis": top,
        "a8_status": _status(per_a8[top], A8_ACTION_VALUE, A8_LIMIT_VALUE),
        "a8_action_value": A8_ACTION_VALUE,
        "a8_limit_value": A8_LIMIT_VALUE,
        "exposure_duration_s": exposure_duration,
        "measured_duration_s": measured_duration,
        "source": SOURCE,
    }
    if per_vdv:
        vtop = max(per_vdv, key=per_vdv.__getitem__)
        out.update(
            {
                "vdv_per_axis": per_vdv,
                "vdv": per_vdv[vtop],
                "vdv_axis": vtop,
                "vdv_status": _status(per_vdv[vtop], VDV_ACTION_VALUE, VDV_LIMIT_VALUE),
                "vdv_action_value": VDV_ACTION_VALUE,
                "vdv_limit_value": VDV_LIMIT_VALUE,
            }
        )
    return out


__all__ = [
    "A8_ACTION_VALUE",
    "A8_LIMIT_VALUE",
    "REFERENCE_PERIOD",
    "VDV_ACTION_VALUE",
    "VDV_LIMIT_VALUE",
    "a8",
    "daily_exposure",
    "daily_vdv",
]
