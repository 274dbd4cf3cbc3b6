"""The damped lattice in ``reproduce``: the response's parametric tongue and the ext_
figures of damped driven lattices (response curve, parametric existence, chirp).

The tongue shaded on a frequency response is checked against the zero state's
multipliers of the damped Hill equation integrated independently (scipy's DOP853).
"""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import solve_ivp

from floquet_breathers.continuation.response import ResponseCurve, response_curves
from floquet_breathers.model.params import LatticeParams
from floquet_breathers.plotting.response import (
    parametric_tongue,
    plot_response,
    tongue_intervals,
)

GAMMA = 0.05


def driven(**changes) -> LatticeParams:
    fields = dict(N=3, kappa=0.0, potential="phi4(beta=1.0)", d2=0.0, damping=GAMMA,
                  drive_amplitude=0.05, drive_frequency=1.0)
    return LatticeParams(**{**fields, **changes})


def zero_state_growth(params: LatticeParams, Omega: float) -> float:  # noqa: N803
    """``max |lambda|`` over one modulation period of ``u'' + gamma u' + (omega_lin^2 +
    delta cos(Omega t)) u = 0``, by DOP853."""
    w2, delta = params.linear_frequency ** 2, params.modulation_depth

    def rhs(t, y):
        return [y[1], -GAMMA * y[1] - (w2 + delta * math.cos(Omega * t)) * y[0]]

    columns = [solve_ivp(rhs, (0.0, 2 * math.pi / Omega), y0, method="DOP853", rtol=1e-11,
                         atol=1e-13).y[:, -1] for y0 in ([1.0, 0.0], [0.0, 1.0])]
    return float(np.max(np.abs(np.linalg.eigvals(np.array(columns).T))))


def test_the_shaded_tongue_is_where_the_zero_state_grows():
    lattice = driven(delta=0.2)
    spans, note = tongue_intervals(lattice, 1.5, 2.5)
    assert len(spans) == 1 and "unstable" in note
    lo, hi = spans[0]
    assert lo < 2 * lattice.linear_frequency < hi  # the first tongue, Omega = omega_d
    pad = 0.01 * (hi - lo)
    for inside in (lo + pad, 0.5 * (lo + hi), hi - pad):
        assert zero_state_growth(lattice, inside) > 1
    for outside in (lo - pad, hi + pad):
        assert zero_state_growth(lattice, outside) < 1
    # below the damping threshold (delta_c ~ 2 gamma omega_lin) there is no tongue
    weak, note = tongue_intervals(driven(delta=GAMMA), 1.5, 2.5)
    assert weak == [] and "stable" in note


def test_the_response_plot_shades_the_tongue_and_an_unmodulated_curve_says_none():
    lattice = driven(delta=0.2)
    curve = ResponseCurve(lattice, 1.5, 2.5, ())
    grid = np.linspace(1.5, 2.5, 201)
    inside = parametric_tongue(lattice, grid)
    (lo, hi), = tongue_intervals(lattice, 1.5, 2.5)[0]
    assert np.array_equal(inside, (grid >= lo) & (grid <= hi))
    fig = plot_response(curve, tongue=parametric_tongue)
    (shade,) = fig.axes[0].collections
    xs = shade.get_paths()[0].vertices[:, 0]
    assert lo - 0.01 < xs.min() and xs.max() < hi + 0.01
    plain = response_curves(driven(), 1.0, 1.8, (), uniform=False)
    assert any("no parametric tongue" in n for n in plain.notes)
    spans, note = tongue_intervals(driven(), 1.0, 1.8)
    assert spans == [] and "not modulated" in note
