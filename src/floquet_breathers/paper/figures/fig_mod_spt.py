"""fig_mod_spt: XTDFT of the thermalized linear lattice with space-time modulation.

Paper Sec. ``sec:dispersionrelation``: delta = 0.05, Omega = 0.05, kappa = 0.1, h = 0.5,
N = 120, with the first-order bands ``w_m = -m Omega + sqrt(1 + 2 kappa (1 - cos(q + m h)))``
(dashed) and the exact Floquet-Bloch bands (solid) on top, and the sign convention of q
stated on the panel (:func:`plot_paper_convention` mirrors q).  The weight fractions near
both sets of bands and where the first-order bands are furthest from the exact ones are
computed as well.
Full: t_therm = t_record = 5000 (about 1 s); quick: t_therm = 500, t_record = 2500.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from floquet_breathers.model.params import linear_lattice
from floquet_breathers.paper.registry import FigureSpec
from floquet_breathers.plotting.style import new_figure, styled
from floquet_breathers.spectral.xtdft import band_agreement
from floquet_breathers.thermal import ThermalSetup
from floquet_breathers.thermal.dispersion import dispersion_experiment, theory_bands

PARAMS = dict(N=120, kappa=0.1, delta=0.05, Omega=0.05, h=0.5)


def compute(quick: bool) -> dict[str, Any]:
    params = linear_lattice(**PARAMS)
    setup = (ThermalSetup(t_therm=500, t_record=2500, sample_dt=0.5, dt=0.2) if quick
             else ThermalSetup(t_therm=5000, t_record=5000, sample_dt=0.5, dt=0.2))
    ex = dispersion_experiment(params, setup, init="random-positions", amplitude=0.5, seed=0,
                               theory="first-order")
    orders, exact = theory_bands(params, ex.map.q, "exact")
    data = ex.figure_data()
    data["exact_bands"] = exact
    data["exact_band_weight_fraction"] = band_agreement(ex.map, exact,
                                                        w_range=ex.w_range).fraction
    # where the first-order replicas m = -1, 0, 1 are furthest from the exact bands
    strong = [i for i, m in enumerate(orders) if abs(int(m)) <= 1]
    fo = {int(m): row for m, row in zip(ex.orders, ex.bands, strict=True)}
    dev = np.array([np.abs(fo[int(orders[i])] - exact[i]) for i in strong])
    worst = np.unravel_index(int(np.argmax(dev)), dev.shape)
    data["fo_exact_worst_q"] = float(ex.map.q[worst[1]])
    data["fo_exact_worst_bins"] = float(dev[worst] / ex.map.resolution)
    data.update({"t_record": setup.t_record, "t_therm": setup.t_therm,
                 "sample_dt": setup.sample_dt, "dt": setup.dt, **PARAMS})
    return data


def draw(data: dict[str, Any], paper_convention: bool = False):
    """The figure; ``paper_convention`` mirrors q (a wave cos(q0 n - w0 t) drawn at
    2 pi - q0)."""
    from floquet_breathers.plotting.dispersion import draw_dispersion_panel, q_convention_note
    from floquet_breathers.plotting.style import legend_above

    fig = new_figure("column", 3.2)
    ax = fig.subplots()
    draw_dispersion_panel(ax, data, exact_key="exact_bands", kappa=float(data.get("kappa", 0.1)),
                          paper_convention=paper_convention, legend=False)
    # One legend entry per row: two in a row are wider than the column-wide panel, which
    # clipped the legend and pushed the colour bar away from the axes.
    legend_above(ax, ncol=1)
    q_convention_note(ax, paper_convention, under_label=True)
    return fig


@styled
def plot(data: dict[str, Any]):
    return draw(data)


@styled
def plot_paper_convention(data: dict[str, Any]):
    """:func:`plot` with q mirrored (``--paper-convention``)."""
    return draw(data, paper_convention=True)


SPEC = FigureSpec("fig_mod_spt",
                  "XTDFT after thermalization with space-time modulation, with first-order bands",
                  compute, plot, paper_plot=plot_paper_convention)
