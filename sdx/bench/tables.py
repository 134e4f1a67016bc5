"""Comparison tables from data: a table spec (sdx/bench/table_specs/*.yaml) applied to run results.

A spec names its rows (methods, or hands for a per-hand table), its columns (a record key and a
statistic), a caption template, and the paper's numbers, which are rendered in their own
clearly labelled columns and never mixed with measured values. Rendering: terminal text,
Markdown, CSV, JSON and LaTeX.
"""

from __future__ import annotations

import csv
import io
import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from sdx.errors import ConfigError

TABLES_DIR = Path(__file__).resolve().parent / "table_specs"
"""Where the built-in table specs live (package data: sdx/bench/table_specs/*.yaml)."""
STAGES = ("metrics", "human_likeness", "bench", "admit", "multidex")
"""What a table may ask each work unit to run (`sdx.bench.stages`), in the order they run."""
STATS = (
    "mean",
    "median",
    "rate",
    "objects_with_any",
    "count_of_total",
    "joint_std",
    "time_per_grasp",
)
KINDS = ("methods", "funnel", "per_hand")
FUNNEL_STAGES = (
    ("grounded", "Grounded FC"),
    ("ik_valid", "IK-valid"),
    ("lift_admitted", "Lift-admitted"),
)


@dataclass(frozen=True)
class Column:
    key: str
    """Record name (or spec attribute with `from: spec`)."""
    header: str
    stat: str = "mean"
    format: str = "{:.3f}"
    source: str = "records"
    """"records" or "spec"."""


@dataclass(frozen=True)
class TableSpec:
    name: str
    title: str
    kind: str
    rows: tuple[str, ...]
    """Methods (kind methods/funnel) or hands (kind per_hand)."""
    columns: tuple[Column, ...]
    caption: str
    paper: dict[str, Any]
    labels: dict[str, str] = field(default_factory=dict)
    variants: dict[str, dict[str, str]] = field(default_factory=dict)
    hand: str | None = None
    """Fixed hand for the table (e.g. shadow-seed), else the bench's --hand."""
    method: str | None = None
    """The method of a per-hand table."""
    stages: tuple[str, ...] = ("metrics",)
    """What each object of the table's rows needs run (`STAGES`; metrics always)."""


def load_table_spec(path: Path) -> TableSpec:
    try:
        raw = yaml.safe_load(Path(path).read_text())
    except (OSError, yaml.YAMLError) as error:
        raise ConfigError(f"table spec {path} could not be read ({error}).") from error
    allowed = {
        "name",
        "title",
        "kind",
        "methods",
        "hands",
        "method",
        "hand",
        "columns",
        "caption",
        "paper",
        "labels",
        "variants",
        "stages",
    }
    unknown = set(raw) - allowed
    if unknown:
        raise ConfigError(
            f"{path}: unknown key {sorted(unknown)[0]!r}; allowed: {', '.join(sorted(allowed))}."
        )
    kind = raw.get("kind", "methods")
    if kind not in KINDS:
        raise ConfigError(f"{path}: `kind` is {kind!r}; use one of {', '.join(KINDS)}.")
    columns = []
    for i, c in enumerate(raw.get("columns", [])):
        stat = c.get("stat", "mean")
        if stat not in STATS:
            raise ConfigError(
                f"{path}: `columns[{i}].stat` is {stat!r}; use one of {', '.join(STATS)}."
            )
        columns.append(
            Column(c["key"], c["header"], stat, c.get("format", "{:.3f}"), c.get("from", "records"))
        )
    stages = raw.get("stages", ["metrics"])
    if not isinstance(stages, list) or any(s not in STAGES for s in stages):
        raise ConfigError(
            f"{path}: `stages` is {stages!r}; give a list of {', '.join(STAGES)} (the work each "
            "object needs for the table's columns)."
        )
    rows = raw.get("hands") if kind == "per_hand" else raw.get("methods")
    if not rows:
        raise ConfigError(
            f"{path}: a table needs `{'hands' if kind == 'per_hand' else 'methods'}`."
        )
    return TableSpec(
        name=raw["name"],
        title=raw.get("title", raw["name"]),
        kind=kind,
        rows=tuple(rows),
        columns=tuple(columns),
        caption=" ".join(str(raw.get("caption", "")).split()),
        paper=raw.get("paper") or {},
        labels=raw.get("labels") or {},
        variants=raw.get("variants") or {},
        hand=raw.get("hand"),
        method=raw.get("method"),
        stages=tuple(dict.fromkeys(["metrics", *stages])),
    )


def builtin_tables() -> dict[str, TableSpec]:
    return {
        spec.name: spec for spec in (load_table_spec(p) for p in sorted(TABLES_DIR.glob("*.yaml")))
    }


# ---------------------------------------------------------------------------- statistics


