"""Every result type prints as one short line, summarizes in a few lines that name its
status, and shows as a small table in a notebook; a list of events prints one line each.

The results here are built directly from their fields (no solver runs); the files written
by the commands are loaded and displayed in tests/test_xarray_files.py.
"""

from __future__ import annotations

import numpy as np
import pytest

from floquet_breathers._repr import MAX_REPR, Records
from floquet_breathers.continuation import Branch, ContinuationOptions
from floquet_breathers.continuation.branch import BranchEnd, BranchPoint
from floquet_breathers.continuation.event_record import BranchEvent
from floquet_breathers.continuation.two_parameter import EventCurve
from floquet_breathers.model.params import LatticeParams
from floquet_breathers.orbits import BreatherProblem
from floquet_breathers.orbits.harmonic_balance import solve_harmonic_balance_raw
from floquet_breathers.spectral.hill import floquet_bloch_bands
from floquet_breathers.spectral.space_modulation import first_order_splitting
from floquet_breathers.spectral.xtdft import BandAgreement, DispersionMap
from floquet_breathers.sweeps.panorama import Panorama, PanoramaSpec
from floquet_breathers.sweeps.runner import JobOutcome, SweepReport
from floquet_breathers.sweeps.stability_map import StabilityMap, StabilityMapSpec
from floquet_breathers.thermal.dispersion import DispersionExperiment, RecordInfo
from floquet_breathers.thermal.initial import InitialRecord
from floquet_breathers.thermal.run import ThermalSetup

PROBLEM = BreatherProblem.create(0.98, "10", N=12)
N = PROBLEM.params.N


def event(i: int, kind: str = "krein-collision") -> BranchEvent:
    rng = np.random.default_rng(i)
    return BranchEvent(kind, "wb", 0.97 + 1e-3 * i, 0.01 * i,
                       np.array([1.02 * np.exp(0.3j), 0.98 * np.exp(0.3j)]),
                       rng.normal(size=(2 * N, 2)) + 0j, np.array([1, -1]),
                       rng.normal(size=N), rng.normal(size=N), 1.5 + 0.01 * i,
                       detail="onset", stability_below="stable",
                       stability_above="oscillatory instability",
                       bracket=(0.97, 0.971), residual=1e-12, evaluations=7, n_steps=800)


def point(wb: float, stability: str = "stable") -> BranchPoint:
    rng = np.random.default_rng(int(wb * 1e4))
    return BranchPoint(wb, wb, wb / 10, 2 * np.pi * 10 / wb, 1000, rng.normal(size=N),
                       rng.normal(size=N), 3, 1, 1e-14, 2e-14, "converged",
                       multipliers=np.exp(1j * rng.uniform(0, 3, 2 * N)),
                       krein=np.ones(2 * N, int), stability=stability, max_abs=1.0 + 1e-9,
                       tolerance=1e-6)


def branch(n_events: int = 15) -> Branch:
    points = tuple(point(w) for w in (0.97, 0.975, 0.98))
    return Branch(PROBLEM, "wb", points, "reduced", "in", ContinuationOptions(), 0.98,
                  (0.97,), (BranchEnd("down", "end", "reached wb = 0.97", 0.97),),
                  tuple(event(i) for i in range(n_events)))


def stability_map() -> StabilityMap:
    spec = StabilityMapSpec(PROBLEM, "wb", (0.97, 0.975, 0.98), "kappa", (0.1, 0.12))
    codes = np.array([[0, 0, 1], [0, -1, 2]])
    return StabilityMap(spec, codes, np.where(codes >= 0, 1.0 + 0.1 * codes, np.nan),
                        [{"row": 1, "q": 0.12, "type": "fold", "value": 0.976,
                          "amplitude": 1.2}], {"0": {"points": 3}, "1": {"points": 2}},
                        failures={"kappa_1": "no convergence at wb = 0.975"})


def panorama() -> Panorama:
    spec = PanoramaSpec(m_m=(5, 10), wb_min=0.975, wb_max=0.985)
    m_m = np.array([5, 5, 10, 10])
    wb = np.array([0.975, 0.98, 0.975, 0.98])
    return Panorama(spec, m_m, np.array(["in", "in", "quad", "quad"]), wb * m_m / 10, wb,
                    np.array([1.0, 1.0, 1.3, 1.0]),
                    np.array(["stable", "stable", "real instability", "stable"]),
                    {"mb10_mm05_in": {"points": 2}}, resolution=np.zeros(4))


def curve() -> EventCurve:
    return EventCurve("fold", "wb", "kappa", PROBLEM, "reduced", "in",
                      np.array([0.1, 0.11, 0.12]), np.array([0.96, 0.962, 0.965]),
                      np.array([1.4, 1.45, 1.5]), np.zeros((3, N)), np.zeros((3, N)),
                      np.full((3, 2), np.nan + 0j),
                      {"code": "end", "reason": "reached kappa = 0.12", "value": 0.12})


