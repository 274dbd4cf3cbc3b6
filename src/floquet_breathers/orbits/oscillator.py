"""The isolated, unmodulated on-site oscillator: turning points, period, amplitude-frequency.

With the modulation averaged out and no coupling every site is the oscillator
``u'' = -V'(u)`` with ``V(u) = a u^2/2 + b0 G(u)``
(:func:`floquet_breathers.model.energy.static_potential`).  An orbit of energy ``E``
oscillates between its turning points ``u_- < 0 < u_+`` (``V(u_-) = V(u_+) = E``) with
period

.. math::

    T(E) = 2 \\int_{u_-}^{u_+} \\frac{du}{\\sqrt{2 (E - V(u))}}
         = 2 \\int_{-\\pi/2}^{\\pi/2} \\frac{\\Delta \\cos s \\, ds}
                                   {\\sqrt{2 (E - V(\\bar u + \\Delta \\sin s))}},

``bar u = (u_+ + u_-)/2``, ``Delta = (u_+ - u_-)/2``; the substitution removes the
inverse square-root singularities at the turning points, so Gauss-Legendre quadrature
converges fast.  For an even potential ``u_- = -u_+`` and this is the textbook
``4 int_0^A``.  An orbit is named by one turning point: ``amplitude`` ``A > 0`` on the
side ``turning = +1`` (``u_+ = A``) or ``-1`` (``u_- = -A``).

Soft potentials (cantilever, Morse, sine-Gordon, soft phi4) have ``omega(A)`` below the
linear frequency ``omega_lin = sqrt(V''(0))``, hard ones above it; a polynomial may be
soft at small and hard at large amplitude (``omega(A)`` not monotonic).
"""

from __future__ import annotations

import math

import numpy as np
from scipy.optimize import brentq

from floquet_breathers.model.energy import static_potential
from floquet_breathers.model.params import LatticeParams

#: Gauss-Legendre rule for the period integral (the integrand is smooth after the
#: substitution of the module docstring).
_GL_NODES, _GL_WEIGHTS = np.polynomial.legendre.leggauss(96)


class OscillatorError(ValueError):
    """No orbit of the isolated oscillator with the asked property; the message says why."""


def length_scale(params: LatticeParams) -> float:
    """A natural amplitude scale of the on-site potential (d0, 1/b, sqrt(c2/|c4|), 1)."""
    shape = params.onsite
    name = shape.name
    if name == "cantilever":
        return params.d0
    if name == "morse":
        return 1.0 / shape.b
    if name in ("phi4", "poly"):
        # c2 u^2 ~ |c_k| u^k at u ~ (c2 / |c_k|)^(1 / (k - 2)); coefficient i is k = i + 2
        c = shape.coefficients
        scales = [(c[0] / abs(x)) ** (1.0 / i) for i, x in enumerate(c) if i > 0 and x != 0]
        if scales:
            return float(min(scales))
    return 1.0


def escape_energy(params: LatticeParams) -> float:
    """Energy above which the isolated oscillator escapes (inf for a confining well)."""
    return params.onsite.escape_energy if params.potential_name != "cantilever" else math.inf


def _potential(params: LatticeParams, u: np.ndarray) -> np.ndarray:
    return static_potential(params, u)


def other_turning_point(params: LatticeParams, u_start: float) -> float:
    """The turning point on the other side of 0 with ``V = V(u_start)``.

    Raises :class:`OscillatorError` when the well is open on that side below the energy
    (e.g. Morse for ``u > 0`` above the dissociation energy).
    """
    if params.onsite.is_even:
        return -u_start
    energy = float(_potential(params, np.array(u_start)))
    side = -math.copysign(1.0, u_start)
    scale = length_scale(params)
    x = side * scale * 1e-3
    limit = 1e6 * scale + 1e3 * abs(u_start)
    while float(_potential(params, np.array(x))) < energy:
        x *= 2.0
        if abs(x) > limit:
            raise OscillatorError(
                f"the orbit through u = {u_start:.6g} (energy {energy:.6g}) has no turning "
                f"point for {'u < 0' if side < 0 else 'u > 0'}: it escapes; use a smaller "
                "amplitude")
    return float(brentq(lambda y: float(_potential(params, np.array(y))) - energy, 0.0, x,
                        xtol=1e-15 * scale, rtol=4 * np.finfo(float).eps))


def oscillator_frequency(params: LatticeParams, amplitude: float | np.ndarray,
                         turning: int = 1) -> float | np.ndarray:
    """Frequency ``omega(A)`` of the isolated unmodulated oscillator (module docstring).

    Parameters
    ----------
    amplitude : float or array
        Turning point distance ``A > 0`` on the side ``turning``.
    turning : {+1, -1}
        Side of the named turning point (``u = turning * A``).
    """
    amp = np.atleast_1d(np.asarray(amplitude, dtype=float))
    upper = turning * amp
    lower = np.array([other_turning_point(params, float(x)) for x in upper]) if not (
        params.onsite.is_even) else -upper
    u_plus = np.maximum(upper, lower)
    u_minus = np.minimum(upper, lower)
    mid = 0.5 * (u_plus + u_minus)
    half = 0.5 * (u_plus - u_minus)
    s = 0.5 * math.pi * _GL_NODES  # nodes on (-pi/2, pi/2)
    w = 0.5 * math.pi * _GL_WEIGHTS
    u = mid[:, None] + half[:, None] * np.sin(s)[None, :]
    energy = _potential(params, u_plus)[:, None]
    drop = np.maximum(energy - _potential(params, u), np.finfo(float).tiny)
    period = 2.0 * np.sum(w * half[:, None] * np.cos(s) / np.sqrt(2.0 * drop), axis=1)
    out = 2.0 * math.pi / period
    return out if np.ndim(amplitude) else float(out[0])


