"""Pseudo-arclength continuation, located events, branch switching and two-parameter
continuation: physics checks that fail when the numerics are wrong.

* a fold is passed by arclength where natural continuation stops, and sits where an
  independent amplitude-parametrized computation (Newton for wb at fixed u_c(0)) puts the
  extremum of wb, near the isolated oscillator's extremal frequency as kappa -> 0;
* every located event is bracketed (the spectra just below and above differ as its type
  says) and moves by less than 1e-7 when the step is halved;
* the Krein collision of the internal mode with the band edge happens at the exact band
  edge of the lattice at rest (Hill problem, an independent frequency-domain method);
* the period-doubled family has period 2T, is not T-periodic, and meets the T-periodic
  orbit at the event like a pitchfork;
* the two-parameter continuation of an event passes through the events of one-parameter
  runs at three values of the second parameter.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.optimize

import floquet_breathers as fb
from floquet_breathers.continuation import (
    Branch,
    ContinuationOptions,
    continue_in_parameter,
)
from floquet_breathers.continuation.events import Census, band_angles, pair_mu
from floquet_breathers.continuation.switching import switch_branch
from floquet_breathers.continuation.two_parameter import EventCurve, continue_event
from floquet_breathers.integrators import evolve
from floquet_breathers.orbits import FrequencyRatio, ShootingOptions, newton_shooting
from floquet_breathers.orbits.oscillator import oscillator_frequency
from floquet_breathers.orbits.shooting import shooting_residual

#: Soft at small, hard at large amplitude: the isolated oscillator's frequency has a minimum.
FOLD_POTENTIAL = "poly(c2=1, c4=-0.4, c6=0.1)"
FIXED_GRID = ShootingOptions(steps_per_period=200)


def fold_problem(kappa: float, wb: float = 0.85) -> fb.BreatherProblem:
    return fb.BreatherProblem.create(wb, "1", "in", N=8, kappa=kappa, d2=0.0,
                                     potential=FOLD_POTENTIAL)


def oscillator_minimum() -> float:
    params = fold_problem(0.0).params
    res = scipy.optimize.minimize_scalar(lambda a: float(oscillator_frequency(params, a)),
                                         bounds=(0.5, 2.5), method="bounded",
                                         options={"xatol": 1e-10})
    return float(res.fun)


def amplitude_parametrized_fold(problem: fb.BreatherProblem, guess_u: np.ndarray,
                                guess_wb: float, n_steps: int) -> tuple[float, float]:
    """Independent fold: for a fixed centre amplitude a = u_c(0), solve p(T/2) = 0 for the
    other sites and wb by Newton (wb column by central differences); the fold is the
    minimum of wb(a)."""
    c = int(np.argmax(np.abs(guess_u)))
    state = {"x": np.delete(guess_u, c), "wb": guess_wb}

    def wb_at(a: float) -> float:
        x, wb = state["x"].copy(), state["wb"]
        for _ in range(30):
            def residual(xx, ww):
                u = np.insert(xx, c, a)
                r, j = shooting_residual(problem.with_(wb=ww), u, "reduced", n_steps)
                return r, j
            r, j = residual(x, wb)
            e = 1e-7
            rw = (residual(x, wb + e)[0] - residual(x, wb - e)[0]) / (2 * e)
            jac = np.column_stack([np.delete(j, c, axis=1), rw])
            step = np.linalg.solve(jac, -r)
            x, wb = x + step[:-1], wb + step[-1]
            if np.max(np.abs(step)) < 1e-13:
                break
        state["x"], state["wb"] = x, wb
        return wb

    a0 = float(guess_u[c])
    res = scipy.optimize.minimize_scalar(wb_at, bounds=(a0 - 0.15, a0 + 0.15), method="bounded",
                                         options={"xatol": 1e-7})
    return float(res.fun), float(res.x)


# -- folds -----------------------------------------------------------------------------------
def test_arclength_passes_the_fold_where_natural_continuation_stops():
    problem = fold_problem(0.001)
    natural = continue_in_parameter(problem, "wb", 0.75, ContinuationOptions(
        step=0.01, events=False, shooting=FIXED_GRID))
    arc = continue_in_parameter(problem, "wb", 0.75, ContinuationOptions(
        step=0.01, max_step=0.05, predictor="arclength", shooting=FIXED_GRID))
    folds = [e for e in arc.events if e.type == "fold"]
    assert len(folds) == 1
    fold = folds[0].value
    # natural continuation gets stuck above the fold, never reaching 0.75
    assert natural.end("down").code in ("failed", "coding")
    assert natural.values.min() > fold
    # the arclength branch turns: its values fall to the fold and rise again, amplitudes grow
    values = np.array([p.value for p in arc.points])
    k = int(np.argmin(values))
    assert 0 < k < len(values) - 1
    assert values[k] - fold >= -1e-12 and values[k] - fold < 5e-3
    amp = [float(np.max(np.abs(p.u0))) for p in arc.points]
    assert amp[-1] < amp[k] < amp[0]  # down side: the branch order runs from the far end
    # every point is an orbit of its own fixed-wb problem
    assert max(p.residual for p in arc.points) < 1e-10
    # tangent's wb component changes sign only at the fold
    signs = np.sign([p.tangent[-1] for p in arc.points])
    assert np.count_nonzero(np.diff(signs)) == 1


def test_fold_agrees_with_amplitude_parametrized_newton_and_the_isolated_oscillator():
    folds = {}
    for kappa in (0.002, 0.001):
        arc = continue_in_parameter(fold_problem(kappa), "wb", 0.75, ContinuationOptions(
            step=0.01, max_step=0.05, predictor="arclength", shooting=FIXED_GRID))
        fold = next(e for e in arc.events if e.type == "fold")
        folds[kappa] = fold.value
        independent, _ = amplitude_parametrized_fold(fold_problem(kappa, fold.value), fold.u0,
                                                     fold.value, fold.n_steps)
        assert abs(fold.value - independent) < 1e-8, (kappa, fold.value, independent)
    w_min = oscillator_minimum()
    # the coupling lowers the fold from the oscillator's minimum in proportion to kappa
    d1, d2 = abs(folds[0.002] - w_min), abs(folds[0.001] - w_min)
    assert d2 < 5 * 0.001
    assert 1.6 < d1 / d2 < 2.4


# -- events on a branch ----------------------------------------------------------------------
@pytest.fixture(scope="module")
def half_branch():
    """wb/Omega = 1/2 in phase, from 0.965 to 0.99 at step 0.005."""
    problem = fb.BreatherProblem.create(0.965, "1/2", "in")
    return continue_in_parameter(problem, "wb", 0.99, ContinuationOptions(step=0.005))


@pytest.fixture(scope="module")
def half_branches(half_branch):
    """The same branch at two steps, 0.005 and 0.0025 (the finer one made only for the
    slow test that compares them)."""
    problem = fb.BreatherProblem.create(0.965, "1/2", "in")
    return half_branch, continue_in_parameter(problem, "wb", 0.99,
                                              ContinuationOptions(step=0.0025))


@pytest.fixture(scope="module")
def onset_branch():
    """wb/Omega = 1/2 in phase (N = 16), from 0.965 to 0.975 at step 0.0025: the branch
    of the first Krein collision, for the Hill band edge and the two-parameter tests."""
    problem = fb.BreatherProblem.create(0.965, "1/2", "in", N=16)
    return continue_in_parameter(problem, "wb", 0.975, ContinuationOptions(step=0.0025))


def _census_at(branch: Branch, value: float):
    problem = branch.problem_at(0).with_(wb=value)
    near = min(branch.points, key=lambda p: abs(p.value - value))
    found = newton_shooting(problem, near.u0, near.p0, form=branch.form)
    assert found.status.converged
    spec = fb.floquet_spectrum(problem.params, found.u0, found.p0, 0.0, problem.period,
                               found.n_steps, symmetry=branch.symmetry)
    return Census.of(_as_point(spec)), spec


def _as_point(spec):
    """The fields of a branch point that :class:`Census` reads, from a spectrum."""
    from types import SimpleNamespace

    return SimpleNamespace(mu=spec.mu, multipliers=spec.multipliers, tolerance=spec.tolerance,
                           internal_angles=np.zeros(0))


@pytest.mark.slow
def test_every_event_is_bracketed_and_stable_under_step_halving(half_branches):
    coarse, fine = half_branches
    kinds = {e.type for e in coarse.events}
    assert {"krein-collision", "restabilization", "real"} <= kinds
    delta = 2e-6
    for event in coarse.events:
        twin = min((e for e in fine.events if e.type == event.type),
                   key=lambda e: abs(e.value - event.value))
        assert abs(twin.value - event.value) < 1e-7, (event.describe(), twin.value)
        if event.type not in ("krein-collision", "restabilization", "real"):
            continue
        below, spec_below = _census_at(coarse, event.value - delta)
        above, spec_above = _census_at(coarse, event.value + delta)
        if event.type == "krein-collision":
            assert above.complex == below.complex + 2
            assert (spec_below.stability, spec_above.stability) == (
                event.stability_below, event.stability_above)
        elif event.type == "restabilization":
            assert below.complex == above.complex + 2
        else:
            step = int(event.extra.get("multiplicity", 1))
            assert above.real - below.real == (step if "onset" in event.detail else -step)
    first = next(e for e in coarse.events if e.type == "krein-collision")
    assert first.stability_below == "stable"
    assert first.stability_above == "oscillatory instability"
    assert sorted(first.krein.tolist()) == [-1, 1]  # opposite signatures collide
    text = coarse.stability_text()
    assert text.startswith(f"stable 0.965-{first.value:.8g}, oscillatory {first.value:.8g}-")


def _hill_edge_angle(problem: fb.BreatherProblem, stiffness: float) -> float:
    """Argument of the Floquet multiplier of the Hill equation
    a'' = -(stiffness + delta cos(Omega t)) a over the common period (a band edge mode of the
    lattice at rest: q = 0 for stiffness 1, q = pi for 1 + 4 kappa), by scipy's DOP853."""
    from scipy.integrate import solve_ivp

    params = problem.params
    delta = params.d2 / params.d0 ** 3

    def rhs(t, y):
        return [y[1], -(stiffness + delta * math.cos(problem.Omega * t)) * y[0]]

    cols = [solve_ivp(rhs, (0.0, problem.period), e, method="DOP853", rtol=1e-12,
                      atol=1e-14).y[:, -1] for e in ([1.0, 0.0], [0.0, 1.0])]
    lam = np.linalg.eigvals(np.column_stack(cols))
    return float(np.max(np.abs(np.angle(lam))))


