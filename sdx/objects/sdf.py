"""The grid SDF in torch: batched, differentiable `distance, gradient = field(points)`.

The grid is built by `sdx.objects.sdf_grid` (see its docstring for the design). Here each query
finds its cell (coarse, or a brick's fine cell), gathers the 8 corner nodes and blends their
first-order models; the gradient returned is the exact derivative of the returned distance.
Both outputs are differentiable w.r.t. the points: the gradient's derivative is the exact
Hessian of that piecewise interpolant (zero-measure cell faces, where the gradient jumps, aside),
so a loss built from contact normals gets gradients through the normals too.

Example:
    field = GridSDF(build_sdf_grid(mesh, SDFGridConfig()))
    distance, gradient = field(points)          # (..., 3) -> (...), (..., 3)
"""

from __future__ import annotations

import numpy as np
import torch

from sdx.objects.sdf_grid import SDFGrid, _brick_local


def _node_positions(grid: SDFGrid) -> np.ndarray:
    """(M, 3) positions (m, from the grid origin) of the coarse nodes then every pool's brick
    nodes, in the order `_GridTensors` stacks them."""
    shape = grid.coarse_nodes.shape[:3]
    h = grid.coarse_spacing
    coarse = np.stack(np.meshgrid(*[np.arange(n) for n in shape], indexing="ij"), -1)
    parts = [coarse.reshape(-1, 3) * h]
    for cells, r in zip(grid.pool_cells(), grid.refine_factors, strict=True):
        local = _brick_local(r, r)
        parts.append((cells[:, None, :] * r + local[None]).reshape(-1, 3) * (h / r))
    return np.concatenate(parts)


class _GridTensors:
    """One or more grids' arrays as torch tensors on one device and dtype, laid out for gathering.

    Each node stores its first-order model d_i + g_i.(x - x_i) as the plane c_i + g_i.(x - o),
    o its grid's origin, so that blending the corner models is a trilinear interpolation of the
    four channels (c, g) followed by one dot product with the query point.

    Several grids (the objects of a batch of candidates) are stacked: their node planes and
    cell tables are concatenated, and every per-grid constant is a table row, gathered per query
    by its grid index. With one grid the rows broadcast and nothing is gathered.
    """

    def __init__(self, grids: list[SDFGrid], device: torch.device, dtype: torch.dtype):
        factors = grids[0].refine_factors or (1,)
        if any((g.refine_factors or (1,)) != factors for g in grids):
            raise ValueError("stacked SDF grids must share their refine factors")
        sizes = np.array([(r + 1) ** 3 for r in factors])
        planes, brick_tables = [], []
        origin, spacing, upper, cell_strides, coarse_strides = [], [], [], [], []
        cell_offset, row_offset, pool_starts, first_brick, first_row = [], [], [], [], []
        rows = cells = 0
        for grid in grids:
            shape = grid.coarse_nodes.shape[:3]
            nodes = np.concatenate(
                [grid.coarse_nodes.reshape(-1, 4)]
                + [pool.reshape(-1, 4) for pool in grid.brick_pools]
            ).astype(np.float64)
            plane = nodes.copy()
            plane[:, 0] = nodes[:, 0] - (nodes[:, 1:] * _node_positions(grid)).sum(-1)
            planes.append(plane)
            brick_tables.append(grid.brick_of_cell.reshape(-1))
            origin.append(grid.origin)
            spacing.append(grid.coarse_spacing)
            upper.append([n - 1 - 1e-4 for n in shape])
            cell_strides.append([(shape[1] - 1) * (shape[2] - 1), shape[2] - 1, 1])
            coarse_strides.append([shape[1] * shape[2], shape[2], 1])
            cell_offset.append(cells)
            row_offset.append(rows)
            # Per pool: first brick number and first row in `planes`.
            counts = np.zeros(len(factors), dtype=np.int64)
            counts[: len(grid.brick_counts)] = grid.brick_counts
            starts = np.concatenate([[0], np.cumsum(counts)[:-1]])
            pool_starts.append(starts[1:])
            first_brick.append(starts)
            first_row.append(
                rows + int(np.prod(shape)) + np.concatenate([[0], np.cumsum(counts * sizes)[:-1]])
            )
            rows += len(plane)
            cells += grid.brick_of_cell.size

        def table(values, kind=dtype):
            return torch.as_tensor(np.asarray(values), device=device, dtype=kind)

        self.grids = len(grids)
        self.planes = table(np.concatenate(planes))  # (M, 4)
        self.brick_of_cell = table(np.concatenate(brick_tables), torch.int64)
        # Per grid (G rows): origin and upper cell bound (G, 3), spacing (G,), strides (G, 3),
        # offsets of its cells and nodes in the stacked tables (G,), pool layout (G, pools).
        self.origin = table(origin)
        self.spacing = table(spacing)
        self.upper = table(upper)
        self.cell_strides = table(cell_strides, torch.int64)
        self.coarse_strides = table(coarse_strides, torch.int64)
        self.cell_offset = table(cell_offset, torch.int64)
        self.row_offset = table(row_offset, torch.int64)
        self.pool_starts = table(pool_starts, torch.int64).reshape(len(grids), -1)
        self.first_brick = table(first_brick, torch.int64)
        self.first_row = table(first_row, torch.int64)
        self.factor = table(factors, torch.int64)
        self.brick_size = table(sizes, torch.int64)

    def per_point(self, grid: torch.Tensor | None) -> dict[str, torch.Tensor]:
        """The per-grid constants for queries of `grid` (P,) (None: the only grid), each with
        the point index last, (k, P) or (P,), or broadcastable to it."""
        if grid is None:
            if self.grids != 1:
                raise ValueError("queries of stacked SDF grids need a grid index per point")
            return {
                "origin": self.origin[0][:, None],
                "spacing": self.spacing[0],
                "upper": self.upper[0][:, None],
                "cell_strides": self.cell_strides[0][:, None],
                "coarse_strides": self.coarse_strides[0][:, None],
                "cell_offset": self.cell_offset[0],
                "row_offset": self.row_offset[0],
                "pool_starts": self.pool_starts[0][:, None],
            }
        return {
            "origin": self.origin[grid].T,
            "spacing": self.spacing[grid],
            "upper": self.upper[grid].T,
            "cell_strides": self.cell_strides[grid].T,
            "coarse_strides": self.coarse_strides[grid].T,
            "cell_offset": self.cell_offset[grid],
            "row_offset": self.row_offset[grid],
            "pool_starts": self.pool_starts[grid].T,
        }


