"""Which of a hand's own links must not collide in simulation, and collision bits that say so.

A hand's primitives overlap where its links meet (a proximal capsule reaches into the palm box
at the knuckle, a thumb capsule sits inside the palm). `sdx.hands.Hand._allowed_link_pairs()`
names the link pairs that may collide: every pair of links with collision geometry except the
same rigid body and links joined through links without geometry. A simulator must filter the
other pairs too, or the overlaps push the links apart at rest (Shadow "explodes" in SAPIEN).

PhysX (SAPIEN) has no pair filter for articulation links, only per-shape bit masks: two shapes
sharing a bit in SAPIEN collision group 2 never collide. `exclusion_bits` covers the excluded
pairs with cliques (sets of links all mutually excluded) and gives every link the bits of its
cliques, so two links share a bit exactly when their pair is excluded.

    pairs = excluded_link_pairs(hand)              # (("palm", "ffproximal"), ...)
    bits = exclusion_bits(pairs, first_bit=1)      # {"palm": 0b110, "ffproximal": 0b10, ...}
"""

from __future__ import annotations

from typing import Any

from sdx.errors import ConfigError


def excluded_link_pairs(hand: Any) -> tuple[tuple[str, str], ...]:
    """Pairs (a, b), a < b, of `hand`'s links with collision geometry that must not collide.

    `hand` is an `sdx.hands.Hand`; the pairs are those not in `hand._allowed_link_pairs()`.
    """
    allowed = hand._allowed_link_pairs()
    links = sorted({p.link for p in hand.config.urdf.primitives})
    return tuple(
        (a, b) for i, a in enumerate(links) for b in links[i + 1 :] if (a, b) not in allowed
    )


def exclusion_bits(
    pairs: tuple[tuple[str, str], ...] | list[tuple[str, str]],
    first_bit: int = 0,
    last_bit: int = 31,
) -> dict[str, int]:
    """Per link a bit mask (bits first_bit..last_bit) such that two links share a bit iff their pair is in `pairs`.

    Greedy edge clique cover: each uncovered pair starts a clique that grows by the link
    excluded from every member, preferring the one that covers most uncovered pairs. Raises a
    ConfigError when the cover needs more bits than the range holds.
    """
    excluded = {frozenset(p) for p in pairs if p[0] != p[1]}
    neighbours: dict[str, set[str]] = {}
    for pair in excluded:
        a, b = sorted(pair)
        neighbours.setdefault(a, set()).add(b)
        neighbours.setdefault(b, set()).add(a)
    uncovered = set(excluded)
    masks: dict[str, int] = {}
    bit = first_bit
    for pair in sorted(excluded, key=sorted):
        if pair not in uncovered:
            continue
        if bit > last_bit:
            raise ConfigError(
                f"the hand's {len(excluded)} excluded link pairs need more than {last_bit - first_bit + 1} "
                "collision bits; simplify its collision geometry (fewer links with primitives)."
            )
        clique = set(pair)
        while True:
            candidates = set.intersection(*(neighbours[m] for m in clique)) - clique
            if not candidates:
                break
            gain = {c: sum(frozenset((c, m)) in uncovered for m in clique) for c in candidates}
            best = max(sorted(candidates), key=lambda c: gain[c])
            clique.add(best)
        for a in clique:
            masks[a] = masks.get(a, 0) | (1 << bit)
            for b in clique:
                uncovered.discard(frozenset((a, b)))
        bit += 1
    return masks


def add_sapien_exclusion_bits(links, masks: dict[str, int]) -> None:
    """OR each SAPIEN link's mask from `masks` (by link name; `exclusion_bits`) into collision
    group 2 of all its shapes, so that links sharing a bit never collide. `links`: SAPIEN
    articulation links (anything with `get_name()` and `get_collision_shapes()`)."""
    for link in links:
        bits = masks.get(link.get_name(), 0)
        for shape in link.get_collision_shapes() if bits else ():
            groups = shape.get_collision_groups()
            groups[2] |= bits
            shape.set_collision_groups(groups)
