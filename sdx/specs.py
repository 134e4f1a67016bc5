"""Plugin specs: what an entry point in `sdx.hands`, `sdx.simulators` or `sdx.generators` resolves to.

A spec is a small frozen dataclass, cheap to load. Heavy objects are built later (a hand by
`sdx.hands.load_hand`, a simulator by `spec.build(...)`), so listing plugins stays fast.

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
    """One line shown by `sdx hands list`. (`sdx.hands.load_hand(name)` builds the hand.)"""
    overrides: dict[str, Any] = field(default_factory=dict)
    """hand.yaml top-level keys replaced before it is validated: a variant of a hand (its own
    `name`, another `urdf`) without a second copy of the file."""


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
    """A grasp-synthesis method: a named composition of a seeder and a refiner (docs/design.md §2).

    The configs are checked when the spec is made, that is when its plugin loads: a config
    given as a mapping becomes the component's config type, and a key that type lacks is a
    `PluginError` naming it. Example, in a plugin's `__init__.py`::

        from sdx_gen_mine.refine import MyRefinerConfig
        spec = GeneratorSpec(
            name="mine", seeder="hull", refiner="sdx_gen_mine.refine:refine",
            seeder_config={"distance": (0.05, 0.1)}, refiner_config=MyRefinerConfig(steps=200),
            scales={"quick": {"refiner": {"steps": 50}}},
        )
    """

    name: str
    """The name users type (`--method NAME`)."""
    seeder: str
    """Seeder: a built-in name ("hull", "human_prior") or "module:function"."""
    refiner: str
    """Refiner: a built-in name ("ground", "none") or "module:function"."""
    seeder_config: Any = None
    """The seeder's config: an instance of its config type, or a mapping of values replacing
    that type's defaults (None: the defaults). Recorded with every run."""
    refiner_config: Any = None
    """The refiner's config, as `seeder_config`."""
    scales: dict[str, dict[str, dict[str, Any]]] = field(default_factory=dict)
    """Per bench scale ("quick", "paper"), values replacing the configs' at that scale:
    {"seeder": {...}, "refiner": {...}}; the scale a method is published at needs none."""
    description: str = ""
    """One line shown by `sdx generators list`."""
    artifact: str = "pose"
    """What the method emits in the paper's table: "pose" or "trajectory"."""
    bimanual: bool = False
    """Whether the method plans for two hands."""

    def __post_init__(self) -> None:
        from sdx.errors import PluginError
        from sdx.generation.components import resolve_config, with_overrides

        where = f"generator {self.name!r}"
        seeder = resolve_config("seeder", self.seeder, self.seeder_config, f"{where} seeder_config")
        refiner = resolve_config(
            "refiner", self.refiner, self.refiner_config, f"{where} refiner_config"
        )
        object.__setattr__(self, "seeder_config", seeder)
        object.__setattr__(self, "refiner_config", refiner)
        for scale, parts in self.scales.items():
            unknown = sorted(set(parts) - {"seeder", "refiner"})
            if unknown:
                raise PluginError(
                    f"{where} scales.{scale}: unknown part {unknown[0]!r}; "
                    "use 'seeder' and 'refiner'."
                )
            with_overrides(seeder, parts.get("seeder", {}), f"{where} scales.{scale}.seeder")
            with_overrides(refiner, parts.get("refiner", {}), f"{where} scales.{scale}.refiner")

    def at_scale(self, scale: str) -> GeneratorSpec:
        """This method with the values its plugin sets for bench scale `scale`."""
        from dataclasses import replace

        from sdx.generation.components import with_overrides

        parts = self.scales.get(scale)
        if not parts:
            return self
        where = f"generator {self.name!r} scales.{scale}"
        return replace(
            self,
            seeder_config=with_overrides(self.seeder_config, parts.get("seeder", {}), where),
            refiner_config=with_overrides(self.refiner_config, parts.get("refiner", {}), where),
        )

    def record(self) -> dict[str, Any]:
        """The method as plain data: names, configs and scales, for provenance and listings."""
        from sdx.generation.components import config_record

        return {
            "seeder": self.seeder,
            "refiner": self.refiner,
            "seeder_config": config_record(self.seeder_config),
            "refiner_config": config_record(self.refiner_config),
            "scales": self.scales,
        }

    def __hash__(self) -> int:  # configs may hold tensors or dicts; names are unique anyway
        return hash((self.name, self.seeder, self.refiner))


SPEC_TYPES: dict[str, type] = {
    "sdx.hands": HandSpec,
    "sdx.simulators": SimulatorSpec,
    "sdx.generators": GeneratorSpec,
}
"""Entry-point group -> the spec type its entry points must resolve to."""
