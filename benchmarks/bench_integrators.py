"""Speed of the lattice integrators, as ratios against named baselines in one process.

(a) Time to integrate N = 160 to t = 1000 with K = H + E within 1e-9 relative at the end:
    our best scheme (srkn14a, the largest dt meeting the target) against scipy
    ``solve_ivp(DOP853)`` on the same equations (rtol tightened until it meets the target)
    and a plain numpy leapfrog (its dt for the target, timed on a segment and extrapolated).
(b) Site-steps per second of our leapfrog kernel at N = 16, 160, 1600 against a
    hand-written minimal numba leapfrog (the compiled limit), the cantilever-only kernel
    of version 0.1 (before the model became general: ``baselines.v01_cantilever_evolve``)
    and the numpy leapfrog; and for other models on the same kernel - sine-Gordon (its
    in-kernel sincos), the built-in phi^4 and, with the same formulas, a user numba
    pendulum and a user numba phi^4 (compiled functions called through pointers) - each as
    a ratio to the 0.1 cantilever kernel.

Run: ``.venv/bin/python benchmarks/bench_integrators.py [--json] [--quick]``
(about a minute; ``--quick`` shortens (a) to t = 200).
"""

from __future__ import annotations

import argparse
import json
import math
import time

import numpy as np
from baselines import thread_scaling, v01_cantilever_evolve
from numba import njit
from record import add_record_arguments, row, write_record
from scipy.integrate import solve_ivp

from floquet_breathers.integrators import evolve, integrate
from floquet_breathers.integrators.schemes import get_scheme
from floquet_breathers.integrators.threads import machine_busy
from floquet_breathers.integrators.warm_up import warm_up
from floquet_breathers.model import LatticeParams, force, hamiltonian, hamiltonian_time_derivative
from floquet_breathers.model.energy import site_phases
from floquet_breathers.model.potentials import UserPotential


@njit
def _pendulum(u):
    return 1.0 - math.cos(u)


@njit
def _pendulum_slope(u):
    return math.sin(u)


@njit
def _pendulum_curvature(u):
    return math.cos(u)


@njit
def _phi4(u):
    return 0.5 * u * u - 0.025 * u**4


@njit
def _phi4_slope(u):
    return u - 0.1 * u**3


@njit
def _phi4_curvature(u):
    return 1.0 - 0.3 * u * u


#: The other models timed on the same kernel (delta 0.05 of the whole potential).
OTHER_MODELS = {
    "sine_gordon": "sine-gordon",
    "builtin_phi4": "phi4(beta=-0.1)",
    "user_pendulum": UserPotential(_pendulum, _pendulum_slope, _pendulum_curvature,
                                   label="pendulum"),
    "user_phi4": UserPotential(_phi4, _phi4_slope, _phi4_curvature, label="phi4"),
}

PARAMS = LatticeParams(N=160, Omega=0.05, h=0.5)
TARGET = 1e-9


