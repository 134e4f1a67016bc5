"""Every reference in the code and docs leads to a file in the repository: no citation of notes
outside it, every `docs/X.md` cited exists, and every `docs/X.md §N` names one of its headings."""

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
CITATION = re.compile(r"docs/([A-Za-z0-9_-]+\.md)(?: §(\d+))?")
OUTSIDE = re.compile(
    r"(?<![\w/])(DESIGN(\.md| §)|STYLE\.md|\.\./shared|shared/facts|facts/\w+\.md)"
)


def _texts():
    for path in SOURCES:
        if path == Path(__file__).resolve():
            continue
        yield path, path.read_text(encoding="utf-8")


def test_nothing_cites_notes_outside_the_repository():
    found = [
        f"{path.relative_to(ROOT)}:{text.count(chr(10), 0, m.start()) + 1}: {m.group(0)}"
        for path, text in _texts()
        for m in OUTSIDE.finditer(text)
    ]
    assert not found, "\n".join(found)


def test_every_cited_doc_and_section_exists():
    headings: dict[str, set[str]] = {}
    missing = []
    for path, text in _texts():
        for m in CITATION.finditer(text):
            name, section = m.groups()
            doc = ROOT / "docs" / name
            if not doc.is_file():
                missing.append(f"{path.relative_to(ROOT)}: {m.group(0)} (no such file)")
                continue
            if section is None:
                continue
            if name not in headings:
                headings[name] = set(re.findall(r"^#+ (\d+)\.", doc.read_text(), re.M))
            if section not in headings[name]:
                missing.append(f"{path.relative_to(ROOT)}: {m.group(0)} (no heading '{section}.')")
    assert not missing, "\n".join(missing)
