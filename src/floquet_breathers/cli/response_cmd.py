"""``floquet-breathers response``: frequency-response curves of a damped driven lattice,
the uniform response and the breather branches against the drive frequency
(:mod:`floquet_breathers.continuation.response`)."""

from __future__ import annotations

import argparse
from dataclasses import replace
from typing import Any

from floquet_breathers.cli import dissipation_flags, response_args
from floquet_breathers.cli.breather_cmd import check_breather_budget
from floquet_breathers.cli.common import (
    CommandError,
    cli_progress,
    given,
    notify,
    params_from_args,
    print_json,
    require_finite,
)
from floquet_breathers.cli.json_out import print_written
from floquet_breathers.continuation import ContinuationError, ContinuationOptions
from floquet_breathers.continuation.response import response_curves, response_problem
from floquet_breathers.orbits import ShootingOptions
from floquet_breathers.orbits.problem import ProblemError


def register(subparsers: argparse._SubParsersAction) -> None:
    """The parser of :mod:`.response_args`, run by :func:`run_response`."""
    response_args.register(subparsers, func=run_response)


def _checked(args: argparse.Namespace) -> tuple[Any, tuple[str, ...]]:
    """The lattice and the codings, every input refused before computing."""
    if given(args, "drive_frequency"):
        raise CommandError("--drive-frequency: the drive frequency is what response sweeps; "
                           "drop it and give the range as --from LOW --to HIGH")
    args.drive_frequency = args.lower
    params = dissipation_flags.apply(args, params_from_args(args, Omega=0.0))
    if not params.is_driven:
        raise CommandError("--drive-amplitude must be != 0: a frequency response needs an "
                           "additive drive; give e.g. --drive-amplitude 0.1")
    if not params.is_damped:
        raise CommandError("--damping must be > 0 (or give --Q): without damping the response "
                           "has no steady state at resonance; give e.g. --damping 0.05")
    if not args.lower < args.upper:
        raise CommandError(f"--from {args.lower:g} must be below --to {args.upper:g}; give "
                           "the range of omega_d as --from LOW --to HIGH")
    codes = () if args.no_breathers else tuple(args.codes or ["H"])
    for code in [",".join(["L"] * params.N), *codes]:
        try:
            problem = response_problem(params, args.lower, code)
        except (ContinuationError, ProblemError, ValueError) as exc:
            raise CommandError(f"--code {code}: {exc}") from None
        check_breather_budget(args, problem.wb, str(problem.ratio), params.N)
    return params, codes


def run_response(args: argparse.Namespace) -> int:
    params, codes = _checked(args)
    options = ContinuationOptions(step=args.step, predictor="arclength",
                                  shooting=ShootingOptions(dt_max=args.dt_max))
    curve = response_curves(params, args.lower, args.upper, codes, options,
                            progress=cli_progress(args))
    tongue = None
    if params.is_modulated:
        from floquet_breathers.spectral.response_tongues import (
            inside_intervals,
            tongue_intervals,
        )

        spans, note = tongue_intervals(params, args.lower, args.upper)
        curve = replace(curve, notes=(*curve.notes, note))
        if spans:  # the plot shades the ranges found here, not computed again

            def tongue(_params: Any, omegas: Any) -> Any:
                return inside_intervals(spans, omegas)
    require_finite("the response curves", {b.label: {"amplitude": b.amplitude,
                                                     "max_abs": b.max_abs}
                                           for b in curve.branches},
                   "try a smaller --dt-max or --step")
    report: dict[str, Any] = curve.to_dict()
    files: dict[str, str] = {}
    if args.out is not None:
        curve.save(args.out)
        files["response"] = str(args.out)
    if args.plot is not None:
        from floquet_breathers.plotting.response import plot_response

        fig = plot_response(curve, tongue=tongue)
        args.plot.parent.mkdir(parents=True, exist_ok=True)
        fig.savefig(args.plot, dpi=150)
        files["plot"] = str(args.plot)
    report["files"] = files
    for note in curve.notes:
        notify(args, note)
    if args.json:
        print_json(report)
    else:
        print(curve.summary())
        print_written(files)
    return 0 if any(b.values.size for b in curve.branches) else 1
