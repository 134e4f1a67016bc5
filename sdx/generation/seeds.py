"""Seeders: where optimization starts. A seeder returns `Seeds` for one (hand, object).

`hull_seeds` is the DexGraspNet / BODex initialisation: points on the object's convex hull,
the palm facing the surface from a distance along the hull normal, rotation jitter, and joints
from a truncated normal around the open preset. Its parameter sets for each method are in the
generator plugins' specs (values and their sources: docs/methods.md).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import torch

from sdx.errors import UserError
from sdx.objects.support import primitive_heights, support_plane_of
from sdx.transforms import axis_angle_matrix, homogeneous


@dataclass
class Seeds:
    """What a seeder returns: n starting hands for one object (or, from a batched seeder, one
    `Seeds` per object), in the object frame."""

    wrist: torch.Tensor
    """(n, 4, 4) palm poses in the object frame."""
    actuated: torch.Tensor
    """(n, A) actuated joint values."""
    human_keypoints: torch.Tensor | None = None
    """(n, 21, 3) the human pre-grasp each seed came from, if any."""
    rejected: int = 0
    """Candidates drawn and dropped by `table_filter` (in or below the table, or approaching
    from below) before these n were accepted; a seeder without the filter leaves 0."""

    def __len__(self) -> int:
        return self.actuated.shape[0]

    def rows(self, rows: slice | torch.Tensor) -> Seeds:
        """Seeds `rows` (a slice or an index tensor) of this batch."""
        keypoints = self.human_keypoints
        return Seeds(
            self.wrist[rows], self.actuated[rows], None if keypoints is None else keypoints[rows]
        )

    @classmethod
    def concat(cls, parts: list[Seeds]) -> Seeds:
        """Several seed batches (rounds of draws, or objects), in order, as one."""
        keypoints = [p.human_keypoints for p in parts]
        return cls(
            torch.cat([p.wrist for p in parts]),
            torch.cat([p.actuated for p in parts]),
            None if any(k is None for k in keypoints) else torch.cat(keypoints),
            sum(p.rejected for p in parts),
        )


def palm_center(hand) -> torch.Tensor:
    """(3,) the palm-frame point a grasp is aimed with: the centroid of the palm link's contact
    candidates (on its palmar face), or the palm origin when the palm has none."""
    on_palm = torch.tensor([link == hand.config.palm_link for link in hand.contact_links])
    if not on_palm.any():
        return torch.zeros(3, dtype=hand.dtype)
    return hand._contact_xyz[on_palm].mean(0)


def aim_wrist(
    hand,
    target: torch.Tensor,
    approach: torch.Tensor,
    roll: torch.Tensor,
    tilt: float = 0.0,
    aim_point: str = "palm_centre",
) -> torch.Tensor:
    """Palm poses (n, 4, 4) whose palm centre sits at `target` (n, 3), facing along `approach` (n, 3)
    (unit, toward the object), rolled by `roll` (n,) rad about that direction.

    `tilt` (rad) turns the hand direction that faces along `approach` from the palm normal toward
    the fingers; `aim_point` "palm_origin" puts the palm link's origin at `target` instead of the
    palm centre (`HullSeedConfig`)."""
    a_local = torch.as_tensor(hand.config.approach, dtype=target.dtype)
    f_local = torch.as_tensor(hand.config.fingers_axis, dtype=target.dtype)
    f_local = f_local - (f_local @ a_local) * a_local
    f_local = f_local / f_local.norm()
    if tilt:
        a_local, f_local = (
            math.cos(tilt) * a_local + math.sin(tilt) * f_local,
            math.cos(tilt) * f_local - math.sin(tilt) * a_local,
        )
    local = torch.stack(
        [a_local, f_local, torch.linalg.cross(a_local, f_local)], dim=1
    )  # (3, 3) columns
    # World frame: approach, a perpendicular chosen from a fixed reference then rolled.
    ref = torch.where(
        (approach[:, 2:3].abs() < 0.9),
        torch.tensor([0.0, 0.0, 1.0], dtype=target.dtype),
        torch.tensor([1.0, 0.0, 0.0], dtype=target.dtype),
    )
    perp = torch.nn.functional.normalize(
        ref - (ref * approach).sum(-1, keepdim=True) * approach, dim=-1
    )
    perp = (axis_angle_matrix(approach, roll) @ perp[..., None]).squeeze(-1)
    world = torch.stack([approach, perp, torch.linalg.cross(approach, perp)], dim=2)  # (n, 3, 3)
    rotation = world @ local.T
    if aim_point == "palm_origin":
        return homogeneous(rotation, target)
    center = palm_center(hand).to(target.dtype)
    return homogeneous(rotation, target - rotation @ center)


def truncated_normal(
    mean: torch.Tensor,
    std: torch.Tensor,
    lower: torch.Tensor,
    upper: torch.Tensor,
    n: int,
    generator: torch.Generator,
) -> torch.Tensor:
    """(n, D) samples of N(mean, std²) truncated to [lower, upper], by inverse-CDF sampling."""

    def cdf(x):
        return 0.5 * (1 + torch.erf((x - mean) / (std * math.sqrt(2))))

    lo, hi = cdf(lower), cdf(upper)
    u = lo + (hi - lo) * torch.rand(n, mean.shape[0], generator=generator, dtype=mean.dtype)
    x = mean + std * math.sqrt(2) * torch.erfinv((2 * u - 1).clamp(-1 + 1e-7, 1 - 1e-7))
    return torch.clamp(x, lower, upper)


@dataclass(frozen=True)
class HullSeedConfig:
    """Where `hull_seeds` puts the palm; each method's published values are in its plugin."""

    distance: tuple[float, float] = (0.05, 0.10)
    """(low, high) m, palm-centre distance from the (inflated) hull along its outward normal,
    uniform."""
    jitter: float = math.pi / 6
    """Max tilt (rad) of the approach away from the inward hull normal."""
    joint_std: float = 0.1
    """Std of the truncated normal around the open preset, as a fraction of each joint's range."""
    hull_samples: int = 2048
    """Area-weighted hull samples the seed points are chosen from by farthest-point sampling."""
    inflation: float = 0.0
    """m the hull is grown along its face normals before the distance is measured (DexGraspNet
    0.2, BODex 0.1); on a face this is the same as adding it to `distance`."""
    lateral: float = 0.0
    """Max offset (m) of the aim point across the approach, uniform per axis (BODex ±0.03)."""
    table_clearance: float = 0.01
    """Gap (m) every hand collision primitive keeps above the table at a seed (`table_filter`)."""
    max_upward: float = 0.5
    """Largest upward component of a seed's approach direction along the table normal
    (sin 30°); steeper approaches come from below the table and are redrawn."""
    table_backoff: float = 0.1
    """Furthest (m) a seed that reaches into the table, approaching downward, is moved back along
    its approach to clear it (`back_off_from_table`) before the filter; 0: such seeds are
    redrawn instead. Without it a hand whose open fingers reach past `distance` (robotiq3f,
    barrett) finds almost no clear seed over a flat object."""
    inflation_mode: str = "normal"
    """How `inflation` grows the hull: "normal" moves each face out along its normal;
    "radial" moves each hull vertex out along the ray from the object's centre of mass and
    takes the hull again, seed points are sampled on that inflated hull and face the nearest
    point of the object's hull (DexGraspNet `initialize_convex_hull`)."""
    offset_along: str = "normal"
    """Which way the aim point lies from the (inflated) hull point, `distance` away: "normal"
    (the hull's outward normal, the approach then tilted by `jitter`) or "approach" (back
    along the tilted approach, so the aimed ray passes through the hull point: DexGraspNet)."""
    approach_tilt: float = 0.0
    """rad the hand direction aimed along the approach is turned from the palm normal toward
    the fingers (DexGraspNet π/6: its `rotation_hand` aims the palm normal tilted 30°)."""
    aim_point: str = "palm_centre"
    """The hand point placed `distance` from the hull: "palm_centre" (centroid of the palm's
    contact candidates) or "palm_origin" (the palm link's origin, DexGraspNet's hand root)."""
    scene_clearance: float = 0.0
    """Radius (m) of a ball about each seed point on the inflated hull that must be clear of
    the object and lie above the table; hull samples failing it are never chosen (BODex
    `collision_free`: 0.9 × `inflate` = 0.09). 0: no such check."""

    def __post_init__(self) -> None:
        for name, allowed in (
            ("inflation_mode", ("normal", "radial")),
            ("offset_along", ("normal", "approach")),
            ("aim_point", ("palm_centre", "palm_origin")),
        ):
            if getattr(self, name) not in allowed:
                raise ValueError(
                    f"HullSeedConfig.{name} must be one of {', '.join(map(repr, allowed))}, "
                    f"got {getattr(self, name)!r}"
                )


