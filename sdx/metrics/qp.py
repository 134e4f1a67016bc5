"""Force closure in QP form (BODex, DexGraspBench) and a differentiable surrogate for optimization.

Definition (docs/design.md §4). For each unit external wrench w_e, the residual

    r_e = min_{f in cone} || G f + w_e ||^2 = min_{lam >= 0} || W^T lam + w_e ||^2,

W (K, 6) the primitive wrenches of `sdx.metrics.wrenches` (8-edge cones with unit normal
component, torques divided by the characteristic length) and lam >= 0 the edge coefficients.
The cone is unbounded (no force limit), so r_e = 0 exactly when the hand can resist -w_e:
with the six forces +-x +-y +-z ("forces", docs/design.md) zero residuals mean every force can be
resisted; with all twelve +-e_i ("wrenches") zero residuals are equivalent to force closure.
Residuals are dimensionless (squared wrench units) and at most ||w_e||^2 = 1.

How it is solved (`QPSettings.solver`):

- "active_set" (default): the primal NNLS directly, by Lawson–Hanson's active-set method run in
  lockstep over the whole batch (`sdx.metrics.nnls`). Exact to rounding, single-threaded,
  identical run to run; certified by the KKT conditions (dual feasibility W r >= 0 and the
  duality gap lam^T W r, both within `certificate_tolerance`).
- "proxsuite": the Lagrangian dual, a 6-variable QP with the same optimal value,

      r_e = ||y*||^2,   y* = argmin_y 1/2 ||y||^2 - w_e^T y   s.t.   W y >= 0,

  y* being the projection of w_e onto the dual cone of cone(W); at the optimum y* equals the
  residual vector W^T lam* + w_e, and lam* is the multiplier of W y >= 0. Solved by proxsuite's
  parallel solver (`BatchQP` + `solve_in_parallel`), ~10 ProxQP iterations per QP (mu_in =
  1e-3, no preconditioner). Certified: the clipped multipliers are feasible forces whose
  residual must match ||y*||^2 (`ForceClosureQPResult.solved`), because ProxQP's infeasibility
  heuristic can misfire on this always-feasible problem (it is switched off).

`qp_residual_single` goes through qpsolvers (ProxQP), one QP at a time, and
`qp_residual_loop` (a plain per-grasp loop over it) is the baseline the benchmark compares
against.

    >>> result = force_closure_qp(points, normals, mask, friction=0.5)
    >>> result.residual          # (B, 6) one residual per external force
    >>> loss = force_closure_qp_loss(points_t, normals_t)   # (B,) torch, differentiable
"""

from __future__ import annotations

import os
from dataclasses import dataclass

import numpy as np
import torch

from sdx.metrics.wrenches import DEFAULT_FRICTION, DEFAULT_NUM_EDGES, _as_numpy, primitive_wrenches

EXTERNAL_FORCES = np.concatenate([np.eye(6)[:3], -np.eye(6)[:3]])
"""(6, 6) unit external forces +x +y +z -x -y -z (no torque), docs/design.md §4."""
EXTERNAL_WRENCHES = np.concatenate([np.eye(6), -np.eye(6)])
"""(12, 6) all unit axis wrenches; zero residual on all of them <=> force closure."""
ZERO_RESIDUAL = 1e-6
"""Residuals at or below this count as zero (the solver's accuracy is ~1e-9)."""
PADDING_VARIABLES = 9
"""Decoupled, zero-cost variables appended to the 6-variable dual. ProxQP's automatic backend
choice picks its primal-dual LDLT only when there are few constraints per variable; with 15
variables it does, and that solved these QPs ~25 % faster than its primal LDLT (measured on
the 2-core dev box, 6144 QPs). The padding variables stay exactly 0."""


@dataclass(frozen=True)
class QPSettings:
    """How the residual QPs are solved (values chosen by measurement, see module doc)."""

    solver: str = "active_set"
    """"active_set" (batched Lawson–Hanson NNLS, exact, deterministic) or "proxsuite" (BatchQP)."""

    eps_abs: float = 1e-9
    """Absolute KKT tolerance of ProxQP (wrench units); proxsuite and qpsolvers only."""
    mu_in: float = 1e-3
    """Initial proximal step of the inequality multipliers (dimensionless); 1e-3 cut the
    iterations by ~25 % against ProxQP's default 0.1 on these problems."""
    threads: int | None = None
    """Threads of proxsuite's batched solver; None = all cores."""
    certificate_tolerance: float = 1e-6
    """Solved when the dual is feasible and the optimality gap is within this (squared wrench units)."""


