"""The flags of ``floquet-breathers breather``: a flag module (:mod:`.parser`), it imports no
numerics; the command runs in :mod:`.breather_cmd`."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from floquet_breathers.cli import dissipation_flags
from floquet_breathers.cli.choices import (
    AUTO_KRYLOV_SITES,
    MODE_NAMES,
)
from floquet_breathers.cli.model_flags import add_model_arguments
from floquet_breathers.cli.numbers import (
    COUNT,
    POSITIVE,
)
from floquet_breathers.cli.outputs import add_lock_arguments, add_output_flag
from floquet_breathers.cli.parser import add_quiet_arguments
from floquet_breathers.cli.solver_flags import add_dt_max_argument, add_scheme_argument

#: What ``--mode`` means (``breather``, ``continue``, ``stability-map``, ``panorama``).
MODE_HELP = ("anticontinuous mode: st (Sievers-Takeno, one site), page-in (two sites in "
             "phase), page-anti (two sites in anti-phase)")


def add_breather_arguments(group, ratio: str, ratio_help: str, wb_flags=("--wb",)) -> None:
    """--wb --ratio --family --turning --mode/--code: the breather of ``breather`` and
    ``continue``."""
    group.add_argument(*wb_flags, dest="wb", type=POSITIVE, default=0.98,
                       help="breather frequency wb > 0 (default 0.98)")
    group.add_argument("--ratio", default=ratio,
                       help=f"wb/Omega = m_b/m_m as a reduced fraction: {ratio_help}")
    group.add_argument("--family", choices=["in", "quad"], default="in",
                       help="in phase (p(0) = 0) or in quadrature (u(0) = 0) with the "
                            "modulation (default in)")
    group.add_argument("--turning", type=int, choices=[1, -1], default=1,
                       help="in phase, the side of the turning point where sites coded +1 "
                            "start: 1 (u(0) > 0) or -1 (u(0) < 0); it matters for "
                            "potentials that are not even (Morse, poly with odd terms)")
    which = group.add_mutually_exclusive_group()
    which.add_argument("--mode", default=None, choices=MODE_NAMES,
                       help=f"{MODE_HELP} (default: st)")
    which.add_argument("--code", default=None,
                       help="coding of consecutive sites, entries in {-1, 0, 1}, e.g. 1,0,-1; "
                            "on a damped driven lattice the branch of each site instead: "
                            "L, M or H (low, middle, high response), e.g. H,L,L (the other "
                            "sites low); with damping and a parametric drive alone (ratio "
                            "1/2) 0, P or -P (zero state, period-doubled response, its half-"
                            "period shift), e.g. P,0,0")


def harmonics_count(text: str) -> int | str:
    """``--n-harmonics``: a whole number >= 1, or ``auto``."""
    if str(text).strip().lower() == "auto":
        return "auto"
    try:
        return COUNT(text)
    except argparse.ArgumentTypeError as exc:
        raise argparse.ArgumentTypeError(f"{exc}, or auto") from None


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "breather", help="exact breather by Newton shooting, with its Floquet spectrum",
        description="Find a T-periodic breather of frequency wb with wb/Omega = m_b/m_m "
                    "(Omega follows from wb and the ratio) from the anticontinuous limit, "
                    "then its Floquet multipliers, Krein signatures and stability class.")
    add_model_arguments(parser, N=16, Omega=None)
    dissipation_flags.add_arguments(parser)
    dissipation_flags.add_chirp_refusal(parser)
    b = parser.add_argument_group("breather")
    add_breather_arguments(b, ratio="10", ratio_help="10 (Omega = wb/10), 1/2 (Omega = 2 wb), "
                           "10/3 (default 10)")
    s = parser.add_argument_group("solver")
    s.add_argument("--method", choices=["shooting", "fourier"], default="shooting",
                   help="shooting: Newton on the period map of the integrated lattice; "
                        "fourier: Newton on a truncated Fourier series in t (harmonic "
                        "balance, see --n-harmonics)")
    s.add_argument("--form", choices=["auto", "reduced", "full"], default="auto",
                   help="shooting form (auto: reduced symmetric form when h = 0)")
    s.add_argument("--continuation", choices=["auto", "kappa", "none"], default="auto",
                   help="auto (default): the direct solve when its family is proven, else "
                        "path-follow in kappa from 0 (or the --from file); kappa: always "
                        "path-follow; none: direct only, with a warning when its family is "
                        "not proven")
    add_dt_max_argument(s)
    s.add_argument("--steps-per-period", type=COUNT, default=None,
                   help="exact (even) number of steps per common period (default: the fewest "
                        "that keep dt <= --dt-max)")
    add_scheme_argument(s)
    s.add_argument("--n-harmonics", type=harmonics_count, default=None,
                   help="Fourier method: harmonics of 2 pi / T (default: chosen from m_b and "
                        "m_m), or auto (raised until the "
                        "last ones fall below 1e-13)")
    s.add_argument("--from", dest="seed_file", type=Path, default=None,
                   help="breather file (from --out) used as the seed; its lattice, wb, ratio, "
                        "family, coding and modulation phase are used unless given")
    o = parser.add_argument_group("output")
    o.add_argument("--extended", action="store_true",
                   help="also the multipliers of the extended autonomous system")
    o.add_argument("--no-spectrum", action="store_true", help="skip the Floquet analysis")
    add_spectrum_method_arguments(o)
    o.add_argument("--json", action="store_true", help="print one JSON object")
    add_output_flag(parser, o, "--out", "write the breather (HDF5); the spectrum goes to "
                    "<stem>_spectrum.h5")
    add_output_flag(parser, o, "--plot", "profile and multipliers (PNG)")
    add_lock_arguments(parser)
    add_quiet_arguments(parser)
    parser.set_defaults(func="breather_cmd:run_breather")


def add_spectrum_method_arguments(group: Any) -> None:
    """``--spectrum-method auto|dense|krylov`` and ``--multipliers`` (``breather``,
    ``continue``): how Floquet spectra are computed."""
    group.add_argument("--spectrum-method", choices=("auto", "dense", "krylov"), default="auto",
                       help="dense: the whole monodromy, all 2N multipliers; krylov: "
                            "matrix-free, the --multipliers of largest modulus, those nearest "
                            "+1 and -1 and the localized modes; auto (default): krylov above "
                            f"{AUTO_KRYLOV_SITES} sites")
    group.add_argument("--multipliers", type=COUNT, default=20,
                       help="multipliers of largest modulus the krylov method computes "
                            "(default 20)")


__all__ = ["MODE_HELP", "add_breather_arguments", "add_spectrum_method_arguments",
           "harmonics_count", "register"]
