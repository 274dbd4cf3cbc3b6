"""Cost of continuation and of a panorama sweep.

Cases (paper parameters, N = 16, ST breather from wb = 0.98):

* branch: ``continue_in_frequency`` down to 0.955 with step 0.0025 for wb/Omega = 1 and
  10/3, secant and natural predictors, with and without the per-point Floquet spectrum
  and with the per-point checkpoint file - time per point and Newton updates per point;
* sweep: a 12-branch panorama (m_b = 10, m_m = 2..7, both families, wb 0.97 .. 0.99) in
  this process (``workers=0``) and on the local process pool (all cores) - wall time
  and speed-up.

Run: ``.venv/bin/python benchmarks/bench_continuation.py [--json]`` (about 5 s on 2
cores).
"""

from __future__ import annotations

import argparse
import json
import tempfile
import time
from pathlib import Path

from floquet_breathers.continuation import ContinuationOptions, continue_in_frequency
from floquet_breathers.orbits import BreatherProblem
from floquet_breathers.sweeps import PanoramaSpec, available_cores, run_panorama


def branch_case(ratio: str, predictor: str, spectrum: bool, checkpoint: bool) -> dict:
    problem = BreatherProblem.create(0.98, ratio, "in", "st")
    options = ContinuationOptions(step=0.0025, predictor=predictor, spectrum=spectrum)
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "b.h5" if checkpoint else None
        start = time.perf_counter()
        branch = continue_in_frequency(problem, 0.955, options, path=path)
        seconds = time.perf_counter() - start
    points = len(branch)
    return {"ratio": ratio, "predictor": predictor, "spectrum": spectrum,
            "checkpoint": checkpoint, "points": points, "stop": branch.stop_code,
            "seconds": seconds, "ms_per_point": 1e3 * seconds / max(points, 1),
            "newton_per_point": float(branch.iterations[:-1].mean()) if points > 1 else 0.0}


def sweep_case(workers: int) -> dict:
    spec = PanoramaSpec(m_m=(2, 3, 4, 5, 6, 7), wb_min=0.97, wb_max=0.99,
                        options=ContinuationOptions(step=0.0025))
    with tempfile.TemporaryDirectory() as folder:
        start = time.perf_counter()
        panorama, report = run_panorama(spec, folder, workers=workers, progress=False)
        seconds = time.perf_counter() - start
    return {"workers": workers, "backend": report.backend, "branches": len(report.done),
            "points": len(panorama), "seconds": seconds}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    branch_case("1", "secant", True, False)  # compile / warm the numba cache
    rows = [branch_case(r, p, s, c)
            for r in ("1", "10/3")
            for p, s, c in (("secant", True, False), ("natural", True, False),
                            ("secant", False, False), ("secant", True, True))]
    sweeps = [sweep_case(0), sweep_case(available_cores())]
    speedup = sweeps[0]["seconds"] / sweeps[1]["seconds"]
    if args.json:
        print(json.dumps({"branches": rows, "sweeps": sweeps, "speedup": speedup}, indent=1))
        return
    print("branch: wb 0.98 -> 0.955, step 0.0025, ST in phase, N = 16")
    for r in rows:
        print(f"  ratio {r['ratio']:>4} {r['predictor']:>7} spectrum={r['spectrum']!s:5} "
              f"checkpoint={r['checkpoint']!s:5}: {r['points']} points, "
              f"{r['ms_per_point']:.1f} ms/point, {r['newton_per_point']:.2f} Newton/point "
              f"({r['stop']})")
    for s in sweeps:
        print(f"sweep ({s['backend']}, workers={s['workers']}): {s['branches']} branches, "
              f"{s['points']} points, {s['seconds']:.2f} s")
    print(f"speed-up of the process pool: {speedup:.2f}x on {available_cores()} cores")


if __name__ == "__main__":
    main()
