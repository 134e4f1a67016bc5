"""Exact force-closure quality Q_FC (the Ferrari–Canny Q1), batched.

Definition (docs/design.md §4). With W the primitive wrenches of a grasp (`sdx.metrics.wrenches`),

    Q_FC = min_{||w|| = 1}  max_{f in cone, ||f||_1 <= 1}  w^T G f  =  min_{||w|| = 1} max(0, max_k w^T g_k),

the distance from the origin to the boundary of conv(W), and 0 when the origin is not strictly
inside. It is dimensionless (forces per unit normal force, torques per characteristic length).

Algorithm: an expanding-polytope search (EPA, as in GJK/EPA collision codes) run on every grasp
of the batch at once with numpy. It keeps a simplicial polytope Q = conv(S), S a subset of W,
starts from a 6-simplex of well spread wrenches, and repeats: take the facet of Q nearest to the
origin (normal w, offset b), query the support h(w) = max_k w^T g_k; if h(w) - b <= tol stop,
else add the support point (beneath–beyond: drop the facets it sees, cone the horizon to it).
Because Q is inside conv(W), b is a lower bound of Q1 and h(w) an upper bound, so the returned
value is certified: Q1 in [q1, q1 + gap] with gap <= tol (`ForceClosureResult.gap`), tol =
GAP_TOLERANCE times the largest wrench norm. At most
|W| - 7 points are ever added; only the part of the hull near its nearest facet is built, which
is what makes it fast compared with a full hull. A grasp whose horizon bookkeeping fails the
consistency check (a numerically near-degenerate hull) is recomputed with scipy's Qhull.

Degenerate grasps return 0 with a reason, never an exception: fewer than 3 contacts (two point
contacts cannot resist torque about the line through them), wrenches that do not span 6-D
(coplanar, for example with mu = 0), the origin outside the hull (no force closure), a hull
that Qhull rejects, or non-finite input (a NaN normal).

    >>> result = force_closure_q1(points, normals, mask, friction=0.5)
    >>> result.q1            # (B,) float64, 0 where there is no force closure
    >>> result.reason        # (B,) str: "closure", "no_closure", "too_few_contacts", ...
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sdx.metrics.wrenches import DEFAULT_FRICTION, DEFAULT_NUM_EDGES, _as_numpy, primitive_wrenches

GAP_TOLERANCE = 1e-9
"""Stop when the support in the nearest facet's normal exceeds its offset by at most this, times
the grasp's largest wrench norm (about 1.1 for mu = 0.5): the certified error of Q1."""
VISIBILITY_TOLERANCE = 1e-11
"""A point sees a facet when it lies more than this (times the largest wrench norm) beyond it."""
RANK_TOLERANCE = 1e-9
"""Relative spread below which the wrenches are taken not to span 6-D."""
MIN_CONTACTS = 3
"""Fewest point contacts with friction that can be in force closure."""

REASONS = (
    "closure",
    "no_closure",
    "too_few_contacts",
    "degenerate_wrenches",
    "qhull_rejected",
    "non_finite",
)
"""Values of `ForceClosureResult.reason`."""

# For a 6-vertex facet row, the positions that remain when position q is dropped; its first
# five rows, first four columns, do the same for a 5-vertex ridge.
_OTHER_POSITIONS = np.array([[j for j in range(6) if j != q] for q in range(6)])
# A new facet built on the ridge opposite old slot q keeps old slots _OTHER_POSITIONS[q]; across
# its slot j lies the new facet of old ridge o = _OTHER_POSITIONS[q][j] (when that is a horizon
# ridge too), in which the shared ridge is opposite old slot q, renumbered without o.
_NEAR_BACK = np.array([[q - (q > o) for o in _OTHER_POSITIONS[q]] for q in range(6)])


@dataclass(frozen=True)
class ForceClosureResult:
    """Per-grasp Q1 with its certificate and the reason for a zero."""

    q1: np.ndarray
    """(B,) float64 Ferrari–Canny Q1 (dimensionless); 0 without force closure."""
    gap: np.ndarray
    """(B,) float64 certified bound: the exact Q1 lies in [q1, q1 + gap]."""
    reason: np.ndarray
    """(B,) str, one of REASONS."""
    iterations: np.ndarray
    """(B,) int, points the expanding-polytope search added (-1 where it did not run)."""
    direction: np.ndarray
    """(B, 6) unit wrench direction w attaining the minimum (the nearest hull facet's normal)
    where there is closure; for "no_closure" a direction with max_k w.g_k <= 0; else 0."""

    @property
    def closure(self) -> np.ndarray:
        """(B,) bool, force closure: Q1 > 0."""
        return self.q1 > 0


