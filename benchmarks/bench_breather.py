"""Time to converge and analyze one Sievers-Takeno breather, against a scipy baseline.

Case: N = 16, wb = 0.98, paper parameters, in phase, wb/Omega = 10 and 10/3.

* ours: :func:`floquet_breathers.orbits.find_breather` (anticontinuous seed, reduced
  Newton shooting with the exact tangent map of srkn14a, dt <= 0.05) followed by
  :func:`floquet_breathers.stability.floquet.floquet_spectrum` (half-period map, Krein
  signatures, verdict).  Timed end to end, and also from the same seed as the baseline.
* baseline: the same reduced shooting (unknowns u0, residual p(T/2), Jacobian from the
  variational equations) with scipy ``solve_ivp(DOP853, rtol=1e-12, atol=1e-12)`` on the
  2N + 2N^2 variational system, from the same seed, to max |R| < 1e-11 (DOP853 at
  rtol 1e-12 cannot reach our 1e-13), then the full-period monodromy (2N columns) and
  its eigenvalues.

Times are CPU seconds of this process (both sides run on one thread; wall time on a shared
machine measures the others too).  Prints the times and their ratios (target: >= 50x,
< 50 ms per breather with spectrum).
Run: ``.venv/bin/python benchmarks/bench_breather.py [--json] [--repeat 5]`` (about
10 s, mostly the scipy baseline).
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np
from baselines import dop853_flow
from record import add_record_arguments, row, write_record

from floquet_breathers.orbits import BreatherProblem, anticontinuous_seed, find_breather
from floquet_breathers.orbits.shooting import newton_shooting, steps_per_period
from floquet_breathers.stability.floquet import floquet_spectrum

RATIOS = ("10", "10/3")


def ours_end_to_end(problem: BreatherProblem):
    start = time.process_time()
    b = find_breather(problem)
    spec = floquet_spectrum(b.params, b.u0, b.p0, 0.0, b.period, b.n_steps, symmetry="in")
    return time.process_time() - start, b, spec


def ours_from_seed(problem: BreatherProblem, seed):
    start = time.process_time()
    res = newton_shooting(problem, *seed)
    spec = floquet_spectrum(problem.params, res.u0, res.p0, 0.0, problem.period, res.n_steps,
                            symmetry="in")
    return time.process_time() - start, res, spec


def _flow(params, u0, p0, t_end, tangent):
    return dop853_flow(params, u0, p0, t_end, tangent)


def scipy_from_seed(problem: BreatherProblem, seed, tol=1e-11, max_iter=20):
    """Reduced in-phase shooting and monodromy with solve_ivp(DOP853) variational equations."""
    params = problem.params
    n = params.N
    half = 0.5 * problem.period
    start = time.process_time()
    x = seed[0].copy()
    residual = np.inf
    for _ in range(max_iter):
        u, p, mat = _flow(params, x, np.zeros(n), half, np.eye(2 * n)[:, :n])
        residual = float(np.max(np.abs(p)))
        if residual < tol:
            break
        x = x - np.linalg.solve(mat[n:], p)
    _, _, monodromy = _flow(params, x, np.zeros(n), problem.period, np.eye(2 * n))
    multipliers = np.linalg.eigvals(monodromy)
    return time.process_time() - start, x, residual, multipliers


def table_rows(report: dict) -> list[dict[str, str]]:
    """The speed-table rows: one per ratio (end to end and from the seed)."""
    rows = report["rows"]
    return [row(f"ST breather N={r['N']}, ratio {r['ratio']}, found + Floquet spectrum",
                f"{r['ours_end_to_end_ms']:.0f} ms end to end, {r['ours_from_seed_ms']:.0f} ms "
                "from the seed",
                f"shooting with DOP853 variational equations: "
                f"{r['scipy_dop853_from_seed_ms'] / 1e3:.2f} s",
                f"{r['speedup_end_to_end']:.0f}x / {r['speedup_from_seed']:.0f}x",
                "< 50 ms and >= 50x: " + ("met" if r["target_met"] else "not met"))
            for r in rows]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--repeat", type=int, default=5, help="timing repeats (min is kept)")
    add_record_arguments(parser)
    args = parser.parse_args()
    rows = []
    for ratio in RATIOS:
        problem = BreatherProblem.create(0.98, ratio, "in", "st")
        ours_end_to_end(problem)  # compile / load numba kernels
        t_end = min(ours_end_to_end(problem)[0] for _ in range(args.repeat))
        _, b, spec = ours_end_to_end(problem)
        n_half = steps_per_period(problem) // 2
        seed = anticontinuous_seed(problem, n_half=n_half)
        t_seed = min(ours_from_seed(problem, seed)[0] for _ in range(args.repeat))
        t_scipy, x_scipy, r_scipy, lam_scipy = scipy_from_seed(problem, seed)
        rows.append({
            "ratio": ratio, "N": problem.params.N, "ours_end_to_end_ms": 1e3 * t_end,
            "ours_from_seed_ms": 1e3 * t_seed, "scipy_dop853_from_seed_ms": 1e3 * t_scipy,
            "speedup_from_seed": t_scipy / t_seed, "speedup_end_to_end": t_scipy / t_end,
            "ours_residual": b.residual, "scipy_residual": r_scipy,
            "max_abs_u0_difference": float(np.max(np.abs(x_scipy - b.u0))),
            "ours_max_abs_multiplier": float(spec.max_abs),
            "scipy_max_abs_multiplier": float(np.max(np.abs(lam_scipy))),
            "ours_stability": spec.stability, "iterations": b.iterations,
            "target_met": bool(t_scipy / t_end >= 50 and t_end < 0.05),
        })
    report = {"benchmark": "breather", "rows": rows}
    write_record("breather", report, table_rows, args)
    if args.json:
        print(json.dumps(report, indent=2))
        return
    print(f"{'ratio':>6} {'ours e2e':>10} {'ours seed':>10} {'scipy':>10} {'x seed':>8} "
          f"{'x e2e':>8} {'|du0|':>9} {'max|lam| ours / scipy':>26}")
    for r in rows:
        print(f"{r['ratio']:>6} {r['ours_end_to_end_ms']:>8.1f}ms {r['ours_from_seed_ms']:>8.1f}ms "
              f"{r['scipy_dop853_from_seed_ms']:>8.0f}ms {r['speedup_from_seed']:>8.0f} "
              f"{r['speedup_end_to_end']:>8.0f} {r['max_abs_u0_difference']:>9.1e} "
              f"{r['ours_max_abs_multiplier']:>12.9f} / {r['scipy_max_abs_multiplier']:.9f}")
    ok = all(r["target_met"] for r in rows)
    print("target (>= 50x and < 50 ms end to end):", "met" if ok else "NOT met")


if __name__ == "__main__":
    main()
