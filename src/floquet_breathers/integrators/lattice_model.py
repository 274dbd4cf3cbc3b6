"""The lattice as data for the compiled kernels, and the compiled energies of sampled states.

:func:`kernel_model` turns :class:`~floquet_breathers.model.params.LatticeParams` into the
``model`` tuple every kernel of :mod:`.kernels` takes; :func:`sampled_local_energies` evaluates
H and the local energies of many samples with it (the formulas of
:mod:`floquet_breathers.model.energy`, compiled and threaded: at N = 10^5 the numpy
version costs as much as a tenth of the run it describes).
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from floquet_breathers.integrators import kernels
from floquet_breathers.integrators.threads import apply as apply_threads
from floquet_breathers.integrators.threads import threads_for
from floquet_breathers.model.energy import site_phases
from floquet_breathers.model.params import LatticeParams
from floquet_breathers.model.potentials import UserPotential


@lru_cache(maxsize=4)
def kernel_model(params: LatticeParams) -> tuple:
    """The ``model`` tuple of :mod:`.kernels` (its ``MODEL_FIELDS``) for ``params``; the
    potential's functions are :func:`kernel_user`.

    Cached for the last four lattices (the site and bond phases cost 4 ms at N = 10^5,
    and hold 32 N bytes); the kernels only read its arrays.
    """
    a, c, b0, b1 = params.onsite_coefficients
    shape = params.onsite
    alpha = site_phases(params)
    # bond phases: entry n is the bond left of site n, entry n + 1 the bond right of it
    beta = params.h * (np.arange(-1, params.N) + 0.5) + params.phi
    if params.is_periodic:
        beta[0] = beta[params.N]  # the bond left of site 0 is bond N - 1
    return (int(shape.kernel_kind), np.asarray(shape.kernel_coefficients, dtype=np.float64),
            float(a), float(c), float(b0), float(b1), float(params.Omega), np.cos(alpha),
            np.sin(alpha), float(params.kappa), float(params.coupling_epsilon),
            float(params.coupling_alpha), float(params.coupling_beta),
            kernels.BOUNDARY_CODES[params.boundary], np.cos(beta), np.sin(beta),
            *dissipation_fields(params))


def kernel_user(params: LatticeParams) -> tuple:
    """The ``user`` tuple of :mod:`.kernels` (its ``USER_FIELDS``): a user potential's
    compiled ``G, G', G''``, or :data:`.kernels.NO_USER` for a built-in shape."""
    shape = params.onsite
    if isinstance(shape, UserPotential):
        return tuple(shape.kernel_functions)
    return kernels.NO_USER


def dissipation_fields(params: LatticeParams) -> tuple:
    """``(gamma, drive_cos, drive_sin, omega_d, chirp)`` of the ``model`` tuple: the damping
    per site, ``A_n cos psi_n``, ``A_n sin psi_n`` of the drive and its chirp
    (:mod:`floquet_breathers.model.chirp`), empty arrays for an undamped, undriven or
    unchirped lattice (the kernels then skip the terms)."""
    empty = np.empty(0)
    gamma = params.gamma if params.is_damped else empty
    if not params.is_driven:
        return gamma, empty, empty, 0.0, empty
    amplitude, psi = params.drive_amplitudes, params.drive_site_phases
    chirp = np.asarray(params.drive_chirp, dtype=np.float64) if params.is_chirped else empty
    return (gamma, amplitude * np.cos(psi), amplitude * np.sin(psi),
            float(params.drive_frequency), chirp)


def energy_scale(params: LatticeParams, k0: float, hamiltonian, energy_momentum,
                 open_system: bool = False) -> float:
    """The scale of the relative K error: ``|K(0)|`` (at least the smallest normal float);
    for a damped or driven lattice (or an ``open_system``: in contact with a heat bath) the
    largest of ``|K(0)|``, ``|H|`` and ``|E|`` at the samples given, since the energy
    balance ``K = H + E`` of a run from rest starts at 0 while the drive, the damping or
    the bath move energy through the lattice."""
    scale = max(abs(float(k0)), np.finfo(float).tiny)
    if open_system or not params.is_hamiltonian:
        for values in (hamiltonian, energy_momentum):
            values = np.abs(np.asarray(values, dtype=float))
            if values.size and np.all(np.isfinite(values)):
                scale = max(scale, float(np.max(values)))
    return scale


def _evaluate(params: LatticeParams, times, u, p, local: bool, threads: int | None
              ) -> tuple[np.ndarray, np.ndarray]:
    """(local energies or an empty array, H) of the samples, by
    :func:`.kernels.sample_energies`; see :func:`sampled_local_energies`."""
    u = np.asarray(u, dtype=np.float64)
    p = np.asarray(p, dtype=np.float64)
    u2 = np.ascontiguousarray(u.reshape(-1, params.N))
    p2 = np.ascontiguousarray(p.reshape(-1, params.N))
    t = np.ascontiguousarray(np.broadcast_to(np.asarray(times, dtype=np.float64),
                                             (u2.shape[0],)))
    out = np.empty(u2.shape) if local else np.empty((0, 0))
    used = min(threads_for(params.N * u2.shape[0], threads=threads), u2.shape[0])
    model = kernel_model(params)
    user = kernel_user(params)
    compiled = kernels.for_model(user)
    kernel = compiled.sample_energies
    if used > 1:
        apply_threads(used)
        kernel = compiled.sample_energies_threaded
    total = kernel(u2, p2, t, model, user, out, local)
    if u.ndim == 1:
        return out.reshape(-1), total.reshape(())
    return out, total


def sampled_hamiltonian(params: LatticeParams, times, u, p, threads: int | None = None
                        ) -> np.ndarray:
    """H of the samples ``u, p`` (shape ``(S, N)``, or ``(N,)`` for one state) at
    ``times``: shape ``(S,)`` (or ``()``).  See :func:`sampled_local_energies`."""
    return _evaluate(params, times, u, p, False, threads)[1]


def sampled_local_energies(params: LatticeParams, times, u, p, threads: int | None = None
                           ) -> tuple[np.ndarray, np.ndarray]:
    """``(e, H)`` of the samples ``u, p`` (shape ``(S, N)``, or ``(N,)`` for one state) at
    ``times``: the local energies ``e_n`` (the shape of ``u``) and ``H = sum_n e_n``.

    ``e_n = p_n^2/2 + V_n(u_n, t) + W_{n-1}/2 + W_n/2``
    (:mod:`floquet_breathers.model.energy`), compiled: :func:`.kernels.sample_energies`.
    The samples are spread over ``threads`` (:mod:`.threads`); the result does not depend
    on the thread count.  Non-finite states give non-finite energies, not errors.
    """
    return _evaluate(params, times, u, p, True, threads)


__all__ = ["energy_scale", "kernel_model", "kernel_user", "sampled_hamiltonian",
           "sampled_local_energies"]
