"""Events along a branch: detected between neighbouring points, located by secant/bisection.

Every point of a branch carries its Floquet spectrum.  For each pair ``lambda, 1/lambda``
the number ``mu = (lambda + 1/lambda)/2 - 1`` (the eigenvalues of the half-period
reduction ``P - I`` of reversible orbits, :mod:`floquet_breathers.stability.reversible`;
from the multipliers, one per pair, otherwise) is real in ``[-2, 0]`` on the unit circle,
real ``> 0`` for a real pair beyond +1, real ``< -2`` beyond -1 and complex for a
quadruplet.  So each kind of change is the sign change of a smooth scalar test function
of one or two tracked ``mu`` (resolved: ``|mu|`` beyond the point's stated resolution on
both sides, so a pair unresolved at +1 - slow modulation - makes no event):

==================== ===================================================== ==============
type                 detected (a count changes between two points)         test function
==================== ===================================================== ==============
``fold``             the tangent's parameter component changes sign        ``t_s``
``real``             number of real ``mu > 0``                             ``mu``
``period-doubling``  number of real ``mu < -2``                            ``mu + 2``
``krein-collision``  number of complex ``mu`` grows                        ``(mu_1 - mu_2)^2``
``restabilization``  number of complex ``mu`` falls                        ``(mu_1 - mu_2)^2``
``band-entry/exit``  number of localized modes on the circle falls / grows distance to band
``delocalized``      the background passes ``max_background`` (branch end) background - max
==================== ===================================================== ==============

For the Krein collision the two colliding ``mu`` (real, distinct) turn into a complex
pair, so ``(mu_1 - mu_2)^2`` goes from positive to negative through the double
eigenvalue.  The band is where the multipliers of the lattice at rest sit (phonon band
and its modulation replicas, which coincide on the unit circle since ``Omega T = 2 pi
m_m``); a localized mode's argument at its distance from the nearest band edge.

**Location.**  Between the points ``z_a = (x_a, s_a)`` and ``z_b`` the orbits on the
planes ``<c, z - z_a - sigma c>_W = 0`` (``c = z_b - z_a``, bordered Newton of
:mod:`.bordered`) parametrize the branch by ``sigma`` in ``[0, 1]`` also through a fold.
The root of the test function is found by Brent's method (secant and inverse quadratic
steps with bisection safeguards; each evaluation: one orbit solve and its spectrum) to
``event_tol`` in the parameter (for a fold, where the parameter is stationary, to
``sqrt(event_tol)`` in arclength, i.e. ``~event_tol`` in the parameter).  Nothing is
refined on a grid.

**Kinds.**  Each row of the table is a registered :class:`.event_kinds.CountEvent`
(:data:`BUILTIN_KINDS`: its count is the census that triggers it, its search the
tracked test functions above); ``options.events`` says which are looked for, beside
your own kinds (:class:`.event_kinds.ValueEvent`: ``g(point)`` of an :class:`EventPoint`,
whose sign change is located by the same :func:`find_root`; a spectrum is computed for it
only if it ``needs_spectrum``).  A terminal kind ends the branch (:func:`terminal_reason`).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, replace
from types import SimpleNamespace
from typing import Any

import numpy as np
import scipy.optimize

from floquet_breathers.continuation.angles import internal_angles
from floquet_breathers.continuation.bordered import PathSystem, point_z, solve_on_plane, tangent
from floquet_breathers.continuation.dissipative_census import (
    attractor_count,
    beyond,
    count_beyond,
    is_dissipative_point,
    nearest_involved,
)
from floquet_breathers.continuation.event_kinds import (
    BUILTIN_NAMES,
    CountEvent,
    EventKind,
    ValueEvent,
    kinds_of,
)
from floquet_breathers.continuation.event_record import CAUSES, BranchEvent
from floquet_breathers.continuation.family import family_of
from floquet_breathers.continuation.options import ContinuationOptions
from floquet_breathers.model.energy import hamiltonian
from floquet_breathers.orbits import Breather, SolverStatus
from floquet_breathers.stability import FloquetSpectrum, floquet_spectrum
from floquet_breathers.stability.classify import multipliers_from_mu

#: Largest number of orbit solves spent locating one event.
MAX_EVALUATIONS = 60
#: Smallest resolution used for mu (round-off of a well-conditioned spectrum).
MU_FLOOR = 1e-12


# -- the spectrum as pairs -------------------------------------------------------------------
def pair_mu(multipliers: np.ndarray) -> np.ndarray:
    """One ``mu = (lambda + 1/lambda)/2 - 1`` per pair ``lambda, 1/lambda`` (greedy
    matching of the equal values each pair gives)."""
    lam = np.asarray(multipliers, complex).reshape(-1)
    if not lam.size:
        return np.zeros(0, complex)
    values = 0.5 * (lam + 1.0 / lam) - 1.0
    left = list(range(values.size))
    out = []
    while left:
        i = left.pop(0)
        if left:
            j = min(left, key=lambda k: abs(values[k] - values[i]))
            left.remove(j)
            out.append(0.5 * (values[i] + values[j]))
        else:
            out.append(values[i])
    return np.array(out, complex)


def point_mu(point: Any) -> np.ndarray:
    """The ``mu`` of a point (its reduced spectrum, else from its multipliers)."""
    mu = np.asarray(getattr(point, "mu", np.zeros(0)), complex)
    return mu if mu.size else pair_mu(point.multipliers)


def resolution(point: Any) -> float:
    tol = float(getattr(point, "tolerance", math.nan))
    return max(tol if math.isfinite(tol) else 0.0, MU_FLOOR)


@dataclass(frozen=True)
class Census:
    """Counts of a point's spectrum (module docstring)."""

    real: int
    doubling: int
    complex: int
    internal: int

    @classmethod
    def of(cls, point: Any) -> Census:
        mu = point_mu(point)
        thr = resolution(point)
        on_axis = np.abs(mu.imag) <= thr
        return cls(int(np.count_nonzero(on_axis & (mu.real > thr))),
                   int(np.count_nonzero(on_axis & (mu.real < -2.0 - thr))),
                   int(np.count_nonzero(~on_axis)),
                   int(np.asarray(getattr(point, "internal_angles", ())).size))


