"""Parametrically sustained breathers of the damped modulated lattice.

The single damped oscillator under the paper's modulation (the cantilever, ``d2``) has,
at its first tongue, a period-doubled response beside the zero state: it exists where the
zero state's monodromy (computed independently, scipy's DOP853 on the damped Hill
equation) has a multiplier through -1, and beyond only on the side its soft backbone bends
to; it has the half-period symmetry of an odd force; it attracts.  The lattice breather
coded ``P,0,0`` converges at small coupling, its multipliers pair as
``lambda lambda' = exp(-gamma T)`` and a run started near it returns to it.
"""

from __future__ import annotations

import json
import math
import re
import textwrap
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from floquet_breathers.integrators import evolve
from floquet_breathers.model import energy
from floquet_breathers.model.params import LatticeParams
from floquet_breathers.orbits.breather import find_breather
from floquet_breathers.orbits.damped_seeds import damped_seed
from floquet_breathers.orbits.parametric_seeds import parametric_responses
from floquet_breathers.orbits.problem import BreatherProblem, ProblemError
from floquet_breathers.orbits.seeds import SeedError
from floquet_breathers.orbits.shooting import ShootingOptions
from floquet_breathers.orbits.site_response import single_site_params
from floquet_breathers.stability.floquet import floquet_spectrum

FINE = ShootingOptions(dt_max=0.01)


def single(gamma: float) -> LatticeParams:
    """Site 0 of the paper's damped cantilever lattice (its d0, d2), alone."""
    return single_site_params(LatticeParams(N=3, kappa=0.0, damping=gamma))


def hill_multipliers(params: LatticeParams, gamma: float, omega: float) -> np.ndarray:
    """Multipliers over one modulation period of the zero state's linearization
    ``u'' + gamma u' + (omega_lin^2 + delta cos(Omega t)) u = 0`` (phi = 0), by DOP853."""
    w2, delta = params.linear_frequency ** 2, params.modulation_depth

    def rhs(t, y):
        return [y[1], -gamma * y[1] - (w2 + delta * math.cos(omega * t)) * y[0]]

    columns = [solve_ivp(rhs, (0.0, 2 * math.pi / omega), y0, method="DOP853", rtol=1e-12,
                         atol=1e-14).y[:, -1] for y0 in ([1.0, 0.0], [0.0, 1.0])]
    return np.linalg.eigvals(np.array(columns).T)


def dop853(params: LatticeParams, y0: np.ndarray, times: list[float]) -> list[np.ndarray]:
    """The lattice's states ``(u, p)`` at ``times`` from ``y0`` at 0 by scipy's DOP853 on
    the package's force (an integrator independent of the splitting schemes)."""
    n = params.N
    sol = solve_ivp(lambda t, y: np.concatenate([y[n:], energy.acceleration(
        params, y[:n], y[n:], t)]), (0.0, times[-1]), y0, method="DOP853", rtol=1e-12,
        atol=1e-13, t_eval=times)
    assert sol.success
    return [sol.y[:, i] for i in range(len(times))]


def det_plus(params: LatticeParams, gamma: float, omega: float) -> float:
    """``det(I + M)`` of the zero state: it changes sign where a multiplier crosses -1."""
    lam = hill_multipliers(params, gamma, omega)
    return float(np.real(np.prod(1.0 + lam)))


def branches(responses) -> dict:
    return {r.branch: r for r in responses}


# -- the single damped parametric oscillator -----------------------------------------------------
def test_the_response_exists_only_below_the_damping_threshold_of_the_tongue():
    site = single(0.01)
    # the damping at which the zero state's multiplier at Omega = 2 omega_lin reaches -1
    gamma_c = brentq(lambda g: det_plus(site, g, 2.0), 1e-3, 0.2, xtol=1e-10)
    below, above = 0.8 * gamma_c, 1.2 * gamma_c
    lam = hill_multipliers(site, below, 2.0)
    assert np.min(np.real(lam)) < -1 and np.max(np.abs(np.imag(lam))) == 0  # through -1
    assert "P" in branches(parametric_responses(single(below), 2.0))
    for omega in (1.98, 2.0, 2.02):
        assert np.max(np.abs(hill_multipliers(site, above, omega))) < 1
        assert set(branches(parametric_responses(single(above), omega))) == {"0"}


