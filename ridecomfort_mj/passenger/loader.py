"""Build, compile and settle the passenger model in one call (:func:`load`); the generated MJCF."""

from __future__ import annotations

import copy
import dataclasses
import functools
from pathlib import Path

from ridecomfort_mj.errors import ParameterError
from ridecomfort_mj.passenger.equilibrium import (
    adjust_supports,
    set_drive_feedforward,
    settle,
    settle_preload,
    solve_equilibrium,
    solve_preload,
)
from ridecomfort_mj.passenger.etd import one_sided_actuators
from ridecomfort_mj.passenger.mjcf import PASSENGER_XML, TIMESTEP, build_passenger_spec
from ridecomfort_mj.passenger.model import (
    RK4_STABILITY_LIMIT,
    PassengerModel,
    fastest_eigenvalue,
)
from ridecomfort_mj.passenger.parameters import (
    BACKRESTS,
    PassengerParameters,
    passenger_preset,
)
from ridecomfort_mj.passenger.parameters import STEP_RULES as PARAMETER_STEP_RULES

#: Step rules of :func:`passenger_timestep` (``PassengerParameters.step_rule``): "limit"
#: (the default, issue 21) and "margin" (the rule before it, one flag away).
STEP_RULES = PARAMETER_STEP_RULES


def passenger_timestep(params: PassengerParameters, rule: str | None = None) -> float:
    """The passenger's simulation step [s] for `params`: the one rule every route uses.

    A function of the parameters only, so ``load(P)``, ``load(P, equilibrium=False)``
    (then :func:`solve_equilibrium`), the generated MJCF, the scene (its default step is
    the passenger model's) and the closed loop (its controllers are discretised at the
    model's step) get the same step.

    Parameters
    ----------
    params : PassengerParameters
        The passenger; ``params.step_rule`` chooses the rule.
    rule : {"limit", "margin"}, optional
        Overrides ``params.step_rule`` (default: that field).

    Returns
    -------
    float
        [s] a step of the grid 1 ms / 2^k.

    Raises
    ------
    ParameterError
        If `rule` is not in :data:`STEP_RULES`.

    Notes
    -----
    ``rule="limit"`` (default, issue 21): the largest step of the grid within RK4's hard
    limit |λ_all|·dt <= 2.785, with |λ_all| the fastest eigenvalue with *every* one-sided
    element (muscles, cushion, pads) engaged, i.e. without their clamp, at the stress-free
    Table 12 pose; no margin. Its accuracy is the convergence check of
    ``studies/timestep.py`` (h against h/4 within 0.3 %), measured in docs/speed.md,
    "Step rule (default)". Initial set: 1 ms (|λ_all| = 2599 1/s); modified set: 1 ms.

    ``rule="margin"`` (the rule before issue 21): 1 ms halved while classical RK4 would
    have less than a 2x margin on its stability limit, |λ|·dt <= 2.785 / 2, with |λ| the
    fastest eigenvalue of the linearized stress-free model at the Table 12 pose (within
    6 % of the settled one: 2421 vs 2295 1/s for the initial set). Initial set: 0.5 ms;
    modified set: 1 ms (|λ| = 1081 1/s).

    Examples
    --------
    The initial set's |λ_all| = 2599 1/s allows 2.785 / 2599 = 1.07 ms, so the limit
    rule takes 1 ms; the margin rule needs |λ| dt <= 2.785 / 2 with |λ| = 2421 1/s, i.e.
    dt <= 0.575 ms: 0.5 ms. The modified set (|λ| = 1081 1/s) takes 1 ms under both:

    >>> from ridecomfort_mj.passenger import PassengerParameters
    >>> from ridecomfort_mj.passenger.loader import passenger_timestep
    >>> p = PassengerParameters()
    >>> passenger_timestep(p), passenger_timestep(p, rule="margin")
    (0.001, 0.0005)
    >>> p = PassengerParameters(stiffness_set="modified", equilibrium="least_energy")
    >>> passenger_timestep(p), passenger_timestep(p, rule="margin")
    (0.001, 0.001)
    >>> passenger_timestep(p, rule="fast")
    Traceback (most recent call last):
    ...
    ridecomfort_mj.errors.ParameterError: rule must be one of limit, margin, got 'fast'
    """
    rule = params.step_rule if rule is None else rule
    if rule not in STEP_RULES:
        raise ParameterError(f"rule must be one of {', '.join(STEP_RULES)}, got {rule!r}")
    return _timestep_cached(dataclasses.replace(params, step_rule=rule))  # type: ignore[arg-type]  # checked above


