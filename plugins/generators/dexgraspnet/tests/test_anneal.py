"""DexGraspNet's annealing: its schedule, its acceptance rule, its contacts, its determinism."""

from __future__ import annotations

import dataclasses
import math

import pytest
import torch
from sdx_gen_dexgraspnet.anneal import AnnealConfig, anneal, step_size_at, temperature_at
from sdx_gen_dexgraspnet.contacts import dexgraspnet_contact_candidates

from sdx.errors import UserError
from sdx.generation import synthesize
from sdx.generation.seeds import hull_seeds
from sdx.hands import load_hand
from sdx.objects.batch import ObjectBatch
from sdx.registry import get_plugin
from sdx.testing import AnalyticBall as Ball

PUBLISHED_FINAL_TEMPERATURE = 18 * 0.95**200
"""T at accept-step 6000 (utils/optimizer.py L105): 6.31e-4."""
PUBLISHED_FINAL_STEP = 0.005 * 0.95**119
"""s at try-step 5999 (utils/optimizer.py L67): 1.117e-5."""


@pytest.fixture(scope="module")
def xhand():
    torch.set_num_threads(1)
    return load_hand("xhand")


@pytest.fixture(scope="module")
def spec():
    return get_plugin("sdx.generators", "dexgraspnet")


def test_anneal_lowers_the_dexgraspnet_energy(xhand, spec):
    ball = Ball(0.04)
    generator = torch.Generator().manual_seed(0)
    seeds = hull_seeds(xhand, ball, 32, generator, spec.seeder_config)
    # The source's periods unscaled: these 120 iterations are its first 120, which carry the hand
    # from the seeds' 0.4 m in (a compressed 120-iteration schedule moves it only ~0.1 m).
    config = AnnealConfig(iterations=120, schedule_iterations=120, checkpoints=4, object_points=256)
    refined = anneal(xhand, ObjectBatch.single(ball, len(seeds)), seeds, [generator], config)
    mean = refined.records["energy_checkpoints"].mean(0)  # (5,) at iterations 0, 30, 60, 90, 120
    assert mean.shape == (5,)
    assert torch.all(mean[1:] <= mean[:-1]), mean
    assert mean[-1] < 0.2 * mean[0]
    assert torch.all(refined.actuated >= xhand.actuated_lower) and torch.all(
        refined.actuated <= xhand.actuated_upper
    )
    assert refined.pregrasp_joints.shape == refined.squeeze_joints.shape == (32, xhand.dof)
    assert torch.all(refined.records["rmsprop_group_size"] == 32)  # one statistic, whole batch


@pytest.mark.parametrize("iterations", [6000, 300, 450, 120, 7])
def test_a_shorter_run_compresses_the_schedule_to_the_published_end(iterations):
    config = AnnealConfig(iterations=iterations)
    assert temperature_at(1, config) == 18.0 and step_size_at(1, config) == 0.005
    assert math.isclose(temperature_at(iterations, config), PUBLISHED_FINAL_TEMPERATURE)
    assert math.isclose(step_size_at(iterations, config), PUBLISHED_FINAL_STEP)
    temperatures = [temperature_at(k, config) for k in range(1, iterations + 1)]
    steps = [step_size_at(k, config) for k in range(1, iterations + 1)]
    assert all(a >= b for a, b in zip(temperatures, temperatures[1:], strict=False))
    assert all(a >= b for a, b in zip(steps, steps[1:], strict=False))


