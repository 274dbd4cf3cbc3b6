"""``floquet-breathers stability-map``: stability classes of a breather over a grid of two
parameters (one branch per value of the second, on a process pool or Dask, resumable),
with the located events drawn on top."""

from __future__ import annotations

import argparse

import numpy as np

from floquet_breathers.cli.breather_cmd import (
    check_breather_budget,
    problem_from_args,
)
from floquet_breathers.cli.common import (
    CommandError,
    cli_progress,
    given,
    parse_number,
    require_breathers,
    require_finite,
    short,
)
from floquet_breathers.cli.sweeps import check_scheduler, finish_sweep
from floquet_breathers.continuation import ContinuationError, ContinuationOptions
from floquet_breathers.orbits import ProblemError, ShootingOptions
from floquet_breathers.sweeps.jobs import SweepError
from floquet_breathers.sweeps.stability_map import (
    StabilityMapSpec,
    run_stability_map,
)

#: Most grid values per axis.
MAX_GRID = 1000


def parse_grid(flag: str, text: str) -> tuple[float, ...]:
    """``A:B:N`` -> N values from A to B (number expressions allowed)."""
    parts = str(text).split(":")
    if len(parts) != 3:
        raise CommandError(f"{flag} {short(text)}: write A:B:N (N values from A to B), e.g. "
                           "0.955:0.98:11")
    try:
        a, b = parse_number(parts[0]), parse_number(parts[1])
        count = parse_number(parts[2])
    except ValueError as exc:
        raise CommandError(f"{flag} {short(text)}: {exc}; write A:B:N, e.g. 0.955:0.98:11"
                           ) from None
    if not float(count).is_integer() or not 2 <= count <= MAX_GRID:
        raise CommandError(f"{flag} {short(text)}: N must be a whole number in 2..{MAX_GRID}")
    if not a < b:
        raise CommandError(f"{flag} {short(text)}: need A < B")
    return tuple(float(v) for v in np.linspace(a, b, int(count)))


def run_stability_map_cmd(args: argparse.Namespace) -> int:
    values = parse_grid("--values", args.values)
    second = parse_grid("--second-values", args.second_values)
    if args.second == args.vary:
        raise CommandError(f"--second {args.second}: must differ from --vary {args.vary}")
    problem = problem_from_args(args)  # with the damping and drive flags
    require_breathers(problem.params)
    if problem.params.is_driven and "wb" in (args.vary, args.second):
        flag = "--vary" if args.vary == "wb" else "--second"
        raise CommandError(f"{flag} wb: with a drive wb = omega_d x --ratio is fixed by "
                           "--drive-frequency; vary another parameter (kappa, d2, delta, ...), "
                           "or continue in omega_d with continue --vary drive_frequency")
    check_scheduler(args.scheduler)
    if args.vary == "wb" and not given(args, "wb"):
        problem = problem.with_(wb=values[len(values) // 2])  # start in the grid's middle
    step = args.step if args.step is not None else float(values[1] - values[0])
    try:
        options = ContinuationOptions(step=step, shooting=ShootingOptions(dt_max=args.dt_max))
        spec = StabilityMapSpec(problem, args.vary, values, args.second, second, options,
                                args.start)
    except (SweepError, ContinuationError, ProblemError) as exc:
        raise CommandError(f"stability-map: {exc}") from None
    lowest_wb = min(values[0], problem.wb) if args.vary == "wb" else (
        min(second[0], problem.wb) if args.second == "wb" else problem.wb)
    check_breather_budget(args, lowest_wb, str(problem.ratio), problem.params.N)
    smap, report = run_stability_map(spec, args.out, workers=args.workers,
                                     scheduler=args.scheduler, progress=cli_progress(args),
                                     retry_failed=not args.no_retry)
    require_finite(f"the stability map's rows in {args.out}", {"max_abs": smap.max_abs},
                   "rerun the failing rows with a smaller --dt-max")
    from floquet_breathers.plotting.stability_map import plot_stability_map

    lines = [f"stability map: {len(second)} x {len(values)} grid points, "
             + ", ".join(f"{k} {v}" for k, v in smap.counts().items()),
             f"  {len(smap.events)} located events"]
    return finish_sweep(args, smap, report, "stability_map.h5", plot_stability_map, lines)
