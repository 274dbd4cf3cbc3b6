"""The summary figure of the claims data (``claims.png`` of ``reproduce``).

(a) Stability of the four symmetric families at ``Omega = n wb`` (one marker per family
and n, shaped and coloured by stability class; a hollow marker is the same orbit as a
family drawn above it; a ring marks the family the one-stable-family rule predicts).
(b) ``max |lambda| - 1`` of the breathers ``wb = n Omega`` in phase and in quadrature
(the n_T list of the paper's Sec. 5.B).  (c) The far-site background of the in-phase
breathers ``wb = n Omega`` relative to the core, with the band-top threshold.  One
legend under the panels says what every marker, line and ring means.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from floquet_breathers.paper.datafile import text
from floquet_breathers.paper.families import predicted_family
from floquet_breathers.plotting.style import (
    OKABE_ITO,
    STABILITY_STYLE,
    integer_ticks,
    new_figure,
    panel_letters,
    styled,
)

FAMILY_ROWS = (("in_max", "in phase, max"), ("in_min", "in phase, min"),
               ("quad_max", "quadrature, max"), ("quad_min", "quadrature, min"))


@styled
def plot_claims_summary(data: dict[str, Any]) -> Figure:
    """Three panels from the claims data dict (see the module docstring)."""
    fig = new_figure("page", 2.9)
    grid = fig.add_gridspec(1, 3, width_ratios=[1.25, 1.0, 1.0])
    ax_fam, ax_nt, ax_bg = (fig.add_subplot(grid[0, i]) for i in range(3))

    ns = np.asarray(data["fam_n"], int)
    groups = np.asarray(data["fam_group"], int)
    keys = [k for k, _ in FAMILY_ROWS]
    seen: list[str] = []
    for row, (key, _) in enumerate(FAMILY_ROWS):
        classes = text(data[f"fam_{key}_stability"])
        for i, n in enumerate(ns):
            style = STABILITY_STYLE.get(classes[i], STABILITY_STYLE[""])
            duplicate = keys[int(groups[i, row])] != key
            if classes[i] not in seen:
                seen.append(classes[i])
            ax_fam.scatter([n], [row], marker=style["marker"], s=22,
                           facecolors="none" if duplicate else style["color"],
                           edgecolors=style["color"], linewidths=0.9)
            if predicted_family(int(n)) == key:
                ax_fam.scatter([n], [row], marker="o", s=85, facecolors="none",
                               edgecolors="k", linewidths=0.6)
    ax_fam.set_yticks(range(len(FAMILY_ROWS)), [name for _, name in FAMILY_ROWS])
    ax_fam.set_ylim(len(FAMILY_ROWS) - 0.4, -0.6)
    ax_fam.set_xlabel(r"$n$ in $\Omega = n\,\omega_b$")
    integer_ticks(ax_fam)

    nt = np.asarray(data["nt_n"], int)
    for fam, name, offset in (("in", "in phase", -0.12), ("quad", "in quadrature", 0.12)):
        excess = np.maximum(np.asarray(data[f"nt_{fam}_max_abs"], float) - 1.0, 1e-16)
        classes = text(data[f"nt_{fam}_stability"])
        color = OKABE_ITO["blue"] if fam == "in" else OKABE_ITO["vermillion"]
        ax_nt.plot(nt + offset, excess, color=color, lw=0.7, label=f"{name} (b)")
        for x, y, c in zip(nt + offset, excess, classes, strict=True):
            if c not in seen:
                seen.append(c)
            style = STABILITY_STYLE.get(c, STABILITY_STYLE[""])
            ax_nt.scatter([x], [y], marker=style["marker"], s=18, color=style["color"],
                          zorder=3)
    ax_nt.set_yscale("log")
    ax_nt.set_ylim(1e-16, 1.0)
    ax_nt.set_xlabel(r"$n$ in $\omega_b = n\,\Omega$")
    ax_nt.set_ylabel(r"$\max|\lambda| - 1$")
    integer_ticks(ax_nt)

    far_n = np.concatenate([nt, np.asarray(data["far_n"], int)])
    far_bg = np.concatenate([np.asarray(data["nt_in_background"], float),
                             np.asarray(data["far_in_background"], float)])
    order = np.argsort(far_n)
    ax_bg.semilogy(far_n[order], far_bg[order], "o-", color=OKABE_ITO["blue"], ms=3, lw=0.8)
    top = float(data["band_top_0.0052"])
    threshold = 0.98 / (top - 0.98)
    ax_bg.axvline(threshold, color=OKABE_ITO["vermillion"], lw=0.8, ls="--",
                  label=rf"$\omega_b+\Omega=\omega_{{\max}}$ at {threshold:.1f} (c)")
    ax_bg.set_xlabel(r"$\omega_b/\Omega$")
    ax_bg.set_ylabel("background / core")
    integer_ticks(ax_bg)
    panel_letters([ax_fam, ax_nt, ax_bg])
    # one legend for all panels, under them (never over the data)
    handles = [Line2D([], [], marker=STABILITY_STYLE[c]["marker"], ls="none", ms=5,
                      color=STABILITY_STYLE[c]["color"], label=STABILITY_STYLE[c]["label"])
               for c in seen if c in STABILITY_STYLE]
    handles += [Line2D([], [], marker="o", ls="none", ms=5, mfc="none", color="0.4",
                       label="hollow: the same orbit as a family above it (a)"),
                Line2D([], [], marker="o", ls="none", ms=9, mfc="none", mew=0.6, color="k",
                       label="ring: the family the one-stable-family rule predicts (a)")]
    handles += [line for ax in (ax_nt, ax_bg) for line in ax.get_lines()
                if not line.get_label().startswith("_")]
    fig.legend(handles=handles, loc="outside lower center", ncols=3, fontsize=7,
               frameon=False, handletextpad=0.3, columnspacing=1.0)
    return fig
