"""continuation layer: breathers followed in a parameter, with their stability (DESIGN.md).

* :func:`continue_in_frequency` - in ``wb`` at a fixed ratio ``wb/Omega = m_b/m_m``
  (``Omega`` and the common period follow ``wb``);
* :func:`continue_in_parameter` - in ``wb`` or any continuous lattice field (``kappa``,
  ``d2`` ...) at fixed ``wb``;
* :func:`continue_both_ways` - down and up from one start;
* :func:`resume_branch` - extend a saved branch without recomputing it;
* :class:`Branch` - the result (states, Newton records, Floquet multipliers, Krein
  signatures, stability classes, why it stopped) with ``save`` / ``load``;
* :class:`ContinuationOptions` - steps, predictor (secant / natural), stop conditions.
"""

from floquet_breathers.continuation.branch import (
    STOP_CODES,
    Branch,
    BranchEnd,
    BranchPoint,
    point_spectrum,
)
from floquet_breathers.continuation.engine import (
    continue_both_ways,
    continue_in_frequency,
    continue_in_parameter,
    resume_branch,
)
from floquet_breathers.continuation.options import (
    BAND_STOPS,
    PREDICTORS,
    ContinuationError,
    ContinuationOptions,
)
from floquet_breathers.continuation.parameter import PARAMETERS, check_parameter, problem_at

__all__ = [
    "BAND_STOPS",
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
