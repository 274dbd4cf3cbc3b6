"""Frequency-response curves of a damped driven lattice: the figure experimentalists draw.

Against the drive frequency ``omega_d`` (the continuation parameter ``drive_frequency``,
:mod:`.parameter`: the response period follows the drive), a :class:`ResponseCurve` holds

* the **uniform response** - every site on the same branch of the single damped driven
  oscillator (the coding ``L,...,L`` of :class:`~floquet_breathers.orbits.BreatherProblem`):
  started at the lower end of the range on the low branch and continued by arclength to
  the upper end, it goes round both folds of a bistable (hard or soft) resonance, so the
  whole S-shaped curve is one branch; when the oscillator is already bistable at the lower
  end the high branch is started there too;
* the **breather branches** - any branch coding (default ``H``: one site on the high
  branch, the others low): started in the middle of the uniform response's bistable range
  (between its two folds, where the coding's branches coexist) and continued both ways.

Each point carries its **amplitude**, ``max_t |u_c(t)|`` of the centre site over one period
(:data:`MEASURE`; every site for the uniform response), its attractor verdict and
``max |lambda|``; each branch its located events (folds, multipliers through +1 - the
symmetry-breaking branch points of the uniform response -, period doubling,
Neimark-Sacker; :mod:`.dissipative_census`).

With a parametric modulation, ``Omega`` is tied to the drive by the ratio
:data:`RATIO` (``omega_d / Omega = wb / Omega``), so the zero state's parametric
instability tongues of the damped Hill problem map onto ranges of ``omega_d``; they are
shaded by :func:`floquet_breathers.plotting.response.plot_response` (its ``tongue``:
:func:`floquet_breathers.spectral.response_tongues.parametric_tongue`).  Without a modulation the
curve's notes say that there is no tongue.
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from floquet_breathers._repr import html_table, number, short_repr
from floquet_breathers.continuation.branch import Branch
from floquet_breathers.continuation.engine import continue_both_ways, continue_in_parameter
from floquet_breathers.continuation.options import ContinuationError, ContinuationOptions
from floquet_breathers.continuation.point_progress import point_progress
from floquet_breathers.io import read_result, write_result
from floquet_breathers.model.params import LatticeParams
from floquet_breathers.orbits import BreatherProblem
from floquet_breathers.orbits.damped_seeds import oscillator_responses, single_site_params
from floquet_breathers.orbits.problem import is_branch_coding, parse_branches
from floquet_breathers.orbits.seeds import SeedError
from floquet_breathers.progress import Progress, task

KIND = "ResponseCurve"
PARAMETER = "drive_frequency"
#: The amplitude of every point.
MEASURE = "max_t |u_c(t)| of the centre site over one period"
#: ``wb / Omega`` of every response problem: ``wb = omega_d`` and, with the modulation on,
#: ``Omega = omega_d`` (the primary resonance).
RATIO = "1"
#: Event types marked on a response curve (the attractor change coincides with one).
MARKED = ("fold", "real", "period-doubling", "neimark-sacker")


@dataclass(frozen=True)
class ResponseBranch:
    """One branch of a :class:`ResponseCurve`, in branch order.

    Attributes
    ----------
    label : str
        E.g. ``"uniform"`` or ``"breather H"``.
    code : str
        Its branch coding (``"L,L,L"``, ``"H"`` ...).
    values, amplitude, max_abs : (k,) arrays
        ``omega_d``, :data:`MEASURE` and ``max |lambda|`` of its points.
    stable : (k,) bool
        Attractor (every multiplier inside the unit circle).
    events : tuple of dict
        ``{"type", "value", "amplitude", "multipliers"}`` of its marked events (the
        amplitude by :data:`MEASURE`, interpolated along the branch).
    stop_reason : str
        Why each side of its continuation stopped.
    """

    label: str
    code: str
    values: np.ndarray
    amplitude: np.ndarray
    stable: np.ndarray
    max_abs: np.ndarray
    events: tuple[dict[str, Any], ...] = ()
    stop_reason: str = ""

    @classmethod
    def from_branch(cls, label: str, branch: Branch) -> ResponseBranch:
        """The response branch of a continued :class:`Branch` in ``drive_frequency``."""
        amplitude = np.array([centre_peak(branch, i) for i in range(len(branch))])
        stable = np.array([p.max_abs < 1.0 for p in branch.points], bool)
        position = np.array([p.position(branch.origin) for p in branch.points])
        events = []
        for e in branch.events:
            if e.type not in MARKED:
                continue
            amp = float(np.interp(e.arclength, position, amplitude)) if len(branch) else math.nan
            events.append({"type": e.type, "value": float(e.value), "amplitude": amp,
                           "multipliers": [complex(z) for z in np.asarray(e.multipliers)]})
        return cls(label, branch.problem.mode, branch.values, amplitude, stable,
                   branch.max_abs, tuple(events), branch.stop_reason)


def centre_peak(branch: Branch, index: int) -> float:
    """:data:`MEASURE` of point ``index`` (one period integrated on its own grid)."""
    orbit = branch.breather(index)
    centre = branch.problem.center_site
    return float(np.max(np.abs(orbit.trajectory(1).u[:, centre])))


@dataclass(frozen=True)
class ResponseCurve:
    """Response branches against ``omega_d`` (module docstring).

    Attributes
    ----------
    params : LatticeParams
        The lattice at the lower end (``drive_frequency`` there).
    lower, upper : float
        The range of ``omega_d``.
    branches : tuple of ResponseBranch
        Uniform first, then the breather branches.
    notes : tuple of str
        What was not computed and why (a coding with no bistable range to start in, the
        tongue not shaded ...).
    """

    params: LatticeParams
    lower: float
    upper: float
    branches: tuple[ResponseBranch, ...]
    notes: tuple[str, ...] = field(default=())

    # -- records ------------------------------------------------------------------------
    def to_dict(self) -> dict[str, Any]:
        return {"parameter": PARAMETER, "lower": self.lower, "upper": self.upper,
                "measure": MEASURE, "notes": list(self.notes),
                "branches": [{
                    "label": b.label, "code": b.code, "points": int(b.values.size),
                    "values": b.values.tolist(), "amplitude": b.amplitude.tolist(),
                    "stable": b.stable.tolist(), "max_abs": b.max_abs.tolist(),
                    "events": [{**e, "multipliers": [[z.real, z.imag] for z in
                                                     e["multipliers"]]} for e in b.events],
                    "stop_reason": b.stop_reason} for b in self.branches],
                "params": self.params.to_dict()}

    def summary(self) -> str:
        lines = [f"frequency response, omega_d = {number(self.lower)} .. {number(self.upper)}"
                 f" (N = {self.params.N}, amplitude: {MEASURE})"]
        for b in self.branches:
            stable = int(np.count_nonzero(b.stable))
            lines.append(f"  {b.label} ({b.code}): {b.values.size} points, {stable} attractors"
                         f", amplitude {number(float(np.min(b.amplitude)), 4)} .. "
                         f"{number(float(np.max(b.amplitude)), 4)}" if b.values.size else
                         f"  {b.label} ({b.code}): no point ({b.stop_reason})")
            for e in b.events:
                lines.append(f"    {e['type']} at omega_d = {e['value']:.10g} (amplitude "
                             f"{e['amplitude']:.4g})")
        lines += [f"  note: {n}" for n in self.notes]
        return "\n".join(lines)

    def __repr__(self) -> str:
        events = sum(len(b.events) for b in self.branches)
        return short_repr("ResponseCurve", [
            ("omega_d", f"{number(self.lower)}..{number(self.upper)}"), ("N", self.params.N),
            ("branches", len(self.branches)),
            ("points", sum(b.values.size for b in self.branches)), ("events", events)])

    def _repr_html_(self) -> str:
        rows: list[tuple[str, Any]] = [
            ("omega_d", f"{number(self.lower)} .. {number(self.upper)}"),
            ("N", self.params.N), ("amplitude", MEASURE)]
        for b in self.branches:
            rows.append((f"{b.label} ({b.code})",
                         f"{b.values.size} points, {int(np.count_nonzero(b.stable))} "
                         f"attractors, events: "
                         + (", ".join(f"{e['type']} at {e['value']:.10g}" for e in b.events)
                            or "none")))
        rows += [("note", n) for n in self.notes]
        return html_table("ResponseCurve", rows)

    def to_arrays(self) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
        """The curve as flat arrays (every point with its ``drive_frequency``, ``branch``
        index ..., every event as ``event_*``) and scalar attributes (the range, the
        branches' labels, codings, stop reasons and events as JSON, the notes), the form
        of :meth:`save` and of a figure's data file; :meth:`from_arrays` reads it back."""
        arrays: dict[str, np.ndarray] = {
            PARAMETER: _cat([b.values for b in self.branches]),
            "amplitude": _cat([b.amplitude for b in self.branches]),
            "stable": _cat([b.stable for b in self.branches]).astype(np.int8),
            "max_abs": _cat([b.max_abs for b in self.branches]),
            "branch": _cat([np.full(b.values.size, i) for i, b in enumerate(self.branches)]
                           ).astype(np.int64)}
        events = [(i, e) for i, b in enumerate(self.branches) for e in b.events]
        arrays.update({
            "event_value": np.array([e["value"] for _, e in events], float),
            "event_amplitude": np.array([e["amplitude"] for _, e in events], float),
            "event_branch": np.array([i for i, _ in events], np.int64),
            "event_type": np.array([e["type"].encode() for _, e in events], dtype=bytes)
            if events else np.zeros(0, dtype="S1")})
        meta = [{"label": b.label, "code": b.code, "stop_reason": b.stop_reason,
                 "events": [{k: v for k, v in e.items() if k != "multipliers"}
                            | {"multipliers": [[z.real, z.imag] for z in e["multipliers"]]}
                            for e in b.events]} for b in self.branches]
        attrs = {"lower": float(self.lower), "upper": float(self.upper),
                 "measure": MEASURE, "branches_json": json.dumps(meta),
                 "notes_json": json.dumps(list(self.notes))}
        return arrays, attrs

    def save(self, path: str | os.PathLike[str]) -> Path:
        """Write the curve atomically to an HDF5 file (``kind = "ResponseCurve"``): every
        point along ``point`` with ``drive_frequency`` as its coordinate and its
        ``branch`` index, every event along ``event`` (:meth:`to_arrays`)."""
        arrays, attrs = self.to_arrays()
        dims = {name: "event" if name.startswith("event_") else "point" for name in arrays}
        return write_result(path, KIND, arrays=arrays, parameters=self.params.to_dict(),
                            extra_attrs=attrs, dims=dims, coordinates={PARAMETER: None})

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> ResponseCurve:
        """Read a file written by :meth:`save`."""
        arrays, parameters, attrs = read_result(path, KIND)
        return cls.from_arrays(LatticeParams.from_dict(parameters), arrays, attrs)

    @classmethod
    def from_arrays(cls, params: LatticeParams, arrays: Mapping[str, Any],
                    attrs: Mapping[str, Any]) -> ResponseCurve:
        """The curve of :meth:`to_arrays` (one mapping may hold both) on lattice ``params``."""
        meta = json.loads(str(attrs["branches_json"]))
        owner = np.asarray(arrays["branch"], int)
        branches = []
        for i, m in enumerate(meta):
            sel = owner == i
            events = tuple({**e, "multipliers": [complex(*z) for z in e["multipliers"]]}
                           for e in m["events"])
            branches.append(ResponseBranch(
                m["label"], m["code"], np.asarray(arrays[PARAMETER], float)[sel],
                np.asarray(arrays["amplitude"], float)[sel],
                np.asarray(arrays["stable"], bool)[sel],
                np.asarray(arrays["max_abs"], float)[sel], events, m["stop_reason"]))
        return cls(params, float(attrs["lower"]), float(attrs["upper"]), tuple(branches),
                   tuple(json.loads(str(attrs["notes_json"]))))


def _cat(parts: list[np.ndarray]) -> np.ndarray:
    return np.concatenate(parts) if parts else np.zeros(0)


# -- computing ---------------------------------------------------------------------------
def response_problem(params: LatticeParams, omega_d: float, code: str) -> BreatherProblem:
    """The primary-resonance problem of a branch coding at ``omega_d``: ``wb = omega_d``
    at the ratio 1 (against ``omega_d``, or against ``Omega = omega_d`` with the
    modulation on: the seeds of :mod:`floquet_breathers.orbits.damped_seeds` are those of
    the primary resonance)."""
    if not is_branch_coding(code):
        raise ContinuationError(f"code {code!r}: give a branch coding of L, M, H entries, "
                                "e.g. H or H,L,L")
    parse_branches(code)
    if not params.is_driven:
        raise ContinuationError("a frequency response needs an additive drive: give "
                                "drive_amplitude != 0")
    lattice = params.with_(drive_frequency=float(omega_d), Omega=0.0)
    return BreatherProblem.create(float(omega_d), RATIO, mode=code, params=lattice)


def response_curves(params: LatticeParams, lower: float, upper: float,
                    codes: tuple[str, ...] = ("H",), options: ContinuationOptions | None = None,
                    uniform: bool = True, progress: Progress | bool | None = None
                    ) -> ResponseCurve:
    """The uniform response and the breather branches of ``codes`` on ``[lower, upper]``
    (module docstring).

    Parameters
    ----------
    params : LatticeParams
        A damped lattice with an additive drive (its ``drive_frequency`` is replaced).
    lower, upper : float
        The range of ``omega_d`` (``0 < lower < upper``).
    codes : tuple of str
        Branch codings of the breather branches (``()``: the uniform response only).
    options : ContinuationOptions, optional
        Default: arclength steps of 0.05 with every event kind.
    uniform : bool
        Compute the uniform response (needed to place the breathers' start).
    progress : Progress or bool, optional
        Reports each branch as a task counting its points (:mod:`floquet_breathers.progress`).
    """
    if not (0 < lower < upper and math.isfinite(upper)):
        raise ContinuationError(f"the range of omega_d must be 0 < lower < upper, got "
                                f"{lower!r} .. {upper!r}")
    options = options or ContinuationOptions(step=0.05, predictor="arclength")
    n = params.N
    branches: list[ResponseBranch] = []
    notes: list[str] = []
    folds: list[float] = []
    if uniform:
        start = oscillator_responses(single_site_params(params.with_(drive_frequency=lower)),
                                     lower, options.shooting)
        for name in [r.branch for r in start if r.branch in ("L", "H")]:
            code = ",".join([name] * n)
            with task(progress, None, f"response: uniform {name}") as bar:
                branch = continue_in_parameter(response_problem(params, lower, code),
                                               PARAMETER, upper, options,
                                               progress=point_progress(bar))
            branches.append(ResponseBranch.from_branch(f"uniform {name}", branch))
            folds += [e.value for e in branch.events if e.type == "fold"]
    for code in codes:
        if len(folds) < 2:
            notes.append(f"breather {code}: not started, the uniform response has no bistable "
                         f"range in {lower:g} .. {upper:g} (no two folds)")
            continue
        middle = 0.5 * (min(folds) + max(folds))
        try:
            problem = response_problem(params, middle, code)
            with task(progress, None, f"response: breather {code}") as bar:
                branch = continue_both_ways(problem, lower, upper, PARAMETER, options,
                                            progress=point_progress(bar))
        except SeedError as exc:
            notes.append(f"breather {code}: no seed at omega_d = {middle:.6g} ({exc})")
            continue
        branches.append(ResponseBranch.from_branch(f"breather {code}", branch))
    if not params.is_modulated:
        notes.append("no parametric tongue: the lattice is not modulated, its zero state "
                     "has no parametric instability")
    return ResponseCurve(params.with_(drive_frequency=lower), float(lower), float(upper),
                         tuple(branches), tuple(notes))


__all__ = ["KIND", "MARKED", "MEASURE", "RATIO", "ResponseBranch", "ResponseCurve", "centre_peak",
           "response_curves", "response_problem"]
