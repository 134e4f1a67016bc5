"""Allegro Hand for sdx: an sdx-authored URDF with primitive collision geometry, and hand.yaml."""

from pathlib import Path

from sdx.specs import HandSpec

spec = HandSpec(
    name="allegro",
    config=Path(__file__).parent / "hand.yaml",
    description="Allegro Hand v4 (right), 16 actuated joints, four fingers",
)
