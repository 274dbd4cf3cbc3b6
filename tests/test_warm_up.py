"""The kernel warm-up compiles the signatures real runs use: a run after it compiles
nothing more."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from floquet_breathers.integrators import integrate, kernels
from floquet_breathers.integrators.lattice_model import sampled_local_energies
from floquet_breathers.integrators.warm_up import GROUPS, warm_up
from floquet_breathers.model import LatticeParams


def test_a_run_after_the_serial_warm_up_compiles_no_new_signature():
    warm_up()
    compiled = {name: len(getattr(kernels, name).signatures)
                for name in ("evolve_tangent", "sample_energies", "replay_tangent",
                             "record_curvatures")}
    assert all(compiled.values()), compiled
    params = LatticeParams(N=7, kappa=0.2, d2=0.05, Omega=0.3, h=0.4)
    run = integrate(params, np.linspace(-0.3, 0.4, 7), np.zeros(7), 5.0, 0.05)
    sampled_local_energies(params, run.times, run.u, run.p)
    assert {name: len(getattr(kernels, name).signatures) for name in compiled} == compiled


def test_an_unknown_group_is_refused_before_compiling():
    with pytest.raises(ValueError, match="unknown kernel group.*use " + ", ".join(GROUPS)):
        warm_up(["state", "states"])
    done = subprocess.run([sys.executable, "-m", "floquet_breathers.integrators.warm_up",
                           "states"], capture_output=True, text=True, timeout=120)
    assert done.returncode == 2 and done.stderr.startswith("error: unknown kernel group")
