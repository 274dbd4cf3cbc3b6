"""Compiled (numba) splitting kernels for any Klein-Gordon lattice and its tangent map.

The lattice (:mod:`floquet_breathers.model.params`) is data for one set of kernels:

* on-site ``V_n = (a + c cos theta_n) u^2/2 + (b0 + b1 cos theta_n) G(u)`` with
  ``theta_n = alpha_n - Omega t``, ``alpha_n = h n + phi``; the shape ``G`` is chosen by
  ``kind`` (:data:`floquet_breathers.model.potentials.KIND_CANTILEVER` ...) with its
  coefficients ``coef``, or, for a user potential, given by three compiled functions
  G, G', G'' (numba dispatchers, compiled into a specialization of the kernels, or
  ``cfunc`` pointers of signature ``float64(float64)``);
* bonds ``W_b = kappa_b r^2/2 + alpha3 r^3/3 + beta4 r^4/4``, ``r_b = u_{b+1} - u_b``,
  ``kappa_b = kappa (1 + eps cos(beta_b - Omega t))``, ``beta_b = h (b + 1/2) + phi``;
* ends: ``boundary`` 0 periodic, 1 free, 2 fixed (module constants below);
* damping ``gamma_n`` (``gamma``, empty for none) and the additive drive
  ``A_n cos(omega_d t + psi_n)`` (``drive_cos = A_n cos psi_n``,
  ``drive_sin = A_n sin psi_n``, empty for none; ``omega_d``), with an optional linear
  sweep of its frequency (``chirp``, empty for none; the phase ``theta(t)`` of
  :func:`floquet_breathers.model.chirp.chirp_phase` replaces ``omega_d t`` and
  ``omega(t)`` the ``omega_d`` of ``dV_d/dt``; state kernels only: a chirped drive has no
  period, so no tangent map is asked of it).

The damped, driven lattice ``u'' + gamma u' = F(u, t) + D(t)`` splits into a kick by
``F + D`` (the drive is the potential ``V_d = -D(t) . u``, so the kick stays exact and
``E`` takes ``-dV_d/dt``) and a drift that is the exact flow of ``u' = p, p' = -gamma p``:
``u += (1 - exp(-gamma h))/gamma p, p *= exp(-gamma h)``.  Both vector fields keep the
structure of the Runge-Kutta-Nystrom splitting (``[B, [B, [B, A]]] = 0``: the kick depends
on the coordinates only and the drift is affine in the momenta), so every scheme keeps its
order; the drift's Jacobian has determinant ``exp(-gamma h)``, so the step is conformally
symplectic.  The drift's kinetic-energy loss ``(1 - exp(-2 gamma h)) p^2/2`` is exactly
the energy the damping takes in that stage; it is added to ``E``, so ``K = H + E`` (``H``
with the drive's potential) is the conserved energy balance of a damped, driven run too.
With ``gamma`` and ``drive_cos`` empty the kernels run the Hamiltonian arithmetic unchanged.

The numbers and arrays travel in one tuple ``model`` (built by
:func:`.lattice_model.kernel_model`, see :data:`MODEL_FIELDS`), the user potential's
functions in a second one, ``user`` (:data:`USER_FIELDS`, :func:`.lattice_model.kernel_user`).
Kept apart for the cost of a call: numba's dispatcher types a tuple of numbers and arrays
in C from a fingerprint, but one that holds a function in Python, element by element
(measured under load: 150-180 us a call for the 23 entries with the functions inside,
about 1 us for the numbers and arrays alone, some tens of us for the three functions).
``cos_alpha``, ``sin_alpha`` (sites) and ``cos_beta``,
``sin_beta`` (bonds, ``N + 1`` entries: entry ``n`` is the bond left of site ``n``, entry
``n + 1`` the bond right of it; on a ring entries 0 and N are the same bond) are
precomputed once per run, so a kick costs one ``cos`` / ``sin`` of ``Omega t``.

State arrays are updated in place.  ``energy`` is the extended-phase-space momentum
``E`` (``K = H + E`` is conserved); it is a length-1 array so it can be updated in place.

Tangent vectors are stored as the columns of ``du`` (N x m), ``dp`` (N x m) and, for the
extended system, ``dt_row`` (m) and ``de_row`` (m): the variations of u, p, t and E.
Each kick and drift is applied to them with its exact Jacobian, so the propagated
matrix is the Jacobian of the numerical map and symplectic to round-off.  One kernel,
:func:`evolve_tangent`, serves the state alone (``m = 0`` columns, optionally sampled)
and the state with its tangent; the physics of a site is in the inline helpers
:func:`_onsite_terms` and :func:`_bond_terms` that every loop calls.
"""

from __future__ import annotations

import math
import sys
import types
import warnings
from typing import Any

import numpy as np
from numba import cfunc, njit, prange
from numba.core.dispatcher import Dispatcher
from numba.core.errors import NumbaExperimentalFeatureWarning

from floquet_breathers.integrators import numba_cache
from floquet_breathers.model.chirp import chirp_phase
from floquet_breathers.model.potentials import (
    KIND_CANTILEVER,
    KIND_MORSE,
    KIND_POLY,
    KIND_SINE_GORDON,
)

#: Whether the kernels use numba's disk cache: True unless no cache folder is writable
#: (:mod:`floquet_breathers.integrators.numba_cache`, a read-only system-wide install).
KERNEL_CACHE = numba_cache.configure(__file__)

# The user-potential slots hold first-class functions (cfunc pointers for the built-in
# shapes' placeholders); numba labels them experimental at every compilation.
warnings.filterwarnings("ignore", message="First-class function type feature is experimental",
                        category=NumbaExperimentalFeatureWarning)

PERIODIC = 0
FREE = 1
FIXED = 2
BOUNDARY_CODES = {"periodic": PERIODIC, "free": FREE, "fixed": FIXED}

#: Order of the entries of the ``model`` tuple taken by every kernel.
MODEL_FIELDS = ("kind", "coef", "a", "c", "b0", "b1", "omega", "cos_alpha", "sin_alpha",
                "kappa", "eps", "alpha3", "beta4", "boundary", "cos_beta", "sin_beta", "gamma",
                "drive_cos", "drive_sin", "omega_d", "chirp")

#: Order of the entries of the ``user`` tuple taken by every kernel beside ``model``.
USER_FIELDS = ("user_value", "user_slope", "user_curvature")


