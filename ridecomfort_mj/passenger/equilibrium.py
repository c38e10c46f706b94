"""Static equilibrium of the passenger on the seat (Section 2.6): element preloads and Newton."""

from __future__ import annotations

import copy

import mujoco
import numpy as np

from ridecomfort_mj.errors import EquilibriumError, ParameterError
from ridecomfort_mj.passenger.geometry import PassengerGeometry
from ridecomfort_mj.passenger.mjcf import build_passenger_spec
from ridecomfort_mj.passenger.model import (
    DRIVE_ACTUATORS,
    EQUILIBRIUM_TOLERANCE,
    INACTIVE_GAP,
    SEAT_TRACK_JOINTS,
    Equilibrium,
    dof_addresses,
    passenger_dof_joints,
    qpos_addresses,
    static_readout,
)
from ridecomfort_mj.passenger.parameters import (
    BACKRESTS,
    DISC_DIRECTIONS,
    DISCS,
    MUSCLES,
    PassengerParameters,
)


def _residual(model, data, qpos, dofs):
    data.qpos[:] = qpos
    data.qvel[:] = 0
    mujoco.mj_forward(model, data)
    return data.qfrc_smooth[dofs].copy()


def _jacobian(model, data, qpos, qadr, dofs, eps=1e-7):
    n = len(dofs)
    J = np.empty((n, n))
    for i in range(n):
        qp = qpos.copy()
        qp[qadr[i]] += eps
        qm = qpos.copy()
        qm[qadr[i]] -= eps
        J[:, i] = (_residual(model, data, qp, dofs) - _residual(model, data, qm, dofs)) / (2 * eps)
    return J


UNILATERAL = ("cushion", *tuple(f"backrest_{b}" for b in BACKRESTS), *MUSCLES)


def element_stiffness(params: PassengerParameters) -> dict[str, float]:
    """Stiffness of every element by name [N/m or N m/rad] (Tables 2-5, Eq. 39).

    Parameters
    ----------
    params : PassengerParameters

    Returns
    -------
    dict of str to float
        The 24 disc terms ``<disc>_<axial|shear|rotary>`` (Tables 2, 4), ``cushion``
        (Table 5), ``backrest_lumbar``, ``backrest_thorax`` and the six muscles (Eq. 39,
        k_m = E_m A_m / L0): 33 elements.

    Examples
    --------
    >>> from ridecomfort_mj.passenger import PassengerParameters
    >>> from ridecomfort_mj.passenger.equilibrium import element_stiffness
    >>> k = element_stiffness(PassengerParameters(stiffness_set="modified"))
    >>> len(k), k["cushion"], k["L5S1_axial"], k["Neck_rotary"]
    (33, 80000.0, 184000.0, 400.0)
    """
    geo = PassengerGeometry(params)
    k = {f"{d}_{kind}": params.discs[d].stiffness(kind) for d in DISCS for kind in DISC_DIRECTIONS}
    k["cushion"] = params.seat.cushion_stiffness
    for br in params.seat.backrests():
        k[f"backrest_{br.name}"] = br.stiffness
    for mname in MUSCLES:
        k[mname] = geo.muscle_stiffness(mname)
    return k


