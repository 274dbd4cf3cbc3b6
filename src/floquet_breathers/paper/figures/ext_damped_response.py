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

from floquet_breathers.continuation import ContinuationOptions
from floquet_breathers.continuation.response import ResponseCurve, response_curves
from floquet_breathers.model.params import LatticeParams
from floquet_breathers.orbits import ShootingOptions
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


def curve_of(data: dict[str, Any]) -> ResponseCurve:
    """The response curve held by a data dict of :func:`compute` (or its file)."""
    params = LatticeParams.from_dict(json.loads(str(data["params_json"])))
    return ResponseCurve.from_arrays(params, data, data)


def compute(quick: bool, progress: Progress | None = None) -> dict[str, Any]:
    """The uniform response and the breather branch ``H``."""
    options = ContinuationOptions(step=0.1 if quick else 0.05, predictor="arclength",
                                  shooting=ShootingOptions(steps_per_period=200))
    with task(progress, 1, "response curves") as bar:
        curve = response_curves(lattice(quick), LOWER, UPPER, CODES, options)
        bar.advance()
    if len(curve.branches) < 1 + len(CODES):
        raise RuntimeError(f"response curves incomplete: {'; '.join(curve.notes)}")
    arrays, attrs = curve.to_arrays()
    p = curve.params
    out: dict[str, Any] = {**arrays, **attrs, "params_json": json.dumps(p.to_dict())}
    out.update({"N": p.N, "kappa": p.kappa, "gamma": p.mean_gamma,
                "A": p.drive_amplitude, "step": options.step})
    return out


def plot(data: dict[str, Any]):
    from floquet_breathers.plotting.response import plot_response

    curve = curve_of(data)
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
