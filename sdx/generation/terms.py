"""Differentiable energy terms shared by the refiners (ground, anneal, bilevel, template).

Every term takes a batch and returns (B,) values; distances in metres. Object geometry comes
through `obj.sdf(points) -> (distance, gradient)` (positive outside), from one object or from an
`ObjectBatch` (each candidate its own object), hand geometry through `Hand.signed_distance` and
its surface samples.

The two penetration terms see the whole collision geometry: `object_in_hand` measures object
samples against the exact primitives, `hand_in_object` queries the object at the collision
spheres (inside the primitives) and at the gap points on the primitives' edges that the
spheres miss. Both skip far pairs with a cheap no-grad bound first (benchmarks/collision_terms.py
has their cost).
"""

from __future__ import annotations

import torch

from sdx.objects.batch import ObjectBatch

GAP_QUERY_MARGIN = 0.003
"""A gap point is queried when its bound on the object's distance is below this (m). The slack
covers the grid SDF's error inside its grid (under 1 mm) and, beyond the grid, its reading
f(p) + |x − p| from the nearest grid point p, which overstates the distance by up to about
2 mm at the 20-45 mm a gap point lies from its sphere's centre (default 25 mm grid padding)."""


BOX_SLACK = 0.003
"""A sphere is queried when its centre lies within its reach plus this (m) of the object's
bounding box: more than the grid SDF's error inside its grid (under 1 mm), which it may read
below the true distance; beyond the grid the reading only overstates it."""


def sphere_distances(state, obj, reach: torch.Tensor | float = 0.0) -> torch.Tensor:
    """(B, K) the object's sdf at the collision spheres' centres, where it matters: a centre
    more than `reach` (m; (K,) or a float) + `BOX_SLACK` from the object's bounding box is not
    queried and gets its distance to the box instead, a value the sdf there is not below (the
    object lies inside its box). A term that vanishes beyond `reach`, such as relu(r − sdf)
    with reach r, gets exactly the values of querying every centre, at the cost of the near
    ones: at a grasp 17–44 % of XHand's centres lie that close to the box, fewer on the way.
    Objects without a mesh (analytic shapes) are queried everywhere."""
    centres = state.sphere_centers
    mesh = getattr(obj, "mesh", None)
    if isinstance(obj, ObjectBatch):
        box = obj.boxes(centres.dtype)
    elif mesh is not None:
        bounds = torch.as_tensor(mesh.bounds, dtype=centres.dtype)
        box = bounds[None, :1], bounds[None, 1:]
    else:
        box = None
    if box is None:
        return obj.sdf(centres)[0]
    with torch.no_grad():
        low, high = box
        outside = (torch.clamp(low - centres, min=0) + torch.clamp(centres - high, min=0)).norm(
            dim=-1
        )
        batch, sphere = (outside < torch.as_tensor(reach, dtype=centres.dtype) + BOX_SLACK).nonzero(
            as_tuple=True
        )
    near = centres[batch, sphere]
    d, _ = obj.sdf(near, rows=batch) if isinstance(obj, ObjectBatch) else obj.sdf(near)
    return outside.index_put((batch, sphere), d)


def hand_in_object(hand, state, obj, smoothing: float = 0.0) -> torch.Tensor:
    """(B,) how deep the hand lies inside the object (m): Σ over the collision spheres of
    r − sdf(c), plus `gap_points_in_object`; with `smoothing` (m) > 0 each depth goes through
    `smooth_hinge`."""
    d = sphere_distances(state, obj, hand.sphere_radii)
    spheres = smooth_hinge(hand.sphere_radii - d, smoothing).sum(-1)
    return spheres + gap_points_in_object(hand, state, obj, d, smoothing)


