"""fig_doubled_br_evolution: Floquet multipliers of period-doubled breathers (wb = Omega/2).

Paper Sec. ``sec:frequencydependence``: as fig_floquetbr_evolution but at
``wb/Omega = 1/2`` (Omega = 2 wb, T = T_b = 2 T_m): the ST breather in phase (left) and in
quadrature (right) continued in wb from 0.98 down to 0.955 and up until it delocalizes;
``|lambda_i|`` and ``arg lambda_i``, Krein-coloured.  For wb in the phonon band the
positive band and the band Omega - w_q overlap (the linear lattice itself is
parametrically unstable there).
Full: step 0.0025; quick: step 0.005.  A few seconds either way.
"""

from __future__ import annotations

from typing import Any

from floquet_breathers.paper.figures.fig_floquetbr_evolution import (
    branch_data,
    evolution_branches,
    plot_evolution,
)
from floquet_breathers.paper.registry import FigureSpec
from floquet_breathers.plotting.style import styled
from floquet_breathers.progress import Progress


def compute(quick: bool, progress: Progress | None = None) -> dict[str, Any]:
    return branch_data(evolution_branches("1/2", quick, progress), "1/2")


@styled
def plot(data: dict[str, Any]):
    return plot_evolution(data)


SPEC = FigureSpec("fig_doubled_br_evolution",
                  "|lambda| and arg lambda vs wb of period-doubled breathers (wb = Omega/2), "
                  "in phase and in quadrature, N = 16", compute, plot)
