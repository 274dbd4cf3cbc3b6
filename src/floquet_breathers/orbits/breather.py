"""The :class:`Breather` result object and the entry function :func:`find_breather`.

``find_breather(problem)`` seeds the breather from the anticontinuous limit
(:mod:`.seeds`), Newton-shoots it (:mod:`.shooting`; reduced symmetric form for
reversible problems, full form otherwise) and, when direct Newton at the target kappa
fails, continues it in kappa from 0 (:mod:`.continuation_kappa`).  ``method="fourier"``
uses harmonic balance (:mod:`.harmonic_balance`) instead, on the same seed (for a damped or
driven lattice in the full cosine-and-sine basis).

The result holds the initial state ``(u0, p0)`` at ``t = 0`` of a ``T``-periodic orbit,
``T = m_b 2 pi / wb``, with the solver record and flags (wb in a phonon band or replica,
phonon background).
"""

from __future__ import annotations

import importlib
import json
import math
import os
import time as _time
from collections.abc import Callable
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
from floquet_breathers.orbits.damped_seeds import damped_seed
from floquet_breathers.orbits.identity import IdentityCheck, check_identity, seed_error_bound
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
    path : str
        How the orbit was reached: ``"direct"`` (Newton from its seed, family proven by
        :mod:`.identity`), ``"direct (family not proven: ...)"`` or ``"continued from
        kappa = K0 in K steps"`` (path-followed from a trusted point; ``", stopped at
        kappa = X ..."`` when the path ended before the requested kappa).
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
    path: str = "direct"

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

    # -- the PeriodicOrbit protocol (orbits/protocol.py) -----------------------------------
    @property
    def symmetry(self) -> str | None:
        """The family's reversor when the problem is reversible, else ``None``."""
        return self.problem.family if self.problem.is_reversible else None

    @property
    def center(self) -> int:
        """The problem's centre site."""
        return self.problem.center_site

    @property
    def shift(self) -> int:
        """0: a stationary orbit."""
        return 0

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
        coded = self.problem.coded_sites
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
                "kappa_path": list(self.kappa_path), "path": self.path, "flags": self.flags,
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
            "converged": bool(self.converged), "path": self.path,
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
                       str(attrs["scheme"]), float(attrs["wall_time"]),
                       str(attrs.get("path", "not recorded")))

    def dissipation_rows(self) -> list[tuple[str, str]]:
        """``(name, value)`` of the damping and the drives of a damped or driven breather
        (empty for a Hamiltonian lattice): ``gamma`` (with ``Q = omega_lin / gamma``), the
        additive drive ``A, omega_d`` and the parametric drive ``delta, Omega``."""
        params = self.params
        if params.is_hamiltonian:
            return []
        gamma = params.gamma
        rows = []
        if np.all(gamma == gamma[0]):
            q = (f", Q = {number(params.linear_frequency / gamma[0])}" if gamma[0] > 0 else "")
            rows.append(("gamma", f"{number(float(gamma[0]))}{q}"))
        else:
            rows.append(("gamma", f"{number(float(gamma.min()))}..{number(float(gamma.max()))}"
                                  " (per site)"))
        if params.is_driven:
            rows.append(("additive drive",
                         f"A = {number(params.drive_amplitude)}, omega_d = "
                         f"{number(params.drive_frequency)} ({params.drive_profile})"))
        if params.is_modulated:
            rows.append(("parametric drive",
                         f"delta = {number(params.modulation_depth)}, Omega = "
                         f"{number(self.Omega)}, wb/Omega = {self.ratio}"))
        return rows

    def summary(self) -> str:
        """A few readable lines; a damped or driven breather names its damping, its drives
        and its branch coding instead of the phonon background (which there is the
        response of the far sites, not phonons)."""
        bg = self.background()
        damped = self.dissipation_rows()
        if damped:
            head = [f"breather {self.mode} (damped), wb = {self.wb:g}, T = {self.period:.6g}, "
                    f"N = {self.params.N}",
                    "  " + "; ".join(f"{k} = {v}" if k == "gamma" else f"{k}: {v}"
                                     for k, v in damped)]
        else:
            head = [f"breather {self.mode} ({self.family}), wb = {self.wb:g}, wb/Omega = "
                    f"{self.ratio}, Omega = {self.Omega:.6g}, T = {self.period:.6g}, "
                    f"N = {self.params.N}"]
        lines = [
            *head,
            f"  {self.status}",
            f"  method {self.method} ({self.form}), {self.iterations} updates, "
            f"residual {self.residual:.2e}, |x(T) - x(0)| = {self.periodicity_error:.2e}, "
            f"sigma_min {self.sigma_min:.2e}, {self.n_steps} steps/T",
            f"  H(0) = {self.energy:.12g}",
            f"  path: {self.path}",
        ]
        if damped:
            lines.append("  attractor or not: the spectrum's verdict, "
                         "floquet_spectrum(breather).dissipation")
        elif bg.is_phonobreather:
            lines.append(f"  phonon background: amplitude {bg.amplitude:.3g} "
                         f"({bg.relative:.2g} of the core), q = {bg.q:.4g}")
        return "\n".join(lines)

    # -- convenience and display ------------------------------------------------------------
    def spectrum(self, extended: bool = False) -> Any:
        """Floquet spectrum of this breather: ``floquet_spectrum(self, extended=extended)``
        (state at t = 0, common period, the solver's grid, the family's reversor when the
        problem is reversible); returns a :class:`~floquet_breathers.stability.FloquetSpectrum`.

        A kept convenience (shim): the spectrum belongs to the stability layer, which sits
        above ``orbits``, so this module has no import of it (the layer rule,
        ``tests/test_layers.py``); the function is looked up when called.  New code calls
        :func:`floquet_breathers.floquet_spectrum` on the breather.
        """
        stability = importlib.import_module("floquet_breathers.stability.floquet")
        return stability.floquet_spectrum(self, extended=extended)

    def __repr__(self) -> str:
        if self.params.is_hamiltonian:
            which = [("", f"{self.mode} {self.family}"), ("wb", number(self.wb)),
                     ("ratio", f"'{self.ratio}'"), ("Omega", number(self.Omega))]
        else:
            which = [("", f"{self.mode} damped"), ("wb", number(self.wb)),
                     ("T", number(self.period)),
                     ("gamma", number(float(np.max(self.params.gamma))))]
            if self.params.is_driven:
                which += [("A", number(self.params.drive_amplitude)),
                          ("omega_d", number(self.params.drive_frequency))]
            if self.params.is_modulated:
                which.append(("Omega", number(self.Omega)))
        return short_repr("Breather", [
            *which, ("N", self.params.N),
            ("", "converged" if self.converged else "NOT converged"),
            ("residual", number(self.residual, 2)), ("energy", number(self.energy))])

    def _repr_html_(self) -> str:
        bg = self.background()
        damped = self.dissipation_rows()
        if damped:
            which = [("branch coding", self.mode), ("wb", number(self.wb, 10)), *damped]
            tail = [("attractor verdict", "floquet_spectrum(breather).dissipation")]
        else:
            which = [("mode, family", f"{self.mode}, {self.family}"),
                     ("wb", number(self.wb, 10)), ("wb/Omega", str(self.ratio)),
                     ("Omega", number(self.Omega, 10))]
            tail = [("background (relative, q)", f"{number(bg.relative, 3)}, "
                                                 f"{number(bg.q, 4)}")]
        return html_table("Breather", [
            *which,
            ("common period T", number(self.period, 10)), ("N", self.params.N),
            ("status", str(self.status)),
            ("method (form)", f"{self.method} ({self.form})"),
            ("residual", number(self.residual, 3)),
            ("|x(T) - x(0)|", number(self.periodicity_error, 3)),
            ("steps per T", self.n_steps), ("H(0)", number(self.energy, 12)), *tail])


