"""Markdown tables the chapters build from a header and rows of cells.

The paper-format tables (Table 1, the long-horizon table) are
:func:`nwnbook.pipeline.tables.table_markdown`; this is for a chapter's own short tables.

Examples
--------
>>> print(markdown_table(["case", "accuracy"], [["VN, τ = 18", "0.904 ± 0.039"]]))
| case | accuracy |
|---|---|
| VN, τ = 18 | 0.904 ± 0.039 |
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

from ..errors import NwnbookError

__all__ = ["markdown_table"]


def markdown_table(header: Sequence[str], rows: Iterable[Sequence]) -> str:
    """A Markdown table: ``header`` cells, a separator, one line a row (cells as ``str``).

    Parameters
    ----------
    header : sequence of str
    rows : iterable of sequences
        Each as long as ``header``.

    Returns
    -------
    str
        The table without a trailing newline.
    """
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for row in rows:
        if len(row) != len(header):
            raise NwnbookError(f"a row has {len(row)} cells, the header {len(header)}")
        lines.append("| " + " | ".join(str(cell) for cell in row) + " |")
    return "\n".join(lines)
