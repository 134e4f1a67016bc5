"""Parametric families of household objects, for the classes that the YCB scans lack or have few of.

Each family builds one object from a seeded random stream: sizes drawn from ranges typical of
the real thing (a mug is 7-10 cm across, a concert flute 60-67 cm long), shapes varied within
the class (a mug's handle is a ring, a D or a rounded square; a camera is a compact or has a
grip and a long lens). Solids are built with manifold3d, whose booleans always return a closed,
manifold mesh, so every generated object is watertight by construction.

Frame: z up, the object standing (or lying) the way it rests on a table; preparation
moves the origin to the bottom centre of the bounding box afterwards. All sizes are metres.

Example:
    solid, params = build("mug", np.random.default_rng(7), variant=2)
    mesh = to_trimesh(solid)
"""

from __future__ import annotations

from collections.abc import Callable

import manifold3d as mf
import numpy as np
import trimesh

Manifold = mf.Manifold
CrossSection = mf.CrossSection

SEGMENTS = 48
"""Segments of a full circle: 48 keeps a 5 cm radius within 0.11 mm of the true circle."""
SMALL_SEGMENTS = 20
"""Segments for small round parts (buttons, studs, stems), under 1 cm across."""


# ---------------------------------------------------------------- building blocks


def to_trimesh(solid: Manifold) -> trimesh.Trimesh:
    """Convert a manifold3d solid to a trimesh mesh (no merging or reordering)."""
    mesh = solid.to_mesh()
    vertices = np.asarray(mesh.vert_properties, dtype=np.float64)[:, :3]
    return trimesh.Trimesh(vertices, np.asarray(mesh.tri_verts, dtype=np.int64), process=False)


def _union(parts: list[Manifold]) -> Manifold:
    return Manifold.batch_boolean(parts, mf.OpType.Add)


def _polygon(points: np.ndarray) -> CrossSection:
    """A cross-section from one contour, in either winding."""
    points = np.asarray(points, dtype=np.float64)
    x, y = points[:, 0], points[:, 1]
    if np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)) < 0:
        points = points[::-1]
    return CrossSection([np.ascontiguousarray(points)])


def _revolve_profile(radius: np.ndarray, height: np.ndarray, segments: int = SEGMENTS) -> Manifold:
    """Solid of revolution about z of the outline r(z) (samples from bottom to top)."""
    outline = np.concatenate(
        [[[0.0, height[0]]], np.stack([radius, height], axis=1), [[0.0, height[-1]]]]
    )
    return Manifold.revolve(_polygon(outline), circular_segments=segments)


def _smooth_step(u: np.ndarray) -> np.ndarray:
    u = np.clip(u, 0.0, 1.0)
    return u * u * (3.0 - 2.0 * u)


def _vessel(
    radius: Callable[[np.ndarray], np.ndarray],
    height: float,
    wall: float,
    bottom: float,
    segments: int = SEGMENTS,
) -> tuple[Manifold, Manifold]:
    """The outer solid of an open vessel with outline radius(z), and its cavity.

    The cavity keeps the wall thickness horizontally and opens through the top, so
    `outer - cavity` is the vessel; attach handles to `outer` first.
    """
    z = np.linspace(0.0, height, 40)
    outer = _revolve_profile(radius(z), z, segments)
    z_in = np.linspace(bottom, height, 40)
    r_in = np.maximum(radius(z_in) - wall, 0.002)
    z_in = np.concatenate([z_in, [height + 0.02]])
    r_in = np.concatenate([r_in, [r_in[-1]]])
    cavity = _revolve_profile(r_in, z_in, segments)
    return outer, cavity


def _rounded_box(size: tuple[float, float, float], radius: float) -> Manifold:
    """A box centred at the origin with its four vertical edges rounded."""
    sx, sy, sz = size
    radius = min(radius, 0.45 * min(sx, sy))
    section = CrossSection.square((sx - 2 * radius, sy - 2 * radius), center=True).offset(
        radius, mf.JoinType.Round, 2.0, SMALL_SEGMENTS
    )
    return Manifold.extrude(section, sz).translate((0.0, 0.0, -sz / 2))


def _cylinder_between(
    start: np.ndarray, end: np.ndarray, r0: float, r1: float | None = None, segments: int = SEGMENTS
) -> Manifold:
    """A (possibly tapered) cylinder from `start` to `end`."""
    start, end = np.asarray(start, float), np.asarray(end, float)
    axis = end - start
    length = float(np.linalg.norm(axis))
    solid = Manifold.cylinder(length, r0, r0 if r1 is None else r1, segments)
    direction = axis / length
    tilt = np.degrees(np.arccos(np.clip(direction[2], -1.0, 1.0)))
    heading = np.degrees(np.arctan2(direction[1], direction[0]))
    return solid.rotate((0.0, tilt, 0.0)).rotate((0.0, 0.0, heading)).translate(tuple(start))


def _capsule(start: np.ndarray, end: np.ndarray, radius: float) -> Manifold:
    return Manifold.batch_hull(
        [
            Manifold.sphere(radius, SMALL_SEGMENTS * 2).translate(tuple(start)),
            Manifold.sphere(radius, SMALL_SEGMENTS * 2).translate(tuple(end)),
        ]
    )


