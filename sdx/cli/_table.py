"""Plain-text tables and JSON for command output."""

from __future__ import annotations

import json
from collections.abc import Sequence
from typing import Any

from sdx.text import format_table

__all__ = ["emit", "format_table"]


def emit(
    args, headers: Sequence[str], rows: Sequence[Sequence[Any]], records: list[dict] | None = None
) -> None:
    """Print rows as a table, or as JSON records when `args.json` is set."""
    if getattr(args, "json", False):
        records = (
            records
            if records is not None
            else [dict(zip(headers, row, strict=True)) for row in rows]
        )
        print(json.dumps(records, indent=2, default=str))
    else:
        print(format_table(headers, rows))
