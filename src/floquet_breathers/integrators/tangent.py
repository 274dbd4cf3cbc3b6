"""Tangent maps of the scheme: :func:`propagate_tangent`, :func:`monodromy`,
:func:`record_orbit` and the symplectic form.

The monodromy over ``[t0, t0 + T]`` is the exact Jacobian of the numerical map,
``M = d x(t0 + T) / d x(t0)``, 2N x 2N (or (2N+2) x (2N+2) for the extended autonomous
system with ``t`` and ``E``), in the ordering ``(u, p)`` (extended ``(u, t, p, E)``), so
``J = [[0, I], [-I, 0]]`` and a symplectic map has ``M^T J M = J``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from floquet_breathers.integrators import kernels
from floquet_breathers.integrators.schemes import DEFAULT_SCHEME, Scheme, get_scheme
from floquet_breathers.integrators.state import Compiled, checked_state
from floquet_breathers.integrators.steps import check_steps
from floquet_breathers.integrators.threads import apply as apply_threads
from floquet_breathers.integrators.threads import threads_for
from floquet_breathers.model.params import LatticeParams, ParameterError


def propagate_tangent(params: LatticeParams, u0, p0, t0: float, duration: float, n_steps: int,
                      tangent: np.ndarray | None = None, extended: bool = False,
                      scheme: str | Scheme = DEFAULT_SCHEME, threads: int | None = None
                      ) -> tuple[np.ndarray, np.ndarray, float, np.ndarray]:
    """Advance the state and tangent columns; returns ``(u, p, E, tangent_end)``.

    ``tangent`` has ``2N`` rows (``2N + 2`` when ``extended``) in the ordering of the
    module docstring; ``None`` means the identity, so ``tangent_end`` is the monodromy.
    With more than one thread (:mod:`.threads`) the columns are split into one block
    per thread.
    """
    check_steps(duration, n_steps)
    if params.is_chirped:
        raise ParameterError("a chirped drive (drive_chirp) has no period and no tangent map "
                             "here; it is for time integration (simulate) only")
    u, p = checked_state(params, u0, p0)
    n = params.N
    dim = 2 * n + 2 if extended else 2 * n
    if tangent is None:
        tangent = np.eye(dim)
    tangent = np.asarray(tangent, dtype=np.float64)
    if tangent.ndim != 2 or tangent.shape[0] != dim:
        raise ValueError(f"tangent must have {dim} rows, got shape {tangent.shape}")
    m = tangent.shape[1]
    if extended:
        du = np.array(tangent[:n], order="C", copy=True)
        dt_row = tangent[n].copy()
        dp = np.array(tangent[n + 1:2 * n + 1], order="C", copy=True)
        de_row = tangent[2 * n + 1].copy()
    else:
        du = np.array(tangent[:n], order="C", copy=True)
        dp = np.array(tangent[n:], order="C", copy=True)
        dt_row = np.zeros(m)
        de_row = np.zeros(m)
    c = Compiled.build(params, get_scheme(scheme))
    energy = np.zeros(1)
    used = threads_for(n, m, threads)
    compiled = kernels.for_model(c.user)
    if used == 1:
        compiled.evolve_tangent((u, p, energy), (du, dp, dt_row, de_row, extended),
                                (float(t0), duration / n_steps, int(n_steps), 0), c.scheme,
                                c.model, c.user, kernels.NO_SAMPLING)
    else:
        apply_threads(used)
        compiled.evolve_tangent_blocks((u, p, energy), (du, dp, dt_row, de_row, extended),
                                       (float(t0), duration / n_steps, int(n_steps), 0),
                                       c.scheme, c.model, c.user, used)
    if extended:
        out = np.vstack([du, dt_row[None, :], dp, de_row[None, :]])
    else:
        out = np.vstack([du, dp])
    return u, p, float(energy[0]), out


#: Most bytes :func:`record_orbit` stores (one curvature per site and kick).
MAX_RECORD_BYTES = 2 * 2**30


@dataclass(frozen=True)
class RecordedOrbit:
    """An orbit with the on-site curvature of every site at every kick stored
    (:func:`record_orbit`): tangent columns then move along it without recomputing the
    state, the same arithmetic as :func:`propagate_tangent` (for harmonic bonds), at a
    fraction of its cost per column when the state is the expensive part."""

    params: LatticeParams
    scheme: Scheme
    duration: float
    n_steps: int
    curvatures: np.ndarray
    u: np.ndarray
    p: np.ndarray
    energy: float

    def apply(self, tangent: np.ndarray, threads: int | None = None) -> np.ndarray:
        """The tangent columns (``2N`` rows, ``(u, p)`` ordering) at the end."""
        n = self.params.N
        tangent = np.asarray(tangent, dtype=np.float64)
        if tangent.ndim != 2 or tangent.shape[0] != 2 * n:
            raise ValueError(f"tangent must have {2 * n} rows, got shape {tangent.shape}")
        du = np.array(tangent[:n], order="C", copy=True)
        dp = np.array(tangent[n:], order="C", copy=True)
        kick, drift, _ = self.scheme.arrays()
        used = threads_for(n, tangent.shape[1], threads)
        apply_threads(used)
        kernels.replay_tangent(self.curvatures, du, dp, self.duration / self.n_steps,
                               int(self.n_steps), kick, drift, self.scheme.first_same_as_last,
                               float(self.params.kappa),
                               kernels.BOUNDARY_CODES[self.params.boundary], used)
        return np.vstack([du, dp])


def record_orbit(params: LatticeParams, u0, p0, t0: float, duration: float, n_steps: int,
                 scheme: str | Scheme = DEFAULT_SCHEME) -> RecordedOrbit | None:
    """Integrate the orbit once and store its kick curvatures (:class:`RecordedOrbit`);
    ``None`` when the bonds are not harmonic and unmodulated, the lattice is damped or
    driven, or the record would exceed :data:`MAX_RECORD_BYTES`."""
    check_steps(duration, n_steps)
    if (params.coupling_epsilon or params.coupling_alpha or params.coupling_beta
            or not params.is_hamiltonian):
        return None
    chosen = get_scheme(scheme)
    c = Compiled.build(params, chosen)
    kicks_per_step = int(np.count_nonzero(c.kick)) - (1 if c.fsal and c.kick[0] else 0)
    rows = kicks_per_step * n_steps + 1
    if rows * params.N * 8 > MAX_RECORD_BYTES:
        return None
    u, p = checked_state(params, u0, p0)
    energy = np.zeros(1)
    curvatures = np.empty((rows, params.N))
    used = kernels.for_model(c.user).record_curvatures(
        u, p, energy, float(t0), duration / n_steps, int(n_steps), c.kick, c.drift,
        c.stage_time, c.fsal, c.model, c.user, curvatures)
    return RecordedOrbit(params, chosen, float(duration), int(n_steps), curvatures[:used], u, p,
                         float(energy[0]))


def monodromy(params: LatticeParams, u0, p0, t0: float, duration: float, n_steps: int,
              extended: bool = False, scheme: str | Scheme = DEFAULT_SCHEME,
              threads: int | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Jacobian of the numerical map over ``[t0, t0 + duration]``; returns ``(M, u, p)``."""
    u, p, _, matrix = propagate_tangent(params, u0, p0, t0, duration, n_steps,
                                        extended=extended, scheme=scheme, threads=threads)
    return matrix, u, p


def symplectic_form(dim: int) -> np.ndarray:
    """J = [[0, I], [-I, 0]] of size ``dim`` (coordinates first, then momenta)."""
    half = dim // 2
    j = np.zeros((dim, dim))
    j[:half, half:] = np.eye(half)
    j[half:, :half] = -np.eye(half)
    return j


def symplecticity_error(matrix: np.ndarray) -> float:
    """``max |M^T J M - J|`` (0 for an exactly symplectic matrix)."""
    j = symplectic_form(matrix.shape[0])
    return float(np.max(np.abs(matrix.T @ j @ matrix - j)))


__all__ = ["MAX_RECORD_BYTES", "RecordedOrbit", "monodromy", "propagate_tangent",
           "record_orbit", "symplectic_form", "symplecticity_error"]
