"""The DexGraspNet refiner: simulated annealing on the DexGraspNet energy (Wang et al., ICRA 2023).

    E = E_fc + 100 E_dis + 100 E_pen + 10 E_spen + E_joints (+ w_table E_table, sdx's)

Source: PKU-EPIC/DexGraspNet, grasp_generation/ (utils/optimizer.py, utils/energy.py, main.py);
every value is in `AnnealConfig` with its file and line. The state of a candidate is
DexGraspNet's `hand_pose` — wrist translation (3), 6D rotation (6) and actuated joints (A) in
one vector — plus 4 contact indices among the candidates `contacts.dexgraspnet_contact_candidates`
selects (finger phalanges only, as its contact_points.json). Iteration k = 1..N:

1. `try_step`: a gradient step of size s_k, normalised per dimension by an RMSProp statistic
   v ← μ · mean_batch(g²) + (1 − μ) · v — one vector for the whole batch, μ = 0.98 weighting
   the *current* squared gradient, exactly as the source writes it (so the memory is 2 %);
   then each contact index is redrawn uniformly with probability 0.5 (duplicates allowed).
2. `accept_step`: Metropolis acceptance, per candidate, with probability min(1, exp((E − E')/T_k)).
   A rejected candidate gets back its pose, its contact indices and its gradient; the RMSProp
   statistic is not rolled back (it has already absorbed the step, as in the source).

Schedule. Published (N = 6000): s = 0.005 · 0.95^⌊j/50⌋ at try-step j = 0..5999 and
T = 18 · 0.95^⌊k/30⌋ at accept-step k = 1..6000, ending at s = 1.117e-5 and T = 6.31e-4.
With N ≠ `schedule_iterations` (the quick scale's 300) the schedule is compressed, not cut:
iteration k stands for the published accept-step K(k) = 1 + round((k − 1)(6000 − 1)/(N − 1))
(try-step K(k) − 1), i.e. both decay periods are scaled by (N − 1)/(6000 − 1) ≈ N/6000. The
first iteration has the published first temperature and step size (18, 0.005), the last exactly
the published final ones (6.31e-4, 1.117e-5); the sum of the step sizes (how far RMSProp can
move a pose) shrinks by about N/6000 (300 iterations: 0.25 instead of 5.0). Setting
`schedule_iterations = iterations` gives the source's periods unscaled (a 300-iteration run then
ends at T = 18 · 0.95^10 ≈ 10.8).

Terms (sdx's hand model stands in for DexGraspNet's Shadow meshes and capsules):
- E_fc = ‖Σ n_i‖² + ‖Σ (p_i − c) × n_i‖² at the 4 contacts (`force_closure_energy`), normals the
  normalised object-SDF gradient, detached: DexGraspNet's TorchSDF marks its normals
  non-differentiable, so E_fc's gradient flows through the contact positions only. c is the
  object's centre of mass (DexGraspNet's objects are centred on their origin; sdx's origin is
  the bottom of the bounding box, which would weight torques arbitrarily).
- E_dis = Σ |sdf(p_i)| over the 4 contacts (m).
- E_pen = Σ over `object_points` object surface samples of their depth inside the hand
  (`terms.object_in_hand`, m).
- E_spen = `terms.self_collision`: overlaps of the collision spheres of links that may collide
  (m). It stands in for DexGraspNet's 19 Shadow penetration keypoints with a 2 cm margin
  (mjcf/penetration_points.json, utils/hand_model.py L238-262), which have no counterpart on
  another hand.
- E_joints = Σ of joint-limit violations (rad). Joints are not clamped while annealing (the term
  keeps them in range, as in DexGraspNet); the returned grasp is clamped.
- E_table (sdx's; DexGraspNet optimises a floating hand around a floating object and has no
  table): the depth of the hand's collision primitives below the object's support plane (m),
  weight `table_weight`. Zero for an object that declares no support plane.

Batch statistics: the RMSProp statistic is the mean over this call's whole batch, every object
in it pooled (`synthesize_many` refines several objects in one batch); DexGraspNet's
generate_grasps.py pools 2 objects × 500 grasps per optimiser (main.py: 5 × 128).
`records["rmsprop_group_size"]` says how many candidates shared the statistic. No pregrasp or
squeeze is made, so those follow the baseline rule (docs/design.md §4).

    >>> batches = synthesize_many(hand, objects, get_plugin("sdx.generators", "dexgraspnet"), n=8)
"""

