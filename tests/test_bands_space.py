"""Space-only modulation (Omega = 0, h = 2 pi j / L): Bloch bands, ring spectra, perturbations."""

from __future__ import annotations

import math

import numpy as np
import pytest

from floquet_breathers.spectral.hill import floquet_bloch_bands
from floquet_breathers.spectral.space_modulation import (
    IncommensurateModulationError,
    SpaceModulationSplitting,
    bloch_period,
    degenerate_matrix_elements,
    first_order_splitting,
    ring_bloch_wavenumbers,
    ring_dynamical_matrix,
    ring_static_spectrum,
    split_points,
    static_bloch_eigensystem,
)

KAPPA, DELTA = 0.1, 0.05


@pytest.mark.parametrize(("h", "expected"), [(2 * math.pi / 3, (1, 3)), (4 * math.pi / 3, (2, 3)),
                                             (-2 * math.pi / 3, (2, 3)), (math.pi, (1, 2)),
                                             (0.0, (0, 1)), (2 * math.pi * 3 / 7, (3, 7))])
def test_bloch_period_of_commensurate_modulations(h, expected):
    j, L = bloch_period(h)
    assert (j, L) == expected
    # the modulation really repeats after L sites and not before
    n = np.arange(40)
    assert np.allclose(np.cos(h * (n + L)), np.cos(h * n), atol=1e-12)
    for shorter in range(1, L):
        assert not np.allclose(np.cos(h * (n + shorter)), np.cos(h * n), atol=1e-6)


@pytest.mark.parametrize(("N", "h", "phi"), [(12, 2 * math.pi / 3, 0.0), (24, 2 * math.pi / 3, 0.7),
                                             (15, 2 * math.pi * 2 / 5, 0.3), (8, math.pi, 0.0),
                                             (12, 2 * math.pi / 12, 1.1), (9, 0.0, 0.0)])
def test_bloch_bands_equal_the_spectrum_of_the_modulated_ring(N, h, phi):
    ring = np.linalg.eigvalsh(ring_dynamical_matrix(N, KAPPA, DELTA, h, phi=phi))
    bloch = ring_static_spectrum(N, KAPPA, DELTA, h, phi=phi)
    assert np.allclose(np.sort(ring), bloch, atol=1e-12, rtol=0)
    # the same through floquet_bloch_bands (Omega = 0 path): + branch at the Bloch q's
    bands = floquet_bloch_bands(ring_bloch_wavenumbers(N, h), KAPPA, DELTA, 0.0, h, phi=phi)
    assert bands.method == "static-bloch" and bands.status == "ok"
    w = bands.quasi_frequencies[:, bands.branch > 0].ravel()
    assert np.allclose(np.sort(w**2), np.sort(ring), atol=1e-12, rtol=0)
    assert np.allclose(bands.quasi_frequencies[:, bands.branch < 0],
                       -bands.quasi_frequencies[:, bands.branch > 0], atol=0)


def test_static_phase_matters_as_the_lattice_geometry_says():
    # h = pi: cos(pi n + phi) = (-1)^n cos(phi), so phi = pi/2 removes the modulation and
    # phi = pi (a one-site shift) gives back the phi = 0 spectrum
    q = np.linspace(0, 2 * math.pi, 13)
    _, w2_half, _ = static_bloch_eigensystem(q, KAPPA, DELTA, math.pi, phi=math.pi / 2)
    unmodulated = 1 + 2 * KAPPA * (1 - np.cos(np.stack([q, q + math.pi], axis=1)))
    assert np.allclose(w2_half, np.sort(unmodulated, axis=1), atol=1e-14)
    h = 2 * math.pi / 3
    base = static_bloch_eigensystem(q, KAPPA, DELTA, h)[1]
    assert np.allclose(static_bloch_eigensystem(q, KAPPA, DELTA, h, phi=h)[1], base, atol=1e-13)
    assert np.allclose(static_bloch_eigensystem(q, KAPPA, DELTA, h, phi=-0.4)[1],
                       static_bloch_eigensystem(q, KAPPA, DELTA, h, phi=0.4)[1], atol=1e-13)
    assert not np.allclose(static_bloch_eigensystem(q, KAPPA, DELTA, h, phi=0.4)[1], base,
                           atol=1e-6)


def test_at_h_pi_both_sums_of_b_hit_and_the_split_is_plus_minus_delta_cos_phi():
    N = 8
    for phi in (0.0, 0.6):
        a, b = degenerate_matrix_elements([math.pi / 2], N, math.pi, phi)
        assert abs(a) < 1e-14 and abs(b[0]) == pytest.approx(abs(math.cos(phi)), abs=1e-14)
        _, w2, _ = static_bloch_eigensystem([math.pi / 2], KAPPA, 1e-3, math.pi, phi=phi)
        e0 = 1 + 2 * KAPPA
        assert np.allclose(w2[0], e0 + 1e-3 * abs(math.cos(phi)) * np.array([-1, 1]),
                           atol=1e-12)


def test_bloch_bands_have_the_period_of_the_reduced_zone():
    h = 2 * math.pi / 3
    q = np.linspace(0, 2 * math.pi, 29)
    _, w2, _ = static_bloch_eigensystem(q, KAPPA, DELTA, h)
    _, w2_shifted, _ = static_bloch_eigensystem(q + h, KAPPA, DELTA, h)
    assert np.allclose(w2, w2_shifted, atol=1e-13)


