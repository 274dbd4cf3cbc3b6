"""A Neimark-Sacker point of a parametrically sustained breather, located.

With one damping ``gamma`` at every site the multipliers pair as
``lambda lambda' = exp(-gamma T)``: a complex quadruplet sits symmetric about the circle of
radius ``exp(-gamma T / 2)``, at ``|lambda| = exp(-gamma T / 2 +- sigma(gamma))``.  The
period-doubled breather ``P,0,0`` (ratio 1/2, ``N = 5``, ``kappa = 0.02``) has such a
quadruplet: its Hamiltonian limit (the Floquet breather ``1,0,0`` at ``gamma = 0``) has an
oscillatory instability of growth ``sigma_H`` per period.  As ``gamma`` rises the outer
pair re-enters the unit circle where ``sigma(gamma) = gamma T / 2``: a Neimark-Sacker
point, at ``gamma_NS = 2 sigma_H / T`` to leading order.  Since the modulation
``cos(Omega t)`` is reversible, the orbit at ``-gamma`` is the time reversal of the one
at ``gamma`` (its multipliers the inverses), so ``sigma`` is even in ``gamma`` and the
correction to the leading order is ``O(gamma^2)``.
"""

from __future__ import annotations

import json
import math
import shlex
from pathlib import Path

import numpy as np
import pytest
from test_damped_continuation import guide_example

from floquet_breathers.continuation import ContinuationOptions
from floquet_breathers.continuation.engine import continue_in_parameter
from floquet_breathers.continuation.two_parameter import continue_event
from floquet_breathers.model.params import LatticeParams
from floquet_breathers.orbits.breather import find_breather
from floquet_breathers.orbits.problem import BreatherProblem
from floquet_breathers.orbits.shooting import ShootingOptions
from floquet_breathers.stability.floquet import floquet_spectrum

KAPPA, WB = 0.02, 0.98  # Omega = 2 wb = 1.96, inside the first tongue


def problem(gamma: float, kappa: float = KAPPA) -> BreatherProblem:
    """The breather of one parametrically sustained site (``P,0,0``; ``1,0,0`` at 0)."""
    lattice = LatticeParams(N=5, kappa=kappa, damping=gamma)
    return BreatherProblem.create(WB, "1/2", mode="P,0,0" if gamma > 0 else "1,0,0",
                                  params=lattice)


def gamma_branch(step: float, kappa: float = KAPPA, start: float = 0.002,
                 stop: float = 0.006, dt_max: float = 0.05):
    return continue_in_parameter(problem(start, kappa), "damping", stop,
                                 ContinuationOptions(step=step,
                                                     shooting=ShootingOptions(dt_max=dt_max)))


def ns_events(branch) -> list:
    return [e for e in branch.events if e.type == "neimark-sacker"]


def sigma(gamma: float) -> tuple[float, float, np.ndarray]:
    """Growth per period of the complex quadruplet off the circle of radius
    ``exp(-gamma T / 2)``, the period and the orbit's state."""
    orbit = find_breather(problem(gamma))
    assert orbit.converged
    lam = floquet_spectrum(orbit).multipliers
    complex_ = lam[np.abs(lam.imag) > 1e-6]
    period = orbit.problem.period
    return (math.log(float(np.max(np.abs(complex_)))) + 0.5 * gamma * period, period,
            np.concatenate([orbit.u0, orbit.p0]))


@pytest.fixture(scope="module")
def branch():
    return gamma_branch(0.001)


def test_a_complex_pair_leaves_the_unit_circle_where_the_damping_falls(branch):
    events = ns_events(branch)
    assert len(events) == 1, branch.summary()
    event = events[0]
    pair = np.asarray(event.multipliers, complex)[:2]
    # a complex pair (not real) on the unit circle, conjugate to each other
    assert np.all(np.abs(pair.imag) > 0.05)
    assert np.max(np.abs(np.abs(pair) - 1.0)) < 1e-8
    assert abs(pair[0] - np.conj(pair[1])) < 1e-10
    # below it the orbit is unstable through that complex pair, above it an attractor
    for point in branch.points:
        lam = np.asarray(point.multipliers, complex)
        top = lam[np.argmax(np.abs(lam))]
        if point.value < event.value:
            assert abs(top) > 1 and abs(top.imag) > 0.05
        else:
            assert abs(top) < 1
    assert any(e.type == "attractor" and abs(e.value - event.value) < 1e-12
               for e in branch.events)


