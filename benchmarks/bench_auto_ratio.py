"""CPU time per continuation point of one dissipative branch: the package against AUTO-07p.

The branch of ``tests/test_auto_peer.py``: the damped driven cantilever oscillator
(``gamma = 0.01, A = 0.02``) continued in the drive frequency from 0.95 across its
bistable range to 1.0.

* AUTO-07p (bifpy, compiled equation file; :mod:`auto_helpers`): pseudo-arclength
  collocation (60 intervals x 4 points), its multipliers at every point.  Timed as the
  CPU time of AUTO's process per point, the fixed cost (the gfortran build of the
  equations, the start) removed by taking two runs of different lengths and dividing the
  difference of their CPU times by the difference of their point counts.
* The package: natural continuation of the low branch along AUTO's own frequencies below
  its upper fold (each point: full-form Newton shooting seeded by the previous orbit, and
  ``floquet_spectrum`` of it), the CPU time of this process per point.

Both are CPU times measured in this one run (the machine may be loaded); the ratio
package / AUTO is the number to read.  Without AUTO-07p (``scripts/setup-auto.sh``
installs it) the benchmark says so and exits 0.

Run: ``.venv/bin/python benchmarks/bench_auto_ratio.py [--json]`` (about half a minute).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from auto_helpers import (  # noqa: E402
    AutoSettings,
    ForcedCantilever,
    auto_missing,
    continue_in_frequency,
)
from record import add_record_arguments, row, write_record  # noqa: E402

from floquet_breathers.model.params import LatticeParams  # noqa: E402
from floquet_breathers.orbits.damped_seeds import (  # noqa: E402
    oscillator_responses,
    single_site_params,
)
from floquet_breathers.orbits.problem import BreatherProblem  # noqa: E402
from floquet_breathers.orbits.shooting import ShootingOptions, newton_shooting  # noqa: E402
from floquet_breathers.stability.floquet import floquet_spectrum  # noqa: E402

GAMMA, AMPLITUDE, START, END = 0.01, 0.02, 0.95, 1.0
#: Step limits of the short run (the long one takes AUTO's default run to the end).
SHORT_STEPS = 80
OPTIONS = ShootingOptions(dt_max=0.02)


def auto_per_point(params: LatticeParams, start: tuple[float, float]) -> dict:
    """AUTO's CPU seconds per point (fixed cost removed) and its branch's frequencies."""
    model = ForcedCantilever.from_params(params)
    runs = [continue_in_frequency(model, start, START, END, settings=AutoSettings(nmx=nmx))
            for nmx in (SHORT_STEPS, AutoSettings().nmx)]
    short, full = runs
    per_point = (full.cpu_seconds - short.cpu_seconds) / (len(full.points) - len(short.points))
    fixed = short.cpu_seconds - per_point * len(short.points)
    folds = full.folds
    upper = max(folds) if folds else END
    omegas = [p.omega for p in full.points]
    low_branch = omegas[:next((i for i, w in enumerate(omegas) if w >= upper), len(omegas))]
    return {"auto_points": len(full.points), "auto_cpu_s": full.cpu_seconds,
            "auto_per_point_s": per_point, "auto_fixed_s": fixed, "low_branch": low_branch}


def package_per_point(params: LatticeParams, start: tuple[float, float],
                      omegas: list[float]) -> dict:
    """The package's CPU seconds per point of natural continuation along ``omegas``."""
    single = single_site_params(params)
    u0 = np.array([start[0], 0.0, 0.0])
    p0 = np.array([start[1], 0.0, 0.0])
    clock = time.process_time()
    for omega in omegas:
        lattice = single.with_(drive_frequency=omega)
        problem = BreatherProblem(lattice, omega, "1", "in", (1, 0, 0), first_site=0)
        result = newton_shooting(problem, u0, p0, form="full", options=OPTIONS)
        if not result.status.converged:
            raise RuntimeError(f"the package's Newton failed at omega_d = {omega}")
        u0, p0 = result.u0, result.p0
        period = 2 * math.pi / omega
        floquet_spectrum(lattice, u0, p0, period=period,
                         n_steps=2 * math.ceil(period / (2 * OPTIONS.dt_max)))
    seconds = time.process_time() - clock
    return {"package_points": len(omegas), "package_per_point_s": seconds / len(omegas)}


def table_rows(figures: dict) -> list[dict[str, str]]:
    """The speed-table row: CPU per point of the package against AUTO-07p's."""
    return [row(f"CPU per point of a dissipative branch (damped driven oscillator, gamma = "
                f"{GAMMA}, A = {AMPLITUDE}, omega_d {START} to {END}): Newton shooting + "
                "Floquet spectrum, natural continuation on AUTO's frequencies",
                f"{1e3 * figures['package_per_point_s']:.3g} ms "
                f"({figures['package_points']} points)",
                f"AUTO-07p collocation (60 x 4) with multipliers: "
                f"{1e3 * figures['auto_per_point_s']:.3g} ms ({figures['auto_points']} "
                f"points, + {figures['auto_fixed_s']:.2g} s fixed)",
                f"{figures['ratio_package_to_auto']:.2g}x (package / AUTO)", "report the ratio")]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true")
    add_record_arguments(parser)
    args = parser.parse_args()
    load_before = os.getloadavg()[0]
    missing = auto_missing()
    if missing is not None:
        print(f"skipped: {missing}")
        return
    params = LatticeParams(N=3, kappa=0.0, d2=0.0, damping=GAMMA, drive_amplitude=AMPLITUDE,
                           drive_frequency=START)
    first = oscillator_responses(single_site_params(params), START, OPTIONS)[0]
    start = (first.u0, first.p0)
    # warm the package's compiled kernels outside the timing
    package_per_point(params, start, [START])
    out = auto_per_point(params, start)
    out.update(package_per_point(params, start, out.pop("low_branch")))
    out["ratio_package_to_auto"] = out["package_per_point_s"] / out["auto_per_point_s"]
    write_record("auto_ratio", out, table_rows, args, load_before)
    if args.json:
        print(json.dumps(out, indent=2))
        return
    print(f"AUTO-07p: {out['auto_points']} points, {1e3 * out['auto_per_point_s']:.3g} ms CPU "
          f"per point (+ {out['auto_fixed_s']:.2g} s fixed: build, start)")
    print(f"package:  {out['package_points']} points, "
          f"{1e3 * out['package_per_point_s']:.3g} ms CPU per point (shooting + spectrum)")
    print(f"ratio package / AUTO per point: {out['ratio_package_to_auto']:.3g}")


if __name__ == "__main__":
    main()
