"""Orbit families: what the continuation engine needs to know about one kind of orbit.

The engine (:mod:`.engine`) steps a parameter and calls an :class:`OrbitFamily` for
everything that depends on the kind of orbit:

* ``start`` - solve the first point from a seed (and choose the solver form);
* ``correct`` - Newton from a predicted state at a new parameter value, given the last
  accepted point (the traveling family passes its free directions as phase conditions);
* ``refusal`` - acceptance checks of a corrected state (blown up, trivial, jumped to another
  orbit, delocalized);
* ``stop_before`` - a reason to stop before solving at a value (e.g. a phonon band);
* ``point`` - the :class:`.point.BranchPoint` with the Floquet spectrum of the orbit;
* ``orbit`` / ``spectrum`` - a stored point as its result object, or its fresh spectrum;
* ``to_dict`` / ``from_dict`` and ``kind`` - save and load of the problem in branch files;
* ``label`` - a few words naming the family in summaries;
* ``unknowns`` / ``state`` / ``residual`` / ``steps`` - the shooting unknowns of a state,
  the state of the unknowns, the residual with its exact tangent-map Jacobian on a given
  time grid, and the grid of a problem: what pseudo-arclength continuation and event
  location (:mod:`.bordered`) need to treat the parameter as an unknown.

:class:`BreatherFamily` handles :class:`~floquet_breathers.orbits.BreatherProblem`
(stationary, reduced or full shooting), :class:`TravelingFamily` handles
:class:`~floquet_breathers.orbits.TravelingProblem` (shifted residual, ``S_s M``).
:func:`family_of` picks the family of a problem, :func:`family_by_kind` that of a file.
"""

from __future__ import annotations

import json
import math
import time
from dataclasses import dataclass, replace
from typing import Any, Protocol

import numpy as np

from floquet_breathers.continuation.angles import internal_angles
from floquet_breathers.continuation.options import ContinuationError, ContinuationOptions
from floquet_breathers.continuation.point import BranchPoint
from floquet_breathers.model.params import LatticeParams
from floquet_breathers.orbits import (
    Breather,
    BreatherProblem,
    SeedError,
    ShootingResult,
    SolverStatus,
    TravelingBreather,
    TravelingProblem,
    find_breather,
    find_traveling_breather,
    newton_shooting,
)
from floquet_breathers.orbits.breather import Follow
from floquet_breathers.orbits.identity import PARTICIPATION_JUMP, amplitudes, participation
from floquet_breathers.orbits.protocol import OrbitContext
from floquet_breathers.orbits.shooting import (
    resolve_form,
    shooting_residual,
    split_unknowns,
    steps_per_period,
)
from floquet_breathers.orbits.shooting import unknowns as shooting_unknowns
from floquet_breathers.orbits.traveling import traveling_residual
from floquet_breathers.stability import FloquetSpectrum, floquet_spectrum

#: Parameters whose change breaks the time-reversal symmetry of the lattice.
SYMMETRY_BREAKING = ("h", "phi")
#: Core amplitude (in units of d0) below which a traveling breather is nearly linear.
NEARLY_LINEAR = 0.05


@dataclass(frozen=True)
class Correction:
    """A corrector's outcome: the Newton result, the orbit object when the family builds
    one (traveling), and the free directions to pass on to the next step."""

    result: ShootingResult
    orbit: Any = None
    null_vectors: np.ndarray | None = None


