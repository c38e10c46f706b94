"""Chapter 3 (vehicle): Figs. 30-33 with our model.

python scripts/ch3_vehicle.py --out results/ch3
"""

import math

import numpy as np
from _common import Report, parse

from ridecomfort_mj import road, vehicle
from ridecomfort_mj.plotting import vehicle as plots


def main(out, quick=False):
    dur = 4.0 if quick else 20.0
    rep = Report(out, "Chapter 3 — the vehicle model")
    rd = road.make("A", vehicle.required_road_length(25.0, dur), seed=0)
    rep.figure(
        plots.road_figure(rd),
        "fig30_road.png",
        "Fig. 30: ISO 8608 class A road, left and right tracks",
    )
    car = vehicle.run(rd, speed=25.0, duration=dur)
    rms = float(np.sqrt(np.mean(car.cg_heave_acc[car.t >= 1.0] ** 2)))
    rep.compare(
        "CG heave acceleration r.m.s., smooth road, 25 m/s",
        "[withheld]",
        f"{rms:.3f} m/s² (class A)",
    )
    rep.figure(plots.cg_heave_figure(car), "fig31_cg_heave.png", "Fig. 31: CG heave acceleration")
    rep.figure(
        plots.suspension_figure(car),
        "fig32_suspension.png",
        "Fig. 32: suspension travel, four corners",
    )
    steer = vehicle.steer_step(math.radians(1.0), 1.0)
    flat = road.flat(vehicle.required_road_length(25.0, 4.0))
    st = vehicle.run(flat, speed=25.0, duration=4.0, steer=steer, speed_hold=True)
    bm = vehicle.bicycle_model()
    import control as ct

    t = st.t
    u = np.where(t >= 1.0, math.radians(1.0), 0.0)
    resp = ct.forced_response(bm.state_space(25.0), T=t, U=u)
    bic = {"t": t, "yaw_rate": resp.outputs[0], "lateral_acc": resp.outputs[1]}
    rep.compare(
        "1° step steer, steady yaw rate",
        "CarSim (not available)",
        f"{st.yaw_rate[-1]:.4f} rad/s vs bicycle {bm.yaw_rate_gain(25.0) * math.radians(1):.4f}",
    )
    rep.figure(
        plots.step_steer_figure(st, bic),
        "fig33_step_steer.png",
        "Fig. 33: 1° step steer: full car vs linear bicycle model",
    )
    nf = vehicle.natural_frequencies()
    rep.text(
        "Natural frequencies of the linearized car: "
        + ", ".join(f"{m.frequency:.2f} Hz ({'+'.join(m.dominant[:2])})" for m in nf[:8])
    )
    return rep.write()


if __name__ == "__main__":
    a = parse(__doc__, "results/ch3")
    print(main(a.out, a.quick))
