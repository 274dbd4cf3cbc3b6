"""Frozen parameter objects of the modulated Klein-Gordon lattice.

The scaled equations of motion (paper eq. ``nonlinearscaled``) are

.. math::

    \\ddot u_n = -\\omega_0^2 u_n + d_1 u_n
        - (1 + d_2 \\cos(h n - \\Omega t + \\phi)) \\frac{u_n}{(u_n^2 + d_0^2)^{3/2}}
        + \\kappa (u_{n+1} + u_{n-1} - 2 u_n),  \\qquad d_1 = 1/d_0^3,

with periodic boundaries, sites ``n = 0 .. N-1``.  Its linearization (paper eq.
``linearscaled``) is

.. math::

    \\ddot u_n = -(\\omega_0^2 + \\delta \\cos(h n - \\Omega t + \\phi)) u_n
        + \\kappa (u_{n+1} + u_{n-1} - 2 u_n),  \\qquad \\delta = d_1 d_2 .

Both are written in one form used by every kernel:

.. math::

    V_n(u, t) = \\tfrac12 a u^2 + (b_0 + b_1 \\cos\\theta_n(t))\\, G(u),
    \\qquad \\theta_n = h n - \\Omega t + \\phi,

with ``a = omega0^2 - d1, b0 = 1, b1 = d2, G = 1/d0 - 1/sqrt(u^2 + d0^2)`` for the
cantilever potential and ``a = omega0^2, b0 = 0, b1 = delta, G = u^2/2`` for the
linear one.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field, replace
from typing import Any, Literal

POTENTIALS = ("cantilever", "linear")

#: Paper defaults (Sec. 2): kappa = 0.0052, d0 = 2.1087, d2 = 0.6996.
PAPER_KAPPA = 0.0052
PAPER_D0 = 2.1087
PAPER_D2 = 0.6996


class ParameterError(ValueError):
    """An invalid model parameter; the message names the field and the valid range."""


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


@dataclass(frozen=True)
class LatticeParams:
    """Parameters of the scaled modulated lattice.

    Parameters
    ----------
    N : int
        Number of sites (periodic ring), N >= 3.
    kappa : float
        Coupling constant, kappa >= 0.
    d0 : float
        Scaled distance magnet-electromagnet, d0 > 0; d1 = 1/d0^3 must be < omega0^2.
    d2 : float
        Relative AC modulation of the magnetic force (cantilever potential), d2 >= 0.
    omega0 : float
        Linear on-site frequency of the unmodulated oscillator (1 in scaled units).
    Omega : float
        Modulation angular frequency, Omega >= 0 (0 = static modulation).
    h : float
        Spatial phase step of the modulation (wave number of the modulating wave).
    phi : float
        Phase of the modulation at n = 0, t = 0; phi = 0 puts a modulation maximum at t = 0.
    potential : {"cantilever", "linear"}
        The paper's nonlinear cantilever potential or its linearization.
    delta : float or None
        Modulation depth of the linear potential; ``None`` means the linearization
        of the cantilever one, ``delta = d2 / d0^3``.  Not allowed with the
        cantilever potential (give ``d2 = delta * d0^3`` instead).
    """

    N: int = 16
    kappa: float = PAPER_KAPPA
    d0: float = PAPER_D0
    d2: float = PAPER_D2
    omega0: float = 1.0
    Omega: float = 0.0
    h: float = 0.0
    phi: float = 0.0
    potential: Literal["cantilever", "linear"] = "cantilever"
    delta: float | None = field(default=None)

    def __post_init__(self) -> None:
        if isinstance(self.N, bool) or not isinstance(self.N, int | float):
            raise ParameterError(f"N must be an integer >= 3, got {self.N!r}")
        _require(float(self.N).is_integer() and self.N >= 3,
                 f"N must be an integer >= 3 (sites of the periodic ring), got {self.N!r}")
        object.__setattr__(self, "N", int(self.N))
        for name in ("kappa", "d0", "d2", "omega0", "Omega", "h", "phi"):
            object.__setattr__(self, name, _finite(name, getattr(self, name)))
        _require(self.kappa >= 0, f"kappa must be >= 0, got {self.kappa}")
        _require(self.d0 > 0, f"d0 must be > 0, got {self.d0}")
        _require(self.d2 >= 0, f"d2 must be >= 0 (relative AC amplitude), got {self.d2}")
        _require(self.omega0 > 0, f"omega0 must be > 0, got {self.omega0}")
        _require(self.Omega >= 0, f"Omega must be >= 0, got {self.Omega}")
        _require(self.potential in POTENTIALS,
                 f"potential must be one of {POTENTIALS}, got {self.potential!r}")
        if self.delta is not None:
            object.__setattr__(self, "delta", _finite("delta", self.delta))
            _require(self.potential == "linear",
                     "delta is the depth of the linear potential; for the cantilever "
                     f"potential give d2 = delta * d0^3 = {self.delta * self.d0**3:.6g} instead")
        _require(self.d1 < self.omega0**2,
                 f"d1 = 1/d0^3 = {self.d1:.4g} must be < omega0^2 = {self.omega0**2:.4g} "
                 "(otherwise u = 0 is unstable); increase d0")
        if self.potential == "linear":
            _require(self.modulation_depth < self.omega0**2,
                     f"delta = {self.modulation_depth:.4g} must be < omega0^2 so that the "
                     "on-site stiffness stays positive")

    # -- derived quantities ---------------------------------------------------------------
    @property
    def d1(self) -> float:
        """Linear magnetic softening d1 = 1/d0^3."""
        return 1.0 / self.d0**3

    @property
    def modulation_depth(self) -> float:
        """delta of the linearized equations (paper eq. ``linearscaled``)."""
        if self.delta is not None:
            return self.delta
        return self.d2 * self.d1

    @property
    def is_linear(self) -> bool:
        return self.potential == "linear"

    @property
    def onsite_coefficients(self) -> tuple[float, float, float]:
        """(a, b0, b1) of V_n = a u^2/2 + (b0 + b1 cos theta_n) G(u) (module docstring)."""
        if self.is_linear:
            return self.omega0**2, 0.0, self.modulation_depth
        return self.omega0**2 - self.d1, 1.0, self.d2

    @property
    def modulation_period(self) -> float:
        """T_m = 2 pi / Omega (inf for a static modulation)."""
        return math.inf if self.Omega == 0 else 2 * math.pi / self.Omega

    @property
    def band_edges(self) -> tuple[float, float]:
        """Unmodulated phonon band [omega0, sqrt(omega0^2 + 4 kappa)]."""
        return self.omega0, math.sqrt(self.omega0**2 + 4 * self.kappa)

    def with_(self, **changes: Any) -> LatticeParams:
        """A copy with some fields changed (validated again)."""
        return replace(self, **changes)

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> LatticeParams:
        known = {k: data[k] for k in cls.__dataclass_fields__ if k in data}
        if known.get("delta") is not None and isinstance(known["delta"], float) and math.isnan(
            known["delta"]
        ):
            known["delta"] = None
        return cls(**known)


def linear_lattice(N: int, kappa: float, delta: float, Omega: float = 0.0, h: float = 0.0,
                   phi: float = 0.0, omega0: float = 1.0) -> LatticeParams:
    """The linear modulated lattice (paper eq. ``linearscaled``) as a :class:`LatticeParams`."""
    return LatticeParams(N=N, kappa=kappa, omega0=omega0, Omega=Omega, h=h, phi=phi,
                         potential="linear", delta=delta)
