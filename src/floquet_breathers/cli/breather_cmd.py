"""``floquet-breathers breather``: find an exact breather and its Floquet spectrum."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from floquet_breathers.cli import dissipation_flags
from floquet_breathers.cli.common import (
    REDUCED_SHOOTING_MATRICES,
    SHOOTING_MATRICES,
    CommandError,
    check_budget,
    check_memory,
    check_output_path,
    check_seed_state,
    cli_progress,
    given,
    nan_to_none,
    notify,
    params_from_args,
    print_json,
    require_finite,
)
from floquet_breathers.continuation.kappa_path import find_breather_in_family
from floquet_breathers.integrators import resolved_steps
from floquet_breathers.io import ResultFileError
from floquet_breathers.orbits import (
    Breather,
    BreatherProblem,
    FrequencyRatio,
    ShootingOptions,
)
from floquet_breathers.orbits.damped_seeds import damped_seed
from floquet_breathers.orbits.harmonic_balance import default_harmonics
from floquet_breathers.orbits.problem import ProblemError, is_branch_coding, parse_branches
from floquet_breathers.orbits.seeds import SeedError
from floquet_breathers.progress import task

#: Bytes per harmonic and squared site of the Fourier Newton solver (ring blocks).
FOURIER_BYTES = 64


def load_seed(flag: str, path: Path) -> Breather:
    """The breather of a seed file, or :class:`CommandError` naming the flag."""
    try:
        seed = Breather.load(path)
    except ResultFileError as exc:
        raise CommandError(f"{flag}: {exc}") from None
    check_seed_state(f"{flag} {path}", seed.u0, seed.p0, seed.converged)
    return seed


def problem_from_args(args: argparse.Namespace, seed: Breather | None = None,
                      source: str | None = None) -> BreatherProblem:
    """The :class:`BreatherProblem` named by the flags; with a ``seed`` breather every
    value not given explicitly (lattice, wb, ratio, family, coding, phi) is the seed's."""
    params = params_from_args(args, base=seed.params if seed else None, source=source,
                              Omega=0.0)
    if hasattr(args, "drive_amplitude"):  # the commands that declare the damping flags
        params = dissipation_flags.apply(args, params, base=seed.params if seed else None)
    coding = args.code if args.code is not None else (args.mode or "st")
    branches = None
    if is_branch_coding(coding):
        coding, branches = "st", coding
    wb, ratio, family, turning = args.wb, args.ratio, args.family, args.turning
    if params.is_driven and not params.is_modulated and seed is None:
        # the additive drive alone: the ratio is against omega_d (default 1: wb = omega_d)
        if not given(args, "ratio"):
            ratio = "1"
        if not given(args, "wb"):
            wb = params.drive_frequency * FrequencyRatio.parse(ratio).value
    if seed is not None:
        taken = []
        if not given(args, "wb"):
            wb = seed.wb
            taken.append(f"wb = {wb:.10g}")
        if not given(args, "ratio"):
            ratio = str(seed.ratio)
            taken.append(f"ratio {ratio}")
        if not given(args, "family"):
            family = seed.family
            taken.append(f"family {family}")
        if not (given(args, "code") or given(args, "mode")) and seed.problem.branches:
            branches = ",".join(seed.problem.branches)
            taken.append(f"code {branches}")
        elif not (given(args, "code") or given(args, "mode")):
            coding = seed.problem.coding
            taken.append("coding " + ",".join(str(int(c)) for c in coding))
        if not given(args, "turning") and seed.problem.turning != turning:
            turning = seed.problem.turning
            taken.append(f"turning {turning:+d}")
        if taken:
            notify(args, f"took {', '.join(taken)} from {source}")
    try:
        return BreatherProblem(params, wb, ratio, family, coding, turning=turning,
                               branches=parse_branches(branches))
    except ProblemError as exc:
        if branches is not None and "branch" in str(exc):
            raise CommandError(f"--code {branches}: {exc}") from None
        if params.is_driven and "omega_d" in str(exc):
            raise CommandError(f"--drive-frequency {params.drive_frequency:g}: {exc}") from None
        raise


