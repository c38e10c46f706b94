"""Tyre law of the spec (Sec. 3.1, Eq. 41-45, 56) and its MuJoCo callback adapter.

The law is a set of pure NumPy functions, vectorised over wheels, testable without MuJoCo:

* vertical force, compression-only spring (Eq. 56, k_t from Eq. 67):
  ``N = k_t max(q_t, 0)``, ``q_t = R_free - (z_wheel_centre - z_road)``;
* fore-aft slip (Eq. 41) ``s = (R_t w_t - U) / max(|R_t w_t|, |U|, v_reg)``, clipped to
  [-1, 1], and side-slip (Eq. 42) ``alpha = -atan(V / max(|U|, v_reg))``, with U, V the
  wheel-centre velocity along the wheel's own (steered) heading and its left normal;
* Dugoff forces (Eq. 43-45) ``F_temp = (C_x s, C_y tan(alpha)) / (1 - |s|)``,
  ``lambda = mu N / (2 |F_temp|)``, ``F = F_temp`` if ``lambda >= 1`` else
  ``F = 2 lambda (1 - lambda/2) F_temp``. The saturated branch is evaluated in the
  algebraically identical form ``F = mu N (1 - lambda/2) G / |G|`` with
  ``G = (C_x s, C_y tan(alpha))``, which stays finite at ``|s| = 1`` (locked or spinning
  wheel) and tends to ``mu N`` in magnitude as the slip grows.

The regularisation speed ``v_reg`` (:data:`V_REGULARIZATION`) is an assumption the spec
does not need (it never stops): Eq. 41-42 divide by the speed, which is 0 at standstill.
It also bounds the stiffness of the explicit wheel-spin/slip loop,
``R_t^2 C_x / (J_t v_reg) * dt < 2`` for stable explicit integration; with Table 13
(R_t = 0.313 m, C_x = 166050 N, J_t = 1.965 kg m^2) and dt = 1 ms, v_reg = 5 m/s gives
1.66. Above 5 m/s the law is exactly the spec's.

:class:`TyreForces` is the thin adapter: a context manager that installs a
``mjcb_passive`` callback for one model for the duration of a ``with`` block. The
callback evaluates the law at every wheel at its CURRENT position and velocity, with the
road height under the wheel centre, and adds the resulting contact-patch force into
``qfrc_passive`` with ``mj_applyFT`` (``qfrc_passive`` is rebuilt by MuJoCo on every
``mj_passive`` call, so nothing accumulates across evaluations). The forces depend on
positions and velocities only, not on ``ctrl``, so ``mjd_transitionFD`` sees them too
(it reuses ``qfrc_passive`` for ctrl perturbations). They are integrated explicitly.

Two implementations of the callback, bit-identical (tests): the Python hot path
(:meth:`TyreForces._apply_scalar`) and its C port (:mod:`ridecomfort_mj.vehicle.native`,
used by default when it builds: no GIL, 3-4x faster runs, threads in ``mujoco.rollout``).
"""

from __future__ import annotations

import ctypes
import dataclasses
import math
from collections.abc import Callable, Sequence

import mujoco
import numpy as np

from ridecomfort_mj.errors import ParameterError
from ridecomfort_mj.road import RoadProfile
from ridecomfort_mj.simcheck import RK4_STABILITY_LIMIT
from ridecomfort_mj.vehicle import native

#: Speed below which Eq. 41-42 are evaluated against this speed [m/s]; assumed, see module
#: docstring (standstill and explicit-integration stability).
V_REGULARIZATION = 5.0

CORNERS: tuple[str, ...] = ("fl", "fr", "rl", "rr")
_TINY = 1e-12  # guards divisions whose numerators vanish with the denominators


def normal_force(compression, vertical_stiffness):
    """Compression-only tyre spring, Eq. 56: ``N = k_t max(q_t, 0)`` [N].

    Parameters
    ----------
    compression : array_like
        Tyre compression q_t [m], positive when pressed into the road.
    vertical_stiffness : array_like
        k_t [N/m] (Eq. 67).

    Returns
    -------
    ndarray
        Normal force N >= 0 [N]; zero while the tyre is off the road (q_t < 0).

    Examples
    --------
    A linear spring in compression, no pull when the wheel lifts off:

    >>> from ridecomfort_mj.vehicle import tyre
    >>> tyre.normal_force([0.01, 0.0, -0.01], 2.0e5)
    array([2000.,    0.,    0.])
    """
    return np.asarray(vertical_stiffness) * np.maximum(np.asarray(compression, float), 0.0)


