"""Stability panorama over many frequency ratios (paper fig_phonon_band_breathers).

For ``wb/Omega = m_b/m_m`` with fixed ``m_b`` (10 in the paper) and ``m_m = 2 .. 30``,
and for each family (in phase / in quadrature), the Sievers-Takeno breather is continued
in ``wb`` (:func:`floquet_breathers.continuation.continue_both_ways`) from a seed
frequency down to ``wb_min`` and up to ``wb_max`` or until it fails, delocalizes or
(on request) enters a phonon band.  Each (m_m, family) is one job of a sweep
(:func:`floquet_breathers.sweeps.run_sweep`), so the panorama runs on a process pool or
a Dask cluster and resumes after an interruption.

Every computed point is a breather at ``(Omega, wb)`` with ``Omega = wb m_m / m_b``:
the points of one ratio lie on the straight line ``wb = (m_b/m_m) Omega`` of slope
``m_b/m_m``, as in the paper's figure, where they are drawn over the first-order phonon
band replicas ``w = m Omega +- w_q`` (:mod:`floquet_breathers.spectral.bands`).
"""

from __future__ import annotations

import json
import os
from dataclasses import asdict, dataclass, field, fields
from fractions import Fraction
from pathlib import Path
from typing import Any, cast

import numpy as np

from floquet_breathers._repr import Displayed, listed, number
from floquet_breathers.continuation import (
    Branch,
    ContinuationOptions,
    continue_both_ways,
)
from floquet_breathers.io import read_result, write_result
from floquet_breathers.model.params import LatticeParams
from floquet_breathers.orbits import FAMILIES, BreatherProblem, FrequencyRatio, parse_coding
from floquet_breathers.orbits.problem import Family
from floquet_breathers.progress import Progress
from floquet_breathers.sweeps.jobs import (
    Job,
    SweepError,
    claim_folder,
    failure_message,
    failure_path,
    result_path,
)
from floquet_breathers.sweeps.runner import SweepReport, run_sweep

KIND = "Panorama"
SPEC_FILE = "panorama.json"


def reduced_ratio(m_b: int, m_m: int) -> FrequencyRatio:
    """``m_b/m_m`` in lowest terms (``10/4`` -> ``5/2``): the common period is that of
    the reduced fraction."""
    frac = Fraction(int(m_b), int(m_m))
    return FrequencyRatio(frac.numerator, frac.denominator)


