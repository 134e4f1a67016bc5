"""ManiSkill3 simulator plugin for sdx: the lift task as the `SdxLift-v1` environment (CPU backend)."""

from sdx.specs import SimulatorSpec

spec = SimulatorSpec(
    name="maniskill",
    factory="sdx_sim_maniskill.simulator:ManiSkillSimulator",
    description="ManiSkill3 SdxLift-v1 env (CPU backend, state obs): lift with the floating hand",
    requires=("mani_skill", "sapien"),
)


def register_envs():
    """Register `SdxLift-v1` with ManiSkill and gymnasium; see `sdx_sim_maniskill.env`."""
    from sdx_sim_maniskill.env import register_envs as register

    return register()