def _handle(shape: str, span: float, reach: float, grip: float, width: float) -> Manifold:
    """A loop handle in the xz plane, attached at x = 0 and reaching out along +x.

    Args:
        shape: "ring" (round), "d" (tall D) or "square" (rounded rectangle).
        span: outer height of the loop (m); reach: how far it stands out (m);
        grip: thickness of the loop's bar (m); width: its extent along y (m).
    """
    if shape == "square":
        outer = (
            CrossSection.square((2 * reach, span), center=True)
            .offset(-min(reach, span) * 0.25, mf.JoinType.Round, 2.0, SMALL_SEGMENTS)
            .offset(min(reach, span) * 0.25, mf.JoinType.Round, 2.0, SMALL_SEGMENTS)
        )
    else:
        circle = CrossSection.circle(1.0, SEGMENTS)
        outer = circle.scale((reach, span / 2))
    inner = outer.offset(-grip, mf.JoinType.Round, 2.0, SMALL_SEGMENTS)
    loop = (outer - inner) ^ CrossSection.square((reach + 0.01, span + 0.01)).translate(
        (-0.002, -(span + 0.01) / 2)
    )
    # Extrude along z, then turn the loop into the xz plane.
    return Manifold.extrude(loop, width).translate((0.0, 0.0, -width / 2)).rotate((90.0, 0.0, 0.0))


# ---------------------------------------------------------------- families
# Each takes (rng, variant) and returns (solid, parameters in metres). `variant` is the
# object's index within its class and picks the kind within the family, so every kind appears.


def apple(rng: np.random.Generator, variant: int) -> tuple[Manifold, dict]:
    radius = rng.uniform(0.033, 0.045)
    height = radius * 2 * rng.uniform(0.82, 1.0)
    shoulder = rng.uniform(0.0, 0.12)  # wider at the top, like most apples
    t = np.linspace(0.0, np.pi, 48)
    z = height / 2 * (1 - np.cos(t))
    r = radius * np.sin(t) ** 0.9 * (1 + shoulder * (z / height - 0.5) * 2)
    body = _revolve_profile(r, z)
    dimple = radius * rng.uniform(0.22, 0.32)
    body = body - Manifold.sphere(dimple, SMALL_SEGMENTS * 2).translate(
        (0, 0, height + dimple * 0.45)
    )
    body = body - Manifold.sphere(dimple * 0.7, SMALL_SEGMENTS * 2).translate(
        (0, 0, -dimple * 0.7 * 0.55)
    )
    stem_length = rng.uniform(0.008, 0.016)
    lean = rng.uniform(-0.004, 0.004, size=2)
    # Start the stem below the dimple's floor (height - 0.55 dimple) so it grows out of it.
    base = np.array([0.0, 0.0, height - dimple * 0.65])
    stem = _cylinder_between(
        base,
        base + [lean[0], lean[1], stem_length + dimple * 0.65],
        rng.uniform(0.0015, 0.0025),
        None,
        SMALL_SEGMENTS,
    )
    return body + stem, {"diameter": 2 * radius, "height": height, "stem_length": stem_length}


def fruit(rng: np.random.Generator, variant: int) -> tuple[Manifold, dict]:
    kind = ("lemon", "pear", "orange", "plum", "banana")[variant % 5]
    if kind == "banana":
        length = rng.uniform(0.16, 0.21)
        radius = rng.uniform(0.016, 0.02)
        bend = rng.uniform(0.5, 0.9)  # radians of arc
        arc_radius = length / bend
        angles = np.linspace(-bend / 2, bend / 2, 9)
        centres = np.stack(
            [arc_radius * np.sin(angles), np.zeros_like(angles), arc_radius * (1 - np.cos(angles))],
            axis=1,
        )
        radii = radius * (0.45 + 0.55 * np.sin(np.linspace(0.15, np.pi - 0.15, 9)) ** 0.5)
        parts = [
            Manifold.batch_hull(
                [
                    Manifold.sphere(radii[i], SEGMENTS).translate(tuple(centres[i])),
                    Manifold.sphere(radii[i + 1], SEGMENTS).translate(tuple(centres[i + 1])),
                ]
            )
            for i in range(8)
        ]
        return _union(parts), {"kind": kind, "length": length, "diameter": 2 * radius}
    if kind == "lemon":
        length, radius, sharp = rng.uniform(0.07, 0.09), rng.uniform(0.026, 0.031), 0.7
    elif kind == "pear":
        length, radius, sharp = rng.uniform(0.09, 0.12), rng.uniform(0.03, 0.036), 1.0
    elif kind == "orange":
        length, radius, sharp = rng.uniform(0.065, 0.08), rng.uniform(0.035, 0.042), 1.0
    else:
        length, radius, sharp = rng.uniform(0.045, 0.06), rng.uniform(0.022, 0.028), 1.0
    t = np.linspace(0.0, np.pi, 48)
    z = length / 2 * (1 - np.cos(t))
    r = radius * np.sin(t) ** sharp
    if kind == "pear":  # a narrow neck above a round bottom
        u = z / length
        r = r * (1.0 - 0.45 * _smooth_step((u - 0.35) / 0.5))
    body = _revolve_profile(np.maximum(r, 0.0), z)
    if kind == "lemon":  # lemons rest on their side
        body = body.rotate((0.0, 90.0, 0.0))
    return body, {"kind": kind, "length": length, "diameter": 2 * radius}


def can(rng: np.random.Generator, variant: int) -> tuple[Manifold, dict]:
    radius = rng.uniform(0.026, 0.05)
    height = rng.uniform(0.05, 0.14)
    rim = 0.0025
    r = [
        radius - rim,
        radius,
        radius,
        radius - 0.001,
        radius - 0.001,
        radius - 0.004,
        radius - 0.004,
    ]
    z = [0.0, rim, height - rim, height - rim / 2, height, height, height - 0.002]
    outline = np.array(list(zip(r, z, strict=True)))
    outline = np.concatenate([[[0.0, 0.0]], outline, [[0.0, height - 0.002]]])
    solid = Manifold.revolve(_polygon(outline), circular_segments=SEGMENTS)
    return solid, {"diameter": 2 * radius, "height": height}


def box(rng: np.random.Generator, variant: int) -> tuple[Manifold, dict]:
    size = (rng.uniform(0.04, 0.12), rng.uniform(0.025, 0.08), rng.uniform(0.06, 0.22))
    if variant % 3 == 2:  # some boxes lie flat
        size = (size[2], size[0], size[1] * 0.6)
    corner = rng.uniform(0.001, 0.004)
    solid = _rounded_box(size, corner).translate((0, 0, size[2] / 2))
    return solid, {"size": list(size), "corner_radius": corner}


