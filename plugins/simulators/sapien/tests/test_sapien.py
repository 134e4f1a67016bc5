"""The sapien plugin passes sdx's simulator conformance check and runs headless."""

from __future__ import annotations

import pytest

from sdx.simulation import load_simulator
from sdx.simulation.testing import box_keyframes, box_object, check_simulator, parallel_gripper


@pytest.mark.slow
def test_conformance(tmp_path):
    check_simulator(load_simulator("sapien"), tmp_path)


@pytest.mark.slow
def test_scene_is_reused_across_chunks(tmp_path):
    sim = load_simulator("sapien", slots=2)
    results = sim.run("lift", parallel_gripper(tmp_path), box_object(), box_keyframes(True, 5))
    assert [r.success for r in results] == [True] * 5  # 3 chunks through one scene, reset between
    assert sim.settings()["engine"].startswith("sapien 3")
