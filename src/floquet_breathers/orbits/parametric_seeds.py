"""Seeds of parametrically sustained breathers from the anticontinuous limit (kappa = 0).

Without the additive drive, every site of the damped modulated lattice at ``kappa = 0`` is
the single damped parametric oscillator

.. math::

    \\ddot u + \\gamma \\dot u + V'(u, t) = 0, \\qquad
    V(u, t) = \\tfrac12 (a + c \\cos\\theta) u^2 + (b_0 + b_1 \\cos\\theta) G(u),
    \\quad \\theta = \\phi - \\Omega t .

Its zero state ``"0"`` loses stability inside the first tongue, ``Omega`` near twice the
linear frequency, when the modulation beats the damping; there, and on the side the
backbone bends to beyond it (a subcritical, bistable range), a nonzero response of period
``2 T_Omega = 4 pi / Omega`` (ratio ``wb / Omega = 1/2``) exists.  It is found in two
steps, as the additive responses of :mod:`.damped_seeds`:

1. the one-harmonic balance ``u = a cos(w t - theta)``, ``w = Omega / 2``, with the backbone
   ``omega(a)`` of the free oscillator as its stiffness and the modulated stiffness
   ``q(a) = c + b_1 (omega(a)^2 - a) / b_0`` (the fundamental of the modulated force per
   unit amplitude; ``q(0) = delta``, the depth of the linearized modulation):

   .. math::

       \\left(\\omega(a)^2 - w^2\\right)^2 + \\gamma^2 w^2 = \\frac{q(a)^2}{4},
       \\qquad \\cos\\chi = -\\frac{2 (\\omega(a)^2 - w^2)}{q(a)},
       \\quad \\sin\\chi = -\\frac{2 \\gamma w}{q(a)}, \\quad \\theta = \\frac{\\chi + \\phi}{2};

   at ``a -> 0`` it is the damped Mathieu tongue ``(omega_0^2 - w^2)^2 + gamma^2 w^2 <
   delta^2 / 4``;
2. each root is refined by the package's full-form Newton shooting of that oscillator
   (:func:`.site_response.refine_response`); an orbit that Newton brings back to the zero
   state, or that is ``T_Omega``-periodic, is dropped.

The largest response is ``"P"``; ``"-P"`` is the same orbit shifted by ``T_Omega``, its
state at ``t = T_Omega`` (an exact orbit too: the modulation has period ``T_Omega``); the
smaller ones of a subcritical range (unstable, between the zero state and ``P``) are
listed as ``"p1"``, ``"p2"``, ....  A coding such as ``P,0,0`` is one site on ``P``, the
others at rest: a breather sustained by the parametric drive.
"""

from __future__ import annotations

import math

import numpy as np

from floquet_breathers.integrators import integrate
from floquet_breathers.model.params import LatticeParams
from floquet_breathers.orbits import site_response
from floquet_breathers.orbits.oscillator import oscillator_frequency
from floquet_breathers.orbits.problem import BreatherProblem
from floquet_breathers.orbits.ratio import FrequencyRatio
from floquet_breathers.orbits.seeds import SeedError
from floquet_breathers.orbits.shooting import ShootingOptions, steps_per_period
from floquet_breathers.orbits.site_response import Response

#: A refined orbit smaller than this fraction of its seed amplitude is the zero state.
_ZERO = 1e-6
#: ``|x(T_Omega) - x(0)|`` below this fraction of the amplitude: not period doubled.
_NOT_DOUBLED = 0.1


def modulated_stiffness(params: LatticeParams, amplitude: np.ndarray) -> np.ndarray:
    """``q(a) = c + b_1 (omega(a)^2 - a_0) / b_0`` (module docstring), the modulated part of
    the one-harmonic stiffness of site 0 of ``params``."""
    a0, c, b0, b1 = params.onsite_coefficients
    w2 = np.asarray(oscillator_frequency(params, amplitude)) ** 2
    return c + b1 * (w2 - a0) / b0


def parametric_balance(params: LatticeParams, Omega: float  # noqa: N803 - physics name
                       ) -> list[tuple[float, float]]:
    """Roots ``(a, theta)`` of the parametric one-harmonic balance (module docstring) for
    site 0 of ``params`` (a :func:`.site_response.single_site_params` lattice)."""
    gamma = float(params.gamma[0])
    w = 0.5 * Omega
    if params.onsite.is_harmonic:
        raise SeedError("a linear oscillator has no parametric response of finite amplitude "
                        "(inside its tongue the zero state grows without bound): use a "
                        "nonlinear potential")

    def excess(a: np.ndarray) -> np.ndarray:
        w2 = np.asarray(oscillator_frequency(params, a)) ** 2
        return (w2 - w * w) ** 2 + (gamma * w) ** 2 - 0.25 * modulated_stiffness(params, a) ** 2

    roots = []
    # level 0: no seeds around near-double roots (the backbone's quadrature noise makes
    # many shallow minima of this excess on its flat stretches)
    for a in site_response.balance_roots(params, excess, 0.0):
        w2 = float(oscillator_frequency(params, a)) ** 2
        q = float(modulated_stiffness(params, np.array([a]))[0])
        if q == 0.0:
            continue
        chi = math.atan2(-2.0 * gamma * w / q, -2.0 * (w2 - w * w) / q)
        roots.append((a, 0.5 * (chi + params.phi)))
    return roots