def block(rng: np.random.Generator, variant: int) -> tuple[Manifold, dict]:
    kind = ("cube", "brick", "cylinder", "prism", "arch", "cube")[variant % 6]
    if kind == "cube":
        edge = rng.uniform(0.03, 0.07)
        return Manifold.cube((edge, edge, edge), True), {"kind": kind, "edge": edge}
    if kind == "brick":
        size = (rng.uniform(0.06, 0.1), rng.uniform(0.03, 0.05), rng.uniform(0.02, 0.04))
        return Manifold.cube(size, True), {"kind": kind, "size": list(size)}
    if kind == "cylinder":
        radius, height = rng.uniform(0.015, 0.03), rng.uniform(0.03, 0.08)
        return Manifold.cylinder(height, radius, radius, SEGMENTS), {
            "kind": kind,
            "diameter": 2 * radius,
            "height": height,
        }
    if kind == "prism":
        side, depth = rng.uniform(0.04, 0.07), rng.uniform(0.025, 0.05)
        triangle = np.array([[0.0, 0.0], [side, 0.0], [side / 2, side * 0.866]])
        solid = Manifold.extrude(_polygon(triangle), depth).rotate((90.0, 0.0, 0.0))
        return solid, {"kind": kind, "side": side, "depth": depth}
    width, height, depth = (
        rng.uniform(0.06, 0.09),
        rng.uniform(0.035, 0.05),
        rng.uniform(0.025, 0.04),
    )
    arch = Manifold.cube((width, depth, height), True) - Manifold.cylinder(
        depth + 0.01, width * 0.28, width * 0.28, SEGMENTS, True
    ).rotate((90.0, 0.0, 0.0)).translate((0, 0, -height / 2))
    return arch, {"kind": kind, "size": [width, depth, height]}


def bottle(rng: np.random.Generator, variant: int) -> tuple[Manifold, dict]:
    radius = rng.uniform(0.025, 0.045)
    body_height = rng.uniform(0.11, 0.2)
    shoulder = rng.uniform(0.02, 0.05)
    neck_radius = rng.uniform(0.011, 0.016)
    neck_height = rng.uniform(0.015, 0.04)
    cap_height = rng.uniform(0.012, 0.022)
    waist = rng.uniform(0.0, 0.12) if variant % 2 else 0.0  # grip indentation
    height = body_height + shoulder + neck_height + cap_height
    z = np.linspace(0.0, height, 80)
    r = np.full_like(z, radius)
    r -= radius * waist * np.exp(-(((z - body_height * 0.55) / (body_height * 0.18)) ** 2))
    s = _smooth_step((z - body_height) / shoulder)
    r = r * (1 - s) + neck_radius * s
    cap = z > body_height + shoulder + neck_height
    r[cap] = neck_radius + 0.0015
    r[:2] = [radius - 0.003, radius - 0.001]
    r[-1] = neck_radius + 0.0005
    return _revolve_profile(r, z), {
        "diameter": 2 * radius,
        "height": height,
        "neck_diameter": 2 * neck_radius,
    }


def spray_bottle(rng: np.random.Generator, variant: int) -> tuple[Manifold, dict]:
    height = rng.uniform(0.13, 0.2)
    if variant % 2:  # flattened body, like window cleaner bottles
        width, depth = rng.uniform(0.07, 0.095), rng.uniform(0.045, 0.06)
        body = _rounded_box((width, depth, height), depth * 0.4).translate((0, 0, height / 2))
    else:
        width = depth = 2 * rng.uniform(0.027, 0.04)
        z = np.linspace(0.0, height, 40)
        r = width / 2 - 0.003 * _smooth_step((z - height + 0.02) / 0.02) * 3
        body = _revolve_profile(np.maximum(r, 0.01), z)
    neck_radius = rng.uniform(0.012, 0.015)
    neck = Manifold.cylinder(0.02, neck_radius, neck_radius, SEGMENTS).translate(
        (0, 0, height - 0.002)
    )
    top = height + 0.018
    head_length = rng.uniform(0.055, 0.075)
    head_height = rng.uniform(0.035, 0.05)
    head_width = rng.uniform(0.024, 0.03)
    head = Manifold.batch_hull(
        [
            _rounded_box((0.03, head_width, 0.002), 0.008).translate((-0.005, 0, top)),
            _rounded_box((head_length, head_width * 0.8, 0.002), 0.006).translate(
                (head_length / 2 - 0.02, 0, top + head_height)
            ),
        ]
    )
    front = head_length - 0.02
    nozzle = _cylinder_between(
        [front - 0.005, 0, top + head_height - 0.008],
        [front + 0.008, 0, top + head_height - 0.008],
        0.006,
        0.005,
    )
    trigger_length = rng.uniform(0.028, 0.04)
    trigger = (
        Manifold.cube((0.007, head_width * 0.6, trigger_length), True)
        .rotate((0.0, rng.uniform(-20.0, -8.0), 0.0))
        .translate((front - 0.012, 0, top + head_height * 0.45 - trigger_length / 2 + 0.01))
    )
    solid = _union([body, neck, head, nozzle, trigger])
    return solid, {
        "height": top + head_height,
        "body": [width, depth, height],
        "trigger_length": trigger_length,
    }


