"""Traveling families: continuation with the spectrum of S_s M at every point, branch files
(old and new), resonant lines in the XTDFT and the wing where a line crosses a band."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from floquet_breathers.continuation import (
    Branch,
    ContinuationError,
    ContinuationOptions,
    continue_in_parameter,
    resume_branch,
)
from floquet_breathers.integrators import integrate
from floquet_breathers.model.energy import phonon_frequency
from floquet_breathers.orbits import (
    TravelingBreather,
    TravelingProblem,
    find_traveling_breather,
    traveling_residual,
)
from floquet_breathers.spectral.resonant import (
    line_band_crossings,
    line_orders,
    line_weight,
    resonant_lines,
)
from floquet_breathers.spectral.xtdft import xtdft

DATA = Path(__file__).parent / "data"
T_F = 57.84785


@pytest.fixture(scope="module")
def free() -> TravelingBreather:
    orbit = find_traveling_breather(TravelingProblem.create(1, 9, 0, T_F=T_F, N=32,
                                                            kappa=0.1, d2=0.0))
    assert orbit.converged
    return orbit


@pytest.fixture(scope="module")
def kappa_branch(free, tmp_path_factory) -> tuple[Branch, Path]:
    path = tmp_path_factory.mktemp("branch") / "kappa.h5"
    branch = continue_in_parameter(free.problem, "kappa", 0.085,
                                   ContinuationOptions(step=0.005), seed=free, path=path)
    return branch, path


# -- continuation -----------------------------------------------------------------------------
def test_each_point_of_a_kappa_branch_is_an_exact_traveling_breather(kappa_branch):
    branch, _ = kappa_branch
    assert branch.kind == "TravelingBreather" and branch.stop_code == "end"
    assert np.allclose(branch.values, [0.085, 0.09, 0.095, 0.1], atol=1e-12)
    for i, point in enumerate(branch.points):
        pr = branch.problem_at(i)
        assert pr.params.kappa == pytest.approx(point.value) and pr.T_F == T_F
        r, _ = traveling_residual(pr, np.concatenate([point.u0, point.p0]), point.n_steps,
                                  jacobian=False)
        assert np.max(np.abs(r)) < 1e-12
        assert point.multipliers.size == 64 and point.stability
        assert point.null_vectors.shape == (2, 64)  # the two free directions, passed on
    # the phase conditions keep the orbit from sliding along its family between points
    steps = np.max(np.abs(np.diff(branch.u0, axis=0)), axis=1)
    assert np.all(steps < 0.1)


def test_traveling_branch_file_round_trips_and_resumes(kappa_branch, monkeypatch):
    branch, path = kappa_branch
    again = Branch.load(path)
    assert again.kind == "TravelingBreather" and again.problem == branch.problem
    for name in ("values", "u0", "p0", "multipliers", "krein", "max_abs", "background"):
        np.testing.assert_array_equal(getattr(again, name), getattr(branch, name))
    for a, b in zip(again.points, branch.points, strict=True):
        np.testing.assert_array_equal(a.null_vectors, b.null_vectors)
        assert a.core_amplitude == b.core_amplitude
    orbit = again.breather(len(again) - 1)
    assert isinstance(orbit, TravelingBreather) and orbit.problem.params.kappa == 0.1
    longer = resume_branch(again, 0.08, path=path)
    assert len(longer) == len(branch) + 1 and longer.values[0] == pytest.approx(0.08)


def test_a_branch_file_written_before_orbit_families_still_loads():
    old = Branch.load(DATA / "branch_before_families.h5")
    assert old.kind == "Breather" and len(old) == 3 and old.symmetry == "quad"
    assert old.problem.params.N == 8 and old.stop_code == "end"
    assert old.points[0].null_vectors.size == 0 and math.isnan(old.points[0].core_amplitude)
    longer = resume_branch(old, 0.965)
    assert len(longer) == 4 and longer.values[0] == pytest.approx(0.965)


def test_traveling_parameters_are_checked(free):
    with pytest.raises(ContinuationError, match="T_F or V_b"):
        continue_in_parameter(free.problem, "Omega", 0.1)
    with pytest.raises(ContinuationError, match="2 pi j/N"):
        continue_in_parameter(free.problem, "h", 0.3)
    branch = continue_in_parameter(free.problem, "V_b", 0.0176,
                                   ContinuationOptions(step=2e-4, spectrum=False), seed=free)
    assert branch.stop_code == "end" and branch.values[-1] == pytest.approx(0.0176)
    pr = branch.problem_at(len(branch) - 1)
    assert pr.T_F == pytest.approx(1 / 0.0176) and pr.omega_i == pytest.approx(
        2 * math.pi * 9 * 0.0176)


# -- resonant lines and wings -----------------------------------------------------------------
def test_resonant_lines_hold_the_weight_of_a_stable_traveling_breather(free):
    """An integration independent of the solver (another scheme and step), not a whole
    number of T_F, Hann window: >= 99 % of the weight within 2 bins of the lines, which
    cover a small share of the (q, w) plane; the lines shifted by half their spacing hold
    almost nothing."""
    run = integrate(free.params, free.u0, free.p0, 47.5 * free.T_F, 0.02, scheme="forest-ruth",
                    sample_every=20)
    dmap = xtdft(run.u[:-1], run.times[1] - run.times[0], params=free.params,
                 longest_period=free.T_F, window="hann")
    weight = line_weight(dmap, free.V_b, free.omega_F)
    assert weight.fraction >= 0.99
    assert weight.coverage < 0.2 and weight.control_fraction < 1e-3


def test_line_band_crossings_solve_the_resonance(free):
    pr = free.problem
    crossings = line_band_crossings(pr.V_b, pr.omega_F, 0.1, m_b=9, step=1, N=32)
    assert crossings and all(c.zones == c.line - 9 for c in crossings)
    for c in crossings:
        assert phonon_frequency(free.params, c.q) == pytest.approx(c.q * pr.V_b
                                                                   + c.line * pr.omega_F)
    # the breather line itself (near q = 0, below the band) does not cross it
    assert all(c.line != 9 or abs(c.q) > 1 for c in crossings)
    orders = line_orders(pr.V_b, pr.omega_F, (0.9, 1.2))
    lines = resonant_lines(np.array([0.0]), pr.V_b, pr.omega_F, orders)
    assert min(w[0] for w in lines.values()) <= 0.9 + pr.omega_F


def test_the_wing_sits_where_a_resonant_line_crosses_the_band(free):
    """Paper Sec. 4.A: the far field's strongest phonon is at a line-band crossing (within
    one ring wave number and two frequency bins)."""
    from floquet_breathers.paper.figures._traveling_data import orbit_fields

    data = orbit_fields(free, quick=True)
    peak, nearest = data["wing_peak"], data["wing_nearest_crossing"]
    assert abs(peak[0] - nearest[0]) <= data["wing_q_resolution"]
    assert abs(peak[1] - nearest[1]) <= 2 * data["w_resolution"] + abs(free.V_b) * abs(
        peak[0] - nearest[0])
    assert 1e-4 < data["wing_relative"] < 0.05  # a small but real wing at kappa = 0.1



def test_breather_line_is_m_b_with_slope_plus_v_b_in_our_xtdft_convention(free):
    """A wave exp(i[q n - w t]) shows at (+q, +w): the moving breather's own harmonic lies
    on w = q V_b + m_b omega_F near q = 0, rising with q for V_b > 0."""
    times, u, _ = free.shifted_record(32, 128)
    dmap = xtdft(u, times[1] - times[0], params=free.params, longest_period=free.T_F)
    r, k = np.unravel_index(int(np.argmax(dmap.intensity)), dmap.intensity.shape)
    q = dmap.q[k] - (2 * np.pi if dmap.q[k] >= np.pi else 0.0)
    assert abs(q) <= 2 * np.pi / 32 + 1e-12
    assert (dmap.w[r] - q * free.V_b) / free.omega_F == pytest.approx(free.problem.m_b,
                                                                       abs=1e-6)
    plus, minus = 3, 32 - 3  # q = +-6 pi / 32
    w_plus = dmap.w[int(np.argmax(dmap.intensity[:, plus]))]
    w_minus = dmap.w[int(np.argmax(dmap.intensity[:, minus]))]
    assert w_plus - w_minus == pytest.approx(2 * (6 * np.pi / 32) * free.V_b, abs=1e-9)
