"""continue --spectrum-method krylov along a short branch of a breather in N = 100 sites
gives the stability classes of the dense path; krylov with events is refused.

N = 100 (200 multipliers) keeps the Krylov path what it is at large N, a few dominant
multipliers of a much larger monodromy, at a quarter of the dense cost of N = 200: a
Krylov step that missed the largest multiplier or mis-classed a point still fails."""

from __future__ import annotations

import json

import pytest

from floquet_breathers.cli.main import main

ARGS = ["continue", "--N", "100", "--ratio", "10", "--wb-start", "0.98", "--wb-stop", "0.975",
        "--step", "0.0025", "--no-events", "--json", "--no-progress", "--quiet"]


@pytest.mark.slow
def test_krylov_branch_has_the_dense_classes(capsys):
    classes = {}
    for method in ("dense", "krylov"):
        assert main([*ARGS, "--spectrum-method", method]) == 0
        summary = json.loads(capsys.readouterr().out)
        classes[method] = (summary["values"], summary["stability"], summary["max_abs"])
    assert classes["krylov"][0] == classes["dense"][0]
    assert classes["krylov"][1] == classes["dense"][1]
    assert classes["krylov"][2] == pytest.approx(classes["dense"][2], abs=1e-6)