def test_the_quick_scale_ends_at_the_published_temperature(spec):
    quick = spec.at_scale("quick").refiner_config
    assert quick.iterations < 6000 and quick.schedule_iterations == 6000
    assert math.isclose(temperature_at(quick.iterations, quick), PUBLISHED_FINAL_TEMPERATURE)
    assert math.isclose(step_size_at(quick.iterations, quick), PUBLISHED_FINAL_STEP)
    # The source's periods, unscaled, on the same iterations would stop far hotter.
    unscaled = dataclasses.replace(quick, schedule_iterations=quick.iterations)
    assert math.isclose(
        temperature_at(quick.iterations, unscaled), 18 * 0.95 ** (quick.iterations // 30)
    )


def test_the_published_schedule_is_the_sources():
    config = AnnealConfig()
    # try-step j = k - 1 uses 0.95^⌊j/50⌋; accept-step k uses 0.95^⌊k/30⌋.
    assert step_size_at(50, config) == 0.005 and math.isclose(step_size_at(51, config), 0.00475)
    assert temperature_at(29, config) == 18.0 and math.isclose(temperature_at(30, config), 17.1)


def test_a_rejected_candidate_keeps_its_state(xhand, spec):
    ball = Ball(0.04)
    generator = torch.Generator().manual_seed(1)
    seeds = hull_seeds(xhand, ball, 16, generator, spec.seeder_config)
    # At T → 0 only proposals that lower the energy pass; ±0 gives exp(-inf) = 0 for the others.
    config = AnnealConfig(iterations=1, starting_temperature=1e-30, object_points=256)
    refined = anneal(xhand, ObjectBatch.single(ball, len(seeds)), seeds, [generator], config)
    rejected = refined.records["acceptance_rate"] == 0
    assert 0 < int(rejected.sum()) < 16  # the test sees both outcomes
    assert torch.allclose(refined.wrist[rejected], seeds.wrist[rejected], atol=1e-5)
    assert torch.equal(refined.actuated[rejected], seeds.actuated[rejected])
    assert not torch.allclose(refined.wrist[~rejected], seeds.wrist[~rejected], atol=1e-5)


@pytest.mark.parametrize(
    ("hand_name", "links"),
    [
        (
            "xhand",
            {
                f"right_hand_{name}_link"
                for name in ("thumb_rota1", "thumb_rota2", "index_1", "index_2", "mid_1", "mid_2")
                + ("ring_1", "ring_2", "pinky_1", "pinky_2")
            },
        ),
        (  # DexGraspNet mjcf/contact_points.json: 14 links, none on palm, lfmetacarpal, thbase,
            # thproximal or thhub
            "shadow",
            {f"{f}{p}" for f in ("ff", "mf", "rf", "lf") for p in ("proximal", "middle", "distal")}
            | {"thmiddle", "thdistal"},
        ),
    ],
)
def test_contact_candidates_are_on_finger_phalanges_only(hand_name, links):
    hand = load_hand(hand_name)
    index = dexgraspnet_contact_candidates(hand)
    chosen = {hand.contact_links[i] for i in index}
    assert chosen == links
    assert all(hand.contact_fingers[i] != "palm" for i in index)
    assert hand.config.palm_link not in chosen
    # every candidate on those links is offered, none elsewhere
    assert len(index) == sum(link in links for link in hand.contact_links)


def test_contact_links_override_the_rule(xhand):
    links = ("right_hand_index_2_link", "right_hand_thumb_rota2_link")
    index = dexgraspnet_contact_candidates(xhand, links)
    assert {xhand.contact_links[i] for i in index} == set(links)
    with pytest.raises(UserError, match="no contact candidates on link 'right_hand_index_3_link'"):
        dexgraspnet_contact_candidates(xhand, ("right_hand_index_3_link",))


def test_chosen_contacts_stay_among_the_candidates(xhand, spec):
    ball = Ball(0.03)
    small = dataclasses.replace(spec.refiner_config, iterations=10, object_points=128)
    batch = synthesize(xhand, ball, dataclasses.replace(spec, refiner_config=small), 6, seed=2)
    allowed = set(dexgraspnet_contact_candidates(xhand).tolist())
    assert set(batch.records["contact_index"].reshape(-1).tolist()) <= allowed


def test_same_seed_same_output(xhand, spec):
    ball = Ball(0.03)
    small = dataclasses.replace(spec.refiner_config, iterations=20, object_points=128)
    method = dataclasses.replace(spec, refiner_config=small)
    first, second = (synthesize(xhand, ball, method, 4, seed=7) for _ in range(2))
    assert torch.equal(first.grasp_wrist, second.grasp_wrist)
    assert torch.equal(first.grasp_joints, second.grasp_joints)
    for name in ("energy", "contact_index", "acceptance_rate", "energy_checkpoints"):
        assert (first.records[name] == second.records[name]).all(), name
    other = synthesize(xhand, ball, method, 4, seed=8)
    assert not torch.equal(first.grasp_wrist, other.grasp_wrist)
