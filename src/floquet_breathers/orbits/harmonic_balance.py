"""Fourier (harmonic-balance) Newton for exact breathers (paper Sec. 4.C) and damped orbits.

The breather is sought as a truncated Fourier series in the base frequency
``w = 2 pi / T`` of the common period ``T = m_b T_b = m_m T_m`` (docs/conventions.rst,
"Frequency ratio"), one of the two time-reversible families:

* ``"in"`` (in phase): ``u_n(t) = sum_{k=0}^{K} a_{k,n} cos(k w t)``, so ``p_n(0) = 0``;
* ``"quad"`` (in quadrature): ``u_n(t) = sum_{k=1}^{K} b_{k,n} sin(k w t)``, so ``u_n(0) = 0``.

The breather's own harmonics sit at ``k = j m_b``, the modulation sidebands at
``j m_b + l m_m``.  Both series are closed under the equations of motion only when
``t -> -t`` is a symmetry, i.e. when every site's modulation phase ``h n + phi`` at
``t = 0`` is a multiple of pi (``h = 0`` and ``phi`` in {0, pi}; or a static or absent
modulation).  Otherwise :class:`HarmonicBalanceError` is raised: use the shooting solver.

A damped lattice (``u'' + gamma_n u' = F(u, t)`` with the additive drive in ``F``) has no
time reversal: its steady responses are sought in the full basis (``family="full"``),
``u_n(t) = a_{0,n} + sum_{k=1}^{K} (a_{k,n} cos(k w t) + b_{k,n} sin(k w t))``, with the
damping term ``gamma_n u'`` exact in the residual and the Jacobian
(:mod:`~floquet_breathers.orbits.fourier_system`).  The drive (or the modulation) fixes
the phase, so the full basis needs one: on an autonomous lattice its time shift would be a
zero mode of the Jacobian, and it is refused there.

The equations ``R(c) = 0`` are the Galerkin projection of ``u'' - F(u, t)`` computed by
alternating frequency-time on ``M >= 4 (K + 1)`` samples (module
:mod:`~floquet_breathers.orbits.fourier_system`) and solved by Newton's method with the
analytic Jacobian and a backtracking line search.  The paper keeps ``k_m = 15`` harmonics
of ``wb``; here the default is ``K = 15 m_b + 2 m_m`` harmonics of ``w``.

Limits (cost per Newton step, ``s = K + 1`` unknowns per site): the residual costs
``O(N M log M)``; the Jacobian has ``N s^2`` non-zeros.  Up to ``N s = 800`` unknowns it is
factorized densely (``(N s)^3 / 3`` flops, ``8 (N s)^2`` bytes); above, by block
elimination around the ring (about ``7 N s^3`` flops and ``4 N s^2`` doubles, e.g.
12 MB and ~0.03 s per step for the Sievers-Takeno breather at N = 16, ratio 10, K = 152;
46 MB and ~0.2 s at K = 300), checked by its residual and replaced by a sparse LU
(SuperLU, several times slower) when inaccurate.  A whole solve at N = 16, ratio 10 takes
~0.1-0.3 s with the default K and ~0.3-0.7 s with ``n_harmonics="auto"`` (K ~ 280) on
one core.  Memory grows as ``N K^2``: K = 1000 (ratio ~ 33 with 30 harmonics of wb) at
N = 16 needs ~0.5 GB; solves needing more than ``max_memory_gb`` (default 2) are refused
with an error that says so.

The default ``K = 15 m_b + 2 m_m`` (the paper's ``k_m = 15``) leaves a truncation error of
~1e-10 - 1e-9 relative to the amplitude for the paper's breathers at ``wb = 0.98``
(:attr:`HarmonicBalanceResult.truncation_estimate` reports it);
``n_harmonics="auto"`` raises K until the last harmonics are below 1e-13 (about 30
harmonics of wb), which matches Newton shooting to ~1e-13.
"""

from __future__ import annotations

import json
import math
import os
import time as _time
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from floquet_breathers._repr import Displayed, number
from floquet_breathers.integrators.api import IntegrationBlowUp, integrate
from floquet_breathers.io import read_result, write_result
from floquet_breathers.model.energy import force, phonon_frequency, reversibility_defect
from floquet_breathers.model.params import LatticeParams
from floquet_breathers.orbits import fourier_system as fsys
from floquet_breathers.orbits.fourier_basis import FourierBasis, grid_size, normalize_family
from floquet_breathers.orbits.fourier_options import (
    DEFAULT_HARMONICS_OF_WB,
    FourierOptions,
    HarmonicBalanceError,
)
from floquet_breathers.orbits.status import SolverStatus

Array = NDArray[np.float64]

KIND = "HarmonicBalanceResult"

#: Largest integration step used to turn a time-domain seed into coefficients.
SEED_MAX_DT = 0.05

_PHASE_TOL = 1e-12
_PERIOD_TOL = 1e-9


