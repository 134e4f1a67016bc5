"""The dexonomy spec resolves, uses only parameters its refiner has, and places the pregrasp 4.5 cm out."""

from __future__ import annotations

from sdx.generation import REFINERS, SEEDERS
from sdx.generation.template import _config
from sdx.registry import get_plugin
from sdx.specs import GeneratorSpec


def test_spec_is_dexonomy():
    spec = get_plugin("sdx.generators", "dexonomy")
    assert isinstance(spec, GeneratorSpec)
    assert spec.seeder in SEEDERS and spec.refiner in REFINERS
    config = _config(None, spec.params["refiner"])  # raises on a parameter the refiner lacks
    assert config.backoff == 0.045
