"""fig_phonobreather: a phonobreather, wb/Omega = 35, past the band-top resonance.

Paper Sec. 6.B: once wb + Omega enters the phonon band, i.e. for
``wb / Omega > wb / (sqrt(omega0^2 + 4 kappa) - wb)`` (about 32.3 for wb = 0.98,
kappa = 0.0052), the in-phase Sievers-Takeno breather (N = 16) carries an extended
q = pi background of comparable amplitude: a phonobreather.  We show wb/Omega = 35
(stable here; 36..40 also converge but are period-doubling unstable).
Top: profile u_n(0) with the background amplitude and wave number
(:meth:`floquet_breathers.orbits.Breather.background`), multipliers as an inset
(Krein-coloured).  Bottom: site-summed spectra of the exact N = 16 orbit (plain sum
over whole periods) and of the breather embedded in a noisy N = 160 lattice, with the
lines wb + m Omega and the first-order band replicas: the upper breather replica
wb + Omega sits inside the band near its top.

Quick: records of 10 T (T = T_m = 224.4, frequency resolution Omega/10), noisy
t_therm = 100; full: 12 T, t_therm = 1000.  A few seconds (the breather is continued in kappa).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from floquet_breathers.paper.figures._breather_data import (
    band_replicas,
    breather_fields,
    breather_spectrum,
    flat,
    noisy_fields,
    noisy_run,
    paper_breather,
    record_length,
    replica_lines,
    spectrum_fields,
    windowed_spectrum,
)
from floquet_breathers.paper.registry import FigureSpec
from floquet_breathers.plotting.style import panel_letters, styled
from floquet_breathers.progress import Progress
from floquet_breathers.thermal import ThermalSetup

RATIO = "35"
W_RANGE = (0.88, 1.08)
ORDERS = range(-3, 4)
SAMPLES_PER_PERIOD = 448


def far_alternation(u0: np.ndarray, coded: np.ndarray) -> float:
    """Share of neighbouring far-site pairs (ring distance >= N/4 from the coded sites)
    with ``u_n u_{n+1} < 0``: 1 for a q = pi background."""
    n = u0.size
    sites = np.arange(n)
    dist = np.min(np.abs(sites[:, None] - np.asarray(coded)[None, :]), axis=1)
    far = np.minimum(dist, n - dist) >= n // 4
    pairs = far & np.roll(far, -1)
    return float(np.mean(u0[pairs] * np.roll(u0, -1)[pairs] < 0)) if pairs.any() else 0.0


def compute(quick: bool, progress: Progress | None = None) -> dict[str, Any]:
    breather = paper_breather(RATIO)
    spectrum = breather_spectrum(breather)
    params = breather.params
    wb, omega = breather.wb, breather.Omega
    periods = 10 if quick else 12
    clean = breather.trajectory(n_periods=periods, samples_per_period=SAMPLES_PER_PERIOD)
    clean_dt = breather.period / SAMPLES_PER_PERIOD
    clean_w, clean_power = windowed_spectrum(clean.u[:-1], clean_dt, params, W_RANGE,
                                             window=None)
    setup = ThermalSetup(t_therm=100.0 if quick else 1000.0,
                         t_record=record_length(periods, breather.period, 0.5),
                         sample_dt=0.5, dt=0.05)
    run = noisy_run(breather, setup, progress=progress)
    n = run.record_samples()
    noisy_w, noisy_power = windowed_spectrum(run.u[:n], setup.sample_dt, run.params, W_RANGE)
    top = math.sqrt(params.omega0**2 + 4 * params.kappa)
    data = breather_fields(breather)
    data.update(spectrum_fields(spectrum))
    data.update(noisy_fields(run))
    data.update({
        "clean_spec_w": clean_w, "clean_spec_power": clean_power,
        "noisy_spec_w": noisy_w, "noisy_spec_power": noisy_power,
        "clean_t_record": periods * breather.period, "w_lo": W_RANGE[0], "w_hi": W_RANGE[1],
        "lines": replica_lines(wb, omega, ORDERS),
        "bands": band_replicas(top, omega, ORDERS, params.omega0),
        "threshold_ratio": wb / (top - wb), "upper_replica_detuning": wb + omega - top,
        "background_alternation": far_alternation(breather.u0, breather.problem.sites),
        "resolution": 2 * math.pi / (periods * breather.period)})
    return flat(data)


@styled
def plot(data: dict[str, Any]):
    from floquet_breathers.paper.plots.breathers import (
        draw_profile,
        draw_spectrum,
        new_figure,
    )
    from floquet_breathers.plotting.floquet import draw_multipliers

    fig = new_figure((7.0, 4.8))
    grid = fig.add_gridspec(2, 2, width_ratios=[1.6, 1.0], height_ratios=[1.0, 1.0])
    ax_profile, ax_mult = fig.add_subplot(grid[0, 0]), fig.add_subplot(grid[0, 1])
    ax_spec = fig.add_subplot(grid[1, :])
    draw_profile(ax_profile, data["u0"], data["p0"], center=int(data["center"]))
    draw_multipliers(ax_mult, data["multipliers_re"], data["multipliers_im"], data["krein"])
    w_range = (float(data["w_lo"]), float(data["w_hi"]))
    draw_spectrum(ax_spec, data["clean_spec_w"], data["clean_spec_power"], w_range=w_range,
                  label=rf"$N = {int(data['N'])}$, exact phonobreather", color="0.3",
                  legend=False, floor=1e-9)
    draw_spectrum(ax_spec, data["noisy_spec_w"], data["noisy_spec_power"], w_range=w_range,
                  label=rf"$N = {int(data['noisy_N'])}$, noisy (Hann window)",
                  bands=data["bands"], lines={r"$\omega_b + m\Omega$": data["lines"]},
                  legend="upper left", floor=1e-9, headroom=3)
    panel_letters([ax_profile, ax_mult, ax_spec])
    return fig

SPEC = FigureSpec("fig_phonobreather",
                  "phonobreather wb/Omega = 35: profile with q = pi background, multipliers, "
                  "spectra", compute, plot)
