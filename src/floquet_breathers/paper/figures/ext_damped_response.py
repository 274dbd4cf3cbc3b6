"""ext_damped_response (beyond the paper): the frequency-response curve of a damped driven
lattice, the figure experimentalists draw.

A hard lattice (``V = u^2/2 + u^4/4``, ``kappa = 0.01``, ring) with damping
``gamma = 0.05`` and a uniform additive drive ``A cos(omega_d t)``, ``A = 0.1``: against
``omega_d`` the uniform response (every site the same single damped driven oscillator),
continued by arclength round both folds of its S-shaped curve, and the breather branch
``H`` (the centre site on the oscillator's high branch, the others low), started inside
the bistable range and continued both ways
(:func:`floquet_breathers.continuation.response.response_curves`).  Attractors solid,
unstable points dashed, located folds (and multipliers through +1, the uniform
response's symmetry-breaking branch points) marked; no modulation, so no parametric
tongue.  Quick: N = 3, arclength steps 0.1 (about 20 s); full: N = 5, steps 0.05.
"""

from __future__ import annotations

import json
from typing import Any

import numpy as np

from floquet_breathers.continuation import ContinuationOptions
from floquet_breathers.continuation.response import (
    ResponseBranch,
    ResponseCurve,
    response_curves,
)
from floquet_breathers.model.params import LatticeParams
from floquet_breathers.orbits import ShootingOptions
from floquet_breathers.paper.datafile import strings, text
from floquet_breathers.paper.registry import FigureSpec
from floquet_breathers.progress import Progress, task

#: The damped driven hard lattice (drive_frequency: the lower end of the range).
LATTICE = dict(kappa=0.01, potential="phi4(beta=1.0)", d2=0.0, damping=0.05,
               drive_amplitude=0.1)
LOWER, UPPER = 1.0, 1.8
CODES = ("H",)


def lattice(quick: bool) -> LatticeParams:
    """The lattice of the figure (N = 3 quick, 5 full)."""
    return LatticeParams(N=3 if quick else 5, drive_frequency=LOWER, **LATTICE)


def flatten(curve: ResponseCurve) -> dict[str, Any]:
    """A response curve as the arrays and scalars of a figure data file."""
    branches = curve.branches
    events = [(i, e) for i, b in enumerate(branches) for e in b.events]
    return {
        "omega_d": np.concatenate([b.values for b in branches]),
        "amplitude": np.concatenate([b.amplitude for b in branches]),
        "stable": np.concatenate([b.stable for b in branches]).astype(np.int8),
        "max_abs": np.concatenate([b.max_abs for b in branches]),
        "branch": np.concatenate([np.full(b.values.size, i) for i, b in enumerate(branches)]),
        "labels": strings([b.label for b in branches]),
        "codes": strings([b.code for b in branches]),
        "event_branch": np.array([i for i, _ in events], int),
        "event_type": strings([e["type"] for _, e in events]),
        "event_omega_d": np.array([e["value"] for _, e in events], float),
        "event_amplitude": np.array([e["amplitude"] for _, e in events], float),
        "lower": curve.lower, "upper": curve.upper,
        "params_json": json.dumps(curve.params.to_dict()),
        "notes": " | ".join(curve.notes)}


def unflatten(data: dict[str, Any]) -> ResponseCurve:
    """The :class:`ResponseCurve` of :func:`flatten` (without multipliers and stop reasons)."""
    owner = np.asarray(data["branch"], int)
    e_owner = np.asarray(data["event_branch"], int)
    types = text(data["event_type"]) if e_owner.size else []
    branches = []
    for i, (label, code) in enumerate(zip(text(data["labels"]), text(data["codes"]),
                                          strict=True)):
        sel = owner == i
        events = tuple({"type": types[k], "value": float(data["event_omega_d"][k]),
                        "amplitude": float(data["event_amplitude"][k]), "multipliers": []}
                       for k in np.flatnonzero(e_owner == i))
        branches.append(ResponseBranch(label, code, np.asarray(data["omega_d"], float)[sel],
                                       np.asarray(data["amplitude"], float)[sel],
                                       np.asarray(data["stable"], bool)[sel],
                                       np.asarray(data["max_abs"], float)[sel], events))
    params = LatticeParams.from_dict(json.loads(str(data["params_json"])))
    return ResponseCurve(params, float(data["lower"]), float(data["upper"]), tuple(branches))


def compute(quick: bool, progress: Progress | None = None) -> dict[str, Any]:
    """The uniform response and the breather branch ``H``."""
    options = ContinuationOptions(step=0.1 if quick else 0.05, predictor="arclength",
                                  shooting=ShootingOptions(steps_per_period=200))
    with task(progress, 1, "response curves") as bar:
        curve = response_curves(lattice(quick), LOWER, UPPER, CODES, options)
        bar.advance()
    if len(curve.branches) < 1 + len(CODES):
        raise RuntimeError(f"response curves incomplete: {'; '.join(curve.notes)}")
    out = flatten(curve)
    p = curve.params
    out.update({"N": p.N, "kappa": p.kappa, "gamma": float(np.mean(p.gamma)),
                "A": p.drive_amplitude, "step": options.step})
    return out


def plot(data: dict[str, Any]):
    from floquet_breathers.plotting.response import plot_response

    curve = unflatten(data)
    fig = plot_response(curve, title=(
        rf"hard lattice, N = {int(data['N'])}, $\kappa$ = {float(data['kappa']):g}, "
        rf"$\gamma$ = {float(data['gamma']):g}, A = {float(data['A']):g}"))
    fig.axes[0].set_xlabel(r"drive frequency $\omega_d$ (units of $\omega_{lin}$)")
    return fig


SPEC = FigureSpec("ext_damped_response",
                  "beyond the paper: frequency response of a damped driven hard lattice "
                  "(gamma = 0.05, A = 0.1): the uniform response and the breather H, "
                  "attractors solid, unstable dashed, folds marked",
                  compute, plot)