def solve_preload(params: PassengerParameters | None = None) -> dict[str, float]:
    """Static deflections q0 holding the reference pose (Table 12) in equilibrium.

    Reading (docs/passenger.md): Table 12 is the seated posture under gravity. The element
    forces that hold it are statically indeterminate (25 equations, 33 elements); the
    distribution taken is the one of least elastic energy, Σ ½ k_i q0_i², among those in
    equilibrium with gravity, with the unilateral constraints q0 ≥ 0 for the cushion and
    the muscles (pull only) and a minimum push ``seat.backrest_min_preload`` for both
    backrest contacts (Section 5.1: the seat touches the body at the hip cushion and at
    the lumbar and thoracic supports; without the lumbar contact engaged the lumbar
    column has negative tangent stiffness). For a linear elastic
    structure loaded from a compatible, stress-free state this is the actual force
    distribution (Menabrea/Castigliano), taken with the geometry held at the reference
    pose. The quadratic programme is strictly convex, so the answer is unique.

    Parameters
    ----------
    params : PassengerParameters, optional
        Default :class:`PassengerParameters` ().

    Returns
    -------
    dict
        ``{element: q0}`` [m or rad] for the 24 disc deflections, ``cushion``,
        ``backrest_lumbar``, ``backrest_thorax`` and the six muscles (compression of the
        seat elements and stretch of the muscles positive; a unilateral element left at
        zero force gets -:data:`INACTIVE_GAP`).

    Examples
    --------
    Upright (β = 0) the backrests push horizontally, so the cushion carries the whole
    weight of the passenger and the cushion mass, (39.1426 + 13.6) kg x 9.81 m/s^2 =
    517.40 N (Tables 1, 5), and both backrest contacts sit at their 20 N minimum push:

    >>> from ridecomfort_mj.passenger import PassengerParameters
    >>> from ridecomfort_mj.passenger.equilibrium import solve_preload
    >>> p = PassengerParameters(stiffness_set="modified", equilibrium="least_energy")
    >>> q0 = solve_preload(p)
    >>> round(80e3 * q0["cushion"], 2), round((39.1426 + 13.6) * 9.81, 2)
    (517.4, 517.4)
    >>> round(80e3 * q0["backrest_lumbar"], 6), round(80e3 * q0["backrest_thorax"], 6)
    (20.0, 20.0)
    """
    params = params or PassengerParameters()
    model = build_passenger_spec(params).compile()
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    joints = passenger_dof_joints()
    dofs = dof_addresses(model, joints)
    gravity_force = -data.qfrc_bias[dofs]  # generalized gravity force at rest [N, N m]
    names = list(element_stiffness(params))
    kvec = np.array([element_stiffness(params)[n] for n in names])
    # generalized force of each element per unit deflection: columns of G
    G = np.zeros((len(dofs), len(names)))
    nv = model.nv
    for i, n in enumerate(names):
        col = np.zeros(nv)
        if n == "cushion":  # compression = qpos: force -k q along the joint
            col[model.joint("seat_cushion").dofadr[0]] = -kvec[i]
        elif n in MUSCLES or n.startswith("backrest_"):
            J = _tendon_jacobian(model, data, model.tendon(n).id)
            # push (backrest): force +k q lengthens; tension (muscle): force -k q shortens
            col = (kvec[i] if n.startswith("backrest_") else -kvec[i]) * J
        else:  # disc joint: spring force -k q on its own DOF
            col[model.joint(f"disc_{n}").dofadr[0]] = -kvec[i]
        G[:, i] = col[dofs]
    h = -gravity_force
    unilateral = np.array([n in UNILATERAL for n in names])
    lower = np.where(unilateral, 0.0, -np.inf)
    for br in params.seat.backrests():  # Section 5.1: the seat touches the back at both points
        lower[names.index(f"backrest_{br.name}")] = params.seat.backrest_min_preload / br.stiffness
    sk = np.sqrt(kvec)  # scaled variables y = sqrt(k) q make the objective 1/2 |y|^2
    y = _min_norm_bounded(G / sk, h, lower * sk)
    q = y / sk
    # Unilateral elements the programme leaves at zero force sit exactly at their kink;
    # assumed: give them a small gap so that they are unambiguously inactive for small
    # motions (linearization, transmissibility) — they re-engage after INACTIVE_GAP.
    q[unilateral & (q <= 0.0)] = -INACTIVE_GAP
    return dict(zip(names, map(float, q)))


