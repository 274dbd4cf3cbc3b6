"""Langevin thermostat: the BAOAB splitting of the lattice in contact with a heat bath.

The lattice with friction ``gamma`` and white noise at temperature ``T``,

.. math::

    \\dot u_n = p_n, \\qquad
    \\dot p_n = F_n(u, t) - \\gamma p_n + \\sqrt{2 \\gamma T}\\, \\xi_n(t),

is split into kicks ``B`` (``p += h/2 F(u, t)``), drifts ``A`` (``u += h/2 p``) and the
exact Ornstein-Uhlenbeck step ``O``: ``p -> c p + sqrt((1 - c^2) T) xi`` with
``c = exp(-gamma h)`` and ``xi`` standard normal.  One step is ``B A O A B`` (Leimkuhler
and Matthews' BAOAB): second order, with configurational averages of a harmonic lattice
exact for any stable step.  Its stationary law is Boltzmann's ``exp(-H/T)`` up to the
splitting error.

The kicks and drifts are those of the Hamiltonian kernels (the same site forces,
:func:`.kernels._site_force`), and the extended momentum ``E`` takes what they take
(``-h/2 dH/dt`` per kick) plus the kinetic energy the bath removes in each ``O`` step, so
``K = H + E`` stays constant up to the splitting error: the same energy balance as a
deterministic run, and the same accuracy measure.

The noise is counter based: ``xi`` of site ``n`` in step ``k`` of phase ``stream`` is a
function of ``(seed, stream, k, n)`` only (SplitMix64 hashes, Box-Muller), so a run is
reproducible with its seed, does not depend on how it is cut into calls, and a resumed
run draws exactly the numbers of an uninterrupted one.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from floquet_breathers.integrators.kernels import (
    FIXED,
    KERNEL_CACHE,
    _bond_terms,
    _neighbours,
    _site_force,
)
from floquet_breathers.model.params import LatticeParams, ParameterError
from floquet_breathers.model.potentials import UserPotential

#: Name of the scheme in run summaries.
SCHEME_NAME = "baoab"

_GOLDEN = np.uint64(0x9E3779B97F4A7C15)
_MIX1 = np.uint64(0xBF58476D1CE4E5B9)
_MIX2 = np.uint64(0x94D049BB133111EB)


@dataclass(frozen=True)
class Thermostat:
    """A Langevin heat bath: temperature ``T > 0``, friction ``gamma > 0``, the noise's
    ``seed`` and ``stream`` (one per phase of a run, so phases draw independent noise)."""

    temperature: float
    friction: float
    seed: int = 0
    stream: int = 0

    def __post_init__(self) -> None:
        for name in ("temperature", "friction"):
            value = float(getattr(self, name))
            if not (math.isfinite(value) and value > 0):
                raise ParameterError(f"{name} of the Langevin thermostat must be a finite "
                                     f"number > 0, got {getattr(self, name)!r}")
            object.__setattr__(self, name, value)
        for name in ("seed", "stream"):
            value = getattr(self, name)
            if isinstance(value, bool) or not float(value).is_integer() or value < 0:
                raise ParameterError(f"{name} must be an integer >= 0, got {value!r}")
            object.__setattr__(self, name, int(value))

    def check_lattice(self, params: LatticeParams) -> None:
        """Refuse a lattice with its own damping or drive (the bath's friction is the
        damping; a drive would keep the lattice out of equilibrium)."""
        if not params.is_hamiltonian:
            raise ParameterError("the Langevin thermostat brings its own friction: give a "
                                 "lattice without damping and drive")
        if isinstance(params.onsite, UserPotential):
            raise ParameterError("the Langevin kernel is compiled for the built-in "
                                 "potentials; a user potential is not supported with it")


@njit(cache=KERNEL_CACHE, inline="always")
def _splitmix(x):
    """SplitMix64 finalizer of a uint64 (wrapping arithmetic)."""
    x = x + _GOLDEN
    x = (x ^ (x >> np.uint64(30))) * _MIX1
    x = (x ^ (x >> np.uint64(27))) * _MIX2
    return x ^ (x >> np.uint64(31))


@njit(cache=KERNEL_CACHE, inline="always")
def _unit(x):
    """A uint64 hash as a double in (0, 1)."""
    return (float(x >> np.uint64(11)) + 0.5) * (1.0 / 9007199254740992.0)


@njit(cache=KERNEL_CACHE, inline="always")
def _normal_pair(key, m):
    """Two independent standard normal numbers, of sites ``2m`` and ``2m + 1``, under the
    step's ``key`` (Box-Muller: one logarithm and one square root for the two)."""
    pair = np.uint64(2) * np.uint64(m)
    u1 = _unit(_splitmix(key ^ pair))
    u2 = _unit(_splitmix(key ^ (pair + np.uint64(1))))
    radius = math.sqrt(-2.0 * math.log(u1))
    angle = 2.0 * math.pi * u2
    return radius * math.cos(angle), radius * math.sin(angle)


@njit(cache=KERNEL_CACHE, inline="always")
def _step_key(base, step):
    return _splitmix(base ^ np.uint64(step))


