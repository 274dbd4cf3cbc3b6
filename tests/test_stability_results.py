"""FloquetSpectrum files and dicts, input errors, Krein logic on degenerate eigenvalues and
the classification rules on constructed multiplier sets."""

from __future__ import annotations

import json

import numpy as np
import pytest
import scipy.linalg

from floquet_breathers.integrators import symplectic_form, symplecticity_error
from floquet_breathers.model import LatticeParams
from floquet_breathers.model.params import linear_lattice
from floquet_breathers.stability import (
    OSCILLATORY,
    PERIOD_DOUBLING,
    REAL,
    STABLE,
    FloquetSpectrum,
    classify_mu,
    classify_multipliers,
    floquet_spectrum,
    group_multipliers,
    krein_signatures,
    multipliers_from_mu,
)

MODULATED = linear_lattice(N=5, kappa=0.1, delta=0.2, Omega=1.3)
T_MOD = 2 * np.pi / 1.3


def spectrum_of_trivial_orbit(**options) -> FloquetSpectrum:
    zero = np.zeros(MODULATED.N)
    return floquet_spectrum(MODULATED, zero, zero, 0.0, T_MOD, n_steps=120, **options)


# -- files and dicts ---------------------------------------------------------------------
@pytest.mark.parametrize("options", [{}, {"symmetry": "in", "extended": True}])
def test_save_load_round_trip(tmp_path, options):
    spectrum = spectrum_of_trivial_orbit(**options)
    path = spectrum.save(tmp_path / "spectrum.h5")
    loaded = FloquetSpectrum.load(path)
    assert loaded.params == spectrum.params
    for name in ("multipliers", "eigenvectors", "krein", "thresholds", "localized", "mu",
                 "monodromy", "group"):
        np.testing.assert_array_equal(getattr(loaded, name), getattr(spectrum, name))
    for name in ("stability", "max_abs", "tolerance", "symmetry", "extended", "n_steps",
                 "message", "most_localized", "center"):
        assert getattr(loaded, name) == getattr(spectrum, name)


def test_to_dict_is_json_with_pairs():
    spectrum = spectrum_of_trivial_orbit(symmetry="quad")
    data = json.loads(json.dumps(spectrum.to_dict()))
    lam = np.array([complex(re, im) for re, im in data["multipliers"]])
    np.testing.assert_allclose(lam, spectrum.multipliers)
    assert data["stability"] == spectrum.stability
    assert len(data["mu"]) == MODULATED.N


# -- input errors --------------------------------------------------------------------------
@pytest.mark.parametrize(("kwargs", "text"), [
    ({"period": 1.1 * T_MOD}, "whole number"),
    ({"period": -1.0}, "positive"),
    ({"n_steps": 121, "symmetry": "in"}, "even"),
    ({"symmetry": "sideways"}, "unknown symmetry"),
    ({"p0": np.full(5, 0.1), "symmetry": "in"}, "not symmetric"),
    ({"u0": np.full(5, 0.1), "symmetry": "quad"}, "not symmetric"),
    ({"params": MODULATED.with_(h=0.5), "symmetry": "in"}, "not even about t0"),
    ({"t0": 0.4, "symmetry": "in"}, "not even about t0"),
    ({"u0": np.zeros(4)}, "N = 5"),
    ({"u0": np.array([0, 0, np.nan, 0, 0])}, "non-finite"),
    ({"center": 9}, "center"),
])
def test_bad_input_gives_clear_error(kwargs, text):
    call = {"params": MODULATED, "u0": np.zeros(5), "p0": np.zeros(5), "t0": 0.0,
            "period": T_MOD, "n_steps": 120}
    call.update(kwargs)
    with pytest.raises(ValueError, match=text):
        floquet_spectrum(**call)


def test_non_periodic_state_is_flagged():
    spectrum = floquet_spectrum(MODULATED, np.full(5, 0.3), np.zeros(5), 0.0, T_MOD,
                                n_steps=120)
    assert spectrum.orbit_residual > 1e-3
    assert "not T-periodic" in spectrum.message


