"""fig_wb3Ofloq_spec: Floquet multipliers at Omega = 3 wb and the spectrum in a noisy lattice.

Paper Sec. 5.B, caption of fig_wb3Ofloq_spec: the in-phase Sievers-Takeno breather
wb = 0.98 with Omega = 3 wb (wb/Omega = 1/3, T = T_b = 3 T_m), N = 16.
Top: its Krein-coloured multipliers (with a zoom at +1).  Bottom: the site-summed
Fourier spectrum of the same breather embedded in a noisy N = 160 lattice (random
velocities, mean kinetic energy 0.002 per site, outside a core of 11 sites), with the
breather line wb, its replicas |wb - Omega|, wb + Omega, and the first-order phonon
band with its replicas ``omega_q + m Omega`` and ``m Omega - omega_q``.

The paper's text (and the label, "wb3O") speaks of wb = 3 Omega instead; that
breather's verdict is computed too (``alt_*``) and shown in the title.
Quick: t_therm = 100, t_record = 800; full: t_therm = 1000, t_record = 3000 (seconds).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from floquet_breathers.figures._breather_data import (
    band_replicas,
    breather_fields,
    breather_spectrum,
    flat,
    noisy_fields,
    noisy_run,
    paper_breather,
    peak_frequency,
    replica_lines,
    spectrum_fields,
    windowed_spectrum,
)
from floquet_breathers.figures.registry import FigureSpec
from floquet_breathers.thermal import ThermalSetup

RATIO = "1/3"
ALT_RATIO = "3"
W_RANGE = (0.0, 5.2)
ZOOM = (0.93, 1.05)


def compute(quick: bool) -> dict[str, Any]:
    breather = paper_breather(RATIO)
    spectrum = breather_spectrum(breather)
    alt = breather_spectrum(paper_breather(ALT_RATIO))
    setup = (ThermalSetup(t_therm=100, t_record=800, sample_dt=0.25, dt=0.05) if quick
             else ThermalSetup(t_therm=1000, t_record=3000, sample_dt=0.25, dt=0.05))
    run = noisy_run(breather, setup)
    n = run.record_samples()
    w, power = windowed_spectrum(run.u[:n], setup.sample_dt, run.params, W_RANGE)
    wb, omega = breather.wb, breather.Omega
    resolution = 2 * math.pi / (n * setup.sample_dt)
    data = breather_fields(breather)
    data.update(spectrum_fields(spectrum))
    data.update(noisy_fields(run))
    data.update({
        "w": w, "power": power, "resolution": resolution, "w_lo": W_RANGE[0],
        "w_hi": W_RANGE[1], "zoom_lo": ZOOM[0], "zoom_hi": ZOOM[1],
        "lines": replica_lines(wb, omega, range(-1, 2)),
        "harmonics": wb * np.array([3.0, 5.0]),
        "bands": band_replicas(data["band_top"], omega, range(-1, 3)),
        "peak_wb": peak_frequency(w, power, wb, 0.3),
        "peak_wb_plus_omega": peak_frequency(w, power, wb + omega, 0.3),
        "alt_ratio": ALT_RATIO, "alt_stability": alt.stability, "alt_max_abs": alt.max_abs})
    return flat(data)


def plot(data: dict[str, Any]):
    from floquet_breathers.plotting.paper_breathers import (
        draw_multipliers,
        draw_spectrum,
        multiplier_inset,
        new_figure,
        verdict,
        zoom_limits,
    )

    fig = new_figure((7.6, 9.8))
    grid = fig.add_gridspec(2, 2, height_ratios=[1.25, 1.0])
    ax_mult = fig.add_subplot(grid[0, :])
    ax_spec, ax_zoom = fig.add_subplot(grid[1, 0]), fig.add_subplot(grid[1, 1])
    re, im, krein = data["multipliers_re"], data["multipliers_im"], data["krein"]
    draw_multipliers(ax_mult, re, im, krein, title=(
        f"$\\Omega = 3\\omega_b$ = {float(data['Omega']):.4g}, $\\omega_b$ = "
        f"{float(data['wb']):g}, in-phase ST breather, N = {int(data['N'])}: "
        f"{verdict(data['stability'], data['max_abs'])}\n"
        f"(the text's reading $\\omega_b = 3\\Omega$: {data['alt_stability']}, "
        f"max|$\\lambda$| = {float(data['alt_max_abs']):.7g})"))
    multiplier_inset(ax_mult, re, im, krein, bounds=(0.03, 0.05, 0.42, 0.42),
                     limits=zoom_limits(re, im), title="zoom at +1")
    lines = {r"$\omega_b$, $|\omega_b \pm \Omega|$": data["lines"],
             r"harmonics $3\omega_b$, $5\omega_b$": data["harmonics"]}
    for ax, w_range, legend in ((ax_spec, (float(data["w_lo"]), float(data["w_hi"])),
                                 "lower center"),
                                (ax_zoom, (float(data["zoom_lo"]), float(data["zoom_hi"])),
                                 False)):
        draw_spectrum(ax, data["w"], data["power"], w_range=w_range,
                      label=f"N = {int(data['noisy_N'])}, noisy", bands=data["bands"],
                      lines=lines, legend=legend)
    ax_zoom.set_title(r"zoom: $\omega_b$ below the phonon band", fontsize=9)
    ax_spec.set_title(
        f"site-summed spectrum (Hann window), noise {float(data['noisy_kinetic_energy']):g}"
        f"/site outside {int(data['noisy_core_sites'])} core sites,\nt_record = "
        f"{float(data['noisy_t_record']):g} ($\\Delta\\omega$ = {float(data['resolution']):.2g});"
        f" the core keeps {100 * float(data['noisy_core_energy_end']):.0f} % of the energy",
        fontsize=8, loc="left")
    return fig


SPEC = FigureSpec("fig_wb3Ofloq_spec",
                  "multipliers of the breather Omega = 3 wb and its spectrum in a noisy "
                  "N = 160 lattice", compute, plot)
