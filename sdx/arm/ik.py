"""Batched inverse kinematics for the arm on CPU: damped least squares with random restarts.

This stands in for cuRobo (which needs a CUDA GPU): cuRobo solves IK with a parallel L-BFGS over
many seeds and checks collision against sphere-approximated links, then plans trajectories. Here
every (target, restart) pair is one row of a torch batch and is iterated with damped least squares
(Levenberg-Marquardt steps, joint limits enforced by projection after every step). There is no
trajectory optimisation: `sdx.arm.reach` chains IK solves along interpolated waypoints instead.

Example::

    arm = load_ur5e()
    solution = solve_ik(arm, targets, IKConfig(), generator=torch.Generator().manual_seed(0))
    best = solution.best()   # (B, dof), with .success (B,)
"""

from __future__ import annotations

from dataclasses import dataclass

import torch

from sdx.arm.model import ArmModel
from sdx.transforms import rotation_log


@dataclass(frozen=True)
class IKConfig:
    """Settings of the damped-least-squares solver."""

    restarts: int = 8
    """Seeds per target (count); the first seed is the arm's home configuration, the rest uniform in the limits."""
    max_iterations: int = 80
    """Iterations for a solve from the restart seeds (count)."""
    tracking_iterations: int = 25
    """Iterations for a solve seeded with a nearby solution, e.g. the previous waypoint (count)."""
    damping: float = 0.05
    """Damping lambda of (J J^T + lambda^2 I) (m, rad)."""
    max_step: float = 0.4
    """Largest joint change in one iteration (rad); keeps steps inside the linear region."""
    position_tolerance: float = 0.005
    """Position error that counts as reached (m); docs/design.md §4: 5 mm."""
    orientation_tolerance: float = 0.05
    """Orientation error that counts as reached (rad); docs/design.md §4: 0.05 rad."""
    retry_rounds: int = 2
    """Extra rounds of fresh random seeds for targets that no seed reached (count)."""


@dataclass
class IKSolution:
    """Solutions of B targets from K seeds each."""

    q: torch.Tensor
    """(B, K, dof) joint angles (rad), inside the limits."""
    position_error: torch.Tensor
    """(B, K) distance from the target position (m)."""
    orientation_error: torch.Tensor
    """(B, K) geodesic angle to the target orientation (rad)."""
    converged: torch.Tensor
    """(B, K) bool: both errors within tolerance."""

    def best(self) -> tuple[torch.Tensor, torch.Tensor]:
        """Per target the converged seed nearest the first seed's start (else the smallest error).

        Returns (q (B, dof), success (B,) bool).
        """
        score = self.position_error + 0.1 * self.orientation_error + 1e3 * (~self.converged)
        index = score.argmin(1)
        rows = torch.arange(self.q.shape[0], device=self.q.device)
        return self.q[rows, index], self.converged[rows, index]


def pose_error(current: torch.Tensor, target: torch.Tensor) -> torch.Tensor:
    """Task-space error (N, 6): target minus current position (m), rotation vector R_t R_c^T (rad)."""
    position = target[:, :3, 3] - current[:, :3, 3]
    rotation = rotation_log(target[:, :3, :3] @ current[:, :3, :3].transpose(-1, -2))
    return torch.cat([position, rotation], -1)


def random_seeds(
    arm: ArmModel, count: int, restarts: int, generator: torch.Generator | None
) -> torch.Tensor:
    """(count, restarts, dof) seeds: home first, then uniform samples inside the joint limits."""
    uniform = torch.rand(count, restarts, arm.dof, generator=generator, dtype=arm.dtype).to(
        arm.device
    )
    seeds = arm.lower + uniform * (arm.upper - arm.lower)
    seeds[:, 0] = arm.home
    return seeds


def wrap_toward(q: torch.Tensor, reference: torch.Tensor, arm: ArmModel) -> torch.Tensor:
    """Shift each angle by a multiple of 2 pi toward `reference`, where the limits allow it."""
    turns = torch.round((q - reference) / (2 * torch.pi))
    wrapped = q - 2 * torch.pi * turns
    inside = (wrapped >= arm.lower) & (wrapped <= arm.upper)
    return torch.where(inside, wrapped, q)


