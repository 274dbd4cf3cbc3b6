"""The damped Hill problem: growth rates, exact multipliers and the tongues' damping thresholds.

Independent references: the damped Mathieu equation ``x'' + g x' + (a - 2 q cos 2t) x = 0``
integrated over its period ``pi`` with scipy (the 2 x 2 monodromy ``M``).  Liouville gives
``det M = exp(-g pi)``; the multipliers are a conjugate pair on the circle of radius
``exp(-g pi / 2)`` or a real pair of one sign.  At a transition curve one multiplier is
``+-1`` and the other ``+-exp(-g pi)``, so the transition is ``|tr M| = 1 + exp(-g pi)``
(not ``2 exp(-g pi / 2)``, where the pair only leaves the smaller circle).  Our mode
equation ``u'' + gamma u' + (wbar^2 + delta cos(Omega t)) u = 0`` is Mathieu's with
``s = Omega t / 2``: ``a = 4 wbar^2 / Omega^2``, ``q = 2 delta / Omega^2``,
``g = 2 gamma / Omega``.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from refusal import assert_refused
from scipy.integrate import solve_ivp
from scipy.linalg import expm
from scipy.optimize import brentq, linear_sum_assignment

from floquet_breathers.cli.main import main
from floquet_breathers.integrators import monodromy
from floquet_breathers.model.params import LatticeParams, ParameterError, linear_lattice
from floquet_breathers.spectral.damped_tongues import damped_tongues, mode_thresholds
from floquet_breathers.spectral.hill import floquet_bloch_bands


def _mathieu_trace(a, q, g):
    """tr M of x'' + g x' + (a - 2 q cos 2t) x = 0 over pi (scipy, two columns)."""
    def rhs(t, y):
        return [y[1], -g * y[1] - (a - 2 * q * math.cos(2 * t)) * y[0]]

    cols = [solve_ivp(rhs, (0, math.pi), y0, rtol=1e-12, atol=1e-14, method="DOP853").y[:, -1]
            for y0 in ([1.0, 0.0], [0.0, 1.0])]
    return cols[0][0] + cols[1][1]


def _mathieu_transition(a, g, q_hi):
    """The q in (0, q_hi) where |tr M| = 1 + exp(-g pi) (bracketed by a sign change)."""
    target = 1 + math.exp(-g * math.pi)
    return brentq(lambda q: abs(_mathieu_trace(a, q, g)) - target, 1e-9, q_hi, xtol=1e-13)


@pytest.mark.parametrize(("a", "g", "order", "q_hi"), [
    (1.0, 0.1, 1, 0.5), (1.08, 0.1, 1, 0.5), (0.95, 0.05, 1, 0.5), (4.0, 0.1, 2, 2.0)])
def test_mathieu_transition_curves_match_an_independent_monodromy(a, g, order, q_hi):
    # mode_thresholds for wbar^2 = a, Omega = 2, gamma = g is the damped Mathieu equation
    # itself with delta = 2 q
    ours = mode_thresholds(np.array([2.0]), np.array([math.sqrt(a)]), g, order)[0, 0] / 2
    reference = _mathieu_transition(a, g, q_hi)
    assert ours == pytest.approx(reference, rel=1e-8)


