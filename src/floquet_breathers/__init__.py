"""floquet-breathers: Floquet breathers in space-time modulated nonlinear lattices.

The main entry points are available at the top level (imported on first use, so
``import floquet_breathers`` stays fast)::

    import floquet_breathers as fb

    params = fb.LatticeParams(N=16)                              # the paper's lattice
    breather = fb.find_breather(fb.BreatherProblem.create(0.98, "10"))
    spectrum = breather.spectrum()                               # = fb.floquet_spectrum(breather)
    branch = fb.continue_in_frequency(breather.problem, 0.96)

=========================  ====================================================
task                       names
=========================  ====================================================
model                      :class:`LatticeParams`, :func:`linear_lattice`,
                           :class:`LabParameters`, :func:`scale`,
                           :func:`parse_potential`, :class:`UserPotential`
simulate                   :func:`integrate`, :func:`evolve`, :func:`monodromy`,
                           :func:`propagate_tangent`, :class:`Trajectory`,
                           :func:`integrate_stream`, :class:`TrajectoryWriter`,
                           :func:`dt_for_tolerance`, :func:`set_threads`,
                           :func:`open_dataset`
breathers                  :class:`BreatherProblem`, :func:`find_breather`,
                           :class:`Breather`, :class:`FrequencyRatio`,
                           :class:`TravelingProblem`, :func:`find_traveling_breather`,
                           :class:`TravelingBreather`
stability                  :func:`floquet_spectrum`, :class:`FloquetSpectrum`
continuation               :func:`continue_in_frequency`,
                           :func:`continue_in_parameter`, :func:`continue_both_ways`,
                           :class:`Branch`, :class:`ContinuationOptions`,
                           :func:`switch_branch`, :func:`continue_event`
bands                      :func:`first_order_bands`, :func:`floquet_bloch_bands`,
                           :func:`bands`, :func:`xtdft`
thermal                    :func:`thermalize`, :class:`ThermalSetup`,
                           :func:`noisy_breather`, :func:`dispersion_experiment`
sweeps                     :func:`run_sweep`, :class:`PanoramaSpec`, :func:`run_panorama`,
                           :class:`StabilityMapSpec`, :func:`run_stability_map`
figures                    :func:`reproduce`
files                      :func:`load` (any result file, by its ``kind``),
                           :func:`open_dataset` (the same file in xarray)
=========================  ====================================================
"""

from __future__ import annotations

import importlib
import os
from typing import TYPE_CHECKING, Any

from floquet_breathers._version import __version__