def all_engaged_fastest_eigenvalue(model, qpos) -> float:
    """Largest |λ| [1/s] about `qpos` with every one-sided element of `model` engaged
    (its force clamp removed: linear in both directions).

    Parameters
    ----------
    model : mujoco.MjModel
        The passenger (not changed: the clamps are removed on a copy).
    qpos : numpy.ndarray, shape (nq,)
        Linearization point [m, rad].

    Returns
    -------
    float
        max |λ| of the continuous-time linearization [1/s].

    Examples
    --------
    For the initial set at the stress-free Table 12 pose, |λ_all| = 2599 1/s, above the
    2421 1/s with the clamps in place (a clamped element standing open adds nothing);
    RK4's limit 2.785 / |λ_all| is then 1.07 ms:

    >>> from ridecomfort_mj.passenger import PassengerParameters
    >>> from ridecomfort_mj.passenger.equilibrium import settle_preload
    >>> from ridecomfort_mj.passenger.loader import all_engaged_fastest_eigenvalue
    >>> from ridecomfort_mj.passenger.mjcf import build_passenger_spec
    >>> from ridecomfort_mj.passenger.model import RK4_STABILITY_LIMIT, fastest_eigenvalue
    >>> p = PassengerParameters()
    >>> m = build_passenger_spec(p, preload=settle_preload(p)).compile()
    >>> lam = all_engaged_fastest_eigenvalue(m, m.qpos0)
    >>> round(lam), round(fastest_eigenvalue(m, m.qpos0)), round(1e3 * RK4_STABILITY_LIMIT / lam, 2)
    (2599, 2421, 1.07)
    """
    m = copy.deepcopy(model)
    m.actuator_forcelimited[one_sided_actuators(model)] = 0
    return fastest_eigenvalue(m, qpos)


@functools.lru_cache(maxsize=32)
def _timestep_cached(params: PassengerParameters) -> float:
    model = build_passenger_spec(params, preload=settle_preload(params)).compile()
    if params.step_rule == "limit":
        lam, bound = all_engaged_fastest_eigenvalue(model, model.qpos0), RK4_STABILITY_LIMIT
    else:
        lam, bound = fastest_eigenvalue(model, model.qpos0), RK4_STABILITY_LIMIT / 2
    dt = TIMESTEP
    while lam * dt > bound:
        dt /= 2
    return dt


def _check_timestep(model, qpos, dt: float) -> None:
    lam = fastest_eigenvalue(model, qpos)
    if lam * dt > RK4_STABILITY_LIMIT:
        raise ParameterError(
            f"timestep {dt:g} s is unstable for this parameter set with RK4: the fastest "
            f"eigenvalue |λ| = {lam:.0f} 1/s gives |λ|·dt = {lam * dt:.2f} > "
            f"{RK4_STABILITY_LIMIT}; use dt <= {RK4_STABILITY_LIMIT / 2 / lam:.2g} s"
        )


def _push_only(params: PassengerParameters) -> PassengerParameters:
    """`params` with push-only backrest pads (the same object if they already are)."""
    if params.seat.backrest_contact == "push_only":
        return params
    return dataclasses.replace(
        params, seat=dataclasses.replace(params.seat, backrest_contact="push_only")
    )


def _check_two_sided(params: PassengerParameters, eq) -> None:
    """Two-sided pads are the small-amplitude limit about a touching equilibrium: one that
    pulls at equilibrium (an open pad made two-sided) is a ParameterError."""
    if params.seat.backrest_contact != "two_sided":
        return
    for b in BACKRESTS:
        f = eq.forces[f"backrest_{b}"]
        if f < -1e-6:
            raise ParameterError(
                f"two-sided backrest pads: the {b} pad pulls {-f:.3g} N at equilibrium "
                "(it stands open); two-sided pads need backrest_fit='touch_settled' or a "
                "support preload so that every pad touches"
            )


