"""Remake the table rows of the benchmarks' records from the figures they hold.

After a change of a benchmark's ``table_rows`` (the wording of its rows), this rewrites
``rows`` of every record written by a run from its own ``figures``, with the benchmark's
current ``table_rows``; nothing is measured again and the date, commit and machine stay.
Run: ``.venv/bin/python benchmarks/rerender.py [--check]`` (``--check``: only say which
records differ, exit code 1 when any does).
"""

from __future__ import annotations

import argparse
import importlib
import json
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
from record import RECORDS  # noqa: E402


def stale(folder: Path = RECORDS) -> dict[Path, tuple[dict, list]]:
    """Records of runs whose rows differ from ``table_rows(figures)``: path ->
    (record, rows it should hold)."""
    out = {}
    for path in sorted(folder.glob("*.json")):
        record = json.loads(path.read_text())
        if record.get("source") != "run":
            continue
        bench = importlib.import_module(f"bench_{record['benchmark']}")
        rows = bench.table_rows(record["figures"])
        if rows != record["rows"]:
            out[path] = (record, rows)
    return out


def main() -> None:
    from floquet_breathers.io.atomic import write_json_atomic

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true")
    args = parser.parse_args()
    found = stale()
    for path, (record, rows) in found.items():
        print(f"{path.name}: rows differ from table_rows(figures)")
        if not args.check:
            write_json_atomic(path, {**record, "rows": rows})
    raise SystemExit(1 if found and args.check else 0)


if __name__ == "__main__":
    main()
