"""Figures of the car (Chapter 3): road profile, body heave, suspension, step steer."""

from __future__ import annotations

import numpy as np

from ridecomfort_mj.plotting.core import pyplot


def road_figure(road, x_range=(0.0, 100.0)):
    """Fig. 30 analogue: the left and right tracks of a road profile."""
    plt = pyplot()
    sel = (road.x >= x_range[0]) & (road.x <= x_range[1])
    fig, ax = plt.subplots(figsize=(10, 3.8))
    ax.plot(road.x[sel], 1e3 * road.z_left[sel], lw=1, label="left track")
    ax.plot(road.x[sel], 1e3 * road.z_right[sel], lw=1, label="right track")
    ax.set_xlabel("distance x [m]")
    ax.set_ylabel("height [mm]")
    ax.set_title(road.name)
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    return fig


def cg_heave_figure(car, t_start: float = 1.0):
    """Fig. 31 analogue: CG heave acceleration time history and spectrum, with the r.m.s."""
    from scipy.signal import welch

    plt = pyplot()
    sel = car.t >= t_start
    a = car.cg_heave_acc[sel]
    rms = float(np.sqrt(np.mean(a**2)))
    fig, (ax, axf) = plt.subplots(1, 2, figsize=(13, 4), gridspec_kw={"width_ratios": [2, 1]})
    ax.plot(car.t[sel], a, lw=0.7)
    ax.axhline(rms, color="C3", ls="--", lw=1, label=f"r.m.s. {rms:.3f} m/s²")
    ax.axhline(-rms, color="C3", ls="--", lw=1)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("CG heave acceleration [m/s²]")
    ax.set_title(car.road_name)
    ax.legend()
    ax.grid(True, alpha=0.3)
    f, p = welch(a, fs=1 / car.dt, nperseg=min(4096, a.size))
    band = (f > 0.2) & (f < 40)
    axf.semilogy(f[band], p[band])
    axf.set_xlabel("frequency [Hz]")
    axf.set_ylabel("PSD [(m/s²)²/Hz]")
    axf.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    return fig


def suspension_figure(car):
    """Fig. 32 analogue: suspension travel (compression from static) at the four corners."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(10, 4))
    for i, c in enumerate(car.corners):
        ax.plot(car.t, 1e3 * car.suspension_travel[:, i], lw=0.8, label=c)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("suspension travel [mm]")
    ax.grid(True, alpha=0.3)
    ax.legend(ncol=4)
    fig.tight_layout()
    return fig


def step_steer_figure(car, bicycle_response: dict):
    """Fig. 33 analogue: yaw rate, lateral acceleration and path vs the linear bicycle model."""
    plt = pyplot()
    fig, axes = plt.subplots(1, 3, figsize=(15, 4))
    axes[0].plot(car.t, car.yaw_rate, label="MuJoCo full car")
    axes[0].plot(bicycle_response["t"], bicycle_response["yaw_rate"], "--", label="linear bicycle")
    axes[0].set_ylabel("yaw rate [rad/s]")
    axes[1].plot(car.t, car.lateral_acc, label="MuJoCo full car")
    axes[1].plot(
        bicycle_response["t"], bicycle_response["lateral_acc"], "--", label="linear bicycle"
    )
    axes[1].set_ylabel("lateral acceleration [m/s²]")
    for ax in axes[:2]:
        ax.set_xlabel("time [s]")
        ax.grid(True, alpha=0.3)
        ax.legend()
    axes[2].plot(car.position[:, 0], car.position[:, 1])
    axes[2].set_xlabel("x [m]")
    axes[2].set_ylabel("y [m]")
    axes[2].set_title("path")
    axes[2].grid(True, alpha=0.3)
    fig.suptitle("1° step steer at 25 m/s")
    fig.tight_layout()
    return fig


# ----------------------------------------------------------------- Chapter 4: weightings
