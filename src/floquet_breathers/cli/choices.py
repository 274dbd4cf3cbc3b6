"""The names and numbers the command line offers that the library defines (the paper's
lattice, schemes, modes, parameters ...), spelled here so that the flag modules can list
them in ``--help`` without importing the numerics (the library's packages import numpy,
numba and scipy when they load).

Each name is the library's, mirrored: ``tests/test_cli_help.py`` checks every one
against the module that defines it (named in the comment), so they cannot drift apart.
"""

from __future__ import annotations

#: model.params: the paper's lattice, MODULATIONS, BOUNDARIES.
PAPER_KAPPA = 0.0052
PAPER_D0 = 2.1087
PAPER_D2 = 0.6996
MODULATIONS = ("auto", "magnetic", "whole", "harmonic")
BOUNDARIES = ("periodic", "free", "fixed")
#: integrators.schemes: the order of each of SCHEMES, DEFAULT_SCHEME.
SCHEME_ORDERS = {"forest-ruth": 4, "leapfrog": 2, "srkn14a": 6, "srkn6b": 4}
SCHEME_NAMES = tuple(sorted(SCHEME_ORDERS))
DEFAULT_SCHEME = "srkn14a"
#: integrators.tolerance.DEFAULT_TOL.
DEFAULT_TOL = 1e-10
#: integrators.stream.SAVE_CHOICES.
SAVE_CHOICES = ("u", "p", "e", "H", "K")
#: orbits.problem: sorted(MODES), FAMILIES.
MODE_NAMES = ("page-anti", "page-in", "st")
FAMILIES = ("in", "quad")
#: orbits.traveling_seeds.CENTRE_CHOICES.
CENTRE_CHOICES = ("max", "min")
#: stability.krylov.AUTO_KRYLOV_SITES.
AUTO_KRYLOV_SITES = 6000
#: continuation.parameter.PARAMETERS, continuation.options: PREDICTORS, BAND_STOPS.
PARAMETERS = ("wb", "kappa", "d0", "d2", "omega0", "h", "phi", "delta")
#: Continuation parameters of a damped or driven lattice and their short names
#: (continuation.parameter.DISSIPATIVE_FIELDS and ALIASES).
DISSIPATIVE_FIELDS = ("drive_frequency", "drive_amplitude", "damping", "Omega")
DISSIPATIVE_ALIASES = ("omega_d", "A", "gamma")
PREDICTORS = ("secant", "natural", "arclength")
BAND_STOPS = ("never", "band", "replica", "any")
#: thermal.initial.INIT_KINDS, thermal.dispersion.THEORIES.
INIT_KINDS = ("random-positions", "random-velocities")
THERMAL_THEORIES = ("first-order", "exact", "none")
#: Thermostats of ``thermalize`` (thermal.run.THERMOSTATS).
THERMOSTATS = ("none", "langevin")
#: sweeps.panorama.SPEC_FILE, sweeps.stability_map.SPEC_FILE.
PANORAMA_SPEC_FILE = "panorama.json"
STABILITY_MAP_SPEC_FILE = "stability_map.json"

__all__ = ["AUTO_KRYLOV_SITES", "BAND_STOPS", "BOUNDARIES", "CENTRE_CHOICES", "DEFAULT_SCHEME",
           "DEFAULT_TOL", "FAMILIES", "INIT_KINDS", "MODE_NAMES", "MODULATIONS",
           "PANORAMA_SPEC_FILE", "PAPER_D0", "PAPER_D2", "PAPER_KAPPA", "PARAMETERS", "PREDICTORS",
           "SAVE_CHOICES", "SCHEME_NAMES", "SCHEME_ORDERS", "STABILITY_MAP_SPEC_FILE",
           "THERMAL_THEORIES"]
