"""Stability layer: monodromy, Floquet multipliers, Krein signatures, classification.

Entry point: :func:`floquet_spectrum` of a
:class:`~floquet_breathers.orbits.protocol.PeriodicOrbit` (or a raw state) returning a
:class:`FloquetSpectrum`; ``method=`` :class:`Dense`, :class:`Krylov` or :class:`Given`.
"""

from floquet_breathers.stability.classify import (
    OSCILLATORY,
    PERIOD_DOUBLING,
    REAL,
    STABILITY_CLASSES,
    STABLE,
    StabilityVerdict,
    classify_mu,
    classify_multipliers,
    group_multipliers,
    multipliers_from_mu,
    pairing_error,
)
from floquet_breathers.stability.floquet import default_steps, floquet_spectrum
from floquet_breathers.stability.krein import krein_signatures, krein_values
from floquet_breathers.stability.localization import localization
from floquet_breathers.stability.methods import Dense, Given, Krylov, SpectrumMethod
from floquet_breathers.stability.reversible import (
    full_period_monodromy,
    mu_matrix,
    reduced_matrix,
    symplectic_inverse,
)
from floquet_breathers.stability.spectrum import FloquetSpectrum

__all__ = [
    "OSCILLATORY",
    "PERIOD_DOUBLING",
    "REAL",
    "STABILITY_CLASSES",
    "STABLE",
    "Dense",
    "FloquetSpectrum",
    "Given",
    "Krylov",
    "SpectrumMethod",
    "StabilityVerdict",
    "classify_mu",
    "classify_multipliers",
    "default_steps",
    "floquet_spectrum",
    "full_period_monodromy",
    "group_multipliers",
    "krein_signatures",
    "krein_values",
    "localization",
    "multipliers_from_mu",
    "mu_matrix",
    "pairing_error",
    "reduced_matrix",
    "symplectic_inverse",
]
