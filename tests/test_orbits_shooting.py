"""Newton shooting: symmetry of the solutions, residuals, Jacobians, limits and agreement."""

import numpy as np
import pytest

from floquet_breathers.integrators import evolve, integrate
from floquet_breathers.orbits import (
    BreatherProblem,
    ShootingOptions,
    anticontinuous_seed,
    continue_in_kappa,
    newton_shooting,
    shooting_residual,
    single_oscillator_orbit,
)
from floquet_breathers.orbits.shooting import steps_per_period, unknowns

WB = 0.98


def _solve(ratio, family="in", mode="st", **fields):
    pr = BreatherProblem.create(WB, ratio, family, mode, **fields)
    u0, p0 = anticontinuous_seed(pr)
    return pr, (u0, p0), newton_shooting(pr, u0, p0)


@pytest.mark.parametrize("ratio", ["1/2", "10"])
@pytest.mark.parametrize("family", ["in", "quad"])
def test_reduced_solution_has_the_imposed_symmetry_and_is_periodic(ratio, family):
    pr, seed, res = _solve(ratio, family)
    assert res.status.converged, res.status
    zero = res.p0 if family == "in" else res.u0
    assert np.all(zero == 0.0)
    # T-periodicity, integrated independently of the solver's half-period residual
    u, p, _ = evolve(pr.params, res.u0, res.p0, 0.0, pr.period, res.n_steps)
    assert max(np.max(np.abs(u - res.u0)), np.max(np.abs(p - res.p0))) < 1e-11
    assert res.periodicity_error < 1e-11
    # reversibility: x(T - t) = G x(t) on the grid (G = (u, -p) in phase, (-u, p) quad)
    traj = integrate(pr.params, res.u0, res.p0, pr.period, pr.period / res.n_steps)
    g_u, g_p = (1.0, -1.0) if family == "in" else (-1.0, 1.0)
    np.testing.assert_allclose(traj.u[::-1], g_u * traj.u, atol=1e-11)
    np.testing.assert_allclose(traj.p[::-1], g_p * traj.p, atol=1e-11)
    # a localized breather, not the trivial orbit
    assert np.max(np.abs(res.u0 + res.p0)) > 0.3


@pytest.mark.parametrize("ratio", ["1/2", "10"])
def test_seed_residual_is_large_and_converged_residual_small(ratio):
    pr, seed, res = _solve(ratio)
    n_steps = steps_per_period(pr)
    r_seed, _ = shooting_residual(pr, unknowns(pr, *seed, "reduced"), "reduced", n_steps,
                                  jacobian=False)
    r_done, _ = shooting_residual(pr, unknowns(pr, res.u0, res.p0, "reduced"), "reduced",
                                  n_steps, jacobian=False)
    assert np.max(np.abs(r_seed)) > 1e-4
    assert np.max(np.abs(r_done)) < 1e-12
    assert res.residual_history[0] == pytest.approx(np.max(np.abs(r_seed)))
    assert res.residual_history[-1] == res.residual
    # Newton converges fast: each update lowers the residual
    assert np.all(np.diff(res.residual_history) < 0)


@pytest.mark.parametrize("form, family", [("reduced", "in"), ("reduced", "quad"),
                                          ("full", "in")])
def test_shooting_jacobian_matches_central_differences(form, family):
    pr = BreatherProblem.create(WB, "1/2", family, "page-anti", N=6)
    u0, p0 = anticontinuous_seed(pr)
    rng = np.random.default_rng(7)
    x = unknowns(pr, u0, p0, form) + 1e-2 * rng.standard_normal(
        12 if form == "full" else 6)
    n_steps = steps_per_period(pr)
    _, jac = shooting_residual(pr, x, form, n_steps)
    h = 1e-6
    fd = np.empty_like(jac)
    for j in range(x.size):
        e = np.zeros(x.size)
        e[j] = h
        plus, _ = shooting_residual(pr, x + e, form, n_steps, jacobian=False)
        minus, _ = shooting_residual(pr, x - e, form, n_steps, jacobian=False)
        fd[:, j] = (plus - minus) / (2 * h)
    np.testing.assert_allclose(jac, fd, atol=1e-7 * np.max(np.abs(jac)))


