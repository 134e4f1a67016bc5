"""Diversity of a set of grasps (docs/design.md §4).

- Joint diversity (GenDexGrasp): the standard deviation of each joint angle over the grasps
  (population std, ddof = 0), averaged over joints, in radians. Higher is more diverse.
- PCA diversity (DexGraspBench): the cumulative explained-variance ratio of the first 5
  principal components of the features [object-frame wrist translation (m), wrist axis-angle
  (rad), joints (rad)], centred but not rescaled. Lower is more diverse.

    >>> joint_diversity(joints)                    # rad
    >>> pca_cumulative_ratio(grasp_features(wrist, joints))
"""

from __future__ import annotations

import numpy as np
import torch

PCA_COMPONENTS = 5
"""Components whose cumulative explained variance is reported (DexGraspBench)."""


def _numpy(x) -> np.ndarray:
    return (
        x.detach().cpu().double().numpy()
        if isinstance(x, torch.Tensor)
        else np.asarray(x, dtype=np.float64)
    )


def joint_diversity(joints) -> float:
    """Mean over joints of the std (rad, ddof = 0) over grasps: joints (B, dof) -> float."""
    joints = _numpy(joints)
    if len(joints) < 2:
        return 0.0
    return float(joints.std(axis=0).mean())


def rotation_to_axis_angle(rotation) -> np.ndarray:
    """(B, 3, 3) rotation matrices -> (B, 3) axis * angle (rad), angle in [0, pi]."""
    from scipy.spatial.transform import Rotation

    return Rotation.from_matrix(_numpy(rotation)).as_rotvec()


def grasp_features(wrist, joints) -> np.ndarray:
    """[translation (3), axis-angle (3), joints (dof)] per grasp: wrist (B, 4, 4) object frame, joints (B, dof)."""
    wrist = _numpy(wrist)
    return np.concatenate(
        [wrist[:, :3, 3], rotation_to_axis_angle(wrist[:, :3, :3]), _numpy(joints)], axis=1
    )


def pca_cumulative_ratio(features, components: int = PCA_COMPONENTS) -> float:
    """Share of the variance explained by the first `components` principal components (B, F) -> [0, 1].

    With fewer grasps or features than components every component is kept (ratio 1);
    identical grasps (no variance) also give 1.
    """
    features = _numpy(features)
    if len(features) < 2:
        return 1.0
    centred = features - features.mean(axis=0)
    variance = np.linalg.svd(centred, compute_uv=False) ** 2
    total = variance.sum()
    if total <= 0:
        return 1.0
    return float(variance[:components].sum() / total)
