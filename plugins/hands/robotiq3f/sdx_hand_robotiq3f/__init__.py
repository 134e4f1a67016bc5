"""Robotiq 3-Finger for sdx: an sdx-authored URDF with primitive collision geometry, and its hand.yaml."""

from __future__ import annotations

from pathlib import Path

from sdx.specs import HandSpec

spec = HandSpec(
    name="robotiq3f",
    config=Path(__file__).parent / "hand.yaml",
    description="Robotiq 3-Finger Adaptive Gripper (11 joints, 4 actuated)",
)
