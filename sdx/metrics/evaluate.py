"""Every per-candidate metric of a grasp batch at its grasp keyframe, from a `Hand` and an object.

This is the one place the plain-tensor metrics meet the hand and object classes:

    >>> records = evaluate_grasps(hand, obj, joints, wrist)      # dict of (B,) numpy arrays
    >>> evaluate_batch(hand, obj, batch)                          # same, stored in batch.records

What is computed for each candidate (definitions in docs/design.md §4 and the metric modules):

| record | unit | definition |
|---|---|---|
| penetration_mm | mm | max of hand_into_object_mm and object_into_hand_mm |
| hand_into_object_mm | mm | deepest hand surface sample inside the object (-sdf_object) |
| object_into_hand_mm | mm | deepest object surface sample inside the hand (-sdf_hand) |
| self_penetration_mm | mm | `Hand.self_penetration`: surface samples of a link inside a non-adjacent link |
| penetration_link | str | link holding the deepest point of penetration_mm ("" when it is 0) |
| table_penetration_mm | mm | deepest point of any hand collision primitive below the object's support plane (exact; only for objects with one) |
| contact_count | - | contact candidates with abs(sdf) <= 2 mm |
| fingertip_contacts | - | distinct fingertip links with a candidate in contact |
| contact_success | bool | fingertip_contacts >= 3 ("Contact %") |
| finger_distance_mm.<finger> | mm | smallest abs(sdf) over the finger's candidates |
| fc_contacts | - | contacts Q_FC uses: one per link with candidates within 5 mm (averaged) |
| force_closure_q1 | - | exact Ferrari–Canny Q1, mu = 0.5, 8-edge cones |
| fc_success | bool | force_closure_q1 > 0 |
| fc_reason | str | why Q1 is 0 ("no_closure", "too_few_contacts", ...) or "closure" |
| qp_residual_max | - | max over +-x +-y +-z of min_f abs(G f + w)^2 |
| dexgraspnet_e_fc | - | DexGraspNet E_fc at the Q_FC contacts |
| dexgraspnet_e_dis | m | E_dis: per Q_FC link, the mean abs(sdf) of its candidates within 5 mm, summed |
| dexgraspnet_e_pen | m | E_pen: sum over object samples of max(0, -sdf_hand) |
| dexgraspnet_e_joints | rad | E_joints: joint-limit violation |
| dfc | - | abs(G c) of the Q_FC contacts (MultiDex) |

(DexGraspNet's E_spen needs the optimizer's own penetration keypoints and is left to the
generator; self_penetration_mm measures the same thing on the collision geometry.)

Choices made here: contact candidates are projected onto the surface along the SDF gradient
before Q_FC (p - d grad), with the outward normal the normalised gradient; torques are taken
about the object's centre of mass (its mesh's, when it has one), so Q1 depends on the grasp,
not on where the object frame's origin happens to be. The grasp-matrix energies (E_fc, dfc)
use contact positions relative to the same centre.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import torch

from sdx.metrics.contacts import (
    CONTACT_THRESHOLD,
    REQUIRED_FINGERTIP_CONTACTS,
    contact_mask,
    finger_contact_distance,
    fingertip_contact_count,
)
from sdx.metrics.diversity import grasp_features, joint_diversity, pca_cumulative_ratio
from sdx.metrics.energy import force_closure_energy, joint_limit_energy, penetration_energy
from sdx.metrics.force_closure import force_closure_q1
from sdx.metrics.penetration import deepest_penetration, depth_from_distances, penetration_link
from sdx.metrics.qp import QPSettings, force_closure_qp
from sdx.metrics.wrenches import (
    DEFAULT_CONTACT_DISTANCE,
    DEFAULT_FRICTION,
    DEFAULT_NUM_EDGES,
    grasp_contacts,
)
from sdx.objects.support import depth_below, support_plane_of


@dataclass(frozen=True)
class EvaluationConfig:
    """Parameters of `evaluate_grasps` (docs/design.md §4 values by default)."""

    contact_threshold: float = CONTACT_THRESHOLD
    """A candidate is in contact when abs(sdf) <= this (m)."""
    force_closure_distance: float = DEFAULT_CONTACT_DISTANCE
    """Candidates within this (m) of the surface take part in Q_FC."""
    friction: float = DEFAULT_FRICTION
    """Friction coefficient mu of Q_FC and the QP residual."""
    num_edges: int = DEFAULT_NUM_EDGES
    """Edges of the linearised friction cones."""
    required_fingertip_contacts: int = REQUIRED_FINGERTIP_CONTACTS
    """Fingertip contacts a grasp needs to count towards "Contact %"."""
    qp_residual: bool = True
    """Also solve the QP residual form (the slowest metric); Q1 > 0 grasps are skipped, exactly."""
    qp_settings: QPSettings = field(default_factory=QPSettings)
    """Solver settings of the QP residual."""
    chunk: int = 128
    """Candidates per chunk when evaluating the hand's distance at object samples (memory bound)."""


