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
    # What closing alone did: the held cube barely moves and both fingers touch it.
    assert results[0].measurements["closing_push_m"] < 0.02
    assert results[0].measurements["bodies_in_contact"] >= 2
    settings = results[0].settings
    assert settings["timestep_s"] == 0.004 and settings["friction"] == [0.6, 0.02]
    model = sim._cache[1].model
    import mujoco

    assert model.opt.integrator == mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    assert model.opt.cone == mujoco.mjtCone.mjCONE_ELLIPTIC
    assert np.all(model.geom_condim == 4)


@pytest.mark.parametrize("hand_name", ["shadow", "allegro", "xhand"])
def test_dexgraspbench_drives_and_mass_are_the_sources(hand_name):
    from sdx_sim_mujoco.simulator import DEXGRASPBENCH_DRIVES, dexgraspbench_drive

    from sdx.hands import load_hand
    from sdx.simulation import SimHand

    sim = load_simulator("mujoco")
    hand = SimHand.from_hand(load_hand(hand_name))
    drive = dexgraspbench_drive(hand_name)
    assert drive == DEXGRASPBENCH_DRIVES.get(hand_name, DEXGRASPBENCH_DRIVES["shadow"])
    model = sim._model(hand, box_object(), False, False, 0.004, (0.6, 0.02), drive, 0.1).model
    # Every actuator a position servo of kp 5 (DexGraspBench's Shadow and Allegro), no kv.
    assert np.allclose(model.actuator_gainprm[:, 0], 5.0)
    assert np.allclose(model.actuator_biasprm[:, 1], -5.0) and np.allclose(
        model.actuator_biasprm[:, 2], 0
    )
    limited = model.actuator_forcelimited.astype(bool)
    if drive.force_limit is None:
        assert not limited.any()
    else:
        assert limited.all() and np.allclose(model.actuator_forcerange, [-3.0, 3.0])
    hand_dofs = model.jnt_dofadr[[model.joint(f"hand_{n}").id for n in hand.joint_names]]
    assert np.allclose(model.dof_damping[hand_dofs], drive.damping)
    assert np.allclose(model.dof_armature[hand_dofs], drive.armature)
    assert np.allclose(model.dof_frictionloss[hand_dofs], drive.frictionloss)
    assert model.body("sdx_object").mass[0] == pytest.approx(0.1, rel=1e-6)
