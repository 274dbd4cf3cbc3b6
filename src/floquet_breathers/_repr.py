"""Short text and HTML representations of result objects (for terminals and notebooks).

A base utility like :mod:`floquet_breathers.io`: it imports nothing from the package.
A result class derives from :class:`Displayed` and lists once, in ``_display``, what
it shows: ``repr`` is then one line (:func:`short_repr`, at most 200 characters, no
arrays), ``summary()`` a few lines of text (:func:`text_table`) and ``_repr_html_`` a
two-column table that Jupyter shows instead of the text (:func:`html_table`).  The few
older classes with their own ``__repr__`` use the same three functions.  A tuple of
results held as :class:`Records` (the events of a branch) prints one line per item.
"""

from __future__ import annotations

import html
import math
from collections.abc import Iterable
from typing import Any

#: Longest repr; longer text is cut with an ellipsis.
MAX_REPR = 200
#: Most items a summary lists one per line (:func:`listed`); the rest are counted.
MAX_LISTED = 12


def number(value: Any, digits: int = 6) -> str:
    """A float with ``digits`` significant digits (``nan`` as is); other values by ``str``."""
    if isinstance(value, bool):
        return str(value)
    if isinstance(value, float | int) and not isinstance(value, bool):
        if isinstance(value, float) and not math.isfinite(value):
            return str(value)
        return f"{value:.{digits}g}"
    try:
        return f"{float(value):.{digits}g}"
    except (TypeError, ValueError):
        return str(value)


def short_repr(name: str, fields: Iterable[tuple[str, Any]]) -> str:
    """``Name(key=value, ...)``; a key ``""`` shows the bare value, text is cut at
    :data:`MAX_REPR` characters."""
    parts = [str(value) if key == "" else f"{key}={value}" for key, value in fields]
    text = f"{name}({', '.join(parts)})"
    return text if len(text) <= MAX_REPR else text[:MAX_REPR - 4] + "...)"


def listed(label: str, lines: Iterable[str]) -> list[tuple[str, str]]:
    """Summary rows ``label 0``, ``label 1``, ... for the first :data:`MAX_LISTED` lines
    (e.g. the located events of a map), then one row counting the rest."""
    lines = list(lines)
    rows = [(f"{label} {i}", text) for i, text in enumerate(lines[:MAX_LISTED])]
    if len(lines) > MAX_LISTED:
        rows.append(("", f"... and {len(lines) - MAX_LISTED} more {label}s"))
    return rows


def html_table(title: str, rows: Iterable[tuple[str, Any]]) -> str:
    """A small HTML table: a bold title row, then one ``name | value`` row per entry."""
    body = "".join(f"<tr><td style='text-align:left'>{html.escape(str(k))}</td>"
                   f"<td style='text-align:left'>{html.escape(str(v))}</td></tr>"
                   for k, v in rows)
    return (f"<table><thead><tr><th colspan='2' style='text-align:left'>{html.escape(title)}"
            f"</th></tr></thead><tbody>{body}</tbody></table>")


def text_table(title: str, rows: Iterable[tuple[str, Any]]) -> str:
    """A few readable lines: ``title``, then one indented ``name: value`` line per entry."""
    return "\n".join([title, *(f"  {k}: {v}" if k else f"  {v}" for k, v in rows)])


class Displayed:
    """One ``__repr__``, ``summary()`` and ``_repr_html_`` for every result type.

    A result class lists what it shows once, in :meth:`_display`: the few defining
    numbers and its status (the one-line repr, :func:`short_repr`) and further rows that
    only the multi-line :meth:`summary` (:func:`text_table`) and the notebook table
    (:func:`html_table`) carry.  A dataclass using it is declared with ``repr=False`` so
    the generated repr (which prints every array) does not replace this one.
    """

    def _display(self) -> tuple[list[tuple[str, Any]], list[tuple[str, Any]]]:
        """``(fields, rows)``: the repr's ``(name, value)`` pairs, one of them the status,
        and the further rows of the summary and the HTML table."""
        raise NotImplementedError

    def _title(self) -> str:
        return type(self).__name__

    def __repr__(self) -> str:
        fields, _ = self._display()
        return short_repr(self._title(), fields)

    def summary(self) -> str:
        """A short multi-line text: the defining numbers, the status and a few more."""
        fields, rows = self._display()
        return text_table(self._title(), [*fields, *rows])

    def _repr_html_(self) -> str:
        fields, rows = self._display()
        return html_table(self._title(), [*fields, *rows])


class Records(tuple):  # type: ignore[type-arg]
    """A tuple of results that prints one line per item (e.g. the events of a branch)."""

    def __repr__(self) -> str:
        if not self:
            return "()"
        return "\n".join(repr(item) for item in self)

    def _repr_html_(self) -> str:
        return html_table(f"{len(self)} items", [(str(i), repr(item))
                                                 for i, item in enumerate(self)])
