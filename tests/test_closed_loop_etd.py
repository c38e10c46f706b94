"""The closed loop (active seat, LQG) stepped by the passenger's ETD stepper (issue 21):
the exact sampled-data closed loop on a linear plant beyond RK4's limit, the C loop
bit-identical to the Python loop, and within 0.3 % of the same loop with the plant
stepped by RK4 at h / 8 on classes A-D and the bump."""

from __future__ import annotations

import control as ct
import mujoco
import numpy as np
import pytest
import scipy.linalg as sla

from ridecomfort_mj import control as ctl
from ridecomfort_mj import passenger as psg
from ridecomfort_mj.control import closed_loop as cl
from ridecomfort_mj.control import native as cnative
from ridecomfort_mj.control.plant import ARC_TERMS
from ridecomfort_mj.errors import ParameterError
from ridecomfort_mj.passenger import native as etd_native
from ridecomfort_mj.studies import timestep as ts

NATIVE = (
    cnative.library() is not None
    and cnative.numpy_gemv() is not None
    and etd_native.library() is not None
)
needs_native = pytest.mark.skipif(not NATIVE, reason="no C compiler or no NumPy cblas_dgemv")

K_SPRING = (1.0e6, 4.0e5, 2.0e5)  # N/m
C_DAMP = (200.0, 150.0, 100.0)  # N s/m
MASS = 1.0  # kg


def _linear_plant(n: int, h: float) -> ctl.Plant:
    """Three unit masses on springs and dampers (no gravity), each pushed by one of three
    motors named as the seat actuators, the first also by a 'drive' motor (the
    disturbance, a sine), positions measured: a linear MuJoCo plant."""
    bodies = "".join(
        f'<body><joint name="x{i}" type="slide" axis="1 0 0" stiffness="{k}" damping="{c}"/>'
        f'<geom type="sphere" size="0.01" mass="{MASS}" contype="0" conaffinity="0"/>'
        "</body>"
        for i, (k, c) in enumerate(zip(K_SPRING, C_DAMP))
    )
    motors = "".join(f'<motor name="{a}" joint="x{i}"/>' for i, a in enumerate(ctl.CONTROL_INPUTS))
    m = mujoco.MjModel.from_xml_string(
        f"""<mujoco><option gravity="0 0 0" timestep="{h}" integrator="RK4"/>
        <worldbody>{bodies}</worldbody>
        <actuator>{motors}<motor name="drive" joint="x0"/></actuator>
        <sensor>{"".join(f'<jointpos joint="x{i}"/>' for i in range(3))}</sensor></mujoco>"""
    )
    w = 20.0 * np.sin(2 * np.pi * 7.0 * h * np.arange(n))[:, None]
    drive = np.array([m.actuator("drive").id])

    def reset():
        d = mujoco.MjData(m)
        d.qpos[:] = (1e-3, -5e-4, 2e-4)
        mujoco.mj_forward(m, d)
        return d

    def set_inputs(d, k):
        d.ctrl[drive] = w[k]

    def signals(sens, qpos, qvel):  # the runaway check reads the six ARC terms
        return {term: qpos[:, i % 3] for i, term in enumerate(ARC_TERMS)}

    return ctl.Plant(
        model=m,
        reset=reset,
        actuator_ids=np.arange(3),
        measurement_adr=np.arange(3),
        set_inputs=set_inputs,
        n_steps=n,
        signals=signals,
        q0=dict.fromkeys(ARC_TERMS, 0.0),
        name="linear",
        input_ctrl=(drive, w),
    )


def test_etd_closed_loop_is_the_exact_sampled_data_loop_on_a_linear_plant():
    """On a linear plant the ETD step with the force held over it is the zero-order-hold
    solution, so the closed loop equals the discrete recursion x⁺ = e^{hA} x + Γ (u + w),
    x̂⁺ = Φ x̂ + Γ u + L y, u = -K x̂, at h = 10 ms, where |λ| h = 10 (RK4 diverges beyond
    2.785); the C loop too."""
    h, n = 1e-2, 200
    plant = _linear_plant(n, h)
    A = np.zeros((6, 6))
    A[:3, 3:] = np.eye(3)
    A[3:, :3] = -np.diag(K_SPRING) / MASS
    A[3:, 3:] = -np.diag(C_DAMP) / MASS
    B = np.vstack([np.zeros((3, 3)), np.eye(3) / MASS])
    C = np.hstack([np.eye(3), np.zeros((3, 3))])
    assert np.max(np.abs(np.linalg.eigvals(A))) * h > 3 * 2.785
    E = sla.expm(np.block([[A, B], [np.zeros((3, 9))]]) * h)
    Ad, Bd = E[:6, :6], E[:6, 6:]
    K = np.ascontiguousarray(ct.dlqr(Ad, Bd, np.diag([1e6] * 3 + [1.0] * 3), np.eye(3) * 1e-4)[0])
    S = sla.solve_discrete_are(Ad.T, C.T, np.eye(6) * 1e-6, np.eye(3) * 1e-10)
    L = Ad @ S @ C.T @ np.linalg.inv(C @ S @ C.T + np.eye(3) * 1e-10)  # predictor gain
    big = np.block([[Ad, -Bd @ K], [L @ C, Ad - L @ C - Bd @ K]])
    assert np.max(np.abs(np.linalg.eigvals(big))) < 1.0  # the sampled-data loop is stable
    comp = cl.Compensator(K, Ad - L @ C, Bd, L, np.zeros(3), h, n_plant=6)
    x = np.array([1e-3, -5e-4, 2e-4, 0, 0, 0])
    xh = np.zeros(6)
    xs, us = np.empty((n, 6)), np.empty((n, 3))
    w = plant.input_ctrl[1][:, 0]
    for k in range(n):
        xs[k] = x
        u = -K @ xh
        us[k] = u
        xh = comp.Phi @ xh + Bd @ u + L @ (C @ x)
        x = Ad @ x + Bd @ (u + np.array([w[k], 0.0, 0.0]))
    assert np.max(np.abs(us)) > 1.0  # the loop really acts (N)
    for native in (False, True) if NATIVE else (False,):
        run = ctl.run_closed_loop(plant, comp, stepper="etd", native=native)
        assert np.allclose(run.qpos, xs[:, :3], rtol=0, atol=1e-9 * 1e-3), native
        assert np.allclose(run.qvel, xs[:, 3:], rtol=0, atol=1e-9), native
        assert np.allclose(run.force, us, rtol=0, atol=1e-9 * np.max(np.abs(us))), native


