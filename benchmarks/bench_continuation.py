"""Cost of continuation and of a panorama sweep.

Cases (paper parameters, N = 16, ST breather from wb = 0.98):

* branch: ``continue_in_frequency`` down to 0.955 with step 0.0025 for wb/Omega = 1 and
  10/3, secant and natural predictors, with and without the per-point Floquet spectrum
  and with the per-point checkpoint file - time per point and Newton updates per point;
* sweep: a 12-branch panorama (m_b = 10, m_m = 2..7, both families, wb 0.97 .. 0.99) in
  this process (``workers=0``) and on the local process pool (all cores) - wall time
  and speed-up;
* arclength: the same branches by pseudo-arclength steps (bordered Newton, tangent
  predictor) - time per point with the spectrum, against the secant steps above;
* events: the Krein collision of the wb/Omega = 1/2 in-phase family between wb = 0.9675
  and 0.97 located by the event search (Brent's method on the test function, tolerance
  1e-9) against a fine grid of orbits with spectra over the same interval (spacing 1e-5:
  its accuracy is half the spacing; the grid for 1e-8 is extrapolated from its time per
  point); the error of each against a reference located with tolerance 1e-12;
* map: a 20 x 20 stability map (wb 0.955 .. 0.99, d2 0.1 .. 0.9, wb/Omega = 1/2 in
  phase, events where the class changes) on the local process pool: wall time, points
  and the cost per point (wall time x cores / points).

Run: ``.venv/bin/python benchmarks/bench_continuation.py [--json] [--no-map]`` (about a
minute on 2 cores; ``--no-map`` about 15 s).
"""

from __future__ import annotations

import argparse
import json
import tempfile
import time
from pathlib import Path

import numpy as np
from record import add_record_arguments, row, write_record

from floquet_breathers.continuation import (
    ContinuationOptions,
    continue_in_frequency,
    continue_in_parameter,
)
from floquet_breathers.continuation.events import Census, locate_between
from floquet_breathers.orbits import BreatherProblem, newton_shooting
from floquet_breathers.stability import floquet_spectrum
from floquet_breathers.sweeps import PanoramaSpec, available_cores, run_panorama
from floquet_breathers.sweeps.stability_map import StabilityMapSpec, run_stability_map


def branch_case(ratio: str, predictor: str, spectrum: bool, checkpoint: bool,
                events: bool = False) -> dict:
    problem = BreatherProblem.create(0.98, ratio, "in", "st")
    options = ContinuationOptions(step=0.0025, predictor=predictor, spectrum=spectrum,
                                  events=events)
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "b.h5" if checkpoint else None
        start = time.perf_counter()
        branch = continue_in_frequency(problem, 0.955, options, path=path)
        seconds = time.perf_counter() - start
    points = len(branch)
    return {"ratio": ratio, "predictor": predictor, "spectrum": spectrum,
            "checkpoint": checkpoint, "events": len(branch.events) if events else None,
            "points": points, "stop": branch.stop_code,
            "seconds": seconds, "ms_per_point": 1e3 * seconds / max(points, 1),
            "newton_per_point": float(branch.iterations[:-1].mean()) if points > 1 else 0.0}


def arclength_case(ratio: str, step: float) -> dict:
    problem = BreatherProblem.create(0.98, ratio, "in", "st")
    options = ContinuationOptions(step=step, max_step=step, predictor="arclength",
                                  events=False)
    start = time.perf_counter()
    branch = continue_in_frequency(problem, 0.955, options)
    seconds = time.perf_counter() - start
    points = len(branch)
    return {"ratio": ratio, "predictor": "arclength", "step": step, "points": points,
            "stop": branch.stop_code, "seconds": seconds,
            "ms_per_point": 1e3 * seconds / max(points, 1),
            "newton_per_point": float(branch.iterations[1:].mean()) if points > 1 else 0.0,
            "wb_per_point": (branch.values.max() - branch.values.min()) / max(points - 1, 1)}


