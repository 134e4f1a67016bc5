"""A fast, batched, differentiable signed-distance field for one object, on a two-level grid.

Why a grid: exact mesh queries (Warp, `sdx.objects.exact`) answer about 0.2-0.5 M points/s on
one CPU thread; grasp optimization needs several million per second. The grid answers with a
few gathers and a blend per point, in torch, on any device.

Design (numbers measured by `benchmarks/sdf.py`, written down in docs/objects.md):

- A dense coarse grid (spacing `coarse_spacing`, 4 mm by default) covers the object's bounding
  box plus `padding`. Each node stores the exact signed distance d and its gradient g (the unit
  vector from the closest surface point, signed), from Warp.
- Coarse cells inside the accuracy band where the corner models disagree (the first-order
  extrapolation d_i + g_i.(x_j - x_i) from corner i misses corner j's distance by more than
  `refine_tolerance`) are refined into bricks of `refine_factor`^3 fine cells with their own
  exact nodes. Flat faces stay coarse; edges, thin walls, the medial surfaces of thin parts and
  scan noise get bricks.
- Inside a cell the distance is the trilinear blend of the corners' first-order models,
  f(x) = sum_i w_i(x) (d_i + g_i.(x - x_i)). Unlike the trilinear blend of values, this is exact
  for planes and cuts the error at a medial kink (the interior of a thin wall) from h/2 to h/8.
- Outside the grid, f(x) = f(p) + |x - p| with p the nearest grid point: an upper bound that
  keeps growing with distance, so "far" always reads as far.

The gradient returned is the exact derivative of the returned distance (so optimizers see a
consistent field); it is close to, not exactly, unit length. Distances are positive outside.

Example:
    grid = build_sdf_grid(mesh, SDFGridConfig())
    field = GridSDF(grid)
    distance, gradient = field(points)          # (..., 3) -> (...), (..., 3)
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import torch
import trimesh

from sdx.objects.exact import ExactMeshDistance


@dataclass(frozen=True)
class SDFGridConfig:
    """How the grid SDF is built. Changing any field changes the cache key."""

    coarse_spacing: float = 0.004
    """Coarse node spacing (m)."""
    refine_factor: int = 2
    """Fine cells per coarse cell along each axis in a brick (fine spacing = coarse / factor)."""
    accuracy_band: float = 0.02
    """Distance from the surface (m) within which cells are refined to meet the tolerance."""
    refine_tolerance: float = 0.0001
    """Largest disagreement between corner models (m) a coarse cell may keep without a brick."""
    padding: float = 0.025
    """Margin (m) of the grid beyond the mesh's bounding box; at least the accuracy band."""
    max_coarse_nodes: int = 1_500_000
    """Cap on the coarse grid's node count; the spacing grows for objects that would exceed it."""


@dataclass(frozen=True)
class SDFGrid:
    """The stored field (numpy arrays); see the module docstring for what each part means."""

    origin: np.ndarray
    """(3,) float64 metres: position of coarse node (0, 0, 0)."""
    coarse_spacing: float
    """Coarse node spacing actually used (m)."""
    refine_factor: int
    """Fine cells per coarse cell edge in a brick."""
    coarse_nodes: np.ndarray
    """(nx, ny, nz, 4) float32: distance (m) and gradient (3,) at every coarse node."""
    brick_of_cell: np.ndarray
    """(nx-1, ny-1, nz-1) int32: brick index of each coarse cell, -1 where it is not refined."""
    brick_nodes: np.ndarray
    """(n_bricks, r+1, r+1, r+1, 4) float32: distance and gradient at each brick's fine nodes."""

    @property
    def nbytes(self) -> int:
        """Memory the field's arrays take (bytes)."""
        return int(self.coarse_nodes.nbytes + self.brick_of_cell.nbytes + self.brick_nodes.nbytes)

    def to_arrays(self) -> dict[str, np.ndarray]:
        """Plain arrays for storage (see `from_arrays`)."""
        return {
            "sdf_origin": self.origin,
            "sdf_coarse_spacing": np.array(self.coarse_spacing),
            "sdf_refine_factor": np.array(self.refine_factor),
            "sdf_coarse_nodes": self.coarse_nodes,
            "sdf_brick_of_cell": self.brick_of_cell,
            "sdf_brick_nodes": self.brick_nodes,
        }

    @classmethod
    def from_arrays(cls, arrays: dict[str, np.ndarray]) -> SDFGrid:
        """Rebuild from `to_arrays` output; raises KeyError or ValueError if parts are missing."""
        grid = cls(
            origin=np.asarray(arrays["sdf_origin"], dtype=np.float64),
            coarse_spacing=float(arrays["sdf_coarse_spacing"]),
            refine_factor=int(arrays["sdf_refine_factor"]),
            coarse_nodes=np.asarray(arrays["sdf_coarse_nodes"], dtype=np.float32),
            brick_of_cell=np.asarray(arrays["sdf_brick_of_cell"], dtype=np.int32),
            brick_nodes=np.asarray(arrays["sdf_brick_nodes"], dtype=np.float32),
        )
        shape = grid.coarse_nodes.shape
        r = grid.refine_factor
        if (
            grid.origin.shape != (3,)
            or len(shape) != 4
            or shape[3] != 4
            or grid.brick_of_cell.shape != tuple(n - 1 for n in shape[:3])
            or grid.brick_nodes.shape[1:] != (r + 1, r + 1, r + 1, 4)
            or int(grid.brick_of_cell.max(initial=-1)) >= len(grid.brick_nodes)
        ):
            raise ValueError("stored SDF grid arrays have inconsistent shapes")
        return grid


