"""Two kernel threads against one, on the machine as it is and next to CPU hogs.

The baseline is one thread, timed in the same process, interleaved with the two-thread
runs (so the load hits both alike).  Each cell is the ratio ``time(2 threads) / time(1
thread)`` (target: at most 1.10, i.e. two threads never more than 10 % slower), best and
median of the repeats, with the load average before it:

* ``short``: the run of ``bench_integrators`` (c), ``integrate`` at N = 10^5, 50 steps of
  srkn14a sampled every 10 (too short for the adaptive choice);
* ``long``: the same lattice for 400 steps (long enough for the adaptive choice of
  :class:`floquet_breathers.integrators.threads.ThreadChooser`).

Columns: 0, 1 and 2 CPU hogs (``while True: pass`` processes this script starts, each
ending by itself after at most ``HOG_SECONDS`` and stopped by it when its cell is done).
Rows, each measured in a fresh interpreter (OpenMP reads its wait policy once):

* ``before``: no wait policy (GNU OpenMP's default: spin, then sleep; what the toolkit
  ran with before it set one) and no busy rule: the named baseline of the change;
* ``passive``: the sleeping wait policy alone (no busy rule);
* ``default``: the toolkit as it is: passive, one thread while other runnable tasks fill
  every core (``threads.machine_busy``), and for ``long`` the adaptive choice.

Run: ``.venv/bin/python benchmarks/bench_threads_load.py [--json] [--quick]`` (about 15
minutes at load 8-10 on 2 cores; ``--quick``: fewer repeats).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import signal
import subprocess
import sys
from pathlib import Path

from record import add_record_arguments, write_record
from record import row as table_row

#: Longest life of a hog process (it ends by itself even if this script is killed).
HOG_SECONDS = 600
TARGET_RATIO = 1.10
WORKLOADS = {"short": 50, "long": 400}


#: Row name: (OpenMP wait policy, "" for none, busy rule on).
ROWS = {"before": ("", False), "passive": ("PASSIVE", False), "default": ("PASSIVE", True)}


def child(workload: str, repeat: int, busy_rule: bool) -> dict:
    """Time ``workload`` on 1 and 2 threads in this process (its wait policy is fixed)."""
    import numpy as np
    from baselines import thread_scaling

    from floquet_breathers.integrators import integrate, threads
    from floquet_breathers.model import LatticeParams

    if not busy_rule:
        threads.machine_busy = lambda: False
    if not os.environ["OMP_WAIT_POLICY"]:  # none: OpenMP starts at the first threaded run
        del os.environ["OMP_WAIT_POLICY"]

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


def cell(row: str, workload: str, hogs: int, repeat: int) -> dict:
    """One measurement of ``row`` in a fresh interpreter, next to ``hogs`` hogs."""
    policy, busy_rule = ROWS[row]
    env = {**os.environ, "OMP_WAIT_POLICY": policy}
    env.pop("FLOQUET_BREATHERS_THREADS", None)
    running = start_hogs(hogs)
    try:
        out = subprocess.run([sys.executable, __file__, "--child", workload, str(repeat),
                              str(int(busy_rule))], env=env, capture_output=True, text=True,
                             check=True, cwd=Path(__file__).parent)
    finally:
        stop_hogs(running)
    result = json.loads(out.stdout.strip().splitlines()[-1])
    result.update({"hogs": hogs, "workload": workload, "row": row})
    return result


def table_rows(report: dict) -> list[dict[str, str]]:
    """The speed-table row: 2 threads / 1 thread next to 0, 1, 2 CPU hogs, per row."""
    cells = report["cells"]

    def ratios(name: str, workload: str) -> str:
        return " / ".join(f"{c['ratio_median']:.2f}" for c in cells
                          if c["row"] == name and c["workload"] == workload)

    ours = "; ".join(f"{w} ({steps} steps): {ratios('default', w)}"
                     for w, steps in WORKLOADS.items() if ratios("default", w))
    worst = report["worst_default_median_ratio"]
    return [table_row(
        "N=1e5, time of 2 threads / 1 thread next to 0 / 1 / 2 CPU hogs, median", ours,
        "before (GNU OpenMP's default wait policy, no busy rule): "
        + ratios("before", "short"), "",
        f"<= {report['target_ratio']:.2f}: " + ("met" if worst <= report["target_ratio"]
                                                 else f"not met (worst {worst:.2f})"))]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true")
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--child", nargs=3, metavar=("WORKLOAD", "REPEAT", "BUSY_RULE"),
                        help=argparse.SUPPRESS)
    add_record_arguments(parser)
    args = parser.parse_args()
    if args.child:
        print(json.dumps(child(args.child[0], int(args.child[1]), args.child[2] == "1")))
        return
    # SIGTERM ends the script through its finally clauses, so the hogs are stopped too
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(1))
    cells = []
    for workload in WORKLOADS:
        repeat = (3 if args.quick else 5) if workload == "short" else (1 if args.quick else 2)
        for row in ROWS if workload == "short" else ("default",):
            for hogs in (0, 1, 2):
                cells.append(cell(row, workload, hogs, repeat))
                c = cells[-1]
                if not args.json:
                    print(f"{workload:5s} {row:7s} {hogs} hog(s): 2 threads / 1 thread = "
                          f"{c['ratio_best']:.2f} best, {c['ratio_median']:.2f} median "
                          f"(1 thread {c['seconds']['1']:.3f} s, 2 threads "
                          f"{c['seconds']['2']:.3f} s, load before "
                          f"{c['load_average_before']:.1f})", flush=True)
    worst = max(c["ratio_median"] for c in cells if c["row"] == "default")
    report = {"cells": cells, "worst_default_median_ratio": worst,
              "target_ratio": TARGET_RATIO}
    write_record("threads_load", report, table_rows, args)
    if args.json:
        print(json.dumps(report, indent=2))
        return
    print(f"worst median ratio of the default: {worst:.2f} (target <= "
          f"{TARGET_RATIO:.2f}: {'met' if worst <= TARGET_RATIO else 'NOT met'})")


if __name__ == "__main__":
    main()
