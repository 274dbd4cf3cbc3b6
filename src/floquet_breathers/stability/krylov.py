"""Matrix-free Floquet multipliers of large lattices (Krylov / Arnoldi).

The monodromy ``M`` (or ``S_s M`` of a traveling orbit) is never formed: its product with
a vector is the tangent map of the scheme applied to one column.  The orbit is integrated
once and the on-site curvature of every site at every kick stored
(:func:`~floquet_breathers.integrators.record_orbit`), so a product costs only the tangent
arithmetic (about 15x less than integrating the orbit again at N = 160); lattices whose
record would not fit (or with anharmonic or modulated bonds) integrate the orbit with
each product (``propagate_tangent``).  Blocks of columns are spread over the threads.
ARPACK (implicitly restarted Arnoldi, :func:`scipy.sparse.linalg.eigs`) then finds,
with ``O(N)`` memory per basis vector instead of the ``O(N^2)`` matrix and the ``O(N^3)``
dense eigensolver:

* the ``k`` multipliers of **largest modulus** (``which="LM"``): every instability has
  ``|lambda| > 1``, so the verdict "unstable" and ``max |lambda|`` come from these;
* those **nearest +1 and -1** on the unit circle as the largest and smallest real parts
  (``"LR"``, ``"SR"``).  Shift-invert, the usual way to reach interior eigenvalues,
  needs solves with ``M - sigma I`` that a matrix-free map cannot give; on the unit
  circle the distance to +1 is ``|lambda - 1| = sqrt(2 (1 - Re lambda))``, so the
  largest real parts *are* the multipliers nearest +1 (and the smallest the nearest -1);
* the **localized (internal) modes**: the eigenvectors of the block of ``M`` on the
  ``2 (2w + 1)`` coordinates of the core (``w`` sites each side of the centre), one
  block product, kept when their residual in the whole lattice
  ``|M x - lambda x| / |x|`` is small (an exponentially localized mode is an eigenvector
  of the core block up to its tails).

Each multiplier carries its uncertainty, from its residual ``r`` as the dense path does
from the error of ``M`` (:mod:`.precision`): ``min(r / s, sqrt(r ||M||))`` with the
condition ``s = |x^H J x|`` that symplecticity gives on the unit circle (the left
eigenvector of ``lambda`` is ``J x`` there); ``s = 1`` is assumed off the circle.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
import scipy.linalg
from scipy.sparse.linalg import ArpackNoConvergence, LinearOperator, eigs

from floquet_breathers.integrators import propagate_tangent, record_orbit
from floquet_breathers.model.params import LatticeParams
from floquet_breathers.stability.precision import EPS, SAFETY

#: Multipliers of largest modulus computed by default.
DEFAULT_COUNT = 20
#: Multipliers computed nearest +1 and nearest -1 each, by default.
DEFAULT_NEAR = 4
#: Sites each side of the centre in the core block of the localized modes.
DEFAULT_CORE_WIDTH = 6
#: ARPACK's relative tolerance.
ARPACK_TOL = 1e-13
#: ARPACK's restarts before it stops with the pairs converged so far.
MAX_RESTARTS = 300
#: Restarts of the search of M's largest moduli when (M + M^-1)/2 gave the extremes.
FEW_RESTARTS = 10
#: Residual below which a Ritz pair (a core-block eigenvector, a Rayleigh-Ritz pair) is
#: accepted as an eigenpair of the whole lattice.
LOCALIZED_RESIDUAL = 1e-8


class KrylovError(RuntimeError):
    """ARPACK found nothing; the message says what to try."""


class MonodromyOperator(LinearOperator):
    """``x -> S_s M x`` by integrating tangent columns (module docstring)."""

    def __init__(self, params: LatticeParams, u0: np.ndarray, p0: np.ndarray, t0: float,
                 period: float, n_steps: int, scheme: str, shift: int = 0,
                 threads: int | None = None):
        n = params.N
        super().__init__(dtype=np.float64, shape=(2 * n, 2 * n))
        self.params, self.u0, self.p0 = params, np.asarray(u0, float), np.asarray(p0, float)
        self.t0, self.period, self.n_steps = float(t0), float(period), int(n_steps)
        self.scheme, self.shift, self.threads = scheme, int(shift), threads
        self.products = 0
        # the orbit's curvatures stored once: each product then skips the state
        self.recorded = record_orbit(params, u0, p0, t0, period, n_steps, scheme)

    def _matmat(self, block: np.ndarray) -> np.ndarray:
        block = np.asarray(block)
        if np.iscomplexobj(block):
            return self._matmat(block.real) + 1j * self._matmat(block.imag)
        block = np.asarray(block, dtype=float).reshape(self.shape[0], -1)
        if self.recorded is not None:
            out = self.recorded.apply(block, threads=self.threads)
        else:
            _, _, _, out = propagate_tangent(self.params, self.u0, self.p0, self.t0,
                                             self.period, self.n_steps, tangent=block,
                                             scheme=self.scheme, threads=self.threads)
        self.products += block.shape[1]
        if self.shift:
            n = self.params.N
            out = np.vstack([np.roll(out[:n], -self.shift, axis=0),
                             np.roll(out[n:], -self.shift, axis=0)])
        return out

    def _matvec(self, vector: np.ndarray) -> np.ndarray:
        return self._matmat(np.asarray(vector).reshape(-1, 1)).reshape(-1)


@dataclass(frozen=True)
class KrylovEigen:
    """Multipliers found matrix-free, their unit eigenvectors (columns), residuals,
    uncertainties and which search found each (``"largest"``, ``"near +1"``,
    ``"near -1"``, ``"localized"``)."""

    values: np.ndarray
    vectors: np.ndarray
    residuals: np.ndarray
    condition: np.ndarray
    uncertainty: np.ndarray
    found_by: list[str]
    products: int
    norm_estimate: float
    notes: list[str] = field(default_factory=list)

    @property
    def thresholds(self) -> np.ndarray:
        return np.maximum(SAFETY * self.uncertainty, 100 * EPS)


def _arpack(op: MonodromyOperator, k: int, which: str, v0: np.ndarray,
            restarts: int = 300) -> tuple[np.ndarray, np.ndarray, bool]:
    """ARPACK's ``k`` eigenpairs of ``op`` selected by ``which``; converged ones only when
    it runs out of iterations (then the flag is False)."""
    dim = op.shape[0]
    k = min(k, dim - 2)
    if k < 1:
        return np.zeros(0, complex), np.zeros((dim, 0), complex), True
    ncv = min(dim, max(3 * k + 1, 60))
    try:
        values, vectors = eigs(op, k=k, which=which, tol=ARPACK_TOL, v0=v0, ncv=ncv,
                               maxiter=restarts)
    except ArpackNoConvergence as exc:
        if exc.eigenvalues.size == 0 and restarts < MAX_RESTARTS:
            return np.zeros(0, complex), np.zeros((dim, 0), complex), False
        if exc.eigenvalues.size == 0:
            raise KrylovError(f"ARPACK found none of the {k} multipliers ({which}) after "
                              f"{op.products} products; compute fewer multipliers or use "
                              "method='dense'") from None
        return np.asarray(exc.eigenvalues, complex), np.asarray(exc.eigenvectors, complex), False
    return np.asarray(values, complex), np.asarray(vectors, complex), True


def _reversible_extremes(op: MonodromyOperator, symmetry: str, k: int, v0: np.ndarray
                         ) -> tuple[np.ndarray, np.ndarray, bool]:
    """Multipliers nearest +1 and -1 of a reversible orbit, through
    ``A = (M + M^-1)/2 = (M + R M R)/2``.

    For a time-reversible orbit started on the fixed set of its reversor ``R``
    (``diag(I, -I)`` in phase, ``diag(-I, I)`` in quadrature) ``M^-1 = R M R``, so ``A``
    costs two products.  A multiplier ``e^{i theta}`` on the unit circle becomes the real
    ``cos theta`` and a real ``lambda`` the ``(lambda + 1/lambda)/2`` outside [-1, 1]: the
    eigenvalues of ``A`` of largest modulus are the real instabilities and the
    multipliers nearest +1 and -1, well separated where ``M``'s own moduli (all 1 on a
    stable spectrum) are not.  The multipliers themselves come from a Rayleigh-Ritz step
    of ``M`` on the span of the eigenvectors of ``A`` and their images (it holds each
    invariant pair ``lambda``, ``conj(lambda)``).
    """
    n = op.shape[0] // 2
    sign = np.r_[np.ones(n), -np.ones(n)] if symmetry == "in" else np.r_[-np.ones(n),
                                                                          np.ones(n)]

    def average(block: np.ndarray) -> np.ndarray:
        block = np.asarray(block).reshape(op.shape[0], -1)
        both = op.matmat(np.hstack([block, sign[:, None] * block]))
        m = block.shape[1]
        return 0.5 * (both[:, :m] + sign[:, None] * both[:, m:])

    transform = LinearOperator(op.shape, matvec=lambda v: average(v).reshape(-1),
                               matmat=average, dtype=np.float64)
    k = min(k, op.shape[0] - 2)
    ok = True
    try:
        _, vectors = eigs(transform, k=k, which="LM", tol=ARPACK_TOL, v0=v0,
                          ncv=min(op.shape[0], max(3 * k + 1, 60)), maxiter=MAX_RESTARTS)
    except ArpackNoConvergence as exc:
        vectors, ok = exc.eigenvectors, False
    basis = _orthonormal(np.hstack([vectors.real, vectors.imag]))
    basis = _orthonormal(np.hstack([basis, op.matmat(basis)]))
    images = op.matmat(basis)
    values, small = scipy.linalg.eig(basis.T @ images)
    return values.astype(complex), (basis @ small).astype(complex), ok


def _orthonormal(block: np.ndarray) -> np.ndarray:
    """An orthonormal basis of the columns of ``block`` (rank from the SVD)."""
    u, s, _ = np.linalg.svd(block, full_matrices=False)
    return u[:, s > 1e-10 * s.max(initial=0.0)] if s.size else u


def _core_modes(op: MonodromyOperator, center: int, width: int
                ) -> tuple[np.ndarray, np.ndarray]:
    """Eigenpairs of the core block of ``M``, embedded in the whole lattice."""
    n = op.params.N
    sites = np.unique(np.mod(np.arange(center - width, center + width + 1), n))
    rows = np.concatenate([sites, n + sites])
    columns = np.zeros((2 * n, rows.size))
    columns[rows, np.arange(rows.size)] = 1.0
    block = op.matmat(columns)[rows]
    values, small = scipy.linalg.eig(block)
    vectors = np.zeros((2 * n, rows.size), complex)
    vectors[rows] = small
    return values.astype(complex), vectors


def _merge(values: list[np.ndarray], vectors: list[np.ndarray], labels: list[str],
           tol: float = 1e-8) -> tuple[np.ndarray, np.ndarray, list[str]]:
    """One copy of each multiplier: the same value and the same vector (up to phase)."""
    out_v: list[complex] = []
    out_x: list[np.ndarray] = []
    out_l: list[str] = []
    for vals, vecs, label in zip(values, vectors, labels, strict=True):
        for j, lam in enumerate(vals):
            x = vecs[:, j] / np.linalg.norm(vecs[:, j])
            same = next((i for i, (mu, y) in enumerate(zip(out_v, out_x, strict=True))
                         if abs(mu - lam) <= tol * max(1.0, abs(lam))
                         and abs(np.vdot(y, x)) > 1 - 1e-6), None)
            if same is None:
                out_v.append(complex(lam))
                out_x.append(x)
                out_l.append(label)
    dim = vectors[0].shape[0] if vectors else 0
    matrix = np.array(out_x).T if out_x else np.zeros((dim, 0), complex)
    return np.array(out_v, complex), matrix, out_l


def krylov_eigen(op: MonodromyOperator, count: int = DEFAULT_COUNT, near: int = DEFAULT_NEAR,
                 center: int | None = None, core_width: int = DEFAULT_CORE_WIDTH,
                 seed: int = 0, symmetry: str | None = None) -> KrylovEigen:
    """The multipliers of the module docstring, with residuals and uncertainties.

    With the ``symmetry`` of a reversible orbit (``"in"``, ``"quad"``) the ``count``
    multipliers of largest modulus are sought through ``(M + M^-1)/2``
    (:func:`_reversible_extremes`): the real instabilities and those nearest +-1, where
    ARPACK on ``M`` itself converges slowly when every multiplier has modulus 1.
    ``M``'s own largest moduli are then computed with a few restarts only, for the
    oscillatory instabilities (complex quadruplets) that need not be extreme in ``A``.
    """
    if not (isinstance(count, int) and count >= 1):
        raise ValueError(f"count must be a positive integer, got {count!r}")
    dim = op.shape[0]
    n = dim // 2
    v0 = np.random.default_rng(seed).standard_normal(dim)
    found_v, found_x, labels = [], [], []
    converged = True
    searches = ((count, "LM", "largest"), (near, "LR", "near +1"), (near, "SR", "near -1"))
    if symmetry is not None:
        values, vectors, converged = _reversible_extremes(op, symmetry, count + 2 * near, v0)
        found_v.append(values)
        found_x.append(vectors)
        labels.append("near +-1 (M + M^-1)/2")
        searches = ((count, "LM", "largest"),)
    for k, which, label in searches:
        if k:
            values, vectors, ok = _arpack(op, k, which, v0,
                                          restarts=FEW_RESTARTS if symmetry else MAX_RESTARTS)
            found_v.append(values)
            found_x.append(vectors)
            labels.append(label)
            converged = converged and (ok or symmetry is not None)
    notes = [] if converged else [f"warning: not every wanted multiplier converged after "
                                  f"{op.products} products; their residuals set their "
                                  "uncertainty"]
    if center is not None and core_width > 0 and 2 * core_width + 1 < n:
        values, vectors = _core_modes(op, center, core_width)
        found_v.append(values)
        found_x.append(vectors)
        labels.append("localized")
    values, vectors, found_by = _merge(found_v, found_x, labels)
    images = op.matmat(vectors)
    residuals = np.linalg.norm(images - vectors * values[None, :], axis=0)
    # a reported multiplier is an eigenpair of the whole lattice to LOCALIZED_RESIDUAL
    keep = residuals <= LOCALIZED_RESIDUAL * np.maximum(1.0, np.abs(values))
    dropped = [b for b, k in zip(found_by, keep, strict=True) if not k]
    if dropped:
        counts = {b: dropped.count(b) for b in dict.fromkeys(dropped)}
        notes.append("dropped as not eigenpairs of the whole lattice (residual > "
                     f"{LOCALIZED_RESIDUAL:g}): " + ", ".join(f"{v} {k}"
                                                             for k, v in counts.items()))
    values, vectors, residuals = values[keep], vectors[:, keep], residuals[keep]
    found_by = [b for b, k in zip(found_by, keep, strict=True) if k]
    norm = max(1.0, float(np.max(np.linalg.norm(images[:, keep], axis=0), initial=1.0)),
               float(np.max(np.abs(values), initial=1.0)))
    half = n
    jx = np.vstack([vectors[half:], -vectors[:half]])  # J x
    on_circle = np.abs(np.abs(values) - 1.0) <= 1e-6
    condition = np.where(on_circle, np.abs(np.einsum("ij,ij->j", jx.conj(), vectors)), 1.0)
    error = np.maximum(residuals, dim * EPS * norm)
    uncertainty = np.minimum(error / np.maximum(condition, EPS), np.sqrt(error * norm))
    order = np.argsort(-np.abs(values), kind="stable")
    return KrylovEigen(values[order], vectors[:, order], residuals[order], condition[order],
                       uncertainty[order], [found_by[i] for i in order], op.products, norm,
                       notes)


def dense_cost_note(n_sites: int) -> str:
    """What the dense path would hold: the monodromy and its eigenvectors."""
    gib = 2 * (2 * n_sites) ** 2 * 8 / 2**30
    return f"dense: a {2 * n_sites} x {2 * n_sites} monodromy ({gib:.2g} GiB with eigenvectors)"


__all__ = ["ARPACK_TOL", "AUTO_KRYLOV_SITES", "DEFAULT_CORE_WIDTH", "DEFAULT_COUNT",
           "DEFAULT_NEAR", "KrylovEigen", "KrylovError", "MonodromyOperator", "choose_method",
           "dense_cost_note", "krylov_eigen", "krylov_spectrum"]


#: ``method="auto"`` of :func:`~floquet_breathers.stability.floquet_spectrum` goes
#: matrix-free above this many sites.  The dense path is faster at every size measured
#: (a single-site breather, wb/Omega = 10: 13 s against 152 s at N = 512, 70 s against
#: 501 s at N = 1024 on one core); Krylov's cost grows about as N^1.7 (its products as
#: N^0.8, each O(N)), the dense one as N^2 to N^3, so they meet near 10^4 sites - where
#: the dense matrix and its eigenvectors (about 3 (2N)^2 complex numbers, 7 GiB at
#: N = 6000) stop fitting in memory.  Above this the matrix-free path is the only one.
AUTO_KRYLOV_SITES = 6000


def choose_method(method: str, n_sites: int) -> str:
    """``"dense"`` or ``"krylov"`` for ``method`` in ``auto | dense | krylov``."""
    if method not in ("auto", "dense", "krylov"):
        raise ValueError(f"method must be 'auto', 'dense' or 'krylov', got {method!r}")
    if method == "auto":
        return "krylov" if n_sites > AUTO_KRYLOV_SITES else "dense"
    return method


def krylov_spectrum(orbit: Any, count: int = DEFAULT_COUNT, localization_radius: int = 2,
                    near: int = DEFAULT_NEAR, threads: int | None = None,
                    notes: list[str] | None = None) -> Any:
    """A :class:`~floquet_breathers.stability.FloquetSpectrum` of the multipliers
    :func:`krylov_eigen` finds (not all ``2N``) of the checked orbit ``orbit`` (a
    :class:`~floquet_breathers.orbits.protocol.StateOrbit`: state at ``t0``, period,
    ``n_steps``, scheme, centre, shift; its reversor, if any, only shapes the search): the
    verdict and ``max |lambda|`` from the ``count`` of largest modulus, Krein signatures,
    localization and groups as for the dense spectrum; ``symplecticity_error`` is measured
    on the subspace found, ``max |(M X)^H J (M X) - X^H J X|``; ``monodromy`` is empty
    (never formed)."""
    from floquet_breathers.integrators import evolve
    from floquet_breathers.stability.classify import (
        classify_multipliers,
        group_multipliers,
        pairing_error,
    )
    from floquet_breathers.stability.krein import krein_signatures
    from floquet_breathers.stability.localization import localization
    from floquet_breathers.stability.spectrum import FloquetSpectrum

    params, u0, p0, t0 = orbit.params, orbit.u0, orbit.p0, orbit.t0
    period, n_steps, scheme, shift = orbit.period, orbit.n_steps, orbit.scheme, orbit.shift
    # the lattice at rest has no centre; its modes are extended anyway
    center = 0 if orbit.center is None else int(orbit.center)
    symmetry = orbit.symmetry
    n = params.N
    op = MonodromyOperator(params, u0, p0, t0, period, n_steps, scheme, shift, threads)
    found = krylov_eigen(op, count=count, near=near, center=center,
                         symmetry=symmetry if shift == 0 else None)
    lam, vectors, thresholds = found.values, found.vectors, found.thresholds
    images = vectors * lam[None, :]  # M X = X Lambda up to the residuals
    jm = np.vstack([images[n:], -images[:n]])
    jx = np.vstack([vectors[n:], -vectors[:n]])
    sympl = float(np.max(np.abs(images.conj().T @ jm - vectors.conj().T @ jx), initial=0.0)
                  + 2 * np.max(found.residuals, initial=0.0) * found.norm_estimate)
    near_jordan = float(np.sqrt(max(float(np.max(found.residuals, initial=0.0)), EPS)
                                * found.norm_estimate))
    krein_tol = min(1e-3, max(1e-10, SAFETY * near_jordan))
    krein, krein_vals, vectors = krein_signatures(lam, vectors, thresholds, krein_tol,
                                                  SAFETY * near_jordan)
    participation, centre_w, localized = localization(vectors, n, center, localization_radius)
    verdict = classify_multipliers(lam, thresholds)
    u_end, p_end, _ = evolve(params, u0, p0, t0, period, n_steps, scheme, threads=threads)
    u_end, p_end = np.roll(u_end, -shift), np.roll(p_end, -shift)
    residual = float(max(np.max(np.abs(u_end - u0)), np.max(np.abs(p_end - p0))))
    score = np.divide(centre_w, participation, out=np.zeros_like(participation),
                      where=participation > 0)
    most = int(np.argmax(score)) if lam.size else -1
    counts = {label: found.found_by.count(label) for label in dict.fromkeys(found.found_by)}
    message = "; ".join([
        verdict.message,
        f"Krylov (matrix-free): {lam.size} of {2 * n} multipliers ("
        + ", ".join(f"{v} {k}" for k, v in counts.items()) + f"), {found.products} "
        f"tangent products; max residual {float(np.max(found.residuals, initial=0)):.2g}",
        *found.notes, *(notes or [])])
    return FloquetSpectrum(
        params=params, period=float(period), t0=float(t0), n_steps=int(n_steps),
        scheme=str(scheme), extended=False, symmetry=None, multipliers=lam,
        eigenvectors=vectors, krein=krein, krein_values=krein_vals, thresholds=thresholds,
        participation=participation, center_weight=centre_w, localized=localized,
        group=group_multipliers(lam, thresholds), stability=verdict.stability,
        max_abs=verdict.max_abs, tolerance=verdict.tolerance, symplecticity_error=sympl,
        matrix_error=float(np.max(found.residuals, initial=0.0)),
        pairing_error=pairing_error(lam) if lam.size else 0.0, orbit_residual=residual,
        stability_direct=verdict.stability, max_abs_direct=verdict.max_abs,
        mu=np.zeros(0, complex), mu_thresholds=np.zeros(0), mu_tolerance=float("nan"),
        most_localized=most, center=int(center), extended_unit_distance=float("nan"),
        monodromy=np.zeros((0, 0)), message=message, resolution=0.0, shift=int(shift))
