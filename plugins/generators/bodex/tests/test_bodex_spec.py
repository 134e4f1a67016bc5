"""The bodex spec carries BODex's published parameters, and every one is used."""

from __future__ import annotations

import math

from sdx.generation import REFINERS, SEEDERS
from sdx.generation.bilevel import BODEX_HULL, BilevelConfig, _config
from sdx.registry import get_plugin
from sdx.specs import GeneratorSpec


def test_spec_is_bodex():
    spec = get_plugin("sdx.generators", "bodex")
    assert isinstance(spec, GeneratorSpec)
    assert spec.seeder in SEEDERS and spec.refiner in REFINERS
    assert spec.params["seeder"].keys() == BODEX_HULL.keys()
    for key, value in BODEX_HULL.items():
        assert spec.params["seeder"][key] == value or math.isclose(
            spec.params["seeder"][key], value
        ), key
    config = _config(None, spec.params["refiner"])  # raises on a parameter the refiner lacks
    assert config == BilevelConfig()  # the spec restates the module's published defaults
    assert (config.iterations, config.friction, config.cone_edges, config.wrench_scale) == (
        500,
        0.1,
        8,
        0.2,
    )
    assert config.pressure == (0.01, 1.0) and config.stages == (0.0, 0.6, 0.8)
    assert config.stage_distances == (0.01, 0.01, 0.0)
