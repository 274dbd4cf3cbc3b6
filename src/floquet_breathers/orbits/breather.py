"""The :class:`Breather` result object and the entry function :func:`find_breather`.

``find_breather(problem)`` seeds the breather from the anticontinuous limit
(:mod:`.seeds`), Newton-shoots it (:mod:`.shooting`; reduced symmetric form for
reversible problems, full form otherwise) and, when direct Newton at the target kappa
fails, continues it in kappa from 0 (:mod:`.continuation_kappa`).  ``method="fourier"``
uses harmonic balance (:mod:`.harmonic_balance`) instead, on the same seed.

The result holds the initial state ``(u0, p0)`` at ``t = 0`` of a ``T``-periodic orbit,
``T = m_b 2 pi / wb``, with the solver record and flags (wb in a phonon band or replica,
phonon background).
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

from floquet_breathers._repr import html_table, number, short_repr
from floquet_breathers.integrators import DEFAULT_SCHEME, Trajectory, integrate
from floquet_breathers.io import incomplete_file, read_result, write_result
from floquet_breathers.model.energy import hamiltonian
from floquet_breathers.model.params import LatticeParams
from floquet_breathers.orbits.continuation_kappa import continue_in_kappa
from floquet_breathers.orbits.problem import BreatherProblem, ProblemError
from floquet_breathers.orbits.seeds import anticontinuous_seed
from floquet_breathers.orbits.shooting import (
    ShootingOptions,
    ShootingResult,
    newton_shooting,
    periodicity_error,
    problem_warnings,
    resolve_form,
    steps_per_period,
)
from floquet_breathers.orbits.status import SolverStatus

KIND = "Breather"

#: Relative amplitude of the far sites above which a breather is called a phonobreather.
BACKGROUND_THRESHOLD = 1e-3


@dataclass(frozen=True)
class Background:
    """Amplitude and wave number of the extended background of a breather at t = 0.

    ``amplitude`` is ``max_n sqrt(u_n^2 + (p_n / wb)^2)`` over the sites at ring distance
    ``>= N // 4`` from the coded sites; ``relative`` divides it by the core amplitude;
    ``q`` is the wave number ``2 pi k / N`` maximizing ``|sum_n s_n e^{-i q n}|`` over
    those sites, ``s_n = u_n + p_n / wb``.
    """

    amplitude: float
    relative: float
    q: float

    @property
    def is_phonobreather(self) -> bool:
        return self.relative > BACKGROUND_THRESHOLD


@dataclass(frozen=True, eq=False)
class Breather:
    """An exact (to the residual) T-periodic breather.

    Attributes
    ----------
    problem : BreatherProblem
        Lattice, wb, ratio, family, coding.
    u0, p0 : (N,) arrays
        State at ``t = 0``.
    status : SolverStatus
        Whether it converged, why, and what to try.
    method : {"shooting", "fourier"}
    form : str
        ``"reduced"`` / ``"full"`` for shooting, ``"harmonic-balance"`` for Fourier.
    n_steps : int
        Integration steps per common period of the orbit (shooting grid; for Fourier the
        grid of the periodicity check).
    iterations : int
        Newton updates (summed over a kappa continuation).
    residual : float
        Final ``max |R|`` of the solver.
    residual_history : array
        ``max |R|`` after each update (of the last Newton run).
    sigma_min : float
        Smallest singular value of the last Newton matrix (``nan`` if unknown).
    periodicity_error : float
        ``max |x(T) - x(0)|`` integrating the orbit over ``T`` with ``n_steps`` steps.
    kappa_path : tuple of float
        Couplings visited by the continuation in kappa (empty: direct Newton).
    scheme : str
        Integration scheme.
    wall_time : float
        Seconds spent in :func:`find_breather`.
    """

    problem: BreatherProblem
    u0: np.ndarray
    p0: np.ndarray
    status: SolverStatus
    method: str = "shooting"
    form: str = "reduced"
    n_steps: int = 0
    iterations: int = 0
    residual: float = math.nan
    residual_history: np.ndarray = field(default_factory=lambda: np.zeros(0))
    sigma_min: float = math.nan
    periodicity_error: float = math.nan
    kappa_path: tuple[float, ...] = ()
    scheme: str = DEFAULT_SCHEME
    wall_time: float = 0.0

    # -- problem fields -------------------------------------------------------------------
    @property
    def params(self) -> LatticeParams:
        return self.problem.params

    @property
    def wb(self) -> float:
        return self.problem.wb

    @property
    def Omega(self) -> float:  # noqa: N802 - physics name
        return self.problem.Omega

    @property
    def ratio(self):
        return self.problem.ratio

    @property
    def period(self) -> float:
        """Common period ``T``."""
        return self.problem.period

    @property
    def family(self) -> str:
        return self.problem.family

    @property
    def mode(self) -> str:
        return self.problem.mode

    @property
    def converged(self) -> bool:
        return self.status.converged

    @property
    def dt(self) -> float:
        return self.period / self.n_steps

    # -- physics --------------------------------------------------------------------------
    @property
    def energy(self) -> float:
        """``H(u0, p0, t = 0)``."""
        return float(hamiltonian(self.params, self.u0, self.p0, 0.0))

    def background(self) -> Background:
        """The far-site background (phonobreathers, paper Sec. 6.B); see :class:`Background`."""
        n = self.params.N
        amp = np.hypot(self.u0, self.p0 / self.wb)
        sites = np.arange(n)
        coded = self.problem.sites[np.asarray(self.problem.coding) != 0]
        dist = np.min(np.abs(sites[:, None] - coded[None, :]), axis=1)
        dist = np.minimum(dist, n - dist)
        far = sites[dist >= max(1, n // 4)]
        core = float(np.max(amp)) if amp.size else 0.0
        if far.size == 0 or core == 0.0:
            return Background(0.0, 0.0, 0.0)
        signed = self.u0 + self.p0 / self.wb
        qs = 2.0 * np.pi * np.arange(n // 2 + 1) / n
        weights = np.abs(np.exp(-1j * np.outer(qs, far)) @ signed[far])
        level = float(np.max(amp[far]))
        return Background(level, level / core, float(qs[int(np.argmax(weights))]))

    @property
    def flags(self) -> dict[str, Any]:
        """Band / replica coincidences of wb and the phonon background."""
        bg = self.background()
        return {**self.problem.flags, "background_amplitude": bg.amplitude,
                "background_relative": bg.relative, "background_q": bg.q,
                "phonobreather": bg.is_phonobreather}

    def trajectory(self, n_periods: int = 1, samples_per_period: int | None = None
                   ) -> Trajectory:
        """Integrate the breather over ``n_periods`` common periods.

        With ``samples_per_period=None`` (or a divisor of :attr:`n_steps`) the run uses the
        solver's own time grid, on which the orbit is periodic to round-off; otherwise the
        step is refined to ``T / (samples_per_period * ceil(n_steps / samples_per_period))``.
        """
        if not (isinstance(n_periods, int) and n_periods >= 1):
            raise ValueError(f"n_periods must be a positive integer, got {n_periods!r}")
        steps = self.n_steps
        if samples_per_period is None:
            every = 1
        else:
            if not (isinstance(samples_per_period, int) and samples_per_period >= 1):
                raise ValueError("samples_per_period must be a positive integer, got "
                                 f"{samples_per_period!r}")
            if steps % samples_per_period:
                steps = samples_per_period * math.ceil(steps / samples_per_period)
            every = steps // samples_per_period
        return integrate(self.params, self.u0, self.p0, n_periods * self.period,
                         self.period / steps, scheme=self.scheme, sample_every=every)

    # -- records --------------------------------------------------------------------------
    def to_dict(self) -> dict[str, Any]:
        """Plain summary (no arrays but u0, p0), for JSON output."""
        return {**self.problem.to_dict(), "N": self.params.N, "converged": self.converged,
                "status": self.status.to_dict(), "method": self.method, "form": self.form,
                "n_steps": self.n_steps, "iterations": self.iterations,
                "residual": self.residual, "sigma_min": self.sigma_min,
                "periodicity_error": self.periodicity_error, "energy": self.energy,
                "kappa_path": list(self.kappa_path), "flags": self.flags,
                "u0": self.u0.tolist(), "p0": self.p0.tolist(), "scheme": self.scheme,
                "wall_time": self.wall_time}

    def save(self, path: str | os.PathLike[str]) -> Path:
        """Write an HDF5 result file (``kind = "Breather"``)."""
        attrs = {f"problem_{k}": v for k, v in self.problem.to_dict().items()}
        attrs.update({
            "status_json": self.status.to_dict(), "method": self.method, "form": self.form,
            "n_steps": int(self.n_steps), "iterations": int(self.iterations),
            "residual": float(self.residual), "sigma_min": float(self.sigma_min),
            "periodicity_error": float(self.periodicity_error), "scheme": self.scheme,
            "wall_time": float(self.wall_time), "energy": self.energy,
            "converged": bool(self.converged),
        })
        return write_result(path, KIND,
                            arrays={"u0": self.u0, "p0": self.p0,
                                    "residual_history": np.asarray(self.residual_history),
                                    "kappa_path": np.asarray(self.kappa_path, dtype=float)},
                            parameters=self.params.to_dict(), extra_attrs=attrs)

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> Breather:
        """Read a file written by :meth:`save`."""
        arrays, parameters, attrs = read_result(path, KIND)
        with incomplete_file(path, KIND):
            params = LatticeParams.from_dict(parameters)
            prob = {k[len("problem_"):]: v for k, v in attrs.items() if k.startswith("problem_")}
            coding = prob["coding"]
            prob["coding"] = json.loads(coding) if isinstance(coding, str) else list(coding)
            problem = BreatherProblem.from_dict(params.with_(Omega=0.0), prob)
            status = SolverStatus.from_dict(json.loads(attrs["status_json"]))
            return cls(problem, np.asarray(arrays["u0"], dtype=float),
                       np.asarray(arrays["p0"], dtype=float), status, str(attrs["method"]),
                       str(attrs["form"]), int(attrs["n_steps"]), int(attrs["iterations"]),
                       float(attrs["residual"]), np.asarray(arrays["residual_history"]),
                       float(attrs["sigma_min"]), float(attrs["periodicity_error"]),
                       tuple(float(k) for k in np.atleast_1d(arrays["kappa_path"])),
                       str(attrs["scheme"]), float(attrs["wall_time"]))

    def summary(self) -> str:
        """A few readable lines."""
        bg = self.background()
        lines = [
            f"breather {self.mode} ({self.family}), wb = {self.wb:g}, wb/Omega = {self.ratio}, "
            f"Omega = {self.Omega:.6g}, T = {self.period:.6g}, N = {self.params.N}",
            f"  {self.status}",
            f"  method {self.method} ({self.form}), {self.iterations} updates, "
            f"residual {self.residual:.2e}, |x(T) - x(0)| = {self.periodicity_error:.2e}, "
            f"sigma_min {self.sigma_min:.2e}, {self.n_steps} steps/T",
            f"  H(0) = {self.energy:.12g}",
        ]
        if self.kappa_path:
            lines.append(f"  continued in kappa over {len(self.kappa_path)} values")
        if bg.is_phonobreather:
            lines.append(f"  phonon background: amplitude {bg.amplitude:.3g} "
                         f"({bg.relative:.2g} of the core), q = {bg.q:.4g}")
        return "\n".join(lines)

    # -- convenience and display ------------------------------------------------------------
    def spectrum(self, extended: bool = False) -> Any:
        """Floquet spectrum of this breather: ``floquet_spectrum(self, extended=extended)``
        (state at t = 0, common period, the solver's grid, the family's reversor when the
        problem is reversible); returns a :class:`~floquet_breathers.stability.FloquetSpectrum`.
        """
        # imported here: the stability layer sits above orbits and imports this module
        from floquet_breathers.stability.floquet import floquet_spectrum

        return floquet_spectrum(self, extended=extended)

    def __repr__(self) -> str:
        return short_repr("Breather", [
            ("", f"{self.mode} {self.family}"), ("wb", number(self.wb)),
            ("ratio", f"'{self.ratio}'"), ("Omega", number(self.Omega)),
            ("N", self.params.N),
            ("", "converged" if self.converged else "NOT converged"),
            ("residual", number(self.residual, 2)), ("energy", number(self.energy))])

    def _repr_html_(self) -> str:
        bg = self.background()
        return html_table("Breather", [
            ("mode, family", f"{self.mode}, {self.family}"), ("wb", number(self.wb, 10)),
            ("wb/Omega", str(self.ratio)), ("Omega", number(self.Omega, 10)),
            ("common period T", number(self.period, 10)), ("N", self.params.N),
            ("status", str(self.status)),
            ("method (form)", f"{self.method} ({self.form})"),
            ("residual", number(self.residual, 3)),
            ("|x(T) - x(0)|", number(self.periodicity_error, 3)),
            ("steps per T", self.n_steps), ("H(0)", number(self.energy, 12)),
            ("background (relative, q)", f"{number(bg.relative, 3)}, {number(bg.q, 4)}")])


#: Largest time-domain periodicity error (relative to the orbit's size) of a Fourier
#: solution counted as converged.
FOURIER_TIME_TOL = 1e-8


# -- entry function -------------------------------------------------------------------------
def find_breather(problem: BreatherProblem, method: str = "shooting",
                  seed: Breather | tuple[np.ndarray, np.ndarray] | None = None,
                  form: str = "auto", options: ShootingOptions | None = None,
                  continuation: str = "auto", n_harmonics: int | None = None,
                  **fourier_options: Any) -> Breather:
    """Find the breather of ``problem``.

    Parameters
    ----------
    problem : BreatherProblem
    method : {"shooting", "fourier"}
        Newton shooting (any problem) or harmonic balance (reversible problems only).
    seed : Breather or (u0, p0), optional
        Initial guess; default the anticontinuous seed.  A breather seed must have the
        same N.
    form : {"auto", "reduced", "full"}
        Shooting form (auto: reduced when the problem is reversible).
    options : ShootingOptions, optional
        Time step, tolerances, scheme.
    continuation : {"auto", "kappa", "none"}
        ``auto``: continue in kappa from 0 when direct Newton fails (and no explicit seed
        was given); ``kappa``: always continue; ``none``: direct Newton only.
    n_harmonics : int, optional
        Fourier method: harmonics of ``2 pi / T`` (default chosen by the solver).
    **fourier_options
        Passed to :func:`.harmonic_balance.solve_harmonic_balance`.
    """
    start = _time.perf_counter()
    if not isinstance(problem, BreatherProblem):
        raise ProblemError(f"problem must be a BreatherProblem, got {type(problem).__name__}")
    if method not in ("shooting", "fourier"):
        raise ProblemError(f"unknown method {method!r}; use 'shooting' or 'fourier'")
    if continuation not in ("auto", "kappa", "none"):
        raise ProblemError(f"unknown continuation {continuation!r}; use 'auto', 'kappa' or 'none'")
    options = options or ShootingOptions()
    n_steps = steps_per_period(problem, options)
    seed_state = _seed_state(problem, seed, options, n_steps)
    if method == "fourier":
        result = _fourier(problem, seed_state, options, n_steps, n_harmonics, fourier_options)
    else:
        chosen = resolve_form(problem, form)
        result = None
        if continuation != "kappa":
            result = newton_shooting(problem, *seed_state, form=chosen, options=options)
        if (result is None or (continuation == "auto" and seed is None
                               and not result.status.converged
                               and problem.params.kappa > 0)):
            direct = result
            result = continue_in_kappa(problem, form=chosen, options=options)
            if direct is not None:
                note = f"direct Newton failed ({direct.status.reason}); continued in kappa"
                result = replace(result, status=replace(
                    result.status, reason=f"{result.status.reason} [{note}]"))
    assert result is not None  # every path above solved
    breather = _from_shooting(problem, result, method, options.scheme)
    return replace(breather, wall_time=_time.perf_counter() - start)


def _seed_state(problem: BreatherProblem, seed, options: ShootingOptions, n_steps: int
                ) -> tuple[np.ndarray, np.ndarray]:
    n = problem.params.N
    if seed is None:
        return anticontinuous_seed(problem, dt_max=options.dt_max, n_half=n_steps // 2)
    if isinstance(seed, Breather):
        if seed.params.N != n:
            raise ProblemError(
                f"the seed breather has N = {seed.params.N} sites but the problem has N = {n}; "
                f"use --N {seed.params.N} or a seed of the same size")
        return seed.u0.copy(), seed.p0.copy()
    try:
        u0, p0 = seed
    except (TypeError, ValueError):
        raise ProblemError("seed must be a Breather or a pair (u0, p0)") from None
    u0 = np.asarray(u0, dtype=float).reshape(-1)
    p0 = np.asarray(p0, dtype=float).reshape(-1)
    if u0.shape != (n,) or p0.shape != (n,):
        raise ProblemError(f"seed (u0, p0) must have N = {n} entries each, got {u0.size}, "
                           f"{p0.size}")
    return u0, p0


def _fourier(problem: BreatherProblem, seed_state, options: ShootingOptions, n_steps: int,
             n_harmonics: int | None, extra: dict[str, Any]) -> ShootingResult:
    # imported lazily: harmonic balance is a separate, heavier solver of the same layer
    try:
        from floquet_breathers.orbits.harmonic_balance import solve_harmonic_balance
    except ImportError as exc:
        raise ProblemError(f"method='fourier' is not available ({exc}); use "
                           "method='shooting'") from None

    problem.require_reversible()
    hb = solve_harmonic_balance(problem, seed_state[0], seed_state[1], n_harmonics=n_harmonics,
                                **extra)
    u0 = np.asarray(hb.u0, dtype=float)
    p0 = np.asarray(hb.p0, dtype=float)
    raw = getattr(hb, "status", None)
    converged = bool(getattr(hb, "converged", False))
    if raw is not None and getattr(raw, "code", None) == "trivial":
        converged = False
    reason = str(getattr(raw, "message", raw)) if raw is not None else ""
    advice = getattr(raw, "advice", "")
    advice = tuple(a for a in ([advice] if isinstance(advice, str) else list(advice)) if a)
    period_err = periodicity_error(problem, u0, p0, n_steps, options.scheme)
    scale = max(1.0, float(np.max(np.abs(u0))), float(np.max(np.abs(p0))))
    if converged and not period_err <= FOURIER_TIME_TOL * scale:
        # the coefficients solve the truncated equations, but the time-domain orbit they
        # give is not periodic: the truncation is too coarse for this breather
        converged = False
        reason += (f"; but the orbit it gives is not T-periodic in time (max |x(T) - x(0)| = "
                   f"{period_err:.2e} > {FOURIER_TIME_TOL:.0e}): the series is truncated "
                   "too early")
        advice = ("use more harmonics (n_harmonics='auto'; --n-harmonics auto on the command "
                  "line) or the shooting method",)
    elif converged:
        advice = tuple(problem_warnings(problem))
    status = SolverStatus(converged, f"harmonic balance: {reason}", advice)
    history = np.asarray(getattr(hb, "residual_history", [hb.residual]), dtype=float)
    return ShootingResult(u0, p0, status, "harmonic-balance", n_steps, int(hb.iterations), 0,
                          float(hb.residual), history, float(getattr(hb, "sigma_min", math.nan)),
                          period_err)


def _from_shooting(problem: BreatherProblem, result: ShootingResult, method: str, scheme: str
                   ) -> Breather:
    return Breather(problem, np.asarray(result.u0, dtype=float),
                    np.asarray(result.p0, dtype=float), result.status, method, result.form,
                    int(result.n_steps), int(result.iterations), float(result.residual),
                    np.asarray(result.residual_history, dtype=float), float(result.sigma_min),
                    float(result.periodicity_error), tuple(result.kappa_path), scheme)


__all__ = ["BACKGROUND_THRESHOLD", "Background", "Breather", "find_breather"]
