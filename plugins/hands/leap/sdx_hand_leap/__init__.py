"""LEAP Hand for sdx: an sdx-written URDF (the published kinematics, primitive collisions) and hand.yaml."""

from pathlib import Path

from sdx.specs import HandSpec

spec = HandSpec(
    name="leap",
    config=Path(__file__).parent / "hand.yaml",
    description="LEAP Hand (right), 16 actuated joints, four fingers",
)
