"""``floquet-breathers continue``: follow a breather in wb (or a lattice field) with its
Floquet stability at every point."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from floquet_breathers.cli.common import (
    add_model_arguments,
    params_from_args,
    parse_modulation_phase,
    print_json,
)
from floquet_breathers.cli.main import CommandError
from floquet_breathers.continuation import (
    BAND_STOPS,
    PARAMETERS,
    PREDICTORS,
    Branch,
    ContinuationOptions,
    continue_both_ways,
    continue_in_parameter,
    resume_branch,
)
from floquet_breathers.integrators import DEFAULT_SCHEME, SCHEMES
from floquet_breathers.io import ResultFileError
from floquet_breathers.orbits import MODES, BreatherProblem, ShootingOptions


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "continue", help="continue a breather in wb (fixed wb/Omega) or a lattice field, with "
                         "Floquet stability along the branch",
        conflict_handler="resolve",
        description="Start from the breather at --wb-start (anticontinuous seed) and follow it "
                    "to each --wb-stop (give two values, one on each side, for both "
                    "directions).  Omega = wb m_m/m_b and the common period follow wb.  At "
                    "every point: Floquet multipliers, Krein signatures, stability class and "
                    "max |lambda|.  With --out the branch file is rewritten after every point "
                    "and --resume extends it.")
    add_model_arguments(parser, N=16, Omega=None)
    b = parser.add_argument_group("breather")
    b.add_argument("--ratio", default="1",
                   help="wb/Omega = m_b/m_m as a reduced fraction: 1 (equal period), 1/2 "
                        "(period doubled, Omega = 2 wb), 2, 10/3 (default 1)")
    b.add_argument("--family", "--phase", dest="family", choices=["in", "quad"], default="in",
                   help="in phase (p(0) = 0) or in quadrature (u(0) = 0) with the modulation")
    which = b.add_mutually_exclusive_group()
    which.add_argument("--mode", default=None, choices=sorted(MODES),
                       help="anticontinuous mode (default st, Sievers-Takeno)")
    which.add_argument("--code", default=None, help="coding of consecutive sites, e.g. 1,0,-1")
    b.add_argument("--modulation-phase", default="0",
                   help="model phase phi: 0 (t = 0 at a modulation maximum) or pi (minimum)")
    b.add_argument("--wb-start", "--wb", dest="wb_start", type=float, default=0.98,
                   help="breather frequency of the first point (default 0.98)")
    c = parser.add_argument_group("continuation")
    c.add_argument("--vary", default="wb", choices=PARAMETERS,
                   help="continuation parameter (default wb at fixed ratio; a lattice field "
                        "such as kappa or d2 is varied at fixed wb, from its --kappa/--d2 "
                        "value)")
    c.add_argument("--wb-stop", "--stop", dest="stops", type=float, action="append",
                   default=None,
                   help="end value of the varied parameter; repeat it with one value on each "
                        "side of the start to continue both ways")
    c.add_argument("--step", type=float, default=0.0025, help="first step (default 0.0025)")
    c.add_argument("--min-step", type=float, default=None,
                   help="smallest step before giving up (default step/64)")
    c.add_argument("--max-step", type=float, default=None,
                   help="largest step after growth (default: --step)")
    c.add_argument("--predictor", choices=PREDICTORS, default="secant")
    c.add_argument("--stop-at-band", choices=BAND_STOPS, default="never",
                   help="stop before wb enters the phonon band / a replica (default never)")
    c.add_argument("--max-background", type=float, default=0.3,
                   help="far-site amplitude / core amplitude at which the orbit counts as "
                        "delocalized (default 0.3)")
    c.add_argument("--max-points", type=int, default=2000)
    c.add_argument("--no-spectrum", action="store_true", help="skip the Floquet analysis")
    c.add_argument("--dt-max", type=float, default=0.05, help="largest time step (0.05)")
    c.add_argument("--scheme", choices=sorted(SCHEMES), default=DEFAULT_SCHEME)
    o = parser.add_argument_group("output")
    o.add_argument("--out", type=Path, default=None,
                   help="branch file (HDF5), rewritten atomically after every point")
    o.add_argument("--resume", action="store_true",
                   help="extend the branch in --out from its end (to --wb-stop, or to the "
                        "targets of an interrupted run) instead of starting anew")
    o.add_argument("--plot", type=Path, default=None,
                   help="|lambda| and arg lambda along the branch (PNG)")
    o.add_argument("--json", action="store_true", help="print one JSON object")
    o.add_argument("--states", action="store_true",
                   help="with --json: include u0, p0, multipliers and Krein signs per point")
    o.add_argument("--quiet", action="store_true", help="no progress lines on stderr")
    # the model's float --phase (phi) is replaced by --modulation-phase; params_from_args
    # still reads args.phase, which --modulation-phase overrides
    parser.set_defaults(func=run_continue, phase=0.0)


def _options(args: argparse.Namespace) -> ContinuationOptions:
    return ContinuationOptions(
        step=args.step, min_step=args.min_step, max_step=args.max_step,
        predictor=args.predictor, stop_at_band=args.stop_at_band,
        max_background=args.max_background, max_points=args.max_points,
        spectrum=not args.no_spectrum,
        shooting=ShootingOptions(dt_max=args.dt_max, scheme=args.scheme))


def _progress(quiet: bool):
    if quiet:
        return None
    seen: set[float] = set()

    def show(branch: Branch) -> None:
        for p in branch.points:
            if p.value in seen:
                continue
            seen.add(p.value)
            verdict = f"{p.stability}, max |lambda| = {p.max_abs:.8g}" if p.stability else ""
            print(f"  {branch.parameter} = {p.value:.8g}: {p.iterations} Newton updates, "
                  f"residual {p.residual:.1e}  {verdict}", file=sys.stderr)

    return show


def run_continue(args: argparse.Namespace) -> int:
    options = _options(args)
    progress = _progress(args.quiet or args.json)
    stops = args.stops or []
    if args.resume:
        if args.out is None or not args.out.exists():
            raise CommandError("--resume needs --out pointing to an existing branch file")
        try:
            branch = Branch.load(args.out)
        except ResultFileError as exc:
            raise CommandError(f"--out: {exc}") from None
        if len(stops) > 2:
            raise CommandError("give at most two --wb-stop values (one per side)")
        targets = stops or [None]
        for stop in targets:
            branch = resume_branch(branch, stop, options, path=args.out, progress=progress)
    else:
        if args.out is not None and args.out.exists():
            raise CommandError(f"--out {args.out} exists; pass --resume to extend that branch "
                               "or choose another file")
        if not stops:
            raise CommandError(f"give the end value with --wb-stop (of {args.vary})")
        params = params_from_args(args, phi=parse_modulation_phase(args.modulation_phase),
                                  Omega=0.0)
        coding = args.code if args.code is not None else (args.mode or "st")
        problem = BreatherProblem(params, args.wb_start, args.ratio, args.family, coding)
        start = float(args.wb_start if args.vary == "wb" else getattr(params, args.vary))
        if len(stops) == 1:
            branch = continue_in_parameter(problem, args.vary, stops[0], options,
                                           path=args.out, progress=progress)
        elif len(stops) == 2:
            lower, upper = sorted(stops)
            if not lower <= start <= upper:
                raise CommandError(f"with two --wb-stop values the start {start:g} must lie "
                                   f"between them (got {lower:g}, {upper:g})")
            branch = continue_both_ways(problem, lower, upper, args.vary, options,
                                        path=args.out, progress=progress)
        else:
            raise CommandError("give one or two --wb-stop values")
    report: dict[str, Any] = branch.to_dict(states=args.states)
    files: dict[str, str] = {}
    if args.out is not None:
        files["branch"] = str(args.out)
    if args.plot is not None:
        if not any(p.stability for p in branch.points):
            raise CommandError("--plot needs the Floquet spectra (drop --no-spectrum) and at "
                               "least one point")
        _plot(branch, args.plot)
        files["plot"] = str(args.plot)
    report["files"] = files
    if args.json:
        print_json(report)
    else:
        print(branch.summary())
        for name, path in files.items():
            print(f"  wrote {name}: {path}")
    return 0 if len(branch) else 1


def _plot(branch: Branch, path: Path) -> None:
    from floquet_breathers.plotting.continuation import plot_branch_evolution

    fig = plot_branch_evolution(branch, zoom_arg=True)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120)