#: Largest time-domain periodicity error (relative to the orbit's size) of a Fourier
#: solution counted as converged.
FOURIER_TIME_TOL = 1e-8


# -- entry function -------------------------------------------------------------------------
#: ``follow(problem, form, options, start_state, start_kappa) -> ShootingResult``: path-follow
#: the orbit ``start_state`` (exact at ``start_kappa``) in kappa to ``problem.params.kappa``.
Follow = Callable[[BreatherProblem, str, ShootingOptions, tuple[np.ndarray, np.ndarray], float],
                  ShootingResult]


def natural_follow(problem: BreatherProblem, form: str, options: ShootingOptions,
                   start: tuple[np.ndarray, np.ndarray], start_kappa: float) -> ShootingResult:
    """The in-layer :data:`Follow`: natural continuation in kappa
    (:func:`.continuation_kappa.continue_in_kappa`, family checked at every step).  It
    cannot go round a fold; the pseudo-arclength follower of the continuation layer
    (:func:`floquet_breathers.continuation.follow_kappa`) can and says where the family
    folds."""
    return continue_in_kappa(problem, form=form, options=options, start=start,
                             start_kappa=start_kappa)


def find_breather(problem: BreatherProblem, method: str = "shooting",
                  seed: Breather | tuple[np.ndarray, np.ndarray] | None = None,
                  form: str = "auto", options: ShootingOptions | None = None,
                  continuation: str = "auto", n_harmonics: int | None = None,
                  follow: Follow | None = None, **fourier_options: Any) -> Breather:
    """Find the breather of ``problem``, of the family its seed names.

    A direct solve from the seed is accepted only when :func:`.identity.check_identity`
    proves that the converged orbit is the one the seed predicts (same coding, core
    amplitude and distance within the seed's error bound, no jump in participation).
    Otherwise (``continuation="auto"``) the orbit is path-followed in kappa from a trusted
    point: kappa = 0 (the anticontinuous seed) or a seed breather of the same problem at
    another kappa.  :attr:`Breather.path` records which.

    Parameters
    ----------
    problem : BreatherProblem
    method : {"shooting", "fourier"}
        Newton shooting (any problem) or harmonic balance (reversible problems, and damped
        or driven ones in the full cosine-and-sine basis).
    seed : Breather or (u0, p0), optional
        Initial guess; default the anticontinuous seed.  A breather seed must have the
        same N.  A pair ``(u0, p0)`` has no known accuracy: only its coding and
        participation are checked, and it is never path-followed.
    form : {"auto", "reduced", "full"}
        Shooting form (auto: reduced when the problem is reversible).
    options : ShootingOptions, optional
        Time step, tolerances, scheme.
    continuation : {"auto", "kappa", "none"}
        ``auto``: the direct solve when its family is proven, else path-follow in kappa;
        ``kappa``: always path-follow; ``none``: the direct solve only (a warning in the
        status when its family is not proven).
    n_harmonics : int, optional
        Fourier method: harmonics of ``2 pi / T`` (default chosen by the solver).
    follow : callable, optional
        The path-follower (:data:`Follow`); default :func:`natural_follow`.  The
        continuation layer passes its pseudo-arclength follower, which this layer may not
        import.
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
    follow = follow or natural_follow
    n_steps = steps_per_period(problem, options)
    seed_state = _seed_state(problem, seed, options, n_steps)
    trusted = _trusted_kappa(problem, seed)
    chosen = resolve_form(problem, form)
    path = "direct"
    direct: ShootingResult | None = None
    if problem.branches is not None:
        # a branch coding: the seed is the damped driven responses, checked by their
        # branches, not by a sign coding the identity check and kappa follower know
        continuation = "none"
        trusted = None
    if continuation != "kappa":
        if method == "fourier":
            direct = _fourier(problem, seed_state, options, n_steps, n_harmonics,
                              fourier_options)
        else:
            direct = newton_shooting(problem, *seed_state, form=chosen, options=options)
    # None when there is no converged direct solve to check
    check = None if problem.branches is not None else _identity(seed_state, trusted, problem,
                                                                 direct)
    if isinstance(seed, Breather) and trusted is not None and trusted != problem.params.kappa:
        origin, start_state = trusted, seed_state  # the seed file is the trusted point
    else:
        origin, start_state = 0.0, None  # the anticontinuous limit
    can_follow = trusted is not None and origin != problem.params.kappa
    if direct is None or (continuation == "auto" and can_follow and (
            check is None or not check.holds)):
        result = _followed(problem, chosen, options, start_state, origin, follow, method,
                           n_steps, n_harmonics, fourier_options)
        steps = max(0, len(result.kappa_path) - 1)
        path = f"continued from kappa = {origin:.6g} in {steps} steps"
        if not result.status.converged:  # the state is the last one of the path
            last = result.kappa_path[-1] if result.kappa_path else origin
            path += f", stopped at kappa = {last:.6g} (the state held is that orbit's)"
        if direct is not None:
            why = (f"the direct solve is not proven to be of the seed's family ({check.reason})"
                   if check is not None else
                   f"direct Newton failed ({direct.status.reason})")
            result = replace(result, status=replace(
                result.status, reason=f"{result.status.reason} [{why}; path-followed in kappa]"))
    else:
        result = direct
        if check is not None and not check.holds:
            path = f"direct (family not proven: {check.reason})"
            warning = (f"warning: the family of this orbit is not proven ({check.reason}); it "
                       "may be an orbit of another family: path-follow it (continuation='auto' "
                       "or 'kappa')")
            result = replace(result, status=replace(
                result.status, advice=(warning, *result.status.advice)))
    breather = _from_shooting(problem, result, method, options.scheme)
    return replace(breather, wall_time=_time.perf_counter() - start, path=path)


def _trusted_kappa(problem: BreatherProblem, seed) -> float | None:
    """The kappa at which the seed is an exact orbit of this problem's family: 0 for the
    anticontinuous seed, the seed breather's kappa when it is the same problem otherwise
    (None: a seed of unknown accuracy)."""
    if seed is None:
        return 0.0
    if isinstance(seed, Breather) and seed.converged:
        same = problem.with_(kappa=seed.params.kappa)
        if (same.params.to_dict() == seed.params.with_(Omega=same.params.Omega).to_dict()
                and same.wb == seed.wb and same.ratio == seed.ratio
                and same.family == seed.family and tuple(same.coding) == tuple(
                    seed.problem.coding) and same.turning == seed.problem.turning):
            return float(seed.params.kappa)
    return None


def _identity(seed_state: tuple[np.ndarray, np.ndarray], trusted: float | None,
              problem: BreatherProblem, result: ShootingResult | None) -> IdentityCheck | None:
    """The family check of a converged direct solve (None when there is nothing to check)."""
    if result is None or not result.status.converged:
        return None
    state = (np.asarray(result.u0, float), np.asarray(result.p0, float))
    if trusted is None:  # an explicit guess: coding and participation only
        return check_identity(problem, seed_state, state, accuracy_known=False)
    bound = seed_error_bound(problem, seed_state, trusted)
    return check_identity(problem, seed_state, state, bound=bound)


def _followed(problem: BreatherProblem, form: str, options: ShootingOptions,
              start_state: tuple[np.ndarray, np.ndarray] | None, origin: float,
              follow: Follow, method: str, n_steps: int, n_harmonics: int | None,
              fourier_options: dict[str, Any]) -> ShootingResult:
    """Path-follow with shooting from ``origin`` (``start_state``, default the
    anticontinuous seed); the Fourier method then polishes the followed orbit, which must
    stay the same orbit (distance within 1e-6 of its core)."""
    if start_state is None:
        start_state = anticontinuous_seed(problem.with_(kappa=0.0), dt_max=options.dt_max,
                                          n_half=n_steps // 2)
    followed = follow(problem, form, options, start_state, origin)
    if method != "fourier" or not followed.status.converged:
        return followed
    state = (np.asarray(followed.u0, float), np.asarray(followed.p0, float))
    hb = _fourier(problem, state, options, n_steps, n_harmonics, fourier_options)
    if hb.status.converged:
        core = float(np.max(np.hypot(state[0], state[1] / problem.wb)))
        same = check_identity(problem, state, (hb.u0, hb.p0), bound=1e-6 * core)
        if not same.holds:
            hb = replace(hb, status=SolverStatus(
                False, f"{hb.status.reason}; but harmonic balance left the path-followed orbit "
                       f"({same.reason})", ("use more harmonics or the shooting method",)))
    return replace(hb, kappa_path=followed.kappa_path)


def _seed_state(problem: BreatherProblem, seed, options: ShootingOptions, n_steps: int
                ) -> tuple[np.ndarray, np.ndarray]:
    n = problem.params.N
    if seed is None and problem.branches is not None:
        return damped_seed(problem, options)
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

    if problem.params.is_hamiltonian:
        problem.require_reversible()
    # a damped or driven orbit: solve_harmonic_balance takes the full cosine-and-sine basis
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
