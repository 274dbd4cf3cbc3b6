"""``floquet-breathers reproduce``: regenerate the paper's figures (data files + PNGs)."""

from __future__ import annotations

import argparse

from floquet_breathers.cli.common import (
    add_lock_arguments,
    add_output_flag,
    add_quiet_arguments,
    cli_progress,
    print_json,
)
from floquet_breathers.progress import paused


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
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from floquet_breathers.paper.registry import figure_specs
    from floquet_breathers.paper.reproduce import reproduce

    if args.list:
        for label, spec in figure_specs().items():
            print(f"{label:28s} {spec.title}")
        return 0

    progress = cli_progress(args)

    def report(outcome):
        if args.json:
            return
        with paused(progress):  # the bars (stderr) cleared while stdout gets the line
            if outcome.note:
                print(f"{outcome.label:28s} {outcome.note}", flush=True)
            print(f"{outcome.label:28s} {outcome.status:10.60s} {outcome.seconds:7.1f} s  "
                  f"{outcome.image_path}", flush=True)

    outcomes = reproduce(args.out, quick=args.quick, only=args.only, force=args.force,
                         report=report, paper_convention=args.paper_convention,
                         progress=progress)
    failed = [o for o in outcomes if o.status.startswith("failed")]
    if args.json:
        print_json({"out": str(args.out), "mode": "quick" if args.quick else "full",
                    "made": len(outcomes) - len(failed), "failed": len(failed),
                    "figures": [{"label": o.label, "status": o.status, "note": o.note,
                                 "data": str(o.data_path), "image": str(o.image_path),
                                 "seconds": o.seconds} for o in outcomes]})
    else:
        print(f"{len(outcomes) - len(failed)} of {len(outcomes)} figures made in {args.out}")
        for outcome in failed:
            print(f"  {outcome.label}: {outcome.status}")
    return 1 if failed else 0
