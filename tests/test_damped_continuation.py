"""Continuation of damped driven orbits and the events of dissipative branches.

Physics checked: the frequency-response curve of the hard damped Duffing oscillator folds
over (an S-curve whose two turning points are the ends of the hysteresis loop, equal to
the natural-continuation fold of :func:`locate_fold`), the parametric resonance of the
driven response at Omega = 2 omega_lin starts where a multiplier passes -1 near the damped
Mathieu threshold delta = 2 gamma, the period follows the drive, and located events do not
move when the step is halved.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from floquet_breathers.continuation import ContinuationError, ContinuationOptions
from floquet_breathers.continuation.engine import continue_in_parameter
from floquet_breathers.continuation.parameter import (
    canonical_parameter,
    check_parameter,
    parameter_value,
    problem_at,
)
from floquet_breathers.model.params import LatticeParams
from floquet_breathers.orbits import BreatherProblem
from floquet_breathers.orbits.damped_seeds import (
    locate_fold,
    oscillator_responses,
    single_site_params,
)
from floquet_breathers.orbits.shooting import ShootingOptions

GAMMA = 0.05
HARD = dict(potential="phi4(beta=1.0)", d2=0.0, damping=GAMMA, drive_amplitude=0.1)
#: One time grid for every solve, so the folds of two methods are those of one map.
GRID = ShootingOptions(steps_per_period=200)


def uniform_problem(omega_d: float, **changes) -> tuple[BreatherProblem, tuple]:
    """The uniform response of a 3-site ring (every site the same single oscillator) on its
    low branch, with the oscillator's exact response as the seed."""
    fields = dict(N=3, kappa=0.01, drive_frequency=omega_d, **HARD)
    fields.update(changes)
    lattice = LatticeParams(**fields)
    problem = BreatherProblem.create(omega_d, "1", mode="L,L,L", params=lattice)
    low = oscillator_responses(single_site_params(lattice), omega_d, GRID)[0]
    return problem, (np.full(3, low.u0), np.full(3, low.p0))


def s_curve(step: float):
    problem, seed = uniform_problem(1.0)
    options = ContinuationOptions(step=step, predictor="arclength", shooting=GRID)
    return continue_in_parameter(problem, "omega_d", 1.8, options, seed=seed)


@pytest.fixture(scope="module")
def curve():
    return s_curve(0.1)


# -- what may vary -------------------------------------------------------------------------
def test_damped_parameters_their_aliases_and_refusals():
    problem, _ = uniform_problem(1.3)
    assert canonical_parameter("omega_d") == "drive_frequency"
    for name in ("omega_d", "A", "gamma", "kappa", "wb"):
        check_parameter(name, problem)
    with pytest.raises(ContinuationError, match="no parametric modulation"):
        check_parameter("Omega", problem)
    hamiltonian = BreatherProblem.create(0.9, "10", N=8)
    with pytest.raises(ContinuationError, match="damped or driven"):
        check_parameter("drive_frequency", hamiltonian)
    per_site = problem.with_(damping=(0.05, 0.06, 0.05))
    with pytest.raises(ContinuationError, match="per site"):
        check_parameter("gamma", per_site)


def test_the_period_follows_the_drive_and_gamma_replaces_a_quality_factor():
    problem, _ = uniform_problem(1.3)
    moved = problem_at(problem, "omega_d", 1.45)
    assert moved.wb == pytest.approx(1.45, rel=1e-15)
    assert moved.period == pytest.approx(2 * math.pi / 1.45, rel=1e-15)
    # with the parametric modulation on, the drive keeps its number of periods in T
    both = BreatherProblem.create(2.0, "1", mode="L,L,L", params=LatticeParams(
        N=3, kappa=0.01, potential="phi4(beta=1.0)", delta=0.05, damping=GAMMA,
        drive_amplitude=0.05, drive_frequency=2.0))
    scaled = problem_at(both, "Omega", 2.2)
    assert scaled.params.drive_frequency == pytest.approx(2.2, rel=1e-15)
    assert scaled.period == pytest.approx(2 * math.pi / 2.2, rel=1e-15)
    by_q = problem.with_(damping=0.0, quality_factor=20.0)
    gamma = parameter_value(by_q, "gamma")
    assert gamma == pytest.approx(by_q.params.linear_frequency / 20.0)
    assert problem_at(by_q, "gamma", 0.07).params.gamma[0] == pytest.approx(0.07)