#: The chirp's phase integral, inlined into the kernels (one implementation with the model's).
_chirp_phase = njit(cache=KERNEL_CACHE, inline="always")(chirp_phase)


@njit(cache=KERNEL_CACHE, inline="always")
def drive_phase(t, omega_d, chirp):
    """``(theta(t), omega(t))`` of the drive: ``(omega_d t, omega_d)`` or the chirp's."""
    if chirp.shape[0] == 0:
        return omega_d * t, omega_d
    return _chirp_phase(t, chirp[0], chirp[1], chirp[2], chirp[3], chirp[4])


@cfunc("float64(float64)", cache=KERNEL_CACHE)
def no_user_function(x):  # pragma: no cover - a placeholder, never called by the kernels
    """Placeholder for the user-potential slots of built-in potentials."""
    return 0.0


#: The ``user`` tuple of a built-in potential.
NO_USER = (no_user_function, no_user_function, no_user_function)


# Minimax coefficients of sin and cos on [-pi/4, pi/4] (the fdlibm kernels __kernel_sin,
# __kernel_cos) and a two-part pi/2 for Cody-Waite range reduction.
_S1, _S2, _S3 = -1.66666666666666324348e-01, 8.33333333332248946124e-03, -1.98412698298579493134e-04
_S4, _S5, _S6 = 2.75573137070700676789e-06, -2.50507602534068634195e-08, 1.58969099521155010221e-10
_C1, _C2, _C3 = 4.16666666666666019037e-02, -1.38888888888741095749e-03, 2.48015872894767294178e-05
_C4, _C5, _C6 = -2.75573143513906633035e-07, 2.08757232129817482790e-09, -1.13596475577881948265e-11
_PIO2_HI, _PIO2_LO = 1.57079632673412561417e+00, 6.07710050650619224932e-11
_TWO_OVER_PI = 6.36619772367581382433e-01
_ROUNDER = 6755399441055744.0  # 1.5 * 2^52: x + it - it rounds x to an integer


@njit(cache=KERNEL_CACHE, inline="always")
def sincos(x):
    """(sin x, cos x) in one go, to about one ulp, for the sine-Gordon shape.

    ``x = k pi/2 + r`` with ``|r| <= pi/4``: ``k`` rounded with the 1.5 * 2^52 trick and
    ``r`` by Cody-Waite with a two-part pi/2 (exact enough for ``|x| < 1e5``; larger or
    non-finite arguments use the math library), then the polynomials of the module
    constants by Estrin's scheme (short dependency chains) and the quadrant ``k mod 4``
    without branches.  About twice as fast as a ``math.sin`` and a ``math.cos``.
    """
    if not abs(x) < 1e5:
        return math.sin(x), math.cos(x)
    k = (x * _TWO_OVER_PI + _ROUNDER) - _ROUNDER
    r = (x - k * _PIO2_HI) - k * _PIO2_LO
    z = r * r
    z2 = z * z
    z4 = z2 * z2
    s = r + r * z * ((_S1 + _S2 * z) + z2 * (_S3 + _S4 * z) + z4 * (_S5 + _S6 * z))
    c = 1.0 - 0.5 * z + z2 * ((_C1 + _C2 * z) + z2 * (_C3 + _C4 * z) + z4 * (_C5 + _C6 * z))
    quadrant = int(k) & 3
    swap = float(quadrant & 1)
    sin_sign = 1.0 - 2.0 * float(quadrant >> 1)
    cos_sign = 1.0 - 2.0 * float(((quadrant + 1) >> 1) & 1)
    return (sin_sign * ((1.0 - swap) * s + swap * c),
            cos_sign * ((1.0 - swap) * c + swap * s))


@njit(cache=KERNEL_CACHE, inline="always")
def _shape_terms(kind, coef, un, user_value, user_slope, user_curvature, need_value=True,
                 need_curvature=True):
    """(G'(u), G(u), G''(u)) of the on-site shape at displacement ``un``.

    A user potential's functions are calls through pointers that the compiler cannot
    drop, so ``G`` (needed only for dV/dt of a modulated shape) and ``G''`` (only for the
    tangent map) are called only when asked for (0 otherwise); for the built-in shapes the
    unused values cost nothing.
    """
    if kind == KIND_CANTILEVER:  # coef = (d0^2, 1/d0)
        d0sq = coef[0]
        inv_r = 1.0 / math.sqrt(un * un + d0sq)
        inv_r3 = inv_r * inv_r * inv_r
        return un * inv_r3, coef[1] - inv_r, (d0sq - 2.0 * un * un) * inv_r3 * inv_r * inv_r
    if kind == KIND_POLY:  # G = sum_k c_k u^k / k; coef = (c_k, c_k / k, (k - 1) c_k), Horner
        terms = coef.shape[0] // 3
        if terms == 3:  # degree 4 (phi4, linear, quartic poly): straight-line Horner
            return (un * (coef[0] + un * (coef[1] + un * coef[2])),
                    un * un * (coef[3] + un * (coef[4] + un * coef[5])),
                    coef[6] + un * (coef[7] + un * coef[8]))
        slope_acc = 0.0
        value_acc = 0.0
        curv_acc = 0.0
        for i in range(terms - 1, -1, -1):
            slope_acc = slope_acc * un + coef[i]
            value_acc = value_acc * un + coef[terms + i]
            curv_acc = curv_acc * un + coef[2 * terms + i]
        return slope_acc * un, value_acc * un * un, curv_acc
    if kind == KIND_MORSE:  # coef = (D, b)
        e = math.exp(-coef[1] * un)
        one_minus = 1.0 - e
        two_db = 2.0 * coef[0] * coef[1]
        return two_db * e * one_minus, coef[0] * one_minus * one_minus, \
            two_db * coef[1] * e * (2.0 * e - 1.0)
    if kind == KIND_SINE_GORDON:
        sin_u, cos_u = sincos(un)
        return sin_u, 1.0 - cos_u, cos_u
    return (user_slope(un), user_value(un) if need_value else 0.0,
            user_curvature(un) if need_curvature else 0.0)


