"""Batched rigid-transform helpers shared across sdx (hands, grasps, arm, human prior, simulators).

All functions take and return torch tensors with the batch dimension first; rotations are
(B, 3, 3) matrices, poses (B, 4, 4) homogeneous matrices, quaternions (B, 4) in (w, x, y, z) order,
6D rotations (B, 6) the first two columns of the matrix (Zhou et al. 2019).
"""

from __future__ import annotations

import torch

# URDF's numpy pose helpers live with the URDF reader (no torch there); re-exported here.
from sdx.hands.urdf import pose_matrix, rpy_matrix  # noqa: F401


def axis_angle_matrix(axis: torch.Tensor, angle: torch.Tensor) -> torch.Tensor:
    """Rotation about a unit `axis` (3,) by `angle` (B,) -> (B, 3, 3) (Rodrigues)."""
    x, y, z = axis.unbind(-1)
    c, s = torch.cos(angle), torch.sin(angle)
    t = 1.0 - c
    return torch.stack(
        [
            torch.stack([t * x * x + c, t * x * y - s * z, t * x * z + s * y], -1),
            torch.stack([t * x * y + s * z, t * y * y + c, t * y * z - s * x], -1),
            torch.stack([t * x * z - s * y, t * y * z + s * x, t * z * z + c], -1),
        ],
        -2,
    )


def matrix_to_quaternion(rotation: torch.Tensor) -> torch.Tensor:
    """(B, 3, 3) rotation matrices -> (B, 4) unit quaternions (w, x, y, z) with w >= 0.

    Uses the largest of the four diagonal-based candidates, so it is stable near 180 degrees.
    """
    m = rotation
    trace = m[..., 0, 0] + m[..., 1, 1] + m[..., 2, 2]
    candidates = torch.stack(
        [
            torch.stack(
                [
                    1 + trace,
                    m[..., 2, 1] - m[..., 1, 2],
                    m[..., 0, 2] - m[..., 2, 0],
                    m[..., 1, 0] - m[..., 0, 1],
                ],
                -1,
            ),
            torch.stack(
                [
                    m[..., 2, 1] - m[..., 1, 2],
                    1 + m[..., 0, 0] - m[..., 1, 1] - m[..., 2, 2],
                    m[..., 0, 1] + m[..., 1, 0],
                    m[..., 0, 2] + m[..., 2, 0],
                ],
                -1,
            ),
            torch.stack(
                [
                    m[..., 0, 2] - m[..., 2, 0],
                    m[..., 0, 1] + m[..., 1, 0],
                    1 - m[..., 0, 0] + m[..., 1, 1] - m[..., 2, 2],
                    m[..., 1, 2] + m[..., 2, 1],
                ],
                -1,
            ),
            torch.stack(
                [
                    m[..., 1, 0] - m[..., 0, 1],
                    m[..., 0, 2] + m[..., 2, 0],
                    m[..., 1, 2] + m[..., 2, 1],
                    1 - m[..., 0, 0] - m[..., 1, 1] + m[..., 2, 2],
                ],
                -1,
            ),
        ],
        -2,
    )  # (B, 4, 4): row k is 4 q_k q (unnormalised) for the k-th largest-component choice
    diagonal = torch.stack(
        [
            1 + trace,
            1 + m[..., 0, 0] - m[..., 1, 1] - m[..., 2, 2],
            1 - m[..., 0, 0] + m[..., 1, 1] - m[..., 2, 2],
            1 - m[..., 0, 0] - m[..., 1, 1] + m[..., 2, 2],
        ],
        -1,
    )
    best = diagonal.argmax(-1)
    quaternion = torch.gather(
        candidates, -2, best[..., None, None].expand(*best.shape, 1, 4)
    ).squeeze(-2)
    quaternion = quaternion / quaternion.norm(dim=-1, keepdim=True)
    return quaternion * torch.where(quaternion[..., :1] < 0, -1.0, 1.0)


def quaternion_to_matrix(quaternion: torch.Tensor) -> torch.Tensor:
    """(B, 4) quaternions (w, x, y, z) -> (B, 3, 3) rotation matrices."""
    w, x, y, z = (quaternion / quaternion.norm(dim=-1, keepdim=True)).unbind(-1)
    return torch.stack(
        [
            torch.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
            torch.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
            torch.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1),
        ],
        -2,
    )


def rotation_log(rotation: torch.Tensor) -> torch.Tensor:
    """(B, 3, 3) rotations -> (B, 3) rotation vectors (axis * angle, angle in [0, pi])."""
    quaternion = matrix_to_quaternion(rotation)
    vector = quaternion[..., 1:]
    sine = vector.norm(dim=-1, keepdim=True)
    angle = 2.0 * torch.atan2(sine, quaternion[..., :1])
    # angle / sine -> 2 as the rotation vanishes; avoid 0/0 there.
    scale = torch.where(sine > 1e-9, angle / sine.clamp_min(1e-12), torch.full_like(sine, 2.0))
    return vector * scale


