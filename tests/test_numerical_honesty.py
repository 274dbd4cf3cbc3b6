"""No inaccurate or non-finite result reported as fine: step limits, K-error status,
energy overflow, unresolved modulation, Fourier truncation and verdict resolution."""

from __future__ import annotations

import math

import numpy as np
import pytest

from floquet_breathers.integrators import (
    SCHEMES,
    IntegrationBlowUp,
    highest_frequency,
    integrate,
    max_stable_dt,
    resolved_steps,
)
from floquet_breathers.model import LatticeParams
from floquet_breathers.orbits import BreatherProblem, ProblemError, find_breather
from floquet_breathers.stability import floquet_spectrum


@pytest.mark.parametrize("name", list(SCHEMES))
def test_stability_limit_separates_bounded_from_growing_oscillations(name):
    """Just below the computed limit a harmonic oscillator stays bounded for many steps;
    just above it, it grows (the limit is where |trace| of the step matrix reaches 2)."""
    scheme = SCHEMES[name]
    params = LatticeParams(N=3, kappa=0.0, potential="linear", delta=0.0)
    z = scheme.stability_limit
    below = integrate(params, np.array([1.0, 0, 0]), np.zeros(3), 2000 * 0.99 * z,
                      0.99 * z, scheme=name, k_error_limit=1e9)
    assert np.max(np.abs(below.u)) < 50
    with pytest.raises(ValueError, match="beyond the stability limit"):
        integrate(params, np.array([1.0, 0, 0]), np.zeros(3), 20 * z, 1.01 * z, scheme=name)
    if name == "leapfrog":
        assert z == pytest.approx(2.0, rel=1e-12)


def test_dt_limit_uses_the_fastest_mode_of_the_lattice():
    params = LatticeParams(N=8, kappa=1e4, potential="linear", delta=0.0)
    assert highest_frequency(params) == pytest.approx(math.sqrt(1 + 4e4), rel=1e-12)
    limit = max_stable_dt(params, "leapfrog")
    with pytest.raises(ValueError, match=f"{limit:.4g}"):
        integrate(params, np.ones(8), np.zeros(8), 1.0, 1.5 * limit, scheme="leapfrog")


def test_a_coarse_run_is_inaccurate_not_ok():
    params = LatticeParams(N=16, Omega=0.05, h=0.5)
    u0 = np.random.default_rng(0).uniform(-0.5, 0.5, 16)
    coarse = integrate(params, u0, np.zeros(16), 200.0, 1.5, scheme="leapfrog")
    assert coarse.max_relative_k_error > 1e-6
    assert coarse.status.startswith("inaccurate")
    fine = integrate(params, u0, np.zeros(16), 200.0, 0.05)
    assert fine.status == "ok" and fine.max_relative_k_error < 1e-10


def test_energy_overflow_of_a_finite_state_is_a_blow_up():
    params = LatticeParams(N=16)
    u0 = np.full(16, 1e200)
    with pytest.raises(IntegrationBlowUp, match="non-finite energy"):
        integrate(params, u0, np.zeros(16), 1.0, 0.05)
    cut = integrate(params, u0, np.zeros(16), 1.0, 0.05, stop_on_blow_up=False)
    assert cut.status.startswith("blow-up")
    assert cut.times.size == 1  # even the initial energy overflows: nothing after it is kept


def test_steps_resolve_the_modulation_and_refuse_the_impossible():
    params = LatticeParams(N=16, Omega=50.0)
    n = resolved_steps(params, 10.0, 0.05)
    assert 10.0 / n <= 0.05 and n >= 20 * 10.0 / params.modulation_period
    with pytest.raises(ProblemError, match="needs .* steps"):
        find_breather(BreatherProblem.create(0.98, "1/1000000000"))


@pytest.mark.slow  # tens of seconds
def test_fourier_solution_with_a_non_periodic_orbit_is_not_converged():
    """wb = 0.95 at ratio 10 with the default truncation: the coefficients solve the
    truncated system but the orbit they give drifts in time."""
    breather = find_breather(BreatherProblem.create(0.95, "10"), method="fourier")
    assert breather.periodicity_error > 1e-8
    assert not breather.converged
    assert "not T-periodic in time" in breather.status.reason
    shot = find_breather(BreatherProblem.create(0.95, "10"))
    assert shot.converged and shot.periodicity_error < 1e-10


def test_a_pair_at_plus_one_within_its_uncertainty_is_stable_within_resolution():
    slow = BreatherProblem.create(0.98, "10")
    breather = find_breather(slow)
    spec = floquet_spectrum(slow.params, breather.u0, breather.p0, 0.0, slow.period,
                            breather.n_steps, symmetry="in")
    near = np.min(np.abs(spec.mu))
    assert near <= spec.mu_tolerance  # the remnant phase pair: |mu| below its resolution
    assert spec.resolution == pytest.approx(math.sqrt(2 * spec.mu_tolerance), rel=0.5)
    assert spec.verdict.startswith("stable within resolution")
    assert not spec.max_abs_resolved and spec.to_dict()["max_abs_resolved"] is False
    fast = BreatherProblem.create(0.98, "1/2")
    b2 = find_breather(fast)
    s2 = floquet_spectrum(fast.params, b2.u0, b2.p0, 0.0, fast.period, b2.n_steps,
                          symmetry="in")
    assert s2.verdict == "stable" and s2.resolution == 0.0 and s2.max_abs_resolved


def test_branch_points_carry_the_verdict_and_its_resolution(tmp_path):
    """A short branch at ratio 10 (the remnant phase pair within its uncertainty of +1):
    every stable point says "stable within resolution R" with R the spectrum's own, in the
    summary, the JSON and the file; at ratio 1/2 the verdict is plain "stable"."""
    from floquet_breathers.continuation import Branch, ContinuationOptions, continue_in_parameter

    slow = BreatherProblem.create(0.98, "10")
    options = ContinuationOptions(step=0.0005, events=False)
    branch = continue_in_parameter(slow, "wb", 0.979, options)
    assert len(branch) >= 2
    for i, point in enumerate(branch.points):
        spec = branch.spectrum(i)
        assert point.resolution == pytest.approx(spec.resolution, rel=1e-6, abs=1e-15)
        assert point.verdict == spec.verdict
    unresolved = [p for p in branch.points if p.stability == "stable" and p.resolution > 0]
    assert unresolved, "ratio 10 should leave the phase pair unresolved"
    assert "stable within resolution" in branch.summary()
    data = branch.to_dict()
    assert data["verdicts"] == [p.verdict for p in branch.points]
    assert max(r["resolution"] for r in data["runs"]) == pytest.approx(
        max(p.resolution for p in branch.points))
    again = Branch.load(branch.save(tmp_path / "b.h5"))
    assert [p.verdict for p in again.points] == [p.verdict for p in branch.points]
    fast = continue_in_parameter(BreatherProblem.create(0.98, "1/2"), "wb", 0.979, options)
    assert all(p.verdict == p.stability and p.resolution == 0.0 for p in fast.points)
