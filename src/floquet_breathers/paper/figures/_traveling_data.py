"""Shared computations of the traveling-breather figures (``ext_traveling_*``).

The four cases (N = 32, kappa = 0.1, step s = 1, m_b = 9, T_F = 57.84785, so
``V_b = 0.017287``, ``omega_i = 0.97757``; breather width about 5 sites):

* ``free``: unmodulated (``d2 = 0``);
* ``surf_min`` / ``surf_max``: traveling modulation ``h = 2 pi / 32`` with ``m_m = 0``
  (``Omega = h V_b``: the breather rides the wave), ``d2 = 0.4``, centre at a minimum /
  maximum of the wave;
* ``time``: time-only modulation ``h = 0`` with ``m_m = 18`` (``Omega = 2 omega_i``),
  ``d2 = 0.4``, at the Melnikov zero ``"min"`` (the ``"max"`` one stops at d2 ~ 0.37).

Each is found by :func:`floquet_breathers.continuation.solve_traveling` (kick, Melnikov
placement, continuation in d2) and cached for the process, so the existence map starts
its continuations from the same orbits.  :func:`orbit_fields` gives the arrays drawn by
:func:`floquet_breathers.plotting.traveling.plot_traveling_panels`: the energy density over
16 T_F in the lab and the co-moving frame (where the exact orbit repeats), the Floquet
multipliers of S_s M with Krein signatures, and the XTDFT of 2N fundamental times (N in
quick mode) with the resonant lines w = q V_b + m omega_F (breather line m = m_b), the
phonon band, its modulation replicas, the predicted line-band crossings (paper Sec. 4.A: a
wing there) and the measured wing peak.  A few seconds per case (kick, continuation in d2,
spectrum, XTDFT).
"""

from __future__ import annotations

import math
from functools import cache
from typing import Any

import numpy as np

from floquet_breathers.continuation import solve_traveling
from floquet_breathers.model.energy import local_energies, phonon_frequency
from floquet_breathers.orbits import TravelingBreather, TravelingProblem
from floquet_breathers.orbits.moving import comoving_frame
from floquet_breathers.progress import Progress, task
from floquet_breathers.spectral.bands import first_order_bands
from floquet_breathers.spectral.resonant import (
    far_field,
    line_band_crossings,
    line_weight,
    wing_peak,
    wing_window,
)
from floquet_breathers.spectral.xtdft import xtdft

N_SITES = 32
KAPPA = 0.1
T_F = 57.84785
M_B = 9
D2 = 0.4
CASES: dict[str, dict[str, Any]] = {
    "free": {"m_m": 0, "h": 0.0, "d2": 0.0, "centre": "min"},
    "surf_min": {"m_m": 0, "h": 2 * math.pi / N_SITES, "d2": D2, "centre": "min"},
    "surf_max": {"m_m": 0, "h": 2 * math.pi / N_SITES, "d2": D2, "centre": "max"},
    "time": {"m_m": 18, "h": 0.0, "d2": D2, "centre": "min"},
}
#: Fundamental times shown in the space-time panels (and samples per T_F there).
SPACETIME_PERIODS = 16
SPACETIME_SAMPLES = 16


def case_problem(name: str) -> TravelingProblem:
    """The :class:`TravelingProblem` of a named case."""
    case = CASES[name]
    return TravelingProblem.create(1, M_B, case["m_m"], T_F=T_F, N=N_SITES, kappa=KAPPA,
                                   d2=case["d2"], h=case["h"])


@cache
def case_orbit(name: str, quick: bool) -> TravelingBreather:
    """The exact traveling breather of a named case, with the spectrum of ``S_s M``; the
    modulated cases start from the unmodulated one (same kick)."""
    seed = "kick" if name == "free" else case_orbit("free", quick)
    search = solve_traveling(case_problem(name), CASES[name]["centre"], seed=seed,
                             d2_step=0.1 if quick else 0.05)
    if not search.converged:
        raise RuntimeError(f"traveling case {name!r} not found: {search.reason}")
    return search.orbit


