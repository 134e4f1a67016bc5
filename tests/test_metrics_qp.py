"""QP residual form of force closure: both batched solvers (active set, proxsuite), qpsolvers, and the
differentiable surrogate."""

from __future__ import annotations

import numpy as np
import pytest
import torch
from scipy.optimize import nnls

from sdx.metrics.force_closure import force_closure_q1
from sdx.metrics.qp import (
    EXTERNAL_FORCES,
    QPSettings,
    force_closure_qp,
    force_closure_qp_loss,
    qp_residual_from_wrenches,
    qp_residual_loop,
)
from sdx.metrics.wrenches import primitive_wrenches


@pytest.fixture(params=["active_set", "proxsuite"])
def settings(request):
    return QPSettings(solver=request.param, threads=1)


def _random_grasps(batch: int, count: int, seed: int, noise: float = 0.3):
    rng = np.random.default_rng(seed)
    direction = rng.normal(size=(batch, count, 3))
    direction /= np.linalg.norm(direction, axis=-1, keepdims=True)
    normals = direction + noise * rng.normal(size=direction.shape)
    normals /= np.linalg.norm(normals, axis=-1, keepdims=True)
    return 0.05 * direction, normals


def _nnls_residuals(wrenches: np.ndarray, externals: np.ndarray) -> np.ndarray:
    """Independent reference: Lawson–Hanson NNLS, min_{lam >= 0} ||W^T lam + w||."""
    return np.array([[nnls(w.T, -e)[1] ** 2 for e in externals] for w in wrenches])


def test_batched_residuals_match_nnls_and_are_certified(settings):
    points, normals = _random_grasps(40, 4, seed=0)
    wrenches, valid = primitive_wrenches(points, normals, friction=0.5)
    result = qp_residual_from_wrenches(wrenches, valid, settings=settings)
    np.testing.assert_allclose(
        result.residual, _nnls_residuals(wrenches, EXTERNAL_FORCES), atol=1e-8
    )
    assert result.solved.all()
    assert (result.residual > 1e-3).any() and (result.residual < 1e-9).any()
    # The edge forces are feasible and reproduce the residual.
    assert (result.edge_forces >= 0).all()
    achieved = np.einsum("bek,bkd->bed", result.edge_forces, wrenches) + EXTERNAL_FORCES[None]
    np.testing.assert_allclose((achieved**2).sum(-1), result.residual, atol=1e-6)


def test_qpsolvers_loop_agrees_with_the_batched_solver(settings):
    points, normals = _random_grasps(8, 5, seed=1)
    wrenches, valid = primitive_wrenches(points, normals, friction=0.3)
    batched = qp_residual_from_wrenches(wrenches, valid, settings=settings)
    loop = qp_residual_loop(wrenches, valid, settings=settings)
    assert loop.solved.all()
    np.testing.assert_allclose(loop.residual, batched.residual, atol=1e-8)


def test_frictionless_antipodal_pair_resists_only_along_its_axis(settings):
    points = np.array([[[0.03, 0, 0], [-0.03, 0, 0]]])
    normals = np.array([[[1.0, 0, 0], [-1.0, 0, 0]]])
    result = force_closure_qp(points, normals, friction=0.0, settings=settings)
    # External +x -x are pushed back by the pads; y and z cannot be resisted at all.
    np.testing.assert_allclose(result.residual[0], [0, 1, 1, 0, 1, 1], atol=1e-9)


def test_residual_is_zero_exactly_when_the_grasp_is_in_force_closure(settings):
    points, normals = _random_grasps(60, 4, seed=2)
    closure = force_closure_q1(points, normals, friction=0.5).q1 > 0
    assert 0.2 < closure.mean() < 0.9
    wrenches12 = force_closure_qp(
        points, normals, friction=0.5, external="wrenches", settings=settings
    )
    np.testing.assert_array_equal(wrenches12.resists_all, closure)
    forces6 = force_closure_qp(points, normals, friction=0.5, settings=settings)
    assert forces6.resists_all[closure].all()


def test_skipping_grasps_known_in_closure_gives_the_same_residuals(settings):
    points, normals = _random_grasps(30, 4, seed=3)
    closure = force_closure_q1(points, normals).q1 > 0
    full = force_closure_qp(points, normals, settings=settings)
    skipped = force_closure_qp(points, normals, settings=settings, skip=closure)
    np.testing.assert_allclose(skipped.residual, full.residual, atol=1e-8)