@njit(cache=KERNEL_CACHE, inline="always")
def _bond_terms(r, kappa, eps, alpha3, beta4, cos_beta_b, sin_beta_b, c_om, s_om):
    """(W'(r), W''(r), kappa eps sin theta_b, kappa eps cos theta_b) of one bond."""
    k = kappa
    k_sin = 0.0
    k_cos = 0.0
    if eps != 0.0:
        cos_b = cos_beta_b * c_om + sin_beta_b * s_om
        sin_b = sin_beta_b * c_om - cos_beta_b * s_om
        k_cos = kappa * eps * cos_b
        k_sin = kappa * eps * sin_b
        k = kappa + k_cos
    f = k * r
    stiff = k
    if alpha3 != 0.0 or beta4 != 0.0:
        f += r * r * (alpha3 + beta4 * r)
        stiff += r * (2.0 * alpha3 + 3.0 * beta4 * r)
    return f, stiff, k_sin, k_cos


@njit(cache=KERNEL_CACHE, inline="always")
def _neighbours(u, n, n_sites, boundary):
    """(u_{n-1}, u_{n+1}) with the ends' ghost values: the ring's other end, the clamped
    value 0, or u_n itself at a free end (a bond of zero stretch, i.e. no bond)."""
    un = u[n]
    if n > 0:
        left = u[n - 1]
    elif boundary == PERIODIC:
        left = u[n_sites - 1]
    elif boundary == FIXED:
        left = 0.0
    else:
        left = un
    if n + 1 < n_sites:
        right = u[n + 1]
    elif boundary == PERIODIC:
        right = u[0]
    elif boundary == FIXED:
        right = 0.0
    else:
        right = un
    return left, right


@njit(cache=KERNEL_CACHE, inline="always")
def _onsite_terms(kind, coef, un, cos_th, sin_th, a, c, b0, b1, user, need_curvature=True):
    """On-site force ``-dV_n/du``, ``(dV_n/dt) / Omega``, ``d2V_n/du2``,
    ``(d2V_n/(du dt)) / Omega`` and ``(d2V_n/dt2) / Omega^2`` at ``un`` (the curvature
    only with ``need_curvature``)."""
    g, big_g, g_prime = _shape_terms(kind, coef, un, user[0], user[1], user[2], b1 != 0.0,
                                     need_curvature)
    mod_b = b0 + b1 * cos_th
    if c == 0.0:  # the cantilever and whole-potential modulation: no harmonic term
        return (-a * un - mod_b * g, sin_th * b1 * big_g, a + mod_b * g_prime,
                sin_th * b1 * g, -cos_th * b1 * big_g)
    mod_a = a + c * cos_th
    half_u2 = 0.5 * un * un
    return (-mod_a * un - mod_b * g, sin_th * (c * half_u2 + b1 * big_g),
            mod_a + mod_b * g_prime, sin_th * (c * un + b1 * g),
            -cos_th * (c * half_u2 + b1 * big_g))


@njit(cache=KERNEL_CACHE, inline="always")
def _drive_terms(force, un, drive_cos_n, drive_sin_n, c_d, s_d):
    """(force + D_n(t), u_n dD_n/dt / (-omega_d)) of the drive ``D_n = A_n cos(omega_d t +
    psi_n)`` at a site (``c_d, s_d = cos, sin(omega_d t)``): ``dV_d/dt = omega_d`` times the
    second value, for ``V_d = -D_n u_n``."""
    return (force + (drive_cos_n * c_d - drive_sin_n * s_d),
            un * (drive_cos_n * s_d + drive_sin_n * c_d))


@njit(cache=KERNEL_CACHE)
def damping_flows(gamma, drift, dt):
    """The exact flow of ``u' = p, p' = -gamma_n p`` over every drift ``drift[i] dt``:
    ``(shift, decay, loss)`` (each ``stages x N``) with ``u += shift p``,
    ``p *= decay = exp(-gamma h)``, ``shift = (1 - exp(-gamma h)) / gamma`` (``h`` at
    ``gamma = 0``) and the energy taken, ``loss p^2``, ``loss = (1 - exp(-2 gamma h))/2``."""
    n_stages = drift.shape[0]
    n_sites = gamma.shape[0]
    shift = np.empty((n_stages, n_sites))
    decay = np.empty((n_stages, n_sites))
    loss = np.empty((n_stages, n_sites))
    for i in range(n_stages):
        h = drift[i] * dt
        for n in range(n_sites):
            g = gamma[n]
            if g == 0.0:
                shift[i, n] = h
                decay[i, n] = 1.0
                loss[i, n] = 0.0
            else:
                shift[i, n] = -math.expm1(-g * h) / g
                decay[i, n] = math.exp(-g * h)
                loss[i, n] = -0.5 * math.expm1(-2.0 * g * h)
    return shift, decay, loss


#: Sites per block of the state-alone kernel (the unit of work of a thread).
STATE_BLOCK_SITES = 2048


@njit(cache=KERNEL_CACHE, inline="always")
def _site_force(un, left, right, cos_alpha_n, sin_alpha_n, cos_beta_l, sin_beta_l, cos_beta_r,
                sin_beta_r, c_om, s_om, simple_bonds, kind, coef, a, c, b0, b1, user, kappa, eps,
                alpha3, beta4):
    """(F_n, dV/dt / Omega) of a site at ``un`` with neighbours ``left``, ``right`` (the
    state-alone kick).  Harmonic unmodulated bonds (``simple_bonds``, the paper's chain)
    are the discrete Laplacian; general bonds evaluate both bonds of the site (the right
    one's ``dV/dt`` is the site's).  Scalars in, scalars out: the hot loops stay free of
    array reference counting."""
    cos_th = cos_alpha_n * c_om + sin_alpha_n * s_om
    sin_th = sin_alpha_n * c_om - cos_alpha_n * s_om
    force, dv, _, _, _ = _onsite_terms(kind, coef, un, cos_th, sin_th, a, c, b0, b1, user,
                                       False)
    if simple_bonds:
        return force + kappa * (left + right - 2.0 * un), dv
    r_right = right - un
    f_right, _, ks_right, _ = _bond_terms(r_right, kappa, eps, alpha3, beta4, cos_beta_r,
                                          sin_beta_r, c_om, s_om)
    f_own_left, _, _, _ = _bond_terms(un - left, kappa, eps, alpha3, beta4, cos_beta_l,
                                      sin_beta_l, c_om, s_om)
    return force + f_right - f_own_left, dv + ks_right * 0.5 * r_right * r_right


