"""The synthetic human pre-grasp source: deterministic, labelled, touching at contact, clear before it."""

from __future__ import annotations

import numpy as np
import pytest
import torch
import trimesh

from sdx.human import HumanHand
from sdx.human.synthetic import (
    CLASS_RULES,
    SYNTHETIC_SOURCE,
    SyntheticConfig,
    generic_rules,
    rules_for,
    synthesize_pregrasps,
)


def prepared(object_id: str, cls: str, mesh: trimesh.Trimesh):
    """A prepared object from a mesh, with a coarser SDF grid than the default (tests stay fast)."""
    from sdx.objects import ObjectEntry, PrepareConfig, SDFGridConfig

    entry = ObjectEntry(
        id=object_id, cls=cls, source="test", license="test", reader=lambda: (mesh, {})
    )
    return entry.load(
        PrepareConfig(
            surface_samples=1024, sdf=SDFGridConfig(coarse_spacing=0.006, refine_factors=(2,))
        )
    )


@pytest.fixture(scope="module")
def objects(tmp_path_factory):
    with pytest.MonkeyPatch.context() as patch:
        patch.setenv("SDX_CACHE", str(tmp_path_factory.mktemp("cache")))
        body = trimesh.creation.cylinder(radius=0.04, height=0.10)
        handle = trimesh.creation.torus(major_radius=0.03, minor_radius=0.007)
        handle.apply_transform(trimesh.transformations.rotation_matrix(np.pi / 2, [1, 0, 0]))
        handle.apply_translation([0.055, 0.0, 0.0])  # the handle sticks out along +x
        mug = trimesh.boolean.union([body, handle], engine="manifold")
        yield {
            "bottle": prepared(
                "test-bottle", "bottle", trimesh.creation.cylinder(radius=0.033, height=0.2)
            ),
            "mug": prepared("test-mug", "mug", mug),
        }


@pytest.fixture(scope="module")
def bottle_grasps(objects):
    return synthesize_pregrasps(objects["bottle"], 8, seed=3)


def test_same_seed_same_grasps_other_seed_other_grasps(objects, bottle_grasps):
    again = synthesize_pregrasps(objects["bottle"], 8, seed=3)
    assert torch.equal(again.wrist, bottle_grasps.wrist) and again.rule == bottle_grasps.rule
    other = synthesize_pregrasps(objects["bottle"], 2, seed=4)
    assert not torch.allclose(other.wrist[:2], bottle_grasps.wrist[:2])


def test_grasps_are_labelled_synthetic_and_human(bottle_grasps):
    assert bottle_grasps.source == SYNTHETIC_SOURCE == "synthetic"
    assert 6 <= len(bottle_grasps) <= 8 and bottle_grasps.requested == 8
    assert set(bottle_grasps.rule) <= {r.name for r in CLASS_RULES["bottle"]}
    hand = HumanHand()
    assert bool(hand.plausibility(bottle_grasps.angles, bottle_grasps.keypoints).plausible.all())
    assert torch.allclose(
        hand.keypoints(bottle_grasps.wrist, bottle_grasps.angles),
        bottle_grasps.keypoints,
        atol=1e-6,
    )
    assert torch.allclose(hand.approach(bottle_grasps.wrist), bottle_grasps.approach, atol=1e-6)


def test_contact_keyframe_touches_and_precontact_is_retreated_and_clear(objects, bottle_grasps):
    obj, g, hand = objects["bottle"], bottle_grasps, HumanHand()
    config = SyntheticConfig()
    # Contact keyframe: at least three digits within the contact band, nothing deeper than the tolerance.
    centres, radii, owner = hand.collision_spheres(
        hand.keypoints(g.contact_wrist, g.contact_angles)
    )
    gap = obj.sdf(centres.reshape(-1, 3))[0].reshape(len(g), -1) - radii
    touching = torch.stack([gap[:, owner == d].amin(1) <= config.contact_band for d in range(5)], 1)
    assert bool((touching.sum(1) >= 3).all())
    assert float(gap.min()) >= -config.penetration_tolerance - 1e-4
    # Pre-contact frame: the wrist is retreated along the approach by v * 0.2 s, v in 0.25-0.45 m/s.
    shift = g.wrist[:, :3, 3] - g.contact_wrist[:, :3, 3]
    retreat = g.reach_speed * config.precontact_time
    assert torch.allclose(shift, -g.approach * retreat[:, None], atol=1e-6)
    assert float(retreat.min()) >= 0.05 - 1e-6 and float(retreat.max()) <= 0.09 + 1e-6
    # ...and no keypoint is inside the object.
    assert float(obj.sdf(g.keypoints.reshape(-1, 3))[0].min()) > 0
    # Neither frame reaches under the table the object stands on (z = 0).
    for keypoints in (g.keypoints, hand.keypoints(g.contact_wrist, g.contact_angles)):
        centres, radii, _ = hand.collision_spheres(keypoints)
        assert float((centres[..., 2] - radii).min()) >= -config.table_tolerance - 1e-6


def test_mug_handle_rules_come_from_the_handle_side(objects):
    g = synthesize_pregrasps(objects["mug"], 12, seed=0)
    handle = [i for i, rule in enumerate(g.rule) if rule.startswith("handle")]
    assert len(handle) >= 3
    # The handle is at +x: the palm faces -x (toward the body) for every handle grasp.
    assert bool((g.approach[handle, 0] < -0.5).all())


def test_rules_fall_back_to_the_objects_proportions():
    assert rules_for("teapot", np.array([0.1, 0.08, 0.06])) == CLASS_RULES["teapot"]
    round_rules = generic_rules(np.array([0.03, 0.03, 0.028]))
    assert {r.grasp_type for r in round_rules} >= {"spherical"}
    long_rules = rules_for("hand_tool", np.array([0.1, 0.015, 0.012]))
    assert long_rules[0].region == "long_wrap" and long_rules[0].axis == "long"