# -- the frequency-response curve ----------------------------------------------------------
def test_the_response_curve_folds_over_and_its_folds_are_locate_folds(curve):
    assert curve.stop_code == "end"
    folds = sorted(e.value for e in curve.events if e.type == "fold")
    assert len(folds) == 2
    # the branch goes up on H, back on M (unstable), up again on L: an S-curve
    classes = [run["stability"] for run in curve.stability_runs()]
    assert classes == ["stable", "real instability", "stable"]
    lattice = LatticeParams(N=3, kappa=0.0, drive_frequency=1.3, **HARD)
    upper = locate_fold(lattice, 1.3, 1.8, "H", tol=1e-10, options=GRID)
    lower = locate_fold(lattice, 1.3, 1.0, "L", tol=1e-10, options=GRID)
    assert abs(folds[1] - upper) < 1e-8
    assert abs(folds[0] - lower) < 1e-8
    for event in curve.events:
        if event.type == "fold":  # a multiplier at +1 there
            assert float(np.min(np.abs(event.multipliers - 1.0))) < 1e-3
    # the middle branch loses the attractor at the upper fold and regains it at the lower
    attractor = [e for e in curve.events if e.type == "attractor"]
    assert abs(attractor[0].value - folds[1]) < 1e-8


def test_the_high_branch_amplitude_grows_to_the_fold(curve):
    top = int(np.argmax([np.max(np.hypot(p.u0, p.p0 / p.wb)) for p in curve.points]))
    fold = max(e.value for e in curve.events if e.type == "fold")
    assert abs(curve.points[top].value - fold) < 0.05
    # the response period is the drive's at every point
    for p in curve.points:
        assert p.period == pytest.approx(2 * math.pi / p.value, rel=1e-14)


@pytest.mark.slow
def test_events_of_the_response_curve_are_stable_under_step_halving(curve):
    finer = s_curve(0.05)
    for kind in ("fold", "attractor"):
        coarse = sorted(e.value for e in curve.events if e.type == kind)
        fine = sorted(e.value for e in finer.events if e.type == kind)
        assert len(coarse) == len(fine)
        assert np.max(np.abs(np.subtract(coarse, fine))) < 1e-8


# -- period doubling: the parametric resonance of the driven response -----------------------
def parametric_branch(step: float = 0.02):
    lattice = LatticeParams(N=3, kappa=0.01, potential="phi4(beta=1.0)", delta=0.02,
                            damping=GAMMA, drive_amplitude=0.05, drive_frequency=2.0)
    problem = BreatherProblem.create(2.0, "1", mode="L,L,L", params=lattice)
    options = ContinuationOptions(step=step, predictor="arclength",
                                  shooting=ShootingOptions(steps_per_period=100))
    return continue_in_parameter(problem, "delta", 0.3, options,
                                 seed=(np.zeros(3), np.zeros(3)))


def test_period_doubling_of_the_driven_response_at_the_mathieu_threshold():
    branch = parametric_branch()
    doubling = [e for e in branch.events if e.type == "period-doubling"]
    assert doubling, branch.summary()
    first = doubling[0]
    # the damped Mathieu tongue at Omega = 2 omega_lin: delta = 2 gamma to first order
    assert abs(first.value - 2 * GAMMA) < 0.1 * 2 * GAMMA
    assert float(np.min(np.abs(first.multipliers + 1.0))) < 1e-8
    assert "period-doubling instability" in branch.stability
    # the Hamiltonian kinds are not looked for on a damped branch
    assert not {e.type for e in branch.events} & {"krein-collision", "band-entry"}


@pytest.mark.slow
def test_period_doubling_is_stable_under_step_halving():
    coarse = [e.value for e in parametric_branch(0.02).events if e.type == "period-doubling"]
    fine = [e.value for e in parametric_branch(0.01).events if e.type == "period-doubling"]
    assert len(coarse) == len(fine) > 0
    assert np.max(np.abs(np.subtract(coarse, fine))) < 1e-8


