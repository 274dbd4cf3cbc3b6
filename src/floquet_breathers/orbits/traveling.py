"""Exact traveling breathers: the shifted residual, the result object and the solver.

For a :class:`~.traveling_problem.TravelingProblem` (step ``s``, fundamental time
``T_F``) the unknowns are ``x = (u, p)`` at ``t = 0`` and

.. math::

    R(x) = S_s \\Phi_{0 \\to T_F}(x) - x, \\qquad
    \\frac{\\partial R}{\\partial x} = S_s M - I, \\qquad (S_s y)_n = y_{n+s},

with ``Phi`` the numerical flow of the symplectic scheme over ``n_steps`` equal steps
(``dt <= dt_max``) and ``M`` its exact tangent map (:func:`integrators.propagate_tangent`),
so a converged orbit is exact to round-off for the numerical map.  ``R = 0`` means
``u_{n+s}(T_F) = u_n(0)``: the breather has moved by ``s`` sites (towards ``+n`` for
``s > 0``).  Newton is :func:`.newton.newton_solve` (pseudo-inverse steps).

Near-null directions.  Without modulation the orbit has two free directions: the time
shift ``x -> x(t0)`` (exact: the lattice is autonomous) and the translation by a fraction
of a site (exact only in the continuum limit, but the Peierls-Nabarro barrier of a wide
breather is far below round-off), so ``S_s M - I`` has two singular values at round-off.
A modulation pins the time shift (and, for a traveling modulation, the position relative
to the wave); one combination stays free.  The pseudo-inverse does not move along them;
the result reports the small singular values and how much of the time-shift generator
``(p, F(u, 0))`` and of the translation generator (central difference of ``x`` in ``n``)
lies in the null space.
"""

from __future__ import annotations

import json
import math
import os
import time as _time
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from floquet_breathers._repr import Displayed, number
from floquet_breathers.integrators import (
    DEFAULT_SCHEME,
    Trajectory,
    evolve,
    integrate,
    propagate_tangent,
)
from floquet_breathers.io import read_result, write_result
from floquet_breathers.model.energy import force, hamiltonian, local_energies
from floquet_breathers.model.params import LatticeParams
from floquet_breathers.orbits.identity import check_motion
from floquet_breathers.orbits.moving import energy_centre, motion_record, shift_states
from floquet_breathers.orbits.newton import max_norm, newton_solve
from floquet_breathers.orbits.problem import ProblemError
from floquet_breathers.orbits.shooting import ShootingOptions, steps_per_period
from floquet_breathers.orbits.status import SolverStatus
from floquet_breathers.orbits.traveling_problem import TravelingProblem

KIND = "TravelingBreather"

#: Relative wing above which a converged orbit carries a wing warning / is delocalized.
WING_WARNING = 1e-3
DELOCALIZED = 0.3
#: Samples per fundamental time of the observables (core, wing, participation).
OBSERVABLE_SAMPLES = 128


def traveling_residual(problem: TravelingProblem, x: np.ndarray, n_steps: int,
                       jacobian: bool = True, scheme: str = DEFAULT_SCHEME
                       ) -> tuple[np.ndarray, np.ndarray | None]:
    """``R(x) = S_s Phi_{T_F}(x) - x`` and (optionally) its exact Jacobian ``S_s M - I``."""
    params = problem.params
    n = params.N
    x = np.asarray(x, dtype=float)
    if not jacobian:
        u, p, _ = evolve(params, x[:n], x[n:], 0.0, problem.T_F, n_steps, scheme)
        return shift_states(np.concatenate([u, p]), problem.step) - x, None
    u, p, _, tangent = propagate_tangent(params, x[:n], x[n:], 0.0, problem.T_F, n_steps,
                                         scheme=scheme)
    residual = shift_states(np.concatenate([u, p]), problem.step) - x
    return residual, shift_states(tangent, problem.step) - np.eye(2 * n)


def shift_periodicity_error(problem: TravelingProblem, u0: np.ndarray, p0: np.ndarray,
                            n_steps: int, scheme: str = DEFAULT_SCHEME) -> float:
    """``max |S_s x(T_F) - x(0)|`` integrating the orbit once over ``T_F``."""
    r, _ = traveling_residual(problem, np.concatenate([u0, p0]), n_steps, jacobian=False,
                              scheme=scheme)
    return max_norm(r)