@dataclass(frozen=True)
class PanoramaSpec:
    """Which branches make the panorama.

    Attributes
    ----------
    m_b : int
        Breather index of the ratios ``m_b/m_m``.
    m_m : tuple of int
        Modulation indices (one line of points each).
    families : tuple of str
        ``"in"`` and/or ``"quad"``.
    wb_seed : float
        Frequency of the first breather of each branch (found from the anticontinuous
        limit); ``seed_offsets`` are tried next if no breather is found there.
    wb_min, wb_max : float
        Ends of the continuation in ``wb``.
    mode : str
        Anticontinuous coding (``"st"``: Sievers-Takeno).
    params : LatticeParams
        The lattice (``Omega`` is set by each ratio).
    options : ContinuationOptions
        Steps and stop conditions of every branch.
    seed_offsets : tuple of float
        Alternative seed frequencies ``wb_seed + offset``.
    """

    m_b: int = 10
    m_m: tuple[int, ...] = tuple(range(2, 31))
    families: tuple[str, ...] = FAMILIES
    wb_seed: float = 0.98
    wb_min: float = 0.955
    wb_max: float = 1.03
    mode: str = "st"
    params: LatticeParams = field(default_factory=LatticeParams)
    options: ContinuationOptions = field(default_factory=ContinuationOptions)
    seed_offsets: tuple[float, ...] = (-0.01, 0.01, -0.02)

    def __post_init__(self) -> None:
        if isinstance(self.m_b, bool) or not isinstance(self.m_b, int) or self.m_b < 1:
            raise SweepError(f"m_b must be a positive integer, got {self.m_b!r}")
        m_m = tuple(int(m) for m in self.m_m)
        if not m_m or any(m < 1 for m in m_m) or len(set(m_m)) != len(m_m):
            raise SweepError(f"m_m must be distinct positive integers, got {self.m_m!r}")
        object.__setattr__(self, "m_m", m_m)
        fams = tuple(self.families)
        if not fams or any(f not in FAMILIES for f in fams):
            raise SweepError(f"families must be among {FAMILIES}, got {self.families!r}")
        object.__setattr__(self, "families", fams)
        if not (0 < self.wb_min <= self.wb_seed <= self.wb_max):
            raise SweepError(f"need 0 < wb_min <= wb_seed <= wb_max, got {self.wb_min}, "
                             f"{self.wb_seed}, {self.wb_max}")
        parse_coding(self.mode)
        object.__setattr__(self, "params", self.params.with_(Omega=0.0))
        object.__setattr__(self, "seed_offsets", tuple(float(x) for x in self.seed_offsets))

    def ratio(self, m_m: int) -> FrequencyRatio:
        return reduced_ratio(self.m_b, m_m)

    def key(self, m_m: int, family: str) -> str:
        """Job key / file stem, e.g. ``"mb10_mm07_in"``."""
        return f"mb{self.m_b}_mm{m_m:02d}_{family}"

    @property
    def seeds(self) -> tuple[float, ...]:
        cands = [self.wb_seed] + [self.wb_seed + d for d in self.seed_offsets]
        return tuple(w for w in cands if self.wb_min <= w <= self.wb_max)

    def jobs(self) -> list[Job]:
        """One job per (m_m, family): :func:`panorama_branch`."""
        return [Job(self.key(m, fam), panorama_branch,
                    {"ratio": str(self.ratio(m)), "family": fam, "mode": self.mode,
                     "params": self.params, "seeds": self.seeds, "wb_min": self.wb_min,
                     "wb_max": self.wb_max, "options": self.options})
                for m in self.m_m for fam in self.families]

    def to_dict(self) -> dict[str, Any]:
        out = {f.name: getattr(self, f.name) for f in fields(self)
               if f.name not in ("params", "options")}
        out["m_m"] = list(self.m_m)
        out["families"] = list(self.families)
        out["seed_offsets"] = list(self.seed_offsets)
        out["params"] = asdict(self.params)
        out["options"] = self.options.to_dict()
        return out

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> PanoramaSpec:
        values = {f.name: data[f.name] for f in fields(cls) if f.name in data}
        values["params"] = LatticeParams.from_dict(values["params"])
        values["options"] = ContinuationOptions.from_dict(values["options"])
        values["m_m"] = tuple(int(m) for m in values["m_m"])
        values["families"] = tuple(values["families"])
        values["seed_offsets"] = tuple(values.get("seed_offsets", ()))
        values["m_b"] = int(values["m_b"])
        return cls(**values)


def panorama_branch(ratio: str, family: str, mode: str, params: LatticeParams,
                    seeds: tuple[float, ...], wb_min: float, wb_max: float,
                    options: ContinuationOptions) -> Branch:
    """One branch of the panorama: the first seed frequency with a breather, continued
    down to ``wb_min`` and up to ``wb_max``.  With no breather at any seed the (empty)
    branch of the last seed is returned; its ``stop_reason`` says why."""
    branch = None
    for wb in seeds:
        problem = BreatherProblem(params, wb, FrequencyRatio.parse(ratio),
                                  cast(Family, family), parse_coding(mode))
        branch = continue_both_ways(problem, wb_min, wb_max, options=options)
        if len(branch):
            return branch
    if branch is None:
        raise SweepError(f"no seed frequency inside [{wb_min}, {wb_max}]")
    return branch


