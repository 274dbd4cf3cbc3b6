"""The :class:`Trajectory` result object: sampled states with H(t), K and local energies."""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from floquet_breathers._repr import Displayed, number
from floquet_breathers.integrators.lattice_model import (
    energy_scale,
    sampled_hamiltonian,
    sampled_local_energies,
)
from floquet_breathers.io import ResultFileError, read_result, write_result
from floquet_breathers.model.params import LatticeParams

KIND = "Trajectory"


@dataclass(frozen=True, repr=False)
class Trajectory(Displayed):
    """Samples of a run of the modulated lattice.

    Attributes
    ----------
    params : LatticeParams
    times : (S,) array
    u, p : (S, N) arrays
    energy_momentum : (S,) array
        Extended-phase-space momentum E(t); ``K = H + E`` is conserved by the exact flow.
    hamiltonian : (S,) array
        H(u, p, t) at the samples.
    scheme, dt, n_steps, wall_time, status
        How the run was made; ``status`` is ``"ok"`` or says what went wrong.
    metadata : dict
        Free-form run information (seed, initial condition, ...), saved as attributes.
    """

    params: LatticeParams
    times: np.ndarray
    u: np.ndarray
    p: np.ndarray
    energy_momentum: np.ndarray
    hamiltonian: np.ndarray
    scheme: str
    dt: float
    n_steps: int
    wall_time: float = 0.0
    status: str = "ok"
    metadata: dict = field(default_factory=dict)

    @classmethod
    def from_samples(cls, params: LatticeParams, times, u, p, energy_momentum, **run) -> Trajectory:
        h = sampled_hamiltonian(params, times, u, p)  # non-finite values: the caller checks
        return cls(params, np.asarray(times), np.asarray(u), np.asarray(p),
                   np.asarray(energy_momentum), np.asarray(h), **run)

    @property
    def conserved(self) -> np.ndarray:
        """K(t) = H(t) + E(t)."""
        return self.hamiltonian + self.energy_momentum

    @property
    def max_relative_k_error(self) -> float:
        """``max |K(t) - K(0)| / max(|K(0)|, tiny)``; for a damped or driven lattice the
        energy balance's error relative to the largest of ``|K(0)|``, ``|H|`` and ``|E|``
        over the run (:func:`.lattice_model.energy_scale`: a run from rest has ``K(0) = 0``)."""
        k = self.conserved
        scale = energy_scale(self.params, k[0], self.hamiltonian, self.energy_momentum)
        return float(np.max(np.abs(k - k[0])) / scale)

    def drive_frequency(self) -> np.ndarray:
        """(S,) the drive frequency ``omega(t)`` at the samples (a chirp's sweep; constant
        otherwise, 0 without a drive)."""
        if not self.params.is_driven:
            return np.zeros(self.times.shape)
        return self.params.drive_phase_at(self.times)[1]

    def local_energies(self) -> np.ndarray:
        """e_n(t) at the samples, shape (S, N)."""
        return sampled_local_energies(self.params, self.times, self.u, self.p)[0]

    def to_dict(self) -> dict:
        """The run's numbers as a JSON-able record (what ``simulate --json`` prints)."""
        return {
            "steps": int(self.n_steps),
            "samples": int(self.times.size),
            "dt": float(self.dt),
            "scheme": self.scheme,
            "t_final": float(self.times[-1]),
            "wall_time_s": float(self.wall_time),
            "max_relative_K_error": self.max_relative_k_error,
            "H_initial": float(self.hamiltonian[0]),
            "H_final": float(self.hamiltonian[-1]),
            "status": self.status,
        }

    def save(self, path: str | os.PathLike[str]) -> Path:
        """Write an HDF5 file: times, u, p, local energies, H, K, parameters, run info."""
        run = {"scheme": self.scheme, "dt": self.dt, "n_steps": int(self.n_steps),
               "wall_time": self.wall_time, "status": self.status}
        return write_result(
            path, KIND,
            arrays={"times": self.times, "u": self.u, "p": self.p,
                    "local_energies": self.local_energies(), "H": self.hamiltonian,
                    "K": self.conserved, "E": self.energy_momentum,
                    **({"drive_frequency": self.drive_frequency()}
                       if self.params.is_chirped else {})},
            parameters=self.params.to_dict(),
            extra_attrs={**{f"run_{k}": v for k, v in run.items()},
                         **{f"meta_{k}": v for k, v in self.metadata.items()}},
        )

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> Trajectory:
        arrays, parameters, attrs = read_result(path, KIND)
        missing = [name for name in ("times", "u", "p", "E", "H") if name not in arrays]
        if missing:  # a streamed record that saved only some series
            raise ResultFileError(
                f"{path}: a partial trajectory record without {', '.join(missing)} (saved "
                "with --save/--observables); open it with floquet_breathers.open_dataset")
        params = LatticeParams.from_dict(parameters)
        meta = {k[5:]: v for k, v in attrs.items() if k.startswith("meta_")}
        return cls(params, arrays["times"], arrays["u"], arrays["p"], arrays["E"], arrays["H"],
                   scheme=str(attrs["run_scheme"]), dt=float(attrs["run_dt"]),
                   n_steps=int(attrs["run_n_steps"]), wall_time=float(attrs["run_wall_time"]),
                   status=str(attrs["run_status"]), metadata=meta)

    # -- display ----------------------------------------------------------------------------
    def _display(self) -> tuple[list[tuple[str, Any]], list[tuple[str, Any]]]:
        t_end = float(self.times[-1]) if self.times.size else 0.0
        fields: list[tuple[str, Any]] = [
            ("N", self.params.N), ("samples", int(self.times.size)), ("t_final", number(t_end)),
            ("dt", number(self.dt)), ("scheme", repr(self.scheme)),
            ("K_error", number(self.max_relative_k_error, 2)), ("status", repr(self.status))]
        rows = [("t", f"{number(float(self.times[0]) if self.times.size else 0.0)} .. "
                      f"{number(t_end)}"),
                ("steps", self.n_steps),
                ("max |K - K(0)| / |K(0)|", number(self.max_relative_k_error, 3))]
        return fields, rows
