"""Grasp metrics: penetration, contacts, force closure (exact Q1 and QP form), energies, diversity.

Every table compares methods through these functions, so each one states its definition,
units and parameters (docs/design.md §4) in its docstring. They work on plain tensors and arrays —
contact points (B, C, 3), outward object normals (B, C, 3), validity masks (B, C), signed
distances as values or callables — so they do not depend on the hand or object classes;
`sdx.metrics.evaluate.evaluate_grasps` wires them to a `Hand` and an object.

    >>> from sdx.metrics import force_closure_q1, force_closure_qp
    >>> force_closure_q1(points, normals, mask).q1        # (B,) exact Ferrari–Canny Q1
    >>> force_closure_qp(points, normals, mask).residual  # (B, 6) QP residuals

Torch is used where a metric must be differentiable (energies, contact map, QP surrogate),
numpy/scipy/proxsuite where it need not (Q1, the QP residuals, diversity).
"""

from __future__ import annotations

from sdx.metrics.contacts import (
    CONTACT_THRESHOLD,
    contact_mask,
    contact_rate,
    finger_contact_distance,
    fingertip_contact_count,
)
from sdx.metrics.diversity import grasp_features, joint_diversity, pca_cumulative_ratio
from sdx.metrics.energy import DexGraspNetWeights, dexgraspnet_energy, force_closure_energy
from sdx.metrics.force_closure import ForceClosureResult, force_closure_q1, q1_from_wrenches
from sdx.metrics.multidex import contact_map, dfc
from sdx.metrics.penetration import (
    hand_into_object_depth,
    object_into_hand_depth,
    penetration_depth,
    penetration_summary,
    sphere_self_penetration,
)
from sdx.metrics.qp import (
    ForceClosureQPResult,
    QPSettings,
    force_closure_qp,
    force_closure_qp_loss,
    qp_residual_from_wrenches,
)
from sdx.metrics.wrenches import characteristic_length, grasp_contacts, primitive_wrenches

__all__ = [
    "CONTACT_THRESHOLD",
    "DexGraspNetWeights",
    "ForceClosureQPResult",
    "ForceClosureResult",
    "QPSettings",
    "characteristic_length",
    "contact_map",
    "contact_mask",
    "contact_rate",
    "dexgraspnet_energy",
    "dfc",
    "finger_contact_distance",
    "fingertip_contact_count",
    "force_closure_energy",
    "force_closure_q1",
    "force_closure_qp",
    "force_closure_qp_loss",
    "grasp_contacts",
    "grasp_features",
    "hand_into_object_depth",
    "joint_diversity",
    "object_into_hand_depth",
    "pca_cumulative_ratio",
    "penetration_depth",
    "penetration_summary",
    "primitive_wrenches",
    "q1_from_wrenches",
    "qp_residual_from_wrenches",
    "sphere_self_penetration",
]
