"""Two kernel threads against one, on the machine as it is and next to CPU hogs.

The baseline is one thread, timed in the same process, interleaved with the two-thread
runs (so the load hits both alike).  Each cell is the ratio ``time(2 threads) / time(1
thread)`` (target: at most 1.10, i.e. two threads never more than 10 % slower), best and
median of the repeats, with the load average before it:

* ``short``: the run of ``bench_integrators`` (c), ``integrate`` at N = 10^5, 50 steps of
  srkn14a sampled every 10 (too short for the adaptive choice: the wait policy alone);
* ``long``: the same lattice for 400 steps (long enough for the adaptive choice of
  :class:`floquet_breathers.integrators.threads.ThreadChooser`).

Columns: 0, 1 and 2 CPU hogs (``while True: pass`` processes this script starts, each
ending by itself after at most ``HOG_SECONDS`` and stopped by it when its cell is done).
Rows: the OpenMP wait policy, ``PASSIVE`` (the toolkit's default) and, for ``short``
only, ``ACTIVE`` (spinning, GNU OpenMP's behaviour before, the named baseline of the
change), each measured in a fresh interpreter since OpenMP reads it once.  On a 2-core
machine with one hog the second thread competes for a busy core.

Run: ``.venv/bin/python benchmarks/bench_threads_load.py [--json] [--quick]`` (about five
minutes on a loaded 2-core machine; ``--quick``: fewer repeats).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
from pathlib import Path

#: Longest life of a hog process (it ends by itself even if this script is killed).
HOG_SECONDS = 600
TARGET_RATIO = 1.10
WORKLOADS = {"short": 50, "long": 400}


def child(workload: str, repeat: int) -> dict:
    """Time ``workload`` on 1 and 2 threads in this process (its wait policy is fixed)."""
    import numpy as np
    from baselines import thread_scaling

    from floquet_breathers.integrators import integrate
    from floquet_breathers.model import LatticeParams

    n = 100_000
    params = LatticeParams(N=n, kappa=0.1, Omega=0.05, h=2 * math.pi / n)
    rng = np.random.default_rng(0)
    u0, p0 = rng.uniform(-0.5, 0.5, n), np.zeros(n)
    steps = WORKLOADS[workload]

    def run(k: int) -> None:
        integrate(params, u0, p0, steps * 0.3, 0.3, sample_every=10, threads=k)

    result = thread_scaling(run, repeat=repeat)
    result["ratio_best"] = result["seconds"]["2"] / result["seconds"]["1"]
    result["ratio_median"] = result["median"]["2"] / result["median"]["1"]
    result["policy"] = os.environ.get("OMP_WAIT_POLICY")
    return result


def start_hogs(count: int) -> list[subprocess.Popen]:
    code = (f"import time\nend = time.monotonic() + {HOG_SECONDS}\n"
            "while time.monotonic() < end:\n    pass\n")
    return [subprocess.Popen([sys.executable, "-c", code]) for _ in range(count)]


def stop_hogs(hogs: list[subprocess.Popen]) -> None:
    for hog in hogs:
        hog.kill()
        hog.wait()


def cell(policy: str, workload: str, hogs: int, repeat: int) -> dict:
    """One measurement in a fresh interpreter with ``policy``, next to ``hogs`` hogs."""
    env = {**os.environ, "OMP_WAIT_POLICY": policy}
    env.pop("FLOQUET_BREATHERS_THREADS", None)
    running = start_hogs(hogs)
    try:
        out = subprocess.run([sys.executable, __file__, "--child", workload, str(repeat)],
                             env=env, capture_output=True, text=True, check=True,
                             cwd=Path(__file__).parent)
    finally:
        stop_hogs(running)
    result = json.loads(out.stdout.strip().splitlines()[-1])
    result.update({"hogs": hogs, "workload": workload})
    return result


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true")
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--child", nargs=2, metavar=("WORKLOAD", "REPEAT"),
                        help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.child:
        print(json.dumps(child(args.child[0], int(args.child[1]))))
        return
    cells = []
    for workload in WORKLOADS:
        repeat = (3 if args.quick else 5) if workload == "short" else (1 if args.quick else 2)
        for policy in ("PASSIVE", "ACTIVE") if workload == "short" else ("PASSIVE",):
            for hogs in (0, 1, 2):
                cells.append(cell(policy, workload, hogs, repeat))
                c = cells[-1]
                if not args.json:
                    print(f"{workload:5s} {policy:7s} {hogs} hog(s): 2 threads / 1 thread = "
                          f"{c['ratio_best']:.2f} best, {c['ratio_median']:.2f} median "
                          f"(1 thread {c['seconds']['1']:.3f} s, 2 threads "
                          f"{c['seconds']['2']:.3f} s, load before "
                          f"{c['load_average_before']:.1f})", flush=True)
    worst = max(c["ratio_median"] for c in cells if c["policy"] == "PASSIVE")
    if args.json:
        print(json.dumps({"cells": cells, "worst_passive_median_ratio": worst,
                          "target_ratio": TARGET_RATIO}, indent=2))
        return
    print(f"worst median ratio with the default (PASSIVE): {worst:.2f} (target <= "
          f"{TARGET_RATIO:.2f}: {'met' if worst <= TARGET_RATIO else 'NOT met'})")


if __name__ == "__main__":
    main()
