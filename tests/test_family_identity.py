"""A result always belongs to the family asked for (orbits/identity.py, the path-following
in kappa of continuation/kappa_path.py), stability intervals that follow the events, and
no phonon replicas without modulation."""

from __future__ import annotations

import math

import numpy as np
import pytest

from floquet_breathers.continuation.branch import Branch, BranchPoint
from floquet_breathers.continuation.event_record import BranchEvent
from floquet_breathers.continuation.kappa_path import find_breather_in_family, fold_location
from floquet_breathers.continuation.options import ContinuationOptions
from floquet_breathers.orbits import BreatherProblem, anticontinuous_seed, find_breather
from floquet_breathers.orbits.identity import (
    TRUSTED_FRACTION,
    amplitudes,
    check_identity,
    participation,
    seed_error_bound,
)


def _problem(potential: str, wb: float, kappa: float, N: int = 21, **fields) -> BreatherProblem:  # noqa: N803
    return BreatherProblem.create(wb, "1", "in", "st", potential=potential, kappa=kappa, N=N,
                                  **fields)


# -- the identity check ------------------------------------------------------------------------
def test_seed_error_bound_grows_linearly_with_kappa_and_is_infinite_in_the_band():
    small = _problem("sine-gordon", 0.85, 0.01, N=11, delta=0.0)
    seed = anticontinuous_seed(small)
    e1 = seed_error_bound(small, seed)
    e2 = seed_error_bound(small.with_(kappa=0.02), seed)
    assert e2 == pytest.approx(2 * e1, rel=1e-12)
    # 2 wb = 1.7 lies in the band [1, sqrt(1 + 4 kappa)] once kappa > 0.4725
    assert math.isinf(seed_error_bound(small.with_(kappa=0.5), seed))


def test_identity_holds_for_the_seed_and_fails_for_the_mirrored_or_spread_orbit():
    problem = _problem("sine-gordon", 0.85, 0.001, N=11, delta=0.0)
    seed = anticontinuous_seed(problem)
    assert check_identity(problem, seed, seed).holds
    flipped = check_identity(problem, seed, (-seed[0], -seed[1]))
    assert not flipped.holds and "sign" in flipped.reason
    spread = (seed[0] + 0.6 * np.max(seed[0]), seed[1])  # every site excited: a wide orbit
    wide = check_identity(problem, seed, spread)
    assert not wide.holds
    assert participation(amplitudes(problem, *spread)) > wide.max_participation


def test_direct_solve_near_the_anticontinuous_limit_is_kept_as_direct():
    problem = _problem("sine-gordon", 0.85, 0.005, N=11, delta=0.0)
    breather = find_breather(problem)
    assert breather.converged and breather.path == "direct" and breather.kappa_path == ()
    seed = anticontinuous_seed(problem)
    check = check_identity(problem, seed, (breather.u0, breather.p0))
    assert check.holds and check.bound < TRUSTED_FRACTION * check.seed_core
    assert check.distance <= check.bound


# -- large coupling: direct Newton lands on another family, the default path-follows ------------
LARGE_COUPLING = [
    ("sine-gordon", 0.85, 1.5, {"delta": 0.0}),
    ("phi4(beta=-0.1)", 0.85, 0.5, {"delta": 0.0}),
    ("cantilever", 0.97, 0.05, {"d2": 0.0}),
]


@pytest.mark.parametrize(("potential", "wb", "kappa", "fields"), LARGE_COUPLING)
def test_default_equals_path_following_where_direct_newton_changes_family(potential, wb,
                                                                          kappa, fields):
    problem = _problem(potential, wb, kappa, **fields)
    direct = find_breather(problem, continuation="none")
    followed = find_breather_in_family(problem, continuation="kappa")
    default = find_breather_in_family(problem)
    assert direct.converged and followed.converged and default.converged
    # direct Newton converged to another orbit, and said that it may have
    assert np.max(np.abs(direct.u0 - followed.u0)) > 0.1
    assert direct.path.startswith("direct (family not proven")
    assert any("not proven" in a for a in direct.status.advice)
    # the default is the path-followed orbit of the family asked for
    assert np.max(np.abs(default.u0 - followed.u0)) <= 1e-10
    assert np.max(np.abs(default.p0 - followed.p0)) <= 1e-10
    assert default.path.startswith("continued from kappa = 0 in ")
    assert default.kappa_path[0] == 0.0 and default.kappa_path[-1] == kappa
    seed = anticontinuous_seed(problem)
    signs = np.sign(default.u0[problem.sites])
    assert np.array_equal(signs, np.sign(seed[0][problem.sites]))


def test_path_is_saved_and_shown(tmp_path):
    problem = _problem("sine-gordon", 0.85, 1.5, delta=0.0)
    breather = find_breather_in_family(problem)
    path = breather.save(tmp_path / "b.h5")
    again = type(breather).load(path)
    assert again.path == breather.path
    assert f"path: {breather.path}" in again.summary()
    assert again.to_dict()["path"] == breather.path


