"""``floquet-breathers reproduce``: regenerate the paper's figures (data files + PNGs)."""

from __future__ import annotations

import argparse
from pathlib import Path

from floquet_breathers.cli.common import (
    cli_progress,
    print_json,
)
from floquet_breathers.progress import paused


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
        page = Path(args.out) / "index.html"
        if page.exists():
            print(f"the report: {page} (also REPORT.md and claims.json beside it)")
    return 1 if failed else 0