def _min_norm_bounded(
    A: np.ndarray, b: np.ndarray, lower: np.ndarray, max_iter: int = 500
) -> np.ndarray:
    """Solve min ½|y|² s.t. A y = b, y ≥ lower (-inf = free), by a primal active set.

    KKT: y = Aᵀν + μ with μ_i ≥ 0 only on active bounds (y_i = lower_i): a bound is
    released when (Aᵀν)_i > lower_i and activated when a free y_i < lower_i.
    """
    bounded = np.isfinite(lower)
    fixed = np.zeros(A.shape[1], bool)
    for _ in range(max_iter):
        free = ~fixed
        Af = A[:, free]
        y = np.where(fixed, lower, 0.0)
        nu = np.linalg.solve(Af @ Af.T, b - A[:, fixed] @ lower[fixed])
        y[free] = Af.T @ nu
        viol = free & bounded & (y < lower - 1e-15)
        if viol.any():
            i = np.flatnonzero(viol)
            fixed[i[np.argmin(y[i] - lower[i])]] = True
            continue
        grad = A.T @ nu
        rel = fixed & (grad > lower + 1e-12 * max(1.0, np.abs(grad).max()))
        if rel.any():
            i = np.flatnonzero(rel)
            fixed[i[np.argmax(grad[i] - lower[i])]] = False
            continue
        return y
    raise EquilibriumError("preload active-set solve did not converge")


def _tendon_jacobian(model, data, tid) -> np.ndarray:
    """Dense row dL/dq of tendon `tid` (mjData.ten_J is sparse in MuJoCo 4)."""
    J = np.zeros(model.nv)
    adr, nnz = model.ten_J_rowadr[tid], model.ten_J_rownnz[tid]
    J[model.ten_J_colind[adr : adr + nnz]] = data.ten_J[adr : adr + nnz]
    return J


SETTLE_LOAD_STEPS = 40
"""Gravity increments of the Section 2.6 settling (0 -> 1 g in steps of 0.025 g). The
stress-free path of the initial set settles in 40 steps (the result agrees with 80 steps
to the solver tolerance); the stability check runs after every step."""


FOLD_BISECTIONS = 8
"""Bisections that locate a fold between the last stable load factor and the first one
without a stable equilibrium (resolution 0.025 g / 2^8 = 1e-4 g)."""


def _newton(m, data, qpos, qadr, dofs, tol, max_iter):
    """Newton with a backtracking line search at the model's current gravity.

    Returns (qpos, converged, residual, iterations); `qpos` is updated in place."""
    r = _residual(m, data, qpos, dofs)
    for it in range(max_iter):
        if np.max(np.abs(r)) < tol:
            return qpos, True, float(np.max(np.abs(r))), it
        J = _jacobian(m, data, qpos, qadr, dofs)
        try:
            dq = np.linalg.solve(J, -r)
        except np.linalg.LinAlgError:
            return qpos, False, float(np.max(np.abs(r))), it
        step, r0 = 1.0, np.linalg.norm(r)
        while step > 1e-4:
            trial = qpos.copy()
            trial[qadr] += step * dq
            if np.linalg.norm(_residual(m, data, trial, dofs)) < r0:
                break
            step *= 0.5
        qpos[qadr] += step * dq
        r = _residual(m, data, qpos, dofs)
    return qpos, bool(np.max(np.abs(r)) < tol), float(np.max(np.abs(r))), max_iter


def _min_stiffness_eigenvalue(m, data, qpos, qadr, dofs) -> tuple[float, np.ndarray]:
    """(smallest eigenvalue, all eigenvalues) of the symmetric tangent stiffness -∂Q/∂q."""
    J = _jacobian(m, data, qpos, qadr, dofs)
    eig = np.linalg.eigvalsh(-0.5 * (J + J.T))
    return float(eig[0]), eig


def _stable_at(m, data, g_full, s, qpos, qadr, dofs, tol, max_iter):
    """Newton at gravity scale `s` from `qpos`: (qpos, stable?) — stable means converged
    with a positive-definite tangent stiffness."""
    m.opt.gravity[:] = s * g_full
    q, ok, _, _ = _newton(m, data, qpos.copy(), qadr, dofs, tol, max_iter)
    if not ok:
        return q, False
    return q, _min_stiffness_eigenvalue(m, data, q, qadr, dofs)[0] > 0.0


