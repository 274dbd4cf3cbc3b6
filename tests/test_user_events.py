"""Events as data: your own event kinds along a branch.

* a level of the energy is located where the energy of breathers solved directly (Newton
  at fixed wb, then Brent on wb - independent of the continuation's locator) reaches it,
  to 1e-10 in wb;
* a terminal event ends the branch at the point past it, and the event is kept in the
  saved file;
* a kind that needs no spectrum makes no spectrum be computed to locate it;
* names, aliases and bad kinds are checked when the options are made;
* ``continue --stop-at energy=E`` ends the branch there (in ``--json`` and the file), and
  bad values are refused in one line before any computing.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
import scipy.optimize

import floquet_breathers as fb
from floquet_breathers.cli.main import main
from floquet_breathers.continuation import (
    Branch,
    ContinuationError,
    ContinuationOptions,
    continue_in_parameter,
    family,
)
from floquet_breathers.continuation.event_kinds import BUILTIN_NAMES, ValueEvent, level
from floquet_breathers.model.energy import hamiltonian
from floquet_breathers.orbits import newton_shooting

START, STOP, STEP = 0.965, 0.975, 0.005


def problem() -> fb.BreatherProblem:
    return fb.BreatherProblem.create(START, "1/2", "in", N=8)


def energy_of(p: fb.BreatherProblem, u0: np.ndarray, p0: np.ndarray) -> float:
    return float(hamiltonian(p.params, u0, p0, 0.0))


@pytest.fixture(scope="module")
def plain() -> Branch:
    """Three points, no events, no spectra: where the energy levels are picked."""
    return continue_in_parameter(problem(), "wb", STOP, ContinuationOptions(
        step=STEP, events=False, spectrum=False))


def _direct_energy(branch: Branch, wb: float) -> float:
    """The energy of the breather solved by Newton at ``wb`` from the nearest point."""
    near = min(branch.points, key=lambda q: abs(q.value - wb))
    at = branch.problem_at(0).with_(wb=wb)
    found = newton_shooting(at, near.u0, near.p0, form=branch.form)
    assert found.status.converged
    return energy_of(at, found.u0, found.p0)


def test_energy_level_is_located_to_1e10_against_direct_solves(plain):
    energies = [energy_of(plain.problem_at(i), q.u0, q.p0) for i, q in enumerate(plain.points)]
    assert len(energies) == 3 and energies[0] > energies[1] > energies[2]
    target = 0.5 * (energies[1] + energies[2])
    branch = continue_in_parameter(problem(), "wb", STOP, ContinuationOptions(
        step=STEP, events=(level("energy", target),), spectrum=False, event_tol=1e-12))
    found = [e for e in branch.events if e.type == f"energy={target:g}"]
    assert len(found) == 1
    event = found[0]
    assert plain.values[1] < event.value < plain.values[2]
    root = scipy.optimize.brentq(lambda w: _direct_energy(plain, w) - target,
                                 plain.values[1], plain.values[2], xtol=1e-14)
    assert abs(event.value - root) < 1e-10, (event.value, root)
    # the located orbit is the breather there and has the energy asked for
    assert abs(energy_of(branch.problem_at(0).with_(wb=event.value), event.u0, event.p0)
               - target) < 1e-8
    assert branch.stop_code == "end"  # not terminal: the branch goes on


def test_terminal_event_ends_the_branch_and_is_saved(plain, tmp_path):
    energies = [energy_of(plain.problem_at(i), q.u0, q.p0) for i, q in enumerate(plain.points)]
    target = 0.5 * (energies[0] + energies[1])
    stop = level("energy", target, terminal=True, name="energy-stop")
    path = tmp_path / "branch.h5"
    branch = continue_in_parameter(problem(), "wb", STOP, ContinuationOptions(
        step=STEP, events=("fold", stop), spectrum=False), path=path)
    assert branch.stop_code == "event"
    assert "energy-stop" in branch.stop_reason
    # the branch ends at the point past the event, short of the requested end
    assert len(branch) == 2 and branch.values.max() < STOP
    event = next(e for e in branch.events if e.type == "energy-stop")
    assert branch.values[0] < event.value < branch.values[1]
    loaded = Branch.load(path)
    assert [e.type for e in loaded.events] == ["energy-stop"]
    assert loaded.events[0].value == pytest.approx(event.value, abs=1e-15)
    assert loaded.stop_code == "event"
    assert branch.to_dict()["events"][0]["type"] == "energy-stop"
    # the built-in kind names are kept in the file, your own kind's name for the record
    assert loaded.options.events == ("fold",)
    assert branch.options.to_dict()["user_events"] == ["energy-stop"]


def test_terminal_event_ends_an_arclength_branch(plain):
    energies = [energy_of(plain.problem_at(i), q.u0, q.p0) for i, q in enumerate(plain.points)]
    target = 0.5 * (energies[1] + energies[2])
    branch = continue_in_parameter(problem(), "wb", STOP + 0.01, ContinuationOptions(
        step=STEP, predictor="arclength", spectrum=False,
        events=(level("energy", target, terminal=True),), event_tol=1e-12))
    assert branch.stop_code == "event"
    event = branch.events[-1]
    assert event.type == f"energy={target:g}"
    assert branch.values[-2] < event.value < branch.values[-1] < STOP + 0.01
    at = branch.problem_at(0).with_(wb=event.value)
    assert abs(energy_of(at, event.u0, event.p0) - target) < 1e-8


def test_a_kind_without_spectrum_computes_no_spectrum(plain, monkeypatch):
    calls = []
    original = family.point_spectrum

    def counted(*args, **kwargs):
        calls.append(1)
        return original(*args, **kwargs)

    monkeypatch.setattr(family, "point_spectrum", counted)
    amplitudes = [float(np.max(np.abs(q.u0))) for q in plain.points]
    target = 0.5 * (amplitudes[1] + amplitudes[2])
    branch = continue_in_parameter(problem(), "wb", STOP, ContinuationOptions(
        step=STEP, events=(level("max_u", target),)))
    assert [e.type for e in branch.events] == [f"max_u={target:g}"]
    assert len(calls) == len(branch)  # one per point, none to locate the event
    # a test that reads the spectrum gets it computed (here: no spectra at the points)
    calls.clear()
    needy = ValueEvent("max-u-or-lambda", lambda q: q.max_u - target + 0.0 * q.max_abs,
                       needs_spectrum=True)
    other = continue_in_parameter(problem(), "wb", STOP, ContinuationOptions(
        step=STEP, events=(needy,), spectrum=False))
    assert calls
    assert [e.type for e in other.events] == ["max-u-or-lambda"]
    assert abs(other.events[0].value - branch.events[0].value) < 1e-8


def test_direction_filters_the_sign_change(plain):
    energies = [energy_of(plain.problem_at(i), q.u0, q.p0) for i, q in enumerate(plain.points)]
    target = 0.5 * (energies[1] + energies[2])
    rising = level("energy", target, direction=+1)  # the energy falls along this branch
    branch = continue_in_parameter(problem(), "wb", STOP, ContinuationOptions(
        step=STEP, events=(rising,), spectrum=False))
    assert not branch.events


def test_event_names_and_bad_kinds_are_checked_up_front():
    assert ContinuationOptions().events == BUILTIN_NAMES
    assert ContinuationOptions(events=False).events == ()
    assert ContinuationOptions(events=("restabilization", "krein-collision")).events == (
        "krein",)
    with pytest.raises(ContinuationError, match="unknown event kind 'folds'"):
        ContinuationOptions(events=("folds",))
    with pytest.raises(ValueError, match="built-in"):
        ValueEvent("fold", lambda q: 0.0)
    with pytest.raises(ContinuationError, match="share a name"):
        ContinuationOptions(events=(level("energy", 1.0), level("max_u", 1.0, name="energy=1")))
    with pytest.raises(ValueError, match="unknown level quantity"):
        level("enrgy", 1.0)
    # a kind that needs no spectrum goes with the Krylov method; built-in spectral ones not
    cheap = ContinuationOptions(events=(level("energy", 1.0), "fold"), spectrum_method="krylov")
    assert not cheap.spectral_events and family.spectrum_method_of(cheap) == "krylov"
    assert family.spectrum_method_of(ContinuationOptions(events=(level("max_abs", 1.0),))) == (
        "dense")
    with pytest.raises(ContinuationError, match="krylov"):
        ContinuationOptions(events=("real",), spectrum_method="krylov")


def test_cli_stop_at_ends_the_branch_at_the_energy(plain, tmp_path, capsys):
    energies = [energy_of(plain.problem_at(i), q.u0, q.p0) for i, q in enumerate(plain.points)]
    target = 0.5 * (energies[0] + energies[1])
    out = tmp_path / "branch.h5"
    argv = ["continue", "--N", "8", "--ratio", "1/2", "--family", "in", "--wb-start",
            str(START), "--wb-stop", str(STOP), "--step", str(STEP), "--no-spectrum",
            "--stop-at", f"energy={target!r}", "--out", str(out), "--json"]
    assert main(argv) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["ends"][0]["code"] == "event"
    stops = [e for e in data["events"] if e["type"] == f"energy={target:g}"]
    assert len(stops) == 1 and plain.values[0] < stops[0]["value"] < plain.values[1]
    assert [e.type for e in Branch.load(out).events] == [stops[0]["type"]]


def test_cli_stop_at_refuses_bad_input_before_computing(tmp_path, capsys):
    out = tmp_path / "branch.h5"
    for bad in ("energy", "enrgy=1", "energy=abc", "max_abs=1.1"):
        argv = ["continue", "--N", "8", "--ratio", "1/2", "--wb-stop", "0.97", "--no-spectrum",
                "--stop-at", bad, "--out", str(out)]
        assert main(argv) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and "--stop-at" in err[0], err
        assert not out.exists()


@pytest.mark.slow
def test_built_in_kinds_by_name_give_the_events_of_all_built_ins():
    every = continue_in_parameter(problem(), "wb", STOP, ContinuationOptions(step=STEP))
    krein = [e for e in every.events if e.type in ("krein-collision", "restabilization")]
    assert krein  # the oscillatory instability starts in this range
    only = continue_in_parameter(problem(), "wb", STOP, ContinuationOptions(
        step=STEP, events=("krein-collision", "fold")))
    assert only.options.events == ("krein", "fold")
    np.testing.assert_array_equal(only.values, every.values)
    assert [e.type for e in only.events] == [e.type for e in krein]
    np.testing.assert_allclose([e.value for e in only.events], [e.value for e in krein],
                               rtol=0, atol=1e-13)
    # a user event beside them changes none of them
    with_user = continue_in_parameter(problem(), "wb", STOP, ContinuationOptions(
        step=STEP, events=(*BUILTIN_NAMES, level("max_u", 1e3))))
    assert [(e.type, e.value) for e in with_user.events] == [
        (e.type, e.value) for e in every.events]
