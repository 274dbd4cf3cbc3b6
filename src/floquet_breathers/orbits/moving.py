"""Lattice shifts and observables of moving breathers on the ring.

* The shift ``(S_s y)_n = y_{n+s}`` (periodic) on states ``x = (u, p)`` and on the rows of
  tangent maps: an exact traveling breather has ``S_s x(T_F) = x(0)``.  ``S_s`` is a
  permutation acting alike on ``u`` and ``p``, so it is symplectic and ``S_s M`` is
  symplectic with ``M``.
* The energy centre ``X = N/(2 pi) arg sum_n e_n exp(2 pi i n / N)`` (circular mean of the
  local energies, unwrapped in time) and the ring distance of every site to it.
* The co-moving frame of sampled fields (:func:`comoving_frame`).
* Core and wing amplitudes over a sampled run: the largest ``|u_n|`` overall and at ring
  distance ``>= N/3`` from the centre (the wing of a breather whose line crosses a phonon
  band, paper Sec. 4.A), and the energy participation ``P = (sum e)^2 / sum e^2``.

The participation and the energy centre are those of
:mod:`floquet_breathers.model.observables` (one implementation for the orbits, stability
and thermal layers, in the lowest of them: ``orbits/`` cannot import ``thermal/``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from floquet_breathers.model import observables as _observables
from floquet_breathers.model.observables import participation

#: Far sites for the wing: ring distance >= WING_DISTANCE * N from the energy centre.
WING_DISTANCE = 1.0 / 3.0


def shift_states(y: ArrayLike, step: int) -> NDArray[np.float64]:
    """``S_s`` applied to the rows of ``y`` (2N rows: u then p; any number of columns).

    ``(S_s y)_n = y_{n+s}`` on each half, i.e. ``np.roll(half, -s)``.
    """
    y = np.asarray(y, dtype=float)
    half = y.shape[0] // 2
    if y.shape[0] != 2 * half:
        raise ValueError(f"a state has 2N rows (u then p), got {y.shape[0]}")
    if step == 0:
        return y.copy()
    return np.concatenate([np.roll(y[:half], -step, axis=0), np.roll(y[half:], -step, axis=0)])


def energy_centre(energies: ArrayLike, unwrap: bool = True) -> NDArray[np.float64]:
    """Energy centre on the ring (last axis: sites), in sites, unwrapped in time by default.

    :func:`floquet_breathers.model.observables.energy_centre` with ``periodic=True``:
    ``X = N/(2 pi) arg sum_n e_n exp(2 pi i n / N)``.  For a sequence of samples (leading
    axis: time) the result is unwrapped so that a breather crossing the seam keeps moving
    continuously.
    """
    return _observables.energy_centre(energies, periodic=True, unwrap=unwrap)


def ring_distance(n_sites: int, centre: ArrayLike) -> NDArray[np.float64]:
    """``|n - X|`` on the ring for every site and every centre (shape ``X.shape + (N,)``)."""
    c = np.asarray(centre, dtype=float)
    offset = np.arange(n_sites) - c[..., None]
    return np.abs((offset + n_sites / 2) % n_sites - n_sites / 2)


def comoving_frame(values: ArrayLike, times: ArrayLike, velocity: float) -> NDArray[np.float64]:
    """Samples ``f_n(t)`` seen in the frame moving with ``velocity`` sites per unit time.

    ``g_n(t) = f(n + V t, t)`` with the band-limited (Fourier) interpolation of each sample
    over the ring, ``g = IFFT(FFT(f) exp(2 pi i k V t / N))``; at ``t = j T_F`` the shift
    is the integer ``j s`` and exact, so an exact traveling breather looks periodic.
    """
    f = np.asarray(values, dtype=float)
    t = np.asarray(times, dtype=float)
    n = f.shape[-1]
    k = np.fft.fftfreq(n, d=1.0 / n)
    phase = np.exp(2j * np.pi * k[None, :] * velocity * t[:, None] / n)
    return np.real(np.fft.ifft(np.fft.fft(f, axis=-1) * phase, axis=-1))


@dataclass(frozen=True)
class MotionRecord:
    """What a sampled run says about a moving breather.

    Attributes
    ----------
    core_amplitude : float
        ``max |u_n(t)|`` over the samples.
    wing_amplitude : float
        ``max |u_n(t)|`` over sites at ring distance ``>= N/3`` from the energy centre.
    wing_relative : float
        ``wing_amplitude / core_amplitude``.
    participation : float
        Mean energy participation over the samples.
    displacement : float
        Energy-centre displacement from the first to the last sample (sites).
    """

    core_amplitude: float
    wing_amplitude: float
    wing_relative: float
    participation: float
    displacement: float


def motion_record(u: ArrayLike, energies: ArrayLike) -> MotionRecord:
    """The :class:`MotionRecord` of samples ``u`` and local energies (shape ``(S, N)``)."""
    u = np.asarray(u, dtype=float)
    e = np.asarray(energies, dtype=float)
    n = u.shape[-1]
    centre = energy_centre(e)
    far = ring_distance(n, centre) >= WING_DISTANCE * n
    core = float(np.max(np.abs(u)))
    wing = float(np.max(np.abs(u)[far])) if np.any(far) else 0.0
    return MotionRecord(core, wing, wing / core if core > 0 else 0.0,
                        float(np.mean(participation(e))), float(centre[-1] - centre[0]))


__all__ = ["WING_DISTANCE", "MotionRecord", "comoving_frame", "energy_centre", "motion_record",
           "participation",
           "ring_distance", "shift_states"]