# -- orbits between two points -------------------------------------------------------------
@dataclass
class Probe:
    """An orbit solved on a plane between two points, with its spectrum on demand."""

    z: np.ndarray
    u0: np.ndarray
    p0: np.ndarray
    value: float
    residual: float
    _spectrum: FloquetSpectrum | None = None


class Segment:
    """The branch between two accepted points ``a`` and ``b`` (module docstring)."""

    def __init__(self, branch: Any, a: Any, b: Any, options: ContinuationOptions) -> None:
        self.branch = branch
        self.a, self.b = a, b
        self.options = options
        self.family = family_of(branch.problem)
        rows = getattr(a, "null_vectors", None)
        self.system = PathSystem.create(branch.problem, branch.parameter, branch.form,
                                        a.value, options, phase_rows=rows,
                                        n_steps=max(int(a.n_steps), int(b.n_steps)))
        self.za = point_z(self.system, a)
        self.zb = point_z(self.system, b)
        self.chord = self.zb - self.za
        self.evaluations = 0

    def probe(self, sigma: float) -> Probe | None:
        """The orbit on the plane at ``sigma`` (None if Newton fails there)."""
        self.evaluations += 1
        guess = self.za + sigma * self.chord
        result = solve_on_plane(self.system, guess, self.chord, guess, self.options,
                                phase_anchor=self.za[:-1])
        if not result.converged or not np.all(np.isfinite(result.x)):
            return None
        z = result.x
        u0, p0 = self.system.state(z[:-1], float(z[-1]))
        return Probe(z, u0, p0, float(z[-1]), float(np.max(np.abs(result.residual))))

    def spectrum(self, probe: Probe) -> FloquetSpectrum:
        if probe._spectrum is None:
            problem = self.system.problem(probe.value)
            point = SimpleNamespace(u0=probe.u0, p0=probe.p0, n_steps=self.system.n_steps)
            probe._spectrum = self.family.spectrum(problem, point, self.branch.symmetry,
                                                   self.options.shooting.scheme)
        return probe._spectrum

    def background(self, probe: Probe) -> float:
        problem = self.system.problem(probe.value)
        if self.family.kind == "Breather":
            return Breather(problem, probe.u0, probe.p0, SolverStatus(True, "")
                            ).background().relative
        from floquet_breathers.orbits.traveling import motion_of

        return motion_of(problem, probe.u0, probe.p0, self.system.n_steps,
                         self.options.shooting.scheme).wing_relative


# -- root finding ----------------------------------------------------------------------------
class _Lost(Exception):
    """The orbit or its tracked multiplier was lost inside the bracket."""


def find_root(segment: Segment, test: Callable[[Probe], float | None], g_a: float,
              g_b: float, tol: float, stationary: bool = False, prefer_negative: bool = False
              ) -> tuple[Probe | None, float]:
    """Brent's method (secant / inverse quadratic steps safeguarded by bisection,
    :func:`scipy.optimize.brentq`) on ``sigma`` in ``[0, 1]`` for ``test`` (values ``g_a``,
    ``g_b`` of opposite signs at the ends), to a ``sigma`` tolerance that is ``tol`` in the
    parameter (``stationary``: a fold, where the parameter is stationary, ``sqrt(tol)`` in
    arclength).  Returns the probe at the root (``prefer_negative``: the nearest one with a
    negative value) and its test value; (None, nan) if the orbit is lost."""
    span = abs(segment.b.value - segment.a.value)
    length = segment.system.norm(segment.chord)
    if stationary:
        xtol = math.sqrt(tol) / max(length, 1e-300)
    else:
        xtol = tol / max(span, 1e-300)
    seen: dict[float, tuple[Probe, float]] = {}

    def g(sigma: float) -> float:
        if sigma <= 0.0:
            return g_a
        if sigma >= 1.0:
            return g_b
        if segment.evaluations >= MAX_EVALUATIONS:
            raise _Lost
        probe = segment.probe(sigma)
        value = None if probe is None else test(probe)
        if probe is None or value is None or not math.isfinite(value):
            raise _Lost
        seen[sigma] = (probe, value)
        return value

    try:
        root = scipy.optimize.brentq(g, 0.0, 1.0, xtol=min(max(xtol, 1e-15), 0.1),
                                     rtol=4 * np.finfo(float).eps, maxiter=MAX_EVALUATIONS)
    except (_Lost, RuntimeError, ValueError):
        root = None
    if not seen:
        return None, math.nan
    if root is None:
        return (None, math.nan)
    pool = [(abs(k - root), v) for k, v in seen.items()
            if not prefer_negative or v[1] < 0] or [(abs(k - root), v) for k, v in seen.items()]
    if not prefer_negative and root not in seen:
        pool = [(0.0, (segment.probe(root), None))] + pool
        probe0 = pool[0][1][0]
        if probe0 is not None:
            value = test(probe0)
            if value is not None:
                return probe0, float(value)
        pool = pool[1:]
    return min(pool, key=lambda item: item[0])[1]


# -- tracked multipliers ---------------------------------------------------------------------
def _nearest(values: np.ndarray, target: complex, count: int = 1) -> np.ndarray:
    return np.argsort(np.abs(values - target))[:count]


def _mu_pairs_of(spectrum: FloquetSpectrum) -> np.ndarray:
    return spectrum.mu if spectrum.mu.size else pair_mu(spectrum.multipliers)