# -- Krein signatures on degenerate eigenvalues --------------------------------------------
def random_symplectic(dim: int, seed: int) -> np.ndarray:
    """exp(J S) with S symmetric is symplectic."""
    rng = np.random.default_rng(seed)
    s = rng.normal(size=(dim, dim))
    return scipy.linalg.expm(0.3 * symplectic_form(dim) @ (s + s.T))


def two_oscillators(signs, w: float, period: float) -> np.ndarray:
    """Monodromy of H = sum_k s_k w (q_k^2 + p_k^2)/2 (ordering q1, q2, p1, p2)."""
    c, s = np.cos(w * period), np.sin(w * period)
    m = np.zeros((4, 4))
    for k, sign in enumerate(signs):
        # q' = s_k w p, p' = -s_k w q
        m[k, k], m[k, k + 2] = c, sign * s
        m[k + 2, k], m[k + 2, k + 2] = -sign * s, c
    return m


@pytest.mark.parametrize(("signs", "expected"), [((1, 1), {1}), ((1, -1), {-1, 1})])
def test_krein_inertia_of_degenerate_eigenvalue(signs, expected):
    """A double multiplier e^{-i w T} of two positive oscillators has signatures (+, +); of a
    positive and a negative-energy oscillator (+, -), whatever basis the solver returns."""
    w, period = 1.0, 2.0
    s = random_symplectic(4, seed=3)
    matrix = s @ two_oscillators(signs, w, period) @ np.linalg.inv(s)
    assert symplecticity_error(matrix) < 1e-12
    # Pure modes: (q_k, p_k) = (1, -i s_k) has multiplier e^{-i w T}; mapped by s.
    pure = np.zeros((4, 2), complex)
    for k, sign in enumerate(signs):
        pure[k, k], pure[k + 2, k] = 1.0, -1j * sign
    modes = s @ pure
    lam = np.repeat([np.exp(-1j * w * period), np.exp(1j * w * period)], 2)
    vec = np.concatenate([modes, modes.conj()], axis=1)
    # Mix each degenerate pair as v_a +- v_b / 2 (v_a the larger |S|, G-orthogonal modes):
    # both mixtures carry the sign of v_a, so only the inertia of the eigenspace can
    # restore (+, -).
    for pair in ([0, 1], [2, 3]):
        raw = np.imag(np.sum(vec[:2, pair] * vec[2:, pair].conj(), axis=0))
        a, b = np.array(pair)[np.argsort(-np.abs(raw))]
        vec[:, a], vec[:, b] = vec[:, a] + 0.5 * vec[:, b], vec[:, a] - 0.5 * vec[:, b]
    krein, values, vectors = krein_signatures(lam, vec, 1e-10, 1e-8, 1e-6)
    lower = np.flatnonzero(np.abs(lam - np.exp(-1j * w * period)) < 1e-6)
    assert set(krein[lower].tolist()) == expected
    assert sorted(krein.tolist()) == sorted([*krein[lower].tolist(), *(-krein[lower]).tolist()])
    # returned vectors are still eigenvectors
    for i in range(4):
        assert np.linalg.norm(matrix @ vectors[:, i] - lam[i] * vectors[:, i]) < 1e-8
    assert np.all(np.abs(values) > 1e-3)
    # without the degenerate-cluster treatment the mixed basis gives one sign only
    plain, _, _ = krein_signatures(lam, vec, 1e-10, 1e-8, 0.0)
    assert len(set(plain[lower].tolist())) == 1


def test_krein_zero_off_circle_and_at_unit():
    lam = np.array([2.0, 0.5, 1.0, 1.0])
    vec = np.eye(4, dtype=complex)
    vec[:, 2] = [1, 0, 1j, 0]  # would have S = -1/2 if it counted
    krein, _, _ = krein_signatures(lam, vec, 1e-10, 1e-8, 1e-6)
    np.testing.assert_array_equal(krein, 0)


# -- classification rules ----------------------------------------------------------------
def quadruplet(r, theta):
    z = r * np.exp(1j * theta)
    return [z, np.conj(z), 1 / z, 1 / np.conj(z)]