class OrbitFamily(Protocol):
    """The interface the engine uses (module docstring)."""

    kind: str

    def start(self, problem: Any, parameter: str, options: ContinuationOptions,
              seed: Any) -> tuple[str, str | None, Correction | None, str]: ...

    def correct(self, problem: Any, guess: tuple[np.ndarray, np.ndarray], form: str,
                options: ContinuationOptions, anchor: Any) -> Correction: ...

    def refusal(self, problem: Any, previous: Any, correction: Correction,
                options: ContinuationOptions) -> tuple[str, str] | None: ...

    def stop_before(self, problem: Any, options: ContinuationOptions) -> str | None: ...

    def point(self, problem: Any, value: float, correction: Correction, step: float,
              symmetry: str | None, options: ContinuationOptions, start: float) -> Any: ...

    def orbit(self, problem: Any, point: Any, form: str, scheme: str) -> Any: ...

    def spectrum(self, problem: Any, point: Any, symmetry: str | None,
                 scheme: str) -> FloquetSpectrum: ...

    def to_dict(self, problem: Any) -> dict[str, Any]: ...

    def from_dict(self, params: LatticeParams, data: dict[str, Any]) -> Any: ...

    def label(self, problem: Any) -> str: ...

    def unknowns(self, problem: Any, u0: np.ndarray, p0: np.ndarray,
                 form: str) -> np.ndarray: ...

    def state(self, problem: Any, x: np.ndarray, form: str
              ) -> tuple[np.ndarray, np.ndarray]: ...

    def residual(self, problem: Any, x: np.ndarray, form: str, n_steps: int, jacobian: bool,
                 scheme: str) -> tuple[np.ndarray, np.ndarray | None]: ...

    def steps(self, problem: Any, options: ContinuationOptions) -> int: ...


def _branch_point(result: ShootingResult, value: float, step: float, status: str,
                  background: float, *, wb: float, Omega: float, period: float,  # noqa: N803
                  **extra: Any):
    """The :class:`.point.BranchPoint` of a corrected state (spectrum added later)."""
    return BranchPoint(value=float(value), wb=wb, Omega=Omega, period=period,
                       n_steps=int(result.n_steps), u0=np.array(result.u0, float),
                       p0=np.array(result.p0, float), iterations=int(result.iterations),
                       jacobian_evaluations=int(result.jacobian_evaluations),
                       residual=float(result.residual),
                       periodicity_error=float(result.periodicity_error), status=status,
                       step=float(step), background=float(background), **extra)


def _with_spectrum(point: Any, spec: FloquetSpectrum, problem: Any = None,
                   options: ContinuationOptions | None = None) -> Any:
    point = replace(point, multipliers=np.asarray(spec.multipliers),
                    krein=np.asarray(spec.krein, int), mu=np.asarray(spec.mu, complex),
                    stability=spec.stability, max_abs=float(spec.max_abs),
                    tolerance=float(spec.tolerance), spectrum_message=spec.message,
                    resolution=float(spec.resolution))
    if options is not None and options.events and problem is not None:
        point = replace(point, internal_angles=internal_angles(spec))
    return point


# -- stationary breathers ----------------------------------------------------------------------
def point_spectrum(problem: BreatherProblem, u0: np.ndarray, p0: np.ndarray, n_steps: int,
                   symmetry: str | None, scheme: str, method: str = "dense",
                   n_multipliers: int = 20) -> FloquetSpectrum:
    """Floquet spectrum of the orbit ``(u0, p0)`` of ``problem`` on its own time grid.

    ``symmetry`` (the family, for orbits found with the reduced symmetric form) selects
    the half-period reduction and the verdict on ``mu``; ``method`` and ``n_multipliers``
    are those of :func:`~floquet_breathers.stability.floquet_spectrum` (dense by default:
    the events' test functions need every multiplier).
    """
    return floquet_spectrum(problem.params, u0, p0, 0.0, problem.period, int(n_steps),
                            symmetry=symmetry, scheme=scheme, center=problem.center_site,
                            method=method, n_multipliers=n_multipliers)


def spectrum_method_of(options: ContinuationOptions) -> str:
    """The method of the points' spectra: the option, dense when events that read the
    spectrum are located."""
    return "dense" if options.spectral_events else options.spectrum_method


#: The path-follower in kappa of a branch's first point, registered by
#: :mod:`.kappa_path` when the package is imported (:func:`register_first_point_follower`).
#: That follower runs the engine, which imports this module, so this module cannot import
#: it: the dependency is inverted.  Empty (natural continuation, orbits' default) only
#: when this module is used without its package.
FIRST_POINT_FOLLOWER: dict[str, Follow] = {}


def register_first_point_follower(follow: Follow) -> None:
    """Make ``follow`` (:data:`floquet_breathers.orbits.breather.Follow`) the follower in
    kappa of every branch's first point."""
    FIRST_POINT_FOLLOWER["kappa"] = follow


