"""One orbit protocol: every orbit type is a PeriodicOrbit, and the Floquet spectrum of
an orbit is the spectrum of its raw state, whichever method object or string asks."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from floquet_breathers.continuation import ContinuationOptions, continue_in_frequency
from floquet_breathers.orbits import (
    BreatherProblem,
    SolverStatus,
    TravelingBreather,
    TravelingProblem,
    find_breather,
    find_traveling_breather,
)
from floquet_breathers.orbits.protocol import OrbitContext, PeriodicOrbit, StateOrbit
from floquet_breathers.stability import Dense, Given, Krylov, floquet_spectrum

WB = 0.98


def problem(wb: float = WB) -> BreatherProblem:
    return BreatherProblem.create(wb, "1", "quad", "st")


@pytest.fixture(scope="module")
def breather():
    found = find_breather(problem())
    assert found.converged
    return found


@pytest.fixture(scope="module")
def branch():
    """The equal-period quadrature branch 0.98 -> 0.975 (two points)."""
    return continue_in_frequency(problem(), 0.975, ContinuationOptions(step=0.005))


def _point_at(branch, wb: float):
    (point,) = [p for p in branch.points if p.value == pytest.approx(wb, abs=1e-14)]
    return point


def _raw(orbit, **keywords):
    """``floquet_spectrum`` of the orbit's members given one by one."""
    return floquet_spectrum(orbit.params, orbit.u0, orbit.p0, 0.0, orbit.period,
                            orbit.n_steps, symmetry=orbit.symmetry, scheme=orbit.scheme,
                            center=orbit.center, shift=orbit.shift, **keywords)


def _within(a: np.ndarray, b: np.ndarray, tol: float) -> bool:
    """Every multiplier of ``a`` has one of ``b`` within ``tol``."""
    return bool(np.all(np.min(np.abs(a[:, None] - b[None, :]), axis=1) <= tol))


def _same_set(a: np.ndarray, b: np.ndarray, tol: float) -> bool:
    """:func:`_within` both ways and the same number of multipliers."""
    return a.size == b.size and _within(a, b, tol) and _within(b, a, tol)


def test_every_orbit_type_is_a_periodic_orbit(breather, branch):
    traveling_problem = TravelingProblem.create(1, 9, 0, T_F=57.84785, N=32, kappa=0.1)
    traveling = TravelingBreather(traveling_problem, np.zeros(32), np.zeros(32),
                                  SolverStatus(False, "not solved"))
    point = _point_at(branch, WB)
    raw = StateOrbit(breather.u0, breather.p0, breather.period, breather.n_steps,
                     OrbitContext(breather.params, breather.scheme))
    for orbit in (breather, traveling, point, raw):
        assert isinstance(orbit, PeriodicOrbit), type(orbit).__name__
    assert (breather.symmetry, breather.shift) == ("quad", 0)
    assert (traveling.symmetry, traveling.shift) == (None, 1)
    # the point carries the lattice and grid of the family that built it
    assert point.params == breather.params and point.symmetry == breather.symmetry
    assert point.center == breather.center and point.shift == 0
    # without its context (e.g. read from a file) a point is no orbit, and says why
    bare = dataclasses.replace(point, context=None)
    assert not isinstance(bare, PeriodicOrbit)
    with pytest.raises(AttributeError, match="no OrbitContext"):
        bare.params  # noqa: B018
    with pytest.raises(TypeError, match="no OrbitContext"):
        floquet_spectrum(bare)


def test_a_point_read_back_from_its_file_is_the_same_orbit(branch, tmp_path):
    from floquet_breathers.continuation import Branch

    path = tmp_path / "branch.h5"
    branch.save(path)
    loaded = Branch.load(path)
    for before, after in zip(branch.points, loaded.points, strict=True):
        assert isinstance(after, PeriodicOrbit)
        assert after.context == before.context
        np.testing.assert_array_equal(floquet_spectrum(after).multipliers,
                                      floquet_spectrum(before).multipliers)


