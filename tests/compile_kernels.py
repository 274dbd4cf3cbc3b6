"""Compile the kernels into numba's disk cache before the tests start (scripts/test.sh).

With a cold cache both test workers would compile the same kernels at the same time,
each for about half a minute; ``python tests/compile_kernels.py GROUP`` compiles one group
by calling it once on a small lattice, and scripts/test.sh runs the two groups side by
side, so each kernel is compiled once and the workers start on a warm cache:

* ``state`` - the state and tangent kernel (``evolve_tangent``, the longest to compile);
* ``others`` - the sampled energies (serial and threaded), the recorded-orbit tangent
  replay, Langevin BAOAB and its noise;
* ``threaded-state`` and ``threaded-tangent`` - the two threaded kernels (the threads
  stage, which runs on one worker, would compile them one after the other).

A kernel already in the cache loads in milliseconds, so on a warm cache this costs the
imports alone.  The calls' results are not checked here: the tests do that.
"""

from __future__ import annotations

import sys

import numpy as np

from floquet_breathers.integrators.api import integrate
from floquet_breathers.integrators.langevin import Thermostat, gaussian_noise
from floquet_breathers.integrators.lattice_model import sampled_local_energies
from floquet_breathers.integrators.schemes import get_scheme
from floquet_breathers.integrators.state import Compiled, evolve, run_state
from floquet_breathers.integrators.tangent import propagate_tangent, record_orbit
from floquet_breathers.integrators.threads import MIN_SITES_PER_THREAD, MIN_WORK_PER_THREAD
from floquet_breathers.model import LatticeParams

N = 4
PARAMS = LatticeParams(N=N)
U0, P0 = np.full(N, 0.1), np.zeros(N)


def compile_state() -> None:
    integrate(PARAMS, U0, P0, 1.0, 0.1)


def compile_others() -> None:
    samples = 2 * MIN_SITES_PER_THREAD // N  # enough for two threads
    for threads in (1, 2):
        sampled_local_energies(PARAMS, np.zeros(samples), np.zeros((samples, N)),
                               np.zeros((samples, N)), threads=threads)
    record_orbit(PARAMS, U0, P0, 0.0, 1.0, 10).apply(np.eye(2 * N))
    bath = Compiled.build(PARAMS, get_scheme("leapfrog"), Thermostat(0.01, 0.1))
    run_state(U0.copy(), P0.copy(), np.zeros(1), 0.0, 0.1, 10, bath, 1)
    gaussian_noise(0, 0, 0, N)


def compile_threaded_state() -> None:
    n = 2 * MIN_SITES_PER_THREAD  # enough sites for two threads
    evolve(LatticeParams(N=n), np.full(n, 0.1), np.zeros(n), 0.0, 0.1, 1, threads=2)


def compile_threaded_tangent() -> None:
    columns = 2 * N
    n = 2 * MIN_WORK_PER_THREAD // columns  # enough work for two threads
    propagate_tangent(LatticeParams(N=n), np.full(n, 0.1), np.zeros(n), 0.0, 0.1, 1,
                      np.eye(2 * n, columns), threads=2)


GROUPS = {"state": compile_state, "others": compile_others,
          "threaded-state": compile_threaded_state,
          "threaded-tangent": compile_threaded_tangent}

if __name__ == "__main__":
    for name in sys.argv[1:]:
        GROUPS[name]()
