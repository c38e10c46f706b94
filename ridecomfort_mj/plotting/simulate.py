"""The figures of ``ridecomfort simulate``: one full-car run (Chapter 3).

:func:`plot_run` writes four PNGs: the CG heave acceleration and its spectrum, the
suspension travels and tyre normal forces, the seat track's accelerations and the handling
(yaw rate, lateral acceleration, path).
"""

from __future__ import annotations

from pathlib import Path

from scipy.signal import welch

from ridecomfort_mj.io import save_figure
from ridecomfort_mj.plotting.core import pyplot


def plot_names(seat: str) -> list[str]:
    """The file names :func:`plot_run` writes, in order.

    Examples
    --------
    >>> plot_names("rr")[2]
    'seat_track_rr_acc.png'
    """
    return [
        "cg_heave_acc.png",
        "suspension_and_tyres.png",
        f"seat_track_{seat}_acc.png",
        "handling.png",
    ]


def plot_run(res, seat: str, out: Path) -> list[Path]:
    """Draw the run's four figures into folder `out`.

    Parameters
    ----------
    res : ridecomfort_mj.vehicle.CarRun
        The car's run (a scene run's ``.car``).
    seat : str
        The seat track whose accelerations are drawn.
    out : Path
        The folder.

    Returns
    -------
    list of Path
        The PNGs written (:func:`plot_names`).
    """
    plt = pyplot()
    names = plot_names(seat)
    written = []

    def save(fig, name):
        written.append(save_figure(fig, Path(out) / name, dpi=110))

    t = res.t
    fig, ax = plt.subplots(2, 1, figsize=(8, 6))
    ax[0].plot(t, res.cg_heave_acc, lw=0.6)
    ax[0].set(xlabel="t [s]", ylabel="CG heave acc. [m/s²]", title=res.road_name)
    f, g = welch(res.cg_heave_acc, fs=1 / res.dt, nperseg=min(4096, t.size))
    band = (f > 0) & (f <= 50)
    ax[1].loglog(f[band], g[band])
    top = float(g[band].max()) if band.any() and g[band].max() > 0 else 1.0
    ax[1].set(
        xlabel="f [Hz]", ylabel="PSD [(m/s²)²/Hz]", xlim=(0.1, 50), ylim=(top * 1e-6, top * 3)
    )
    fig.tight_layout()
    save(fig, names[0])

    fig, ax = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    for i, c in enumerate(res.corners):
        ax[0].plot(t, res.suspension_travel[:, i] * 1e3, lw=0.6, label=c)
        ax[1].plot(t, res.tyre_normal_force[:, i], lw=0.6, label=c)
    ax[0].set(ylabel="suspension travel [mm]")
    ax[1].set(xlabel="t [s]", ylabel="tyre normal force [N]")
    ax[0].legend(ncol=4)
    save(fig, names[1])

    fig, ax = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
    for k, name in enumerate("xyz"):
        ax[k].plot(t, res.seat_track_acc[seat][:, k], lw=0.6)
        ax[k].set(ylabel=f"a_{name} [m/s²]")
    ax[0].set(title=f"seat track {seat}")
    ax[2].set(xlabel="t [s]")
    save(fig, names[2])

    fig, ax = plt.subplots(1, 3, figsize=(12, 3.5))
    ax[0].plot(t, res.yaw_rate)
    ax[0].set(xlabel="t [s]", ylabel="yaw rate [rad/s]")
    ax[1].plot(t, res.lateral_acc)
    ax[1].set(xlabel="t [s]", ylabel="lateral acc. [m/s²]")
    ax[2].plot(res.position[:, 0], res.position[:, 1])
    ax[2].set(xlabel="x [m]", ylabel="y [m]", title="path")
    ax[2].axis("equal")
    save(fig, names[3])
    return written