@dataclass(frozen=True)
class ForceClosureQPResult:
    """Per grasp and external wrench, the QP residual and the contact forces achieving it."""

    residual: np.ndarray
    """(B, E) min_f ||G f + w_e||^2 (dimensionless), E external wrenches."""
    edge_forces: np.ndarray
    """(B, E, K) optimal edge coefficients lam* >= 0 (units of the contacts' normal force)."""
    solved: np.ndarray
    """(B, E) bool, the answer passed the primal–dual check."""

    @property
    def worst(self) -> np.ndarray:
        """(B,) the largest residual over the external wrenches."""
        return self.residual.max(1)

    @property
    def resists_all(self) -> np.ndarray:
        """(B,) bool, every external wrench is resisted (all residuals <= ZERO_RESIDUAL)."""
        return self.worst <= ZERO_RESIDUAL


def _externals(external) -> np.ndarray:
    if isinstance(external, str):
        if external == "forces":
            return EXTERNAL_FORCES
        if external == "wrenches":
            return EXTERNAL_WRENCHES
        raise ValueError(
            f"external must be 'forces', 'wrenches' or an (E, 6) array, got {external!r}"
        )
    return np.atleast_2d(np.asarray(external, dtype=np.float64))


def force_closure_qp(
    points,
    normals,
    mask=None,
    friction: float = DEFAULT_FRICTION,
    num_edges: int = DEFAULT_NUM_EDGES,
    torque_origin=None,
    external="forces",
    settings: QPSettings = QPSettings(),
    skip=None,
) -> ForceClosureQPResult:
    """QP residuals of a batch of grasps, batched (`settings.solver`).

    Args:
        points: (B, C, 3) contact points (m).
        normals: (B, C, 3) outward object normals (forces push along -n).
        mask: (B, C) bool real contacts; None = all.
        friction: mu; num_edges: cone edges; torque_origin: (B, 3) or None (contact centroid).
        external: "forces" (the six +-x +-y +-z of docs/design.md), "wrenches" (all twelve) or (E, 6).
        settings: solver settings.
        skip: see `qp_residual_from_wrenches`.

    Returns:
        ForceClosureQPResult with residual (B, E).
    """
    wrenches, valid = primitive_wrenches(points, normals, mask, friction, num_edges, torque_origin)
    return qp_residual_from_wrenches(wrenches, valid, external, settings, skip)


def _certify(wrenches: np.ndarray, target: np.ndarray, y: np.ndarray, z: np.ndarray, tol: float):
    """Residual, edge forces and a solved flag from the dual solution y and its multipliers z.

    The clipped multipliers lam = max(z, 0) are feasible forces, so ||W^T lam + w||^2 bounds the
    residual from above; ||y||^2 is the dual's value. Solved when y is feasible (W y >= -tol)
    and the two agree within tol.
    """
    forces = np.maximum(z, 0.0)
    primal = wrenches.T @ forces + target
    upper = float(primal @ primal)
    value = float(y @ y)
    feasible = (wrenches @ y).min(initial=0.0) >= -tol
    return value, forces, bool(feasible and abs(upper - value) <= tol)


def qp_residual_from_wrenches(
    wrenches, valid=None, external="forces", settings: QPSettings = QPSettings(), skip=None
) -> ForceClosureQPResult:
    """Batched QP residuals from primitive wrenches (B, K, 6) with validity (B, K).

    skip: optional (B,) bool of grasps known to be in force closure (Q1 > 0 from
    `force_closure_q1`): their residuals are exactly 0, since cone(W) is all of R^6, so their
    QPs are not solved (their edge forces are left at 0).
    """
    wrenches = _as_numpy(wrenches)
    batch, count, _ = wrenches.shape
    valid = np.ones((batch, count), dtype=bool) if valid is None else np.asarray(valid, dtype=bool)
    skip = np.zeros(batch, dtype=bool) if skip is None else np.asarray(skip, dtype=bool)
    # A NaN or infinite wrench makes a grasp unmeasurable: reported as resisting nothing, unsolved.
    broken = (valid & ~np.isfinite(wrenches).all(-1)).any(1)
    targets = _externals(external)
    n_ext = len(targets)
    residual = np.sum(targets**2, axis=1)[None].repeat(batch, 0)  # no contacts: nothing resists
    residual[skip] = 0.0
    edge_forces = np.zeros((batch, n_ext, count))
    solved = np.ones((batch, n_ext), dtype=bool)
    solved[broken] = False
    grasps = np.nonzero(~skip & ~broken & valid.any(1))[0]
    if len(grasps):
        grasp_of, external_of = np.repeat(grasps, n_ext), np.tile(np.arange(n_ext), len(grasps))
        solve = {"active_set": _solve_active_set, "proxsuite": _solve_proxsuite}.get(
            settings.solver
        )
        if solve is None:
            raise ValueError(
                f"QPSettings.solver must be 'active_set' or 'proxsuite', got {settings.solver!r}"
            )
        value, forces, ok = solve(
            wrenches[grasp_of], valid[grasp_of], targets[external_of], settings
        )
        residual[grasp_of, external_of] = value
        edge_forces[grasp_of, external_of] = forces
        solved[grasp_of, external_of] = ok
    return ForceClosureQPResult(residual=residual, edge_forces=edge_forces, solved=solved)


