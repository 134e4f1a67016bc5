"""Rotation helpers for the human prior: axis-angle, quaternions and the continuous 6D form.

The 6D form (the first two columns of a rotation matrix, Zhou et al., CVPR 2019) is what the
diffusion prior predicts, because it is continuous over SO(3) and any 6 numbers map back to a
rotation by Gram–Schmidt.

    >>> R = axis_angle_matrix(torch.tensor([[0.0, 0.0, 1.5708]]))   # (1, 3, 3)
    >>> torch.allclose(matrix_from_6d(matrix_to_6d(R)), R, atol=1e-6)
    True
"""

from __future__ import annotations

import numpy as np
import torch

# The 6D form, frames and homogeneous poses are shared with the rest of sdx.
from sdx.hands.urdf import quaternion_wxyz_matrix  # noqa: F401
from sdx.transforms import frame_from_axes, homogeneous, matrix_from_6d, matrix_to_6d  # noqa: F401


def axis_angle_matrix(axis_angle: torch.Tensor) -> torch.Tensor:
    """Rodrigues' formula: (..., 3) axis·angle vectors -> (..., 3, 3) rotation matrices."""
    angle = axis_angle.norm(dim=-1, keepdim=True)
    # Near zero the axis is undefined; the small-angle series keeps gradients finite there.
    safe = torch.where(angle > 1e-8, angle, torch.ones_like(angle))
    axis = axis_angle / safe
    x, y, z = axis.unbind(-1)
    zero = torch.zeros_like(x)
    skew = torch.stack([zero, -z, y, z, zero, -x, -y, x, zero], dim=-1).reshape(
        *axis.shape[:-1], 3, 3
    )
    sin = torch.sin(angle)[..., None]
    cos = torch.cos(angle)[..., None]
    eye = torch.eye(3, dtype=axis_angle.dtype, device=axis_angle.device).expand(skew.shape)
    rotation = eye + sin * skew + (1 - cos) * (skew @ skew)
    small = (angle[..., 0] <= 1e-8)[..., None, None]
    if small.any():
        x, y, z = axis_angle.unbind(-1)
        zero = torch.zeros_like(x)
        first_order = eye + torch.stack([zero, -z, y, z, zero, -x, -y, x, zero], -1).reshape(
            skew.shape
        )
        rotation = torch.where(small, first_order, rotation)
    return rotation


def axis_rotation(axis: torch.Tensor, angle: torch.Tensor) -> torch.Tensor:
    """Rotation by `angle` (...,) rad about the fixed unit `axis` (3,) -> (..., 3, 3)."""
    return axis_angle_matrix(angle[..., None] * axis)


def matrix_to_axis_angle(rotation: np.ndarray) -> np.ndarray:
    """(..., 3, 3) rotation matrices -> (..., 3) axis·angle, in numpy (used for diversity metrics)."""
    from scipy.spatial.transform import Rotation

    flat = rotation.reshape(-1, 3, 3)
    return Rotation.from_matrix(flat).as_rotvec().reshape(*rotation.shape[:-2], 3)
