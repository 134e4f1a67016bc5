"""Allegro Hand for sdx: an sdx-authored URDF with primitive collision geometry, and hand.yaml.

`allegro_vendor` is the same hand.yaml on the vendor's URDF as mani-skill installs it (19 boxes
and four mesh fingertips): the same kinematics and link names, the vendor's collision model.
"""

from pathlib import Path

from sdx.specs import HandSpec

spec = HandSpec(
    name="allegro",
    config=Path(__file__).parent / "hand.yaml",
    description="Allegro Hand v4 (right), 16 actuated joints, four fingers",
)

vendor = HandSpec(
    name="allegro_vendor",
    config=spec.config,
    description="Allegro Hand v4 (right) on the vendor's URDF from mani-skill (mesh fingertips)",
    overrides={
        "name": "allegro_vendor",
        "urdf": {"package": "mani_skill", "path": "assets/robots/allegro/allegro_hand_right.urdf"},
        "description": "Allegro Hand v4 (right), the vendor's collision model (boxes, mesh tips)",
        "mass": 0.9735,  # the vendor URDF's link masses, summed (sdx's own model: 0.9548)
    },
)