# -- problem checks ---------------------------------------------------------------------------
def check_reversible(params: LatticeParams) -> None:
    """Raise :class:`HarmonicBalanceError` unless ``t -> -t`` is a symmetry of the equations.

    The force contains ``cos(h n - Omega t + phi)``; it is even in ``t`` for every site
    iff ``sin(h n + phi) = 0`` for all ``n`` (or ``Omega = 0``, or no modulation).
    """
    if reversibility_defect(params) > _PHASE_TOL:
        if params.h != 0:
            why = (f"with h = {params.h} the time reversal t -> -t maps cos(h n - Omega t) to "
                   "cos(h n + Omega t), a different system")
        else:
            why = f"phi = {params.phi} puts no turning point of the modulation at t = 0"
        raise HarmonicBalanceError(
            "harmonic balance with a cosine (in phase) or sine (in quadrature) series needs "
            f"equations symmetric under t -> -t: {why}. Use h = 0 and phi = 0 or pi, or the "
            "shooting solver for the general case")


def check_basis(params: LatticeParams, family: str) -> None:
    """Raise :class:`HarmonicBalanceError` unless ``family`` can hold the lattice's orbits.

    The reversible families need equations even in ``t`` (:func:`check_reversible`), no
    damping and, with an additive drive, the in-phase family and drive phases 0 or pi (the
    drive ``cos(omega_d t + psi_n)`` even in ``t``); the full basis needs a time-dependent
    force (a drive or a time-periodic modulation) to fix the phase of the orbit.
    """
    if normalize_family(family) == "full":
        if not (params.is_driven or (params.is_modulated and params.Omega != 0)):
            raise HarmonicBalanceError(
                "the full (cosine and sine) basis needs a drive or a time-periodic modulation "
                "to fix the orbit's phase: on this autonomous lattice every time shift of an "
                "orbit is one too (a zero mode); use family 'in' or 'quad'")
        return
    if params.is_damped:
        raise HarmonicBalanceError(
            f"damping breaks time reversal, so a damped orbit has no {family!r} series: use "
            "family 'full' (the cosine and sine series)")
    if params.is_driven:
        odd = float(np.max(np.abs(np.sin(params.drive_site_phases))))
        if family == "quad" or odd > _PHASE_TOL:
            why = ("the in-quadrature series needs a force odd in t, and the drive "
                   "A cos(omega_d t) is even" if family == "quad" else
                   f"the drive phases psi_n (max |sin psi_n| = {odd:.3g}) make the drive "
                   "neither even nor odd in t")
            raise HarmonicBalanceError(f"{why}: use family 'full' (the cosine and sine "
                                       "series), or the in-phase family with drive phases 0 "
                                       "or pi")
    check_reversible(params)


def modulation_periods(params: LatticeParams, period: float) -> int:
    """m_m = Omega T / (2 pi), checked to be an integer (0 for a static modulation)."""
    if not (isinstance(period, int | float | np.floating) and math.isfinite(period)
            and period > 0):
        raise HarmonicBalanceError(f"period must be a positive finite number, got {period!r}")
    if params.Omega == 0:
        return 0
    cycles = params.Omega * period / (2 * math.pi)
    m_m = round(cycles)
    if m_m < 1 or abs(cycles - m_m) > _PERIOD_TOL * max(1.0, cycles):
        raise HarmonicBalanceError(
            f"period T = {period:.15g} holds {cycles:.12g} modulation periods 2 pi/Omega = "
            f"{params.modulation_period:.15g}; the common period must be T = m_m 2 pi/Omega "
            "with an integer m_m (T = m_b 2 pi/wb for wb/Omega = m_b/m_m)")
    return int(m_m)


def default_harmonics(m_b: int, m_m: int, harmonics_of_wb: int = DEFAULT_HARMONICS_OF_WB) -> int:
    """K = harmonics_of_wb m_b + 2 m_m: ``harmonics_of_wb`` harmonics of wb plus two sidebands."""
    if m_b < 1:
        raise HarmonicBalanceError(f"m_b must be >= 1, got {m_b}")
    return int(harmonics_of_wb * m_b + 2 * max(m_m, 0))


def harmonic_resonances(params: LatticeParams, basis: FourierBasis,
                        margin: float = 1e-3) -> list[tuple[int, float]]:
    """Harmonics ``k`` whose frequency ``k w`` lies within ``margin`` of the phonon band.

    At such ``k`` the linear part ``-(k w)^2 + omega_q^2`` of the Jacobian in the
    breather's tails nearly vanishes (a phonon resonance; the modulation's first-order
    replicas ``omega_q + m Omega`` are harmonics ``k w`` themselves, since ``Omega = m_m w``).
    The band is ``omega_q^2 = omega0^2 + s_n + 2 kappa (1 - cos q)`` with the static shift
    ``s_n = delta cos(h n + phi)`` when ``Omega = 0`` (0 for a time-periodic modulation).
    Returns ``(k, distance)`` pairs, distance 0 inside the band.
    """
    q = 2 * math.pi * np.arange(params.N) / params.N
    freqs = phonon_frequency(params, q)
    shift = np.zeros(1)
    if params.Omega == 0:
        shift = params.modulation_depth * np.cos(params.h * np.arange(params.N) + params.phi)
    lo = math.sqrt(max(float(freqs.min()) ** 2 + float(shift.min()), 0.0))
    hi = math.sqrt(max(float(freqs.max()) ** 2 + float(shift.max()), 0.0))
    found = []
    for k in basis.harmonics:
        kw = k * basis.omega
        distance = max(lo - kw, kw - hi, 0.0)
        if distance <= margin:
            found.append((int(k), float(distance)))
    return found


