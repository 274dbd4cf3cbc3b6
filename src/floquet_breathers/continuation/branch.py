"""The :class:`Branch` result: orbits along a continuation parameter, with stability.

A branch is a sequence of :class:`BranchPoint` (one exact breather - stationary or
traveling, see :mod:`.family` - each: its state
``(u0, p0)`` at ``t = 0``, the Newton record, and its Floquet multipliers with Krein
signatures, stability class and ``max |lambda|``), plus how each end of the branch
stopped (:class:`BranchEnd`).  It is saved to one HDF5 file (``kind = "Branch"``) with
the arrays stacked over the points:

* ``values, wb, Omega, period`` (k,), ``u0, p0`` (k, N);
* ``multipliers`` (k, 2N) complex, ``krein`` (k, 2N) int, ``mu`` (k, N) complex (empty
  second axis without the reversible reduction; rows of NaN where no spectrum was made);
* ``stability``, ``status`` (k,) strings; ``max_abs, tolerance, background`` (k,);
* traveling branches also ``core_amplitude`` (k,), ``singular_values`` (k, 4) and the free
  directions ``null_vectors`` (k, 2, 2N) with their count ``near_null`` (k,); the attribute
  ``problem_kind`` names the problem type (files without it hold stationary breathers).

:meth:`Branch.save` rewrites the whole file atomically (:func:`floquet_breathers.io.
write_result`), so the continuation can save after every point: a crash loses at most
the point being computed.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from floquet_breathers._repr import Displayed, Records, html_table, number, short_repr
from floquet_breathers.continuation.event_record import CAUSES, events_arrays, events_from
from floquet_breathers.continuation.family import (
    family_of,
    point_spectrum,
    problem_attrs,
    problem_from_attrs,
)
from floquet_breathers.continuation.options import ContinuationError, ContinuationOptions
from floquet_breathers.continuation.parameter import Problem, problem_at
from floquet_breathers.continuation.point import BranchPoint
from floquet_breathers.io import read_result, write_result
from floquet_breathers.model.params import LatticeParams
from floquet_breathers.orbits import Breather, TravelingBreather
from floquet_breathers.orbits.protocol import OrbitContext
from floquet_breathers.stability import STABILITY_CLASSES, FloquetSpectrum

#: Free directions stored per point of a traveling branch (at most two near-null ones).
MAX_NULL = 2
#: Smallest singular values stored per point of a traveling branch.
N_SINGULAR = 4

KIND = "Branch"

#: Stop codes of a branch end.
STOP_CODES = {
    "end": "reached the requested end value",
    "failed": "Newton failed down to the smallest step",
    "coding": "the breather lost its coding (jumped to another orbit) down to the smallest step",
    "delocalized": "the orbit delocalized (background comparable to the core)",
    "vanished": "the orbit shrank to u = p = 0",
    "band": "the next value enters a phonon band / replica where the user asked to stop",
    "max_points": "the branch has the maximum number of points",
    "event": "a terminal event fired (the branch ends at the point past it)",
}


@dataclass(frozen=True, repr=False)
class BranchEnd(Displayed):
    """How one end of a branch stopped: ``side`` ("up" / "down" in the parameter),
    ``code`` (a key of :data:`STOP_CODES`), ``reason`` in words, and the parameter
    ``value`` of the last point there."""

    side: str
    code: str
    reason: str
    value: float

    def to_dict(self) -> dict[str, Any]:
        return {"side": self.side, "code": self.code, "reason": self.reason,
                "value": self.value}

    def _display(self) -> tuple[list[tuple[str, Any]], list[tuple[str, Any]]]:
        return ([("side", self.side), ("value", number(self.value, 10)),
                 ("status", self.code)], [("reason", self.reason)])


def _traveling_fields(arrays: dict[str, np.ndarray], i: int) -> dict[str, Any]:
    """Point ``i``'s traveling-branch datasets (absent in older files: defaults)."""
    out: dict[str, Any] = {}
    if "core_amplitude" in arrays:
        out["core_amplitude"] = float(arrays["core_amplitude"][i])
    if "singular_values" in arrays:
        row = np.asarray(arrays["singular_values"][i], float)
        out["singular_values"] = row[np.isfinite(row)]
    if "null_vectors" in arrays and "near_null" in arrays:
        count = int(arrays["near_null"][i])
        out["null_vectors"] = np.asarray(arrays["null_vectors"][i][:count], float)
    return out