def _evaluate(
    tensors: _GridTensors,
    points: torch.Tensor,
    hessian: bool = False,
    grid: torch.Tensor | None = None,
) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor | None]:
    """Distance (P,), its gradient (P, 3) and, if asked, the gradient's Jacobian (3, 3, P) at
    points (P, 3), point p in grid `grid[p]` of stacked tensors (None: the only grid); no
    autograd graph is built.

    The Jacobian is the Hessian of the returned distance: entry [k, j] is d gradient_k / d x_j,
    exact for the piecewise interpolant (cell faces, where the gradient jumps, are ignored) and
    exactly symmetric. Works on (3, P) and (channels, corners, P) tensors with the point index
    innermost and contiguous: small trailing dimensions are slow in torch on a CPU.
    """
    own = tensors.per_point(grid)
    h = own["spacing"]
    local = (points - own["origin"].T).T.contiguous()  # (3, P) metres from the grid origin
    scaled = local / h
    clamped = torch.minimum(torch.clamp(scaled, min=0.0), own["upper"])
    cell_float = clamped.floor()
    frac = clamped - cell_float
    cell = cell_float.long()
    cs = own["cell_strides"]
    brick = tensors.brick_of_cell[
        own["cell_offset"] + cell[0] * cs[0] + cell[1] * cs[1] + cell[2] * cs[2]
    ]
    refined = brick >= 0

    # Which pool each brick is in, and that pool's layout; unrefined cells act as r = 1.
    pool = torch.zeros_like(brick)
    for start in own["pool_starts"]:
        pool += (brick >= start).long()
    if grid is None:
        first_brick, first_row = tensors.first_brick[0][pool], tensors.first_row[0][pool]
    else:
        first_brick, first_row = tensors.first_brick[grid, pool], tensors.first_row[grid, pool]
    r = torch.where(refined, tensors.factor[pool], 1)
    side = r + 1
    fine = frac * r
    fine_cell_float = torch.minimum(fine.floor(), (r - 1).to(fine.dtype))
    t = fine - fine_cell_float  # (3, P) position inside the (fine) cell, in [0, 1]
    fine_cell = fine_cell_float.long()
    ks = own["coarse_strides"]
    brick_base = (
        first_row
        + (brick - first_brick) * tensors.brick_size[pool]
        + (fine_cell[0] * side + fine_cell[1]) * side
        + fine_cell[2]
    )
    coarse_base = own["row_offset"] + cell[0] * ks[0] + cell[1] * ks[1] + cell[2] * ks[2]
    base = torch.where(refined, brick_base, coarse_base)
    stride_x = torch.where(refined, side * side, ks[0])
    stride_y = torch.where(refined, side, ks[1])
    inverse_size = r.to(points.dtype) / h  # (P,) 1 / cell size

    # Corner order: index = 4 ox + 2 oy + oz.
    base_y = base + stride_y
    corner_index = torch.stack(
        [
            base,
            base + 1,
            base_y,
            base_y + 1,
            base + stride_x,
            base + stride_x + 1,
            base_y + stride_x,
            base_y + stride_x + 1,
        ]
    )  # (8, P)
    count = points.shape[0]
    corner = tensors.planes.index_select(0, corner_index.reshape(-1))  # (8 P, 4)
    corner = corner.reshape(8, count, 4).permute(2, 0, 1).contiguous()  # (4, 8, P)

    tx, ty, tz = t[0], t[1], t[2]
    low_z, high_z = corner[:, 0::2], corner[:, 1::2]  # (4, 4, P), corners ordered (ox, oy)
    slope_z = high_z - low_z
    along_z = low_z + tz * slope_z
    low_y, high_y = along_z[:, 0::2], along_z[:, 1::2]  # (4, 2, P), ordered ox
    slope_y = high_y - low_y
    along_y = low_y + ty * slope_y
    slope_x = along_y[:, 1] - along_y[:, 0]  # (4, P)
    value = along_y[:, 0] + tx * slope_x  # (4, P): blended plane (c, g)
    # d/dty: slope_y blended along x; d/dtz: slope_z blended along y, then x.
    d_ty = slope_y[:, 0] + tx * (slope_y[:, 1] - slope_y[:, 0])
    slope_z_y = slope_z[:, 0::2] + ty * (slope_z[:, 1::2] - slope_z[:, 0::2])  # (4, 2, P)
    d_tz = slope_z_y[:, 0] + tx * (slope_z_y[:, 1] - slope_z_y[:, 0])

    # distance = c + g . x at the point clamped into the grid, with c and g blended; its
    # gradient adds the blend's own slope.
    inside = clamped * h  # (3, P)
    blended_gradient = value[1:]  # (3, P)
    distance = value[0] + (blended_gradient * inside).sum(0)
    slopes = (slope_x, d_ty, d_tz)  # d(c, g)/dt_k, each (4, P)
    gradient = torch.stack(
        [
            blended_gradient[k] + (d[0] + (d[1:] * inside).sum(0)) * inverse_size
            for k, d in enumerate(slopes)
        ]
    )  # (3, P)

    jacobian = None
    if hessian:
        # distance = c(t) + g(t).x with t_k = s x_k + const (s = 1 / cell size) and (c, g)
        # multilinear in t, so there are no d2/dt_k2 terms, and with _kj = d2/dt_k dt_j
        #   d gradient_k / d x_j = s (dg_k/dt_j + dg_j/dt_k) + s^2 (c_kj + g_kj . x),
        # symmetric in k and j; each entry is computed once and used for both.
        twist_z = slope_z[:, 1::2] - slope_z[:, 0::2]  # (4, 2, P)
        mixed = {
            (0, 1): slope_y[:, 1] - slope_y[:, 0],
            (0, 2): slope_z_y[:, 1] - slope_z_y[:, 0],
            (1, 2): twist_z[:, 0] + tx * (twist_z[:, 1] - twist_z[:, 0]),
        }  # each (4, P)
        s2 = inverse_size * inverse_size
        entries: dict[tuple[int, int], torch.Tensor] = {}
        for k in range(3):
            entries[k, k] = 2 * inverse_size * slopes[k][1 + k]
        for (k, j), m in mixed.items():
            entries[k, j] = entries[j, k] = inverse_size * (
                slopes[j][1 + k] + slopes[k][1 + j]
            ) + s2 * (m[0] + (m[1:] * inside).sum(0))
        jacobian = torch.stack([torch.stack([entries[k, j] for j in range(3)]) for k in range(3)])

    # Outside the grid: distance to the grid plus the field at the nearest grid point.
    outside_axis = clamped != scaled
    if bool(outside_axis.any()):
        gap = (scaled - clamped) * h  # (3, P)
        gap_length = gap.norm(dim=0)
        safe_length = gap_length.clamp(min=1e-12)
        along_gap = gap / safe_length
        gradient = torch.where(outside_axis, 0.0, gradient) + along_gap
        distance = distance + gap_length
        if jacobian is not None:
            # The clamped coordinates no longer move: the field keeps its Hessian on the free
            # axes only, and the gap's unit vector adds (I - n n^T) / |gap| on the clamped ones.
            free = ~outside_axis
            eye = torch.eye(3, dtype=points.dtype, device=points.device)[:, :, None]
            projector = (eye - along_gap[:, None] * along_gap[None, :]) / safe_length
            jacobian = torch.where(
                free[:, None] & free[None, :],
                jacobian,
                torch.where(outside_axis[:, None] & outside_axis[None, :], projector, 0.0),
            )
    return distance, gradient.T, jacobian


