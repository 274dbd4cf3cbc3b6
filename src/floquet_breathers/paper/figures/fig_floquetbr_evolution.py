"""fig_floquetbr_evolution: Floquet multipliers of equal-period breathers (wb = Omega) vs wb.

Paper Sec. ``sec:frequencydependence``: kappa = 0.0052, d0 = 2.1087, d2 = 0.6996, N = 16.
The Sievers-Takeno breather at ``wb/Omega = 1`` in phase (left) and in quadrature
(right) is found at wb = 0.98 and continued in wb (Omega = wb) down to 0.955 and up
until it delocalizes at the band edge; ``|lambda_i|`` (top) and ``arg lambda_i``
(bottom) of every multiplier, Krein-coloured (blue +, red -, black 0), with the stability
class of each point as ticks along the bottom of the modulus panels.  Shaded: wb where
the bare lattice (the orbit u = 0, same Omega and T) is itself unstable - a parametric
resonance of the phonons, not an instability of the breather.
Full: step 0.0025 in wb; quick: step 0.005.  A few seconds either way.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from floquet_breathers.continuation import Branch, ContinuationOptions, continue_both_ways
from floquet_breathers.continuation.point_progress import point_progress
from floquet_breathers.orbits import BreatherProblem
from floquet_breathers.paper.registry import FigureSpec
from floquet_breathers.plotting.style import styled
from floquet_breathers.progress import Progress, task
from floquet_breathers.stability import floquet_spectrum

WB_SEED, WB_MIN, WB_MAX = 0.98, 0.955, 1.03
FAMILY_NAMES = {"in": "in phase", "quad": "in quadrature"}


def evolution_branches(ratio: str, quick: bool, progress: Progress | None = None
                       ) -> dict[str, Branch]:
    """The in-phase and in-quadrature ST branches of ``ratio`` (paper parameters, N = 16);
    ``progress`` counts the families and each branch's points."""
    options = ContinuationOptions(step=0.005 if quick else 0.0025)
    branches = {}
    with task(progress, 2, "families") as families:
        for fam in ("in", "quad"):
            families.relabel(f"family {fam}")
            with task(families, None, "points") as points:
                branches[fam] = continue_both_ways(
                    BreatherProblem.create(WB_SEED, ratio, fam, "st"), WB_MIN, WB_MAX,
                    options=options, progress=point_progress(points))
            families.advance(1)
    return branches


def lattice_max_abs(branch: Branch) -> np.ndarray:
    """max |lambda| of the trivial orbit u = p = 0 at every point of ``branch`` (same
    Omega, T and time grid): above 1 the modulated lattice itself is unstable."""
    out = np.empty(len(branch))
    for i, p in enumerate(branch.points):
        pr = branch.problem_at(i)
        zero = np.zeros(pr.params.N)
        spec = floquet_spectrum(pr.params, zero, zero, 0.0, pr.period, p.n_steps,
                                symmetry="in")
        out[i] = spec.max_abs
    return out


def branch_data(branches: dict[str, Branch], ratio: str) -> dict[str, Any]:
    """Figure data: per family ``<fam>_wb, _multipliers, _krein, _max_abs, _stability,
    _lattice_max_abs``."""
    data: dict[str, Any] = {"ratio": ratio}
    for fam, b in branches.items():
        data[f"{fam}_wb"] = b.values
        data[f"{fam}_multipliers"] = b.multipliers
        data[f"{fam}_krein"] = b.krein.astype(np.int8)
        data[f"{fam}_max_abs"] = b.max_abs
        data[f"{fam}_stability"] = np.array([s.encode() for s in b.stability], dtype=bytes)
        data[f"{fam}_stop"] = b.stop_reason
        data[f"{fam}_lattice_max_abs"] = lattice_max_abs(b)
        data["N"] = b.problem.params.N
        data["kappa"] = b.problem.params.kappa
    return data


def plot_evolution(data: dict[str, Any]):
    """|lambda| (top) and arg lambda (bottom) in phase (left) and in quadrature (right),
    both columns over the same wb range, with the stability class of every point as a
    strip of markers (legend below the panels) and the wb where the bare lattice is
    unstable shaded."""
    from matplotlib.patches import Patch

    from floquet_breathers.plotting.continuation import (
        draw_multiplier_evolution,
        draw_stability_strip,
        stability_legend,
    )
    from floquet_breathers.plotting.style import KREIN_STYLE, new_figure, panel_letters

    fig = new_figure("page", 5.2)
    axes = fig.subplots(2, 2, sharex=True)
    every: list[str] = []
    shaded = False
    for col, fam in enumerate(("in", "quad")):
        wb = np.asarray(data[f"{fam}_wb"], float)
        classes = [s.decode() if isinstance(s, bytes) else str(s)
                   for s in np.atleast_1d(data[f"{fam}_stability"])]
        every += classes
        draw_multiplier_evolution(axes[0, col], axes[1, col], wb, data[f"{fam}_multipliers"],
                                  data[f"{fam}_krein"], zoom_arg=True, legend=False, size=7)
        lo, hi = axes[0, col].get_ylim()  # room below the data for the class strip
        axes[0, col].set_ylim(lo - 0.14 * (hi - lo), hi)
        draw_stability_strip(axes[0, col], wb, classes)
        unstable = np.asarray(data[f"{fam}_lattice_max_abs"], float) > 1.0 + 1e-8
        if wb.size:
            gap = np.diff(wb)
            first = gap[0] if gap.size else 0.001
            last = gap[-1] if gap.size else 0.001
            edges = np.concatenate([[wb[0] - first / 2], 0.5 * (wb[1:] + wb[:-1]),
                                    [wb[-1] + last / 2]])
        for j in np.flatnonzero(unstable):
            shaded = True
            for ax in axes[:, col]:
                ax.axvspan(edges[j], edges[j + 1], color="0.85", lw=0, zorder=0)
        axes[0, col].set_title(FAMILY_NAMES[fam])
        axes[0, col].set_xlabel("")
    from matplotlib.lines import Line2D

    krein = [Line2D([], [], ls="none", marker=st["marker"], mfc="none", mec=st["color"],
                    markersize=4.5, label=st["label"]) for st in KREIN_STYLE.values()]
    extra = krein + ([Patch(color="0.85", label="lattice at rest unstable")] if shaded else [])
    stability_legend(fig, every, extra=extra)
    panel_letters([axes[0, 0], axes[0, 1], axes[1, 0], axes[1, 1]], ["a", "b", "c", "d"])
    return fig


def compute(quick: bool, progress: Progress | None = None) -> dict[str, Any]:
    return branch_data(evolution_branches("1", quick, progress), "1")


@styled
def plot(data: dict[str, Any]):
    return plot_evolution(data)


SPEC = FigureSpec("fig_floquetbr_evolution",
                  "|lambda| and arg lambda vs wb of equal-period breathers (wb = Omega), in "
                  "phase and in quadrature, N = 16", compute, plot)
