"""What the sweep commands (``panorama``, ``stability-map``) share: the running and output
flags, and what they do with a finished sweep (the table file, the optional plot, the JSON
or the text summary, the exit code)."""

from __future__ import annotations

import argparse
from collections.abc import Callable, Iterable
from typing import Any

from floquet_breathers.cli.common import (
    Number,
    add_lock_arguments,
    add_output_flag,
    add_quiet_arguments,
    print_json,
)


def add_sweep_arguments(parser: argparse.ArgumentParser, spec_file: str, files: str,
                        jobs: str, plot: str) -> None:
    """``--out`` (the folder holding ``files``, locked by ``spec_file``), ``--workers``,
    ``--scheduler``, ``--no-retry`` (of the ``jobs``), ``--plot``, ``--json``, the lock
    and message flags."""
    r = parser.add_argument_group("running")
    add_output_flag(parser, r, "--out", f"output folder: {files}", kind="folder",
                    lock_name=spec_file, required=True)
    r.add_argument("--workers", type=Number(0, integer=True), default=None,
                   help="local worker processes (default: all cores; 0 = in this process)")
    r.add_argument("--scheduler", default=None,
                   help='Dask scheduler address, e.g. tcp://host:8786 (needs '
                        'pip install "dask[distributed]")')
    r.add_argument("--no-retry", action="store_true",
                   help=f"skip {jobs} that failed in an earlier run instead of retrying them")
    o = parser.add_argument_group("output")
    add_output_flag(parser, o, "--plot", plot)
    o.add_argument("--json", action="store_true", help="print one JSON object")
    add_lock_arguments(parser)
    add_quiet_arguments(parser)


def finish_sweep(args: argparse.Namespace, result: Any, report: Any, table_name: str,
                 plot: Callable[[Any], Any], lines: Iterable[str]) -> int:
    """Save ``result`` as ``args.out / table_name``, draw ``plot(result)`` to
    ``args.plot`` if asked, print the JSON (``--json``) or the sweep's summary with
    ``lines``, the missing jobs and the files written; exit code 0 when every job ran."""
    table = result.save(args.out / table_name)
    files = {"folder": str(args.out), "table": str(table)}
    if args.plot is not None:
        import matplotlib.pyplot as plt

        fig = plot(result)
        args.plot.parent.mkdir(parents=True, exist_ok=True)
        fig.savefig(args.plot, dpi=130)
        plt.close(fig)
        files["plot"] = str(args.plot)
    if args.json:
        print_json({**result.to_dict(), "sweep": report.to_dict(), "files": files})
    else:
        print(report.summary())
        for line in lines:
            print(line)
        if result.missing:
            print(f"  missing (not finished): {', '.join(result.missing)}")
        for name, path in files.items():
            print(f"  wrote {name}: {path}")
    return 0 if report.ok else 1


__all__ = ["add_sweep_arguments", "finish_sweep"]
