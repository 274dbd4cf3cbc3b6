"""ext_parametric_existence (beyond the paper): where the parametrically sustained
period-doubled breather exists, in the (Omega, gamma) plane.

The paper's cantilever lattice (its d0, d2: modulation depth ``delta = d2 d1``), N = 8,
``kappa = 0.005``, with damping ``gamma`` and no additive drive.  Two things are drawn:

* the boundary of the zero state's first parametric tongue: the ``Omega`` where the
  damped Hill threshold equals the lattice's depth, ``delta_c(Omega; gamma) = delta``
  (:func:`floquet_breathers.spectral.damped_tongues.damped_tongues`), for each ``gamma``
  of a grid up to the tongue's damping threshold (inside, the zero state is unstable);
* a grid of attempts at the breather coded ``P,0,0`` (ratio ``wb/Omega = 1/2``; the
  centre site on the single oscillator's period-doubled response ``P``, the others at
  rest: :mod:`floquet_breathers.orbits.parametric_seeds`): Newton shooting from that seed,
  then its Floquet multipliers; each point is an attractor (every multiplier inside the
  unit circle), unstable (converged and localized, a multiplier outside), or none (no
  ``P`` response of the single oscillator there, no convergence, or not localized).

What is computed is a grid of attempts, not a continued fold or period-doubling curve.
Quick: 13 x 9 attempts, 10 boundary points (about 10 s); full: 41 x 25 and 40.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from scipy.optimize import brentq

from floquet_breathers.model.params import LatticeParams
from floquet_breathers.orbits import BreatherProblem, find_breather
from floquet_breathers.orbits.seeds import SeedError
from floquet_breathers.paper.registry import FigureSpec
from floquet_breathers.progress import Progress, task
from floquet_breathers.spectral.damped_tongues import damped_tongues
from floquet_breathers.stability import floquet_spectrum

CODE = "P,0,0"
KAPPA, N = 0.005, 8
#: Grid classes of the attempts.
CLASSES = ("none", "unstable", "attractor")
#: A converged orbit is localized when its centre amplitude exceeds this many times every
#: other site's.
LOCALIZED = 5.0


def grids(quick: bool) -> tuple[np.ndarray, np.ndarray, int]:
    """Omega grid, gamma grid of the attempts, number of boundary points."""
    if quick:
        return np.linspace(1.88, 2.06, 13), np.linspace(0.0025, 0.0425, 9), 10
    return np.linspace(1.86, 2.06, 41), np.linspace(0.0025, 0.0425, 25), 40


def attempt(params: LatticeParams, Omega: float) -> tuple[int, float]:  # noqa: N803
    """Class index (:data:`CLASSES`) and ``max |lambda|`` (0 for none) of one attempt."""
    try:
        problem = BreatherProblem.create(Omega / 2, "1/2", mode=CODE, params=params)
        breather = find_breather(problem)
    except SeedError:
        return 0, 0.0
    if not breather.converged:
        return 0, 0.0
    amplitude = np.hypot(breather.u0, breather.p0 / problem.wb)
    centre = int(problem.first_site)
    if amplitude[centre] <= LOCALIZED * np.max(np.delete(amplitude, centre)):
        return 0, 0.0
    spectrum = floquet_spectrum(breather)
    return (2 if spectrum.dissipation.is_attractor else 1), float(spectrum.max_abs)


def tongue_boundary(params: LatticeParams, n_gamma: int) -> dict[str, Any]:
    """The first tongue's edges ``Omega_lo(gamma) < Omega_hi(gamma)`` at the lattice's
    depth ``delta``, for ``gamma`` from 0 up to the tongue's damping threshold
    ``gamma_c`` (where the smallest threshold depth reaches ``delta``: the tongue's tip,
    solved by Brent's method), spaced ``gamma_c sin(pi s / 2)`` to resolve the tip."""
    depth = params.modulation_depth

    def excess(g: float) -> float:
        return float(damped_tongues(params, (1,), gamma=g, n_omega=101).thresholds[0]) - depth

    first = depth / (2 * params.linear_frequency)  # gamma_c to first order
    gamma_c = brentq(excess, 0.8 * first, 1.2 * first, xtol=1e-7)
    tip = damped_tongues(params, (1,), gamma=gamma_c)
    lo, hi, kept = [], [], []
    for g in gamma_c * np.sin(0.5 * np.pi * np.linspace(0.0, 1.0, n_gamma, endpoint=False)):
        spans = damped_tongues(params, (1,), gamma=float(g), n_omega=201
                               ).unstable_intervals(depth, order=1)
        if spans:
            lo.append(spans[0][0])
            hi.append(spans[-1][1])
            kept.append(g)
    tip_omega = float(tip.threshold_Omega[0])
    return {"tongue_gamma": np.array([*kept, gamma_c]),
            "tongue_Omega_lo": np.array([*lo, tip_omega]),
            "tongue_Omega_hi": np.array([*hi, tip_omega]),
            "gamma_threshold": gamma_c, "tongue_status": tip.status}


def compute(quick: bool, progress: Progress | None = None) -> dict[str, Any]:
    """The attempts on the grid and the tongue boundary; ``progress`` counts the attempts."""
    Omega, gamma, n_boundary = grids(quick)  # noqa: N806
    base = LatticeParams(N=N, kappa=KAPPA, damping=float(gamma[0]))
    codes = np.zeros((gamma.size, Omega.size), int)
    max_abs = np.zeros_like(codes, dtype=float)
    with task(progress, codes.size, "P,0,0 attempts") as bar:
        for i, g in enumerate(gamma):
            params = base.with_(damping=float(g))
            for j, om in enumerate(Omega):
                codes[i, j], max_abs[i, j] = attempt(params, float(om))
                bar.advance()
    out: dict[str, Any] = {"Omega": Omega, "gamma": gamma, "codes": codes, "max_abs": max_abs}
    out.update(tongue_boundary(base, n_boundary))
    out.update({"N": N, "kappa": KAPPA, "delta": base.modulation_depth, "code": CODE,
                "ratio": "1/2", "omega_lin": base.linear_frequency})
    return out


def plot(data: dict[str, Any]):
    from matplotlib.lines import Line2D

    from floquet_breathers.plotting.style import OKABE_ITO, new_figure, styled

    @styled
    def draw():
        fig = new_figure("column", 3.3)
        ax = fig.subplots()
        Omega, gamma = np.asarray(data["Omega"]), np.asarray(data["gamma"])  # noqa: N806
        codes = np.asarray(data["codes"], int)
        ms = max(1.8, min(4.0, 52.0 / Omega.size))  # markers that do not overlap
        styles = {0: dict(marker="x", color="0.6", ms=0.85 * ms, ls="none"),
                  1: dict(marker="o", mfc="none", color=OKABE_ITO["vermillion"], ms=ms,
                          ls="none"),
                  2: dict(marker="o", color=OKABE_ITO["blue"], ms=ms, ls="none")}
        labels = {0: "none", 1: f"{data['code']} unstable", 2: f"{data['code']} attractor"}
        handles = []
        for k, style in styles.items():
            ii, jj = np.nonzero(codes == k)
            if ii.size:
                ax.plot(Omega[jj], gamma[ii], **style)
                handles.append(Line2D([], [], label=labels[k], **style))
        tg = np.asarray(data["tongue_gamma"])
        if tg.size:
            edge = np.concatenate([np.asarray(data["tongue_Omega_lo"]),
                                   np.asarray(data["tongue_Omega_hi"])[::-1][1:]])
            ax.plot(edge, np.concatenate([tg, tg[::-1][1:]]), color="k", lw=1.2)
            handles.append(Line2D([], [], color="k", lw=1.2,
                                  label="zero-state tongue (damped Hill)"))
        ax.set_xlabel(r"modulation frequency $\Omega$ (units of $\omega_{lin}$)")
        ax.set_ylabel(r"damping $\gamma$")
        ax.set_title(rf"N = {int(data['N'])}, $\kappa$ = {float(data['kappa']):g}, "
                     rf"$\delta$ = {float(data['delta']):.4g}, $\omega_b/\Omega$ = 1/2")
        fig.legend(handles=handles, fontsize=7, frameon=False, loc="outside lower center",
                   ncol=2)
        ax.set_ylim(0, float(gamma.max()) * 1.08)
        return fig

    return draw()


SPEC = FigureSpec("ext_parametric_existence",
                  "beyond the paper: attempts at the parametrically sustained period-doubled "
                  "breather P,0,0 (attractor / unstable / none) in the (Omega, gamma) plane, "
                  "with the zero state's damped first tongue",
                  compute, plot)