def solve_equilibrium(
    model: mujoco.MjModel,
    params: PassengerParameters | None = None,
    *,
    tol: float = EQUILIBRIUM_TOLERANCE,
    load_steps: int = 1,
    max_iter: int = 60,
    start: np.ndarray | None = None,
) -> Equilibrium:
    """Solve the static equilibrium under gravity (Section 2.6) by Newton's method.

    The seat track is held at zero. Starting from `start` (default: the model's reference
    configuration ``qpos0``), gravity is applied in ``load_steps`` equal increments up to
    1 g. At each increment Newton's method (central-difference Jacobian of the 25
    passenger DOFs' ``qfrc_smooth``, backtracking line search) drives the residual below
    `tol`, and the tangent stiffness -∂Q/∂q is checked positive definite. Only a stable
    equilibrium is ever returned.

    For a model built with the preload of :func:`solve_preload` the reference pose is
    already balanced to round-off and Newton only polishes it. For a stress-free model,
    ``load_steps > 1`` follows the quasi-static loading path of Section 2.6 (what
    :func:`settle` does). With the modified set that path folds at about 0.98 g (the
    lumbar column buckles); the initial set settles (docs/passenger.md, "Equilibrium").

    Parameters
    ----------
    model : mujoco.MjModel
        The passenger (not changed: gravity is scaled on a copy).
    params : PassengerParameters, optional
        Its parameters (default :class:`PassengerParameters` ()).
    tol : float
        Residual tolerance on the generalized forces [N, N m].
    load_steps : int
        Equal gravity increments up to 1 g (1: full gravity at once).
    max_iter : int
        Newton iterations per increment.
    start : numpy.ndarray, shape (nq,), optional
        Starting configuration [m, rad]; default ``model.qpos0``.

    Returns
    -------
    Equilibrium
        ``qpos`` [m, rad], element deflections ``q0`` [m, rad] and ``forces`` [N, N m],
        the ``residual`` [N, N m], ``stiffness_eigenvalues`` (ascending, all > 0),
        Newton ``iterations`` and the ``seat_track_load`` (x [N], z [N], pitch [N m]) the
        drives hold.

    Raises
    ------
    EquilibriumError
        If Newton fails at some load factor, or converges to an equilibrium whose tangent
        stiffness is not positive definite. The message names the fold: the last load
        factor with a stable equilibrium and the first without one (bisected to 1e-4 g).
    ParameterError
        If `load_steps` is not an integer >= 1.

    Examples
    --------
    With the least-energy preload the Table 12 pose is balanced already; the seat track
    carries the weight of passenger and cushion, 517.40 N, and the equilibrium is stable:

    >>> from ridecomfort_mj.passenger import PassengerParameters
    >>> from ridecomfort_mj.passenger.equilibrium import solve_equilibrium, solve_preload
    >>> from ridecomfort_mj.passenger.mjcf import build_passenger_spec
    >>> p = PassengerParameters(stiffness_set="modified", equilibrium="least_energy")
    >>> m = build_passenger_spec(p, preload=solve_preload(p)).compile()
    >>> eq = solve_equilibrium(m, p)
    >>> bool(eq.residual < 1e-9), round(float(eq.seat_track_load[1]), 2)
    (True, 517.4)
    >>> bool(eq.stiffness_eigenvalues[0] > 0)
    True
    """
    params = params or PassengerParameters()
    if not (isinstance(load_steps, int) and load_steps >= 1):
        raise ParameterError(f"load_steps must be an integer >= 1, got {load_steps!r}")
    joints = passenger_dof_joints()
    dofs, qadr = dof_addresses(model, joints), qpos_addresses(model, joints)
    m = copy.copy(model)  # gravity is scaled on a copy; the caller's model is untouched
    data = mujoco.MjData(m)
    g_full = np.array(model.opt.gravity)
    qpos = model.qpos0.copy() if start is None else np.asarray(start, float).copy()
    scales = np.linspace(1.0 / load_steps, 1.0, load_steps)
    total_iter = 0
    last_stable, last_q = 0.0, qpos.copy()
    eig = None
    for s in scales:
        m.opt.gravity[:] = s * g_full
        q_try, ok, res, it = _newton(m, data, qpos.copy(), qadr, dofs, tol, max_iter)
        total_iter += it
        lam = None
        if ok:
            lam, eig = _min_stiffness_eigenvalue(m, data, q_try, qadr, dofs)
        if not ok or lam is None or lam <= 0.0:  # (lam is None exactly when not ok)
            why = (
                f"Newton did not converge (residual {res:.3e} > {tol:.1e} after "
                f"{max_iter} iterations)"
                if not ok
                else f"the equilibrium found is unstable (smallest tangent-stiffness "
                f"eigenvalue {lam:.4g} <= 0)"
            )
            lo, hi, q_lo = last_stable, float(s), last_q.copy()
            if load_steps > 1:
                for _ in range(FOLD_BISECTIONS):
                    mid = 0.5 * (lo + hi)
                    q_mid, stable = _stable_at(
                        m, data, g_full, mid, q_lo, qadr, dofs, tol, max_iter
                    )
                    if stable:
                        lo, q_lo = mid, q_mid
                    else:
                        hi = mid
            raise EquilibriumError(
                f"no stable static equilibrium at gravity scale {s:.4g} g: {why}. The "
                f"loading path folds between {lo:.4f} g (last stable equilibrium) and "
                f"{hi:.4f} g (stiffness set {params.stiffness_set!r}; see docs/passenger.md, "
                "'Equilibrium')"
            )
        qpos = q_try
        last_stable, last_q = float(s), qpos.copy()
    m.opt.gravity[:] = g_full
    r = _residual(m, data, qpos, dofs)
    q0, forces = static_readout(m, data)
    assert eig is not None  # set at every load step (load_steps >= 1) or raised above
    track = dof_addresses(m, SEAT_TRACK_JOINTS)
    load = -(data.qfrc_smooth[track] - data.qfrc_actuator[track])
    return Equilibrium(
        qpos=qpos.copy(),
        q0=q0,
        forces=forces,
        residual=float(np.max(np.abs(r))),
        stiffness_eigenvalues=eig,
        iterations=total_iter,
        seat_track_load=load,
    )