# Fraction of a coarse cell by which the grid is shifted off the object's round coordinates.
_NODE_SHIFT = 0.3183

# The 8 corners of a cell as (x, y, z) offsets in {0, 1}, in the order of the flattened gather.
_CORNERS = np.array([[i >> 2 & 1, i >> 1 & 1, i & 1] for i in range(8)], dtype=np.int64)


def _node_values(exact: ExactMeshDistance, points: np.ndarray) -> np.ndarray:
    """(N, 3) points -> (N, 4) float32 [signed distance, unit gradient]."""
    distance, gradient, _ = exact.query(points)
    return np.concatenate([distance[:, None], gradient], axis=1).astype(np.float32)


def _corner_model_mismatch(nodes: np.ndarray, spacing: float) -> np.ndarray:
    """Per cell, the largest |d_i + g_i.(x_j - x_i) - d_j| over corner pairs (m).

    Args:
        nodes: (nx, ny, nz, 4) distance and gradient at nodes.
    Returns:
        (nx-1, ny-1, nz-1) float32.
    """
    nx, ny, nz = nodes.shape[:3]
    corner = [
        nodes[ox : nx - 1 + ox, oy : ny - 1 + oy, oz : nz - 1 + oz] for ox, oy, oz in _CORNERS
    ]
    mismatch = np.zeros((nx - 1, ny - 1, nz - 1), dtype=np.float32)
    for i in range(8):
        for j in range(8):
            if i == j:
                continue
            step = (_CORNERS[j] - _CORNERS[i]) * spacing
            predicted = corner[i][..., 0] + corner[i][..., 1:] @ step.astype(np.float32)
            np.maximum(mismatch, np.abs(predicted - corner[j][..., 0]), out=mismatch)
    return mismatch