def parametric_responses(params: LatticeParams, Omega: float,  # noqa: N803 - physics name
                         options: ShootingOptions | None = None) -> tuple[Response, ...]:
    """The zero state ``"0"`` and the period-doubled responses of site 0 of a
    :func:`.site_response.single_site_params` lattice at the modulation frequency
    ``Omega``: ``"P"`` (the largest), ``"-P"`` (its half-period shift) and the smaller
    ones ``"p1"``, ... (module docstring), refined by Newton shooting."""
    options = options or ShootingOptions()
    problem = _single_problem(params, Omega)
    w = 0.5 * Omega
    found: list[tuple[float, float, float]] = []
    for a, theta in parametric_balance(problem.params, Omega):
        state = site_response.refine_response(problem, a * math.cos(theta),
                                              w * a * math.sin(theta), options)
        if state is None or math.hypot(state[0], state[1] / w) < _ZERO * a:
            continue
        shifted = _half_period_shift(problem, state, options)
        size = math.hypot(state[0], state[1] / w)
        if math.hypot(shifted[0] - state[0], (shifted[1] - state[1]) / w) < _NOT_DOUBLED * size:
            continue  # a T_Omega-periodic orbit, not the period-doubled response
        if site_response.is_new(found, state) and site_response.is_new(found, shifted):
            found.append(state)
    found.sort(key=lambda f: -math.hypot(f[0], f[1] / w))
    out = [Response("0", 0.0, 0.0, 0.0, 0.0)]
    for i, (u, p, r) in enumerate(found):
        amplitude = math.hypot(u, p / w)
        if i == 0:
            su, sp, _ = _half_period_shift(problem, (u, p, r), options)
            out += [Response("P", u, p, amplitude, r), Response("-P", su, sp, amplitude, r)]
        else:
            out.append(Response(f"p{i}", u, p, amplitude, r))
    return tuple(out)


def parametric_seed(problem: BreatherProblem, options: ShootingOptions | None = None
                    ) -> tuple[np.ndarray, np.ndarray]:
    """Initial state ``(u0, p0)`` of the kappa = 0 orbit with the problem's parametric
    coding (``"0"`` outside the coded window): every site the response of its branch of its
    own single damped parametric oscillator (its ``gamma_n`` and modulation phase
    ``h n + phi``).  Raises :class:`SeedError` naming the branches the oscillator has when
    the coding asks for one it does not have."""
    params = problem.params
    Omega = problem.Omega  # noqa: N806 - physics name

    def key(site: int) -> tuple[float, float]:
        return float(params.gamma[site]), (params.h * site + params.phi) % (2 * math.pi)

    def describe(k: tuple[float, float], names: str) -> str:
        return (f"the single damped oscillator under the parametric modulation at Omega = "
                f"{Omega:g}, gamma = {k[0]:g}, depth delta = {params.modulation_depth:g} has "
                f"only {names}; move Omega into (or, on the side its backbone bends to, near) "
                "the first tongue Omega ~ 2 omega_lin, lower the damping or deepen the "
                "modulation")

    return site_response.coded_seed(problem, key, lambda site: parametric_responses(
        site_response.single_site_params(params, site), Omega, options), describe)


def _half_period_shift(problem: BreatherProblem, state: tuple[float, float, float],
                       options: ShootingOptions) -> tuple[float, float, float]:
    """The state at ``t = T_Omega = T / 2`` of the orbit through ``state`` at ``t = 0``, on
    the shooting grid (``n_steps / 2`` steps of ``T / n_steps``)."""
    n_steps = steps_per_period(problem, options)
    u0 = np.array([state[0], 0.0, 0.0])
    p0 = np.array([state[1], 0.0, 0.0])
    run = integrate(problem.params, u0, p0, 0.5 * problem.period, problem.period / n_steps,
                    scheme=options.scheme, sample_every=n_steps // 2)
    return float(run.u[-1, 0]), float(run.p[-1, 0]), state[2]


def _single_problem(single: LatticeParams, Omega: float  # noqa: N803 - physics name
                    ) -> BreatherProblem:
    """The period-doubled problem (``wb = Omega / 2``) of site 0 of a single-site lattice."""
    return BreatherProblem(single.with_(Omega=0.0), 0.5 * Omega, FrequencyRatio.parse("1/2"),
                           "in", (1, 0, 0), first_site=0)


__all__ = ["modulated_stiffness", "parametric_balance", "parametric_responses",
           "parametric_seed"]