@pytest.mark.slow
@pytest.mark.xdist_group("onset_branch")
def test_krein_collision_sits_at_the_hill_band_edge(onset_branch):
    """The internal mode of the wb/Omega = 1/2 in-phase family leaves the unit circle where
    its multiplier meets the band edge of the lattice at rest: the exact edge of the Hill
    equation (its q = 0 mode, integrated independently by DOP853), not the unmodulated
    first-order edge exp(i T) (the modulation shifts it).  On a finite ring the collision
    comes a little before the edge; the offset shrinks as N grows."""
    offsets = []
    for n in (16, 32):
        problem = fb.BreatherProblem.create(0.965, "1/2", "in", N=n)
        branch = onset_branch if n == 16 else continue_in_parameter(
            problem, "wb", 0.975, ContinuationOptions(step=0.0025))
        event = next(e for e in branch.events if e.type == "krein-collision")
        at = problem.with_(wb=event.value)
        theta = abs(float(np.angle(event.multipliers[0])))
        edge = _hill_edge_angle(at, 1.0)
        first_order = abs(float(np.angle(np.exp(1j * at.period))))
        assert abs(first_order - edge) > 0.02  # the modulation moves the edge
        offsets.append(edge - theta)
        # the band edges the band events use (the rest lattice by the tangent map, a 4-site
        # ring) are the Hill equation's
        edges = band_angles(at, event.n_steps, ContinuationOptions())
        assert float(np.min(np.abs(edges - edge))) < 1e-8
        assert float(np.min(np.abs(edges - _hill_edge_angle(at, 1 + 4 * at.params.kappa)))
                     ) < 1e-8
    assert 0 < offsets[1] < offsets[0] < 1.5e-3


