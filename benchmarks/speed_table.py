"""Render the speed table of the documentation from the benchmarks' JSON records.

Every ``benchmarks/data/speed/<name>.json`` (written by ``benchmarks/bench_<name>.py``,
see ``benchmarks/record.py``) gives its rows; this script writes them, with the date,
commit and machine of each, as a Markdown fragment that docs/speed.md includes.  The
documentation build runs it (docs/conf.py), so the page always shows what the records
say and no figure is typed by hand.

Run: ``.venv/bin/python benchmarks/speed_table.py [--out docs/_speed_table.md]``.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
from record import COLUMNS, RECORDS  # noqa: E402

FRAGMENT = HERE.parent / "docs" / "_speed_table.md"


def read_records(folder: Path = RECORDS) -> list[dict[str, Any]]:
    """Every record of ``folder``, sorted by benchmark name."""
    records = [json.loads(p.read_text()) for p in sorted(folder.glob("*.json"))]
    return sorted(records, key=lambda r: r["benchmark"])


def cell(text: Any) -> str:
    """Table-safe text: no pipe, no line break."""
    return str(text).replace("|", "/").replace("\n", " ").strip()


def measured(record: dict[str, Any]) -> str:
    """``date, commit`` of a record (and ``transcribed`` when not written by a run)."""
    text = f"{record['date'][:10]}, `{record['commit']}`"
    return text if record.get("source", "run") == "run" else text + " (transcribed)"


def table_lines(record: dict[str, Any]) -> list[str]:
    """The Markdown table rows of one record, the first naming the benchmark."""
    lines = []
    for i, r in enumerate(record["rows"]):
        name = f"`bench_{record['benchmark']}`" if i == 0 else "same"
        cells = [name, *(cell(r[c]) for c in COLUMNS), measured(record)]
        lines.append("| " + " | ".join(cells) + " |")
    return lines


def provenance(record: dict[str, Any]) -> str:
    """One list item: where, when and how a record was measured."""
    host = record["machine"]
    text = (f"- `bench_{record['benchmark']}`: {record['date']}, commit `{record['commit']}`, "
            f"{host['cpu']}, {host['cores']} cores")
    if host.get("load_average") is not None:
        text += f", load average {host['load_average']} (1 min) when recorded"
    if record.get("command"):
        text += f"; `{cell(record['command'])}`"
    if record.get("source", "run") != "run":
        text += f".  {cell(record['source'])}"
    return text


def render(records: list[dict[str, Any]]) -> str:
    """The fragment: one table over all records, then the provenance of each."""
    head = ["| benchmark | case | ours | baseline | ratio | target | measured |",
            "| --- | --- | --- | --- | --- | --- | --- |"]
    body = [line for record in records for line in table_lines(record)]
    notes = [provenance(record) for record in records]
    return "\n".join([*head, *body, "", "Where and when each was measured:", "", *notes, ""])


def write_fragment(out: Path = FRAGMENT, folder: Path = RECORDS) -> Path:
    """Write :func:`render` of the records in ``folder`` to ``out`` (only when it changed,
    so a docs rebuild is not triggered for nothing)."""
    text = render(read_records(folder))
    if not out.exists() or out.read_text() != text:
        out.write_text(text)
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=FRAGMENT)
    parser.add_argument("--records", type=Path, default=RECORDS)
    args = parser.parse_args()
    print(write_fragment(args.out, args.records))


if __name__ == "__main__":
    main()