def symmetry_generators(params: LatticeParams, u0: np.ndarray, p0: np.ndarray
                        ) -> dict[str, np.ndarray]:
    """Unit tangent vectors of the (near) symmetries at ``(u0, p0)``, ``t = 0``.

    ``"time shift"``: ``dx/dt = (p, F(u, 0))``; ``"translation"``: the central difference
    ``(x_{n+1} - x_{n-1}) / 2`` of ``u`` and ``p`` (the generator of a continuous shift in
    ``n``).
    """
    out = {}
    for name, vector in (
            ("time shift", np.concatenate([p0, force(params, u0, 0.0)])),
            ("translation", 0.5 * np.concatenate([np.roll(u0, -1) - np.roll(u0, 1),
                                                  np.roll(p0, -1) - np.roll(p0, 1)]))):
        norm = float(np.linalg.norm(vector))
        out[name] = vector / norm if norm > 0 else vector
    return out


def free_directions(params: LatticeParams, u0: np.ndarray, p0: np.ndarray,
                    null_vectors: np.ndarray) -> dict[str, float]:
    """How much of each symmetry generator lies in the near-null space of ``S_s M - I``.

    Returns ``{"time shift": f_t, "translation": f_x, "explained": f}``: ``f_g = |Q g|`` for
    the unit generator ``g`` and the orthonormal null basis ``Q`` (1: ``g`` is free), and
    ``f`` the share of the null space inside the span of the two generators (mean squared
    cosine of the principal angles; 1: the free directions are exactly combinations of
    time shift and translation).
    """
    q = np.asarray(null_vectors, dtype=float)
    gens = symmetry_generators(params, u0, p0)
    out = {name: float(np.linalg.norm(q @ g)) if q.size else 0.0 for name, g in gens.items()}
    if q.size:
        basis, _ = np.linalg.qr(np.column_stack(list(gens.values())))
        cosines = np.linalg.svd(q @ basis, compute_uv=False)
        out["explained"] = float(np.sum(cosines**2) / q.shape[0])
    else:
        out["explained"] = math.nan
    return out


def describe_free(fractions: dict[str, float], count: int) -> str:
    """Words for :func:`free_directions`."""
    if count == 0:
        return "no near-null direction: the orbit is isolated"
    if not {"time shift", "translation", "explained"} <= set(fractions):
        return f"{count} near-null direction(s) (not analysed: the solve stopped before)"
    parts = [f"{name} {fractions[name]:.2f}" for name in ("time shift", "translation")]
    return (f"{count} near-null direction(s); share of each generator in them: "
            + ", ".join(parts) + f"; share of the null space spanned by time shift and "
            f"translation: {fractions['explained']:.2f}")