def _involved(spectrum: FloquetSpectrum, mus: list[complex]) -> tuple[np.ndarray, np.ndarray,
                                                                        np.ndarray]:
    """Multipliers (upper half plane / modulus >= 1 representative), eigenvectors and
    Krein signs of the pairs of the given ``mu``."""
    lam = spectrum.multipliers
    picked: list[int] = []
    for mu in mus:
        plus = multipliers_from_mu(np.array([mu]))[0]
        for i in _nearest(lam, plus, lam.size):
            if int(i) not in picked:
                picked.append(int(i))
                break
    idx = np.array(picked, int)
    return lam[idx], spectrum.eigenvectors[:, idx], np.asarray(spectrum.krein)[idx]


def _krein_on_circle(point: Any, mus: list[complex]) -> np.ndarray:
    """Krein signatures stored at a point for the multipliers of the given real ``mu``
    (the upper-half-plane member of each pair on the circle)."""
    lam = np.asarray(point.multipliers, complex)
    krein = np.asarray(point.krein, int)
    if not lam.size:
        return np.zeros(0, int)
    out = []
    for mu in mus:
        m = float(np.real(mu))
        target = complex(1.0 + m, math.sqrt(max(-m * (2.0 + m), 0.0)))
        out.append(int(krein[int(_nearest(lam, target)[0])]))
    return np.array(out, int)


def _collision_signatures(point: Any, where: complex) -> np.ndarray:
    """The Krein signatures of the two multipliers on the unit circle nearest the
    collision point ``where``, at a point where they are still (or again) on the circle:
    of the four nearest there, the closest two of opposite signature (else the closest
    two)."""
    lam = np.asarray(point.multipliers, complex)
    krein = np.asarray(point.krein, int)
    if not lam.size:
        return np.zeros(0, int)
    target = complex(math.cos(np.angle(where)), abs(math.sin(np.angle(where))))
    upper = np.flatnonzero((np.abs(np.abs(lam) - 1.0) <= 1e-6) & (lam.imag >= 0))
    order = upper[np.argsort(np.abs(lam[upper] - target))][:4]
    signs = krein[order]
    for x in range(order.size):
        for y in range(x + 1, order.size):
            if signs[x] * signs[y] < 0:
                return np.array([signs[x], signs[y]], int)
    return signs[:2]


def _parity(problem: Any, vector: np.ndarray, u0: np.ndarray, p0: np.ndarray) -> float:
    """``<v, R v> / <v, v>`` for the reflection ``R`` about the orbit's largest site."""
    n = u0.size
    amp = np.hypot(u0, p0)
    c = int(np.argmax(amp))
    refl = (2 * c - np.arange(n)) % n
    v = np.asarray(vector, complex).reshape(2, n)
    rv = v[:, refl]
    norm = float(np.real(np.vdot(v, v)))
    return float(np.real(np.vdot(v, rv))) / norm if norm > 0 else 0.0


def centre_amplitude(problem: Any, u0: np.ndarray, p0: np.ndarray) -> float:
    """``sqrt(u_c^2 + (p_c / w)^2)`` at the largest site (``w``: wb or omega_i)."""
    w = float(getattr(problem, "wb", getattr(problem, "omega_i", 1.0)))
    return float(np.max(np.hypot(u0, p0 / w)))


# -- the events of one segment --------------------------------------------------------------
def _ordered_classes(a: Any, b: Any) -> tuple[str, str]:
    return (a.stability, b.stability) if a.value <= b.value else (b.stability, a.stability)


def _make(segment: Segment, kind: str, probe: Probe, g: float, detail: str,
          lam: np.ndarray, vec: np.ndarray, krein: np.ndarray) -> BranchEvent:
    a, b = segment.a, segment.b
    below, above = _ordered_classes(a, b)
    frac = float(np.clip((probe.z - segment.za) @ (segment.system.weights(probe.z.size)
                                                  * segment.chord)
                         / max(segment.system.norm(segment.chord) ** 2, 1e-300), 0.0, 1.0))
    pos_a = a.position(segment.branch.origin)
    pos_b = b.position(segment.branch.origin)
    return BranchEvent(kind, segment.branch.parameter, probe.value,
                       pos_a + frac * (pos_b - pos_a), np.asarray(lam, complex),
                       np.asarray(vec, complex).reshape(2 * probe.u0.size, -1),
                       np.asarray(krein, int), probe.u0, probe.p0,
                       centre_amplitude(segment.system.problem(probe.value), probe.u0,
                                        probe.p0),
                       detail, below, above, (float(a.value), float(b.value)), float(g),
                       segment.evaluations, segment.system.n_steps, probe.residual)


def _ordered_real(mu: np.ndarray, target: float) -> np.ndarray:
    """Real ``mu`` (``|Im mu| <= 1e-9 (1 + |mu|)``) as distances beyond ``target``
    (``mu`` for +1, ``-2 - mu`` for -1), largest first."""
    real = mu[np.abs(mu.imag) <= 1e-9 * (1.0 + np.abs(mu))].real
    beyond = real - target if target == 0.0 else -2.0 - real
    return np.sort(beyond)[::-1]


def _crossings(segment: Segment, count_a: int, count_b: int,
               ordered: Callable[[Any], np.ndarray]) -> list[tuple[Probe, float]]:
    """The located crossings of an order statistic, one per change of the count: the
    test of the crossing from ``k`` to ``k + 1`` values beyond a threshold is the
    ``(k + 1)``-th largest of ``ordered(x)`` (``x`` a branch point or a probe's spectrum):
    continuous, and robust when several values (degenerate modes) cross in one interval.
    Returns ``(probe, test value)`` of each located crossing."""
    found = []
    low, high = sorted((count_a, count_b))
    for level in range(low, high):
        def test(probe: Probe, level: int = level) -> float | None:
            d = ordered(segment.spectrum(probe))
            return float(d[level]) if d.size > level else None

        d_a, d_b = ordered(segment.a), ordered(segment.b)
        if d_a.size <= level or d_b.size <= level:
            continue
        g_a, g_b = float(d_a[level]), float(d_b[level])
        segment.evaluations = 0
        if g_a * g_b >= 0:
            at_end = _crossing_at_end(segment, test, g_a, g_b)
            if at_end is not None:
                found.append(at_end)
            continue
        probe, g = find_root(segment, test, g_a, g_b, segment.options.event_tol)
        if probe is not None:
            found.append((probe, g))
    return found