def rotation_exp(vector: torch.Tensor) -> torch.Tensor:
    """(B, 3) rotation vectors -> (B, 3, 3) rotations."""
    angle = vector.norm(dim=-1)
    axis = vector / angle.clamp_min(1e-12)[..., None]
    half = 0.5 * angle
    quaternion = torch.cat([torch.cos(half)[..., None], axis * torch.sin(half)[..., None]], -1)
    return quaternion_to_matrix(quaternion)


def rotation_angle_between(a: torch.Tensor, b: torch.Tensor) -> torch.Tensor:
    """Geodesic angle (rad) between rotations a and b, both (B, 3, 3) -> (B,)."""
    return rotation_log(a @ b.transpose(-1, -2)).norm(dim=-1)


def interpolate_poses(
    start: torch.Tensor, end: torch.Tensor, fractions: torch.Tensor
) -> torch.Tensor:
    """Poses between `start` and `end` (B, 4, 4): straight-line translation, geodesic rotation.

    fractions (S,) in [0, 1] -> (B, S, 4, 4).
    """
    relative = rotation_log(end[:, :3, :3] @ start[:, :3, :3].transpose(-1, -2))  # (B, 3)
    steps = fractions.to(start)[None, :, None] * relative[:, None, :]  # (B, S, 3)
    batch, count = start.shape[0], fractions.shape[0]
    rotation = (
        rotation_exp(steps.reshape(-1, 3)).reshape(batch, count, 3, 3) @ start[:, None, :3, :3]
    )
    translation = start[:, None, :3, 3] + fractions.to(start)[None, :, None] * (
        end[:, None, :3, 3] - start[:, None, :3, 3]
    )
    poses = torch.zeros(batch, count, 4, 4, dtype=start.dtype, device=start.device)
    poses[..., :3, :3] = rotation
    poses[..., :3, 3] = translation
    poses[..., 3, 3] = 1.0
    return poses


def invert_pose(pose: torch.Tensor) -> torch.Tensor:
    """Inverse of rigid transforms (..., 4, 4)."""
    inverse = torch.zeros_like(pose)
    rotation_t = pose[..., :3, :3].transpose(-1, -2)
    inverse[..., :3, :3] = rotation_t
    inverse[..., :3, 3] = -(rotation_t @ pose[..., :3, 3:4]).squeeze(-1)
    inverse[..., 3, 3] = 1.0
    return inverse


def matrix_to_6d(rotation: torch.Tensor) -> torch.Tensor:
    """(..., 3, 3) -> (..., 6): the first two columns, column-major (x axis, then y axis)."""
    return torch.cat([rotation[..., :, 0], rotation[..., :, 1]], dim=-1)


def matrix_from_6d(six: torch.Tensor) -> torch.Tensor:
    """(..., 6) -> (..., 3, 3) by Gram–Schmidt on the two columns; the third is their cross product."""
    a, b = six[..., :3], six[..., 3:]
    x = torch.nn.functional.normalize(a, dim=-1)
    y = b - (x * b).sum(-1, keepdim=True) * x
    # Parallel columns leave y undefined; any unit vector perpendicular to x then completes the frame.
    helper = torch.eye(3, dtype=six.dtype, device=six.device)[x.abs().argmin(-1)]
    fallback = torch.cross(x, helper, dim=-1)
    degenerate = y.norm(dim=-1, keepdim=True) < 1e-6 * b.norm(dim=-1, keepdim=True).clamp(min=1e-12)
    y = torch.nn.functional.normalize(torch.where(degenerate, fallback, y), dim=-1)
    z = torch.cross(x, y, dim=-1)
    return torch.stack([x, y, z], dim=-1)


def frame_from_axes(x_axis: torch.Tensor, z_axis: torch.Tensor) -> torch.Tensor:
    """Right-handed rotation (..., 3, 3) with the given z axis and x axis projected orthogonal to it."""
    z = torch.nn.functional.normalize(z_axis, dim=-1)
    x = x_axis - (x_axis * z).sum(-1, keepdim=True) * z
    x = torch.nn.functional.normalize(x, dim=-1)
    y = torch.cross(z, x, dim=-1)
    return torch.stack([x, y, z], dim=-1)


def homogeneous(rotation: torch.Tensor, translation: torch.Tensor) -> torch.Tensor:
    """(..., 3, 3) and (..., 3) -> (..., 4, 4)."""
    pose = torch.zeros(*rotation.shape[:-2], 4, 4, dtype=rotation.dtype, device=rotation.device)
    pose[..., :3, :3] = rotation
    pose[..., :3, 3] = translation
    pose[..., 3, 3] = 1.0
    return pose
