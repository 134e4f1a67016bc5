"""Find plugins through entry points, load them lazily, and record where each came from.

Built-in and third-party plugins are found the same way: an entry point in one of the groups
`sdx.hands`, `sdx.simulators`, `sdx.generators` that resolves to a spec (see `sdx.specs`).
Nothing is imported until a plugin is asked for or listed.

    >>> from sdx.registry import get_plugin
    >>> spec = get_plugin("sdx.hands", "xhand")          # a HandSpec
    >>> hand = spec.build()
"""

from __future__ import annotations

import difflib
from dataclasses import dataclass
from importlib import metadata
from typing import Any

from sdx.errors import PluginError
from sdx.specs import SPEC_TYPES

GROUP_NOUNS = {"sdx.hands": "hand", "sdx.simulators": "simulator", "sdx.generators": "method"}


@dataclass(frozen=True)
class PluginRecord:
    """One entry point found in a group, before or after loading it."""

    group: str
    """Entry-point group, e.g. "sdx.hands"."""
    name: str
    """Plugin name as users type it."""
    target: str
    """What the entry point names, "module:attribute"."""
    distribution: str
    """The distribution (pip package) that declares it."""
    version: str
    """That distribution's version."""

    @property
    def provenance(self) -> dict[str, str]:
        """What every result records about the plugin that produced it."""
        return {
            "plugin": self.name,
            "group": self.group,
            "distribution": self.distribution,
            "version": self.version,
        }


def _entry_points(group: str) -> list[tuple[metadata.EntryPoint, str, str]]:
    found = []
    for dist in metadata.distributions():
        for ep in dist.entry_points:
            if ep.group == group:
                found.append((ep, dist.metadata["Name"], dist.version))
    return found


def find_plugins(group: str) -> dict[str, list[PluginRecord]]:
    """All entry points of `group` by name; a name with two records is a conflict."""
    if group not in SPEC_TYPES:
        raise ValueError(f"unknown plugin group {group!r}")
    by_name: dict[str, list[PluginRecord]] = {}
    seen: set[tuple[str, str]] = set()
    for ep, dist_name, version in _entry_points(group):
        # The same distribution can be visible twice on sys.path (e.g. editable + build dir).
        if (ep.name, dist_name) in seen:
            continue
        seen.add((ep.name, dist_name))
        record = PluginRecord(group, ep.name, ep.value, dist_name, version)
        by_name.setdefault(ep.name, []).append(record)
    return {
        name: sorted(records, key=lambda r: r.distribution)
        for name, records in sorted(by_name.items())
    }


def load_record(record: PluginRecord) -> Any:
    """Import the entry point of `record` and check that it is the group's spec type."""
    expected = SPEC_TYPES[record.group]
    try:
        value = metadata.EntryPoint(record.name, record.target, record.group).load()
    except Exception as error:  # a broken plugin must not break discovery of the others
        raise PluginError(
            f"{GROUP_NOUNS[record.group]} plugin {record.name!r} from {record.distribution} "
            f"failed to load ({type(error).__name__}: {error}); reinstall or fix that package."
        ) from error
    if not isinstance(value, expected):
        raise PluginError(
            f"{GROUP_NOUNS[record.group]} plugin {record.name!r} from {record.distribution} "
            f"points at a {type(value).__name__}, not a {expected.__name__}; its entry point "
            f"{record.target!r} must name a {expected.__name__}."
        )
    if value.name != record.name:
        raise PluginError(
            f"{GROUP_NOUNS[record.group]} plugin {record.name!r} from {record.distribution} "
            f"declares the name {value.name!r}; the entry-point name and the spec name must match."
        )
    return value


def find_record(group: str, name: str) -> PluginRecord:
    """The unique record for `name`, or a PluginError with a suggestion or the conflict."""
    plugins = find_plugins(group)
    noun = GROUP_NOUNS[group]
    if name not in plugins:
        close = difflib.get_close_matches(name, list(plugins), n=1, cutoff=0.5)
        hint = (
            f"; did you mean {close[0]!r}?"
            if close
            else (f"; installed: {', '.join(plugins) or 'none'}.")
        )
        raise PluginError(f"no {noun} {name!r}{hint}")
    records = plugins[name]
    if len(records) > 1:
        dists = " and ".join(f"{r.distribution} {r.version}" for r in records)
        raise PluginError(f"{noun} {name!r} is provided by both {dists}; uninstall one of them.")
    return records[0]


def get_plugin(group: str, name: str) -> Any:
    """Load the spec of plugin `name` in `group`."""
    return load_record(find_record(group, name))
