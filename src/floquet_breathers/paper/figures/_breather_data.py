"""Shared pieces of the breather figures (paper Secs. 4-6): solve, flatten, embed.

The figure modules ``fig_o2wb_profile``, ``fig_floquetextended``, ``fig_wb3Ofloq_spec``,
``fig_O_wdiv10_profile_floq``, ``fig_O_wdiv20_fft``, ``fig_phonobreather`` and
``fig_bothPage_prof_floq`` all start from an exact breather of the paper's lattice
(kappa = 0.0052, d0 = 2.1087, d2 = 0.6996, wb = 0.98, N = 16) and its Floquet spectrum,
and some embed it in a noisy N = 160 lattice.  This module turns those objects into the
flat dicts of arrays and plain scalars that :mod:`floquet_breathers.paper.reproduce`
saves (complex arrays as real and imaginary parts; numpy scalars as Python ones).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from floquet_breathers.integrators import Trajectory
from floquet_breathers.orbits import Breather, BreatherProblem, find_breather
from floquet_breathers.progress import Progress
from floquet_breathers.spectral.xtdft import site_summed_spectrum
from floquet_breathers.stability import FloquetSpectrum, floquet_spectrum
from floquet_breathers.thermal import ThermalRun, ThermalSetup, noisy_breather

#: Breather frequency and lattice sizes of the paper's breather figures.
WB = 0.98
N_SMALL = 16
N_BIG = 160
#: Noisy systems: mean kinetic energy per site outside a core of CORE sites (as in
#: fig_thermalbreather), seed of the random velocities.
NOISE_KE = 0.002
CORE = 11
SEED = 0


class BreatherFigureError(RuntimeError):
    """A figure's breather did not converge; the message carries the solver's advice."""


def paper_breather(ratio: str, family: str = "in", mode: str = "st", N: int = N_SMALL
                   ) -> Breather:
    """The exact breather ``wb = 0.98``, ``wb/Omega = ratio`` of the paper's lattice.

    Found by :func:`floquet_breathers.orbits.find_breather` (anticontinuous seed, reduced
    Newton shooting with the reversor of ``family``, continuation in kappa if needed).

    Raises
    ------
    BreatherFigureError
        When the solver does not converge (with its status message).
    """
    problem = BreatherProblem.create(WB, ratio, family, mode, N=N)
    breather = find_breather(problem)
    if not breather.converged:
        raise BreatherFigureError(
            f"breather wb = {WB}, wb/Omega = {ratio}, {family}, {mode} did not converge: "
            f"{breather.status}")
    return breather


def breather_spectrum(breather: Breather, extended: bool = False) -> FloquetSpectrum:
    """Floquet spectrum over the common period with the family's reversor (half period)."""
    return floquet_spectrum(breather, extended=extended)


def plain(value: Any) -> Any:
    """A numpy scalar as the Python scalar (ints stay ints in the HDF5 attributes)."""
    if isinstance(value, np.bool_ | bool):
        return bool(value)
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, np.floating):
        return float(value)
    return value


def flat(data: dict[str, Any]) -> dict[str, Any]:
    """Check and clean a figure dict: arrays (complex split into ``_re`` / ``_im``) and
    str / int / float / bool scalars only."""
    out: dict[str, Any] = {}
    for key, value in data.items():
        value = plain(value)
        if isinstance(value, list | tuple):
            value = np.asarray(value)
        if isinstance(value, np.ndarray):
            if value.dtype == bool:
                value = value.astype(np.int8)
            if np.iscomplexobj(value):
                out[f"{key}_re"] = np.ascontiguousarray(value.real)
                out[f"{key}_im"] = np.ascontiguousarray(value.imag)
                continue
            out[key] = value
        elif isinstance(value, str | bool | int | float):
            out[key] = value
        else:
            raise TypeError(f"figure data {key!r} is a {type(value).__name__}; store arrays "
                            "or str / int / float / bool scalars")
    return out


def breather_fields(breather: Breather, prefix: str = "") -> dict[str, Any]:
    """Profile, frequencies, solver record and background of a breather."""
    bg = breather.background()
    problem = breather.problem
    data = {"u0": breather.u0, "p0": breather.p0, "wb": breather.wb, "Omega": breather.Omega,
            "ratio": str(breather.ratio), "period": breather.period,
            "breather_period": problem.breather_period, "N": breather.params.N,
            "family": breather.family, "mode": breather.mode, "center": problem.center_site,
            "coded_sites": problem.sites, "residual": breather.residual,
            "periodicity_error": breather.periodicity_error, "n_steps": breather.n_steps,
            "energy": breather.energy, "kappa": breather.params.kappa,
            "d1": breather.params.d1, "d2": breather.params.d2,
            "band_top": math.sqrt(breather.params.omega0**2 + 4 * breather.params.kappa),
            "background_amplitude": bg.amplitude, "background_relative": bg.relative,
            "background_q": bg.q, "phonobreather": bg.is_phonobreather}
    return {f"{prefix}{k}": v for k, v in data.items()}


def aligned_mode(vector: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray]:
    """``(xi, eta)`` of an eigenvector, times the phase that makes its largest position
    component ``xi_k`` real and positive (rows t, E of the extended system dropped)."""
    v = np.asarray(vector, dtype=complex)
    xi, eta = (v[:n], v[n:2 * n]) if v.size == 2 * n else (v[:n], v[n + 1:2 * n + 1])
    k = int(np.argmax(np.abs(xi)))
    phase = np.exp(-1j * np.angle(xi[k])) if abs(xi[k]) > 0 else 1.0
    return xi * phase, eta * phase


