"""Steady states and dissipative breathers of the damped driven lattice.

The response period against the drive(s), full-form Newton shooting without a phase
condition, the single damped driven oscillator's coexisting responses (closed form of the
linear one, the hysteresis of a hard one and its fold), a dissipative breather (one site
high, the others low) reached by a long simulation, the damped pairing of the multipliers,
and the refusals.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from floquet_breathers.integrators import evolve
from floquet_breathers.model import energy
from floquet_breathers.model.params import LatticeParams
from floquet_breathers.orbits.breather import find_breather
from floquet_breathers.orbits.damped_seeds import (
    damped_seed,
    frequency_response,
    locate_fold,
    oscillator_responses,
    single_site_params,
)
from floquet_breathers.orbits.problem import BreatherProblem, ProblemError
from floquet_breathers.orbits.seeds import SeedError
from floquet_breathers.orbits.shooting import ShootingOptions, newton_shooting
from floquet_breathers.stability.floquet import floquet_spectrum

GAMMA = 0.05
HARD = dict(potential="phi4(beta=1.0)", d2=0.0, damping=GAMMA, drive_amplitude=0.1)


def hard_lattice(omega_d: float = 1.3, **changes) -> LatticeParams:
    """A lattice of hard (phi4, beta = 1) damped oscillators under a uniform drive."""
    fields = dict(N=8, kappa=0.0, drive_frequency=omega_d, **HARD)
    fields.update(changes)
    return LatticeParams(**fields)


def site_spectrum(single: LatticeParams, response, omega_d: float):
    """Floquet spectrum of a single-oscillator response (site 0 of the 3-site ring)."""
    u0 = np.array([response.u0, 0.0, 0.0])
    p0 = np.array([response.p0, 0.0, 0.0])
    return floquet_spectrum(single.with_(drive_frequency=omega_d), u0, p0,
                            period=2 * math.pi / omega_d)


# -- the response period ------------------------------------------------------------------------
def test_ratio_is_against_the_drive_alone_and_must_match_it():
    lattice = hard_lattice(0.9)
    problem = BreatherProblem(lattice, 0.45, "1/2", coding=(1,))
    # wb / omega_d = 1/2: T = m_b 2 pi / wb = m_m 2 pi / omega_d, two drive periods
    assert problem.period == pytest.approx(2 * 2 * math.pi / 0.9, rel=1e-14)
    assert not problem.is_reversible
    with pytest.raises(ProblemError, match="contradicts wb/omega_d"):
        BreatherProblem(lattice, 0.9, "1/2", coding=(1,))


def test_incommensurate_drives_are_refused_with_the_reason():
    lattice = hard_lattice(math.sqrt(2.0), d2=0.1, potential="cantilever")
    with pytest.raises(ProblemError, match="incommensurate"):
        BreatherProblem(lattice, 0.98, "1", coding=(1,))
    # omega_d = 2 Omega fits twice into T = 2 pi / Omega: accepted
    BreatherProblem(lattice.with_(drive_frequency=2 * 0.98), 0.98, "1", coding=(1,))


def test_reduced_form_is_refused_for_a_damped_lattice():
    problem = BreatherProblem(hard_lattice(), 1.3, "1", branches=("H",))
    with pytest.raises(ProblemError, match="damping breaks time reversal"):
        problem.require_reversible()


# -- closed form and the frequency-response curve ---------------------------------------------
@pytest.mark.parametrize("w", [0.6, 0.95, 1.4])
def test_linear_chain_uniform_drive_has_the_closed_form_amplitude(w):
    amplitude, gamma = 0.05, 0.1
    lattice = LatticeParams(N=4, potential="linear", d2=0.0, kappa=0.05, damping=gamma,
                            drive_amplitude=amplitude, drive_frequency=w)
    problem = BreatherProblem(lattice, w, "1", branches=("L",))
    u_seed, p_seed = damped_seed(problem)
    # start far from it: Newton must find the orbit itself
    result = newton_shooting(problem, 1.5 * u_seed + 0.1, 0.5 * p_seed, form="full",
                             options=ShootingOptions(dt_max=0.01))
    assert result.status.converged and result.form == "full"
    expected = amplitude / math.sqrt((1 - w**2) ** 2 + gamma**2 * w**2)
    got = np.hypot(result.u0, result.p0 / w)  # every site equal: the uniform response
    np.testing.assert_allclose(got, expected, rtol=1e-9)


SOFT = dict(potential="phi4(beta=-0.5)", d2=0.0, damping=0.02, drive_amplitude=0.02)


@pytest.mark.parametrize("fields, bistable, unique", [
    (HARD, 1.3, (1.0, 1.7)),   # hard: bistable above the linear frequency
    (SOFT, 0.9, (0.95, 1.0)),  # soft: below it
], ids=["hard", "soft"])
def test_hysteresis_two_stable_branches_and_one_unstable(fields, bistable, unique):
    single = single_site_params(LatticeParams(N=3, kappa=0.0, drive_frequency=bistable,
                                              **fields))
    responses = oscillator_responses(single, bistable)
    assert [r.branch for r in responses] == ["L", "M", "H"]
    assert responses[0].amplitude < responses[1].amplitude < responses[2].amplitude
    verdicts = {r.branch: site_spectrum(single, r, bistable).dissipation for r in responses}
    assert verdicts["L"].is_attractor and verdicts["H"].is_attractor
    assert verdicts["M"].verdict == "unstable" and verdicts["M"].kind == "real instability"
    assert verdicts["M"].max_abs > 1.0 > verdicts["H"].max_abs
    # lambda lambda' = exp(-gamma T) on and off the circle, to round-off
    assert max(v.pairing_error for v in verdicts.values()) < 1e-12
    # outside the bistable range the response is unique
    for w in unique:
        assert [r.branch for r in oscillator_responses(single, w)] == ["L"]


def test_frequency_response_curve_of_the_hard_oscillator_folds_over():
    curve = frequency_response(hard_lattice(), np.array([1.0, 1.2, 1.3, 1.4, 1.7]))
    counts = [len(responses) for _, responses in curve]
    assert counts == [1, 3, 3, 3, 1]
    highs = [max(r.amplitude for r in responses) for _, responses in curve]
    # the high branch grows along the bistable range (the resonance bends to the right)
    assert highs[1] < highs[2] < highs[3] and highs[4] < highs[1]


def test_fold_of_the_high_branch_has_a_multiplier_at_plus_one():
    lattice = hard_lattice()
    fold = locate_fold(lattice, 1.3, 1.7, tol=1e-9)
    single = single_site_params(lattice)
    assert "H" not in {r.branch for r in oscillator_responses(single, fold + 1e-5)}
    near = [site_spectrum(single, r, fold - d).multipliers
            for d in (1e-3, 1e-6) for r in oscillator_responses(single, fold - d)
            if r.branch == "H"]
    distance = [float(np.min(np.abs(lam - 1.0))) for lam in near]
    # |lambda - 1| ~ sqrt(distance to the fold): far smaller 1e-6 from it than 1e-3
    assert distance[1] < 0.1 * distance[0] and distance[1] < 1e-2
    # just before it the middle branch is there, close to the high one, and unstable
    before = {r.branch: r for r in oscillator_responses(single, fold - 1e-4)}
    assert list(before) == ["L", "M", "H"]
    assert abs(before["H"].amplitude - before["M"].amplitude) < 0.05 * before["H"].amplitude
    assert site_spectrum(single, before["M"], fold - 1e-4).dissipation.verdict == "unstable"
    # the fold does not move with the time step
    finer = locate_fold(lattice, 1.3, 1.7, tol=1e-9, options=ShootingOptions(dt_max=0.025))
    assert abs(finer - fold) < 1e-6


# -- a dissipative breather -------------------------------------------------------------------
def breather_problem(N: int = 8, kappa: float = 0.01) -> BreatherProblem:
    return BreatherProblem.create(1.3, "1", mode="H,L,L", params=hard_lattice(N=N, kappa=kappa))


def test_dissipative_breather_is_an_attractor_with_damped_pairing():
    problem = breather_problem()
    assert problem.site_branches[problem.first_site] == "H"
    breather = find_breather(problem)
    assert breather.converged
    amplitude = np.hypot(breather.u0, breather.p0 / 1.3)
    centre = int(problem.first_site)
    assert amplitude[centre] > 3 * np.max(np.delete(amplitude, centre))  # localized
    spectrum = floquet_spectrum(breather)
    verdict = spectrum.dissipation
    assert verdict is not None and verdict.is_attractor
    assert verdict.radius == pytest.approx(math.exp(-GAMMA * problem.period / 2), rel=1e-14)
    assert verdict.pairing_error < 1e-12
    assert "attractor" in spectrum.message and spectrum.to_dict()["dissipation"]["attractor"]
    # the classes every reader sees follow the damped verdict; M / r is the symplectic one
    assert spectrum.stability == "stable" and spectrum.max_abs == verdict.max_abs
    assert spectrum.symplecticity_error < 1e-12 and spectrum.pairing_error < 1e-12


def test_a_breather_with_its_centre_on_the_middle_branch_is_unstable():
    problem = BreatherProblem.create(1.3, "1", mode="M,L,L", params=hard_lattice(kappa=0.01))
    spectrum = floquet_spectrum(find_breather(problem))
    assert spectrum.dissipation.verdict == "unstable" and spectrum.max_abs > 1
    assert spectrum.stability == spectrum.dissipation.kind == "real instability"


def test_a_damped_spectrum_file_reads_back_with_its_verdict(tmp_path):
    from floquet_breathers.stability.spectrum import FloquetSpectrum

    spectrum = floquet_spectrum(find_breather(breather_problem()))
    back = FloquetSpectrum.load(spectrum.save(tmp_path / "s.h5"))
    assert back.dissipation == spectrum.dissipation


def test_a_dissipative_breather_file_reads_back_with_its_branches(tmp_path):
    from floquet_breathers.orbits import Breather

    breather = find_breather(breather_problem())
    back = Breather.load(breather.save(tmp_path / "b.h5"))
    assert back.problem.branches == ("H", "L", "L") and back.problem == breather.problem
    np.testing.assert_array_equal(back.u0, breather.u0)


def test_a_long_run_started_near_the_breather_converges_to_it():
    problem = breather_problem()
    breather = find_breather(problem)
    rng = np.random.default_rng(1)
    u, p = breather.u0 + 1e-3 * rng.standard_normal(8), breather.p0.copy()
    periods = 220
    u, p, _ = evolve(problem.params, u, p, 0.0, periods * problem.period,
                     periods * breather.n_steps)
    assert max(np.max(np.abs(u - breather.u0)), np.max(np.abs(p - breather.p0))) < 1e-8


@pytest.mark.slow
def test_an_independent_integrator_reaches_the_same_orbit():
    problem = breather_problem()
    breather = find_breather(problem, options=ShootingOptions(dt_max=0.01))
    params, n = problem.params, problem.params.N

    def rhs(t, y):
        return np.concatenate([y[n:], energy.acceleration(params, y[:n], y[n:], t)])

    rng = np.random.default_rng(2)
    y0 = np.concatenate([breather.u0 + 1e-3 * rng.standard_normal(n), breather.p0])
    sol = solve_ivp(rhs, (0.0, 150 * problem.period), y0, method="DOP853", rtol=1e-12,
                    atol=1e-13)
    assert sol.success
    np.testing.assert_allclose(sol.y[:, -1], np.concatenate([breather.u0, breather.p0]),
                               atol=1e-8)


@pytest.mark.slow
def test_dissipative_breather_persists_at_larger_coupling_and_N():
    breather = find_breather(breather_problem(N=16, kappa=0.03))
    assert breather.converged
    assert floquet_spectrum(breather).dissipation.pairing_error < 1e-12


# -- bad input -----------------------------------------------------------------------------------
def test_a_branch_the_oscillator_does_not_have_is_refused_with_those_it_has():
    problem = BreatherProblem.create(1.0, "1", mode="H,L", params=hard_lattice(1.0))
    with pytest.raises(SeedError, match="has only L"):
        find_breather(problem)


def test_bad_branch_names_and_undriven_branch_codings_are_refused():
    with pytest.raises(ProblemError, match="one of L, M, H"):
        BreatherProblem.create(1.3, "1", mode="H,X", params=hard_lattice())
    with pytest.raises(ProblemError, match="not driven"):
        BreatherProblem.create(1.3, "1", mode="H,L", params=hard_lattice(drive_amplitude=0.0,
                                                                         drive_frequency=0.0))


# -- the command line ------------------------------------------------------------------------
LATTICE_FLAGS = ("--N", "8", "--kappa", "0.01", "--potential", "phi4(beta=1.0)", "--d2", "0",
                 "--damping", str(GAMMA), "--drive-amplitude", "0.1")


def run(capsys, *argv: str) -> tuple[int, str, str]:
    from floquet_breathers.cli.main import main

    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_breather_command_reports_the_attractor_verdict(capsys, tmp_path):
    out = tmp_path / "b.h5"
    code, stdout, err = run(capsys, "breather", *LATTICE_FLAGS, "--drive-frequency", "1.3",
                            "--code", "H,L,L", "--json", "--out", str(out))
    assert code == 0, err
    report = json.loads(stdout)
    assert report["wb"] == 1.3 and report["ratio"] == "1" and report["form"] == "full"
    assert report["branches"] == ["H", "L", "L"] and report["attractor"] is True
    dissipation = report["dissipation"]
    assert dissipation["verdict"] == "attractor" and dissipation["pairing_error"] < 1e-12
    assert dissipation["radius"] == pytest.approx(math.exp(-GAMMA * report["period"] / 2))
    assert out.exists()


@pytest.mark.parametrize("flags, words", [
    (("--drive-frequency", "1.0", "--code", "H,L,L"), "has only L"),
    (("--drive-frequency", "1.3", "--code", "H,Q"), "one of L, M, H"),
    (("--drive-frequency", "1.3", "--wb", "1.2", "--code", "H,L"),
     "--drive-frequency 1.3: drive_frequency = 1.3 contradicts"),
    (("--drive-frequency", "1.3", "--code", "H", "--form", "reduced"),
     "--form reduced: damping breaks time reversal"),
])
def test_breather_command_refuses_bad_damped_input(capsys, tmp_path, flags, words):
    out = tmp_path / "b.h5"
    code, stdout, err = run(capsys, "breather", *LATTICE_FLAGS, *flags, "--out", str(out))
    lines = err.strip().splitlines()
    assert code == 2 and len(lines) == 1 and words in lines[0], err
    assert "Traceback" not in err and not out.exists() and stdout == ""


def test_breather_command_fourier_equals_shooting_on_a_damped_lattice(capsys):
    """``--method fourier`` takes the full (cosine and sine) basis on a damped driven
    lattice: the same orbit as the full-form shooting Newton, an independent method."""
    states = {}
    for method in ("shooting", "fourier"):
        code, stdout, err = run(capsys, "breather", *LATTICE_FLAGS, "--drive-frequency", "1.3",
                                "--code", "H,L,L", "--method", method, "--dt-max", "0.01",
                                "--json")
        assert code == 0, err
        report = json.loads(stdout)
        assert report["dissipation"]["verdict"] == "attractor"
        states[method] = np.concatenate([report["u0"], report["p0"]])
    assert np.max(np.abs(states["fourier"] - states["shooting"])) < 1e-9


def test_breather_command_refuses_incommensurate_drives(capsys, tmp_path):
    out = tmp_path / "b.h5"
    code, stdout, err = run(capsys, "breather", "--N", "8", "--damping", "0.05",
                            "--drive-amplitude", "0.01", "--drive-frequency", "1.4142",
                            "--wb", "0.98", "--ratio", "1", "--out", str(out))
    assert code == 2 and "--drive-frequency 1.4142" in err and "incommensurate" in err
    assert len(err.strip().splitlines()) == 1 and not out.exists() and stdout == ""


def test_the_example_of_the_damped_guide_runs():
    from pathlib import Path

    text = (Path(__file__).parents[1] / "docs" / "damped.rst").read_text()
    section = text.split("Steady states and dissipative breathers", 1)[1]
    lines = section.split(".. code-block:: python", 1)[1].splitlines()[1:]
    body = []
    for line in lines:
        if line.strip() and not line.startswith("    "):
            break  # the first unindented line ends the block
        body.append(line[4:])
    code = "\n".join(body)
    assert "find_breather(problem)" in code and "is_attractor" in code
    exec(compile(code, "damped.rst", "exec"), {})  # its asserts check the verdict


def test_breather_command_continues_from_a_dissipative_breather_file(capsys, tmp_path):
    first = tmp_path / "b.h5"
    code, _, err = run(capsys, "breather", *LATTICE_FLAGS, "--drive-frequency", "1.3",
                       "--code", "H,L,L", "--out", str(first), "--quiet")
    assert code == 0, err
    code, stdout, err = run(capsys, "breather", "--from", str(first), "--kappa", "0.02",
                            "--json", "--quiet")
    report = json.loads(stdout)
    assert code == 0 and report["branches"] == ["H", "L", "L"] and report["attractor"]
    assert report["params"]["kappa"] == 0.02 and report["params"]["damping"] == GAMMA
