"""The package's dissipative branches against AUTO-07p, a peer (marker ``auto``).

AUTO-07p (through the PyPI package ``bifpy``, installed by ``scripts/setup-auto.sh``, run
first by ``bash scripts/test.sh --stage auto``) continues the periodic responses of the
damped driven single cantilever oscillator of the package's model (:mod:`auto_helpers`:
the forcing made autonomous with AUTO's oscillator trick) in the drive frequency across
its bistable range.  Checked against the package:

* AUTO's LP labels (folds of the periodic orbits) at the package's folds to 1e-7 in
  ``omega_d``;
* at drive frequencies AUTO labels (UZ) on the low, middle and high branches: the same
  orbits (state at ``t = 0``), the same verdicts and the same two Floquet multipliers
  (``stability.floquet_spectrum`` of the package's own orbit) to 1e-6, or to the
  resolution of AUTO's fort.9 (6 significant digits: 5e-6 above 1) where that is coarser;
* the damped pairing ``lambda_1 lambda_2 = exp(-gamma T)`` of AUTO's multipliers;
* a dissipative breather of a coupled ring (three cantilevers, ``kappa = 0.005``, one site
  high and two low) continued by AUTO from the package's orbit around its fold: at the UZ
  labels (before and after the fold) the package's Newton shooting keeps AUTO's orbit and
  the six multipliers agree as above; the package's monodromy of AUTO's fold orbit has
  its multiplier at +1 to 1e-6;
* period doubling: the zero state of the parametrically driven damped oscillator (the
  paper's modulation of the magnetic force, depth ``d2``) continued in ``Omega`` across
  its first instability tongue (``Omega`` near ``2 omega_0``): AUTO's PD labels at the
  package's multiplier ``-1`` crossings to 1e-7, and the multipliers inside the tongue.

Without AUTO-07p the tests fail and say how to install it (the stage installs it).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from auto_helpers import (
    AutoBranch,
    ForcedCantilever,
    ParametricCantilever,
    auto_missing,
    continue_in_frequency,
)
from scipy.optimize import brentq

from floquet_breathers.model.params import LatticeParams
from floquet_breathers.orbits.breather import find_breather
from floquet_breathers.orbits.damped_seeds import (
    Response,
    locate_fold,
    oscillator_responses,
    single_site_params,
)
from floquet_breathers.orbits.problem import BreatherProblem
from floquet_breathers.orbits.shooting import ShootingOptions, newton_shooting
from floquet_breathers.stability.floquet import floquet_spectrum

#: The branch: a weakly damped cantilever oscillator under a drive strong enough for a
#: bistable range of its soft resonance (about 0.9707 < omega_d < 0.9808).
GAMMA, AMPLITUDE = 0.01, 0.02
START, END = 0.95, 1.0
INSIDE = 0.975  # bistable: low, middle and high responses
LABELS = (0.96, INSIDE, 0.99)
#: The package's orbits: order-6 scheme, steps well below its default.
OPTIONS = ShootingOptions(dt_max=0.02)

#: The coupled ring: its breather H,L,L from INSIDE down past its fold (about 0.9713) and
#: back on the unstable breather; 0.972 is labeled on both.
RING_KAPPA = 0.005
RING_END = 0.96
RING_LABELS = (0.972,)

#: The parametric case: the paper's modulation depth d2, its first tongue around 2 omega_0.
PARAMETRIC_GAMMA = 0.01
OMEGA_LOW, OMEGA_HIGH, OMEGA_INSIDE = 1.9, 2.1, 2.0
#: Frequencies scanned for the package's -1 crossings before the root is refined.
SCAN = 21

FOLD_TOL = 1e-7
MULTIPLIER_TOL = 1e-6
STATE_TOL = 1e-7


def lattice() -> LatticeParams:
    """Uncoupled cantilever sites (the package's default potential), uniform drive."""
    return LatticeParams(N=3, kappa=0.0, d2=0.0, damping=GAMMA, drive_amplitude=AMPLITUDE,
                         drive_frequency=START)


def package_folds(params: LatticeParams, inside: float, below: float, above: float
                  ) -> list[float]:
    """The package's folds of the bistable range around ``inside``, in increasing
    ``omega_d``: where the high branch of the soft resonance ends (below) and where the
    low one does (above).  Located by :func:`.damped_seeds.locate_fold` today; the one
    place to point at the continuation engine's fold events."""
    return [locate_fold(params, inside, below, "H", tol=1e-9, options=OPTIONS),
            locate_fold(params, inside, above, "L", tol=1e-9, options=OPTIONS)]


def site_block(params: LatticeParams, u0: float, p0: float, period: float) -> np.ndarray:
    """Site 0's 2 x 2 block (rows and columns ``u_0, p_0``) of the monodromy of the orbit
    through ``(u0, p0)`` at site 0, the other sites at rest (uncoupled sites: the monodromy
    is block diagonal)."""
    n = params.N
    u = np.zeros(n)
    p = np.zeros(n)
    u[0], p[0] = u0, p0
    spectrum = floquet_spectrum(params, u, p, period=period,
                                n_steps=2 * math.ceil(period / (2 * OPTIONS.dt_max)))
    return spectrum.monodromy[np.ix_([0, n], [0, n])]


def eigenvalues(block: np.ndarray) -> list[complex]:
    """Eigenvalues sorted by (real, imaginary), as :func:`auto_helpers.forced_multipliers`."""
    return sorted((complex(m) for m in np.linalg.eigvals(block)),
                  key=lambda m: (m.real, m.imag))


def site_multipliers(single: LatticeParams, response: Response, omega: float) -> list[complex]:
    """The two multipliers of site 0 of a single-oscillator response."""
    return eigenvalues(site_block(single.with_(drive_frequency=omega), response.u0,
                                  response.p0, 2 * math.pi / omega))


def parametric_lattice(omega: float = OMEGA_LOW) -> LatticeParams:
    """Uncoupled damped cantilever sites under the paper's modulation (depth d2), no drive."""
    return LatticeParams(N=3, kappa=0.0, damping=PARAMETRIC_GAMMA, Omega=omega)


def zero_state_multipliers(omega: float) -> np.ndarray:
    """Site 0's monodromy block of the zero state at modulation frequency ``omega``."""
    return site_block(parametric_lattice(omega), 0.0, 0.0, 2 * math.pi / omega)


def package_period_doublings(low: float, high: float) -> list[float]:
    """The package's period doublings of the zero state between ``low`` and ``high``: the
    roots of ``det(I + M) = 0`` (a multiplier at -1) of its monodromy, bracketed on a scan
    and refined by Brent's method.  The one place to point at the continuation engine's
    period-doubling events."""
    def crossing(omega: float) -> float:
        return float(np.linalg.det(np.eye(2) + zero_state_multipliers(omega)))

    grid = np.linspace(low, high, SCAN)
    values = [crossing(w) for w in grid]
    return [brentq(crossing, grid[i], grid[i + 1], xtol=1e-13)
            for i in range(SCAN - 1) if values[i] * values[i + 1] < 0]


def printed_resolution(value: float) -> float:
    """Half a unit in the last place of AUTO's fort.9 multipliers (format ES14.5)."""
    if value == 0.0:
        return 0.0
    return 0.5 * 10.0 ** (math.floor(math.log10(abs(value))) - 5)


def assert_multipliers_agree(auto_values, package_values) -> None:
    for a, b in zip(auto_values, package_values, strict=True):
        for x, y in ((a.real, b.real), (a.imag, b.imag)):
            assert abs(x - y) <= max(MULTIPLIER_TOL, printed_resolution(x)), \
                (auto_values, package_values)


def require_auto() -> None:
    missing = auto_missing()
    if missing is not None:
        pytest.fail(missing)


@pytest.fixture(scope="module")
def branch() -> AutoBranch:
    require_auto()
    params = lattice()
    low = oscillator_responses(single_site_params(params), START, OPTIONS)
    assert len(low) == 1, "the start must be outside the bistable range"
    return continue_in_frequency(ForcedCantilever.from_params(params), (low[0].u0, low[0].p0),
                                 START, END, labels=LABELS)


def test_auto_folds_are_the_package_folds(branch):
    auto_folds = sorted(branch.folds)
    assert len(auto_folds) == 2, branch.folds
    ours = package_folds(lattice(), INSIDE, START + 0.01, END - 0.01)
    assert auto_folds[0] < INSIDE < auto_folds[1]
    for theirs, mine in zip(auto_folds, ours, strict=True):
        assert abs(theirs - mine) < FOLD_TOL, (auto_folds, ours)
    # at AUTO's folds a multiplier of the forced oscillator is +1
    for point in branch.of_kind("LP"):
        assert min(abs(m - 1.0) for m in point.multipliers) <= printed_resolution(1.0)


@pytest.mark.parametrize("omega", LABELS)
def test_auto_responses_and_multipliers_are_the_package_ones(branch, omega):
    """Each response AUTO labels at ``omega`` is one the package finds on its own, with
    the same state at t = 0, the same multipliers and the same verdict."""
    single = single_site_params(lattice())
    ours = oscillator_responses(single, omega, OPTIONS)
    theirs = [p for p in branch.of_kind("UZ") if abs(p.omega - omega) < 1e-9]
    assert len(theirs) == len(ours) == (3 if omega == INSIDE else 1)
    for point in theirs:
        match = min(ours, key=lambda r: math.hypot(r.u0 - point.state0[0],
                                                   r.p0 - point.state0[1]))
        assert math.hypot(match.u0 - point.state0[0], match.p0 - point.state0[1]) < STATE_TOL
        multipliers = site_multipliers(single, match, omega)
        assert_multipliers_agree(point.multipliers, multipliers)
        assert point.stable == (max(abs(m) for m in multipliers) < 1.0)
    if omega == INSIDE:  # the hysteresis: stable low and high responses, unstable middle
        verdicts = [p.stable for p in sorted(theirs, key=lambda p: p.max_u)]
        assert verdicts == [True, False, True]


def test_auto_multipliers_pair_as_the_damping_says(branch):
    """``lambda_1 lambda_2 = det M = exp(-gamma T)`` at every point of AUTO's branch."""
    assert len(branch.points) > 50
    for point in branch.points:
        first, second = point.multipliers
        product = first * second
        assert abs(product - math.exp(-GAMMA * point.period)) < 4 * printed_resolution(1.0)


@pytest.fixture(scope="module")
def zero_branch() -> AutoBranch:
    require_auto()
    model = ParametricCantilever.from_params(parametric_lattice())
    return continue_in_frequency(model, (0.0, 0.0), OMEGA_LOW, OMEGA_HIGH,
                                 labels=(OMEGA_INSIDE,))


def test_auto_period_doublings_are_the_package_ones(zero_branch):
    """The edges of the zero state's first parametric tongue: AUTO's PD labels where the
    package's multiplier goes through -1; inside, the same unstable multipliers."""
    auto_pd = sorted(p.omega for p in zero_branch.of_kind("PD"))
    ours = package_period_doublings(OMEGA_LOW, OMEGA_HIGH)
    assert len(auto_pd) == len(ours) == 2, (auto_pd, ours)
    assert auto_pd[0] < OMEGA_INSIDE < auto_pd[1]
    for theirs, mine in zip(auto_pd, ours, strict=True):
        assert abs(theirs - mine) < FOLD_TOL, (auto_pd, ours)
    for point in zero_branch.of_kind("PD"):
        assert min(abs(m + 1.0) for m in point.multipliers) <= printed_resolution(1.0)
    (inside,) = [p for p in zero_branch.of_kind("UZ") if abs(p.omega - OMEGA_INSIDE) < 1e-9]
    multipliers = eigenvalues(zero_state_multipliers(OMEGA_INSIDE))
    assert_multipliers_agree(inside.multipliers, multipliers)
    assert not inside.stable and min(m.real for m in multipliers) < -1.0


def ring_lattice(omega: float = INSIDE) -> LatticeParams:
    """Three coupled cantilevers under the uniform drive of :func:`lattice`."""
    return lattice().with_(kappa=RING_KAPPA, drive_frequency=omega)


def ring_multipliers(params: LatticeParams, u0: np.ndarray, p0: np.ndarray) -> list[complex]:
    """All ``2N`` multipliers of the ring's orbit through ``(u0, p0)``."""
    period = 2 * math.pi / params.drive_frequency
    spectrum = floquet_spectrum(params, u0, p0, period=period,
                                n_steps=2 * math.ceil(period / (2 * OPTIONS.dt_max)))
    return sorted((complex(m) for m in spectrum.multipliers), key=lambda m: (m.real, m.imag))


@pytest.fixture(scope="module")
def ring_branch() -> AutoBranch:
    require_auto()
    problem = BreatherProblem.create(INSIDE, "1", mode="H,L,L", params=ring_lattice())
    breather = find_breather(problem, options=OPTIONS)
    assert breather.status.converged, breather.status.reason
    model = ForcedCantilever.from_params(ring_lattice(), ring=True)
    return continue_in_frequency(model, (breather.u0, breather.p0), INSIDE, RING_END,
                                 labels=RING_LABELS)


def test_auto_breather_branch_of_a_coupled_ring_is_the_packages(ring_branch):
    labeled = ring_branch.of_kind("UZ")
    (fold,) = ring_branch.of_kind("LP")
    assert RING_END < fold.omega < INSIDE
    # the first label before the fold (stable breather), the second after it (unstable)
    assert [p.stable for p in labeled] == [True, False]
    n = ring_lattice().N
    for point in labeled:
        params = ring_lattice(point.omega)
        u0, p0 = np.array(point.state0[:n]), np.array(point.state0[n:])
        problem = BreatherProblem(params, point.omega, "1", "in", (1, 0, 0), first_site=0)
        ours = newton_shooting(problem, u0, p0, form="full", options=OPTIONS)
        assert ours.status.converged, ours.status.reason
        assert max(np.max(np.abs(ours.u0 - u0)), np.max(np.abs(ours.p0 - p0))) < STATE_TOL
        multipliers = ring_multipliers(params, ours.u0, ours.p0)
        assert_multipliers_agree(point.multipliers, multipliers)
        assert point.stable == (max(abs(m) for m in multipliers) < 1.0)
    # at AUTO's fold the package's monodromy of AUTO's orbit has a multiplier at +1
    params = ring_lattice(fold.omega)
    at_fold = ring_multipliers(params, np.array(fold.state0[:n]), np.array(fold.state0[n:]))
    assert min(abs(m - 1.0) for m in at_fold) < MULTIPLIER_TOL
    assert_multipliers_agree(fold.multipliers, at_fold)
