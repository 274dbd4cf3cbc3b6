"""Time to converge and analyze one dissipative breather, against the Hamiltonian one.

Case: N = 16, hard phi4 sites (beta = 1), kappa = 0.01, no parametric modulation.

* ours: :func:`floquet_breathers.orbits.find_breather` of the damped driven lattice
  (gamma = 0.05, uniform drive A = 0.1 at omega_d = wb = 1.3) with the branch coding
  ``H,L,L`` (seeds from the single damped driven oscillator's responses, full-form Newton
  shooting) followed by :func:`floquet_breathers.stability.floquet.floquet_spectrum` (dense,
  attractor verdict and damped pairing).
* baseline: the Sievers-Takeno breather of the same lattice without damping and drive at
  the same wb and ratio (anticontinuous seed, reduced symmetric shooting) and its spectrum,
  timed in the same run.

Times are CPU seconds of this process, best of ``--repeat``.  Prints both times and
their ratio (target: < 50 ms for the dissipative breather with its spectrum).  Run:
``.venv/bin/python benchmarks/bench_dissipative_breather.py [--json] [--repeat 5]`` (a few
seconds).
"""

from __future__ import annotations

import argparse
import json
import time

from record import add_record_arguments, row, write_record

from floquet_breathers.model.params import LatticeParams
from floquet_breathers.orbits import BreatherProblem, find_breather
from floquet_breathers.stability.floquet import floquet_spectrum

LATTICE = dict(N=16, kappa=0.01, potential="phi4(beta=1.0)", d2=0.0)
DAMPED = dict(damping=0.05, drive_amplitude=0.1, drive_frequency=1.3)


def solve_and_analyze(problem: BreatherProblem):
    # CPU time of this process (the kernels run on one thread at N = 16): the machine may
    # be shared, and wall time then measures the others too
    start = time.process_time()
    breather = find_breather(problem)
    spectrum = floquet_spectrum(breather)
    return time.process_time() - start, breather, spectrum


def table_rows(report: dict) -> list[dict[str, str]]:
    """The speed-table row: a dissipative breather found and analyzed."""
    d, h = report["rows"]["dissipative"], report["rows"]["hamiltonian_baseline"]
    return [row("dissipative breather (H,L,L), found + spectrum",
                f"{d['ms']:.0f} ms ({d['verdict']})",
                f"the Hamiltonian breather of the same lattice: {h['ms']:.0f} ms",
                f"{report['ratio_to_hamiltonian']:.2f}x the time",
                "< 50 ms: " + ("met" if report["target_met"] else "not met"))]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--repeat", type=int, default=5, help="timing repeats (min is kept)")
    add_record_arguments(parser)
    args = parser.parse_args()
    damped = BreatherProblem.create(1.3, "1", mode="H,L,L",
                                    params=LatticeParams(**LATTICE, **DAMPED))
    hamiltonian = BreatherProblem.create(1.3, "1", mode="st", params=LatticeParams(**LATTICE))
    rows = {}
    for name, problem in (("dissipative", damped), ("hamiltonian_baseline", hamiltonian)):
        solve_and_analyze(problem)  # compile / load numba kernels
        best = min(solve_and_analyze(problem)[0] for _ in range(args.repeat))
        _, breather, spectrum = solve_and_analyze(problem)
        rows[name] = {"ms": 1e3 * best, "converged": breather.converged,
                      "form": breather.form, "residual": breather.residual,
                      "max_abs": float(spectrum.max_abs),
                      "verdict": spectrum.verdict if spectrum.dissipation is None
                      else spectrum.dissipation.verdict}
        if spectrum.dissipation is not None:
            rows[name]["dissipation"] = spectrum.dissipation.to_dict()
    ratio = rows["dissipative"]["ms"] / rows["hamiltonian_baseline"]["ms"]
    met = rows["dissipative"]["ms"] < 50 and rows["dissipative"]["converged"]
    report = {"benchmark": "dissipative_breather", "rows": rows,
              "ratio_to_hamiltonian": ratio, "target_met": met}
    write_record("dissipative_breather", report, table_rows, args)
    if args.json:
        print(json.dumps(report, indent=2))
        return
    for name, r in rows.items():
        print(f"{name:>22}: {r['ms']:7.1f} ms  {r['form']:>7} form, max |lambda| = "
              f"{r['max_abs']:.9f}, {r['verdict']}")
    print(f"dissipative / Hamiltonian: {ratio:.2f}x; target (< 50 ms):",
          "met" if met else "NOT met")


if __name__ == "__main__":
    main()
