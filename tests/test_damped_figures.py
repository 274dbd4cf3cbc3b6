"""The damped lattice in ``reproduce``: the response's parametric tongue and the ext_
figures of damped driven lattices (response curve, parametric existence, chirp).

The tongue shaded on a frequency response is checked against the zero state's
multipliers of the damped Hill equation integrated independently (scipy's DOP853).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from floquet_breathers.continuation.response import ResponseCurve, response_curves
from floquet_breathers.model.params import LatticeParams
from floquet_breathers.paper.claims import AGREES
from floquet_breathers.plotting.response import plot_response
from floquet_breathers.spectral.response_tongues import parametric_tongue, tongue_intervals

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


# -- the ext_ figures of damped driven lattices --------------------------------------------------
def test_parametric_existence_shapes_in_a_tiny_grid(monkeypatch):
    from floquet_breathers.paper.figures import ext_parametric_existence as fig

    monkeypatch.setattr(fig, "grids", lambda quick: (np.array([1.94, 2.0]),
                                                     np.array([0.01]), 3))
    monkeypatch.setattr(fig, "N", 4)
    data = fig.compute(True)
    assert data["codes"].shape == data["max_abs"].shape == (1, 2)
    assert data["tongue_gamma"].shape == data["tongue_Omega_lo"].shape == (4,)
    # the tongue closes at its tip, the damping threshold gamma_c ~ delta / (2 omega_lin)
    assert data["tongue_Omega_lo"][-1] == data["tongue_Omega_hi"][-1]
    assert data["gamma_threshold"] == pytest.approx(data["delta"] / 2, rel=0.05)
    assert data["codes"][0, 1] != 2  # inside the tongue the rest sites are unstable


def test_damped_response_shapes_on_a_short_range(monkeypatch):
    from floquet_breathers.paper.figures import ext_damped_response as fig

    monkeypatch.setattr(fig, "CODES", ())
    monkeypatch.setattr(fig, "UPPER", 1.15)  # below the lower fold: one plain branch
    data = fig.compute(True)
    points = data["drive_frequency"].size
    assert points > 1 and data["amplitude"].shape == data["stable"].shape == (points,)
    (uniform,) = fig.curve_of(data).branches
    assert uniform.values[0] == pytest.approx(1.0) and uniform.stable.all()


def test_chirp_experiment_shapes_in_a_fast_sweep(monkeypatch):
    from floquet_breathers.paper.figures import ext_chirp_experiment as fig

    fast = fig.chirped(True)[0].with_(N=3, drive_chirp=(fig.START, fig.END, 0.02, 0.0, 1.0))
    monkeypatch.setattr(fig, "chirped", lambda quick: (fast, 0.02))
    data = fig.compute(True)
    assert data["energies"].shape == (data["times"].size, 3)
    assert data["drive_frequency"].max() == pytest.approx(fig.END, abs=1e-3)
    assert fig.START < data["fold_low"] < fig.INSIDE < data["fold_high"] < fig.END


def claim(claim_id: str):
    from floquet_breathers.paper.claims import CLAIMS

    return next(c for c in CLAIMS if c.id == claim_id)


@pytest.fixture(scope="module")
def quick_data(tmp_path_factory):
    """label -> the quick data, written to its file and read back (what the plot gets)."""
    from floquet_breathers.paper.datafile import load_figure_data, save_figure_data
    from floquet_breathers.paper.registry import figure_specs

    out = tmp_path_factory.mktemp("damped_figures")
    specs = figure_specs()
    return {label: load_figure_data(save_figure_data(out / f"{label}.h5", label,
                                                     specs[label].compute(True)))
            for label in ("ext_damped_response", "ext_parametric_existence",
                          "ext_chirp_experiment")}


@pytest.mark.app
def test_damped_response_figure_has_the_s_curve_and_the_breather_inside_it(quick_data):
    from floquet_breathers.paper.figures.ext_damped_response import SPEC, curve_of

    data = quick_data["ext_damped_response"]
    uniform, breather = curve_of(data).branches
    folds = sorted(e["value"] for e in uniform.events if e["type"] == "fold")
    assert len(folds) == 2 and uniform.stable.any() and not uniform.stable.all()
    assert folds[0] - 0.02 < breather.values.min() < breather.values.max() < folds[1] + 0.02
    fig = SPEC.plot(data)
    styles = {line.get_linestyle() for line in fig.axes[0].lines if line.get_xdata().size > 1}
    assert {"-", "--"} <= styles
    assert "units" in fig.axes[0].get_xlabel() and fig.axes[0].get_legend() is not None
    assert claim("D-response").evaluate(data).status == AGREES


@pytest.mark.app
def test_parametric_attractors_lie_outside_the_zero_state_tongue(quick_data):
    from floquet_breathers.paper.figures.ext_parametric_existence import SPEC

    data = quick_data["ext_parametric_existence"]
    Omega, gamma, codes = data["Omega"], data["gamma"], data["codes"]  # noqa: N806
    assert (codes == 2).any() and (codes == 1).any()
    for i, j in zip(*np.nonzero(codes == 2), strict=True):
        if gamma[i] < data["gamma_threshold"]:
            lo = np.interp(gamma[i], data["tongue_gamma"], data["tongue_Omega_lo"])
            hi = np.interp(gamma[i], data["tongue_gamma"], data["tongue_Omega_hi"])
            assert not lo < Omega[j] < hi  # the zero background is unstable inside
    assert SPEC.plot(data).legends
    assert claim("D-parametric").evaluate(data).status == AGREES


@pytest.mark.app
def test_the_chirp_hysteresis_loop_encloses_the_bistable_range(quick_data):
    from floquet_breathers.paper.figures.ext_chirp_experiment import SPEC

    data = quick_data["ext_chirp_experiment"]
    # a finite sweep rate delays each jump past the fold where its branch ends
    assert data["jump_down"] < data["fold_low"] < data["fold_high"] < data["jump_up"]
    assert data["jump_up"] - data["fold_high"] < 0.1
    assert data["fold_low"] - data["jump_down"] < 0.1
    assert SPEC.plot(data).legends
    assert claim("D-chirp").evaluate(data).status == AGREES


@pytest.mark.slow
def test_the_tongue_edges_are_the_period_doublings_of_a_weakly_driven_response(capsys,
                                                                                tmp_path):
    # with Omega = omega_d, the small driven response loses stability through -1 where the
    # zero state does: at the edges of the shaded tongue (to O(A^2) and the tongue grid);
    # the command prints where it shades and records it in the curve's notes
    import json

    from floquet_breathers.cli.main import main

    out, plot = tmp_path / "r.h5", tmp_path / "r.png"
    code = main(["response", "--N", "3", "--kappa", "0.01", "--potential", "phi4(beta=1.0)",
                 "--delta", "0.15", "--damping", str(GAMMA), "--drive-amplitude", "0.02",
                 "--from", "1.7", "--to", "2.3", "--step", "0.05", "--no-breathers",
                 "--out", str(out), "--plot", str(plot), "--json", "--quiet"])
    report = json.loads(capsys.readouterr().out)
    assert code == 0 and plot.exists()
    curve = ResponseCurve.load(out)
    (lo, hi), = tongue_intervals(curve.params, 1.7, 2.3)[0]
    assert any("parametrically unstable (shaded)" in n for n in report["notes"])
    doublings = sorted(e["value"] for e in curve.branches[0].events
                       if e["type"] == "period-doubling")
    assert doublings[0] == pytest.approx(lo, abs=2e-3)
    assert doublings[-1] == pytest.approx(hi, abs=2e-3)