def _crossing_at_end(segment: Segment, test: Callable[[Probe], float | None], g_a: float,
                     g_b: float) -> tuple[Probe, float] | None:
    """The crossing when the count changed but the test did not change sign: an end
    within the count's resolution of the threshold (not counted beyond it) is the event,
    e.g. the start of :func:`.two_parameter.continue_event` at the located point."""
    sigma, point, g = (0.0, segment.a, g_a) if abs(g_a) <= abs(g_b) else (1.0, segment.b, g_b)
    if abs(g) > resolution(point):
        return None
    probe = segment.probe(sigma)
    value = None if probe is None else test(probe)
    return None if value is None or not math.isfinite(value) else (probe, float(value))


def _onset(segment: Segment, count_a: int, count_b: int) -> str:
    """``"onset"`` when the count grows with the parameter, else ``"end"``."""
    return "onset" if (count_b > count_a) == (segment.b.value >= segment.a.value) else "end"


def _track_real(segment: Segment, target: float, kind: str, count_a: int,
                count_b: int) -> list[BranchEvent]:
    """Real ``mu`` through ``target`` (0: +1, -2: -1), one event per change of the count
    (:func:`_crossings` of the distances beyond ``target``)."""
    a, b = segment.a, segment.b

    def ordered(x: Any) -> np.ndarray:  # a point or a spectrum: the same mu pairs
        return _ordered_real(point_mu(x), target)

    found = []
    for probe, g in _crossings(segment, count_a, count_b, ordered):
        spec = segment.spectrum(probe)
        mu = _mu_pairs_of(spec)
        tracked = (g + target) if target == 0.0 else (-2.0 - g)
        lam, vec, krein = _involved(spec, [mu[_nearest(mu, tracked)[0]]])
        if krein.size and krein[0] == 0:  # at the collision: the signature before it
            krein = _krein_on_circle(a if count_a < count_b else b, [tracked])
        detail = _onset(segment, count_a, count_b)
        if kind == "real" and vec.size:
            parity = _parity(segment.system.problem(probe.value), vec[:, 0], probe.u0,
                             probe.p0)
            detail += ("; symmetry-breaking (eigenvector odd about the centre)"
                       if parity < -0.5 else "; symmetric eigenvector" if parity > 0.5
                       else "")
        found.append(_make(segment, kind, probe, g, detail, lam, vec, krein))
    return _merge(found, segment.options.event_tol)


def _track_beyond(segment: Segment, statistic: str, count_a: int, count_b: int
                  ) -> list[BranchEvent]:
    """A damped orbit's multipliers through the unit circle (:mod:`.dissipative_census`:
    real ones through +1 / -1, complex pairs), one event per change of the count
    (:func:`_crossings` of the distances beyond the circle)."""
    def ordered(x: Any) -> np.ndarray:
        return beyond(x.multipliers, statistic)

    found = []
    for probe, g in _crossings(segment, count_a, count_b, ordered):
        spec = segment.spectrum(probe)
        k = nearest_involved(spec.multipliers, statistic, g)
        picked = [k]
        if statistic == "neimark-sacker":  # the pair: lambda and its conjugate
            picked.append(int(np.argmin(np.abs(spec.multipliers - np.conj(
                spec.multipliers[k])) + (np.arange(spec.multipliers.size) == k))))
        detail = (_onset(segment, count_a, count_b)
                  + f"; {statistic} test of the damped multipliers against the unit circle")
        found.append(_make(segment, statistic, probe, g, detail, spec.multipliers[picked],
                           spec.eigenvectors[:, picked], np.zeros(len(picked), int)))
    return _merge(found, segment.options.event_tol)


def _track_attractor(segment: Segment, count_a: int, count_b: int) -> list[BranchEvent]:
    """Where the orbit stops (or starts) being an attractor: ``max |lambda| = 1``."""
    a, b = segment.a, segment.b

    def test(probe: Probe) -> float:
        return 1.0 - float(np.max(np.abs(segment.spectrum(probe).multipliers)))

    g_a = 1.0 - float(np.max(np.abs(a.multipliers)))
    g_b = 1.0 - float(np.max(np.abs(b.multipliers)))
    if g_a * g_b >= 0:
        return []
    probe, g = find_root(segment, test, g_a, g_b, segment.options.event_tol)
    if probe is None:
        return []
    spec = segment.spectrum(probe)
    k = int(np.argmax(np.abs(spec.multipliers)))
    gained = (count_b > count_a) == (b.value >= a.value)
    detail = ("attractor above, unstable below" if gained else
              "attractor below, unstable above") + " (max |lambda| = 1)"
    return [_make(segment, "attractor", probe, g, detail, spec.multipliers[k:k + 1],
                  spec.eigenvectors[:, k:k + 1], np.zeros(1, int))]


def _merge(events: list[BranchEvent], tol: float) -> list[BranchEvent]:
    """One event for coincident ones of a type (a degenerate pair crossing together)."""
    out: list[BranchEvent] = []
    for e in events:
        twin = next((o for o in out if o.type == e.type and abs(o.value - e.value) < 10 * tol),
                    None)
        if twin is None:
            out.append(e)
        else:
            count = int(twin.extra.get("multiplicity", 1)) + 1
            out[out.index(twin)] = replace(twin, extra={**twin.extra, "multiplicity": count})
    return out


