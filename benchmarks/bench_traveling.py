"""One exact traveling breather (N = 32) from a saved seed with its Floquet spectrum, against
the same Newton with DOP853 variational equations; and the time of a ``--search auto`` search.

Cases (kappa = 0.1, s = 1, m_b = 9, T_F = 57.84785):

* ``free``: d2 = 0, seed = the kicked breather after its transient (what ``seed="kick"``
  hands to Newton);
* ``surf_min``: h = 2 pi/32, m_m = 0, d2 = 0.4 at the modulation minimum, seed = the orbit
  at d2 = 0.35 (a continuation step away).

The seeds are saved in ``benchmarks/data/traveling_seeds.h5`` (made by this script when
missing).  Ours: :func:`floquet_breathers.orbits.find_traveling_breather` (shifted residual,
exact tangent map of srkn14a, residual <= 1e-12) then the spectrum of S_s M
(:func:`floquet_breathers.continuation.traveling_spectrum`, which reuses the last Newton
matrix), at ``dt_max`` = 0.05 (the solver default), 0.1 and 0.15.  Baseline: the same
pseudo-inverse Newton on S_s Phi(x) - x with the 2N-column variational system integrated by
scipy ``solve_ivp(DOP853, rtol = atol = 1e-12)``, to max |R| < 1e-11 (DOP853 at that
tolerance does not reach 1e-12 reliably), then the eigenvalues of S_s M.  Equal accuracy
is checked, not assumed: both orbits are integrated once more with 8 times finer steps of
srkn14a and their true defect max |S_s x(T_F) - x| is reported; the target (>= 30x) is
judged at equal accuracy: ours at the largest dt_max whose true defect is not above
DOP853's.

Run: ``.venv/bin/python benchmarks/bench_traveling.py [--json] [--repeat 3]`` (about a
minute, mostly the baseline).
"""

from __future__ import annotations

import argparse
import json
import math
import time
from pathlib import Path

import numpy as np
from baselines import shifted_newton_dop853
from record import add_record_arguments, row, write_record

from floquet_breathers.continuation import solve_traveling, traveling_spectrum
from floquet_breathers.io import read_result, write_result
from floquet_breathers.orbits import (
    ShootingOptions,
    TravelingProblem,
    find_traveling_breather,
    traveling_residual,
)
from floquet_breathers.orbits.traveling_seeds import kicked_seed

SEEDS = Path(__file__).parent / "data" / "traveling_seeds.h5"
DT_MAX = (0.05, 0.1, 0.15)
T_F = 57.84785


def problem(name: str, d2: float | None = None) -> TravelingProblem:
    if name == "free":
        return TravelingProblem.create(1, 9, 0, T_F=T_F, N=32, kappa=0.1, d2=0.0)
    return TravelingProblem.create(1, 9, 0, T_F=T_F, N=32, kappa=0.1, h=2 * math.pi / 32,
                                   d2=0.4 if d2 is None else d2)


def seeds() -> tuple[dict[str, np.ndarray], float]:
    """The saved seeds (made and saved first when the file is missing) and the seconds
    spent making them (0 when read)."""
    if SEEDS.exists():
        arrays, _, _ = read_result(SEEDS, "TravelingSeeds")
        return arrays, 0.0
    start = time.perf_counter()
    kicked = kicked_seed(problem("free"))
    near = solve_traveling(problem("surf", 0.35), "min", spectrum=False)
    if not near.converged:
        raise RuntimeError(f"no surfing orbit at d2 = 0.35: {near.reason}")
    arrays = {"free_u0": kicked.u0, "free_p0": kicked.p0, "surf_min_u0": near.orbit.u0,
              "surf_min_p0": near.orbit.p0}
    write_result(SEEDS, "TravelingSeeds", arrays, problem("free").params.to_dict(),
                 {"T_F": T_F, "surf_seed_d2": 0.35, "kick": kicked.kick})
    return arrays, time.perf_counter() - start


def ours(pr: TravelingProblem, seed: tuple[np.ndarray, np.ndarray], dt_max: float = 0.1):
    start = time.perf_counter()
    orbit = find_traveling_breather(pr, seed=seed,
                                    options=ShootingOptions(tol=1e-12, dt_max=dt_max))
    spec = traveling_spectrum(orbit)
    return time.perf_counter() - start, orbit, spec


def true_defect(pr: TravelingProblem, x: np.ndarray) -> float:
    """max |S_s x(T_F) - x| with srkn14a at dt <= 0.05 / 8 (a reference for both)."""
    n_steps = 8 * 2 * math.ceil(pr.T_F / 0.1)
    r, _ = traveling_residual(pr, x, n_steps, jacobian=False)
    return float(np.max(np.abs(r)))


def baseline(pr: TravelingProblem, seed: tuple[np.ndarray, np.ndarray]):
    start = time.perf_counter()
    x, residual, iterations, lam = shifted_newton_dop853(pr.params, np.concatenate(seed),
                                                         pr.T_F, pr.step)
    return time.perf_counter() - start, x, residual, iterations, lam


