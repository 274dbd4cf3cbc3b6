"""Speed of the harmonic-balance Newton for Sievers-Takeno breathers (wb = 0.98, N = 16).

For ratios wb/Omega = 1, 10, 20 (and 30 unless ``--quick``) and K = 15 m_b + 2 m_m
(default) and ``n_harmonics="auto"``: wall time of a whole solve (seed integration,
Newton steps, linear solves), Newton steps, K, final residual and truncation estimate;
and, at ratio 10, the three linear solvers (ring block elimination, dense LU, SuperLU) on
the same Newton step, plus Newton shooting on the same problem as a baseline.

Run: ``.venv/bin/python benchmarks/bench_harmonic_balance.py [--json] [--quick]``
(about 10-30 s on one core).
"""

from __future__ import annotations

import argparse
import json
import math
import time

import numpy as np
from record import add_record_arguments, row, write_record

from floquet_breathers.model import LatticeParams
from floquet_breathers.orbits import fourier_system as fsys
from floquet_breathers.orbits.fourier_basis import FourierBasis
from floquet_breathers.orbits.harmonic_balance import solve_harmonic_balance_raw

WB = 0.98
N = 16


def st_seed() -> tuple[np.ndarray, np.ndarray]:
    u0 = np.zeros(N)
    u0[N // 2] = 1.75
    return u0, np.zeros(N)


def solve_once(m_b: int, n_harmonics) -> dict:
    params = LatticeParams(N=N, Omega=WB / m_b)
    period = m_b * 2 * math.pi / WB
    start = time.perf_counter()
    result = solve_harmonic_balance_raw(params, period, "in", *st_seed(), n_harmonics, wb=WB)
    wall = time.perf_counter() - start
    return {"ratio": m_b, "mode": str(n_harmonics or "default"), "K": result.n_harmonics,
            "status": result.status.code, "newton_steps": result.iterations,
            "residual": result.residual, "truncation": result.truncation_estimate,
            "wall_s": wall, "solver": result.metadata.get("linear_solver")}


def linear_solvers(m_b: int = 10) -> dict:
    params = LatticeParams(N=N, Omega=WB / m_b)
    basis = FourierBasis.build("in", 15 * m_b + 2, m_b * 2 * math.pi / WB)
    coeffs = np.zeros((basis.size, N))
    coeffs[m_b, N // 2] = 1.7
    blocks = fsys.onsite_blocks(params, basis, coeffs)
    rhs = -fsys.as_vector(fsys.residual(params, basis, coeffs))
    out = {}
    for method in fsys.LINEAR_SOLVERS:
        start = time.perf_counter()
        sol = fsys.solve_linear(params, blocks, rhs, method)
        out[method] = {"wall_s": time.perf_counter() - start,
                       "relative_residual": sol.relative_residual}
    return out


def shooting_baseline(m_b: int = 10) -> dict:
    from floquet_breathers.orbits.problem import BreatherProblem
    from floquet_breathers.orbits.seeds import anticontinuous_seed
    from floquet_breathers.orbits.shooting import newton_shooting

    problem = BreatherProblem.create(WB, str(m_b), "in", "st", N=N)
    start = time.perf_counter()
    result = newton_shooting(problem, *anticontinuous_seed(problem))
    return {"ratio": m_b, "wall_s": time.perf_counter() - start,
            "converged": result.status.converged, "residual": result.residual}


def table_rows(report: dict) -> list[dict[str, str]]:
    """The speed-table rows: the ratio-10 solve and its Newton linear solvers."""
    ten = next(r for r in report["solves"] if r["ratio"] == 10 and r["mode"] == "default")
    linear = report["linear_solvers_ratio_10"]
    ring = min((v["wall_s"], k) for k, v in linear.items() if k != "dense")
    shooting = report["shooting_ratio_10"]
    return [row(f"ST breather N=16, ratio 10, K={ten['K']} ({ten['status']})",
                f"{ten['wall_s']:.2f} s ({ring[1]} solver {ring[0]:.3f} s per Newton solve)",
                f"dense LU {linear['dense']['wall_s']:.2f} s per solve; Newton shooting "
                f"{shooting['wall_s']:.2f} s", f"{linear['dense']['wall_s'] / ring[0]:.0f}x "
                "per solve")]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true", help="print JSON only")
    parser.add_argument("--quick", action="store_true", help="skip ratio 30")
    add_record_arguments(parser)
    args = parser.parse_args()
    solve_once(1, None)  # warm up numba caches and imports
    ratios = (1, 10, 20) if args.quick else (1, 10, 20, 30)
    rows = [solve_once(m_b, mode) for m_b in ratios for mode in (None, "auto")]
    report = {"solves": rows, "linear_solvers_ratio_10": linear_solvers(),
              "shooting_ratio_10": shooting_baseline()}
    write_record("harmonic_balance", report, table_rows, args)
    if args.json:
        print(json.dumps(report, indent=2))
        return
    print(f"{'ratio':>5} {'mode':>8} {'K':>5} {'status':>10} {'steps':>5} {'residual':>9} "
          f"{'trunc':>9} {'wall s':>7}  solver")
    for r in rows:
        print(f"{r['ratio']:>5} {r['mode']:>8} {r['K']:>5} {r['status']:>10} "
              f"{r['newton_steps']:>5} {r['residual']:>9.1e} {r['truncation']:>9.1e} "
              f"{r['wall_s']:>7.2f}  {r['solver']}")
    print("one Newton linear solve at ratio 10, K = 152:")
    for name, r in report["linear_solvers_ratio_10"].items():
        print(f"  {name:>6}: {r['wall_s']:.3f} s (relative residual {r['relative_residual']:.1e})")
    s = report["shooting_ratio_10"]
    print(f"Newton shooting, ratio 10: {s['wall_s']:.2f} s, residual {s['residual']:.1e}")


if __name__ == "__main__":
    main()
