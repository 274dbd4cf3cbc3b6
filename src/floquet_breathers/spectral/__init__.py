"""Spectral layer: phonon bands of the modulated chain and spectra of sampled runs.

* :mod:`.bands` - the unmodulated band ``w_q^2 = omega0^2 + 2 kappa (1 - cos q)`` and the
  first-order replicas ``w = -m Omega + sqrt(omega0^2 + 2 kappa (1 - cos(q + m h)))``
  (:func:`first_order_bands`);
* :mod:`.hill` - exact Floquet-Bloch bands of the Hill problem
  ``(w + m Omega)^2 A_m = [omega0^2 + 2 kappa (1 - cos(q + m h))] A_m
  + (delta/2)(A_{m+1} + A_{m-1})`` with visibilities ``|A_0|^2`` and parametric growth
  rates (:func:`floquet_bloch_bands`, :class:`FloquetBlochBands`), with a uniform damping
  too (``u = exp(-gamma t/2) v``);
* :mod:`.damped_tongues` - the damped zero state's tongue boundaries ``delta_c(Omega)``
  and damping thresholds (:func:`~.damped_tongues.damped_tongues`);
* :mod:`.response_tongues` - those tongues on the drive-frequency axis of a frequency
  response (:func:`~.response_tongues.tongue_intervals`);
* :mod:`.space_modulation` - the static ``L``-band Bloch problem (``Omega = 0``,
  ``h = 2 pi j / L``) and the paper's degenerate perturbation theory (split points,
  ``a``, ``b(q)``);
* :mod:`.xtdft` - the space-time DFT of sampled runs, site-summed spectra and the
  weight fraction of a map near theoretical bands (:func:`xtdft`,
  :func:`band_agreement`).

Sign convention of q (a wave ``cos(q0 n - w0 t)`` appears at ``+q0``): see the
documentation's conventions page.
"""

from floquet_breathers.spectral.bands import first_order_bands, unmodulated_band
from floquet_breathers.spectral.damped_tongues import DampedTongues, damped_tongues
from floquet_breathers.spectral.hill import FloquetBlochBands, floquet_bloch_bands
from floquet_breathers.spectral.xtdft import DispersionMap, band_agreement, xtdft

__all__ = ["DampedTongues", "DispersionMap", "FloquetBlochBands", "band_agreement",
           "damped_tongues", "first_order_bands", "floquet_bloch_bands", "unmodulated_band",
           "xtdft"]