@pytest.mark.parametrize("family", ["in", "quad"])
def test_kappa_zero_breather_is_the_single_oscillator_orbit(family):
    pr = BreatherProblem.create(WB, "10/3", family, "1,0,-1", kappa=0.0)
    n_steps = steps_per_period(pr)
    orbit = single_oscillator_orbit(pr, n_half=n_steps // 2)
    u0, p0 = anticontinuous_seed(pr, n_half=n_steps // 2)
    rng = np.random.default_rng(3)
    # start away from it: 3% off on the coded sites, noise on the others
    res = newton_shooting(pr, u0 * 1.03 + 1e-3 * rng.standard_normal(16),
                          p0 * 1.03 + 1e-3 * rng.standard_normal(16))
    assert res.status.converged, res.status
    expected_u = np.zeros(16)
    expected_p = np.zeros(16)
    expected_u[pr.sites] = np.array([1, 0, -1]) * orbit.u0
    expected_p[pr.sites] = np.array([1, 0, -1]) * orbit.p0
    np.testing.assert_allclose(res.u0, expected_u, atol=1e-11)
    np.testing.assert_allclose(res.p0, expected_p, atol=1e-11)


@pytest.mark.parametrize("family", ["in", "quad"])
def test_page_modes_have_bond_symmetry(family):
    for mode, sign in (("page-in", 1.0), ("page-anti", -1.0)):
        pr, _, res = _solve("10", family, mode)
        assert res.status.converged, res.status
        x = res.u0 if family == "in" else res.p0
        c = pr.sites[0]
        assert abs(x[c]) > 1.0
        assert x[c + 1] == pytest.approx(sign * x[c], abs=1e-11)
        # the whole profile is (anti)symmetric about the bond c + 1/2 of the ring
        n = pr.params.N
        mirror = x[(2 * c + 1 - np.arange(n)) % n]
        np.testing.assert_allclose(mirror, sign * x, atol=1e-11)


def test_full_form_agrees_with_reduced_form():
    """The reduced orbit is a zero of the full residual, and full Newton from it stays."""
    pr, _, red = _solve("1/2")
    n_steps = steps_per_period(pr)
    r_full, _ = shooting_residual(pr, np.concatenate([red.u0, red.p0]), "full", n_steps,
                                  jacobian=False)
    assert np.max(np.abs(r_full)) < 1e-12
    u0, p0 = anticontinuous_seed(pr)
    full = newton_shooting(pr, u0, p0, form="full")
    assert full.status.converged, full.status
    # Omega = 2 wb has no multiplier near +1, so the periodic orbit is isolated: same orbit
    np.testing.assert_allclose(full.u0, red.u0, atol=1e-10)
    np.testing.assert_allclose(full.p0, red.p0, atol=1e-10)


def test_full_form_with_space_modulation():
    pr = BreatherProblem.create(WB, "1/2", "in", "st", h=0.5)
    u0, p0 = anticontinuous_seed(pr)
    with pytest.raises(ValueError, match="h = 0"):
        newton_shooting(pr, u0, p0, form="reduced")
    res = newton_shooting(pr, u0, p0)  # auto -> full
    assert res.form == "full"
    assert res.status.converged, res.status
    u, p, _ = evolve(pr.params, res.u0, res.p0, 0.0, pr.period, res.n_steps)
    assert max(np.max(np.abs(u - res.u0)), np.max(np.abs(p - res.p0))) < 1e-11


def test_continuation_in_kappa_reaches_the_direct_solution():
    pr, _, direct = _solve("1/2", "in", "page-anti")
    cont = continue_in_kappa(pr, initial_steps=3)
    assert cont.status.converged, cont.status
    assert cont.kappa_path[0] == 0.0 and cont.kappa_path[-1] == pytest.approx(pr.params.kappa)
    np.testing.assert_allclose(cont.u0, direct.u0, atol=1e-11)


def test_step_grid_and_options():
    pr = BreatherProblem.create(WB, "10")
    n = steps_per_period(pr)
    assert n % 2 == 0 and pr.period / n <= 0.05 < pr.period / (n - 2)
    assert steps_per_period(pr, ShootingOptions(steps_per_period=400)) == 400
    with pytest.raises(ValueError, match="even"):
        ShootingOptions(steps_per_period=401)
    with pytest.raises(ValueError, match="dt_max"):
        ShootingOptions(dt_max=-1.0)
    with pytest.raises(ValueError, match="N = 16"):
        newton_shooting(pr, np.zeros(5), np.zeros(5))


def test_failure_reports_reason_and_advice():
    """A seed far from any breather at a phonobreather ratio: status says what to try."""
    pr = BreatherProblem.create(WB, "40")
    u0, p0 = anticontinuous_seed(pr)
    res = newton_shooting(pr, u0, p0, options=ShootingOptions(max_iter=3))
    assert not res.status.converged
    assert res.status.reason
    text = " ".join(res.status.advice)
    assert "continue in kappa" in text
    assert "replica" in text


def test_quadrature_orbit_is_the_in_phase_one_for_omega_4wb():
    """Omega = 4 wb: T_b/4 is a modulation period, so the in-phase orbit a quarter period
    later has u = 0 at a modulation maximum: it is (minus) the quadrature orbit.  The
    orbit with its turning point at the modulation minimum (phi = pi) is a different one."""
    options = ShootingOptions(steps_per_period=160)
    found = {}
    for family, phi in (("in", 0.0), ("quad", 0.0), ("in", np.pi)):
        pr = BreatherProblem.create(WB, "1/4", family, "st", phi=phi)
        seed = anticontinuous_seed(pr, n_half=80)
        res = newton_shooting(pr, *seed, options=options)
        assert res.status.converged, res.status
        found[family, phi] = (pr, res)
    pr, inph = found["in", 0.0]
    _, quad = found["quad", 0.0]
    u, p, _ = evolve(pr.params, inph.u0, inph.p0, 0.0, pr.period / 4, 40)
    np.testing.assert_allclose(u, 0.0, atol=1e-12)
    np.testing.assert_allclose(-p, quad.p0, atol=1e-12)
    _, at_min = found["in", np.pi]
    assert np.max(np.abs(at_min.u0 - inph.u0)) > 0.05


def test_full_form_reports_the_near_null_direction_of_slow_modulation():
    """Omega = wb/10: a multiplier pair sits at +1 to round-off, so M - I has a singular
    value ~ 1e-14: the full form says so; the symmetric orbit is one of its zeros."""
    pr, _, red = _solve("10")
    n_steps = steps_per_period(pr)
    r_full, jac = shooting_residual(pr, np.concatenate([red.u0, red.p0]), "full", n_steps)
    assert np.max(np.abs(r_full)) < 1e-12
    sigma = np.linalg.svd(jac, compute_uv=False)
    assert sigma[-1] < 1e-10 * sigma[0] < sigma[-2]
    full = newton_shooting(pr, *anticontinuous_seed(pr), form="full")
    assert full.status.converged
    assert any("near-null" in a for a in full.status.advice)
    assert not any("near-null" in a for a in red.status.advice)
