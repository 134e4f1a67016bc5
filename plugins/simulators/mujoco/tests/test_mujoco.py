"""The mujoco plugin passes the conformance check and implements DexGraspBench's protocol settings."""

from __future__ import annotations

import numpy as np
import pytest

from sdx.simulation import load_simulator
from sdx.simulation.testing import box_keyframes, box_object, check_simulator, parallel_gripper


@pytest.mark.slow
def test_conformance(tmp_path):
    check_simulator(load_simulator("mujoco"), tmp_path)


@pytest.mark.slow
def test_dexgraspbench_settings_and_penetration_filter(tmp_path):
    sim = load_simulator("mujoco")
    keyframes = box_keyframes(True, 2)
    keyframes.wrist[1, :, 2, 3] -= 0.05  # push the second grasp's palm 5 cm into the cube
    results = sim.run("dexgraspbench", parallel_gripper(tmp_path), box_object(), keyframes)
    assert results[0].success
    assert not results[1].success and "penetrates" in results[1].reason
    settings = results[0].settings
    assert settings["timestep_s"] == 0.004 and settings["friction"] == [0.6, 0.02]
    model = sim._cache[1].model
    import mujoco

    assert model.opt.integrator == mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    assert model.opt.cone == mujoco.mjtCone.mjCONE_ELLIPTIC
    assert np.all(model.geom_condim == 4)