def _object_centre(obj, dtype) -> torch.Tensor:
    mesh = getattr(obj, "mesh", None)
    centre = getattr(mesh, "center_mass", None) if mesh is not None else None
    if centre is None:
        centre = np.zeros(3)
    return torch.as_tensor(np.asarray(centre, dtype=np.float64), dtype=dtype)


def evaluate_grasps(
    hand,
    obj,
    joints: torch.Tensor,
    wrist: torch.Tensor,
    config: EvaluationConfig = EvaluationConfig(),
) -> dict[str, np.ndarray]:
    """All per-candidate metrics at the grasp keyframe.

    Args:
        hand: a `sdx.hands.Hand`.
        obj: a `GraspObject` (or anything with `sdf(points) -> (distance, gradient)`,
            `surface_points` (N, 3) and optionally `mesh.center_mass`).
        joints: (B, dof) joint values (rad).
        wrist: (B, 4, 4) palm poses in the object frame.
        config: thresholds and solver settings.

    Returns:
        record name -> numpy array of length B (see the module docstring for the table).
    """
    with torch.no_grad():
        state = hand.forward_kinematics(joints.to(hand.dtype), wrist.to(hand.dtype))
        batch = state.batch_size
        records: dict[str, np.ndarray] = {}

        # Penetration both ways, and of the hand into itself (chunked: the hand's distance
        # to N object samples holds B x N x primitives values).
        object_at_hand = obj.sdf(state.surface_points)[0]
        into_object = depth_from_distances(object_at_hand)
        object_points = torch.as_tensor(obj.surface_points).to(hand.dtype)
        hand_at_object, nearest_primitive, self_depth = [], [], []
        for start in range(0, batch, config.chunk):
            part = _sub_state(hand, state, start, config.chunk)
            distance, primitive = hand.closest_primitive(
                part, object_points.expand(part.batch_size, *object_points.shape)
            )
            hand_at_object.append(distance)
            nearest_primitive.append(primitive)
            self_depth.append(hand.self_penetration(part))
        hand_at_object = torch.cat(hand_at_object).double()
        records["hand_into_object_mm"] = 1000.0 * into_object.double().numpy()
        records["object_into_hand_mm"] = 1000.0 * depth_from_distances(hand_at_object).numpy()
        records["penetration_mm"] = np.maximum(
            records["hand_into_object_mm"], records["object_into_hand_mm"]
        )
        # The link holding the deepest point, whichever way it penetrates.
        primitive_link = torch.tensor([hand.links.index(link) for link in hand.primitive_links])
        records["penetration_link"] = np.array(
            penetration_link(
                deepest_penetration(object_at_hand, hand._surface_link),
                deepest_penetration(hand_at_object, primitive_link[torch.cat(nearest_primitive)]),
                hand.links,
            ),
            dtype=str,
        )
        records["self_penetration_mm"] = 1000.0 * torch.cat(self_depth).double().numpy()
        plane = support_plane_of(obj)
        if plane is not None:
            below = depth_below(hand, state, plane).double()
            records["table_penetration_mm"] = 1000.0 * below.numpy()

        # Contacts.
        contact_points = state.contact_points
        distance, gradient = obj.sdf(contact_points)
        records["contact_count"] = contact_mask(distance, config.contact_threshold).sum(1).numpy()
        fingertips = fingertip_contact_count(
            distance, hand.contact_links, hand.fingertip_mask, config.contact_threshold
        )
        records["fingertip_contacts"] = fingertips.numpy()
        records["contact_success"] = fingertips.numpy() >= config.required_fingertip_contacts
        names, per_finger = finger_contact_distance(distance, hand.contact_fingers)
        for i, name in enumerate(names):
            records[f"finger_distance_mm.{name}"] = 1000.0 * per_finger[:, i].double().numpy()

        # Force closure on one contact per touching link, projected onto the surface.
        unit = gradient / gradient.norm(dim=-1, keepdim=True).clamp_min(1e-12)
        on_surface = contact_points - distance[..., None] * unit
        _, link_index = np.unique(np.asarray(hand.contact_links), return_inverse=True)
        fc_points, fc_normals, fc_mask = grasp_contacts(
            on_surface, unit, distance, link_index, config.force_closure_distance
        )
        centre = _object_centre(obj, torch.float64).numpy()
        origin = np.broadcast_to(centre, (batch, 3))
        records["fc_contacts"] = fc_mask.sum(1)
        q1 = force_closure_q1(
            fc_points, fc_normals, fc_mask, config.friction, config.num_edges, origin
        )
        records["force_closure_q1"] = q1.q1
        records["fc_success"] = q1.closure
        records["fc_reason"] = q1.reason
        if config.qp_residual:
            qp = force_closure_qp(
                fc_points,
                fc_normals,
                fc_mask,
                config.friction,
                config.num_edges,
                origin,
                settings=config.qp_settings,
                skip=q1.closure,
            )
            records["qp_residual_max"] = qp.worst

        # DexGraspNet terms and dfc, relative to the object's centre.
        relative = torch.as_tensor(fc_points - centre)
        normals_t, mask_t = torch.as_tensor(fc_normals), torch.as_tensor(fc_mask)
        e_fc = force_closure_energy(relative, normals_t, mask_t)
        records["dexgraspnet_e_fc"] = e_fc.numpy()
        records["dfc"] = e_fc.sqrt().numpy()
        # E_dis at the same contacts: per link, the mean abs(sdf) of the candidates Q_FC averaged.
        near = (distance.abs() <= config.force_closure_distance).double()
        member = torch.as_tensor(np.eye(fc_mask.shape[1])[link_index])  # (C, L)
        per_link = (near * distance.abs().double()) @ member / (near @ member).clamp_min(1.0)
        records["dexgraspnet_e_dis"] = per_link.sum(1).numpy()
        records["dexgraspnet_e_pen"] = penetration_energy(hand_at_object).numpy()
        records["dexgraspnet_e_joints"] = (
            joint_limit_energy(joints.to(hand.dtype), hand.lower, hand.upper).double().numpy()
        )
    return records