def mug(rng: np.random.Generator, variant: int) -> tuple[Manifold, dict]:
    radius = rng.uniform(0.036, 0.048)
    height = rng.uniform(0.08, 0.11)
    taper = rng.uniform(-0.004, 0.006)  # wider at the top when positive
    wall = rng.uniform(0.004, 0.006)
    outer, cavity = _vessel(lambda z: radius + taper * z / height, height, wall, 0.007)
    shape = ("ring", "d", "square")[variant % 3]
    span = height * rng.uniform(0.55, 0.8)
    reach = rng.uniform(0.022, 0.032)
    handle = _handle(shape, span, reach, rng.uniform(0.007, 0.01), rng.uniform(0.01, 0.014))
    handle = handle.translate((radius - wall, 0, height * rng.uniform(0.45, 0.55)))
    return (outer + handle) - cavity, {
        "diameter": 2 * radius,
        "height": height,
        "wall": wall,
        "handle": shape,
        "handle_span": span,
        "handle_reach": reach,
    }


def cup(rng: np.random.Generator, variant: int) -> tuple[Manifold, dict]:
    bottom = rng.uniform(0.022, 0.032)
    top = bottom + rng.uniform(0.006, 0.016)
    height = rng.uniform(0.07, 0.12)
    wall = rng.uniform(0.003, 0.004)
    outer, cavity = _vessel(lambda z: bottom + (top - bottom) * z / height, height, wall, 0.004)
    return outer - cavity, {
        "bottom_diameter": 2 * bottom,
        "top_diameter": 2 * top,
        "height": height,
    }


def dish(rng: np.random.Generator, variant: int) -> tuple[Manifold, dict]:
    if variant % 2 == 0:  # bowl
        rim = rng.uniform(0.06, 0.085)
        depth = rng.uniform(0.04, 0.065)
        foot = rim * rng.uniform(0.4, 0.5)
        wall = rng.uniform(0.004, 0.006)
        profile = lambda z: foot + (rim - foot) * np.sin(np.pi / 2 * z / depth) ** 0.8  # noqa: E731
        outer, cavity = _vessel(profile, depth, wall, 0.006)
        return outer - cavity, {"kind": "bowl", "diameter": 2 * rim, "height": depth}
    radius = rng.uniform(0.08, 0.11)
    thickness = rng.uniform(0.005, 0.007)
    lift = rng.uniform(0.008, 0.015)
    well = radius * rng.uniform(0.55, 0.7)
    r_top = np.array([radius, radius - 0.004, well, 0.0])
    z_top = np.array([lift + thickness, lift + thickness, thickness, thickness])
    outline = np.concatenate(
        [
            [[0.0, 0.0], [well * 0.9, 0.0], [well, 0.002], [radius, lift]],
            np.stack([r_top, z_top], axis=1),
        ]
    )
    plate = Manifold.revolve(_polygon(outline), circular_segments=SEGMENTS * 2)
    return plate, {"kind": "plate", "diameter": 2 * radius, "height": lift + thickness}


def pitcher(rng: np.random.Generator, variant: int) -> tuple[Manifold, dict]:
    radius = rng.uniform(0.045, 0.065)
    height = rng.uniform(0.15, 0.23)
    belly = rng.uniform(0.0, 0.15)
    neck = rng.uniform(0.0, 0.15)
    wall = rng.uniform(0.004, 0.006)

    def profile(z: np.ndarray) -> np.ndarray:
        u = z / height
        return radius * (1 + belly * np.sin(np.pi * u) - neck * _smooth_step((u - 0.6) / 0.4))

    outer, cavity = _vessel(profile, height, wall, 0.007)
    top_radius = float(profile(np.array([height]))[0])
    shape = ("d", "square", "ring")[variant % 3]
    span = height * rng.uniform(0.5, 0.65)
    reach = rng.uniform(0.03, 0.045)
    handle = _handle(shape, span, reach, rng.uniform(0.009, 0.013), rng.uniform(0.012, 0.018))
    handle = handle.translate((float(profile(np.array([height * 0.6]))[0]) - wall, 0, height * 0.6))
    spout = Manifold.batch_hull(
        [
            Manifold.cylinder(0.002, top_radius * 0.5, top_radius * 0.5, SEGMENTS).translate(
                (-top_radius * 0.6, 0, height - 0.03)
            ),
            Manifold.cylinder(0.002, 0.012, 0.012, SEGMENTS).translate(
                (-top_radius - 0.02, 0, height + 0.006)
            ),
        ]
    ) - Manifold.batch_hull(
        [
            Manifold.cylinder(
                0.002, top_radius * 0.5 - wall, top_radius * 0.5 - wall, SEGMENTS
            ).translate((-top_radius * 0.6, 0, height - 0.03 + wall)),
            Manifold.cylinder(0.004, 0.012 - wall * 0.6, 0.012 - wall * 0.6, SEGMENTS).translate(
                (-top_radius - 0.02, 0, height + 0.006 + wall * 0.4)
            ),
        ]
    )
    solid = (outer + handle + spout) - cavity
    return solid, {"diameter": 2 * radius, "height": height, "handle": shape}


def teapot(rng: np.random.Generator, variant: int) -> tuple[Manifold, dict]:
    radius = rng.uniform(0.06, 0.085)
    height = radius * rng.uniform(1.0, 1.5)
    t = np.linspace(0.0, np.pi, 48)
    z = height / 2 * (1 - np.cos(t))
    r = radius * np.sin(t) ** 0.7
    r = np.maximum(r, radius * 0.45 * (z > height * 0.05) * (z < height * 0.97))
    body = _revolve_profile(r, z)
    lid_radius = radius * rng.uniform(0.4, 0.55)
    lid = Manifold.cylinder(0.012, lid_radius, lid_radius * 0.7, SEGMENTS).translate(
        (0, 0, height - 0.006)
    )
    knob = Manifold.sphere(rng.uniform(0.008, 0.012), SMALL_SEGMENTS * 2).translate(
        (0, 0, height + 0.012)
    )
    shape = ("ring", "d", "square")[variant % 3]
    span = height * rng.uniform(0.5, 0.7)
    reach = rng.uniform(0.03, 0.045)
    handle = _handle(shape, span, reach, rng.uniform(0.008, 0.012), rng.uniform(0.01, 0.014))
    handle = handle.translate((radius * 0.92, 0, height * 0.52))
    spout_length = rng.uniform(0.06, 0.09)
    spout_angle = np.radians(rng.uniform(35.0, 55.0))
    start = np.array([-radius * 0.7, 0.0, height * 0.3])
    end = start + spout_length * np.array([-np.cos(spout_angle), 0.0, np.sin(spout_angle)])
    spout = _cylinder_between(start, end, rng.uniform(0.012, 0.016), rng.uniform(0.005, 0.007))
    solid = _union([body, lid, knob, handle, spout])
    return solid, {
        "diameter": 2 * radius,
        "height": height,
        "handle": shape,
        "spout_length": spout_length,
    }


