"""Many small non-negative least-squares problems at once: Lawson–Hanson's active-set method,
run in lockstep over the batch with numpy.

    min_{x >= 0} || sum_k x_k a_k - t ||^2,   a_k in R^D the rows of `columns` (K, D), t in R^D.

This is the six-wrench QP of `sdx.metrics.qp` (D = 6, K = 8 contacts x cone edges). The method
is exact: it ends at a point that satisfies the KKT conditions to rounding error, in a finite
number of steps. Each step adds the free column with the largest gradient a_k^T r (r = t - Ax)
to the passive set, solves the unconstrained least squares on the passive columns, and walks
back toward the last feasible point while that solution has a non-positive entry (Lawson &
Hanson, "Solving Least Squares Problems", 1974, ch. 23). In exact arithmetic the passive
columns stay linearly independent, so they number at most D and every least squares is a
(D + D) x D QR, batched; where rounding lets a column parallel to a passive one in (two
contacts with the same wrench), its system takes the minimum-norm solution. Problems that finish leave the working set; nothing depends on a problem's batch
neighbours, on threads or on timing, so results are identical run to run.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

GRADIENT_TOLERANCE = 1e-12
"""A free column enters only if its gradient a_k^T r exceeds this (units of |a| |t|)."""


@dataclass(frozen=True)
class NNLSResult:
    x: np.ndarray
    """(N, K) the minimisers, 0 outside each problem's allowed columns."""
    residual: np.ndarray
    """(N, D) t - A x at the minimiser."""
    iterations: int
    """Lockstep iterations the whole batch took."""
    converged: np.ndarray
    """(N,) bool, the problem passed the optimality test (no free column with a positive
    gradient) within the iteration cap."""


def _passive_least_squares(
    columns: np.ndarray, targets: np.ndarray, slots: np.ndarray
) -> np.ndarray:
    """(n, D) least-squares coefficients of the columns named by `slots` (n, D), -1 = empty.

    Empty slots get a zero column above and a unit row below, [A_P; E] z = [t; 0], so its empty
    coefficients come out exactly 0; a system whose R has an exact 0 on its diagonal (parallel
    passive columns) is solved by the pseudo-inverse instead.
    """
    n, _, dim = columns.shape
    filled = slots >= 0
    chosen = np.take_along_axis(columns, np.where(filled, slots, 0)[..., None], axis=1)  # (n, D, D)
    system = np.zeros((n, 2 * dim, dim))
    system[:, :dim] = np.swapaxes(chosen * filled[..., None], 1, 2)
    system[:, dim:] = np.eye(dim) * ~filled[:, None, :]
    q, r = np.linalg.qr(system)
    rhs = np.einsum("nij,ni->nj", q[:, :dim], targets)
    # A column that enters parallel to a passive one (two contacts with the same wrench) leaves
    # an exact zero on R's diagonal: those systems take the minimum-norm solution instead.
    singular = (np.diagonal(r, axis1=1, axis2=2) == 0).any(1)
    z = np.zeros((n, dim))
    if (~singular).any():
        z[~singular] = np.linalg.solve(r[~singular], rhs[~singular][..., None])[..., 0]
    if singular.any():
        z[singular] = (np.linalg.pinv(r[singular]) @ rhs[singular][..., None])[..., 0]
    return z * filled


def nnls_batched(
    columns: np.ndarray,
    targets: np.ndarray,
    allowed: np.ndarray | None = None,
    max_iterations: int | None = None,
) -> NNLSResult:
    """Solve N NNLS problems at once.

    Args:
        columns: (N, K, D) the columns a_k of each problem, as rows.
        targets: (N, D) the targets t.
        allowed: (N, K) bool, columns a problem may use (None: all).
        max_iterations: lockstep iteration cap (None: 3K + 10, far above what the method needs).
    """
    columns = np.asarray(columns, dtype=np.float64)
    targets = np.asarray(targets, dtype=np.float64)
    count, width, dim = columns.shape
    allowed = (
        np.ones((count, width), dtype=bool) if allowed is None else np.asarray(allowed, dtype=bool)
    )
    x = np.zeros((count, width))
    passive = np.zeros((count, width), dtype=bool)
    slots = np.full((count, dim), -1)
    size = np.zeros(count, dtype=int)
    adding = np.ones(count, dtype=bool)  # the next step adds a column (else it solves on P)
    running = np.ones(count, dtype=bool)
    converged = np.zeros(count, dtype=bool)
    cap, iterations = max_iterations or 3 * width + 10, 0
    while running.any() and iterations < cap:
        iterations += 1
        # Outer step: the free column with the largest gradient enters, or the problem is done.
        grow = np.nonzero(running & adding)[0]
        if len(grow):
            residual = targets[grow] - np.einsum("nk,nkd->nd", x[grow], columns[grow])
            gradient = np.einsum("nkd,nd->nk", columns[grow], residual)
            gradient = np.where(allowed[grow] & ~passive[grow], gradient, -np.inf)
            best = gradient.argmax(1)
            optimal = gradient[np.arange(len(grow)), best] <= GRADIENT_TOLERANCE
            # D independent passive columns leave no residual; more gain means rounding error.
            done = optimal | (size[grow] >= dim)
            converged[grow[optimal]] = True
            running[grow[done]] = False
            grow, best = grow[~done], best[~done]
            slots[grow, size[grow]] = best
            size[grow] += 1
            passive[grow, best] = True
            adding[grow] = False
        # Inner step: least squares on the passive set; accept it if positive, else walk back.
        solve = np.nonzero(running & ~adding)[0]
        if not len(solve):
            continue
        z = _passive_least_squares(columns[solve], targets[solve], slots[solve])
        filled = slots[solve] >= 0
        index = np.where(filled, slots[solve], 0)
        current = np.take_along_axis(x[solve], index, 1)
        negative = filled & (z <= 0)
        accept = ~negative.any(1)
        ratio = np.where(
            negative, current / np.where(negative, np.maximum(current - z, 1e-300), 1.0), np.inf
        )
        step = np.where(accept, 1.0, ratio.min(1))
        moved = current + step[:, None] * (z - current)
        # Leaving: the entries the walk drove to zero (at least the one that set the step).
        leave = ~accept[:, None] & filled & ((moved <= 0) | (negative & (ratio <= step[:, None])))
        moved = np.where(leave | ~filled, 0.0, moved)
        row, slot = np.nonzero(filled)
        x[solve[row], index[row, slot]] = moved[row, slot]
        row, slot = np.nonzero(leave)
        passive[solve[row], index[row, slot]] = False
        kept = np.where(leave, -1, slots[solve])
        order = np.argsort(kept < 0, axis=1, kind="stable")  # filled slots first, in order
        slots[solve] = np.take_along_axis(kept, order, 1)
        size[solve] = (slots[solve] >= 0).sum(1)
        adding[solve] = accept
    residual = targets - np.einsum("nk,nkd->nd", x, columns)
    return NNLSResult(x=x, residual=residual, iterations=iterations, converged=converged)
