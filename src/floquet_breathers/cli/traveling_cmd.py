"""``floquet-breathers traveling``: an exact traveling breather and its Floquet spectrum."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from floquet_breathers.cli import dissipation_flags
from floquet_breathers.cli.common import (
    SHOOTING_MATRICES,
    check_memory,
    cli_progress,
    not_computed_as_null,
    params_from_args,
    print_json,
    require_finite,
)
from floquet_breathers.cli.json_out import print_written
from floquet_breathers.cli.main import CommandError
from floquet_breathers.io import ResultFileError
from floquet_breathers.orbits import (
    ProblemError,
    SeedSearchError,
    ShootingOptions,
    TravelingBreather,
    TravelingProblem,
    commensurate_sets,
    find_traveling_breather,
    load_orbit,
)
from floquet_breathers.orbits.traveling_problem import check_lemma1, ring_wavenumber
from floquet_breathers.progress import task

#: JSON entries that only a Floquet analysis fills.
SPECTRUM_KEYS = ("max_abs_multiplier", "stability_tolerance", "symplecticity_error",
                 "multipliers", "krein")


def problem_from_args(args: argparse.Namespace) -> TravelingProblem:
    """The :class:`TravelingProblem` of the flags, refusing bad input with the flag named."""
    if args.mb is None:
        raise CommandError("--mb is required: the breather line m_b >= 1 (omega_i = 2 pi m_b/T_F; "
                           "see --list-sets)")
    step, m_b, m_m = int(args.step), int(args.mb), int(args.mm)
    if step == 0:
        raise CommandError("--step 0: need a nonzero integer s (sites advanced per T_F); a "
                           "standing breather is `floquet-breathers breather`")
    try:
        h = ring_wavenumber(args.h, args.N)
    except ProblemError as exc:
        raise CommandError(f"--h: {exc}") from None
    phi = args.phi
    given = {flag: value for flag, value in (("--TF", args.TF), ("--Omega", args.Omega),
                                             ("--omega-i", args.omega_i), ("--Vb", args.Vb))
             if value is not None}
    if not given:
        raise CommandError("give the fundamental time: --TF, or one of --Omega, --omega-i, "
                           "--Vb (T_F then follows; see --list-sets)")
    if "--TF" in given and len(given) > 1:
        others = [f for f in given if f != "--TF"]
        if others != ["--Omega"]:
            raise CommandError(f"--TF fixes T_F; drop {', '.join(others)} (omega_i = 2 pi "
                               "m_b/T_F and V_b = s/T_F follow)")
        try:
            implied = check_lemma1(h, step, args.Omega, args.TF)
        except ProblemError as exc:
            raise CommandError(f"--TF/--Omega/--step: {exc}") from None
        if implied != m_m:
            raise CommandError(f"--TF {args.TF:g} with --Omega {args.Omega:g} is the Lemma 1 set "
                               f"with m_m = {implied}, not --mm {m_m}; pass --mm {implied}")
        given = {"--TF": args.TF}
    elif len(given) > 1:
        raise CommandError(f"give one of --TF, --Omega, --omega-i, --Vb (got {', '.join(given)})")
    flag, value = next(iter(given.items()))
    names = {"--TF": "T_F", "--Omega": "Omega", "--omega-i": "omega_i", "--Vb": "V_b"}
    params = params_from_args(args, h=h, phi=phi, Omega=0.0)
    if not params.is_periodic:
        raise CommandError(f"--boundary {params.boundary}: a traveling breather needs a ring "
                           "(its shift by s sites is a symmetry only there); use --boundary "
                           "periodic")
    check_memory(f"--N {params.N}: a shooting Newton step", params.N,
                 dense_matrices=SHOOTING_MATRICES, fix="use a smaller --N")
    try:
        return TravelingProblem.create(step, m_b, m_m, params=params,
                                       **{names[flag]: float(value)})
    except ProblemError as exc:
        raise CommandError(f"{flag}: {exc}") from None


def _list_sets(args: argparse.Namespace) -> int:
    if args.Vb is None or args.omega_i is None:
        raise CommandError("--list-sets needs --Vb and --omega-i (the wished velocity and "
                           "internal frequency)")
    if args.max_step > args.N:
        raise CommandError(f"--max-step {args.max_step}: need 1 .. {args.N} (--N): on a ring "
                           f"of {args.N} sites a step s > N is the step s - N")
    try:
        rows = commensurate_sets(args.N, args.h, args.Vb, args.omega_i, Omega=args.Omega,
                                 max_step=args.max_step, count=args.count,
                                 m_m=None if args.Omega is not None else int(args.mm))
    except ProblemError as exc:
        raise CommandError(str(exc)) from None
    if args.json:
        print_json({"N": args.N, "h": args.h, "Omega": args.Omega, "V_b": args.Vb,
                    "omega_i": args.omega_i, "sets": [r.to_dict() for r in rows]})
        return 0
    print(f"Lemma 1 sets near V_b = {args.Vb:g}, omega_i = {args.omega_i:g} (N = {args.N}, "
          f"h = {args.h:.6g}" + (f", Omega = {args.Omega:g}" if args.Omega is not None else "")
          + "):")
    print(f"{'s':>3} {'m_b':>4} {'m_m':>5} {'T_F':>14} {'V_b':>10} {'omega_i':>10} "
          f"{'Omega':>11} {'distance':>9}")
    for r in rows:
        print(f"{r.step:>3} {r.m_b:>4} {r.m_m:>5} {r.T_F:>14.8f} {r.V_b:>10.6f} "
              f"{r.omega_i:>10.6f} {r.Omega:>11.7f} {r.distance:>9.2e}")
    return 0


def _check_solver_flags(args: argparse.Namespace) -> None:
    if args.seed_file is not None and not args.seed_file.exists():
        raise CommandError(f"--from {args.seed_file}: no such file")


def _solve(problem: TravelingProblem, args: argparse.Namespace, options: ShootingOptions
           ) -> tuple[TravelingBreather | None, dict[str, Any]]:
    """The orbit and what the search did (legs, placement)."""
    from floquet_breathers.continuation import ContinuationOptions, solve_traveling

    info: dict[str, Any] = {"seed": args.search}
    seed: Any = "kick"
    if args.seed_file is not None:
        try:
            seed = load_orbit(args.seed_file)
        except ResultFileError as exc:
            raise CommandError(f"--from: {exc}") from None
        if seed.params.N != problem.params.N:
            raise CommandError(f"--from {args.seed_file}: the orbit has N = {seed.params.N} "
                               f"sites, this run N = {problem.params.N}; pass --N "
                               f"{seed.params.N}")
        info["seed"] = str(args.seed_file)
        direct = find_traveling_breather(problem, seed=seed, options=options)
        if direct.converged:
            return direct, info
        info["direct"] = direct.status.reason
    if args.search == "kick" and args.seed_file is None:
        return find_traveling_breather(problem, seed="kick", options=options), info
    search = solve_traveling(problem, args.centre_at,
                             ContinuationOptions(step=0.01, spectrum=False, shooting=options),
                             seed_kappa=args.seed_kappa, seed=seed, spectrum=False)
    info.update({"converged": search.converged, "reason": search.reason,
                 "legs": [{"parameter": b.parameter, "points": len(b),
                           "values": [float(v) for v in b.values],
                           "stop": b.stop_reason} for b in search.legs],
                 "placement": search.placement})
    return search.orbit, info


#: Why ``traveling`` refuses a damped or driven lattice, and what to use instead.
NOT_DISSIPATIVE = ("damping (phase space contracts by exp(-gamma T_F) per period) and an "
                   "additive drive break the symmetry S_s of a traveling breather "
                   "(u(n + s, t + T_F) = u(n, t)), so none exists")
DISSIPATIVE_FIX = "study the damped lattice with simulate, breather or continue"


def run_traveling(args: argparse.Namespace) -> int:
    from floquet_breathers.model.params import LatticeParams

    dissipation_flags.refuse_dissipation(
        args, dissipation_flags.apply(args, LatticeParams(N=args.N)), NOT_DISSIPATIVE,
        DISSIPATIVE_FIX)
    if args.list_sets:
        return _list_sets(args)
    problem = problem_from_args(args)
    _check_solver_flags(args)
    options = ShootingOptions(dt_max=args.dt_max, scheme=args.scheme)
    # the search and the spectrum as the steps of one task
    with task(cli_progress(args), 1 + (not args.no_spectrum), "traveling: search") as steps:
        try:
            orbit, info = _solve(problem, args, options)
        except SeedSearchError as exc:
            orbit, info = None, {"seed": args.search, "reason": str(exc)}
        steps.advance(1)
        if orbit is not None and orbit.converged and not args.no_spectrum:
            from floquet_breathers.continuation import traveling_spectrum

            steps.relabel("traveling: spectrum of S_s M")
            orbit = orbit.with_spectrum(traveling_spectrum(orbit))
            steps.advance(1)
    if orbit is None:
        report = {"converged": False, "status": {"converged": False, "reason":
                                                 info.get("reason", "no orbit"), "advice": []},
                  "search": info, **problem.to_dict()}
        if args.json:
            print_json(report)
        else:
            print(f"NOT converged: {info.get('reason', 'no orbit')}")
        return 1
    converged = orbit.converged and orbit.problem.params == problem.params
    report = {**orbit.to_dict(), "converged": converged, "search": info}
    if not converged and orbit.converged:
        report["status"] = {"converged": False, "reason": info.get("reason", ""),
                            "advice": ["the last orbit reached is reported (its parameters "
                                       "differ from the target)"]}
    # nothing non-finite is written as a converged orbit (the JSON refuses it too)
    require_finite("the orbit", {"u0": orbit.u0, "p0": orbit.p0, "multipliers":
                                 orbit.multipliers}, "try a smaller --dt-max or another seed")
    files = {}
    if args.out is not None:
        orbit.save(args.out)
        files["orbit"] = str(args.out)
    if args.plot is not None:
        if not orbit.converged or not orbit.has_spectrum:
            raise CommandError("--plot needs a converged orbit and its spectrum (drop "
                               "--no-spectrum)")
        _plot(orbit, args.plot)
        files["plot"] = str(args.plot)
    if files:
        report["files"] = files
    if not orbit.has_spectrum:  # not computed (--no-spectrum): null, not NaN
        report = not_computed_as_null(report, SPECTRUM_KEYS)
    if args.json:
        print_json(report)
    else:
        print(orbit.summary())
        if not converged:
            print(f"  target not reached: {info.get('reason', '')}")
        print_written(files)
    return 0 if converged else 1


def _plot(orbit: TravelingBreather, path: Path) -> None:
    from floquet_breathers.paper.figures._traveling_data import orbit_fields, panel_title
    from floquet_breathers.plotting.traveling import plot_traveling_panels

    data = orbit_fields(orbit, quick=True)
    fig = plot_traveling_panels({**data, "title": panel_title("traveling breather", data)})
    fig.savefig(path, dpi=120)