def test_a_fold_before_the_requested_kappa_is_reported_not_jumped():
    """Anti-phase two-site sine-Gordon breathers at wb = 0.85: the coupling stiffens the
    pair (about 3 kappa on omega^2), so the family needs ever larger amplitudes and folds
    back in kappa; past the fold there is no orbit of this family."""
    target = 0.5
    problem = BreatherProblem.create(0.85, "1", "in", "page-anti", potential="sine-gordon",
                                     delta=0.0, kappa=target, N=11)
    folded = find_breather_in_family(problem)
    assert not folded.converged
    reason = folded.status.reason
    assert "the family folds at kappa = " in reason and "before the requested value 0.5" in reason
    fold = float(reason.split("the family folds at kappa = ")[1].split()[0])
    assert 0.0 < fold < target
    # just below the fold the family exists (and is reached), just above it does not:
    # natural continuation, which cannot turn, fails there too
    below = find_breather_in_family(problem.with_(kappa=0.97 * fold))
    assert below.converged and below.path.startswith("continued from kappa = 0")
    above = find_breather(problem.with_(kappa=1.03 * fold), continuation="kappa")
    assert not above.converged


def test_fold_location_is_the_vertex_of_the_turning_path():
    # kappa(s) = 0.3 - (s - 1)^2: the path turns back at kappa = 0.3
    s = np.array([0.0, 0.5, 0.9, 1.2, 1.6])

    def point(a: float) -> BranchPoint:
        return BranchPoint(0.3 - (a - 1) ** 2, 1.0, 1.0, 1.0, 8, np.zeros(3), np.zeros(3), 0,
                           0, 0.0, 0.0, "", arclength=a)

    assert fold_location([point(a) for a in s]) == pytest.approx(0.3, rel=1e-12)


# -- the intervals follow the events -----------------------------------------------------------
def _event(kind: str, value: float, below: str, above: str) -> BranchEvent:
    return BranchEvent(kind, "wb", value, value - 0.90, np.zeros(1, complex),
                       np.zeros((6, 1), complex), np.zeros(1, int), np.zeros(3), np.zeros(3),
                       1.0, "", below, above, (0.91, 0.92), 0.0, 1, 8, 0.0)


def test_oscillatory_interval_starts_at_the_krein_collision_not_the_band_entry():
    problem = _problem("sine-gordon", 0.91, 0.01, N=3, delta=0.0)
    classes = ["stable", "stable", "oscillatory instability", "oscillatory instability"]
    points = tuple(BranchPoint(v, v, v, 1.0, 8, np.zeros(3), np.zeros(3), 0, 0, 0.0, 0.0, "",
                               stability=c, arclength=v - 0.90)
                   for v, c in zip((0.90, 0.91, 0.92, 0.93), classes, strict=True))
    branch = Branch(problem, "wb", points, "reduced", "in", ContinuationOptions(), 0.90)
    band = _event("band-entry", 0.914, "stable", "oscillatory instability")
    krein = _event("krein-collision", 0.9140016, "stable", "oscillatory instability")
    intervals = branch.with_events([band, krein]).stability_intervals()
    assert [r["stability"] for r in intervals] == ["stable", "oscillatory instability"]
    assert intervals[0]["stop"] == krein.value and intervals[1]["start"] == krein.value


# -- no replicas without modulation ------------------------------------------------------------
def test_no_replica_warning_without_modulation():
    unmodulated = _problem("sine-gordon", 0.85, 0.5, delta=0.0)
    assert not unmodulated.in_replica and unmodulated.resonances == ()
    modulated = _problem("sine-gordon", 0.85, 0.5, delta=0.05)
    assert modulated.in_replica
    breather = find_breather(_problem("sine-gordon", 0.85, 0.005, N=11, delta=0.0))
    assert not any("replica" in a for a in breather.status.advice)


# -- a step that changes the orbit is refused ---------------------------------------------------
def test_unexplained_stability_change_is_a_refusal_and_an_event_explains_it():
    from floquet_breathers.continuation.events import unexplained_change

    a = BranchPoint(0.0, 1, 1, 1, 8, np.zeros(3), np.zeros(3), 0, 0, 0.0, 0.0, "",
                    stability="real instability")
    b = BranchPoint(1.0, 1, 1, 1, 8, np.zeros(3), np.zeros(3), 0, 0, 0.0, 0.0, "",
                    stability="stable")
    assert "no real event" in unexplained_change(a, b, [])
    assert unexplained_change(a, b, [_event("band-entry", 0.5, "real instability", "stable")])
    assert unexplained_change(a, b, [_event("real", 0.5, "real instability", "stable")]) is None
    assert unexplained_change(a, a, []) is None


def test_continue_in_phi_with_a_large_step_keeps_the_orbit():
    """``continue --vary phi --step 1``: with h = 0 a change of phi is a time shift, so the
    multipliers stay those of phi = 0; the big step jumped to a stable orbit before."""
    from floquet_breathers.continuation import continue_in_parameter

    problem = BreatherProblem.create(0.98, "1", "in", "st", N=16)
    branch = continue_in_parameter(problem, "phi", 3.0, ContinuationOptions(step=1.0))
    classes = [p.stability for p in branch.points]
    assert branch.points[-1].value == 3.0 and branch.ends[-1].code == "end"
    assert all(c == classes[0] for c in classes), classes
    # a time shift keeps the multipliers
    max_abs = np.array([p.max_abs for p in branch.points])
    assert np.ptp(max_abs) < 1e-8 * max_abs[0]