def test_points_on_the_tongue_boundary_are_neutral_and_the_tongue_is_unstable():
    gamma = 0.03
    tongues = damped_tongues(linear_lattice(3, 0.0, 0.05), orders=[1, 2], gamma=gamma,
                             depth_max=0.6, n_omega=41)
    assert tongues.status == "ok"
    for order in (1, 2):
        Omega, depth = tongues.tongue(order)
        finite = np.flatnonzero(np.isfinite(depth))
        for i in finite[:: max(1, finite.size // 3)]:
            a, g = 4 / Omega[i] ** 2, 2 * gamma / Omega[i]
            q = 2 * depth[i] / Omega[i] ** 2
            target = 1 + math.exp(-g * math.pi)
            assert abs(_mathieu_trace(a, q, g)) == pytest.approx(target, rel=1e-7)
            assert abs(_mathieu_trace(a, 0.98 * q, g)) < target  # below: decays
            assert abs(_mathieu_trace(a, 1.02 * q, g)) > target  # above: grows


def test_first_tongue_threshold_is_two_gamma_wbar_to_leading_order():
    # delta_c = 2 gamma wbar (Mathieu: q_c = g sqrt(a)) at Omega = 2 wbar; the
    # relative correction is of order gamma^2 (fitted slope), not gamma
    wbar = math.sqrt(1 + 0.2)  # omega0 = 1, kappa = 0.05: the q = pi mode is not the lowest
    params = LatticeParams(N=3, omega0=wbar, kappa=0.0, potential="linear", delta=0.0)
    gammas = np.array([0.04, 0.02, 0.01])
    errors = []
    for gamma in gammas:
        t = damped_tongues(params, orders=[1], gamma=gamma)
        assert t.threshold_Omega[0] == pytest.approx(2 * wbar, rel=gamma)
        errors.append(abs(t.thresholds[0] / (2 * gamma * wbar) - 1))
    assert max(errors) < gammas[0]
    slope = np.polyfit(np.log(gammas), np.log(errors), 1)[0]
    assert slope == pytest.approx(2.0, abs=0.2)


@pytest.mark.parametrize("order", [2, 3])
def test_higher_tongue_thresholds_scale_like_gamma_to_one_over_n(order):
    params = linear_lattice(3, 0.0, 0.05)
    gammas = np.array([4e-3, 2e-3, 1e-3])
    thresholds = [damped_tongues(params, orders=[order], gamma=g, depth_max=0.9).thresholds[0]
                  for g in gammas]
    slope = np.polyfit(np.log(gammas), np.log(thresholds), 1)[0]
    assert slope == pytest.approx(1 / order, abs=0.03)


def test_thresholds_agree_with_the_growth_rates_of_the_damped_hill_bands():
    gamma, N = 0.01, 8
    params = LatticeParams(N=N, kappa=0.05, potential="linear", delta=0.0, damping=gamma)
    tongues = damped_tongues(params, orders=[1, 2], depth_max=0.5)
    q = 2 * math.pi * np.arange(N) / N
    for d, om in zip(tongues.thresholds, tongues.threshold_Omega, strict=True):
        below = floquet_bloch_bands(q, 0.05, 0.999 * d, om, 0.0, damping=gamma)
        above = floquet_bloch_bands(q, 0.05, 1.001 * d, om, 0.0, damping=gamma)
        assert below.max_growth_rate < 0 < above.max_growth_rate


def test_unstable_intervals_are_where_the_growth_rate_is_positive():
    gamma = 0.02
    tongues = damped_tongues(linear_lattice(3, 0.0, 0.05), orders=[1], gamma=gamma,
                             depth_max=0.2, n_omega=801)
    (lo, hi), = tongues.unstable_intervals(0.1)
    for om, grows in ((lo - 1e-3, False), (0.5 * (lo + hi), True), (hi + 1e-3, False)):
        rate = floquet_bloch_bands([0.0], 0.0, 0.1, om, 0.0, damping=gamma).max_growth_rate
        assert (rate > 0) == grows


def test_every_normal_mode_of_the_damped_chain_decays_at_half_gamma():
    # exact multipliers exp((-gamma/2 -+ i sqrt(wk^2 - gamma^2/4)) T), checked against the
    # matrix exponential of the constant 2N x 2N system
    N, kappa, gamma, Omega = 6, 0.1, 0.3, 0.7
    q = 2 * math.pi * np.arange(N) / N
    bands = floquet_bloch_bands(q, kappa, 0.0, Omega, 0.0, damping=gamma, n_harmonics=4)
    assert np.allclose(bands.growth_rates, -gamma / 2, atol=1e-14, rtol=0)
    wk = np.sqrt(1 + 2 * kappa * (1 - np.cos(q)))
    T = 2 * math.pi / Omega
    nu = np.sqrt(wk**2 - gamma**2 / 4)
    closed = np.stack([np.exp((-gamma / 2 - 1j * nu) * T), np.exp((-gamma / 2 + 1j * nu) * T)], 1)
    assert np.allclose(bands.floquet_multipliers(), closed, atol=1e-12, rtol=0)
    lap = -2 * np.eye(N) + np.roll(np.eye(N), 1, 0) + np.roll(np.eye(N), -1, 0)
    system = np.block([[np.zeros((N, N)), np.eye(N)],
                       [-np.eye(N) + kappa * lap, -gamma * np.eye(N)]])
    reference = np.linalg.eigvals(expm(system * T))
    assert np.allclose(np.abs(reference), math.exp(-gamma * T / 2), rtol=1e-12)
    cost = np.abs(closed.ravel()[:, None] - reference[None, :])
    rows, cols = linear_sum_assignment(cost)
    assert cost[rows, cols].max() < 1e-11


def test_damped_hill_multipliers_equal_the_damped_ring_monodromy():
    # a travelling modulation (h != 0) couples the modes: the substitution still holds
    N, kappa, delta, Omega, gamma = 8, 0.1, 0.15, 2.05, 0.04
    h = 2 * math.pi / N
    q = 2 * math.pi * np.arange(N) / N
    bands = floquet_bloch_bands(q, kappa, delta, Omega, h, damping=gamma)
    assert bands.status == "ok"
    params = LatticeParams(N=N, kappa=kappa, Omega=Omega, h=h, potential="linear",
                           delta=delta, damping=gamma)
    T = 2 * math.pi / Omega
    matrix, _, _ = monodromy(params, np.zeros(N), np.zeros(N), 0.0, T, 400)
    reference = np.linalg.eigvals(matrix)
    predicted = bands.floquet_multipliers().ravel()
    cost = np.abs(predicted[:, None] - reference[None, :])
    rows, cols = linear_sum_assignment(cost)
    assert cost[rows, cols].max() < 1e-5  # the 4th-order scheme's error at 400 steps
    assert np.prod(np.abs(predicted)) == pytest.approx(math.exp(-N * gamma * T), rel=1e-10)


def test_undamped_bands_are_unchanged_bit_for_bit():
    q = np.linspace(0, 2 * math.pi, 9)
    a = floquet_bloch_bands(q, 0.1, 0.1, 2.1, 0.3)
    b = floquet_bloch_bands(q, 0.1, 0.1, 2.1, 0.3, damping=0.0)
    assert np.array_equal(a.frequencies, b.frequencies)
    assert np.array_equal(a.growth_rates, b.growth_rates)


def test_damped_bands_round_trip_through_a_file(tmp_path):
    bands = floquet_bloch_bands([0.0, 1.0], 0.1, 0.1, 2.0, 0.0, damping=0.05)
    loaded = type(bands).load(bands.save(tmp_path / "b.h5"))
    assert loaded.damping == 0.05
    assert np.array_equal(loaded.growth_rates, bands.growth_rates)


@pytest.mark.parametrize(("kwargs", "words"), [
    (dict(gamma=2.5), "2 omega_lin"), (dict(gamma=-0.1), "gamma"),
    (dict(orders=[0]), "orders"), (dict(depth_max=1.5), "depth_max")])
def test_damped_tongues_refuses_bad_input(kwargs, words):
    with pytest.raises(ParameterError, match=words):
        damped_tongues(linear_lattice(3, 0.0, 0.05).with_(damping=0.01), **kwargs)


def test_damped_tongues_refuses_a_travelling_modulation_and_per_site_damping():
    with pytest.raises(ParameterError, match="h = 0"):
        damped_tongues(linear_lattice(4, 0.1, 0.05, h=math.pi / 2), gamma=0.01)
    with pytest.raises(ParameterError, match="per-site"):
        damped_tongues(LatticeParams(N=3, potential="linear", damping=(0.1, 0.2, 0.1)))


def test_bands_cli_prints_damped_rates_and_thresholds(capsys):
    code = main(["bands", "--theory", "exact", "--kappa", "0", "--delta", "0.05", "--Omega",
                 "2", "--q", "0", "--orders", "0", "--damping", "0.01", "--json"])
    assert code == 0
    import json

    out = json.loads(capsys.readouterr().out)
    assert out["exact"]["damping"] == 0.01
    rate = out["records"][0]["growth_rate"]
    # u = exp(-gamma t/2) v: the undamped rate at stiffness 1 - gamma^2/4, minus gamma/2
    undamped = floquet_bloch_bands([0.0], 0, 0.05, 2, 0, omega0=math.sqrt(1 - 0.01**2 / 4))
    assert rate == pytest.approx(undamped.max_growth_rate - 0.005, rel=1e-9)
    first = out["tongues"][0]
    assert first["order"] == 1 and first["threshold_delta"] == pytest.approx(0.02, rel=1e-4)


@pytest.mark.parametrize(("extra", "flag"), [
    (["--damping", "0.1", "--Q", "10"], "--damping and --Q"),
    (["--damping", "3"], "--damping"), (["--Q", "0.4"], "--Q"),
    (["--damping", "0.1", "--theory", "first-order"], "--damping"),
    (["--damping", "1", "--Omega", "0", "--h", "2pi/3", "--delta", "0.9"], "--delta")])
def test_bands_cli_refuses_bad_damping(capsys, tmp_path, extra, flag):
    out = tmp_path / "b.h5"
    code = main(["bands", "--Omega", "2", "--nq", "3", "--out", str(out), *extra])
    assert_refused(capsys, code, flag, out)