def _optional_fields(arrays: dict[str, np.ndarray], i: int) -> dict[str, Any]:
    """Point ``i``'s arclength and event records (absent in older files: defaults)."""
    out: dict[str, Any] = {}
    if "arclength" in arrays:
        out["arclength"] = float(arrays["arclength"][i])
    if "resolution" in arrays:
        out["resolution"] = float(arrays["resolution"][i])
    for name in RAGGED:
        if name in arrays and arrays[name].ndim == 2 and f"{name}_count" in arrays:
            count = int(arrays[f"{name}_count"][i])
            out[name] = np.asarray(arrays[name][i][:count], float)
    return out


#: Per-point records of varying length, stored zero-padded with their counts.
RAGGED = ("tangent", "internal_angles", "band_angles")


def _ragged(name: str, rows: list[np.ndarray]) -> dict[str, np.ndarray]:
    """``name`` as (k, width) zero-padded rows and ``name_count`` (k,) (files hold only
    finite numbers)."""
    width = max((np.asarray(r).size for r in rows), default=0)
    out = np.zeros((len(rows), width))
    counts = np.zeros(len(rows), int)
    for i, r in enumerate(rows):
        r = np.asarray(r, float).reshape(-1)
        out[i, :r.size] = r
        counts[i] = r.size
    return {name: out, f"{name}_count": counts}


def _strings(values: list[str]) -> np.ndarray:
    return np.array([v.encode("utf-8") for v in values], dtype=bytes) if values else np.zeros(
        0, dtype="S1")


def _decode(array: np.ndarray) -> list[str]:
    return [v.decode("utf-8") if isinstance(v, bytes) else str(v) for v in np.atleast_1d(array)]


