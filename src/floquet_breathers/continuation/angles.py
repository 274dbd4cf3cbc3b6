"""Arguments of the localized Floquet modes on the unit circle: :func:`internal_angles`.

A leaf of the continuation layer: the families record them on every point with events on
(:mod:`.family`), the events locate where one of them meets a band edge (:mod:`.events`).
"""

from __future__ import annotations

import numpy as np

from floquet_breathers.stability import FloquetSpectrum

#: Arguments this close to 0 or pi are not band events (multipliers at +-1).
AXIS_GAP = 1e-4


def internal_angles(spectrum: FloquetSpectrum) -> np.ndarray:
    """Arguments in ``[0, pi]`` of the localized modes on the unit circle (pairs at +-1
    excluded)."""
    lam = spectrum.multipliers
    on_circle = np.abs(np.abs(lam) - 1.0) <= np.maximum(spectrum.thresholds, 1e-9)
    angle = np.abs(np.angle(lam))
    # pairs at +-1 (the phase mode of an unmodulated orbit, events of their own) excluded
    keep = (on_circle & np.asarray(spectrum.localized, bool) & (lam.imag >= 0)
            & (angle > AXIS_GAP) & (angle < np.pi - AXIS_GAP))
    return np.sort(angle[keep])


__all__ = ["AXIS_GAP", "internal_angles"]
