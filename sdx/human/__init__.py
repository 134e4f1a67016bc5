"""The human side of SynManDex: a human hand model, human pre-grasp data and the diffusion prior.

>>> from sdx.human import HumanHand, load_default_prior
>>> prior = load_default_prior()
>>> pregrasp = prior.sample(obj, n=16, seed=0)       # obj from sdx.objects
>>> pregrasp.keypoints.shape                          # (16, 21, 3), object frame
"""

from __future__ import annotations

from sdx.human.hand import (
    FINGERS,
    GRASP_TYPES,
    JOINT_LIMITS,
    JOINT_NAMES,
    KEYPOINT_NAMES,
    NUM_JOINTS,
    HandPlausibility,
    HumanHand,
    human_keypoints,
)

__all__ = [
    "FINGERS",
    "GRASP_TYPES",
    "JOINT_LIMITS",
    "JOINT_NAMES",
    "KEYPOINT_NAMES",
    "NUM_JOINTS",
    "HandPlausibility",
    "HumanHand",
    "human_keypoints",
]
