"""Matrix-free (Krylov) Floquet multipliers against the dense monodromy; the replayed
tangent map against the integrated one."""

from __future__ import annotations

import numpy as np
import pytest

from floquet_breathers.integrators import propagate_tangent, record_orbit
from floquet_breathers.model import LatticeParams
from floquet_breathers.orbits import BreatherProblem, find_breather
from floquet_breathers.stability import floquet_spectrum


def _breather(ratio: str, n: int):
    breather = find_breather(BreatherProblem.create(0.98, ratio, family="in", N=n))
    assert breather.converged
    return breather


def _compare(breather, symmetry=None):
    args = (breather.params, breather.u0, breather.p0, 0.0, breather.period, breather.n_steps)
    dense = floquet_spectrum(*args, scheme=breather.scheme, method="dense")
    krylov = floquet_spectrum(*args, scheme=breather.scheme, method="krylov",
                              symmetry=symmetry)
    assert krylov.stability == dense.stability
    # |lambda| to 1e-10 or to the dense path's own resolution of that multiplier
    top = int(np.argmax(np.abs(dense.multipliers)))
    assert abs(krylov.max_abs - dense.max_abs) <= max(1e-10, dense.thresholds[top])
    assert krylov.multipliers.size >= 20 and krylov.monodromy.size == 0
    for lam, own in zip(krylov.multipliers, krylov.thresholds, strict=True):
        i = int(np.argmin(np.abs(dense.multipliers - lam)))
        # equal to 1e-10, or within what the dense path itself resolves (the near-+1 pair)
        assert abs(dense.multipliers[i] - lam) <= max(1e-10, dense.thresholds[i]), lam
        assert own < 1e-3
    # the largest moduli are the dense path's largest moduli
    order = np.argsort(np.abs(dense.multipliers))[-5:]
    found = np.sort(np.abs(krylov.multipliers))[-5:]
    assert np.all(np.abs(found - np.abs(dense.multipliers[order]))
                  <= np.maximum(1e-10, dense.thresholds[order]))
    return dense, krylov


@pytest.mark.slow
@pytest.mark.parametrize("symmetry", [None, "in"])
@pytest.mark.parametrize("ratio, stability", [("10", "stable"), ("1", "real instability")])
def test_krylov_equals_dense_at_small_n(ratio, stability, symmetry):
    dense, krylov = _compare(_breather(ratio, 40), symmetry)
    assert dense.stability == stability
    assert "Krylov (matrix-free)" in krylov.message
    if symmetry:  # the multipliers nearest +1 and -1 are among those found
        for target in (1.0, -1.0):
            nearest = dense.multipliers[np.argmin(np.abs(dense.multipliers - target))]
            assert np.min(np.abs(krylov.multipliers - nearest)) <= max(
                1e-10, float(dense.thresholds[np.argmin(np.abs(dense.multipliers - nearest))]))


@pytest.mark.slow
@pytest.mark.parametrize("ratio, stability", [("10", "stable"), ("1", "real instability")])
def test_krylov_equals_dense_at_n_160(ratio, stability):
    dense, _ = _compare(_breather(ratio, 160), "in")
    assert dense.stability == stability


@pytest.mark.parametrize("fields", [{}, {"boundary": "fixed"},
                                    {"boundary": "free", "potential": "sine-gordon",
                                     "delta": 0.05}])
@pytest.mark.threads  # two kernel threads (two blocks)
def test_the_replayed_tangent_map_is_the_integrated_one(fields, monkeypatch):
    from floquet_breathers.integrators import threads as thread_setting

    monkeypatch.setattr(thread_setting, "MIN_WORK_PER_THREAD", 1)  # small: still two blocks
    params = LatticeParams(N=30, kappa=0.1, Omega=0.3, h=0.5, **fields)
    rng = np.random.default_rng(2)
    u0, p0 = rng.uniform(-0.4, 0.4, 30), rng.uniform(-0.1, 0.1, 30)
    record = record_orbit(params, u0, p0, 0.0, 10.0, 200)
    tangent = rng.standard_normal((60, 7))
    _, _, _, integrated = propagate_tangent(params, u0, p0, 0.0, 10.0, 200, tangent=tangent)
    for threads in (1, min(2, thread_setting.available_threads())):  # one block or two
        replayed = record.apply(tangent, threads=threads)
        assert np.max(np.abs(replayed - integrated)) <= 1e-12 * np.max(np.abs(integrated))


def test_modulated_bonds_are_not_recorded():
    params = LatticeParams(N=10, kappa=0.1, coupling_epsilon=0.2, Omega=0.3)
    assert record_orbit(params, np.zeros(10), np.zeros(10), 0.0, 1.0, 10) is None


def test_auto_chooses_by_size_and_refuses_what_krylov_cannot_do():
    from floquet_breathers.stability.krylov import AUTO_KRYLOV_SITES, choose_method

    assert choose_method("auto", AUTO_KRYLOV_SITES) == "dense"
    assert choose_method("auto", AUTO_KRYLOV_SITES + 1) == "krylov"
    with pytest.raises(ValueError, match="method must be"):
        choose_method("fast", 10)
    breather = _breather("10", 16)
    with pytest.raises(ValueError, match="need method='dense'"):
        floquet_spectrum(breather.params, breather.u0, breather.p0, 0.0, breather.period,
                         breather.n_steps, extended=True, method="krylov")