def slip(u, v, wheel_speed, radius, *, v_reg: float = V_REGULARIZATION):
    """Fore-aft slip s (Eq. 41) and side-slip angle alpha (Eq. 42).

    Parameters
    ----------
    u, v : array_like
        Wheel-centre velocity along the wheel heading and its left normal [m/s].
    wheel_speed : array_like
        Wheel angular velocity about its axle, positive when rolling forward [rad/s].
    radius : array_like
        Rolling radius R_t [m].
    v_reg : float
        Regularisation speed [m/s] (see module docstring).

    Returns
    -------
    s : ndarray
        Fore-aft slip [-], in [-1, 1]; > 0 when driving, < 0 when braking.
    alpha : ndarray
        Side-slip angle [rad]; positive alpha gives a positive (leftward) force.

    Examples
    --------
    Free rolling (R_t w_t = U) has no slip; a wheel spinning 2 % faster than it rolls
    has s = 0.02 / 1.02, and a leftward drift V = 1 m/s at U = 20 m/s gives
    alpha = -atan(1/20):

    >>> import math
    >>> from ridecomfort_mj.vehicle import tyre
    >>> s, alpha = tyre.slip(20.0, 0.0, 20.0 / 0.313, 0.313)
    >>> float(s), float(alpha)
    (0.0, -0.0)
    >>> s, alpha = tyre.slip(20.0, 1.0, 1.02 * 20.0 / 0.313, 0.313)
    >>> bool(math.isclose(s, 0.02 / 1.02)), bool(math.isclose(alpha, -math.atan(0.05)))
    (True, True)
    """
    u = np.asarray(u, float)
    v = np.asarray(v, float)
    rw = np.asarray(radius, float) * np.asarray(wheel_speed, float)
    au = np.abs(u)
    den = np.maximum(np.maximum(np.abs(rw), au), v_reg)
    s = np.minimum(np.maximum((rw - u) / den, -1.0), 1.0)
    alpha = -np.arctan(v / np.maximum(au, v_reg))
    return s, alpha


def dugoff(s, alpha, normal, cx, cy, mu):
    """Dugoff horizontal tyre forces, Eq. 43-45.

    Parameters
    ----------
    s : array_like
        Fore-aft slip [-], |s| <= 1.
    alpha : array_like
        Side-slip angle [rad], |alpha| < pi/2.
    normal : array_like
        Normal load N >= 0 [N].
    cx, cy : array_like
        Longitudinal and lateral tyre coefficients C_x [N], C_y [N/rad] (Table 13).
    mu : array_like
        Friction coefficient [-] (Table 13).

    Returns
    -------
    fx, fy : ndarray
        Longitudinal and lateral force in the wheel frame [N]; |(fx, fy)| <= mu N.

    Examples
    --------
    Table 13's front tyre (C_x = 166050 N, C_y = 68000 N/rad, mu = 0.75) at N = 4000 N.
    No slip, no force; small slip is in the linear range (lambda >= 1, Eq. 43):
    F_x = C_x s / (1 - |s|), F_y = C_y tan(alpha):

    >>> import math
    >>> from ridecomfort_mj.vehicle import tyre
    >>> fx, fy = tyre.dugoff(0.0, 0.0, 4000.0, 166050.0, 68000.0, 0.75)
    >>> float(fx), float(fy)
    (0.0, 0.0)
    >>> fx, fy = tyre.dugoff(0.001, 0.0, 4000.0, 166050.0, 68000.0, 0.75)
    >>> bool(math.isclose(fx, 166050.0 * 0.001 / 0.999))
    True
    >>> fx, fy = tyre.dugoff(0.0, 0.001, 4000.0, 166050.0, 68000.0, 0.75)
    >>> bool(math.isclose(fy, 68000.0 * math.tan(0.001)))
    True

    At alpha = 0.3 rad the linear force C_y tan(alpha) = 21 kN would exceed
    mu N = 3000 N; Eq. 44-45 give lambda = mu N / (2 C_y tan(alpha)) and
    |F| = mu N (1 - lambda / 2), below the friction limit:

    >>> fx, fy = tyre.dugoff(0.0, 0.3, 4000.0, 166050.0, 68000.0, 0.75)
    >>> lam = 3000.0 / (2 * 68000.0 * math.tan(0.3))
    >>> bool(math.isclose(fy, 3000.0 * (1 - lam / 2))), bool(fy < 3000.0)
    (True, True)
    """
    s = np.asarray(s, float)
    normal = np.maximum(np.asarray(normal, float), 0.0)
    gx = np.asarray(cx, float) * s
    gy = np.asarray(cy, float) * np.tan(alpha)
    # g = |G|; where g = 0 both components are 0 and any finite scale gives F = 0.
    g = np.maximum(np.sqrt(gx * gx + gy * gy), _TINY)
    d = 1.0 - np.abs(s)
    mun = np.asarray(mu, float) * normal
    lam = mun * d / (2.0 * g)  # Eq. 44
    # Eq. 43 where lambda >= 1 (this implies d > 0); Eq. 45 rewritten without the
    # 1/(1-|s|) factor elsewhere: 2 lam (1 - lam/2) / d = mu N (1 - lam/2) / g.
    scale = np.where(lam >= 1.0, 1.0 / np.maximum(d, _TINY), mun * (1.0 - 0.5 * lam) / g)
    return scale * gx, scale * gy


