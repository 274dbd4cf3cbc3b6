"""What the sweep commands (``panorama``, ``stability-map``) share (their flags are in
:mod:`.sweep_flags`): the scheduler check and what they do with a finished sweep (the
table file, the optional plot, the JSON or the text summary, the exit code)."""

from __future__ import annotations

import argparse
import socket
from collections.abc import Callable, Iterable
from typing import Any

from floquet_breathers.cli.common import (
    CommandError,
    print_json,
)
from floquet_breathers.cli.json_out import print_written

#: Seconds the reachability probe of ``--scheduler`` waits for a connection.
SCHEDULER_PROBE_SECONDS = 10.0


def check_scheduler(address: str | None) -> None:
    """Refuse a ``--scheduler`` that cannot work before anything is written: an address
    that is not ``[tcp://|tls://]host:port``, no ``dask.distributed``, or no scheduler
    answering at that address (a TCP connection is tried)."""
    if address is None:
        return
    from urllib.parse import urlsplit

    from floquet_breathers.sweeps.jobs import SweepError
    from floquet_breathers.sweeps.runner import import_distributed

    text = address.strip()
    parts = urlsplit(text if "://" in text else f"tcp://{text}")
    try:
        port = parts.port
    except ValueError:
        port = None
    if parts.scheme not in ("tcp", "tls") or not parts.hostname or port is None or (
            parts.path not in ("", "/")):
        raise CommandError(f"--scheduler {address!r}: write the Dask scheduler address as "
                           "tcp://host:port (or tls://host:port), e.g. tcp://127.0.0.1:8786")
    try:
        import_distributed()
    except SweepError as exc:
        raise CommandError(f"--scheduler: {exc}") from None
    try:
        with socket.create_connection((parts.hostname, port), SCHEDULER_PROBE_SECONDS):
            pass
    except OSError as exc:
        reason = exc.strerror or type(exc).__name__
        raise CommandError(f"--scheduler {address}: no Dask scheduler answers there ({reason});"
                           " start it (dask scheduler) or check the address, or drop "
                           "--scheduler to use the local process pool") from None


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
        print_written(files)
    return 0 if report.ok else 1


__all__ = ["check_scheduler", "finish_sweep"]