def _solve_active_set(wrenches, valid, targets, settings: QPSettings):
    """(value, edge forces, solved) of the QPs (n, K, 6) x (n, 6) by batched Lawson–Hanson."""
    from sdx.metrics.nnls import nnls_batched

    wrenches = np.where(
        valid[..., None], wrenches, 0.0
    )  # rows of absent contacts may hold anything
    result = nnls_batched(wrenches, -targets, valid)
    forces = result.x
    dual = -result.residual  # W^T lam + w: the residual vector, and the dual solution
    slack = np.einsum("nkd,nd->nk", wrenches, dual)
    feasible = np.where(valid, slack, np.inf).min(1) >= -settings.certificate_tolerance
    gap = np.einsum("nk,nk->n", forces, slack)  # primal minus dual objective
    ok = result.converged & feasible & (np.abs(gap) <= settings.certificate_tolerance)
    return np.einsum("nd,nd->n", dual, dual), forces, ok


def _solve_proxsuite(wrenches, valid, targets, settings: QPSettings):
    """(value, edge forces, solved) of the QPs (n, K, 6) x (n, 6) by proxsuite's BatchQP (the dual)."""
    import proxsuite

    dense = proxsuite.proxqp.dense
    count = wrenches.shape[1]
    size = 6 + PADDING_VARIABLES
    identity = np.eye(size)
    linear = np.zeros((len(targets), size))
    linear[:, :6] = -targets
    problems = dense.BatchQP()
    for i in range(len(targets)):
        rows = np.nonzero(valid[i])[0]
        constraint = np.zeros((len(rows), size))
        constraint[:, :6] = -wrenches[i, rows]
        qp = problems.init_qp_in_place(size, 0, len(rows))
        qp_settings = qp.settings
        qp_settings.eps_abs = settings.eps_abs
        qp_settings.eps_rel = 0.0
        # The dual is always feasible (y = 0): switch off the infeasibility heuristic,
        # which otherwise stops a few of these problems early.
        qp_settings.eps_primal_inf = 1e-12
        qp_settings.eps_dual_inf = 1e-12
        qp.init(
            identity,
            linear[i],
            None,
            None,
            constraint,
            np.full(len(rows), -1e20),
            np.zeros(len(rows)),
            compute_preconditioner=False,
            mu_in=settings.mu_in,
        )
    # proxsuite sets the process-wide OpenMP thread count (None meant 1), which torch
    # shares: pass an explicit count and give torch its own back afterwards.
    torch_threads = torch.get_num_threads()
    try:
        dense.solve_in_parallel(problems, settings.threads or os.cpu_count() or 1)
    finally:
        torch.set_num_threads(torch_threads)
    # Gather the solutions, then certify them all at once (see `_certify`).
    dual = np.empty((len(targets), 6))
    multipliers = np.zeros((len(targets), count))
    for i in range(len(targets)):
        results = problems.get(i).results
        dual[i] = results.x[:6]
        multipliers[i, valid[i]] = results.z
    forces = np.maximum(multipliers, 0.0)  # padding rows have zero wrenches and stay at 0
    primal = np.einsum("nk,nkd->nd", forces, wrenches) + targets
    upper = np.einsum("nd,nd->n", primal, primal)
    value = np.einsum("nd,nd->n", dual, dual)
    slack = np.einsum("nkd,nd->nk", wrenches, dual)
    feasible = np.where(valid, slack, np.inf).min(1) >= -settings.certificate_tolerance
    return value, forces, feasible & (np.abs(upper - value) <= settings.certificate_tolerance)