@njit(cache=KERNEL_CACHE, inline="always")
def _stream_key(seed, stream):
    return _splitmix(np.uint64(seed) * _MIX1 + np.uint64(stream))


@njit(cache=KERNEL_CACHE)
def gaussian_noise(seed, stream, step, n_sites):
    """The ``n_sites`` normal numbers of one step (what :func:`baoab` draws; for tests)."""
    key = _step_key(_stream_key(seed, stream), step)
    out = np.empty(n_sites + 1)
    for m in range((n_sites + 1) // 2):
        out[2 * m], out[2 * m + 1] = _normal_pair(key, m)
    return out[:n_sites].copy()


@njit(cache=KERNEL_CACHE, inline="always")
def _forces(u, t, model, user, n_sites, force):
    """``force = F(u, t)``; returns ``sum_n dV_n/dt / Omega`` (the E update's factor)."""
    (kind, coef, a, c, b0, b1, omega, cos_alpha, sin_alpha, kappa, eps, alpha3, beta4,
     boundary, cos_beta, sin_beta, _, _, _, _, _) = model
    c_om = math.cos(omega * t)
    s_om = math.sin(omega * t)
    simple = eps == 0.0 and alpha3 == 0.0 and beta4 == 0.0
    dvdt = 0.0
    if not simple and boundary == FIXED:  # the wall bond left of site 0
        _, _, ks_wall, _ = _bond_terms(u[0], kappa, eps, alpha3, beta4, cos_beta[0],
                                       sin_beta[0], c_om, s_om)
        dvdt += ks_wall * 0.5 * u[0] * u[0]
    for n in range(n_sites):
        left, right = _neighbours(u, n, n_sites, boundary)
        f, dv = _site_force(u[n], left, right, cos_alpha[n], sin_alpha[n], cos_beta[n],
                            sin_beta[n], cos_beta[n + 1], sin_beta[n + 1], c_om, s_om, simple,
                            kind, coef, a, c, b0, b1, user, kappa, eps, alpha3, beta4)
        force[n] = f
        dvdt += dv
    return dvdt


@njit(cache=KERNEL_CACHE, inline="always")
def _drift_bath_drift(u, p, n, z, half, decay, spread):
    """A O A at site ``n`` with the normal number ``z``; returns the kinetic energy the
    bath gave."""
    old = p[n]
    u[n] += half * old
    new = decay * old + spread * z
    p[n] = new
    u[n] += half * new
    return 0.5 * (new * new - old * old)


@njit(cache=KERNEL_CACHE)
def baoab(u, p, energy, t0, dt, n_steps, model, user, friction, temperature, seed, stream,
          steps_per_sample, u_out, p_out, e_out, first_step):
    """``n_steps`` BAOAB steps in place (module docstring); returns the samples written.

    Samples and steps as in :func:`.kernels.evolve_tangent`: step ``k`` starts at
    ``t0 + (first_step + k) dt`` and draws the noise of step ``first_step + k``; with
    ``steps_per_sample > 0`` the state after every ``steps_per_sample`` steps goes into
    the next row of ``u_out``, ``p_out``, ``e_out`` and the run stops at the first
    non-finite sample.

    Parameters beyond ten: a numba kernel takes the flat state, sample buffers and the
    model and user tuples (:mod:`.kernels`), not option objects.
    """
    n_sites = u.shape[0]
    omega = model[6]
    decay = math.exp(-friction * dt)
    spread = math.sqrt((1.0 - decay * decay) * temperature)
    half = 0.5 * dt
    base = _stream_key(seed, stream)
    written = 0
    force = np.empty(n_sites)
    # the closing B of a step and the opening B of the next take the same F(u, t): one
    # force evaluation per step
    dvdt = _forces(u, t0 + first_step * dt, model, user, n_sites, force)
    for k in range(n_steps):
        step = first_step + k
        t = t0 + step * dt
        for n in range(n_sites):
            p[n] += half * force[n]
        energy[0] -= half * omega * dvdt
        key = _step_key(base, step)
        heat = 0.0
        for m in range((n_sites + 1) // 2):  # A O A on the sites 2m, 2m + 1
            z0, z1 = _normal_pair(key, m)
            heat += _drift_bath_drift(u, p, 2 * m, z0, half, decay, spread)
            if 2 * m + 1 < n_sites:
                heat += _drift_bath_drift(u, p, 2 * m + 1, z1, half, decay, spread)
        energy[0] -= heat  # the bath's share, so that K = H + E balances
        dvdt = _forces(u, t + dt, model, user, n_sites, force)
        for n in range(n_sites):
            p[n] += half * force[n]
        energy[0] -= half * omega * dvdt
        if steps_per_sample > 0 and (k + 1) % steps_per_sample == 0:
            finite = math.isfinite(energy[0])
            for n in range(n_sites):
                u_out[written, n] = u[n]
                p_out[written, n] = p[n]
                finite = finite and math.isfinite(u[n]) and math.isfinite(p[n])
            e_out[written] = energy[0]
            written += 1
            if not finite:
                return written
    return written
