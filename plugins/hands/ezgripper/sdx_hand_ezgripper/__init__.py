"""EZGripper Dual Gen2 for sdx: an sdx-authored URDF with primitive collision geometry, and its hand.yaml."""

from __future__ import annotations

from pathlib import Path

from sdx.specs import HandSpec

spec = HandSpec(
    name="ezgripper",
    config=Path(__file__).parent / "hand.yaml",
    description="SAKE EZGripper Dual Gen2 two-finger gripper (4 joints, 1 actuated)",
)