def vase(rng: np.random.Generator, variant: int) -> tuple[Manifold, dict]:
    height = rng.uniform(0.15, 0.3)
    belly = rng.uniform(0.04, 0.07)
    neck = belly * rng.uniform(0.35, 0.7)
    lip = neck * rng.uniform(1.0, 1.5)
    belly_at = rng.uniform(0.25, 0.5)
    wall = rng.uniform(0.005, 0.007)

    def profile(z: np.ndarray) -> np.ndarray:
        u = z / height
        rise = np.sin(np.pi / 2 * np.clip(u / belly_at, 0, 1)) ** 0.7
        base = belly * (0.7 + 0.3 * rise)
        narrowing = _smooth_step((u - belly_at) / (0.85 - belly_at))
        flare = _smooth_step((u - 0.85) / 0.15)
        return base * (1 - narrowing) + neck * narrowing * (1 - flare) + lip * flare

    outer, cavity = _vessel(profile, height, wall, 0.008)
    return outer - cavity, {
        "height": height,
        "belly_diameter": 2 * belly,
        "neck_diameter": 2 * neck,
    }


def camera(rng: np.random.Generator, variant: int) -> tuple[Manifold, dict]:
    compact = variant % 2 == 0
    if compact:
        size = (rng.uniform(0.095, 0.115), rng.uniform(0.025, 0.04), rng.uniform(0.055, 0.068))
        lens_radius, lens_length = rng.uniform(0.016, 0.024), rng.uniform(0.008, 0.03)
    else:
        size = (rng.uniform(0.12, 0.145), rng.uniform(0.045, 0.065), rng.uniform(0.075, 0.1))
        lens_radius, lens_length = rng.uniform(0.028, 0.04), rng.uniform(0.045, 0.1)
    sx, sy, sz = size
    body = _rounded_box(size, rng.uniform(0.004, 0.01)).translate((0, 0, sz / 2))
    parts = [body]
    lens_x = -sx * (0.05 if compact else 0.08)
    front = -sy / 2
    lens_z = sz * (0.5 if compact else 0.45)
    ring_count = 2 if compact else 3
    for i in range(ring_count):
        r_i = lens_radius * (1.0 - 0.07 * i if compact else 1.0 - 0.04 * (i % 2))
        y0 = front + 0.002 - lens_length * i / ring_count
        y1 = front - lens_length * (i + 1) / ring_count
        parts.append(_cylinder_between([lens_x, y0, lens_z], [lens_x, y1, lens_z], r_i))
    grip_width = sx * rng.uniform(0.18, 0.25)
    grip = _rounded_box((grip_width, sy * (0.3 if compact else 0.7), sz * 0.92), grip_width * 0.4)
    parts.append(grip.translate((sx / 2 - grip_width / 2 - 0.002, front, sz * 0.47)))
    button_radius = rng.uniform(0.004, 0.006)
    parts.append(
        Manifold.cylinder(0.004, button_radius, button_radius, SMALL_SEGMENTS).translate(
            (sx / 2 - grip_width / 2, front + 0.012, sz - 0.001)
        )
    )
    if not compact:  # viewfinder hump over the lens
        hump = Manifold.batch_hull(
            [
                Manifold.cube((0.05, sy * 0.8, 0.002), True).translate((lens_x, 0, sz)),
                Manifold.cube((0.026, sy * 0.55, 0.002), True).translate(
                    (lens_x, 0.002, sz + 0.022)
                ),
            ]
        )
        parts.append(hump)
    return _union(parts), {
        "kind": "compact" if compact else "interchangeable-lens",
        "body": list(size),
        "lens_diameter": 2 * lens_radius,
        "lens_length": lens_length,
    }


def phone(rng: np.random.Generator, variant: int) -> tuple[Manifold, dict]:
    width, length = rng.uniform(0.065, 0.078), rng.uniform(0.135, 0.165)
    thickness = rng.uniform(0.007, 0.0095)
    corner = rng.uniform(0.006, 0.012)
    body = _rounded_box((width, length, thickness), corner).translate((0, 0, thickness / 2))
    bump_side = rng.uniform(0.018, 0.032)
    bump_height = rng.uniform(0.001, 0.0025)
    bump = _rounded_box((bump_side, bump_side * rng.uniform(1.0, 1.4), bump_height), 0.004)
    bump = bump.translate(
        (
            width / 2 - bump_side / 2 - 0.006,
            length / 2 - bump_side * 0.7 - 0.006,
            thickness + bump_height / 2 - 0.0002,
        )
    )
    return body + bump, {"size": [width, length, thickness], "camera_bump": bump_height}