def gap_points_in_object(
    hand, state, obj, sphere_distance: torch.Tensor | None = None, smoothing: float = 0.0
) -> torch.Tensor:
    """(B,) Σ over the hand's gap points (`HandState.gap_points`: points on primitive edges the
    spheres miss) of their depth inside the object, −sdf(x) (m), through `smooth_hinge`.

    sphere_distance (B, K): the object's sdf at `state.sphere_centers`, or a value it is not
    below (`sphere_distances`), when the caller has it (None: queried here). Since an SDF
    changes by at most the distance moved, a point is queried only where sdf(centre) −
    ‖x − centre‖ for its link's nearest sphere is below `GAP_QUERY_MARGIN`: points far from the
    object cost a gather, not a query.
    """
    out = state.link_matrices.new_zeros(state.batch_size)
    if hand._gap_xyz.shape[0] == 0:
        return out
    with torch.no_grad():
        if sphere_distance is None:
            sphere_distance = sphere_distances(state, obj, hand._gap_reach.max() + GAP_QUERY_MARGIN)
        bound = sphere_distance.detach()[:, hand._gap_sphere] - hand._gap_reach
        batch, point = (bound < GAP_QUERY_MARGIN).nonzero(as_tuple=True)
    links = state.link_matrices
    pose = links.reshape(-1, 4, 4).index_select(0, batch * links.shape[1] + hand._gap_link[point])
    x = (pose[:, :3, :3] @ hand._gap_xyz[point][:, :, None]).squeeze(-1) + pose[:, :3, 3]
    d, _ = obj.sdf(x, rows=batch) if isinstance(obj, ObjectBatch) else obj.sdf(x)
    return out.index_add(0, batch, smooth_hinge(-d, smoothing))


def smooth_hinge(x: torch.Tensor, width: float) -> torch.Tensor:
    """0 for x ≤ 0, x²/(2·width) up to `width`, then x − width/2: a hinge whose slope rises
    continuously, so gradient methods see a constraint coming (cuRobo's activation distance)."""
    if width <= 0:
        return torch.relu(x)
    x = torch.relu(x)
    return torch.where(x < width, x * x / (2 * width), x - width / 2)


def object_in_hand(
    hand, state, object_points: torch.Tensor, smoothing: float = 0.0
) -> torch.Tensor:
    """(B,) Σ over object surface samples (M, 3), or each candidate's own (B, M, 3), of their
    depth inside the hand, −sdf_hand(y) (m), exact on the collision primitives
    (`Hand.inside_points`, which skips far pairs without autograd); with `smoothing` (m) > 0
    each depth goes through `smooth_hinge`.

    The same as relu(−hand.signed_distance(state, points)).sum(-1), gradient included (the min
    over primitives has a gradient only through the primitive a sample lies deepest in).
    """
    batch, _, _, distance = hand.inside_points(state, object_points)
    return state.link_matrices.new_zeros(state.batch_size).index_add(
        0, batch, smooth_hinge(-distance, smoothing)
    )


def overlapping_sphere_pairs(
    hand, state, slack: torch.Tensor | float = 0.0
) -> tuple[torch.Tensor, torch.Tensor]:
    """The (candidate, pair) entries where two spheres on links that may collide overlap by more
    than −slack: their candidate (N,) and r_i + r_j + slack − ‖c_i − c_j‖ (N,) (m, > 0), with
    autograd. `slack` is a float or (K, K) per pair (BODex's activation distances).

    Most pairs are apart: every pair is measured by one cdist without autograd, and only the
    overlapping entries again with it (the dense (B, K, K) form with its backward took a quarter
    of a grounding step at batch 512, and most of BODex's on EZGripper's 354 spheres).
    """
    centres = state.sphere_centers
    reach = hand.sphere_pair_reach + slack  # −inf for pairs that may not collide
    with torch.no_grad():
        batch, i, j = (torch.cdist(centres, centres) < reach).nonzero(as_tuple=True)
    flat = centres.reshape(-1, 3)
    rows = batch * centres.shape[1]
    offset = flat.index_select(0, rows + i) - flat.index_select(0, rows + j)
    return batch, reach[i, j] - torch.linalg.vector_norm(offset, dim=-1)


def self_collision(hand, state) -> torch.Tensor:
    """(B,) Σ over sphere pairs on links that may collide of their overlap r_i + r_j − ‖c_i − c_j‖ (m)."""
    batch, overlap = overlapping_sphere_pairs(hand, state)
    return state.sphere_centers.new_zeros(state.batch_size).index_add(0, batch, torch.relu(overlap))


def table_penetration(hand, state, plane) -> torch.Tensor:
    """(B,) Σ over the hand's collision primitives of their depth below the support plane (m).

    Exact and analytic: each primitive's lowest point along the plane normal
    (`sdx.objects.support.primitive_heights`), so it is differentiable in the wrist and joints.
    `state` and `plane` (a `SupportPlane`, e.g. `obj.support_plane`, or a `PlaneBatch`) share
    the object frame;
    with `plane` None (an object with no table, such as a free-floating test object) it is 0.
    """
    from sdx.objects.support import primitive_heights

    if plane is None:
        return torch.zeros(state.batch_size, dtype=state.link_matrices.dtype)

    return torch.relu(-primitive_heights(hand, state, plane)).sum(-1)