def force_closure_q1(
    points,
    normals,
    mask=None,
    friction: float = DEFAULT_FRICTION,
    num_edges: int = DEFAULT_NUM_EDGES,
    torque_origin=None,
) -> ForceClosureResult:
    """Ferrari–Canny Q1 of a batch of grasps given by their contacts.

    Args:
        points: (B, C, 3) contact points (m).
        normals: (B, C, 3) outward object normals at the contacts (forces push along -n).
        mask: (B, C) bool, True for real contacts; None = all real.
        friction: friction coefficient mu; docs/design.md default 0.5.
        num_edges: friction-cone edges; docs/design.md: 8.
        torque_origin: (B, 3) torque reference (m); None = contact centroid.

    Returns:
        ForceClosureResult with q1 (B,), its certified gap, the reason and the iteration count.
    """
    points = _as_numpy(points)
    batch, count = points.shape[:2]
    mask = np.ones((batch, count), dtype=bool) if mask is None else _as_numpy(mask).astype(bool)
    wrenches, valid = primitive_wrenches(points, normals, mask, friction, num_edges, torque_origin)
    result = q1_from_wrenches(wrenches, valid)
    few = mask.sum(1) < MIN_CONTACTS
    if few.any():
        reason = result.reason.copy()
        reason[few] = "too_few_contacts"
        q1 = np.where(few, 0.0, result.q1)
        gap = np.where(few, 0.0, result.gap)
        direction = np.where(few[:, None], 0.0, result.direction)
        result = ForceClosureResult(
            q1=q1, gap=gap, reason=reason, iterations=result.iterations, direction=direction
        )
    return result


def q1_from_wrenches(wrenches, valid=None, tolerance: float = GAP_TOLERANCE) -> ForceClosureResult:
    """Q1 = distance from the origin to the boundary of conv(wrenches), 0 if it is not inside.

    Args:
        wrenches: (B, K, 6) primitive wrenches.
        valid: (B, K) bool, which rows are real; None = all.
        tolerance: certified gap at which the search stops (units of the wrenches).

    Returns:
        ForceClosureResult; `reason` is "too_few_contacts" only when no row is valid.
    """
    wrenches = _as_numpy(wrenches)
    batch, count, dim = wrenches.shape
    if dim != 6:
        raise ValueError(f"wrenches must be (B, K, 6), got {wrenches.shape}")
    valid = np.ones((batch, count), dtype=bool) if valid is None else np.asarray(valid, dtype=bool)
    q1 = np.zeros(batch)
    gap = np.zeros(batch)
    reason = np.full(batch, "no_closure", dtype="<U20")
    iterations = np.full(batch, -1, dtype=np.int64)
    direction = np.zeros((batch, 6))

    empty = ~valid.any(1)
    reason[empty] = "too_few_contacts"
    # A NaN or infinite wrench (say, from a zero normal) makes the grasp unmeasurable.
    broken = (valid & ~np.isfinite(wrenches).all(-1)).any(1)
    reason[broken] = "non_finite"
    empty |= broken
    # Padding rows become copies of a real wrench: a duplicate never changes the hull.
    first_valid = np.argmax(valid, axis=1)
    filled = np.where(valid[..., None], wrenches, wrenches[np.arange(batch), first_valid][:, None])

    todo = np.nonzero(~empty)[0]
    if len(todo):
        simplex, spans = _initial_simplex(filled[todo])
        reason[todo[~spans]] = "degenerate_wrenches"
        run = todo[spans]
        if len(run):
            found = _expanding_polytope(filled[run], simplex[spans], tolerance)
            q1[run], gap[run], reason[run], iterations[run], direction[run] = found
    return ForceClosureResult(
        q1=q1, gap=gap, reason=reason, iterations=iterations, direction=direction
    )