def flute(rng: np.random.Generator, variant: int) -> tuple[Manifold, dict]:
    kind = ("concert", "piccolo", "recorder", "fife")[variant % 4]
    if kind == "recorder":
        length = rng.uniform(0.3, 0.34)
        radius = rng.uniform(0.0115, 0.0135)
        x = np.linspace(0.0, length, 40)
        u = x / length
        r = radius * (1.15 - 0.35 * u + 0.55 * _smooth_step((u - 0.88) / 0.12))
        r[0] = radius * 0.6
        body = _revolve_profile(r, x).rotate((0.0, 90.0, 0.0))
        holes = [
            Manifold.cylinder(0.01, 0.0035, 0.0035, SMALL_SEGMENTS).translate(
                (length * (0.3 + 0.07 * i), 0, radius * 0.75)
            )
            for i in range(7)
        ]
        body = body - _union(holes)
        return body.translate((0, 0, radius * 1.2)), {
            "kind": kind,
            "length": length,
            "diameter": 2 * radius,
        }
    length = {"concert": (0.6, 0.67), "piccolo": (0.3, 0.33), "fife": (0.37, 0.41)}[kind]
    length = rng.uniform(*length)
    radius = {"concert": 0.0095, "piccolo": 0.0075, "fife": 0.008}[kind] * rng.uniform(0.97, 1.05)
    tube = _cylinder_between([0, 0, 0], [length, 0, 0], radius)
    crown = _cylinder_between([-0.012, 0, 0], [0.002, 0, 0], radius * 1.1, radius * 1.05)
    parts = [tube, crown]
    lip_x = length * 0.08
    parts.append(_rounded_box((0.02, 0.012, 0.003), 0.004).translate((lip_x, 0, radius + 0.0005)))
    if kind != "fife":
        key_count = 10 if kind == "concert" else 7
        for i in range(key_count):
            kx = length * (0.4 + 0.5 * i / key_count)
            parts.append(
                Manifold.cylinder(radius * 0.35, 0.0055, 0.0055, SMALL_SEGMENTS).translate(
                    (kx, 0, radius * 0.8)
                )
            )
    solid = _union(parts).translate((0, 0, radius * 1.2))
    return solid, {"kind": kind, "length": length, "diameter": 2 * radius}


def cutlery(rng: np.random.Generator, variant: int) -> tuple[Manifold, dict]:
    kind = ("spoon", "knife", "spatula", "fork")[variant % 4]
    handle_length = rng.uniform(0.1, 0.13)
    handle_width = rng.uniform(0.011, 0.016)
    thick = rng.uniform(0.004, 0.006)
    handle = _rounded_box((handle_length, handle_width, thick), handle_width * 0.45).translate(
        (handle_length / 2, 0, thick / 2)
    )
    if kind == "spoon":
        rx, ry = rng.uniform(0.022, 0.03), rng.uniform(0.016, 0.021)
        head = (
            Manifold.sphere(1.0, SEGMENTS).scale((rx, ry, 0.008)).translate((-rx * 0.85, 0, 0.008))
        )
        head = (
            head
            - Manifold.sphere(1.0, SEGMENTS)
            .scale((rx * 0.9, ry * 0.85, 0.008))
            .translate((-rx * 0.85, 0, 0.0125))
        ) ^ Manifold.cube((0.2, 0.1, 0.1)).translate((-0.1, -0.05, 0.0))
        return head + handle, {"kind": kind, "length": handle_length + 1.7 * rx}
    if kind == "knife":
        blade_length = rng.uniform(0.08, 0.11)
        blade_width = rng.uniform(0.016, 0.022)
        outline = np.array(
            [
                [0.0, -blade_width / 2],
                [-blade_length * 0.8, -blade_width / 2],
                [-blade_length, 0.0],
                [-blade_length, blade_width * 0.3],
                [0.0, blade_width / 2],
            ]
        )
        blade = Manifold.extrude(_polygon(outline), 0.003).translate((0.002, 0, thick / 2 - 0.0015))
        return blade + handle, {"kind": kind, "length": handle_length + blade_length}
    if kind == "spatula":
        blade = _rounded_box((rng.uniform(0.06, 0.08), rng.uniform(0.05, 0.07), 0.0035), 0.008)
        blade = blade.translate((-0.035, 0, 0.00175))
        neck = Manifold.cube((0.03, handle_width * 0.7, 0.0035), True).translate(
            (-0.005, 0, 0.00175)
        )
        return _union([blade, neck, handle]), {"kind": kind}
    tines = [
        Manifold.cube((0.035, 0.003, 0.0035), True).translate((-0.035, (i - 1.5) * 0.0055, 0.00175))
        for i in range(4)
    ]
    palm = _rounded_box((0.022, 0.022, 0.0035), 0.004).translate((-0.008, 0, 0.00175))
    return _union(tines + [palm, handle]), {"kind": "fork"}


def hand_tool(rng: np.random.Generator, variant: int) -> tuple[Manifold, dict]:
    kind = ("hammer", "screwdriver", "wrench")[variant % 3]
    if kind == "hammer":
        length = rng.uniform(0.25, 0.32)
        handle = _rounded_box(
            (length, rng.uniform(0.022, 0.028), rng.uniform(0.03, 0.036)), 0.01
        ).translate((length / 2, 0, 0.018))
        head_length = rng.uniform(0.09, 0.12)
        head = _rounded_box((0.026, head_length, 0.026), 0.004).translate(
            (length - 0.013, head_length * 0.1, 0.013)
        )
        return handle + head, {"kind": kind, "length": length, "head_length": head_length}
    if kind == "screwdriver":
        handle_length, handle_radius = rng.uniform(0.08, 0.11), rng.uniform(0.013, 0.018)
        shaft_length = rng.uniform(0.07, 0.15)
        handle = _cylinder_between(
            [0, 0, 0], [handle_length, 0, 0], handle_radius, handle_radius * 0.8
        )
        grooves = [
            _cylinder_between([0.01, 0, 0], [handle_length - 0.015, 0, 0], 0.003).translate(
                (0, handle_radius * np.cos(a), handle_radius * np.sin(a))
            )
            for a in np.linspace(0, 2 * np.pi, 6, endpoint=False)
        ]
        handle = handle - _union(grooves)
        shaft = _cylinder_between(
            [handle_length - 0.005, 0, 0], [handle_length + shaft_length, 0, 0], 0.003, 0.0025
        )
        solid = (handle + shaft).translate((0, 0, handle_radius))
        return solid, {"kind": kind, "length": handle_length + shaft_length}
    length = rng.uniform(0.15, 0.22)
    bar = _rounded_box((length, rng.uniform(0.014, 0.02), 0.006), 0.005).translate(
        (length / 2, 0, 0.003)
    )
    ring_radius = rng.uniform(0.013, 0.017)
    ring = Manifold.cylinder(0.007, ring_radius, ring_radius, SEGMENTS) - Manifold.cylinder(
        0.007, ring_radius * 0.55, ring_radius * 0.55, 6
    )
    jaw = Manifold.cylinder(0.007, ring_radius, ring_radius, SEGMENTS) - Manifold.cube(
        (ring_radius * 1.2, ring_radius * 1.1, 0.007)
    ).translate((-ring_radius * 1.3, -ring_radius * 0.55, 0))
    return _union([bar, ring.translate((length, 0, 0)), jaw]), {"kind": kind, "length": length}


