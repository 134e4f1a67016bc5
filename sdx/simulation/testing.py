"""Fixtures and a conformance check for simulator plugins, usable in any plugin's own tests.

`parallel_gripper(dir)` writes a two-finger parallel gripper URDF and returns its `SimHand`;
`box_object()` is a 5 cm cube; `box_keyframes(hand, closed)` grasps it from above with the
fingers closed (a force-closure pinch on two opposite faces) or fully open.
`check_simulator(sim, tmp_dir)` asserts the properties every simulator must have: the closed
grasp lifts the box, the open one does not, bad candidates come back failed with a reason.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from sdx.simulation.types import GraspKeyframes, SimHand, SimObject

BOX_SIZE = 0.05
"""Edge of the test cube (m)."""
FINGER_TRAVEL = 0.055
"""Gripper finger travel (m); a finger's inner face is at |y| = 0.06 - q in the palm frame."""
BOX_CONTACT_Q = 0.06 - BOX_SIZE / 2
"""Finger joint value at which both fingers touch the cube (m)."""

_GRIPPER_URDF = """<?xml version="1.0"?>
<robot name="sdx_test_gripper">
  <link name="gripper_palm">
    <inertial><mass value="0.3"/><inertia ixx="5e-4" iyy="1e-4" izz="5e-4" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 -0.01"/><geometry><box size="0.04 0.14 0.02"/></geometry></collision>
  </link>
  <link name="left_finger">
    <inertial><origin xyz="0 0.005 0.035"/><mass value="0.05"/><inertia ixx="2e-5" iyy="2e-5" izz="2e-6" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0.005 0.035"/><geometry><box size="0.02 0.01 0.07"/></geometry></collision>
  </link>
  <link name="right_finger">
    <inertial><origin xyz="0 -0.005 0.035"/><mass value="0.05"/><inertia ixx="2e-5" iyy="2e-5" izz="2e-6" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 -0.005 0.035"/><geometry><box size="0.02 0.01 0.07"/></geometry></collision>
  </link>
  <joint name="left_finger_joint" type="prismatic">
    <parent link="gripper_palm"/><child link="left_finger"/>
    <origin xyz="0 0.06 0"/><axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.055" effort="20" velocity="0.5"/>
  </joint>
  <joint name="right_finger_joint" type="prismatic">
    <parent link="gripper_palm"/><child link="right_finger"/>
    <origin xyz="0 -0.06 0"/><axis xyz="0 1 0"/>
    <limit lower="0" upper="0.055" effort="20" velocity="0.5"/>
  </joint>
</robot>
"""


def parallel_gripper(directory: str | Path) -> SimHand:
    """Write the test gripper's URDF into `directory` and return it as a SimHand.

    Palm frame: the palm face at z = 0 facing +z, fingers extending along +z, closing along y.
    Mounted on the arm with the palm on the flange face (mount = identity).
    """
    path = Path(directory) / "sdx_test_gripper.urdf"
    path.write_text(_GRIPPER_URDF)
    return SimHand(
        name="test_gripper",
        urdf_path=path,
        palm_link="gripper_palm",
        joint_names=("left_finger_joint", "right_finger_joint"),
        lower=np.zeros(2),
        upper=np.full(2, FINGER_TRAVEL),
        effort=np.full(2, 20.0),
        approach=np.array([0.0, 0.0, 1.0]),
        fingers_axis=np.array([0.0, 0.0, 1.0]),
        friction=0.8,
        mount=np.eye(4),
    )


def box_object(size: float = BOX_SIZE) -> SimObject:
    """A cube of edge `size` (m) centred on its frame; mass min(0.1 kg, 1000 kg/m^3 x V)."""
    import trimesh

    mesh = trimesh.creation.box(extents=(size, size, size))
    return SimObject.from_mesh("test_box", mesh, [mesh])


def box_grasp_pose(size: float = BOX_SIZE) -> np.ndarray:
    """(4, 4) palm pose in the cube's frame: from above, fingers pointing down, tips 1 cm above its bottom."""
    pose = np.eye(4)
    pose[:3, :3] = np.diag([1.0, -1.0, -1.0])  # palm +z (fingers) -> world -z
    pose[2, 3] = -size / 2 + 0.01 + 0.07
    return pose


def box_keyframes(closed: bool, count: int = 1, size: float = BOX_SIZE) -> GraspKeyframes:
    """`count` copies of the top grasp: closed (touching, squeezed 10 % further) or fully open."""
    q = np.full((count, 2), 0.06 - size / 2 if closed else 0.0)
    wrist = np.repeat(box_grasp_pose(size)[None], count, 0)
    return GraspKeyframes.from_grasp(wrist, q, np.zeros(2), np.full(2, FINGER_TRAVEL))


def check_simulator(simulator, directory: str | Path) -> None:
    """Assert the behaviour every `sdx.simulation.Simulator` must show on the gripper-and-cube case.

    Raises AssertionError naming the failed property. Plugins call this from their tests.
    """
    from sdx.simulation.protocol import Simulator

    assert isinstance(simulator, Simulator), "does not implement sdx.simulation.Simulator"
    assert "lift" in simulator.protocols, "every simulator must implement the lift protocol"
    hand, box = parallel_gripper(directory), box_object()
    closed, opened = box_keyframes(True), box_keyframes(False)
    nan = box_keyframes(True)
    nan.joints[0, 1, 0] = np.nan
    batch = GraspKeyframes(
        wrist=np.concatenate([closed.wrist, opened.wrist, nan.wrist]),
        joints=np.concatenate([closed.joints, opened.joints, nan.joints]),
    )
    results = simulator.run("lift", hand, box, batch, record=True)
    assert [r.candidate for r in results] == [0, 1, 2], "one result per candidate, in order"
    lifted, dropped, bad = results
    assert lifted.success, f"closed grasp did not lift the box: {lifted.reason}"
    assert lifted.measurements["max_rise_m"] > 0.1
    assert not dropped.success and dropped.measurements["max_rise_m"] < 0.05, (
        "open hand lifted the box"
    )
    assert not bad.success and not bad.simulated and "NaN" in bad.reason, (
        "NaN candidate not rejected with a reason"
    )
    trajectory = lifted.trajectory
    assert trajectory is not None and trajectory.object_pose.shape[1] == 7
    assert trajectory.contacts.any(), "the closed grasp recorded no hand-object contact"
    for key in ("friction", "object_mass_kg", "timestep_s", "control_hz", "phase_durations_s"):
        assert key in lifted.settings, f"result settings lack {key!r}"
