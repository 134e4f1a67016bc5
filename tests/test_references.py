"""Every reference in the code and docs leads to a file in the repository: each Markdown file
named by path (or by an upper-case name, as READMEs are) exists, nothing is named through a
parent-relative path, and every `docs/<name>.md §N` names one of that file's headings."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SOURCES = [
    p
    for folder in ("sdx", "plugins", "tests", "benchmarks", "docs")
    for p in (ROOT / folder).rglob("*")
    if p.suffix in {".py", ".md", ".yaml", ".toml"} and ".egg-info" not in str(p)
] + [ROOT / "README.md"]
NAMED = re.compile(r"(?<![\w./-])((?:[\w-]+/)+[\w-]+\.md|[A-Z][A-Z0-9_-]*\.md)\b")
"""A Markdown file named by a path (`docs/metrics.md`) or by an upper-case name (`README.md`)."""
PARENT = re.compile(r"(?<![\w.])\.\.[/\\]")
"""A path that climbs out of where it is written."""
SECTION = re.compile(r"docs/([\w-]+\.md) §(\d+)")


def _texts():
    for path in SOURCES:
        yield path, path.read_text(encoding="utf-8")


def _where(path: Path, text: str, match: re.Match) -> str:
    return f"{path.relative_to(ROOT)}:{text.count(chr(10), 0, match.start()) + 1}: {match.group(0)}"


def test_every_named_document_is_in_the_repository():
    missing = [
        _where(path, text, m)
        for path, text in _texts()
        for m in NAMED.finditer(text)
        if not any((base / m.group(1)).is_file() for base in (ROOT, path.parent))
    ]
    climbing = [_where(path, text, m) for path, text in _texts() for m in PARENT.finditer(text)]
    assert not missing and not climbing, "\n".join(missing + climbing)


def test_every_cited_section_exists():
    headings: dict[str, set[str]] = {}
    missing = []
    for path, text in _texts():
        for m in SECTION.finditer(text):
            name, section = m.groups()
            if name not in headings:
                doc = (ROOT / "docs" / name).read_text()
                headings[name] = set(re.findall(r"^#+ (\d+)\.", doc, re.M))
            if section not in headings[name]:
                missing.append(f"{_where(path, text, m)} (no heading '{section}.')")
    assert not missing, "\n".join(missing)
