"""bodex: BODex's bilevel grasp synthesis (Chen et al., ICRA 2025) on any sdx hand, on CPU.

Seeds (`hull`, BODex sim_shadow/fc.yml `seeder_cfg`): points on the convex hull inflated by
0.1 m (`obj_sample.inflate`), the palm moved 0–3 cm toward the object and up to ±3 cm across
(`jitter_dist`), tilted up to 15° and rolled freely (`jitter_angle`), joints at the open preset.

Refiner (`bilevel`, fc.yml `grasp_cfg` / `grasp_contact_strategy`, task/gradient_grasp_fc.yml):
lower level min_{f,k} ‖G f − k w‖² over an 8-edge friction pyramid with μ 0.1, pressure in
[0.01, 1], k ≥ 0.2 (`k_lower`), for the six unit forces (task wrench f = z, γ = 180°), solved
every 5 iterations (`solve_interval`); upper level L-BFGS, 500 iterations (`n_iters`), history
6, variable scales 0.01 / 0.1 / 0.1 (translation / rotation / joints, `base_scale`), weights
grasp 100, distance 1000, regularisation 10, collision 100 (activation 0.01 m), self-collision
100; fingertip contacts only; stages at 0 / 60 / 80 % with contact distances 0.01 / 0.01 / 0 m
giving the pregrasp (saved at 80 %) and the grasp. The squeeze stage (1 cm past the contacts,
30 joint-only iterations) is sdx's. Values: shared/facts/anchors.md ("Peer methods").
"""

from sdx.specs import GeneratorSpec

spec = GeneratorSpec(
    name="bodex",
    seeder="hull",
    refiner="bilevel",
    params={
        "seeder": {
            "inflation": 0.1,
            "distance": (-0.03, 0.0),
            "jitter": 0.2617993877991494,
            "lateral": 0.03,
            "joint_std": 0.0,
        },
        "refiner": {
            "iterations": 500,
            "friction": 0.1,
            "cone_edges": 8,
            "pressure": (0.01, 1.0),
            "wrench_scale": 0.2,
            "solve_interval": 5,
            "stages": (0.0, 0.6, 0.8),
            "stage_distances": (0.01, 0.01, 0.0),
            "w_grasp": 100.0,
            "w_distance": 1000.0,
            "w_regularization": 10.0,
            "w_collision": 100.0,
            "w_self": 100.0,
            "collision_activation": 0.01,
            "step_scale": (0.01, 0.1, 0.1),
            "history": 6,
        },
    },
    description="BODex: convex-hull seeds + bilevel optimization (batched QP force closure, L-BFGS)",
    artifact="pose",
)
