"""The damped driven oscillator written as AUTO-07p problems (the peer of the package's
dissipative branches: ``tests/test_auto_peer.py``, ``benchmarks/bench_auto_ratio.py``).

Not part of the package, which must not depend on AUTO-07p: it is reached through the
PyPI package ``bifpy`` (``scripts/setup-auto.sh`` installs it and ``gfortran``).

The problems are site 0 of the package's damped lattice at ``kappa = 0`` with its default
(cantilever) on-site potential ``V(u) = (omega0^2 - d1) u^2/2 + G(u)``,
``G(u) = 1/d0 - 1/sqrt(u^2 + d0^2)``, under the additive drive (:class:`ForcedCantilever`)

.. math::

    \\ddot u + \\gamma \\dot u + V'(u) = A \\cos(\\omega_d t),

or the parametric one, the paper's modulation of the magnetic force
(:class:`ParametricCantilever`)

.. math::

    \\ddot u + \\gamma \\dot u + (\\omega_0^2 - d_1) u + (1 + d_2 \\cos\\Omega t)\\, G'(u) = 0,

made autonomous with AUTO's standard trick for forced systems (its demo ``frc``): the
drive comes from the nonlinear oscillator

.. math::

    x' = x + \\omega y - x (x^2 + y^2), \\qquad
    y' = -\\omega x + y - y (x^2 + y^2),

whose attracting cycle is ``x = sin(omega t), y = cos(omega t)``, so ``cos(omega t)`` is
``y``.  AUTO continues the periodic orbits of ``(x, y, u, v)`` (problem type 2, period
``PAR(11)`` free) in ``PAR(1) = omega``.  The Jacobian is block triangular, so the four
multipliers are the driven oscillator's two and the drive cycle's ``1`` and
``exp(-2 T)`` (its radial contraction rate is 2); :func:`forced_multipliers` drops the
latter two.

The model is traced by bifpy's ``transpile=True`` path into a compiled AUTO equation file
(one gfortran build per run, a second or two), far faster than its Python callbacks.
"""

from __future__ import annotations

import math
import resource
import shutil
from dataclasses import dataclass, field

import numpy as np
from scipy.integrate import solve_ivp
from scipy.interpolate import CubicSpline

from floquet_breathers.model.params import LatticeParams

#: Harmonics of the starting orbit handed to AUTO (its Newton corrects the rest).
START_HARMONICS = 12
#: AUTO's index of the period (``PAR(11)``), 1-based.
PERIOD_INDEX = 11
#: Tolerance of the closure of the starting orbit's integration.
_START_TOL = 1e-12


def auto_missing() -> str | None:
    """Why AUTO-07p cannot run here (None: ``bifpy`` imports and ``gfortran`` is found)."""
    try:
        import bifpy.auto  # noqa: F401
    except ImportError:
        return "bifpy (AUTO-07p) is not installed: run bash scripts/setup-auto.sh"
    if shutil.which("gfortran") is None:
        return "gfortran is not on PATH: run bash scripts/setup-auto.sh"
    return None