def test_the_neimark_sacker_point_is_stable_under_step_halving(branch):
    coarse = ns_events(branch)[0].value
    fine = ns_events(gamma_branch(0.0005))[0].value
    assert abs(coarse - fine) < 1e-8
    # and under halving of the time step of the shooting grid (dt <= 0.05, then 0.025)
    finer_grid = ns_events(gamma_branch(0.001, dt_max=0.025))[0].value
    assert abs(coarse - finer_grid) < 1e-8


def test_the_damping_at_it_is_twice_the_hamiltonian_growth_rate_over_the_period(branch):
    gamma_ns = ns_events(branch)[0].value
    sigma_h, period, x_h = sigma(0.0)
    assert sigma_h > 0.005  # the Hamiltonian breather has an oscillatory instability
    small, doubled = 5e-4, 1e-3
    s1, _, x1 = sigma(small)
    s2, _, x2 = sigma(doubled)
    # the damped orbit tends to the Hamiltonian one, linearly (its momenta ~ gamma)
    assert np.max(np.abs(x1 - x_h)) < 0.6 * np.max(np.abs(x2 - x_h)) < 0.2
    # sigma is even in gamma: its change quadruples when gamma doubles
    assert (s2 - sigma_h) / (s1 - sigma_h) == pytest.approx(4.0, rel=0.05)
    # leading order: gamma_NS = 2 sigma_H / T, the correction O(gamma^2)
    c = (sigma_h - s2) / doubled ** 2
    leading = 2 * sigma_h / period
    assert abs(gamma_ns - leading) < 0.15 * leading
    # and to second order: gamma T / 2 = sigma_H - c gamma^2
    second = (-period / 2 + math.sqrt(period ** 2 / 4 + 4 * c * sigma_h)) / (2 * c)
    assert abs(gamma_ns - second) < 0.02 * gamma_ns


def test_following_the_point_from_its_own_coupling_finds_it_again(branch):
    event = ns_events(branch)[0]
    curve = continue_event(branch, branch.events.index(event), "kappa", values=[KAPPA])
    assert curve.end["code"] == "end" and len(curve) == 2, curve.summary()
    assert abs(curve.values[1] - event.value) < 1e-8


@pytest.mark.slow
def test_the_neimark_sacker_curve_in_kappa_and_gamma_matches_one_parameter_runs(branch):
    index = branch.events.index(ns_events(branch)[0])
    curve = continue_event(branch, index, "kappa", values=[KAPPA, 0.021, 0.022])
    assert curve.end["code"] == "end", curve.summary()
    # the first value is the point's own: the event is found again there, at an end
    assert abs(curve.values[1] - curve.values[0]) < 1e-8
    assert np.all(np.diff(curve.values[1:]) > 0)  # stronger coupling, a stronger instability
    np.testing.assert_allclose(np.abs(curve.multipliers), 1.0, atol=1e-8)
    again = ns_events(gamma_branch(0.001, kappa=0.022, start=0.004, stop=0.008))
    assert len(again) == 1
    assert abs(again[0].value - curve.values[-1]) < 1e-8


# -- the damped guide's example and command line ---------------------------------------------------
GUIDE = Path(__file__).parents[1] / "docs" / "damped.rst"


@pytest.mark.slow
def test_the_neimark_sacker_example_of_the_damped_guide_runs():
    code = guide_example("A Neimark-Sacker point\n")
    assert "continue_event" in code and "assert" in code
    exec(compile(code, "damped.rst", "exec"), {})


def test_the_guide_command_line_finds_the_neimark_sacker_point(capsys, branch):
    from floquet_breathers.cli.main import main

    section = GUIDE.read_text().split("A Neimark-Sacker point\n", 1)[1]
    command = section.split("$ floquet-breathers ", 1)[1].split("--out ns.h5", 1)[0]
    argv = shlex.split(command.replace("\\\n", " "))
    assert argv[0] == "continue" and "--predictor" in argv
    assert main([*argv, "--json", "--quiet"]) == 0
    report = json.loads(capsys.readouterr().out)
    [event] = [e for e in report["events"] if e["type"] == "neimark-sacker"]
    assert abs(event["value"] - ns_events(branch)[0].value) < 1e-8
    assert event["stability_below"] == "oscillatory instability"
