"""From the cantilever array's lab parameters to the scaled model (paper Sec. 2).

Physical equations (paper eqs. ``dynphys``, ``dynphys2``)::

    u'' = -omega_00^2 u - (|chi0| + |chi1| I_EM(n, t)) u / (u^2 + d0^2)^(3/2)
          + C (u_{n+1} + u_{n-1} - 2 u_n),    I_EM = I_DC + I_AC cos(h n - Omega t).

Scaling (paper after eq. ``dynphyslin``)::

    omega_phys^2 = omega_00^2 + (|chi0| + |chi1| I_DC) / d0^3,     tau = 1/omega_phys,
    sigma^3 = (|chi0| + |chi1| I_DC) / omega_phys^2,               d0bar = d0/sigma,
    kappa = C / omega_phys^2,   delta = |chi1| I_AC / (omega_phys^2 d0^3),
    d1 = 1/d0bar^3,             d2 = delta d0bar^3 = |chi1| I_AC / (|chi0| + |chi1| I_DC).

Damping and base excitation (Kimura-Hikihara: the support of the array is shaken with the
acceleration ``a0 cos(omega t + psi)``; in the frame of the support each cantilever feels
the inertial force ``-m a0 cos(omega t + psi)``)::

    gamma_phys = omega_00 / Q  (or a given rate),   gamma = gamma_phys tau,
    A = a0 tau^2 / sigma = a0 / (omega_phys^2 sigma),   omega_d = omega tau,
    psi_scaled = psi + pi  (the inertial force opposes the support's acceleration).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any

from floquet_breathers.model.params import LatticeParams, ParameterError

#: Scaled numbers quoted in the paper for the default lab values (Sec. 2).
PAPER_QUOTED_SCALED = {
    "tau_ms": 4.286,
    "sigma_mm": 1.423,
    "d0bar": 2.1087,
    "kappa": 0.0051632,
    "d1": 0.10665,
    "d2": 0.6996,
    "delta": 0.07461,
}


@dataclass(frozen=True)
class LabParameters:
    """Lab parameters of the cantilever array (SI units; paper Sec. 2 defaults).

    Parameters
    ----------
    omega_00 : float
        Natural angular frequency of an isolated cantilever [rad/s].
    d0 : float
        Vertical distance tip-electromagnet [m].
    chi0, chi1 : float
        Interaction coefficient chi(I) = chi0 + chi1 I [m^3 s^-2], [m^3 s^-2 A^-1];
        both negative (attractive) in the paper, only their moduli enter.
    C : float
        Coupling constant [s^-2].
    I_DC, I_AC : float
        DC and AC electromagnet currents [A].
    Q : float or None
        Quality factor of an isolated cantilever (its ringdown at ``omega_00``):
        ``gamma_phys = omega_00 / Q``; not with ``damping``.
    damping : float
        Damping rate ``gamma_phys >= 0`` [1/s] of ``u'' + gamma_phys u'``.
    base_acceleration : float
        Amplitude ``a0`` of the support's acceleration [m/s^2] (0: no drive).
    drive_frequency : float
        Angular frequency of the support's motion [rad/s], > 0 with a drive.
    drive_phase : float
        Phase ``psi`` of the support's acceleration [rad].
    """

    omega_00: float = 2 * math.pi * 35.72
    d0: float = 3e-3
    chi0: float = -4.71e-5
    chi1: float = -9.14e-3
    C: float = 284.0
    I_DC: float = 12e-3
    I_AC: float = 12e-3
    Q: float | None = None
    damping: float = 0.0
    base_acceleration: float = 0.0
    drive_frequency: float = 0.0
    drive_phase: float = 0.0

    def __post_init__(self) -> None:
        for name, value in asdict(self).items():
            if value is not None and not math.isfinite(float(value)):
                raise ParameterError(f"{name} must be finite, got {value!r}")
        if self.omega_00 <= 0:
            raise ParameterError(f"omega_00 must be > 0 rad/s, got {self.omega_00}")
        if self.d0 <= 0:
            raise ParameterError(f"d0 must be > 0 m, got {self.d0}")
        if self.C < 0:
            raise ParameterError(f"C must be >= 0 s^-2, got {self.C}")
        if self.I_AC < 0:
            raise ParameterError(f"I_AC must be >= 0 A (its sign is a phase), got {self.I_AC}")
        if abs(self.chi0) + abs(self.chi1) * self.I_DC <= 0:
            raise ParameterError("|chi0| + |chi1| I_DC must be > 0 (no magnetic force at all)")
        if self.damping < 0:
            raise ParameterError(f"damping must be >= 0 1/s, got {self.damping}")
        if self.Q is not None and not self.Q > 0:
            raise ParameterError(f"Q must be > 0, got {self.Q}")
        if self.Q is not None and self.damping != 0:
            raise ParameterError("give the damping either as Q or as a rate, not both")
        if self.drive_frequency < 0:
            raise ParameterError(f"drive_frequency must be >= 0 rad/s, got "
                                 f"{self.drive_frequency}")
        if self.base_acceleration != 0 and self.drive_frequency == 0:
            raise ParameterError("drive_frequency must be > 0 rad/s with a base acceleration")

    @property
    def damping_rate(self) -> float:
        """``gamma_phys`` [1/s]: ``omega_00 / Q`` or the given rate."""
        return self.omega_00 / self.Q if self.Q is not None else self.damping


@dataclass(frozen=True)
class ScaledModel:
    """Scaled quantities derived from :class:`LabParameters` (every field computed)."""

    omega_phys: float  # rad/s
    tau: float  # s
    sigma: float  # m
    d0bar: float
    kappa: float
    delta: float
    d1: float
    d2: float
    band_bottom: float  # scaled
    band_top: float  # scaled
    band_bottom_hz: float
    band_top_hz: float
    gamma: float = 0.0
    drive_amplitude: float = 0.0
    drive_frequency: float = 0.0
    drive_phase: float = 0.0

    @property
    def is_finite(self) -> bool:
        """Every derived number is finite (extreme lab values can overflow)."""
        return all(math.isfinite(v) for v in asdict(self).values())

    def warnings(self) -> list[str]:
        """What makes this scaled model unusable or unusual, one sentence each.

        * ``d1 = 1/d0bar^3 >= 1`` (the scaled ``omega0^2``): the linear stiffness
          ``omega0^2 - d1`` of the cantilever potential is not positive, ``u = 0`` is
          unstable (in exact arithmetic ``d1 = (magnetic/d0^3)/omega_phys^2 < 1``; it
          reaches 1 in floating point when ``omega_00^2`` is negligible);
        * ``delta = d1 d2 >= 1``: the linearized on-site stiffness
          ``1 + delta cos(theta)`` turns negative at the modulation minima.
        """
        out = []
        if self.d1 >= 1.0:
            out.append(f"d1 = 1/d0bar^3 = {self.d1:.6g} >= 1: u = 0 is unstable (the magnetic "
                       "softening cancels the cantilever's own stiffness omega_00); no lattice "
                       "at rest to build on: increase --omega-00 or --d0")
        if self.delta >= 1.0:
            out.append(f"delta = d1 d2 = {self.delta:.4g} >= 1: the on-site stiffness "
                       "1 + delta cos(h n - Omega t) turns negative at the modulation minima "
                       "(u = 0 unstable there); reduce --I-AC")
        return out

    def lattice(self, N: int = 16, **overrides: Any) -> LatticeParams:
        """A :class:`LatticeParams` with these scaled values (damping and drive included)."""
        fields: dict[str, Any] = dict(
            kappa=self.kappa, d0=self.d0bar, d2=self.d2, damping=self.gamma,
            drive_amplitude=self.drive_amplitude, drive_frequency=self.drive_frequency,
            drive_phase=self.drive_phase)
        fields.update(overrides)
        return LatticeParams(N=N, **fields)


def scale(lab: LabParameters) -> ScaledModel:
    """Scaled model of :class:`LabParameters` by the formulas in the module docstring."""
    magnetic = abs(lab.chi0) + abs(lab.chi1) * lab.I_DC
    omega_phys = math.sqrt(lab.omega_00**2 + magnetic / lab.d0**3)
    sigma = (magnetic / omega_phys**2) ** (1.0 / 3.0)
    d0bar = lab.d0 / sigma
    kappa = lab.C / omega_phys**2
    delta = abs(lab.chi1) * lab.I_AC / (omega_phys**2 * lab.d0**3)
    top = math.sqrt(1 + 4 * kappa)
    return ScaledModel(
        omega_phys=omega_phys,
        tau=1 / omega_phys,
        sigma=sigma,
        d0bar=d0bar,
        kappa=kappa,
        delta=delta,
        d1=1 / d0bar**3,
        d2=delta * d0bar**3,
        band_bottom=1.0,
        band_top=top,
        band_bottom_hz=omega_phys / (2 * math.pi),
        band_top_hz=top * omega_phys / (2 * math.pi),
        gamma=lab.damping_rate / omega_phys,
        drive_amplitude=lab.base_acceleration / (omega_phys**2 * sigma),
        drive_frequency=lab.drive_frequency / omega_phys,
        drive_phase=lab.drive_phase + math.pi if lab.base_acceleration else lab.drive_phase,
    )


def compare_with_paper(model: ScaledModel, rtol: float = 5e-3) -> list[dict[str, object]]:
    """Our value beside the paper's quoted one for each scaled quantity.

    Returns rows ``{name, ours, paper, relative_difference, differs}``; ``differs``
    is true when the relative difference exceeds ``rtol``.
    """
    ours = {
        "tau_ms": model.tau * 1e3,
        "sigma_mm": model.sigma * 1e3,
        "d0bar": model.d0bar,
        "kappa": model.kappa,
        "d1": model.d1,
        "d2": model.d2,
        "delta": model.delta,
    }
    rows = []
    for name, quoted in PAPER_QUOTED_SCALED.items():
        rel = abs(ours[name] - quoted) / abs(quoted)
        rows.append({"name": name, "ours": ours[name], "paper": quoted,
                     "relative_difference": rel, "differs": rel > rtol})
    return rows
