"""Frequency ratios, breather problems, resonance flags and the anticontinuous seeds."""

import math

import numpy as np
import pytest

from floquet_breathers.integrators import integrate
from floquet_breathers.model.params import LatticeParams, ParameterError
from floquet_breathers.orbits import (
    BreatherProblem,
    FrequencyRatio,
    ProblemError,
    RatioError,
    SeedError,
    anticontinuous_seed,
    oscillator_frequency,
    parse_coding,
    phonon_resonances,
    single_oscillator_orbit,
)
from floquet_breathers.orbits.seeds import amplitude_for_frequency

WB = 0.98


# -- ratio ----------------------------------------------------------------------------------
@pytest.mark.parametrize("text, m_b, m_m", [("10", 10, 1), ("10/3", 10, 3), ("1/2", 1, 2),
                                            (" 3 / 4 ", 3, 4), (7, 7, 1)])
def test_ratio_parses_reduced_fractions(text, m_b, m_m):
    ratio = FrequencyRatio.parse(text)
    assert (ratio.m_b, ratio.m_m) == (m_b, m_m)
    omega = ratio.omega_for(WB)
    # T = m_b T_b = m_m T_m, and wb/Omega = m_b/m_m
    assert math.isclose(ratio.common_period(WB), m_m * 2 * math.pi / omega, rel_tol=1e-15)
    assert math.isclose(WB / omega, m_b / m_m, rel_tol=1e-15)
    assert FrequencyRatio.parse(str(ratio)) == ratio


@pytest.mark.parametrize("text, hint", [("10/2", "write 5"), ("0", "positive"),
                                        ("-3", "positive"), ("1/-2", "positive"),
                                        ("abc", "m_b/m_m"), ("3.3", "33/10"),
                                        ("1/0", "positive"), ("2/4", "write 1/2")])
def test_ratio_rejects_bad_input_with_a_hint(text, hint):
    with pytest.raises(RatioError, match=hint):
        FrequencyRatio.parse(text)


def test_ratio_rejects_floats_and_bad_wb():
    with pytest.raises(RatioError, match="decimal"):
        FrequencyRatio.parse(0.5)
    with pytest.raises(ValueError, match="wb"):
        FrequencyRatio(10).omega_for(-1.0)


# -- problem --------------------------------------------------------------------------------
def test_problem_sets_omega_and_centres_the_coding():
    pr = BreatherProblem.create(WB, "10/3", "quad", "page-anti", N=20)
    assert math.isclose(pr.Omega, WB * 3 / 10, rel_tol=1e-15)
    assert pr.params.N == 20
    assert list(pr.sites) == [10, 11]
    assert list(pr.site_signs[9:13]) == [0, 1, -1, 0]
    assert pr.is_reversible
    st = BreatherProblem.create(WB, "1", mode="1,0,-1")
    assert st.coding == (1, 0, -1) and list(st.sites) == [7, 8, 9]


@pytest.mark.parametrize("kwargs, error, text", [
    (dict(wb=0.0, ratio="10"), ProblemError, "wb must be > 0"),
    (dict(wb=-0.5, ratio="10"), ProblemError, "wb must be > 0"),
    (dict(wb=WB, ratio="10", N=2), ParameterError, "N must be an integer >= 3"),
    (dict(wb=WB, ratio="10", mode="pgae-in"), ProblemError, "st, page-in, page-anti"),
    (dict(wb=WB, ratio="10", mode="1,2"), ProblemError, "outside"),
    (dict(wb=WB, ratio="10", mode="0,0"), ProblemError, "excites no site"),
    (dict(wb=WB, ratio="10", mode="1,1,1,1", N=3), ProblemError, "N >= 4"),
    (dict(wb=WB, ratio="10", family="phase"), ProblemError, "'in'"),
    (dict(wb=WB, ratio="4/2"), RatioError, "write 2"),
])
def test_problem_rejects_bad_input(kwargs, error, text):
    with pytest.raises(error, match=text):
        BreatherProblem.create(**kwargs)


def test_problem_rejects_contradicting_omega():
    with pytest.raises(ProblemError, match="Omega is set by wb"):
        BreatherProblem(LatticeParams(Omega=0.5), WB, FrequencyRatio(10))


def test_space_modulation_forbids_the_symmetric_solver():
    pr = BreatherProblem.create(WB, "10", h=0.4)
    assert not pr.is_reversible
    with pytest.raises(ProblemError, match="h = 0"):
        pr.require_reversible()
    generic = BreatherProblem.create(WB, "10", phi=0.3)
    with pytest.raises(ProblemError, match="phi = 0 or pi"):
        generic.require_reversible()
    assert BreatherProblem.create(WB, "10", phi=math.pi).modulation_phase_kind == "min"


