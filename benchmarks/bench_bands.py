"""Speed of the exact Floquet-Bloch band solver (spectral/hill.py).

Times ``floquet_bloch_bands`` on 512 wave numbers with M = 10 harmonics (the target is
well under a second) and its two parts (batched ``numpy.linalg.eig`` of the 42 x 42
companion matrices; branch split and labelling), against a plain loop of
``scipy.linalg.eig`` over q (the same linear algebra, one matrix at a time).  Also times
the static L = 3 Bloch solver and the automatic truncation for the paper's fig_mod_spt
parameters.

Run: ``.venv/bin/python benchmarks/bench_bands.py [--json] [--repeat R]`` (a few seconds).
"""

from __future__ import annotations

import argparse
import json
import math
import time

import numpy as np
import scipy.linalg
from record import add_record_arguments, row, write_record

from floquet_breathers.spectral.hill import (
    _split_and_label,
    companion_matrix,
    floquet_bloch_bands,
    hill_matrices,
)

NQ, M = 512, 10
ARGS = dict(kappa=0.1, delta=0.05, Omega=0.3, h=0.5)


def best_of(repeat: int, func) -> float:
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        func()
        times.append(time.perf_counter() - start)
    return min(times)


def table_rows(results: dict) -> list[dict[str, str]]:
    """The speed-table row: the batched solve against a loop of scipy eig."""
    return [row(f"exact bands, {NQ} q, M={M}",
                f"{results['full_solver_s']:.2f} s (batched eig {results['batched_eig_s']:.2f} s)",
                f"loop of scipy.linalg.eig: {results['loop_scipy_eig_s']:.2f} s",
                f"{results['speedup_vs_scipy_loop']:.1f}x",
                "< 1 s: " + ("met" if results["full_solver_s"] < 1 else "not met"))]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true")
    parser.add_argument("--repeat", type=int, default=3)
    add_record_arguments(parser)
    args = parser.parse_args()
    q = np.linspace(0, 2 * math.pi, NQ)
    stiffness, shift = hill_matrices(q, ARGS["kappa"], ARGS["delta"], ARGS["Omega"], ARGS["h"], M)
    companion = companion_matrix(stiffness, shift)
    w, vectors = np.linalg.eig(companion)
    results = {
        "full_solver_s": best_of(args.repeat, lambda: floquet_bloch_bands(q, n_harmonics=M,
                                                                          **ARGS)),
        "batched_eig_s": best_of(args.repeat, lambda: np.linalg.eig(companion)),
        "labelling_s": best_of(args.repeat, lambda: _split_and_label(
            w, vectors[:, :shift.size], shift, 1e-8)),
        "loop_scipy_eig_s": best_of(args.repeat, lambda: [scipy.linalg.eig(c) for c in companion]),
        "static_L3_s": best_of(args.repeat, lambda: floquet_bloch_bands(
            q, 0.1, 0.05, 0.0, 2 * math.pi / 3)),
    }
    auto = floquet_bloch_bands(q, 0.1, 0.05, 0.05, 0.5)
    results["paper_fig_mod_spt_auto_M"] = auto.n_harmonics
    results["paper_fig_mod_spt_s"] = best_of(1, lambda: floquet_bloch_bands(q, 0.1, 0.05, 0.05,
                                                                           0.5))
    results["speedup_vs_scipy_loop"] = results["loop_scipy_eig_s"] / results["batched_eig_s"]
    write_record("bands", results, table_rows, args)
    if args.json:
        print(json.dumps(results, indent=2))
        return
    print(f"floquet_bloch_bands, {NQ} q, M = {M} (42 x 42 companion matrices)")
    for key, value in results.items():
        print(f"  {key:<28} {value:.4g}")


if __name__ == "__main__":
    main()
