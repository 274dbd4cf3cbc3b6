"""``floquet-breathers bands``: first-order and exact Floquet-Bloch phonon bands."""

from __future__ import annotations

import argparse
import math
from typing import Any

import numpy as np

from floquet_breathers.cli.common import (
    CommandError,
    check_budget,
    cli_progress,
    notify,
    parse_number,
    print_json,
    require_finite,
)
from floquet_breathers.cli.dissipation_flags import damping_of
from floquet_breathers.cli.json_out import print_written
from floquet_breathers.model.params import LatticeParams, ParameterError
from floquet_breathers.progress import task
from floquet_breathers.spectral.bands import first_order_bands
from floquet_breathers.spectral.damped_tongues import DampedTongues, damped_tongues
from floquet_breathers.spectral.hill import (
    FloquetBlochBands,
    floquet_bloch_bands,
    suggest_harmonics,
)

#: Bytes per q and squared companion dimension of the exact solver (matrix, eigenvectors,
#: workspace).
HILL_BYTES = 64


def _wavenumbers(args: argparse.Namespace) -> np.ndarray:
    if args.q is not None:
        try:
            values = [parse_number(x) for x in args.q.split(",") if x.strip()]
        except ValueError as exc:
            raise CommandError(f"--q: {exc}") from None
        if not values:
            raise CommandError("--q is empty; give wave numbers like 0,0.5,1")
        return np.array(values)
    check_budget(f"--nq {args.nq}", memory=args.nq * 8 * 64, fix="use a smaller --nq")
    return np.linspace(0.0, 2 * math.pi, args.nq)


def check_bands_budget(args: argparse.Namespace, nq: int) -> int | None:
    """Refuse an exact solve whose matrices would not fit (before allocating them);
    returns the truncation M when it is known in advance."""
    if args.theory == "first-order":
        return None
    harmonics = args.harmonics
    if harmonics is None and args.Omega > 0:
        try:
            harmonics = suggest_harmonics(args.delta, args.Omega, args.omega0, args.kappa,
                                          epsilon=args.coupling_epsilon)
        except ValueError as exc:  # the library's advice names its argument, not the flag
            raise CommandError(f"--Omega {args.Omega:g}: {exc} (here: --harmonics M)"
                               ) from None
    if harmonics is not None:
        dim = 2 * (2 * harmonics + 1)
        check_budget(f"the exact bands with M = {harmonics} harmonics at {nq} wave numbers",
                     memory=HILL_BYTES * nq * dim * dim,
                     fix="use fewer --harmonics or a smaller --nq")
    return harmonics


def band_records(q: np.ndarray, first_order: dict[int, dict[int, np.ndarray]] | None,
                 exact: FloquetBlochBands | None, orders: list[int], branches: list[int]
                 ) -> list[dict[str, Any]]:
    """One record per (theory, branch, band m, q): w, weight (exact: |A_0|^2), growth rate."""
    records = []
    for branch in branches:
        if first_order is not None:
            for m, w in first_order[branch].items():
                records += [dict(theory="first-order", branch=branch, m=m, q=float(qi),
                                 w=float(wi), weight=None, growth_rate=0.0)
                            for qi, wi in zip(q, w, strict=True)]
        if exact is not None:
            for m in orders:
                if m not in exact.harmonics:
                    continue
                col = exact.column(m, branch)
                records += [dict(theory="exact", branch=branch, m=m, q=float(qi), w=float(wi),
                                 weight=float(vi), growth_rate=float(gi))
                            for qi, wi, vi, gi in zip(q, exact.quasi_frequencies[:, col],
                                                      exact.visibility[:, col],
                                                      exact.growth_rates[:, col], strict=True)]
    return records


