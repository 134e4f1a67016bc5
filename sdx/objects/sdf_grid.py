"""Building and storing the adaptive SDF grid of one object (numpy; `sdx.objects.sdf` queries it).

Why a grid: exact mesh queries (Warp, `sdx.objects.exact`) answer about 0.3-0.6 M points/s on
one CPU thread; grasp optimization needs several million per second. The grid answers with one
gather and a blend per point, in torch, on any device.

Design (numbers measured by `benchmarks/sdf.py`, written down in docs/objects.md):

- A dense coarse grid (spacing `coarse_spacing`, 4 mm by default) covers the object's bounding
  box plus `padding`. Each node stores the exact signed distance d and its gradient g (the unit
  vector from the closest surface point, signed), from Warp.
- A coarse cell within the accuracy band whose corner models disagree (the first-order
  extrapolation d_i + g_i.(x_j - x_i) from corner i misses corner j's distance by more than
  `refine_tolerance`) becomes a brick of 2^3 finer cells; a brick whose finer cells still
  disagree is refined again, to 4^3 cells (1 mm). Flat faces stay coarse; edges, thin walls,
  the medial surfaces of thin parts and scan noise get bricks.
- Inside a cell the distance is the trilinear blend of the corners' first-order models,
  f(x) = sum_i w_i(x) (d_i + g_i.(x - x_i)). Unlike the trilinear blend of values, this is exact
  for planes and cuts the error at a medial kink (the inside of a thin wall) from h/2 to h/8.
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
import trimesh

from sdx.objects.exact import ExactMeshDistance


@dataclass(frozen=True)
class SDFGridConfig:
    """How the grid SDF is built. Changing any field changes the cache key."""

    coarse_spacing: float = 0.004
    """Coarse node spacing (m)."""
    refine_factors: tuple[int, ...] = (2, 4)
    """Successive brick resolutions, in cells per coarse cell edge; each divides the next."""
    accuracy_band: float = 0.02
    """Distance from the surface (m) within which cells are refined to meet the tolerance."""
    refine_tolerance: float = 0.0008
    """Largest disagreement between corner models (m) a cell may keep without refining."""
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
    coarse_nodes: np.ndarray
    """(nx, ny, nz, 4) float32: distance (m) and gradient (3,) at every coarse node."""
    brick_of_cell: np.ndarray
    """(nx-1, ny-1, nz-1) int32: brick of each coarse cell (numbered across the pools in
    order), -1 where the cell is not refined."""
    refine_factors: tuple[int, ...]
    """Cells per coarse cell edge in the bricks of each pool."""
    brick_pools: tuple[np.ndarray, ...]
    """Per pool, (n_bricks, r+1, r+1, r+1, 4) float32: distance and gradient at fine nodes."""

    @property
    def nbytes(self) -> int:
        """Memory the field's arrays take (bytes)."""
        return int(
            self.coarse_nodes.nbytes
            + self.brick_of_cell.nbytes
            + sum(pool.nbytes for pool in self.brick_pools)
        )

    @property
    def brick_counts(self) -> tuple[int, ...]:
        """Bricks in each pool."""
        return tuple(len(pool) for pool in self.brick_pools)

    def pool_cells(self) -> list[np.ndarray]:
        """Per pool, the (n_bricks, 3) coarse cells of its bricks, in brick order."""
        cells = np.argwhere(self.brick_of_cell >= 0)
        cells = cells[np.argsort(self.brick_of_cell[tuple(cells.T)])]
        bounds = np.cumsum((0,) + self.brick_counts)
        return [cells[bounds[k] : bounds[k + 1]] for k in range(len(self.brick_pools))]

    def to_arrays(self) -> dict[str, np.ndarray]:
        """Compact arrays for storage (see `from_arrays`).

        Fine nodes shared by bricks are stored once and gradients as float16 (a unit vector to
        1e-3; `build_sdf_grid` rounds them the same way, so storing loses nothing).
        """
        pool_cells = self.pool_cells()
        _, _, first = _fine_lattice(pool_cells, self.refine_factors, self.coarse_nodes.shape[:3])
        stacked = np.concatenate(
            [pool.reshape(-1, 4) for pool in self.brick_pools] or [np.zeros((0, 4), np.float32)]
        )
        fine = stacked[first]
        arrays = {
            "sdf_origin": self.origin,
            "sdf_coarse_spacing": np.array(self.coarse_spacing),
            "sdf_refine_factors": np.array(self.refine_factors, dtype=np.int64),
            "sdf_coarse_nodes": self.coarse_nodes,
            "sdf_fine_distance": fine[:, 0].astype(np.float32),
            "sdf_fine_gradient": fine[:, 1:].astype(np.float16),
        }
        for k, cells in enumerate(pool_cells):
            arrays[f"sdf_pool{k}_cells"] = cells.astype(np.int32)
        return arrays

    @classmethod
    def from_arrays(cls, arrays: dict[str, np.ndarray]) -> SDFGrid:
        """Rebuild from `to_arrays` output; raises KeyError or ValueError if parts are missing."""
        coarse_nodes = np.asarray(arrays["sdf_coarse_nodes"], dtype=np.float32)
        factors = tuple(int(r) for r in np.asarray(arrays["sdf_refine_factors"]).reshape(-1))
        shape = coarse_nodes.shape
        if len(shape) != 4 or shape[3] != 4 or any(r < 1 for r in factors):
            raise ValueError("stored SDF coarse grid has the wrong shape")
        pool_cells = [
            np.asarray(arrays[f"sdf_pool{k}_cells"], dtype=np.int64).reshape(-1, 3)
            for k in range(len(factors))
        ]
        for cells in pool_cells:
            if len(cells) and (cells.min() < 0 or (cells >= np.array(shape[:3]) - 1).any()):
                raise ValueError("stored SDF bricks lie outside the grid")
        _, inverse, first = _fine_lattice(pool_cells, factors, shape[:3])
        fine_distance = np.asarray(arrays["sdf_fine_distance"], dtype=np.float32)
        fine_gradient = np.asarray(arrays["sdf_fine_gradient"], dtype=np.float32)
        if fine_distance.shape != (len(first),) or fine_gradient.shape != (len(first), 3):
            raise ValueError("stored SDF fine nodes do not match the bricks")
        fine = np.concatenate([fine_distance[:, None], fine_gradient], axis=1)
        all_cells = np.concatenate(pool_cells) if pool_cells else np.zeros((0, 3), np.int64)
        brick_of_cell = np.full(tuple(n - 1 for n in shape[:3]), -1, dtype=np.int32)
        brick_of_cell[tuple(all_cells.T)] = np.arange(len(all_cells), dtype=np.int32)
        if (brick_of_cell >= 0).sum() != len(all_cells):
            raise ValueError("stored SDF bricks overlap")
        pools, start = [], 0
        for cells, r in zip(pool_cells, factors, strict=True):
            size = len(cells) * (r + 1) ** 3
            pools.append(
                fine[inverse[start : start + size]].reshape(len(cells), r + 1, r + 1, r + 1, 4)
            )
            start += size
        origin = np.asarray(arrays["sdf_origin"], dtype=np.float64)
        if origin.shape != (3,):
            raise ValueError("stored SDF origin has the wrong shape")
        return cls(
            origin=origin,
            coarse_spacing=float(arrays["sdf_coarse_spacing"]),
            coarse_nodes=coarse_nodes,
            brick_of_cell=brick_of_cell,
            refine_factors=factors,
            brick_pools=tuple(pools),
        )


