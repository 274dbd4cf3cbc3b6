"""orbits layer: periodic-orbit problems and solvers (docs/conventions.rst).

* :class:`FrequencyRatio` - ``wb/Omega = m_b/m_m`` (``ratio.py``);
* :class:`BreatherProblem` - lattice, wb, ratio, family ("in" / "quad"), coding (``problem.py``);
* :func:`anticontinuous_seed`, :func:`single_oscillator_orbit` - kappa = 0 seeds (``seeds.py``);
* :func:`oscillator_responses`, :func:`damped_seed` - the single damped driven oscillator's
  coexisting responses and the branch-coded seeds of a damped driven lattice
  (``damped_seeds.py``); :func:`parametric_responses` - its period-doubled responses to
  the parametric modulation alone, the seeds of parametrically sustained breathers
  (``parametric_seeds.py``; shared refinement in ``site_response.py``);
* :func:`newton_shooting` - reduced symmetric or full Newton shooting (``shooting.py``);
* :func:`continue_in_kappa` - natural continuation from kappa = 0 (``continuation_kappa.py``);
* :func:`find_breather` -> :class:`Breather` - the entry function (``breather.py``);
* harmonic balance (``harmonic_balance.py``), used by ``find_breather(method="fourier")``;
* :func:`newton_solve` - the Newton driver of every shooting residual (``newton.py``);
* :class:`TravelingProblem` - step, line indices, fundamental time, Lemma 1
  (``traveling_problem.py``); :func:`find_traveling_breather` -> :class:`TravelingBreather`
  (``traveling.py``); kicked seeds and the Melnikov placement (``traveling_seeds.py``);
  shifts and observables of moving breathers (``moving.py``);
* :func:`load_orbit` - a breather or traveling-breather file, whichever it holds
  (``files.py``).
"""

from floquet_breathers.orbits.breather import Background, Breather, find_breather
from floquet_breathers.orbits.continuation_kappa import continue_in_kappa
from floquet_breathers.orbits.damped_seeds import (
    Response,
    damped_seed,
    frequency_response,
    locate_fold,
    oscillator_responses,
)
from floquet_breathers.orbits.files import load_orbit
from floquet_breathers.orbits.fourier_options import FourierOptions
from floquet_breathers.orbits.newton import NewtonResult, newton_solve
from floquet_breathers.orbits.parametric_seeds import parametric_responses
from floquet_breathers.orbits.problem import (
    FAMILIES,
    MODES,
    BreatherProblem,
    ProblemError,
    parse_coding,
    phonon_resonances,
)
from floquet_breathers.orbits.protocol import OrbitContext, PeriodicOrbit, StateOrbit
from floquet_breathers.orbits.ratio import FrequencyRatio, RatioError
from floquet_breathers.orbits.seeds import (
    SeedError,
    anticontinuous_seed,
    oscillator_frequency,
    single_oscillator_orbit,
)
from floquet_breathers.orbits.shooting import (
    ShootingOptions,
    ShootingResult,
    newton_shooting,
    shooting_residual,
)
from floquet_breathers.orbits.status import SolverStatus
from floquet_breathers.orbits.traveling import (
    TravelingBreather,
    find_traveling_breather,
    traveling_residual,
)
from floquet_breathers.orbits.traveling_problem import (
    CommensurateSet,
    TravelingProblem,
    commensurate_sets,
)
from floquet_breathers.orbits.traveling_seeds import (
    CENTRE_CHOICES,
    KickOptions,
    SeedSearchError,
    kicked_seed,
    place_on_modulation,
)

__all__ = [
    "CENTRE_CHOICES",
    "Response",
    "damped_seed",
    "frequency_response",
    "locate_fold",
    "oscillator_responses",
    "parametric_responses",
    "CommensurateSet",
    "KickOptions",
    "NewtonResult",
    "OrbitContext",
    "PeriodicOrbit",
    "StateOrbit",
    "SeedSearchError",
    "TravelingBreather",
    "TravelingProblem",
    "commensurate_sets",
    "find_traveling_breather",
    "kicked_seed",
    "load_orbit",
    "newton_solve",
    "place_on_modulation",
    "traveling_residual",
    "FAMILIES",
    "MODES",
    "Background",
    "Breather",
    "BreatherProblem",
    "FourierOptions",
    "FrequencyRatio",
    "ProblemError",
    "RatioError",
    "SeedError",
    "ShootingOptions",
    "ShootingResult",
    "SolverStatus",
    "anticontinuous_seed",
    "continue_in_kappa",
    "find_breather",
    "newton_shooting",
    "oscillator_frequency",
    "parse_coding",
    "phonon_resonances",
    "shooting_residual",
    "single_oscillator_orbit",
]