def pen(rng: np.random.Generator, variant: int) -> tuple[Manifold, dict]:
    kind = ("marker", "pen", "highlighter")[variant % 3]
    if kind == "highlighter":
        length = rng.uniform(0.11, 0.13)
        body = _rounded_box((length, rng.uniform(0.018, 0.022), rng.uniform(0.011, 0.014)), 0.005)
        cap = _cylinder_between(
            [length / 2 - 0.002, 0, 0], [length / 2 + 0.012, 0, 0], 0.005, 0.003
        )
        solid = (body + cap).translate((0, 0, 0.007))
        return solid, {"kind": kind, "length": length + 0.012}
    length = rng.uniform(0.12, 0.145)
    radius = rng.uniform(0.0065, 0.009) if kind == "marker" else rng.uniform(0.004, 0.0055)
    barrel = _cylinder_between([0, 0, 0], [length, 0, 0], radius)
    tip = _cylinder_between(
        [length - 0.001, 0, 0],
        [length + 0.015, 0, 0],
        radius * 0.85,
        radius * 0.25,
        SMALL_SEGMENTS * 2,
    )
    cap_end = _cylinder_between([-0.004, 0, 0], [0.001, 0, 0], radius * 0.8, radius)
    clip = Manifold.cube((0.04, 0.003, 0.0025)).translate((0.004, -0.0015, radius - 0.0005))
    solid = _union([barrel, tip, cap_end, clip]).translate((0, 0, radius))
    return solid, {"kind": kind, "length": length + 0.019, "diameter": 2 * radius}


def ball(rng: np.random.Generator, variant: int) -> tuple[Manifold, dict]:
    if variant % 5 == 4:  # a mini rugby ball
        length, radius = rng.uniform(0.14, 0.19), rng.uniform(0.045, 0.055)
        t = np.linspace(0.0, np.pi, 48)
        z = length / 2 * (1 - np.cos(t))
        solid = _revolve_profile(radius * np.sin(t) ** 0.75, z).rotate((0.0, 90.0, 0.0))
        return solid, {"kind": "rugby", "length": length, "diameter": 2 * radius}
    radius = rng.uniform(0.02, 0.06)
    flatten = rng.uniform(0.96, 1.0)
    solid = Manifold.sphere(radius, SEGMENTS * 2).scale((1.0, 1.0, flatten))
    return solid, {"kind": "sphere", "diameter": 2 * radius}


def toy_brick(rng: np.random.Generator, variant: int) -> tuple[Manifold, dict]:
    duplo = variant % 2 == 0
    pitch = 0.016 if duplo else 0.008
    columns, rows = [(2, 2), (2, 4), (1, 2), (2, 3), (1, 4)][variant % 5]
    height = (0.0192 if duplo else 0.0096) * (1 if rng.random() < 0.7 else 2)
    stud_radius, stud_height = (0.0047, 0.0045) if duplo else (0.0024, 0.0017)
    base = Manifold.cube((columns * pitch - 0.0002, rows * pitch - 0.0002, height), True).translate(
        (0, 0, height / 2)
    )
    studs = [
        Manifold.cylinder(stud_height + 0.0005, stud_radius, stud_radius, SMALL_SEGMENTS).translate(
            ((i - (columns - 1) / 2) * pitch, (j - (rows - 1) / 2) * pitch, height - 0.0005)
        )
        for i in range(columns)
        for j in range(rows)
    ]
    return _union([base] + studs), {
        "kind": "duplo" if duplo else "lego",
        "studs": [columns, rows],
        "height": height,
    }