def test_closed_loop_checks_its_stepper():
    plant = _linear_plant(10, 1e-2)
    with pytest.raises(ParameterError, match="stepper must be one of rk4, etd"):
        ctl.run_closed_loop(plant, None, stepper="euler")


def test_zoh_design_runs_at_the_etd_step_and_refuses_a_discrete_subsystem():
    pm = psg.load()
    lqg = cl.etd_design(pm, 2e-3)
    assert lqg.dt == 2e-3 and cl.compensator(lqg, 2e-3).h == 2e-3
    with pytest.raises(ctl.ControlDesignError, match="cannot run at h"):
        cl.compensator(lqg, 1e-3)
    with pytest.raises(ctl.ControlDesignError, match="continuous subsystem"):
        cl.zoh_subsystem(lqg.subsystem, 1e-3)
    # the same states, inputs and outputs as the continuous model, sampled at h
    sub_c, sub_d = lqg.subsystem, cl.zoh_subsystem(ctl.passenger_subsystem(pm, "continuous"), 2e-3)
    assert sub_d.sys.state_labels == sub_c.sys.state_labels
    assert sub_d.sys.input_labels == sub_c.sys.input_labels
    assert np.array_equal(sub_d.A, sub_c.A)


@pytest.fixture(scope="module")
def passenger_model():
    return psg.load()


@needs_native
def test_native_etd_closed_loop_is_bit_identical_to_the_python_loop(passenger_model):
    """Class D (the one-sided elements switch, new propagators mid-run), 2 ms, active
    and passive."""
    pm = passenger_model
    h = 2e-3
    plant = ctl.one_way_plant(cl.at_timestep(pm, h), ts.etd_seat_input("D", 1.5))
    for controller in (cl.etd_design(pm, h), None):
        a = ctl.run_closed_loop(plant, controller, stepper="etd", native=False)
        b = ctl.run_closed_loop(plant, controller, stepper="etd", native=True)
        assert np.array_equal(a.qpos, b.qpos) and np.array_equal(a.qvel, b.qvel)
        assert np.array_equal(a.force, b.force) and np.array_equal(a.force_cmd, b.force_cmd)
        assert all(np.array_equal(a.signals[k], b.signals[k]) for k in a.signals)
        if controller is not None:
            assert np.array_equal(a.x_hat, b.x_hat) and np.max(np.abs(a.force)) > 1.0
    assert mujoco.get_mjcb_control() is None


@pytest.mark.parametrize(
    ("excitation", "h"),
    [(e, 1e-3) for e in ("A", "B", "C", "D", "bump")] + [(e, 2e-3) for e in "ABCD"],
)
def test_etd_closed_loop_is_within_the_bound_of_rk4_at_an_eighth_of_its_step(
    passenger_model, excitation, h
):
    """ARC, the 24 disc r.m.s., the seat-track and head a_w and the three actuator force
    r.m.s. of the closed loop stepped by ETD at h within 0.3 % of the same loop (the same
    controller at h) with the plant stepped by RK4 at h / 8 (3 s on the car's seat track
    at 25 m/s). The bump at 2 ms exceeds the bound (ARC 0.35 %, docs/speed.md): the test
    holds ETD to where it is accepted."""
    r = ts.check_closed_loop_against_reference(
        h, ts.etd_seat_input(excitation, 3.0), passenger_model, label=excitation
    )
    assert r.diverged is None
    assert {"arc_eq84", "a_w_head_z", "force_hip_rms", "force_thorax_rms"} <= set(r.changes)
    assert r.worst[1] <= ts.ETD_TOLERANCE, r.worst


@pytest.mark.parametrize("excitation", ["A", "C", "bump"])
def test_default_rk4_closed_loop_is_converged_at_a_fixed_controller(passenger_model, excitation):
    """The stepper check of the default closed loop (RK4 at the limit rule's 1 ms): the same
    controller (designed and sampled at 1 ms), the plant stepped by RK4 at 1 ms against
    RK4 at 1/8 ms with the force held over the substeps, within 0.3 % on ARC, the discs,
    a_w and the actuator forces (docs/speed.md, "Step rule (default)": what moves with a
    redesign at h/4 is the controller's sample time, not the integration)."""
    h = passenger_model.model.opt.timestep
    assert h == pytest.approx(1e-3)
    r = ts.check_closed_loop_against_reference(
        h, ts.etd_seat_input(excitation, 3.0), passenger_model, stepper="rk4", label=excitation
    )
    assert r.diverged is None
    assert {"arc_eq84", "force_hip_rms", "force_lumbar_rms"} <= set(r.changes)
    assert r.worst[1] <= ts.ETD_TOLERANCE, r.worst
