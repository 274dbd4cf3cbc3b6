"""The notebook-facing API: top-level exports, floquet_spectrum(breather), reprs."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

import floquet_breathers as fb
from floquet_breathers._repr import MAX_REPR


def test_every_export_resolves_and_is_documented():
    for name in fb.__all__:
        value = getattr(fb, name)
        if name != "__version__":
            assert value.__doc__, name
    with pytest.raises(AttributeError, match="no attribute"):
        fb.not_an_entry_point  # noqa: B018


def test_import_is_lazy():
    code = ("import sys, floquet_breathers; "
            "print(any(m.startswith('floquet_breathers.orbits') for m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.strip()
    assert out == "False"


@pytest.fixture(scope="module")
def breather():
    return fb.find_breather(fb.BreatherProblem.create(0.98, "10"))


def test_floquet_spectrum_of_a_breather_is_the_explicit_call(breather):
    direct = fb.floquet_spectrum(breather.params, breather.u0, breather.p0, 0.0,
                                 breather.period, breather.n_steps, symmetry="in",
                                 center=breather.problem.center_site)
    for spectrum in (fb.floquet_spectrum(breather), breather.spectrum()):
        np.testing.assert_array_equal(spectrum.multipliers, direct.multipliers)
        assert spectrum.stability == direct.stability == "stable"
    extended = breather.spectrum(extended=True)
    assert extended.multipliers.size == 2 * breather.params.N + 2
    with pytest.raises(TypeError, match="takes the orbit from the breather"):
        fb.floquet_spectrum(breather, breather.u0)


def test_reprs_are_short_and_informative(breather):
    spectrum = breather.spectrum()
    branch = fb.continue_in_frequency(breather.problem, 0.975)
    run = breather.trajectory(1, 8)
    for obj, words in ((breather, ["converged", "wb=0.98", "'10'"]),
                       (spectrum, ["'stable", "multipliers=32"]),
                       (branch, ["points=", "stop="]), (run, ["samples=9", "srkn14a"])):
        text = repr(obj)
        assert len(text) <= MAX_REPR and all(w in text for w in words), text
        table = obj._repr_html_()
        assert table.startswith("<table>") and table.count("<tr>") >= 4


# -- API input checks: a clear exception of the right type, naming the input ----------------
@pytest.mark.parametrize("n", [np.int64(16), np.int32(16), np.uint16(16), 16.0])
def test_lattice_size_of_any_integer_type_is_a_plain_int(n):
    params = fb.LatticeParams(N=n)
    assert params.N == 16 and type(params.N) is int
    assert params == fb.LatticeParams(N=16)


@pytest.mark.parametrize("n", [np.float64(16.5), True, "16", np.int64(2)])
def test_lattice_size_that_is_not_a_site_count_is_refused(n):
    with pytest.raises(ValueError, match="N must be an integer >= 3"):
        fb.LatticeParams(N=n)


@pytest.mark.parametrize("t_final", [np.inf, np.nan, -np.inf])
def test_integrate_to_a_non_finite_time_is_a_value_error(t_final):
    params = fb.LatticeParams(N=8)
    with pytest.raises(ValueError, match="t_final must be a finite number"):
        fb.integrate(params, np.zeros(8), np.zeros(8), t_final=t_final, dt=0.1)


def test_a_dict_as_params_is_a_type_error_saying_what_to_pass():
    fields = fb.LatticeParams(N=8).to_dict()
    with pytest.raises(TypeError, match=r"LatticeParams\.from_dict"):
        fb.integrate(fields, np.zeros(8), np.zeros(8), t_final=1.0, dt=0.1)
    with pytest.raises(TypeError, match="must be a LatticeParams"):
        fb.BreatherProblem(fields, 0.98, "10", "in", "st")
    # what the message advises works
    run = fb.integrate(fb.LatticeParams.from_dict(fields), np.zeros(8), np.zeros(8),
                       t_final=1.0, dt=0.1)
    assert run.status == "ok"


def test_breather_file_without_its_state_names_the_file(breather, tmp_path):
    import h5py

    from floquet_breathers.io import ResultFileError

    path = tmp_path / "cut.h5"
    breather.save(path)
    assert np.array_equal(fb.Breather.load(path).u0, breather.u0)
    with h5py.File(path, "a") as handle:
        del handle["u0"]
    with pytest.raises(ResultFileError, match=r"cut\.h5.*lacks 'u0'"):
        fb.Breather.load(path)


def test_first_site_outside_the_lattice_is_refused_not_wrapped():
    from floquet_breathers.orbits.problem import ProblemError

    params = fb.LatticeParams(N=12)
    inside = fb.BreatherProblem(params, 0.98, "10", "in", "st", first_site=11)
    assert inside.first_site == 11
    for site in (12, 100, -1):
        with pytest.raises(ProblemError, match="first_site must be a site 0..11"):
            fb.BreatherProblem(params, 0.98, "10", "in", "st", first_site=site)


def test_traveling_problem_needs_a_ring():
    from floquet_breathers.orbits import ProblemError, TravelingProblem

    ring = fb.LatticeParams(N=16, kappa=0.1, d2=0.0)
    assert TravelingProblem.create(1, 1, 0, params=ring, T_F=10.0).step == 1
    for ends in ("free", "fixed"):
        with pytest.raises(ProblemError, match="needs a ring"):
            TravelingProblem.create(1, 1, 0, params=ring.with_(boundary=ends), T_F=10.0)


def test_commensurate_sets_refuse_steps_beyond_the_ring():
    from floquet_breathers.orbits import ProblemError, commensurate_sets

    rows = commensurate_sets(8, 0.0, 0.1, 0.9, max_step=8)
    assert rows and all(1 <= r.step <= 8 for r in rows)
    with pytest.raises(ProblemError, match="max_step must be in 1..N = 8"):
        commensurate_sets(8, 0.0, 0.1, 0.9, max_step=10**9)


def test_describe_free_of_an_orbit_whose_null_space_was_not_analysed():
    """An orbit the search stopped with (no null-space analysis) is described, not a
    KeyError ('time shift') in every summary and JSON of `traveling`."""
    from floquet_breathers.orbits.traveling import describe_free

    assert "not analysed" in describe_free({}, 1)
    assert "isolated" in describe_free({}, 0)
    full = describe_free({"time shift": 0.9, "translation": 0.1, "explained": 1.0}, 1)
    assert "time shift 0.90" in full and "translation 0.10" in full
