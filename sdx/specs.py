"""Plugin specs: what an entry point in `sdx.hands`, `sdx.simulators` or `sdx.generators` resolves to.

A spec is a small frozen dataclass, cheap to load. Heavy objects (a `Hand` with its kinematic chain,
a simulator with its scene) are built later by `spec.build(...)`, so listing plugins stays fast.

Example, in a plugin's `__init__.py`::

    from pathlib import Path
    from sdx.specs import HandSpec
    spec = HandSpec(name="myhand", config=Path(__file__).parent / "hand.yaml")

and in its `pyproject.toml`::

    [project.entry-points."sdx.hands"]
    myhand = "sdx_hand_myhand:spec"
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any


def _resolve(target: str) -> Any:
    """Import `"package.module:attribute"` and return the attribute."""
    module_name, _, attribute = target.partition(":")
    module = importlib.import_module(module_name)
    return getattr(module, attribute) if attribute else module


@dataclass(frozen=True)
class HandSpec:
    """A robot hand: a hand.yaml (which names its URDF) inside the plugin package."""

    name: str
    """The name users type (`--hand NAME`); must equal `name` in the hand.yaml."""
    config: Path
    """Path of the hand.yaml file."""
    description: str = ""
    """One line shown by `sdx hands list`."""

    def build(self, dtype: Any = None, device: Any = "cpu") -> Any:
        """Load the hand.yaml and URDF and return a runtime `sdx.hands.Hand`."""
        from sdx.hands import Hand, load_hand_config

        return Hand(load_hand_config(self.config), dtype=dtype, device=device)


@dataclass(frozen=True)
class SimulatorSpec:
    """A physics simulator that plays grasp keyframes and returns verdicts and trajectories."""

    name: str
    """The name users type (`--sim NAME`)."""
    factory: str
    """`"module:callable"` returning an object implementing `sdx.simulation.Simulator`."""
    description: str = ""
    """One line shown by `sdx simulators list`."""
    requires: tuple[str, ...] = ()
    """Distributions that must be importable (module names); a missing one is named in the error."""

    def build(self, **options: Any) -> Any:
        return _resolve(self.factory)(**options)


@dataclass(frozen=True)
class GeneratorSpec:
    """A grasp-synthesis method: a named composition of a seeder and a refiner (DESIGN.md §2)."""

    name: str
    """The name users type (`--method NAME`)."""
    seeder: str
    """Seeder name (e.g. "hull", "human_prior", "template")."""
    refiner: str
    """Refiner name (e.g. "ground", "anneal", "bilevel", "template_fit", "none")."""
    params: dict[str, Any] = field(default_factory=dict)
    """Method parameters, passed to the seeder and the refiner; recorded with every run."""
    description: str = ""
    """One line shown by `sdx generators list`."""
    artifact: str = "pose"
    """What the method emits in the paper's table: "pose" or "trajectory"."""
    bimanual: bool = False
    """Whether the method plans for two hands."""

    def __hash__(self) -> int:  # params is a dict; hash by name, names are unique in the registry
        return hash((self.name, self.seeder, self.refiner))


SPEC_TYPES: dict[str, type] = {
    "sdx.hands": HandSpec,
    "sdx.simulators": SimulatorSpec,
    "sdx.generators": GeneratorSpec,
}
"""Entry-point group -> the spec type its entry points must resolve to."""