def _sub_state(hand, state, start: int, chunk: int):
    """The hand state of candidates [start, start + chunk) (the same link poses, sliced)."""
    if start == 0 and chunk >= state.batch_size:
        return state
    stop = min(start + chunk, state.batch_size)
    return type(state)(hand, state.link_matrices[start:stop], state.joints[start:stop])


def evaluate_batch(
    hand, obj, batch, config: EvaluationConfig = EvaluationConfig()
) -> dict[str, np.ndarray]:
    """`evaluate_grasps` at a `GraspBatch`'s grasp keyframe, stored in `batch.records` too."""
    records = evaluate_grasps(hand, obj, batch.grasp_joints, batch.grasp_wrist, config)
    for name, values in records.items():
        batch.set_record(name, values)
    batch.meta.setdefault("metrics", {}).update(
        batch_diversity(batch.grasp_wrist, batch.grasp_joints)
    )
    return records


def batch_diversity(wrist: torch.Tensor, joints: torch.Tensor) -> dict[str, float]:
    """Set-level diversity: joint std (rad, GenDexGrasp) and PCA-5 cumulative ratio (DexGraspBench)."""
    return {
        "joint_std_rad": joint_diversity(joints),
        "pca5_cumulative_ratio": pca_cumulative_ratio(grasp_features(wrist, joints)),
    }


