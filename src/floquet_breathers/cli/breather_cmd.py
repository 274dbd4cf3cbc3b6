"""``floquet-breathers breather``: find an exact breather and its Floquet spectrum."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from floquet_breathers.cli.common import (
    add_model_arguments,
    params_from_args,
    parse_modulation_phase,
    print_json,
)
from floquet_breathers.cli.main import CommandError
from floquet_breathers.integrators import DEFAULT_SCHEME, SCHEMES
from floquet_breathers.io import ResultFileError
from floquet_breathers.orbits import (
    MODES,
    Breather,
    BreatherProblem,
    ShootingOptions,
    find_breather,
)


def register(subparsers: argparse._SubParsersAction) -> None:
    # conflict_handler="resolve": our --phase (in | quad) replaces the model's float
    # --phase, whose role is taken by --modulation-phase.
    parser = subparsers.add_parser(
        "breather", help="exact breather by Newton shooting, with its Floquet spectrum",
        conflict_handler="resolve",
        description="Find a T-periodic breather of frequency wb with wb/Omega = m_b/m_m "
                    "(Omega follows from wb and the ratio) from the anticontinuous limit, "
                    "then its Floquet multipliers, Krein signatures and stability class.")
    add_model_arguments(parser, N=16, Omega=None)
    b = parser.add_argument_group("breather")
    b.add_argument("--wb", type=float, default=0.98, help="breather frequency (default 0.98)")
    b.add_argument("--ratio", default="10",
                   help="wb/Omega = m_b/m_m as a reduced fraction: 10 (Omega = wb/10), 1/2 "
                        "(Omega = 2 wb), 10/3 (default 10)")
    which = b.add_mutually_exclusive_group()
    which.add_argument("--mode", default=None, choices=sorted(MODES),
                       help="anticontinuous mode: st (Sievers-Takeno), page-in, page-anti "
                            "(default st)")
    which.add_argument("--code", default=None,
                       help="coding of consecutive sites, entries in {-1, 0, 1}, e.g. 1,0,-1")
    b.add_argument("--phase", choices=["in", "quad"], default="in",
                   help="in phase (p(0) = 0) or in quadrature (u(0) = 0) with the modulation")
    b.add_argument("--modulation-phase", default="0",
                   help="model phase phi: 0 (t = 0 at a modulation maximum), pi (minimum), or "
                        "a number in radians (then only the full solver applies)")
    s = parser.add_argument_group("solver")
    s.add_argument("--method", choices=["shooting", "fourier"], default="shooting")
    s.add_argument("--form", choices=["auto", "reduced", "full"], default="auto",
                   help="shooting form (auto: reduced symmetric form when h = 0)")
    s.add_argument("--continuation", choices=["auto", "kappa", "none"], default="auto",
                   help="continue in kappa from 0 when direct Newton fails (auto)")
    s.add_argument("--dt-max", type=float, default=0.05, help="largest time step (0.05)")
    s.add_argument("--steps-per-period", type=int, default=None,
                   help="exact (even) number of steps per common period")
    s.add_argument("--scheme", choices=sorted(SCHEMES), default=DEFAULT_SCHEME)
    s.add_argument("--n-harmonics", type=int, default=None,
                   help="Fourier method: harmonics of 2 pi / T")
    s.add_argument("--from", dest="seed_file", type=Path, default=None,
                   help="breather file (from --out) used as the seed; same N required")
    o = parser.add_argument_group("output")
    o.add_argument("--extended", action="store_true",
                   help="also the multipliers of the extended autonomous system")
    o.add_argument("--no-spectrum", action="store_true", help="skip the Floquet analysis")
    o.add_argument("--json", action="store_true", help="print one JSON object")
    o.add_argument("--out", type=Path, default=None,
                   help="write the breather (HDF5); the spectrum goes to <stem>_spectrum.h5")
    o.add_argument("--plot", type=Path, default=None, help="profile and multipliers (PNG)")
    parser.set_defaults(func=run_breather)


def problem_from_args(args: argparse.Namespace) -> BreatherProblem:
    """The :class:`BreatherProblem` named by the command-line flags."""
    params = params_from_args(args, phi=parse_modulation_phase(args.modulation_phase), Omega=0.0)
    coding = args.code if args.code is not None else (args.mode or "st")
    return BreatherProblem(params, args.wb, args.ratio, args.phase, coding)


def _spectrum(breather: Breather, extended: bool):
    from floquet_breathers.stability.floquet import floquet_spectrum

    symmetry = breather.family if breather.form == "reduced" or (
        breather.method == "fourier") else None
    if not breather.problem.is_reversible:
        symmetry = None
    return floquet_spectrum(breather.params, breather.u0, breather.p0, 0.0, breather.period,
                            breather.n_steps, symmetry=symmetry, extended=extended,
                            scheme=breather.scheme, center=breather.problem.center_site)


def _pairs(values) -> list[list[float]]:
    return [[float(z.real), float(z.imag)] for z in values]


def run_breather(args: argparse.Namespace) -> int:
    problem = problem_from_args(args)
    options = ShootingOptions(dt_max=args.dt_max, steps_per_period=args.steps_per_period,
                              scheme=args.scheme)
    seed = None
    if args.seed_file is not None:
        try:
            seed = Breather.load(args.seed_file)
        except ResultFileError as exc:
            raise CommandError(f"--from: {exc}") from None
        if seed.params.N != problem.params.N:
            raise CommandError(f"--from {args.seed_file}: the file's breather has N = "
                               f"{seed.params.N} sites, this run N = {problem.params.N}; "
                               f"pass --N {seed.params.N}")
    breather = find_breather(problem, method=args.method, seed=seed, form=args.form,
                             options=options, continuation=args.continuation,
                             n_harmonics=args.n_harmonics)
    spectrum = extended = None
    if breather.converged and not args.no_spectrum:
        spectrum = _spectrum(breather, extended=False)
        if args.extended:
            extended = _spectrum(breather, extended=True)
    report = summary_dict(breather, spectrum, extended)
    if args.out is not None:
        breather.save(args.out)
        report["files"] = {"breather": str(args.out)}
        if spectrum is not None:
            path = args.out.with_name(f"{args.out.stem}_spectrum.h5")
            spectrum.save(path)
            report["files"]["spectrum"] = str(path)
        if extended is not None:
            path = args.out.with_name(f"{args.out.stem}_spectrum_extended.h5")
            extended.save(path)
            report["files"]["spectrum_extended"] = str(path)
    if args.plot is not None:
        if spectrum is None:
            raise CommandError("--plot needs a converged breather and its spectrum")
        _plot(breather, spectrum, args.plot)
        report.setdefault("files", {})["plot"] = str(args.plot)
    if args.json:
        print_json(report)
    else:
        print(_text(breather, spectrum, extended, report))
    return 0 if breather.converged else 1


def _plot(breather: Breather, spectrum, path: Path) -> None:
    try:
        from floquet_breathers.plotting.breather import plot_breather_panels
    except ImportError as exc:
        raise CommandError(f"--plot is not available yet ({exc})") from None
    fig = plot_breather_panels(breather, spectrum)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120)


def summary_dict(breather: Breather, spectrum, extended) -> dict[str, Any]:
    """The JSON object of the command."""
    out: dict[str, Any] = {
        "wb": breather.wb, "Omega": breather.Omega, "ratio": str(breather.ratio),
        "m_b": breather.ratio.m_b, "m_m": breather.ratio.m_m, "period": breather.period,
        "phase": breather.family, "modulation_phase": breather.params.phi,
        "mode": breather.mode, "coding": list(breather.problem.coding),
        "N": breather.params.N, "method": breather.method, "form": breather.form,
        "converged": breather.converged, "status": breather.status.to_dict(),
        "residual": breather.residual, "iterations": breather.iterations,
        "periodicity_error": breather.periodicity_error, "sigma_min": breather.sigma_min,
        "n_steps": breather.n_steps, "energy": breather.energy, "flags": breather.flags,
        "kappa_path": list(breather.kappa_path), "u0": breather.u0, "p0": breather.p0,
        "params": breather.params.to_dict(), "wall_time": breather.wall_time,
        "multipliers": None, "krein": None, "max_abs_multiplier": None, "stability": None,
        "symplecticity_error": None,
    }
    if spectrum is not None:
        out.update({
            "multipliers": _pairs(spectrum.multipliers),
            "krein": [int(k) for k in spectrum.krein],
            "max_abs_multiplier": float(spectrum.max_abs),
            "stability": spectrum.stability,
            "stability_tolerance": float(spectrum.tolerance),
            "symplecticity_error": float(spectrum.symplecticity_error),
            "spectrum_message": spectrum.message,
        })
    if extended is not None:
        out["extended"] = {
            "multipliers": _pairs(extended.multipliers),
            "krein": [int(k) for k in extended.krein],
            "max_abs_multiplier": float(extended.max_abs),
            "stability": extended.stability,
            "symplecticity_error": float(extended.symplecticity_error),
            "unit_pair_distance": float(extended.extended_unit_distance),
        }
    return out


def _text(breather: Breather, spectrum, extended, report: dict[str, Any]) -> str:
    lines = [breather.summary()]
    if spectrum is not None:
        lines += [
            f"  Floquet: {spectrum.stability}, max |lambda| = {spectrum.max_abs:.12g} "
            f"(resolution {spectrum.tolerance:.1e}), symplecticity error "
            f"{spectrum.symplecticity_error:.1e}",
            f"  {spectrum.message}",
        ]
    if extended is not None:
        lines.append(f"  extended system: {extended.stability}, max |lambda| = "
                     f"{extended.max_abs:.12g}, +1 pair within "
                     f"{extended.extended_unit_distance:.1e}")
    for name, path in report.get("files", {}).items():
        lines.append(f"  wrote {name}: {path}")
    return "\n".join(lines)