def tyre_force_scalar(
    u: float,
    v: float,
    wheel_speed: float,
    compression: float,
    k_t: float,
    radius: float,
    cx: float,
    cy: float,
    mu: float,
    v_reg: float = V_REGULARIZATION,
) -> tuple[float, float, float, float, float]:
    """The whole law for one wheel in plain floats: (fx [N], fy [N], N [N], s, alpha [rad]).

    Same equations as :func:`normal_force`, :func:`slip` and :func:`dugoff` (a test checks
    they agree); this form is ~10x faster per wheel than NumPy on 4-element arrays and is
    what the callback uses.

    Parameters
    ----------
    u, v : float
        Wheel-centre velocity along the wheel heading and its left normal [m/s].
    wheel_speed : float
        Wheel angular velocity about its axle, positive rolling forward [rad/s].
    compression : float
        Tyre compression q_t [m] (Eq. 56), positive into the road.
    k_t : float
        Vertical tyre stiffness [N/m] (Eq. 67).
    radius : float
        Rolling radius R_t [m].
    cx, cy : float
        Dugoff coefficients C_x [N], C_y [N/rad] (Table 13).
    mu : float
        Friction coefficient [-].
    v_reg : float
        Regularisation speed [m/s].

    Returns
    -------
    tuple of float
        ``(fx, fy, N, s, alpha)``: wheel-frame forces [N], normal force [N], slip [-],
        side-slip angle [rad].

    Examples
    --------
    The scalar law agrees with the vectorised functions (here at s = 0.02 / 1.02,
    alpha = -atan(0.05), q_t = 0.02 m):

    >>> import math
    >>> from ridecomfort_mj.vehicle import tyre
    >>> fx, fy, n, s, alpha = tyre.tyre_force_scalar(
    ...     20.0, 1.0, 1.02 * 20.0 / 0.313, 0.02, 2.0e5, 0.313, 166050.0, 68000.0, 0.75
    ... )
    >>> n
    4000.0
    >>> gx, gy = tyre.dugoff(s, alpha, n, 166050.0, 68000.0, 0.75)
    >>> bool(math.isclose(fx, gx)), bool(math.isclose(fy, gy))
    (True, True)
    """
    n = k_t * compression if compression > 0.0 else 0.0
    rw = radius * wheel_speed
    au = abs(u)
    den = max(abs(rw), au, v_reg)
    sl = (rw - u) / den
    sl = 1.0 if sl > 1.0 else (-1.0 if sl < -1.0 else sl)
    gx = cx * sl
    tan_alpha = -v / (au if au > v_reg else v_reg)  # Eq. 42
    gy = cy * tan_alpha
    g = math.sqrt(gx * gx + gy * gy)
    if g <= 0.0 or n <= 0.0:
        return 0.0, 0.0, n, sl, math.atan(tan_alpha)
    d = 1.0 - abs(sl)
    mun = mu * n
    lam = mun * d / (2.0 * g)
    scale = 1.0 / d if lam >= 1.0 else mun * (1.0 - 0.5 * lam) / g
    return scale * gx, scale * gy, n, sl, math.atan(tan_alpha)


