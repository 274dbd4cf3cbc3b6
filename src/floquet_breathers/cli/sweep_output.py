"""What a sweep command (``panorama``, ``stability-map``) does with its finished sweep:
the table file, the optional plot, the JSON or the text summary, the exit code."""

from __future__ import annotations

import argparse
from collections.abc import Callable, Iterable
from typing import Any

from floquet_breathers.cli.common import print_json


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


__all__ = ["finish_sweep"]
