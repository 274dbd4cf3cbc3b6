"""The JSON record every benchmark writes, from which docs/speed.md's table is made.

A benchmark run writes ``benchmarks/data/speed/<name>.json`` (atomically, one file per
benchmark, replaced by the next run) holding

* ``figures``: everything the run measured (what ``--json`` prints),
* ``rows``: the speed-table rows made from those figures by the benchmark itself
  (``case``, ``ours``, ``baseline``, ``ratio``, ``target``: short text),
* where and when: ``date`` (UTC), ``commit`` (``git describe``, ``-dirty`` when the
  package sources in ``src/`` differed from it), ``machine`` (CPU model, cores, load
  average before the run), the options of the run and the versions of Python, numpy and numba.

``benchmarks/speed_table.py`` renders the rows of every record into the page; the
records are committed so the documentation builds without running anything.
"""

from __future__ import annotations

import argparse
import datetime
import json
import os
import platform
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
#: Where the records live (committed).
RECORDS = ROOT / "benchmarks" / "data" / "speed"
#: The text fields of one table row, in column order.
COLUMNS = ("case", "ours", "baseline", "ratio", "target")


def add_record_arguments(parser: argparse.ArgumentParser) -> None:
    """``--record-dir DIR`` (default :data:`RECORDS`) and ``--no-record``."""
    parser.add_argument("--record-dir", type=Path, default=RECORDS,
                        help="folder of the JSON record (default benchmarks/data/speed)")
    parser.add_argument("--no-record", action="store_true",
                        help="do not write the JSON record")


def row(case: str, ours: str = "", baseline: str = "", ratio: str = "",
        target: str = "") -> dict[str, str]:
    """One speed-table row (see :data:`COLUMNS`)."""
    return dict(zip(COLUMNS, (case, ours, baseline, ratio, target), strict=True))


def commit() -> str:
    """The commit measured (``git describe``), ``-dirty`` when ``src/`` differs from it
    (``unknown`` outside git)."""
    try:
        done = subprocess.run(["git", "-C", str(ROOT), "describe", "--always", "--abbrev=10"],
                              capture_output=True, text=True, timeout=30)
        dirty = subprocess.run(["git", "-C", str(ROOT), "diff", "--quiet", "HEAD", "--",
                                "src"], timeout=30).returncode != 0
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    return (done.stdout.strip() or "unknown") + ("-dirty" if dirty else "")


def machine() -> dict[str, Any]:
    """CPU model, cores and load average (no host name)."""
    model = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return {"cpu": model, "cores": os.cpu_count(), "system": platform.system(),
            "load_average": round(os.getloadavg()[0], 2)}


def versions() -> dict[str, str]:
    import numba
    import numpy

    return {"python": platform.python_version(), "numpy": numpy.__version__,
            "numba": numba.__version__}


def write_record(name: str, figures: Any,
                 rows: list[dict[str, str]] | Callable[[Any], list[dict[str, str]]],
                 args: argparse.Namespace, load_before: float | None = None) -> Path | None:
    """Write the record of benchmark ``name`` (unless ``args.no_record``); returns its path.

    ``rows`` are the table rows, or the function making them from ``figures``: when it
    fails the figures are printed to stderr first, so a long run is not lost.
    ``load_before`` is the load average when the run started (the end's when omitted).
    """
    from floquet_breathers.io.atomic import write_json_atomic

    if getattr(args, "no_record", False):
        return None
    if callable(rows):
        try:
            rows = rows(figures)
        except Exception:
            print(json.dumps(figures, default=str), file=sys.stderr)
            raise
    for r in rows:
        if tuple(r) != COLUMNS:
            raise ValueError(f"a table row needs exactly the fields {COLUMNS}: {r}")
    host = machine()
    if load_before is not None:
        host["load_average"] = round(load_before, 2)
    options = {k: (str(v) if isinstance(v, Path) else v) for k, v in vars(args).items()
               if k not in ("json", "record_dir", "no_record")}
    record = {"benchmark": name, "source": "run",
              "date": datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%d %H:%M UTC"),
              "commit": commit(), "machine": host, "versions": versions(),
              "command": " ".join(["python", *[Path(a).name if i == 0 else a
                                               for i, a in enumerate(sys.argv)]]),
              "options": options, "rows": rows, "figures": figures}
    folder = Path(args.record_dir)
    folder.mkdir(parents=True, exist_ok=True)
    path = write_json_atomic(folder / f"{name}.json", record)
    print(f"record: {path}", file=sys.stderr)
    return path