def toy(rng: np.random.Generator, variant: int) -> tuple[Manifold, dict]:
    kind = ("car", "ring", "duck", "top", "cone")[variant % 5]
    if kind == "car":
        length, width = rng.uniform(0.08, 0.13), rng.uniform(0.04, 0.06)
        wheel = rng.uniform(0.009, 0.013)
        body = _rounded_box((length, width * 0.9, 0.02), 0.006).translate((0, 0, wheel + 0.008))
        cabin = _rounded_box((length * 0.5, width * 0.75, 0.018), 0.006).translate(
            (-length * 0.05, 0, wheel + 0.026)
        )
        wheels = [
            _cylinder_between([x, -width / 2, wheel], [x, width / 2, wheel], wheel)
            for x in (-length * 0.32, length * 0.32)
        ]
        return _union([body, cabin] + wheels), {"kind": kind, "length": length}
    if kind == "ring":
        major, minor = rng.uniform(0.03, 0.045), rng.uniform(0.008, 0.012)
        ring = Manifold.revolve(
            CrossSection.circle(minor, SMALL_SEGMENTS * 2).translate((major, 0)),
            circular_segments=SEGMENTS,
        )
        return ring, {"kind": kind, "diameter": 2 * (major + minor)}
    if kind == "duck":
        body_radius = rng.uniform(0.03, 0.04)
        body = Manifold.sphere(1.0, SEGMENTS).scale(
            (body_radius * 1.25, body_radius, body_radius * 0.8)
        )
        head = Manifold.sphere(body_radius * 0.55, SEGMENTS).translate(
            (body_radius * 0.55, 0, body_radius * 0.95)
        )
        beak = (
            Manifold.sphere(1.0, SMALL_SEGMENTS * 2)
            .scale((0.012, 0.008, 0.004))
            .translate((body_radius * 1.05, 0, body_radius * 0.9))
        )
        return _union([body, head, beak]), {"kind": kind, "length": body_radius * 2.6}
    if kind == "top":
        radius = rng.uniform(0.025, 0.035)
        z = np.array([0.0, 0.003, radius * 0.9, radius * 1.1, radius * 1.15, radius * 1.9])
        r = np.array([0.002, 0.004, radius, radius, 0.004, 0.004])
        return _revolve_profile(r, z), {"kind": kind, "diameter": 2 * radius}
    radius, height = rng.uniform(0.03, 0.045), rng.uniform(0.06, 0.1)
    return Manifold.cylinder(height, radius, 0.006, SEGMENTS), {"kind": kind, "height": height}


def remote(rng: np.random.Generator, variant: int) -> tuple[Manifold, dict]:
    length = rng.uniform(0.14, 0.21)
    width = rng.uniform(0.038, 0.055)
    thickness = rng.uniform(0.016, 0.025)
    body = _rounded_box((width, length, thickness), width * rng.uniform(0.15, 0.4)).translate(
        (0, 0, thickness / 2)
    )
    columns, rows = 3, int(rng.integers(4, 7))
    buttons = [
        Manifold.cylinder(0.002, 0.0035, 0.0035, SMALL_SEGMENTS).translate(
            ((i - 1) * width * 0.27, length * (0.1 - 0.1 * j), thickness - 0.0005)
        )
        for i in range(columns)
        for j in range(rows)
    ]
    power = Manifold.cylinder(0.002, 0.005, 0.005, SMALL_SEGMENTS).translate(
        (0, length * 0.35, thickness - 0.0005)
    )
    return _union([body, power] + buttons), {
        "size": [width, length, thickness],
        "buttons": columns * rows + 1,
    }


def flashlight(rng: np.random.Generator, variant: int) -> tuple[Manifold, dict]:
    length = rng.uniform(0.12, 0.22)
    radius = rng.uniform(0.011, 0.018)
    head_radius = radius * rng.uniform(1.2, 1.8)
    head_length = rng.uniform(0.03, 0.05)
    x = np.linspace(0.0, length, 40)
    s = _smooth_step((x - (length - head_length)) / (head_length * 0.6))
    r = radius * (1 - s) + head_radius * s
    r[0] = radius * 0.85
    r[-1] = head_radius * 0.97
    body = _revolve_profile(r, x).rotate((0.0, 90.0, 0.0))
    button = Manifold.cylinder(0.004, 0.004, 0.0035, SMALL_SEGMENTS).translate(
        (length * 0.55, 0, radius - 0.001)
    )
    return (body + button).translate((0, 0, head_radius)), {
        "length": length,
        "diameter": 2 * radius,
        "head_diameter": 2 * head_radius,
    }


def wine_glass(rng: np.random.Generator, variant: int) -> tuple[Manifold, dict]:
    foot = rng.uniform(0.03, 0.04)
    stem_height = rng.uniform(0.05, 0.085)
    stem = rng.uniform(0.0035, 0.005)
    bowl_radius = rng.uniform(0.03, 0.045)
    bowl_height = rng.uniform(0.07, 0.1)
    wall = 0.003
    base = _revolve_profile(
        np.array([foot, foot, stem * 2, stem, stem]),
        np.array([0.0, 0.004, 0.008, 0.015, stem_height + 0.005]),
    )

    def bowl_profile(z: np.ndarray) -> np.ndarray:
        u = np.clip((z - stem_height) / bowl_height, 0.0, 1.0)
        return (
            stem
            + (bowl_radius - stem) * np.sin(np.pi * 0.62 * u) ** 0.6 / np.sin(np.pi * 0.62) ** 0.6
        )

    outer, cavity = _vessel(bowl_profile, stem_height + bowl_height, wall, stem_height + 0.012)
    return (base + outer) - cavity, {
        "height": stem_height + bowl_height,
        "bowl_diameter": 2 * bowl_radius,
        "foot_diameter": 2 * foot,
    }


FAMILIES: dict[str, Callable[[np.random.Generator, int], tuple[Manifold, dict]]] = {
    "apple": apple,
    "fruit": fruit,
    "can": can,
    "box": box,
    "block": block,
    "bottle": bottle,
    "spray_bottle": spray_bottle,
    "mug": mug,
    "cup": cup,
    "dish": dish,
    "pitcher": pitcher,
    "teapot": teapot,
    "vase": vase,
    "camera": camera,
    "phone": phone,
    "flute": flute,
    "cutlery": cutlery,
    "hand_tool": hand_tool,
    "pen": pen,
    "ball": ball,
    "toy_brick": toy_brick,
    "toy": toy,
    "remote": remote,
    "flashlight": flashlight,
    "wine_glass": wine_glass,
}
"""Class name -> the family that builds objects of that class."""


def build(cls: str, rng: np.random.Generator, variant: int) -> tuple[Manifold, dict]:
    """Build one object of class `cls`; raises KeyError for a class with no family."""
    solid, params = FAMILIES[cls](rng, variant)
    if solid.status() != mf.Error.NoError or solid.is_empty():
        raise RuntimeError(f"family {cls!r} built an invalid solid ({solid.status()})")
    return solid, params
