"""Integrator layer: compiled symplectic splitting schemes and their exact tangent maps."""

from floquet_breathers.integrators.api import (
    IntegrationBlowUp,
    evolve,
    integrate,
    monodromy,
    propagate_tangent,
    symplectic_form,
    symplecticity_error,
)
from floquet_breathers.integrators.schemes import DEFAULT_SCHEME, SCHEMES, Scheme, get_scheme
from floquet_breathers.integrators.trajectory import Trajectory

__all__ = [
    "DEFAULT_SCHEME",
    "SCHEMES",
    "IntegrationBlowUp",
    "Scheme",
    "Trajectory",
    "evolve",
    "get_scheme",
    "integrate",
    "monodromy",
    "propagate_tangent",
    "symplectic_form",
    "symplecticity_error",
]
