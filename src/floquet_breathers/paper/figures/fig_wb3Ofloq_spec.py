"""fig_wb3Ofloq_spec: Floquet multipliers at Omega = 3 wb and the spectrum in a noisy lattice.

Paper Sec. 5.B: the caption says Omega = 3 wb, the text (and the label, "wb3O") wb = 3
Omega; both readings are drawn side by side.  The in-phase Sievers-Takeno breather
wb = 0.98, N = 16: (a) Omega = 3 wb (wb/Omega = 1/3, T = T_b = 3 T_m), (b) wb = 3 Omega
(the ``alt_*`` data), Krein-coloured multipliers with a zoom at +1; (c, d) site-summed
Fourier spectra of each breather embedded in a noisy N = 160 lattice (random velocities,
mean kinetic energy 0.002 per site, outside a core of 11 sites), with the breather line
and its replicas ``wb + m Omega`` and the first-order phonon band with its replicas
``omega_q + m Omega`` and ``m Omega - omega_q``.
Quick: t_therm = 100, t_record = 800; full: t_therm = 1000, t_record = 3000 (seconds).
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
    replica_lines,
    spectrum_fields,
    windowed_spectrum,
)
from floquet_breathers.paper.registry import FigureSpec
from floquet_breathers.plotting.style import panel_letters, styled
from floquet_breathers.thermal import ThermalSetup

RATIO = "1/3"
ALT_RATIO = "3"
W_RANGE = (0.0, 5.2)
ZOOM = (0.93, 1.05)


ALT_W_RANGE = (0.3, 1.7)


def compute(quick: bool) -> dict[str, Any]:
    breather = paper_breather(RATIO)
    spectrum = breather_spectrum(breather)
    alt_breather = paper_breather(ALT_RATIO)
    alt = breather_spectrum(alt_breather)
    setup = (ThermalSetup(t_therm=100, t_record=800, sample_dt=0.25, dt=0.05) if quick
             else ThermalSetup(t_therm=1000, t_record=3000, sample_dt=0.25, dt=0.05))
    run = noisy_run(breather, setup)
    n = run.record_samples()
    w, power = windowed_spectrum(run.u[:n], setup.sample_dt, run.params, W_RANGE)
    wb, omega = breather.wb, breather.Omega
    resolution = 2 * math.pi / (n * setup.sample_dt)
    alt_run = noisy_run(alt_breather, setup)
    alt_n = alt_run.record_samples()
    alt_w, alt_power = windowed_spectrum(alt_run.u[:alt_n], setup.sample_dt, alt_run.params,
                                         ALT_W_RANGE)
    alt_omega = alt_breather.Omega
    data = breather_fields(breather)
    data.update(spectrum_fields(spectrum))
    data.update(noisy_fields(run))
    data.update({f"alt_{k}": v for k, v in breather_fields(alt_breather).items()
                 if k in ("Omega", "ratio", "period", "energy", "residual")})
    data.update(spectrum_fields(alt, prefix="alt_"))
    data.update({
        "w": w, "power": power, "resolution": resolution, "w_lo": W_RANGE[0],
        "w_hi": W_RANGE[1], "zoom_lo": ZOOM[0], "zoom_hi": ZOOM[1],
        "lines": replica_lines(wb, omega, range(-1, 2)),
        "harmonics": wb * np.array([3.0, 5.0]),
        "bands": band_replicas(data["band_top"], omega, range(-1, 3)),
        "peak_wb": peak_frequency(w, power, wb, 0.3),
        "peak_wb_plus_omega": peak_frequency(w, power, wb + omega, 0.3),
        "alt_w": alt_w, "alt_power": alt_power, "alt_w_lo": ALT_W_RANGE[0],
        "alt_w_hi": ALT_W_RANGE[1], "alt_resolution": 2 * math.pi / (alt_n * setup.sample_dt),
        "alt_lines": replica_lines(wb, alt_omega, range(-2, 3)),
        "alt_bands": band_replicas(data["band_top"], alt_omega, range(-2, 3)),
        "alt_noisy_core_energy_end": noisy_fields(alt_run)["noisy_core_energy_end"]})
    return flat(data)


@styled
def plot(data: dict[str, Any]):
    from floquet_breathers.paper.plots.breathers import (
        draw_spectrum,
        multiplier_inset,
        new_figure,
        zoom_limits,
    )
    from floquet_breathers.plotting.floquet import draw_multipliers

    fig = new_figure((7.0, 5.6))
    grid = fig.add_gridspec(2, 2, height_ratios=[1.15, 1.0])
    axes = [fig.add_subplot(grid[r, c]) for r in range(2) for c in range(2)]
    for ax, prefix, title in ((axes[0], "", r"caption: $\Omega = 3\omega_b$"),
                              (axes[1], "alt_", r"text: $\omega_b = 3\Omega$")):
        re, im, krein = data[f"{prefix}multipliers_re"], data[f"{prefix}multipliers_im"], \
            data[f"{prefix}krein"]
        draw_multipliers(ax, re, im, krein, legend_title=title)
        multiplier_inset(ax, re, im, krein, bounds=(0.12, 0.08, 0.34, 0.40),
                         limits=zoom_limits(re, im), title="zoom at +1")
    draw_spectrum(axes[2], data["w"], data["power"],
                  w_range=(float(data["w_lo"]), float(data["w_hi"])),
                  label=r"$N = 160$, noisy", bands=data["bands"], headroom=4,
                  lines={r"$\omega_b$, $|\omega_b \pm \Omega|$": data["lines"],
                         r"$3\omega_b$, $5\omega_b$": data["harmonics"]},
                  legend="upper right")
    draw_spectrum(axes[3], data["alt_w"], data["alt_power"],
                  w_range=(float(data["alt_w_lo"]), float(data["alt_w_hi"])),
                  label=r"$N = 160$, noisy", bands=data["alt_bands"], headroom=4,
                  lines={r"$\omega_b + m\Omega$": data["alt_lines"]}, legend="upper right")
    panel_letters(axes)
    return fig


SPEC = FigureSpec("fig_wb3Ofloq_spec",
                  "multipliers of the breather Omega = 3 wb and its spectrum in a noisy "
                  "N = 160 lattice", compute, plot)