def amplitude_range(params: LatticeParams, turning: int = 1) -> tuple[float, float]:
    """(smallest, largest) amplitude the frequency search scans on the side ``turning``.

    The smallest is ``1e-3`` of :func:`length_scale` (below it the period quadrature
    loses digits to cancellation); the largest stops just short of the escape energy, or
    at ``1e6`` length scales for a confining well.
    """
    scale = length_scale(params)
    small = 1e-3 * scale
    e_escape = escape_energy(params)
    if not math.isfinite(e_escape):
        return small, 1e6 * scale
    # the turning point (on this side) at 0.9999 of the escape energy
    target = e_escape * (1.0 - 1e-4)
    x = turning * small
    while float(_potential(params, np.array(x))) < target:
        x *= 1.5
        if abs(x) > 1e6 * scale:
            return small, 1e6 * scale
    top = brentq(lambda y: float(_potential(params, np.array(y))) - target, turning * small, x)
    return small, abs(float(top))


def frequency_range(params: LatticeParams, turning: int = 1) -> tuple[float, float]:
    """(lowest, highest) frequency of the isolated oscillator over the scanned amplitudes,
    the linear frequency included."""
    small, large = amplitude_range(params, turning)
    grid = np.geomspace(small, large, 400)
    freqs = oscillator_frequency(params, grid, turning)
    w_lin = params.linear_frequency
    return float(min(freqs.min(), w_lin)), float(max(freqs.max(), w_lin))


def is_soft(params: LatticeParams, turning: int = 1) -> bool:
    """Frequency decreases with amplitude at small amplitude (breathers below the band)."""
    small = amplitude_range(params, turning)[0]
    return bool(oscillator_frequency(params, 10 * small, turning) < params.linear_frequency)


def require_anharmonic(params: LatticeParams) -> None:
    """Raise :class:`OscillatorError` for a harmonic on-site potential: its frequency does
    not depend on the amplitude, so ``omega(A) = wb`` has no anticontinuous breather."""
    if params.onsite.is_harmonic:
        raise OscillatorError(
            "the linear lattice has no anticontinuous breathers (its frequency does not "
            "depend on the amplitude); use a nonlinear potential (cantilever, phi4, morse, "
            "sine-gordon, poly)")


def amplitude_for_frequency(params: LatticeParams, wb: float, turning: int = 1,
                            near: float | None = None) -> float:
    """Amplitude ``A`` with ``omega(A) = wb`` (module docstring).

    The amplitudes of :func:`amplitude_range` are scanned for every sign change of
    ``omega(A) - wb``; the root with the smallest amplitude is returned (or the one
    nearest to ``near`` in log amplitude), refined by Brent's method.

    Raises :class:`OscillatorError` for a harmonic potential (no amplitude dependence)
    and when no amplitude gives ``wb``, saying on which side of the band the
    oscillator's frequencies lie.
    """
    require_anharmonic(params)
    small, large = amplitude_range(params, turning)
    grid = np.geomspace(small, large, 400)
    mismatch = oscillator_frequency(params, grid, turning) - wb
    crossings = np.flatnonzero(np.sign(mismatch[:-1]) * np.sign(mismatch[1:]) < 0)
    if crossings.size == 0:
        low, high = frequency_range(params, turning)
        side = "below" if is_soft(params, turning) else "above"
        where = ("" if params.onsite.is_even else
                 f" (turning point {'u > 0' if turning > 0 else 'u < 0'})")
        raise OscillatorError(
            f"wb = {wb} is outside ({low:.6g}, {high:.6g}), the frequencies of the isolated "
            f"on-site oscillator{where}, so the anticontinuous limit has no such orbit; this "
            f"potential's breathers lie {side} the phonon band edge omega_lin = "
            f"{params.linear_frequency:.6g}: choose wb there (not too close to omega_lin, "
            "where the breather becomes too weak to seed), or continue a breather in wb")
    if near is not None and crossings.size > 1:
        mids = np.sqrt(grid[crossings] * grid[crossings + 1])
        index = int(crossings[np.argmin(np.abs(np.log(mids / near)))])
    else:
        index = int(crossings[0])

    def func(x: float) -> float:
        return float(oscillator_frequency(params, x, turning)) - wb

    return float(brentq(func, grid[index], grid[index + 1], xtol=1e-14 * grid[index],
                        rtol=1e-14))


__all__ = ["OscillatorError", "amplitude_for_frequency", "amplitude_range", "escape_energy",
           "require_anharmonic",
           "frequency_range", "is_soft", "length_scale", "oscillator_frequency",
           "other_turning_point"]
