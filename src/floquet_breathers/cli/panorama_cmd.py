"""``floquet-breathers panorama``: stability of breathers over many ratios m_b/m_m along wb
(paper fig_phonon_band_breathers), on a process pool or a Dask cluster, resumable."""

from __future__ import annotations

import argparse

from floquet_breathers.cli.breather_cmd import check_breather_budget
from floquet_breathers.cli.common import (
    COUNT,
    POSITIVE,
    CommandError,
    add_model_arguments,
    cli_progress,
    params_from_args,
    require_breathers,
    require_finite,
)
from floquet_breathers.cli.sweeps import add_sweep_arguments, check_scheduler, finish_sweep
from floquet_breathers.continuation import BAND_STOPS, ContinuationOptions
from floquet_breathers.orbits import MODES, ShootingOptions
from floquet_breathers.sweeps import PanoramaSpec, reduced_ratio, run_panorama
from floquet_breathers.sweeps.panorama import SPEC_FILE


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "panorama", help="stability panorama: breathers of wb/Omega = m_b/m_m for many m_m "
                         "continued in wb",
        description="For each m_m and family, find the breather at --wb-seed and continue it "
                    "in wb down to --wb-min and up to --wb-max (or until it fails or "
                    "delocalizes), with the Floquet stability of every point.  One branch "
                    "file per (m_m, family) is written to --out as soon as it is done; "
                    "running the command again skips the finished ones.")
    add_model_arguments(parser, N=16, Omega=None)
    s = parser.add_argument_group("panorama")
    s.add_argument("--mb", type=COUNT, default=10, help="m_b of the ratios (default 10)")
    s.add_argument("--mm", default="2:30",
                   help="m_m values: a range a:b (inclusive) or a:b:step, a list 2,3,5, or both "
                        "(default 2:30)")
    s.add_argument("--family", default="in,quad",
                   help="families, comma-separated: in, quad (default both)")
    s.add_argument("--mode", default="st", choices=sorted(MODES))
    s.add_argument("--wb-seed", type=POSITIVE, default=0.98,
                   help="frequency of each branch's first breather (default 0.98)")
    s.add_argument("--wb-min", type=POSITIVE, default=0.955, help="lower end in wb (0.955)")
    s.add_argument("--wb-max", type=POSITIVE, default=1.03, help="upper end in wb (1.03)")
    s.add_argument("--step", type=POSITIVE, default=0.0025, help="step in wb (0.0025)")
    s.add_argument("--stop-at-band", choices=BAND_STOPS, default="never",
                   help="stop each branch before wb enters the phonon band / a replica")
    s.add_argument("--dt-max", type=POSITIVE, default=0.05, help="largest time step (0.05)")
    add_sweep_arguments(parser, SPEC_FILE, "one branch file per job, panorama.json, "
                        "panorama.h5", "jobs", "the panorama figure (PNG)")
    parser.set_defaults(func=run_panorama_cmd)


#: Most m_m values one panorama takes (one branch job per value and family).
MAX_RATIOS = 10_000


def parse_mm(text: str) -> tuple[int, ...]:
    """``"2:30"`` -> 2..30, ``"2:30:2"`` -> 2, 4, .., 30, ``"2,3,5"``, ``"2:4,10"``."""
    values: list[int] = []
    try:
        for part in text.replace(" ", "").split(","):
            if not part:
                continue
            if ":" in part:
                bits = [int(b) for b in part.split(":")]
                if len(bits) not in (2, 3) or (len(bits) == 3 and bits[2] <= 0):
                    raise ValueError(part)
                step = bits[2] if len(bits) == 3 else 1
                span = range(bits[0], bits[1] + 1, step)
                if len(values) + len(span) > MAX_RATIOS:
                    raise CommandError(f"--mm {text!r} gives {len(values) + len(span)} values, "
                                       f"more than {MAX_RATIOS}; give a smaller range or a "
                                       "step (a:b:step)")
                values += list(span)
            else:
                values.append(int(part))
    except ValueError:
        raise CommandError(f"--mm {text!r}: write a range a:b or a:b:step, or a list like "
                           "2,3,5 (positive integers)") from None
    if not values or any(v < 1 for v in values):
        raise CommandError(f"--mm {text!r} gives no positive integer")
    return tuple(dict.fromkeys(values))


def parse_families(text: str) -> tuple[str, ...]:
    fams = tuple(dict.fromkeys(f.strip() for f in text.split(",") if f.strip()))
    bad = [f for f in fams if f not in ("in", "quad")]
    if not fams or bad:
        raise CommandError(f"--family {text!r}: use in, quad or in,quad")
    return fams


def run_panorama_cmd(args: argparse.Namespace) -> int:
    options = ContinuationOptions(step=args.step, stop_at_band=args.stop_at_band,
                                  shooting=ShootingOptions(dt_max=args.dt_max))
    spec = PanoramaSpec(m_b=args.mb, m_m=parse_mm(args.mm), families=parse_families(args.family),
                        wb_seed=args.wb_seed, wb_min=args.wb_min, wb_max=args.wb_max,
                        mode=args.mode, params=params_from_args(args, Omega=0.0),
                        options=options)
    require_breathers(spec.params)
    check_scheduler(args.scheduler)
    for m in spec.m_m:  # the longest common period of each ratio is at wb_min
        check_breather_budget(args, spec.wb_min, str(reduced_ratio(spec.m_b, m)), spec.params.N)
    panorama, report = run_panorama(spec, args.out, workers=args.workers,
                                    scheduler=args.scheduler, progress=cli_progress(args),
                                    retry_failed=not args.no_retry)
    require_finite(f"the panorama's branches in {args.out}", {"max_abs": panorama.max_abs},
                   "rerun the failing branches with a smaller --dt-max")
    from floquet_breathers.plotting.continuation import plot_panorama

    lines = [f"panorama: {len(panorama)} breathers on {len(panorama.branches)} branches"]
    lines += [f"  {fam}: " + ", ".join(f"{k or 'no spectrum'} {v}" for k, v in
                                       sorted(counts.items()))
              for fam, counts in panorama.counts().items()]
    return finish_sweep(args, panorama, report, "panorama.h5", plot_panorama, lines)