@pytest.mark.slow
def test_fourier_solver_path_follows_to_the_same_orbit_as_shooting():
    problem = _problem("sine-gordon", 0.85, 1.5, delta=0.0)
    direct = find_breather(problem, method="fourier", continuation="none")
    fourier = find_breather_in_family(problem, method="fourier", n_harmonics="auto")
    shooting = find_breather_in_family(problem)
    assert fourier.converged and fourier.path.startswith("continued from kappa = 0")
    assert np.max(np.abs(direct.u0 - shooting.u0)) > 0.1
    # the same orbit: the two solvers differ by the shooting grid's time-step error only
    assert np.max(np.abs(fourier.u0 - shooting.u0)) < 1e-6 * np.max(np.abs(shooting.u0))


# -- traveling breathers -------------------------------------------------------------------
def test_motion_check_refuses_a_core_or_participation_jump():
    from floquet_breathers.orbits.identity import check_motion

    assert check_motion(2.4, 5.4, 2.38, 5.3).holds
    assert "core amplitude" in check_motion(2.4, 5.4, 0.6, 5.3).reason
    assert "participation" in check_motion(2.4, 5.4, 2.3, 16.0).reason


@pytest.mark.slow
def test_kicked_traveling_breather_is_proven_to_be_its_seeds_orbit():
    from floquet_breathers.orbits import TravelingProblem, find_traveling_breather

    problem = TravelingProblem.create(1, 9, 0, T_F=57.84785, N=32, kappa=0.1, d2=0.0)
    orbit = find_traveling_breather(problem)
    assert orbit.converged
    assert not any("not proven" in a for a in orbit.status.advice)
    assert "path: direct" in orbit.summary()


def test_a_breather_file_at_another_kappa_is_a_trusted_starting_point(tmp_path):
    problem = _problem("sine-gordon", 0.85, 1.5, delta=0.0)
    start = find_breather_in_family(problem.with_(kappa=1.0))
    assert start.converged
    seed = type(start).load(start.save(tmp_path / "k1.h5"))
    from_file = find_breather_in_family(problem, seed=seed)
    from_zero = find_breather_in_family(problem)
    assert from_file.converged and from_file.path.startswith("continued from kappa = 1 in ")
    assert from_file.kappa_path[0] == 1.0 and from_file.kappa_path[-1] == 1.5
    # two paths to one orbit agree to what the Newton residuals allow through the
    # conditioning of the shooting matrix
    allowed = 10 * (from_file.residual + from_zero.residual) / from_zero.sigma_min
    assert np.max(np.abs(from_file.u0 - from_zero.u0)) <= allowed


def test_first_point_of_a_continuation_is_of_the_family_asked_for():
    from floquet_breathers.continuation import continue_in_parameter

    problem = _problem("sine-gordon", 0.85, 1.5, delta=0.0)
    branch = continue_in_parameter(problem, "wb", 0.851, ContinuationOptions(
        step=0.001, spectrum=False, events=False))
    first = branch.points[0]
    expected = find_breather_in_family(problem)
    assert first.value == 0.85 and "path-followed in kappa" in first.status
    assert np.max(np.abs(first.u0 - expected.u0)) <= 1e-10


# -- the command line ---------------------------------------------------------------------------
@pytest.mark.slow
def test_breather_command_says_how_the_orbit_was_reached(capsys):
    import json

    from floquet_breathers.cli.main import main

    argv = ["breather", "--potential", "sine-gordon", "--delta", "0", "--kappa", "1.5",
            "--wb", "0.85", "--ratio", "1", "--N", "21", "--no-spectrum", "--json"]
    assert main(argv) == 0
    default = json.loads(capsys.readouterr().out)
    assert main([*argv, "--continuation", "none"]) == 0
    direct = json.loads(capsys.readouterr().out)
    assert default["path"].startswith("continued from kappa = 0 in ")
    assert direct["path"].startswith("direct (family not proven")
    assert any("not proven" in a for a in direct["status"]["advice"])
    # no replicas without modulation
    assert not any("replica" in a for a in default["status"]["advice"] + direct["status"][
        "advice"])
    u_default, u_direct = np.array(default["u0"]), np.array(direct["u0"])
    assert participation(np.abs(u_default)) < participation(np.abs(u_direct))


def test_path_following_to_the_anticontinuous_limit_itself_is_the_seed():
    problem = _problem("sine-gordon", 0.85, 0.0, N=11, delta=0.0)
    breather = find_breather_in_family(problem, continuation="kappa")
    seed = anticontinuous_seed(problem)
    assert breather.converged and breather.path == "continued from kappa = 0 in 0 steps"
    assert np.max(np.abs(breather.u0 - seed[0])) < 1e-10