@dataclass(frozen=True, eq=False, repr=False)
class Panorama(Displayed):
    """Every point of the panorama's branches, as a flat table.

    Attributes
    ----------
    spec : PanoramaSpec
    m_m : (k,) int
    family : (k,) str
    Omega, wb, max_abs : (k,) float
    stability : (k,) str
        Class of each point (``stability.STABILITY_CLASSES``).
    branches : dict
        ``key -> {"points", "stop_reason", "wb_range"}`` for every branch found.
    missing : tuple of str
        Keys with no result file (not run yet, or failed: see ``failures``).
    failures : dict
        ``key -> error message`` of failed jobs.
    events : list of dict
        The located events of every branch: ``{"m_m", "family", "type", "wb", "Omega",
        "amplitude"}``.
    resolution : (k,) float
        Resolution of each point's verdict (:attr:`.BranchPoint.verdict`): above 0 for a
        stable point whose pair is within its own uncertainty of +-1 ("stable within
        resolution R"); zeros for files that predate it.
    """

    spec: PanoramaSpec
    m_m: np.ndarray
    family: np.ndarray
    Omega: np.ndarray
    wb: np.ndarray
    max_abs: np.ndarray
    stability: np.ndarray
    branches: dict[str, dict[str, Any]]
    missing: tuple[str, ...] = ()
    failures: dict[str, str] = field(default_factory=dict)
    events: list[dict[str, Any]] = field(default_factory=list)
    resolution: np.ndarray = field(default_factory=lambda: np.zeros(0))

    def __len__(self) -> int:
        return int(self.wb.size)

    @classmethod
    def from_branches(cls, spec: PanoramaSpec, found: dict[tuple[int, str], Branch],
                      missing: tuple[str, ...] = (), failures: dict[str, str] | None = None
                      ) -> Panorama:
        cols: dict[str, list] = {k: [] for k in ("m_m", "family", "Omega", "wb", "max_abs",
                                                 "stability", "resolution")}
        info = {}
        events: list[dict[str, Any]] = []
        for (m, fam), branch in sorted(found.items()):
            ratio = spec.ratio(m)
            events += [{"m_m": int(m), "family": fam, "type": e.type, "wb": float(e.value),
                        "Omega": float(ratio.omega_for(e.value)),
                        "amplitude": float(e.amplitude)} for e in branch.events
                       if branch.parameter == "wb"]
            info[spec.key(m, fam)] = {
                "points": len(branch), "stop_reason": branch.stop_reason,
                "wb_range": [float(branch.wb.min()), float(branch.wb.max())] if len(branch)
                else []}
            for p in branch.points:
                cols["m_m"].append(m)
                cols["family"].append(fam)
                cols["Omega"].append(p.Omega)
                cols["wb"].append(p.wb)
                cols["max_abs"].append(p.max_abs)
                cols["stability"].append(p.stability)
                cols["resolution"].append(p.resolution)
        return cls(spec, np.array(cols["m_m"], int), np.array(cols["family"], dtype=str),
                   np.array(cols["Omega"], float), np.array(cols["wb"], float),
                   np.array(cols["max_abs"], float), np.array(cols["stability"], dtype=str),
                   info, tuple(missing), dict(failures or {}), events,
                   np.array(cols["resolution"], float))

    @classmethod
    def from_dir(cls, out_dir: str | os.PathLike[str], spec: PanoramaSpec | None = None
                 ) -> Panorama:
        """Collect the branch files of a panorama folder (spec from ``panorama.json``)."""
        out_dir = Path(out_dir)
        if spec is None:
            spec_path = out_dir / SPEC_FILE
            if not spec_path.exists():
                raise SweepError(f"{out_dir}: no {SPEC_FILE}; pass the PanoramaSpec or run "
                                 "the panorama into this folder first")
            spec = PanoramaSpec.from_dict(read_spec_file(spec_path))
        found, missing, failures = {}, [], {}
        for m in spec.m_m:
            for fam in spec.families:
                key = spec.key(m, fam)
                path = result_path(out_dir, key)
                if path.exists():
                    found[(m, fam)] = Branch.load(path)
                    continue
                missing.append(key)
                fail = failure_path(out_dir, key)
                if fail.exists():
                    failures[key] = failure_message(fail)
        return cls.from_branches(spec, found, tuple(missing), failures)

    def _display(self) -> tuple[list[tuple[str, Any]], list[tuple[str, Any]]]:
        sp = self.spec
        status = "complete" if not self.missing and not self.failures else (
            f"{len(self.missing)} branches missing, {len(self.failures)} failed")
        fields: list[tuple[str, Any]] = [
            ("m_b", sp.m_b), ("m_m", f"{min(sp.m_m)}..{max(sp.m_m)}"),
            ("families", "/".join(sp.families)), ("points", len(self)),
            ("events", len(self.events)), ("status", repr(status))]
        rows: list[tuple[str, Any]] = [(fam, ", ".join(f"{c}: {n}" for c, n in counts.items()))
                for fam, counts in self.counts().items()]
        rows += [(f"failed {key}", why) for key, why in self.failures.items()]
        rows += listed("event", (
            f"{e.get('type')} at wb = {number(e.get('wb'), 7)} (m_m = {e.get('m_m')}, "
            f"{e.get('family')}), amplitude {number(e.get('amplitude'), 4)}"
            for e in self.events))
        return fields, rows

    def counts(self) -> dict[str, dict[str, int]]:
        """Points per stability class for each family (a stable point whose verdict rests
        on an unresolved pair counts as "stable within resolution")."""
        out: dict[str, dict[str, int]] = {}
        resolution = self.resolution if self.resolution.size == self.wb.size else np.zeros(
            self.wb.size)
        labels = np.where((self.stability == "stable") & (resolution > 0),
                          "stable within resolution", self.stability)
        for fam in self.spec.families:
            classes, n = np.unique(labels[self.family == fam], return_counts=True)
            out[fam] = {str(c): int(k) for c, k in zip(classes, n, strict=True)}
        return out

    def to_dict(self) -> dict[str, Any]:
        return {"spec": self.spec.to_dict(), "points": len(self), "counts": self.counts(),
                "branches": self.branches, "missing": list(self.missing),
                "failures": self.failures, "events": self.events}

    def save(self, path: str | os.PathLike[str]) -> Path:
        """One HDF5 file with the point table (``kind = "Panorama"``)."""
        def text(a: np.ndarray) -> np.ndarray:
            return np.array([s.encode() for s in a], dtype=bytes) if a.size else np.zeros(
                0, "S1")

        arrays = {"m_m": self.m_m, "family": text(self.family), "Omega": self.Omega,
                  "wb": self.wb, "max_abs": self.max_abs, "stability": text(self.stability),
                  "resolution": (self.resolution if self.resolution.size == self.wb.size
                                 else np.zeros(self.wb.size))}
        attrs = {"spec_json": json.dumps(self.spec.to_dict()),
                 "branches_json": json.dumps(self.branches),
                 "missing_json": json.dumps(list(self.missing)),
                 "failures_json": json.dumps(self.failures),
                 "events_json": json.dumps(self.events)}
        # one `point` dimension; the parameters and labels of each point as coordinates
        return write_result(path, KIND, arrays=arrays, parameters=self.spec.params.to_dict(),
                            extra_attrs=attrs, dims=dict.fromkeys(arrays, "point"),
                            coordinates=dict.fromkeys(("wb", "Omega", "m_m", "family")))

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> Panorama:
        arrays, _, attrs = read_result(path, KIND)

        def text(a: np.ndarray) -> np.ndarray:
            return np.array([v.decode() if isinstance(v, bytes) else str(v) for v in a],
                            dtype=str)

        return cls(PanoramaSpec.from_dict(json.loads(attrs["spec_json"])),
                   np.asarray(arrays["m_m"], int), text(arrays["family"]),
                   np.asarray(arrays["Omega"], float), np.asarray(arrays["wb"], float),
                   np.asarray(arrays["max_abs"], float), text(arrays["stability"]),
                   json.loads(attrs["branches_json"]),
                   tuple(json.loads(attrs["missing_json"])),
                   json.loads(attrs["failures_json"]),
                   json.loads(str(attrs.get("events_json", "[]"))),
                   np.asarray(arrays.get("resolution", np.zeros(len(arrays["wb"]))), float))


