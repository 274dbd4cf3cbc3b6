"""Time of one monodromy matrix: our exact tangent map against scipy's DOP853.

Cases (paper parameters, Sievers-Takeno breather in phase, wb = 0.98):

* N = 16,  wb/Omega = 10, T = 20 pi / 0.98 (one modulation period, 10 breather periods);
* N = 160, wb/Omega = 20 (Omega = 0.049), T = one modulation period; the N = 16 breather
  of that ratio embedded in the larger ring (as in the paper's noisy runs, without noise).

For each case:

* ours: :func:`integrators.monodromy` (srkn14a, exact tangent map) with n = default
  steps (dt <= 0.05) and n/8, n/4, n/2, 2n; reference 8n.  Error = max |M - M_ref| /
  max |M_ref|.
* scipy: ``solve_ivp(DOP853, rtol=1e-12, atol=1e-12)`` on the 2N + 4N^2 variational
  equations (vectorized numpy right-hand side).  For N = 160 only ``--columns`` and
  4 x ``--columns`` columns (default 32, 128) are integrated and the time is extrapolated
  to 2N columns with the fit ``a + b columns`` (per-step overhead plus cost per column;
  the steps DOP853 chooses with fewer columns may differ slightly).  Its symplecticity
  error is then measured on the columns it has: max |X^T J X - J_SS|.
* ours, half period: the in-phase reversor gives ``M = R M_h^{-1} R M_h`` from the
  half-period map (:mod:`stability.reversible`) at half the cost; exact for a periodic
  symmetric orbit (the N = 160 embedding is periodic only up to its far tails).
* "equal accuracy": our cheapest run whose error is at most scipy's (step count
  interpolated in log-log between the sweep points, then run and checked); the time
  ratio scipy / ours is reported for it (target >= 100x).

Run: ``.venv/bin/python benchmarks/bench_monodromy.py [--json] [--quick] [--columns 8]``
(about 1-2 minutes on one core, mostly the scipy runs; ``--quick`` skips N = 160).
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np
from baselines import thread_scaling, variational_rhs
from record import add_record_arguments, row, write_record
from scipy.integrate import solve_ivp

from floquet_breathers.integrators import monodromy, symplectic_form, symplecticity_error
from floquet_breathers.model import LatticeParams
from floquet_breathers.orbits import BreatherProblem, find_breather
from floquet_breathers.stability import default_steps, full_period_monodromy

WB = 0.98


def breather_state(ratio: str, n_sites: int) -> tuple[LatticeParams, np.ndarray, np.ndarray,
                                                         float]:
    """N = 16 breather of the ratio, embedded (centred) in a ring of ``n_sites``."""
    found = find_breather(BreatherProblem.create(WB, ratio, "in", "st"))
    params = found.params.with_(N=n_sites)
    u0 = np.zeros(n_sites)
    p0 = np.zeros(n_sites)
    small = found.params.N
    shift = n_sites // 2 - small // 2
    u0[shift:shift + small] = found.u0
    p0[shift:shift + small] = found.p0
    return params, u0, p0, found.period


def scipy_monodromy(params, u0, p0, period, columns: np.ndarray) -> tuple[np.ndarray, float]:
    """Columns ``columns`` of M by DOP853; returns (2N x len(columns) block, seconds)."""
    n = params.N
    start_tangent = np.eye(2 * n)[:, columns]
    y0 = np.concatenate([u0, p0, start_tangent[:n].ravel(), start_tangent[n:].ravel()])
    start = time.perf_counter()
    sol = solve_ivp(variational_rhs(params, columns.size), (0.0, period), y0, method="DOP853",
                    rtol=1e-12, atol=1e-12)
    seconds = time.perf_counter() - start
    y = sol.y[:, -1]
    block = np.vstack([y[2 * n:2 * n + n * columns.size].reshape(n, columns.size),
                       y[2 * n + n * columns.size:].reshape(n, columns.size)])
    return block, seconds


def timed(function, repeat: int):
    best, result = np.inf, None
    for _ in range(repeat):
        start = time.perf_counter()
        result = function()
        best = min(best, time.perf_counter() - start)
    return best, result


def equal_accuracy_run(params, u0, p0, period, reference, scale, ours, target, repeat) -> dict:
    """Our cheapest run with error <= target: interpolate n in log-log between the sweep
    points that bracket the target (error ~ dt^order), then time and measure that run."""
    finer = next((row for row in ours if row["error"] <= target), None)
    if finer is None:
        return ours[-1]
    coarser = [row for row in ours if row["n_steps"] < finer["n_steps"]]
    if not coarser:
        return finer
    c = coarser[-1]
    slope = np.log(finer["error"] / c["error"]) / np.log(finer["n_steps"] / c["n_steps"])
    steps = int(np.ceil(c["n_steps"] * (target / c["error"]) ** (1 / slope)))
    if steps >= finer["n_steps"]:
        return finer
    seconds, (matrix, _, _) = timed(lambda: monodromy(params, u0, p0, 0.0, period, steps),
                                    repeat)
    error = float(np.abs(matrix - reference).max()) / scale
    if error > target:
        return finer
    return {"n_steps": steps, "dt": period / steps, "seconds": seconds, "error": error,
            "symplecticity_error": symplecticity_error(matrix)}


def run_case(label: str, ratio: str, n_sites: int, columns: int | None, repeat: int) -> dict:
    params, u0, p0, period = breather_state(ratio, n_sites)
    n = params.N
    base = default_steps(period)
    monodromy(params, u0, p0, 0.0, period / base, 1)  # compile / load the kernels
    reference, _, _ = monodromy(params, u0, p0, 0.0, period, 8 * base)
    scale = float(np.abs(reference).max())
    ours = []
    for steps in sorted({max(2, base // 8), max(2, base // 4), max(2, base // 2), base,
                         2 * base}):
        seconds, (matrix, _, _) = timed(lambda s=steps: monodromy(params, u0, p0, 0.0, period,
                                                                   s), repeat)
        ours.append({"n_steps": steps, "dt": period / steps,
                     "seconds": seconds, "error": float(np.abs(matrix - reference).max()) / scale,
                     "symplecticity_error": symplecticity_error(matrix)})
    j = symplectic_form(2 * n)
    if columns is None or columns >= 2 * n:
        chosen = np.arange(2 * n)
        block, sp_seconds = scipy_monodromy(params, u0, p0, period, chosen)
        extrapolated = sp_seconds
        measured = [(int(chosen.size), sp_seconds)]
    else:
        # Two column counts, spread over coordinates and momenta; the time is fitted as
        # a + b * columns (fixed per-step overhead plus cost per column) and evaluated at 2N.
        measured = []
        for count in (columns, 4 * columns):
            chosen = np.unique(np.linspace(0, 2 * n - 1, count).round().astype(int))
            block, sp_seconds = scipy_monodromy(params, u0, p0, period, chosen)
            measured.append((int(chosen.size), sp_seconds))
        (c1, t1), (c2, t2) = measured
        slope = (t2 - t1) / (c2 - c1)
        extrapolated = t2 + slope * (2 * n - c2)
    sp_sympl = float(np.abs(block.T @ j @ block - j[np.ix_(chosen, chosen)]).max())
    sp_error = float(np.abs(block - reference[:, chosen]).max()) / scale
    default = next(row for row in ours if row["n_steps"] == base)

    def half_period():
        half_map, _, _ = monodromy(params, u0, p0, 0.0, period / 2, base // 2)
        return full_period_monodromy(half_map, "in")

    half_seconds, rebuilt = timed(half_period, repeat)
    matched = equal_accuracy_run(params, u0, p0, period, reference, scale, ours, sp_error, repeat)
    return {
        "case": label, "N": n, "period": period, "Omega": params.Omega,
        "ours": ours,
        "scipy": {"columns": int(chosen.size), "measured": measured,
                  "seconds_full_matrix": extrapolated, "extrapolated": bool(chosen.size < 2 * n),
                  "error": sp_error, "symplecticity_error": sp_sympl},
        "equal_accuracy": {"ours_n_steps": matched["n_steps"], "ours_error": matched["error"],
                           "scipy_error": sp_error,
                           "speedup": extrapolated / matched["seconds"],
                           "ours_reaches_scipy_accuracy": bool(matched["error"] <= sp_error)},
        "speedup_default_steps": extrapolated / default["seconds"],
        "half_period": {"n_steps": base, "seconds": half_seconds,
                        "error": float(np.abs(rebuilt - reference).max()) / scale,
                        "symplecticity_error": symplecticity_error(rebuilt),
                        "speedup": extrapolated / half_seconds},
    }


def thread_case(repeat: int) -> dict:
    """The N = 160 monodromy (default steps) on 1 and 2 kernel threads: the 2N columns
    split in one block per thread (target >= 1.7x)."""
    params, u0, p0, period = breather_state("20", 160)[:4]
    n_steps = default_steps(period, params=params)

    def run(k: int) -> None:
        monodromy(params, u0, p0, 0.0, period, n_steps, threads=k)

    result = thread_scaling(run, repeat=repeat)
    result.update({"n_steps": n_steps, "target_speedup": 1.7})
    return result


def table_rows(report: dict) -> list[dict[str, str]]:
    """The speed-table rows: each case at equal accuracy, then two threads against one."""
    out = []
    for r in report["rows"]:
        eq, sp = r["equal_accuracy"], r["scipy"]
        seconds = sp["seconds_full_matrix"] / eq["speedup"]
        fit = " (fit from " + "/".join(str(c) for c, _ in sp["measured"]) + " columns)" \
            if sp["extrapolated"] else ""
        target = 100 if r["N"] <= 16 else 60
        out.append(row(f"{r['case']}, one period, equal accuracy ({eq['scipy_error']:.1e})",
                       f"{seconds * 1e3:.1f} ms ({eq['ours_n_steps']} steps, error "
                       f"{eq['ours_error']:.1e})",
                       f"DOP853: {sp['seconds_full_matrix']:.2f} s{fit} (symplecticity "
                       f"{sp['symplecticity_error']:.0e})", f"{eq['speedup']:.0f}x",
                       f">= {target}x: " + ("met" if eq["speedup"] >= target else "not met")))
    t = report["threads_N160"]
    if t is not None:
        out.append(row(f"same, N=160, 2 threads against 1 (default steps, {t['n_steps']})",
                       f"{t['seconds']['2']:.3f} s", f"{t['seconds']['1']:.3f} s",
                       f"{t['speedup']['2']:.2f}x", f"{t['target_speedup']}x: " + (
                           "met" if t["speedup"]["2"] >= t["target_speedup"] else "not met")))
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--quick", action="store_true", help="only the N = 16 case")
    parser.add_argument("--columns", type=int, default=32,
                        help="scipy columns for N = 160 (time extrapolated to 2N)")
    parser.add_argument("--repeat", type=int, default=3, help="best of this many of our runs")
    add_record_arguments(parser)
    args = parser.parse_args()
    rows = [run_case("N=16, wb/Omega=10", "10", 16, None, args.repeat)]
    threads = None
    if not args.quick:
        rows.append(run_case("N=160, wb/Omega=20", "20", 160, args.columns, args.repeat))
        threads = thread_case(args.repeat)
    report = {"benchmark": "monodromy", "rows": rows, "threads_N160": threads}
    write_record("monodromy", report, table_rows, args)
    if args.json:
        print(json.dumps(report, indent=2))
        return
    if threads is not None:
        print(f"N=160 monodromy (default steps {threads['n_steps']}): 1 thread "
              f"{threads['seconds']['1']:.3f} s, 2 threads {threads['seconds']['2']:.3f} s: "
              f"{threads['speedup']['2']:.2f}x (target 1.7x; load average before "
              f"{threads['load_average_before']:.2f}; spread {threads['spread']['1']:.2f} / "
              f"{threads['spread']['2']:.2f})")
    for case in rows:
        print(f"{case['case']}: T = {case['period']:.6g}")
        for r in case["ours"]:
            print(f"  ours  n = {r['n_steps']:6d} (dt {r['dt']:.4f}): {r['seconds'] * 1e3:9.2f} ms"
                  f"  error {r['error']:.2e}  symplecticity {r['symplecticity_error']:.1e}")
        sp = case["scipy"]
        runs = ", ".join(f"{t:.2f} s on {c} columns" for c, t in sp["measured"])
        note = f" (measured {runs}; fitted a + b columns at 2N)" if sp["extrapolated"] else ""
        print(f"  scipy DOP853: {sp['seconds_full_matrix']:.2f} s{note}  error {sp['error']:.2e}"
              f"  symplecticity {sp['symplecticity_error']:.1e}")
        hp = case["half_period"]
        print(f"  ours, half period + reversor (M = R M_h^-1 R M_h), n = {hp['n_steps']}: "
              f"{hp['seconds'] * 1e3:.2f} ms  error {hp['error']:.2e}  symplecticity "
              f"{hp['symplecticity_error']:.1e}  speed-up {hp['speedup']:.0f}x")
        eq = case["equal_accuracy"]
        print(f"  equal accuracy: ours n = {eq['ours_n_steps']} error {eq['ours_error']:.1e} vs "
              f"scipy {eq['scipy_error']:.1e}: speed-up {eq['speedup']:.0f}x "
              f"(default steps: {case['speedup_default_steps']:.0f}x)")


if __name__ == "__main__":
    main()
