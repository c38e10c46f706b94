"""Actuator dynamics of the active seat: pure delay, first-order Padé, first-order lag, force
limits, push-only bladders (Section 5.8-5.10).

Convention (Section 5.8, "0.2 s ≈ 5 Hz"): a delay or time constant T and a frequency f
are one quantity through **f = 1/T**. The corner of a first-order lag with time constant
τ is 1/(2π τ) (its -3 dB point); both are given where they are reported.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ridecomfort_mj.errors import ControlDesignError


@dataclass(frozen=True)
class Actuators:
    """Actuator dynamics between the commanded and the applied force (per actuator).

    Order: command → pure delay → first-order Padé → first-order lag → force limit →
    push-only clip.

    Attributes
    ----------
    delay : float
        Pure delay [s] >= 0, rounded to whole timesteps.
    pade_delay : float
        Delay T [s] >= 0 of a first-order Padé approximant
        ``(1 - sT/2) / (1 + sT/2)`` (unit gain, phase ``-2 atan(ωT/2)``), 0 = none.
        Discretized by the bilinear (Tustin) map, which keeps it exactly all-pass:
        ``F_k = c u_k + u_{k-1} - c F_{k-1}``, ``c = (1 - T/h)/(1 + T/h)``, phase
        ``-2 atan((T/h) tan(π f h))`` (→ ``-2 atan(π f T)`` for f h ≪ 1).
    bandwidth_hz : float or None
        Break frequency f_b [Hz] of a first-order lag ``F' = 2π f_b (F_cmd - F)``,
        discretized exactly (``a = exp(-2π f_b h)``); None = no lag.
    force_limit : float or (3,) or None
        |F| <= limit [N]; None = unlimited (the model's actuator ctrlrange still clamps).
    push_only : bool
        Bladders (Section 5.10): the active force can only push, F >= 0. Our reading: the
        active force is added to the passive seat element, so a push-only actuator is a
        clip at zero of the active force.
    observer_input : {"applied", "commanded"}
        Force the observer's B u uses. "applied" (default): each actuator has a force
        sensor (assumed: a load cell or bladder-pressure sensor), so the observer knows the
        real input; "commanded": the observer assumes the actuator is ideal.

    Raises
    ------
    ControlDesignError
        A negative or non-finite delay, a bandwidth not > 0, a force limit not positive
        (or not 1 or 3 numbers), an unknown ``observer_input``.

    Examples
    --------
    A 3 ms pure delay at h = 1 ms holds every command back three steps (phase -2π f τ):

    >>> import numpy as np
    >>> from ridecomfort_mj.control.actuators import Actuators
    >>> d = Actuators(delay=0.003).dynamics(1e-3)
    >>> [float(d.step(np.full(3, v))[0]) for v in (1.0, 2.0, 3.0, 4.0, 5.0)]
    [0.0, 0.0, 0.0, 1.0, 2.0]

    The Tustin Padé is all-pass: |(c z + 1) / (z + c)| = 1 on the unit circle; its step
    response starts at c (non-minimum-phase undershoot) and settles at the unit DC gain:

    >>> d = Actuators(pade_delay=0.02).dynamics(1e-3)
    >>> z = np.exp(1j * np.linspace(0.1, 3.0, 5))
    >>> np.abs((d.pade_c * z + 1) / (z + d.pade_c)).round(12)
    array([1., 1., 1., 1., 1.])
    >>> y = [float(d.step(np.ones(3))[0]) for _ in range(2000)]
    >>> round(y[0], 4), round(y[0] - (1 - 20) / (1 + 20), 12), round(y[-1], 9)
    (-0.9048, 0.0, 1.0)

    The first-order lag's exact discretization a = exp(-2π f_b h) is 3 dB down
    (1/√2 = 0.7071) at its bandwidth f_b:

    >>> a = Actuators(bandwidth_hz=5.0).dynamics(1e-3).lag_a
    >>> w = 2 * np.pi * 5.0
    >>> round(float(abs((1 - a) / (1 - a * np.exp(-1j * w * 1e-3)))), 4)
    0.7071

    Limits clip at ±limit, push-only at zero:

    >>> Actuators(force_limit=100.0, push_only=True).dynamics(1e-3).step([-50.0, 50.0, 500.0])
    array([  0.,  50., 100.])
    >>> Actuators(delay=-1.0)
    Traceback (most recent call last):
    ...
    ridecomfort_mj.errors.ControlDesignError: actuator delay must be a finite number >= 0 s, ...
    """

    delay: float = 0.0
    pade_delay: float = 0.0
    bandwidth_hz: float | None = None
    force_limit: float | Sequence[float] | None = None
    push_only: bool = False
    observer_input: str = "applied"

    def __post_init__(self):
        if not (math.isfinite(self.delay) and self.delay >= 0):
            raise ControlDesignError(
                f"actuator delay must be a finite number >= 0 s, got {self.delay!r}"
            )
        if not (math.isfinite(self.pade_delay) and self.pade_delay >= 0):
            raise ControlDesignError(
                f"pade_delay must be a finite number >= 0 s, got {self.pade_delay!r}"
            )
        if self.bandwidth_hz is not None and not (
            self.bandwidth_hz > 0 and math.isfinite(self.bandwidth_hz)
        ):
            raise ControlDesignError(
                f"bandwidth_hz must be > 0 Hz or None, got {self.bandwidth_hz!r}"
            )
        if self.force_limit is not None:
            fl = (
                np.broadcast_to(np.asarray(self.force_limit, float), (3,))
                if np.ndim(self.force_limit) == 0
                else np.asarray(self.force_limit, float)
            )
            if fl.shape != (3,) or np.any(~(fl > 0)):
                raise ControlDesignError(
                    f"force_limit must be a positive number or 3 positive numbers [N], "
                    f"got {self.force_limit!r}"
                )
        if self.observer_input not in ("applied", "commanded"):
            raise ControlDesignError(
                f"observer_input must be 'applied' or 'commanded', got {self.observer_input!r}"
            )

    def delay_steps(self, h: float) -> int:
        """The pure delay in whole steps of `h` [s].

        Parameters
        ----------
        h : float
            Timestep [s], > 0.

        Returns
        -------
        int
            ``round(delay / h)``.

        Examples
        --------
        >>> from ridecomfort_mj.control.actuators import Actuators
        >>> Actuators(delay=0.02).delay_steps(1e-3)
        20
        """
        return round(self.delay / h)

    def limits(self) -> np.ndarray | None:
        """Per-actuator force limits [N] (3,), or None.

        Returns
        -------
        ndarray (3,) or None
            A scalar limit broadcast to the three actuators [N]; None when unlimited.

        Examples
        --------
        >>> from ridecomfort_mj.control.actuators import Actuators
        >>> Actuators(force_limit=250.0).limits()
        array([250., 250., 250.])
        """
        if self.force_limit is None:
            return None
        return np.broadcast_to(np.asarray(self.force_limit, float), (3,)).copy()

    def is_ideal(self) -> bool:
        """No dynamics, no limits.

        Returns
        -------
        bool
            True when the applied force equals the command.

        Examples
        --------
        >>> from ridecomfort_mj.control.actuators import IDEAL, Actuators
        >>> IDEAL.is_ideal(), Actuators(push_only=True).is_ideal()
        (True, False)
        """
        return (
            self.delay == 0
            and self.pade_delay == 0
            and self.bandwidth_hz is None
            and self.force_limit is None
            and not self.push_only
        )

    def dynamics(self, h: float) -> ActuatorDynamics:
        """A fresh per-step realization at timestep `h` [s].

        Parameters
        ----------
        h : float
            Timestep [s], > 0.

        Returns
        -------
        ActuatorDynamics
            Initially at rest (zero buffers and states).
        """
        return ActuatorDynamics(self, h)


class ActuatorDynamics:
    """The per-step actuator model of :class:`Actuators` (state: delay buffer, Padé and lag
    states). :meth:`step` maps the command u_k (3,) [N] to the applied force.

    Parameters
    ----------
    act : Actuators
        The actuator description.
    h : float
        Timestep [s], > 0.

    Examples
    --------
    A Padé delay of exactly one timestep (T = h) gives c = 0: F_k = u_{k-1}, the one-step
    pure delay:

    >>> import numpy as np
    >>> from ridecomfort_mj.control.actuators import ActuatorDynamics, Actuators
    >>> d = ActuatorDynamics(Actuators(pade_delay=1e-3), 1e-3)
    >>> [float(d.step(np.full(3, v))[0]) for v in (1.0, 2.0, 3.0)]
    [0.0, 1.0, 2.0]
    """

    def __init__(self, act: Actuators, h: float):
        self.nd = act.delay_steps(h)
        self.buf = np.zeros((self.nd + 1, 3))
        self.k = 0
        r = act.pade_delay / h
        self.pade_c = (1.0 - r) / (1.0 + r) if act.pade_delay > 0 else None
        self.pade_u = np.zeros(3)  # u_{k-1}
        self.pade_f = np.zeros(3)  # F_{k-1}
        self.lag_a = (
            None if act.bandwidth_hz is None else math.exp(-2 * math.pi * act.bandwidth_hz * h)
        )
        self.lag_y = np.zeros(3)
        self.lim = act.limits()
        self.push = act.push_only

    def step(self, u: np.ndarray) -> np.ndarray:
        """Applied force of this step for command `u` [N].

        Parameters
        ----------
        u : array_like (3,)
            Commanded force of each actuator [N].

        Returns
        -------
        ndarray (3,)
            Applied force [N] after delay, Padé, lag, limit and push-only clip.
        """
        u = np.asarray(u, float)
        if self.nd:
            self.buf[self.k % (self.nd + 1)] = u
            u = self.buf[(self.k + 1) % (self.nd + 1)] if self.k >= self.nd else np.zeros(3)
        self.k += 1
        if self.pade_c is not None:
            f = self.pade_c * u + self.pade_u - self.pade_c * self.pade_f
            self.pade_u, self.pade_f = u, f
            u = f
        if self.lag_a is not None:
            self.lag_y = self.lag_a * self.lag_y + (1.0 - self.lag_a) * u
            u = self.lag_y
        if self.lim is not None:
            u = np.clip(u, -self.lim, self.lim)
        if self.push:
            u = np.maximum(u, 0.0)
        return u


def contact_gate(u: np.ndarray, sensordata: np.ndarray, pad_force_adr: np.ndarray) -> np.ndarray:
    """The active force a backrest pad passes on to the back (push-only pads).

    The lumbar and thorax actuators F_cL, F_cT act along the pad's line between backrest
    and spine. A pad only pushes: while it stands open (its contact force is 0) it passes
    no active force, and it cannot pull the back harder than its own compression pushes
    (the total ``F_pad + F_active`` stays >= 0; a stronger pull lifts the pad off). So for
    each gated actuator j, with the pad force ``f = sensordata[pad_force_adr[j]]``:
    ``u_j = 0`` if ``f <= 0``, else ``max(u_j, -f)``. The sensors are those of the last
    sample (the actuatorfrc sensor read at x_(k-1), the same latency as the observer's
    measurements); an address of -1 is an actuator not gated (F_cH: it moves the cushion,
    which carries the pelvis by its own one-sided element). The native loop
    (``control/native/closed_loop.c``) applies the same rule.

    Parameters
    ----------
    u : ndarray (3,)
        Applied force after the actuator dynamics [N] (F_cH, F_cL, F_cT).
    sensordata : ndarray
        MuJoCo's sensor values; the pads' contact forces [N] are >= 0 (pushing).
    pad_force_adr : ndarray (3,) of int
        Sensordata address of each actuator's pad force, -1 for none
        (:func:`ridecomfort_mj.control.plant.pad_force_sensors`).

    Returns
    -------
    ndarray (3,)
        The force passed on [N].

    Examples
    --------
    An open lumbar pad passes nothing; a closed thorax pad passes a push and a pull only
    down to its own compression force; the hip is not gated:

    >>> import numpy as np
    >>> sensors = np.array([0.0, 10.0])  # lumbar pad open, thorax pad pushing 10 N
    >>> contact_gate(np.array([-5.0, 8.0, -12.0]), sensors, np.array([-1, 0, 1]))
    array([ -5.,   0., -10.])
    """
    out = np.array(u, float)
    for j, adr in enumerate(pad_force_adr):
        if adr >= 0:
            f = float(sensordata[adr])
            out[j] = 0.0 if f <= 0.0 else max(out[j], -f)
    return out


def pade_phase(f, T: float) -> np.ndarray:
    """Closed-form phase [rad] of the first-order Padé delay ``(1 - sT/2)/(1 + sT/2)`` at
    frequency `f` [Hz]: ``-2 atan(π f T)`` (the pure delay's is ``-2π f T``).

    Parameters
    ----------
    f : array_like
        Frequency [Hz].
    T : float
        Delay [s].

    Returns
    -------
    ndarray
        Phase [rad], in (-π, 0].

    Examples
    --------
    At f = 1/(π T) the Padé lags by π/2, where the pure delay lags by 2 rad; at low
    frequency both agree (-2π f T):

    >>> import math
    >>> from ridecomfort_mj.control.actuators import pade_phase
    >>> float(pade_phase(1 / (math.pi * 0.2), 0.2)) == -math.pi / 2
    True
    >>> round(float(pade_phase(0.01, 0.2) / (-2 * math.pi * 0.01 * 0.2)), 4)
    1.0
    """
    return -2.0 * np.arctan(np.pi * np.asarray(f, float) * T)


IDEAL = Actuators()
