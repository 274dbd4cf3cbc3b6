"""fig_bothPage_prof_floq: Page modes in phase and in anti-phase at wb = 10 Omega.

Paper Sec. 6.C: two-site breathers (codings [1, 1] and [1, -1] from the anticontinuous
limit, on sites 8 and 9 of N = 16), in phase with the modulation (p_n(0) = 0),
wb = 0.98, Omega = wb/10.  Top: the in-phase (bond-symmetric) Page mode; bottom: the
anti-phase (bond-antisymmetric) one; each with its Krein-coloured multipliers as an
inset.  The paper calls the first unstable and the second stable; our verdicts are in
the titles next to the paper's claim.

The data hold the bond-symmetry defects ``max_k |u_{c-k} -+ u_{c+1+k}|`` (c = first
coded site; minus for in phase, plus for anti-phase).  A second of computing.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from floquet_breathers.paper.figures._breather_data import (
    breather_fields,
    breather_spectrum,
    flat,
    paper_breather,
    spectrum_fields,
)
from floquet_breathers.paper.registry import FigureSpec
from floquet_breathers.plotting.style import panel_letters, styled
from floquet_breathers.progress import Progress, task

RATIO = "10"
MODES = {"in_": ("page-in", +1, "unstable"), "anti_": ("page-anti", -1, "stable")}


def bond_symmetry_defect(u0: np.ndarray, first: int, sign: int) -> float:
    """``max_k |u_{c-k} - sign u_{c+1+k}|`` over the ring: 0 for a mode (anti)symmetric
    about the bond between sites c and c + 1."""
    n = u0.size
    k = np.arange(n // 2)
    return float(np.max(np.abs(u0[(first - k) % n] - sign * u0[(first + 1 + k) % n])))


def compute(quick: bool, progress: Progress | None = None) -> dict[str, Any]:
    """Both modes' breathers and spectra; ``progress`` counts the modes."""
    data: dict[str, Any] = {}
    with task(progress, len(MODES), "modes") as modes:
        for prefix, (mode, sign, claim) in MODES.items():
            modes.relabel(f"mode {mode}")
            breather = paper_breather(RATIO, mode=mode)
            spectrum = breather_spectrum(breather)
            first = int(breather.problem.sites[0])
            data.update(breather_fields(breather, prefix))
            data.update(spectrum_fields(spectrum, prefix))
            data.update({f"{prefix}paper_claim": claim,
                         f"{prefix}bond_defect": bond_symmetry_defect(breather.u0, first, sign),
                         f"{prefix}first_site": first})
            modes.advance(1)
    return flat(data)


@styled
def plot(data: dict[str, Any]):
    from floquet_breathers.paper.plots.breathers import (
        draw_profile,
        new_figure,
    )
    from floquet_breathers.plotting.floquet import draw_multipliers

    fig = new_figure((7.0, 4.6))
    grid = fig.add_gridspec(2, 2, width_ratios=[1.7, 1.0])
    axes = []
    for row, prefix in enumerate(MODES):
        ax = fig.add_subplot(grid[row, 0])
        draw_profile(ax, data[f"{prefix}u0"], data[f"{prefix}p0"])
        ax.set_title("in phase (bond-symmetric)" if prefix == "in_" else
                     "anti-phase (bond-antisymmetric)")
        ax_mult = fig.add_subplot(grid[row, 1])
        draw_multipliers(ax_mult, data[f"{prefix}multipliers_re"],
                         data[f"{prefix}multipliers_im"], data[f"{prefix}krein"])
        axes += [ax, ax_mult]
    panel_letters(axes)
    return fig

SPEC = FigureSpec("fig_bothPage_prof_floq",
                  "Page modes in phase and anti-phase, wb = 10 Omega: profiles and "
                  "multipliers", compute, plot)
