"""fig_phononL3: numerical and theoretical bands with space modulation only, h = 2 pi / 3.

Paper App. ``app:onlyspacededuction``: kappa = 0.1, delta = 0.05, Omega = 0, N = 120 (a
multiple of L = 3), random initial velocities.  Top: XTDFT with the exact static Bloch
bands on top; bottom: theory - the exact Bloch bands in the extended zone (grey level =
visibility |A_0|^2) and first-order degenerate perturbation theory
``w^2 = w_q^2 + delta (a -+ |b(q)|)`` (paper eqs. ``eq:diagonal``, ``eq:bspread``), which
opens gaps at q = pi/3, 2 pi/3, 4 pi/3, 5 pi/3.  The Brillouin zone of the modulated
lattice is [0, 2 pi/3] (dotted lines).
Full: t_therm = t_record = 5000; quick: t_therm = 500, t_record = 2500.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from floquet_breathers.model.params import linear_lattice
from floquet_breathers.paper.registry import FigureSpec
from floquet_breathers.plotting.style import new_figure, panel_letters, styled
from floquet_breathers.spectral.hill import floquet_bloch_bands
from floquet_breathers.spectral.space_modulation import first_order_splitting, split_points
from floquet_breathers.thermal import ThermalSetup
from floquet_breathers.thermal.dispersion import dispersion_experiment

N, KAPPA, DELTA, H = 120, 0.1, 0.05, 2 * math.pi / 3


def compute(quick: bool) -> dict[str, Any]:
    params = linear_lattice(N, kappa=KAPPA, delta=DELTA, Omega=0.0, h=H)
    setup = (ThermalSetup(t_therm=500, t_record=2500, sample_dt=0.5, dt=0.2) if quick
             else ThermalSetup(t_therm=5000, t_record=5000, sample_dt=0.5, dt=0.2))
    ex = dispersion_experiment(params, setup, init="random-velocities", amplitude=0.5, seed=0,
                               theory="exact", w_range=(0.95, 1.23))
    data = ex.figure_data()
    q_fine = np.linspace(0, 2 * math.pi, 601)
    exact = floquet_bloch_bands(q_fine, KAPPA, DELTA, 0.0, H)
    positive = exact.branch > 0
    data["theory_q"] = q_fine
    data["theory_w"] = exact.quasi_frequencies[:, positive]
    data["theory_visibility"] = exact.visibility[:, positive]
    fo = first_order_splitting(N, KAPPA, DELTA, H)
    data["fo_q"] = fo.q
    data["fo_lower"] = np.sqrt(fo.w2_lower)
    data["fo_upper"] = np.sqrt(fo.w2_upper)
    data["fo_unperturbed"] = np.sqrt(fo.w2_unperturbed)
    data["split_points"] = split_points(H)
    data.update({"t_record": setup.t_record, "t_therm": setup.t_therm, "N": N,
                 "kappa": KAPPA, "delta": DELTA})
    return data


@styled
def plot(data: dict[str, Any]):
    from floquet_breathers.plotting.dispersion import draw_dispersion_panel
    from floquet_breathers.plotting.style import OKABE_ITO

    fig = new_figure("column", 5.2)
    axes = fig.subplots(2, 1)
    draw_dispersion_panel(axes[0], data, kappa=KAPPA)
    ax = axes[1]
    q = np.asarray(data["theory_q"])
    w = np.asarray(data["theory_w"])
    vis = np.asarray(data["theory_visibility"])
    for j in range(w.shape[1]):
        ax.scatter(q, w[:, j], c=vis[:, j], cmap="Greys", vmin=0, vmax=1, s=1.5, lw=0,
                   rasterized=True)
    ax.plot(data["fo_q"], data["fo_unperturbed"], color="0.5", lw=0.6, ls="--",
            label="unmodulated band")
    split = np.abs(np.asarray(data["fo_upper"]) - np.asarray(data["fo_lower"])) > 1e-9
    ax.plot(np.asarray(data["fo_q"])[split], np.asarray(data["fo_lower"])[split], "v",
            color=OKABE_ITO["blue"], ms=4, label=r"$\omega^2 = \omega_q^2 + \delta(a-|b|)$")
    ax.plot(np.asarray(data["fo_q"])[split], np.asarray(data["fo_upper"])[split], "^",
            color=OKABE_ITO["vermillion"], ms=4,
            label=r"$\omega^2 = \omega_q^2 + \delta(a+|b|)$")
    for x in (2 * math.pi / 3, 4 * math.pi / 3):
        ax.axvline(x, color="k", lw=0.5, ls=":")
    ax.set_xlim(0, 2 * math.pi)
    ax.set_ylim(float(data["w_lo"]), float(data["w_hi"]))
    ax.set_xticks([0, math.pi / 3, 2 * math.pi / 3, math.pi, 4 * math.pi / 3, 5 * math.pi / 3,
                   2 * math.pi], ["0", r"$\pi/3$", r"$2\pi/3$", r"$\pi$", r"$4\pi/3$",
                                  r"$5\pi/3$", r"$2\pi$"])
    ax.set_xlabel("wave number $q$")
    ax.set_ylabel(r"frequency $\omega$")
    ax.legend(loc="lower center", ncol=1)
    panel_letters(axes)
    return fig


SPEC = FigureSpec("fig_phononL3",
                  "numerical (XTDFT) and theoretical bands for space modulation h = 2 pi/3",
                  compute, plot)
