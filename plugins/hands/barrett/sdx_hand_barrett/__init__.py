"""Barrett BH8-282 for sdx: an sdx-authored URDF with primitive collision geometry, and its hand.yaml."""

from __future__ import annotations

from pathlib import Path

from sdx.specs import HandSpec

spec = HandSpec(
    name="barrett",
    config=Path(__file__).parent / "hand.yaml",
    description="Barrett BH8-282 three-finger hand (8 joints, 4 actuated)",
)