def dissipative_refusal(problem: BreatherProblem, previous: Any, result: ShootingResult,
                        options: ContinuationOptions) -> tuple[str, str] | None:
    """The acceptance checks of a damped or driven orbit.

    The drive fixes the phase, which turns by up to ``pi`` through a resonance, so the
    coded sites' signs are not checked, and the far sites carry the low response, not a
    phonon tail, so the background is not either; what is kept: a finite converged orbit
    (not the zero state of an undriven one), the largest amplitude on a site of the
    coding's highest branch when the coding is not uniform, no jump of the coded
    amplitudes by more than ``max_jump`` and no jump of the participation number.
    """
    before = amplitudes(problem, previous.u0, previous.p0)
    after = amplitudes(problem, result.u0, result.p0)
    if not np.all(np.isfinite(after)):
        return "failed", "the orbit blew up (non-finite state)"
    scale = float(np.max(before))
    if not problem.params.is_driven and float(np.max(after)) < 1e-6 * scale:
        return "vanished", (f"Newton went to the zero state (max amplitude "
                            f"{float(np.max(after)):.1e}): the response has died out")
    if not result.status.converged:
        return "failed", f"Newton failed: {result.status.reason}"
    coded = problem.coded_sites
    top = _top_sites(problem)
    if top is not None and int(np.argmax(after)) not in top:
        return "coding", (f"the largest amplitude moved to site {int(np.argmax(after))}, "
                          f"off the sites {sorted(top)} of the coding's highest branch")
    return _jumped(before, after, coded, scale, options) or _widened(before, after)


def _jumped(before: np.ndarray, after: np.ndarray, coded: np.ndarray, scale: float,
            options: ContinuationOptions) -> tuple[str, str] | None:
    """The coded amplitudes changed by more than ``max_jump`` of ``scale`` in one step."""
    jump = float(np.max(np.abs(after[coded] - before[coded]))) / max(scale, 1e-300)
    if jump > options.max_jump:
        return "coding", (f"the coded amplitudes changed by {jump:.2f} of their size in one "
                          f"step (limit {options.max_jump}): Newton jumped to another orbit")
    return None


def _widened(before: np.ndarray, after: np.ndarray) -> tuple[str, str] | None:
    """The participation number jumped (Newton went to a wider orbit)."""
    p_before, p_after = participation(before), participation(after)
    if p_after > (1.0 + PARTICIPATION_JUMP) * p_before:
        return "coding", (f"the participation number jumped from {p_before:.3g} to "
                          f"{p_after:.3g} in one step: Newton jumped to a wider orbit")
    return None


def _top_sites(problem: BreatherProblem) -> set[int] | None:
    """Sites that must keep the largest amplitude (None: a uniform coding, any site)."""
    if problem.branches is None:
        signs = problem.site_signs
        return None if np.all(signs != 0) else set(problem.coded_sites.tolist())
    branches = problem.site_branches
    if len(set(branches)) == 1:
        return None
    ranks = [_branch_rank(b) for b in branches]
    return {i for i, r in enumerate(ranks) if r == max(ranks)}


def _branch_rank(branch: str) -> int:
    """Size order of a site's branch: ``L`` < ``M`` < ``H`` for the additive drive's
    responses, ``0`` < ``p1``, ``p2`` ... < ``P`` = ``-P`` (the half-period shift, the same
    amplitude) for the parametric ones."""
    name = branch.lstrip("-")
    if name in ("L", "0"):
        return 0
    return 2 if name in ("H", "P") else 1