def dispersion_map() -> DispersionMap:
    q = np.linspace(-np.pi, np.pi, 16, endpoint=False)
    w = np.linspace(0, 3, 40)
    intensity = np.exp(-(w[:, None] - np.sqrt(1 + 0.4 * np.sin(q / 2) ** 2)) ** 2 / 0.01)
    return DispersionMap(q, w, intensity / intensity.max(), 3.2, 0.5, 400.0, 800)


def harmonic_balance():
    """A Sievers-Takeno breather of a small lattice by harmonic balance (a second)."""
    u0 = np.zeros(8)
    u0[4] = 1.75
    return solve_harmonic_balance_raw(LatticeParams(N=8, Omega=0.98), 2 * np.pi / 0.98, "in",
                                      u0, np.zeros(8), wb=0.98)


def experiment() -> DispersionExperiment:
    params = LatticeParams(N=16)
    info = RecordInfo(params, ThermalSetup(t_therm=10, t_record=400), InitialRecord("random"),
                      2e-9, 1.5)
    return DispersionExperiment(info, dispersion_map(), "first-order", np.arange(-1, 2),
                                np.zeros((3, 16)), (0.0, 3.0),
                                BandAgreement(0.83, 0.2, 2.0, 0.5, (0.0, 3.0), 3))


def sweep_report():
    from pathlib import Path

    outcomes = (JobOutcome("a", "done", Path("out/a.h5")),
                JobOutcome("b", "failed", Path("out/b.h5"), "no convergence at wb = 0.97"))
    return SweepReport(Path("out"), "processes", 2, outcomes, 3.5)


#: type name -> (a cheap result, a word its status shows)
RESULTS = {
    "BranchEvent": (lambda: event(3), "located"),
    "BranchPoint": (lambda: point(0.975), "converged"),
    "BranchEnd": (lambda: BranchEnd("up", "fold", "turned back at a fold", 0.99), "fold"),
    "Branch": (branch, "stop"),
    "EventCurve": (curve, "end"),
    "StabilityMap": (stability_map, "failed"),
    "Panorama": (panorama, "complete"),
    "DispersionMap": (dispersion_map, "ok"),
    "DispersionExperiment": (experiment, "ok"),
    "SweepReport": (sweep_report, "failed"),
    "HarmonicBalanceResult": (harmonic_balance, "converged"),
    "FloquetBlochBands": (lambda: floquet_bloch_bands(np.linspace(0, np.pi, 5), 0.1, 0.05,
                                                      0.05, 0.5), "ok"),
    "SpaceModulationSplitting": (lambda: first_order_splitting(12, 0.1, 0.05, np.pi / 3),
                                 "ok"),
}


def check_display(obj, status_word: str) -> None:
    """The three views of a result: one line, a short text naming the status, a table."""
    text = repr(obj)
    assert "\n" not in text and len(text) <= MAX_REPR, text
    assert text.startswith(type(obj).__name__ + "("), text
    assert status_word in text, text
    summary = obj.summary()
    assert isinstance(summary, str) and 2 <= len(summary.splitlines()) <= 40, summary
    assert status_word in summary, summary
    table = obj._repr_html_()
    assert table.startswith("<table>") and table.endswith("</table>")
    assert table.count("<tr>") >= 3 and "array(" not in table


@pytest.mark.parametrize("name", sorted(RESULTS))
def test_every_result_type_has_a_line_a_summary_and_a_table(name):
    make, word = RESULTS[name]
    obj = make()
    assert type(obj).__name__ == name
    check_display(obj, word)


def test_fifteen_events_print_one_line_each():
    b = branch(15)
    assert isinstance(b.events, Records) and len(b.events) == 15
    lines = repr(b.events).splitlines()
    assert len(lines) == 15
    assert all(line.startswith("BranchEvent(krein-collision, wb=0.9") for line in lines)
    # a copy made by the branch's own methods keeps the one-line-per-event print
    more = b.with_events([event(20, "fold")])
    assert len(repr(more.events).splitlines()) == 16
    assert repr(Branch(PROBLEM, "wb", (), "reduced", "in", ContinuationOptions(),
                       0.98).events) == "()"


def test_the_event_line_carries_what_defines_it():
    e = event(2)
    text = repr(e)
    assert "wb=0.972" in text and "amplitude=1.52" in text and "'onset'" in text
    assert "stable / oscillatory instability" in e.summary()


def test_a_failed_map_says_so_and_a_complete_one_too():
    assert "'1 rows missing" not in repr(stability_map())
    assert "1 failed" in repr(stability_map())
    sm = stability_map()
    complete = StabilityMap(sm.spec, sm.codes, sm.max_abs, sm.events, sm.rows)
    assert "status='complete'" in repr(complete)
    assert "no convergence" in sm.summary() and "no convergence" not in complete.summary()