def test_parse_coding_forms():
    assert parse_coding("st") == (1,)
    assert parse_coding([1, -1]) == (1, -1)
    assert parse_coding(" 1, 0 ,-1") == (1, 0, -1)


# -- resonances -----------------------------------------------------------------------------
def _brute_force_resonances(params, wb, omega, m_range=200):
    """(m, s) with s wb - m Omega = omega_q for some q, by solving cos q directly."""
    found = set()
    for sign in (1, -1):
        for m in range(-m_range, m_range + 1):
            w = sign * wb - m * omega
            if w <= 0:
                continue
            cos_q = 1 - (w * w - params.omega0**2) / (2 * params.kappa)
            if -1 <= cos_q <= 1:
                found.add((m, sign))
    return found


@pytest.mark.parametrize("wb, ratio, in_band, in_replica", [
    # wb = 1.005 = 10 Omega is in the band, and so is -wb + 20 Omega = wb (negative band)
    (WB, "10", False, False), (WB, "40", False, True), (1.005, "10", True, True),
    # wb + Omega reaches the top of the band past wb/Omega = wb/(omega_max - wb) = 32.3
    (WB, "1/2", False, False), (WB, "32", False, False), (WB, "33", False, True)])
def test_band_and_replica_flags(wb, ratio, in_band, in_replica):
    pr = BreatherProblem.create(wb, ratio)
    assert pr.in_band is in_band
    assert pr.in_replica is in_replica
    got = {(r.m, r.sign) for r in phonon_resonances(pr.params, wb, pr.Omega)}
    assert got == _brute_force_resonances(pr.params, wb, pr.Omega)
    assert pr.flags["in_band"] is in_band


# -- seeds ----------------------------------------------------------------------------------
def test_oscillator_frequency_small_amplitude_limit():
    """omega(A) = omega0 - 9 A^2 / (16 d0^5) + O(A^4) (Lindstedt, G = u^2/2d0^3 - 3u^4/8d0^5)."""
    params = LatticeParams()
    deviations = []
    for amp in (0.05, 0.1):
        lindstedt = -9 * amp**2 / (16 * params.d0**5)
        deviations.append(abs((oscillator_frequency(params, amp) - 1.0) / lindstedt - 1.0))
    assert deviations[1] < 5e-3
    # the relative error of the first-order formula is O(A^2)
    assert 3.0 < deviations[1] / deviations[0] < 5.0


def test_unmodulated_orbit_matches_the_amplitude_frequency_relation():
    """Shooting the single oscillator (d2 = 0) reproduces the quadrature formula for T(A)."""
    pr = BreatherProblem.create(WB, "1", d2=0.0)
    orbit = single_oscillator_orbit(pr)
    assert orbit.amplitude == pytest.approx(amplitude_for_frequency(pr.params, WB), rel=1e-9)


@pytest.mark.parametrize("ratio", ["1/2", "10/3"])
@pytest.mark.parametrize("family", ["in", "quad"])
def test_single_oscillator_orbit_is_periodic_with_frequency_wb(ratio, family):
    pr = BreatherProblem.create(WB, ratio, family)
    orbit = single_oscillator_orbit(pr)
    assert orbit.residual < 1e-12
    assert orbit.periodicity_error < 1e-12
    # the orbit turns 2 m_b times through u = 0 in one common period T
    params = pr.params.with_(N=3, kappa=0.0)
    steps = 2 * math.ceil(pr.period / 0.1)
    traj = integrate(params, [orbit.u0, 0, 0], [orbit.p0, 0, 0], pr.period, pr.period / steps)
    u = traj.u[:, 0]
    if family == "quad":  # starts at u = 0 exactly: count crossings of the interior samples
        u = u[1:-1]
    crossings = np.count_nonzero(np.sign(u[1:]) != np.sign(u[:-1]))
    expected = 2 * pr.ratio.m_b - (1 if family == "quad" else 0)
    assert crossings == expected


def test_seed_places_the_orbit_on_the_coded_sites():
    pr = BreatherProblem.create(WB, "10", "in", "1,0,-1")
    orbit = single_oscillator_orbit(pr)
    u0, p0 = anticontinuous_seed(pr)
    expected = np.zeros(pr.params.N)
    expected[pr.sites] = np.array([1, 0, -1]) * orbit.u0
    np.testing.assert_array_equal(u0, expected)
    np.testing.assert_array_equal(p0, np.zeros(pr.params.N))


def test_seed_errors_are_clear():
    with pytest.raises(SeedError, match="outside"):
        anticontinuous_seed(BreatherProblem.create(1.005, "10"))
    with pytest.raises(SeedError, match="linear lattice"):
        anticontinuous_seed(BreatherProblem.create(WB, "10", potential="linear", d2=0.0))
