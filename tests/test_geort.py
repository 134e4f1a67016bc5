"""GeoRT's learned retargeting map g_ψ (sdx.generation.geort): training, storage, properties."""

from __future__ import annotations

import dataclasses

import pytest
import torch

from sdx.generation import geort
from sdx.generation.geort import GeoRTConfig, geort_map, hand_frame, map_key, train_geort
from sdx.hands import load_hand
from sdx.human import HumanHand

TINY = GeoRTConfig(
    steps=3, batch=16, hidden=8, human_samples=64, robot_samples=256, coverage_samples=32
)


@pytest.fixture(scope="module")
def xhand():
    return load_hand("xhand")


def test_training_is_deterministic_for_a_seed(xhand):
    first, losses = train_geort(xhand, TINY)
    second, _ = train_geort(xhand, TINY)
    for (name, a), (_, b) in zip(
        first.state_dict().items(), second.state_dict().items(), strict=True
    ):
        assert torch.equal(a, b), name
    assert set(losses[-1]) == {"step", "direction", "coverage", "flatness", "pinch", "self"}
    other, _ = train_geort(xhand, dataclasses.replace(TINY, seed=1))
    assert not torch.equal(first.nets[0][0].weight, other.nets[0][0].weight)


def test_the_map_stays_inside_the_joint_ranges(xhand):
    model, _ = train_geort(xhand, TINY)
    tips = torch.randn(50, len(model.joints), 3) * 1e3  # saturates every tanh
    z = model(tips)
    assert (z >= xhand.actuated_lower.float()).all() and (z <= xhand.actuated_upper.float()).all()
    assert ((z == xhand.actuated_lower.float()) | (z == xhand.actuated_upper.float())).any()
    free = sorted(set(range(len(xhand.actuated_names))) - {j for js in model.joints for j in js})
    open_preset = xhand.preset("open").float()
    assert torch.equal(z[:, free], open_preset[free].expand(len(z), -1))


def test_key_follows_the_config_and_the_hand(xhand):
    key = map_key(xhand, TINY)
    assert key == map_key(xhand, TINY)
    assert key != map_key(xhand, dataclasses.replace(TINY, w_pinch=2.0))
    assert key != map_key(load_hand("xhand_left"), TINY)


def test_a_trained_map_is_cached_and_read_back(xhand, tmp_path, monkeypatch):
    monkeypatch.setenv("SDX_CACHE", str(tmp_path))
    monkeypatch.setattr(geort, "_MAPS", {})
    trained = geort_map(xhand, TINY)
    assert list(tmp_path.rglob("*.sdx")), "the map was not written to the cache"
    monkeypatch.setattr(geort, "_MAPS", {})
    monkeypatch.setattr(geort, "train_geort", lambda *a, **k: pytest.fail("trained again"))
    read = geort_map(xhand, TINY)
    tips = torch.randn(20, len(trained.joints), 3) * 0.05
    assert torch.equal(trained(tips), read(tips))


def _installed_hands() -> list[str]:
    from sdx.registry import find_plugins

    return sorted(find_plugins("sdx.hands"))


@pytest.mark.parametrize("name", _installed_hands())
def test_builtin_hands_ship_their_map(name):
    """A built-in hand's trained map is in its plugin (`python -m sdx.generation.geort NAME`
    rewrites it when the hand's kinematics or the config change), so no user trains it."""
    hand = load_hand(name)
    path = geort.shipped_map_path(hand, map_key(hand, GeoRTConfig()))
    assert path.is_file(), f"{path} is missing: run `python -m sdx.generation.geort {name}`"


def _human_tips_and_robot_tips(hand, angles):
    human = HumanHand(dtype=torch.float64)
    frame = hand_frame(hand, human)
    local = human.local_keypoints(angles)
    z = geort.geort_joints(hand, local)
    with torch.no_grad():
        robot = hand.forward_kinematics(hand.joints_from_actuated(z)).keypoints
    return frame, frame.tips(local), robot[:, list(frame.robot_tips)].double()


def test_shipped_xhand_map_keeps_pinches_and_directions(xhand, monkeypatch):
    """The properties GeoRT trains for, on human poses the map has not seen: pinched human
    fingertips map to robot fingertips far closer than unpinched ones do, and a fingertip that
    moves a little moves the robot fingertip the same way."""
    monkeypatch.setattr(geort, "train_geort", lambda *a, **k: pytest.fail("no shipped map"))
    human = HumanHand(dtype=torch.float64)
    generator = torch.Generator().manual_seed(123)
    angles = human.lower + torch.rand(
        4000, human.num_joints, generator=generator, dtype=torch.float64
    ) * (human.upper - human.lower)
    frame, human_tips, robot_tips = _human_tips_and_robot_tips(xhand, angles)
    thumb, index = frame.fingers.index("thumb"), frame.fingers.index("index")
    human_gap = (human_tips[:, thumb] - human_tips[:, index]).norm(dim=-1)
    robot_gap = (robot_tips[:, thumb] - robot_tips[:, index]).norm(dim=-1)
    pinched, apart = human_gap < 0.015, human_gap > 0.06
    assert pinched.sum() >= 10 and apart.sum() >= 10
    assert robot_gap[pinched].median() < 0.5 * robot_gap[apart].median()

    step = torch.zeros_like(angles)
    step[:, 4 * 1 + 1 : 4 * 1 + 4] = 0.05  # flex the index finger's three joints by 0.05 rad
    _, moved_human, moved_robot = _human_tips_and_robot_tips(xhand, human.clamp(angles + step))
    d_human = moved_human[:, index] - human_tips[:, index]
    d_robot = moved_robot[:, index] - robot_tips[:, index]
    moving = (d_human.norm(dim=-1) > 1e-3) & (d_robot.norm(dim=-1) > 1e-4)
    cosine = torch.nn.functional.cosine_similarity(d_human[moving], d_robot[moving], dim=-1)
    assert moving.sum() > 1000 and cosine.median() > 0.5


def test_key_reads_the_hand_files_not_computed_floats(xhand):
    """The key of a shipped map must be the same on every machine, so it hashes the hand's files
    as parsed; it follows what the map depends on and ignores what it does not."""
    from sdx.hands.config import load_hand_config
    from sdx.hands.model import Hand

    path = xhand.config.path
    assert geort.hand_fingerprint(Hand(load_hand_config(path))) == geort.hand_fingerprint(xhand)
    renamed = Hand(load_hand_config(path, {"description": "another text", "friction": 0.3}))
    assert geort.hand_fingerprint(renamed) == geort.hand_fingerprint(xhand)
    keypoints = {
        k: {"link": link, "xyz": list(xyz)} for k, (link, xyz) in xhand.config.keypoints.items()
    }
    keypoints["index_tip"]["xyz"][0] += 0.001
    moved = Hand(load_hand_config(path, {"keypoints": keypoints}))
    assert geort.hand_fingerprint(moved) != geort.hand_fingerprint(xhand)
