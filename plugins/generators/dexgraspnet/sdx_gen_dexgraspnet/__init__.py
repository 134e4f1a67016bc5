"""dexgraspnet: DexGraspNet's grasp synthesis (Wang et al., ICRA 2023) on any sdx hand.

Seeds (`hull`, DexGraspNet `initialize_convex_hull`, grasp_generation/main.py defaults): points
on the object's convex hull inflated by 0.2 m, the palm facing inward at a further U[0.2, 0.3] m,
tilted within ±30° (π/6) and rolled freely, joints from a truncated normal around the preset
with σ = 0.1 × range (`jitter_strength`).

Refiner (`anneal`, utils/optimizer.py and main.py): E = E_fc + 100 E_dis + 100 E_pen
+ 10 E_spen + E_joints with 4 contacts among the hand's candidates; RMSProp-normalised step
0.005 decayed ×0.95 every 50 steps, μ 0.98; contact indices redrawn with p = 0.5; Metropolis
acceptance at temperature 18 decayed ×0.95 every 30 steps; 2000 object samples for E_pen.
DexGraspNet runs 6000 iterations; this spec runs a quick 500 (set `iterations` to 6000 for the
paper scale — at 500 the temperature has only fallen to 18 · 0.95^16 ≈ 7.9).
Values: shared/facts/anchors.md ("Peer methods").
"""

import math

from sdx.specs import GeneratorSpec

PUBLISHED_ITERATIONS = 6000
"""DexGraspNet's n_iter (paper scale)."""

spec = GeneratorSpec(
    name="dexgraspnet",
    seeder="hull",
    refiner="anneal",
    params={
        "seeder": {
            "inflation": 0.2,
            "distance": (0.2, 0.3),
            "jitter": math.pi / 6,
            "joint_std": 0.1,
        },
        "refiner": {
            "iterations": 500,
            "contacts": 4,
            "step_size": 0.005,
            "step_size_period": 50,
            "decay": 0.95,
            "rmsprop_mu": 0.98,
            "switch_probability": 0.5,
            "starting_temperature": 18.0,
            "annealing_period": 30,
            "weights": {
                "force_closure": 1.0,
                "distance": 100.0,
                "penetration": 100.0,
                "self_penetration": 10.0,
                "joint_limits": 1.0,
            },
            "object_points": 2000,
        },
    },
    description="DexGraspNet: convex-hull seeds + simulated annealing on the DexGraspNet energy (500 of 6000 steps)",
    artifact="pose",
)