# -- status and result ------------------------------------------------------------------------
@dataclass(frozen=True)
class HarmonicBalanceStatus(SolverStatus):
    """:class:`~floquet_breathers.orbits.status.SolverStatus` with a machine-readable code.

    ``code`` is one of ``"converged"``, ``"trivial"`` (converged, but to u = 0),
    ``"max-iterations"``, ``"stalled"`` (the line search found no decrease),
    ``"singular-jacobian"`` or ``"non-finite"``.
    """

    code: str = "converged"

    @classmethod
    def make(cls, code: str, reason: str, advice: tuple[str, ...] | list[str] = ()
             ) -> HarmonicBalanceStatus:
        return cls(code in ("converged", "trivial"), reason, tuple(advice), code)

    @property
    def message(self) -> str:
        """Alias of ``reason``."""
        return self.reason

    def with_advice(self, *more: str) -> HarmonicBalanceStatus:
        return HarmonicBalanceStatus(self.converged, self.reason, self.advice + tuple(more),
                                     self.code)

    def to_dict(self) -> dict[str, Any]:
        return {**super().to_dict(), "code": self.code}

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> HarmonicBalanceStatus:
        return cls(bool(data["converged"]), str(data["reason"]),
                   tuple(str(a) for a in data.get("advice", ())), str(data["code"]))


