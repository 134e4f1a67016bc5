"""Helpers for plugin authors' own test suites.

# tests/test_my_hand.py
from sdx.testing import assert_hand_conforms, assert_sapien_drives_reach_presets
def test_conforms():
    assert_hand_conforms("my_hand")        # or a path to hand.yaml
def test_drives():
    assert_sapien_drives_reach_presets(load_hand("my_hand"))
"""

from __future__ import annotations

from sdx.hands.check import HandReport, check_hand

__all__ = [
    "assert_hand_conforms",
    "assert_sapien_drives_reach_presets",
    "check_hand",
    "joint_vector",
    "link_position",
]


def joint_vector(hand, **values: float):
    """(1, dof) float64 joint vector of `hand`, zero except the named joints (for FK checks)."""
    import torch

    q = torch.zeros(1, hand.dof, dtype=torch.float64)
    for name, value in values.items():
        q[0, hand.joint_names.index(name)] = value
    return q


def link_position(hand, q, link: str):
    """(3,) position of `link` for one joint vector q (1, dof), in the hand's base frame."""
    return hand.forward_kinematics(q).link_poses[link][0, :3, 3]


def assert_hand_conforms(name_or_path: str) -> HandReport:
    """Run `check_hand` and raise AssertionError listing every failed check."""
    report = check_hand(name_or_path)
    if not report.passed:
        lines = "\n".join(f"  {r.name}: {r.detail}" for r in report.failures)
        raise AssertionError(f"hand {report.hand} fails the sdx conformance check:\n{lines}")
    return report


def assert_sapien_drives_reach_presets(
    hand, stiffness: float = 50.0, damping: float = 2.0, tolerance: float = 0.02
) -> None:
    """Load the hand's URDF into SAPIEN (root fixed) and drive it to its open and closed presets
    with stiff PD drives; every joint must end within `tolerance` (rad or m) of its target.

    PhysX lets any two links collide unless one is the other's parent, so primitives that
    overlap across a joint hold the joints off their targets: this catches that (pairs listed
    in hand.yaml's `ignore_collisions` are filtered, as sdx's simulators do). Also checks
    the URDF's joint count and total mass against hand.yaml.
    """
    import sapien

    scene = sapien.Scene(systems=[sapien.physx.PhysxCpuSystem()])
    scene.set_timestep(1 / 240)
    loader = scene.create_urdf_loader()
    loader.fix_root_link = True
    robot = loader.load(str(hand.config.urdf_path))
    assert robot.dof == hand.dof, f"SAPIEN sees {robot.dof} joints, hand.yaml {hand.dof}"
    mass = sum(link.mass for link in robot.links)
    assert abs(mass - hand.config.mass) <= 1e-3, (
        f"URDF mass {mass:.4f} kg, hand.yaml {hand.config.mass} kg"
    )
    # The pairs hand.yaml declares overlapping by design are filtered, as sdx's simulators do.
    from sdx.simulation.collision import add_sapien_exclusion_bits, exclusion_bits

    add_sapien_exclusion_bits(robot.get_links(), exclusion_bits(hand.config.ignore_collisions))
    joints = robot.get_active_joints()
    for preset in ("open", "closed"):
        q = hand.joints_from_actuated(hand.preset(preset)[None])[0]
        target = [float(q[hand.joint_names.index(j.name)]) for j in joints]
        for joint, value in zip(joints, target, strict=True):
            joint.set_drive_property(stiffness=stiffness, damping=damping, force_limit=50.0)
            joint.set_drive_target(value)
        for _ in range(600):
            scene.step()
        error = max(abs(a - b) for a, b in zip(robot.get_qpos(), target, strict=True))
        assert error < tolerance, f"the {preset!r} preset is missed by {error:.3f} in SAPIEN"


class AnalyticBall:
    """A sphere with an exact SDF, standing on z = 0: the simplest object a refiner must handle.

    It has what refiners read from a `GraspObject` (`id`, `mesh`, `surface_points`,
    `surface_normals`, `sdf`) and nothing else; distances in m.
    """

    def __init__(self, radius: float, count: int = 1024):
        import numpy as np
        import torch
        import trimesh

        self.id = f"ball-{radius:g}"
        self.radius = radius
        self.centre = torch.tensor([0.0, 0.0, radius])
        self.mesh = trimesh.creation.icosphere(subdivisions=3, radius=radius)
        self.mesh.apply_translation(self.centre.numpy())
        direction = torch.nn.functional.normalize(
            torch.randn(count, 3, generator=torch.Generator().manual_seed(0)), dim=-1
        )
        self.surface_normals = direction
        self.surface_points = self.centre + radius * direction
        from sdx.objects.support import SupportPlane

        self.support_plane = SupportPlane(normal=np.array([0.0, 0.0, 1.0]), offset=0.0)
        """The table top z = 0 the ball stands on."""

    def sdf(self, points):
        """(distance (...), gradient (..., 3)) at points (..., 3), both differentiable."""
        offset = points - self.centre.to(points)
        length = offset.norm(dim=-1)
        return length - self.radius, offset / length.clamp(min=1e-9)[..., None]
