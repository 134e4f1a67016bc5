"""MuJoCo simulator plugin for sdx: the DexGraspBench disturbance protocol and a floating-hand lift."""

from sdx.specs import SimulatorSpec

spec = SimulatorSpec(
    name="mujoco",
    factory="sdx_sim_mujoco.simulator:MujocoSimulator",
    description="MuJoCo: DexGraspBench disturbance protocol (dt 0.004, implicitfast, elliptic, condim 4), floating-hand lift",
    requires=("mujoco",),
)
