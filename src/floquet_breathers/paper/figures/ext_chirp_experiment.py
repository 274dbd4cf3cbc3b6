"""ext_chirp_experiment (beyond the paper): a chirped drive up and down across the
resonance of a damped driven hard lattice, the experiment of a MEMS cantilever array.

The lattice of ``ext_damped_response`` (``V = u^2/2 + u^4/4``, ``kappa = 0.01``, ring,
``gamma = 0.05``, uniform drive ``A = 0.1``), started at rest with a displacement noise
of ``1e-6`` (so that a modulational instability of the uniform response can localize
energy), under a drive swept linearly ``omega_d = 1.0 -> 1.8 -> 1.0`` at rate ``r``
(``simulate --chirp 1.0:1.8:r --sweep return``; :mod:`floquet_breathers.model.chirp`).
The local energy ``e_n(t)`` (sites against time) is drawn under the drive frequency and
the mean energy per site (:func:`floquet_breathers.plotting.chirp.plot_chirp_run`); the
folds of the single oscillator's response (the ends of the uniform response's bistable
range, located by :func:`floquet_breathers.orbits.damped_seeds.locate_fold`) are drawn
as horizontal lines on the drive panel, and the frequencies where the mean energy jumps
(its largest drop on the way up, its largest rise on the way down, averaged over a
drive period) are recorded beside them.
Quick: N = 8, r = 5e-4 (3200 time units, about 2 s); full: N = 16, r = 2e-4.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from floquet_breathers.integrators import integrate
from floquet_breathers.model.params import LatticeParams
from floquet_breathers.orbits.damped_seeds import locate_fold
from floquet_breathers.paper.registry import FigureSpec
from floquet_breathers.progress import Progress, task

LATTICE = dict(kappa=0.01, potential="phi4(beta=1.0)", d2=0.0, damping=0.05,
               drive_amplitude=0.1)
START, END = 1.0, 1.8
#: A frequency inside the bistable range of the single oscillator (where L, M, H coexist).
INSIDE = 1.3
DT, NOISE = 0.05, 1e-6


def chirped(quick: bool) -> tuple[LatticeParams, float]:
    """The chirped lattice and its sweep rate."""
    rate = 5e-4 if quick else 2e-4
    params = LatticeParams(N=8 if quick else 16, drive_frequency=START,
                           drive_chirp=(START, END, rate, 0.0, 1.0), **LATTICE)
    return params, rate


def jumps(times: np.ndarray, mean_energy: np.ndarray, turn: float) -> tuple[int, int]:
    """Sample indices of the largest drop of the period-averaged mean energy before
    ``turn`` (the up sweep) and of its largest rise after it (the down sweep)."""
    width = max(1, int(round(2 * math.pi / START / (times[1] - times[0]))))
    smooth = np.convolve(mean_energy, np.ones(width) / width, mode="same")
    change = np.gradient(smooth, times)
    up, down = times < turn, times > turn
    i_up = np.flatnonzero(up)[np.argmin(change[up])]
    i_down = np.flatnonzero(down)[np.argmax(change[down])]
    return int(i_up), int(i_down)


def compute(quick: bool, progress: Progress | None = None) -> dict[str, Any]:
    """The chirped run (local energies), the single oscillator's folds and the jumps."""
    params, rate = chirped(quick)
    sweep = (END - START) / rate
    rng = np.random.default_rng(7)
    u0 = NOISE * rng.standard_normal(params.N)
    with task(progress, 3, "chirp run, folds") as bar:
        run = integrate(params, u0, np.zeros(params.N), 2 * sweep, DT, sample_every=10)
        bar.advance()
        steady = params.with_(drive_chirp=None, drive_frequency=INSIDE)
        fold_high = locate_fold(steady, INSIDE, END, branch="H")
        bar.advance()
        fold_low = locate_fold(steady, INSIDE, START, branch="L")
        bar.advance()
    energies = run.local_energies()
    omega = params.drive_phase_at(run.times)[1]
    up, down = jumps(run.times, energies.mean(axis=1), sweep)
    return {"times": run.times, "energies": energies, "drive_frequency": omega,
            "fold_low": fold_low, "fold_high": fold_high,
            "jump_up": float(omega[up]), "jump_up_time": float(run.times[up]),
            "jump_down": float(omega[down]), "jump_down_time": float(run.times[down]),
            "rate": rate, "N": params.N, "kappa": params.kappa,
            "gamma": params.mean_gamma, "A": params.drive_amplitude,
            "omega_start": START, "omega_end": END, "noise": NOISE, "dt": DT}


def plot(data: dict[str, Any]):
    from floquet_breathers.plotting.chirp import plot_chirp_run
    from floquet_breathers.plotting.style import OKABE_ITO

    fig = plot_chirp_run(np.asarray(data["times"]), np.asarray(data["energies"]),
                         np.asarray(data["drive_frequency"]), title=(
                             rf"N = {int(data['N'])}, $\kappa$ = {float(data['kappa']):g}, "
                             rf"$\gamma$ = {float(data['gamma']):g}, "
                             rf"A = {float(data['A']):g}; $\omega_d$: "
                             rf"{float(data['omega_start']):g} $\to$ "
                             rf"{float(data['omega_end']):g} $\to$ "
                             rf"{float(data['omega_start']):g} at rate {float(data['rate']):g}"))
    top = fig.axes[0]
    for name, ls, label in (("fold_high", "--", "upper fold"), ("fold_low", ":", "lower fold")):
        top.axhline(float(data[name]), color=OKABE_ITO["green"], ls=ls, lw=1.0,
                    label=f"{label} {float(data[name]):.4f}")
    for name, marker in (("jump_up", "v"), ("jump_down", "^")):
        top.plot(float(data[f"{name}_time"]), float(data[name]), marker, color="k", ms=5,
                 ls="none", label=f"energy {name.replace('jump_', 'jump, sweep ')} at "
                                  rf"$\omega_d$ = {float(data[name]):.3f}")
    fig.legend(*top.get_legend_handles_labels(), loc="outside lower center", ncol=2,
               fontsize=7, frameon=False)
    return fig


SPEC = FigureSpec("ext_chirp_experiment",
                  "beyond the paper: an up-and-down chirped drive on a damped driven hard "
                  "lattice: local energy against site and time under the drive frequency, "
                  "with the single oscillator's folds",
                  compute, plot)
