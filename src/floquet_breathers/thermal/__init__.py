"""Thermal layer: thermalization runs, participation, local-energy distributions, noisy
systems with an embedded breather (paper App. ``app:thermal``)."""

from floquet_breathers.thermal.initial import (
    INIT_KINDS,
    BreatherState,
    InitialRecord,
    InitialStateError,
    core_mask,
    embed_state,
    load_breather_state,
    noisy_breather_state,
    random_state,
)
from floquet_breathers.thermal.observables import (
    EnergyHistogram,
    ExponentialTest,
    ThermalDataError,
    decorrelation_lag,
    energy_histogram,
    exponential_bin_density,
    exponential_test,
    participation,
    temperature,
)
from floquet_breathers.thermal.run import (
    ThermalDiagnosis,
    ThermalRun,
    ThermalSetup,
    ThermalSetupError,
    noisy_breather,
    run_from_state,
    thermalize,
)

__all__ = [
    "INIT_KINDS",
    "BreatherState",
    "EnergyHistogram",
    "ExponentialTest",
    "InitialRecord",
    "InitialStateError",
    "ThermalDataError",
    "ThermalDiagnosis",
    "ThermalRun",
    "ThermalSetup",
    "ThermalSetupError",
    "core_mask",
    "decorrelation_lag",
    "embed_state",
    "energy_histogram",
    "exponential_bin_density",
    "exponential_test",
    "load_breather_state",
    "noisy_breather",
    "noisy_breather_state",
    "participation",
    "random_state",
    "run_from_state",
    "temperature",
    "thermalize",
]
