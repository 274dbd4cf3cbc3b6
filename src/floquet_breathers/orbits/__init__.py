"""orbits layer: periodic-orbit problems and solvers (DESIGN.md).

* :class:`FrequencyRatio` - ``wb/Omega = m_b/m_m`` (``ratio.py``);
* :class:`BreatherProblem` - lattice, wb, ratio, family ("in" / "quad"), coding (``problem.py``);
* :func:`anticontinuous_seed`, :func:`single_oscillator_orbit` - kappa = 0 seeds (``seeds.py``);
* :func:`newton_shooting` - reduced symmetric or full Newton shooting (``shooting.py``);
* :func:`continue_in_kappa` - natural continuation from kappa = 0 (``continuation_kappa.py``);
* :func:`find_breather` -> :class:`Breather` - the entry function (``breather.py``);
* harmonic balance (``harmonic_balance.py``), used by ``find_breather(method="fourier")``.
"""

from floquet_breathers.orbits.breather import Background, Breather, find_breather
from floquet_breathers.orbits.continuation_kappa import continue_in_kappa
from floquet_breathers.orbits.problem import (
    FAMILIES,
    MODES,
    BreatherProblem,
    ProblemError,
    parse_coding,
    phonon_resonances,
)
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

__all__ = [
    "FAMILIES",
    "MODES",
    "Background",
    "Breather",
    "BreatherProblem",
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