def qp_residual_single(wrenches, external="forces", settings: QPSettings = QPSettings()):
    """QP residuals of one grasp through qpsolvers (ProxQP backend), one QP per external wrench.

    Args:
        wrenches: (K, 6) primitive wrenches of the real contacts.
        external: as in `force_closure_qp`.

    Returns:
        residual (E,), edge forces (E, K) and solved (E,) bool, as numpy arrays.
    """
    import qpsolvers

    wrenches = _as_numpy(wrenches)
    targets = _externals(external)
    residual = np.sum(targets**2, axis=1)
    edge_forces = np.zeros((len(targets), len(wrenches)))
    solved = np.ones(len(targets), dtype=bool)
    if not len(wrenches):
        return residual, edge_forces, solved
    constraint = -wrenches
    upper = np.zeros(len(wrenches))
    for e, target in enumerate(targets):
        problem = qpsolvers.Problem(np.eye(6), -target, constraint, upper)
        # qpsolvers cannot switch off ProxQP's infeasibility heuristic; solving the "closest
        # feasible" problem instead keeps a false alarm from truncating the solve (the problem
        # is feasible, so it is the same problem), and the certificate decides.
        solution = qpsolvers.solve_problem(
            problem,
            solver="proxqp",
            backend="dense",
            eps_abs=settings.eps_abs,
            eps_rel=0.0,
            mu_in=settings.mu_in,
            compute_preconditioner=False,
            primal_infeasibility_solving=True,
        )
        residual[e], edge_forces[e], solved[e] = _certify(
            wrenches,
            target,
            np.asarray(solution.x, dtype=np.float64),
            np.asarray(solution.z, dtype=np.float64),
            settings.certificate_tolerance,
        )
    return residual, edge_forces, solved


def qp_residual_loop(
    wrenches, valid=None, external="forces", settings: QPSettings = QPSettings()
) -> ForceClosureQPResult:
    """The same as `qp_residual_from_wrenches`, as a plain per-grasp loop over qpsolvers."""
    wrenches = _as_numpy(wrenches)
    batch, count, _ = wrenches.shape
    valid = np.ones((batch, count), dtype=bool) if valid is None else np.asarray(valid, dtype=bool)
    n_ext = len(_externals(external))
    residual = np.zeros((batch, n_ext))
    edge_forces = np.zeros((batch, n_ext, count))
    solved = np.zeros((batch, n_ext), dtype=bool)
    for b in range(batch):
        rows = np.nonzero(valid[b])[0]
        residual[b], forces, solved[b] = qp_residual_single(wrenches[b, rows], external, settings)
        edge_forces[b][:, rows] = forces
    return ForceClosureQPResult(residual=residual, edge_forces=edge_forces, solved=solved)


def force_closure_qp_loss(
    points: torch.Tensor,
    normals: torch.Tensor,
    mask=None,
    friction: float = DEFAULT_FRICTION,
    num_edges: int = DEFAULT_NUM_EDGES,
    torque_origin=None,
    external="forces",
    settings: QPSettings = QPSettings(),
) -> torch.Tensor:
    """Differentiable QP-residual surrogate L_FC = sum_e min_lam ||W(p, n)^T lam + w_e||^2, (B,).

    The inner minimum is solved with the batched QP (no gradient); by Danskin's theorem the
    gradient of the minimum with respect to the contacts is the gradient of the objective at
    the optimal lam*, because the constraint lam >= 0 does not depend on them. So the loss is
    evaluated in torch with lam* held fixed and W rebuilt differentiably from points (B, C, 3)
    and normals (B, C, 3). It is 0 (up to ~1e-9) exactly when every external wrench is resisted.
    """
    wrenches, valid = primitive_wrenches(points, normals, mask, friction, num_edges, torque_origin)
    with torch.no_grad():
        solution = qp_residual_from_wrenches(
            wrenches.detach(), valid.cpu().numpy(), external, settings
        )
    forces = torch.as_tensor(solution.edge_forces, dtype=wrenches.dtype, device=wrenches.device)
    targets = torch.as_tensor(_externals(external), dtype=wrenches.dtype, device=wrenches.device)
    residual = torch.einsum("bek,bkd->bed", forces, wrenches) + targets[None]
    return (residual**2).sum(dim=(1, 2))