class Rate(float):
    """A measured share that remembers its counts, so tables can print its Wilson interval."""

    def __new__(cls, successes: float, total: int):
        rate = super().__new__(cls, successes / total if total else float("nan"))
        rate.successes, rate.total = float(successes), int(total)
        return rate

    def wilson(self, z: float = 1.959964) -> tuple[float, float]:
        """The Wilson score interval (95 % by default) of the share."""
        n = self.total
        if n == 0:
            return float("nan"), float("nan")
        p = self.successes / n
        centre = (p + z * z / (2 * n)) / (1 + z * z / n)
        half = z * np.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
        return max(0.0, centre - half), min(1.0, centre + half)


def _concat(batches, key: str) -> np.ndarray | None:
    parts = [np.asarray(b.records[key], dtype=float) for b in batches if key in b.records]
    return np.concatenate(parts) if parts else None


def column_value(column: Column, batches: list, spec_obj: Any = None) -> Any:
    """The measured value of one column over a row's result batches (None when not measured)."""
    if column.source == "spec":
        value = getattr(spec_obj, column.key, None)
        return (
            None
            if value is None
            else ("yes" if value is True else "no" if value is False else value)
        )
    if not batches:
        return None
    if column.stat == "joint_std":
        return float(
            np.mean([b.grasp_joints.double().std(0).mean().item() for b in batches if len(b) > 1])
        )
    if column.stat == "time_per_grasp":
        total = sum(b.meta.get("time_total_s", np.nan) for b in batches)
        return total / max(sum(len(b) for b in batches), 1)
    if column.stat == "objects_with_any":
        flags = [bool(np.any(b.records[column.key])) for b in batches if column.key in b.records]
        return None if not flags else float(np.mean(flags))
    values = _concat(batches, column.key)
    if values is None or len(values) == 0:
        return None
    if column.stat == "count_of_total":
        return f"{int(values.sum())}/{len(values)}"
    if column.stat == "rate":
        known = values[~np.isnan(values)]
        return Rate(float(known.sum()), len(known)) if len(known) else None
    known = values[~np.isnan(values)]
    if len(known) == 0:
        return None
    return float(np.median(known) if column.stat == "median" else np.mean(known))


def funnel_values(batches: list) -> dict[str, Any]:
    """Counts and rates of the admission funnel: grounded among all; IK-valid and lift-admitted among grounded."""
    fc = _concat(batches, "fc_success")
    if fc is None:
        return {}
    grounded = fc.astype(bool)
    total, n_grounded = len(fc), int(grounded.sum())
    out = {
        "candidates": total,
        "grounded_count": n_grounded,
        "grounded": n_grounded / total if total else None,
    }
    for key, record in (("ik_valid", "a_ik"), ("lift_admitted", "admitted")):
        values = _concat(batches, record)
        if values is None:
            continue
        count = int((values.astype(bool) & grounded).sum())
        out[f"{key}_count"] = count
        out[key] = count / n_grounded if n_grounded else 0.0
    return out


# ---------------------------------------------------------------------------- the table


@dataclass
class Table:
    spec: TableSpec
    headers: list[str]
    rows: list[list[Any]]
    caption: str
    title: str

    def _cells(self) -> list[list[str]]:
        return [[_fmt(c) for c in row] for row in self.rows]

    def text(self) -> str:
        from sdx.text import format_table

        return f"{self.title}\n{format_table(self.headers, self._cells())}\n{self.caption}"

    def markdown(self) -> str:
        lines = [
            f"**{self.title}**",
            "",
            "| " + " | ".join(self.headers) + " |",
            "|" + "---|" * len(self.headers),
        ]
        lines += ["| " + " | ".join(row) + " |" for row in self._cells()]
        return "\n".join(lines + ["", self.caption, ""])

    def csv(self) -> str:
        buffer = io.StringIO()
        writer = csv.writer(buffer)
        writer.writerow(self.headers)
        writer.writerows(self._cells())
        return buffer.getvalue()

    def json(self) -> str:
        return json.dumps(
            {
                "table": self.spec.name,
                "title": self.title,
                "caption": self.caption,
                "headers": self.headers,
                "rows": self.rows,
            },
            indent=2,
            default=str,
        )

    def latex(self) -> str:
        def esc(s: str) -> str:
            return (
                s.replace("\\", "\\textbackslash{}")
                .replace("%", "\\%")
                .replace("&", "\\&")
                .replace("_", "\\_")
                .replace("#", "\\#")
                .replace("∧", "$\\wedge$")
                .replace("≤", "$\\le$")
            )

        lines = [
            "\\begin{table}[t]",
            "\\centering",
            f"\\begin{{tabular}}{{l{'r' * (len(self.headers) - 1)}}}",
            "\\toprule",
            " & ".join(esc(h) for h in self.headers) + " \\\\",
            "\\midrule",
        ]
        lines += [" & ".join(esc(c) for c in row) + " \\\\" for row in self._cells()]
        lines += [
            "\\bottomrule",
            "\\end{tabular}",
            f"\\caption{{{esc(self.title)}. {esc(self.caption)}}}",
            "\\end{table}",
            "",
        ]
        return "\n".join(lines)

    def write(self, folder: Path) -> list[Path]:
        folder.mkdir(parents=True, exist_ok=True)
        written = []
        for ext, text in (
            ("md", self.markdown()),
            ("csv", self.csv()),
            ("json", self.json()),
            ("tex", self.latex()),
        ):
            path = folder / f"{self.spec.name}.{ext}"
            path.write_text(text)
            written.append(path)
        return written