def _damping(args: argparse.Namespace) -> float:
    """gamma of --damping / --Q, refused before any computing when out of range."""
    gamma = damping_of(args, args.omega0)
    flag = "--Q" if args.Q is not None else "--damping"
    if gamma >= 2 * args.omega0:
        raise CommandError(f"{flag}: gamma = {gamma:g} must be < 2 omega0 = {2 * args.omega0:g}"
                           " (underdamped modes); give a smaller --damping or a larger --Q")
    if gamma > 0 and args.Omega == 0 and args.delta >= args.omega0**2 - gamma**2 / 4:
        raise CommandError(f"--delta {args.delta:g} with {flag} (gamma = {gamma:g}) at --Omega 0: "
                           f"the static well needs delta < omega0^2 - gamma^2/4 = "
                           f"{args.omega0**2 - gamma**2 / 4:.6g}; give a smaller --delta or "
                           "damping")
    if gamma > 0 and args.theory == "first-order":
        raise CommandError(f"{flag} needs the exact bands (the first-order replicas carry no "
                           "damping): use --theory exact or both")
    return gamma


def _tongues(args: argparse.Namespace, q: np.ndarray, gamma: float) -> DampedTongues | None:
    """Damping thresholds of tongues 1..--tongues on the q grid (h = 0 only)."""
    if gamma == 0 or abs(math.remainder(args.h, 2 * math.pi)) > 1e-12:
        return None
    params = LatticeParams(N=3, kappa=args.kappa, omega0=args.omega0, potential="linear",
                           delta=args.delta, coupling_epsilon=args.coupling_epsilon)
    try:
        return damped_tongues(params, orders=range(1, args.tongues + 1), gamma=gamma, q=q)
    except ParameterError as exc:
        raise CommandError(f"--damping: {exc}") from None


def run_bands(args: argparse.Namespace) -> int:
    gamma = _damping(args)
    if args.out is not None and args.theory == "first-order":
        raise CommandError("--out writes the exact bands: use --theory exact or both")
    q = _wavenumbers(args)
    check_bands_budget(args, q.size)
    branches = [1, -1] if args.negative else [1]
    first = None
    if args.theory in ("first-order", "both"):
        first = {b: first_order_bands(q, args.kappa, args.Omega, args.h, orders=args.orders,
                                      omega0=args.omega0, branch=b) for b in branches}
    exact = None
    if args.theory in ("exact", "both"):
        with task(cli_progress(args), None, "bands: exact Floquet-Bloch (Hill)"):
            exact = floquet_bloch_bands(q, args.kappa, args.delta, args.Omega, args.h,
                                        n_harmonics=args.harmonics, omega0=args.omega0,
                                        phi=args.phi, epsilon=args.coupling_epsilon,
                                        damping=gamma)
        require_finite("the exact bands", {"w": exact.quasi_frequencies,
                                           "weight": exact.visibility,
                                           "growth": exact.growth_rates},
                       "give --harmonics explicitly or a smaller --delta")
        if args.out is not None:
            exact.save(args.out)
    tongues = _tongues(args, q, gamma) if exact is not None else None
    records = band_records(q, first, exact, args.orders, branches)
    files = {}
    if args.out is not None:
        files["bands"] = str(args.out)
    if args.plot is not None:  # files first: a closed stdout must not lose them
        _plot(args, q, first, exact)
        files["plot"] = str(args.plot)
    if args.json:
        print_json({"parameters": _parameters(args), "exact": None if exact is None else {
            "method": exact.method, "n_harmonics": exact.n_harmonics, "status": exact.status,
            "max_growth_rate": exact.max_growth_rate, "growth_tol": exact.growth_tol,
            "damping": exact.damping}, "tongues": _tongue_records(tongues),
            "records": records, "files": files})
        return 0
    if args.plot is None or args.table:
        _print_table(args, exact, records)
    else:
        _print_header(args, exact)
        notify(args, f"{len(records)} band records not printed (with --plot); add --table or "
                     "--json to see them")
    _print_tongues(args, gamma, tongues)
    print_written(files)
    return 0