@pytest.mark.parametrize(("lam", "expected"), [
    ([np.exp(0.3j), np.exp(-0.3j), -1.0, -1.0], STABLE),
    ([1.2, 1 / 1.2, np.exp(0.3j), np.exp(-0.3j)], REAL),
    ([-1.2, -1 / 1.2, np.exp(0.3j), np.exp(-0.3j)], PERIOD_DOUBLING),
    (quadruplet(1.05, 0.7), OSCILLATORY),
    ([*quadruplet(1.01, 0.7), 1.3, 1 / 1.3], REAL),  # the largest modulus decides
])
def test_classify_constructed_multipliers(lam, expected):
    verdict = classify_multipliers(lam, 1e-9)
    assert verdict.stability == expected
    assert verdict.max_abs == pytest.approx(np.max(np.abs(lam)))


def test_classification_uses_the_stated_threshold():
    lam = [1 + 1e-7, 1 / (1 + 1e-7)]
    assert classify_multipliers(lam, 1e-6).stability == STABLE
    assert classify_multipliers(lam, 1e-8).stability == REAL


@pytest.mark.parametrize(("mu", "expected"), [
    ([-0.3, -1.9], STABLE),
    ([-0.3, 1e-9], REAL),
    ([-0.3, -2.001], PERIOD_DOUBLING),
    ([-0.3 + 0.01j, -0.3 - 0.01j], OSCILLATORY),
])
def test_classify_mu(mu, expected):
    verdict = classify_mu(mu, 1e-12)
    assert verdict.stability == expected
    lam = multipliers_from_mu(mu)
    assert verdict.max_abs == pytest.approx(np.max(np.abs(lam)), rel=1e-14)


def test_multipliers_from_mu_solve_the_pair_equation():
    rng = np.random.default_rng(5)
    mu = np.concatenate([rng.uniform(-3, 1, 6), rng.normal(size=2) + 1j * rng.normal(size=2)])
    lam = multipliers_from_mu(mu)
    np.testing.assert_allclose(lam + 1 / lam, np.repeat(2 * (1 + mu), 2), atol=1e-12)
    # mu = 1e-14: |lambda| - 1 = mu + sqrt(mu (2 + mu)) ~ 1.4e-7 to round-off
    mu = 1e-14
    assert abs(abs(multipliers_from_mu([mu])[0]) - 1 - (mu + np.sqrt(mu * (2 + mu)))) < 3e-16


def test_group_multipliers_forms_symplectic_sets():
    lam = np.array([*quadruplet(1.05, 0.7), 1.3, 1 / 1.3, np.exp(0.4j), np.exp(-0.4j), 1.0, 1.0])
    rng = np.random.default_rng(0)
    order = rng.permutation(lam.size)
    group = group_multipliers(lam[order], 1e-9)
    sizes = sorted(np.bincount(group).tolist())
    assert sizes == [2, 2, 2, 4]
    quad_group = group[np.flatnonzero(order == 0)[0]]
    assert sorted(np.flatnonzero(group == quad_group).tolist()) == sorted(
        np.flatnonzero(order < 4).tolist())


@pytest.mark.parametrize("omega", [2.0, 1.96])
def test_paper_lattice_at_rest_and_the_first_mathieu_tongue(omega):
    """u = 0 of the cantilever lattice: every site obeys u'' = -(1 + delta cos Omega t) u,
    delta = d1 d2.  In Mathieu form (a = 4/Omega^2, q = 2 delta/Omega^2) the first tongue is
    |a - 1| < q: Omega = 2 is at its centre (period doubling over T_m, growth rate
    delta/4), Omega = 1.96 (= 2 wb of the paper) just outside it (stable, as a <= 1 + q fails
    for every mode of the band w_q >= 1)."""
    params = LatticeParams(N=6, Omega=omega)
    zero = np.zeros(params.N)
    period = 2 * np.pi / omega
    delta = params.modulation_depth
    inside = abs(4 / omega**2 - 1) < 2 * delta / omega**2
    spectrum = floquet_spectrum(params, zero, zero, 0.0, period, n_steps=200, symmetry="in")
    if inside:
        assert spectrum.stability == PERIOD_DOUBLING
        assert np.log(spectrum.max_abs) / period == pytest.approx(delta / 4, rel=0.02)
    else:
        assert spectrum.stability == STABLE
    assert spectrum.stability_direct == spectrum.stability
