"""How good is a prior: penetration, agreement with the proposals, diversity, on seen and held-out classes.

Per object, `n` samples are drawn from the prior and compared with `proposals` synthetic pre-grasps
of the same object (a seed the training data did not use):

- keypoint penetration: share of samples with at least one keypoint inside the object (SDF < 0),
  and the mean of the deepest keypoint depth (mm) over those that penetrate;
- tissue penetration: share of samples whose collision spheres (the hand's soft tissue) go more than
  2 mm into the object; below table: share whose tissue reaches more than 5 mm under z = 0, the
  table the object stands on;
- approach agreement: angle from each sample's approach to the closest proposal approach (mean,
  median, share within 30°), and coverage: angle from each proposal to the closest sample;
- wrist agreement: distance from each sample's palm centre to the closest proposal's (mm);
- diversity: joint-angle standard deviation (rad, mean over joints; GenDexGrasp), translation
  standard deviation (mm), mean pairwise approach angle (deg), and the cumulative explained-variance
  ratio of the first 5 principal components of [translation, axis-angle, joints] (DexGraspBench;
  lower is more diverse);
- plausibility: share of samples `HumanHand.plausibility` accepts.

The same numbers are computed for a second, independent draw of synthetic proposals (seed
`proposal_seed + 1`) against the first (`reference`: what the source itself scores, since 32 hands
cover an object only sparsely), and the approach error of uniformly random directions
(`random_approach_error_deg_mean`), so the prior's numbers have a scale.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import torch

from sdx.human.hand import HumanHand
from sdx.human.rotations import matrix_to_axis_angle
from sdx.human.synthetic import SyntheticConfig, synthesize_pregrasps


@dataclass(frozen=True)
class ObjectScores:
    """Scores of one set of hands (prior samples or proposals) on one object."""

    object_id: str
    object_class: str
    values: dict[str, float]


def _angles_deg(cosines: torch.Tensor) -> torch.Tensor:
    return torch.rad2deg(torch.arccos(cosines.clamp(-1, 1)))


def pca_explained_ratio(features: np.ndarray, components: int = 5) -> float:
    """Cumulative explained-variance ratio of the first `components` principal components (N, D)."""
    if features.shape[0] < 2:
        return 1.0
    centered = features - features.mean(0)
    singular = np.linalg.svd(centered, compute_uv=False)
    variance = singular**2
    total = variance.sum()
    return float(variance[:components].sum() / total) if total > 0 else 1.0


def hand_scores(
    obj: Any,
    wrist: torch.Tensor,
    angles: torch.Tensor,
    reference_wrist: torch.Tensor,
    hand: HumanHand,
) -> dict[str, float]:
    """Scores of hands (wrist (n, 4, 4), angles (n, 20)) on `obj` against reference hands (m, 4, 4)."""
    keypoints = hand.keypoints(wrist, angles)
    n = keypoints.shape[0]
    distance, _ = obj.sdf(keypoints.reshape(-1, 3))
    distance = distance.reshape(n, 21)
    inside = distance < 0
    depth = (-distance).clamp(min=0).amax(1)
    centres, radii, _ = hand.collision_spheres(keypoints)
    sphere_distance, _ = obj.sdf(centres.reshape(-1, 3))
    tissue = (sphere_distance.reshape(n, -1) - radii).amin(1)

    approach = hand.approach(wrist)
    reference_approach = hand.approach(reference_wrist)
    cosines = approach @ reference_approach.T
    nearest = _angles_deg(cosines.amax(1))
    coverage = _angles_deg(cosines.amax(0))
    palm = hand.palm_center(wrist)
    reference_palm = hand.palm_center(reference_wrist)
    palm_gap = torch.cdist(palm, reference_palm).amin(1)

    pairwise = _angles_deg(approach @ approach.T)
    off_diagonal = pairwise[~torch.eye(n, dtype=torch.bool)]
    features = np.concatenate(
        [
            wrist[:, :3, 3].numpy(),
            matrix_to_axis_angle(wrist[:, :3, :3].double().numpy()),
            angles.numpy(),
        ],
        axis=1,
    )
    return {
        "keypoint_penetration_share": float(inside.any(1).float().mean()),
        "keypoint_penetration_depth_mm": float(depth[inside.any(1)].mean() * 1000)
        if bool(inside.any())
        else 0.0,
        "tissue_penetration_share": float((tissue < -0.002).float().mean()),
        # The object stands on a table at z = 0: hands reaching more than 5 mm under it.
        "below_table_share": float(((centres[..., 2] - radii).amin(1) < -0.005).float().mean()),
        "approach_error_deg_mean": float(nearest.mean()),
        "approach_error_deg_median": float(nearest.median()),
        "approach_within_30deg": float((nearest <= 30).float().mean()),
        "approach_coverage_deg_mean": float(coverage.mean()),
        "palm_gap_mm_mean": float(palm_gap.mean() * 1000),
        "joint_std_rad": float(angles.std(0).mean()),
        "translation_std_mm": float(wrist[:, :3, 3].std(0).norm() * 1000),
        "approach_pairwise_deg": float(off_diagonal.mean()) if off_diagonal.numel() else 0.0,
        "pca5_explained": pca_explained_ratio(features),
        "plausible_share": float(hand.plausibility(angles, keypoints).plausible.float().mean()),
    }


def random_approach_error(reference: torch.Tensor, n: int, seed: int) -> float:
    """Mean angle (deg) from n uniformly random unit directions to the closest of reference (m, 3)."""
    generator = torch.Generator().manual_seed(seed)
    directions = torch.nn.functional.normalize(torch.randn(n, 3, generator=generator), dim=1)
    return float(_angles_deg((directions @ reference.T).amax(1)).mean())


def evaluate_prior(
    prior: Any,
    objects: list[Any],
    held_out_classes: tuple[str, ...],
    n: int = 32,
    seed: int = 0,
    proposals: int = 32,
    proposal_seed: int = 1000,
    synthetic: SyntheticConfig | None = None,
) -> dict[str, Any]:
    """Score `prior` on `objects`, split into seen and held-out classes; returns a JSON-ready dict."""
    hand = prior.hand
    rows = []
    for obj in objects:
        reference = synthesize_pregrasps(
            obj, proposals, seed=proposal_seed, config=synthetic, hand=hand
        )
        if len(reference) < 2:
            continue
        sample = prior.sample(obj, n, seed=seed)
        scores = hand_scores(obj, sample.wrist, sample.angles, reference.wrist, hand)
        # A second, independent draw of the synthetic source scored the same way: how close the
        # proposals come to themselves (32 hands cover an object only sparsely).
        second = synthesize_pregrasps(
            obj, proposals, seed=proposal_seed + 1, config=synthetic, hand=hand
        )
        if len(second) < 2:
            continue
        own = hand_scores(obj, second.wrist, second.angles, reference.wrist, hand)
        scores["random_approach_error_deg_mean"] = random_approach_error(
            reference.approach, n, seed
        )
        rows.append(
            {
                "object_id": obj.id,
                "object_class": obj.cls,
                "split": "held_out" if obj.cls in held_out_classes else "seen",
                "prior": scores,
                "reference": own,
            }
        )
    summary: dict[str, Any] = {}
    for split in ("seen", "held_out"):
        chosen = [r for r in rows if r["split"] == split]
        if not chosen:
            continue
        summary[split] = {
            "objects": len(chosen),
            "classes": sorted({r["object_class"] for r in chosen}),
            "prior": _mean_of([r["prior"] for r in chosen]),
            "reference": _mean_of([r["reference"] for r in chosen]),
        }
    return {
        "samples_per_object": n,
        "seed": seed,
        "proposals_per_object": proposals,
        "proposal_seed": proposal_seed,
        "held_out_classes": list(held_out_classes),
        "summary": summary,
        "objects": rows,
    }


def _mean_of(dicts: list[dict[str, float]]) -> dict[str, float]:
    keys = dicts[0].keys()
    return {k: float(np.mean([d[k] for d in dicts if not math.isnan(d[k])])) for k in keys}


__all__ = ["evaluate_prior", "hand_scores", "pca_explained_ratio", "random_approach_error"]