def load(
    params: PassengerParameters | str | None = None,
    *,
    timestep: float | None = None,
    equilibrium: bool = True,
    step_rule: str | None = None,
) -> PassengerModel:
    """Build, compile and bring the passenger model to its static equilibrium.

    Parameters
    ----------
    params : PassengerParameters or str, optional
        Parameter set, or the name of a preset in
        :data:`~ridecomfort_mj.passenger.parameters.PASSENGER_PRESETS` (default: the
        default preset, :data:`~ridecomfort_mj.passenger.parameters.DEFAULT_PRESET`).
        ``params.equilibrium`` chooses how the equilibrium is found: ``"settle"``
        (Section 2.6, :func:`settle`) or ``"least_energy"`` (:func:`solve_preload`, then
        Newton polishes it).
    timestep : float, optional
        [s] override of :func:`passenger_timestep`. A step beyond the RK4 stability limit
        (|λ| dt > 2.785 at the equilibrium) is rejected.
    step_rule : {"limit", "margin"}, optional
        Replaces ``params.step_rule`` (the rule of :func:`passenger_timestep`; the model's
        ``params`` then carry it, so the scene and the controllers follow).
    equilibrium : bool
        Solve the equilibrium and set the drive feed-forward. If False, the model is built
        with the preset's starting preload (stress-free for "settle") at the Table 12 pose.

    Returns
    -------
    PassengerModel
        The compiled model, its parameters, the solved equilibrium (None with
        ``equilibrium=False``), the element preloads [N, N m] and, for a settled preset,
        the reference qpos (the equilibrium the MJCF is re-referenced at).

    Raises
    ------
    EquilibriumError
        When the preset has no stable equilibrium (e.g. ``"modified_settle"``: the loading
        path folds at 0.993 g).
    ParameterError
        For an unknown preset or step rule, a `timestep` beyond RK4's stability limit, or
        two-sided pads of which one pulls at equilibrium.

    Notes
    -----
    No example here: a load takes more than a second (the settle and the equilibrium).
    """
    if params is None or isinstance(params, str):
        params = passenger_preset(params)
    if step_rule is not None:
        if step_rule not in STEP_RULES:
            raise ParameterError(
                f"step_rule must be one of {', '.join(STEP_RULES)}, got {step_rule!r}"
            )
        params = dataclasses.replace(params, step_rule=step_rule)  # type: ignore[arg-type]  # checked above
    dt = passenger_timestep(params) if timestep is None else float(timestep)
    if params.equilibrium == "settle":
        pre = settle_preload(params)
    else:
        pre = solve_preload(params) if equilibrium else {}
    model = build_passenger_spec(params, preload=pre, timestep=dt).compile()
    if not equilibrium:
        if timestep is not None:
            _check_timestep(model, model.qpos0, dt)
        return PassengerModel(model, params, None, pre)
    ref = None
    if params.equilibrium == "settle":
        # the passenger sits down on push-only pads (a two-sided pad would pull the back
        # onto it from 26 mm away); two-sided pads act about the adjusted equilibrium
        sit = _push_only(params)
        if sit is not params:
            model = build_passenger_spec(sit, preload=pre, timestep=dt).compile()
        eq = settle(model, sit)
        touch = params.backrest_fit == "touch_settled"
        if touch or params.seat.adjusts_supports():
            # the seat adjusted with the passenger seated (issue 19)
            shifts, eq = adjust_supports(model, params, eq, touch=touch)
            pre = dict(pre)
            for b, v in shifts.items():
                if v != 0.0:
                    pre[f"backrest_{b}"] = pre.get(f"backrest_{b}", 0.0) + v
        # the settled model, re-referenced at its equilibrium (qpos0 = equilibrium)
        ref = eq.qpos.copy()
        model = build_passenger_spec(params, preload=pre, timestep=dt, reference_qpos=ref).compile()
        eq = solve_equilibrium(model, params, start=ref)
        _check_two_sided(params, eq)
    else:
        eq = solve_equilibrium(model, params)
    set_drive_feedforward(model, eq)
    if timestep is not None:
        _check_timestep(model, eq.qpos, dt)
    return PassengerModel(model, params, eq, pre, ref)


HEADER = """<!--
  Passenger-and-seat model of Chapter 2 (25 DOF + a driven 3-DOF seat track).
  GENERATED from ridecomfort_mj/passenger/parameters.py by `python -m ridecomfort_mj.passenger_model`;
  do not edit by hand (tests/test_parameters.py fails when this file is out of date).
  Frame: x posterior (toward the backrest), y to the passenger's right, z up; origin at the
  seat base in the hip cushion. Units SI. See docs/passenger.md and mjcf/passenger/README.md.
-->
"""  # noqa: E501 (the header of the generated passenger.xml: wrapping it would change that file)


def passenger_xml(params: PassengerParameters | str | None = None) -> str:
    """The MJCF text of the model at static equilibrium for `params` (with a header).

    The preset's preload, the drive feed-forward and the step of
    :func:`passenger_timestep` are baked in, and the equilibrium is the keyframe
    ``seated`` (``mj_resetDataKeyframe(m, d, m.key("seated").id)``): a settled preset's
    equilibrium departs from the reference pose.

    Parameters
    ----------
    params : PassengerParameters or str, optional
        As :func:`load` (default: the default preset).

    Returns
    -------
    str
        :data:`HEADER` followed by the MJCF text.
    """
    pm = load(params)
    spec = build_passenger_spec(
        pm.params,
        preload=pm.preload,
        drive_feedforward=pm.solved_equilibrium().seat_track_load,
        timestep=pm.model.opt.timestep,
        seated_qpos=pm.solved_equilibrium().qpos,
        reference_qpos=pm.reference_qpos,
    )
    return HEADER + spec.to_xml()


def write_passenger_mjcf(path: Path = PASSENGER_XML) -> Path:
    """Write the generated default model to `path` (mjcf/passenger/passenger.xml); returns the
    path.

    Parameters
    ----------
    path : pathlib.Path
        Destination file (its folder is created if missing).

    Returns
    -------
    pathlib.Path
        `path`.
    """
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(passenger_xml())
    return path