def _sigma_of(segment: Segment, probe: Probe) -> float:
    w = segment.system.weights(probe.z.size)
    return float((probe.z - segment.za) @ (w * segment.chord)
                 / max(float(segment.chord @ (w * segment.chord)), 1e-300))


def _collision_centres(a: Any, b: Any, complex_a: int, complex_b: int
                       ) -> tuple[float, float]:
    """Where on the real mu axis the new complex pair sits at the end that has it, and the
    nearest non-degenerate close pair at the other end."""
    grows = complex_b > complex_a
    cplx_pt, real_pt = (b, a) if grows else (a, b)
    mu_c = point_mu(cplx_pt)
    cand = np.flatnonzero(np.abs(mu_c.imag) > resolution(cplx_pt))
    c_complex = float(mu_c[cand[np.argmin(np.abs(mu_c[cand].imag))]].real) if cand.size else 0.0
    mu_r = np.sort(point_mu(real_pt).real)
    gaps = np.diff(mu_r)
    mids = 0.5 * (mu_r[1:] + mu_r[:-1])
    ok = gaps > 1e-9 * (1.0 + np.abs(mids))
    c_real = float(mids[int(np.argmin(np.where(ok, np.abs(mids - c_complex) + gaps, np.inf)))]
                   ) if np.any(ok) else c_complex
    return (c_real, c_complex) if grows else (c_complex, c_real)