from __future__ import annotations

from dataclasses import dataclass

import torch

from sdx.generation import terms
from sdx.generation.components import as_generators, batches_objects
from sdx.generation.refined import Refined
from sdx.generation.seeds import Seeds
from sdx.metrics.energy import DexGraspNetWeights, force_closure_energy, joint_limit_energy
from sdx.objects.batch import ObjectBatch
from sdx.transforms import homogeneous, matrix_from_6d, matrix_to_6d
from sdx_gen_dexgraspnet.contacts import dexgraspnet_contact_candidates


@dataclass(frozen=True)
class AnnealConfig:
    """DexGraspNet's annealing hyper-parameters; the defaults are the published values
    (PKU-EPIC/DexGraspNet grasp_generation/main.py L43-57, utils/optimizer.py L11-12)."""

    iterations: int = 6000
    """Annealing iterations (count; main.py L45 `n_iter` 6000)."""
    schedule_iterations: int = 6000
    """Iterations the decay periods are published for (count; main.py L45). A run of another
    length maps its iterations onto these linearly, first to first and last to last
    (`published_step`), so it starts and ends at the published temperature and step size;
    set it to `iterations` for the unscaled periods."""
    contacts: int = 4
    """Contacts chosen among the candidates (count; main.py L43 `n_contact`)."""
    contact_links: tuple[str, ...] | None = None
    """Links whose contact candidates may be chosen (names); None: the finger-phalanx rule of
    `sdx_gen_dexgraspnet.contacts` (DexGraspNet mjcf/contact_points.json)."""
    step_size: float = 0.005
    """Initial RMSProp-normalised step (units of each hand_pose entry: m, 6D entries, rad;
    main.py L49)."""
    step_size_period: int = 50
    """Published steps between step-size decays (count; main.py L50 `stepsize_period`)."""
    decay: float = 0.95
    """Factor of both the step-size and the temperature decay (dimensionless; main.py L53
    `temperature_decay`, which utils/optimizer.py L67 also applies to the step size)."""
    rmsprop_mu: float = 0.98
    """Weight of the current batch-mean squared gradient in the RMSProp statistic
    (dimensionless; main.py L48 `mu`, utils/optimizer.py L70-71)."""
    rmsprop_epsilon: float = 1e-6
    """Added to the RMSProp root before dividing (gradient units; utils/optimizer.py L74)."""
    switch_probability: float = 0.5
    """Probability that each contact index is redrawn per iteration (main.py L47
    `switch_possibility`)."""
    starting_temperature: float = 18.0
    """Initial Metropolis temperature (energy units; main.py L51)."""
    annealing_period: int = 30
    """Published steps between temperature decays (count; main.py L52)."""
    weights: DexGraspNetWeights = DexGraspNetWeights()
    """Term weights E_fc 1, E_dis 100, E_pen 100, E_spen 10, E_joints 1 (dimensionless;
    main.py L54-57, utils/energy.py L45)."""
    table_weight: float = 100.0
    """Weight of sdx's table term (per m below the support plane). DexGraspNet has none; 100
    is its E_pen weight: going through the table is the same failure as going through the
    object."""
    object_points: int = 2000
    """Object surface samples for E_pen (count; main.py L97 `num_samples`)."""
    checkpoints: int = 10
    """The energy is recorded at this many evenly spaced iterations (and at the start) in
    `records["energy_checkpoints"]` (B, checkpoints + 1) (count; sdx's)."""