def _tongue_records(tongues: DampedTongues | None) -> list[dict[str, Any]] | None:
    if tongues is None:
        return None
    return [{"order": int(n), "threshold_delta": None if math.isnan(d) else float(d),
             "Omega": None if math.isnan(w) else float(w), "status": tongues.status}
            for n, d, w in zip(tongues.orders, tongues.thresholds, tongues.threshold_Omega,
                               strict=True)]


def _print_tongues(args: argparse.Namespace, gamma: float, tongues: DampedTongues | None
                   ) -> None:
    if gamma == 0 or args.theory == "first-order":
        return
    if tongues is None:
        print(f"# damped tongues: thresholds not computed for h = {args.h:g} (only a "
              "modulation uniform in space decouples the modes; the growth rates above "
              "include the damping)")
        return
    print(f"# damped tongues (gamma = {gamma:g}, status: {tongues.status}): the zero state "
          "is unstable for delta above")
    for n, d, w in zip(tongues.orders, tongues.thresholds, tongues.threshold_Omega,
                       strict=True):
        where = (f"delta_c = {d:.10g} at Omega = {w:.10g}" if math.isfinite(d) else
                 f"none below delta = {tongues.depth_max:g}")
        print(f"#   tongue {int(n)}: {where}")


def _parameters(args: argparse.Namespace) -> dict[str, Any]:
    return {"kappa": args.kappa, "delta": args.delta, "Omega": args.Omega, "h": args.h,
            "omega0": args.omega0, "phi": args.phi, "epsilon": args.coupling_epsilon,
            "damping": damping_of(args, args.omega0),
            "theory": args.theory,
            "orders": list(args.orders), "negative": args.negative}


def _print_header(args: argparse.Namespace, exact: FloquetBlochBands | None) -> None:
    print(f"# bands: kappa={args.kappa:g} delta={args.delta:g} Omega={args.Omega:g} "
          f"h={args.h:g} omega0={args.omega0:g} phi={args.phi:g}"
          + (f" damping={exact.damping:g}" if exact is not None and exact.damping else ""))
    if exact is not None:
        print(f"# exact: {exact.method}, M={exact.n_harmonics}, status: {exact.status}; "
              f"max growth rate {exact.max_growth_rate:.3e} (resolution {exact.growth_tol:g})")


def _print_table(args: argparse.Namespace, exact: FloquetBlochBands | None,
                 records: list[dict[str, Any]]) -> None:
    _print_header(args, exact)
    if exact is not None:
        print("# weight = |A_0|^2, relative XTDFT intensity of the band at (q, w)")
    print(f"{'theory':<12}{'branch':>7}{'m':>4}{'q':>12}{'w':>16}{'weight':>12}{'growth':>12}")
    for r in records:
        weight = "-" if r["weight"] is None else f"{r['weight']:.3e}"
        growth = f"{r['growth_rate']:.3e}" if r["growth_rate"] != 0 else "-"
        print(f"{r['theory']:<12}{r['branch']:>+7d}{r['m']:>4d}{r['q']:>12.6f}"
              f"{r['w']:>16.10f}{weight:>12}{growth:>12}")


def _plot(args: argparse.Namespace, q: np.ndarray, first: dict | None,
          exact: FloquetBlochBands | None) -> None:
    from floquet_breathers.plotting.bands import plot_bands
    from floquet_breathers.spectral.space_modulation import split_points

    marks = None
    if args.Omega == 0 and args.delta > 0:
        marks = split_points(args.h)
    title = (f"kappa={args.kappa:g}, delta={args.delta:g}, Omega={args.Omega:g}, "
             f"h={args.h:.4g}")
    fig = plot_bands(exact, None if first is None else first[1], q,
                     first_order_negative=None if first is None else first.get(-1),
                     orders=args.orders,
                     branches=[1, -1] if args.negative else [1], split_points=marks,
                     title=title)
    args.plot.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.plot, dpi=150)
    import matplotlib.pyplot as plt

    plt.close(fig)
