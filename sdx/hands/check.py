"""Conformance check for a hand plugin: what `sdx hands check` runs and third parties can run in CI.

>>> from sdx.hands.check import check_hand
>>> report = check_hand("./my_hand/hand.yaml")
>>> report.passed, [c.name for c in report.failures]
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import torch

from sdx.errors import UserError

SELF_COLLISION_TOLERANCE = 0.5e-3
"""m: deeper self-penetration than this at the open preset fails the check."""
CONTACT_SURFACE_TOLERANCE = 1e-3
"""m: a contact candidate must lie this close to its link's collision surface."""
RANDOM_CONFIGURATIONS = 256
FK_TOLERANCE = 1e-6
"""Largest difference allowed between an entry of a link pose (4 x 4: rotation and metres) from
sdx's forward kinematics and yourdfpy's."""
FK_CONFIGURATIONS = 8


@dataclass(frozen=True)
class CheckResult:
    name: str
    passed: bool
    detail: str


@dataclass
class HandReport:
    hand: str
    source: str
    results: list[CheckResult] = field(default_factory=list)

    @property
    def passed(self) -> bool:
        return all(r.passed for r in self.results)

    @property
    def failures(self) -> list[CheckResult]:
        return [r for r in self.results if not r.passed]

    def add(self, name: str, passed: bool, detail: str) -> None:
        self.results.append(CheckResult(name, bool(passed), detail))


def check_hand(name_or_path: str, seed: int = 0) -> HandReport:
    """Load a hand by plugin name or hand.yaml path and run every conformance check on it.

    Loading errors (malformed URDF, unknown keys, missing joints…) are recorded as a failed
    "loads" check rather than raised, so a report is always returned.
    """
    from sdx.hands import load_hand

    report = HandReport(hand=name_or_path, source=name_or_path)
    try:
        hand = load_hand(name_or_path, dtype=torch.float64)
    except UserError as error:
        report.add("loads", False, str(error))
        return report
    report.hand = hand.name
    report.source = hand.provenance["distribution"]
    report.add(
        "loads",
        True,
        f"{hand.config.path.name} and {hand.config.urdf_path.name} parsed; "
        f"{hand.dof} joints, {hand.actuated_dof} actuated",
    )
    _check_limits(hand, report)
    _check_axes(hand, report)
    _check_coupling_range(hand, report, seed)
    _check_contacts(hand, report)
    _check_fk_finite(hand, report, seed)
    try:
        _check_fk_reference(hand, report, seed)
    except Exception as error:  # yourdfpy's own reading failed: say so, keep the report
        report.add("FK against yourdfpy", False, f"yourdfpy could not read the URDF ({error})")
    _check_collision_model(hand, report)
    _check_self_collision(hand, report)
    return report


def _check_limits(hand, report: HandReport) -> None:
    bad = [
        f"{name} [{lo:.3f}, {hi:.3f}]"
        for name, lo, hi in zip(
            hand.joint_names, hand.lower.tolist(), hand.upper.tolist(), strict=True
        )
        if not (hi - lo > 1e-6 and hi - lo <= 2 * math.pi + 1e-6)
    ]
    report.add(
        "joint limits",
        not bad,
        "all movable joints have 0 < range ≤ 2π"
        if not bad
        else "empty or > 2π range: " + ", ".join(bad),
    )


def _check_axes(hand, report: HandReport) -> None:
    cos = float(abs(hand.config.approach @ hand.config.fingers_axis))
    report.add(
        "approach ⟂ fingers_axis",
        cos < 0.5,
        f"|cos| between approach and fingers_axis = {cos:.2f} (must be < 0.5)",
    )


def _check_coupling_range(hand, report: HandReport, seed: int) -> None:
    g = torch.Generator().manual_seed(seed)
    z = hand.actuated_lower + torch.rand(
        RANDOM_CONFIGURATIONS, hand.actuated_dof, generator=g, dtype=torch.float64
    ) * (hand.actuated_upper - hand.actuated_lower)
    corners = torch.stack([hand.actuated_lower, hand.actuated_upper])
    q = hand.joints_from_actuated(torch.cat([z, corners]))
    out = ((q < hand.lower - 1e-6) | (q > hand.upper + 1e-6)).any(dim=0)
    names = [n for n, o in zip(hand.joint_names, out.tolist(), strict=True) if o]
    report.add(
        "coupling within limits",
        not names,
        "q = A z + b stays within the URDF limits over the actuated range"
        if not names
        else "coupled joints leave their limits: " + ", ".join(names),
    )


def _check_contacts(hand, report: HandReport) -> None:
    state = hand.forward_kinematics(torch.zeros(1, hand.dof, dtype=torch.float64))
    points, normals = state.contact_points, state.contact_normals
    norm_err = float((normals.norm(dim=-1) - 1).abs().max())
    report.add("contact normals unit", norm_err < 1e-6, f"max | |n| − 1 | = {norm_err:.2e}")

    # Distance of each candidate to its own link's primitives, and the outward direction there.
    p = points.detach().clone().requires_grad_(True)
    per_prim = hand._primitive_distances(state, p)[0]  # (C, P)
    own = torch.tensor([[pl == cl for pl in hand.primitive_links] for cl in hand.contact_links])
    dist = per_prim.masked_fill(~own, float("inf")).min(dim=-1).values
    (grad,) = torch.autograd.grad(dist.sum(), p)
    off = dist.abs().detach()
    outward = (grad[0] * normals[0]).sum(-1)
    bad_off = [
        f"{hand.contact_links[i]}#{i} ({1000 * float(off[i]):.1f} mm)"
        for i in range(len(off))
        if off[i] > CONTACT_SURFACE_TOLERANCE
    ]
    bad_dir = [f"{hand.contact_links[i]}#{i}" for i in range(len(off)) if outward[i] < 0.5]
    report.add(
        "contacts on the surface",
        not bad_off,
        f"{len(off)} candidates within {1000 * CONTACT_SURFACE_TOLERANCE:.0f} mm of their link's primitives"
        if not bad_off
        else "off the surface: " + ", ".join(bad_off[:6]),
    )
    report.add(
        "contact normals outward",
        not bad_dir,
        "every normal points out of its link's geometry"
        if not bad_dir
        else "normals pointing inward or sideways: " + ", ".join(bad_dir[:6]),
    )
    tips = int(hand.fingertip_mask.sum())
    report.add("fingertip contacts", tips > 0, f"{tips} candidates on fingertip links")