class BreatherFamily:
    """Stationary breathers: Newton shooting (reduced symmetric or full form)."""

    kind = "Breather"

    def start(self, problem: BreatherProblem, parameter: str, options: ContinuationOptions,
              seed: Any) -> tuple[str, str | None, Correction | None, str]:
        origin = {"wb": problem.wb, "Omega": problem.Omega}.get(
            parameter, getattr(problem.params, parameter, math.nan))
        form = options.form
        if parameter in SYMMETRY_BREAKING:
            # away from h = 0, phi in {0, pi} the reversor is lost: only the full form applies
            if form == "reduced":
                raise ContinuationError(
                    f"continuing in {parameter} leaves the time-reversible lattices (h = 0, phi "
                    "= 0 or pi), so the reduced symmetric form cannot follow it; use "
                    "form='full'")
            form = "full"
        form = resolve_form(problem, form)
        symmetry = problem.family if form == "reduced" else None
        # the first point proves its family, path-following in kappa when it must
        try:
            found = find_breather(problem, seed=seed, form=form, options=options.shooting,
                                  follow=FIRST_POINT_FOLLOWER.get("kappa"))
        except SeedError as exc:  # no anticontinuous orbit at this wb: an outcome, not bad input
            return form, symmetry, None, (f"no breather at the start {parameter} = "
                                          f"{origin:.8g}: {exc}")
        if not found.converged:
            return form, symmetry, None, (f"no breather at the start {parameter} = "
                                          f"{origin:.8g}: {found.status}")
        result = ShootingResult(found.u0, found.p0, found.status, found.form, found.n_steps,
                                found.iterations, 0, found.residual, found.residual_history,
                                found.sigma_min, found.periodicity_error)
        return form, symmetry, Correction(result), ""

    def correct(self, problem: BreatherProblem, guess: tuple[np.ndarray, np.ndarray], form: str,
                options: ContinuationOptions, anchor: Any) -> Correction:
        return Correction(newton_shooting(problem, *guess, form=form, options=options.shooting))

    def refusal(self, problem: BreatherProblem, previous: Any, correction: Correction,
                options: ContinuationOptions) -> tuple[str, str] | None:
        if not problem.params.is_hamiltonian:
            return dissipative_refusal(problem, previous, correction.result, options)
        result = correction.result
        before = amplitudes(problem, previous.u0, previous.p0)
        after = amplitudes(problem, result.u0, result.p0)
        if not np.all(np.isfinite(after)):
            return "failed", "the orbit blew up (non-finite state)"
        scale = float(np.max(before))
        if float(np.max(after)) < 1e-6 * scale:
            return "vanished", (f"Newton went to the trivial orbit (max amplitude "
                                f"{float(np.max(after)):.1e}): the breather has shrunk to zero")
        if not result.status.converged:
            return "failed", f"Newton failed: {result.status.reason}"
        coded = problem.coded_sites
        signs_before = np.sign(previous.u0[coded] + previous.p0[coded] / problem.wb)
        signs_after = np.sign(result.u0[coded] + result.p0[coded] / problem.wb)
        if not problem.is_reversible:
            # h or phi off the reversible values moves the orbit's phase at t = 0 (with
            # h = 0 a change of phi is a time shift): compare the pattern of the signs
            signs_before = signs_before * signs_before[0]
            signs_after = signs_after * signs_after[0]
        if np.any(signs_before != signs_after):
            return "coding", "a coded site changed sign"
        if int(np.argmax(after)) not in set(coded.tolist()):
            return "coding", (f"the largest amplitude moved to site {int(np.argmax(after))}, "
                              f"off the coded sites {coded.tolist()}")
        jumped = _jumped(before, after, coded, scale, options)
        if jumped is not None:
            return jumped
        background = Breather(problem, result.u0, result.p0, result.status).background().relative
        if background > options.max_background:
            return "delocalized", (f"far-site amplitude {background:.2g} of the core (limit "
                                   f"{options.max_background}): the orbit is no longer localized")
        return _widened(before, after)

    def stop_before(self, problem: BreatherProblem, options: ContinuationOptions) -> str | None:
        mode = options.stop_at_band
        hits = []
        if mode in ("band", "any") and problem.in_band:
            hits.append("wb inside the phonon band")
        if mode in ("replica", "any") and problem.in_replica:
            hits += [r.describe() for r in problem.resonances if not (r.m == 0 and r.sign == 1)]
        if not hits:
            return None
        return f"stop_at_band={mode!r}: wb = {problem.wb:.8g} enters: " + "; ".join(hits)

    def point(self, problem: BreatherProblem, value: float, correction: Correction,
              step: float, symmetry: str | None, options: ContinuationOptions,
              start: float) -> Any:
        result = correction.result
        breather = Breather(problem, result.u0, result.p0, result.status, "shooting",
                            result.form, result.n_steps, result.iterations, result.residual)
        flags = [r.describe() for r in problem.resonances]
        status = result.status.reason + "".join(f"; {f}" for f in flags)
        point = _branch_point(result, value, step, status, breather.background().relative,
                              wb=problem.wb, Omega=problem.Omega, period=problem.period,
                              in_band=problem.in_band, in_replica=problem.in_replica,
                              context=OrbitContext(problem.params, options.shooting.scheme,
                                                   symmetry, problem.center_site))
        if options.spectrum:
            point = _with_spectrum(point, point_spectrum(
                problem, point.u0, point.p0, point.n_steps, symmetry, options.shooting.scheme,
                spectrum_method_of(options), options.multipliers), problem, options)
        return replace(point, wall_time=time.perf_counter() - start)

    def orbit(self, problem: BreatherProblem, point: Any, form: str, scheme: str) -> Breather:
        return Breather(problem, np.array(point.u0), np.array(point.p0),
                        SolverStatus(True, point.status), "shooting", form, int(point.n_steps),
                        int(point.iterations), float(point.residual), np.array([point.residual]),
                        math.nan, float(point.periodicity_error), (), scheme)

    def spectrum(self, problem: BreatherProblem, point: Any, symmetry: str | None,
                 scheme: str) -> FloquetSpectrum:
        return point_spectrum(problem, point.u0, point.p0, point.n_steps, symmetry, scheme)

    def to_dict(self, problem: BreatherProblem) -> dict[str, Any]:
        return problem.to_dict()

    def from_dict(self, params: LatticeParams, data: dict[str, Any]) -> BreatherProblem:
        data = dict(data)
        coding = data["coding"]
        data["coding"] = json.loads(coding) if isinstance(coding, str) else list(coding)
        return BreatherProblem.from_dict(params.with_(Omega=0.0), data)

    def label(self, problem: BreatherProblem) -> str:
        return f"{problem.mode}, {problem.family}, wb/Omega = {problem.ratio}"

    def unknowns(self, problem: BreatherProblem, u0: np.ndarray, p0: np.ndarray,
                 form: str) -> np.ndarray:
        return shooting_unknowns(problem, np.asarray(u0, float), np.asarray(p0, float), form)

    def state(self, problem: BreatherProblem, x: np.ndarray, form: str
              ) -> tuple[np.ndarray, np.ndarray]:
        return split_unknowns(problem, np.asarray(x, float), form)

    def residual(self, problem: BreatherProblem, x: np.ndarray, form: str, n_steps: int,
                 jacobian: bool, scheme: str) -> tuple[np.ndarray, np.ndarray | None]:
        return shooting_residual(problem, x, form, n_steps, jacobian, scheme)

    def steps(self, problem: BreatherProblem, options: ContinuationOptions) -> int:
        return steps_per_period(problem, options.shooting)