#: Top-level name -> module that defines it (imported lazily by :func:`__getattr__`).
_EXPORTS: dict[str, str] = {
    "LatticeParams": "floquet_breathers.model.params",
    "linear_lattice": "floquet_breathers.model.params",
    "LabParameters": "floquet_breathers.model.lab",
    "scale": "floquet_breathers.model.lab",
    "integrate": "floquet_breathers.integrators.api",
    "evolve": "floquet_breathers.integrators.api",
    "monodromy": "floquet_breathers.integrators.api",
    "propagate_tangent": "floquet_breathers.integrators.api",
    "Trajectory": "floquet_breathers.integrators.trajectory",
    "BreatherProblem": "floquet_breathers.orbits.problem",
    "FrequencyRatio": "floquet_breathers.orbits.ratio",
    "find_breather": "floquet_breathers.orbits.breather",
    "Breather": "floquet_breathers.orbits.breather",
    "floquet_spectrum": "floquet_breathers.stability.floquet",
    "FloquetSpectrum": "floquet_breathers.stability.spectrum",
    "continue_in_frequency": "floquet_breathers.continuation.engine",
    "continue_in_parameter": "floquet_breathers.continuation.engine",
    "continue_both_ways": "floquet_breathers.continuation.engine",
    "Branch": "floquet_breathers.continuation.branch",
    "ContinuationOptions": "floquet_breathers.continuation.options",
    "first_order_bands": "floquet_breathers.spectral.bands",
    "floquet_bloch_bands": "floquet_breathers.spectral.hill",
    "xtdft": "floquet_breathers.spectral.xtdft",
    "thermalize": "floquet_breathers.thermal.run",
    "ThermalSetup": "floquet_breathers.thermal.run",
    "noisy_breather": "floquet_breathers.thermal.run",
    "dispersion_experiment": "floquet_breathers.thermal.dispersion",
    "run_sweep": "floquet_breathers.sweeps.runner",
    "PanoramaSpec": "floquet_breathers.sweeps.panorama",
    "run_panorama": "floquet_breathers.sweeps.panorama",
    "reproduce": "floquet_breathers.paper.reproduce",
    "parse_potential": "floquet_breathers.model.potentials",
    "UserPotential": "floquet_breathers.model.potentials",
    "integrate_stream": "floquet_breathers.integrators.api",
    "TrajectoryWriter": "floquet_breathers.integrators.stream",
    "dt_for_tolerance": "floquet_breathers.integrators.tolerance",
    "set_threads": "floquet_breathers.integrators.threads",
    "TravelingProblem": "floquet_breathers.orbits.traveling_problem",
    "find_traveling_breather": "floquet_breathers.orbits.traveling",
    "TravelingBreather": "floquet_breathers.orbits.traveling",
    "switch_branch": "floquet_breathers.continuation.switching",
    "continue_event": "floquet_breathers.continuation.two_parameter",
    "StabilityMapSpec": "floquet_breathers.sweeps.stability_map",
    "run_stability_map": "floquet_breathers.sweeps.stability_map",
    "open_dataset": "floquet_breathers.io.hdf5",
}
#: Aliases: top-level name -> (module, attribute).
_ALIASES: dict[str, tuple[str, str]] = {
    "bands": ("floquet_breathers.spectral.hill", "floquet_bloch_bands"),
}

__all__ = [
    "__version__",
    "READERS",
    "Branch",
    "Breather",
    "BreatherProblem",
    "ContinuationOptions",
    "FloquetSpectrum",
    "FrequencyRatio",
    "LabParameters",
    "LatticeParams",
    "PanoramaSpec",
    "StabilityMapSpec",
    "ThermalSetup",
    "Trajectory",
    "TrajectoryWriter",
    "TravelingBreather",
    "TravelingProblem",
    "UserPotential",
    "bands",
    "continue_both_ways",
    "continue_event",
    "continue_in_frequency",
    "continue_in_parameter",
    "dispersion_experiment",
    "dt_for_tolerance",
    "evolve",
    "find_breather",
    "find_traveling_breather",
    "first_order_bands",
    "floquet_bloch_bands",
    "floquet_spectrum",
    "integrate",
    "integrate_stream",
    "linear_lattice",
    "load",
    "monodromy",
    "noisy_breather",
    "open_dataset",
    "parse_potential",
    "propagate_tangent",
    "reproduce",
    "run_panorama",
    "run_stability_map",
    "run_sweep",
    "scale",
    "set_threads",
    "switch_branch",
    "thermalize",
    "xtdft",
]

if TYPE_CHECKING:  # for type checkers and IDEs; at run time the names load on first use
    from floquet_breathers.continuation.branch import Branch
    from floquet_breathers.continuation.engine import (
        continue_both_ways,
        continue_in_frequency,
        continue_in_parameter,
    )
    from floquet_breathers.continuation.options import ContinuationOptions
    from floquet_breathers.continuation.switching import switch_branch
    from floquet_breathers.continuation.two_parameter import continue_event
    from floquet_breathers.integrators.api import (
        evolve,
        integrate,
        integrate_stream,
        monodromy,
        propagate_tangent,
    )
    from floquet_breathers.integrators.stream import TrajectoryWriter
    from floquet_breathers.integrators.threads import set_threads
    from floquet_breathers.integrators.tolerance import dt_for_tolerance
    from floquet_breathers.integrators.trajectory import Trajectory
    from floquet_breathers.io.hdf5 import open_dataset
    from floquet_breathers.model.lab import LabParameters, scale
    from floquet_breathers.model.params import LatticeParams, linear_lattice
    from floquet_breathers.model.potentials import UserPotential, parse_potential
    from floquet_breathers.orbits.breather import Breather, find_breather
    from floquet_breathers.orbits.problem import BreatherProblem
    from floquet_breathers.orbits.ratio import FrequencyRatio
    from floquet_breathers.orbits.traveling import TravelingBreather, find_traveling_breather
    from floquet_breathers.orbits.traveling_problem import TravelingProblem
    from floquet_breathers.paper.reproduce import reproduce
    from floquet_breathers.spectral.bands import first_order_bands
    from floquet_breathers.spectral.hill import floquet_bloch_bands
    from floquet_breathers.spectral.hill import floquet_bloch_bands as bands
    from floquet_breathers.spectral.xtdft import xtdft
    from floquet_breathers.stability.floquet import floquet_spectrum
    from floquet_breathers.stability.spectrum import FloquetSpectrum
    from floquet_breathers.sweeps.panorama import PanoramaSpec, run_panorama
    from floquet_breathers.sweeps.runner import run_sweep
    from floquet_breathers.sweeps.stability_map import StabilityMapSpec, run_stability_map
    from floquet_breathers.thermal.dispersion import dispersion_experiment
    from floquet_breathers.thermal.run import ThermalSetup, noisy_breather, thermalize