@dataclasses.dataclass(frozen=True)
class TyreSet:
    """Per-corner tyre parameters, arrays ordered as :data:`CORNERS` (fl, fr, rl, rr).

    Attributes
    ----------
    vertical_stiffness : ndarray (4,)
        k_t [N/m], Eq. 67.
    free_radius : ndarray (4,)
        Undeflected radius [m]: rolling radius plus the static compression of Eq. 72, so
        that at rest the wheel centres are at R_t above the road (Fig. 19).
    rolling_radius : ndarray (4,)
        R_t in Eq. 41 [m], Table 13.
    cx, cy : ndarray (4,)
        Dugoff coefficients [N], [N/rad], Table 13.
    mu : ndarray (4,)
        Friction coefficient [-], Table 13.

    Examples
    --------
    :meth:`VehicleParameters.tyres` fills it from Table 13: front C_y = 68000 N/rad,
    rear 48000 N/rad, R_t = 0.313 m:

    >>> from ridecomfort_mj.vehicle.parameters import VehicleParameters
    >>> t = VehicleParameters().tyres()
    >>> t.cy
    array([68000., 68000., 48000., 48000.])
    >>> t.rolling_radius
    array([0.313, 0.313, 0.313, 0.313])
    """

    vertical_stiffness: np.ndarray
    free_radius: np.ndarray
    rolling_radius: np.ndarray
    cx: np.ndarray
    cy: np.ndarray
    mu: np.ndarray


class TyreState:
    """Last evaluated tyre quantities, per corner (overwritten on every evaluation).

    All live in one (7, 4) array :attr:`values` (rows in :attr:`FIELDS` order) so a run can
    record them with one copy; the named attributes are views of its rows.

    Attributes
    ----------
    values : ndarray (7, 4)
        Rows: normal force [N], fx [N], fy [N] (wheel frame), slip [-], slip angle [rad],
        compression [m], road height [m]; columns fl, fr, rl, rr.

    Examples
    --------
    >>> from ridecomfort_mj.vehicle.tyre import TyreState
    >>> st = TyreState()
    >>> st.values[0] = 1000.0
    >>> st.normal_force
    array([1000., 1000., 1000., 1000.])
    """

    FIELDS = ("normal_force", "fx", "fy", "slip", "slip_angle", "compression", "road_height")

    def __init__(self):
        self.values = np.zeros((len(self.FIELDS), 4))

    normal_force = property(lambda self: self.values[0], doc="N [N]")
    fx = property(lambda self: self.values[1], doc="longitudinal force, wheel frame [N]")
    fy = property(lambda self: self.values[2], doc="lateral force, wheel frame [N]")
    slip = property(lambda self: self.values[3], doc="fore-aft slip s [-]")
    slip_angle = property(lambda self: self.values[4], doc="side-slip angle alpha [rad]")
    compression = property(lambda self: self.values[5], doc="tyre compression q_t [m]")
    road_height = property(lambda self: self.values[6], doc="road height under wheel [m]")

    def __repr__(self) -> str:
        return (
            "TyreState("
            + ", ".join(
                f"{k}={np.array2string(v, precision=4)}" for k, v in zip(self.FIELDS, self.values)
            )
            + ")"
        )


def slip_loop_rate(tyres: TyreSet, spin_inertia) -> float:
    """Rate of the explicit wheel-spin/slip loop at the regularisation speed [1/s].

    ``d(omega)/dt = -(R_t^2 C_x / (J_t v_reg)) (omega - U/R_t)`` in the linear region:
    the largest ``R_t^2 C_x / (J_t v_reg)`` of the four wheels, ``spin_inertia`` J_t
    [kg m^2] per wheel. An explicit step h is stable for rate * h < 2 (Euler-type) or
    < 2.78 (RK4); Table 13 gives 1656 1/s.

    Parameters
    ----------
    tyres : TyreSet
        Per-corner tyre parameters (R_t [m], C_x [N] used).
    spin_inertia : array_like
        Spin inertia J_t of each wheel about its axle [kg m^2].

    Returns
    -------
    float
        Largest loop rate of the four wheels [1/s].

    Examples
    --------
    Table 13 (R_t = 0.313 m, C_x,f = 166050 N, J_t = 1.965 kg m^2), v_reg = 5 m/s:
    0.313^2 * 166050 / (1.965 * 5) = 1656 1/s:

    >>> from ridecomfort_mj.vehicle import tyre
    >>> from ridecomfort_mj.vehicle.parameters import VehicleParameters
    >>> round(tyre.slip_loop_rate(VehicleParameters().tyres(), 1.965))
    1656
    """
    return float(
        np.max(
            np.asarray(tyres.rolling_radius) ** 2
            * np.asarray(tyres.cx)
            / (np.asarray(spin_inertia, float) * V_REGULARIZATION)
        )
    )