def hull_seeds(
    hand,
    obj,
    n: int,
    generator: torch.Generator,
    config: HullSeedConfig | None = None,
) -> Seeds:
    """`n` seeds on the object's convex hull, placed as `config` says (`HullSeedConfig`), none of
    them in or below the object's table (`table_filter`); rejected ones are redrawn."""
    config = config or HullSeedConfig()
    distance, jitter, joint_std = config.distance, config.jitter, config.joint_std
    hull_samples, inflation, lateral = config.hull_samples, config.inflation, config.lateral
    if n <= 0:
        raise UserError(f"the number of candidates must be positive, got {n}.")
    dtype = hand.dtype
    hull = obj.mesh.convex_hull
    seed = int(torch.randint(0, 2**31 - 1, (1,), generator=generator))
    radial = config.inflation_mode == "radial" and inflation > 0
    grown = 0.0 if radial else inflation  # the part of the inflation still to add along normals
    if radial:
        surface = _radially_inflated_hull(hull, _object_centre(obj), inflation)
        points, _ = _sample_hull(surface, hull_samples, seed)
    else:
        points, faces = _sample_hull(hull, hull_samples, seed)
        normals = np.asarray(hull.face_normals)[faces]
    if config.scene_clearance > 0:
        keep = _scene_clear(obj, points if radial else points + normals * inflation, config)
        points = points[keep]
        if not radial:
            normals = normals[keep]

    def draw(first: int, count: int) -> Seeds:
        # Points `first` ... `first + count - 1` of one farthest-point order, so a redraw fills
        # the gaps between the points already tried.
        chosen = _farthest_points(points, first + count, start=seed % len(points))[first:]
        p = torch.as_tensor(points[chosen], dtype=dtype)
        if radial:  # outward: from the nearest point of the object's hull to p
            normal = torch.as_tensor(_away_from_hull(hull, points[chosen]), dtype=dtype)
        else:
            normal = torch.as_tensor(normals[chosen], dtype=dtype)

        # Tilt the inward normal by up to `jitter` about a random perpendicular axis, then roll.
        tilt = torch.rand(count, generator=generator, dtype=dtype) * jitter
        swing = torch.rand(count, generator=generator, dtype=dtype) * 2 * math.pi
        roll = torch.rand(count, generator=generator, dtype=dtype) * 2 * math.pi
        d = (
            grown
            + distance[0]
            + torch.rand(count, generator=generator, dtype=dtype) * (distance[1] - distance[0])
        )
        approach = -normal
        ref = torch.where(
            approach[:, 2:3].abs() < 0.9,
            torch.tensor([0.0, 0.0, 1.0], dtype=dtype),
            torch.tensor([1.0, 0.0, 0.0], dtype=dtype),
        )
        axis = torch.nn.functional.normalize(torch.linalg.cross(approach, ref), dim=-1)
        axis = (axis_angle_matrix(approach, swing) @ axis[..., None]).squeeze(-1)
        approach = (axis_angle_matrix(axis, tilt) @ approach[..., None]).squeeze(-1)
        if config.offset_along == "approach":
            target = p + normal * grown - approach * (d - grown)[:, None]
        else:
            target = p + normal * d[:, None]
        if (
            lateral > 0
        ):  # drawn only when asked for, so the other parameter sets keep their random streams
            offset = (2 * torch.rand(count, 3, generator=generator, dtype=dtype) - 1) * lateral
            target = target + offset - (offset * approach).sum(-1, keepdim=True) * approach
        wrist = aim_wrist(hand, target, approach, roll, config.approach_tilt, config.aim_point)

        open_z = hand.preset("open")
        std = joint_std * (hand.actuated_upper - hand.actuated_lower)
        actuated = truncated_normal(
            open_z, std.clamp(min=1e-6), hand.actuated_lower, hand.actuated_upper, count, generator
        )
        return Seeds(wrist=wrist, actuated=actuated)

    return draw_until_clear(
        hand,
        obj,
        n,
        draw,
        config.table_clearance,
        config.max_upward,
        what="hull seeds",
        backoff=config.table_backoff,
    )


