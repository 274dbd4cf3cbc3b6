"""Compile the kernels into numba's disk cache ahead of use, by group.

A kernel is compiled on its first call in a process (tens of seconds for the state and
tangent kernel) and then served from the disk cache.  :func:`warm_up` calls each kernel of
the groups asked for once, through the same functions a run uses on a small lattice, so
that exactly the signatures of real runs are compiled.  The groups take about as long each
(15-40 s cold on one core), so two processes can compile two of them side by side::

    python -m floquet_breathers.integrators.warm_up state & \
    python -m floquet_breathers.integrators.warm_up others; wait

(what ``scripts/test.sh`` does before the tests, where otherwise both test workers would
compile the same kernels at the same time).  On a warm cache a group costs milliseconds.

* ``state`` - the state and tangent kernel (``evolve_tangent``) and the damping flows;
* ``others`` - the sampled energies (serial and threaded), the recorded-orbit tangent
  replay, Langevin BAOAB and its noise;
* ``threaded-state`` - the threaded state kernel (``evolve_tangent_threaded``);
* ``threaded-tangent`` - the threaded tangent kernel (``evolve_tangent_blocks``).
"""

from __future__ import annotations

import sys
from collections.abc import Callable, Iterable

import numpy as np

from floquet_breathers.integrators.api import integrate
from floquet_breathers.integrators.langevin import Thermostat, gaussian_noise
from floquet_breathers.integrators.lattice_model import sampled_local_energies
from floquet_breathers.integrators.schemes import get_scheme
from floquet_breathers.integrators.state import Compiled, evolve, run_state
from floquet_breathers.integrators.tangent import propagate_tangent, record_orbit
from floquet_breathers.integrators.threads import MIN_SITES_PER_THREAD, MIN_WORK_PER_THREAD
from floquet_breathers.model import LatticeParams

#: Sites of the small lattice the serial kernels are called on.
SITES = 4


def _state() -> None:
    params = LatticeParams(N=SITES)
    integrate(params, np.full(SITES, 0.1), np.zeros(SITES), 1.0, 0.1)


def _others() -> None:
    params = LatticeParams(N=SITES)
    u0, p0 = np.full(SITES, 0.1), np.zeros(SITES)
    samples = 2 * MIN_SITES_PER_THREAD // SITES  # enough for two threads
    for threads in (1, 2):
        sampled_local_energies(params, np.zeros(samples), np.zeros((samples, SITES)),
                               np.zeros((samples, SITES)), threads=threads)
    record_orbit(params, u0, p0, 0.0, 1.0, 10).apply(np.eye(2 * SITES))
    bath = Compiled.build(params, get_scheme("leapfrog"), Thermostat(0.01, 0.1))
    run_state(u0.copy(), p0.copy(), np.zeros(1), 0.0, 0.1, 10, bath, 1)
    gaussian_noise(0, 0, 0, SITES)


def _threaded_state() -> None:
    n = 2 * MIN_SITES_PER_THREAD  # enough sites for two threads
    evolve(LatticeParams(N=n), np.full(n, 0.1), np.zeros(n), 0.0, 0.1, 1, threads=2)


def _threaded_tangent() -> None:
    columns = 2 * SITES
    n = 2 * MIN_WORK_PER_THREAD // columns  # enough work for two threads
    propagate_tangent(LatticeParams(N=n), np.full(n, 0.1), np.zeros(n), 0.0, 0.1, 1,
                      np.eye(2 * n, columns), threads=2)


#: The groups, in the order :func:`warm_up` compiles them.
GROUPS: dict[str, Callable[[], None]] = {
    "state": _state,
    "others": _others,
    "threaded-state": _threaded_state,
    "threaded-tangent": _threaded_tangent,
}
#: The groups of the serial kernels (what one-thread runs use).
SERIAL = ("state", "others")


def warm_up(groups: Iterable[str] = SERIAL) -> None:
    """Compile (or load from the disk cache) the kernels of ``groups`` (names of
    :data:`GROUPS`; default the serial ones).  Raises ``ValueError`` on an unknown name,
    before compiling anything."""
    chosen = list(groups)
    unknown = [name for name in chosen if name not in GROUPS]
    if unknown:
        raise ValueError(f"unknown kernel group(s) {', '.join(unknown)}: use "
                         f"{', '.join(GROUPS)}")
    for name in chosen:
        GROUPS[name]()


__all__ = ["GROUPS", "SERIAL", "SITES", "warm_up"]

if __name__ == "__main__":
    try:
        warm_up(sys.argv[1:] or SERIAL)
    except ValueError as exc:
        print(f"error: {exc}", file=sys.stderr)
        sys.exit(2)
