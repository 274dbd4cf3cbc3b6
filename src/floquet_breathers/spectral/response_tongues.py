"""The zero state's parametric instability tongues on the drive-frequency axis of a
frequency response.

A response of the modulated, damped, driven lattice ties the modulation to the drive,
``Omega = omega_d / r`` with ``r = wb/Omega`` of the response
(:data:`~floquet_breathers.continuation.response.RATIO`), so the damped Hill tongues of
:func:`~floquet_breathers.spectral.damped_tongues.damped_tongues`, where the zero state
grows (``delta_c(Omega) < |delta|``), map onto ranges of ``omega_d``: those the response
figure shades.
"""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np
from numpy.typing import ArrayLike

from floquet_breathers.continuation.response import RATIO
from floquet_breathers.model.params import LatticeParams, ParameterError
from floquet_breathers.orbits.ratio import FrequencyRatio
from floquet_breathers.spectral.damped_tongues import damped_tongues


def tongue_intervals(params: LatticeParams, lower: float, upper: float
                     ) -> tuple[list[tuple[float, float]], str]:
    """Ranges of ``omega_d`` in ``[lower, upper]`` where the zero state of the modulated
    lattice is parametrically unstable, and a note saying so (or why there are none).

    With ``Omega = omega_d / r`` (``r = wb/Omega`` of the response,
    :data:`~floquet_breathers.continuation.response.RATIO`) the zero state is unstable
    where ``delta_c(Omega) < |delta|``
    (:meth:`~floquet_breathers.spectral.damped_tongues.DampedTongues.unstable_intervals` at the
    lattice's depth ``delta``), for every tongue order ``n`` whose centre
    ``Omega = 2 bar w / n`` can reach the range.
    """
    if not params.is_modulated:
        return [], "no parametric tongue: the lattice is not modulated"
    depth = abs(params.modulation_depth)
    if depth == 0:
        return [], "no parametric tongue: the on-site modulation depth is 0"
    scale = FrequencyRatio.parse(RATIO).value  # omega_d / Omega
    w_top = float(np.sqrt(params.linear_frequency**2 + 4 * params.kappa))
    n_max = max(1, min(8, int(2 * w_top * scale / lower) + 1))
    try:
        tongues = damped_tongues(params, range(1, n_max + 1))
    except ParameterError as exc:
        return [], f"zero-state tongue not shaded: {exc}"
    spans = [(max(lo * scale, lower), min(hi * scale, upper))
             for lo, hi in tongues.unstable_intervals(depth)]
    spans = [(lo, hi) for lo, hi in spans if lo < hi]
    if not spans:
        return [], (f"the zero state is parametrically stable for omega_d in {lower:g} .. "
                    f"{upper:g} (depth {depth:.4g} below every tongue's threshold)")
    where = ", ".join(f"{lo:.4g} .. {hi:.4g}" for lo, hi in spans)
    return spans, f"zero state parametrically unstable (shaded) for omega_d in {where}"


def inside_intervals(spans: Iterable[tuple[float, float]], omegas: ArrayLike) -> np.ndarray:
    """``True`` at the drive frequencies ``omegas`` inside one of the closed ``spans``."""
    omegas = np.asarray(omegas, float)
    inside = np.zeros(omegas.shape, bool)
    for lo, hi in spans:
        inside |= (omegas >= lo) & (omegas <= hi)
    return inside


def parametric_tongue(params: LatticeParams, omegas: ArrayLike) -> np.ndarray:
    """The ``tongue(params, omegas)`` of
    :func:`~floquet_breathers.plotting.response.plot_response` for the damped Hill
    problem: ``True`` at the drive frequencies ``omegas`` inside a range of
    :func:`tongue_intervals` (computed over the range of ``omegas``; a caller that has the
    ranges already shades them with :func:`inside_intervals`)."""
    omegas = np.asarray(omegas, float)
    spans, _ = tongue_intervals(params, float(omegas.min()), float(omegas.max()))
    return inside_intervals(spans, omegas)


__all__ = ["inside_intervals", "parametric_tongue", "tongue_intervals"]