class _GridSDFFunction(torch.autograd.Function):
    """(distance, gradient)(points) with analytic derivatives of both outputs as its backward.

    The gradient's Jacobian (the distance's Hessian) is computed in the backward, and only when
    the gradient output received a gradient, so callers that use the distance alone pay nothing
    for it. The backward is once-differentiable: differentiating it again raises.
    """

    @staticmethod
    def forward(ctx, points: torch.Tensor, tensors: _GridTensors, grid: torch.Tensor | None):  # type: ignore[override]
        distance, gradient, _ = _evaluate(tensors, points, grid=grid)
        ctx.save_for_backward(points, gradient)
        ctx.tensors, ctx.grid = tensors, grid
        ctx.set_materialize_grads(False)
        return distance, gradient

    @staticmethod
    @torch.autograd.function.once_differentiable
    def backward(ctx, grad_distance: torch.Tensor | None, grad_gradient: torch.Tensor | None):  # type: ignore[override]
        points, gradient = ctx.saved_tensors
        grad_points = None
        if grad_distance is not None:
            grad_points = grad_distance[:, None] * gradient
        if grad_gradient is not None:
            _, _, jacobian = _evaluate(ctx.tensors, points, True, ctx.grid)  # (3, 3, P)
            # d loss / d x_j = sum_k d loss / d gradient_k * d gradient_k / d x_j.
            through = (grad_gradient.T[:, None] * jacobian).sum(0).T
            grad_points = through if grad_points is None else grad_points + through
        return grad_points, None, None


