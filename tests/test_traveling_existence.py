"""Where traveling families stop when continued towards the paper's kappa = 0.0052 (slow:
each family is a continuation of tens of points with the spectrum of S_s M)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from floquet_breathers.continuation import (
    ContinuationOptions,
    continue_in_parameter,
    solve_traveling,
)
from floquet_breathers.model.params import PAPER_KAPPA
from floquet_breathers.orbits import TravelingProblem, find_traveling_breather
from floquet_breathers.stability import floquet_spectrum

T_F = 57.84785
FINE = ContinuationOptions(step=0.005, min_step=1e-5, max_background=0.3, spectrum=False)


@pytest.mark.slow
def test_natural_steps_end_at_a_fold_well_above_the_papers_coupling():
    """Natural steps (which land on other families across folds, see the arclength test
    below) still end at a fold: a singular value of S_s M - I going to zero."""
    start = find_traveling_breather(TravelingProblem.create(1, 9, 0, T_F=T_F, N=32,
                                                            kappa=0.1, d2=0.0))
    branch = continue_in_parameter(start.problem, "kappa", PAPER_KAPPA, FINE, seed=start)
    end = branch.end("down")
    assert end.code == "failed" and end.value > 4 * PAPER_KAPPA
    last = branch.points[0]
    # a fold: the first non-null singular value of S_s M - I goes to zero at the end
    sigma = [p.singular_values[2] for p in branch.points[:3]]
    assert sigma[0] < 0.05 * max(p.singular_values[2] for p in branch.points)
    assert sigma[0] < sigma[1] < sigma[2]
    assert last.background > 0.05  # with a large wing


@pytest.mark.slow
def test_surfing_minimum_family_ends_on_the_linear_mode_of_the_moving_well():
    free = find_traveling_breather(TravelingProblem.create(1, 9, 0, T_F=T_F, N=32,
                                                           kappa=0.1, d2=0.0))
    surf = solve_traveling(TravelingProblem.create(1, 9, 0, T_F=T_F, N=32, kappa=0.1,
                                                   d2=0.4, h=2 * math.pi / 32), "min",
                           seed=free, d2_step=0.2)
    assert surf.converged
    branch = continue_in_parameter(surf.orbit.problem, "kappa", PAPER_KAPPA, FINE,
                                   seed=surf.orbit)
    assert branch.end("down").code == "vanished"
    gaps = []
    for index in (0, 2, 4):
        pr, point = branch.problem_at(index), branch.points[index]
        zero = np.zeros(32)
        spec = floquet_spectrum(pr.params, zero, zero, 0.0, pr.T_F, point.n_steps, shift=1)
        gaps.append((point.core_amplitude, float(np.min(np.abs(spec.multipliers - 1)))))
    # as the amplitude goes to zero the zero state's S_s M gets a multiplier at +1
    (a0, g0), (a1, g1), (a2, g2) = gaps
    assert a0 < a1 < a2 and g0 < g1 < g2 and g0 < 1e-3
    assert g0 / a0**2 == pytest.approx(g2 / a2**2, rel=0.5)  # amplitude^2 ~ detuning


@pytest.mark.slow
def test_arclength_finds_the_unmodulated_familys_fold_and_natural_steps_jump_it():
    """Pseudo-arclength follows the family round its first fold (at the same kappa for two
    step sizes, where the next singular value of S_s M - I is smallest); natural steps go
    on below the fold only by landing on solutions of other families."""
    start = find_traveling_breather(TravelingProblem.create(1, 9, 0, T_F=T_F, N=32,
                                                            kappa=0.1, d2=0.0))
    folds = []
    for step in (0.01, 0.005):
        options = ContinuationOptions(step=step, predictor="arclength", max_background=0.3,
                                      spectrum=False, events=False)
        branch = continue_in_parameter(start.problem, "kappa", PAPER_KAPPA, options,
                                       seed=start)
        values = branch.values
        turn = np.nonzero(np.diff(np.sign(np.diff(values))))[0]
        assert turn.size >= 1  # it turns back towards larger kappa
        folds.append(float(values[turn[0] + 1]))
        # at the fold the next singular value of S_s M - I is the smallest along the way
        sigma = np.array([p.singular_values[2] for p in branch.points])
        assert int(np.argmin(sigma)) in range(turn[0] - 1, turn[0] + 4)
    assert folds[0] == pytest.approx(folds[1], abs=2e-5)
    fold = min(folds)
    assert fold > 10 * PAPER_KAPPA
    natural = continue_in_parameter(start.problem, "kappa", PAPER_KAPPA, FINE, seed=start)
    # natural steps report orbits well below the fold, which the family never reaches:
    # they are solutions of other families, landed on across the fold
    assert natural.values.min() < fold - 0.01