def read_spec_file(path: Path) -> dict[str, Any]:
    """The JSON of a ``panorama.json``, or :class:`SweepError` naming the file."""
    try:
        data = json.loads(path.read_text())
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise SweepError(f"{path} is not a readable panorama spec ({exc}); delete it (the "
                         "branch files stay valid) or use another folder") from None
    try:
        PanoramaSpec.from_dict(data)
    except (KeyError, TypeError, ValueError, AttributeError) as exc:
        raise SweepError(f"{path} is not a valid panorama spec ({type(exc).__name__}: {exc}); "
                         "delete it (the branch files stay valid) or use another folder"
                         ) from None
    return data


def run_panorama(spec: PanoramaSpec, out_dir: str | os.PathLike[str],
                 workers: int | None = None, scheduler: str | None = None,
                 progress: Progress | bool | None = True, retry_failed: bool = True
                 ) -> tuple[Panorama, SweepReport]:
    """Run (or resume) the panorama's branches into ``out_dir`` and collect them.

    The spec is written to ``<out>/panorama.json``; a folder made with another spec is
    refused (its files would be mixed up) - use a new folder.
    """
    out_dir = Path(out_dir)
    claim_folder(out_dir, SPEC_FILE, spec.to_dict(), read_spec_file, "panorama")
    report = run_sweep(spec.jobs(), out_dir, workers=workers, scheduler=scheduler,
                       progress=progress, retry_failed=retry_failed)
    return Panorama.from_dir(out_dir, spec), report


__all__ = ["KIND", "SPEC_FILE", "Panorama", "PanoramaSpec", "panorama_branch", "reduced_ratio",
           "run_panorama"]