def _evolve_tangent(state, tangent, steps, scheme, model, user, sampling):
    """Advance the state and its tangent columns together (in place); ``du`` with no
    columns advances the state alone.  Returns the number of samples written.

    Parameters
    ----------
    state : tuple
        ``(u, p, energy)``: the state (N each) and ``E`` (length 1), updated in place.
    tangent : tuple
        ``(du, dp, dt_row, de_row, extended)``: the tangent columns (module docstring;
        ``du`` N x 0 for the state alone) and whether they are those of the extended
        system.
    steps : tuple
        ``(t0, dt, n_steps, first_step)``: ``n_steps`` steps of ``dt``, ``first_step``
        steps already taken from ``t0``.
    scheme : tuple
        ``(kick, drift, stage_time, fsal)`` (:meth:`.schemes.Scheme.arrays`).
    model : tuple
        The lattice (:data:`MODEL_FIELDS`).
    user : tuple
        A user potential's functions (:data:`USER_FIELDS`; :data:`NO_USER` otherwise).
    sampling : tuple
        ``(steps_per_sample, u_out, p_out, e_out)`` (:data:`NO_SAMPLING` for none).

    Samples: with ``steps_per_sample > 0`` the state after every ``steps_per_sample``
    steps goes into row ``j`` of ``u_out``, ``p_out``, ``e_out`` (the state at
    ``t0 + (first_step + (j + 1) steps_per_sample) dt``); the first and last kicks are not
    merged across a sample, so every sample is a complete step, and the run stops at the
    first sample that is not finite.

    A step is the composition of kicks and drifts of the scheme (``kick``, ``drift``,
    ``stage_time``: :meth:`.schemes.Scheme.arrays`).  Stage times are computed from the
    step index, ``t = t0 + (first_step + k + c_i) dt``, so no round-off accumulates in
    ``t`` and a run cut at samples into calls (``first_step`` the steps already taken:
    streamed, checkpointed, resumed) takes exactly the steps of an uncut one.  With
    ``fsal`` the last kick of a step is merged with the first kick of the next one.

    The state alone goes in blocks of :data:`STATE_BLOCK_SITES` contiguous sites (one
    block below twice that): a stage kicks a block's sites (:func:`_site_force`) and then
    drifts them, in one pass; the neighbours of the block's two end sites are read,
    before the stage, into ghost values (with the lattice ends' ghosts of
    :func:`_neighbours`), since the next block may drift first.  The blocks' ``dV/dt``
    sums are added in block order, so the result depends on N only, not on the threads.

    With tangent columns, a kick (``p += w F(u, t)``, ``E -= w dV/dt``) leaves u
    unchanged, so the state and the tangent update share one pass over the sites;
    general bonds roll from the left bond of a site to its right bond, so each is
    evaluated once.  The tangent update of every kick uses the state before that kick,
    and that of every drift the momenta after the preceding kick, so the tangent is the
    exact derivative of the numerical map.  ``d2V/(du_n dt)`` and ``d2V/dt2`` enter only
    the extended system's t and E rows.

    The stages are written out in this one function, not split into helpers: a helper
    taking the arrays costs reference counting per call, more than a small lattice's
    whole kick, and helpers inlined with the tuples made the loops slower (measured at
    N = 16: 30 % with tangent columns, 80 % for the state alone).  The arguments are
    tuples, one per job, so that the dispatcher types them in C (module docstring).

    Compiled twice (:func:`evolve_tangent` and :func:`evolve_tangent_threaded`): the
    state alone's blocks are a ``prange`` loop, run on all numba threads by the threaded
    twin (one fork and join per stage) and as a plain loop by the serial one; the two
    give identical numbers.
    """
    u, p, energy = state
    du, dp, dt_row, de_row, extended = tangent
    t0, dt, n_steps, first_step = steps
    kick, drift, stage_time, fsal = scheme
    steps_per_sample, u_out, p_out, e_out = sampling
    (kind, coef, a, c, b0, b1, omega, cos_alpha, sin_alpha, kappa, eps, alpha3, beta4,
     boundary, cos_beta, sin_beta, gamma, drive_cos, drive_sin, omega_d, chirp) = model
    n_sites = u.shape[0]
    m = du.shape[1]
    n_stages = kick.shape[0]
    damped = gamma.shape[0] > 0
    driven = drive_cos.shape[0] > 0
    shift, decay, loss = damping_flows(gamma, drift, dt)
    uniform = damped  # one gamma for all sites: the state-alone drift takes scalars
    for n in range(gamma.shape[0]):
        if gamma[n] != gamma[0]:
            uniform = False
    simple_bonds = eps == 0.0 and alpha3 == 0.0 and beta4 == 0.0
    # the state alone: contiguous blocks of sites, fixed by N only (so the threaded and
    # serial kernels add dV/dt in the same order)
    n_blocks = max(1, n_sites // STATE_BLOCK_SITES) if m == 0 else 1
    block_start = np.empty(n_blocks + 1, np.uint64)
    for b in range(n_blocks + 1):
        block_start[b] = (b * n_sites) // n_blocks
    one = np.uint64(1)
    ghost_left = np.empty(n_blocks)
    ghost_right = np.empty(n_blocks)
    block_dvdt = np.empty(n_blocks)
    block_drive = np.empty(n_blocks)
    block_loss = np.empty(n_blocks)
    written = 0
    for k in range(n_steps):
        # FSAL merges the last kick of step k with the first of step k + 1, except where a
        # sample is taken between them
        merged_before = fsal and k > 0 and not (steps_per_sample > 0
                                                 and k % steps_per_sample == 0)
        merge_after = fsal and k < n_steps - 1 and not (steps_per_sample > 0
                                                        and (k + 1) % steps_per_sample == 0)
        for i in range(n_stages):
            w = kick[i]
            if i == 0 and merged_before:
                w = 0.0  # already applied, merged into the last kick of the previous step
            if i == n_stages - 1 and merge_after:
                w += kick[0]
            c_om = 1.0
            s_om = 0.0
            c_d = 1.0
            s_d = 0.0
            omega_now = omega_d
            if w != 0.0:
                t = t0 + (first_step + k + stage_time[i]) * dt
                c_om = math.cos(omega * t)
                s_om = math.sin(omega * t)
                if driven:
                    theta_d, omega_now = drive_phase(t, omega_d, chirp)
                    c_d = math.cos(theta_d)
                    s_d = math.sin(theta_d)
            wk = w * dt
            wd = drift[i] * dt
            if m == 0 and (w != 0.0 or wd != 0.0):  # the state alone, block by block
                dvdt = 0.0
                if w != 0.0 and not simple_bonds and boundary == FIXED:
                    # the wall bond left of site 0 is not the right bond of any site
                    r_wall = u[0]
                    _, _, ks_wall, _ = _bond_terms(
                        r_wall, kappa, eps, alpha3, beta4, cos_beta[0], sin_beta[0], c_om, s_om)
                    dvdt += ks_wall * 0.5 * r_wall * r_wall
                # the neighbours of each block's end sites before this stage: other blocks
                # drift while this one is kicked
                for b in range(1, n_blocks):
                    ghost_left[b] = u[block_start[b] - one]
                    ghost_right[b - 1] = u[block_start[b]]
                # the lattice ends: the ring's other end, a clamped 0, or the site itself
                # at a free end (a bond of zero stretch), as in _neighbours
                ghost_left[0] = (u[n_sites - 1] if boundary == PERIODIC
                                 else 0.0 if boundary == FIXED else u[0])
                ghost_right[n_blocks - 1] = (u[0] if boundary == PERIODIC
                                             else 0.0 if boundary == FIXED else u[n_sites - 1])
                for b in prange(n_blocks):
                    # the kicks of the block's sites, then their drifts.  Written out here:
                    # a helper taking the arrays costs reference counting per call, more
                    # than a small lattice's whole stage.  Unsigned indices spare every
                    # array access its negative-index check (15 % of the loop).
                    lo = block_start[b]
                    hi = block_start[b + 1]
                    last = hi - one
                    block_sum = 0.0
                    drive_sum = 0.0
                    loss_sum = 0.0
                    if wk != 0.0:
                        # the first site, the inner sites (no end logic), the last site
                        right = u[lo + one] if last > lo else ghost_right[b]
                        force, dv = _site_force(
                            u[lo], ghost_left[b], right, cos_alpha[lo], sin_alpha[lo],
                            cos_beta[lo], sin_beta[lo], cos_beta[lo + one], sin_beta[lo + one],
                            c_om, s_om, simple_bonds, kind, coef, a, c, b0, b1, user, kappa, eps,
                            alpha3, beta4)
                        p[lo] += wk * force
                        block_sum += dv
                        if simple_bonds:  # its own loop: no bond phases to load
                            for n in range(lo + one, last):
                                force, dv = _site_force(
                                    u[n], u[n - one], u[n + one], cos_alpha[n], sin_alpha[n], 1.0,
                                    0.0, 1.0, 0.0, c_om, s_om, True, kind, coef, a, c, b0, b1,
                                    user, kappa, eps, alpha3, beta4)
                                p[n] += wk * force
                                block_sum += dv
                        else:
                            for n in range(lo + one, last):
                                force, dv = _site_force(
                                    u[n], u[n - one], u[n + one], cos_alpha[n], sin_alpha[n],
                                    cos_beta[n], sin_beta[n], cos_beta[n + one],
                                    sin_beta[n + one], c_om, s_om, False, kind, coef, a, c, b0,
                                    b1, user, kappa, eps, alpha3, beta4)
                                p[n] += wk * force
                                block_sum += dv
                        if last > lo:
                            force, dv = _site_force(
                                u[last], u[last - one], ghost_right[b], cos_alpha[last],
                                sin_alpha[last], cos_beta[last], sin_beta[last], cos_beta[hi],
                                sin_beta[hi], c_om, s_om, simple_bonds, kind, coef, a, c, b0, b1,
                                user, kappa, eps, alpha3, beta4)
                            p[last] += wk * force
                            block_sum += dv
                        if driven:
                            # the drive's kick in a pass of its own, so that the loops
                            # above stay those of a lattice without a drive (a test per
                            # site there cost 5-10 % of the undriven kernel)
                            for n in range(lo, hi):
                                drive_force, dv_d = _drive_terms(0.0, u[n], drive_cos[n],
                                                                 drive_sin[n], c_d, s_d)
                                p[n] += wk * drive_force
                                drive_sum += dv_d
                    if wd != 0.0:
                        if uniform:  # the exact damped drift (module docstring)
                            shift_i = shift[i, 0]
                            decay_i = decay[i, 0]
                            # the sum of p^2 in two interleaved halves: two short
                            # dependency chains instead of one long one
                            even = 0.0
                            odd = 0.0
                            pairs_end = lo + ((hi - lo) // np.uint64(2)) * np.uint64(2)
                            for n in range(lo, pairs_end, 2):
                                p0 = p[n]
                                p1 = p[n + one]
                                u[n] += shift_i * p0
                                u[n + one] += shift_i * p1
                                p[n] = p0 * decay_i
                                p[n + one] = p1 * decay_i
                                even += p0 * p0
                                odd += p1 * p1
                            if pairs_end < hi:
                                pn = p[pairs_end]
                                u[pairs_end] += shift_i * pn
                                p[pairs_end] = pn * decay_i
                                even += pn * pn
                            loss_sum = loss[i, 0] * (even + odd)
                        elif damped:
                            for n in range(lo, hi):
                                pn = p[n]
                                u[n] += shift[i, n] * pn
                                p[n] = pn * decay[i, n]
                                loss_sum += loss[i, n] * pn * pn
                        else:
                            for n in range(lo, hi):
                                u[n] += wd * p[n]
                    block_dvdt[b] = block_sum
                    block_drive[b] = drive_sum
                    block_loss[b] = loss_sum
                if w != 0.0:
                    for b in range(n_blocks):
                        dvdt += block_dvdt[b]
                    energy[0] -= wk * omega * dvdt
                    if driven:
                        drive_total = 0.0
                        for b in range(n_blocks):
                            drive_total += block_drive[b]
                        energy[0] -= wk * omega_now * drive_total
                if wd != 0.0 and damped:
                    loss_total = 0.0
                    for b in range(n_blocks):
                        loss_total += block_loss[b]
                    energy[0] += loss_total
            elif m > 0:  # the state and its tangent columns
                if w != 0.0:
                    dvdt = 0.0
                    d2v_dt2 = 0.0
                    drive_sum = 0.0
                    drive_d2 = 0.0
                    if not simple_bonds and boundary == FIXED:
                        # the wall bond left of site 0 is not the right bond of any site
                        r_wall = u[0]
                        _, _, ks_wall, kc_wall = _bond_terms(
                            r_wall, kappa, eps, alpha3, beta4, cos_beta[0], sin_beta[0], c_om,
                            s_om)
                        dvdt += ks_wall * 0.5 * r_wall * r_wall
                        d2v_dt2 -= kc_wall * 0.5 * r_wall * r_wall
                    # the bond left of site 0 (zero stretch at a free end), rolled along
                    left0, _ = _neighbours(u, 0, n_sites, boundary)
                    r_left = u[0] - left0
                    f_left, k_left, ks_left, _ = _bond_terms(
                        r_left, kappa, eps, alpha3, beta4, cos_beta[0], sin_beta[0], c_om,
                        s_om)
                    for n in range(n_sites):
                        un = u[n]
                        left, right = _neighbours(u, n, n_sites, boundary)
                        cos_th = cos_alpha[n] * c_om + sin_alpha[n] * s_om
                        sin_th = sin_alpha[n] * c_om - cos_alpha[n] * s_om
                        force, dv, curv, mixed, d2v = _onsite_terms(kind, coef, un, cos_th,
                                                                    sin_th, a, c, b0, b1, user)
                        r_right = right - un
                        f_right, k_right, ks_right, kc_right = _bond_terms(
                            r_right, kappa, eps, alpha3, beta4, cos_beta[n + 1], sin_beta[n + 1],
                            c_om, s_om)
                        total = force + f_right - f_left
                        drive_mixed = 0.0
                        if driven:
                            total, dv_d = _drive_terms(total, un, drive_cos[n], drive_sin[n],
                                                       c_d, s_d)
                            drive_sum += dv_d
                            drive_d2 += omega_d * omega_d * un * (drive_cos[n] * c_d
                                                                  - drive_sin[n] * s_d)
                            drive_mixed = omega_d * (drive_cos[n] * s_d + drive_sin[n] * c_d)
                        p[n] += wk * total
                        dvdt += dv + ks_right * 0.5 * r_right * r_right
                        # a free end has no bond (its ghost bond's stiffness must not
                        # count); a clamped end's neighbour does not move
                        k_l = 0.0 if (n == 0 and boundary == FREE) else k_left
                        k_r = 0.0 if (n + 1 == n_sites and boundary == FREE) else k_right
                        diag = -curv - k_l - k_r
                        il = n - 1 if n > 0 else n_sites - 1
                        ir = n + 1 if n + 1 < n_sites else 0
                        nl = k_l if (n > 0 or boundary == PERIODIC) else 0.0
                        nr = k_r if (n + 1 < n_sites or boundary == PERIODIC) else 0.0
                        if nl == nr:  # e.g. the harmonic ring: one product less per column
                            for j in range(m):
                                dp[n, j] += wk * (diag * du[n, j] + nl * (du[il, j] + du[ir, j]))
                        else:
                            for j in range(m):
                                dp[n, j] += wk * (diag * du[n, j] + nl * du[il, j]
                                                  + nr * du[ir, j])
                        if extended:
                            # d2V/(du_n dt) / Omega: on-site part - ks_right r_right
                            # + ks_left r_left
                            mixed_n = omega * (mixed - ks_right * r_right + ks_left * r_left)
                            if driven:
                                mixed_n += drive_mixed
                            for j in range(m):
                                dp[n, j] -= wk * mixed_n * dt_row[j]
                                de_row[j] -= wk * mixed_n * du[n, j]
                            d2v_dt2 += d2v - kc_right * 0.5 * r_right * r_right
                        f_left = f_right
                        k_left = k_right
                        ks_left = ks_right
                        r_left = r_right
                    if extended:
                        for j in range(m):
                            de_row[j] -= wk * omega * omega * d2v_dt2 * dt_row[j]
                        if driven:
                            for j in range(m):
                                de_row[j] -= wk * drive_d2 * dt_row[j]
                    energy[0] -= wk * omega * dvdt
                    if driven:
                        energy[0] -= wk * omega_d * drive_sum
                if wd != 0.0 and damped:
                    # the exact damped drift; its Jacobian [[1, shift], [0, decay]] per site
                    lost = 0.0
                    for n in range(n_sites):
                        pn = p[n]
                        s_n = shift[i, n]
                        e_n = decay[i, n]
                        u[n] += s_n * pn
                        p[n] = pn * e_n
                        lost += loss[i, n] * pn * pn
                        for j in range(m):
                            du[n, j] += s_n * dp[n, j]
                            if extended:
                                de_row[j] += 2.0 * loss[i, n] * pn * dp[n, j]
                            dp[n, j] *= e_n
                    energy[0] += lost
                elif wd != 0.0:
                    for n in range(n_sites):
                        u[n] += wd * p[n]
                        for j in range(m):
                            du[n, j] += wd * dp[n, j]
        if steps_per_sample > 0 and (k + 1) % steps_per_sample == 0:
            finite = math.isfinite(energy[0])
            for n in range(n_sites):
                u_out[written, n] = u[n]
                p_out[written, n] = p[n]
                if not (math.isfinite(u[n]) and math.isfinite(p[n])):
                    finite = False
            e_out[written] = energy[0]
            written += 1
            if not finite:
                return written
    return written


def _twin(function: Any, name: str, names: dict[str, Any] | None = None) -> Any:
    """``function`` under another name (and, with ``names``, with those globals replaced).
    Numba's on-disk cache is keyed by the function's qualified name and line, not by the
    ``parallel`` option: two dispatchers of one function would load each other's machine
    code (the threaded twin the serial one)."""
    scope = function.__globals__ if names is None else {**function.__globals__, **names}
    twin = types.FunctionType(function.__code__.replace(co_name=name), scope,
                              name, function.__defaults__, function.__closure__)
    twin.__qualname__ = name
    twin.__doc__ = function.__doc__
    return twin


evolve_tangent = njit(cache=KERNEL_CACHE)(_evolve_tangent)
evolve_tangent_threaded = njit(cache=KERNEL_CACHE, parallel=True)(
    _twin(_evolve_tangent, "_evolve_tangent_threaded"))

#: Empty sample buffers (no sampling).
NO_SAMPLES = np.empty((0, 0))
NO_ENERGIES = np.empty(0)
#: The ``sampling`` argument of :func:`evolve_tangent` for a run without samples.
NO_SAMPLING = (0, NO_SAMPLES, NO_SAMPLES, NO_ENERGIES)


@njit(cache=KERNEL_CACHE, parallel=True)
def evolve_tangent_blocks(state, tangent, steps, scheme, model, user, n_blocks):
    """:func:`evolve_tangent` (its ``state``, ``tangent``, ``steps``, ``scheme`` and
    ``model``, ``user``, no samples) with the tangent columns split into ``n_blocks`` blocks run on
    the numba threads.

    Every block advances its own copy of the state with its columns (the state's work is
    repeated per block, a small price when each block holds many columns), so no thread
    waits for another; the copies are identical, and the first is the returned state.
    """
    u, p, energy = state
    du, dp, dt_row, de_row, extended = tangent
    m = du.shape[1]
    n_blocks = max(1, min(n_blocks, m))
    n_sites = u.shape[0]
    states_u = np.empty((n_blocks, n_sites))
    states_p = np.empty((n_blocks, n_sites))
    energies = np.empty(n_blocks)
    for b in prange(n_blocks):
        j0 = (b * m) // n_blocks
        j1 = ((b + 1) * m) // n_blocks
        ub = u.copy()
        pb = p.copy()
        eb = energy.copy()
        dub = np.ascontiguousarray(du[:, j0:j1])
        dpb = np.ascontiguousarray(dp[:, j0:j1])
        dtb = dt_row[j0:j1].copy()
        deb = de_row[j0:j1].copy()
        no_samples = np.empty((0, 0))  # (module constants would be read-only here)
        evolve_tangent((ub, pb, eb), (dub, dpb, dtb, deb, extended), steps, scheme, model,
                       user, (0, no_samples, no_samples, np.empty(0)))
        du[:, j0:j1] = dub
        dp[:, j0:j1] = dpb
        dt_row[j0:j1] = dtb
        de_row[j0:j1] = deb
        states_u[b] = ub
        states_p[b] = pb
        energies[b] = eb[0]
    u[:] = states_u[0]
    p[:] = states_p[0]
    energy[0] = energies[0]


@njit(cache=KERNEL_CACHE, inline="always")
def _bond_energy(r, kappa, eps, alpha3, beta4, cos_beta_b, sin_beta_b, c_om, s_om):
    """``W_b = kappa_b r^2/2 + alpha3 r^3/3 + beta4 r^4/4`` of one bond."""
    k = kappa
    if eps != 0.0:
        k = kappa * (1.0 + eps * (cos_beta_b * c_om + sin_beta_b * s_om))
    return r * r * (0.5 * k + r * (alpha3 / 3.0 + beta4 * r / 4.0))


def _sample_energies(u, p, times, model, user, local, want_local):
    """H at every sample (returned, shape ``(S,)``) and, with ``want_local``, the local
    energies into ``local`` (S x N):

    ``e_n = p_n^2/2 + V_n(u_n, t) + W_{n-1}/2 + W_n/2`` (``- A_n cos(omega_d t + psi_n)
    u_n`` with a drive), the energy of a bond split
    half and half between its sites, a bond to a clamped end wholly its one site's
    (:mod:`floquet_breathers.model.energy`, which this compiles for long runs).  A free
    end's ghost bond has zero stretch, so it adds nothing.  The samples run on the
    threads by the threaded twin (:func:`sample_energies_threaded`); the sum over the sites
    of one sample is compensated (Neumaier), so H does not depend on the thread count and
    is accurate for any N.
    """
    (kind, coef, a, c, b0, b1, omega, cos_alpha, sin_alpha, kappa, eps, alpha3, beta4,
     boundary, cos_beta, sin_beta, gamma, drive_cos, drive_sin, omega_d, chirp) = model
    user_value, user_slope, user_curvature = user
    driven = drive_cos.shape[0] > 0
    n_samples = u.shape[0]
    n_sites = u.shape[1]
    total = np.empty(n_samples)
    for s in prange(n_samples):
        c_om = math.cos(omega * times[s])
        s_om = math.sin(omega * times[s])
        theta_d = drive_phase(times[s], omega_d, chirp)[0] if driven else 0.0
        c_d = math.cos(theta_d) if driven else 1.0
        s_d = math.sin(theta_d) if driven else 0.0
        row = u[s]
        acc = 0.0
        lost = 0.0
        for n in range(n_sites):
            un = row[n]
            left, right = _neighbours(row, n, n_sites, boundary)
            cos_th = cos_alpha[n] * c_om + sin_alpha[n] * s_om
            _, big_g, _ = _shape_terms(kind, coef, un, user_value, user_slope, user_curvature,
                                       True, False)
            share_left = 1.0 if (n == 0 and boundary == FIXED) else 0.5
            share_right = 1.0 if (n + 1 == n_sites and boundary == FIXED) else 0.5
            e = (0.5 * p[s, n] * p[s, n] + 0.5 * (a + c * cos_th) * un * un
                 + (b0 + b1 * cos_th) * big_g
                 + share_left * _bond_energy(un - left, kappa, eps, alpha3, beta4, cos_beta[n],
                                             sin_beta[n], c_om, s_om)
                 + share_right * _bond_energy(right - un, kappa, eps, alpha3, beta4,
                                              cos_beta[n + 1], sin_beta[n + 1], c_om, s_om))
            if driven:  # the drive's potential -D_n(t) u_n
                e -= un * (drive_cos[n] * c_d - drive_sin[n] * s_d)
            if want_local:
                local[s, n] = e
            summed = acc + e
            if abs(acc) >= abs(e):
                lost += (acc - summed) + e
            else:
                lost += (e - summed) + acc
            acc = summed
        total[s] = acc + lost
    return total


sample_energies = njit(cache=KERNEL_CACHE)(_sample_energies)
sample_energies_threaded = njit(cache=KERNEL_CACHE, parallel=True)(
    _twin(_sample_energies, "_sample_energies_threaded"))


@njit(cache=KERNEL_CACHE, inline="always")
def _stage_weight(kick, i, k, n_steps, fsal):
    """Kick weight of stage ``i`` of step ``k`` (FSAL: the last kick of a step merged with
    the first of the next), as in :func:`_evolve_tangent`."""
    n_stages = kick.shape[0]
    w = kick[i]
    if fsal and i == 0 and k > 0:
        w = 0.0
    if fsal and i == n_stages - 1 and k < n_steps - 1:
        w += kick[0]
    return w


@njit(cache=KERNEL_CACHE)
def record_curvatures(u, p, energy, t0, dt, n_steps, kick, drift, stage_time, fsal, model,
                      user, curvatures):
    """Advance the state like :func:`evolve_tangent` and store, at every kick, the on-site
    curvature ``d2V_n/du_n^2`` of every site (row ``r`` of ``curvatures`` for the ``r``-th
    kick), so that :func:`replay_tangent` can move tangent columns along the same orbit
    without recomputing it.  Only for unmodulated harmonic bonds (``eps = alpha3 = beta4
    = 0``) of the Hamiltonian lattice (no damping, no drive); returns the number of kicks
    stored.

    Parameters beyond ten: a numba kernel takes flat arrays and scalars (the scheme's
    tables, the model tuple), not option objects.
    """
    (kind, coef, a, c, b0, b1, omega, cos_alpha, sin_alpha, kappa, eps, alpha3, beta4,
     boundary, cos_beta, sin_beta, _, _, _, _, _) = model
    n_sites = u.shape[0]
    row = 0
    for k in range(n_steps):
        for i in range(kick.shape[0]):
            w = _stage_weight(kick, i, k, n_steps, fsal)
            if w != 0.0:
                t = t0 + (k + stage_time[i]) * dt
                c_om = math.cos(omega * t)
                s_om = math.sin(omega * t)
                wk = w * dt
                dvdt = 0.0
                for n in range(n_sites):
                    un = u[n]
                    left, right = _neighbours(u, n, n_sites, boundary)
                    cos_th = cos_alpha[n] * c_om + sin_alpha[n] * s_om
                    sin_th = sin_alpha[n] * c_om - cos_alpha[n] * s_om
                    force, dv, curv, _, _ = _onsite_terms(kind, coef, un, cos_th, sin_th, a, c,
                                                          b0, b1, user)
                    curvatures[row, n] = curv
                    p[n] += wk * (force + kappa * (left + right - 2.0 * un))
                    dvdt += dv
                energy[0] -= wk * omega * dvdt
                row += 1
            if drift[i] != 0.0:
                wd = drift[i] * dt
                for n in range(n_sites):
                    u[n] += wd * p[n]
    return row


@njit(cache=KERNEL_CACHE, parallel=True)
def replay_tangent(curvatures, du, dp, dt, n_steps, kick, drift, fsal, kappa, boundary,
                   n_blocks):
    """Move tangent columns (in place) with the kicks and drifts of the orbit whose
    curvatures :func:`record_curvatures` stored: the arithmetic of the tangent part of
    :func:`_evolve_tangent` for harmonic bonds.  The columns are split into ``n_blocks``
    contiguous blocks run on the threads; within a block every kick reads its row of
    curvatures once for all the block's columns (the record is the large array).

    Parameters beyond ten: a numba kernel takes flat arrays and scalars (the scheme's
    tables, the model tuple), not option objects.
    """
    n_sites = du.shape[0]
    m = du.shape[1]
    n_blocks = max(1, min(n_blocks, m))
    for b in prange(n_blocks):
        j0 = (b * m) // n_blocks
        j1 = ((b + 1) * m) // n_blocks
        row = 0
        for k in range(n_steps):
            for i in range(kick.shape[0]):
                w = _stage_weight(kick, i, k, n_steps, fsal)
                if w != 0.0:
                    wk = w * dt
                    for n in range(n_sites):
                        k_l = 0.0 if (n == 0 and boundary == FREE) else kappa
                        k_r = 0.0 if (n + 1 == n_sites and boundary == FREE) else kappa
                        diag = -curvatures[row, n] - k_l - k_r
                        il = n - 1 if n > 0 else n_sites - 1
                        ir = n + 1 if n + 1 < n_sites else 0
                        nl = k_l if (n > 0 or boundary == PERIODIC) else 0.0
                        nr = k_r if (n + 1 < n_sites or boundary == PERIODIC) else 0.0
                        if nl == nr:
                            for j in range(j0, j1):
                                dp[n, j] += wk * (diag * du[n, j] + nl * (du[il, j]
                                                                          + du[ir, j]))
                        else:
                            for j in range(j0, j1):
                                dp[n, j] += wk * (diag * du[n, j] + nl * du[il, j]
                                                  + nr * du[ir, j])
                    row += 1
                if drift[i] != 0.0:
                    wd = drift[i] * dt
                    for n in range(n_sites):
                        for j in range(j0, j1):
                            du[n, j] += wd * dp[n, j]


def test_model(n_sites: int = 3, kind: int = KIND_CANTILEVER) -> tuple:
    """A small valid ``model`` tuple (for tests; the ``user`` tuple of its built-in shape
    is :data:`NO_USER`)."""
    ones = np.ones(n_sites)
    zeros = np.zeros(n_sites)
    return (kind, np.array([4.0, 0.5]), 1.0, 0.0, 1.0, 0.5, 0.1, ones, zeros, 0.1, 0.0, 0.0,
            0.0, PERIODIC, np.ones(n_sites + 1), np.zeros(n_sites + 1), np.empty(0),
            np.empty(0), np.empty(0), 0.0, np.empty(0))


def _uncached_kernels() -> types.SimpleNamespace:
    """The kernels again, compiled without numba's on-disk cache.

    A specialized user potential puts njit dispatchers in the user tuple: a kernel is
    then compiled for these very functions, once per process, and the cache could not
    serve another process anyway.  Written to the cache, such entries pile up, and an
    entry of another process whose functions sat at the same address is taken for a
    match and fails to load ("underlying object has vanished").
    """
    serial = njit(cache=False)(_twin(_evolve_tangent, "_evolve_tangent_user"))
    return types.SimpleNamespace(
        evolve_tangent=serial,
        evolve_tangent_threaded=njit(cache=False, parallel=True)(
            _twin(_evolve_tangent, "_evolve_tangent_user_threaded")),
        evolve_tangent_blocks=njit(cache=False, parallel=True)(
            _twin(evolve_tangent_blocks.py_func, "evolve_tangent_blocks_user",
                  {"evolve_tangent": serial})),
        record_curvatures=njit(cache=False)(
            _twin(record_curvatures.py_func, "record_curvatures_user")),
        replay_tangent=replay_tangent,
        sample_energies=njit(cache=False)(_twin(_sample_energies, "_sample_energies_user")),
        sample_energies_threaded=njit(cache=False, parallel=True)(
            _twin(_sample_energies, "_sample_energies_user_threaded")))


#: The kernels for models holding a specialized user potential (:func:`for_model`).
UNCACHED = _uncached_kernels()


def for_model(user: tuple) -> Any:
    """The kernels to run a lattice whose ``user`` tuple is ``user`` with: this module's
    (cached on disk), or :data:`UNCACHED` when it holds njit dispatchers (a specialized
    user potential, compiled once per process)."""
    return UNCACHED if isinstance(user[0], Dispatcher) else sys.modules[__name__]