# -- traveling breathers -----------------------------------------------------------------------
def traveling_spectrum(orbit: TravelingBreather, scheme: str | None = None) -> FloquetSpectrum:
    """Floquet spectrum of ``S_s M`` over ``T_F`` on the orbit's own grid (reusing the
    solver's last Newton matrix when the orbit carries it and the scheme is the same)."""
    scheme = scheme or orbit.scheme
    reuse = orbit.operator.size and scheme == orbit.scheme
    return floquet_spectrum(orbit.params, orbit.u0, orbit.p0, 0.0, orbit.T_F, orbit.n_steps,
                            scheme=scheme, center=orbit.center_site, shift=orbit.step,
                            operator=orbit.operator if reuse else None)


class TravelingFamily:
    """Traveling breathers: the shifted residual with the previous point's free directions
    as phase conditions (so the orbit does not slide along its time-shift / translation
    family between points), Floquet operator ``S_s M``."""

    kind = "TravelingBreather"

    def start(self, problem: TravelingProblem, parameter: str, options: ContinuationOptions,
              seed: Any) -> tuple[str, str | None, Correction | None, str]:
        origin = getattr(problem, parameter) if parameter in ("T_F", "V_b") else getattr(
            problem.params, parameter)
        found = find_traveling_breather(problem, seed="kick" if seed is None else seed,
                                        options=options.shooting)
        if not found.converged:
            return "shifted", None, None, (f"no traveling breather at the start {parameter} = "
                                           f"{origin:.8g}: {found.status}")
        return "shifted", None, self._correction(found), ""

    @staticmethod
    def _correction(orbit: TravelingBreather) -> Correction:
        result = ShootingResult(orbit.u0, orbit.p0, orbit.status, "shifted", orbit.n_steps,
                                orbit.iterations, orbit.jacobian_evaluations, orbit.residual,
                                orbit.residual_history,
                                float(orbit.singular_values[0]) if orbit.singular_values.size
                                else math.nan, orbit.shift_periodicity_error)
        return Correction(result, orbit, orbit.null_vectors)

    def correct(self, problem: TravelingProblem, guess: tuple[np.ndarray, np.ndarray],
                form: str, options: ContinuationOptions, anchor: Any) -> Correction:
        null = getattr(anchor, "null_vectors", None)
        guess_x = np.concatenate(guess)
        found = find_traveling_breather(
            problem, seed=guess, options=options.shooting,
            constraints=null if null is not None and null.size else None, anchor=guess_x)
        return self._correction(found)

    def refusal(self, problem: TravelingProblem, previous: Any, correction: Correction,
                options: ContinuationOptions) -> tuple[str, str] | None:
        orbit: TravelingBreather = correction.orbit
        if not (np.all(np.isfinite(orbit.u0)) and np.all(np.isfinite(orbit.p0))):
            return "failed", "the orbit blew up (non-finite state)"
        before = float(np.max(np.hypot(previous.u0, previous.p0)))
        after = float(np.max(np.hypot(orbit.u0, orbit.p0)))
        if after < 1e-6 * before:
            return "vanished", (f"Newton went to the trivial orbit (max amplitude {after:.1e}): "
                                "the breather has shrunk to zero")
        if not orbit.converged:
            return "failed", f"Newton failed: {orbit.status.reason}"
        jump = abs(orbit.core_amplitude - previous.core_amplitude) / max(
            previous.core_amplitude, 1e-300)
        if jump > options.max_jump and orbit.core_amplitude < min(
                previous.core_amplitude, NEARLY_LINEAR * problem.params.d0):
            return "vanished", (f"the core amplitude falls from {previous.core_amplitude:.3g} "
                                f"to {orbit.core_amplitude:.3g} (nearly linear): the family "
                                "ends on a linear mode")
        if jump > options.max_jump:
            return "coding", (f"the core amplitude changed by {jump:.2f} of its size in one "
                              f"step (limit {options.max_jump}): Newton jumped to another orbit")
        if orbit.wing_relative > options.max_background:
            return "delocalized", (f"wing amplitude {orbit.wing_relative:.2g} of the core "
                                   f"(limit {options.max_background}): the orbit is no longer "
                                   "localized")
        return None

    def stop_before(self, problem: TravelingProblem, options: ContinuationOptions) -> str | None:
        return None

    def point(self, problem: TravelingProblem, value: float, correction: Correction,
              step: float, symmetry: str | None, options: ContinuationOptions,
              start: float) -> Any:
        orbit: TravelingBreather = correction.orbit
        sigma = orbit.singular_values
        status = orbit.status.reason + (
            f"; {orbit.near_null} near-null, next singular value "
            f"{float(sigma[orbit.near_null]):.2e}" if sigma.size > orbit.near_null else "")
        point = _branch_point(correction.result, value, step, status, orbit.wing_relative,
                              wb=problem.omega_i, Omega=problem.Omega, period=problem.T_F,
                              core_amplitude=float(orbit.core_amplitude),
                              singular_values=np.asarray(sigma, float),
                              null_vectors=np.asarray(orbit.null_vectors, float),
                              context=OrbitContext(problem.params, options.shooting.scheme,
                                                   None, orbit.center_site, problem.step))
        if options.spectrum:
            point = _with_spectrum(point, traveling_spectrum(orbit, options.shooting.scheme),
                                   problem, options)
        return replace(point, wall_time=time.perf_counter() - start)

    def orbit(self, problem: TravelingProblem, point: Any, form: str,
              scheme: str) -> TravelingBreather:
        from floquet_breathers.orbits.traveling import motion_of

        motion = motion_of(problem, point.u0, point.p0, int(point.n_steps), scheme)
        return TravelingBreather(
            problem, np.array(point.u0), np.array(point.p0), SolverStatus(True, point.status),
            int(point.n_steps), int(point.iterations), int(point.jacobian_evaluations),
            float(point.residual), np.array([point.residual]),
            np.asarray(point.singular_values, float), int(np.asarray(point.null_vectors).shape[0])
            if np.asarray(point.null_vectors).size else 0,
            np.asarray(point.null_vectors, float), {}, float(point.periodicity_error),
            motion.core_amplitude, motion.wing_amplitude, motion.wing_relative,
            motion.participation, motion.displacement, scheme=scheme)

    def spectrum(self, problem: TravelingProblem, point: Any, symmetry: str | None,
                 scheme: str) -> FloquetSpectrum:
        return floquet_spectrum(problem.params, point.u0, point.p0, 0.0, problem.T_F,
                                int(point.n_steps), scheme=scheme, shift=problem.step)

    def to_dict(self, problem: TravelingProblem) -> dict[str, Any]:
        return problem.to_dict()

    def from_dict(self, params: LatticeParams, data: dict[str, Any]) -> TravelingProblem:
        return TravelingProblem.from_dict(params, data)

    def label(self, problem: TravelingProblem) -> str:
        return (f"traveling s = {problem.step}, m_b = {problem.m_b}, m_m = {problem.m_m}, "
                f"{problem.setting}")

    def unknowns(self, problem: TravelingProblem, u0: np.ndarray, p0: np.ndarray,
                 form: str) -> np.ndarray:
        return np.concatenate([np.asarray(u0, float), np.asarray(p0, float)])

    def state(self, problem: TravelingProblem, x: np.ndarray, form: str
              ) -> tuple[np.ndarray, np.ndarray]:
        n = problem.params.N
        return np.array(x[:n], float), np.array(x[n:], float)

    def residual(self, problem: TravelingProblem, x: np.ndarray, form: str, n_steps: int,
                 jacobian: bool, scheme: str) -> tuple[np.ndarray, np.ndarray | None]:
        return traveling_residual(problem, x, n_steps, jacobian, scheme)

    def steps(self, problem: TravelingProblem, options: ContinuationOptions) -> int:
        return steps_per_period(problem, options.shooting)