def _initial_simplex(points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Seven well spread wrenches per grasp (greedy farthest from the affine hull so far).

    points (B, K, 6) -> vertex ids (B, 7) and spans (B,) bool: False where the wrenches lie in
    a lower-dimensional flat (then the hull has no interior and Q1 = 0).
    """
    batch = points.shape[0]
    rows = np.arange(batch)
    scale = np.maximum(np.abs(points).max(axis=(1, 2)), 1e-300)
    centre = points.mean(1, keepdims=True)
    first = np.argmax(((points - centre) ** 2).sum(-1), axis=1)
    ids = [first]
    residual = points - points[rows, first][:, None]
    squared = np.einsum("bkd,bkd->bk", residual, residual)  # (B, K) to the affine hull so far
    spans = np.ones(batch, dtype=bool)
    for _ in range(6):
        nxt = np.argmax(squared, axis=1)
        best = np.sqrt(np.maximum(squared[rows, nxt], 0.0))
        spans &= best > RANK_TOLERANCE * scale
        direction = residual[rows, nxt] / np.maximum(best, 1e-300)[:, None]
        along = np.einsum("bkd,bd->bk", residual, direction)
        residual -= along[..., None] * direction[:, None]
        # Recomputed rather than downdated: the downdate cancels badly for duplicate points.
        squared = np.einsum("bkd,bkd->bk", residual, residual)
        ids.append(nxt)
    return np.stack(ids, axis=1), spans


def _simplex_facets(points: np.ndarray, simplex: np.ndarray) -> tuple[dict, np.ndarray]:
    """The 7 facets of each grasp's initial simplex as facet-table columns, and `labelled`.

    Facet rows hold vertex *labels* (0-6 for the simplex, then one per added point in order),
    so a row is always sorted; `labelled` (B, K, 6) maps labels back to coordinates.
    """
    batch, count, _ = points.shape
    rows = np.arange(batch)
    vertices = points[rows[:, None], simplex]  # (B, 7, 6)
    edges = vertices[:, 1:] - vertices[:, :1]  # rows e_k = v_k - v_0
    dual = np.linalg.inv(edges)  # column k is orthogonal to every e_i, i != k
    normals = np.empty((batch, 7, 6))
    normals[:, 0] = dual.sum(axis=2)  # facet without v_0
    normals[:, 1:] = -np.swapaxes(dual, 1, 2)  # facet without v_k, pointing away from v_k
    normals /= np.linalg.norm(normals, axis=-1, keepdims=True)
    # Facet j omits label j; it contains label (j + 1) % 7.
    offsets = np.einsum("bfd,bfd->bf", normals, vertices[:, (np.arange(7) + 1) % 7])
    others = np.array([[i for i in range(7) if i != j] for j in range(7)])  # (7, 6)
    # Across the ridge without label i lies the facet that omits i; in that facet the ridge is
    # opposite label j, at slot j (j < i) or j - 1.
    back = np.array([[j if j < i else j - 1 for i in others[j]] for j in range(7)])
    labelled = np.zeros((batch, count, 6))
    labelled[:, :7] = vertices
    columns = {
        "grasp": np.repeat(rows, 7),
        "vertices": np.broadcast_to(others, (batch, 7, 6)).reshape(-1, 6).copy(),
        "neighbours": (others[None] + 7 * rows[:, None, None]).reshape(-1, 6),
        "back": np.broadcast_to(back, (batch, 7, 6)).reshape(-1, 6).copy(),
        "normals": normals.reshape(-1, 6),
        "offsets": offsets.reshape(-1),
    }
    return columns, labelled


class _FacetTable:
    """The facets of every grasp's polytope Q in one flat table, rows reused as facets die.

    Row r: `grasp[r]` (the dummy grasp B for a free row); `vertices[r]` six sorted vertex
    labels; `neighbours[r, j]` the row across the ridge opposite `vertices[r, j]` and
    `back[r, j]` the slot of that ridge in the neighbour; the plane
    `normals[r] . x = offsets[r]` with Q below it; `masks[r]` the labels as a bitmask when
    they fit in 62 bits. Free rows have offset +inf, so they are never nearest and never seen.
    """

    FILL = {
        "grasp": None,
        "vertices": 0,
        "neighbours": 0,
        "back": 0,
        "normals": 0.0,
        "offsets": np.inf,
        "masks": 0,
    }

    def __init__(self, columns: dict, batch: int, capacity: int):
        self.batch = batch
        self.end = len(columns["grasp"])  # rows at or beyond `end` are unused capacity
        self.free = np.zeros(0, dtype=np.int64)  # free rows below `end`
        self.columns = {
            name: _resized(column, max(capacity, self.end), self.end, self._fill(name))
            for name, column in columns.items()
        }

    def __getattr__(self, name: str) -> np.ndarray:
        try:
            return self.__dict__["columns"][name]
        except KeyError:
            raise AttributeError(name) from None

    def _fill(self, name: str):
        return self.batch if name == "grasp" else self.FILL[name]

    def rows_for(self, count: int) -> np.ndarray:
        """Reserve `count` rows: free rows first, then fresh ones (growing the arrays)."""
        reuse = self.free[:count]
        self.free = self.free[count:]
        fresh = count - len(reuse)
        capacity = len(self.columns["grasp"])
        if self.end + fresh > capacity:
            capacity = max(self.end + fresh, 2 * capacity)
            self.columns = {
                name: _resized(column, capacity, self.end, self._fill(name))
                for name, column in self.columns.items()
            }
        rows = np.concatenate([reuse, np.arange(self.end, self.end + fresh)])
        self.end += fresh
        return rows

    def release(self, rows: np.ndarray) -> None:
        self.columns["grasp"][rows] = self.batch
        self.columns["offsets"][rows] = np.inf
        self.free = np.concatenate([self.free, rows])

    def compact(self) -> None:
        """Move live rows to the front when free rows are most of the table (links renumbered)."""
        if len(self.free) * 2 < self.end:
            return
        live = np.nonzero(self.columns["grasp"][: self.end] < self.batch)[0]
        remap = np.full(self.end, -1, dtype=np.int64)
        remap[live] = np.arange(len(live))
        count = len(live)
        for name, column in self.columns.items():
            moved = column[live]
            column[:count] = remap[moved] if name == "neighbours" else moved
            column[count : self.end] = self._fill(name)
        self.end = count
        self.free = np.zeros(0, dtype=np.int64)


def _resized(column: np.ndarray, capacity: int, end: int, fill) -> np.ndarray:
    out = np.full((capacity,) + column.shape[1:], fill, dtype=column.dtype)
    out[:end] = column[:end]
    return out


def _expanding_polytope(points: np.ndarray, simplex: np.ndarray, tolerance: float):
    """Run the batched expanding-polytope search; see the module docstring.

    points (B, K, 6), simplex (B, 7) -> q1 (B,), gap (B,), reason (B,), iterations (B,),
    direction (B, 6).
    """
    batch, count, _ = points.shape
    scale = np.maximum(np.linalg.norm(points, axis=-1).max(1), 1e-300)  # (B,)
    best_direction = np.zeros((batch, 6))
    scale_ext = np.append(scale, 1.0)  # index `batch` is the free rows' dummy grasp
    interior = points[np.arange(batch)[:, None], simplex].mean(1)  # stays inside Q as it grows
    q1 = np.zeros(batch)
    gap = np.zeros(batch)
    reason = np.full(batch, "no_closure", dtype="<U20")
    iterations = np.zeros(batch, dtype=np.int64)
    failed = np.zeros(batch, dtype=bool)
    keys = _SubRidgeKeys(batch, count)

    columns, labelled = _simplex_facets(points, simplex)
    if keys.bitmask:
        columns["masks"] = np.left_shift(np.int64(1), columns["vertices"]).sum(1)
    # Typical peak: a few hundred facets per grasp, half of them alive at once.
    table = _FacetTable(columns, batch=batch, capacity=64 * batch)
    labels = np.full(batch, 7, dtype=np.int64)  # next free label per grasp
    apex_point = np.zeros((batch + 1, 6))
    running = np.ones(batch, dtype=bool)

    while running.any():
        end = table.end
        grasp, offsets = table.grasp[:end], table.offsets[:end]
        # 1. Nearest facet of every unfinished grasp.
        nearest = np.full(batch + 1, np.inf)
        np.minimum.at(nearest, grasp, offsets)
        seed = np.full(batch + 1, -1, dtype=np.int64)
        is_nearest = offsets == nearest[grasp]
        seed[grasp[is_nearest]] = np.nonzero(is_nearest)[0]
        current = np.nonzero(running)[0]
        seed_rows = seed[current]
        direction = table.normals[seed_rows]
        offset = offsets[seed_rows]
        support_values = np.einsum("akd,ad->ak", points[current], direction)
        support = np.argmax(support_values, axis=1)
        height = support_values[np.arange(len(current)), support]

        # 2. Finished grasps: the nearest facet is tight, or the origin is outside conv(W).
        tol = tolerance * scale[current]
        done = (height - offset <= tol) | (height <= tol)
        closed = done & (offset > tol) & (height > tol)
        if closed.any():
            # The certificate needs the final facet's plane through its own six vertices.
            tight, rows = current[closed], seed_rows[closed]
            corners = labelled[tight[:, None], table.vertices[rows]]
            residual = np.abs(
                np.einsum("hvd,hd->hv", corners, table.normals[rows]) - offsets[rows][:, None]
            ).max(1)
            failed[tight[residual > 1e3 * tolerance * scale[tight]]] = True
        finished = current[done]
        q1[finished] = np.where(closed[done], offset[done], 0.0)
        gap[finished] = np.where(closed[done], height[done] - offset[done], 0.0)
        reason[current[closed]] = "closure"
        best_direction[finished] = direction[done]
        running[finished] = False
        if len(finished):
            stopped = np.zeros(batch + 1, dtype=bool)
            stopped[finished] = True
            table.release(np.nonzero(stopped[grasp])[0])
            table.compact()
            end = table.end
            grasp, offsets = table.grasp[:end], table.offsets[:end]
        grow = current[~done]
        if not len(grow):
            break
        apex_point[grow] = points[grow, support[~done]]
        apex_label = labels.copy()
        labelled[grow, labels[grow]] = apex_point[grow]
        labels[grow] += 1
        iterations[grow] += 1

        # 3. Facets the new point sees, and their horizon ridges.
        normals, neighbours, vertices = (
            table.normals[:end],
            table.neighbours[:end],
            table.vertices[:end],
        )
        seen = np.einsum("fd,fd->f", normals, apex_point[grasp]) - offsets  # distance beyond
        visible = seen > VISIBILITY_TOLERANCE * scale_ext[grasp]
        seen_facets = np.nonzero(visible)[0]
        horizon = ~visible[neighbours[seen_facets]]  # (V, 6)
        seen_local, horizon_slot = np.nonzero(horizon)
        horizon_facet = seen_facets[seen_local]
        outside = neighbours[horizon_facet, horizon_slot]  # the unseen facet across each ridge
        outside_slot = table.back[horizon_facet, horizon_slot]  # that ridge's slot in `outside`
        horizon_grasp = grasp[horizon_facet]
        h_count = len(horizon_facet)

        # 4. New facets: the horizon ridge plus the new point, which has the largest label, so
        # the row stays sorted with the new point last (slot 5).
        keep_slots = _OTHER_POSITIONS[horizon_slot]  # (H, 5) old slots kept, in order
        new_vertices = np.empty((h_count, 6), dtype=np.int64)
        new_vertices[:, :5] = vertices.ravel()[6 * horizon_facet[:, None] + keep_slots]
        new_vertices[:, 5] = apex_label[horizon_grasp]
        # Rotating the seen facet's hyperplane about the ridge until it meets the new point:
        # its normal is a combination of the two facets' normals that share the ridge.
        a_seen = seen[horizon_facet]
        a_outside = seen[outside]
        new_normals = (
            a_seen[:, None] * normals[outside] - a_outside[:, None] * normals[horizon_facet]
        )
        new_offsets = a_seen * offsets[outside] - a_outside * offsets[horizon_facet]
        length = np.sqrt(np.einsum("hd,hd->h", new_normals, new_normals))
        new_normals /= np.maximum(length, 1e-300)[:, None]
        new_offsets /= np.maximum(length, 1e-300)
        # Cancellation in the combination (nearly coplanar facets) or a wrong orientation:
        # recompute those planes from their vertices.
        cancelled = length <= 1e-4 * (np.abs(a_seen) + np.abs(a_outside))
        wrong_side = ~(np.einsum("hd,hd->h", new_normals, interior[horizon_grasp]) < new_offsets)
        redo = np.nonzero(cancelled | wrong_side)[0]
        bad = np.zeros(batch + 1, dtype=bool)
        if len(redo):
            bad_plane = _refit_planes(
                labelled,
                horizon_grasp,
                new_vertices,
                new_normals,
                new_offsets,
                interior,
                scale,
                redo,
            )
            bad[horizon_grasp[bad_plane]] = True
        if keys.bitmask:
            ridge_masks = table.masks[horizon_facet] - np.left_shift(
                np.int64(1), vertices[horizon_facet, horizon_slot]
            )
            new_masks = ridge_masks + np.left_shift(np.int64(1), new_vertices[:, 5])

        # 5. Neighbours among the new facets: two share each ridge through the new point. The
        # ridge opposite new slot j drops old slot o = keep_slots[:, j]; when the seen facet's
        # ridge o is a horizon ridge too, the partner is that ridge's new facet, in which the
        # shared ridge is opposite the old vertex at slot horizon_slot (renumbered without o).
        table.release(seen_facets)
        new_rows = table.rows_for(h_count)
        local_new = np.full(horizon.shape, -1, dtype=np.int64)  # (V, 6) -> row of its new facet
        local_new[seen_local, horizon_slot] = new_rows
        new_neighbours = np.empty((h_count, 6), dtype=np.int64)
        new_back = np.empty((h_count, 6), dtype=np.int64)
        partner = local_new[seen_local[:, None], keep_slots]  # (H, 5)
        new_neighbours[:, :5] = partner
        new_back[:, :5] = _NEAR_BACK[horizon_slot]
        new_neighbours[:, 5] = outside
        new_back[:, 5] = outside_slot
        far_facet, far_slot = np.nonzero(partner < 0)
        if len(far_facet):
            if keys.bitmask:
                key = (
                    ridge_masks[far_facet]
                    - np.left_shift(np.int64(1), new_vertices[far_facet, far_slot])
                    + np.left_shift(horizon_grasp[far_facet], keys.count)
                )
            else:
                key = keys(horizon_grasp, new_vertices, far_facet, far_slot)
            sort = np.argsort(key)
            sorted_key = key[sort]
            paired = len(sort) % 2 == 0 and np.array_equal(sorted_key[0::2], sorted_key[1::2])
            if paired and len(sort) > 2:
                paired = not np.any(sorted_key[2::2] == sorted_key[1:-1:2])
            if paired:
                first, second = sort[0::2], sort[1::2]
                flat = 6 * far_facet + far_slot
                neighbour_flat, back_flat = new_neighbours.reshape(-1), new_back.reshape(-1)
                neighbour_flat[flat[first]] = new_rows[far_facet[second]]
                neighbour_flat[flat[second]] = new_rows[far_facet[first]]
                back_flat[flat[first]] = far_slot[second]
                back_flat[flat[second]] = far_slot[first]
            else:
                bad[horizon_grasp[far_facet[_unpaired(sorted_key)[np.argsort(sort)]]]] = True

        # 6. Write the new facets; the unseen facet across each horizon ridge now borders them.
        table.neighbours[outside, outside_slot] = new_rows
        table.back[outside, outside_slot] = 5
        table.grasp[new_rows] = horizon_grasp
        table.vertices[new_rows] = new_vertices
        table.neighbours[new_rows] = new_neighbours
        table.back[new_rows] = new_back
        table.normals[new_rows] = new_normals
        table.offsets[new_rows] = new_offsets
        if keys.bitmask:
            table.masks[new_rows] = new_masks
        if bad[:batch].any():
            failed |= bad[:batch]
            running &= ~bad[:batch]
            table.release(np.nonzero(bad[table.grasp[: table.end]])[0])

    if failed.any():
        rows = np.nonzero(failed)[0]
        q1[rows], gap[rows], reason[rows], best_direction[rows] = _qhull_q1(points[rows])
        iterations[rows] = -1
    return q1, gap, reason, iterations, best_direction


class _SubRidgeKeys:
    """Exact integer keys of (grasp, four vertex labels) for pairing new facets' ridges.

    With few enough labels (`bitmask`) the key is the grasp id above a bitmask of the labels,
    computed in the search from the masks the facet table carries; otherwise this object
    builds a base-K number of the four sorted labels.
    """

    def __init__(self, batch: int, count: int):
        self.bitmask = count + int(batch).bit_length() <= 62
        self.count = np.int64(count)
        if not self.bitmask and float(batch) * float(count) ** 4 >= 2.0**62:
            raise ValueError("too many wrenches per grasp for the facet keys; split the batch")

    def __call__(self, grasp, ridges, facet, slot) -> np.ndarray:
        """Keys of the four-label faces `ridges[facet]` minus slot `slot`.

        grasp (H,), ridges (H, >=5) with the horizon ridge's five sorted labels first,
        facet (N,), slot (N,) in 0..4 -> (N,) int64.
        """
        rest = np.take_along_axis(ridges[facet, :5], _OTHER_POSITIONS[:5, :4][slot], axis=1)
        key = grasp[facet].astype(np.int64)
        for j in range(4):
            key = key * self.count + rest[:, j]
        return key


def _unpaired(sorted_key: np.ndarray) -> np.ndarray:
    """(N,) bool over sorted keys: True for a key that does not occur exactly twice."""
    change = np.concatenate([[True], sorted_key[1:] != sorted_key[:-1]])
    starts = np.nonzero(change)[0]
    lengths = np.diff(np.append(starts, len(sorted_key)))
    return np.repeat(lengths != 2, lengths)


def _refit_planes(labelled, grasp, vertices, normals, offsets, interior, scale, rows) -> np.ndarray:
    """Refit the planes of facets `rows` from their six vertices (in place); flag degenerate ones.

    Returns (H,) bool, True where a facet's vertices are (nearly) affinely dependent, so it has
    no reliable plane and the grasp goes to the Qhull fallback.
    """
    corners = labelled[grasp[rows][:, None], vertices[rows]]  # (N, 6, 6)
    diffs = corners[:, 1:] - corners[:, :1]
    _, singular, vh = np.linalg.svd(diffs, full_matrices=True)
    normal = vh[:, -1]
    offset = np.einsum("hd,hd->h", normal, corners[:, 0])
    flip = np.einsum("hd,hd->h", normal, interior[grasp[rows]]) > offset
    normal[flip] *= -1
    offset[flip] *= -1
    normals[rows] = normal
    offsets[rows] = offset
    bad = np.zeros(len(grasp), dtype=bool)
    bad[rows] = singular[:, -1] <= 1e-12 * scale[grasp[rows]]
    return bad


def _qhull_q1(points: np.ndarray):
    """Q1 from a full Qhull hull, one grasp at a time: the fallback for near-degenerate hulls.

    points (N, K, 6) -> q1 (N,), gap (N,), reason (N,), direction (N, 6).
    """
    from scipy.spatial import ConvexHull, QhullError

    q1 = np.zeros(len(points))
    direction = np.zeros((len(points), 6))
    reason = np.full(len(points), "no_closure", dtype="<U20")
    for i, grasp_points in enumerate(points):
        try:
            hull = ConvexHull(grasp_points)
        except (QhullError, ValueError):
            reason[i] = "qhull_rejected"
            continue
        distance = -hull.equations[:, -1]  # equations: n.x + c <= 0 inside, |n| = 1
        nearest = int(np.argmin(distance))
        direction[i] = hull.equations[nearest, :6]
        if distance[nearest] > 0:
            q1[i] = float(distance[nearest])
            reason[i] = "closure"
    return q1, np.zeros(len(points)), reason, direction


def q1_qhull(
    points,
    normals,
    mask=None,
    friction: float = DEFAULT_FRICTION,
    num_edges: int = DEFAULT_NUM_EDGES,
    torque_origin=None,
) -> np.ndarray:
    """Reference Q1 through scipy's Qhull (slow: one full 6-D hull per grasp), (B,) float64.

    Same arguments as `force_closure_q1`; kept as an independent check of the fast search.
    """
    points = _as_numpy(points)
    batch, count = points.shape[:2]
    mask = np.ones((batch, count), dtype=bool) if mask is None else _as_numpy(mask).astype(bool)
    wrenches, valid = primitive_wrenches(points, normals, mask, friction, num_edges, torque_origin)
    out = np.zeros(batch)
    for i in range(batch):
        if mask[i].sum() < MIN_CONTACTS:
            continue
        q1, _, _, _ = _qhull_q1(wrenches[i][valid[i]][None])
        out[i] = q1[0]
    return out
