"""Shadow Dexterous Hand for sdx: an sdx-authored URDF with primitive collisions, and hand.yaml."""

from pathlib import Path

from sdx.specs import HandSpec

spec = HandSpec(
    name="shadow",
    config=Path(__file__).parent / "hand.yaml",
    description="Shadow Dexterous Hand (right), 22 joints / 18 actuated, floating wrist",
)
