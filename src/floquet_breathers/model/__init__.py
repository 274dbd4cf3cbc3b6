"""Model layer: parameters, lab-to-scaled conversion, forces, energies (no time stepping)."""

from floquet_breathers.model.energy import (
    acceleration,
    dissipated_power,
    force,
    hamiltonian,
    hamiltonian_time_derivative,
    local_energies,
    onsite_potential,
    phonon_frequency,
)
from floquet_breathers.model.lab import LabParameters, ScaledModel, compare_with_paper, scale
from floquet_breathers.model.params import LatticeParams, ParameterError, linear_lattice

__all__ = [
    "LabParameters",
    "LatticeParams",
    "ParameterError",
    "ScaledModel",
    "acceleration",
    "compare_with_paper",
    "dissipated_power",
    "force",
    "hamiltonian",
    "hamiltonian_time_derivative",
    "linear_lattice",
    "local_energies",
    "onsite_potential",
    "phonon_frequency",
    "scale",
]