#: The reader of every kind of file the toolkit writes (its ``kind`` attribute), as
#: ``"module:attribute"``: imported only when such a file is read.
READERS: dict[str, str] = dict([
    ("Breather", "floquet_breathers.orbits.breather:Breather.load"),
    ("TravelingBreather", "floquet_breathers.orbits.traveling:TravelingBreather.load"),
    ("HarmonicBalanceResult",
     "floquet_breathers.orbits.harmonic_balance:HarmonicBalanceResult.load"),
    ("FloquetSpectrum", "floquet_breathers.stability.spectrum:FloquetSpectrum.load"),
    ("Trajectory", "floquet_breathers.integrators.trajectory:Trajectory.load"),
    ("Branch", "floquet_breathers.continuation.branch:Branch.load"),
    ("EventCurve", "floquet_breathers.continuation.two_parameter:EventCurve.load"),
    ("ResponseCurve", "floquet_breathers.continuation.response:ResponseCurve.load"),
    ("Panorama", "floquet_breathers.sweeps.panorama:Panorama.load"),
    ("StabilityMap", "floquet_breathers.sweeps.stability_map:StabilityMap.load"),
    ("SweepResult", "floquet_breathers.sweeps.jobs:load_dict_result"),
    ("DispersionMap", "floquet_breathers.spectral.xtdft:DispersionMap.load"),
    ("FloquetBlochBands", "floquet_breathers.spectral.hill:FloquetBlochBands.load"),
    ("SpaceModulationSplitting",
     "floquet_breathers.spectral.space_modulation:SpaceModulationSplitting.load"),
    ("ThermalRun", "floquet_breathers.thermal.run:ThermalRun.load"),
    ("FigureData", "floquet_breathers.paper.datafile:load_figure_data"),
])
_registry: list[Any] = []  # the KindRegistry of READERS, made on the first load


def load(path: str | os.PathLike[str]) -> Any:
    """The result stored in ``path``, as the type its ``kind`` attribute names.

    E.g. a :class:`Branch` for a file of ``continue --out``, a :class:`TravelingBreather`
    for ``traveling --out``; a figure's data file or a sweep job's record comes back as a
    dict.  Raises :class:`~floquet_breathers.io.ResultFileError` naming the file and the
    kinds known (:data:`READERS`) for any other file.
    """
    if not _registry:  # imported here: ``import floquet_breathers`` stays light
        from floquet_breathers.io.registry import KindRegistry

        _registry.append(KindRegistry(READERS.items()))
    return _registry[0].load(path)


def __getattr__(name: str) -> Any:
    """Import a top-level entry point on first use (PEP 562)."""
    if name in _EXPORTS:
        module, attribute = _EXPORTS[name], name
    elif name in _ALIASES:
        module, attribute = _ALIASES[name]
    else:
        raise AttributeError(f"module 'floquet_breathers' has no attribute {name!r}")
    value = getattr(importlib.import_module(module), attribute)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
