"""Advancing a state: :func:`evolve` and the compiled arguments of the kernels.

:func:`evolve` takes ``n_steps`` equal steps of the splitting scheme from ``(u, p)`` at
``t0``; the kernels (:mod:`.kernels`) also accumulate the extended-phase-space momentum
``E`` with ``H(end) + E = H(start)`` up to the scheme's error.  The helpers here
(:class:`Compiled`, :func:`checked_state`, :func:`run_state`) are shared by the tangent
maps (:mod:`.tangent`) and the sampled runs (:mod:`.api`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from floquet_breathers.integrators import kernels
from floquet_breathers.integrators.langevin import Thermostat, baoab
from floquet_breathers.integrators.lattice_model import kernel_model, kernel_user
from floquet_breathers.integrators.schemes import DEFAULT_SCHEME, Scheme, get_scheme
from floquet_breathers.integrators.steps import check_steps
from floquet_breathers.integrators.threads import apply as apply_threads
from floquet_breathers.integrators.threads import threads_for
from floquet_breathers.model.params import LatticeParams


class IntegrationBlowUp(RuntimeError):
    """The state became non-finite; the message gives the time and what to try."""

    def __init__(self, message: str, time: float):
        super().__init__(message)
        self.time = time


@dataclass(frozen=True)
class Compiled:
    """Arguments of the kernels for one (params, scheme) pair; with a ``thermostat``
    (:class:`.langevin.Thermostat`) the BAOAB kernel runs instead of the scheme."""

    kick: np.ndarray
    drift: np.ndarray
    stage_time: np.ndarray
    fsal: bool
    model: tuple
    user: tuple
    thermostat: Thermostat | None = None

    @property
    def scheme(self) -> tuple:
        """``(kick, drift, stage_time, fsal)``: the ``scheme`` argument of the kernels."""
        return (self.kick, self.drift, self.stage_time, self.fsal)

    @classmethod
    def build(cls, params: LatticeParams, scheme: Scheme,
              thermostat: Thermostat | None = None) -> Compiled:
        kick, drift, stage_time = scheme.arrays()
        if thermostat is not None:
            thermostat.check_lattice(params)
        return cls(kick, drift, stage_time, scheme.first_same_as_last, kernel_model(params),
                   kernel_user(params), thermostat)


def checked_state(params: LatticeParams, u0: np.ndarray, p0: np.ndarray
                  ) -> tuple[np.ndarray, np.ndarray]:
    """Copies of ``u0, p0`` as ``N`` finite floats (ValueError naming the bad one)."""
    u = np.array(u0, dtype=np.float64, copy=True).reshape(-1)
    p = np.array(p0, dtype=np.float64, copy=True).reshape(-1)
    for name, x in (("u0", u), ("p0", p)):
        if x.shape != (params.N,):
            raise ValueError(f"{name} must have N = {params.N} entries, got {x.shape[0]}")
        if not np.all(np.isfinite(x)):
            bad = int(np.flatnonzero(~np.isfinite(x))[0])
            raise ValueError(f"{name} has a non-finite value at site {bad}; pass finite numbers")
    return u, p


def blow_up_advice(params: LatticeParams) -> str:
    hint = ("try a smaller dt; if it blows up again, the motion left the potential's well "
            "(a potential unbounded beyond a barrier): start with less energy")
    if params.Omega > 0:
        n = 2 * params.linear_frequency / params.Omega
        hint += ("; Omega = 2 omega_lin / n with n near "
                 f"{n:.2f} is a parametric resonance of the lattice (choose Omega away from it)")
    return hint


def evolve(params: LatticeParams, u0, p0, t0: float, duration: float, n_steps: int,
           scheme: str | Scheme = DEFAULT_SCHEME, threads: int | None = None
           ) -> tuple[np.ndarray, np.ndarray, float]:
    """Advance (u, p) from ``t0`` by ``duration`` in ``n_steps`` equal steps.

    Returns ``(u, p, E)`` at ``t0 + duration`` with ``E`` the accumulated
    extended-phase-space momentum (``H(end) + E = H(start)`` up to the scheme's error).
    ``threads``: see :mod:`.threads` (``None``: the process setting, one thread for
    small lattices).
    """
    check_steps(duration, n_steps)
    u, p = checked_state(params, u0, p0)
    c = Compiled.build(params, get_scheme(scheme))
    energy = np.zeros(1)
    run_state(u, p, energy, float(t0), duration / n_steps, int(n_steps), c,
               threads_for(params.N, threads=threads))
    return u, p, float(energy[0])


def run_state(u: np.ndarray, p: np.ndarray, energy: np.ndarray, t0: float, dt: float,
               n_steps: int, c: Compiled, used: int, steps_per_sample: int = 0,
               u_out: np.ndarray = kernels.NO_SAMPLES, p_out: np.ndarray = kernels.NO_SAMPLES,
               e_out: np.ndarray = kernels.NO_ENERGIES, first_step: int = 0) -> int:
    """The state kernel (no tangent columns), on ``used`` threads; returns the samples
    written (:func:`.kernels.evolve_tangent`; ``first_step`` steps of ``dt`` from ``t0``
    already taken).

    Parameters beyond ten: the in-place state arrays and sample buffers of the numba
    kernel, which takes flat arrays, passed straight through.
    """
    if c.thermostat is not None:  # serial: the noise loop is cheap next to the forces
        bath = c.thermostat
        return int(baoab(u, p, energy, t0, dt, n_steps, c.model, c.user, bath.friction,
                         bath.temperature, bath.seed, bath.stream, steps_per_sample, u_out,
                         p_out, e_out, int(first_step)))
    none = np.empty((u.shape[0], 0))
    row = np.empty(0)
    compiled = kernels.for_model(c.user)
    kernel = compiled.evolve_tangent
    if used > 1:
        apply_threads(used)
        kernel = compiled.evolve_tangent_threaded
    return int(kernel((u, p, energy), (none, none, row, row, False),
                      (t0, dt, n_steps, int(first_step)), c.scheme, c.model, c.user,
                      (steps_per_sample, u_out, p_out, e_out)))


__all__ = ["Compiled", "IntegrationBlowUp", "blow_up_advice", "checked_state", "evolve",
           "run_state"]
