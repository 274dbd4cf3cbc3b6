"""Harmonic-balance residual of the lattice equations and its analytic Jacobian.

For coefficients ``c[k, n]`` of a :class:`~floquet_breathers.orbits.fourier_basis.FourierBasis`
(``u_n(t) = sum_k c[k, n] phi_k(t)``) the residual is the Galerkin projection of the
equations of motion ``u'' - F(u, t) = 0`` (paper eq. ``nonlinearscaled``), evaluated by
alternating frequency-time (AFT):

.. math::

    R_{k,n} = -(k w)^2 c_{k,n} - P_k\\big[F_n(S c, t)\\big],

``S`` the synthesis on the time grid, ``P_k`` the discrete projection, ``F`` from
:func:`floquet_breathers.model.energy.force`.  Its Jacobian is

.. math::

    \\frac{\\partial R_{k,n}}{\\partial c_{j,m}} = -(k w)^2 \\delta_{kj}\\delta_{nm}
        - P_k\\big[J_n(t)\\, \\phi_j\\big]\\, \\delta_{nm}
        - \\kappa\\, \\Delta_{nm}\\, \\delta_{kj},

with ``J_n = dF_n/du_n`` (on-site part, :func:`force_jacobian_diagonal`) and the chain's
Laplacian ``Delta`` (minus the number of bonds of a site on the diagonal - 2 on a ring
and with clamped ends, 1 at a free end - and 1 for neighbours) for harmonic, unmodulated
bonds.  The on-site blocks are dense ``size x size`` per site (Toeplitz +/- Hankel in the
cosine moments of ``J_n``), the coupling blocks are ``kappa`` times the identity, so the
matrix has ``N size^2 + 2 N size`` non-zeros.  FPU or modulated bonds replace
``kappa I`` by the dense blocks ``B_b = P_k[W_b''(r_b(t), t) phi_j]`` of every bond
(:func:`coupling_blocks`): ``-B_b`` between the bond's sites and ``+B_b`` on both their
diagonal blocks.  Unknowns are ordered site by site: ``x[n * size + k] = c[k, n]``.

A damped lattice (``u'' + gamma_n u' = F(u, t)``, the additive drive inside ``F``) needs the
full cosine-and-sine basis (damping breaks time reversal); its residual and Jacobian gain
the exact, linear damping term

.. math::

    R_{k,n} \\mathrel{+}= \\gamma_n (D c_n)_k, \\qquad
    \\frac{\\partial R_{k,n}}{\\partial c_{j,m}} \\mathrel{+}= \\gamma_n D_{kj} \\delta_{nm},

``D`` the derivative matrix of the basis (:meth:`.FourierBasis.derivative_matrix`:
``(a_k, b_k) -> (k w b_k, -k w a_k)``).  The drive is a constant of the Jacobian.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numpy.typing import NDArray

from floquet_breathers.model.energy import (
    bond_curvatures,
    bond_sites,
    force,
    force_jacobian_diagonal,
)
from floquet_breathers.model.params import LatticeParams
from floquet_breathers.orbits.fourier_basis import FourierBasis

Array = NDArray[np.float64]

#: Systems with at most this many unknowns are solved densely (LAPACK LU, (N size)^3 / 3
#: flops, 8 (N size)^2 bytes); larger ones by block elimination around the ring
#: (~7 N size^3 flops, ~N size^2 stored), with SuperLU as the fallback.
DENSE_LIMIT = 800

#: A pivot ratio min|U_ii| / max|U_ii| below this marks the Jacobian as singular.
SINGULAR_PIVOT_RATIO = 1e-14


class SingularJacobianError(ArithmeticError):
    """The harmonic-balance Jacobian is (numerically) singular; the message says why."""


def as_vector(coeffs: Array) -> Array:
    """(size, N) coefficients -> vector ordered site by site."""
    return np.ascontiguousarray(np.asarray(coeffs, dtype=float).T).ravel()


def as_coefficients(vector: Array, basis: FourierBasis, n_sites: int) -> Array:
    """Inverse of :func:`as_vector`: vector -> (size, N)."""
    return np.asarray(vector, dtype=float).reshape(n_sites, basis.size).T.copy()


def residual(params: LatticeParams, basis: FourierBasis, coeffs: Array) -> Array:
    """R[k, n] = -(k w)^2 c[k, n] + gamma_n (D c)[k, n] - P_k[F_n(u(t), t)] (module
    docstring), shape (size, N); the damping term only on a damped lattice."""
    c = np.asarray(coeffs, dtype=float)
    u = basis.synthesize(c)
    f = force(params, u, basis.times)
    k_w = (basis.harmonics * basis.omega)[:, None]
    out = -(k_w**2) * c - basis.project(f)
    if params.is_damped:
        out += (basis.derivative_matrix() @ c) * params.gamma[None, :]
    return out


def simple_bonds(params: LatticeParams) -> bool:
    """Harmonic, unmodulated bonds: the coupling blocks are ``kappa`` times the identity
    (and the ring's block elimination applies)."""
    return not (params.coupling_alpha or params.coupling_beta or params.coupling_epsilon)


def coupling_blocks(params: LatticeParams, basis: FourierBasis, coeffs: Array
                    ) -> Array | None:
    """``P_k[W_b''(r_b(t), t) phi_j]`` for every bond (shape (bonds, size, size), the
    order of :func:`~floquet_breathers.model.energy.bond_sites`), or None for simple
    bonds (``kappa I``).  With FPU or modulated bonds, bond ``b`` couples its sites by
    ``-B_b`` and adds ``B_b`` to the diagonal block of each of them."""
    if simple_bonds(params):
        return None
    u = basis.synthesize(np.asarray(coeffs, dtype=float))
    return basis.product_blocks(bond_curvatures(params, u, basis.times))


def bond_counts(params: LatticeParams) -> Array:
    """Number of bonds of every site (2 on a ring and with clamped ends; 1 at free ends)."""
    counts = np.full(params.N, 2.0)
    if params.boundary == "free":
        counts[[0, -1]] = 1.0
    return counts


def onsite_blocks(params: LatticeParams, basis: FourierBasis, coeffs: Array,
                  coupling: Array | None = None) -> Array:
    """Diagonal blocks dR_n/dc_n, shape (N, size, size), the bonds included: ``kappa``
    times the number of bonds of the site, or the site's bonds' ``coupling`` blocks
    (:func:`coupling_blocks`), and the damping ``gamma_n D`` of a damped lattice."""
    u = basis.synthesize(np.asarray(coeffs, dtype=float))
    # (M, N): even in t along a symmetric orbit, any in the full basis
    stiffness = force_jacobian_diagonal(params, u, basis.times)
    blocks = -basis.product_blocks(stiffness)
    if params.is_damped:
        blocks += params.gamma[:, None, None] * basis.derivative_matrix()[None]
    k_w2 = (basis.harmonics * basis.omega) ** 2
    idx = np.arange(basis.size)
    if coupling is None:
        blocks[:, idx, idx] -= k_w2[None, :] - params.kappa * bond_counts(params)[:, None]
        return blocks
    blocks[:, idx, idx] -= k_w2[None, :]
    left, right = bond_sites(params)
    for sites in (left, right):
        inside = (sites >= 0) & (sites < params.N)
        np.add.at(blocks, sites[inside], coupling[inside])
    return blocks


def _bond_pairs(params: LatticeParams) -> tuple[Array, Array, Array]:
    """(bond, left site, right site) of the bonds between two sites (no walls)."""
    left, right = bond_sites(params)
    inside = (left >= 0) & (right < params.N)
    return np.flatnonzero(inside), left[inside], right[inside]


def assemble_dense(params: LatticeParams, blocks: Array, coupling: Array | None = None
                   ) -> Array:
    """The full Jacobian as a dense array from the on-site blocks and the coupling."""
    n_sites, size, _ = blocks.shape
    if coupling is not None:
        return assemble_sparse(params, blocks, coupling).toarray()
    jac = np.zeros((n_sites * size, n_sites * size))
    for n in range(n_sites):
        jac[n * size:(n + 1) * size, n * size:(n + 1) * size] = blocks[n]
    if params.kappa != 0:
        idx = np.arange(size)
        rows, cols = np.nonzero(adjacency(params))
        for n, m in zip(rows, cols, strict=True):
            jac[n * size + idx, m * size + idx] -= params.kappa
    return jac


def assemble_sparse(params: LatticeParams, blocks: Array, coupling: Array | None = None
                    ) -> sp.csc_matrix:
    """The full Jacobian as a CSC sparse matrix."""
    n_sites, size, _ = blocks.shape
    jac = sp.block_diag(list(blocks), format="csc")
    if coupling is not None:
        bonds, left, right = _bond_pairs(params)
        off = sp.lil_matrix((n_sites * size, n_sites * size))
        for b, n, m in zip(bonds, left, right, strict=True):
            off[n * size:(n + 1) * size, m * size:(m + 1) * size] = -coupling[b]
            off[m * size:(m + 1) * size, n * size:(n + 1) * size] = -coupling[b]
        return (jac + off.tocsc()).tocsc()
    if params.kappa != 0:
        coupling = sp.kron(sp.csr_matrix(adjacency(params)), sp.identity(size))
        jac = (jac - params.kappa * coupling).tocsc()
    return jac


def adjacency(params: LatticeParams) -> Array:
    """Neighbour matrix of the chain (a ring, or a path for free and fixed ends)."""
    n_sites = params.N
    adj = np.zeros((n_sites, n_sites))
    idx = np.arange(n_sites - 1)
    adj[idx, idx + 1] = 1.0
    adj[idx + 1, idx] = 1.0
    if params.is_periodic:
        adj[0, n_sites - 1] = adj[n_sites - 1, 0] = 1.0
    return adj


def jacobian(params: LatticeParams, basis: FourierBasis, coeffs: Array,
             sparse: bool | None = None) -> Array | sp.csc_matrix:
    """dR/dc in the site-by-site ordering; dense or sparse (``None``: by size)."""
    coupling = coupling_blocks(params, basis, coeffs)
    blocks = onsite_blocks(params, basis, coeffs, coupling)
    if sparse is None:
        sparse = blocks.shape[0] * blocks.shape[1] > DENSE_LIMIT
    return (assemble_sparse(params, blocks, coupling) if sparse
            else assemble_dense(params, blocks, coupling))


LINEAR_SOLVERS = ("dense", "block", "sparse")

#: Relative residual |J x - b| / (|J| |x| + |b|) above which the block elimination
#: (no pivoting across sites) is not trusted and the sparse LU is used instead.
BLOCK_CHECK_TOL = 1e-11


@dataclass(frozen=True)
class LinearSolve:
    """Solution of J x = b with how it was obtained.

    ``pivot_ratio`` is min |U_ii| / max |U_ii| of the LU factors (a singularity
    indicator); ``relative_residual`` is |J x - b|_inf / (|J|_inf |x|_inf + |b|_inf).
    """

    x: Array
    method: str
    pivot_ratio: float
    relative_residual: float


def _pivot_ratio(diag: Array) -> float:
    diag = np.abs(diag)
    top = float(diag.max()) if diag.size else 0.0
    return float(diag.min()) / top if top > 0 else 0.0


def _check_pivots(ratio: float, method: str) -> None:
    if not np.isfinite(ratio) or ratio < SINGULAR_PIVOT_RATIO:
        raise SingularJacobianError(f"{method} LU pivot ratio min|U_ii|/max|U_ii| = {ratio:.3g}")


def apply_jacobian(params: LatticeParams, blocks: Array, x: Array,
                   coupling: Array | None = None) -> Array:
    """J x for the block structure (on-site blocks, -kappa I or the bonds' ``-coupling``
    blocks to the chain neighbours)."""
    n_sites, size, _ = blocks.shape
    xs = x.reshape(n_sites, size)
    out = np.einsum("nkj,nj->nk", blocks, xs)
    if coupling is not None:
        bonds, left, right = _bond_pairs(params)
        np.add.at(out, left, -np.einsum("bkj,bj->bk", coupling[bonds], xs[right]))
        np.add.at(out, right, -np.einsum("bkj,bj->bk", coupling[bonds], xs[left]))
        return out.ravel()
    if params.kappa != 0:
        neighbours = np.zeros_like(xs)
        neighbours[1:] += xs[:-1]
        neighbours[:-1] += xs[1:]
        if params.is_periodic:
            neighbours[0] += xs[-1]
            neighbours[-1] += xs[0]
        out -= params.kappa * neighbours
    return out.ravel()


def _block_cyclic_solve(kappa: float, blocks: Array, rhs: Array) -> tuple[Array, float]:
    """Solve the ring of dense blocks by block elimination with the last site as border.

    Sites 0..N-2 form a block-tridiagonal chain with off-diagonal ``c = -kappa``; the
    last site ``y`` couples to sites 0 and N-2.  Writing the chain solution as
    ``x = X - Z y`` (chain solves with right-hand sides ``b`` and the coupling ``E``),
    ``y`` solves ``(A_{N-1} - c (Z_0 + Z_{N-2})) y = b_{N-1} - c (X_0 + X_{N-2})``.
    Each chain step factorizes ``D_n = A_n - c^2 D_{n-1}^{-1}`` (partial pivoting inside
    the block only), about ``7 N size^3`` flops in all.
    """
    n_sites, size, _ = blocks.shape
    c = -kappa
    b = rhs.reshape(n_sites, size)
    length = n_sites - 1
    # right-hand sides of the chain: [b_n | E_n], E = c I at both chain ends
    rhs_chain = np.zeros((length, size, size + 1))
    rhs_chain[:, :, 0] = b[:length]
    eye = np.eye(size)
    rhs_chain[0, :, 1:] += c * eye
    rhs_chain[length - 1, :, 1:] += c * eye
    factors = []
    diags = []
    g = rhs_chain  # eliminated in place
    d = blocks[0].copy()
    for n in range(length):
        if n > 0:
            sol = sla.lu_solve(factors[-1], np.concatenate([c * eye, g[n - 1]], axis=1),
                               check_finite=False)
            d = blocks[n] - c * sol[:, :size]
            g[n] -= c * sol[:, size:]
        lu = sla.lu_factor(d, check_finite=False)
        factors.append(lu)
        diags.append(np.diag(lu[0]))
    x = np.empty_like(g)
    x[length - 1] = sla.lu_solve(factors[length - 1], g[length - 1], check_finite=False)
    for n in range(length - 2, -1, -1):
        x[n] = sla.lu_solve(factors[n], g[n] - c * x[n + 1], check_finite=False)
    big_x, big_z = x[:, :, 0], x[:, :, 1:]
    schur = blocks[-1] - c * (big_z[0] + big_z[length - 1])
    lu = sla.lu_factor(schur, check_finite=False)
    diags.append(np.diag(lu[0]))
    y = sla.lu_solve(lu, b[-1] - c * (big_x[0] + big_x[length - 1]), check_finite=False)
    out = np.empty((n_sites, size))
    out[:length] = big_x - np.einsum("nkj,j->nk", big_z, y)
    out[-1] = y
    return out.ravel(), _pivot_ratio(np.concatenate(diags))


def memory_estimate(n_sites: int, size: int, method: str | None = None) -> int:
    """Bytes held by one Newton step's linear solve (blocks, factors, right-hand sides)."""
    if method is None:
        method = "dense" if n_sites * size <= DENSE_LIMIT else "block"
    if method == "dense":
        return 8 * (2 * (n_sites * size) ** 2 + n_sites * size**2)
    return 8 * 4 * n_sites * size * (size + 1)


def solve_linear(params: LatticeParams, blocks: Array, rhs: Array,
                 method: str | None = None, coupling: Array | None = None) -> LinearSolve:
    """Solve J x = rhs for the Jacobian given by its on-site blocks (module docstring).

    ``method``: ``"dense"`` (LAPACK LU of the assembled matrix), ``"block"`` (the ring
    block elimination :func:`_block_cyclic_solve`, verified by its residual and replaced
    by the sparse LU when inaccurate; rings only) or ``"sparse"`` (SuperLU); ``None``
    picks dense up to :data:`DENSE_LIMIT` unknowns, else block on a ring and sparse for
    free or fixed ends.  ``coupling``: the bond blocks of FPU or modulated bonds
    (:func:`coupling_blocks`; the block elimination, written for ``kappa I``, then gives
    way to the sparse LU).  Raises :class:`SingularJacobianError`.
    """
    n_sites, size, _ = blocks.shape
    if method is None:
        method = "dense" if n_sites * size <= DENSE_LIMIT else "block"
    if method == "block" and (not params.is_periodic or coupling is not None):
        method = "sparse"
    if method not in LINEAR_SOLVERS:
        raise ValueError(f"linear solver must be one of {LINEAR_SOLVERS}, got {method!r}")
    rhs = np.asarray(rhs, dtype=float)
    kappa = params.kappa
    scale = float(np.max(np.abs(blocks).sum(axis=2))) + 2 * (
        kappa if coupling is None else float(np.max(np.abs(coupling).sum(axis=2))))

    def rel_res(x: Array) -> float:
        err = np.max(np.abs(apply_jacobian(params, blocks, x, coupling) - rhs))
        return float(err / (scale * np.max(np.abs(x)) + np.max(np.abs(rhs)) + 1e-300))

    with warnings.catch_warnings():
        # singular or ill-conditioned factors are detected by the pivot ratio below
        warnings.simplefilter("ignore", sla.LinAlgWarning)
        return _solve_linear(params, blocks, rhs, method, kappa, rel_res, coupling)


def _solve_linear(params: LatticeParams, blocks: Array, rhs: Array, method: str, kappa: float,
                  rel_res, coupling: Array | None) -> LinearSolve:
    if method == "block":
        try:
            x, ratio = _block_cyclic_solve(kappa, blocks, rhs)
        except (np.linalg.LinAlgError, ValueError):
            x, ratio = None, 0.0
        if x is not None and np.all(np.isfinite(x)) and ratio >= SINGULAR_PIVOT_RATIO:
            check = rel_res(x)
            if check <= BLOCK_CHECK_TOL:
                return LinearSolve(x, "block", ratio, check)
        method = "sparse"  # fall back: pivoting across sites
    if method == "dense":
        lu, piv = sla.lu_factor(assemble_dense(params, blocks, coupling), check_finite=False)
        ratio = _pivot_ratio(np.diag(lu))
        _check_pivots(ratio, "dense")
        x = sla.lu_solve((lu, piv), rhs, check_finite=False)
    else:
        try:
            lu = spla.splu(assemble_sparse(params, blocks, coupling), permc_spec="MMD_AT_PLUS_A")
        except RuntimeError as exc:  # SuperLU: "Factor is exactly singular"
            raise SingularJacobianError(f"sparse LU failed ({exc})") from exc
        ratio = _pivot_ratio(lu.U.diagonal())
        _check_pivots(ratio, "sparse")
        x = lu.solve(rhs)
    if not np.all(np.isfinite(x)):
        raise SingularJacobianError(f"{method} solve gave non-finite values")
    return LinearSolve(x, method, ratio, rel_res(x))