def settle_preload(params: PassengerParameters) -> dict[str, float]:
    """The element preloads of the Section 2.6 start: none, except that with
    ``muscle_rest_length="table7"`` each muscle's unstretched length is Table 7's L0, so
    it starts stretched by (length at Table 12) - L0 [m] (negative: slack).

    Parameters
    ----------
    params : PassengerParameters

    Returns
    -------
    dict of str to float
        ``{muscle: stretch [m]}``, or empty (stress-free).

    Examples
    --------
    The longissimus is 265.5 mm long at Table 12 (Eq. 14) against Table 7's 265.7 mm, so
    it starts slack by 0.19 mm:

    >>> from ridecomfort_mj.passenger import PassengerParameters
    >>> from ridecomfort_mj.passenger.equilibrium import settle_preload
    >>> settle_preload(PassengerParameters())
    {}
    >>> pre = settle_preload(PassengerParameters(muscle_rest_length="table7"))
    >>> round(1e3 * pre["longissimus"], 2)
    -0.19
    """
    if params.muscle_rest_length != "table7":
        return {}
    geo = PassengerGeometry(params)
    return {m: float(geo.muscles[m].length - params.muscles[m].rest_length_table7) for m in MUSCLES}


def settle(
    model: mujoco.MjModel, params: PassengerParameters, *, load_steps: int = SETTLE_LOAD_STEPS
) -> Equilibrium:
    """Section 2.6: from the stress-free Table 12 pose, continue gravity 0 -> 1 g.

    `model` is built with :func:`settle_preload` (stress-free but for Table 7 muscle
    stretch).

    Parameters
    ----------
    model : mujoco.MjModel
        The stress-free passenger.
    params : PassengerParameters
        Its parameters.
    load_steps : int
        Gravity increments of the loading path.

    Returns
    -------
    Equilibrium
        As :func:`solve_equilibrium`.

    Raises
    ------
    EquilibriumError
        Naming the fold when there is no stable equilibrium on the path (the modified set,
        docs/passenger.md).

    Examples
    --------
    The settled initial set departs from Table 12, but the seat track still carries the
    517.40 N weight of passenger and cushion:

    >>> from ridecomfort_mj.passenger import PassengerParameters
    >>> from ridecomfort_mj.passenger.equilibrium import settle, settle_preload
    >>> from ridecomfort_mj.passenger.mjcf import build_passenger_spec
    >>> p = PassengerParameters()
    >>> eq = settle(build_passenger_spec(p, preload=settle_preload(p)).compile(), p)
    >>> round(float(eq.seat_track_load[1]), 2), bool(eq.stiffness_eigenvalues[0] > 0)
    (517.4, True)
    """
    return solve_equilibrium(model, params, load_steps=load_steps)