def spectrum_fields(spectrum: FloquetSpectrum, prefix: str = "") -> dict[str, Any]:
    """Multipliers, Krein signs, verdict and the most localized eigenvector."""
    n = spectrum.params.N
    data: dict[str, Any] = {
        "multipliers": spectrum.multipliers, "krein": spectrum.krein.astype(np.int64),
        "localized": spectrum.localized, "participation": spectrum.participation,
        "stability": spectrum.stability, "max_abs": spectrum.max_abs,
        "tolerance": spectrum.tolerance, "stability_direct": spectrum.stability_direct,
        "max_abs_direct": spectrum.max_abs_direct, "extended": spectrum.extended,
        "symplecticity_error": spectrum.symplecticity_error,
        "pairing_error": spectrum.pairing_error, "message": spectrum.message,
        "most_localized": spectrum.most_localized}
    if spectrum.most_localized >= 0:
        index = spectrum.most_localized
        xi, eta = aligned_mode(spectrum.eigenvectors[:, index], n)
        data.update({"mode_lambda": np.array([spectrum.multipliers[index]]),
                     "mode_krein": int(spectrum.krein[index]),
                     "mode_participation": float(spectrum.participation[index]),
                     "mode_xi": xi, "mode_eta": eta})
    if spectrum.extended:
        data["extended_unit_distance"] = spectrum.extended_unit_distance
    return {f"{prefix}{k}": v for k, v in data.items()}


def neighbour_sites(center: int, n: int, neighbours: int = 2) -> np.ndarray:
    """``center - neighbours .. center + neighbours`` on the ring of n sites."""
    return (center + np.arange(-neighbours, neighbours + 1)) % n


def trajectory_fields(trajectory: Trajectory, sites: np.ndarray, prefix: str = ""
                      ) -> dict[str, Any]:
    """Times, the coordinates of ``sites`` and H(t) of a sampled run."""
    return {f"{prefix}t": trajectory.times, f"{prefix}u_sites": trajectory.u[:, sites],
            f"{prefix}sites": np.asarray(sites), f"{prefix}H": trajectory.hamiltonian}


def noisy_run(breather: Breather, setup: ThermalSetup, seed: int = SEED,
              progress: Progress | None = None) -> ThermalRun:
    """The breather embedded at the centre of N = 160 sites, random velocities outside
    its core (paper App. ``app:thermal``, noisy systems); ``progress`` counts the run's
    samples."""
    return noisy_breather(breather.params.with_(N=N_BIG), breather.u0, breather.p0, setup,
                          core=CORE, kinetic_energy=NOISE_KE, seed=seed,
                          source=f"exact breather wb/Omega = {breather.ratio}",
                          progress=progress)


def record_length(periods: int, period: float, sample_dt: float) -> float:
    """``periods * period`` rounded up to a whole number of samples (so the record is not
    shorter than the periods it is meant to resolve)."""
    return math.ceil(periods * period / sample_dt - 1e-9) * sample_dt


def noisy_fields(run: ThermalRun, prefix: str = "noisy_") -> dict[str, Any]:
    """How the noisy run was made and whether the breather survived it."""
    e = run.local_energies()
    fraction = e[:, run.core].sum(axis=1) / e.sum(axis=1)
    data = {"N": run.params.N, "core_sites": int(run.core.sum()),
            "kinetic_energy": NOISE_KE, "seed": int(run.initial.seed),
            "t_therm": run.setup.t_therm, "t_record": run.setup.t_record,
            "sample_dt": run.setup.sample_dt, "core_energy_start": float(fraction[0]),
            "core_energy_end": float(fraction[-1]),
            "max_relative_K_error": run.max_relative_k_error, "status": run.status}
    return {f"{prefix}{k}": v for k, v in data.items()}


#: Time window of the site-summed spectra (lowers the leakage of the strong breather line).
SPECTRUM_WINDOW = "hann"


def windowed_spectrum(u_samples: np.ndarray, sample_dt: float, params: Any,
                      w_range: tuple[float, float], window: str | None = SPECTRUM_WINDOW,
                      **checks: Any) -> tuple[np.ndarray, np.ndarray]:
    """Site-summed spectrum S(w) (:func:`site_summed_spectrum`, Hann window by default)
    kept on ``w_range``."""
    w, power = site_summed_spectrum(u_samples, sample_dt, params=params, window=window,
                                    **checks)
    keep = (w >= w_range[0]) & (w <= w_range[1])
    return w[keep], power[keep]


def replica_lines(wb: float, omega: float, orders: range) -> np.ndarray:
    """``|wb + m Omega|`` for the orders ``m`` (breather line and its replicas)."""
    return np.abs(wb + omega * np.asarray(list(orders), dtype=float))


def band_replicas(band_top: float, omega: float, orders: range, omega0: float = 1.0
                  ) -> np.ndarray:
    """Intervals ``[omega0 + m Omega, band_top + m Omega]`` (first-order replicas of the
    phonon band, ``h = 0``), and their mirror images ``[m Omega - band_top,
    m Omega - omega0]`` where those are positive; shape (k, 2)."""
    rows = []
    for m in orders:
        rows.append((omega0 + m * omega, band_top + m * omega))
        if m > 0:
            rows.append((m * omega - band_top, m * omega - omega0))
    out = np.array([r for r in rows if r[1] > 0], dtype=float)
    return np.clip(out, 0.0, None)


def peak_frequency(w: np.ndarray, power: np.ndarray, near: float, width: float) -> float:
    """Frequency of the largest ``power`` within ``width`` of ``near``."""
    mask = np.abs(w - near) <= width
    if not mask.any():
        raise ValueError(f"no frequency of the spectrum within {width} of {near}")
    return float(w[mask][np.argmax(power[mask])])