def test_a_breather_its_branch_point_and_the_raw_state_have_one_spectrum(breather, branch):
    point = _point_at(branch, WB)
    of_breather, of_point = floquet_spectrum(breather), floquet_spectrum(point)
    # the orbit form is the raw-state form, bit for bit
    np.testing.assert_array_equal(of_breather.multipliers, _raw(breather).multipliers)
    np.testing.assert_array_equal(of_point.multipliers, _raw(point).multipliers)
    # the branch point is the breather found directly (to Newton's tolerance), so its
    # multipliers are the breather's to within their own uncertainty
    assert np.max(np.abs(point.u0 - breather.u0)) < 1e-9
    tol = float(np.max(of_breather.thresholds)) + 1e-8
    assert _same_set(of_point.multipliers, of_breather.multipliers, tol)
    assert of_point.stability == of_breather.stability
    # and the spectrum the continuation stored on the point is that one
    np.testing.assert_array_equal(point.multipliers, of_point.multipliers)


def test_the_orbit_form_refuses_what_the_orbit_already_says(breather):
    with pytest.raises(TypeError, match="do not pass n_steps, scheme"):
        floquet_spectrum(breather, n_steps=100, scheme="leapfrog")
    with pytest.raises(TypeError, match="unexpected keyword"):
        floquet_spectrum(breather, centre=3)
    with pytest.raises(TypeError, match="PeriodicOrbit"):
        floquet_spectrum("not an orbit")


def test_method_objects_give_the_results_of_the_strings(breather):
    dense = floquet_spectrum(breather, method=Dense())
    np.testing.assert_array_equal(dense.multipliers,
                                  floquet_spectrum(breather, method="dense").multipliers)
    np.testing.assert_array_equal(dense.multipliers, floquet_spectrum(breather).multipliers)
    # a known operator: Given(M) is the older operator=M, and M's spectrum is the dense one
    operator = floquet_spectrum(breather.params, breather.u0, breather.p0, 0.0,
                                breather.period, breather.n_steps, method=Dense(),
                                center=breather.center).monodromy
    given = floquet_spectrum(breather.params, breather.u0, breather.p0, 0.0, breather.period,
                             breather.n_steps, method=Given(operator), center=breather.center)
    old = floquet_spectrum(breather.params, breather.u0, breather.p0, 0.0, breather.period,
                           breather.n_steps, operator=operator, center=breather.center)
    np.testing.assert_array_equal(given.multipliers, old.multipliers)
    assert given.orbit_residual == old.orbit_residual < 1e-8
    # Krylov(k) is method="krylov", n_multipliers=k, and finds multipliers of the dense set
    krylov = floquet_spectrum(breather, method=Krylov(6))
    np.testing.assert_array_equal(
        krylov.multipliers,
        floquet_spectrum(breather, method="krylov", n_multipliers=6).multipliers)
    assert 6 <= krylov.multipliers.size < dense.multipliers.size
    assert _within(krylov.multipliers, dense.multipliers, 1e-6)


def test_method_objects_refuse_what_they_cannot_do(breather):
    with pytest.raises(ValueError, match="positive integer"):
        Krylov(0)
    with pytest.raises(ValueError, match="dense only"):
        floquet_spectrum(breather, method=Krylov(4), extended=True)
    with pytest.raises(TypeError, match="Given\\(operator\\)"):
        floquet_spectrum(breather, method=Dense(), operator=np.eye(2 * breather.params.N))
    with pytest.raises(TypeError, match="method must be"):
        floquet_spectrum(breather, method=42)
    with pytest.raises(ValueError, match="must be 2N x 2N"):
        floquet_spectrum(breather.params, breather.u0, breather.p0, 0.0, breather.period,
                         breather.n_steps, method=Given(np.eye(3)))


def test_a_traveling_orbit_is_its_shifted_raw_state():
    orbit = find_traveling_breather(
        TravelingProblem.create(1, 9, 0, T_F=57.84785, N=32, kappa=0.1))
    assert orbit.converged and orbit.shift == 1
    spectrum = floquet_spectrum(orbit)
    np.testing.assert_array_equal(spectrum.multipliers, _raw(orbit).multipliers)
    assert spectrum.shift == 1 and spectrum.orbit_residual < 1e-8
    # the solver's last Newton matrix is the operator S_s M on the orbit
    given = floquet_spectrum(orbit.params, orbit.u0, orbit.p0, 0.0, orbit.period,
                             orbit.n_steps, shift=1, method=Given(orbit.operator))
    assert _same_set(given.multipliers, spectrum.multipliers, 1e-6)
