"""What a refiner returns: grasp keyframes in actuated space plus per-candidate records."""

from __future__ import annotations

from dataclasses import dataclass, field

import torch

from sdx.grasp import baseline_keyframes


@dataclass
class Refined:
    """What a refiner returns for B candidates: the grasp (wrist, actuated joints), the pregrasp
    and squeeze keyframes, and per-candidate records (energies, errors) kept with the batch."""

    wrist: torch.Tensor
    """(B, 4, 4) grasp palm poses."""
    actuated: torch.Tensor
    """(B, A) grasp actuated joints."""
    pregrasp_wrist: torch.Tensor
    """(B, 4, 4)"""
    pregrasp_joints: torch.Tensor
    """(B, dof)"""
    squeeze_joints: torch.Tensor
    """(B, dof)"""
    records: dict[str, torch.Tensor] = field(default_factory=dict)
    """Per-candidate values the refiner wants kept (final energy terms, iterations…)."""

    def rows(self, rows: slice) -> Refined:
        """The candidates `rows` of this batch (records included)."""
        return Refined(
            self.wrist[rows],
            self.actuated[rows],
            self.pregrasp_wrist[rows],
            self.pregrasp_joints[rows],
            self.squeeze_joints[rows],
            {k: v[rows] for k, v in self.records.items()},
        )

    @classmethod
    def from_grasps(
        cls, hand, wrist: torch.Tensor, actuated: torch.Tensor, records=None
    ) -> Refined:
        """Keyframes by the baseline rule for methods that make no pregrasp or squeeze (docs/design.md §4)."""
        pregrasp, squeeze = baseline_keyframes(
            hand.joints_from_actuated(actuated), hand.lower, hand.upper
        )
        return cls(wrist, actuated, wrist.clone(), pregrasp, squeeze, records or {})


@dataclass(frozen=True)
class NoRefinementConfig:
    """The "none" refiner has no parameters."""


def no_refinement(hand, obj, seeds, generator, config: NoRefinementConfig | None = None) -> Refined:
    """The seed is the grasp; pregrasp and squeeze follow the 0.9× / 1.1× baseline rule."""
    return Refined.from_grasps(hand, seeds.wrist, seeds.actuated)