SUPPORT_STEP = 2e-3
"""m: the largest move of a backrest support between two equilibrium solves while it is
adjusted (the quasi-static path of a seat adjustment with the passenger seated)."""

SUPPORT_PRELOAD_TOLERANCE = 1e-6
"""N: a support adjusted to a target preload carries it to this tolerance."""


def _move_support(model: mujoco.MjModel, which: str, shift: float) -> None:
    """Move backrest support `which` by `shift` [m] along e_R (+ toward the passenger):
    its pad's rest length grows by `shift` (the compression q_R = L0 - L)."""
    a = model.actuator(f"backrest_{which}_contact")
    a.biasprm[0] += -a.biasprm[1] * shift  # biasprm = [k L0, -k, -b]


def adjust_supports(
    model: mujoco.MjModel,
    params: PassengerParameters,
    eq: Equilibrium,
    *,
    touch: bool = False,
    max_iter: int = 60,
) -> tuple[dict[str, float], Equilibrium]:
    """Move the backrest supports of a seated passenger and re-solve the equilibrium.

    The seat adjustment after the Section 2.6 settle (issue 19): the passenger sits down
    on the Table 9 seat (`eq`, the settled equilibrium of `model`), then each support is
    moved along the backrest normal e_R, in steps of at most :data:`SUPPORT_STEP`, each
    followed by a Newton solve with the stability check of :func:`solve_equilibrium`:

    1. with `touch` (``backrest_fit="touch_settled"``) and for every pad with a target
       preload, a pad standing open is first moved onto the back (zero force; a push-only
       pad keeps the :data:`INACTIVE_GAP` slack of every zero-force unilateral element);
    2. by ``seat.backrest_<pad>_position``;
    3. a pad with a target ``seat.backrest_<pad>_preload`` > 0 is moved (secant on the
       support position) until its static push equals the target to
       :data:`SUPPORT_PRELOAD_TOLERANCE`.

    Settling with the support already moved is not the same thing: the loading path then
    starts with the pad pressed into the stress-free Table 12 pose (docs/passenger.md,
    "Backrest supports").

    Parameters
    ----------
    model : mujoco.MjModel
        The settled passenger; its supports are moved on a shallow copy.
    params : PassengerParameters
        Its parameters (``seat`` gives positions, preloads and the contact law).
    eq : Equilibrium
        The settled equilibrium of `model`.
    touch : bool
        Move an open pad onto the back first (``backrest_fit="touch_settled"``).
    max_iter : int
        Newton iterations per solve, and secant iterations on a target preload.

    Returns
    -------
    shifts : dict
        ``{pad: move [m]}`` of each support from where `model` has it (+ toward the passenger).
    eq : Equilibrium
        The equilibrium with the supports moved, on `model`'s coordinates.

    Raises
    ------
    EquilibriumError
        If a step has no stable equilibrium, or a target preload is not reached.
    """
    seat = params.seat
    two_sided = seat.backrest_contact == "two_sided"
    m = copy.copy(model)
    shifts = {b: 0.0 for b in BACKRESTS}
    state = {"eq": eq}

    def move(delta: dict[str, float]) -> None:
        n = int(np.ceil(max(abs(v) for v in delta.values()) / SUPPORT_STEP)) if delta else 0
        for _ in range(n):
            for b, v in delta.items():
                _move_support(m, b, v / n)
                shifts[b] += v / n
            state["eq"] = solve_equilibrium(m, params, start=state["eq"].qpos, max_iter=max_iter)

    first = {}
    for b in BACKRESTS:
        gap = -eq.q0[f"backrest_{b}"]  # q = compression; an open pad has q < 0
        slack = 0.0 if two_sided else INACTIVE_GAP
        if (touch or seat.support_preload(b) > 0.0) and gap > slack:
            first[b] = gap - slack
        first[b] = first.get(b, 0.0) + seat.support_position(b)
    move({b: v for b, v in first.items() if v != 0.0})
    targets = {b: seat.support_preload(b) for b in BACKRESTS if seat.support_preload(b) > 0.0}
    if not targets:
        return shifts, state["eq"]
    k_est = {b: 0.5 * dict((br.name, br.stiffness) for br in seat.backrests())[b] for b in targets}
    last: dict[str, tuple[float, float]] = {}
    for _ in range(max_iter):
        f = {b: state["eq"].forces[f"backrest_{b}"] for b in targets}
        err = {b: targets[b] - f[b] for b in targets}
        if all(abs(e) < SUPPORT_PRELOAD_TOLERANCE for e in err.values()):
            return shifts, state["eq"]
        for b in targets:  # secant estimate of d(push)/d(support position)
            if b in last and shifts[b] != last[b][0] and f[b] != last[b][1]:
                k_est[b] = max((f[b] - last[b][1]) / (shifts[b] - last[b][0]), 1.0)
            last[b] = (shifts[b], f[b])
        move({b: float(np.clip(err[b] / k_est[b], -SUPPORT_STEP, SUPPORT_STEP)) for b in targets})
    raise EquilibriumError(
        "the backrest support did not reach its target preload: "
        + ", ".join(
            f"{b} {state['eq'].forces[f'backrest_{b}']:.4g} N (target {targets[b]:g} N)"
            for b in targets
        )
    )