def _scene_clear(obj, centres: np.ndarray, config: HullSeedConfig) -> np.ndarray:
    """(N,) bool: which balls of radius `config.scene_clearance` about centres (N, 3) are clear
    of the object (its SDF) and above its table; raises UserError naming the object if none."""
    radius = config.scene_clearance
    with torch.no_grad():
        distance, _ = obj.sdf(torch.as_tensor(centres, dtype=torch.float32))
    keep = distance.double().numpy() >= radius
    plane = support_plane_of(obj)
    if plane is not None:
        keep &= plane.height(centres) >= radius
    if not keep.any():
        name = getattr(obj, "id", None) or "object"
        raise UserError(
            f"object {name!r}: no hull sample has a {1000 * radius:g} mm ball clear of the object "
            "and the table; lower `scene_clearance` or raise `inflation` in the seeder config."
        )
    return keep


def _sample_hull(hull, count: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """Area-weighted samples on the hull's faces, deterministic for a seed."""
    rng = np.random.default_rng(seed)
    areas = np.asarray(hull.area_faces)
    faces = rng.choice(len(areas), size=count, p=areas / areas.sum())
    tri = np.asarray(hull.triangles)[faces]
    u, v = rng.random(count), rng.random(count)
    flip = u + v > 1
    u[flip], v[flip] = 1 - u[flip], 1 - v[flip]
    points = tri[:, 0] + u[:, None] * (tri[:, 1] - tri[:, 0]) + v[:, None] * (tri[:, 2] - tri[:, 0])
    return points, faces


def _farthest_points(points: np.ndarray, k: int, start: int) -> np.ndarray:
    """k indices by farthest-point sampling; with k > len(points) the order repeats."""
    chosen = [start]
    dist = np.linalg.norm(points - points[start], axis=1)
    while len(chosen) < min(k, len(points)):
        nxt = int(np.argmax(dist))
        chosen.append(nxt)
        dist = np.minimum(dist, np.linalg.norm(points - points[nxt], axis=1))
    return np.resize(np.array(chosen), k)


def _object_centre(obj) -> np.ndarray:
    """(3,) the centre `inflation_mode="radial"` inflates from: the object's centre of mass."""
    from sdx.objects.geometry import object_centre

    return object_centre(obj, torch.float64).numpy()


def _radially_inflated_hull(hull, centre: np.ndarray, inflation: float):
    """The convex hull of `hull`'s vertices each moved `inflation` (m) out along the ray from
    `centre` (DexGraspNet initializations.py: `v += 0.2 * v / |v|`, then the hull again)."""
    import trimesh

    rays = np.asarray(hull.vertices) - centre
    length = np.linalg.norm(rays, axis=1, keepdims=True).clip(min=1e-12)
    return trimesh.convex.convex_hull(np.asarray(hull.vertices) + inflation * rays / length)


def _away_from_hull(hull, points: np.ndarray, chunk: int = 64) -> np.ndarray:
    """(n, 3) unit directions from the nearest point of convex `hull` to each of `points`
    (n, 3), which lie outside it; brute force over the hull's faces, `chunk` points at a time."""
    from trimesh.triangles import closest_point

    triangles = np.asarray(hull.triangles)
    out = np.empty_like(points)
    for start in range(0, len(points), chunk):
        part = points[start : start + chunk]
        pairs = closest_point(
            np.tile(triangles, (len(part), 1, 1)), np.repeat(part, len(triangles), axis=0)
        ).reshape(len(part), len(triangles), 3)
        closest = np.linalg.norm(pairs - part[:, None], axis=2).argmin(1)
        nearest = pairs[np.arange(len(part)), closest]
        away = part - nearest
        out[start : start + chunk] = away / np.linalg.norm(away, axis=1, keepdims=True).clip(1e-12)
    return out


# ---------------------------------------------------------------------- the table

TABLE_CLEARANCE = 0.01
"""Default gap (m) a seed's hand geometry keeps above the table: 1 cm, between touching (0) and
Dexonomy's 2 cm, so refinement starts clear of the table yet a hand may begin low beside a flat
object."""
MAX_UPWARD = 0.5
"""Default largest upward component of a seed's approach along the table normal: sin 30°, the
palm pushing at most 30° upward; anything steeper approaches from below the table."""
MAX_SEED_ROUNDS = 8
"""Rounds of drawing `draw_until_clear` makes before it gives up on an object."""


def _table_geometry(hand, plane, wrist: torch.Tensor, actuated: torch.Tensor):
    """Per seed: the lowest hand point's height above `plane` (n,) (m; +inf for a hand without
    primitives), the approach direction in the object frame (n, 3), and its upward part (n,)."""
    wrist = wrist.to(hand.dtype)
    state = hand.forward_kinematics(hand.joints_from_actuated(actuated.to(hand.dtype)), wrist)
    heights = torch.nn.functional.pad(primitive_heights(hand, state, plane), (0, 1), value=math.inf)
    local = torch.nn.functional.normalize(
        torch.as_tensor(hand.config.approach, dtype=hand.dtype, device=wrist.device), dim=0
    )
    approach = wrist[:, :3, :3] @ local
    normal, _ = plane.tensors(hand.dtype, wrist.device)
    return heights.min(-1).values, approach, approach @ normal


def table_filter(
    hand,
    obj,
    wrist: torch.Tensor,
    actuated: torch.Tensor,
    clearance: float = TABLE_CLEARANCE,
    max_upward: float = MAX_UPWARD,
) -> torch.Tensor:
    """(n,) bool: which seeds keep clear of the object's table and do not approach from below.

    A seed is kept when the lowest point of every hand collision primitive (exact, analytic:
    `sdx.objects.support.primitive_heights`) is at least `clearance` (m) above the support plane,
    and its approach direction (the palm's `hand.config.approach` in the object frame) has an
    upward component along the plane normal of at most `max_upward`. Objects with no support
    plane (analytic test objects) keep every seed.

    Args:
        wrist: (n, 4, 4) palm poses in the object frame.
        actuated: (n, A) actuated joint values.
    """
    plane = support_plane_of(obj)
    if plane is None:
        return torch.ones(wrist.shape[0], dtype=torch.bool, device=wrist.device)
    with torch.no_grad():
        lowest, _, upward = _table_geometry(hand, plane, wrist, actuated)
    return (lowest >= clearance) & (upward <= max_upward)


def back_off_from_table(
    hand,
    obj,
    wrist: torch.Tensor,
    actuated: torch.Tensor,
    clearance: float = TABLE_CLEARANCE,
    max_distance: float = 0.0,
) -> torch.Tensor:
    """(n, 4, 4) `wrist` with each seed that reaches within `clearance` of the table, and
    approaches downward, moved back along its approach until its lowest point is `clearance`
    (plus 10 µm) above the table, if that takes at most `max_distance` (m); others unchanged.

    Moving back by s along a downward approach a lifts every primitive by s·(-a·n), exactly, so
    one forward-kinematics pass gives the distance. The joints are not changed.
    """
    plane = support_plane_of(obj)
    if plane is None or max_distance <= 0:
        return wrist
    with torch.no_grad():
        lowest, approach, upward = _table_geometry(hand, plane, wrist, actuated)
        distance = (clearance + 1e-5 - lowest) / (-upward).clamp(min=1e-9)
        move = (lowest < clearance) & (upward < 0) & (distance <= max_distance)
        shift = torch.where(move, distance, torch.zeros_like(distance))
    moved = wrist.clone()
    moved[:, :3, 3] = wrist[:, :3, 3] - (shift[:, None] * approach).to(wrist.dtype)
    return moved


def draw_until_clear(
    hand,
    obj,
    n: int,
    draw,
    clearance: float = TABLE_CLEARANCE,
    max_upward: float = MAX_UPWARD,
    what: str = "seeds",
    backoff: float = 0.0,
) -> Seeds:
    """Exactly `n` seeds that pass `table_filter`, from `draw(first, count) -> Seeds`.

    The first round draws `n`; each later one draws what is missing, oversampled by the share
    rejected so far, with `first` the number drawn before it (so a seeder that walks one ordering
    of candidates, or a generator, continues where it stopped). With `backoff` (m) > 0 each draw
    first goes through `back_off_from_table`. The first `n` accepted in draw order are kept;
    `rejected` counts the candidates dropped before the n-th was accepted. Deterministic for a
    deterministic `draw`. Raises UserError naming the object after `MAX_SEED_ROUNDS` rounds.
    """

    def draw_each(requests):
        return [draw(first, count) for _, first, count in requests]

    return draw_until_clear_many(hand, [obj], n, draw_each, clearance, max_upward, what, backoff)[0]


def draw_until_clear_many(
    hand,
    objects,
    n: int,
    draw,
    clearance: float = TABLE_CLEARANCE,
    max_upward: float = MAX_UPWARD,
    what: str = "seeds",
    backoff: float = 0.0,
) -> list[Seeds]:
    """`draw_until_clear` for several objects in lockstep, so each round's draws can share one
    batch: `draw(requests) -> list[Seeds]` answers requests [(object index, first, count)].
    Each object's rounds, counts and kept seeds are those `draw_until_clear` gives it alone."""
    quotas = [_Quota(n) for _ in objects]
    for round_index in range(MAX_SEED_ROUNDS):
        requests = [
            (g, quota.drawn, quota.next_count(round_index))
            for g, quota in enumerate(quotas)
            if not quota.full
        ]
        if not requests:
            break
        for (g, _, count), batch in zip(requests, draw(requests), strict=True):
            obj = objects[g]
            if backoff > 0:
                moved = back_off_from_table(
                    hand, obj, batch.wrist, batch.actuated, clearance, backoff
                )
                if batch.human_keypoints is not None:  # the human pre-grasp moves with its seed
                    shift = (moved[:, :3, 3] - batch.wrist[:, :3, 3]).to(
                        batch.human_keypoints.dtype
                    )
                    batch.human_keypoints = batch.human_keypoints + shift[:, None]
                batch.wrist = moved
            keep = table_filter(hand, obj, batch.wrist, batch.actuated, clearance, max_upward)
            quotas[g].take(batch, keep, count)
    for obj, quota in zip(objects, quotas, strict=True):
        if not quota.full:
            name = getattr(obj, "id", None) or getattr(obj, "name", "object")
            raise UserError(
                f"object {name!r}: only {quota.accepted} of {n} {what} keep "
                f"{1000 * clearance:g} mm above its table and approach at most {max_upward:g} "
                f"upward, after {quota.drawn} draws in {MAX_SEED_ROUNDS} rounds; lower "
                "`table_clearance`, raise `max_upward` or `table_backoff` in the seeder config."
            )
    return [quota.seeds() for quota in quotas]


class _Quota:
    """One object's progress toward n seeds that pass the table filter."""

    def __init__(self, n: int):
        self.n = n
        self.parts: list[Seeds] = []
        self.accepted = self.drawn = self.examined = 0

    @property
    def full(self) -> bool:
        return self.accepted == self.n

    def next_count(self, round_index: int) -> int:
        need = self.n - self.accepted
        if round_index == 0:
            return need
        share = max(self.accepted / self.drawn, 1.0 / 16.0)
        return math.ceil(1.25 * need / share) + 4

    def take(self, batch: Seeds, keep: torch.Tensor, count: int) -> None:
        need = self.n - self.accepted
        index = torch.nonzero(keep).squeeze(-1)[:need]
        self.examined += int(index[-1]) + 1 if len(index) == need else count
        self.parts.append(batch.rows(index))
        self.accepted += len(index)
        self.drawn += count

    def seeds(self) -> Seeds:
        seeds = Seeds.concat(self.parts)
        seeds.rejected = self.examined - self.n
        return seeds
