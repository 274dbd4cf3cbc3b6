"""Time per continuation point of a dissipative branch, against a Hamiltonian branch.

Cases (hard phi4 sites, beta = 1, no parametric modulation, arclength steps of 0.05 with
every event kind and the dense spectrum at every point):

* ``N = 1``: the single damped driven oscillator (gamma = 0.05, A = 0.1; site 0 of the
  uncoupled 3-site ring of :mod:`floquet_breathers.orbits.damped_seeds`, the other sites at
  rest) continued in ``omega_d`` from 1.0 to 1.8 round both folds of its response curve;
* ``N = 16``: the dissipative breather ``H`` (kappa = 0.01) continued in ``omega_d`` from
  1.3 to 1.5;
* baseline (named ``hamiltonian``): the Sievers-Takeno breather of the same N = 16 lattice
  without damping and drive, continued in ``wb`` (ratio 1) from 1.3 to 1.5 with the same
  steps, in the same run.

CPU time (``time.process_time``) per accepted point, every case's kernels compiled by a
short branch first, Newton updates per point and the ratio of the N = 16 dissipative
branch to the baseline.  Run:
``.venv/bin/python benchmarks/bench_damped_continuation.py [--json]`` (about 20 s of CPU).
"""

from __future__ import annotations

import argparse
import json
import os
import time

import numpy as np
from record import add_record_arguments, row, write_record

from floquet_breathers.continuation import ContinuationOptions, continue_in_parameter
from floquet_breathers.model.params import LatticeParams
from floquet_breathers.orbits import BreatherProblem, FrequencyRatio
from floquet_breathers.orbits.damped_seeds import oscillator_responses, single_site_params

HARD = dict(potential="phi4(beta=1.0)", d2=0.0)
DAMPED = dict(damping=0.05, drive_amplitude=0.1)
OPTIONS = ContinuationOptions(step=0.05, predictor="arclength")


def timed(problem: BreatherProblem, parameter: str, stop: float, seed=None) -> dict:
    start = time.process_time()
    branch = continue_in_parameter(problem, parameter, stop, OPTIONS, seed=seed)
    cpu = time.process_time() - start
    points = max(len(branch) - 1, 1)  # the first point is not a continuation step
    return {"points": len(branch), "cpu_s": cpu, "ms_per_point": 1e3 * cpu / points,
            "newton_per_point": float(np.mean(branch.iterations)),
            "events": [e.type for e in branch.events], "stop": branch.stop_code}


def single_oscillator() -> tuple[BreatherProblem, tuple]:
    lattice = single_site_params(LatticeParams(N=3, kappa=0.0, drive_frequency=1.0,
                                               **HARD, **DAMPED))
    low = oscillator_responses(lattice, 1.0)[0]
    problem = BreatherProblem(lattice, 1.0, FrequencyRatio(1), "in", (1, 0, 0), first_site=0)
    return problem, (np.array([low.u0, 0.0, 0.0]), np.array([low.p0, 0.0, 0.0]))


def table_rows(figures: dict) -> list[dict[str, str]]:
    """The speed-table rows: the single oscillator round its folds, and the dissipative
    breather against the Hamiltonian branch of the same lattice."""
    cases = figures["cases"]
    base = cases["hamiltonian"]

    def ours(case: dict) -> str:
        events = ", ".join(case["events"]) or "no events"
        return (f"{case['ms_per_point']:.0f} ms CPU ({case['points']} points, "
                f"{case['newton_per_point']:.1f} Newton each; {events})")

    hamiltonian = (f"Sievers-Takeno N=16 in wb 1.3 to 1.5, undamped: "
                   f"{base['ms_per_point']:.0f} ms CPU ({base['points']} points)")
    one = cases["N=1"]
    return [row("per continuation point, damped driven phi4 oscillator (gamma = 0.05, "
                "A = 0.1), omega_d 1.0 to 1.8 round both folds, arclength, events + spectrum",
                ours(one), "-", "", ""),
            row("per continuation point, dissipative breather H, N=16 (kappa = 0.01), "
                "omega_d 1.3 to 1.5, arclength, events + spectrum",
                ours(cases["N=16"]), hamiltonian,
                f"{figures['ratio_N16_to_hamiltonian']:.2f}x", "")]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    add_record_arguments(parser)
    args = parser.parse_args()
    load_before = os.getloadavg()[0]
    lattice = LatticeParams(N=16, kappa=0.01, **HARD)
    single, seed = single_oscillator()
    breather = BreatherProblem.create(1.3, "1", mode="H", params=lattice.with_(
        drive_frequency=1.3, **DAMPED))
    hamiltonian = BreatherProblem.create(1.3, "1", mode="st", params=lattice)
    # compile (or load from numba's cache) every case's kernels outside the timing
    continue_in_parameter(single, "drive_frequency", 1.1, OPTIONS, seed=seed)
    continue_in_parameter(breather, "drive_frequency", 1.35, OPTIONS)
    continue_in_parameter(hamiltonian, "wb", 1.35, OPTIONS)
    rows = {"N=1": timed(single, "drive_frequency", 1.8, seed),
            "N=16": timed(breather, "drive_frequency", 1.5),
            "hamiltonian": timed(hamiltonian, "wb", 1.5)}
    ratio = rows["N=16"]["ms_per_point"] / rows["hamiltonian"]["ms_per_point"]
    figures = {"cases": rows, "ratio_N16_to_hamiltonian": ratio}
    write_record("damped_continuation", figures, table_rows, args, load_before)
    if args.json:
        print(json.dumps(figures, indent=2))
        return
    for name, case in rows.items():
        print(f"{name:12s} {case['points']:4d} points  {case['ms_per_point']:8.1f} ms CPU/point  "
              f"{case['newton_per_point']:.2f} Newton/point  stop {case['stop']}  events "
              f"{', '.join(case['events']) or '-'}")
    print(f"dissipative N = 16 / Hamiltonian N = 16 per point: {ratio:.2f}x")


if __name__ == "__main__":
    main()