def build_sdf_grid(mesh: trimesh.Trimesh, config: SDFGridConfig) -> SDFGrid:
    """Build the two-level grid of `mesh` (watertight, metres) with Warp's exact queries.

    Returns:
        The grid; its size is reported by `SDFGrid.nbytes`.
    """
    if config.padding < config.accuracy_band:
        raise ValueError("SDFGridConfig.padding must be at least accuracy_band")
    exact = ExactMeshDistance(mesh)
    low = mesh.bounds[0] - config.padding
    size = mesh.bounds[1] + config.padding - low
    spacing = config.coarse_spacing
    while np.prod(np.ceil(size / spacing) + 1) > config.max_coarse_nodes:
        spacing *= 1.25
    cells = np.ceil(size / spacing).astype(np.int64) + 1
    # Centre the grid on the object, then shift it by an odd fraction of a cell so that the
    # faces of generated (axis-aligned, round-sized) objects do not fall on grid nodes, where
    # the distance has no gradient and a node's first-order model is poor.
    origin = low - (cells * spacing - size) / 2 - spacing * _NODE_SHIFT
    shape = tuple(int(n) + 1 for n in cells)
    axes = [origin[k] + spacing * np.arange(shape[k]) for k in range(3)]
    coarse_points = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)
    coarse_nodes = _node_values(exact, coarse_points).reshape(*shape, 4)

    # Cells that may hold a point within the accuracy band, and whose corner models disagree.
    distance = np.abs(coarse_nodes[..., 0])
    nearest_corner = np.min(
        [
            distance[ox : shape[0] - 1 + ox, oy : shape[1] - 1 + oy, oz : shape[2] - 1 + oz]
            for ox, oy, oz in _CORNERS
        ],
        axis=0,
    )
    in_band = nearest_corner <= config.accuracy_band + spacing * math.sqrt(3)
    refine = in_band & (_corner_model_mismatch(coarse_nodes, spacing) > config.refine_tolerance)
    refined_cells = np.argwhere(refine)
    r = config.refine_factor
    brick_of_cell = np.full(tuple(n - 1 for n in shape), -1, dtype=np.int32)
    brick_of_cell[tuple(refined_cells.T)] = np.arange(len(refined_cells), dtype=np.int32)

    # Fine nodes on shared brick faces are queried once: number them on the global fine lattice.
    local = np.stack(np.meshgrid(*[np.arange(r + 1)] * 3, indexing="ij"), axis=-1).reshape(-1, 3)
    fine_index = refined_cells[:, None, :] * r + local[None, :, :]  # (n_bricks, (r+1)^3, 3)
    fine_shape = np.array(shape) * r
    linear = np.ravel_multi_index(fine_index.reshape(-1, 3).T, tuple(fine_shape))
    unique, inverse = np.unique(linear, return_inverse=True)
    unique_index = np.stack(np.unravel_index(unique, tuple(fine_shape)), axis=-1)
    fine_values = _node_values(exact, origin + unique_index * (spacing / r))
    brick_nodes = fine_values[inverse].reshape(len(refined_cells), r + 1, r + 1, r + 1, 4)
    return SDFGrid(
        origin=origin,
        coarse_spacing=float(spacing),
        refine_factor=r,
        coarse_nodes=coarse_nodes,
        brick_of_cell=brick_of_cell,
        brick_nodes=brick_nodes,
    )


def _node_positions(grid: SDFGrid) -> tuple[np.ndarray, np.ndarray]:
    """Positions (m, relative to the grid origin) of coarse nodes (nx*ny*nz, 3) and brick
    nodes (n_bricks*(r+1)^3, 3), in the order of the stored arrays."""
    shape = grid.coarse_nodes.shape[:3]
    h = grid.coarse_spacing
    r = grid.refine_factor
    coarse = np.stack(np.meshgrid(*[np.arange(n) for n in shape], indexing="ij"), -1)
    coarse = coarse.reshape(-1, 3) * h
    cells = np.argwhere(grid.brick_of_cell >= 0)
    order = grid.brick_of_cell[tuple(cells.T)]
    cells = cells[np.argsort(order)]
    local = np.stack(np.meshgrid(*[np.arange(r + 1)] * 3, indexing="ij"), -1).reshape(-1, 3)
    fine = (cells[:, None, :] * r + local[None]).reshape(-1, 3) * (h / r)
    return coarse, fine


class _GridTensors:
    """The grid's arrays as torch tensors on one device and dtype, laid out for gathering.

    Each node stores its first-order model d_i + g_i.(x - x_i) as the plane c_i + g_i.(x - o),
    o the grid origin, so that blending the corner models is a trilinear interpolation of the
    four channels (c, g) followed by one dot product with the query point.
    """

    def __init__(self, grid: SDFGrid, device: torch.device, dtype: torch.dtype):
        shape = grid.coarse_nodes.shape[:3]
        r = grid.refine_factor
        nodes = np.concatenate(
            [grid.coarse_nodes.reshape(-1, 4), grid.brick_nodes.reshape(-1, 4)], axis=0
        ).astype(np.float64)
        positions = np.concatenate(_node_positions(grid), axis=0)
        planes = nodes.copy()
        planes[:, 0] = nodes[:, 0] - (nodes[:, 1:] * positions).sum(-1)
        self.planes = torch.as_tensor(planes, device=device, dtype=dtype)  # (M, 4)
        self.brick_of_cell = torch.as_tensor(
            grid.brick_of_cell.reshape(-1), device=device, dtype=torch.int64
        )
        self.origin = torch.as_tensor(grid.origin, device=device, dtype=dtype)
        self.spacing = grid.coarse_spacing
        self.refine_factor = r
        self.upper = torch.tensor([n - 1 - 1e-4 for n in shape], device=device, dtype=dtype)
        self.cell_strides = [(shape[1] - 1) * (shape[2] - 1), shape[2] - 1, 1]
        self.coarse_strides = [shape[1] * shape[2], shape[2], 1]
        self.brick_strides = [(r + 1) ** 2, r + 1, 1]
        self.coarse_count = int(np.prod(shape))
        self.brick_size = (r + 1) ** 3


