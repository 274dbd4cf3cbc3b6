"""Floquet spectrum of a T-periodic orbit: :func:`floquet_spectrum`.

For a periodic orbit ``x(t) = (u(t), p(t))`` of period ``T`` (a whole number of
modulation periods, paper Sec. 4.D) the monodromy matrix is the Jacobian of the
flow over one period,

.. math::

    M = \\frac{\\partial x(t_0 + T)}{\\partial x(t_0)}, \\qquad
    \\dot X = \\begin{pmatrix} 0 & I \\\\ \\partial F/\\partial u & 0 \\end{pmatrix} X,
    \\quad X(t_0) = I ,

computed as the exact tangent map of the symplectic splitting scheme
(:func:`floquet_breathers.integrators.monodromy`).  Its eigenvalues are the Floquet
multipliers.  With ``extended=True`` the autonomous system of paper Sec. 4.E is used:
coordinates ``(u, t)``, momenta ``(p, E)`` with ``E = E_0 - H`` and ``K = H + E``;
its multipliers are those of the non-autonomous system plus a double +1.

For time-reversible orbits (``symmetry="in"`` or ``"quad"``) only the half period is
integrated and the verdict is made on ``mu`` (:mod:`floquet_breathers.stability.reversible`).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from floquet_breathers.integrators import (
    DEFAULT_SCHEME,
    evolve,
    get_scheme,
    monodromy,
    propagate_tangent,
    resolved_steps,
    symplecticity_error,
)
from floquet_breathers.model.params import LatticeParams, require_params
from floquet_breathers.orbits.protocol import OrbitContext, PeriodicOrbit, StateOrbit
from floquet_breathers.stability.classify import (
    classify_mu,
    classify_multipliers,
    group_multipliers,
    pairing_error,
)
from floquet_breathers.stability.dissipative import (
    as_stability_verdict,
    dissipative_verdict,
    pairing_radius,
)
from floquet_breathers.stability.krein import krein_signatures
from floquet_breathers.stability.krylov import krylov_spectrum
from floquet_breathers.stability.localization import localization, orbit_center
from floquet_breathers.stability.methods import (
    Dense,
    Given,
    Krylov,
    SpectrumMethod,
    resolve_method,
)
from floquet_breathers.stability.precision import (
    SAFETY,
    eigen_decomposition,
    matrix_error_estimate,
)
from floquet_breathers.stability.reversible import (
    check_reversible,
    full_period_monodromy,
    half_period_residual,
    mu_matrix,
    normalize_symmetry,
)
from floquet_breathers.stability.spectrum import FloquetSpectrum

#: Largest time step of the default step count.
DEFAULT_MAX_DT = 0.05
#: Periodicity defect above which the result carries a warning.
RESIDUAL_WARNING = 1e-8
#: Uncertainty of |lambda| - 1 below which a pair at +-1 counts as resolved.
RESOLVED_LEVEL = 1e-9


def unresolved_pair_bound(lam: np.ndarray, thresholds: np.ndarray, mu: np.ndarray,
                          mu_thresholds: np.ndarray, excluded: np.ndarray) -> float:
    """Bound on ``|lambda| - 1`` of multipliers within their own uncertainty of +1 or -1.

    On the circle near +-1 a pair can be a double multiplier or a Jordan block, and its
    ``|lambda| - 1`` is then known only to that uncertainty (``thresholds``; for the
    reversible reduction ``sqrt(2 tol_mu)`` from ``|mu| <= tol_mu`` or
    ``|mu + 2| <= tol_mu``).  Returns 0 when no such pair is less well known than
    :data:`RESOLVED_LEVEL`; ``excluded`` (the extended system's structural +1 pair) is
    skipped.
    """
    if mu.size:
        near = (np.abs(mu) <= mu_thresholds) | (np.abs(mu + 2.0) <= mu_thresholds)
        bounds = np.sqrt(2.0 * mu_thresholds[near])
    else:
        keep = np.ones(lam.size, dtype=bool)
        keep[excluded] = False
        near = keep & ((np.abs(lam - 1.0) <= thresholds) | (np.abs(lam + 1.0) <= thresholds))
        bounds = thresholds[near]
    bound = float(bounds.max(initial=0.0))
    return bound if bound > RESOLVED_LEVEL else 0.0


def default_steps(period: float, max_dt: float = DEFAULT_MAX_DT,
                  params: LatticeParams | None = None) -> int:
    """Smallest even number of steps with ``dt = period / n <= max_dt`` (and, given the
    lattice, enough steps per modulation period and fastest mode:
    :func:`floquet_breathers.integrators.resolved_steps`)."""
    if params is not None:
        return max(2, resolved_steps(params, period, max_dt, even=True,
                                     what="the monodromy period"))
    return 2 * max(1, math.ceil(period / (2.0 * max_dt)))


def whole_modulation_periods(params: LatticeParams, period: float, tol: float = 1e-9,
                             shift: int = 0) -> bool:
    """True when the modulation repeats after ``period`` and a shift by ``shift`` sites.

    Stationary orbits (``shift = 0``): ``period`` is a whole number (>= 1) of modulation
    periods (or Omega = 0).  Traveling ones: Lemma 1, ``(Omega T - h s) / (2 pi)`` is an
    integer, and ``h = 2 pi j / N`` so that the modulation is single-valued on the ring.
    """
    if not params.is_modulated or (params.Omega == 0.0 and shift == 0):
        return True
    if shift == 0:
        cycles = period * params.Omega / (2 * math.pi)
        return round(cycles) >= 1 and abs(cycles - round(cycles)) <= tol * max(1.0, cycles)
    j = params.h * params.N / (2 * math.pi)
    cycles = (period * params.Omega - params.h * shift) / (2 * math.pi)
    return (abs(j - round(j)) <= 1e-6 * max(1.0, abs(j))
            and abs(cycles - round(cycles)) <= tol * max(1.0, abs(cycles)))


def _validate(params: LatticeParams, t0: float, period: float, n_steps: int | None,
              symmetry: str | None, shift: int = 0) -> int:
    require_params(params)
    if not (isinstance(period, int | float | np.floating) and math.isfinite(period)
            and period > 0):
        raise ValueError(f"period must be a positive finite number, got {period!r}")
    if not math.isfinite(t0):
        raise ValueError(f"t0 must be finite, got {t0!r}")
    if isinstance(shift, bool) or not isinstance(shift, int | np.integer):
        raise ValueError(f"shift must be an integer number of sites, got {shift!r}")
    if shift != 0 and symmetry is not None:
        raise ValueError(f"symmetry={symmetry!r} (the half-period reduction of reversible "
                         "stationary orbits) does not apply to a traveling orbit (shift "
                         f"{shift}); leave symmetry=None")
    if shift != 0 and not whole_modulation_periods(params, period, shift=shift):
        r = (params.h * shift - params.Omega * period) / (2 * math.pi)
        raise ValueError(
            f"the modulation does not repeat after T = {period:.10g} and a shift by {shift} "
            f"sites: a traveling orbit needs h = 2 pi j/N (here h N/(2 pi) = "
            f"{params.h * params.N / (2 * math.pi):.6g}) and Lemma 1, h s - Omega T = 2 pi r "
            f"with integer r (here r = {r:.6g})"
            "; use the fundamental time T_F of the TravelingProblem")
    if shift == 0 and not whole_modulation_periods(params, period):
        cycles = period * params.Omega / (2 * math.pi)
        raise ValueError(
            f"period T = {period:.10g} is {cycles:.10g} modulation periods 2 pi/Omega; the "
            "monodromy is only defined over a whole number of them: use the common period "
            "T = m_b T_b = m_m T_m of the frequency ratio")
    if n_steps is None:
        return default_steps(period, params=params)
    if not (isinstance(n_steps, int | np.integer) and n_steps >= 1):
        raise ValueError(f"n_steps must be a positive integer, got {n_steps!r}")
    if symmetry is not None and n_steps % 2:
        raise ValueError(f"n_steps = {n_steps} must be even with symmetry={symmetry!r} so the "
                         "half period is a whole number of steps")
    return int(n_steps)


def _mu_spectrum(half_map: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Eigenvalues of ``2 B^T C`` and their thresholds from the precision of ``M_h``."""
    half = half_map.shape[0] // 2
    delta = matrix_error_estimate(half_map, symplecticity_error(half_map))
    b_norm = float(np.linalg.norm(half_map[:half, half:], 2))
    c_norm = float(np.linalg.norm(half_map[half:, :half], 2))
    # d(2 B^T C) = 2 (dB^T C + B^T dC), plus the round-off of the product itself.
    p_error = 2.0 * delta * (b_norm + c_norm) + 2.0 * half * np.finfo(float).eps * b_norm * c_norm
    decomposition = eigen_decomposition(mu_matrix(half_map), max(p_error, np.finfo(float).tiny))
    return decomposition.values, decomposition.thresholds


def shifted_operator(matrix: np.ndarray, n_sites: int, shift: int) -> np.ndarray:
    """``S_s M``: rows of the site coordinates and momenta shifted, ``(S_s y)_n = y_{n+s}``.

    For the extended system (``2N + 2`` rows ``u, t, p, E``) the ``t`` and ``E`` rows stay.
    ``S_s`` is a permutation acting alike on ``u`` and ``p``, hence symplectic.
    """
    if shift == 0:
        return matrix
    out = matrix.copy()
    offset = 1 if matrix.shape[0] == 2 * n_sites + 2 else 0
    for start in (0, n_sites + offset):
        out[start:start + n_sites] = np.roll(matrix[start:start + n_sites], -shift, axis=0)
    return out


def _monodromy_matrices(params: LatticeParams, u0: np.ndarray, p0: np.ndarray, t0: float,
                        period: float, n_steps: int, symmetry: str | None, extended: bool,
                        scheme: str, shift: int = 0
                        ) -> tuple[np.ndarray, np.ndarray | None, float]:
    """``(M, M_h or None, periodicity residual)``.

    With a symmetry: the half-period map ``M_h`` (non-extended block), and ``M`` either
    as ``R M_h^{-1} R M_h`` or, for the extended system, by continuing the extended
    tangent over the second half.  The residual is then the distance of ``x(T/2)`` from
    the fixed set, otherwise ``max |S_s x(T) - x(0)|`` (``S_s`` the identity for a
    stationary orbit) and ``M`` is the Floquet operator ``S_s M``.
    """
    n = params.N
    if symmetry is None:
        matrix, u_end, p_end = monodromy(params, u0, p0, t0, period, n_steps,
                                         extended=extended, scheme=scheme)
        if shift:
            matrix = shifted_operator(matrix, n, shift)
            u_end, p_end = np.roll(u_end, -shift), np.roll(p_end, -shift)
        residual = float(max(np.max(np.abs(u_end - u0)), np.max(np.abs(p_end - p0))))
        return matrix, None, residual
    half = n_steps // 2
    half_map, u_half, p_half = monodromy(params, u0, p0, t0, period / 2, half,
                                         extended=extended, scheme=scheme)
    if extended:
        _, _, _, matrix = propagate_tangent(params, u_half, p_half, t0 + period / 2, period / 2,
                                            half, tangent=half_map, extended=True,
                                            scheme=scheme)
        # (u, p) rows and columns of the extended map are the non-autonomous map.
        sites = np.r_[0:n, n + 1:2 * n + 1]
        half_map = half_map[np.ix_(sites, sites)]
    else:
        matrix = full_period_monodromy(half_map, symmetry)
    return matrix, half_map, half_period_residual(u_half, p_half, symmetry)


def _most_localized(centre_weight: np.ndarray, participation: np.ndarray,
                    excluded: np.ndarray) -> int:
    """Index maximizing centre weight / participation, outside ``excluded`` (-1 if none).

    The extended system's +1 pair (phase and growth modes) is localized too but is not
    an internal mode, so it is excluded.
    """
    candidates = np.setdiff1d(np.arange(centre_weight.size), excluded)
    if candidates.size == 0:
        return -1
    p = participation[candidates]
    score = np.divide(centre_weight[candidates], p, out=np.zeros_like(p), where=p > 0)
    return int(candidates[np.argmax(score)])


#: Keywords of the raw-state form: the members of a PeriodicOrbit besides the state.
STATE_KEYWORDS = ("symmetry", "scheme", "center", "shift")
#: Older keywords of the string methods (``Given(operator)``, ``Krylov(k)`` now).
OLD_KEYWORDS = ("operator", "n_multipliers")


def floquet_spectrum(params: PeriodicOrbit | LatticeParams, u0: ArrayLike | None = None,
                     p0: ArrayLike | None = None, t0: float = 0.0,
                     period: float | None = None, n_steps: int | None = None, *,
                     method: SpectrumMethod | str = "auto", extended: bool = False,
                     localization_radius: int = 2, **state: Any) -> FloquetSpectrum:
    """Floquet multipliers, Krein signatures and stability of a T-periodic orbit.

    The monodromy ``M = d x(t0 + T) / d x(t0)`` (module docstring) or, for a traveling
    orbit of step ``s``, the Floquet operator ``S_s M`` with ``(S_s y)_n = y_{n+s}``; its
    eigenvalues are the multipliers.

    ``floquet_spectrum(orbit)`` takes any
    :class:`~floquet_breathers.orbits.protocol.PeriodicOrbit` (a
    :class:`~floquet_breathers.orbits.Breather`, a
    :class:`~floquet_breathers.orbits.TravelingBreather`, a
    :class:`~floquet_breathers.continuation.BranchPoint`): its state at ``t = 0``,
    period, time grid, scheme, reversor, centre and shift.  The raw-state form
    ``floquet_spectrum(params, u0, p0, t0, period, n_steps, symmetry=..., scheme=...,
    center=..., shift=...)`` gives them one by one.

    Parameters
    ----------
    params : PeriodicOrbit or LatticeParams
        The orbit, or the lattice of the raw-state form (the name is the raw form's, kept
        for callers passing it by keyword).
    u0, p0 : array of N floats
        Raw-state form: state of the periodic orbit at ``t0``.
    t0 : float
        Raw-state form: initial time (the modulation phase there matters; 0 for the
        paper's families and for every PeriodicOrbit).
    period : float
        Raw-state form: common period T, a whole number of modulation periods (for a
        traveling orbit its fundamental time ``T_F``).
    n_steps : int, optional
        Raw-state form: integration steps over T (default: even, dt <= 0.05; must be
        even with a symmetry).
    method : Dense(), Krylov(k), Given(operator) or {"auto", "dense", "krylov"}
        How the operator is obtained (:mod:`.methods`): ``Dense()`` the whole monodromy
        and all ``2N`` multipliers; ``Krylov(k)`` matrix-free (:mod:`.krylov`), the ``k``
        of largest modulus, those nearest +1 and -1 and the localized modes, for large
        lattices (the half-period reduction and the extended system are dense only);
        ``Given(operator)`` the ``2N x 2N`` operator already known (e.g. the solver's
        last Newton matrix): only the orbit is integrated (for its periodicity defect);
        not with a symmetry or ``extended``.  The strings: ``"dense"`` is ``Dense()`` (or
        ``Given(operator)`` with the older keyword ``operator=``), ``"krylov"`` is
        ``Krylov(n_multipliers)``, ``"auto"`` is Krylov above
        :data:`.krylov.AUTO_KRYLOV_SITES` sites unless ``extended`` or ``operator``.
    extended : bool
        Use the (2N+2)-dimensional extended autonomous system (paper Sec. 4.E).
    localization_radius : int
        Sites on each side of the centre counted in the centre weight.
    **state
        Raw-state form only, the other members of the orbit: ``symmetry`` (``"in"`` or
        ``"quad"``: the reversor of the in-phase, ``p(t0) = 0``, or in-quadrature,
        ``u(t0) = 0``, family; half-period monodromy and the verdict on ``mu``),
        ``scheme`` (``integrators.SCHEMES``, default :data:`DEFAULT_SCHEME`), ``center``
        (breather centre of the localization measure; default the site of largest
        ``u0^2 + p0^2``), ``shift`` (the step ``s`` of a traveling orbit,
        ``u(n + s, t0 + T) = u(n, t0)``; ``S_s`` is a permutation, so ``S_s M`` stays
        symplectic and everything else applies unchanged; 0: stationary).  Both forms
        also take the older ``operator=`` and ``n_multipliers=`` (default 20) of the
        string methods.  Keywords rather than parameters, so that the entry keeps ten
        parameters: they describe the orbit, which a PeriodicOrbit carries itself.

    Returns
    -------
    FloquetSpectrum
        ``message`` states the verdict, its resolution and any warning (e.g. an
        initial state that is not periodic).
    """
    unknown = sorted(set(state) - set(STATE_KEYWORDS) - set(OLD_KEYWORDS))
    if unknown:
        raise TypeError(f"floquet_spectrum() got unexpected keyword(s) {', '.join(unknown)}; "
                        f"it takes {', '.join(STATE_KEYWORDS + OLD_KEYWORDS)} besides its "
                        "parameters")
    operator, n_multipliers = state.pop("operator", None), state.pop("n_multipliers", None)
    orbit = params
    if isinstance(orbit, LatticeParams):
        if u0 is None or p0 is None or period is None:
            raise TypeError("floquet_spectrum(params, u0, p0, t0, period, ...) needs u0, p0 "
                            "and period (or pass a PeriodicOrbit alone)")
        context = OrbitContext(orbit, state.get("scheme", DEFAULT_SCHEME),
                               state.get("symmetry"), state.get("center"),
                               state.get("shift", 0))
        raw = StateOrbit(u0, p0, period, 0, context, t0)  # type: ignore[arg-type]
    elif isinstance(orbit, PeriodicOrbit):
        given = [name for name, value in (("u0", u0), ("p0", p0), ("period", period),
                                          ("n_steps", n_steps)) if value is not None]
        given += sorted(state) + (["t0"] if t0 != 0.0 else [])
        if given:
            raise TypeError(f"floquet_spectrum(orbit) takes the orbit from the breather (the "
                            f"PeriodicOrbit it is given); do not pass {', '.join(given)} "
                            "(call floquet_spectrum(params, u0, p0, t0, period, ...) for "
                            "another orbit)")
        raw, n_steps = StateOrbit.of(orbit), orbit.n_steps or None
    else:
        raise TypeError(f"floquet_spectrum takes a PeriodicOrbit (Breather, TravelingBreather, "
                        f"BranchPoint) or LatticeParams, got {type(orbit).__name__} (a "
                        "BranchPoint read from a file has no OrbitContext: give it one with "
                        "dataclasses.replace(point, context=OrbitContext(...)))")
    checked = _checked_orbit(raw, n_steps)
    chosen = resolve_method(method, checked.params.N, extended, operator, n_multipliers)
    if isinstance(chosen, Krylov):
        if checked.symmetry is not None:
            check_reversible(checked.params, checked.t0, checked.symmetry, checked.u0,
                             checked.p0)
        notes = [f"the {checked.symmetry} reversor's half-period reduction is dense only; "
                 "verdict from the multipliers"] if checked.symmetry is not None else None
        return krylov_spectrum(checked, chosen.k, localization_radius, notes=notes)
    return _dense_spectrum(checked, chosen, extended, localization_radius)


def _checked_orbit(orbit: StateOrbit, n_steps: int | None) -> StateOrbit:
    """The orbit with its arguments checked: arrays of ``N`` floats, a valid period, grid,
    scheme, reversor, centre and shift (``n_steps`` resolved to the default grid when
    ``None``)."""
    params = require_params(orbit.params)
    t0 = float(orbit.t0)
    symmetry = normalize_symmetry(orbit.symmetry)
    steps = _validate(params, t0, orbit.period, n_steps, symmetry, orbit.shift)
    get_scheme(orbit.scheme)
    u0 = np.asarray(orbit.u0, dtype=float).reshape(-1)
    p0 = np.asarray(orbit.p0, dtype=float).reshape(-1)
    n = params.N
    if u0.shape != (n,) or p0.shape != (n,):
        raise ValueError(f"u0 and p0 must have N = {n} entries, got {u0.size} and {p0.size}")
    center = orbit.center
    if center is None:
        center = orbit_center(u0, p0)
    elif not (isinstance(center, int | np.integer) and 0 <= center < n):
        raise ValueError(f"center must be a site index 0..{n - 1}, got {center!r}")
    context = OrbitContext(params, str(orbit.scheme), symmetry,
                           None if center is None else int(center), int(orbit.shift))
    return StateOrbit(u0, p0, float(orbit.period), steps, context, t0)


def _given_operator(orbit: StateOrbit, operator: np.ndarray) -> tuple[np.ndarray, float]:
    """A known Floquet operator checked against the orbit, and the orbit's
    shift-periodicity residual ``max |S_s x(T) - x(0)|`` (integrating the orbit only)."""
    n = orbit.params.N
    if orbit.symmetry is not None:
        raise ValueError("a given operator is the full (non-extended) Floquet operator: "
                         "leave symmetry=None and extended=False")
    matrix = np.asarray(operator, dtype=float)
    if matrix.shape != (2 * n, 2 * n):
        raise ValueError(f"operator must be 2N x 2N = {2 * n} x {2 * n}, got {matrix.shape}")
    u_end, p_end, _ = evolve(orbit.params, orbit.u0, orbit.p0, orbit.t0, orbit.period,
                             orbit.n_steps, orbit.scheme)
    u_end, p_end = np.roll(u_end, -orbit.shift), np.roll(p_end, -orbit.shift)
    residual = float(max(np.max(np.abs(u_end - orbit.u0)), np.max(np.abs(p_end - orbit.p0))))
    return matrix, residual


def _dense_spectrum(orbit: StateOrbit, method: Dense | Given, extended: bool,
                    localization_radius: int) -> FloquetSpectrum:
    """The spectrum of the whole operator (given or from the tangent map)."""
    params, symmetry, shift = orbit.params, orbit.symmetry, orbit.shift
    if symmetry is not None:
        check_reversible(params, orbit.t0, symmetry, orbit.u0, orbit.p0)
    mu = np.zeros(0, dtype=complex)
    mu_thresholds = np.zeros(0)
    if isinstance(method, Given):
        matrix, residual = _given_operator(orbit, method.operator)
    else:
        matrix, half_map, residual = _monodromy_matrices(
            params, orbit.u0, orbit.p0, orbit.t0, orbit.period, orbit.n_steps, symmetry,
            extended, orbit.scheme, shift)
        if half_map is not None:
            mu, mu_thresholds = _mu_spectrum(half_map)

    # damped: M / exp(-gamma T/2) is the symplectic one (stability.dissipative)
    sympl = symplecticity_error(matrix / pairing_radius(params, orbit.period) if params.is_damped
                                else matrix)
    decomposition = eigen_decomposition(matrix, matrix_error_estimate(matrix, sympl))
    lam = decomposition.values
    thresholds = decomposition.thresholds
    unit_pair = np.zeros(0, dtype=int)
    unit_distance = math.nan
    if extended:
        unit_pair = np.argsort(np.abs(lam - 1.0))[:2]
        unit_distance = float(np.max(np.abs(lam[unit_pair] - 1.0)))
        thresholds = np.maximum(thresholds, SAFETY * unit_distance)

    norm = max(1.0, float(np.linalg.norm(matrix, 2)))
    near_jordan = float(np.sqrt(decomposition.matrix_error * norm))
    krein_tol = min(1e-3, max(1e-10, SAFETY * near_jordan))
    krein, krein_vals, vectors = krein_signatures(lam, decomposition.vectors, thresholds,
                                                  krein_tol, SAFETY * near_jordan)
    center = orbit.center
    participation, centre_w, localized = localization(vectors, params.N, center,
                                                      localization_radius)
    direct = classify_multipliers(lam, thresholds)
    # a damped M pairs about exp(-gamma T / 2): the verdict is on the unit circle
    dissipation = (dissipative_verdict(lam, params.gamma, orbit.period) if params.is_damped
                   else None)
    if dissipation is not None:
        direct = as_stability_verdict(dissipation, lam)
    verdict = classify_mu(mu, mu_thresholds) if symmetry is not None else direct
    pair_err = pairing_error(lam)
    if dissipation is not None and math.isfinite(dissipation.pairing_error):
        pair_err = dissipation.pairing_error  # lambda lambda' = exp(-gamma T) instead
    notes = _notes(orbit, direct, residual, pair_err, damped=dissipation is not None)
    resolution = unresolved_pair_bound(lam, thresholds, mu, mu_thresholds, unit_pair) \
        if verdict.is_stable and dissipation is None else 0.0
    if resolution:
        notes.insert(0, f"stable within resolution {resolution:.2g}: a multiplier pair sits at "
                        f"+-1 to that accuracy, so its |lambda| - 1 <= {resolution:.2g} is not "
                        "resolved either way")
    message = "; ".join([verdict.message if dissipation is None else dissipation.message,
                         *notes])
    return FloquetSpectrum(
        params=params, period=orbit.period, t0=orbit.t0, n_steps=orbit.n_steps,
        scheme=orbit.scheme, extended=bool(extended), symmetry=symmetry, multipliers=lam,
        eigenvectors=vectors, krein=krein, krein_values=krein_vals, thresholds=thresholds,
        participation=participation, center_weight=centre_w, localized=localized,
        group=group_multipliers(lam, thresholds), stability=verdict.stability,
        max_abs=verdict.max_abs, tolerance=verdict.tolerance, symplecticity_error=sympl,
        matrix_error=decomposition.matrix_error, pairing_error=pair_err,
        orbit_residual=residual, stability_direct=direct.stability,
        max_abs_direct=direct.max_abs, mu=mu, mu_thresholds=mu_thresholds,
        mu_tolerance=float(mu_thresholds.max()) if mu.size else math.nan,
        most_localized=_most_localized(centre_w, participation, unit_pair),
        center=-1 if center is None else int(center), extended_unit_distance=unit_distance,
        monodromy=matrix, message=message, resolution=resolution, shift=shift,
        dissipation=dissipation)


def _notes(orbit: StateOrbit, direct: Any, residual: float, pair_err: float,
           damped: bool = False) -> list[str]:
    """The reduction used and the warnings of a dense spectrum (a non-periodic state, an
    ill-conditioned operator; a damped operator pairs its multipliers about
    ``exp(-gamma T / 2)``, checked by :mod:`.dissipative` instead)."""
    notes: list[str] = []
    if orbit.symmetry is not None:
        notes.append(f"from mu ({orbit.symmetry} reversor); direct eigenvalues: "
                     f"{direct.stability}, max |lambda| = {direct.max_abs:.15g}")
    scale = max(1.0, float(np.max(np.abs(orbit.u0))), float(np.max(np.abs(orbit.p0))))
    if residual > RESIDUAL_WARNING * scale:
        notes.append(f"warning: the state is not {'shift-' if orbit.shift else ''}T-periodic "
                     f"for this integrator (residual "
                     f"{residual:.3g}); the multipliers describe a non-periodic trajectory - "
                     "refine the orbit or use the same n_steps and scheme as its solver")
    if not damped and pair_err > 1e-6:
        notes.append(f"warning: multipliers off their (lambda, 1/lambda, conj) sets by "
                     f"{pair_err:.3g}; M is ill-conditioned (strong instability or a long "
                     "period): the smallest multipliers are inaccurate; for a reversible orbit "
                     "pass symmetry=")
    return notes