@dataclass(frozen=True, eq=False)
class Branch:
    """A continued family of breathers with their stability.

    Attributes
    ----------
    problem : BreatherProblem or TravelingProblem
        The problem at the first point (the others differ only in ``parameter``).
    parameter : str
        Continuation parameter: ``"wb"`` (fixed ratio) or a lattice field.
    points : tuple of BranchPoint
        In the order they were computed.
    form : str
        Shooting form used (``"reduced"`` or ``"full"``).
    symmetry : str or None
        Family used for the reversible Floquet reduction (None: full monodromy).
    options : ContinuationOptions
    origin : float
        Parameter value of the first computed point (where ``problem`` is set).  Values
        above it are the "up" side of the branch, values below the "down" side.
    targets : tuple of float
        End values requested so far (at most one per side).
    ends : tuple of BranchEnd
        Why each side stopped (at most one per side, "down" first).  A side with a target
        but no end is still running (a file saved mid-run, e.g. before a crash): see
        :attr:`pending_targets` and :func:`.engine.resume_branch`.
    events : tuple of BranchEvent
        Located events (:mod:`.events`) in branch order.

    The points are kept in branch order (:meth:`BranchPoint.position`): increasing
    parameter for natural continuation, increasing arclength for pseudo-arclength
    continuation, which may turn back in the parameter at folds.
    """

    problem: Problem
    parameter: str
    points: tuple[BranchPoint, ...]
    form: str
    symmetry: str | None
    options: ContinuationOptions
    origin: float
    targets: tuple[float, ...] = ()
    ends: tuple[BranchEnd, ...] = ()
    events: tuple[Any, ...] = ()

    def __post_init__(self) -> None:
        # the events (and ends) print one line each, not as one 500-line tuple
        object.__setattr__(self, "events", Records(self.events))
        object.__setattr__(self, "ends", Records(self.ends))

    # -- containers -------------------------------------------------------------------------
    def __len__(self) -> int:
        return len(self.points)

    def _stack(self, name: str, dtype: Any = float) -> np.ndarray:
        return np.array([getattr(p, name) for p in self.points], dtype=dtype)

    @property
    def values(self) -> np.ndarray:
        return self._stack("value")

    @property
    def wb(self) -> np.ndarray:
        return self._stack("wb")

    @property
    def Omega(self) -> np.ndarray:  # noqa: N802 - physics name
        return self._stack("Omega")

    @property
    def period(self) -> np.ndarray:
        return self._stack("period")

    @property
    def n_steps(self) -> np.ndarray:
        return self._stack("n_steps", int)

    @property
    def u0(self) -> np.ndarray:
        return np.array([p.u0 for p in self.points]).reshape(len(self), self.problem.params.N)

    @property
    def p0(self) -> np.ndarray:
        return np.array([p.p0 for p in self.points]).reshape(len(self), self.problem.params.N)

    @property
    def iterations(self) -> np.ndarray:
        return self._stack("iterations", int)

    @property
    def residual(self) -> np.ndarray:
        return self._stack("residual")

    @property
    def max_abs(self) -> np.ndarray:
        return self._stack("max_abs")

    @property
    def stability(self) -> list[str]:
        return [p.stability for p in self.points]

    @property
    def background(self) -> np.ndarray:
        return self._stack("background")

    def _padded(self, name: str, width: int, fill: Any, dtype: Any) -> np.ndarray:
        out = np.full((len(self), width), fill, dtype=dtype)
        for i, p in enumerate(self.points):
            row = np.asarray(getattr(p, name)).reshape(-1)
            if name == "singular_values":
                row = row[:width]
                out[i, :row.size] = row
            elif row.size == width:
                out[i] = row
        return out

    def _null_stack(self) -> np.ndarray:
        """(k, MAX_NULL, 2N) free directions, zero rows where there are fewer."""
        dim = 2 * self.problem.params.N
        out = np.zeros((len(self), MAX_NULL, dim))
        for i, p in enumerate(self.points):
            rows = np.asarray(p.null_vectors, float)
            if rows.size:
                rows = rows.reshape(-1, dim)[:MAX_NULL]
                out[i, :rows.shape[0]] = rows
        return out

    @property
    def multipliers(self) -> np.ndarray:
        """(k, 2N) complex; NaN rows where no spectrum was computed."""
        return self._padded("multipliers", 2 * self.problem.params.N, np.nan, complex)

    @property
    def krein(self) -> np.ndarray:
        """(k, 2N) Krein signatures (0 where no spectrum was computed)."""
        return self._padded("krein", 2 * self.problem.params.N, 0, np.int8)

    @property
    def mu(self) -> np.ndarray:
        """(k, N) complex with the reversible reduction, else (k, 0)."""
        width = self.problem.params.N if self.symmetry is not None else 0
        return self._padded("mu", width, np.nan, complex)

    def side_of(self, value: float) -> str:
        """``"up"`` for values above :attr:`origin`, else ``"down"``."""
        return "up" if value > self.origin else "down"

    def end(self, side: str) -> BranchEnd | None:
        """The end of ``side`` ("up" / "down"), None if that side has not stopped."""
        return next((e for e in self.ends if e.side == side), None)

    def event(self, which: Any) -> Any:
        """An event given as itself or by its index in :attr:`events`
        (:class:`ContinuationError` for an index out of range)."""
        if not isinstance(which, int | np.integer):
            return which
        try:
            return self.events[int(which)]
        except IndexError:
            raise ContinuationError(f"the branch has {len(self.events)} events; event index "
                                    f"{int(which)} does not exist") from None

    def side_end(self, side: str) -> tuple[BranchPoint, BranchPoint | None]:
        """The last point on ``side`` ("up": the highest position, "down": the lowest) and
        its neighbour (None for a one-point branch): where a run on that side goes on."""
        if side == "up":
            return self.points[-1], self.points[-2] if len(self) > 1 else None
        return self.points[0], self.points[1] if len(self) > 1 else None

    @property
    def pending_targets(self) -> tuple[float, ...]:
        """Requested end values whose side has not stopped yet (an interrupted run)."""
        return tuple(t for t in self.targets if self.end(self.side_of(t)) is None)

    @property
    def complete(self) -> bool:
        return bool(self.targets) and not self.pending_targets

    @property
    def stop_code(self) -> str:
        """Code of the end of the last requested side (``"running"`` while a side is
        pending); e.g. ``"end"``, ``"delocalized"`` (see :data:`STOP_CODES`)."""
        if self.pending_targets or not self.ends:
            return "running"
        last = self.end(self.side_of(self.targets[-1])) if self.targets else None
        return (last or self.ends[-1]).code

    @property
    def stop_reason(self) -> str:
        """Every end in words (and the pending sides)."""
        parts = [f"{e.side} at {self.parameter} = {e.value:.8g}: {e.reason}" for e in self.ends]
        parts += [f"{self.side_of(t)} towards {self.parameter} = {t:.8g}: running (incomplete; "
                  "resume it)" for t in self.pending_targets]
        return "; ".join(parts) if parts else "no run yet"

    # -- points as objects --------------------------------------------------------------------
    @property
    def kind(self) -> str:
        """``"Breather"`` or ``"TravelingBreather"``: the family of the problem."""
        return family_of(self.problem).kind

    def problem_at(self, index: int) -> Problem:
        """The problem (:class:`BreatherProblem` / :class:`TravelingProblem`) of point
        ``index``."""
        return problem_at(self.problem, self.parameter, self.points[index].value)

    def breather(self, index: int) -> Breather | TravelingBreather:
        """Point ``index`` as a :class:`Breather` or :class:`TravelingBreather` (on its own
        time grid)."""
        return family_of(self.problem).orbit(self.problem_at(index), self.points[index],
                                             self.form, self.options.shooting.scheme)

    def orbit_context(self, index: int) -> OrbitContext:
        """The :class:`~floquet_breathers.orbits.protocol.OrbitContext` of point ``index``
        (its lattice, the branch's scheme and reversor, the orbit's centre and shift): what
        makes a point read from a file a ``PeriodicOrbit`` again."""
        orbit = self.breather(index)
        return OrbitContext(orbit.params, orbit.scheme, self.symmetry if orbit.shift == 0
                            else None, orbit.center, orbit.shift)

    def spectrum(self, index: int) -> FloquetSpectrum:
        """A freshly computed Floquet spectrum of point ``index`` (with eigenvectors)."""
        return family_of(self.problem).spectrum(self.problem_at(index), self.points[index],
                                                self.symmetry, self.options.shooting.scheme)

    def stability_intervals(self) -> list[dict[str, Any]]:
        """The stability runs with located boundaries: ``{"stability", "start", "stop"}``
        where a run's ends are the located events between it and its neighbours (the
        event that causes the change, :data:`CAUSES`, else the event whose classes
        below/above match, else the first one there) and the branch's end points
        otherwise."""
        runs = self.stability_runs()
        pts = self.points
        out = [{"stability": r["stability"], "start": r["start"], "stop": r["stop"]}
               for r in runs]
        index = 0
        for k in range(len(runs) - 1):
            index += runs[k]["points"]
            a, b = pts[index - 1], pts[index]
            lo, hi = sorted((a.position(self.origin), b.position(self.origin)))
            between = [e for e in self.events if lo <= e.arclength <= hi and e.type != "fold"]
            if not between:
                continue
            classes = {a.stability, b.stability}
            match = [e for e in between if {e.stability_below, e.stability_above} == classes]
            # the event that makes the change: a band entry between the same two points
            # carries the same classes but is not where the instability starts
            causal = [e for e in match or between
                      if any(e.type in CAUSES.get(c, ()) for c in classes)]
            value = (causal or match or between)[0].value
            out[k]["stop"] = value
            out[k + 1]["start"] = value
        return out

    def stability_text(self) -> str:
        """E.g. ``"stable 0.955-0.96946918, oscillatory 0.96946918-0.97772734, ..."``."""
        short = {"stable": "stable", "real instability": "real",
                 "period-doubling instability": "period-doubling",
                 "oscillatory instability": "oscillatory", "": "no spectrum"}
        return ", ".join(f"{short.get(r['stability'], r['stability'])} {r['start']:.8g}-"
                         f"{r['stop']:.8g}" for r in self.stability_intervals())

    def stability_runs(self) -> list[dict[str, Any]]:
        """Maximal runs of consecutive points with the same class, in point order:
        ``{"stability", "start", "stop", "points", "max_abs", "resolution"}`` (``max_abs``
        and ``resolution`` the largest over the run: a stable run with a resolution above
        0 is "stable within resolution R")."""
        runs: list[dict[str, Any]] = []
        for p in self.points:
            if runs and runs[-1]["stability"] == p.stability:
                run = runs[-1]
                run["stop"] = p.value
                run["points"] += 1
                run["max_abs"] = max(run["max_abs"], p.max_abs)
                run["resolution"] = max(run["resolution"], p.resolution)
            else:
                runs.append({"stability": p.stability, "start": p.value, "stop": p.value,
                             "points": 1, "max_abs": p.max_abs, "resolution": p.resolution})
        return runs

    # -- building -----------------------------------------------------------------------------
    def with_points(self, new: list[BranchPoint] | tuple[BranchPoint, ...]) -> Branch:
        """A copy with ``new`` points merged in (kept in increasing parameter order)."""
        pts = sorted((*self.points, *new), key=lambda p: p.position(self.origin))
        return replace(self, points=tuple(pts))

    def with_events(self, new: list[Any] | tuple[Any, ...]) -> Branch:
        """A copy with ``new`` events merged in (branch order)."""
        return replace(self, events=tuple(sorted((*self.events, *new),
                                                 key=lambda e: e.arclength)))

    def with_end(self, end: BranchEnd) -> Branch:
        """A copy with the end of ``end.side`` set (replacing an earlier one)."""
        ends = [e for e in self.ends if e.side != end.side] + [end]
        return replace(self, ends=tuple(sorted(ends, key=lambda e: e.side != "down")))

    def with_target(self, target: float) -> Branch:
        """A copy with ``target`` as the requested end of its side (its end cleared)."""
        side = self.side_of(target)
        targets = tuple(t for t in self.targets if self.side_of(t) != side) + (float(target),)
        return replace(self, targets=targets, ends=tuple(e for e in self.ends if e.side != side))

    # -- records ------------------------------------------------------------------------------
    def to_dict(self, states: bool = False) -> dict[str, Any]:
        """JSON-able summary; ``states=True`` adds u0, p0 and the multipliers."""
        out: dict[str, Any] = {
            "parameter": self.parameter, "kind": self.kind, "points": len(self),
            **self.problem.to_dict(),
            "N": self.problem.params.N, "form": self.form, "symmetry": self.symmetry,
            "origin": self.origin, "targets": list(self.targets), "stop_code": self.stop_code,
            "stop_reason": self.stop_reason,
            "ends": [e.to_dict() for e in self.ends],
            "values": self.values.tolist(), "stability": self.stability,
            "verdicts": [p.verdict for p in self.points],
            "resolution": self._stack("resolution").tolist(),
            "max_abs": self.max_abs.tolist(), "iterations": self.iterations.tolist(),
            "residual": self.residual.tolist(), "background": self.background.tolist(),
            "runs": self.stability_runs(), "intervals": self.stability_intervals(),
            "events": [e.to_dict(states) for e in self.events],
            "options": self.options.to_dict(),
            "params": self.problem.params.to_dict(),
        }
        if states:
            lam = self.multipliers
            out["u0"] = self.u0.tolist()
            out["p0"] = self.p0.tolist()
            out["multipliers"] = [[[float(z.real), float(z.imag)] for z in row] for row in lam]
            out["krein"] = self.krein.tolist()
        return out

    def summary(self) -> str:
        """A few readable lines: range, points, stability runs and why it stopped."""
        pr = self.problem
        if not self.points:
            return f"empty branch in {self.parameter} ({self.stop_reason})"
        v = self.values
        lines = [f"branch in {self.parameter}: {len(self)} points from {v[0]:.6g} to {v[-1]:.6g}"
                 f" ({family_of(pr).label(pr)}, N = {pr.params.N})"]
        for run in self.stability_runs():
            label = run["stability"] or "no spectrum"
            if run["stability"] == "stable" and run["resolution"] > 0:
                label = f"stable within resolution {run['resolution']:.2g}"
            lines.append(f"  {run['start']:.6g} .. {run['stop']:.6g}: {label} "
                         f"({run['points']} points, max |lambda| up to {run['max_abs']:.6g})")
        if any(p.stability for p in self.points):
            lines.append(f"  stability: {self.stability_text()}")
        for e in self.events:
            lines.append(f"  event: {e.describe()}")
        lines.append(f"  Newton updates per point: mean {float(np.mean(self.iterations)):.2f}, "
                     f"max residual {float(np.max(self.residual)):.1e}")
        lines.append(f"  stopped: {self.stop_reason}")
        return "\n".join(lines)

    def save(self, path: str | os.PathLike[str]) -> Path:
        """Write the branch atomically to an HDF5 file (``kind = "Branch"``)."""
        n_pts = len(self)
        n = self.problem.params.N
        arrays = {
            "values": self.values, "wb": self.wb, "Omega": self.Omega, "period": self.period,
            "n_steps": self.n_steps, "u0": self.u0.reshape(n_pts, n),
            "p0": self.p0.reshape(n_pts, n), "iterations": self.iterations,
            "jacobian_evaluations": self._stack("jacobian_evaluations", int),
            "residual": self.residual, "periodicity_error": self._stack("periodicity_error"),
            "step": self._stack("step"), "multipliers": self.multipliers, "krein": self.krein,
            "mu": self.mu, "stability": _strings(self.stability), "max_abs": self.max_abs,
            "tolerance": self._stack("tolerance"), "background": self.background,
            "in_band": self._stack("in_band", np.int8),
            "in_replica": self._stack("in_replica", np.int8),
            "wall_time": self._stack("wall_time"),
            "status": _strings([p.status for p in self.points]),
            "spectrum_message": _strings([p.spectrum_message for p in self.points]),
            "arclength": np.array([p.position(self.origin) for p in self.points], float),
            "resolution": self._stack("resolution"),
        }
        for name in RAGGED:
            arrays.update(_ragged(name, [getattr(p, name) for p in self.points]))
        arrays.update(events_arrays(self.events, n))
        family = family_of(self.problem)
        if family.kind == "TravelingBreather":  # the records only traveling points have
            arrays.update({
                "core_amplitude": self._stack("core_amplitude"),
                "singular_values": self._padded("singular_values", N_SINGULAR, np.nan, float),
                "near_null": np.array([np.asarray(p.null_vectors).shape[0]
                                       if np.asarray(p.null_vectors).size else 0
                                       for p in self.points], dtype=int),
                "null_vectors": self._null_stack(),
            })
        attrs = problem_attrs(self.problem)
        attrs.update({
            "parameter": self.parameter, "form": self.form, "symmetry": self.symmetry or "",
            "options_json": json.dumps(self.options.to_dict()), "origin": float(self.origin),
            "targets_json": json.dumps([float(t) for t in self.targets]),
            "ends_json": json.dumps([e.to_dict() for e in self.ends]),
            "stop_code": self.stop_code, "points": n_pts,
            "events_json": json.dumps([e.to_dict() for e in self.events]),
        })
        return write_result(path, KIND, arrays=arrays, parameters=self.problem.params.to_dict(),
                            extra_attrs=attrs, **self._file_axes(arrays))

    def _file_axes(self, arrays: dict[str, np.ndarray]) -> dict[str, Any]:
        """The netCDF layout of a branch file: every record along ``point`` (multipliers
        along ``mode``, states along ``site``), events along ``event``, the parameter,
        ``wb`` and ``Omega`` as coordinates (``ds.max_abs.plot(x="wb")``)."""
        dims: dict[str, tuple[str, ...] | str] = {
            name: "event" if name.startswith("event_") else "point" for name in arrays}
        for name in (*RAGGED, "singular_values"):
            if name in arrays:
                dims[name] = ("point", f"{name}_entry")
        coordinates: dict[str, Any] = {"wb": None, "Omega": None}
        if self.parameter not in arrays:
            coordinates[self.parameter] = self.values
            dims[self.parameter] = "point"
        else:
            coordinates[self.parameter] = None
        if self.events:
            coordinates.update(event_value=np.array([e.value for e in self.events], float),
                               event_type=_strings([e.type for e in self.events]))
        return {"dims": dims, "coordinates": coordinates}

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> Branch:
        """Read a file written by :meth:`save`."""
        arrays, parameters, attrs = read_result(path, KIND)
        problem = problem_from_attrs(LatticeParams.from_dict(parameters), attrs)
        options = ContinuationOptions.from_dict(json.loads(attrs["options_json"]))
        symmetry = str(attrs.get("symmetry", "")) or None
        n_pts = int(attrs["points"])
        stability = _decode(arrays["stability"]) if n_pts else []
        status = _decode(arrays["status"]) if n_pts else []
        messages = _decode(arrays["spectrum_message"]) if n_pts else []
        points = []
        for i in range(n_pts):
            lam = np.asarray(arrays["multipliers"][i])
            has = bool(np.all(np.isfinite(lam))) and lam.size > 0
            mu = np.asarray(arrays["mu"][i]) if arrays["mu"].ndim == 2 else np.zeros(0, complex)
            points.append(BranchPoint(
                value=float(arrays["values"][i]), wb=float(arrays["wb"][i]),
                Omega=float(arrays["Omega"][i]), period=float(arrays["period"][i]),
                n_steps=int(arrays["n_steps"][i]), u0=np.array(arrays["u0"][i], float),
                p0=np.array(arrays["p0"][i], float), iterations=int(arrays["iterations"][i]),
                jacobian_evaluations=int(arrays["jacobian_evaluations"][i]),
                residual=float(arrays["residual"][i]),
                periodicity_error=float(arrays["periodicity_error"][i]), status=status[i],
                step=float(arrays["step"][i]),
                multipliers=lam.astype(complex) if has else np.zeros(0, complex),
                krein=np.asarray(arrays["krein"][i], int) if has else np.zeros(0, int),
                mu=mu.astype(complex) if has and mu.size else np.zeros(0, complex),
                stability=stability[i], max_abs=float(arrays["max_abs"][i]),
                tolerance=float(arrays["tolerance"][i]), spectrum_message=messages[i],
                background=float(arrays["background"][i]),
                in_band=bool(arrays["in_band"][i]), in_replica=bool(arrays["in_replica"][i]),
                wall_time=float(arrays["wall_time"][i]), **_traveling_fields(arrays, i),
                **_optional_fields(arrays, i)))
        ends = tuple(BranchEnd(str(e["side"]), str(e["code"]), str(e["reason"]),
                               float(e["value"])) for e in json.loads(attrs["ends_json"]))
        targets = tuple(float(t) for t in json.loads(attrs["targets_json"]))
        events = events_from(json.loads(str(attrs.get("events_json", "[]"))), arrays)
        branch = cls(problem, str(attrs["parameter"]), tuple(points), str(attrs["form"]),
                     symmetry, options, float(attrs["origin"]), targets, ends, events)
        # each point is a PeriodicOrbit again (its context is not stored in the file)
        return replace(branch, points=tuple(replace(p, context=branch.orbit_context(i))
                                            for i, p in enumerate(branch.points)))


    # -- display ------------------------------------------------------------------------------
    def __repr__(self) -> str:
        pr = self.problem
        span = (f"{number(self.values[0])}..{number(self.values[-1])}" if self.points
                else "empty")
        classes = sorted({p.stability or "no spectrum" for p in self.points})
        return short_repr("Branch", [
            ("", family_of(pr).label(pr)), ("N", pr.params.N),
            ("parameter", self.parameter), (self.parameter, span), ("points", len(self)),
            ("classes", "/".join(classes)), ("stop", self.stop_code)])

    def _repr_html_(self) -> str:
        rows: list[tuple[str, Any]] = [
            ("problem", f"{family_of(self.problem).label(self.problem)}, "
                        f"N = {self.problem.params.N}"),
            ("parameter", self.parameter), ("points", len(self))]
        for run in self.stability_runs():
            rows.append((f"{number(run['start'])} .. {number(run['stop'])}",
                         f"{run['stability'] or 'no spectrum'} ({run['points']} points, "
                         f"max |lambda| up to {number(run['max_abs'], 8)})"))
        rows.append(("stopped", self.stop_reason))
        return html_table("Branch", rows)


__all__ = ["KIND", "MAX_NULL", "N_SINGULAR", "STABILITY_CLASSES", "STOP_CODES", "Branch",
           "BranchEnd", "BranchPoint", "point_spectrum"]
