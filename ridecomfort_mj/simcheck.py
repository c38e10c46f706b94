"""The one check that a MuJoCo run is still valid (dm_control's ``check_invalid_state``).

MuJoCo does not raise when a simulation goes bad: after a NaN/inf acceleration it resets
the state, counts a warning (``data.warning[mjWARN_BADQACC]``) and goes on, so a diverged
run can finish as if nothing happened. Every run loop calls :func:`check_warnings` (after
each chunk of steps, and at the end), which raises :class:`DivergenceError` naming the
warnings and the simulated time.
"""

from __future__ import annotations

import contextlib
import sys

import mujoco

from ridecomfort_mj.errors import DivergenceError

RK4_STABILITY_LIMIT = 2.78
"""|λ|·dt at which classical RK4 loses stability on the negative real axis (2.785),
rounded down: the passenger's and the scene's step rules and the tyre slip loop use it."""

#: Warnings that do not invalidate a run: none today. A name added here is ignored.
HARMLESS_WARNINGS: frozenset[str] = frozenset()


@contextlib.contextmanager
def held_warnings(echo: bool = False):
    """Hold MuJoCo's warning text (printed by the C library, e.g. "Nan, Inf or huge value in
    QACC ...") inside the block: ``with held_warnings() as held:`` collects each message in
    the list `held`; with `echo` each is printed to stderr as it comes instead. The previous
    warning handler comes back after the block."""
    held: list[str] = []
    previous = mujoco.get_mju_user_warning()

    def handler(msg: str) -> None:
        if echo:
            print(f"MuJoCo warning: {msg}", file=sys.stderr)
        else:
            held.append(msg)

    mujoco.set_mju_user_warning(handler)
    try:
        yield held
    finally:
        mujoco.set_mju_user_warning(previous)


def warning_counts(data: mujoco.MjData) -> dict[str, int]:
    """``{warning name: count}`` of every MuJoCo warning raised so far in `data` (nonzero only)."""
    out = {}
    for name, w in mujoco.mjtWarning.__members__.items():
        if name == "mjNWARNING" or int(w) >= len(data.warning):
            continue
        n = int(data.warning[int(w)].number)
        if n and name not in HARMLESS_WARNINGS:
            out[name] = n
    return out


def check_warnings(data: mujoco.MjData, t: float | None = None, what: str = "simulation") -> None:
    """Raise :class:`DivergenceError` if MuJoCo raised any warning in `data`.

    Parameters
    ----------
    data : MjData
        The data of the run (its ``warning`` counters accumulate until ``mj_resetData``).
    t : float, optional
        Simulated time [s] to name in the message (default ``data.time``).
    what : str
        What ran, for the message (``"car run"``, ``"closed loop"`` ...).

    Raises
    ------
    DivergenceError
        ``"<what> diverged at t = 1.234 s: MuJoCo warnings mjWARN_BADQACC x1 (last info 7)"``.
    """
    hits = warning_counts(data)
    if hits:
        when = data.time if t is None else t
        detail = ", ".join(
            f"{k} x{n} (last info {int(data.warning[int(getattr(mujoco.mjtWarning, k))].lastinfo)})"
            for k, n in hits.items()
        )
        raise DivergenceError(f"{what} diverged at t = {when:.4f} s: MuJoCo warnings {detail}")