def set_drive_feedforward(model: mujoco.MjModel, eq: Equilibrium) -> None:
    """Put the static seat-track load into the drive servos' constant bias (biasprm[0]),
    so the servos hold the seat track at equilibrium with zero velocity error.

    Parameters
    ----------
    model : mujoco.MjModel
        The passenger (changed in place: ``biasprm[0]`` of ``drive_U_s``, ``drive_W_s``,
        ``drive_omega_p``).
    eq : Equilibrium
        Its equilibrium (``seat_track_load``: x [N], z [N], pitch [N m]).

    Examples
    --------
    The heave servo then holds the 517.40 N weight of passenger and cushion:

    >>> from ridecomfort_mj.passenger import PassengerParameters
    >>> from ridecomfort_mj.passenger.equilibrium import (
    ...     set_drive_feedforward, solve_equilibrium, solve_preload)
    >>> from ridecomfort_mj.passenger.mjcf import build_passenger_spec
    >>> p = PassengerParameters(stiffness_set="modified", equilibrium="least_energy")
    >>> m = build_passenger_spec(p, preload=solve_preload(p)).compile()
    >>> set_drive_feedforward(m, solve_equilibrium(m, p))
    >>> round(float(m.actuator("drive_W_s").biasprm[0]), 2)
    517.4
    """
    for aname, load in zip(DRIVE_ACTUATORS, eq.seat_track_load):
        model.actuator(aname).biasprm[0] = load
