"""The dexgraspnet spec carries DexGraspNet's published parameters, and every one is used."""

from __future__ import annotations

import math

from sdx.generation import REFINERS, SEEDERS
from sdx.generation.anneal import DEXGRASPNET_HULL, AnnealConfig, _config
from sdx.registry import get_plugin
from sdx.specs import GeneratorSpec


def test_spec_is_dexgraspnet():
    spec = get_plugin("sdx.generators", "dexgraspnet")
    assert isinstance(spec, GeneratorSpec)
    assert spec.seeder in SEEDERS and spec.refiner in REFINERS
    assert spec.params["seeder"] == DEXGRASPNET_HULL
    config = _config(None, spec.params["refiner"])  # raises on a parameter the refiner lacks
    published = AnnealConfig(iterations=config.iterations)
    assert config == published  # the spec restates the module's published defaults
    assert (config.step_size, config.step_size_period, config.rmsprop_mu) == (0.005, 50, 0.98)
    assert (config.starting_temperature, config.annealing_period, config.decay) == (18.0, 30, 0.95)
    assert (config.switch_probability, config.contacts, config.object_points) == (0.5, 4, 2000)
    weights = config.weights
    assert (
        weights.force_closure,
        weights.distance,
        weights.penetration,
        weights.self_penetration,
        weights.joint_limits,
    ) == (1.0, 100.0, 100.0, 10.0, 1.0)
    assert math.isclose(spec.params["seeder"]["jitter"], math.pi / 6)