TABLE_CAPTION = (
    "Pen. = deepest hand/object interpenetration at the grasp keyframe (mm); Contact % = share of "
    "candidates with >= 3 fingertip links within 2 mm of the surface; FC = share with Q1 > 0 (exact "
    "Ferrari-Canny Q1, mu = 0.5, 8-edge cones, torques about the object's centre of mass divided by "
    "the contacts' mean distance from their centroid); QP = max over +-x +-y +-z of "
    "min_f |G f + w|^2, 0 when every force is resisted."
)
"""Caption stating the rules behind the summary figures (docs/design.md asks tables to say them)."""


def summarize(
    records: dict[str, np.ndarray], diversity: dict[str, float] | None = None
) -> dict[str, float]:
    """Batch-level figures from `evaluate_grasps` records (rates as fractions, depths in mm)."""
    count = len(records["penetration_mm"])
    out: dict[str, float] = {"candidates": count}
    if count == 0:
        return out
    pen = records["penetration_mm"]
    closure = records["fc_success"].astype(bool)
    out.update(
        {
            "penetration_mean_mm": float(pen.mean()),
            "penetration_max_mm": float(pen.max()),
            "penetration_over_1mm": int((pen > 1.0).sum()),
            "hand_into_object_mean_mm": float(records["hand_into_object_mm"].mean()),
            "object_into_hand_mean_mm": float(records["object_into_hand_mm"].mean()),
            "self_penetration_mean_mm": float(records["self_penetration_mm"].mean()),
            "self_penetration_max_mm": float(records["self_penetration_mm"].max()),
            "contact_rate": float(records["contact_success"].mean()),
            "contact_count_mean": float(records["contact_count"].mean()),
            "fingertip_contacts_mean": float(records["fingertip_contacts"].mean()),
            "fc_rate": float(closure.mean()),
            "q1_mean": float(records["force_closure_q1"].mean()),
            "q1_mean_in_closure": float(records["force_closure_q1"][closure].mean())
            if closure.any()
            else 0.0,
            "dexgraspnet_e_fc_mean": float(records["dexgraspnet_e_fc"].mean()),
            "dexgraspnet_e_dis_mean": float(records["dexgraspnet_e_dis"].mean()),
            "dexgraspnet_e_pen_mean": float(records["dexgraspnet_e_pen"].mean()),
            "dexgraspnet_e_joints_mean": float(records["dexgraspnet_e_joints"].mean()),
            "dfc_mean": float(records["dfc"].mean()),
        }
    )
    if "qp_residual_max" in records:
        out["qp_residual_max_mean"] = float(records["qp_residual_max"].mean())
        out["qp_resists_all_rate"] = float((records["qp_residual_max"] <= 1e-6).mean())
    for name, values in records.items():
        if name.startswith("finger_distance_mm."):
            out[f"{name.split('.', 1)[1]}_distance_mean_mm"] = float(values.mean())
    if "penetration_link" in records:
        deep = records["penetration_link"][pen > 1.0]
        for link, n in zip(*np.unique(deep, return_counts=True), strict=True):
            out[f"penetration_over_1mm.{link}"] = int(n)
    reasons, counts = np.unique(records["fc_reason"], return_counts=True)
    for reason, n in zip(reasons, counts, strict=True):
        out[f"fc_reason.{reason}"] = int(n)
    if diversity:
        out.update(diversity)
    return out