def _track_collision(segment: Segment, complex_a: int, complex_b: int
                     ) -> list[BranchEvent]:
    """Two real ``mu`` colliding into a complex pair (or the reverse), one event per new
    pair.  Test function: ``-(Im mu)^2`` of the ``k``-th complex pair (by decreasing
    ``|Im mu|``) where it exists, and before the collision the squared gap ``(mu_1 -
    mu_2)^2`` of the nearest non-degenerate neighbours next to the collision point (ring
    phonons come in equal pairs): both linear in the distance from the collision, of
    opposite signs."""
    a, b = segment.a, segment.b
    low, high = sorted((complex_a // 2, complex_b // 2))
    found = []
    centres = _collision_centres(a, b, complex_a, complex_b)
    for level in range(low, high):
        def signed(mu: np.ndarray, thr: float, centre: float, level: int = level) -> float:
            imag = np.sort(np.abs(mu.imag[mu.imag > thr]))[::-1]
            if imag.size > level:
                return -float(imag[level]) ** 2
            # still real: the squared gap of the nearest non-degenerate neighbours (ring
            # phonons come in equal pairs) next to where the pair will collide
            real = np.sort(mu.real[np.abs(mu.imag) <= thr])
            gaps = np.diff(real)
            mids = 0.5 * (real[1:] + real[:-1])
            ok = gaps > 1e-9 * (1.0 + np.abs(mids))
            if not np.any(ok):
                return 1e-6
            k = int(np.argmin(np.where(ok, np.abs(mids - centre), np.inf)))
            return float(gaps[k]) ** 2

        def test(probe: Probe, level: int = level) -> float:
            spec = segment.spectrum(probe)
            thr = max(float(spec.mu_tolerance) if math.isfinite(spec.mu_tolerance) else 0.0,
                      MU_FLOOR)
            sigma = _sigma_of(segment, probe)
            centre = centres[0] + sigma * (centres[1] - centres[0])
            return signed(_mu_pairs_of(spec), thr, centre, level)

        def value(point: Any, centre: float, level: int = level) -> float:
            return signed(point_mu(point), resolution(point), centre, level)

        g_a, g_b = value(a, centres[0]), value(b, centres[1])
        if g_a * g_b >= 0:
            continue
        segment.evaluations = 0
        probe, g = find_root(segment, test, g_a, g_b, segment.options.event_tol,
                             prefer_negative=True)
        if probe is None:
            continue
        spec = segment.spectrum(probe)
        mu = _mu_pairs_of(spec)
        # the colliding pair: the complex one with the smallest |Im| (or, at the collision,
        # the closest two real ones not degenerate with each other)
        real_side = a if g_a > 0 else b
        width = math.sqrt(max(-g, 0.0))
        i = int(np.argmin(np.abs(np.abs(mu.imag) - width) + 1e3 * (mu.imag < 0)))
        pair = [mu[i], np.conj(mu[i])]
        lam, vec, _ = _involved(spec, pair)
        krein = _collision_signatures(real_side, complex(lam[0]) if lam.size else 1.0)
        # named in increasing parameter: the onset of the oscillatory instability
        grows = complex_b > complex_a
        kind = "krein-collision" if (grows == (b.value >= a.value)) else "restabilization"
        detail = ("opposite Krein signatures" if krein.size == 2 and krein[0] * krein[1] < 0
                  else "Krein signatures " + "/".join(f"{int(k):+d}" for k in krein))
        found.append(_make(segment, kind, probe, g, detail, lam, vec, krein))
    return _merge(found, segment.options.event_tol)


def _band_distance(internal: np.ndarray, band: np.ndarray) -> np.ndarray:
    """Signed distance of each argument from the band set (positive outside the arc
    ``[min band, max band]``, negative inside)."""
    if not band.size:
        return np.full(internal.size, np.inf)
    lo, hi = float(np.min(band)), float(np.max(band))
    inside = (internal >= lo) & (internal <= hi)
    outside = np.minimum(np.abs(internal - lo), np.abs(internal - hi))
    return np.where(inside, -np.minimum(internal - lo, hi - internal), outside)


def _circle_angles(multipliers: np.ndarray) -> np.ndarray:
    lam = np.asarray(multipliers, complex)
    keep = (np.abs(np.abs(lam) - 1.0) <= 1e-6) & (lam.imag >= 0)
    return np.abs(np.angle(lam[keep]))


def _track_band(segment: Segment, internal_a: int, internal_b: int) -> list[BranchEvent]:
    """A localized mode entering (count falls) or leaving (grows) the band.  Test
    function: the signed distance from the band arc of the multiplier on the circle
    followed from the localized mode's argument (interpolated between the two points)."""
    a, b = segment.a, segment.b
    more_a = internal_a > internal_b
    outer, inner_pt = (a, b) if more_a else (b, a)
    angles = np.asarray(outer.internal_angles, float)
    if not angles.size:
        return []
    band = {id(p): np.asarray(p.band_angles, float) if np.asarray(p.band_angles).size else
            band_angles(segment.system.problem(p.value), p.n_steps, segment.options)
            for p in (a, b)}
    dist = _band_distance(angles, band[id(outer)])
    k = int(np.argmin(np.abs(dist)))
    if dist[k] <= 0:
        return []
    tracked_out = float(angles[k])
    circle = _circle_angles(inner_pt.multipliers)
    if not circle.size:
        return []
    tracked_in = float(circle[np.argmin(np.abs(circle - tracked_out))])
    if _band_distance(np.array([tracked_in]), band[id(inner_pt)])[0] >= 0:
        return []  # the count changed by the mode's localization only
    ref_a, ref_b = (tracked_out, tracked_in) if more_a else (tracked_in, tracked_out)
    g_a = float(_band_distance(np.array([ref_a]), band[id(a)])[0])
    g_b = float(_band_distance(np.array([ref_b]), band[id(b)])[0])
    if g_a * g_b >= 0:
        return []

    def test(probe: Probe) -> float | None:
        spec = segment.spectrum(probe)
        band = band_angles(segment.system.problem(probe.value), segment.system.n_steps,
                           segment.options)
        circle = _circle_angles(spec.multipliers)
        if not circle.size:
            return None
        ref = ref_a + _sigma_of(segment, probe) * (ref_b - ref_a)
        return float(_band_distance(circle[np.argmin(np.abs(circle - ref))][None], band)[0])

    probe, g = find_root(segment, test, g_a, g_b, segment.options.event_tol)
    if probe is None:
        return []
    spec = segment.spectrum(probe)
    lam = spec.multipliers
    ref = ref_a + _sigma_of(segment, probe) * (ref_b - ref_a)
    k = int(np.argmin(np.abs(np.angle(lam) - ref)))
    kind = "band-entry" if more_a == (b.value >= a.value) else "band-exit"
    return [_make(segment, kind, probe, g, "localized mode at the band edge", lam[k:k + 1],
                  spec.eigenvectors[:, k:k + 1], np.asarray(spec.krein)[k:k + 1])]


def _track_fold(segment: Segment) -> BranchEvent | None:
    ta, tb = np.asarray(segment.a.tangent), np.asarray(segment.b.tangent)
    sign = 1.0

    def test(probe: Probe) -> float | None:
        t = tangent(segment.system, probe.z, segment.chord)
        return sign * float(t[-1])

    g_a = float(tangent(segment.system, segment.za, segment.chord)[-1]) if ta.size else 1.0
    g_b = float(tangent(segment.system, segment.zb, segment.chord)[-1]) if tb.size else -1.0
    if g_a * g_b >= 0:
        return None
    probe, g = find_root(segment, test, g_a, g_b, segment.options.event_tol, stationary=True)
    if probe is None:
        return None
    t = tangent(segment.system, probe.z, segment.chord)
    vec = np.concatenate(segment.system.state(t[:-1], probe.value)).astype(complex)
    vec /= max(float(np.linalg.norm(vec)), 1e-300)
    spec = segment.spectrum(probe) if segment.options.spectrum else None
    lam = np.zeros(0, complex)
    krein = np.zeros(0, int)
    if spec is not None:
        k = int(np.argmin(np.abs(spec.multipliers - 1.0)))
        lam, krein = spec.multipliers[k:k + 1], np.asarray(spec.krein)[k:k + 1]
    return _make(segment, "fold", probe, g, f"tangent's {segment.branch.parameter} component "
                                            "changes sign", lam, vec[:, None], krein)


# -- the built-in kinds -------------------------------------------------------------------
def _tangent_sign(point: Any) -> int | None:
    """Sign of the tangent's parameter component (None without tangent or at zero)."""
    t = np.asarray(getattr(point, "tangent", ()))
    if not t.size or float(t[-1]) == 0.0:
        return None
    return 1 if float(t[-1]) > 0 else -1


def _search_fold(segment: Segment, count_a: int, count_b: int) -> list[BranchEvent]:
    event = _track_fold(segment)
    return [] if event is None else [event]


def _not_between(point: Any) -> None:
    return None


def _search_none(segment: Segment, count_a: int, count_b: int) -> list[BranchEvent]:
    return []


def _hamiltonian_count(census: Callable[[Any], int]) -> Callable[[Any], int | None]:
    """A census of the Hamiltonian spectrum (``mu`` pairs), None for a damped point."""
    def count(point: Any) -> int | None:
        return None if is_dissipative_point(point) else census(point)

    return count


def _either(census: Callable[[Any], int], statistic: str) -> Callable[[Any], int | None]:
    """The Hamiltonian census, or for a damped point the count of ``statistic``
    (:mod:`.dissipative_census`)."""
    def count(point: Any) -> int | None:
        if is_dissipative_point(point):
            return count_beyond(point, statistic, resolution(point))
        return census(point)

    return count


def _search_real(segment: Segment, count_a: int, count_b: int) -> list[BranchEvent]:
    if is_dissipative_point(segment.a):
        return _track_beyond(segment, "real", count_a, count_b)
    return _track_real(segment, 0.0, "real", count_a, count_b)


def _search_doubling(segment: Segment, count_a: int, count_b: int) -> list[BranchEvent]:
    if is_dissipative_point(segment.a):
        return _track_beyond(segment, "period-doubling", count_a, count_b)
    return _track_real(segment, -2.0, "period-doubling", count_a, count_b)


def _search_neimark_sacker(segment: Segment, count_a: int, count_b: int
                           ) -> list[BranchEvent]:
    return _track_beyond(segment, "neimark-sacker", count_a, count_b)


#: The built-in kinds by name (:data:`.event_kinds.BUILTIN_NAMES`).  The spectral ones
#: read the ``mu`` pairs of a Hamiltonian orbit or the multipliers of a damped one
#: against the unit circle (:mod:`.dissipative_census`); ``krein`` and ``band`` are
#: Hamiltonian only, ``neimark-sacker`` and ``attractor`` dissipative only (their count is
#: None elsewhere, so they are never looked for there).
BUILTIN_KINDS: dict[str, EventKind] = {k.name: k for k in (
    CountEvent("fold", ("fold",), _tangent_sign, _search_fold),
    CountEvent("real", ("real",), _either(lambda p: Census.of(p).real, "real"),
               _search_real, True),
    CountEvent("period-doubling", ("period-doubling",),
               _either(lambda p: Census.of(p).doubling, "period-doubling"),
               _search_doubling, True),
    CountEvent("krein", ("krein-collision", "restabilization"),
               _hamiltonian_count(lambda p: Census.of(p).complex), _track_collision, True),
    CountEvent("band", ("band-entry", "band-exit"),
               _hamiltonian_count(lambda p: Census.of(p).internal), _track_band, True),
    # looked for only where the branch ends delocalized (:func:`locate_delocalization`)
    CountEvent("delocalized", ("delocalized",), _not_between, _search_none),
    CountEvent("neimark-sacker", ("neimark-sacker",),
               lambda p: count_beyond(p, "neimark-sacker", resolution(p)),
               _search_neimark_sacker, True),
    CountEvent("attractor", ("attractor",), lambda p: attractor_count(p, resolution(p)),
               lambda segment, a, b: _track_attractor(segment, a, b), True),
)}
assert tuple(BUILTIN_KINDS) == BUILTIN_NAMES


def active_kinds(options: ContinuationOptions) -> tuple[EventKind, ...]:
    """The kinds of ``options.events`` as objects (built-in names resolved)."""
    return tuple(BUILTIN_KINDS[k] if isinstance(k, str) else k
                 for k in kinds_of(options.events))


def wants(options: ContinuationOptions, name: str) -> bool:
    """Whether the built-in kind ``name`` is among ``options.events``."""
    return name in kinds_of(options.events)


# -- user test functions -------------------------------------------------------------------
class EventPoint:
    """What a :class:`.event_kinds.ValueEvent` test function reads: a branch point or an
    orbit between two (``value``, ``u0``, ``p0``, ``problem``, ``n_steps``; ``energy``
    ``H(u0, p0, 0)``, ``amplitude`` the centre amplitude, ``max_u = max |u0|``;
    ``multipliers`` and ``max_abs`` - the point's own or computed on first use)."""

    def __init__(self, segment: Segment, probe: Probe, point: Any = None) -> None:
        self._segment, self._probe, self._point = segment, probe, point
        self.value = probe.value
        self.u0, self.p0 = probe.u0, probe.p0
        self.n_steps = segment.system.n_steps

    @property
    def problem(self) -> Any:
        return self._segment.system.problem(self.value)

    @property
    def energy(self) -> float:
        return float(hamiltonian(self.problem.params, self.u0, self.p0, 0.0))

    @property
    def amplitude(self) -> float:
        return centre_amplitude(self.problem, self.u0, self.p0)

    @property
    def max_u(self) -> float:
        return float(np.max(np.abs(self.u0)))

    @property
    def multipliers(self) -> np.ndarray:
        stored = np.asarray(getattr(self._point, "multipliers", ()), complex)
        if stored.size and np.all(np.isfinite(stored)):
            return stored
        return np.asarray(self._segment.spectrum(self._probe).multipliers, complex)

    @property
    def max_abs(self) -> float:
        return float(np.max(np.abs(self.multipliers)))


def _locate_value(kind: ValueEvent, segment: Segment) -> list[BranchEvent]:
    """The sign change of ``kind.function`` between the segment's ends (if any), located by
    :func:`find_root`."""
    a, b = segment.a, segment.b

    def value_at(probe: Probe, point: Any = None) -> float | None:
        g = float(kind.function(EventPoint(segment, probe, point)))
        return g if math.isfinite(g) else None

    g_a = value_at(Probe(segment.za, a.u0, a.p0, float(a.value), math.nan), a)
    g_b = value_at(Probe(segment.zb, b.u0, b.p0, float(b.value), math.nan), b)
    if g_a is None or g_b is None or g_a == 0.0 or g_a * g_b > 0:
        return []  # a zero at a point is the event of the segment ending there
    if kind.direction and np.sign(g_b - g_a) != kind.direction:
        return []
    if g_b == 0.0:  # the root is the point b itself
        probe, g = Probe(segment.zb, b.u0, b.p0, float(b.value), float(b.residual)), 0.0
    else:
        probe, g = find_root(segment, value_at, g_a, g_b, segment.options.event_tol)
    if probe is None:
        return []
    n = probe.u0.size
    return [_make(segment, kind.name, probe, g, kind.detail or f"{kind.name}: test changes sign",
                  np.zeros(0, complex), np.zeros((2 * n, 0), complex), np.zeros(0, int))]


# -- the events of a segment ---------------------------------------------------------------
def locate_between(branch: Any, a: Any, b: Any, options: ContinuationOptions
                   ) -> list[BranchEvent]:
    """The events of the kinds of ``options.events`` between the neighbouring points ``a``
    and ``b`` of ``branch`` (``a`` first in the order the branch is computed).

    A kind that needs the spectrum is looked for only between points that have it (and,
    with ``event_scope="changes"``, a built-in one only where the stability class
    changes); a count kind only where its count differs (in its ``direction``)."""
    found: list[BranchEvent] = []
    spectra = bool(a.stability and b.stability)
    changes = options.event_scope == "changes" and a.stability == b.stability
    for kind in active_kinds(options):
        if isinstance(kind, ValueEvent):
            found += _locate_value(kind, Segment(branch, a, b, options))
            continue
        if not isinstance(kind, CountEvent):
            continue
        if kind.needs_spectrum and (not spectra or changes):
            continue
        count_a, count_b = kind.count(a), kind.count(b)
        if count_a is None or count_b is None or count_a == count_b:
            continue
        if kind.direction and np.sign(count_b - count_a) != kind.direction:
            continue
        found += kind.search(Segment(branch, a, b, options), count_a, count_b)
    return found


def new_events(before: Any, after: Any) -> list[BranchEvent]:
    """The events of the branch ``after`` that the branch ``before`` does not have."""
    return [e for e in after.events if all(e is not old for old in before.events)]


def terminal_reason(before: Any, after: Any, a: Any) -> str | None:
    """Why the branch ends after the step from its point ``a`` (``before`` the step,
    ``after`` with the new point and its events): the first, nearest ``a``, of the new
    events whose kind is terminal (None if none is)."""
    terminal = {t for k in active_kinds(after.options) if k.terminal for t in k.types}
    fired = [e for e in new_events(before, after) if e.type in terminal]
    if not fired:
        return None
    start = a.position(after.origin)
    first = min(fired, key=lambda e: abs(e.arclength - start))
    return f"terminal event {first.type} at {first.parameter} = {first.value:.10g}"


def unexplained_change(a: Any, b: Any, events: list[BranchEvent],
                       kinds: tuple[EventKind, ...] | None = None) -> str | None:
    """Why the step from ``a`` to ``b`` must be refused: their stability classes differ but
    no event of the change's mechanism (:data:`.event_record.CAUSES`) was located between
    them, so the step jumped to another orbit (None when the change is explained or there
    is none, or when ``kinds`` - default every built-in one - has no kind of that
    mechanism to look for it)."""
    if not (a.stability and b.stability) or a.stability == b.stability:
        return None
    types = {t for k in (kinds if kinds is not None else tuple(BUILTIN_KINDS.values()))
             for t in k.types}
    wanted = {t for c in (a.stability, b.stability) for t in CAUSES.get(c, ())} & types
    if not wanted or any(e.type in wanted for e in events):
        return None
    return (f"the stability class changed from {a.stability} to {b.stability} with no "
            f"{' / '.join(sorted(wanted))} event between the points: the step jumped to "
            "another orbit")


def locate_delocalization(branch: Any, a: Any, value: float, u0: np.ndarray, p0: np.ndarray,
                          n_steps: int, options: ContinuationOptions) -> BranchEvent | None:
    """Where the background passes ``max_background`` between the accepted point ``a``
    and a converged but delocalized orbit ``(u0, p0)`` at ``value``."""
    b = SimpleNamespace(value=value, u0=u0, p0=p0, n_steps=n_steps, stability="",
                        arclength=math.nan, null_vectors=getattr(a, "null_vectors", None),
                        position=lambda origin: value - origin)
    segment = Segment(branch, a, b, options)
    limit = options.max_background

    def test(probe: Probe) -> float:
        return segment.background(probe) - limit

    probe, g = find_root(segment, test, float(a.background) - limit,
                         segment.background(Probe(segment.zb, u0, p0, value, 0.0)) - limit,
                         options.event_tol)
    if probe is None:
        return None
    return _make(segment, "delocalized", probe, g, f"background {limit:g} of the core",
                 np.zeros(0, complex), np.zeros((2 * u0.size, 0), complex), np.zeros(0, int))


def band_angles(problem: Any, n_steps: int, options: ContinuationOptions) -> np.ndarray:
    """Arguments in ``[0, pi]`` of the multipliers of the lattice at rest (phonon band and
    replicas) on the orbit's grid (for a uniform even ring, of a 4-site ring: the same band
    edges).  Computed only where a band event is looked for."""
    params = problem.params
    shift = getattr(problem, "step", 0)
    if params.h == 0 and params.boundary == "periodic" and params.N % 2 == 0 and not shift:
        # a uniform ring at rest: its band edges are the q = 0 and q = pi modes, which a
        # ring of 4 sites has too (a quarter of the cost)
        params = params.with_(N=4)
    n = params.N
    rest = floquet_spectrum(params, np.zeros(n), np.zeros(n), 0.0, problem.period,
                            int(n_steps), scheme=options.shooting.scheme, shift=shift,
                            method="dense")  # the whole band, whatever N
    return np.sort(np.abs(np.angle(rest.multipliers[rest.multipliers.imag >= 0])))


def internal_and_band(problem: Any, spectrum: FloquetSpectrum, n_steps: int,
                      options: ContinuationOptions) -> tuple[np.ndarray, np.ndarray]:
    """:func:`internal_angles` and :func:`band_angles` of one orbit."""
    return internal_angles(spectrum), band_angles(problem, n_steps, options)


__all__ = ["BUILTIN_KINDS", "MAX_EVALUATIONS", "Census", "EventPoint", "active_kinds",
           "band_angles", "centre_amplitude", "internal_and_band", "internal_angles",
           "locate_between", "locate_delocalization", "new_events", "pair_mu", "point_mu",
           "terminal_reason",
           "unexplained_change", "wants"]