# Fraction of a coarse cell by which the grid is shifted off the object's round coordinates.
_NODE_SHIFT = 0.3183

# The 8 corners of a cell as (x, y, z) offsets in {0, 1}, index = 4 x + 2 y + z.
_CORNERS = np.array([[i >> 2 & 1, i >> 1 & 1, i & 1] for i in range(8)], dtype=np.int64)


def _brick_local(r: int, lattice: int) -> np.ndarray:
    """((r+1)^3, 3) node offsets of a brick of r cells per edge, on a lattice of `lattice`
    steps per coarse cell, in the order of the brick arrays."""
    local = np.stack(np.meshgrid(*[np.arange(r + 1)] * 3, indexing="ij"), -1).reshape(-1, 3)
    return local * (lattice // r)


def _fine_lattice(
    pool_cells: list[np.ndarray], factors: tuple[int, ...], coarse_shape: tuple[int, ...]
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Number the fine nodes of all bricks once each, on the finest lattice.

    Args:
        pool_cells: per pool, (n_bricks, 3) coarse cells in brick order.
    Returns:
        unique (U, 3) coordinates on the lattice of `factors[-1]` steps per coarse cell;
        inverse (sum of n_bricks (r+1)^3,) the unique node of each brick node, pools in order;
        first (U,) one brick node of each unique node.
    """
    lattice = max(factors) if factors else 1
    indices = [
        (cells[:, None, :] * lattice + _brick_local(r, lattice)[None]).reshape(-1, 3)
        for cells, r in zip(pool_cells, factors, strict=True)
    ]
    fine_index = np.concatenate(indices) if indices else np.zeros((0, 3), np.int64)
    fine_shape = tuple(int(n) * lattice + 1 for n in coarse_shape)
    if len(fine_index) == 0:
        return np.zeros((0, 3), np.int64), np.zeros(0, np.int64), np.zeros(0, np.int64)
    linear = np.ravel_multi_index(fine_index.T, fine_shape)
    unique, first, inverse = np.unique(linear, return_index=True, return_inverse=True)
    unique_index = np.stack(np.unravel_index(unique, fine_shape), axis=-1).reshape(-1, 3)
    return unique_index, inverse.reshape(-1), first


def _node_values(exact: ExactMeshDistance, points: np.ndarray) -> np.ndarray:
    """(N, 3) points -> (N, 4) float32 [signed distance, unit gradient] (fast pseudo-normal sign)."""
    distance, gradient, _ = exact.query(points)
    return np.concatenate([distance[:, None], gradient], axis=1).astype(np.float32)


_AXIS_STEPS = np.array(
    [[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]], dtype=np.int64
)


def _check_signs(
    exact: ExactMeshDistance,
    lattice: np.ndarray,
    nodes: np.ndarray,
    points: np.ndarray,
    step: float,
) -> int:
    """Make the signs of lattice nodes agree with the winding number, querying it only where needed.

    A neighbour at distance `step` whose |d| exceeds `step` sees no surface between the two
    nodes, so it vouches for this node's sign. Nodes that a neighbour contradicts (and that
    neighbour), and nodes no neighbour vouches for (thin walls), get the winding-number sign.

    Args:
        lattice: (N, 3) int64 unique integer coordinates of the nodes.
        nodes: (N, 4) float32 [d, g], fixed in place.
        points: (N, 3) node positions (m).
        step: lattice spacing (m).
    Returns:
        How many nodes were checked with the winding number.
    """
    count = len(lattice)
    if count == 0:
        return 0
    shifted = lattice - lattice.min(0) + 1
    dims = tuple(int(n) for n in shifted.max(0) + 2)
    keys = np.ravel_multi_index(shifted.T, dims)
    order = np.argsort(keys)
    sorted_keys = keys[order]
    distance = nodes[:, 0]
    sign = np.sign(distance)
    vouched = np.zeros(count, dtype=bool)
    doubtful = np.zeros(count, dtype=bool)
    for axis_step in _AXIS_STEPS:
        neighbour_keys = np.ravel_multi_index((shifted + axis_step).T, dims)
        position = np.clip(np.searchsorted(sorted_keys, neighbour_keys), 0, count - 1)
        found = sorted_keys[position] == neighbour_keys
        neighbour = order[position]
        vouches = found & (np.abs(distance[neighbour]) > step)
        vouched |= vouches
        contradicts = vouches & (sign[neighbour] != sign)
        doubtful |= contradicts
        doubtful[neighbour[contradicts]] = True
    doubtful |= ~vouched
    check = np.flatnonzero(doubtful)
    robust = exact.winding_sign(points[check])
    flip = check[sign[check] * robust < 0]
    nodes[flip, 0] *= -1.0
    # Within a micrometre the gradient is the face normal, which does not depend on the sign.
    flip = flip[np.abs(nodes[flip, 0]) > 1e-6]
    nodes[flip, 1:] *= -1.0
    return len(check)


def _corner_model_mismatch(nodes: np.ndarray, spacing: float) -> np.ndarray:
    """Per cell, the largest |d_i + g_i.(x_j - x_i) - d_j| over corner pairs (m).

    Args:
        nodes: (..., nx, ny, nz, 4) distance and gradient at the nodes of one or more grids.
    Returns:
        (..., nx-1, ny-1, nz-1) float32.
    """
    nx, ny, nz = nodes.shape[-4:-1]
    corner = [
        nodes[..., ox : nx - 1 + ox, oy : ny - 1 + oy, oz : nz - 1 + oz, :]
        for ox, oy, oz in _CORNERS
    ]
    mismatch = np.zeros(corner[0].shape[:-1], dtype=np.float32)
    for i in range(8):
        for j in range(8):
            if i != j:
                step = ((_CORNERS[j] - _CORNERS[i]) * spacing).astype(np.float32)
                predicted = corner[i][..., 0] + corner[i][..., 1:] @ step
                np.maximum(mismatch, np.abs(predicted - corner[j][..., 0]), out=mismatch)
    return mismatch


def build_sdf_grid(mesh: trimesh.Trimesh, config: SDFGridConfig) -> SDFGrid:
    """Build the adaptive grid of `mesh` (watertight, metres) with Warp's exact queries."""
    if config.padding < config.accuracy_band:
        raise ValueError("SDFGridConfig.padding must be at least accuracy_band")
    factors = tuple(config.refine_factors)
    if any(b % a for a, b in zip(factors, factors[1:], strict=False)):
        raise ValueError("each of SDFGridConfig.refine_factors must divide the next")
    exact = ExactMeshDistance(mesh)
    low = mesh.bounds[0] - config.padding
    size = mesh.bounds[1] + config.padding - low
    spacing = config.coarse_spacing
    while np.prod(np.ceil(size / spacing) + 2) > config.max_coarse_nodes:
        spacing *= 1.25
    cells = np.ceil(size / spacing).astype(np.int64) + 1
    # Centre the grid on the object, then shift it by an odd fraction of a cell so that the
    # faces of generated (axis-aligned, round-sized) objects do not fall on grid nodes, where
    # the distance has no gradient and a node's first-order model is poor.
    origin = low - (cells * spacing - size) / 2 - spacing * _NODE_SHIFT
    shape = tuple(int(n) + 1 for n in cells)
    coarse_lattice = np.stack(
        np.meshgrid(*[np.arange(n) for n in shape], indexing="ij"), axis=-1
    ).reshape(-1, 3)
    coarse_points = origin + coarse_lattice * spacing
    coarse_nodes = _node_values(exact, coarse_points)
    _check_signs(exact, coarse_lattice, coarse_nodes, coarse_points, spacing)
    coarse_nodes = coarse_nodes.reshape(*shape, 4)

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
    mismatch = _corner_model_mismatch(coarse_nodes, spacing)
    candidates = np.argwhere(in_band & (mismatch > config.refine_tolerance))

    # Refine level by level; node values live on the finest lattice, computed once each.
    lattice = factors[-1] if factors else 1
    fine_shape = tuple(n * lattice + 1 for n in shape)
    known_keys = np.zeros(0, dtype=np.int64)
    known_values = np.zeros((0, 4), dtype=np.float32)
    pool_cells: list[np.ndarray] = []
    for level, r in enumerate(factors):
        local = _brick_local(r, lattice)
        index = (candidates[:, None, :] * lattice + local[None]).reshape(-1, 3)
        keys = (
            np.unique(np.ravel_multi_index(index.T, fine_shape)) if len(index) else known_keys[:0]
        )
        new_keys = np.setdiff1d(keys, known_keys, assume_unique=True)
        new_index = np.stack(np.unravel_index(new_keys, fine_shape), axis=-1).reshape(-1, 3)
        new_values = _node_values(exact, origin + new_index * (spacing / lattice))
        known_keys = np.concatenate([known_keys, new_keys])
        known_values = np.concatenate([known_values, new_values])
        order = np.argsort(known_keys)
        known_keys, known_values = known_keys[order], known_values[order]
        # Signs are checked on this level's own lattice, where neighbours are h / r apart.
        level_rows = np.searchsorted(known_keys, keys)
        level_index = np.stack(np.unravel_index(keys, fine_shape), axis=-1).reshape(-1, 3)
        level_values = known_values[level_rows]
        _check_signs(
            exact,
            level_index // (lattice // r),
            level_values,
            origin + level_index * (spacing / lattice),
            spacing / r,
        )
        known_values[level_rows] = level_values
        if level == len(factors) - 1:
            pool_cells.append(candidates)
            break
        rows = np.searchsorted(known_keys, np.ravel_multi_index(index.T, fine_shape))
        bricks = known_values[rows].reshape(len(candidates), r + 1, r + 1, r + 1, 4)
        worst = _corner_model_mismatch(bricks, spacing / r).reshape(len(candidates), -1).max(1)
        finer = worst > config.refine_tolerance
        pool_cells.append(candidates[~finer])
        candidates = candidates[finer]

    # Round gradients as storage does (float16), so a fresh grid equals one read back.
    known_values[:, 1:] = known_values[:, 1:].astype(np.float16).astype(np.float32)
    pools = []
    for cells_k, r in zip(pool_cells, factors, strict=True):
        index = (cells_k[:, None, :] * lattice + _brick_local(r, lattice)[None]).reshape(-1, 3)
        rows = (
            np.searchsorted(known_keys, np.ravel_multi_index(index.T, fine_shape))
            if len(index)
            else np.zeros(0, np.int64)
        )
        pools.append(known_values[rows].reshape(len(cells_k), r + 1, r + 1, r + 1, 4))
    all_cells = np.concatenate(pool_cells) if pool_cells else np.zeros((0, 3), np.int64)
    brick_of_cell = np.full(tuple(n - 1 for n in shape), -1, dtype=np.int32)
    brick_of_cell[tuple(all_cells.T)] = np.arange(len(all_cells), dtype=np.int32)
    return SDFGrid(
        origin=origin,
        coarse_spacing=float(spacing),
        coarse_nodes=coarse_nodes,
        brick_of_cell=brick_of_cell,
        refine_factors=factors,
        brick_pools=tuple(pools),
    )
