"""Plots of branches and panoramas, and the three stability figures (data and drawing)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from matplotlib.collections import PathCollection
from matplotlib.figure import Figure

import floquet_breathers.paper.figures.fig_phonon_band_breathers as fig_panorama
from floquet_breathers.continuation import ContinuationOptions, continue_in_frequency
from floquet_breathers.orbits import BreatherProblem
from floquet_breathers.paper.registry import figure_specs
from floquet_breathers.paper.reproduce import make_figure
from floquet_breathers.plotting.continuation import (
    band_strips,
    draw_band_replicas,
    draw_panorama,
    plot_branch_evolution,
)
from floquet_breathers.sweeps import PanoramaSpec

KAPPA = 0.0052


def scatter_points(ax, gid_prefix: str) -> np.ndarray:
    pts = [c.get_offsets() for c in ax.collections
           if isinstance(c, PathCollection) and (c.get_gid() or "").startswith(gid_prefix)]
    return np.concatenate(pts) if pts else np.zeros((0, 2))


@pytest.fixture(scope="module")
def branch():
    return continue_in_frequency(BreatherProblem.create(0.98, "1", "quad", "st"), 0.99,
                                 ContinuationOptions(step=0.005))


def test_branch_evolution_shows_every_multiplier(branch):
    fig = plot_branch_evolution(branch)
    ax_mod, ax_arg = fig.axes[:2]
    mod = scatter_points(ax_mod, "krein")
    arg = scatter_points(ax_arg, "krein")
    n = 2 * branch.problem.params.N * len(branch)
    assert mod.shape == (n, 2) and arg.shape == (n, 2)
    np.testing.assert_allclose(np.sort(mod[:, 1]), np.sort(np.abs(branch.multipliers).ravel()))
    assert np.all(np.abs(arg[:, 1]) <= math.pi)
    # one class tick per point
    assert scatter_points(ax_mod, "class-").shape[0] == len(branch)


def test_band_strips_follow_the_first_order_formula():
    omegas = np.array([0.3, 1.0])
    top = math.sqrt(1 + 4 * KAPPA)
    strips = band_strips(KAPPA, omegas, orders=[-1, 0, 2])
    np.testing.assert_allclose(strips[(0, 1)], [[1.0, 1.0], [top, top]], atol=1e-12)
    # w = -m Omega + w_q and the negative branch -m Omega - w_q
    np.testing.assert_allclose(strips[(-1, 1)][0], omegas + 1.0, atol=1e-12)
    np.testing.assert_allclose(strips[(2, -1)][1], -2 * omegas - 1.0, atol=1e-12)
    np.testing.assert_allclose(strips[(-1, -1)][0], omegas - top, atol=1e-12)


def test_panorama_panel_places_circles_at_omega_wb():
    fig = Figure()
    ax = fig.add_subplot()
    omega = np.array([0.2, 0.5, 0.98])
    wb = np.array([0.96, 0.97, 0.98])
    classes = ["stable", "real instability", "stable"]
    draw_panorama(ax, omega, wb, classes, KAPPA, w_range=(0.95, 1.02))
    stable = scatter_points(ax, "class-stable")
    np.testing.assert_allclose(stable, [[0.2, 0.96], [0.98, 0.98]])
    assert scatter_points(ax, "class-real").tolist() == [[0.5, 0.97]]
    gids = [c.get_gid() for c in ax.collections]
    assert gids.count("band") == 1 and gids.count("replica") >= 1
    # for 1.1 <= Omega <= 1.4 no replica m Omega +- w_q (m != 0) reaches [0.95, 1.02] ...
    other = fig.add_subplot()
    assert draw_band_replicas(other, KAPPA, (1.1, 1.4), (0.95, 1.02)) == 1  # main band only
    # ... while near Omega = 1 the replica 2 Omega - w_q does (wb = Omega resonance)
    assert draw_band_replicas(other, KAPPA, (0.98, 1.02), (0.95, 1.02)) == 2


@pytest.mark.app  # paper figures, made quick
@pytest.mark.parametrize("label", ["fig_floquetbr_evolution", "fig_doubled_br_evolution"])
def test_evolution_figures_compute_save_and_plot(tmp_path, label):
    spec = figure_specs()[label]
    outcome = make_figure(spec, tmp_path, quick=True)
    assert outcome.status == "made" and outcome.image_path.exists()
    data = spec.compute(True)
    for fam in ("in", "quad"):
        wb = data[f"{fam}_wb"]
        assert wb.size >= 5 and np.all(np.diff(wb) > 0)
        assert data[f"{fam}_multipliers"].shape == (wb.size, 32)
        assert data[f"{fam}_lattice_max_abs"].shape == wb.shape


def test_doubled_lattice_is_parametrically_unstable_only_near_the_band():
    """u = 0 with Omega = 2 wb: the first Mathieu tongue |Omega/2 - w_q| < ~delta/4 makes the
    bare lattice unstable when wb is within ~delta/4 of the band [1, 1.0103], stable far
    from it (delta = d2/d0^3 = 0.0746)."""
    data = figure_specs()["fig_doubled_br_evolution"].compute(True)
    wb = data["in_wb"]
    lat = data["in_lattice_max_abs"]
    delta = 0.6996 / 2.1087**3
    far = wb < 1.0 - 0.5 * delta
    near = (wb >= 1.0) & (wb <= math.sqrt(1 + 4 * KAPPA))
    assert np.any(far) and np.any(near)
    assert np.all(lat[far] < 1 + 1e-8)
    assert np.all(lat[near] > 1.01)
    # there the breather's largest multiplier is the lattice's one
    np.testing.assert_allclose(data["in_max_abs"][near], lat[near], rtol=1e-3)


@pytest.mark.app  # a paper figure: a panorama computed twice
def test_panorama_figure_contract(tmp_path, monkeypatch):
    small = PanoramaSpec(m_m=(5, 20), wb_min=0.975, wb_max=0.985,
                         options=ContinuationOptions(step=0.005))
    monkeypatch.setattr(fig_panorama, "spec", lambda quick: small)
    outcome = make_figure(fig_panorama.SPEC, tmp_path, quick=True)
    assert outcome.status == "made" and outcome.image_path.exists()
    data = fig_panorama.compute(True)
    assert data["wb"].size >= 10 and set(data["m_m"]) == {5, 20}
    np.testing.assert_allclose(data["wb"] / data["Omega"], 10 / data["m_m"], rtol=1e-14)