def _check_fk_finite(hand, report: HandReport, seed: int) -> None:
    g = torch.Generator().manual_seed(seed + 1)
    z = hand.actuated_lower + torch.rand(
        RANDOM_CONFIGURATIONS, hand.actuated_dof, generator=g, dtype=torch.float64
    ) * (hand.actuated_upper - hand.actuated_lower)
    state = hand.forward_kinematics(hand.joints_from_actuated(z))
    parts = {
        "link poses": state.link_matrices,
        "contacts": state.contact_points,
        "keypoints": state.keypoints,
    }
    bad = [name for name, t in parts.items() if not torch.isfinite(t).all()]
    report.add(
        "FK finite",
        not bad,
        f"finite at {RANDOM_CONFIGURATIONS} random configurations"
        if not bad
        else "non-finite " + ", ".join(bad),
    )
    report.add(
        "keypoints",
        True,
        f"{len(hand.keypoint_names)} of 21 mapped"
        + ("" if hand.keypoint_names else " (none: human-prior methods will refuse this hand)"),
    )


def _check_fk_reference(hand, report: HandReport, seed: int) -> None:
    """sdx's forward kinematics against yourdfpy's, an independent URDF reader.

    This checks the joint origins and axes: yourdfpy is given every joint's value (sdx's, the
    couplings applied) with the URDF's <mimic> elements removed, since yourdfpy resolves a
    mimic of a mimic as 0 + offset. That sdx reads each mimic as its coupling is tested apart."""
    import io
    from xml.etree import ElementTree

    import numpy as np
    import yourdfpy

    robot = ElementTree.fromstring(hand.config.urdf.text.encode())
    for joint in robot.iter("joint"):
        for mimic in joint.findall("mimic"):
            joint.remove(mimic)
    text = ElementTree.tostring(robot, encoding="unicode")
    urdf = yourdfpy.URDF.load(
        io.BytesIO(text.encode()),
        build_scene_graph=True,
        load_meshes=False,
        build_collision_scene_graph=False,
        load_collision_meshes=False,
        filename_handler=lambda name: name,
    )
    g = torch.Generator().manual_seed(seed + 2)
    z = hand.actuated_lower + torch.rand(
        FK_CONFIGURATIONS, hand.actuated_dof, generator=g, dtype=torch.float64
    ) * (hand.actuated_upper - hand.actuated_lower)
    q = hand.joints_from_actuated(z)
    state = hand.forward_kinematics(q)  # palm frame
    worst = 0.0
    for row in range(FK_CONFIGURATIONS):
        urdf.update_cfg(dict(zip(hand.joint_names, q[row].tolist(), strict=True)))
        palm = urdf.get_transform(hand.config.palm_link)
        for index, link in enumerate(hand.links):
            reference = np.linalg.solve(palm, urdf.get_transform(link))
            ours = state.link_matrices[row, index].numpy()
            worst = max(worst, float(np.abs(reference - ours).max()))
    report.add(
        "FK against yourdfpy",
        worst <= FK_TOLERANCE,
        f"largest difference of a link pose over {FK_CONFIGURATIONS} random configurations "
        f"{worst:.1e} (limit {FK_TOLERANCE:.0e})",
    )


def _check_collision_model(hand, report: HandReport) -> None:
    """How the collision spheres the optimisers use cover each mesh (an informational check)."""
    from sdx.hands.meshes import COVER_TOLERANCE, mesh_geometry

    meshes = [p for p in hand.config.urdf.primitives if p.kind == "mesh"]
    kinds = sorted({p.kind for p in hand.config.urdf.primitives})
    detail = (
        f"{len(hand.config.urdf.primitives)} collision shapes ({', '.join(kinds)}), "
        f"{len(hand.sphere_radii)} collision spheres"
    )
    if meshes:
        errors: dict[str, float] = {}
        for p in meshes:
            error = 1000 * mesh_geometry(p.mesh).cover_error
            errors[p.link] = max(errors.get(p.link, 0.0), error)
        link = max(errors, key=errors.get)
        detail += (
            f"; {len(meshes)} meshes (convex hulls), sphere-cover error {max(errors.values()):.2f} mm "
            f"(worst on {link}; target {1000 * COVER_TOLERANCE:.1f} mm)"
        )
        if max(errors.values()) > 1000 * COVER_TOLERANCE + 1e-6:
            detail += "; beyond the cover, the exact hull keeps the optimisers seeing the link"
    report.add("collision model", True, detail)


def _check_self_collision(hand, report: HandReport) -> None:
    q = hand.joints_from_actuated(hand.preset("open")[None])
    depth = float(hand.self_penetration(hand.forward_kinematics(q))[0])
    report.add(
        "no self-collision at open",
        depth <= SELF_COLLISION_TOLERANCE,
        f"deepest self-penetration at the open preset {1000 * depth:.2f} mm "
        f"(limit {1000 * SELF_COLLISION_TOLERANCE:.1f} mm)",
    )