RoadHeight = Callable[[np.ndarray, np.ndarray], np.ndarray]

_INSTALLED: set[int] = set()


class TyreForces:
    """Context manager installing the tyre forces of one car model as ``mjcb_passive``.

    Usage (needs a car model; see :func:`ridecomfort_mj.vehicle.car.load_model`):

    >>> with TyreForces(model, tyres, road.height) as tf:   # doctest: +SKIP
    ...     mujoco.mj_step(model, data, nstep=1000)
    ...     tf.state.normal_force

    Parameters
    ----------
    model : mujoco.MjModel
        A model holding bodies ``knuckle_<c>`` and ``wheel_<c>`` for c in fl, fr, rl, rr
        (prefix allowed) and hinges ``spin_<c>``; the wheel body origin is the wheel centre.
    tyres : TyreSet
        Per-corner parameters.
    road_height : callable
        ``road_height(x, y) -> z`` [m], vectorised, world coordinates.
    prefix : str
        Name prefix of the car's elements (e.g. after ``MjSpec.attach``).
    road_height_scalar : callable, optional
        ``road_height_scalar(x, y) -> z`` [m] for one point (the Python hot path); default:
        the road's ``height_at`` when ``road_height`` is a bound method of a road, else a
        wrapper of ``road_height``.

    native : bool, optional
        Use the C callback of :mod:`ridecomfort_mj.vehicle.native` (bit-identical to the
        Python one, ~3-4x faster runs, no GIL, so ``mujoco.rollout`` threads run in
        parallel). ``None`` (default): native when the library builds, the road is a
        :class:`~ridecomfort_mj.road.RoadProfile` (``road_height`` its ``height``) and no
        foreign Python callback is installed; else Python. ``True`` raises
        :class:`ParameterError` when that is not possible; ``False`` forces Python.

    Any callback installed before is kept and called for every model (chained); it is
    restored on exit. Installing twice for the same model is refused (the forces would be
    counted twice). The forces are computed per ``MjData`` (several datas, e.g. from
    ``mujoco.rollout``, are fine); :attr:`state` holds the last evaluation of any of them.
    :attr:`is_native` says which path is installed (set on entering the ``with`` block).

    Raises
    ------
    ParameterError
        If the timestep is too large for the explicit slip loop
        (:func:`slip_loop_rate` x dt >= 2, RK4: 2.78), or ``native=True`` cannot be met.
    RuntimeError
        On entering, if tyre forces are already installed for this model.
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        tyres: TyreSet,
        road_height: RoadHeight,
        *,
        prefix: str = "",
        road_height_scalar: Callable[[float, float], float] | None = None,
        native: bool | None = None,
    ):
        self.model = model
        self.native = native
        self.is_native = False
        self.tyres = tyres
        self.road_height = road_height
        if road_height_scalar is None:
            road_height_scalar = getattr(getattr(road_height, "__self__", None), "height_at", None)
        if road_height_scalar is None:

            def road_height_scalar(x, y):
                return float(
                    road_height(
                        np.array([x]),
                        np.array([y]),
                    )[0]
                )

        self.road_height_scalar = road_height_scalar
        self._par = [
            tuple(
                float(getattr(tyres, f)[i])
                for f in ("free_radius", "vertical_stiffness", "rolling_radius", "cx", "cy", "mu")
            )
            for i in range(4)
        ]
        self._address = model._address
        self._wheel = np.array([model.body(f"{prefix}wheel_{c}").id for c in CORNERS])
        self._knuckle = np.array([model.body(f"{prefix}knuckle_{c}").id for c in CORNERS])
        self._root = model.body_rootid[self._wheel]
        # Explicit stability of the wheel-spin/slip loop at the lowest (regularised) speed:
        # d(omega)/dt = -(R^2 C_x / (J_t v_reg)) (omega - U/R); Euler-type steps need
        # rate * dt < 2 (RK4: < 2.78).
        rate = slip_loop_rate(tyres, model.body_inertia[self._wheel, 1])
        limit = (
            RK4_STABILITY_LIMIT if model.opt.integrator == mujoco.mjtIntegrator.mjINT_RK4 else 2.0
        )
        if rate * model.opt.timestep >= limit:
            raise ParameterError(
                f"timestep {model.opt.timestep:g} s too large for the explicit tyre slip loop "
                f"(rate {rate:.0f} 1/s at v_reg = {V_REGULARIZATION} m/s): use dt < "
                f"{limit / rate:.2e} s"
            )
        self._wheel_list = [int(b) for b in self._wheel]
        self._knuckle_list = [int(b) for b in self._knuckle]
        self._root_list = [int(b) for b in self._root]
        self._wheels = list(zip(self._wheel_list, self._knuckle_list, self._root_list, self._par))
        self._prev = None
        self._zeros = np.zeros(3)
        self._force = np.zeros((4, 3))
        self._point = np.zeros((4, 3))
        self._calls = 0
        self._entry = None
        self._prev_native = False
        self._record: np.ndarray | None = None  # per-step record (record_steps), Python path
        self._record_calls = 0
        self._per_step = 1
        self._lib = None
        self.state = TyreState()

    @property
    def calls(self) -> int:
        """Evaluations of the law for this model so far (either path)."""
        return self._calls + (int(self._entry.calls) if self._entry is not None else 0)

    def _native_road(self):
        """The RoadProfile behind ``road_height``, if the C port of its lookup applies."""
        prof = getattr(self.road_height, "__self__", None)
        if (
            isinstance(prof, RoadProfile)
            and getattr(self.road_height, "__func__", None) is RoadProfile.height
            and type(prof).height_at is RoadProfile.height_at
        ):
            return prof
        return None

    def _native_entry(self, lib, prof: RoadProfile):
        e = native.TyreEntry()
        e.model = self._address
        for i in range(4):
            e.wheel[i], e.knuckle[i], e.root[i] = (
                self._wheel_list[i],
                self._knuckle_list[i],
                self._root_list[i],
            )
            for k in range(6):
                e.par[i][k] = self._par[i][k]
        e.v_reg = V_REGULARIZATION
        # the arrays live as long as this object (the C side keeps raw pointers)
        self._road_arrays = [
            np.ascontiguousarray(a, dtype=np.float64) for a in (prof.x, prof.z_left, prof.z_right)
        ]
        e.road_x, e.road_zl, e.road_zr = (a.ctypes.data for a in self._road_arrays)
        e.road_n = len(self._road_arrays[0])
        e.track = float(prof.track)
        e.state = self.state.values.ctypes.data
        return e

    def _choose_native(self, prev):
        """The native library if this installation can use it, else None (see ``native``)."""
        if self.native is False:
            return None
        why = None
        lib = native.library()
        prof = self._native_road()
        if lib is None:
            why = "the native library is unavailable (see the warning above)"
        elif prof is None:
            why = "road_height is not a RoadProfile's height method"
        elif prev is not None and not native.is_native_callback(prev):
            why = "another Python mjcb_passive callback is installed"
        if why is None:
            return lib, prof
        if self.native:
            raise ParameterError(
                f"native=True but the native tyre callback cannot be used: "
                f"{why}; pass native=None to fall back to Python"
            )
        return None

    def __enter__(self) -> TyreForces:
        if self._address in _INSTALLED:
            raise RuntimeError(
                "tyre forces are already installed for this model; nesting would apply them twice"
            )
        self._prev = mujoco.get_mjcb_passive()
        chosen = self._choose_native(self._prev)
        if chosen is not None:
            lib, prof = chosen
            entry = self._native_entry(lib, prof)
            if lib.rc_register(ctypes.byref(entry)) < 0:
                raise RuntimeError("too many native tyre models installed at once")
            self._entry, self._lib, self.is_native = entry, lib, True
            _INSTALLED.add(self._address)
            mujoco.set_mjcb_passive(lib.passive)  # one C callback serves every entry
            return self
        self.is_native = False
        self._prev_native = native.is_native_callback(self._prev)
        _INSTALLED.add(self._address)
        mujoco.set_mjcb_passive(self._callback)
        return self

    def record_steps(self, out: np.ndarray | None) -> int:
        """Copy the tyre state of every following ``mj_step`` into `out` (either path).

        ``out`` is a C-contiguous float64 array (n, 7, 4) (:attr:`TyreState.FIELDS` rows);
        row k receives the *first* evaluation within the k-th step from now: the one at
        the step's start time t_k, where MuJoCo computes the sensors too (RK4 evaluates
        three more stages after it; implicitfast only this one). The native callback
        writes the rows itself, so runs stepped in C (``mujoco.rollout``) keep their
        records. A loop with other MuJoCo calls between its steps calls
        :meth:`mark_step` before each. ``None`` stops recording. Returns the evaluations
        counted since the previous call or mark (to check the evaluations per step).

        Parameters
        ----------
        out : ndarray (n, 7, 4) or None
            Destination, C-contiguous float64; rows as :attr:`TyreState.FIELDS` (SI
            units: N, N, N, -, rad, m, m).

        Returns
        -------
        int
            Evaluations since the previous call or mark.

        Raises
        ------
        ValueError
            `out` not a C-contiguous float64 array of shape (n, 7, 4).
        """
        done = int(self._entry.record_calls) if self._entry is not None else self._record_calls
        if out is not None and not (
            out.dtype == np.float64
            and out.flags.c_contiguous
            and out.ndim == 3
            and out.shape[1:] == (len(TyreState.FIELDS), 4)
        ):
            raise ValueError("out must be a C-contiguous float64 array (n, 7, 4)")
        rk4 = self.model.opt.integrator == mujoco.mjtIntegrator.mjINT_RK4
        self._per_step = 4 if rk4 else 1
        self._record = out  # kept alive while C writes into it
        self._record_calls = 0
        if self._entry is not None:
            e = self._entry
            e.calls_per_step = self._per_step
            e.record, e.record_n = (None, 0) if out is None else (out.ctypes.data, out.shape[0])
            e.record_calls = 0
        return done

    def mark_step(self, k: int) -> None:
        """The next evaluation is the first of step k (see :meth:`record_steps`).

        Parameters
        ----------
        k : int
            Index of the coming step in the recording array.
        """
        if self._entry is not None:
            self._entry.record_calls = k * self._per_step
        else:
            self._record_calls = k * self._per_step

    def __exit__(self, *exc) -> None:
        mujoco.set_mjcb_passive(self._prev)
        if self._entry is not None:
            self._lib.rc_unregister(ctypes.byref(self._entry))
            self._calls += int(self._entry.calls)
            self._entry = None
        _INSTALLED.discard(self._address)
        self._prev = None

    def evaluate(self, data: mujoco.MjData) -> np.ndarray:
        """Evaluate the law for ``data`` (kinematics and velocities must be current).

        Returns the world-frame contact forces (4 x 3) [N] and updates :attr:`state` and the
        application points; does not touch ``data``.

        Parameters
        ----------
        data : mujoco.MjData
            Data of the model this instance was built for, after ``mj_forward`` (or a
            step) so that ``xpos``, ``xmat``, ``cvel`` and ``subtree_com`` are current.

        Returns
        -------
        ndarray (4, 3)
            Contact-patch force of each corner in world axes [N] (z up).
        """
        t = self.tyres
        centre = data.xpos[self._wheel]  # (4, 3) wheel centres
        rot = data.xmat[self._knuckle].reshape(4, 3, 3)  # steered frame, no spin
        cvel = data.cvel[self._wheel]  # (4, 6) [rot; lin] about subtree_com of the root
        omega = cvel[:, :3]
        r = centre - data.subtree_com[self._root]
        vel = cvel[:, 3:] + _cross(omega, r)
        hx = rot[:, 0:2, 0]  # heading projected on the road plane
        hx = hx / np.sqrt((hx * hx).sum(1))[:, None]
        u = vel[:, 0] * hx[:, 0] + vel[:, 1] * hx[:, 1]
        v = -vel[:, 0] * hx[:, 1] + vel[:, 1] * hx[:, 0]
        spin = (omega * rot[:, :, 1]).sum(1)  # absolute, about the axle
        zr = np.asarray(self.road_height(centre[:, 0], centre[:, 1]), float)
        q = t.free_radius - (centre[:, 2] - zr)
        n = normal_force(q, t.vertical_stiffness)
        s, alpha = slip(u, v, spin, t.rolling_radius)
        fx, fy = dugoff(s, alpha, n, t.cx, t.cy, t.mu)
        f = self._force
        f[:, 0] = fx * hx[:, 0] - fy * hx[:, 1]
        f[:, 1] = fx * hx[:, 1] + fy * hx[:, 0]
        f[:, 2] = n
        p = self._point
        p[:, :2] = centre[:, :2]
        p[:, 2] = zr
        self.state.values[:] = (n, fx, fy, s, alpha, q, zr)
        return f

    def _callback(self, m, d) -> None:
        if m._address == self._address:
            self._calls += 1
            self._apply_scalar(m, d)
            if self._record is not None:  # as dugoff.c: the first evaluation of a step
                c = self._record_calls
                self._record_calls = c + 1
                k, first = divmod(c, self._per_step)
                if first == 0 and k < len(self._record):
                    self._record[k] = self.state.values
        if self._prev is not None:
            if self._prev_native:  # a C function pointer: hand it the raw structs
                self._prev(m._address, d._address)
            else:
                self._prev(m, d)

    def _apply_scalar(self, m, d) -> None:
        """Hot path: the same computation as :meth:`evaluate`, in floats per wheel."""
        xpos = d.xpos.tolist()
        xmat = d.xmat.tolist()
        cvel = d.cvel.tolist()
        com = d.subtree_com.tolist()
        vals = self.state.values
        # scratch per call: mujoco.rollout threads may interleave callbacks (GIL switches)
        f, pt, zeros = np.empty(3), np.empty(3), self._zeros
        height = self.road_height_scalar
        qfrc = d.qfrc_passive
        apply_ft = mujoco.mj_applyFT
        law = tyre_force_scalar
        sqrt = math.sqrt
        for i, (b, k, root, (free_r, kt, rad, cx, cy, mu)) in enumerate(self._wheels):
            px, py, pz = xpos[b]
            r = xmat[k]
            wx, wy, wz, vx, vy, _vz = cvel[b]
            cx_, cy_, cz_ = com[root]
            rx, ry, rz = px - cx_, py - cy_, pz - cz_
            vx += wy * rz - wz * ry
            vy += wz * rx - wx * rz
            hx, hy = r[0], r[3]
            hn = sqrt(hx * hx + hy * hy)
            hx /= hn
            hy /= hn
            zr = height(px, py)
            q = free_r - (pz - zr)
            fx, fy, n, sl, al = law(
                vx * hx + vy * hy,
                vy * hx - vx * hy,
                wx * r[1] + wy * r[4] + wz * r[7],
                q,
                kt,
                rad,
                cx,
                cy,
                mu,
            )
            f[0] = fx * hx - fy * hy
            f[1] = fx * hy + fy * hx
            f[2] = n
            pt[0] = px
            pt[1] = py
            pt[2] = zr
            apply_ft(m, d, f, zeros, pt, b, qfrc)
            vals[:, i] = (n, fx, fy, sl, al, q, zr)


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise cross product of (k, 3) arrays (np.cross is slow for small arrays)."""
    out = np.empty_like(a)
    out[:, 0] = a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1]
    out[:, 1] = a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2]
    out[:, 2] = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
    return out


def corner_array(values: Sequence[float]) -> np.ndarray:
    """Array of four per-corner values in :data:`CORNERS` order.

    Parameters
    ----------
    values : sequence of float
        One value per corner, in the order fl, fr, rl, rr.

    Returns
    -------
    ndarray (4,)
        The values as floats.

    Raises
    ------
    ParameterError
        If there are not exactly four values.

    Examples
    --------
    >>> from ridecomfort_mj.vehicle import tyre
    >>> tyre.corner_array([1, 2, 3, 4])
    array([1., 2., 3., 4.])
    >>> tyre.corner_array([1, 2])
    Traceback (most recent call last):
    ...
    ridecomfort_mj.errors.ParameterError: expected 4 values for corners ...got shape (2,)
    """
    a = np.asarray(values, float)
    if a.shape != (4,):
        raise ParameterError(f"expected 4 values for corners {CORNERS}, got shape {a.shape}")
    return a