@dataclass(frozen=True, eq=False, repr=False)
class TravelingBreather(Displayed):
    """An exact (to the residual) traveling breather and, once attached, its spectrum.

    Attributes
    ----------
    problem : TravelingProblem
    u0, p0 : (N,) arrays
        State at ``t = 0``.
    status : SolverStatus
    n_steps : int
        Integration steps per ``T_F`` (the orbit is exact on that grid).
    iterations, jacobian_evaluations : int
    residual : float
        ``max |S_s x(T_F) - x(0)|`` at the end of Newton.
    residual_history : array
    singular_values : array
        The smallest singular values of the Newton matrix ``S_s M - I`` at the orbit
        (ascending, at most 4).
    near_null : int
        How many of them are at round-off (``<= rcond sigma_max``: free directions).
    null_vectors : (near_null, 2N) array
        Their right singular vectors (the free directions).
    free : dict
        :func:`free_directions`: time shift / translation shares of the null space.
    shift_periodicity_error : float
        ``max |S_s x(T_F) - x(0)|`` integrating the final orbit once more.
    core_amplitude, wing_amplitude, wing_relative, participation, displacement : float
        :class:`.moving.MotionRecord` over one ``T_F``.
    energy : float
        ``H(u0, p0, 0)``.
    seed_info : dict
        How the seed was made (method, kick, measured velocity and frequency ...).
    path : tuple of str
        Continuation steps that led here (empty: direct Newton).
    multipliers, krein, max_abs_multiplier, stability, stability_tolerance,
    spectrum_message, symplecticity_error
        The Floquet spectrum of ``S_s M`` once attached with :meth:`with_spectrum`.
    scheme : str
    wall_time : float
    operator : (2N, 2N) array
        ``S_s M`` at the orbit from the last Newton matrix (empty when not known, e.g. after
        :meth:`load`); the spectrum reuses it instead of integrating the tangent map again.
    """

    problem: TravelingProblem
    u0: np.ndarray
    p0: np.ndarray
    status: SolverStatus
    n_steps: int = 0
    iterations: int = 0
    jacobian_evaluations: int = 0
    residual: float = math.nan
    residual_history: np.ndarray = field(default_factory=lambda: np.zeros(0))
    singular_values: np.ndarray = field(default_factory=lambda: np.zeros(0))
    near_null: int = 0
    null_vectors: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    free: dict = field(default_factory=dict)
    shift_periodicity_error: float = math.nan
    core_amplitude: float = math.nan
    wing_amplitude: float = math.nan
    wing_relative: float = math.nan
    participation: float = math.nan
    displacement: float = math.nan
    energy: float = math.nan
    seed_info: dict = field(default_factory=dict)
    path: tuple[str, ...] = ()
    multipliers: np.ndarray = field(default_factory=lambda: np.zeros(0, complex))
    krein: np.ndarray = field(default_factory=lambda: np.zeros(0, int))
    max_abs_multiplier: float = math.nan
    stability: str = ""
    stability_tolerance: float = math.nan
    spectrum_message: str = ""
    symplecticity_error: float = math.nan
    scheme: str = DEFAULT_SCHEME
    wall_time: float = 0.0
    operator: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)), repr=False)

    # -- problem fields -------------------------------------------------------------------
    @property
    def params(self) -> LatticeParams:
        return self.problem.params

    @property
    def converged(self) -> bool:
        return self.status.converged

    @property
    def T_F(self) -> float:  # noqa: N802 - physics name
        return self.problem.T_F

    @property
    def period(self) -> float:
        """``T_F``: the interval of the residual and of the Floquet operator."""
        return self.problem.T_F

    @property
    def step(self) -> int:
        return self.problem.step

    # -- the PeriodicOrbit protocol (orbits/protocol.py) -----------------------------------
    @property
    def shift(self) -> int:
        """The step ``s``: ``u(n + s, T_F) = u(n, 0)``."""
        return self.problem.step

    @property
    def symmetry(self) -> None:
        """No half-period reduction for a traveling orbit."""
        return None

    @property
    def center(self) -> int:
        """:attr:`center_site`."""
        return self.center_site

    @property
    def V_b(self) -> float:  # noqa: N802 - physics name
        return self.problem.V_b

    @property
    def omega_i(self) -> float:
        return self.problem.omega_i

    @property
    def omega_F(self) -> float:  # noqa: N802 - physics name
        return self.problem.omega_F

    @property
    def dt(self) -> float:
        return self.problem.T_F / self.n_steps

    @property
    def state(self) -> np.ndarray:
        """``x = (u0, p0)``."""
        return np.concatenate([self.u0, self.p0])

    @property
    def center_site(self) -> int:
        """Site nearest the energy centre at ``t = 0``."""
        e = local_energies(self.params, self.u0, self.p0, 0.0)
        return int(round(float(energy_centre(e, unwrap=False)))) % self.params.N

    @property
    def has_spectrum(self) -> bool:
        return self.multipliers.size > 0

    def trajectory(self, n_periods: int = 1, samples_per_period: int = 64) -> Trajectory:
        """Integrate over ``n_periods`` fundamental times on the solver's grid (refined to a
        multiple of ``samples_per_period``)."""
        if not (isinstance(n_periods, int) and n_periods >= 1):
            raise ValueError(f"n_periods must be a positive integer, got {n_periods!r}")
        if not (isinstance(samples_per_period, int) and samples_per_period >= 1):
            raise ValueError(f"samples_per_period must be a positive integer, got "
                             f"{samples_per_period!r}")
        steps = self.n_steps
        if steps % samples_per_period:
            steps = samples_per_period * math.ceil(steps / samples_per_period)
        return integrate(self.params, self.u0, self.p0, n_periods * self.T_F,
                         self.T_F / steps, scheme=self.scheme,
                         sample_every=steps // samples_per_period)

    def shifted_record(self, n_periods: int, samples_per_period: int = 64
                       ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(times, u, p)`` over ``n_periods`` fundamental times built from one integrated
        ``T_F`` by the orbit's own symmetry, ``x(t + j T_F) = S_s^{-j} x(t)``.

        This is the exact orbit, whatever its stability (an integration over many ``T_F``
        of an unstable orbit departs from it); the last sample is excluded, so the record
        is exactly periodic in the co-moving sense (for spectra).
        """
        one = self.trajectory(1, samples_per_period)
        u1, p1 = one.u[:-1], one.p[:-1]
        shifts = [j * self.step for j in range(n_periods)]
        u = np.concatenate([np.roll(u1, k, axis=1) for k in shifts])
        p = np.concatenate([np.roll(p1, k, axis=1) for k in shifts])
        times = np.arange(u.shape[0]) * (self.T_F / samples_per_period)
        return times, u, p

    def with_spectrum(self, spectrum: Any) -> TravelingBreather:
        """A copy carrying the verdict of a :class:`~floquet_breathers.stability.FloquetSpectrum`
        of ``S_s M`` (read by attribute, so this layer does not import stability)."""
        return replace(self, multipliers=np.asarray(spectrum.multipliers, complex),
                       krein=np.asarray(spectrum.krein, int),
                       max_abs_multiplier=float(spectrum.max_abs),
                       stability=str(spectrum.stability),
                       stability_tolerance=float(spectrum.tolerance),
                       spectrum_message=str(spectrum.message),
                       symplecticity_error=float(spectrum.symplecticity_error))

    # -- records --------------------------------------------------------------------------
    def to_dict(self) -> dict[str, Any]:
        """Every field as plain values (multipliers as ``[re, im]``), for JSON output."""
        out: dict[str, Any] = {**self.problem.to_dict(), "N": self.params.N,
                               "converged": self.converged, "status": self.status.to_dict(),
                               "residual": self.residual, "iterations": self.iterations,
                               "jacobian_evaluations": self.jacobian_evaluations,
                               "n_steps": self.n_steps,
                               "singular_values": [float(v) for v in self.singular_values],
                               "near_null": self.near_null,
                               "free_directions": {k: float(v) for k, v in self.free.items()},
                               "free_description": describe_free(self.free, self.near_null),
                               "shift_periodicity_error": self.shift_periodicity_error,
                               "energy": self.energy, "participation": self.participation,
                               "core_amplitude": self.core_amplitude,
                               "wing_amplitude": self.wing_amplitude,
                               "wing_relative": self.wing_relative,
                               "displacement": self.displacement,
                               "multipliers": [[float(z.real), float(z.imag)]
                                               for z in self.multipliers],
                               "krein": [int(k) for k in self.krein],
                               "max_abs_multiplier": self.max_abs_multiplier,
                               "stability": self.stability or None,
                               "stability_tolerance": self.stability_tolerance,
                               "spectrum_message": self.spectrum_message,
                               "symplecticity_error": self.symplecticity_error,
                               "seed": dict(self.seed_info), "path": list(self.path),
                               "u0": self.u0.tolist(), "p0": self.p0.tolist(),
                               "scheme": self.scheme, "wall_time": self.wall_time,
                               "params": self.params.to_dict()}
        return out

    def save(self, path: str | os.PathLike[str]) -> Path:
        """Write an HDF5 result file (``kind = "TravelingBreather"``)."""
        attrs = {f"problem_{k}": v for k, v in self.problem.to_dict().items()}
        scalars = ("n_steps", "iterations", "jacobian_evaluations", "residual", "near_null",
                   "shift_periodicity_error", "core_amplitude", "wing_amplitude",
                   "wing_relative", "participation", "displacement", "energy",
                   "max_abs_multiplier", "stability", "stability_tolerance",
                   "spectrum_message", "symplecticity_error", "scheme", "wall_time")
        attrs.update({name: getattr(self, name) for name in scalars})
        attrs.update({"status_json": json.dumps(self.status.to_dict()),
                      "free_json": json.dumps(self.free), "seed_json": json.dumps(
                          self.seed_info, default=float), "path_json": json.dumps(
                              list(self.path)), "converged": bool(self.converged)})
        arrays = {"u0": self.u0, "p0": self.p0, "residual_history": self.residual_history,
                  "singular_values": self.singular_values,
                  "null_vectors": np.asarray(self.null_vectors, float).reshape(
                      -1, 2 * self.params.N),
                  "multipliers": self.multipliers, "krein": self.krein}
        return write_result(path, KIND, arrays=arrays, parameters=self.params.to_dict(),
                            extra_attrs=attrs)

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> TravelingBreather:
        """Read a file written by :meth:`save`."""
        arrays, parameters, attrs = read_result(path, KIND)
        params = LatticeParams.from_dict(parameters)
        prob = {k[len("problem_"):]: v for k, v in attrs.items() if k.startswith("problem_")}
        problem = TravelingProblem.from_dict(params, prob)

        def number(name: str) -> float:
            return float(attrs[name])

        return cls(problem, np.asarray(arrays["u0"], float), np.asarray(arrays["p0"], float),
                   SolverStatus.from_dict(json.loads(attrs["status_json"])),
                   int(attrs["n_steps"]), int(attrs["iterations"]),
                   int(attrs["jacobian_evaluations"]), number("residual"),
                   np.asarray(arrays["residual_history"], float),
                   np.asarray(arrays["singular_values"], float), int(attrs["near_null"]),
                   np.asarray(arrays["null_vectors"], float),
                   {k: float(v) for k, v in json.loads(attrs["free_json"]).items()},
                   number("shift_periodicity_error"), number("core_amplitude"),
                   number("wing_amplitude"), number("wing_relative"), number("participation"),
                   number("displacement"), number("energy"), json.loads(attrs["seed_json"]),
                   tuple(json.loads(attrs["path_json"])),
                   np.asarray(arrays["multipliers"], complex).reshape(-1),
                   np.asarray(arrays["krein"], int).reshape(-1), number("max_abs_multiplier"),
                   str(attrs["stability"]), number("stability_tolerance"),
                   str(attrs["spectrum_message"]), number("symplecticity_error"),
                   str(attrs["scheme"]), number("wall_time"))

    def _display(self) -> tuple[list[tuple[str, Any]], list[tuple[str, Any]]]:
        fields: list[tuple[str, Any]] = [
            ("N", self.params.N), ("kappa", number(self.params.kappa)),
            ("d2", number(self.params.d2)), ("V_b", number(self.V_b)),
            ("T_F", number(self.T_F)),
            ("", "converged" if self.converged else "NOT converged"),
            ("residual", number(self.residual, 2))]
        if self.has_spectrum:
            fields.append(("stability", repr(self.stability)))
        rows = [("status", str(self.status)), ("problem", self.problem.describe()),
                ("Newton updates", self.iterations),
                ("|S_s x(T_F) - x(0)|", number(self.shift_periodicity_error, 2)),
                ("H(0)", number(self.energy, 12)),
                ("core, wing (relative)", f"{number(self.core_amplitude, 4)}, "
                                          f"{number(self.wing_relative, 2)}")]
        if self.has_spectrum:
            rows.append(("max |lambda| (resolution)", f"{number(self.max_abs_multiplier, 12)}"
                                                      f" ({number(self.stability_tolerance, 2)})"))
        return fields, rows

    def summary(self) -> str:
        """A few readable lines."""
        pr = self.problem
        lines = [f"traveling breather, N = {self.params.N}, kappa = {self.params.kappa:g}, "
                 f"d2 = {self.params.d2:g}, phi = {self.params.phi:.6g}",
                 f"  {pr.describe()}",
                 f"  {self.status}",
                 f"  {self.iterations} Newton updates, residual {self.residual:.2e}, "
                 f"|S_s x(T_F) - x(0)| = {self.shift_periodicity_error:.2e}, {self.n_steps} "
                 f"steps/T_F",
                 "  smallest singular values of S_s M - I: "
                 + ", ".join(f"{v:.2e}" for v in self.singular_values),
                 f"  {describe_free(self.free, self.near_null)}",
                 f"  H(0) = {self.energy:.12g}, participation {self.participation:.3g}, core "
                 f"{self.core_amplitude:.4g}, wing {self.wing_amplitude:.3g} "
                 f"({self.wing_relative:.2g} of the core), centre moved "
                 f"{self.displacement:.4g} sites in T_F"]
        if self.has_spectrum:
            lines.append(f"  Floquet (S_s M): {self.stability}, max |lambda| = "
                         f"{self.max_abs_multiplier:.12g} (resolution "
                         f"{self.stability_tolerance:.1e})")
        lines.append(f"  path: continued, {' -> '.join(self.path)}" if self.path else
                     "  path: direct (Newton from its seed)")
        return "\n".join(lines)


# -- the solver -----------------------------------------------------------------------------
def _seed_state(problem: TravelingProblem, seed: Any) -> tuple[np.ndarray, np.ndarray]:
    n = problem.params.N
    if hasattr(seed, "u0") and hasattr(seed, "p0"):
        seed_params = getattr(seed, "params", None)
        if seed_params is not None and seed_params.N != n:
            raise ProblemError(
                f"the seed orbit has N = {seed_params.N} sites but the problem has N = {n}; "
                f"use --N {seed_params.N} or a seed of the same size")
        u0, p0 = seed.u0, seed.p0
    else:
        try:
            u0, p0 = seed
        except (TypeError, ValueError):
            raise ProblemError("seed must be a TravelingBreather, a Breather, a pair (u0, p0) "
                               "or 'kick'") from None
    u0 = np.asarray(u0, dtype=float).reshape(-1)
    p0 = np.asarray(p0, dtype=float).reshape(-1)
    if u0.shape != (n,) or p0.shape != (n,):
        raise ProblemError(f"seed (u0, p0) must have N = {n} entries each, got {u0.size}, "
                           f"{p0.size}")
    if not (np.all(np.isfinite(u0)) and np.all(np.isfinite(p0))):
        raise ProblemError("the seed has non-finite entries; pass a finite state")
    if not (np.any(u0 != 0) or np.any(p0 != 0)):
        raise ProblemError("the seed is the zero state u = p = 0, which is always a (trivial) "
                           "solution; seed with a localized breather (seed='kick' or a file)")
    return u0, p0


def traveling_advice(problem: TravelingProblem, history: np.ndarray) -> list[str]:
    """What to try after a failed traveling Newton run."""
    advice = []
    if len(history) > 1 and history[-1] > 0.5 * history[0] or not math.isfinite(history[-1]):
        advice.append("bad seed: the residual hardly decreased; pick (s, m_b, m_m, T_F) near the "
                      "kicked breather's measured velocity and frequency (commensurate_sets / "
                      "`traveling --list-sets`), or seed from a nearby converged orbit")
    if problem.is_modulated:
        advice.append("continue in d2 from the unmodulated orbit (seed 'auto' in the "
                      "`traveling` command, or continuation.continue_in_parameter)")
    advice.append("the family may stop existing here (it delocalizes through a growing phonon "
                  "wing, or folds): try a larger kappa or another T_F")
    return advice


def motion_of(problem: TravelingProblem, u0: np.ndarray, p0: np.ndarray, n_steps: int,
              scheme: str = DEFAULT_SCHEME, samples: int = OBSERVABLE_SAMPLES):
    """:class:`.moving.MotionRecord` of the orbit over one ``T_F``."""
    steps = samples * math.ceil(n_steps / samples)
    run = integrate(problem.params, u0, p0, problem.T_F, problem.T_F / steps, scheme=scheme,
                    sample_every=steps // samples, stop_on_blow_up=False)
    return motion_record(run.u, run.local_energies())


def find_traveling_breather(problem: TravelingProblem, seed: Any = "kick",
                            options: ShootingOptions | None = None, *,
                            constraints: np.ndarray | None = None,
                            anchor: np.ndarray | None = None, path: tuple[str, ...] = ()
                            ) -> TravelingBreather:
    """Newton-solve ``S_s Phi_{T_F}(x) = x`` for ``problem`` from ``seed``.

    Parameters
    ----------
    problem : TravelingProblem
    seed : TravelingBreather, Breather, (u0, p0) or "kick"
        Initial guess.  ``"kick"``: a stationary breather of the unmodulated lattice
        kicked along the discrete gradient until it moves with ``V_b`` and ``omega_i``
        (:func:`.traveling_seeds.kicked_seed`).
    options : ShootingOptions, optional
        Time step (``dt_max``), tolerances, scheme.
    constraints, anchor : arrays, optional
        Phase conditions ``C (x - anchor) = 0`` (continuation: the free directions of the
        previous point, so the orbit does not slide along its family).
    path : tuple of str
        Continuation record to store with the result.
    """
    start = _time.perf_counter()
    if not isinstance(problem, TravelingProblem):
        raise ProblemError(f"problem must be a TravelingProblem, got {type(problem).__name__}")
    options = options or ShootingOptions()
    info: dict[str, Any] = {}
    if isinstance(seed, str):
        if seed != "kick":
            raise ProblemError(f"unknown seed {seed!r}; use 'kick', an orbit or (u0, p0)")
        from floquet_breathers.orbits.traveling_seeds import kicked_seed

        kicked = kicked_seed(problem)
        u0, p0 = kicked.u0, kicked.p0
        info = kicked.to_dict()
    else:
        u0, p0 = _seed_state(problem, seed)
        info = {"method": type(seed).__name__ if hasattr(seed, "u0") else "state"}
    n_steps = steps_per_period(problem, options)
    x0 = np.concatenate([u0, p0])

    def evaluate(z: np.ndarray, jac: bool):
        return traveling_residual(problem, z, n_steps, jacobian=jac, scheme=options.scheme)

    newton = newton_solve(evaluate, x0, options, refresh_at_solution=True,
                          trivial_scale=max(float(np.max(np.abs(x0))), 1.0),
                          constraints=constraints, anchor=anchor, keep_null_vectors=True)
    n = problem.params.N
    u, p = newton.x[:n].copy(), newton.x[n:].copy()
    sigma = np.sort(newton.singular_values)[:4]
    fractions = free_directions(problem.params, u, p, newton.null_vectors)
    finite = bool(np.all(np.isfinite(newton.x)))
    motion = motion_of(problem, u, p, n_steps, options.scheme) if finite else None
    converged = newton.converged
    advice: list[str] = []
    if converged and motion is not None and constraints is None:
        # a direct solve from a seed: prove it is the seed's orbit (a continuation step is
        # checked against its neighbour by the continuation's acceptance instead)
        start_motion = motion_of(problem, u0, p0, n_steps, options.scheme)
        check = check_motion(start_motion.core_amplitude, start_motion.participation,
                             motion.core_amplitude, motion.participation)
        if not check.holds:
            advice.append(f"warning: the family of this orbit is not proven ({check.reason}); "
                          "it may be an orbit of another family: continue it from a "
                          "trusted orbit (continuation.continue_in_parameter)")
    if converged and motion is not None:
        if motion.wing_relative > DELOCALIZED:
            advice.append(f"warning: delocalized: the wing (|u| at ring distance >= N/3) is "
                          f"{motion.wing_relative:.2g} of the core; an extended orbit rather "
                          "than a breather")
        elif motion.wing_relative > WING_WARNING:
            advice.append(f"warning: phonon wing of {motion.wing_relative:.2g} of the core "
                          "amplitude (a resonant line crosses a phonon band)")
    elif not converged:
        advice = traveling_advice(problem, newton.history)
    status = SolverStatus(converged, newton.reason, tuple(advice))
    energy = float(hamiltonian(problem.params, u, p, 0.0)) if finite else math.nan
    periodic = shift_periodicity_error(problem, u, p, n_steps, options.scheme) if finite else (
        math.inf)
    if motion is None:
        core = wing = rel = part = disp = math.nan
    else:
        core, wing, rel = motion.core_amplitude, motion.wing_amplitude, motion.wing_relative
        part, disp = motion.participation, motion.displacement
    operator = (newton.jacobian + np.eye(2 * n) if newton.jacobian is not None
                else np.zeros((0, 0)))
    return TravelingBreather(problem, u, p, status, n_steps, newton.iterations,
                             newton.jacobian_evaluations, max_norm(newton.residual),
                             newton.history, sigma, newton.dropped, newton.null_vectors,
                             fractions, periodic, core, wing, rel, part, disp, energy, info,
                             tuple(path), scheme=options.scheme,
                             wall_time=_time.perf_counter() - start, operator=operator)


__all__ = ["DELOCALIZED", "KIND", "WING_WARNING", "TravelingBreather", "describe_free",
           "find_traveling_breather", "free_directions", "motion_of", "shift_periodicity_error",
           "symmetry_generators", "traveling_advice", "traveling_residual"]
