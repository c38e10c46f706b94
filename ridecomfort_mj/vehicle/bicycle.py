"""The linear single-track (bicycle) model from the same parameters, a check of the steering
response."""

from __future__ import annotations

import dataclasses

import mujoco
import numpy as np

from ridecomfort_mj.errors import ParameterError
from ridecomfort_mj.vehicle.car import check_speed, load_model, set_initial_state
from ridecomfort_mj.vehicle.parameters import VehicleParameters

# ---------------------------------------------------------------- bicycle model


@dataclasses.dataclass(frozen=True)
class BicycleModel:
    """Linear single-track model (states lateral velocity v_y and yaw rate r).

    ``m (dv_y/dt + U r) = F_f + F_r``, ``I_z dr/dt = a F_f - b F_r``,
    ``F_f = C_f (delta - (v_y + a r)/U)``, ``F_r = -C_r (v_y - b r)/U``,
    with C_f = 2 C_y,f, C_r = 2 C_y,r (Dugoff's linear region: F_y = C_y tan(alpha)).
    Signs: x forward, y left, yaw rate r and steer angle delta positive to the left.

    Attributes
    ----------
    mass : float
        Total mass m [kg].
    yaw_inertia : float
        I_z about the vertical axis through the total CG [kg m^2].
    a, b : float
        Front and rear axle to the total CG [m].
    cf, cr : float
        Axle cornering stiffnesses [N/rad].

    Examples
    --------
    With Table 13's numbers about the sprung CG (a = 1.1314 m, b = 1.6736 m, M,
    C_f = 2 x 68000, C_r = 2 x 48000 N/rad) the car understeers: K = m (b C_r − a C_f) /
    (L C_f C_r) = 2.550e-4 rad s^2/m, and the yaw-rate gain at 20 m/s is
    U / (L + K U^2) = 6.88 1/s, below the neutral-steer U / L = 7.13 1/s:

    >>> from ridecomfort_mj.vehicle.bicycle import BicycleModel
    >>> from ridecomfort_mj.vehicle.parameters import VehicleParameters
    >>> p = VehicleParameters()
    >>> bm = BicycleModel(p.total_mass, p.yaw_inertia, p.a, p.b, 2 * p.cy_front, 2 * p.cy_rear)
    >>> round(bm.understeer_gradient * 1e4, 3)
    2.55
    >>> round(bm.yaw_rate_gain(20.0), 3), round(20.0 / bm.wheelbase, 3)
    (6.88, 7.13)

    The state space's DC gain is the steady-state gain (r, a_y = U r):

    >>> import numpy as np
    >>> A, B, C, D = bm.matrices(20.0)
    >>> dc = D - C @ np.linalg.solve(A, B)
    >>> bool(np.allclose(dc[:, 0], [bm.yaw_rate_gain(20.0), bm.lateral_acc_gain(20.0)]))
    True
    """

    mass: float  #: total mass [kg]
    yaw_inertia: float  #: about the vertical axis through the total CG [kg m^2]
    a: float  #: front axle to total CG [m]
    b: float  #: rear axle to total CG [m]
    cf: float  #: front axle cornering stiffness [N/rad]
    cr: float  #: rear axle cornering stiffness [N/rad]

    @property
    def wheelbase(self) -> float:
        """Wheelbase a + b [m]."""
        return self.a + self.b

    @property
    def understeer_gradient(self) -> float:
        """K = m (b C_r - a C_f) / (L C_f C_r) [rad s^2/m]; > 0 understeer."""
        return (
            self.mass * (self.b * self.cr - self.a * self.cf) / (self.wheelbase * self.cf * self.cr)
        )

    def yaw_rate_gain(self, speed: float) -> float:
        """Steady-state r / delta = U / (L + K U^2) [1/s].

        Parameters
        ----------
        speed : float
            Forward speed U [m/s].

        Returns
        -------
        float
            Yaw-rate gain [1/s] (rad/s per rad of steer).
        """
        return speed / (self.wheelbase + self.understeer_gradient * speed**2)

    def lateral_acc_gain(self, speed: float) -> float:
        """Steady-state a_y / delta = U^2 / (L + K U^2) [m/s^2/rad].

        Parameters
        ----------
        speed : float
            Forward speed U [m/s].

        Returns
        -------
        float
            Lateral-acceleration gain [m/s^2/rad].
        """
        return speed * self.yaw_rate_gain(speed)

    def matrices(self, speed: float):
        """Continuous (A, B, C, D): x = (v_y, r), u = delta, y = (yaw rate, a_y).

        Parameters
        ----------
        speed : float
            Forward speed U [m/s], > 0.

        Returns
        -------
        tuple of ndarray
            A (2, 2), B (2, 1), C (2, 2), D (2, 1); states [m/s, rad/s], input [rad],
            outputs [rad/s, m/s^2].

        Raises
        ------
        ParameterError
            A speed not > 0 (or outside the car's allowed range).
        """
        check_speed(speed)
        if speed <= 0:
            raise ParameterError("the bicycle model needs speed > 0 m/s")
        m, iz, a, b, cf, cr, u = (
            self.mass,
            self.yaw_inertia,
            self.a,
            self.b,
            self.cf,
            self.cr,
            speed,
        )
        A = np.array(
            [
                [-(cf + cr) / (m * u), -u - (a * cf - b * cr) / (m * u)],
                [-(a * cf - b * cr) / (iz * u), -(a * a * cf + b * b * cr) / (iz * u)],
            ]
        )
        B = np.array([[cf / m], [a * cf / iz]])
        C = np.array([[0.0, 1.0], A[0] + np.array([0.0, u])])
        D = np.array([[0.0], B[0]])
        return A, B, C, D

    def state_space(self, speed: float):
        """The model as a continuous ``control.StateSpace`` with named signals.

        Parameters
        ----------
        speed : float
            Forward speed U [m/s], > 0.

        Returns
        -------
        control.StateSpace
            States ``v_y, yaw_rate_state``, input ``delta``, outputs ``yaw_rate``,
            ``lateral_acc`` (units as :meth:`matrices`).
        """
        import control as ct

        A, B, C, D = self.matrices(speed)
        return ct.ss(
            A,
            B,
            C,
            D,
            states=["v_y", "yaw_rate_state"],
            inputs=["delta"],
            outputs=["yaw_rate", "lateral_acc"],
        )


