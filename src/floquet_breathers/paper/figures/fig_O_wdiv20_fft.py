"""fig_O_wdiv20_fft: XTDFT of the breather Omega = wb/20, clean N = 16 and noisy N = 160.

Paper Sec. 6.A: the in-phase Sievers-Takeno breather wb = 0.98, Omega = wb/20
(T = 20 T_b = T_m = 128.2).
Top left: XTDFT (paper eq. ``XTDFTdef``) of the exact breather on N = 16 over a whole
number of periods: horizontal lines at wb and wb +- Omega (all the lines of a
T-periodic orbit are multiples of 2 pi / T = Omega), no phonons.
Top right: the same breather embedded in a noisy N = 160 lattice (random velocities,
kinetic energy 0.002 per site outside a core of 11 sites): the phonon band and its
first-order replicas ``omega_q + m Omega`` (dashed) appear.
Bottom: the site-summed spectra of both runs (clean: plain sum, exact lines; noisy:
Hann window) with the lines wb + m Omega and the band replicas.

Quick: clean record 12 T, noisy t_therm = 100 and t_record = 12 T (~1540, frequency
resolution Omega/12); full: 24 T (~3080) for both, t_therm = 1000.  Seconds.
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
    peak_frequency,
    record_length,
    replica_lines,
    windowed_spectrum,
)
from floquet_breathers.paper.registry import FigureSpec
from floquet_breathers.plotting.style import panel_letters, styled
from floquet_breathers.spectral.bands import first_order_bands
from floquet_breathers.spectral.xtdft import xtdft
from floquet_breathers.thermal import ThermalSetup

RATIO = "20"
W_RANGE = (0.86, 1.12)
ORDERS = range(-2, 3)
SAMPLES_PER_PERIOD = 256


def band_level(w: np.ndarray, power: np.ndarray, band: tuple[float, float]) -> float:
    """Largest intensity inside ``band`` relative to the largest overall."""
    inside = (w >= band[0]) & (w <= band[1])
    return float(power[inside].max() / power.max()) if inside.any() else 0.0


def compute(quick: bool) -> dict[str, Any]:
    breather = paper_breather(RATIO)
    spectrum = breather_spectrum(breather)
    params = breather.params
    wb, omega = breather.wb, breather.Omega
    periods = 12 if quick else 24
    # The last sample repeats t = 0 of the next period: drop it so the record is periodic.
    clean = breather.trajectory(n_periods=periods, samples_per_period=SAMPLES_PER_PERIOD)
    u_clean = clean.u[:-1]
    clean_dt = breather.period / SAMPLES_PER_PERIOD
    clean_map = xtdft(u_clean, clean_dt, params=params)
    clean_w, clean_power = windowed_spectrum(u_clean, clean_dt, params, W_RANGE, window=None)

    setup = ThermalSetup(t_therm=100.0 if quick else 1000.0,
                         t_record=record_length(periods, breather.period, 0.5),
                         sample_dt=0.5, dt=0.05)
    run = noisy_run(breather, setup)
    noisy_map = run.dispersion()
    n = run.record_samples()
    noisy_w, noisy_power = windowed_spectrum(run.u[:n], setup.sample_dt, run.params, W_RANGE)

    band = (params.omega0, math.sqrt(params.omega0**2 + 4 * params.kappa))
    data = breather_fields(breather)
    data.update({"stability": spectrum.stability, "max_abs": spectrum.max_abs})
    data.update(noisy_fields(run))
    for prefix, dmap in (("clean_", clean_map), ("noisy_", noisy_map)):
        w, intensity = dmap.cropped(W_RANGE)
        curves = first_order_bands(dmap.q, params.kappa, omega, 0.0, orders=ORDERS,
                                   omega0=params.omega0)
        data.update({f"{prefix}q": dmap.q, f"{prefix}w": w, f"{prefix}intensity": intensity,
                     f"{prefix}band_curves": np.vstack(list(curves.values())),
                     f"{prefix}resolution": dmap.resolution,
                     f"{prefix}t_record": dmap.t_record})
    data.update({
        "clean_spec_w": clean_w, "clean_spec_power": clean_power,
        "noisy_spec_w": noisy_w, "noisy_spec_power": noisy_power,
        "clean_periods": periods, "w_lo": W_RANGE[0], "w_hi": W_RANGE[1],
        "lines": replica_lines(wb, omega, ORDERS), "line_orders": np.array(list(ORDERS)),
        "bands": band_replicas(band[1], omega, ORDERS, params.omega0),
        "clean_peak": peak_frequency(clean_w, clean_power, wb, omega / 2),
        "noisy_peak": peak_frequency(noisy_w, noisy_power, wb, omega / 2),
        "clean_band_level": band_level(clean_w, clean_power, band),
        "noisy_band_level": band_level(noisy_w, noisy_power, band)})
    return flat(data)


@styled
def plot(data: dict[str, Any]):
    from floquet_breathers.paper.plots.breathers import draw_spectrum, draw_xtdft, new_figure

    fig = new_figure((7.0, 5.2))
    grid = fig.add_gridspec(2, 2, height_ratios=[1.0, 0.85])
    ax_clean, ax_noisy = fig.add_subplot(grid[0, 0]), fig.add_subplot(grid[0, 1])
    ax_spec = fig.add_subplot(grid[1, :])
    w_range = (float(data["w_lo"]), float(data["w_hi"]))
    lines = {r"$\omega_b + m\Omega$": data["lines"]}
    for ax, prefix, bands in ((ax_clean, "clean_", False), (ax_noisy, "noisy_", True)):
        draw_xtdft(ax, data[f"{prefix}q"], data[f"{prefix}w"], data[f"{prefix}intensity"],
                   w_range=w_range, lines=lines,
                   band_curves=data[f"{prefix}band_curves"] if bands else None,
                   colorbar=bands, legend=False)
        ax.set_title(rf"$N = {int(data['N'] if prefix == 'clean_' else data['noisy_N'])}$"
                     + (", exact breather" if prefix == "clean_" else ", noisy"))
    handles, labels = ax_noisy.get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside upper center", ncol=2, frameon=False)
    draw_spectrum(ax_spec, data["clean_spec_w"], data["clean_spec_power"], w_range=w_range,
                  label=rf"$N = {int(data['N'])}$, exact breather", color="0.3", legend=False,
                  floor=1e-9)
    draw_spectrum(ax_spec, data["noisy_spec_w"], data["noisy_spec_power"], w_range=w_range,
                  label=rf"$N = {int(data['noisy_N'])}$, noisy (Hann window)",
                  bands=data["bands"], lines=lines, legend="upper left", floor=1e-9,
                  headroom=3)
    panel_letters([ax_clean, ax_noisy, ax_spec])
    return fig

SPEC = FigureSpec("fig_O_wdiv20_fft",
                  "XTDFT and spectra of the breather Omega = wb/20, clean N = 16 and noisy "
                  "N = 160", compute, plot)