# -- branch switching ----------------------------------------------------------------------
@pytest.fixture(scope="module")
def doubling_branch():
    problem = fb.BreatherProblem.create(0.956, "10", "in", N=10)
    return continue_in_parameter(problem, "wb", 0.951, ContinuationOptions(step=0.001))


@pytest.mark.slow
def test_period_doubled_family(doubling_branch):
    events = [i for i, e in enumerate(doubling_branch.events) if e.type == "period-doubling"]
    assert events
    index = events[0]
    event = doubling_branch.events[index]
    assert abs(float(np.real(event.multipliers[0])) + 1.0) < 1e-3
    firsts = []
    for amplitude in (2e-3, 1e-3):
        new = switch_branch(doubling_branch, index, 0.9524, amplitude=amplitude,
                            options=ContinuationOptions(step=0.002, predictor="arclength",
                                                        max_points=6))
        assert new.problem.ratio == FrequencyRatio(10, 1, 2)
        assert abs(new.problem.period - 2 * doubling_branch.problem.with_(
            wb=new.origin).period) < 1e-12
        assert len(new) >= 2
        for p in new.points:
            problem = new.problem.with_(wb=p.value)
            assert p.periodicity_error < 1e-10  # 2T-periodic
            half = problem.period / 2
            u, pp, _ = evolve(problem.params, p.u0, p.p0, 0.0, half, p.n_steps // 2)
            assert max(np.max(np.abs(u - p.u0)), np.max(np.abs(pp - p.p0))) > 1e-3
        first = min(new.points, key=lambda p: abs(p.value - event.value))
        firsts.append((abs(first.value - event.value),
                       float(np.max(np.abs(first.u0 - event.u0)))))
    # a pitchfork: the distance from the T-periodic orbit halves with the offset, the
    # parameter's distance from the event falls four-fold
    (ds1, dx1), (ds2, dx2) = firsts
    assert 1.6 < dx1 / dx2 < 2.4
    assert 3.0 < ds1 / ds2 < 5.0


def test_symmetry_breaking_switch_gives_an_asymmetric_family(half_branch):
    coarse = half_branch
    index = next(i for i, e in enumerate(coarse.events)
                 if e.type == "real" and "symmetry-breaking" in e.detail)
    event = coarse.events[index]
    new = switch_branch(coarse, index, 0.99 if event.value < 0.99 else 0.985,
                        options=ContinuationOptions(step=0.002, predictor="arclength",
                                                    max_points=4))
    if new.end(new.side_of(new.targets[0])).code == "failed" and len(new) == 1:
        new = switch_branch(coarse, index, 0.965, options=ContinuationOptions(
            step=0.002, predictor="arclength", max_points=4))
    assert len(new) >= 1
    p = new.points[0]
    c = int(np.argmax(np.abs(p.u0)))
    n = p.u0.size
    refl = (2 * c - np.arange(n)) % n
    state = np.concatenate([p.u0, p.p0])
    mirror = np.concatenate([p.u0[refl], p.p0[refl]])
    assert float(np.max(np.abs(state - mirror))) > 1e-4  # not symmetric about the centre
    assert p.residual < 1e-10
    old = np.concatenate([event.u0, event.p0])
    assert float(np.max(np.abs(old - np.concatenate([event.u0[refl], event.p0[refl]])))) < 1e-8


# -- two-parameter continuation ------------------------------------------------------------
@pytest.mark.slow
@pytest.mark.xdist_group("onset_branch")
def test_two_parameter_curve_passes_through_one_parameter_events(onset_branch, tmp_path):
    options = ContinuationOptions(step=0.0025)
    problem = fb.BreatherProblem.create(0.965, "1/2", "in")
    branch = onset_branch
    index = next(i for i, e in enumerate(branch.events) if e.type == "krein-collision")
    curve = continue_event(branch, index, "d2", stop=0.62, step=0.04)
    assert curve.end["code"] == "end"
    curve.save(tmp_path / "curve.h5")
    again = EventCurve.load(tmp_path / "curve.h5")
    assert np.array_equal(again.values, curve.values)
    # one-parameter runs at three of the curve's d2 values locate the same onset
    for q in curve.second_values[[1, 2, -1]]:
        one = continue_in_parameter(problem.with_(d2=float(q)), "wb", 0.975, options)
        located = [e.value for e in one.events if e.type == "krein-collision"]
        assert located
        s = float(curve.values[list(curve.second_values).index(q)])
        assert min(abs(v - s) for v in located) < 1e-7, (q, s, located)
    assert np.all(np.diff(curve.values) > 0)  # the onset moves up in wb as d2 falls


def test_pair_mu_matches_the_reduced_spectrum():
    problem = fb.BreatherProblem.create(0.97, "1/2", "in")
    b = fb.find_breather(problem)
    spec = b.spectrum()
    from_multipliers = np.sort_complex(pair_mu(spec.multipliers))
    reduced = np.sort_complex(spec.mu)
    assert np.max(np.abs(from_multipliers - reduced)) < 1e-8


def test_old_branch_files_load_without_events(tmp_path):
    from pathlib import Path

    old = Path(__file__).parent / "data"
    files = sorted(old.glob("*branch*.h5"))
    assert files, "the branch file in the old format is in tests/data"
    branch = Branch.load(files[0])
    assert branch.events == ()
    assert len(branch) > 0
    # positions of old points follow the parameter
    pos = [p.position(branch.origin) for p in branch.points]
    assert np.all(np.diff(pos) > 0)


# -- the fast turn of the single-site family at wb/Omega = 10 -------------------------------
@pytest.mark.slow
def test_arclength_follows_the_fast_turn_at_ratio_10():
    """Near wb = 0.9504 the in-phase ST family's centre amplitude rises steeply while wb
    keeps decreasing and the excitation spreads to the neighbours; arclength goes through
    without jumping to another family (coding and continuity at every point) and agrees
    with fixed-wb Newton solutions there."""
    problem = fb.BreatherProblem.create(0.9518, "10", "in")
    branch = continue_in_parameter(problem, "wb", 0.9499, ContinuationOptions(
        step=0.01, max_step=0.05, predictor="arclength", events=False, max_points=400))
    assert branch.end("down").code == "end"
    pts = sorted(branch.points, key=lambda p: -p.value)
    centre = problem.center_site
    uc = np.array([p.u0[centre] for p in pts])
    wb = np.array([p.value for p in pts])
    top = int(np.argmax(uc))
    assert uc[0] < 10 and uc[top] > 18  # the centre rises to about 20 ...
    assert 0 < top < len(uc) - 1 and uc[-1] < uc[top] - 1  # ... and turns back
    slope = np.abs(np.diff(uc) / np.diff(wb))
    assert slope.max() > 1e3  # the fast part
    for a, b in zip(pts[:-1], pts[1:], strict=True):
        assert b.value <= a.value + 1e-12  # wb keeps decreasing: no fold here
        assert np.max(np.abs(b.u0 - a.u0)) < 0.5 * np.max(np.abs(a.u0))
    for p in pts:
        assert p.u0[centre] > 0 and int(np.argmax(np.abs(p.u0))) == centre
        assert p.residual < 1e-10
    steep = np.argsort(slope)[-3:]
    for k in steep:
        target, neighbour = pts[int(k)], pts[int(k) + 1]
        found = newton_shooting(problem.with_(wb=target.value), neighbour.u0, neighbour.p0)
        assert found.status.converged
        assert np.max(np.abs(found.u0 - target.u0)) < 1e-8


@pytest.mark.slow
def test_arclength_branch_resumes_point_for_point(tmp_path):
    from floquet_breathers.continuation import resume_branch

    problem = fold_problem(0.001)
    options = ContinuationOptions(step=0.01, predictor="arclength", shooting=FIXED_GRID)
    whole = continue_in_parameter(problem, "wb", 0.75, options)
    part = continue_in_parameter(problem, "wb", 0.75, options.with_(step=0.01, max_points=6),
                                 path=tmp_path / "b.h5")
    assert part.end("down").code == "max_points"
    again = resume_branch(tmp_path / "b.h5", 0.75, options)
    assert len(again) == len(whole)
    assert np.allclose([p.value for p in again.points], [p.value for p in whole.points],
                       atol=1e-12, rtol=0)
    assert [e.type for e in again.events] == [e.type for e in whole.events]
    assert abs(again.events[0].value - whole.events[0].value) < 1e-12


def test_arclength_continues_a_traveling_breather():
    """The same engine through the traveling family's adapter: the surfing breather
    (N = 32, saved seed) continued in d2 by arclength steps, with its free direction as a
    phase condition; every point is an orbit of S_s Phi_T_F."""
    from pathlib import Path

    from floquet_breathers.io import read_result
    from floquet_breathers.orbits import TravelingProblem

    seeds = Path(__file__).parents[1] / "benchmarks" / "data" / "traveling_seeds.h5"
    arrays, _, _ = read_result(seeds, "TravelingSeeds")
    problem = TravelingProblem.create(1, 9, 0, T_F=57.84785, N=32, kappa=0.1,
                                      h=2 * math.pi / 32, d2=0.35)
    branch = continue_in_parameter(problem, "d2", 0.37, ContinuationOptions(
        step=0.01, predictor="arclength", max_points=4),
        seed=(arrays["surf_min_u0"], arrays["surf_min_p0"]))
    assert len(branch) == 4
    values = [p.value for p in branch.points]
    assert np.all(np.diff(values) > 0) and values[-1] > 0.36
    assert max(p.residual for p in branch.points) < 1e-10
    assert all(p.stability == "stable" for p in branch.points)


def test_arclength_lands_on_the_end_of_a_parameter_range():
    """d2 >= 0: the corrector's parameter derivative at d2 = 0 is one-sided (into the
    range) and equals the central difference inside it; the branch lands on d2 = 0."""
    from floquet_breathers.continuation.bordered import PathSystem

    problem = fb.BreatherProblem.create(0.98, "1/2").with_(d2=0.04)
    options = ContinuationOptions(step=0.02, predictor="arclength", events=False)
    branch = continue_in_parameter(problem, "d2", 0.0, options)
    assert branch.values.min() == 0.0 and branch.end("down").code == "end"
    edge = branch.points[int(np.argmin(branch.values))]
    system = PathSystem.create(problem.with_(d2=0.0), "d2", branch.form, 0.0, options)
    x = system.unknowns(edge.u0, edge.p0)
    one_sided = system.parameter_derivative(x, 0.0)
    inside = PathSystem.create(problem.with_(d2=1e-3), "d2", branch.form, 1e-3, options)
    central = inside.parameter_derivative(x, 1e-3)
    # R_s is smooth in d2: the two agree to the curvature term times 1e-3
    assert np.max(np.abs(one_sided - central)) < 1e-2 * np.max(np.abs(central))
    assert np.max(np.abs(central)) > 1e-3