def bicycle_model(
    params: VehicleParameters | None = None, model: mujoco.MjModel | None = None
) -> BicycleModel:
    """Bicycle model with the MuJoCo car's total mass, total CG and yaw inertia.

    Parameters
    ----------
    params : VehicleParameters, optional
        Default Table 13.
    model : mujoco.MjModel, optional
        A car model to read (default: built from `params`, without the scene).

    Returns
    -------
    BicycleModel
        Axle stiffnesses 2 C_y of Table 13; mass, CG and yaw inertia of every body of the
        chassis tree (sprung and unsprung).

    Examples
    --------
    The model's total mass is Table 13's M and its wheelbase L = 2.805 m:

    >>> from ridecomfort_mj.vehicle.bicycle import bicycle_model
    >>> bm = bicycle_model()
    >>> round(bm.mass, 2), round(bm.wheelbase, 3), bm.cf, bm.cr
    (1372.97, 2.805, 136000.0, 96000.0)
    """
    p = VehicleParameters() if params is None else params
    m = load_model(p, scene=False) if model is None else model
    d = mujoco.MjData(m)
    set_initial_state(m, d, p)
    ch = m.body("chassis").id
    bodies = [b for b in range(m.nbody) if m.body_rootid[b] == ch]
    mass = np.array([m.body_mass[b] for b in bodies])
    xi = np.array([d.xipos[b] for b in bodies])
    cg = (mass[:, None] * xi).sum(0) / mass.sum()
    iz = 0.0
    for b, mb, x in zip(bodies, mass, xi):
        rmat = d.ximat[b].reshape(3, 3)
        iz += (rmat @ np.diag(m.body_inertia[b]) @ rmat.T)[2, 2]
        iz += mb * ((x[0] - cg[0]) ** 2 + (x[1] - cg[1]) ** 2)
    x_front = d.xpos[m.body("knuckle_fl").id][0]
    x_rear = d.xpos[m.body("knuckle_rl").id][0]
    return BicycleModel(
        mass=float(mass.sum()),
        yaw_inertia=float(iz),
        a=float(x_front - cg[0]),
        b=float(cg[0] - x_rear),
        cf=2 * p.cy_front,
        cr=2 * p.cy_rear,
    )