def check_breather_budget(args: argparse.Namespace, wb: float, ratio: str, N: int,
                          method: str = "shooting", n_harmonics: int | str | None = None
                          ) -> None:
    """Refuse a breather whose dense Newton matrices (:func:`check_memory`) or Fourier
    system need too much memory, or whose common period too many steps (before any
    allocation)."""
    # (the reduced form, the default of a reversible problem, holds a quarter of it)
    full = getattr(args, "form", "auto") == "full" or getattr(args, "h", 0.0) != 0.0
    check_memory(f"--N {N}: a shooting Newton step ({'full' if full else 'reduced'} form)", N,
                 dense_matrices=SHOOTING_MATRICES if full else REDUCED_SHOOTING_MATRICES,
                 fix="use a smaller --N")
    r = FrequencyRatio.parse(ratio)
    period = r.common_period(wb)
    steps = getattr(args, "steps_per_period", None)
    if not steps:  # the library's rule and limit for one period, refused before computing
        lattice = params_from_args(args, Omega=r.omega_for(wb), N=N)
        try:
            steps = resolved_steps(lattice, period, args.dt_max,
                                   what=f"--ratio {ratio} at wb = {wb:g}: one period")
        except ValueError as exc:
            raise CommandError(str(exc)) from None
    check_budget(f"--ratio {ratio} at wb = {wb:g} (common period T = {period:.4g})",
                 steps=steps, fix="use a ratio with a smaller m_b or m_m, or a larger --dt-max")
    if method == "fourier":
        # (auto starts at the default and is bounded in memory by the solver itself)
        k = n_harmonics if isinstance(n_harmonics, int) else default_harmonics(r.m_b, r.m_m)
        check_budget(f"--method fourier with {k} harmonics and N = {N}",
                     memory=FOURIER_BYTES * k * N * N,
                     fix="use fewer --n-harmonics, a smaller --N or --method shooting")


def _spectrum(breather: Breather, extended: bool, method: str = "auto", count: int = 20):
    from floquet_breathers.stability.floquet import floquet_spectrum

    symmetry = breather.family if breather.form == "reduced" or (
        breather.method == "fourier") else None
    if not breather.problem.is_reversible:
        symmetry = None
    return floquet_spectrum(breather.params, breather.u0, breather.p0, 0.0, breather.period,
                            breather.n_steps, symmetry=symmetry, extended=extended,
                            scheme=breather.scheme, center=breather.problem.center_site,
                            method="dense" if extended else method, n_multipliers=count)


def _pairs(values) -> list[list[float]]:
    return [[float(z.real), float(z.imag)] for z in values]


def spectrum_path(out: Path, extended: bool = False) -> Path:
    """``<stem>_spectrum.h5`` (``_spectrum_extended.h5``) beside the breather file."""
    return out.with_name(f"{out.stem}_spectrum{'_extended' if extended else ''}.h5")


