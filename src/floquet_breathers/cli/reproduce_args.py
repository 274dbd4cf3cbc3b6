"""The flags of ``floquet-breathers reproduce``: a flag module (:mod:`.parser`), it imports no
numerics; the command runs in :mod:`.reproduce_cmd`."""

from __future__ import annotations

import argparse

from floquet_breathers.cli.outputs import add_lock_arguments, add_output_flag
from floquet_breathers.cli.parser import add_quiet_arguments


def _labels(text: str) -> list[str]:
    """``--only``: comma-separated registered labels (checked before anything is made)."""
    from floquet_breathers.paper.reproduce import select_specs

    labels = [s.strip() for s in text.split(",") if s.strip()]
    if not labels:
        raise argparse.ArgumentTypeError("no label given; see --list")
    try:
        select_specs(labels)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(f"{exc}; see --list") from None
    return labels


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "reproduce", help="regenerate the paper's figures",
        description="Compute the data of every registered paper figure, save it to "
                    "OUT/<label>.h5 and draw OUT/<label>.png. Existing data files made in the "
                    "same mode by the same code are reused, so an interrupted run resumes; "
                    "--force recomputes.")
    add_output_flag(parser, parser, "--out", "output folder (default results/figures)",
                    kind="folder", lock_name=".reproduce", default="results/figures")
    parser.add_argument("--quick", action="store_true",
                        help="shorter runs that still show the physics (minutes in all)")
    parser.add_argument("--only", type=_labels, default=None,
                        help="comma-separated figure labels (see --list)")
    parser.add_argument("--force", action="store_true", help="recompute existing data files")
    parser.add_argument("--paper-convention", action="store_true",
                        help="draw the figures whose sign convention differs from the "
                             "paper's in the paper's (fig_mod_spt: q mirrored)")
    parser.add_argument("--list", action="store_true", help="list the figures and exit")
    parser.add_argument("--json", action="store_true", help="print the outcomes as one JSON "
                                                           "object")
    add_lock_arguments(parser)
    add_quiet_arguments(parser)
    parser.set_defaults(func="reproduce_cmd:run")


__all__ = ["register"]
