"""Seeders and refiners by name, and their typed configs.

A method (`GeneratorSpec`) names a seeder and a refiner. Each is a function whose last
parameter, `config`, is annotated with a frozen dataclass, its config type:

    def hull_seeds(hand, obj, n, generator, config: HullSeedConfig) -> Seeds
    def no_refinement(hand, obj, seeds, generator, config: NoRefinementConfig) -> Refined

A refiner marked with `@batches_objects` takes an `ObjectBatch` (the objects under its
candidates) and one generator per object instead, so candidates of several objects share one
batch (`sdx.generation.synthesize_many`); a marked seeder takes the objects and returns one
`Seeds` per object:

    @batches_objects
    def ground(hand, objects: ObjectBatch, seeds, generators, config: GroundConfig) -> Refined

(the built-in batched refiners still take a single object and generator too).
    @batches_objects
    def human_prior_seeds_many(hand, objects, n, generators, config) -> list[Seeds]

The built-in ones are named in `SEEDERS` / `REFINERS`; a plugin names its own as
"module:function". A spec's config is an instance of that type, or a mapping of values that
replace the type's defaults; mappings are checked key by key, so a misspelt parameter is an
error naming it (`config_from_mapping`).
"""

from __future__ import annotations

import dataclasses
import importlib
import inspect
import typing
from collections.abc import Callable, Mapping
from typing import Any

from sdx.errors import PluginError

BUILTIN_SEEDERS: dict[str, str] = {
    "hull": "sdx.generation.seeds:hull_seeds",
    "human_prior": "sdx.generation.human_seeds:human_prior_seeds_many",
}
"""Seeders the core offers to every method, by name."""
BUILTIN_REFINERS: dict[str, str] = {
    "ground": "sdx.generation.ground:ground",
    "none": "sdx.generation.refined:no_refinement",
}
"""Refiners the core offers to every method, by name."""


def batches_objects(component: Callable) -> Callable:
    """Mark a refiner as taking (hand, objects: ObjectBatch, seeds, generators, config), or a
    seeder as taking (hand, objects: Sequence, n, generators, config) -> list[Seeds]: object g
    (the candidates `objects.rows(g)` of a refiner) draws its random numbers from
    `generators[g]` only, so a candidate's result does not depend on the other objects in its
    batch (beyond a method's own batch statistics)."""
    component.batches_objects = True
    return component


def as_generators(generators) -> list:
    """A batched component's generators: the list itself, or a single generator in a list (the
    older single-object call)."""
    return list(generators) if isinstance(generators, (list, tuple)) else [generators]


def takes_object_batches(refiner: Callable) -> bool:
    """Whether `refiner` was marked with `batches_objects`."""
    return bool(getattr(refiner, "batches_objects", False))


def resolve_component(kind: str, name: str) -> Callable:
    """The seeder or refiner function called `name` (built-in, or "module:function")."""
    table = BUILTIN_SEEDERS if kind == "seeder" else BUILTIN_REFINERS
    target = table.get(name, name)
    if ":" not in target:
        raise PluginError(
            f"unknown {kind} {name!r}; built-in {kind}s: {', '.join(sorted(table))}, "
            "or name one as 'module:function'."
        )
    module, _, attribute = target.partition(":")
    try:
        return getattr(importlib.import_module(module), attribute)
    except (ImportError, AttributeError) as error:
        raise PluginError(
            f"{kind} {name!r} could not be imported ({error}); check the generator plugin."
        ) from error


def config_type(kind: str, name: str, function: Callable) -> type:
    """The dataclass annotated on `function`'s `config` parameter."""
    try:
        annotation = typing.get_type_hints(function).get("config")
    except Exception as error:  # an annotation that does not resolve is the plugin's bug
        raise PluginError(f"{kind} {name!r}: its annotations do not resolve ({error}).") from error
    options = [a for a in typing.get_args(annotation) if a is not type(None)]
    if len(options) == 1:  # `Config | None`
        annotation = options[0]
    if annotation is None or not dataclasses.is_dataclass(annotation):
        raise PluginError(
            f"{kind} {name!r} must take a `config` parameter annotated with a dataclass "
            f"(its signature is {inspect.signature(function)})."
        )
    return annotation


def config_from_mapping(cls: type, values: Mapping[str, Any], where: str) -> Any:
    """An instance of dataclass `cls` from `values` over its defaults, checked key by key.

    Lists become tuples (JSON and YAML have no tuples) and mappings given for a dataclass-typed
    field become that dataclass. `where` names the place the values came from, for the error.
    """
    names = {f.name: f for f in dataclasses.fields(cls)}
    unknown = sorted(set(values) - set(names))
    if unknown:
        raise PluginError(
            f"{where}: {cls.__name__} has no parameter {unknown[0]!r}; its parameters are "
            f"{', '.join(sorted(names))}."
        )
    hints = typing.get_type_hints(cls)
    converted = {}
    for key, value in values.items():
        kind = hints.get(key)
        if isinstance(value, Mapping) and dataclasses.is_dataclass(kind):
            value = config_from_mapping(kind, value, f"{where}.{key}")
        elif isinstance(value, list):
            value = tuple(value)
        converted[key] = value
    try:
        return cls(**converted)
    except (TypeError, ValueError) as error:
        raise PluginError(f"{where}: {error}") from error


def with_overrides(config: Any, values: Mapping[str, Any], where: str) -> Any:
    """`config` with the fields in `values` replaced, checked as `config_from_mapping` does."""
    merged = {f.name: getattr(config, f.name) for f in dataclasses.fields(config)}
    for key, value in values.items():
        base = merged.get(key)
        if isinstance(value, Mapping) and dataclasses.is_dataclass(base):
            value = with_overrides(base, value, f"{where}.{key}")
        merged[key] = value
    return config_from_mapping(type(config), merged, where)


def resolve_config(kind: str, name: str, given: Any, where: str) -> Any:
    """The config instance for component `name`: `given` itself if it is one, its type's
    defaults replaced by `given` if it is a mapping, the defaults if it is None."""
    cls = config_type(kind, name, resolve_component(kind, name))
    if given is None:
        return cls()
    if isinstance(given, Mapping):
        return config_from_mapping(cls, given, where)
    if not isinstance(given, cls):
        raise PluginError(
            f"{where}: expected a {cls.__name__} for {kind} {name!r}, got {type(given).__name__}."
        )
    return given


def config_record(config: Any) -> dict[str, Any]:
    """A JSON-able dict of a config (nested dataclasses as dicts, tuples as lists)."""

    def plain(value):
        if dataclasses.is_dataclass(value):
            return {f.name: plain(getattr(value, f.name)) for f in dataclasses.fields(value)}
        if isinstance(value, (tuple, list)):
            return [plain(v) for v in value]
        return value

    return plain(config)
