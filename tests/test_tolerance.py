"""The step from a tolerance: runs meet it on two models at three tolerances, and the
chosen step follows the order of the scheme."""

from __future__ import annotations

import json

import numpy as np
import pytest

from floquet_breathers.cli.main import main
from floquet_breathers.integrators import get_scheme, integrate
from floquet_breathers.integrators.tolerance import dt_for_tolerance
from floquet_breathers.model import LatticeParams

MODELS = {
    "cantilever": {"kappa": 0.1},
    "linear": {"kappa": 0.1, "delta": 0.05, "potential": "linear"},
}
TOLERANCES = {"srkn14a": (1e-8, 1e-10, 1e-12), "forest-ruth": (1e-6, 1e-8, 1e-10),
              "leapfrog": (1e-4, 1e-5, 1e-6)}


def _problem(model):
    params = LatticeParams(N=32, Omega=0.098, h=2 * np.pi / 32, **MODELS[model])
    rng = np.random.default_rng(0)
    return params, rng.uniform(-0.5, 0.5, 32), np.zeros(32)


@pytest.mark.parametrize("model", sorted(MODELS))
@pytest.mark.parametrize("scheme", ["srkn14a", "forest-ruth", "leapfrog"])
def test_runs_meet_the_tolerance_and_the_step_follows_the_order(model, scheme):
    params, u0, p0 = _problem(model)
    duration = 600.0
    steps = []
    for tol in TOLERANCES[scheme]:
        choice = dt_for_tolerance(params, u0, p0, tol, duration=duration, scheme=scheme)
        assert not choice.limited  # the tolerance, not the stability limit, sets dt here
        run = integrate(params, u0, p0, duration, choice.dt, scheme=scheme, sample_every=4)
        assert run.max_relative_k_error <= tol, (tol, choice)
        # and it is no more cautious than a factor 20 in K error
        assert run.max_relative_k_error > tol / 20, (tol, choice)
        steps.append(choice.dt)
    order = get_scheme(scheme).order
    tols = TOLERANCES[scheme]
    for i in range(len(tols) - 1):
        expected = (tols[i] / tols[i + 1]) ** (1.0 / order)
        assert steps[i] / steps[i + 1] == pytest.approx(expected, rel=0.3), (steps, expected)


def test_a_tolerance_beyond_the_step_limit_is_refused_with_the_estimate():
    params, u0, p0 = _problem("linear")
    with pytest.raises(ValueError, match="higher-order scheme srkn14a"):
        dt_for_tolerance(params, u0, p0, 1e-12, duration=1e5, scheme="leapfrog")
    # with the highest-order scheme already, the fix does not name it again
    with pytest.raises(ValueError, match="plan: use a larger tolerance") as refused:
        dt_for_tolerance(params, u0, p0, 1e-12, duration=1e30, scheme="srkn14a")
    assert "higher-order" not in str(refused.value)


def test_the_command_reports_the_choice_and_warns_when_missed(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(["simulate", "--N", "32", "--kappa", "0.1", "--t-final", "200", "--tol",
                 "1e-9", "--json"]) == 0
    captured = capsys.readouterr()
    summary = json.loads(captured.out)
    assert summary["tol"] == 1e-9 and summary["max_relative_K_error"] <= 1e-9
    # the chosen step, shortened to a whole fraction of the default sampling time 1
    assert summary["dt"] <= summary["dt_choice"]["dt"] < 2 * summary["dt"]
    assert (1 / summary["dt"]) == pytest.approx(round(1 / summary["dt"]))
    assert "--tol 1e-09: dt = " in captured.err and "warning" not in captured.err
    assert main(["simulate", "--N", "32", "--t-final", "20", "--dt", "0.1", "--tol", "1e-9",
                 "--quiet"]) == 2
    assert "--dt and --tol both given" in capsys.readouterr().err


def test_a_missed_tolerance_is_a_warning(capsys):
    import argparse

    from floquet_breathers.cli.streaming import report_tolerance
    from floquet_breathers.integrators.tolerance import StepChoice

    summary = {"max_relative_K_error": 3e-9, "dt": 0.4, "status": "ok"}
    report_tolerance(argparse.Namespace(tol=None), summary,
                     StepChoice(0.4, 1e-9, 6, 3.0, 100.0, [(0.4, 2e-10)]))
    err = capsys.readouterr().err
    assert err.startswith("warning: the relative K error 3.00e-09 of the run missed --tol 1e-09")
    assert summary["tol"] == 1e-9
