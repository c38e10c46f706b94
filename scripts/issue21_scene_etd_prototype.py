"""Issue 21, measurement only (not in the package): the switched ETD1 stepper on the ride
scene (car + seat + passenger), the tyre forces (native mjcb_passive callback) inside f,
against the scene by RK4 at h/8 on the same road (docs/speed.md, section 6c).

It patches the car's step loop (``mujoco.mj_step`` while ``vehicle.run`` steps, the
evaluation-count check and the explicit slip-loop check of ``TyreForces``): do not reuse.

    PYTHONPATH=. python scripts/issue21_scene_etd_prototype.py 6 A,B,C,D,E,bump 1e-3,2e-3,4e-3

prints one JSON line per road and step: ETD's worst change (figure, %, ARC %), its wall
time, the number of engagement patterns met, and RK4 at h against the same reference.
"""

import json
import sys
import time

import mujoco
import numpy as np

from ridecomfort_mj import passenger as psg
from ridecomfort_mj import road, scene, vehicle
from ridecomfort_mj.passenger import etd
from ridecomfort_mj.studies import timestep as ts
from ridecomfort_mj.vehicle import car
from ridecomfort_mj.vehicle import tyre as tyre_mod

car._check_evaluations = lambda s, n: None  # ETD: 1 evaluation per step (+ linearizations)


def lin_tangent(m, q, v, u, eps=1e-6):
    """Continuous A = d(qdot_tangent, qacc)/d(dq, v) by central differences of mj_forward,
    positions perturbed in the tangent space (mj_integratePos; free joint allowed)."""
    d = mujoco.MjData(m)
    nv = m.nv
    z = np.zeros(nv)

    def acc(dq, dv):
        d.qpos[:] = q
        mujoco.mj_integratePos(m, d.qpos, dq, 1.0)
        d.qvel[:] = v + dv
        d.ctrl[:] = u
        mujoco.mj_forward(m, d)
        return d.qacc.copy()

    A = np.zeros((2 * nv, 2 * nv))
    A[:nv, nv:] = np.eye(nv)
    for i in range(nv):
        e = z.copy()
        e[i] = eps
        A[nv:, i] = (acc(e, z) - acc(-e, z)) / (2 * eps)
        A[nv:, nv + i] = (acc(z, e) - acc(z, -e)) / (2 * eps)
    return A


def make_props(m, d, h, switched):
    q, v, u = d.qpos.copy(), d.qvel.copy(), d.ctrl.copy()
    one = etd.one_sided_actuators(m) if switched else np.zeros(0, int)
    table = {}

    def get(mode):
        if mode in table:
            return table[mode]
        fl, fr = m.actuator_forcelimited.copy(), m.actuator_forcerange.copy()
        try:
            if switched:
                for i, a in enumerate(one):
                    if mode >> i & 1:
                        m.actuator_forcelimited[a] = 0
                    else:
                        m.actuator_forcerange[a] = 0.0
            A = lin_tangent(m, q, v, u)
        finally:
            m.actuator_forcelimited[:] = fl
            m.actuator_forcerange[:] = fr
        P = np.ascontiguousarray(h * etd.phi1(h * A))
        table[mode] = P
        return P

    return one, get, table


def run_etd(pm, rd, h, duration, speed=25.0, switched=True):
    sc = scene.build_scene(pm, visual=False, timestep=h)
    m = sc.model
    nv = m.nv
    f = np.empty(2 * nv)
    st = {}

    def on_step(t, d):
        if "get" not in st:
            st["one"], st["get"], st["table"] = make_props(m, d, h, switched)

    real_step = mujoco.mj_step

    def etd_step(mm, d):
        if mm is not m or "get" not in st:
            return real_step(mm, d)
        mujoco.mj_forward(m, d)
        f[:nv] = d.qvel
        f[nv:] = d.qacc
        key = etd.engagement(m, d, st["one"]) if switched else 0
        dx = st["get"](key) @ f
        mujoco.mj_integratePos(m, d.qpos, dx[:nv], 1.0)
        d.qvel[:] += dx[nv:]
        d.time += h

    mujoco.mj_step = etd_step
    real_rate = tyre_mod.slip_loop_rate
    tyre_mod.slip_loop_rate = lambda *a: 0.0  # the RK4 slip-loop check does not apply to ETD
    try:
        t0 = time.perf_counter()
        r = scene.run_scene(sc, rd, speed=speed, duration=duration, on_step=on_step)
        wall = time.perf_counter() - t0
    finally:
        mujoco.mj_step = real_step
        tyre_mod.slip_loop_rate = real_rate
    return r, wall, len(st["table"])


def figures(pm, r, t_start, every=1, n=None):
    t = r.t[::every][:n]
    sig = {k: v[::every][:n] for k, v in r.passenger.items()}
    return ts.etd_figures(pm, t, sig, t_start)


if __name__ == "__main__":
    duration = float(sys.argv[1])
    classes = sys.argv[2].split(",")
    hs = [float(x) for x in sys.argv[3].split(",")]
    pm = psg.load()
    vp = vehicle.VehicleParameters()
    out = []
    for rc in classes:
        length = vehicle.required_road_length(25.0, duration, vp)
        if rc == "bump":
            pos = 25.0 * ts.BUMP_AFTER
            rd = road.bump(max(length, pos + 20.0), position=pos)
        else:
            rd = road.iso8608(rc, length, seed=0)
        for h in hs:
            t0 = time.perf_counter()
            sc_ref = scene.build_scene(pm, visual=False, timestep=h / 8)
            ref = scene.run_scene(sc_ref, rd, speed=25.0, duration=duration)
            try:
                sc_rk = scene.build_scene(pm, visual=False, timestep=h)
                rk = scene.run_scene(sc_rk, rd, speed=25.0, duration=duration)
            except Exception:
                rk = None
            try:
                r, wall, nmodes = run_etd(pm, rd, h, duration)
                n = min(len(r.t), len(ref.t) // 8)
                ch = ts._changes(figures(pm, r, 1.0, n=n), figures(pm, ref, 1.0, 8, n))
                worst = max(ch, key=ch.get)
                res = (worst, 100 * ch[worst], 100 * ch["arc_eq84"])
            except Exception as exc:  # divergence etc.
                res, wall, nmodes = (f"failed: {str(exc)[:80]}", None, None), None, None
            if rk is not None:
                n = min(len(rk.t), len(ref.t) // 8)
                chr_ = ts._changes(figures(pm, rk, 1.0, n=n), figures(pm, ref, 1.0, 8, n))
                wr = max(chr_, key=chr_.get)
            else:
                chr_, wr = {"n/a": float("nan")}, "n/a"

            row = dict(
                road=rc,
                h=h,
                etd=res,
                etd_wall=wall,
                modes=nmodes,
                rk4=(wr, 100 * chr_[wr]),
                elapsed=time.perf_counter() - t0,
            )
            print(json.dumps(row), flush=True)
