"""Speed of the damped (and driven) kernel against the Hamiltonian kernel, in one run.

Site-steps per second of :func:`floquet_breathers.integrators.evolve` on the paper's
lattice (modulated cantilever chain) at each N, for the Hamiltonian lattice (the
baseline), the damped one (``gamma = 0.01``: the exact damping flow in every drift) and
the damped, driven one (``+ A cos(omega_d t)`` in every kick) and the damped, chirped one
(the drive's phase the integral of a swept ``omega(t)``, ``simulate --chirp``).  The
machine may be loaded by other work, so each call is timed in CPU time of this process
(``time.process_time``; one kernel thread), the four are timed interleaved, several
repeats each, and the median of the per-repeat ratios is reported (target: damped >= 0.9
of the Hamiltonian kernel).

Run: ``.venv/bin/python benchmarks/bench_damped.py [--json] [--repeats R]``
(about half a minute).
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np
from record import add_record_arguments, row, write_record

from floquet_breathers.integrators import evolve
from floquet_breathers.model import LatticeParams

#: Site-steps of one timed call (so every call takes a few tens of ms).
SITE_STEPS = 4_000_000


def lattices(n: int) -> dict[str, LatticeParams]:
    base = dict(N=n, Omega=0.3, h=0.5)
    return {"hamiltonian": LatticeParams(**base),
            "damped": LatticeParams(**base, damping=0.01),
            "damped_driven": LatticeParams(**base, damping=0.01, drive_amplitude=0.01,
                                           drive_frequency=0.95),
            "damped_chirped": LatticeParams(**base, damping=0.01, drive_amplitude=0.01,
                                            drive_frequency=0.95,
                                            drive_chirp=(0.95, 1.05, 1e-4, 0.0, 1.0))}


def timed(params: LatticeParams, u0: np.ndarray, steps: int) -> float:
    """Site-steps per CPU second of one serial ``evolve`` call."""
    start = time.process_time()
    evolve(params, u0, np.zeros(params.N), 0.0, steps * 0.05, steps, scheme="leapfrog",
           threads=1)
    return params.N * steps / (time.process_time() - start)


def measure(n: int, repeats: int) -> dict:
    cases = lattices(n)
    u0 = np.random.default_rng(0).uniform(-0.3, 0.3, n)
    steps = max(10, SITE_STEPS // n)
    for params in cases.values():  # compile and warm the caches
        timed(params, u0, 10)
    rates: dict[str, list[float]] = {name: [] for name in cases}
    for _ in range(repeats):
        for name, params in cases.items():
            rates[name].append(timed(params, u0, steps))
    base = np.array(rates["hamiltonian"])
    out = {"N": n, "hamiltonian_site_steps_per_s": float(np.median(base))}
    for name in ("damped", "damped_driven", "damped_chirped"):
        out[f"{name}_ratio"] = float(np.median(np.array(rates[name]) / base))
    return out


def table_rows(rows: list[dict]) -> list[dict[str, str]]:
    """The speed-table row: the damped, damped and driven, and damped and chirped kernels
    against the Hamiltonian one."""
    ns = " / ".join(str(r["N"]) for r in rows)
    damped = [r["damped_ratio"] for r in rows]

    def ratios(name: str) -> str:
        return " / ".join(f"{r[f'{name}_ratio']:.2f}" for r in rows)

    return [row(f"site-steps per CPU s of the damped kernel (gamma = 0.01) / damped and driven / "
                f"+ chirp, N={ns}, leapfrog, interleaved, median",
                f"damped {ratios('damped')}; driven {ratios('damped_driven')}; "
                f"+ chirp {ratios('damped_chirped')}",
                "the Hamiltonian kernel " + " / ".join(
                    f"{r['hamiltonian_site_steps_per_s']:.1e}" for r in rows),
                ratios("damped"),
                "damped >= 0.9: " + ("met" if min(damped) >= 0.9 else "not met"))]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true")
    parser.add_argument("--repeats", type=int, default=7)
    add_record_arguments(parser)
    args = parser.parse_args()
    rows = [measure(n, args.repeats) for n in (16, 160, 1600)]
    write_record("damped", rows, table_rows, args)
    if args.json:
        print(json.dumps(rows, indent=2))
        return
    print(f"{'N':>6s} {'Hamiltonian [site-steps/s]':>28s} {'damped':>8s} {'+ drive':>8s} "
          f"{'+ chirp':>8s}")
    for r in rows:
        print(f"{r['N']:6d} {r['hamiltonian_site_steps_per_s']:28.3g} "
              f"{r['damped_ratio']:8.3f} {r['damped_driven_ratio']:8.3f} "
              f"{r['damped_chirped_ratio']:8.3f}")
    print("(median of per-repeat ratios to the Hamiltonian kernel; target damped >= 0.9)")


if __name__ == "__main__":
    main()
