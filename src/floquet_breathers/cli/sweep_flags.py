"""The running and output flags the sweep commands (``panorama``, ``stability-map``)
share; a flag module (:mod:`.parser`)."""

from __future__ import annotations

import argparse

from floquet_breathers.cli.numbers import Number
from floquet_breathers.cli.outputs import add_lock_arguments, add_output_flag
from floquet_breathers.cli.parser import add_quiet_arguments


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


__all__ = ["add_sweep_arguments"]