@dataclass(frozen=True)
class CantileverSite:
    """Site 0 of a damped cantilever lattice at ``kappa = 0`` (or a ring of ``sites`` of them
    coupled by ``kappa``) under a drive of frequency ``omega`` (``PAR(1)``) entering
    through ``c = cos(omega t)`` (module docstring).

    Attributes
    ----------
    gamma : float
        Damping ``gamma`` (``PAR(2)``).
    strength : float
        The drive's amplitude (``PAR(3)``): ``A`` of the additive drive, ``d2`` of the
        parametric one.
    stiffness : float
        Harmonic part ``omega0^2 - d1`` of the on-site potential.
    d0 : float
        Magnet distance of the magnetic term ``G(u) = 1/d0 - 1/sqrt(u^2 + d0^2)``.
    kappa : float
        Harmonic coupling of the ring (``sites > 1``).
    sites : int
        Oscillators: 1, or the sites of a periodic ring, all driven alike.
    """

    gamma: float
    strength: float
    stiffness: float
    d0: float
    kappa: float = 0.0
    sites: int = 1

    @property
    def ndim(self) -> int:
        """AUTO's NDIM: the drive cycle's ``x, y`` and every site's ``u, u'``."""
        return 2 + 2 * self.sites

    def magnetic(self, u):
        """``G'(u) = u / (u^2 + d0^2)^(3/2)`` (plain arithmetic: bifpy traces it)."""
        return u / (u * u + self.d0 * self.d0) ** 1.5

    def acceleration(self, u, v, c, gamma, strength):
        """``u''`` at ``(u, u')`` with ``c = cos(omega t)`` (subclasses)."""
        raise NotImplementedError

    def accelerations(self, us, vs, c, gamma, strength) -> list:
        """``u_n''`` of every site: :meth:`acceleration` plus the ring's harmonic bonds
        ``kappa (u_{n+1} + u_{n-1} - 2 u_n)``."""
        out = []
        for n in range(self.sites):
            value = self.acceleration(us[n], vs[n], c, gamma, strength)
            if self.sites > 1:
                value = value + self.kappa * (us[(n + 1) % self.sites] + us[n - 1] - 2 * us[n])
            out.append(value)
        return out

    def rhs(self, state, par):
        """AUTO's right-hand side of ``(x, y, u_0.., v_0..)`` with ``PAR(1..3) = (omega,
        gamma, strength)``; the drive cycle's ``y`` is ``cos(omega t)``."""
        x, y = state[0], state[1]
        us = [state[2 + n] for n in range(self.sites)]
        vs = [state[2 + self.sites + n] for n in range(self.sites)]
        omega, gamma, strength = par[0], par[1], par[2]
        radius2 = x * x + y * y
        return [x + omega * y - x * radius2, -omega * x + y - y * radius2, *vs,
                *self.accelerations(us, vs, y, gamma, strength)]


@dataclass(frozen=True)
class ForcedCantilever(CantileverSite):
    """The additive drive: ``u'' + gamma u' + V'(u) = A cos(omega_d t)``."""

    @classmethod
    def from_params(cls, params: LatticeParams, ring: bool = False) -> ForcedCantilever:
        """Site 0 of ``params``, or with ``ring`` the whole periodic ring (cantilever
        potential, no modulation, harmonic bonds; the same damping, drive amplitude and
        drive phase 0 at every site)."""
        if params.potential_name != "cantilever" or params.is_modulated:
            raise ValueError("the AUTO problem is the unmodulated cantilever oscillator")
        sites = params.N if ring else 1
        gammas, amplitudes = params.gamma[:sites], params.drive_amplitudes[:sites]
        if (np.any(params.drive_site_phases[:sites] != 0.0) or np.ptp(gammas) > 0
                or np.ptp(amplitudes) > 0):
            raise ValueError("the AUTO problem drives every site alike, with phase 0")
        if ring and not (params.is_periodic and params.coupling_alpha == 0
                         and params.coupling_beta == 0 and params.coupling_epsilon == 0):
            raise ValueError("the AUTO ring is periodic with harmonic bonds")
        return cls(float(gammas[0]), float(amplitudes[0]), params.omega0**2 - params.d1,
                   params.d0, params.kappa if ring else 0.0, sites)

    def acceleration(self, u, v, c, gamma, strength):
        """``-gamma u' - (omega0^2 - d1) u - G'(u) + A c``."""
        return -gamma * v - self.stiffness * u - self.magnetic(u) + strength * c


@dataclass(frozen=True)
class ParametricCantilever(CantileverSite):
    """The parametric drive (the paper's AC modulation of the magnetic force):
    ``u'' + gamma u' + (omega0^2 - d1) u + (1 + d2 cos(Omega t)) G'(u) = 0``."""

    @classmethod
    def from_params(cls, params: LatticeParams) -> ParametricCantilever:
        """Site 0 of ``params`` (cantilever potential, ``phi = 0``, no additive drive)."""
        if params.potential_name != "cantilever" or params.is_driven or params.phi != 0.0:
            raise ValueError("the AUTO problem is the undriven cantilever oscillator, phi = 0")
        return cls(float(params.gamma[0]), params.d2, params.omega0**2 - params.d1,
                   params.d0)

    def acceleration(self, u, v, c, gamma, strength):
        """``-gamma u' - (omega0^2 - d1) u - (1 + d2 c) G'(u)``."""
        return -gamma * v - self.stiffness * u - (1.0 + strength * c) * self.magnetic(u)