def matched(a: np.ndarray, b: np.ndarray) -> float:
    from scipy.optimize import linear_sum_assignment

    cost = np.abs(a[:, None] - b[None, :])
    rows, cols = linear_sum_assignment(cost)
    return float(cost[rows, cols].max())


CASES = {"free": "traveling breather N=32 from the kicked seed, Newton to 1e-12 + spectrum "
                 "of S_s M",
         "surf_min": "same, surfing at the minimum (d2 = 0.4) from the d2 = 0.35 orbit"}


def table_rows(report: dict) -> list[dict[str, str]]:
    """The speed-table rows: each case (every dt_max) and the ``--search auto`` times."""
    out = []
    for r in report["rows"]:
        ours = "; ".join(f"{o['seconds']:.3f} s at dt_max {o['dt_max']:g} (true defect "
                         f"{o['true_defect']:.1e})" for o in r["ours"])
        out.append(row(CASES[r["case"]], ours,
                       f"same Newton, DOP853 variational equations rtol 1e-12: "
                       f"{r['dop853_s']:.2f} s (true defect {r['dop853_true_defect']:.1e})",
                       f"{r['equal_accuracy_speedup']:.0f}x at equal accuracy; "
                       + " / ".join(f"{o['speedup']:.0f}x" for o in r["ours"]),
                       ">= 30x: " + ("met" if r["target_met"] else "not met")))
    out.append(row("same, `--search auto` search", "; ".join(
        f"{a['case']}: {a['seconds']:.2f} s" + ("" if a["converged"] else " (not converged)")
        for a in report["seed_auto"])))
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--repeat", type=int, default=3, help="timing repeats (min is kept)")
    add_record_arguments(parser)
    args = parser.parse_args()
    saved, made = seeds()
    rows = []
    for name in ("free", "surf_min"):
        pr = problem(name)
        seed = (saved[f"{name}_u0"], saved[f"{name}_p0"])
        ours(pr, seed)  # compile / load the numba kernels
        t_base, x, r_base, it_base, lam = baseline(pr, seed)
        base_defect = true_defect(pr, x)
        row = {"case": name, "dop853_s": t_base, "dop853_iterations": it_base,
               "dop853_residual": r_base, "dop853_true_defect": base_defect,
               "dop853_max_abs": float(np.max(np.abs(lam))), "ours": []}
        for dt_max in DT_MAX:
            runs = [ours(pr, seed, dt_max) for _ in range(args.repeat)]
            t_ours, orbit, spec = min(runs, key=lambda r: r[0])
            row["ours"].append({
                "dt_max": dt_max, "seconds": t_ours, "speedup": t_base / t_ours,
                "iterations": orbit.iterations, "residual": orbit.residual,
                "true_defect": true_defect(pr, orbit.state), "stability": spec.stability,
                "max_abs": float(spec.max_abs), "symplecticity": spec.symplecticity_error,
                "max_abs_x_difference": float(np.max(np.abs(x - orbit.state))),
                "multiplier_difference": matched(spec.multipliers, lam)})
        equal = [o for o in row["ours"] if o["true_defect"] <= base_defect]
        best = max(equal, key=lambda o: o["dt_max"]) if equal else None
        row["equal_accuracy_speedup"] = best["speedup"] if best else math.nan
        row["target_met"] = bool(best and best["speedup"] >= 30 and best["residual"] <= 1e-12)
        rows.append(row)
    autos = []
    for name, centre in (("free", "min"), ("surf_min", "min")):
        start = time.perf_counter()
        search = solve_traveling(problem(name), centre)
        autos.append({"case": name, "seconds": time.perf_counter() - start,
                      "converged": search.converged, "legs": [len(b) for b in search.legs]})
    report = {"benchmark": "traveling", "seed_file": str(SEEDS), "seeds_made_s": made,
              "rows": rows, "seed_auto": autos}
    write_record("traveling", report, table_rows, args)
    if args.json:
        print(json.dumps(report, indent=2))
        return
    for r in rows:
        print(f"{r['case']}: DOP853 {r['dop853_s']:.2f} s ({r['dop853_iterations']} Newton "
              f"updates, true defect {r['dop853_true_defect']:.1e}, max|lam| "
              f"{r['dop853_max_abs']:.9f})")
        for o in r["ours"]:
            print(f"   ours dt_max {o['dt_max']:.2f}: {o['seconds']:.3f} s = "
                  f"{o['speedup']:5.1f}x, {o['iterations']} updates, residual "
                  f"{o['residual']:.1e}, true defect {o['true_defect']:.1e}, |dx| "
                  f"{o['max_abs_x_difference']:.1e}, |dlam| {o['multiplier_difference']:.1e}, "
                  f"max|lam| {o['max_abs']:.9f} ({o['stability']})")
        print(f"   at equal accuracy: {r['equal_accuracy_speedup']:.1f}x")
    for a in autos:
        print(f"--search auto, {a['case']}: {a['seconds']:.2f} s (converged {a['converged']}, "
              f"legs of {a['legs']} points)")
    ok = all(r["target_met"] for r in rows)
    print("target (>= 30x, residual <= 1e-12):", "met" if ok else "NOT met")


if __name__ == "__main__":
    main()
