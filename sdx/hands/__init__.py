"""Robot hands: hand.yaml + URDF (config), and the batched torch runtime (model).

>>> from sdx.hands import load_hand
>>> hand = load_hand("xhand")                      # an installed plugin
>>> hand = load_hand("./my_hand/hand.yaml")        # or a local file, no install needed
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

from sdx._lazy import lazy_exports

if TYPE_CHECKING:
    from sdx.hands.config import HandConfig
    from sdx.hands.model import Hand

_EXPORTS = {
    **dict.fromkeys(("KEYPOINT_NAMES", "HandConfig", "load_hand_config"), "sdx.hands.config"),
    **dict.fromkeys(("Hand", "HandState"), "sdx.hands.model"),
}
__all__ = [*_EXPORTS, "load_hand", "resolve_hand", "is_hand_path"]
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)


def is_hand_path(name_or_path: str | Path) -> bool:
    """Whether `--hand` names a file rather than an installed plugin."""
    if isinstance(name_or_path, Path):
        return True
    return (
        name_or_path.endswith((".yaml", ".yml"))
        or "/" in name_or_path
        or Path(name_or_path).is_file()
    )


def resolve_hand(name_or_path: str | Path) -> tuple[HandConfig, dict[str, str]]:
    """The HandConfig for a plugin name or a hand.yaml path, and its provenance record."""
    from sdx.hands.config import load_hand_config

    if is_hand_path(name_or_path):
        config = load_hand_config(name_or_path)
        return config, {
            "plugin": config.name,
            "group": "sdx.hands",
            "distribution": f"path:{config.path}",
            "version": "local",
        }
    from sdx.registry import find_record, load_record

    record = find_record("sdx.hands", name_or_path)
    spec = load_record(record)
    config = load_hand_config(spec.config, spec.overrides)
    if config.name != spec.name:
        from sdx.errors import ConfigError

        raise ConfigError(
            f"{config.path}: `name` is {config.name!r} but the plugin registers it as {spec.name!r}; make them equal."
        )
    return config, record.provenance


def load_hand(name_or_path: str | Path, dtype=None, device="cpu", **options) -> Hand:
    """Build a `Hand` from an installed plugin's name or from a hand.yaml path."""
    from sdx.hands.model import Hand

    config, provenance = resolve_hand(name_or_path)
    hand = Hand(config, dtype=dtype, device=device, **options)
    hand.provenance = provenance
    return hand