@dataclass(frozen=True)
class AutoSettings:
    """AUTO-07p constants of the continuation (names as in AUTO's manual).

    Attributes
    ----------
    ntst, ncol : int
        Mesh intervals and collocation points per interval.
    ds, dsmin, dsmax : float
        Initial, smallest and largest arclength step.
    eps : float
        ``EPSL = EPSU``, Newton's relative tolerances on parameters and state.
    epss : float
        Relative tolerance of the special-point (LP, UZ) location.
    nmx : int
        Largest number of steps.
    """

    ntst: int = 60
    ncol: int = 4
    ds: float = 0.002
    dsmin: float = 1e-6
    dsmax: float = 0.01
    eps: float = 1e-10
    epss: float = 1e-8
    nmx: int = 1000

    def as_dict(self, omega_start: float, omega_end: float, ndim: int = 4) -> dict:
        """bifpy's settings dict of a periodic-orbit run in ``omega_d`` between the two."""
        from bifpy import auto

        low, high = sorted((omega_start, omega_end))
        return dict(ips=auto.IPS_PERIODIC_ORBIT, ndim=ndim, npar=PERIOD_INDEX, nmx=self.nmx,
                    ntst=self.ntst, ncol=self.ncol, iad=3, ilp=1, isp=2, iads=1, itmx=9,
                    itnw=7, nwtn=3, jac=0, npr=10 * self.nmx,
                    ds=math.copysign(self.ds, omega_end - omega_start), dsmin=self.dsmin,
                    dsmax=self.dsmax, rl0=low, rl1=high, a0=0.0, a1=1e3,
                    epsl=self.eps, epsu=self.eps, epss=self.epss)


@dataclass(frozen=True)
class AutoPoint:
    """One point of AUTO's branch.

    Attributes
    ----------
    omega, period : float
        ``PAR(1)`` and ``PAR(11)`` (as printed in fort.7: 11 significant digits).
    max_u : float
        ``max u_0(t)`` over the orbit.
    kind : str
        AUTO's label type: ``"LP"``, ``"UZ"``, ``"EP"`` or ``""`` (a regular point).
    stable : bool
        AUTO's verdict (every nontrivial multiplier inside the unit circle).
    multipliers : tuple of complex
        The driven oscillators' ``2 sites`` multipliers (fort.9: 6 significant digits).
    state0 : tuple of float or None
        ``(u_0.., u'_0..)`` at drive phase 0 (package time ``t = 0``) of a labeled point's
        orbit, interpolated from AUTO's mesh; None at a regular point.
    """

    omega: float
    period: float
    max_u: float
    kind: str
    stable: bool
    multipliers: tuple[complex, ...]
    state0: tuple[float, ...] | None = None


@dataclass(frozen=True)
class AutoBranch:
    """AUTO's branch and the CPU seconds its run took (the AUTO subprocess's)."""

    points: tuple[AutoPoint, ...]
    cpu_seconds: float = field(default=0.0)

    def of_kind(self, kind: str) -> list[AutoPoint]:
        """The points labeled ``kind`` (``"LP"``, ``"UZ"`` ...), in branch order."""
        return [p for p in self.points if p.kind == kind]

    @property
    def folds(self) -> list[float]:
        """``omega_d`` of AUTO's LP labels (folds of the periodic orbits)."""
        return [p.omega for p in self.of_kind("LP")]


_KINDS = {"FOLD": "LP", "USER_SPECIFIED_VALUE": "UZ", "END_POINT": "EP",
          "PERIOD_DOUBLING": "PD", "TORUS": "TR", "BRANCH_POINT": "BP"}


def forced_multipliers(multipliers, period: float) -> tuple[complex, ...]:
    """The driven oscillators' multipliers: AUTO's less the drive cycle's ``1`` (its phase)
    and ``exp(-2 T)`` (its radial contraction), sorted by (real, imaginary)."""
    rest = [complex(m) for m in multipliers]
    for trivial in (math.exp(-2.0 * period), 1.0):
        rest.pop(int(np.argmin([abs(m - trivial) for m in rest])))
    return tuple(sorted(rest, key=lambda m: (m.real, m.imag)))


