"""``floquet-breathers panorama``: stability of breathers over many ratios m_b/m_m along wb
(paper fig_phonon_band_breathers), on a process pool or a Dask cluster, resumable."""

from __future__ import annotations

import argparse

from floquet_breathers.cli import dissipation_flags
from floquet_breathers.cli.breather_cmd import check_breather_budget
from floquet_breathers.cli.common import (
    CommandError,
    cli_progress,
    params_from_args,
    require_breathers,
    require_finite,
)
from floquet_breathers.cli.sweeps import check_scheduler, finish_sweep
from floquet_breathers.continuation import ContinuationOptions
from floquet_breathers.orbits import ShootingOptions
from floquet_breathers.sweeps import PanoramaSpec, reduced_ratio, run_panorama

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


#: Why ``panorama`` refuses a damped or driven lattice, and what to use instead.
NOT_DISSIPATIVE = ("each panorama branch starts from the Hamiltonian breather of the "
                   "uncoupled lattice (kappa = 0) and moves Omega = wb m_m/m_b with wb, but "
                   "a damped lattice has no breather there without a drive at omega_d = wb, "
                   "and a fixed omega_d is incommensurate with the moving wb")
DISSIPATIVE_FIX = ("map a damped driven breather with stability-map --code (wb = omega_d) or "
                   "continue it with continue --vary drive_frequency")


def run_panorama_cmd(args: argparse.Namespace) -> int:
    params = dissipation_flags.apply(args, params_from_args(args, Omega=0.0))
    dissipation_flags.refuse_dissipation(args, params, NOT_DISSIPATIVE, DISSIPATIVE_FIX)
    options = ContinuationOptions(step=args.step, stop_at_band=args.stop_at_band,
                                  shooting=ShootingOptions(dt_max=args.dt_max))
    spec = PanoramaSpec(m_b=args.mb, m_m=parse_mm(args.mm), families=parse_families(args.family),
                        wb_seed=args.wb_seed, wb_min=args.wb_min, wb_max=args.wb_max,
                        mode=args.mode, params=params,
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