def test_the_response_bifurcates_from_zero_at_the_upper_edge_of_the_tongue():
    gamma = 0.01
    site = single(gamma)
    edge = brentq(lambda w: det_plus(site, gamma, w), 2.0, 2.1, xtol=1e-10)
    assert det_plus(site, gamma, 2.0) < 0  # inside: a multiplier beyond -1
    near, farther = (branches(parametric_responses(site, edge - d)) for d in (1e-3, 4e-3))
    assert set(branches(parametric_responses(site, edge + 4e-3))) == {"0"}
    # a pitchfork of the zero state: a^2 grows linearly with the distance to the edge
    ratio = (near["P"].amplitude / farther["P"].amplitude) ** 2
    assert 0.15 < ratio < 0.35


def test_the_response_is_period_doubled_with_the_half_period_symmetry():
    site = single(0.02).with_(Omega=1.96)
    found = branches(parametric_responses(site, 1.96, FINE))
    pos, neg = found["P"], found["-P"]
    t_omega = 2 * math.pi / 1.96
    half, full = dop853(site, np.array([pos.u0, 0, 0, pos.p0, 0, 0], dtype=float),
                        [t_omega, 2 * t_omega])
    # x(T_Omega) = -x(0) (the cantilever's force is odd), x(2 T_Omega) = x(0)
    np.testing.assert_allclose(half[[0, 3]], [-pos.u0, -pos.p0], atol=1e-8)
    np.testing.assert_allclose(full[[0, 3]], [pos.u0, pos.p0], atol=1e-8)
    np.testing.assert_allclose([neg.u0, neg.p0], [-pos.u0, -pos.p0], atol=1e-10)
    assert pos.amplitude > 0.5


def test_in_the_bistable_range_the_response_attracts_and_the_small_one_is_a_saddle():
    omega = 1.96
    site = single(0.02).with_(Omega=omega)
    found = branches(parametric_responses(site, omega))
    assert {"0", "P", "-P", "p1"} <= set(found)
    assert np.max(np.abs(hill_multipliers(site, 0.02, omega))) < 1  # the zero state attracts

    def spectrum(r):
        return floquet_spectrum(site, np.array([r.u0, 0, 0]), np.array([r.p0, 0, 0]),
                                period=4 * math.pi / omega).dissipation

    assert spectrum(found["P"]).is_attractor
    saddle = spectrum(found["p1"])
    assert saddle.verdict == "unstable" and saddle.max_abs > 1


# -- the lattice breather P,0,0 --------------------------------------------------------------------
GAMMA, OMEGA = 0.02, 1.96


def breather_problem(code: str = "P,0,0", **changes) -> BreatherProblem:
    lattice = LatticeParams(**{"N": 8, "kappa": 0.005, "damping": GAMMA, **changes})
    return BreatherProblem.create(OMEGA / 2, "1/2", mode=code, params=lattice)


def test_a_parametric_coding_sets_the_core_and_the_zero_background():
    problem = breather_problem("P,0,-P")
    assert problem.coding == (1, 0, -1) and problem.mode == "P,0,-P"
    assert problem.site_branches.count("0") == 6
    u0, p0 = damped_seed(problem)
    core = problem.sites[[0, 2]]
    np.testing.assert_allclose(u0[core[0]], -u0[core[1]], atol=1e-10)
    assert np.count_nonzero(u0) == 2 and np.count_nonzero(p0) == 2