def run_breather(args: argparse.Namespace) -> int:
    if args.plot is not None and args.no_spectrum:
        raise CommandError("--plot draws the Floquet multipliers: drop --no-spectrum")
    if args.extended and args.spectrum_method == "krylov":
        raise CommandError("--extended needs the dense monodromy: give --spectrum-method dense "
                           "or auto (the extended spectrum is always dense)")
    if args.out is not None:  # the spectrum files written beside --out
        for extended in (False, True):
            check_output_path(f"--out {args.out}: the spectrum file",
                              spectrum_path(args.out, extended))
    seed = None
    if args.seed_file is not None:
        seed = load_seed("--from", args.seed_file)
    problem = problem_from_args(args, seed, f"--from {args.seed_file}")
    if seed is not None and seed.params.N != problem.params.N:
        raise CommandError(f"--from {args.seed_file}: the file's breather has N = "
                           f"{seed.params.N} sites, this run N = {problem.params.N}; "
                           f"pass --N {seed.params.N}")
    if not problem.params.is_hamiltonian and args.form == "reduced":
        raise CommandError("--form reduced: damping breaks time reversal and the drive fixes "
                           "the phase, so a damped or driven orbit has no reduced symmetric "
                           "form; use --form full or auto")
    check_breather_budget(args, problem.wb, str(problem.ratio), problem.params.N, args.method,
                          args.n_harmonics)
    options = ShootingOptions(dt_max=args.dt_max, steps_per_period=args.steps_per_period,
                              scheme=args.scheme)
    if problem.branches is not None and seed is None:
        try:  # the branches the single oscillator has, refused before the lattice solve
            damped_seed(problem, options)
        except SeedError as exc:
            raise CommandError(f"--code: {exc}") from None
    # the solve and the spectra as the steps of one task
    stages = 1 + (not args.no_spectrum) * (1 + bool(args.extended))
    with task(cli_progress(args), stages, "breather: Newton") as steps:
        breather = find_breather_in_family(problem, method=args.method, seed=seed,
                                           form=args.form, options=options,
                                           continuation=args.continuation,
                                           n_harmonics=args.n_harmonics)
        steps.advance(1)
        require_finite("the breather's state", {"u0": breather.u0, "p0": breather.p0},
                       "try a smaller --dt-max or another seed")
        spectrum = extended = None
        if breather.converged and not args.no_spectrum:
            steps.relabel("breather: Floquet spectrum")
            spectrum = _spectrum(breather, extended=False, method=args.spectrum_method,
                                 count=args.multipliers)
            steps.advance(1)
            if args.extended:
                steps.relabel("breather: extended spectrum")
                extended = _spectrum(breather, extended=True)
                steps.advance(1)
            for which in (spectrum, extended):
                if which is not None:
                    require_finite("the Floquet spectrum", {"multipliers": which.multipliers,
                                                            "max_abs": which.max_abs},
                                   "try a smaller --dt-max")
    report = summary_dict(breather, spectrum, extended)
    if args.out is not None:
        breather.save(args.out)
        report["files"] = {"breather": str(args.out)}
        if spectrum is not None:
            path = spectrum_path(args.out)
            spectrum.save(path)
            report["files"]["spectrum"] = str(path)
        if extended is not None:
            path = spectrum_path(args.out, extended=True)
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
        "family": breather.family, "phase": breather.family,
        "turning": breather.problem.turning, "modulation_phase": breather.params.phi,
        "mode": breather.mode, "coding": list(breather.problem.coding),
        "branches": None if breather.problem.branches is None else list(
            breather.problem.branches),
        "N": breather.params.N, "method": breather.method, "form": breather.form,
        "converged": breather.converged, "status": breather.status.to_dict(),
        "residual": nan_to_none(breather.residual), "iterations": breather.iterations,
        "periodicity_error": nan_to_none(breather.periodicity_error),
        "sigma_min": nan_to_none(breather.sigma_min),
        "n_steps": breather.n_steps, "energy": breather.energy, "flags": breather.flags,
        "kappa_path": list(breather.kappa_path), "path": breather.path,
        "u0": breather.u0, "p0": breather.p0,
        "params": breather.params.to_dict(), "wall_time": breather.wall_time,
        "multipliers": None, "krein": None, "max_abs_multiplier": None, "stability": None,
        "verdict": None, "resolution": None, "max_abs_resolved": None,
        "symplecticity_error": None,
    }
    if spectrum is not None:
        out.update({
            "multipliers": _pairs(spectrum.multipliers),
            "krein": [int(k) for k in spectrum.krein],
            "max_abs_multiplier": float(spectrum.max_abs),
            "max_abs_resolved": spectrum.max_abs_resolved,
            "stability": spectrum.stability,
            "verdict": spectrum.verdict,
            "resolution": float(spectrum.resolution),
            "stability_tolerance": float(spectrum.tolerance),
            "symplecticity_error": float(spectrum.symplecticity_error),
            "spectrum_message": spectrum.message,
        })
    if spectrum is not None and spectrum.dissipation is not None:
        out["dissipation"] = spectrum.dissipation.to_dict()
        out["attractor"] = spectrum.dissipation.is_attractor
    if extended is not None:
        out["extended"] = {
            "multipliers": _pairs(extended.multipliers),
            "krein": [int(k) for k in extended.krein],
            "max_abs_multiplier": float(extended.max_abs),
            "stability": extended.stability,
            "symplecticity_error": float(extended.symplecticity_error),
            "unit_pair_distance": nan_to_none(extended.extended_unit_distance),
        }
    return out


def _text(breather: Breather, spectrum, extended, report: dict[str, Any]) -> str:
    lines = [breather.summary()]
    if spectrum is not None:
        verdict = spectrum.verdict if spectrum.dissipation is None else (
            f"damped, {spectrum.dissipation.verdict}")
        lines += [
            f"  Floquet: {verdict}, max |lambda| = {spectrum.max_abs:.12g} "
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