def test_matrix_elements_a_and_b_on_a_compatible_ring():
    N, h = 24, 2 * math.pi / 3
    q = 2 * math.pi * np.arange(N) / N
    a, b = degenerate_matrix_elements(q, N, h)
    assert abs(a) < 1e-14  # h = 2 pi / L with N = R L: no global shift
    special = split_points(h)
    assert np.allclose(special, [math.pi / 3, 2 * math.pi / 3, 4 * math.pi / 3, 5 * math.pi / 3])
    on = np.isclose(q[:, None], special[None, :], atol=1e-12).any(axis=1)
    assert np.allclose(np.abs(b[on]), 0.5, atol=1e-13)
    assert np.allclose(np.abs(b[~on]), 0.0, atol=1e-13)
    _, b_special = degenerate_matrix_elements(special, N, h)
    assert np.allclose(np.abs(b_special), 0.5, atol=1e-13)
    a0, _ = degenerate_matrix_elements(q, N, 0.0)
    assert a0 == pytest.approx(1.0)


def test_split_points_degenerate_pairwise_at_h_pi_and_vanish_without_modulation():
    assert np.allclose(split_points(math.pi), [math.pi / 2, 3 * math.pi / 2])
    assert split_points(0.0).size == 0 and split_points(2 * math.pi).size == 0
    h = 2 * math.pi / 5
    for qs in split_points(h):
        assert min(abs(math.remainder(2 * qs + h, 2 * math.pi)),
                   abs(math.remainder(2 * qs - h, 2 * math.pi))) < 1e-12


def _levels_near(q_special, N, h, delta):
    ring = np.linalg.eigvalsh(ring_dynamical_matrix(N, KAPPA, delta, h))
    e0 = 1 + 2 * KAPPA * (1 - math.cos(q_special))
    return np.sort(ring[np.argsort(np.abs(ring - e0))[:2]]), e0


def test_splitting_at_q_h_over_2_is_plus_minus_delta_over_2_in_w_squared():
    N, h = 24, 2 * math.pi / 3
    k_special = round((h / 2) / (2 * math.pi / N))
    deltas = np.array([1e-2, 5e-3, 2.5e-3])
    errors = []
    for delta in deltas:
        (low, high), e0 = _levels_near(h / 2, N, h, delta)
        theory = first_order_splitting(N, KAPPA, delta, h)
        assert theory.w2_lower[k_special] == pytest.approx(e0 - delta / 2, abs=1e-14)
        assert theory.w2_upper[k_special] == pytest.approx(e0 + delta / 2, abs=1e-14)
        errors.append(max(abs(low - theory.w2_lower[k_special]),
                          abs(high - theory.w2_upper[k_special])))
        assert (high - low) / delta == pytest.approx(1.0, abs=20 * delta)
    slope = np.polyfit(np.log(deltas), np.log(errors), 1)[0]
    assert abs(slope - 2) < 0.3, (slope, errors)


def test_first_order_splitting_matches_the_ring_everywhere_to_order_delta_squared():
    N, h, delta = 24, 2 * math.pi / 3, 2e-3
    theory = first_order_splitting(N, KAPPA, delta, h)
    ring = np.sort(np.linalg.eigvalsh(ring_dynamical_matrix(N, KAPPA, delta, h)))
    # each degenerate pair k, -k gives (lower, upper); k = 0, N/2 give one level each
    k = np.arange(N)
    keep = k <= N // 2
    predicted = np.sort(np.concatenate([theory.w2_lower[keep],
                                        theory.w2_upper[keep & (k % (N // 2) != 0)]]))
    assert predicted.size == N
    assert np.max(np.abs(predicted - ring)) < 5 * delta**2


def test_splitting_result_roundtrip(tmp_path):
    theory = first_order_splitting(12, KAPPA, DELTA, 2 * math.pi / 3)
    back = SpaceModulationSplitting.load(theory.save(tmp_path / "split.h5"))
    assert np.array_equal(back.b, theory.b) and np.array_equal(back.w2_upper, theory.w2_upper)
    assert (back.N, back.h, back.a) == (theory.N, theory.h, theory.a)


def test_incommensurate_or_incompatible_input_is_refused():
    with pytest.raises(IncommensurateModulationError, match="2 pi j / L"):
        bloch_period(0.5)
    with pytest.raises(IncommensurateModulationError, match="2 pi j / L"):
        static_bloch_eigensystem([0.0], KAPPA, DELTA, 1.0)
    for call in (lambda: degenerate_matrix_elements([0.0], 10, 2 * math.pi / 3),
                 lambda: first_order_splitting(10, KAPPA, DELTA, 2 * math.pi / 3),
                 lambda: ring_bloch_wavenumbers(10, 2 * math.pi / 3)):
        with pytest.raises(IncommensurateModulationError, match="multiple of the modulation"):
            call()
    with pytest.raises(ValueError, match="delta must be >= 0"):
        static_bloch_eigensystem([0.0], KAPPA, -0.1, 2 * math.pi / 3)
    with pytest.raises(ValueError, match="N must be an integer >= 3"):
        ring_dynamical_matrix(2, KAPPA, DELTA, 0.0)