def solve_small_spd(matrix: torch.Tensor, rhs: torch.Tensor) -> torch.Tensor:
    """Solve many small symmetric positive-definite systems: matrix (N, n, n), rhs (N, n) -> (N, n).

    Gaussian elimination vectorised over N. torch.linalg.solve loops over the batch in LAPACK and
    costs about 20 us per 6x6 system on CPU, which dominated IK time; pivoting is not needed
    because J J^T + lambda^2 I is positive definite.
    """
    a, b = matrix.clone(), rhs.clone()
    n = a.shape[-1]
    for k in range(n - 1):
        factor = a[:, k + 1 :, k] / a[:, k, k, None]
        a[:, k + 1 :, k:] -= factor[..., None] * a[:, k, None, k:]
        b[:, k + 1 :] -= factor * b[:, k, None]
    x = torch.empty_like(b)
    for k in range(n - 1, -1, -1):
        x[:, k] = (b[:, k] - (a[:, k, k + 1 :] * x[:, k + 1 :]).sum(-1)) / a[:, k, k]
    return x


def refine(
    arm: ArmModel,
    targets: torch.Tensor,
    q: torch.Tensor,
    config: IKConfig,
    iterations: int,
) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
    """Run DLS iterations on N problems. targets (N, 4, 4) base frame, q (N, dof) starts.

    Returns (q (N, dof), position error (N,), orientation error (N,)). Problems that reach the
    tolerance stop moving, so a converged answer is not disturbed by later iterations.
    """
    q = arm.clamp(q.clone())
    eye = torch.eye(6, dtype=q.dtype, device=q.device)
    active = torch.ones(q.shape[0], dtype=torch.bool, device=q.device)
    for _ in range(iterations):
        tip, jacobian = arm.forward_kinematics_with_jacobian(q[active])
        error = pose_error(tip, targets[active])
        done = (error[:, :3].norm(dim=-1) <= config.position_tolerance * 0.2) & (
            error[:, 3:].norm(dim=-1) <= config.orientation_tolerance * 0.2
        )
        # Damped least squares: dq = J^T (J J^T + lambda^2 I)^-1 e.
        system = jacobian @ jacobian.transpose(-1, -2) + (config.damping**2) * eye
        step = (jacobian.transpose(-1, -2) @ solve_small_spd(system, error)[..., None]).squeeze(-1)
        largest = step.abs().amax(-1, keepdim=True)
        step = step * torch.clamp(config.max_step / largest.clamp_min(1e-12), max=1.0)
        step[done] = 0.0
        rows = active.nonzero().squeeze(-1)
        q[rows] = arm.clamp(q[rows] + step)
        active[rows[done]] = False
        if not active.any():
            break
    error = pose_error(arm.forward_kinematics(q), targets)
    return q, error[:, :3].norm(dim=-1), error[:, 3:].norm(dim=-1)


def solve_ik(
    arm: ArmModel,
    targets: torch.Tensor,
    config: IKConfig = IKConfig(),
    generator: torch.Generator | None = None,
    seeds: torch.Tensor | None = None,
) -> IKSolution:
    """Solve tool0 poses `targets` (B, 4, 4), in the arm base frame, from K seeds each.

    seeds (B, K, dof) replaces the random restarts (and then `tracking_iterations` are used).
    """
    batch = targets.shape[0]
    tracking = seeds is not None
    if seeds is None:
        seeds = random_seeds(arm, batch, config.restarts, generator)
    solution = _solve_from(arm, targets, seeds, config, tracking)
    for _ in range(0 if tracking else config.retry_rounds):
        missed = (~solution.converged.any(1)).nonzero().squeeze(-1)
        if missed.numel() == 0:
            break
        fresh = random_seeds(arm, missed.numel(), config.restarts, generator)
        fresh[:, 0] = fresh[:, 1]  # home was already tried
        retry = _solve_from(arm, targets[missed], fresh, config, tracking=False)
        for name in ("q", "position_error", "orientation_error", "converged"):
            getattr(solution, name)[missed] = getattr(retry, name)
    return solution


def _solve_from(
    arm: ArmModel, targets: torch.Tensor, seeds: torch.Tensor, config: IKConfig, tracking: bool
) -> IKSolution:
    batch, restarts = seeds.shape[:2]
    flat_targets = targets.to(arm.dtype)[:, None].expand(batch, restarts, 4, 4).reshape(-1, 4, 4)
    iterations = config.tracking_iterations if tracking else config.max_iterations
    q, position_error, orientation_error = refine(
        arm, flat_targets, seeds.reshape(-1, arm.dof), config, iterations
    )
    q = wrap_toward(q, seeds.reshape(-1, arm.dof) if tracking else arm.home.expand_as(q), arm)
    converged = (position_error <= config.position_tolerance) & (
        orientation_error <= config.orientation_tolerance
    )
    return IKSolution(
        q.reshape(batch, restarts, arm.dof),
        position_error.reshape(batch, restarts),
        orientation_error.reshape(batch, restarts),
        converged.reshape(batch, restarts),
    )
