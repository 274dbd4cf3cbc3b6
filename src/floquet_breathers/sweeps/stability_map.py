"""Stability maps over two parameters: one branch per value of the second parameter.

For a breather problem, a parameter ``p`` (``wb`` at fixed ratio, or a lattice field) on
a grid ``p_0 < .. < p_{n-1}`` and a second parameter ``q`` on ``q_0 .. q_{m-1}``, every row
``q_j`` is one job of a sweep (:func:`floquet_breathers.sweeps.run_sweep`: local process
pool or Dask, resumable, failures recorded): the breather at the start value of ``p``
continued down to ``p_0`` and up to ``p_{n-1}`` with its Floquet spectrum and located
events (:mod:`floquet_breathers.continuation.events`).  The class of a grid point is
that of the nearest branch point with no located event in between (so a boundary falls
where the event was located, not half-way between samples); grid points the branch does
not reach are "not computed".  The located events of all rows are the event curves
drawn on the map (points of one type in neighbouring rows joined by
:func:`event_curves`).
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import Any

import numpy as np

from floquet_breathers._repr import Displayed, listed, number
from floquet_breathers.continuation import Branch, ContinuationOptions, continue_both_ways
from floquet_breathers.continuation.parameter import (
    check_parameter,
    parameter_value,
    problem_at,
    validate_target,
)
from floquet_breathers.io import read_result, write_result
from floquet_breathers.model.params import LatticeParams
from floquet_breathers.orbits import BreatherProblem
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

KIND = "StabilityMap"
SPEC_FILE = "stability_map.json"
#: Short names of the stability classes (grid codes 0..4; -1: not computed).
SHORT = {"stable": "stable", "real instability": "real",
         "period-doubling instability": "period-doubling",
         "oscillatory instability": "oscillatory"}
CLASS_CODES = ("stable", "real instability", "period-doubling instability",
               "oscillatory instability")


@dataclass(frozen=True)
class StabilityMapSpec:
    """Which branches make the map.

    Attributes
    ----------
    problem : BreatherProblem
        The breather (lattice, ratio, family, coding); its value of ``parameter`` is each
        row's start unless ``start`` is given.
    parameter : str
        The continued parameter ``p`` (horizontal axis).
    values : tuple of float
        Grid of ``p`` (increasing).
    second : str
        The parameter ``q`` of the rows (a lattice field, or ``wb`` when ``p`` is one).
    second_values : tuple of float
        Grid of ``q``.
    options : ContinuationOptions
        Steps (default: the grid spacing) and stop conditions of every row.
    start : float or None
        Start value of ``p`` in every row (default the problem's).
    """

    problem: BreatherProblem
    parameter: str
    values: tuple[float, ...]
    second: str
    second_values: tuple[float, ...]
    options: ContinuationOptions = field(default_factory=ContinuationOptions)
    start: float | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.problem, BreatherProblem):
            raise SweepError("a stability map needs a BreatherProblem")
        check_parameter(self.parameter, self.problem)
        check_parameter(self.second, self.problem)
        if self.second == self.parameter:
            raise SweepError(f"the two parameters must differ (both {self.parameter})")
        vals = tuple(float(v) for v in self.values)
        if len(vals) < 2 or np.any(np.diff(vals) <= 0):
            raise SweepError(f"values of {self.parameter} must be at least two increasing "
                             "numbers")
        second = tuple(float(v) for v in self.second_values)
        if not second or len(set(second)) != len(second):
            raise SweepError(f"values of {self.second} must be distinct numbers")
        for v in (vals[0], vals[-1]):
            validate_target(self.problem, self.parameter, v)
        for q in second:
            validate_target(self.problem, self.second, q)
        object.__setattr__(self, "values", vals)
        object.__setattr__(self, "second_values", second)
        start = parameter_value(self.problem, self.parameter) if self.start is None else float(
            self.start)
        if not vals[0] <= start <= vals[-1]:
            raise SweepError(f"the start {self.parameter} = {start:g} must lie within the grid "
                             f"[{vals[0]:g}, {vals[-1]:g}]")
        object.__setattr__(self, "start", start)

    def key(self, row: int) -> str:
        return f"row{row:03d}"

    def jobs(self) -> list[Job]:
        """One job per value of the second parameter: :func:`stability_row`."""
        return [Job(self.key(j), stability_row,
                    {"problem": self.problem, "parameter": self.parameter,
                     "start": self.start, "lower": self.values[0], "upper": self.values[-1],
                     "second": self.second, "q": q, "options": self.options})
                for j, q in enumerate(self.second_values)]

    def to_dict(self) -> dict[str, Any]:
        out = {f.name: getattr(self, f.name) for f in fields(self)
               if f.name not in ("problem", "options")}
        out["values"] = list(self.values)
        out["second_values"] = list(self.second_values)
        out["problem"] = self.problem.to_dict()
        out["params"] = self.problem.params.to_dict()
        out["options"] = self.options.to_dict()
        return out

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> StabilityMapSpec:
        params = LatticeParams.from_dict(data["params"])
        problem = BreatherProblem.from_dict(params.with_(Omega=0.0), data["problem"])
        return cls(problem, str(data["parameter"]), tuple(data["values"]), str(data["second"]),
                   tuple(data["second_values"]),
                   ContinuationOptions.from_dict(data["options"]), data.get("start"))


def stability_row(problem: BreatherProblem, parameter: str, start: float, lower: float,
                  upper: float, second: str, q: float, options: ContinuationOptions) -> Branch:
    """One row of the map: the branch at ``second = q`` from ``start`` down to ``lower``
    and up to ``upper``."""
    row = problem_at(problem_at(problem, second, q), parameter, start)
    return continue_both_ways(row, lower, upper, parameter, options)


def classify_grid(branch: Branch, values: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Class codes (index in :data:`CLASS_CODES`, -1 not computed) and ``max |lambda|`` (0
    where not computed) of ``branch`` at the grid ``values`` (module docstring)."""
    codes = np.full(values.size, -1, int)
    max_abs = np.zeros(values.size)
    pts = [p for p in branch.points if p.stability]
    if not pts:
        return codes, max_abs
    pv = np.array([p.value for p in pts])
    lo, hi = float(pv.min()), float(pv.max())
    events = np.array([e.value for e in branch.events if e.type != "fold"])
    for i, v in enumerate(values):
        if v < lo - 1e-12 or v > hi + 1e-12:
            continue
        order = np.argsort(np.abs(pv - v))
        pick = order[0]
        for k in order[:4]:
            between = events[(events > min(v, pv[k])) & (events < max(v, pv[k]))]
            if not between.size:
                pick = k
                break
        point = pts[int(pick)]
        codes[i] = CLASS_CODES.index(point.stability)
        max_abs[i] = float(point.max_abs)
    return codes, max_abs


@dataclass(frozen=True, eq=False, repr=False)
class StabilityMap(Displayed):
    """The map: classes on the grid and the located events of every row.

    Attributes
    ----------
    spec : StabilityMapSpec
    codes : (m, n) int
        Class of grid point ``(q_j, p_i)`` as an index of :data:`CLASS_CODES` (-1: not
        computed).
    max_abs : (m, n) float
        ``max |lambda|`` there (0 where not computed).
    events : list of dict
        ``{"row", "q", "type", "value", "amplitude"}`` of every located event.
    rows : dict
        ``key -> {"points", "stop_reason"}``.
    missing, failures
        Rows without a result (not run yet, or failed: ``key -> error``).
    """

    spec: StabilityMapSpec
    codes: np.ndarray
    max_abs: np.ndarray
    events: list[dict[str, Any]]
    rows: dict[str, dict[str, Any]]
    missing: tuple[str, ...] = ()
    failures: dict[str, str] = field(default_factory=dict)

    @classmethod
    def from_branches(cls, spec: StabilityMapSpec, found: dict[int, Branch],
                      missing: tuple[str, ...] = (), failures: dict[str, str] | None = None
                      ) -> StabilityMap:
        values = np.asarray(spec.values)
        m = len(spec.second_values)
        codes = np.full((m, values.size), -1, int)
        max_abs = np.zeros((m, values.size))
        events: list[dict[str, Any]] = []
        rows = {}
        for j, branch in sorted(found.items()):
            codes[j], max_abs[j] = classify_grid(branch, values)
            rows[spec.key(j)] = {"points": len(branch), "stop_reason": branch.stop_reason}
            for e in branch.events:
                events.append({"row": j, "q": spec.second_values[j], "type": e.type,
                               "value": e.value, "amplitude": e.amplitude})
        return cls(spec, codes, max_abs, events, rows, tuple(missing), dict(failures or {}))

    @classmethod
    def from_dir(cls, out_dir: str | os.PathLike[str], spec: StabilityMapSpec | None = None
                 ) -> StabilityMap:
        out_dir = Path(out_dir)
        if spec is None:
            spec = StabilityMapSpec.from_dict(read_spec_file(out_dir / SPEC_FILE))
        found, missing, failures = {}, [], {}
        for j in range(len(spec.second_values)):
            key = spec.key(j)
            path = result_path(out_dir, key)
            if path.exists():
                found[j] = Branch.load(path)
                continue
            missing.append(key)
            fail = failure_path(out_dir, key)
            if fail.exists():
                failures[key] = failure_message(fail)
        return cls.from_branches(spec, found, tuple(missing), failures)

    def _display(self) -> tuple[list[tuple[str, Any]], list[tuple[str, Any]]]:
        sp = self.spec
        status = "complete" if not self.missing and not self.failures else (
            f"{len(self.missing)} rows missing, {len(self.failures)} failed")
        fields: list[tuple[str, Any]] = [
            (sp.parameter, f"{number(min(sp.values))}..{number(max(sp.values))}"),
            (sp.second, f"{number(min(sp.second_values))}..{number(max(sp.second_values))}"),
            ("grid", f"{len(sp.second_values)}x{len(sp.values)}"),
            ("events", len(self.events)), ("status", repr(status))]
        rows: list[tuple[str, Any]] = [(name, n) for name, n in self.counts().items() if n]
        rows += [(f"failed {key}", why) for key, why in self.failures.items()]
        rows += listed("event", (
            f"{e.get('type')} at {sp.parameter} = {number(e.get('value'), 7)}, "
            f"{sp.second} = {number(e.get('q'))}, amplitude {number(e.get('amplitude'), 4)}"
            for e in self.events))
        return fields, rows

    def counts(self) -> dict[str, int]:
        out = {SHORT[c]: int(np.count_nonzero(self.codes == i))
               for i, c in enumerate(CLASS_CODES)}
        out["not computed"] = int(np.count_nonzero(self.codes < 0))
        return out

    def to_dict(self) -> dict[str, Any]:
        return {"kind": KIND, "spec": self.spec.to_dict(), "counts": self.counts(),
                "classes": [[SHORT[CLASS_CODES[c]] if c >= 0 else None for c in row]
                            for row in self.codes.tolist()],
                "max_abs": [[float(x) if c >= 0 else None for x, c in zip(r, k, strict=True)]
                            for r, k in zip(self.max_abs.tolist(), self.codes.tolist(),
                                            strict=True)],
                "events": self.events, "rows": self.rows, "missing": list(self.missing),
                "failures": self.failures}

    def save(self, path: str | os.PathLike[str]) -> Path:
        ev = self.events
        arrays = {"values": np.asarray(self.spec.values),
                  "second_values": np.asarray(self.spec.second_values),
                  "codes": self.codes, "max_abs": self.max_abs,
                  "event_row": np.array([e["row"] for e in ev], int),
                  "event_value": np.array([e["value"] for e in ev], float),
                  "event_amplitude": np.array([e["amplitude"] for e in ev], float),
                  "event_type": np.array([e["type"].encode() for e in ev], dtype=bytes)
                  if ev else np.zeros(0, "S1")}
        attrs = {"spec_json": json.dumps(self.spec.to_dict()),
                 "rows_json": json.dumps(self.rows),
                 "missing_json": json.dumps(list(self.missing)),
                 "failures_json": json.dumps(self.failures)}
        # rows (second parameter) by points (continuation parameter), both as coordinates
        sp = self.spec
        dims: dict[str, tuple[str, ...] | str] = {
            "values": "point", "second_values": "row", "codes": ("row", "point"),
            "max_abs": ("row", "point"), sp.parameter: "point", sp.second: "row",
            **{name: "event" for name in arrays if name.startswith("event_")}}
        return write_result(path, KIND, arrays=arrays, parameters=sp.problem.params.to_dict(),
                            extra_attrs=attrs, dims=dims,
                            coordinates={sp.parameter: np.asarray(sp.values, float),
                                         sp.second: np.asarray(sp.second_values, float)})

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> StabilityMap:
        arrays, _, attrs = read_result(path, KIND)
        spec = StabilityMapSpec.from_dict(json.loads(str(attrs["spec_json"])))
        types = [t.decode() if isinstance(t, bytes) else str(t) for t in arrays["event_type"]]
        events = [{"row": int(r), "q": spec.second_values[int(r)], "type": t,
                   "value": float(v), "amplitude": float(a)}
                  for r, t, v, a in zip(arrays["event_row"], types, arrays["event_value"],
                                        arrays["event_amplitude"], strict=True)]
        return cls(spec, np.asarray(arrays["codes"], int), np.asarray(arrays["max_abs"]),
                   events, json.loads(str(attrs["rows_json"])),
                   tuple(json.loads(str(attrs["missing_json"]))),
                   json.loads(str(attrs["failures_json"])))


def event_curves(stability_map: StabilityMap, gap: float | None = None
                 ) -> list[tuple[str, np.ndarray, np.ndarray]]:
    """Polylines ``(type, p, q)`` joining events of one type in neighbouring rows whose
    values differ by less than ``gap`` (default three grid spacings of ``p``)."""
    spec = stability_map.spec
    if gap is None:
        gap = 3.0 * float(np.mean(np.diff(spec.values)))
    order = np.argsort(spec.second_values)
    rank = {int(j): r for r, j in enumerate(order)}
    curves: list[tuple[str, list[float], list[float], int]] = []
    by_row: dict[int, list[dict[str, Any]]] = {}
    for e in stability_map.events:
        by_row.setdefault(rank[int(e["row"])], []).append(e)
    for r in sorted(by_row):
        for e in sorted(by_row[r], key=lambda x: x["value"]):
            kind = "krein" if e["type"] in ("krein-collision", "restabilization") else e["type"]
            best = None
            for c in curves:
                if c[0] == kind and c[3] == r - 1 and abs(c[1][-1] - e["value"]) < gap and (
                        best is None or abs(c[1][-1] - e["value"]) < abs(best[1][-1]
                                                                         - e["value"])):
                    best = c
            if best is None:
                curves.append((kind, [e["value"]], [e["q"]], r))
            else:
                best[1].append(e["value"])
                best[2].append(e["q"])
                curves[curves.index(best)] = (best[0], best[1], best[2], r)
    return [(c[0], np.array(c[1]), np.array(c[2])) for c in curves]


def read_spec_file(path: Path) -> dict[str, Any]:
    """The JSON of a ``stability_map.json`` (:class:`SweepError` naming the file)."""
    if not path.exists():
        raise SweepError(f"{path.parent}: no {SPEC_FILE}; run the stability map into this "
                         "folder first")
    try:
        data = json.loads(path.read_text())
        StabilityMapSpec.from_dict(data)
    except (OSError, UnicodeDecodeError, json.JSONDecodeError, KeyError, TypeError,
            ValueError, AttributeError) as exc:
        raise SweepError(f"{path} is not a valid stability-map spec ({type(exc).__name__}: "
                         f"{exc}); delete it (the row files stay valid) or use another "
                         "folder") from None
    return data


def run_stability_map(spec: StabilityMapSpec, out_dir: str | os.PathLike[str],
                      workers: int | None = None, scheduler: str | None = None,
                      progress: Progress | bool | None = True, retry_failed: bool = True
                      ) -> tuple[StabilityMap, SweepReport]:
    """Run (or resume) the map's rows into ``out_dir`` and collect them; a folder holding
    a map with other settings is refused."""
    out_dir = Path(out_dir)
    claim_folder(out_dir, SPEC_FILE, spec.to_dict(), read_spec_file, "stability map")
    report = run_sweep(spec.jobs(), out_dir, workers=workers, scheduler=scheduler,
                       progress=progress, retry_failed=retry_failed)
    return StabilityMap.from_dir(out_dir, spec), report


__all__ = ["CLASS_CODES", "KIND", "SHORT", "SPEC_FILE", "StabilityMap", "StabilityMapSpec",
           "classify_grid", "event_curves", "run_stability_map", "stability_row"]