FAMILIES: dict[str, OrbitFamily] = {"Breather": BreatherFamily(),
                                    "TravelingBreather": TravelingFamily()}


def family_of(problem: Any) -> OrbitFamily:
    """The family handling ``problem`` (:class:`ContinuationError` for other objects)."""
    if isinstance(problem, TravelingProblem):
        return FAMILIES["TravelingBreather"]
    if isinstance(problem, BreatherProblem):
        return FAMILIES["Breather"]
    raise ContinuationError(f"cannot continue a {type(problem).__name__}; pass a BreatherProblem "
                            "or a TravelingProblem")


def family_by_kind(kind: str) -> OrbitFamily:
    """The family stored under ``kind`` in a branch file."""
    try:
        return FAMILIES[kind]
    except KeyError:
        raise ContinuationError(f"unknown problem kind {kind!r} in the branch file; known: "
                                f"{', '.join(FAMILIES)}") from None


def problem_attrs(problem: Any) -> dict[str, Any]:
    """The ``problem_*`` attributes of a result file holding ``problem`` (read back by
    :func:`problem_from_attrs`)."""
    family = family_of(problem)
    out = {f"problem_{k}": v for k, v in family.to_dict(problem).items()}
    out["problem_kind"] = family.kind
    return out


def problem_from_attrs(params: LatticeParams, attrs: dict[str, Any]) -> Any:
    """The problem stored in a result file's ``problem_*`` attributes (``problem_kind`` names
    its family; files without it hold stationary breathers)."""
    family = family_by_kind(str(attrs.get("problem_kind", "Breather")))
    fields = {k[len("problem_"):]: v for k, v in attrs.items() if k.startswith("problem_")
              and k != "problem_kind"}
    return family.from_dict(params, fields)


__all__ = ["FAMILIES", "SYMMETRY_BREAKING", "BreatherFamily", "Correction", "OrbitFamily",
           "TravelingFamily", "family_by_kind", "family_of", "point_spectrum", "problem_attrs",
           "problem_from_attrs", "traveling_spectrum"]