def _fmt(value: Any) -> str:
    if value is None:
        return "—"
    if isinstance(value, float):
        return f"{value:.3f}"
    return str(value)


def _format_measured(column: Column, value: Any) -> Any:
    if value is None or isinstance(value, str):
        return value
    if isinstance(value, Rate):
        low, high = value.wilson()
        return f"{100 * value:.1f}% [{100 * low:.0f}–{100 * high:.0f}]"
    if column.stat in ("rate", "objects_with_any"):
        return f"{100 * value:.1f}%"
    return column.format.format(value)


def _format_paper(column: Column, value: Any) -> Any:
    if column.stat == "objects_with_any":
        return None  # the papers report no per-object success rate
    if value is None or isinstance(value, str):
        return value
    if column.stat in ("rate", "objects_with_any") and value <= 1.0:
        return f"{100 * value:.1f}%"
    return column.format.format(value)


def build_table(
    spec: TableSpec,
    results: dict[str, list],
    context: dict[str, Any],
    specs: dict[str, Any] | None = None,
    missing: dict[str, str] | None = None,
) -> Table:
    """Fill `spec` from `results` (row name -> result batches). `missing` explains rows not run."""
    specs, missing = specs or {}, missing or {}
    paper_rows = spec.paper.get("rows", {})
    label = spec.labels.get
    if spec.kind == "funnel":
        headers = (
            ["Method", "Candidates"]
            + [f"{title}" for _, title in FUNNEL_STAGES]
            + [f"{title} (paper)" for _, title in FUNNEL_STAGES]
        )
        rows = []
        for name in spec.rows:
            values = funnel_values(results.get(name, []))
            measured = (
                [missing.get(name, "not run")] * 3
                if not values
                else [_count_rate(values, key) for key, _ in FUNNEL_STAGES]
            )
            paper = paper_rows.get(name, {})
            rows.append(
                [label(name, name), values.get("candidates", "—")]
                + measured
                + [f"{100 * paper[k]:.1f}%" if k in paper else "—" for k, _ in FUNNEL_STAGES]
            )
    else:
        measured_cols = [c for c in spec.columns if c.source == "records"]
        spec_cols = [c for c in spec.columns if c.source == "spec"]
        first = "Hand" if spec.kind == "per_hand" else "Method"
        headers = (
            [first]
            + [c.header for c in spec_cols]
            + [c.header for c in measured_cols]
            + [f"{c.header} (paper)" for c in measured_cols]
        )
        rows = []
        for name in spec.rows:
            batches = results.get(name, [])
            ours = (
                [_format_measured(c, column_value(c, batches)) for c in measured_cols]
                if batches
                else [_short(missing.get(name, "not run"))] * len(measured_cols)
            )
            paper = paper_rows.get(name, {})
            spec_values = [
                column_value(c, [], specs.get(name)) or paper.get(c.key) for c in spec_cols
            ]
            rows.append(
                [label(name, name)]
                + spec_values
                + ours
                + [_format_paper(c, paper.get(c.key)) for c in measured_cols]
            )
    caption = _fill(spec.caption, context)
    for name, reason in missing.items():
        if reason.startswith("failed"):
            caption += f" {label(name, name)} {reason.rstrip('.')}."
    source = spec.paper.get("source")
    if source:
        caption += f" Paper values: {source}."
    return Table(spec, headers, rows, caption, _fill(spec.title, context))


def _short(reason: str) -> str:
    """Cell text for a row that has no values; a failure's reason goes to the caption."""
    return "failed (see caption)" if reason.startswith("failed") else reason


def _count_rate(values: dict, key: str) -> str:
    if key not in values:
        return "—"
    return f"{values[f'{key}_count']} ({100 * values[key]:.1f}%)"


class _Defaulting(dict):
    def __missing__(self, key: str) -> str:
        return "{" + key + "}"


def _fill(template: str, context: dict[str, Any]) -> str:
    return template.format_map(_Defaulting(context))