def test_the_lattice_breather_converges_attracts_and_pairs_its_multipliers():
    problem = breather_problem()
    breather = find_breather(problem)
    assert breather.converged and breather.residual < 1e-12
    amplitude = np.hypot(breather.u0, breather.p0 / problem.wb)
    centre = int(problem.first_site)
    assert amplitude[centre] > 5 * np.max(np.delete(amplitude, centre))  # localized
    spectrum = floquet_spectrum(breather)
    lam = spectrum.multipliers
    product = math.exp(-GAMMA * problem.period)
    partner = np.min(np.abs(lam[:, None] * lam[None, :] - product), axis=1)
    assert np.max(partner) < 1e-10
    assert abs(np.prod(lam).real - product ** problem.params.N) < 1e-10
    assert spectrum.dissipation.is_attractor and np.max(np.abs(lam)) < 1


def test_a_run_started_near_the_breather_returns_to_it():
    problem = breather_problem()
    breather = find_breather(problem)
    rng = np.random.default_rng(3)
    u = breather.u0 + 1e-3 * rng.standard_normal(problem.params.N)
    periods = 500
    u, p, _ = evolve(problem.params, u, breather.p0.copy(), 0.0, periods * problem.period,
                     periods * breather.n_steps)
    assert max(np.max(np.abs(u - breather.u0)), np.max(np.abs(p - breather.p0))) < 1e-8


@pytest.mark.slow
def test_scipy_reaches_the_same_parametrically_sustained_orbit():
    problem = breather_problem()
    breather = find_breather(problem, options=FINE)
    rng = np.random.default_rng(4)
    start = breather.u0 + 1e-3 * rng.standard_normal(problem.params.N)
    (end,) = dop853(problem.params, np.concatenate([start, breather.p0]),
                    [500 * problem.period])
    np.testing.assert_allclose(end, np.concatenate([breather.u0, breather.p0]), atol=1e-8)


def test_a_parametric_breather_file_reads_back_with_its_coding(tmp_path):
    from floquet_breathers.orbits import Breather

    breather = find_breather(breather_problem("P,0,-P"))
    back = Breather.load(breather.save(tmp_path / "b.h5"))
    assert back.problem.branches == ("P", "0", "-P") and back.problem == breather.problem
    assert back.problem.coding == (1, 0, -1)
    np.testing.assert_array_equal(back.u0, breather.u0)


# -- the command line ------------------------------------------------------------------------------
FLAGS = ("breather", "--N", "8", "--kappa", "0.005", "--damping", str(GAMMA), "--wb",
         str(OMEGA / 2))


def run(capsys, *argv: str) -> tuple[int, str, str]:
    from floquet_breathers.cli.main import main

    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_breather_command_finds_the_parametrically_sustained_attractor(capsys):
    code, stdout, err = run(capsys, *FLAGS, "--ratio", "1/2", "--code", "P,0,0", "--json")
    assert code == 0, err
    report = json.loads(stdout)
    assert report["branches"] == ["P", "0", "0"] and report["attractor"] is True
    assert report["Omega"] == pytest.approx(OMEGA, rel=1e-14)


@pytest.mark.parametrize("flags, words", [
    (("--code", "P,0,0"), "use ratio 1/2 (got 10)"),
    (("--ratio", "1/2", "--code", "P,L"), "not both kinds"),
    (("--ratio", "1/2", "--code", "P,0", "--drive-amplitude", "0.01", "--drive-frequency",
      str(OMEGA / 2)), "has an additive drive"),
])
def test_breather_command_refuses_parametric_codings_that_mean_nothing(capsys, tmp_path,
                                                                       flags, words):
    out = tmp_path / "b.h5"
    code, stdout, err = run(capsys, *FLAGS, *flags, "--out", str(out))
    lines = err.strip().splitlines()
    assert code == 2 and len(lines) == 1 and "--code" in lines[0] and words in lines[0], err
    assert not out.exists() and stdout == ""