def event_case() -> dict:
    """Event search against a fine grid for the same Krein collision (module docstring)."""
    problem = BreatherProblem.create(0.9675, "1/2", "in", "st")
    options = ContinuationOptions(step=0.0025, events=False)
    branch = continue_in_parameter(problem, "wb", 0.97, options)
    a, b = branch.points[0], branch.points[-1]

    def locate(tol: float) -> tuple[float, float]:
        opts = options.with_(events=True, event_tol=tol, step=0.0025)
        start = time.perf_counter()
        found = [e for e in locate_between(branch, a, b, opts) if e.type == "krein-collision"]
        return found[0].value, time.perf_counter() - start

    reference, _ = locate(1e-12)
    value, seconds = locate(1e-9)
    spacing = 1e-5
    grid = np.arange(a.value, b.value + 0.5 * spacing, spacing)
    start = time.perf_counter()
    u0, p0 = a.u0, a.p0
    previous = None
    crossing = None
    for wb in grid:
        pr = problem.with_(wb=float(wb))
        found = newton_shooting(pr, u0, p0)
        u0, p0 = found.u0, found.p0
        spec = floquet_spectrum(pr.params, u0, p0, 0.0, pr.period, found.n_steps, symmetry="in")
        count = Census.of(spec).complex
        if previous is not None and count != previous and crossing is None:
            crossing = float(wb) - 0.5 * spacing
        previous = count
    grid_seconds = time.perf_counter() - start
    per_point = grid_seconds / grid.size
    needed = (b.value - a.value) / 2e-8  # a grid whose half-spacing is 1e-8
    return {"event": "krein-collision", "reference": reference,
            "search_value": value, "search_error": abs(value - reference),
            "search_seconds": seconds, "grid_spacing": spacing, "grid_points": int(grid.size),
            "grid_value": crossing, "grid_error": abs(crossing - reference) if crossing
            is not None else None, "grid_seconds": grid_seconds,
            "grid_seconds_for_1e-8": per_point * needed,
            "speedup_at_1e-8": per_point * needed / seconds}


def map_case() -> dict:
    problem = BreatherProblem.create(0.9725, "1/2", "in", "st")
    wb = tuple(np.linspace(0.955, 0.99, 20))
    d2 = tuple(np.round(np.linspace(0.1, 0.9, 20), 12))
    spec = StabilityMapSpec(problem, "wb", wb, "d2", d2,
                            ContinuationOptions(step=wb[1] - wb[0], event_scope="changes"))
    with tempfile.TemporaryDirectory() as folder:
        start = time.perf_counter()
        smap, report = run_stability_map(spec, folder, workers=available_cores(),
                                         progress=False)
        seconds = time.perf_counter() - start
        points = sum(int(r["points"]) for r in smap.rows.values())
    return {"grid": [len(d2), len(wb)], "workers": available_cores(), "seconds": seconds,
            "points": points, "events": len(smap.events), "ok": report.ok,
            "ms_per_point": 1e3 * seconds * available_cores() / max(points, 1),
            "counts": smap.counts()}


def sweep_case(workers: int) -> dict:
    spec = PanoramaSpec(m_m=(2, 3, 4, 5, 6, 7), wb_min=0.97, wb_max=0.99,
                        options=ContinuationOptions(step=0.0025))
    with tempfile.TemporaryDirectory() as folder:
        start = time.perf_counter()
        panorama, report = run_panorama(spec, folder, workers=workers, progress=False)
        seconds = time.perf_counter() - start
    return {"workers": workers, "backend": report.backend, "branches": len(report.done),
            "points": len(panorama), "seconds": seconds}