# -- the continue command ----------------------------------------------------------------------
UNIFORM_FLAGS = ("--N", "3", "--kappa", "0.01", "--potential", "phi4(beta=1.0)", "--d2", "0",
                 "--damping", str(GAMMA), "--drive-amplitude", "0.1", "--code", "H,H,H")


def run(capsys, *argv: str) -> tuple[int, str, str]:
    from floquet_breathers.cli.main import main

    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_continue_command_follows_the_high_branch_round_its_fold(capsys, tmp_path):
    import floquet_breathers as fb

    out = tmp_path / "branch.h5"
    code, stdout, err = run(capsys, "continue", *UNIFORM_FLAGS, "--drive-frequency", "1.3",
                            "--vary", "omega_d", "--wb-stop", "1.7", "--step", "0.1",
                            "--quiet", "--json", "--out", str(out))
    assert code == 0, err
    report = json.loads(stdout)
    assert report["parameter"] == "drive_frequency"
    assert "fold" in [e["type"] for e in report["events"]]
    branch = fb.load(out)
    assert branch.parameter == "drive_frequency" and branch.form == "full"
    xr = pytest.importorskip("xarray")
    with xr.open_dataset(out) as ds:
        assert "drive_frequency" in ds.coords and ds.sizes["point"] == len(branch)


@pytest.mark.parametrize("flags, words", [
    (("--N", "3", "--vary", "gamma", "--wb-stop", "0.1"), "--vary damping"),
    ((*UNIFORM_FLAGS, "--drive-frequency", "1.3", "--vary", "Omega", "--wb-stop", "2"),
     "no parametric modulation"),
    ((*UNIFORM_FLAGS, "--drive-frequency", "1.3", "--vary", "omega_d", "--wb-stop", "-1"),
     "--wb-stop -1"),
])
def test_continue_command_refuses_bad_damped_input(capsys, tmp_path, flags, words):
    out = tmp_path / "branch.h5"
    code, stdout, err = run(capsys, "continue", *flags, "--out", str(out))
    lines = err.strip().splitlines()
    assert code == 2 and len(lines) == 1 and words in lines[0], err
    assert not out.exists() and stdout == ""


# -- frequency-response curves -----------------------------------------------------------------
def response_of(codes: tuple[str, ...]):
    from floquet_breathers.continuation.response import response_curves

    lattice = LatticeParams(N=3, kappa=0.01, drive_frequency=1.0, **HARD)
    options = ContinuationOptions(step=0.1, predictor="arclength", shooting=GRID)
    return response_curves(lattice, 1.0, 1.8, codes, options)


@pytest.fixture(scope="module")
def uniform_response():
    return response_of(())


@pytest.mark.slow
def test_response_has_the_s_curve_and_a_breather_inside_its_bistable_range():
    uniform, breather = response_of(("H",)).branches
    assert uniform.label == "uniform L" and breather.label == "breather H"
    folds = sorted(e["value"] for e in uniform.events if e["type"] == "fold")
    assert len(folds) == 2
    # every uniform point is the single oscillator's: the amplitude at 1.8 is the low
    # branch's, the top of the curve is at the upper fold
    top = int(np.argmax(uniform.amplitude))
    assert abs(uniform.values[top] - folds[1]) < 0.05
    assert uniform.stable[0] and uniform.stable[-1] and not uniform.stable.all()
    # the breather's high site exists only inside the oscillator's bistable range
    assert breather.values.size > 3
    assert folds[0] - 0.02 < breather.values.min() and breather.values.max() < folds[1] + 0.02
    assert breather.stable.any()


def test_response_file_loads_and_reads_as_xarray(uniform_response, tmp_path):
    response = uniform_response
    import floquet_breathers as fb

    path = response.save(tmp_path / "response.h5")
    back = fb.load(path)
    assert [b.label for b in back.branches] == [b.label for b in response.branches]
    for a, b in zip(back.branches, response.branches, strict=True):
        np.testing.assert_array_equal(a.values, b.values)
        np.testing.assert_array_equal(a.stable, b.stable)
        assert [e["type"] for e in a.events] == [e["type"] for e in b.events]
    xr = pytest.importorskip("xarray")
    with xr.open_dataset(path) as ds:
        assert "drive_frequency" in ds.coords
        assert ds.sizes["point"] == sum(b.values.size for b in response.branches)


