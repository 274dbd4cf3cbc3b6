"""The :class:`FloquetSpectrum` result object (multipliers, Krein signs, verdict)."""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from floquet_breathers._repr import html_table, number, short_repr, text_table
from floquet_breathers.io import read_result, write_result
from floquet_breathers.model.params import LatticeParams
from floquet_breathers.stability.classify import multipliers_from_mu
from floquet_breathers.stability.dissipative import DissipativeVerdict, dissipative_verdict

KIND = "FloquetSpectrum"

_ARRAYS = ("multipliers", "eigenvectors", "krein", "krein_values", "thresholds", "participation",
           "center_weight", "localized", "group", "mu", "mu_thresholds", "monodromy")
_SCALARS = ("period", "t0", "n_steps", "scheme", "extended", "stability", "max_abs", "tolerance",
            "symplecticity_error", "matrix_error", "pairing_error", "orbit_residual",
            "stability_direct", "max_abs_direct", "mu_tolerance", "most_localized", "center",
            "extended_unit_distance", "message", "resolution")


@dataclass(frozen=True, eq=False)
class FloquetSpectrum:
    """Floquet multipliers of a T-periodic orbit with Krein signatures and a verdict.

    Attributes
    ----------
    params : LatticeParams
    period, t0 : float
        Common period T and the initial time of the orbit.
    n_steps : int
        Integration steps over T; ``scheme`` names the splitting scheme.
    extended : bool
        True for the (2N+2)-dimensional autonomous system (u, t, p, E).
    symmetry : {"in", "quad"} or None
        Reversor used for the half-period reduction, if any.
    multipliers : (d,) complex
        Eigenvalues of the monodromy matrix ``monodromy`` (``d = 2N`` or ``2N + 2``).
    eigenvectors : (d, d) complex
        Unit eigenvectors as columns, ordering of :func:`integrators.monodromy`.
    krein : (d,) int
        Krein signature +1 / -1, 0 off the circle or degenerate (see ``stability.krein``).
    krein_values : (d,) float
        ``Im sum xi conj(eta) / |v|^2`` of each eigenvector.
    thresholds : (d,) float
        Resolution of ``|lambda| - 1`` for each multiplier (``stability.precision``).
    participation, center_weight : (d,) float
        Localization of each eigenvector (``stability.localization``).
    localized : (d,) bool
        Internal (breather) mode rather than phonon.
    group : (d,) int
        Id of the (lambda, 1/lambda, conj) set of each multiplier.
    stability : str
        Verdict (from ``mu`` when ``symmetry`` is given, else from the multipliers).
    max_abs : float
        ``max |lambda|`` (from ``mu`` when ``symmetry`` is given).
    tolerance : float
        Resolution of the verdict: on ``mu`` for symmetric orbits, else on ``|lambda| - 1``.
    symplecticity_error : float
        ``max |M^T J M - J|`` of the monodromy (damped: of ``M / exp(-gamma T/2)``, the
        symplectic one).
    matrix_error : float
        Estimated norm of the error of M used for the thresholds.
    pairing_error : float
        How far the multipliers are from exact (lambda, 1/lambda, conj) sets (damped:
        ``max |lambda lambda' - exp(-gamma T)|``, the pairing of :attr:`dissipation`).
    orbit_residual : float
        Periodicity defect of the given state (``max |x(T) - x(0)|``, or for symmetric
        orbits the distance of x(T/2) from the fixed set).
    stability_direct, max_abs_direct : str, float
        Verdict and ``max |lambda|`` from the eigenvalues of M themselves.
    mu : (N,) complex
        Eigenvalues of ``P - I`` (empty without symmetry); ``mu_thresholds`` their resolution.
    mu_tolerance : float
        max of ``mu_thresholds`` (nan without symmetry).
    most_localized : int
        Index of the most localized eigenvector (-1 if none).
    center : int
        Breather centre used for the localization (-1 for the trivial orbit).
    extended_unit_distance : float
        Distance of the extended system's +1 pair from 1 (nan when not extended).
    monodromy : (d, d) float
        The Floquet operator (``S_s M`` for a traveling orbit).
    message : str
        The verdict with its resolution, and warnings.
    resolution : float
        How closely ``|lambda| - 1`` is known for the multipliers the verdict hinges on:
        0 when every multiplier is clearly on or off the circle; for a pair within its
        own uncertainty of +1 or -1 (slow modulation, phonobreathers) the bound on
        ``|lambda| - 1`` that the numbers allow.  Then :attr:`verdict` reads "stable
        within resolution R" and :attr:`max_abs_resolved` is false.
    shift : int
        Step ``s`` of a traveling orbit (the operator is ``S_s M`` over ``T_F``); 0 for a
        stationary one.
    dissipation : DissipativeVerdict or None
        For a damped lattice: attractor / unstable, ``max |lambda|``, the circle of radius
        ``exp(-gamma T/2)`` and the pairing error ``|lambda lambda' - exp(-gamma T)|``
        (:mod:`.dissipative`); None for the Hamiltonian lattice.
    """

    params: LatticeParams
    period: float
    t0: float
    n_steps: int
    scheme: str
    extended: bool
    symmetry: str | None
    multipliers: np.ndarray
    eigenvectors: np.ndarray
    krein: np.ndarray
    krein_values: np.ndarray
    thresholds: np.ndarray
    participation: np.ndarray
    center_weight: np.ndarray
    localized: np.ndarray
    group: np.ndarray
    stability: str
    max_abs: float
    tolerance: float
    symplecticity_error: float
    matrix_error: float
    pairing_error: float
    orbit_residual: float
    stability_direct: str
    max_abs_direct: float
    mu: np.ndarray
    mu_thresholds: np.ndarray
    mu_tolerance: float
    most_localized: int
    center: int
    extended_unit_distance: float
    monodromy: np.ndarray
    message: str
    resolution: float = 0.0
    shift: int = 0
    dissipation: DissipativeVerdict | None = None

    # -- derived ----------------------------------------------------------------------------
    @property
    def moduli(self) -> np.ndarray:
        """``|lambda|``."""
        return np.abs(self.multipliers)

    @property
    def arguments(self) -> np.ndarray:
        """arg lambda in (-pi, pi]."""
        return np.angle(self.multipliers)

    @property
    def is_stable(self) -> bool:
        return self.stability == "stable"

    @property
    def max_abs_resolved(self) -> bool:
        """``max_abs`` is known better than the distance of its pair from the circle."""
        return not (self.is_stable and self.resolution > 0)

    @property
    def verdict(self) -> str:
        """The class, qualified when it rests on an unresolved pair: ``"stable within
        resolution 1.4e-06"`` (the pair's ``|lambda| - 1`` is below 1.4e-06 either way)."""
        if not self.max_abs_resolved:
            return f"stable within resolution {self.resolution:.2g}"
        return self.stability

    @property
    def groups(self) -> list[tuple[int, ...]]:
        """Index sets of the (lambda, 1/lambda, conj) groups."""
        return [tuple(int(i) for i in np.flatnonzero(self.group == g))
                for g in np.unique(self.group)]

    @property
    def mu_multipliers(self) -> np.ndarray:
        """Multipliers rebuilt from ``mu`` (two per mu), empty without symmetry."""
        return multipliers_from_mu(self.mu)

    @property
    def localized_eigenvector(self) -> np.ndarray | None:
        """The most localized eigenvector (None if there is none)."""
        if self.most_localized < 0:
            return None
        return self.eigenvectors[:, self.most_localized]

    # -- serialization ----------------------------------------------------------------------
    def to_dict(self) -> dict[str, Any]:
        """JSON-able summary: multipliers as [re, im] pairs, no eigenvectors or matrix."""

        def pairs(z: np.ndarray) -> list[list[float]]:
            return [[float(v.real), float(v.imag)] for v in np.asarray(z, complex)]

        out: dict[str, Any] = {
            "stability": self.stability,
            "verdict": self.verdict,
            "resolution": float(self.resolution),
            "max_abs": float(self.max_abs),
            "max_abs_resolved": self.max_abs_resolved,
            "tolerance": float(self.tolerance),
            "message": self.message,
            "period": float(self.period),
            "t0": float(self.t0),
            "n_steps": int(self.n_steps),
            "scheme": self.scheme,
            "extended": bool(self.extended),
            "symmetry": self.symmetry,
            "multipliers": pairs(self.multipliers),
            "moduli": [float(x) for x in self.moduli],
            "arguments": [float(x) for x in self.arguments],
            "krein": [int(k) for k in self.krein],
            "localized": [bool(x) for x in self.localized],
            "participation": [float(x) for x in self.participation],
            "groups": [list(g) for g in self.groups],
            "most_localized": int(self.most_localized),
            "symplecticity_error": float(self.symplecticity_error),
            "pairing_error": float(self.pairing_error),
            "orbit_residual": float(self.orbit_residual),
            "stability_direct": self.stability_direct,
            "max_abs_direct": float(self.max_abs_direct),
            "params": self.params.to_dict(),
            "shift": int(self.shift),
        }
        if self.symmetry is not None:
            out["mu"] = pairs(self.mu)
            out["mu_tolerance"] = float(self.mu_tolerance)
        if self.dissipation is not None:
            out["dissipation"] = self.dissipation.to_dict()
        if self.extended:
            out["extended_unit_distance"] = float(self.extended_unit_distance)
        return out

    def save(self, path: str | os.PathLike[str]) -> Path:
        """Write an HDF5 file with every array, scalar and the lattice parameters."""
        arrays = {name: getattr(self, name) for name in _ARRAYS}
        arrays["localized"] = np.asarray(self.localized, dtype=np.int8)
        attrs = {name: getattr(self, name) for name in _SCALARS}
        attrs["symmetry"] = self.symmetry or ""
        attrs["shift"] = int(self.shift)
        return write_result(path, KIND, arrays=arrays, parameters=self.params.to_dict(),
                            extra_attrs=attrs)

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> FloquetSpectrum:
        """Read a file written by :meth:`save`."""
        arrays, parameters, attrs = read_result(path, KIND)
        values: dict[str, Any] = {name: arrays[name] for name in _ARRAYS}
        values["localized"] = np.asarray(arrays["localized"], dtype=bool)
        for name in _SCALARS:
            if name != "resolution":  # files written before it existed lack it
                values[name] = attrs[name]
        for name in ("period", "t0", "max_abs", "tolerance", "symplecticity_error",
                     "matrix_error", "pairing_error", "orbit_residual", "max_abs_direct",
                     "mu_tolerance", "extended_unit_distance"):
            values[name] = float(values[name])
        values["resolution"] = float(attrs.get("resolution", 0.0))
        for name in ("n_steps", "most_localized", "center"):
            values[name] = int(values[name])
        for name in ("scheme", "stability", "stability_direct", "message"):
            values[name] = str(values[name])
        values["extended"] = bool(values["extended"])
        symmetry = str(attrs.get("symmetry", ""))
        params = LatticeParams.from_dict(parameters)
        # the damped verdict is a function of the stored multipliers: recomputed, not stored
        dissipation = dissipative_verdict(values["multipliers"], params.gamma,
                                          values["period"]) if params.is_damped else None
        return cls(params=params, symmetry=symmetry or None,
                   shift=int(attrs.get("shift", 0)), dissipation=dissipation, **values)

    # -- display ----------------------------------------------------------------------------
    def _krein_counts(self) -> str:
        k = np.asarray(self.krein)
        return f"+{int(np.sum(k == 1))}/-{int(np.sum(k == -1))}/0:{int(np.sum(k == 0))}"

    def __repr__(self) -> str:
        return short_repr("FloquetSpectrum", [
            ("", repr(self.verdict)), ("max_abs", number(self.max_abs, 10)),
            ("tolerance", number(self.tolerance, 2)), ("N", self.params.N),
            ("T", number(self.period)), ("multipliers", int(np.size(self.multipliers))),
            ("krein", self._krein_counts()), ("symmetry", repr(self.symmetry)),
            ("extended", self.extended)])

    def summary(self) -> str:
        """A few readable lines: the verdict, the largest modulus and how it was computed."""
        return text_table("FloquetSpectrum", self._rows())

    def _repr_html_(self) -> str:
        return html_table("FloquetSpectrum", self._rows())

    def _rows(self) -> list[tuple[str, Any]]:
        return [
            ("verdict", self.verdict), ("max |lambda|", number(self.max_abs, 12)),
            ("threshold", number(self.tolerance, 3)),
            ("direct eigenvalues", f"{self.stability_direct}, max |lambda| = "
                                   f"{number(self.max_abs_direct, 12)}"),
            ("period T", number(self.period, 10)), ("N", self.params.N),
            ("multipliers", int(np.size(self.multipliers))),
            ("Krein +/-/0", self._krein_counts()),
            ("localized modes", int(np.sum(self.localized))),
            ("symmetry (reversor)", self.symmetry or "none"),
            ("extended system", self.extended),
            ("symplecticity error", number(self.symplecticity_error, 3)),
            ("message", self.message)]
