"""Where unmodulated traveling breathers stop when kappa goes towards the paper's 0.0052.

What it computes (N = 32 unless said, s = 1, d2 = 0):

* ``pinning``: a stationary in-phase breather of frequency 0.977 kicked along the discrete
  gradient, p_n += lam (u_{n+1} - u_{n-1}), lam = -0.1 .. -1.5, at kappa = 0.0052, 0.02,
  0.05, 0.1: the velocity of its energy centre after the transient (a pinned breather does
  not move whatever the kick);
* ``fold``: the exact traveling breather (kicked seed at kappa = 0.1, Newton) for
  m_b = 9 and omega_i = 0.965 .. 0.985 (T_F = 2 pi m_b / omega_i, V_b = 1/T_F), continued
  in kappa at fixed T_F towards 0.0052 by pseudo-arclength (the traveling family of the
  continuation engine, steps 0.005 in the weighted norm): the smallest kappa it reaches,
  its folds, where and why it ends, the wing and the first non-null singular value of
  S_s M - I at the lowest kappa (-> 0 at a fold); one case also at N = 48 (finite size).
  Near a resonance of the wing with a ring phonon the solutions come in close sheets and
  the path can depend on the step: at omega_i = 0.965 steps of 0.005 cross at the fold
  onto a neighbouring isola and cycle on it to the point limit (steps of 0.002 fold at
  kappa = 0.0736 and delocalize at 0.0842); compare two steps before trusting a number.

It prints one line per case and keeps every row in a JSON file (default
``traveling_existence.json``) rewritten atomically after each; a rerun skips the cases
already there (``--fresh`` recomputes).

How long: about 1 min per continued family on one core (10 to 15 min in all;
``--quick``: pinning and two families, about 3 min).
Rerun: ``.venv/bin/python examples/traveling_existence.py [--quick] [--out FILE] [--fresh]``.
"""

from __future__ import annotations

import argparse
import json
import math
import time
from pathlib import Path

import numpy as np

from floquet_breathers.continuation import ContinuationOptions, continue_in_parameter
from floquet_breathers.io import write_json_atomic
from floquet_breathers.model.params import PAPER_KAPPA, LatticeParams
from floquet_breathers.orbits import (
    BreatherProblem,
    ShootingOptions,
    TravelingProblem,
    find_breather,
    find_traveling_breather,
)
from floquet_breathers.orbits.traveling_seeds import KickOptions, measure_motion

OMEGAS = (0.965, 0.97, 0.975, 0.9775, 0.98, 0.985)
KICKS = (-0.1, -0.3, -0.6, -1.0, -1.5)


def pinning(kappa: float) -> dict:
    lattice = LatticeParams(N=32, kappa=kappa, d2=0.0)
    b = find_breather(BreatherProblem.create(0.977, "1", "in", "st", params=lattice))
    rows = []
    for lam in KICKS:
        p0 = b.p0 + lam * (np.roll(b.u0, -1) - np.roll(b.u0, 1))
        v, w, _, _ = measure_motion(lattice, b.u0, p0, KickOptions())
        rows.append({"kick": lam, "velocity": v, "frequency": w})
    width = float((b.u0**2).sum() ** 2 / (b.u0**4).sum())
    return {"case": f"pinning kappa={kappa:g}", "kappa": kappa, "participation": width,
            "kicks": rows, "max_velocity": max(abs(r["velocity"]) for r in rows)}


def fold(omega_i: float, n_sites: int = 32) -> dict:
    problem = TravelingProblem.create(1, 9, 0, omega_i=omega_i, N=n_sites, kappa=0.1, d2=0.0)
    start = find_traveling_breather(problem)
    if not start.converged:
        return {"case": f"fold omega_i={omega_i} N={n_sites}", "converged": False,
                "reason": start.status.reason}
    # pseudo-arclength: the family round its folds (natural steps would land on other
    # families' orbits across a fold)
    options = ContinuationOptions(step=0.005, predictor="arclength", max_background=0.3,
                                  max_points=4000, events=False,
                                  shooting=ShootingOptions(max_iter=40))
    branch = continue_in_parameter(start.problem, "kappa", PAPER_KAPPA, options, seed=start)
    values = branch.values
    folds = values[np.nonzero(np.diff(np.sign(np.diff(values))))[0] + 1]
    lowest = branch.points[int(np.argmin(values))]
    null = np.asarray(lowest.null_vectors).shape[0] if np.asarray(lowest.null_vectors).size else 0
    stop = branch.end("down")
    return {"case": f"fold omega_i={omega_i} N={n_sites}", "converged": True,
            "omega_i": omega_i, "T_F": problem.T_F, "V_b": problem.V_b, "N": n_sites,
            "kappa_reach": float(lowest.value), "folds": [float(f) for f in folds],
            "code": stop.code, "reason": stop.reason, "kappa_end": float(stop.value),
            "wing_reach": float(lowest.background), "core_reach": float(lowest.core_amplitude),
            "sigma_next_reach": float(lowest.singular_values[null])
            if lowest.singular_values.size > null else math.nan,
            "stability_reach": lowest.stability, "points": len(branch),
            "stable_down_to": float(min((p.value for p in branch.points
                                         if p.stability == "stable"), default=math.nan))}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="pinning and two families")
    parser.add_argument("--out", type=Path, default=Path("traveling_existence.json"))
    parser.add_argument("--fresh", action="store_true", help="recompute every case")
    args = parser.parse_args()
    rows = [] if args.fresh or not args.out.exists() else json.loads(args.out.read_text())
    done = {r["case"] for r in rows}
    jobs = [("pinning", k) for k in (PAPER_KAPPA, 0.02, 0.05, 0.1)]
    omegas = (0.9775, 0.97) if args.quick else OMEGAS
    jobs += [("fold", w, 32) for w in omegas]
    if not args.quick:
        jobs.append(("fold", 0.9775, 48))
    for job in jobs:
        name = (f"pinning kappa={job[1]:g}" if job[0] == "pinning"
                else f"fold omega_i={job[1]} N={job[2]}")
        if name in done:
            continue
        start = time.perf_counter()
        row = pinning(job[1]) if job[0] == "pinning" else fold(job[1], job[2])
        row["seconds"] = time.perf_counter() - start
        rows.append(row)
        write_json_atomic(args.out, rows)
        if job[0] == "pinning":
            print(f"{name}: participation {row['participation']:.2f}, max |V| over kicks "
                  f"{row['max_velocity']:.2e}", flush=True)
        elif row.get("converged"):
            print(f"{name} (T_F = {row['T_F']:.4f}, V_b = {row['V_b']:.5f}): reaches kappa = "
                  f"{row['kappa_reach']:.5f} (folds at {np.round(row['folds'], 5)}; ends "
                  f"{row['code']} at {row['kappa_end']:.5f}), wing {row['wing_reach']:.3f} of "
                  f"the core there, next singular value {row['sigma_next_reach']:.2e}, stable "
                  f"down to {row['stable_down_to']:.4f}", flush=True)
        else:
            print(f"{name}: no start ({row['reason']})", flush=True)


if __name__ == "__main__":
    main()