def test_grasp_without_contacts_resists_nothing(settings):
    points, normals = _random_grasps(2, 3, seed=4)
    mask = np.array([[False, False, False], [True, True, True]])
    result = force_closure_qp(points, normals, mask, settings=settings)
    np.testing.assert_allclose(result.residual[0], np.ones(6))


def test_qp_loss_gradient_matches_finite_differences_of_the_residual(settings):
    points, normals = _random_grasps(3, 3, seed=5, noise=0.8)
    p = torch.tensor(points, requires_grad=True)
    n = torch.tensor(normals, requires_grad=True)
    loss = force_closure_qp_loss(p, n, friction=0.3, settings=settings)
    assert (loss > 1e-3).all()  # away from closure, where the residual is smooth
    loss.sum().backward()
    rng = np.random.default_rng(6)
    for tensor, grad, base in ((p, p.grad, points), (n, n.grad, normals)):
        direction = rng.normal(size=base.shape)
        step = 1e-5

        def value(x, base=base, tensor=tensor):
            args = {"points": points, "normals": normals}
            args["points" if tensor is p else "normals"] = x
            return force_closure_qp(
                args["points"], args["normals"], friction=0.3, settings=settings
            ).residual.sum()

        numeric = (value(base + step * direction) - value(base - step * direction)) / (2 * step)
        analytic = float((grad * torch.tensor(direction)).sum())
        assert analytic == pytest.approx(numeric, rel=1e-4, abs=1e-6)


def test_non_finite_contacts_are_reported_unsolved(settings):
    points, normals = _random_grasps(2, 4, seed=7)
    normals[0, 1] = np.nan
    result = force_closure_qp(points, normals, settings=settings)
    assert not result.solved[0].any() and result.solved[1].all()
    np.testing.assert_allclose(result.residual[0], np.ones(6))


def test_active_set_nnls_matches_scipy_on_random_and_degenerate_problems():
    from sdx.metrics.nnls import nnls_batched

    rng = np.random.default_rng(8)
    columns = rng.normal(size=(300, 12, 4))
    columns[:50, 1] = columns[:50, 0]  # duplicated columns
    columns[50:100, 2] = 0.0  # zero columns
    columns[100:150] = np.abs(columns[100:150])  # a pointed cone: many targets outside it
    targets = rng.normal(size=(300, 4))
    targets[150:160] = 0.0
    allowed = rng.random((300, 12)) > 0.2
    result = nnls_batched(columns, targets, allowed)
    assert result.converged.all() and (result.x >= 0).all() and not result.x[~allowed].any()
    for i in range(300):
        reference = nnls(columns[i][allowed[i]].T, targets[i])[1]
        assert np.linalg.norm(result.residual[i]) == pytest.approx(reference, abs=1e-10)
    # A problem's answer does not depend on its batch neighbours.
    alone = nnls_batched(columns[7:8], targets[7:8], allowed[7:8])
    np.testing.assert_array_equal(alone.x[0], result.x[7])


def test_passive_least_squares_survives_parallel_columns():
    """Two contacts with the same wrench along an axis make R's diagonal exactly 0 (a Shadow
    Dexonomy candidate crashed the metrics on it): the solve falls back to the minimum-norm
    least squares instead of raising, and fits the target as well as the columns can."""
    from sdx.metrics.nnls import _passive_least_squares

    columns = np.zeros((1, 3, 6))
    columns[0, 0, 0] = columns[0, 1, 0] = 1.0  # the same wrench twice
    columns[0, 2, 1] = 2.0
    targets = np.array([[3.0, 1.0, 0.5, 0.0, 0.0, 0.0]])
    slots = np.array([[0, 1, 2, -1, -1, -1]])
    z = _passive_least_squares(columns, targets, slots)
    assert np.isfinite(z).all()
    fitted = np.einsum("nk,nkd->nd", z[:, :3], columns)
    np.testing.assert_allclose(fitted[0, :2], [3.0, 1.0], atol=1e-9)
    np.testing.assert_allclose(z[0, :2], [1.5, 1.5], atol=1e-9)  # minimum norm splits it
    assert (z[0, 3:] == 0).all()