def initial_state(n: int, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    return rng.uniform(-0.5, 0.5, n), np.zeros(n)


def k_error(params, u0, p0, u, p, energy, t) -> float:
    h0 = float(hamiltonian(params, u0, p0, 0.0))
    return abs(float(hamiltonian(params, u, p, t)) + energy - h0) / abs(h0)


def ours(params, u0, p0, t_final):
    """Largest dt (from 1.0, shrinking by 1.5) meeting the target at t_final.

    Returns (seconds, dt, error)."""
    dt = 1.0
    while True:
        n = round(t_final / dt)
        start = time.perf_counter()
        u, p, energy = evolve(params, u0, p0, 0.0, t_final, n, "srkn14a")
        seconds = time.perf_counter() - start
        error = k_error(params, u0, p0, u, p, energy, t_final)
        if error < TARGET or dt < 1e-3:
            return seconds, t_final / n, error
        dt /= 1.5


def dop853(params, u0, p0, t_final):
    """solve_ivp(DOP853) on (u, p, E); rtol tightened by 10x until K meets the target."""
    n = params.N

    def rhs(t, y):
        u = y[:n]
        return np.concatenate([y[n:2 * n], force(params, u, t),
                               [-hamiltonian_time_derivative(params, u, t)]])

    y0 = np.concatenate([u0, p0, [0.0]])
    for rtol in (1e-9, 1e-10, 1e-11, 1e-12, 1e-13):
        start = time.perf_counter()
        sol = solve_ivp(rhs, (0.0, t_final), y0, method="DOP853", rtol=rtol, atol=rtol * 1e-2)
        seconds = time.perf_counter() - start
        y = sol.y[:, -1]
        error = k_error(params, u0, p0, y[:n], y[n:2 * n], y[-1], t_final)
        if error < TARGET:
            return seconds, rtol, error
    return seconds, rtol, error


def numpy_leapfrog(params, u0, p0, dt, n_steps):
    """Plain vectorized numpy kick-drift-kick with E, for reference."""
    u, p, energy = u0.copy(), p0.copy(), 0.0
    t = 0.0
    for _ in range(n_steps):
        p += 0.5 * dt * force(params, u, t)
        energy -= 0.5 * dt * float(hamiltonian_time_derivative(params, u, t))
        u += dt * p
        t += dt
        p += 0.5 * dt * force(params, u, t)
        energy -= 0.5 * dt * float(hamiltonian_time_derivative(params, u, t))
    return u, p, energy


@njit(cache=True)
def minimal_leapfrog(u, p, dt, n_steps, a, b1, d0, kappa, omega, cos_alpha, sin_alpha):
    """The compiled limit: cantilever leapfrog with FSAL, no energy bookkeeping."""
    n = u.shape[0]
    d0sq = d0 * d0
    f = np.empty(n)
    for step in range(n_steps + 1):
        t = step * dt
        c_om, s_om = math.cos(omega * t), math.sin(omega * t)
        for i in range(n):
            r2 = u[i] * u[i] + d0sq
            inv_r = 1.0 / math.sqrt(r2)
            left = u[i - 1] if i > 0 else u[n - 1]
            right = u[i + 1] if i + 1 < n else u[0]
            cos_th = cos_alpha[i] * c_om + sin_alpha[i] * s_om
            f[i] = (-a * u[i] - (1.0 + b1 * cos_th) * u[i] * inv_r * inv_r * inv_r
                    + kappa * (left + right - 2.0 * u[i]))
        w = 0.5 * dt if (step == 0 or step == n_steps) else dt
        for i in range(n):
            p[i] += w * f[i]
        if step < n_steps:
            for i in range(n):
                u[i] += dt * p[i]


def site_steps_per_second(n_sites: int, budget: float = 0.3) -> dict[str, float]:
    params = PARAMS.with_(N=n_sites)
    u0, p0 = initial_state(n_sites)
    a, _, _, b1 = params.onsite_coefficients
    alpha = params.h * np.arange(n_sites) + params.phi
    ca, sa = np.cos(alpha), np.sin(alpha)
    steps = max(1000, int(2e7 / n_sites))
    result = {}

    def rate(fn, n_steps):
        best = math.inf
        for _ in range(3):
            start = time.perf_counter()
            fn(n_steps)
            best = min(best, time.perf_counter() - start)
        return n_sites * n_steps / best

    result["ours_leapfrog"] = rate(
        lambda k: evolve(params, u0, p0, 0.0, 0.05 * k, k, "leapfrog"), steps)
    kick, drift, stage = get_scheme("leapfrog").arrays()
    phases = site_phases(params)
    cos_p, sin_p = np.cos(phases), np.sin(phases)
    a_v01, b0_v01 = params.omega0**2 - params.d1, 1.0

    def v01(k):
        v01_cantilever_evolve(u0.copy(), p0.copy(), np.zeros(1), 0.0, 0.05, k, kick, drift, stage,
                              True, a_v01, b0_v01, params.d2, params.d0, params.kappa,
                              params.Omega, cos_p, sin_p)

    v01(2)
    result["v01_cantilever_kernel"] = rate(v01, steps)
    result["ours_over_v01"] = result["ours_leapfrog"] / result["v01_cantilever_kernel"]
    for name, potential in OTHER_MODELS.items():
        other = params.with_(potential=potential, delta=0.05)
        evolve(other, u0, p0, 0.0, 0.1, 2, "leapfrog")
        result[f"{name}_leapfrog"] = rate(
            lambda k, o=other: evolve(o, u0, p0, 0.0, 0.05 * k, k, "leapfrog"), steps)
        result[f"{name}_over_v01"] = (result[f"{name}_leapfrog"]
                                      / result["v01_cantilever_kernel"])
    result["minimal_numba_leapfrog"] = rate(
        lambda k: minimal_leapfrog(u0.copy(), p0.copy(), 0.05, k, a, b1, params.d0,
                                   params.kappa, params.Omega, ca, sa), steps)
    result["numpy_leapfrog"] = rate(
        lambda k: numpy_leapfrog(params, u0, p0, 0.05, k), max(50, steps // 200))
    result["ours_over_minimal"] = result["ours_leapfrog"] / result["minimal_numba_leapfrog"]
    result["ours_over_numpy"] = result["ours_leapfrog"] / result["numpy_leapfrog"]
    return result


def threads_simulate(quick: bool) -> dict:
    """(c) ``integrate`` at N = 10^5 (50 steps of srkn14a, sampling every 10) on 1 and 2
    kernel threads (target: >= 1.7x with 2, on a quiet machine: while other runnable tasks
    fill every core the run keeps one thread, ``benchmarks/bench_threads_load.py``)."""
    n = 100_000
    params = LatticeParams(N=n, kappa=0.1, Omega=0.05, h=2 * math.pi / n)
    u0, p0 = initial_state(n)
    steps = 20 if quick else 50

    def run(k: int) -> None:
        integrate(params, u0, p0, steps * 0.3, 0.3, sample_every=10, threads=k)

    busy = machine_busy()  # then the 2-thread runs go on one (threads.ThreadChooser)
    result = thread_scaling(run, repeat=3 if quick else 5)
    result.update({"N": n, "steps": steps, "target_speedup": 1.7, "machine_busy": busy})
    return result


def table_rows(report: dict) -> list[dict[str, str]]:
    """The speed-table rows: (a) equal K accuracy, (b) site-steps/s, (c) two threads."""
    a, b, c = (report[k] for k in ("a_keep_K_1e-9", "b_site_steps_per_second",
                                   "c_threads_simulate_N1e5"))
    ns = " / ".join(b)

    def per_n(key: str, fmt: str) -> str:
        return " / ".join(format(r[key], fmt) for r in b.values())

    ours, dop, npl = a["ours_srkn14a"], a["scipy_DOP853"], a["numpy_leapfrog_extrapolated"]
    minimal = [r["ours_over_minimal"] for r in b.values()]
    return [
        row(f"(a): N={a['N']}, t={a['t_final']:g}, K within {TARGET:g}",
            f"srkn14a, dt={ours['dt']:.3g}: {ours['seconds']:.3f} s",
            f"scipy DOP853, rtol {dop['rtol']:g}: {dop['seconds']:.2f} s",
            f"{a['speedup_vs_DOP853']:.0f}x", ">= 100x: " + (
                "met" if a["speedup_vs_DOP853"] >= 100 else "not met")),
        row("same", "", f"numpy leapfrog (dt for {TARGET:g}, extrapolated): "
            f"{npl['seconds']:.0f} s", f"{a['speedup_vs_numpy_leapfrog']:.1e}x"),
        row(f"(b): site-steps/s, N={ns}", per_n("ours_leapfrog", ".1e"),
            "minimal numba leapfrog " + per_n("minimal_numba_leapfrog", ".1e"),
            " / ".join(f"{x:.2f}" for x in minimal),
            "within 2x: " + ("met" if min(minimal) >= 0.5 else "not met")),
        row("same, the one kernel of every model against the 0.1 cantilever-only kernel",
            "cantilever", "0.1 kernel " + per_n("v01_cantilever_kernel", ".1e"),
            per_n("ours_over_v01", ".2f")),
        row("same, other models on that kernel (against the 0.1 cantilever kernel)",
            " / ".join(OTHER_MODELS), "",
            "; ".join(per_n(f"{name}_over_v01", ".2f") for name in OTHER_MODELS)),
        row("same", "", "numpy leapfrog " + per_n("numpy_leapfrog", ".1e"),
            " / ".join(f"{r['ours_over_numpy']:.0f}x" for r in b.values())),
        row(f"(c): `simulate` N={c['N']:.0e}, {c['steps']} steps, 2 threads",
            f"{c['seconds']['2']:.3f} s", f"1 thread {c['seconds']['1']:.3f} s",
            f"{c['speedup']['2']:.2f}x", f"{c['target_speedup']}x: " + (
                "met" if c["speedup"]["2"] >= c["target_speedup"] else "not met")
            + ("; the machine was busy" if c["machine_busy"] else "")),
    ]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true")
    parser.add_argument("--quick", action="store_true")
    add_record_arguments(parser)
    args = parser.parse_args()
    warm_up()
    minimal_leapfrog(np.zeros(3), np.zeros(3), 0.1, 1, 1.0, 0.5, 2.0, 0.1, 0.1, np.ones(3),
                     np.zeros(3))
    t_final = 200.0 if args.quick else 1000.0
    u0, p0 = initial_state(PARAMS.N)
    ours_s, ours_dt, ours_err = ours(PARAMS, u0, p0, t_final)
    dop_s, dop_rtol, dop_err = dop853(PARAMS, u0, p0, t_final)
    # numpy leapfrog: dt for the target from the observed second-order K error, extrapolated
    probe_dt, probe_steps = 0.02, 2000
    u, p, e = numpy_leapfrog(PARAMS, u0, p0, probe_dt, probe_steps)
    probe_err = k_error(PARAMS, u0, p0, u, p, e, probe_dt * probe_steps)
    start = time.perf_counter()
    numpy_leapfrog(PARAMS, u0, p0, probe_dt, probe_steps)
    per_step = (time.perf_counter() - start) / probe_steps
    dt_needed = probe_dt * math.sqrt(TARGET / max(probe_err, 1e-300))
    numpy_s = per_step * t_final / dt_needed
    report = {
        "a_keep_K_1e-9": {
            "N": PARAMS.N, "t_final": t_final,
            "ours_srkn14a": {"seconds": ours_s, "dt": ours_dt, "K_error": ours_err},
            "scipy_DOP853": {"seconds": dop_s, "rtol": dop_rtol, "K_error": dop_err},
            "numpy_leapfrog_extrapolated": {"seconds": numpy_s, "dt": dt_needed},
            "speedup_vs_DOP853": dop_s / ours_s,
            "speedup_vs_numpy_leapfrog": numpy_s / ours_s,
        },
        "b_site_steps_per_second": {str(n): site_steps_per_second(n) for n in (16, 160, 1600)},
        "c_threads_simulate_N1e5": threads_simulate(args.quick),
    }
    write_record("integrators", report, table_rows, args)
    if args.json:
        print(json.dumps(report, indent=2))
        return
    c = report["c_threads_simulate_N1e5"]
    print(f"(c) N=1e5 simulate, {c['steps']} steps: 1 thread {c['seconds']['1']:.3f} s, 2 threads "
          f"{c['seconds']['2']:.3f} s: {c['speedup']['2']:.2f}x (target 1.7x; load average "
          f"before {c['load_average_before']:.2f}, spread of repeats {c['spread']['1']:.2f} / "
          f"{c['spread']['2']:.2f})"
          + ("; the machine was busy: the 2-thread runs went on one thread (a quiet "
             "machine measures the scaling)" if c["machine_busy"] else ""))
    a = report["a_keep_K_1e-9"]
    print(f"(a) N={PARAMS.N}, t={t_final:g}, |K error| < {TARGET:g}:")
    print(f"    ours srkn14a dt={ours_dt:.3g}: {ours_s:.3f} s (K err {ours_err:.1e})")
    print(f"    DOP853 rtol={dop_rtol:g}: {dop_s:.2f} s (K err {dop_err:.1e})"
          f"  -> ours {a['speedup_vs_DOP853']:.0f}x faster")
    print(f"    numpy leapfrog dt={dt_needed:.2g} (extrapolated): {numpy_s:.1f} s"
          f"  -> ours {a['speedup_vs_numpy_leapfrog']:.0f}x faster")
    print("(b) site-steps per second (leapfrog):")
    for n, site in report["b_site_steps_per_second"].items():
        print(f"    N={n:>5s}: ours {site['ours_leapfrog']:.3g}, minimal numba "
              f"{site['minimal_numba_leapfrog']:.3g} (ratio {site['ours_over_minimal']:.2f}), "
              f"0.1 kernel {site['v01_cantilever_kernel']:.3g} (ratio "
              f"{site['ours_over_v01']:.2f}), numpy {site['numpy_leapfrog']:.3g} (ours "
              f"{site['ours_over_numpy']:.0f}x)")
        print("              other models / 0.1 cantilever kernel: " + ", ".join(
            f"{name} {site[f'{name}_over_v01']:.2f}" for name in OTHER_MODELS))


if __name__ == "__main__":
    main()