def _evaluate(tensors: _GridTensors, points: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    """Distance (P,) and its gradient (P, 3) at points (P, 3); no autograd graph is built.

    Works on (3, P) and (channels, corners, P) tensors with the point index innermost and
    contiguous: small trailing dimensions are slow in torch on a CPU.
    """
    h = tensors.spacing
    r = tensors.refine_factor
    local = (points - tensors.origin).T.contiguous()  # (3, P) metres from the grid origin
    scaled = local / h
    clamped = torch.minimum(torch.clamp(scaled, min=0.0), tensors.upper[:, None])
    cell_float = clamped.floor()
    frac = clamped - cell_float
    cell = cell_float.long()
    cs = tensors.cell_strides
    brick = tensors.brick_of_cell[cell[0] * cs[0] + cell[1] * cs[1] + cell[2]]
    refined = brick >= 0

    fine = frac * r
    fine_cell_float = fine.floor().clamp(max=r - 1)
    fine_frac = fine - fine_cell_float
    fine_cell = fine_cell_float.long()
    bs, ks = tensors.brick_strides, tensors.coarse_strides
    brick_base = (
        tensors.coarse_count
        + brick.clamp(min=0) * tensors.brick_size
        + fine_cell[0] * bs[0]
        + fine_cell[1] * bs[1]
        + fine_cell[2]
    )
    coarse_base = cell[0] * ks[0] + cell[1] * ks[1] + cell[2]
    base = torch.where(refined, brick_base, coarse_base)
    stride_x = torch.where(refined, bs[0], ks[0])
    stride_y = torch.where(refined, bs[1], ks[1])
    t = torch.where(refined, fine_frac, frac)  # (3, P) position inside the cell, in [0, 1]
    inverse_size = torch.where(refined, r / h, 1.0 / h).to(points.dtype)  # (P,) 1 / cell size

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

    # distance = c + g . x, with c and g blended; its gradient adds the blend's own slope.
    blended_gradient = value[1:]  # (3, P)
    distance = value[0] + (blended_gradient * local).sum(0)
    gradient = torch.stack(
        [
            blended_gradient[k] + (d[0] + (d[1:] * local).sum(0)) * inverse_size
            for k, d in enumerate((slope_x, d_ty, d_tz))
        ]
    )  # (3, P)

    # Outside the grid: distance to the grid plus the field at the nearest grid point.
    outside_axis = clamped != scaled
    outside = outside_axis.any(0)
    if bool(outside.any()):
        gap = (scaled - clamped) * h  # (3, P)
        gap_length = gap.norm(dim=0)
        along_gap = gap / gap_length.clamp(min=1e-12)
        gradient = torch.where(outside_axis, 0.0, gradient) + along_gap
        distance = distance + gap_length
    return distance, gradient.T


class _GridSDFFunction(torch.autograd.Function):
    """distance(points) with the analytic gradient as its backward; the gradient output is constant."""

    @staticmethod
    def forward(ctx, points: torch.Tensor, tensors: _GridTensors):  # type: ignore[override]
        distance, gradient = _evaluate(tensors, points)
        ctx.save_for_backward(gradient)
        ctx.mark_non_differentiable(gradient)
        return distance, gradient

    @staticmethod
    def backward(ctx, grad_distance: torch.Tensor, grad_gradient: torch.Tensor):  # type: ignore[override]
        (gradient,) = ctx.saved_tensors
        return grad_distance[:, None] * gradient, None


class GridSDF:
    """Callable signed distance of one object: `field(points) -> (distance, gradient)`.

    Differentiable w.r.t. points through torch autograd (the backward uses the analytic
    gradient); the returned gradient itself carries no graph.
    """

    def __init__(self, grid: SDFGrid):
        self.grid = grid
        self._tensors: dict[tuple[torch.device, torch.dtype], _GridTensors] = {}

    def _tensors_for(self, device: torch.device, dtype: torch.dtype) -> _GridTensors:
        key = (device, dtype)
        if key not in self._tensors:
            self._tensors[key] = _GridTensors(self.grid, device, dtype)
        return self._tensors[key]

    def __call__(self, points: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """Signed distance and its gradient.

        Args:
            points: (..., 3) metres in the object frame; float32 or float64, any device.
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
        if flat.requires_grad and torch.is_grad_enabled():
            distance, gradient = _GridSDFFunction.apply(flat, tensors)
        else:
            with torch.no_grad():
                distance, gradient = _evaluate(tensors, flat)
        return distance.reshape(batch_shape), gradient.reshape(*batch_shape, 3)
