"""Every result type prints as one short line, summarizes in a few lines that name its
status, and shows as a small table in a notebook; a list of events prints one line each.

The results of :data:`RESULTS` are built directly from their fields (no solver runs);
those of :data:`SOLVED` come from small real runs (slow).  A walk over the package finds
every class that is saved and loaded or derives from ``Displayed`` and checks that one
of the two tables covers it.  The files written by the commands are loaded and displayed
in tests/test_xarray_files.py too.
"""

from __future__ import annotations

import importlib
import inspect
import pkgutil
from html.parser import HTMLParser

import numpy as np
import pytest

import floquet_breathers
from floquet_breathers._repr import MAX_LISTED, MAX_REPR, Displayed, Records
from floquet_breathers.continuation import Branch, ContinuationOptions
from floquet_breathers.continuation.branch import BranchEnd, BranchPoint
from floquet_breathers.continuation.event_record import BranchEvent
from floquet_breathers.continuation.two_parameter import EventCurve
from floquet_breathers.model.params import LatticeParams
from floquet_breathers.orbits import BreatherProblem
from floquet_breathers.orbits.damped_seeds import Response
from floquet_breathers.orbits.harmonic_balance import solve_harmonic_balance_raw
from floquet_breathers.spectral.hill import floquet_bloch_bands
from floquet_breathers.spectral.space_modulation import first_order_splitting
from floquet_breathers.spectral.xtdft import BandAgreement, DispersionMap
from floquet_breathers.stability.classify import classify_multipliers
from floquet_breathers.stability.dissipative import dissipative_verdict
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


def damped_multipliers(gamma: float, period: float, outside: bool) -> np.ndarray:
    """Pairs about the circle exp(-gamma T / 2), one pushed outside the unit circle."""
    radius = np.exp(-gamma * period / 2)
    lam = radius * np.exp(1j * np.linspace(0.3, 2.8, 4))
    lam = np.concatenate([lam, radius**2 / lam])
    if outside:
        lam = np.concatenate([lam, [1.2, radius**2 / 1.2]])
    return lam


def response_curve():
    """A two-branch response curve with one fold, built without solving."""
    from floquet_breathers.continuation.response import ResponseBranch, ResponseCurve
    from floquet_breathers.model.params import LatticeParams

    w = np.linspace(1.1, 1.3, 4)
    fold = {"type": "fold", "value": 1.2, "amplitude": 0.5, "multipliers": [1 + 0j]}
    uniform = ResponseBranch("uniform", "L,L,L", w, np.array([0.2, 0.3, 0.5, 0.4]),
                             np.array([True, True, False, True]), np.full(4, 0.9), (fold,))
    breather = ResponseBranch("breather H", "H,L,L", w[:2], np.array([0.6, 0.7]),
                              np.array([True, False]), np.array([0.9, 1.1]))
    params = LatticeParams(N=3, damping=0.05, drive_amplitude=0.1, drive_frequency=1.1)
    return ResponseCurve(params, 1.1, 1.3, (uniform, breather), ("tongue not shaded",))


def tongues():
    """Two tongues' thresholds on a small Omega grid, built without solving."""
    from floquet_breathers.spectral.damped_tongues import DampedTongues

    omega = np.array([np.linspace(1.9, 2.1, 5), np.linspace(0.95, 1.05, 5)])
    depth = np.array([[0.3, 0.12, 0.1, 0.12, 0.3], [np.nan, 0.5, 0.45, 0.5, np.nan]])
    return DampedTongues(0.05, np.array([1, 2]), omega, depth, np.array([0.1, 0.45]),
                         np.array([2.0, 1.0]), 1.0)


RESULTS.update({
    "ResponseCurve": (response_curve, "omega_d"),
    "DampedTongues": (tongues, "gamma"),
    "Response": (lambda: Response("H", 1.3, -0.02, 1.31, 2e-13), "H"),
    "DissipativeVerdict": (lambda: dissipative_verdict(
        damped_multipliers(0.01, 6.4, False), 0.01, 6.4), "attractor"),
    "StabilityVerdict": (lambda: classify_multipliers(
        np.array([1.3, 1 / 1.3, np.exp(0.4j), np.exp(-0.4j)]), 1e-8), "real"),
})


class _Html(HTMLParser):
    """Checks that every opened tag is closed in order (void tags aside)."""

    VOID = {"br", "hr", "img", "meta", "link", "input", "col", "wbr"}

    def __init__(self):
        super().__init__()
        self.stack: list[str] = []
        self.cells = 0

    def handle_starttag(self, tag, attrs):
        if tag not in self.VOID:
            self.stack.append(tag)
        self.cells += tag == "td"

    def handle_endtag(self, tag):
        assert self.stack and self.stack[-1] == tag, (tag, self.stack)
        self.stack.pop()