def table_rows(report: dict) -> list[dict[str, str]]:
    """The speed-table rows: points along wb, the sweep, arclength, events, the map."""
    def case(r: dict) -> str:
        return f"ratio {r['ratio']}: {r['ms_per_point']:.0f} ms/point, " \
               f"{r['newton_per_point']:.1f} Newton/point"

    with_spectrum = [r for r in report["branches"] if r["spectrum"] and not r["checkpoint"]
                     and r["events"] is None]
    secant = [r for r in with_spectrum if r["predictor"] == "secant"]
    natural = [r for r in with_spectrum if r["predictor"] == "natural"]
    serial, pool = report["sweeps"]
    out = [row("points along wb with spectrum (secant predictor)", "; ".join(map(case, secant)),
               "natural predictor: " + "; ".join(map(case, natural))),
           row(f"{pool['branches']}-branch sweep", f"process pool ({pool['workers']} workers) "
               f"{pool['seconds']:.2f} s", f"in-process {serial['seconds']:.2f} s",
               f"{report['speedup']:.1f}x"),
           row("pseudo-arclength, step 0.02 in the weighted norm, with spectrum",
               "; ".join(f"ratio {r['ratio']}: {r['points']} points, {r['ms_per_point']:.0f} "
                         f"ms/point, {r['newton_per_point']:.1f} Newton updates/point"
                         for r in report["arclength"]))]
    e = report["events"]
    out.append(row(f"event search: the {e['event']} (in phase, ratio 1/2)",
                   f"{e['search_seconds']:.2f} s, error {e['search_error']:.1e}",
                   f"a grid of {e['grid_points']} orbits with spectra (spacing "
                   f"{e['grid_spacing']:g}): {e['grid_seconds']:.1f} s, error "
                   f"{e['grid_error']:.1e}" if e["grid_error"] is not None else
                   f"a grid of {e['grid_points']} orbits: {e['grid_seconds']:.1f} s",
                   f"{e['speedup_at_1e-8']:.0f}x at 1e-8", "located, not gridded"))
    m = report["map"]
    if m is not None:
        out.append(row(f"{m['grid'][0]} x {m['grid'][1]} stability map (wb x d2, events where "
                       "the class changes)",
                       f"{m['seconds']:.0f} s on {m['workers']} workers, {m['points']} branch "
                       f"points, {m['ms_per_point']:.0f} ms per point and core, "
                       f"{m['events']} events"))
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true")
    parser.add_argument("--no-map", action="store_true", help="skip the 20 x 20 map")
    add_record_arguments(parser)
    args = parser.parse_args()
    branch_case("1", "secant", True, False)  # compile / warm the numba cache
    rows = [branch_case(r, p, s, c, e)
            for r in ("1", "10/3")
            for p, s, c, e in (("secant", True, False, False), ("natural", True, False, False),
                               ("secant", False, False, False), ("secant", True, True, False),
                               ("secant", True, False, True))]
    sweeps = [sweep_case(0), sweep_case(available_cores())]
    speedup = sweeps[0]["seconds"] / sweeps[1]["seconds"]
    arcs = [arclength_case(r, 0.02) for r in ("1", "10/3")]
    events = event_case()
    smap = None if args.no_map else map_case()
    report = {"branches": rows, "sweeps": sweeps, "speedup": speedup, "arclength": arcs,
              "events": events, "map": smap}
    write_record("continuation", report, table_rows, args)
    if args.json:
        print(json.dumps(report, indent=1))
        return
    print("branch: wb 0.98 -> 0.955, step 0.0025, ST in phase, N = 16")
    for r in rows:
        print(f"  ratio {r['ratio']:>4} {r['predictor']:>7} spectrum={r['spectrum']!s:5} "
              f"checkpoint={r['checkpoint']!s:5} events={r['events']!s:4}: "
              f"{r['points']} points, "
              f"{r['ms_per_point']:.1f} ms/point, {r['newton_per_point']:.2f} Newton/point "
              f"({r['stop']})")
    for s in sweeps:
        print(f"sweep ({s['backend']}, workers={s['workers']}): {s['branches']} branches, "
              f"{s['points']} points, {s['seconds']:.2f} s")
    print(f"speed-up of the process pool: {speedup:.2f}x on {available_cores()} cores")
    for r in arcs:
        print(f"  ratio {r['ratio']:>4} arclength step {r['step']}: {r['points']} points "
              f"(mean wb step {r['wb_per_point']:.2g}), {r['ms_per_point']:.1f} ms/point with "
              f"spectrum, {r['newton_per_point']:.2f} Newton updates/point (corrector + "
              f"polish) ({r['stop']})")
    e = events
    print(f"event search ({e['event']}): {e['search_seconds']:.3f} s, error "
          f"{e['search_error']:.1e}; grid of {e['grid_points']} points (spacing "
          f"{e['grid_spacing']:g}): {e['grid_seconds']:.2f} s, error "
          f"{e['grid_error']:.1e}; a grid for 1e-8 would take {e['grid_seconds_for_1e-8']:.0f} s "
          f"({e['speedup_at_1e-8']:.0f}x the search)")
    if smap is not None:
        print(f"stability map {smap['grid'][0]} x {smap['grid'][1]} on {smap['workers']} "
              f"workers: {smap['seconds']:.1f} s, {smap['points']} branch points, "
              f"{smap['ms_per_point']:.1f} ms per point and core, {smap['events']} events")


if __name__ == "__main__":
    main()