# -- bad input ---------------------------------------------------------------------------------
def test_parametric_codings_are_refused_where_they_mean_nothing():
    with pytest.raises(ProblemError, match="damping is 0"):
        breather_problem(damping=0.0)
    with pytest.raises(ProblemError, match="ratio 1/2"):
        BreatherProblem.create(0.98, "1", mode="P,0",
                               params=LatticeParams(N=8, damping=GAMMA))
    with pytest.raises(ProblemError, match="additive drive"):
        breather_problem(drive_amplitude=0.01, drive_frequency=OMEGA / 2)
    with pytest.raises(ProblemError, match="not both kinds"):
        breather_problem("P,L")
    with pytest.raises(ProblemError, match="zero state"):
        BreatherProblem(LatticeParams(N=8, damping=GAMMA), OMEGA / 2, "1/2",
                        branches=("0", "0"))
    # beyond the tongue (above its upper edge) the oscillator has only the zero state
    far = BreatherProblem.create(1.03, "1/2", mode="P,0,0",
                                 params=LatticeParams(N=8, damping=GAMMA))
    with pytest.raises(SeedError, match="has only 0"):
        find_breather(far)


# -- harmonic balance and the record of a damped breather ---------------------------------------
def hard_driven_problem() -> BreatherProblem:
    """The dissipative breather H,L,L of hard damped oscillators under an additive drive."""
    lattice = LatticeParams(N=8, kappa=0.01, potential="phi4(beta=1.0)", d2=0.0,
                            damping=0.05, drive_amplitude=0.1, drive_frequency=1.3)
    return BreatherProblem.create(1.3, "1", mode="H,L,L", params=lattice)


@pytest.mark.parametrize("make", [breather_problem, hard_driven_problem],
                         ids=["parametric P,0,0", "additive H,L,L"])
def test_fourier_and_shooting_find_the_same_dissipative_breather(make):
    problem = make()
    shot = find_breather(problem, options=FINE)
    fourier = find_breather(problem, method="fourier", options=FINE, n_harmonics="auto")
    assert shot.converged and fourier.converged and fourier.form == "harmonic-balance"
    assert np.max(np.abs(fourier.u0 - shot.u0)) < 1e-10
    assert np.max(np.abs(fourier.p0 - shot.p0)) < 1e-10


def test_fourier_still_needs_a_reversible_hamiltonian_problem():
    problem = BreatherProblem.create(0.98, "10", N=8, h=0.3)
    with pytest.raises(ProblemError, match="needs h = 0"):
        find_breather(problem, method="fourier")


def test_the_summary_of_a_damped_breather_names_damping_drives_and_coding():
    problem = breather_problem(damping=0.0, quality_factor=50.0)
    breather = find_breather(problem)
    text = breather.summary()
    assert text.startswith("breather P,0,0 (damped)")
    assert "gamma = 0.02, Q = 50" in text and "parametric drive: delta = " in text
    assert f"T = {problem.period:.6g}" in text and "floquet_spectrum(breather).dissipation" in text
    # its far sites respond to the modulation: no phonon background to report
    assert breather.background().is_phonobreather and "phonon background" not in text
    assert "wb/Omega = 1/2" in text and "Omega = " not in text.splitlines()[0]
    shown = repr(breather)
    assert "P,0,0 damped" in shown and "gamma=0.02" in shown and "omega_d" not in shown
    html = breather._repr_html_()
    assert "branch coding" in html and "Q = 50" in html and "background" not in html
    driven = find_breather(hard_driven_problem())
    assert "additive drive: A = 0.1, omega_d = 1.3 (uniform)" in driven.summary()
    assert "parametric" not in driven.summary() and "omega_d=1.3" in repr(driven)
    hamiltonian = find_breather(BreatherProblem.create(0.98, "10", N=8))
    assert "(in)" in hamiltonian.summary() and "gamma" not in repr(hamiltonian)


def test_the_example_of_the_parametric_section_of_the_damped_guide_runs():
    text = (Path(__file__).parents[1] / "docs" / "damped.rst").read_text()
    section = text.split("Parametrically sustained breathers\n---", 1)[1]
    # the first python block of the section: its indented lines (and blank ones)
    block = re.search(r"\.\. code-block:: python\n\n((?:    .*\n|\n)+)", section)
    assert block is not None
    code = textwrap.dedent(block.group(1))
    assert 'mode="P,0,0"' in code and "is_attractor" in code
    exec(compile(code, "damped.rst", "exec"), {})  # its asserts check the verdict
