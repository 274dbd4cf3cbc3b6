"""``floquet-breathers reproduce``: regenerate the paper's figures (data files + PNGs)."""

from __future__ import annotations

import argparse
from pathlib import Path

from floquet_breathers.cli.common import print_json


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "reproduce", help="regenerate the paper's figures",
        description="Compute the data of every registered paper figure, save it to "
                    "OUT/<label>.h5 and draw OUT/<label>.png. Existing data files are reused, so "
                    "an interrupted run resumes; --force recomputes.")
    parser.add_argument("--out", type=Path, default=Path("results/figures"))
    parser.add_argument("--quick", action="store_true",
                        help="shorter runs that still show the physics (minutes in all)")
    parser.add_argument("--only", default=None, help="comma-separated figure labels")
    parser.add_argument("--force", action="store_true", help="recompute existing data files")
    parser.add_argument("--list", action="store_true", help="list the figures and exit")
    parser.add_argument("--json", action="store_true", help="print the outcomes as JSON")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from floquet_breathers.figures.registry import figure_specs
    from floquet_breathers.figures.reproduce import reproduce

    if args.list:
        for label, spec in figure_specs().items():
            print(f"{label:28s} {spec.title}")
        return 0
    only = [s.strip() for s in args.only.split(",")] if args.only else None

    def report(outcome):
        if not args.json:
            print(f"{outcome.label:28s} {outcome.status:10.60s} {outcome.seconds:7.1f} s  "
                  f"{outcome.image_path}", flush=True)

    outcomes = reproduce(args.out, quick=args.quick, only=only, force=args.force, report=report)
    failed = [o for o in outcomes if o.status.startswith("failed")]
    if args.json:
        print_json([{"label": o.label, "status": o.status, "data": str(o.data_path),
                     "image": str(o.image_path), "seconds": o.seconds} for o in outcomes])
    else:
        print(f"{len(outcomes) - len(failed)} of {len(outcomes)} figures made in {args.out}")
        for outcome in failed:
            print(f"  {outcome.label}: {outcome.status}")
    return 1 if failed else 0
