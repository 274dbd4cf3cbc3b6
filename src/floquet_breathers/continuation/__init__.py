"""continuation layer: breathers followed in a parameter, with their stability
(conventions: docs/conventions.rst).

* :func:`continue_in_frequency` - in ``wb`` at a fixed ratio ``wb/Omega = m_b/m_m``
  (``Omega`` and the common period follow ``wb``);
* :func:`continue_in_parameter` - in ``wb`` or any continuous lattice field (``kappa``,
  ``d2`` ...) at fixed ``wb``;
* :func:`continue_both_ways` - down and up from one start;
* :func:`resume_branch` - extend a saved branch without recomputing it;
* :class:`Branch` - the result (states, Newton records, Floquet multipliers, Krein
  signatures, stability classes, why it stopped) with ``save`` / ``load``;
* :class:`ContinuationOptions` - steps, predictor (secant / natural), stop conditions;
* orbit families (``family.py``): :class:`BreatherFamily`, :class:`TravelingFamily` - what
  the one engine asks of each kind of orbit; traveling breathers continue in ``T_F``,
  ``V_b`` or a lattice field with the spectrum of ``S_s M`` at every point;
* :func:`solve_traveling` - a traveling breather at any lattice by kick, Melnikov
  placement and continuation in kappa and d2 (``traveling_search.py``);
* damped driven orbits continue in ``drive_frequency`` (``omega_d``), ``drive_amplitude``,
  ``damping`` and ``Omega`` too, with their events against the unit circle
  (``dissipative_census.py``); ``response.py`` makes frequency-response curves.
"""

from floquet_breathers.continuation.branch import (
    STOP_CODES,
    Branch,
    BranchEnd,
    point_spectrum,
)
from floquet_breathers.continuation.engine import (
    continue_both_ways,
    continue_in_frequency,
    continue_in_parameter,
    resume_branch,
)
from floquet_breathers.continuation.family import (
    BreatherFamily,
    OrbitFamily,
    TravelingFamily,
    family_of,
    traveling_spectrum,
)
from floquet_breathers.continuation.kappa_path import find_breather_in_family, follow_kappa
from floquet_breathers.continuation.options import (
    BAND_STOPS,
    EVENT_SCOPES,
    PREDICTORS,
    ContinuationError,
    ContinuationOptions,
)
from floquet_breathers.continuation.parameter import (
    PARAMETERS,
    TRAVELING_PARAMETERS,
    check_parameter,
    problem_at,
)
from floquet_breathers.continuation.point import BranchPoint
from floquet_breathers.continuation.traveling_search import TravelingSearch, solve_traveling

__all__ = [
    "find_breather_in_family",
    "follow_kappa",
    "TRAVELING_PARAMETERS",
    "BreatherFamily",
    "OrbitFamily",
    "TravelingFamily",
    "TravelingSearch",
    "family_of",
    "solve_traveling",
    "traveling_spectrum",
    "BAND_STOPS",
    "EVENT_SCOPES",
    "PARAMETERS",
    "PREDICTORS",
    "STOP_CODES",
    "Branch",
    "BranchEnd",
    "BranchPoint",
    "ContinuationError",
    "ContinuationOptions",
    "check_parameter",
    "continue_both_ways",
    "continue_in_frequency",
    "continue_in_parameter",
    "point_spectrum",
    "problem_at",
    "resume_branch",
]