def start_series(model: CantileverSite, omega: float, u0, p0):
    """Fourier coefficients (``START_HARMONICS`` complex ones of every ``u_n``, then of every
    ``u_n'``) of the orbit through ``(u0, p0)`` at ``t = 0``, integrated over one drive
    period."""
    period = 2 * math.pi / omega
    sites = model.sites

    def field_(t, z):
        return [*z[sites:], *model.accelerations(z[:sites], z[sites:], math.cos(omega * t),
                                                 model.gamma, model.strength)]

    samples = 4 * START_HARMONICS + 16
    times = np.arange(samples) * period / samples
    start = np.concatenate([np.ravel(u0), np.ravel(p0)])
    solution = solve_ivp(field_, (0.0, period), start, method="DOP853", t_eval=times,
                         rtol=_START_TOL, atol=_START_TOL)
    coeffs = [np.fft.rfft(row)[:START_HARMONICS] / samples for row in solution.y]
    return [[complex(c) for c in row] for row in coeffs]


def _series(coeffs: list[complex], theta):
    """``sum_k c_k e^{i k theta}`` + conjugate of the real signal (traced arithmetic)."""
    total = coeffs[0].real
    for k in range(1, len(coeffs)):
        total = total + 2 * (coeffs[k].real * math.cos(k * theta)
                             - coeffs[k].imag * math.sin(k * theta))
    return total


def _state_at_drive_phase_zero(orbit) -> tuple[float, ...]:
    """``(u_0.., v_0..)`` where the drive cycle has ``x = 0, y = 1`` (package time 0)."""
    tau = np.asarray(orbit.normalized_time, dtype=float)
    states = np.asarray(orbit.state, dtype=float)
    keep = np.concatenate([[True], np.diff(tau) > 0])  # mesh ends may repeat
    tau, states = tau[keep], states[keep]
    shift = (-math.atan2(states[0, 0], states[0, 1]) / (2 * math.pi)) % 1.0
    values = []
    for column in range(2, states.shape[1]):
        ys = states[:, column].copy()
        ys[-1] = ys[0]  # tau = 1 closes the orbit
        values.append(float(CubicSpline(tau, ys, bc_type="periodic")(shift)))
    return tuple(values)


def continue_in_frequency(model: CantileverSite, start: tuple,
                          omega_start: float, omega_end: float, labels: tuple[float, ...] = (),
                          settings: AutoSettings | None = None) -> AutoBranch:
    """AUTO's branch of periodic responses (period ``2 pi / omega``) in the drive frequency
    ``omega``, from ``omega_start`` to ``omega_end``.

    Parameters
    ----------
    model : CantileverSite
        The oscillator and its drive.
    start : (u0, p0)
        ``(u_n(0), u_n'(0))`` (numbers, or arrays over the ring's sites) of a response at
        ``omega_start`` (e.g. the package's).
    omega_start, omega_end : float
        Where the continuation starts and the other end of its window.
    labels : tuple of float
        Drive frequencies AUTO labels (``UZ``) every time the branch passes them.
    settings : AutoSettings, optional
        AUTO's constants.

    Returns
    -------
    AutoBranch
        Every point with its multipliers; labeled points carry their state at ``t = 0``.
    """
    from bifpy import auto

    settings = settings or AutoSettings()
    coeffs = start_series(model, omega_start, *start)
    period = 2 * math.pi / omega_start

    def stpnt(state, par, tau):
        par[0], par[1], par[2] = omega_start, model.gamma, model.strength
        par[PERIOD_INDEX - 1] = period
        theta = 2 * math.pi * tau
        state[0], state[1] = math.sin(theta), math.cos(theta)
        for i, row in enumerate(coeffs):
            state[2 + i] = _series(row, theta)

    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    result = auto.run(model.rhs, stpnt, settings.as_dict(omega_start, omega_end, model.ndim),
                      icu=[1, PERIOD_INDEX], uzr={1: list(labels)} if labels else None,
                      transpile=True)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    points = []
    for point in (p for branch in result.branches for p in branch.points):
        omega, period_here = point.parameters[0], point.parameters[1]
        orbit = point.periodic_orbit
        points.append(AutoPoint(
            omega=float(omega), period=float(period_here), max_u=float(point.state[2]),
            kind=_KINDS.get(point.point_type.name, ""),
            stable=point.stability == auto.Stability.STABLE,
            multipliers=forced_multipliers(point.floquet_multipliers, period_here),
            state0=_state_at_drive_phase_zero(orbit) if orbit is not None else None))
    return AutoBranch(tuple(points), cpu)