def band_curves(q: np.ndarray, orbit: TravelingBreather, w_range: tuple[float, float]
                ) -> tuple[np.ndarray, np.ndarray]:
    """The unmodulated band and the first-order replicas ``m' = +-1`` (both branches) that
    enter ``w_range`` (rows), on the grid ``q``."""
    params = orbit.params
    band = phonon_frequency(params, q)[None, :]
    if not orbit.problem.is_modulated or params.Omega == 0:
        return band, np.zeros((0, q.size))
    rows = []
    for branch in (1, -1):
        for m, curve in first_order_bands(q, params.kappa, params.Omega, params.h, (-1, 1),
                                          params.omega0, branch=branch).items():
            if m == 0 or not np.any((curve >= w_range[0]) & (curve <= w_range[1])):
                continue
            rows.append(curve)
    return band, np.array(rows).reshape(-1, q.size)


def display_window(orbit: TravelingBreather) -> tuple[float, float]:
    """Frequencies shown: from below the breather line to above the phonon band."""
    top = math.sqrt(orbit.params.omega0**2 + 4 * orbit.params.kappa)
    return (orbit.omega_i - 0.18, top + 0.12)


def orbit_fields(orbit: TravelingBreather, quick: bool) -> dict[str, Any]:
    """Arrays and numbers of :func:`~floquet_breathers.plotting.traveling.plot_traveling_panels`.

    The XTDFT record is ``2 N`` fundamental times (``N`` in quick mode) of the exact orbit
    (one integrated ``T_F`` extended by its shift symmetry), sampled often enough that the
    band and three modulation replicas stay below the Nyquist frequency; the same length
    is also integrated (Hann window), where an unstable orbit leaves its lines.  The far
    field (sites at ring distance >= N/3 from the energy centre) gives the wing.
    """
    pr = orbit.problem
    params = orbit.params
    show = orbit.trajectory(n_periods=SPACETIME_PERIODS, samples_per_period=SPACETIME_SAMPLES)
    energy = show.local_energies()
    comoving = comoving_frame(energy, show.times, pr.V_b)
    periods = params.N if quick else 2 * params.N
    per = 256 if params.Omega > 0.5 else 128
    dt = pr.T_F / per
    times, u, p = orbit.shifted_record(periods, per)
    whole = xtdft(u, dt, params=params, longest_period=pr.T_F)
    weight = line_weight(whole, pr.V_b, pr.omega_F)
    # the same length integrated: a stable orbit stays on its lines, an unstable one leaves
    run = orbit.trajectory(n_periods=periods, samples_per_period=per)
    run_weight = line_weight(xtdft(run.u[:-1], dt, params=params, window="hann",
                                   longest_period=pr.T_F), pr.V_b, pr.omega_F)
    window = display_window(orbit)
    far = xtdft(far_field(u, local_energies(params, u, p, times)), dt, params=params,
                longest_period=pr.T_F)
    grid_band, grid_replicas = band_curves(whole.q, orbit, (0.0, math.inf))
    peak = wing_peak(far, np.vstack([grid_band, grid_replicas]), whole.peak,
                     wing_window(params.N, pr.V_b, params.kappa, whole.resolution,
                                 params.omega0))
    crossings = line_band_crossings(pr.V_b, pr.omega_F, params.kappa, m_b=pr.m_b,
                                    step=pr.step, N=params.N, Omega=params.Omega, h=params.h,
                                    replicas=(-1, 0, 1) if pr.is_modulated else (0,),
                                    w_range=window)
    q_band = np.linspace(-math.pi, math.pi, 401)
    band, replicas = band_curves(q_band, orbit, window)
    w_mask = whole.window_mask(window)
    nearest = min(crossings, key=lambda c: abs(c.q - peak.q) + abs(c.w - peak.w) / pr.V_b,
                  default=None)
    mult = orbit.multipliers
    return {
        "N": params.N, "kappa": params.kappa, "d2": params.d2, "h": params.h,
        "Omega": params.Omega, "phi": params.phi, "T_F": pr.T_F, "V_b": pr.V_b,
        "omega_F": pr.omega_F, "omega_i": pr.omega_i, "m_b": pr.m_b, "m_m": pr.m_m,
        "step": pr.step, "setting": pr.setting, "residual": orbit.residual,
        "shift_periodicity_error": orbit.shift_periodicity_error,
        "stability": orbit.stability, "max_abs": orbit.max_abs_multiplier,
        "stability_tolerance": orbit.stability_tolerance,
        "multipliers": np.asarray(mult, complex), "krein": np.asarray(orbit.krein, int),
        "singular_values": np.asarray(orbit.singular_values, float),
        "near_null": orbit.near_null,
        "time_shift_free": float(orbit.free.get("time shift", math.nan)),
        "translation_free": float(orbit.free.get("translation", math.nan)),
        "core_amplitude": orbit.core_amplitude, "wing_amplitude": orbit.wing_amplitude,
        "wing_relative": orbit.wing_relative, "participation": orbit.participation,
        "times": show.times, "energy_lab": energy, "energy_comoving": comoving,
        "u0": orbit.u0, "p0": orbit.p0,
        "xt_q": whole.q, "xt_w": whole.w[w_mask], "xt_intensity": whole.intensity[w_mask],
        "xt_periods": periods, "w_lo": window[0], "w_hi": window[1],
        "line_fraction": weight.fraction, "line_coverage": weight.coverage,
        "line_control": weight.control_fraction,
        "run_line_fraction": run_weight.fraction, "run_line_coverage": run_weight.coverage,
        "band_q": q_band, "band": band, "replicas": replicas,
        "crossings": np.array([[c.q, c.w] for c in crossings]).reshape(-1, 2),
        "crossing_lines": np.array([c.line for c in crossings], dtype=int),
        "crossing_grid_k": np.array([c.grid_k for c in crossings], dtype=int),
        "crossing_detuning": np.array([c.grid_detuning for c in crossings], dtype=float),
        "wing_peak": np.array([peak.q, peak.w]), "wing_peak_k": peak.k,
        "wing_peak_relative": peak.relative,
        "wing_nearest_crossing": (np.array([nearest.q, nearest.w]) if nearest is not None
                                  else np.array([math.nan, math.nan])),
        "wing_q_resolution": 2 * math.pi / params.N, "w_resolution": whole.resolution,
    }