def test_response_plot_draws_stable_solid_and_unstable_dashed(uniform_response):
    response = uniform_response
    from floquet_breathers.plotting.response import plot_response

    fig = plot_response(response)
    styles = {line.get_linestyle() for line in fig.axes[0].lines if line.get_xdata().size > 1}
    assert {"-", "--"} <= styles
    shaded = plot_response(response, tongue=lambda params, w: w > 1.6)
    assert shaded.axes[0].collections  # the tongue hook shades the zero state's tongue


def test_response_command_writes_the_curves(capsys, tmp_path):
    out, plot = tmp_path / "r.h5", tmp_path / "r.png"
    code, stdout, err = run(capsys, "response", *UNIFORM_FLAGS[:-2], "--from", "1.0", "--to",
                            "1.8", "--step", "0.1", "--no-breathers", "--out", str(out),
                            "--plot", str(plot), "--json", "--quiet")
    assert code == 0, err
    report = json.loads(stdout)
    assert [b["label"] for b in report["branches"]] == ["uniform L"]
    assert out.exists() and plot.exists()


@pytest.mark.parametrize("flags, words", [
    (("--from", "1", "--to", "2", "--drive-amplitude", "0.1"), "--damping must be > 0"),
    (("--from", "1", "--to", "2", "--damping", "0.05"), "--drive-amplitude must be != 0"),
    (("--from", "2", "--to", "1", "--damping", "0.05", "--drive-amplitude", "0.1"),
     "--from 2 must be below --to 1"),
    (("--from", "1", "--to", "2", "--damping", "0.05", "--drive-amplitude", "0.1",
      "--code", "H,Q"), "--code H,Q"),
    (("--from", "1", "--to", "2", "--damping", "0.05", "--drive-amplitude", "0.1",
      "--drive-frequency", "1"), "--drive-frequency: the drive frequency is what"),
    (("--from", "1", "--to", "2", "--damping", "0.05", "--drive-amplitude", "0.1",
      "--code", "H,H,H,H"), "--code H,H,H,H"),
])
def test_response_command_refuses_bad_input_before_computing(capsys, tmp_path, flags, words):
    out = tmp_path / "r.h5"
    code, stdout, err = run(capsys, "response", "--N", "3", *flags, "--out", str(out))
    lines = err.strip().splitlines()
    assert code == 2 and len(lines) == 1 and words in lines[0], err
    assert not out.exists() and stdout == ""


# -- branch switching at period doubling, two-parameter folds ----------------------------------
def test_switching_at_period_doubling_gives_the_period_two_response():
    from floquet_breathers.continuation.switching import switch_branch

    branch = parametric_branch()
    index = next(i for i, e in enumerate(branch.events) if e.type == "period-doubling")
    event = branch.events[index]
    new = switch_branch(branch, index, 0.05)  # the offset grows until the first step holds
    assert len(new) > 2, new.summary()
    assert new.problem.ratio.periods == 2
    assert new.problem.period == pytest.approx(2 * branch.problem.period)
    # the new family starts at the event and is 2T- but not T-periodic
    assert abs(new.points[0].value - event.value) < 1e-5
    widest = int(np.argmax([np.max(np.abs(p.u0)) for p in new.points]))
    u = new.breather(widest).trajectory(1).u
    half = (u.shape[0] - 1) // 2
    assert np.max(np.abs(u[-1] - u[0])) < 1e-10
    assert np.max(np.abs(u[half] - u[0])) > 0.1 * np.max(np.abs(u[0]))
    # the doubled orbit's multipliers are those of a damped 2T map: det M = exp(-N gamma 2T)
    lam = new.points[-1].multipliers
    assert abs(np.prod(lam).real - math.exp(-3 * GAMMA * new.problem.period)) < 1e-9