def valid_html(table: str) -> int:
    """Parse ``table`` (balanced tags, one table); returns its number of cells."""
    parser = _Html()
    parser.feed(table)
    parser.close()
    assert not parser.stack, parser.stack
    return parser.cells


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
    assert valid_html(table) >= 4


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


def result_classes() -> dict[str, type]:
    """Every class of the package that is saved and loaded back (``save`` and ``load``)
    or shows itself through :class:`Displayed`, by name."""
    found: dict[str, type] = {}
    for info in pkgutil.walk_packages(floquet_breathers.__path__, "floquet_breathers."):
        if ".cli" in info.name or info.name.endswith("__main__"):
            continue
        module = importlib.import_module(info.name)
        for name, cls in inspect.getmembers(module, inspect.isclass):
            if cls.__module__ != module.__name__ or name.startswith("_"):
                continue
            saved = callable(getattr(cls, "save", None)) and callable(getattr(cls, "load", None))
            if saved or (issubclass(cls, Displayed) and cls is not Displayed):
                found[name] = cls
    return found


def test_every_saved_or_displayed_class_is_checked():
    classes = result_classes()
    assert {"Breather", "TravelingBreather", "Branch", "Panorama", "ThermalRun",
            "Trajectory", "FloquetSpectrum"} <= set(classes)
    unchecked = sorted(set(classes) - set(RESULTS) - set(SOLVED))
    assert not unchecked, f"add these to RESULTS or SOLVED: {unchecked}"


def test_map_and_panorama_list_their_events():
    sm = stability_map()
    assert "fold at wb = 0.976, kappa = 0.12" in sm.summary()
    assert "fold at wb = 0.976" in sm._repr_html_()
    many = [{"row": 0, "q": 0.1, "type": "krein-collision", "value": 0.97 + 1e-4 * i,
             "amplitude": 1.2} for i in range(MAX_LISTED + 5)]
    crowded = StabilityMap(sm.spec, sm.codes, sm.max_abs, many, sm.rows)
    lines = crowded.summary().splitlines()
    assert sum("krein-collision at" in line for line in lines) == MAX_LISTED
    assert "... and 5 more events" in lines[-1] and len(lines) <= 40
    pan = panorama()
    events = [{"m_m": 5, "family": "in", "type": "fold", "wb": 0.9812345, "Omega": 0.49,
               "amplitude": 1.7}]
    with_events = Panorama(pan.spec, pan.m_m, pan.family, pan.Omega, pan.wb, pan.max_abs,
                           pan.stability, pan.branches, events=events,
                           resolution=pan.resolution)
    assert "events=1" in repr(with_events)
    for text in (with_events.summary(), with_events._repr_html_()):
        assert "fold at wb = 0.9812345 (m_m = 5, in)" in text


def test_a_verdict_says_what_it_found():
    unstable = dissipative_verdict(damped_multipliers(0.01, 6.4, True), 0.01, 6.4)
    assert "'unstable'" in repr(unstable) and "outside the unit circle" in unstable.summary()
    assert "'attractor'" in repr(RESULTS["DissipativeVerdict"][0]())


# -- results of small real runs -------------------------------------------------------------
TRAVELING = ["traveling", "--N", "32", "--kappa", "0.1", "--d2", "0", "--h", "2pi/32",
             "--step", "1", "--mb", "9", "--mm", "0", "--TF", "57.84785"]


@pytest.fixture(scope="module")
def solved(tmp_path_factory):
    """A breather, its spectrum and trajectory, a traveling breather and a thermal run
    (the last two as their commands write them, read back with ``fb.load``)."""
    from floquet_breathers.cli.main import main

    folder = tmp_path_factory.mktemp("solved")
    assert main([*TRAVELING, "--out", str(folder / "t.h5"), "--quiet"]) == 0
    assert main(["thermalize", "--N", "32", "--t-therm", "20", "--t-record", "20",
                 "--out", str(folder / "th.h5"), "--quiet"]) == 0
    breather = floquet_breathers.find_breather(PROBLEM)
    return {"Breather": breather, "FloquetSpectrum": breather.spectrum(),
            "Trajectory": breather.trajectory(1, 8),
            "TravelingBreather": floquet_breathers.load(folder / "t.h5"),
            "ThermalRun": floquet_breathers.load(folder / "th.h5")}


#: type name -> a word its status shows
SOLVED = {"Breather": "converged", "FloquetSpectrum": "stable", "Trajectory": "ok",
          "TravelingBreather": "converged", "ThermalRun": "ok"}


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(SOLVED))
def test_solved_results_have_a_line_a_summary_and_a_table(solved, name):
    obj = solved[name]
    assert type(obj).__name__ == name
    check_display(obj, SOLVED[name])
