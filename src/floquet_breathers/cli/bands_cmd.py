"""``floquet-breathers bands``: first-order and exact Floquet-Bloch phonon bands."""

from __future__ import annotations

import argparse
import math
from typing import Any

import numpy as np

from floquet_breathers.cli.common import (
    COUNT,
    NONNEGATIVE,
    POSITIVE,
    REAL,
    CommandError,
    Number,
    add_lock_arguments,
    add_output_flag,
    add_phase_arguments,
    add_quiet_arguments,
    check_budget,
    cli_progress,
    notify,
    parse_number,
    print_json,
    require_finite,
)
from floquet_breathers.model.params import PAPER_D0, PAPER_D2, PAPER_KAPPA
from floquet_breathers.progress import task
from floquet_breathers.spectral.bands import first_order_bands
from floquet_breathers.spectral.hill import (
    FloquetBlochBands,
    floquet_bloch_bands,
    suggest_harmonics,
)

THEORIES = ("first-order", "exact", "both")
#: Bytes per q and squared companion dimension of the exact solver (matrix, eigenvectors,
#: workspace).
HILL_BYTES = 64


#: Largest |m| of a band label: replicas w - m Omega that far out are far outside any
#: XTDFT window, and every label costs a pass over the wave numbers.
MAX_ORDER = 1000


def parse_orders(text: str) -> list[int]:
    """``-3:3`` (inclusive range) or a comma list ``0,1,-1``, labels in
    ``-MAX_ORDER .. MAX_ORDER``."""
    try:
        if ":" in text:
            lo, hi = (int(x) for x in text.split(":"))
            if hi < lo:
                raise ValueError
            orders = [lo, hi]
        else:
            orders = [int(x) for x in text.split(",") if x.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"--orders {text!r}: use an inclusive range like -3:3 or a list like 0,1,-1") from None
    if any(abs(m) > MAX_ORDER for m in orders):
        raise argparse.ArgumentTypeError(
            f"--orders {text!r}: band labels m must lie in -{MAX_ORDER}..{MAX_ORDER}; give a "
            "smaller range such as -3:3")
    return list(range(orders[0], orders[1] + 1)) if ":" in text else orders


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "bands", help="phonon bands of the modulated chain (first order and exact)",
        description="Phonon bands w(q) of the linear modulated chain "
                    "u'' = -(w0^2 + delta cos(h n - Omega t)) u + kappa Lap u: first-order "
                    "replicas w = -m Omega + sqrt(w0^2 + 2 kappa (1 - cos(q + m h))) and the "
                    "exact Floquet-Bloch (Hill) bands with the weight |A_0|^2 each band has in "
                    "an XTDFT map and the growth rate where a parametric tongue makes it "
                    "unstable.  Omega = 0 needs h = 2 pi j / L (static Bloch bands).")
    model = parser.add_argument_group("model (scaled units)")
    model.add_argument("--kappa", type=NONNEGATIVE, default=PAPER_KAPPA, help="coupling >= 0")
    model.add_argument("--delta", type=NONNEGATIVE, default=PAPER_D2 / PAPER_D0**3,
                       help="modulation depth >= 0 (default: the paper's d1 d2)")
    model.add_argument("--Omega", type=NONNEGATIVE, default=0.0,
                       help="modulation frequency >= 0")
    model.add_argument("--h", type=REAL, default=0.0,
                       help="modulation wave number (accepts e.g. 2pi/3)")
    model.add_argument("--omega0", type=POSITIVE, default=1.0, help="on-site frequency > 0")
    model.add_argument("--coupling-epsilon", type=Number(0.0, 1.0, high_open=True), default=0.0,
                       help="stiffness modulation of the bonds, kappa_b = kappa (1 + epsilon "
                            "cos(h (b + 1/2) - Omega t + phi)), 0 <= epsilon < 1 (exact bands)")
    add_phase_arguments(model)
    grid = parser.add_argument_group("wave numbers and bands")
    grid.add_argument("--q", default=None, help="comma-separated wave numbers, e.g. 0,0.5,pi/2")
    grid.add_argument("--nq", type=Number(2, integer=True), default=101,
                      help="otherwise nq equally spaced q in [0, 2 pi] (default 101)")
    grid.add_argument("--theory", choices=THEORIES, default="both")
    grid.add_argument("--orders", type=parse_orders, default=list(range(-3, 4)),
                      help="band labels m to report, e.g. -3:3 (default)")
    grid.add_argument("--harmonics", type=COUNT, default=None,
                      help="truncation M of the exact solver (default: chosen from delta, "
                           "Omega, kappa)")
    grid.add_argument("--negative", action="store_true",
                      help="also report the negative-frequency branch (w -> -w(-q))")
    out = parser.add_argument_group("output")
    out.add_argument("--json", action="store_true",
                     help="print one JSON object (parameters, exact-solver status, records)")
    add_output_flag(parser, out, "--plot", "draw the bands (PNG); the table is then not "
                    "printed (--table prints it too)")
    add_output_flag(parser, out, "--out", "write the exact bands (HDF5)")
    out.add_argument("--save", action=_Renamed, nargs="?", help=argparse.SUPPRESS)
    out.add_argument("--table", action="store_true", help="print the table also with --plot")
    add_lock_arguments(parser)
    add_quiet_arguments(parser)
    parser.set_defaults(func=run_bands)


class _Renamed(argparse.Action):
    def __call__(self, parser, namespace, values, option_string=None):
        parser.error("--save is now --out (the data file flag of every command): use --out "
                     "FILE")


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


def run_bands(args: argparse.Namespace) -> int:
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
                                        phi=args.phi, epsilon=args.coupling_epsilon)
        require_finite("the exact bands", {"w": exact.quasi_frequencies,
                                           "weight": exact.visibility,
                                           "growth": exact.growth_rates},
                       "give --harmonics explicitly or a smaller --delta")
        if args.out is not None:
            exact.save(args.out)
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
            "max_growth_rate": exact.max_growth_rate, "growth_tol": exact.growth_tol},
            "records": records, "files": files})
        return 0
    if args.plot is None or args.table:
        _print_table(args, exact, records)
    else:
        _print_header(args, exact)
        notify(args, f"{len(records)} band records not printed (with --plot); add --table or "
                     "--json to see them")
    for name, path in files.items():
        print(f"  wrote {name}: {path}")
    return 0


def _parameters(args: argparse.Namespace) -> dict[str, Any]:
    return {"kappa": args.kappa, "delta": args.delta, "Omega": args.Omega, "h": args.h,
            "omega0": args.omega0, "phi": args.phi, "epsilon": args.coupling_epsilon,
            "theory": args.theory,
            "orders": list(args.orders), "negative": args.negative}


def _print_header(args: argparse.Namespace, exact: FloquetBlochBands | None) -> None:
    print(f"# bands: kappa={args.kappa:g} delta={args.delta:g} Omega={args.Omega:g} "
          f"h={args.h:g} omega0={args.omega0:g} phi={args.phi:g}")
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
        growth = f"{r['growth_rate']:.3e}" if r["growth_rate"] > 0 else "-"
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