def published_step(k: int, config: AnnealConfig) -> int:
    """The published accept-step (1..P) that iteration k (1..N) stands for:
    1 + round((k − 1)(P − 1)/(N − 1)), P = `schedule_iterations`, N = `iterations`; a
    one-iteration run stands for the last published step."""
    total, published = config.iterations, config.schedule_iterations
    if total == 1:
        return published
    return 1 + ((k - 1) * (published - 1) + (total - 1) // 2) // (total - 1)


def step_size_at(k: int, config: AnnealConfig) -> float:
    """s of iteration k (1..iterations): 0.005 · 0.95^⌊j/50⌋ at published try-step j = K(k) − 1
    (utils/optimizer.py L67, where the step counter starts at 0)."""
    j = max(published_step(k, config) - 1, 0)
    return config.step_size * config.decay ** (j // config.step_size_period)


def temperature_at(k: int, config: AnnealConfig) -> float:
    """T of iteration k (1..iterations): 18 · 0.95^⌊K(k)/30⌋ (utils/optimizer.py L105, where
    the counter has already been incremented, so K runs 1..6000)."""
    return config.starting_temperature * config.decay ** (
        published_step(k, config) // config.annealing_period
    )


def dexgraspnet_energy_terms(
    hand,
    obj,
    pose: torch.Tensor,
    contact_index: torch.Tensor,
    object_points: torch.Tensor,
    centre: torch.Tensor,
    config: AnnealConfig,
    plane=None,
) -> dict[str, torch.Tensor]:
    """The DexGraspNet energy of hand poses (B, 9 + A) = [t, 6D rotation, actuated] with contacts
    contact_index (B, 4) into `hand.contact_links`, on object surface samples (M, 3), torques
    about `centre` ((3,) or per candidate (B, 1, 3)), and the table `plane` (a `SupportPlane`,
    a `PlaneBatch` or None); `obj` is an object or an `ObjectBatch`.

    Returns {"fc", "distance", "penetration", "self_penetration", "joints", "table", "total"},
    each (B,).
    """
    weights = config.weights
    actuated = pose[:, 9:]
    wrist = homogeneous(matrix_from_6d(pose[:, 3:9]), pose[:, :3])
    state = hand.forward_kinematics(hand.joints_from_actuated(actuated), wrist)
    contacts = state.contact_points.gather(1, contact_index[..., None].expand(-1, -1, 3))
    distance, gradient = obj.sdf(contacts)
    normals = torch.nn.functional.normalize(gradient, dim=-1).detach()
    parts = {
        "fc": force_closure_energy(contacts - centre.to(contacts), normals),
        "distance": distance.abs().sum(-1),
        "penetration": terms.object_in_hand(hand, state, object_points),
        "self_penetration": terms.self_collision(hand, state),
        "joints": joint_limit_energy(actuated, hand.actuated_lower, hand.actuated_upper),
        "table": terms.table_penetration(hand, state, plane),
    }
    parts["total"] = (
        weights.force_closure * parts["fc"]
        + weights.distance * parts["distance"]
        + weights.penetration * parts["penetration"]
        + weights.self_penetration * parts["self_penetration"]
        + weights.joint_limits * parts["joints"]
        + config.table_weight * parts["table"]
    )
    return parts


@batches_objects
def anneal(
    hand,
    objects: ObjectBatch,
    seeds: Seeds,
    generators: list[torch.Generator],
    config: AnnealConfig | None = None,
) -> Refined:
    """Anneal `seeds` on their objects with DexGraspNet's energy and schedule (module docstring).

    Every random draw is made per object from its own generator; the RMSProp statistic is the
    mean over the whole batch, all objects pooled, as DexGraspNet pools its objects.

    Returns the grasps (wrist (B, 4, 4), actuated (B, A), joints clamped to their limits), the
    baseline pregrasp/squeeze keyframes and records, each (B, ...): the final energy and its
    terms, the acceptance rate, the contact indices (B, 4) into `hand.contact_links`, the energy
    at checkpoints (B, checkpoints + 1) and `rmsprop_group_size`, the number of candidates whose
    squared gradients made the shared RMSProp statistic.
    """
    objects, generators = ObjectBatch.of(objects, len(seeds)), as_generators(generators)
    config = config or AnnealConfig()
    if config.iterations <= 0 or config.schedule_iterations <= 0:
        raise ValueError("AnnealConfig.iterations and schedule_iterations must be positive")
    dtype = hand.dtype
    batch = len(seeds)
    candidates = dexgraspnet_contact_candidates(hand, config.contact_links)
    object_points = objects.surface_samples(config.object_points, generators, dtype)
    centre = objects.centres(dtype)
    plane = objects.planes()
    contacts, options = config.contacts, len(candidates)

    def draw(make) -> torch.Tensor:
        return torch.cat([make(n, g) for n, g in zip(objects.counts, generators, strict=True)])

    wrist0 = seeds.wrist.to(dtype)
    pose = torch.cat(
        [wrist0[:, :3, 3], matrix_to_6d(wrist0[:, :3, :3]), seeds.actuated.to(dtype)], dim=1
    )
    # Indices into `candidates` (DexGraspNet's 0..139), drawn uniformly (initializations.py).
    choice = draw(lambda n, g: torch.randint(options, (n, contacts), generator=g))

    def evaluate(x: torch.Tensor, index: torch.Tensor):
        x = x.detach().requires_grad_(True)
        parts = dexgraspnet_energy_terms(
            hand, objects, x, candidates[index], object_points, centre, config, plane
        )
        (gradient,) = torch.autograd.grad(parts["total"].sum(), x)
        return {k: v.detach() for k, v in parts.items()}, gradient

    parts, gradient = evaluate(pose, choice)
    square_average = torch.zeros(pose.shape[1], dtype=dtype)
    accepted = torch.zeros(batch, dtype=dtype)
    every = max(1, config.iterations // max(config.checkpoints, 1))
    checkpoints = [parts["total"]]

    for k in range(1, config.iterations + 1):
        # try_step (utils/optimizer.py L57-91)
        square_average = (
            config.rmsprop_mu * (gradient**2).mean(0) + (1 - config.rmsprop_mu) * square_average
        )
        proposal = pose - step_size_at(k, config) * gradient / (
            square_average.sqrt() + config.rmsprop_epsilon
        )
        switch = draw(lambda n, g: torch.rand(n, contacts, generator=g))
        switch = switch < config.switch_probability
        redrawn = draw(lambda n, g: torch.randint(options, (n, contacts), generator=g))
        proposal_choice = torch.where(switch, redrawn, choice)
        new_parts, new_gradient = evaluate(proposal, proposal_choice)

        # accept_step (utils/optimizer.py L93-120)
        chance = torch.exp((parts["total"] - new_parts["total"]) / temperature_at(k, config))
        accept = draw(lambda n, g: torch.rand(n, generator=g, dtype=dtype)) < chance
        pose = torch.where(accept[:, None], proposal, pose)
        gradient = torch.where(accept[:, None], new_gradient, gradient)
        choice = torch.where(accept[:, None], proposal_choice, choice)
        parts = {key: torch.where(accept, new_parts[key], v) for key, v in parts.items()}
        accepted += accept.to(dtype)
        if k % every == 0 and len(checkpoints) <= config.checkpoints:
            checkpoints.append(parts["total"])

    wrist = homogeneous(matrix_from_6d(pose[:, 3:9]), pose[:, :3])
    actuated = hand.clamp_actuated(pose[:, 9:])
    records = {f"energy_{k}": v for k, v in parts.items() if k != "total"}
    records |= {
        "energy": parts["total"],
        "acceptance_rate": accepted / config.iterations,
        "contact_index": candidates[choice],
        "energy_checkpoints": torch.stack(checkpoints, dim=1),
        "rmsprop_group_size": torch.full((batch,), batch, dtype=torch.long),
    }
    return Refined.from_grasps(hand, wrist, actuated, records)
