"""Results as small HTML tables, for notebooks (``_repr_html_``)."""

from __future__ import annotations

from html import escape

__all__ = ["table"]


def table(title: str, rows: list[tuple[str, object]]) -> str:
    """A two-column table headed by ``title``: one row per ``(label, value)``, values as text."""
    body = "".join(f"<tr><th style='text-align:left'>{escape(str(k))}</th>"
                   f"<td style='text-align:left'>{escape(str(v))}</td></tr>" for k, v in rows)
    return f"<table><caption style='text-align:left'><b>{escape(title)}</b></caption>{body}</table>"
