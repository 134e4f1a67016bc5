"""SAPIEN 3 simulator plugin for sdx (CPU PhysX, headless): lift rollouts, MultiDex and DexGraspNet tests."""

from sdx.specs import SimulatorSpec

spec = SimulatorSpec(
    name="sapien",
    factory="sdx_sim_sapien.simulator:SapienSimulator",
    description="SAPIEN 3, CPU PhysX, headless: lift (floating or on the UR5e), multidex, dexgraspnet",
    requires=("sapien",),
)