class GridSDF:
    """Callable signed distance of one object, or of several stacked:
    `field(points) -> (distance, gradient)`, or `field(points, grid)` with the grid of each point.

    Both outputs are differentiable w.r.t. points through torch autograd: the backward uses
    the analytic gradient for the distance and the analytic Hessian (symmetric, computed in the
    backward only when the gradient output is used) for the gradient. Second-order autograd
    through the backward is not supported. Without grad, nothing extra is computed.

    Stacked grids (one per object of a batch of candidates, `sdx.objects.ObjectBatch`) answer
    in one pass what separate fields would, to the last bit: each query reads only its grid.
    """

    def __init__(self, grid: SDFGrid | list[SDFGrid]):
        self.grids = list(grid) if isinstance(grid, (list, tuple)) else [grid]
        if not self.grids:
            raise ValueError("GridSDF needs at least one grid")
        self._tensors: dict[tuple[torch.device, torch.dtype], _GridTensors] = {}

    @property
    def grid(self) -> SDFGrid:
        """The grid of a single-object field."""
        if len(self.grids) != 1:
            raise AttributeError("a stacked GridSDF has several grids; see .grids")
        return self.grids[0]

    def _tensors_for(self, device: torch.device, dtype: torch.dtype) -> _GridTensors:
        key = (device, dtype)
        if key not in self._tensors:
            self._tensors[key] = _GridTensors(self.grids, device, dtype)
        return self._tensors[key]

    def __call__(
        self, points: torch.Tensor, grid: torch.Tensor | None = None
    ) -> tuple[torch.Tensor, torch.Tensor]:
        """Signed distance and its gradient.

        Args:
            points: (..., 3) metres in the object frame; float32 or float64, any device.
            grid: for stacked grids, which grid each point is in: an int tensor broadcastable
                to points.shape[:-1] (e.g. (B, 1) for points (B, K, 3)); None with one grid.
        Returns:
            distance (...) metres, positive outside; gradient (..., 3).
        """
        if points.shape[-1] != 3:
            raise ValueError(f"points must have shape (..., 3), got {tuple(points.shape)}")
        if not points.is_floating_point():
            points = points.to(torch.float32)
        batch_shape = points.shape[:-1]
        flat = points.reshape(-1, 3)
        tensors = self._tensors_for(flat.device, flat.dtype)
        if grid is not None:
            grid = torch.broadcast_to(grid.to(flat.device), batch_shape).reshape(-1)
        if flat.requires_grad and torch.is_grad_enabled():
            distance, gradient = _GridSDFFunction.apply(flat, tensors, grid)
        else:
            with torch.no_grad():
                distance, gradient, _ = _evaluate(tensors, flat, grid=grid)
        return distance.reshape(batch_shape), gradient.reshape(*batch_shape, 3)