@dataclass(frozen=True, repr=False)
class HarmonicBalanceResult(Displayed):
    """A harmonic-balance breather: coefficients, convergence record and the orbit.

    Attributes
    ----------
    params : LatticeParams
    period : float
        Common period T.
    family : {"in", "quad", "full"}
        Cosine (``p(0) = 0``), sine (``u(0) = 0``) or cosine-and-sine series.
    coefficients : (K + 1, N) or (2K + 1, N) array
        ``a[k, n]`` of ``cos(k w t)`` or ``b[k, n]`` of ``sin(k w t)`` (row 0 zero for sine);
        for the full basis ``a_0 .. a_K`` then ``b_1 .. b_K``.
    n_grid : int
        Number of AFT time samples M.
    status : HarmonicBalanceStatus
    iterations : int
        Newton steps taken.
    residual_history : array
        max |R| of the coefficient residual before each step and at the end.
    wall_time : float
        Seconds spent in the solver.
    metadata : dict
        ``m_b``, ``m_m``, how K was chosen, seed information, solver settings.
    """

    params: LatticeParams
    period: float
    family: str
    coefficients: Array
    n_grid: int
    status: HarmonicBalanceStatus
    iterations: int
    residual_history: Array
    wall_time: float = 0.0
    metadata: dict = field(default_factory=dict)

    # -- derived quantities ---------------------------------------------------------------
    @property
    def n_harmonics(self) -> int:
        """K, the highest harmonic of w = 2 pi / T."""
        rows = int(self.coefficients.shape[0])
        return (rows - 1) // 2 if normalize_family(self.family) == "full" else rows - 1

    @property
    def basis(self) -> FourierBasis:
        return FourierBasis(normalize_family(self.family), self.n_harmonics, self.period,
                            self.n_grid)

    @property
    def converged(self) -> bool:
        return self.status.converged

    @property
    def residual(self) -> float:
        """Final max |R| of the coefficient residual."""
        return float(self.residual_history[-1])

    @property
    def omega(self) -> float:
        """Base frequency w = 2 pi / T."""
        return 2 * math.pi / self.period

    @property
    def coefficient_decay(self) -> Array:
        """max_n |c[k, n]| / max |c| for k = 0..K (zeros for the trivial orbit); the
        amplitude ``hypot(a_k, b_k)`` of each harmonic in the full basis."""
        amp = np.max(self.basis.amplitudes(self.coefficients), axis=1)
        top = amp.max()
        return amp / top if top > 0 else np.zeros_like(amp)

    @property
    def truncation_estimate(self) -> float:
        """Largest relative coefficient among the last ``max(3, K // 15)`` harmonics.

        With ~15 harmonics of wb kept, that window holds the last harmonic of wb; the
        truncation error of u is of this order relative to the amplitude.
        """
        window = max(3, self.n_harmonics // DEFAULT_HARMONICS_OF_WB)
        return float(self.coefficient_decay[-window:].max())

    def u_of_t(self, times: ArrayLike) -> Array:
        """u_n(t), shape ``times.shape + (N,)``."""
        basis = self.basis
        return basis.evaluate(basis.from_full(self.coefficients), times)

    def p_of_t(self, times: ArrayLike) -> Array:
        """p_n(t) = u_n'(t), shape ``times.shape + (N,)``."""
        basis = self.basis
        return basis.evaluate(basis.from_full(self.coefficients), times, derivative=1)

    @property
    def u0(self) -> Array:
        """u(0), the time-domain initial positions (zero for the quadrature family)."""
        return self.u_of_t(0.0)

    @property
    def p0(self) -> Array:
        """p(0) = u'(0), the initial momenta (zero for the in-phase family)."""
        return self.p_of_t(0.0)

    def equation_residual(self, n_samples: int | None = None) -> float:
        """max |u'' + gamma u' - F(u, t)| on a grid finer than the AFT grid (off-grid check).

        Unlike :attr:`residual` this includes the truncation error of the series.
        """
        m = n_samples or 2 * self.n_grid + 1
        t = np.arange(m) * (self.period / m)
        basis = self.basis
        c = basis.from_full(self.coefficients)
        acc = basis.evaluate(c, t, derivative=2)
        if self.params.is_damped:
            acc = acc + self.params.gamma * basis.evaluate(c, t, derivative=1)
        return float(np.max(np.abs(acc - force(self.params, basis.evaluate(c, t), t))))

    def _display(self) -> tuple[list[tuple[str, Any]], list[tuple[str, Any]]]:
        fields: list[tuple[str, Any]] = [
            ("family", repr(self.family)), ("N", self.params.N), ("T", number(self.period)),
            ("harmonics", self.n_harmonics), ("residual", number(self.residual, 2)),
            ("status", repr(self.status.code))]
        rows = [("reason", self.status.reason), ("Newton updates", self.iterations),
                ("truncation estimate", number(self.truncation_estimate, 2))]
        return fields, rows

    def to_dict(self) -> dict[str, Any]:
        """A JSON-able record of the solution and its status."""
        return {"status": self.status.code, "reason": self.status.reason,
                "advice": list(self.status.advice), "converged": self.converged,
                "family": self.family, "period": self.period, "n_harmonics": self.n_harmonics,
                "n_grid": self.n_grid, "iterations": self.iterations,
                "residual": self.residual, "truncation_estimate": self.truncation_estimate,
                "wall_time_s": self.wall_time, "u0": self.u0.tolist(), "p0": self.p0.tolist(),
                **{k: v for k, v in self.metadata.items() if np.isscalar(v)}}

    # -- files ----------------------------------------------------------------------------
    def save(self, path: str | os.PathLike[str]) -> Path:
        """Write an HDF5 file: coefficients, residual history, u0, p0, parameters, status."""
        return write_result(
            path, KIND,
            arrays={"coefficients": self.coefficients, "residual_history": self.residual_history,
                    "u0": self.u0, "p0": self.p0},
            parameters=self.params.to_dict(),
            extra_attrs={"period": float(self.period), "family": self.family,
                         "n_grid": int(self.n_grid), "iterations": int(self.iterations),
                         "wall_time": float(self.wall_time),
                         "status_json": json.dumps(self.status.to_dict()),
                         **{f"meta_{k}": v for k, v in self.metadata.items()}},
        )

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> HarmonicBalanceResult:
        arrays, parameters, attrs = read_result(path, KIND)
        status = HarmonicBalanceStatus.from_dict(json.loads(attrs["status_json"]))
        meta = {k[5:]: v for k, v in attrs.items() if k.startswith("meta_")}
        return cls(LatticeParams.from_dict(parameters), float(attrs["period"]),
                   str(attrs["family"]), np.asarray(arrays["coefficients"], dtype=float),
                   int(attrs["n_grid"]), status, int(attrs["iterations"]),
                   np.asarray(arrays["residual_history"], dtype=float),
                   float(attrs["wall_time"]), meta)


# -- seeds ------------------------------------------------------------------------------------
def _state_vector(params: LatticeParams, value: ArrayLike | None, name: str) -> Array:
    if value is None:
        return np.zeros(params.N)
    x = np.asarray(value, dtype=float).reshape(-1)
    if x.shape != (params.N,):
        raise HarmonicBalanceError(f"{name} must have N = {params.N} entries, got {x.size}")
    if not np.all(np.isfinite(x)):
        raise HarmonicBalanceError(f"{name} has non-finite entries; pass finite numbers")
    return x


def seed_samples(params: LatticeParams, family: str, period: float, n_grid: int,
                 u0: ArrayLike | None, p0: ArrayLike | None) -> Array:
    """u(t_i) on the grid t_i = i T / M of the symmetric orbit started from the seed.

    The seed is first made symmetric (``p0 = 0`` for ``"in"``, ``u0 = 0`` for ``"quad"``);
    the trajectory is integrated over half a period and extended by the reversor,
    ``u(-t) = u(t)`` (in phase) or ``u(-t) = -u(t)`` (quadrature), which holds exactly
    for a symmetric initial state.  The full basis takes the seed as it is and the
    trajectory over the whole period.  Raises :class:`HarmonicBalanceError` if it blows up.
    """
    family = normalize_family(family)
    u_start = _state_vector(params, u0, "u0_seed")
    p_start = _state_vector(params, p0, "p0_seed")
    if family == "full":
        return _trajectory(params, u_start, p_start, period, n_grid, n_grid)[:n_grid]
    if family == "in":
        p_start = np.zeros(params.N)
    else:
        u_start = np.zeros(params.N)
    if not (np.any(u_start) or np.any(p_start)):
        return np.zeros((n_grid, params.N))
    half = n_grid // 2
    u = _trajectory(params, u_start, p_start, period, n_grid, half)[:half + 1]
    sign = 1.0 if family == "in" else -1.0
    return np.concatenate([u, sign * u[half - 1:0:-1]], axis=0)


def _trajectory(params: LatticeParams, u_start: Array, p_start: Array, period: float,
                n_grid: int, samples: int) -> Array:
    """u at ``t_i = i T / M``, ``i = 0..samples``, from ``(u_start, p_start)`` at ``t = 0``."""
    spacing = period / n_grid
    sub = max(1, math.ceil(spacing / SEED_MAX_DT))
    try:
        traj = integrate(params, u_start, p_start, t_final=samples * spacing, dt=spacing / sub,
                         sample_every=sub)
    except IntegrationBlowUp as exc:
        raise HarmonicBalanceError(f"the seed trajectory blew up ({exc}); give a smaller or "
                                   "better seed (e.g. from the anticontinuous limit)") from exc
    return traj.u


def _dominant_harmonic(params: LatticeParams, family: str, period: float,
                       u0: ArrayLike | None, p0: ArrayLike | None) -> int:
    """The harmonic k >= 1 of w carrying the largest amplitude of the seed trajectory."""
    basis = FourierBasis(normalize_family(family), 255, period, 512)
    coeffs = basis.project(seed_samples(params, family, period, basis.n_grid, u0, p0))
    amp = np.max(basis.amplitudes(basis.to_full(coeffs)), axis=1)
    amp[0] = 0.0
    if not amp.any():
        raise HarmonicBalanceError("the seed is zero; give a non-zero seed, or n_harmonics "
                                   "and coefficients")
    return int(np.argmax(amp))


# -- the solver -------------------------------------------------------------------------------
def _max_abs(x: Array) -> float:
    return float(np.max(np.abs(x))) if x.size else 0.0


def _failure_advice(params: LatticeParams, basis: FourierBasis, truncation: float,
                    residual: float) -> list[str]:
    if residual < 1e-12:
        return [f"max |R| = {residual:.1e} is at the round-off floor: use tol >= "
                f"{10 * residual:.0e}"]
    tips = ["start from a better seed (continue from a nearby wb, from kappa = 0, or refine "
            "the shooting solution)"]
    if truncation > 1e-12:
        tips.append(f"raise n_harmonics (the last harmonics still carry {truncation:.1e} of the "
                    "amplitude)")
    near = harmonic_resonances(params, basis)
    if near:
        k, d = min(near, key=lambda x: x[1])
        where = "inside" if d == 0 else f"{d:.2g} from"
        tips.append(f"move wb away from a phonon resonance: harmonic k = {k} at k w = "
                    f"{k * basis.omega:.6g} is {where} the phonon band")
    return tips


def _resolve_harmonics(params: LatticeParams, family: str, period: float, m_m: int,
                       n_harmonics: int | str | None, coefficients: ArrayLike | None,
                       wb: float | None, u0: ArrayLike | None, p0: ArrayLike | None,
                       harmonics_of_wb: int) -> tuple[int, dict[str, Any]]:
    """K and a record of how it was chosen (``m_b``, ``m_m``, ``harmonics_source``)."""
    info: dict[str, Any] = {"m_m": m_m}
    if wb is not None:
        cycles = wb * period / (2 * math.pi)
        m_b = round(cycles)
        if m_b < 1 or abs(cycles - m_b) > _PERIOD_TOL * max(1, m_b):
            raise HarmonicBalanceError(
                f"wb = {wb} does not fit an integer number of times in T = {period}; "
                "T must be m_b 2 pi / wb")
        info["m_b"] = int(m_b)
    if n_harmonics is not None and n_harmonics != "auto":
        if isinstance(n_harmonics, bool) or not (isinstance(n_harmonics, int | np.integer)
                                                 and n_harmonics >= 1):
            raise HarmonicBalanceError(
                f"n_harmonics must be an integer >= 1, 'auto' or None, got {n_harmonics!r}")
        info["harmonics_source"] = "given"
        return int(n_harmonics), info
    if "m_b" in info:
        info["harmonics_source"] = f"{harmonics_of_wb} m_b + 2 m_m"
    else:
        if coefficients is not None:
            amp = np.max(_amplitudes(family, np.asarray(coefficients, dtype=float)), axis=1)
            amp[0] = 0.0
            info["m_b"] = int(np.argmax(amp)) if amp.any() else 1
        else:
            info["m_b"] = _dominant_harmonic(params, family, period, u0, p0)
        info["harmonics_source"] = (f"{harmonics_of_wb} m_b + 2 m_m, m_b = dominant harmonic "
                                    "of the seed")
    return default_harmonics(info["m_b"], m_m, harmonics_of_wb), info


def _amplitudes(family: str, stored: Array) -> Array:
    """:meth:`.FourierBasis.amplitudes` of stored coefficients of any K."""
    rows = stored.shape[0]
    k_max = max(1, (rows - 1) // 2 if family == "full" else rows - 1)
    return FourierBasis(normalize_family(family), k_max, 1.0, 2 * k_max + 2).amplitudes(stored)


def _newton(params: LatticeParams, basis: FourierBasis, c: Array, tol: float, max_iter: int,
            linear_solver: str | None, max_halvings: int
            ) -> tuple[Array, list[float], HarmonicBalanceStatus | None, int, dict[str, Any]]:
    """Damped Newton iteration on R(c) = 0; status ``None`` means converged (max |R| <= tol)."""
    r = fsys.residual(params, basis, c)
    history = [_max_abs(r)]
    iterations = 0
    record: dict[str, Any] = {"last_pivot_ratio": math.nan, "linear_solver": set()}
    while True:
        res = history[-1]
        if not math.isfinite(res):
            return c, history, HarmonicBalanceStatus.make(
                "non-finite", f"the residual became non-finite at step {iterations}",
                ["give a smaller or better seed"]), iterations, record
        if res <= tol:
            return c, history, None, iterations, record
        if iterations >= max_iter:
            return c, history, HarmonicBalanceStatus.make(
                "max-iterations", f"max |R| = {res:.3e} > tol = {tol:.1e} after {iterations} "
                "Newton steps"), iterations, record
        try:
            coupling = fsys.coupling_blocks(params, basis, c)
            lin = fsys.solve_linear(params, fsys.onsite_blocks(params, basis, c, coupling),
                                    -fsys.as_vector(r), linear_solver, coupling)
        except fsys.SingularJacobianError as exc:
            return c, history, HarmonicBalanceStatus.make(
                "singular-jacobian", f"the Jacobian is singular at step {iterations} ({exc})",
                ["the linearization has a (near) zero mode: a harmonic k w at a phonon "
                 "frequency or a bifurcation; move wb, change N, or use the shooting "
                 "solver"]), iterations, record
        record["last_pivot_ratio"] = lin.pivot_ratio
        record["linear_solver"].add(lin.method)
        step = fsys.as_coefficients(lin.x, basis, params.N)
        iterations += 1
        alpha = 1.0
        for _ in range(max_halvings + 1):
            trial = c + alpha * step
            r_trial = fsys.residual(params, basis, trial)
            res_trial = _max_abs(r_trial)
            if math.isfinite(res_trial) and res_trial < res:
                break
            alpha *= 0.5
        else:
            return c, history, HarmonicBalanceStatus.make(
                "stalled", f"no decrease of max |R| = {res:.3e} along the Newton step "
                f"(step {iterations}, damped {2**max_halvings} times)"), iterations, record
        c, r = trial, r_trial
        history.append(res_trial)


def _solve_fixed(params: LatticeParams, basis: FourierBasis, c0: Array, seed_scale: float,
                 options: FourierOptions, info: dict[str, Any]) -> HarmonicBalanceResult:
    start = _time.perf_counter()
    tol = options.tol
    c, history, status, iterations, record = _newton(params, basis, c0, tol, options.max_iter,
                                                     options.linear_solver,
                                                     options.max_halvings)
    coeffs_full = basis.to_full(c)
    meta = {**info, "n_harmonics": basis.n_harmonics,
            "last_pivot_ratio": record["last_pivot_ratio"],
            "linear_solver": ",".join(sorted(record["linear_solver"])) or "none"}

    def build(st: HarmonicBalanceStatus) -> HarmonicBalanceResult:
        return HarmonicBalanceResult(params, basis.period, basis.family, coeffs_full,
                                     basis.n_grid, st, iterations, np.asarray(history),
                                     _time.perf_counter() - start, meta)

    if status is not None:
        draft = build(status)
        return build(status.with_advice(*_failure_advice(params, basis, draft.truncation_estimate,
                                                         draft.residual)))
    if _max_abs(coeffs_full) <= 1e-10 * max(1.0, seed_scale):
        return build(HarmonicBalanceStatus.make(
            "trivial", f"converged to the trivial orbit u = 0 (max |R| = {history[-1]:.2e})",
            ["a larger seed amplitude, or wb further from the phonon band, if a breather was "
             "meant"]))
    draft = build(HarmonicBalanceStatus.make(
        "converged", f"max |R| = {history[-1]:.2e} <= tol = {tol:.1e} after {iterations} Newton "
        f"steps, K = {basis.n_harmonics}"))
    if draft.truncation_estimate > 1e-12:
        return build(draft.status.with_advice(
            f"truncation estimate {draft.truncation_estimate:.1e} (relative size of the last "
            "harmonics): raise n_harmonics or use n_harmonics='auto' for a more accurate orbit"))
    return draft


def solve_harmonic_balance_raw(params: LatticeParams, period: float, family: str,
                               u0_seed: ArrayLike | None = None,
                               p0_seed: ArrayLike | None = None,
                               n_harmonics: int | str | None = None, *,
                               coefficients: ArrayLike | None = None,
                               wb: float | None = None, options: FourierOptions | None = None,
                               **keywords: Any) -> HarmonicBalanceResult:
    """Find a T-periodic time-reversible orbit by Newton's method on its Fourier coefficients.

    Solves ``R_k = -(k w)^2 c_k - P_k[F(u(t), t)] = 0`` (module
    :mod:`~floquet_breathers.orbits.fourier_system`) for the cosine (``"in"``) or sine
    (``"quad"``) coefficients, ``w = 2 pi / T``.

    Newton's steps are damped by a backtracking line search and solved with the
    structured Jacobian (:func:`.fourier_system.solve_linear`: dense LU, block
    elimination around the ring or sparse LU), not by the package's shooting driver
    :func:`.newton.newton_solve`: that one takes pseudo-inverse steps from the SVD of a
    dense Jacobian, ``O((N (K + 1))^3)`` flops and ``8 (N (K + 1))^2`` bytes per step
    (2 GB at N = 16, K = 1000), where the block elimination needs ``O(N K^3)`` flops and
    ``O(N K^2)`` memory; and the Fourier Jacobian has no near-null directions to drop
    (the reversible families fix the time shift), so the SVD would buy nothing.

    Parameters
    ----------
    params : LatticeParams
        The lattice; must be symmetric under ``t -> -t`` (see :func:`check_reversible`).
    period : float
        Common period T, an integer number ``m_m`` of modulation periods.
    family : {"in", "quad", "full"}
        In phase (cosine series, ``p(0) = 0``), in quadrature (sine, ``u(0) = 0``) or the
        full cosine-and-sine series of a damped or driven orbit (:func:`check_basis`).
    u0_seed, p0_seed : (N,) arrays, optional
        A time-domain initial state near the breather; it is symmetrized, integrated over
        T/2 and projected (:func:`seed_samples`).  Ignored when ``coefficients`` is given.
    n_harmonics : int, "auto" or None
        K (:attr:`FourierOptions.n_harmonics`; overrides ``options.n_harmonics`` when
        given).
    coefficients : (K' + 1, N) array, optional
        Seed coefficients (row 0 ignored for ``"quad"``), padded or cut to K + 1 rows; for
        ``"full"`` (2K' + 1, N), ``a_0 .. a_K'`` then ``b_1 .. b_K'``.
    wb : float, optional
        Breather frequency, used only to choose K.
    options : FourierOptions, optional
        The numerical options (default ``FourierOptions()``).
    **keywords
        The older loose keywords, each the :class:`FourierOptions` field of the same name
        (``tol``, ``max_iter``, ``oversampling``, ``harmonics_of_wb``, ``truncation_tol``,
        ``max_harmonics``, ``linear_solver``, ``max_halvings``, ``max_memory_gb``): they
        replace that field of ``options``.

    Returns
    -------
    HarmonicBalanceResult
        Also when Newton fails: read ``result.status`` for what went wrong and what to try.

    Raises
    ------
    HarmonicBalanceError
        For inputs the method cannot treat (a family that cannot hold the orbit, see
        :func:`check_basis`; T not a multiple of the
        modulation period, bad shapes, a seed that blows up, an unknown keyword).
    """
    start = _time.perf_counter()
    opts = _options(options, n_harmonics, keywords)
    n_harmonics, tol, linear_solver = opts.n_harmonics, opts.tol, opts.linear_solver
    family = normalize_family(family)
    check_basis(params, family)
    m_m = modulation_periods(params, period)
    period = float(period)
    k_max, info = _resolve_harmonics(params, family, period, m_m, n_harmonics, coefficients, wb,
                                     u0_seed, p0_seed, opts.harmonics_of_wb)
    _check_memory(params.N, k_max, linear_solver, opts.max_memory_gb)
    basis = FourierBasis(family, k_max, period, grid_size(k_max, opts.oversampling))
    if coefficients is not None:
        given = np.asarray(coefficients, dtype=float)
        if given.ndim != 2 or given.shape[1] != params.N or not np.all(np.isfinite(given)):
            raise HarmonicBalanceError(f"coefficients must be a finite (K + 1, N = {params.N}) "
                                       f"array, got shape {given.shape}")
        c0 = basis.from_full(_resize(given, k_max, family))
        info["seed"] = "coefficients"
    else:
        c0 = basis.project(seed_samples(params, family, period, basis.n_grid, u0_seed, p0_seed))
        info["seed"] = "time-domain state"
        dropped = {"in": p0_seed, "quad": u0_seed}.get(family)
        # the part of the seed that breaks the family's symmetry (set to zero)
        info["seed_symmetry_defect"] = (0.0 if dropped is None else
                                        _max_abs(np.asarray(dropped, dtype=float)))
    info.update({"oversampling": float(opts.oversampling), "tol": float(tol)})
    seed_scale = _max_abs(c0)
    result = _solve_fixed(params, basis, c0, seed_scale, opts, info)
    if n_harmonics == "auto":
        stages = [(result.n_harmonics, result.iterations, result.truncation_estimate)]
        while (result.converged and result.status.code != "trivial"
               and result.truncation_estimate > opts.truncation_tol
               and result.n_harmonics < opts.max_harmonics):
            k_next = min(opts.max_harmonics, math.ceil(1.35 * result.n_harmonics))
            if (fsys.memory_estimate(params.N, k_next + 1, linear_solver)
                    > opts.max_memory_gb * 1e9):
                break
            basis = FourierBasis(family, k_next, period, grid_size(k_next, opts.oversampling))
            c0 = basis.from_full(_resize(result.coefficients, k_next, family))
            result = _solve_fixed(params, basis, c0, seed_scale, opts, info)
            stages.append((result.n_harmonics, result.iterations, result.truncation_estimate))
        result.metadata["harmonics_source"] = (f"auto: truncation <= {opts.truncation_tol:.0e} "
                                               f"(K, iterations, truncation) = {stages}")
    return replace(result, wall_time=_time.perf_counter() - start)


def _options(options: FourierOptions | None, n_harmonics: int | str | None,
             keywords: dict[str, Any]) -> FourierOptions:
    """``options`` (default ``FourierOptions()``) with ``n_harmonics`` and the loose
    keywords of the same names replacing its fields."""
    if options is not None and not isinstance(options, FourierOptions):
        raise HarmonicBalanceError(f"options must be a FourierOptions, got "
                                   f"{type(options).__name__}")
    unknown = sorted(set(keywords) - set(FourierOptions.names()))
    if unknown:
        raise HarmonicBalanceError(f"unknown keyword(s) {', '.join(unknown)}: the harmonic "
                                   f"balance options are {', '.join(FourierOptions.names())}")
    if n_harmonics is not None:
        keywords = {**keywords, "n_harmonics": n_harmonics}
    return replace(options or FourierOptions(), **keywords)


def _check_memory(n_sites: int, k_max: int, linear_solver: str | None,
                  max_memory_gb: float) -> None:
    need = fsys.memory_estimate(n_sites, k_max + 1, linear_solver)
    if need > max_memory_gb * 1e9:
        raise HarmonicBalanceError(
            f"K = {k_max} harmonics at N = {n_sites} need ~{need / 1e9:.1f} GB for the Newton "
            f"linear solve (limit max_memory_gb = {max_memory_gb}); use fewer harmonics, a "
            "smaller N, or the shooting solver for long common periods")


def _resize(coefficients: Array, k_max: int, family: str = "in") -> Array:
    """(K' + 1, N) coefficients zero-padded or cut to (k_max + 1, N); for the full basis
    (2K' + 1, N) to (2 k_max + 1, N), the cosine and sine parts each."""
    if family == "full":
        k_given = (coefficients.shape[0] - 1) // 2
        cos_part = _resize(coefficients[:k_given + 1], k_max)
        sin_part = _resize(coefficients[k_given + 1:], k_max - 1)
        return np.concatenate([cos_part, sin_part], axis=0)
    out = np.zeros((k_max + 1, coefficients.shape[1]))
    rows = min(k_max + 1, coefficients.shape[0])
    out[:rows] = coefficients[:rows]
    return out


def solve_harmonic_balance(problem: Any, seed_u0: ArrayLike | None = None,
                           seed_p0: ArrayLike | None = None,
                           n_harmonics: int | str | None = None,
                           **kw: Any) -> HarmonicBalanceResult:
    """Harmonic balance for a :class:`~floquet_breathers.orbits.problem.BreatherProblem`.

    Uses ``problem.params``, ``problem.period`` (T), ``problem.family`` (the full basis
    for a damped or driven lattice) and ``problem.wb`` (so that K defaults to ``15 m_b + 2 m_m``).
    The seed is a time-domain state (a shooting result, ...) or ``coefficients=`` in
    ``kw``; without either, the anticontinuous seed of the problem's coding
    (:func:`~floquet_breathers.orbits.seeds.anticontinuous_seed`) is used.  Further
    keywords go to :func:`solve_harmonic_balance_raw`.
    """
    if seed_u0 is None and seed_p0 is None and kw.get("coefficients") is None:
        from floquet_breathers.orbits.seeds import anticontinuous_seed

        seed_u0, seed_p0 = anticontinuous_seed(problem)
    params = problem.params
    family = "full" if params.is_damped or params.is_driven else problem.family
    result = solve_harmonic_balance_raw(problem.params, problem.period, family,
                                        seed_u0, seed_p0, n_harmonics, wb=problem.wb, **kw)
    result.metadata.update({"wb": float(problem.wb), "ratio": str(problem.ratio)})
    return result


__all__ = ["DEFAULT_HARMONICS_OF_WB", "FourierOptions", "HarmonicBalanceError",
           "HarmonicBalanceResult", "HarmonicBalanceStatus", "check_basis", "check_reversible",
           "default_harmonics", "harmonic_resonances", "modulation_periods", "seed_samples",
           "solve_harmonic_balance", "solve_harmonic_balance_raw"]
