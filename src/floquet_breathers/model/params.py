"""Frozen parameter objects of the modulated Klein-Gordon lattice.

The scaled equations of the paper's cantilever array (paper eq. ``nonlinearscaled``) are

.. math::

    \\ddot u_n = -\\omega_0^2 u_n + d_1 u_n
        - (1 + d_2 \\cos(h n - \\Omega t + \\phi)) \\frac{u_n}{(u_n^2 + d_0^2)^{3/2}}
        + \\kappa (u_{n+1} + u_{n-1} - 2 u_n),  \\qquad d_1 = 1/d_0^3,

with periodic boundaries, sites ``n = 0 .. N-1``.  The toolkit takes any Klein-Gordon
lattice of the form

.. math::

    H = \\sum_n \\Big[\\tfrac12 p_n^2 + V_n(u_n, t)\\Big] + \\sum_b W_b(r_b, t),
    \\qquad r_b = u_{b+1} - u_b,

with the on-site potential in one form used by every kernel,

.. math::

    V_n(u, t) = \\tfrac12 (a + c \\cos\\theta_n)\\, u^2 + (b_0 + b_1 \\cos\\theta_n)\\, G(u),
    \\qquad \\theta_n = h n - \\Omega t + \\phi ,

and the bond energy ``W_b = kappa_b(t) r^2/2 + alpha r^3/3 + beta r^4/4`` with the
stiffness modulation ``kappa_b(t) = kappa (1 + epsilon cos theta_{b+1/2})``,
``theta_{b+1/2} = h (b + 1/2) - Omega t + phi`` (the bond's midpoint).  ``G`` is the
shape of :mod:`floquet_breathers.model.potentials`; ``(a, c, b0, b1)``
(:attr:`LatticeParams.onsite_coefficients`):

* cantilever: ``a = omega0^2 - d1, c = 0, b0 = 1, b1 = d2`` (the modulation acts on the
  magnetic term, as in the paper);
* every other potential (``G`` = the whole static potential ``V``): ``a = 0, b0 = 1`` and
  with the modulation on the whole potential (``modulation="whole"``, default)
  ``c = 0, b1 = delta / omega_lin^2``, or on its harmonic part (``"harmonic"``)
  ``c = delta, b1 = 0``.

``delta`` is therefore always the depth of the linearized equation
``u'' = -(omega_lin^2 + delta cos theta_n) u + ...`` (paper eq. ``linearscaled``;
``delta = d1 d2`` for the cantilever).  Damping and an additive drive
(:mod:`floquet_breathers.model.params` fields ``damping`` / ``quality_factor`` and
``drive_*``) turn it into

.. math::

    \\ddot u_n + \\gamma_n \\dot u_n = -\\partial_u V_n(u_n, t) - \\partial_u \\sum_b W_b
        + A_n \\cos(\\omega_d t + \\psi_n),

with ``gamma_n >= 0`` (one value, per site, or ``omega_lin / Q``); ``gamma = 0, A = 0`` is
the Hamiltonian lattice above.  Ends (``boundary``): ``periodic`` (a ring, bonds
``b = 0..N-1`` with ``u_N = u_0``), ``free`` (bonds ``0..N-2``), ``fixed`` (clamped:
``u_{-1} = u_N = 0``, bonds ``-1..N-1``).
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from floquet_breathers.model.chirp import CHIRP_FIELDS, chirp_phase
from floquet_breathers.model.potentials import (
    Potential,
    PotentialError,
    canonical_spec,
    parse_potential,
)

#: Named potentials (see :mod:`floquet_breathers.model.potentials`; any of them takes
#: parameters, e.g. ``"phi4(beta=-0.1)"``; in Python a ``UserPotential`` object too).
POTENTIALS = ("cantilever", "linear", "phi4", "poly", "morse", "sine-gordon")
#: Where the on-site modulation acts (``"auto"``: the magnetic term of the cantilever,
#: the whole potential otherwise).
MODULATIONS = ("auto", "magnetic", "whole", "harmonic")
#: Ends of the chain.
BOUNDARIES = ("periodic", "free", "fixed")
#: Profiles of the additive drive: A_n = A, psi_n = psi (uniform); psi_n = psi + n pi
#: (staggered); only site K driven ("site:K"); per-site weights and phases (custom).
DRIVE_PROFILES = ("uniform", "staggered", "site:K", "custom")

#: Paper defaults (Sec. 2): kappa = 0.0052, d0 = 2.1087, d2 = 0.6996.
PAPER_KAPPA = 0.0052
PAPER_D0 = 2.1087
PAPER_D2 = 0.6996
#: Largest d0: d0^3 (and so d1 = 1/d0^3) stays inside the floating-point range.
MAX_D0 = 1e100


class ParameterError(ValueError):
    """An invalid model parameter; the message names the field and the valid range."""


def require_params(params: Any, what: str = "params") -> LatticeParams:
    """``params`` when it is a :class:`LatticeParams`; otherwise a TypeError saying what to
    pass (a dict of fields is turned into parameters by ``LatticeParams.from_dict``)."""
    if not isinstance(params, LatticeParams):
        hint = (" (for a dict d of fields pass LatticeParams.from_dict(d))"
                if isinstance(params, dict) else "")
        raise TypeError(f"{what} must be a LatticeParams, e.g. LatticeParams(N=16), got "
                        f"{type(params).__name__}{hint}")
    return params


def _require(condition: bool, message: str) -> None:
    if not condition:
        raise ParameterError(message)


def _finite(name: str, value: Any) -> float:
    try:
        number = float(value)
    except (TypeError, ValueError) as exc:
        raise ParameterError(f"{name} must be a real number, got {value!r}") from exc
    _require(math.isfinite(number), f"{name} must be finite, got {value!r}")
    return number


def _finite_sites(name: str, values: Any, n_sites: int) -> tuple[float, ...]:
    """A per-site tuple of finite numbers of length ``n_sites`` (ParameterError otherwise)."""
    try:
        numbers = tuple(_finite(name, v) for v in values)
    except TypeError as exc:
        raise ParameterError(f"{name} must be a number or {n_sites} numbers (one per site), "
                             f"got {values!r}") from exc
    _require(len(numbers) == n_sites,
             f"{name} must have one value per site (N = {n_sites}), got {len(numbers)}")
    return numbers


def drive_site(profile: str) -> int | None:
    """K of a ``"site:K"`` drive profile (None for the other profiles)."""
    if not profile.startswith("site:"):
        return None
    try:
        return int(profile[5:])
    except ValueError:
        raise ParameterError(f"drive_profile {profile!r}: K of site:K must be an integer site "
                             "index, e.g. site:0") from None


@dataclass(frozen=True)
class LatticeParams:
    """Parameters of a scaled Klein-Gordon lattice (module docstring for the equations).

    Parameters
    ----------
    N : int
        Number of sites, N >= 3.
    kappa : float
        Harmonic coupling constant, kappa >= 0.
    d0 : float
        Scaled distance magnet-electromagnet of the cantilever potential, d0 > 0; d1 =
        1/d0^3 must be < omega0^2.  Also sets the default ``delta`` of ``linear``.
    d2 : float
        Relative AC modulation of the magnetic force (cantilever potential), d2 >= 0.
    omega0 : float
        Linear on-site frequency of the cantilever and linear potentials (1 in scaled
        units); the other potentials set their own (:attr:`linear_frequency`).
    Omega : float
        Modulation angular frequency, Omega >= 0 (0 = static modulation).
    h : float
        Spatial phase step of the modulation (wave number of the modulating wave).
    phi : float
        Phase of the modulation at n = 0, t = 0; phi = 0 puts a modulation maximum at t = 0.
    potential : str or Potential
        ``"cantilever"`` (default), ``"linear"``, ``"phi4(beta=..)"``, ``"morse(D=.., b=..)"``,
        ``"sine-gordon"``, ``"poly(c2=.., c3=.., ...)"`` or a
        :class:`~floquet_breathers.model.potentials.UserPotential`.  Stored in canonical
        text form.
    delta : float or None
        Depth of the on-site modulation of the linearized equations (module docstring).
        ``None``: ``d1 d2`` (the cantilever's linearization) for ``linear``, 0 for the
        other non-cantilever potentials.  Not allowed with the cantilever potential (give
        ``d2 = delta * d0^3`` instead).
    modulation : {"auto", "magnetic", "whole", "harmonic"}
        Where the on-site modulation acts: the cantilever's magnetic term (``magnetic``,
        the only choice there), the whole potential or its harmonic part.
    coupling_epsilon : float
        Relative stiffness modulation of the bonds, 0 <= epsilon < 1.
    coupling_alpha, coupling_beta : float
        Cubic and quartic bond terms (FPU-type coupling) ``alpha r^3/3 + beta r^4/4``.
    boundary : {"periodic", "free", "fixed"}
        Ends of the chain.
    damping : float or tuple of float
        Viscous damping ``gamma >= 0`` of ``u'' + gamma u'``, one value or one per site
        (``0``: no damping).
    quality_factor : float or None
        Quality factor ``Q > 0`` instead of ``damping``: ``gamma = omega_lin / Q`` (not
        with a nonzero ``damping``).
    drive_amplitude, drive_frequency, drive_phase : float
        Additive drive ``A_n cos(omega_d t + psi_n)``: ``A``, ``omega_d > 0`` (when
        ``A != 0``) and ``psi``.
    drive_profile : str
        ``"uniform"`` (``A_n = A, psi_n = psi``), ``"staggered"`` (``psi_n = psi + n pi``),
        ``"site:K"`` (only site ``K`` driven) or ``"custom"`` (``A_n = A w_n``,
        ``psi_n = psi + phi_n`` from ``drive_weights`` and ``drive_phases``).
    drive_weights, drive_phases : tuple of float or None
        Per-site ``w_n`` and ``phi_n`` of the custom profile (None: 1 and 0).
    drive_chirp : tuple of float or None
        A linear sweep of the drive frequency ``(omega_start, omega_end, rate, t_start,
        back)`` (:mod:`floquet_breathers.model.chirp`); ``drive_frequency`` must equal
        ``omega_start``.  A chirped drive has no period: only for time integration.
    """

    N: int = 16
    kappa: float = PAPER_KAPPA
    d0: float = PAPER_D0
    d2: float = PAPER_D2
    omega0: float = 1.0
    Omega: float = 0.0
    h: float = 0.0
    phi: float = 0.0
    potential: str | Potential = "cantilever"
    delta: float | None = field(default=None)
    modulation: str = "auto"
    coupling_epsilon: float = 0.0
    coupling_alpha: float = 0.0
    coupling_beta: float = 0.0
    boundary: str = "periodic"
    damping: float | tuple[float, ...] = 0.0
    quality_factor: float | None = None
    drive_amplitude: float = 0.0
    drive_frequency: float = 0.0
    drive_phase: float = 0.0
    drive_profile: str = "uniform"
    drive_weights: tuple[float, ...] | None = None
    drive_phases: tuple[float, ...] | None = None
    drive_chirp: tuple[float, ...] | None = None

    def __post_init__(self) -> None:
        # any integer type (numpy's too: N read back from a file is np.int64)
        if isinstance(self.N, bool) or not isinstance(self.N, numbers.Real):
            raise ParameterError(f"N must be an integer >= 3, got {self.N!r}")
        _require(float(self.N).is_integer() and self.N >= 3,
                 f"N must be an integer >= 3 (sites of the lattice), got {self.N!r}")
        object.__setattr__(self, "N", int(self.N))  # a plain int (hashes, JSON, HDF5 attrs)
        for name in ("kappa", "d0", "d2", "omega0", "Omega", "h", "phi", "coupling_epsilon",
                     "coupling_alpha", "coupling_beta"):
            object.__setattr__(self, name, _finite(name, getattr(self, name)))
        _require(self.kappa >= 0, f"kappa must be >= 0, got {self.kappa}")
        _require(0 < self.d0 <= MAX_D0, f"d0 must be > 0 and <= {MAX_D0:g} (d1 = 1/d0^3 and "
                 f"d0^3 must be numbers), got {self.d0}")
        _require(self.d2 >= 0, f"d2 must be >= 0 (relative AC amplitude), got {self.d2}")
        _require(self.omega0 > 0, f"omega0 must be > 0, got {self.omega0}")
        _require(self.Omega >= 0, f"Omega must be >= 0, got {self.Omega}")
        _require(0.0 <= self.coupling_epsilon < 1.0,
                 f"coupling_epsilon must be in [0, 1) so the bond stiffness stays positive, got "
                 f"{self.coupling_epsilon}")
        _require(self.boundary in BOUNDARIES,
                 f"boundary must be one of {', '.join(BOUNDARIES)}, got {self.boundary!r}")
        _require(self.modulation in MODULATIONS,
                 f"modulation must be one of {', '.join(MODULATIONS)}, got {self.modulation!r}")
        try:
            spec = canonical_spec(self.potential)
        except PotentialError as exc:
            raise ParameterError(str(exc)) from None
        object.__setattr__(self, "potential", spec)
        name = self.potential_name
        if self.delta is not None:
            object.__setattr__(self, "delta", _finite("delta", self.delta))
            _require(name != "cantilever",
                     "delta is the depth of a non-cantilever potential; for the cantilever "
                     f"potential give d2 = delta * d0^3 = {self.delta * self.d0**3:.6g} instead")
        if name == "cantilever":
            _require(self.modulation in ("auto", "magnetic"),
                     f"the cantilever potential is modulated on its magnetic term (d2); "
                     f"modulation={self.modulation!r} is for the other potentials")
            _require(self.d1 < self.omega0**2,
                     f"d1 = 1/d0^3 = {self.d1:.4g} must be < omega0^2 = {self.omega0**2:.4g} "
                     "(otherwise u = 0 is unstable); increase d0")
        else:
            _require(self.modulation != "magnetic",
                     "modulation='magnetic' is the cantilever's; use 'whole' or 'harmonic'")
            _require(name == "linear" or self.omega0 == 1.0,
                     f"omega0 applies to the cantilever and linear potentials; the "
                     f"{name} potential sets its own linear frequency through its parameters")
            w2 = self.linear_frequency**2
            _require(abs(self.modulation_depth) < w2,
                     f"|delta| = {abs(self.modulation_depth):.4g} must be < omega_lin^2 = "
                     f"{w2:.4g} so that the on-site stiffness stays positive")
        self._check_dissipation()

    def _check_dissipation(self) -> None:
        """Validate (and normalize) the damping and drive fields."""
        if isinstance(self.damping, int | float | str) or np.ndim(self.damping) == 0:
            gamma = _finite("damping", self.damping)
            _require(gamma >= 0, f"damping must be >= 0 (gamma of u'' + gamma u'), got {gamma}")
            object.__setattr__(self, "damping", gamma)
        else:
            gammas = _finite_sites("damping", self.damping, self.N)
            _require(min(gammas) >= 0,
                     f"damping must be >= 0 at every site, got {min(gammas)}")
            object.__setattr__(self, "damping", gammas)
        if self.quality_factor is not None:
            q = _finite("quality_factor", self.quality_factor)
            _require(q > 0, f"quality_factor Q must be > 0 (gamma = omega_lin / Q), got {q}")
            _require(not np.any(np.asarray(self.damping)),
                     "give the damping either as damping (gamma) or as quality_factor (Q = "
                     "omega_lin / gamma), not both")
            object.__setattr__(self, "quality_factor", q)
        for name in ("drive_amplitude", "drive_frequency", "drive_phase"):
            object.__setattr__(self, name, _finite(name, getattr(self, name)))
        _require(self.drive_frequency >= 0,
                 f"drive_frequency must be >= 0, got {self.drive_frequency}")
        _require(self.drive_amplitude == 0 or self.drive_frequency > 0,
                 f"drive_frequency must be > 0 with drive_amplitude = {self.drive_amplitude:g} "
                 "(a static force shifts the equilibrium; give omega_d > 0 or A = 0)")
        site = drive_site(self.drive_profile)
        if site is not None:
            _require(0 <= site < self.N, f"drive_profile site:{site}: K must be a site "
                     f"0..{self.N - 1} of the N = {self.N} lattice")
        else:
            _require(self.drive_profile in DRIVE_PROFILES,
                     f"drive_profile must be one of {', '.join(DRIVE_PROFILES)}, got "
                     f"{self.drive_profile!r}")
        for name in ("drive_weights", "drive_phases"):
            values = getattr(self, name)
            if values is not None:
                _require(self.drive_profile == "custom",
                         f"{name} belongs to drive_profile='custom', not "
                         f"{self.drive_profile!r}")
                object.__setattr__(self, name, _finite_sites(name, values, self.N))
        if self.drive_chirp is not None:
            self._check_chirp(self.drive_chirp)

    def _check_chirp(self, chirp: Any) -> None:
        try:
            values = tuple(_finite("drive_chirp", v) for v in chirp)
        except TypeError as exc:
            raise ParameterError(f"drive_chirp must be {len(CHIRP_FIELDS)} numbers "
                                 f"{CHIRP_FIELDS}, got {chirp!r}") from exc
        _require(len(values) == len(CHIRP_FIELDS),
                 f"drive_chirp must be {len(CHIRP_FIELDS)} numbers {CHIRP_FIELDS}, got "
                 f"{len(values)}")
        start, end, rate, _, back = values
        _require(start > 0 and end > 0 and start != end,
                 f"drive_chirp: omega_start and omega_end must be > 0 and differ, got {start:g}"
                 f" and {end:g}")
        _require(rate > 0, f"drive_chirp: rate |d omega/dt| must be > 0, got {rate:g}")
        _require(back in (0.0, 1.0), f"drive_chirp: back must be 0 or 1, got {back:g}")
        _require(self.drive_amplitude != 0, "drive_chirp sweeps the additive drive: give a "
                                            "drive_amplitude != 0")
        _require(self.drive_frequency == start,
                 f"drive_frequency = {self.drive_frequency:g} must equal the chirp's "
                 f"omega_start = {start:g} (the frequency before the sweep)")
        object.__setattr__(self, "drive_chirp", values)

    # -- the model --------------------------------------------------------------------------
    @property
    def onsite(self) -> Potential:
        """The on-site shape ``G`` as a :class:`~floquet_breathers.model.potentials.Potential`."""
        return parse_potential(self.potential, self.d0, self.omega0)

    @property
    def potential_name(self) -> str:
        """``"cantilever"``, ``"linear"``, ``"phi4"``, ``"poly"``, ``"morse"``,
        ``"sine-gordon"`` or ``"user"``."""
        return self.onsite.name

    @property
    def modulation_target(self) -> str:
        """Where the on-site modulation acts: ``magnetic``, ``whole`` or ``harmonic``."""
        if self.modulation != "auto":
            return self.modulation
        return "magnetic" if self.potential_name == "cantilever" else "whole"

    @property
    def d1(self) -> float:
        """Linear magnetic softening d1 = 1/d0^3."""
        return 1.0 / self.d0**3

    @property
    def modulation_depth(self) -> float:
        """delta of the linearized equations (paper eq. ``linearscaled``; module docstring)."""
        if self.potential_name == "cantilever":
            return self.d2 * self.d1
        if self.delta is not None:
            return self.delta
        return self.d2 * self.d1 if self.potential_name == "linear" else 0.0

    @property
    def linear_frequency(self) -> float:
        """omega_lin = sqrt(V''(0)) of the static on-site potential."""
        if self.potential_name == "cantilever":
            return self.omega0
        return math.sqrt(self.onsite.curvature_at_zero())

    @property
    def onsite_coefficients(self) -> tuple[float, float, float, float]:
        """(a, c, b0, b1) of ``V_n = (a + c cos theta_n) u^2/2 + (b0 + b1 cos theta_n) G(u)``."""
        if self.potential_name == "cantilever":
            return self.omega0**2 - self.d1, 0.0, 1.0, self.d2
        delta = self.modulation_depth
        if self.modulation_target == "harmonic":
            return 0.0, delta, 1.0, 0.0
        return 0.0, 0.0, 1.0, delta / self.linear_frequency**2

    @property
    def is_linear(self) -> bool:
        """Harmonic on-site potential and harmonic bonds: a linear lattice."""
        return (self.onsite.is_harmonic and self.coupling_alpha == 0.0
                and self.coupling_beta == 0.0)

    @property
    def onsite_modulated(self) -> bool:
        """The on-site potential depends on theta_n (c or b1 nonzero)."""
        _, c, _, b1 = self.onsite_coefficients
        return c != 0.0 or b1 != 0.0

    @property
    def is_modulated(self) -> bool:
        """Some term (on-site or bond) depends on the modulation phase."""
        return self.onsite_modulated or (self.coupling_epsilon != 0.0 and self.kappa != 0.0)

    @property
    def has_odd_force(self) -> bool:
        """``u -> -u`` is a symmetry (even on-site potential, no cubic bond term): the
        in-quadrature reversor ``(u, p, t) -> (-u, p, -t)`` exists."""
        return self.onsite.is_even and self.coupling_alpha == 0.0

    @property
    def is_periodic(self) -> bool:
        return self.boundary == "periodic"

    @property
    def modulation_period(self) -> float:
        """T_m = 2 pi / Omega (inf for a static modulation)."""
        return math.inf if self.Omega == 0 else 2 * math.pi / self.Omega

    @property
    def band_edges(self) -> tuple[float, float]:
        """Unmodulated bulk phonon band [omega_lin, sqrt(omega_lin^2 + 4 kappa)]."""
        w = self.linear_frequency
        return w, math.sqrt(w**2 + 4 * self.kappa)

    # -- damping and drive ---------------------------------------------------------------------
    @property
    def gamma(self) -> np.ndarray:
        """Damping ``gamma_n`` of every site (``omega_lin / Q`` with a quality factor)."""
        if self.quality_factor is not None:
            return np.full(self.N, self.linear_frequency / self.quality_factor)
        return np.broadcast_to(np.asarray(self.damping, dtype=np.float64), (self.N,)).copy()

    @property
    def mean_gamma(self) -> float:
        """The damping averaged over the sites, ``sum_n gamma_n / N`` (the ``gamma`` of
        summaries, titles and the pairing radius ``exp(-gamma T / 2)``; exact for one
        damping at every site)."""
        return float(np.mean(self.gamma))

    @property
    def is_damped(self) -> bool:
        """Some site is damped (gamma_n > 0)."""
        return self.quality_factor is not None or bool(np.any(np.asarray(self.damping)))

    @property
    def is_driven(self) -> bool:
        """An additive drive acts on some site (A_n != 0)."""
        return bool(np.any(self.drive_amplitudes))

    @property
    def is_hamiltonian(self) -> bool:
        """Neither damped nor driven: the Hamiltonian lattice."""
        return not (self.is_damped or self.is_driven)

    @property
    def drive_amplitudes(self) -> np.ndarray:
        """``A_n`` of the additive drive ``A_n cos(omega_d t + psi_n)`` (N values)."""
        amplitude = np.zeros(self.N)
        site = drive_site(self.drive_profile)
        if site is not None:
            amplitude[site] = self.drive_amplitude
        elif self.drive_profile == "custom" and self.drive_weights is not None:
            amplitude[:] = self.drive_amplitude * np.asarray(self.drive_weights)
        else:
            amplitude[:] = self.drive_amplitude
        return amplitude

    @property
    def drive_site_phases(self) -> np.ndarray:
        """``psi_n`` of the additive drive (N values)."""
        psi = np.full(self.N, self.drive_phase)
        if self.drive_profile == "staggered":
            psi += np.pi * np.arange(self.N)
        elif self.drive_profile == "custom" and self.drive_phases is not None:
            psi += np.asarray(self.drive_phases)
        return psi

    @property
    def is_chirped(self) -> bool:
        """The drive frequency is swept (``drive_chirp``)."""
        return self.drive_chirp is not None and self.is_driven

    @property
    def max_drive_frequency(self) -> float:
        """The largest drive frequency of the run (a chirp's larger end)."""
        if self.drive_chirp is None:
            return self.drive_frequency
        return max(self.drive_chirp[0], self.drive_chirp[1])

    def drive_phase_at(self, t: Any) -> tuple[np.ndarray, np.ndarray]:
        """``(theta(t), omega(t))`` of the drive at the times ``t``: ``omega_d t`` and
        ``omega_d``, or the chirp's exact phase integral (:mod:`.chirp`)."""
        t = np.asarray(t, dtype=np.float64)
        if self.drive_chirp is None:
            return self.drive_frequency * t, np.full(t.shape, self.drive_frequency)
        pairs = [chirp_phase(float(x), *self.drive_chirp) for x in t.ravel()]
        theta = np.array([a for a, _ in pairs]).reshape(t.shape)
        omega = np.array([b for _, b in pairs]).reshape(t.shape)
        return theta, omega

    def drive_force(self, t: Any) -> np.ndarray:
        """``A_n cos(theta(t) + psi_n)`` at the times ``t`` (shape ``t.shape + (N,)``),
        ``theta = omega_d t`` unless chirped (:meth:`drive_phase_at`)."""
        theta = self.drive_phase_at(t)[0][..., None]
        return self.drive_amplitudes * np.cos(theta + self.drive_site_phases)

    def with_(self, **changes: Any) -> LatticeParams:
        """A copy with some fields changed (validated again)."""
        return replace(self, **changes)

    def to_dict(self) -> dict[str, Any]:
        """Plain values; a user potential appears as ``"user:<label>"``."""
        out = {name: getattr(self, name) for name in self.__dataclass_fields__}
        if not isinstance(self.potential, str):
            out["potential"] = self.potential.spec
        for name in ("damping", "drive_weights", "drive_phases", "drive_chirp"):
            if isinstance(out[name], tuple):
                out[name] = list(out[name])
        return out

    @classmethod
    def from_dict(cls, data: dict[str, Any], potential: Potential | None = None
                  ) -> LatticeParams:
        """Inverse of :meth:`to_dict`; ``potential`` supplies a user potential by object."""
        known = {k: data[k] for k in cls.__dataclass_fields__ if k in data}
        for name in ("delta", "quality_factor", "drive_weights", "drive_phases", "drive_chirp"):
            value = known.get(name)
            if value is not None and (str(value) == "None" or (
                    np.ndim(value) == 0 and isinstance(value, float) and math.isnan(value))):
                known[name] = None  # (files before: None stored as a string or NaN)
        for name in ("damping", "drive_weights", "drive_phases", "drive_chirp"):
            if known.get(name) is not None and np.ndim(known[name]) > 0:
                known[name] = tuple(float(v) for v in np.asarray(known[name]).ravel())
        if isinstance(known.get("drive_profile"), bytes):
            known["drive_profile"] = known["drive_profile"].decode()
        if potential is not None:
            known["potential"] = potential
        elif str(known.get("potential", "")).startswith("user:"):
            raise ParameterError(
                f"these parameters use the user potential {known['potential'][5:]!r}, which "
                "is code, not data; pass it again: LatticeParams.from_dict(data, "
                "potential=UserPotential(V, dV, d2V, label=...))")
        return cls(**known)


def linear_lattice(N: int, kappa: float, delta: float, Omega: float = 0.0, h: float = 0.0,
                   phi: float = 0.0, omega0: float = 1.0) -> LatticeParams:
    """The linear modulated lattice (paper eq. ``linearscaled``) as a :class:`LatticeParams`."""
    return LatticeParams(N=N, kappa=kappa, omega0=omega0, Omega=Omega, h=h, phi=phi,
                         potential="linear", delta=delta)
