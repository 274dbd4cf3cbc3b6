"""Time of the fig_mod_spt dispersion experiment, against a scipy baseline.

Case (paper fig_mod_spt): linear lattice, N = 120, kappa = 0.1, delta = 0.05,
Omega = 0.05, h = 0.5, random positions in [-0.5, 0.5], t_therm = 5000, t_record = 5000,
sampling interval 0.5.

* ours: :func:`floquet_breathers.thermal.dispersion.dispersion_experiment` (srkn14a,
  order 6, dt = 0.2 or ``--dt``), XTDFT, first-order bands, agreement metric, and the
  contour plot saved to PNG - timed end to end (numba kernels from the on-disk cache;
  the first call in a fresh cache also compiles them, reported separately).
* baseline: scipy ``solve_ivp(DOP853, rtol=1e-9, atol=1e-9)`` on the same equations
  (vectorized numpy right-hand side, ``t_eval`` on the sampling grid).  Only a segment
  of ``--scipy-segment`` time units (default 500) is integrated and its time is
  extrapolated linearly to t_therm + t_record = 10000 (the cost per unit time of an
  adaptive explicit method is constant for this stationary thermal state).  The two
  end states of the segment are compared to show both are accurate.

Prints the times and the ratio (target: total < 5 s).
Run: ``.venv/bin/python benchmarks/bench_dispersion.py [--json] [--dt 0.2]`` (about
10-20 s, mostly the scipy segment).
"""

from __future__ import annotations

import argparse
import json
import tempfile
import time
from pathlib import Path

import numpy as np
from record import add_record_arguments, row, write_record
from scipy.integrate import solve_ivp

from floquet_breathers.integrators import integrate
from floquet_breathers.model.energy import force
from floquet_breathers.model.params import linear_lattice
from floquet_breathers.thermal import ThermalSetup, random_state
from floquet_breathers.thermal.dispersion import dispersion_experiment

PARAMS = linear_lattice(120, kappa=0.1, delta=0.05, Omega=0.05, h=0.5)
T_THERM = T_RECORD = 5000.0
SAMPLE_DT = 0.5


def ours(dt: float, out_dir: Path) -> tuple[float, dict]:
    from floquet_breathers.plotting.dispersion import plot_dispersion

    start = time.perf_counter()
    setup = ThermalSetup(t_therm=T_THERM, t_record=T_RECORD, sample_dt=SAMPLE_DT, dt=dt)
    ex = dispersion_experiment(PARAMS, setup, init="random-positions", amplitude=0.5, seed=0)
    fig = plot_dispersion(ex.map.q, ex.map.w, ex.map.intensity, w_range=ex.w_range,
                          bands=ex.bands, title="fig_mod_spt benchmark")
    fig.savefig(out_dir / "bench_dispersion.png", dpi=130)
    total = time.perf_counter() - start
    return total, ex.to_dict()


def scipy_segment(segment: float) -> tuple[float, np.ndarray, np.ndarray]:
    u0, p0, _ = random_state(PARAMS.N, "random-positions", amplitude=0.5, seed=0)
    n = PARAMS.N

    def rhs(t, y):
        return np.concatenate([y[n:], force(PARAMS, y[:n], t)])

    t_eval = np.arange(0.0, segment + SAMPLE_DT / 2, SAMPLE_DT)
    start = time.perf_counter()
    sol = solve_ivp(rhs, (0.0, segment), np.concatenate([u0, p0]), method="DOP853",
                    rtol=1e-9, atol=1e-9, t_eval=t_eval)
    elapsed = time.perf_counter() - start
    if not sol.success:
        raise RuntimeError(f"solve_ivp failed: {sol.message}")
    return elapsed, sol.y[:n, -1], sol.y[n:, -1]


def table_rows(result: dict) -> list[dict[str, str]]:
    """The speed-table row: the fig_mod_spt experiment end to end against DOP853."""
    return [row("fig_mod_spt experiment, N=120, 5000 + 5000 time units",
                f"{result['ours_total_incl_plot_s']:.2f} s incl. XTDFT, bands, plot",
                f"DOP853 rtol 1e-9: {result['scipy_extrapolated_10000_s']:.0f} s (extrapolated "
                f"from {result['scipy_segment_time_units']:g})",
                f"{result['ratio_scipy_over_ours']:.0f}x "
                f"({result['ratio_integration_only']:.0f}x integration only)",
                "< 5 s: " + ("met" if result["target_total_below_5_s"] else "not met"))]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--dt", type=float, default=0.2)
    parser.add_argument("--scipy-segment", type=float, default=500.0)
    parser.add_argument("--json", action="store_true")
    add_record_arguments(parser)
    args = parser.parse_args()

    with tempfile.TemporaryDirectory() as tmp:
        first, _ = ours(args.dt, Path(tmp))  # may compile the kernels into the cache
        total, summary = ours(args.dt, Path(tmp))

    seg = args.scipy_segment
    scipy_time, u_ref, p_ref = scipy_segment(seg)
    u0, p0, _ = random_state(PARAMS.N, "random-positions", amplitude=0.5, seed=0)
    traj = integrate(PARAMS, u0, p0, seg, args.dt, sample_every=round(SAMPLE_DT / args.dt))
    state_difference = float(max(np.max(np.abs(traj.u[-1] - u_ref)),
                                 np.max(np.abs(traj.p[-1] - p_ref))))
    scipy_total = scipy_time * (T_THERM + T_RECORD) / seg
    result = {
        "case": "fig_mod_spt: N 120, kappa 0.1, delta 0.05, Omega 0.05, h 0.5, "
                "t_therm 5000, t_record 5000, sample_dt 0.5",
        "ours_dt": args.dt,
        "ours_total_incl_plot_s": total,
        "ours_first_call_s": first,
        "ours_integration_s": summary["wall_time_s"],
        "band_weight_fraction": summary["band_weight_fraction"],
        "max_relative_K_error": summary["max_relative_K_error"],
        "scipy_segment_time_units": seg,
        "scipy_segment_s": scipy_time,
        "scipy_extrapolated_10000_s": scipy_total,
        "ratio_scipy_over_ours": scipy_total / total,
        "ratio_integration_only": scipy_total / summary["wall_time_s"],
        "segment_end_state_max_difference": state_difference,
        "target_total_below_5_s": total < 5.0,
    }
    write_record("dispersion", result, table_rows, args)
    if args.json:
        print(json.dumps(result, indent=2))
        return
    print(result["case"])
    print(f"  ours (srkn14a, dt {args.dt:g}), run + XTDFT + bands + plot: {total:.2f} s "
          f"(first call {first:.2f} s); band weight fraction "
          f"{summary['band_weight_fraction']:.3f}, max rel. K error "
          f"{summary['max_relative_K_error']:.1e}")
    print(f"  scipy DOP853 rtol 1e-9: {scipy_time:.2f} s for {seg:g} time units -> "
          f"{scipy_total:.1f} s extrapolated to 10000 (integration only)")
    print(f"  ratio scipy / ours: {scipy_total / total:.0f}x (integration only: "
          f"{scipy_total / summary['wall_time_s']:.0f}x, ours {summary['wall_time_s']:.2f} s); "
          f"end states of the {seg:g}-unit "
          f"segment differ by {state_difference:.1e}")
    print(f"  target total < 5 s: {'met' if total < 5.0 else 'NOT met'}")


if __name__ == "__main__":
    main()