def panel_title(label: str, data: dict[str, Any]) -> str:
    """Suptitle: the case, its Lemma 1 set and the verdict."""
    return (f"{label}: N = {int(data['N'])}, kappa = {float(data['kappa']):g}, d2 = "
            f"{float(data['d2']):g}, h = {float(data['h']):.4g}, Omega = "
            f"{float(data['Omega']):.5g}\ns = {int(data['step'])}, m_b = {int(data['m_b'])}, "
            f"m_m = {int(data['m_m'])}, T_F = {float(data['T_F']):.6g} (V_b = "
            f"{float(data['V_b']):.4g}, omega_i = {float(data['omega_i']):.5g}); "
            f"{data['stability']}, max|lambda| = {float(data['max_abs']):.6g}; wing "
            f"{float(data['wing_relative']):.2g} of the core")


def case_figure(label: str, case: str, head: str, what: str):
    """The :class:`~.registry.FigureSpec` of one case: compute = :func:`orbit_fields` of
    :func:`case_orbit`, plot = the four panels with :func:`panel_title`."""
    from floquet_breathers.paper.registry import FigureSpec

    def compute(quick: bool, progress: Progress | None = None) -> dict[str, Any]:
        with task(progress, 2, f"{case}: the orbit") as steps:
            orbit = case_orbit(case, quick)
            steps.advance(1)
            steps.relabel(f"{case}: runs and spectra")
            data = orbit_fields(orbit, quick)
            steps.advance(1)
        return data

    def plot(data: dict[str, Any]):
        from floquet_breathers.plotting.traveling import plot_traveling_panels

        return plot_traveling_panels({**data, "title": panel_title(head, data)})

    return FigureSpec(label, f"{what}: space-time, S_s M multipliers, resonant-line XTDFT",
                      compute, plot)


__all__ = ["CASES", "KAPPA", "N_SITES", "T_F", "band_curves", "case_orbit", "case_problem",
           "case_figure", "display_window", "orbit_fields", "panel_title"]