def test_the_fold_curve_in_omega_d_and_a_matches_locate_fold(curve):
    from floquet_breathers.continuation.two_parameter import continue_event

    upper = max((i for i, e in enumerate(curve.events) if e.type == "fold"),
                key=lambda i: curve.events[i].value)
    folds = continue_event(curve, upper, "A", stop=0.12, step=0.01)
    assert folds.second == "drive_amplitude" and len(folds) == 3
    # a harder drive moves the end of the bistable range up (the resonance bends further)
    assert np.all(np.diff(folds.values) > 0)
    amplitude, value = folds.second_values[-1], folds.values[-1]
    lattice = LatticeParams(N=3, kappa=0.0, drive_frequency=1.3,
                            **{**HARD, "drive_amplitude": amplitude})
    assert abs(value - locate_fold(lattice, 1.3, 1.9, "H", tol=1e-10, options=GRID)) < 1e-7


# -- the census of a damped spectrum, the guide's examples --------------------------------------
def test_the_dissipative_census_counts_multipliers_beyond_the_unit_circle():
    from types import SimpleNamespace

    from floquet_breathers.continuation.dissipative_census import (
        attractor_count,
        beyond,
        count_beyond,
    )
    from floquet_breathers.orbits.protocol import OrbitContext

    damped = OrbitContext(LatticeParams(N=3, damping=GAMMA), "srkn14a")
    pair = 1.05 * np.exp(0.7j)
    lam = np.array([pair, np.conj(pair), -1.2, 1.1, 0.3, -0.5])
    point = SimpleNamespace(multipliers=lam, context=damped)
    assert count_beyond(point, "neimark-sacker", 1e-9) == 1
    assert count_beyond(point, "period-doubling", 1e-9) == 1
    assert count_beyond(point, "real", 1e-9) == 1
    assert attractor_count(point, 1e-9) == 0
    np.testing.assert_allclose(beyond(lam, "neimark-sacker"), [0.05])
    np.testing.assert_allclose(beyond(lam, "period-doubling"), [0.2, -0.5, -1.3, -2.1])
    inside = SimpleNamespace(multipliers=0.5 * lam, context=damped)
    assert count_beyond(inside, "neimark-sacker", 1e-9) == 0 and attractor_count(inside, 1e-9)
    # a Hamiltonian point is the mu census's: these kinds do not apply
    hamiltonian = SimpleNamespace(multipliers=lam, context=OrbitContext(LatticeParams(N=3),
                                                                        "srkn14a"))
    assert count_beyond(hamiltonian, "real", 1e-9) is None


def guide_example(section: str) -> str:
    from pathlib import Path

    text = (Path(__file__).parents[1] / "docs" / "damped.rst").read_text()
    lines = text.split(section, 1)[1].split(".. code-block:: python", 1)[1].splitlines()[1:]
    body = []
    for line in lines:
        if line.strip() and not line.startswith("    "):
            break
        body.append(line[4:])
    return "\n".join(body)


def test_the_continuation_example_of_the_damped_guide_runs():
    code = guide_example("Continuation and events\n")
    assert "continue_event" in code and "assert" in code
    exec(compile(code, "damped.rst", "exec"), {})


@pytest.mark.slow
def test_the_response_example_of_the_damped_guide_runs():
    code = guide_example("Frequency-response curves\n")
    assert "response_curves" in code
    scope: dict = {}
    exec(compile(code, "damped.rst", "exec"), scope)
    assert [b.label for b in scope["curve"].branches] == ["uniform L", "breather H"]


def test_continue_command_switches_at_a_damped_period_doubling(capsys, tmp_path):
    source, new = tmp_path / "t.h5", tmp_path / "2t.h5"
    flags = ("--N", "3", "--kappa", "0.01", "--potential", "phi4(beta=1.0)", "--delta",
             "0.02", "--damping", str(GAMMA), "--drive-amplitude", "0.05",
             "--drive-frequency", "2.0", "--wb", "2.0", "--code", "L,L,L")
    code, _, err = run(capsys, "continue", *flags, "--vary", "delta", "--wb-stop", "0.3",
                       "--step", "0.02", "--dt-max", "0.0314", "--quiet", "--out", str(source))
    assert code == 0, err
    import floquet_breathers as fb

    index = [e.type for e in fb.load(source).events].index("period-doubling")
    code, stdout, err = run(capsys, "continue", "--from-event", f"{source}:{index}",
                            "--wb-stop", "0.05", "--quiet", "--json", "--out", str(new))
    assert code == 0, err
    report = json.loads(stdout)
    assert report["points"] > 2 and report["ratio"] == "1x2"
