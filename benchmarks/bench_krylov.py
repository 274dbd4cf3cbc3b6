"""Floquet spectra as the lattice grows: matrix-free Krylov against the dense path.

A single-site breather (the N = 16 Sievers-Takeno breather in phase, wb = 0.98,
wb/Omega = 10, paper parameters) embedded in rings of N sites.  Measured for each N:

* trajectory: one period of the orbit alone (``evolve``), the unit of cost;
* dense monodromy: the 2N tangent columns over the period (``monodromy``), O(N^2) per step;
* dense eigenvalues: ``scipy.linalg.eig`` of the 2N x 2N matrix with left and right
  vectors (what ``floquet_spectrum(method="dense")`` does), O(N^3);
* Krylov: ``floquet_spectrum(method="krylov", symmetry="in")`` (the in-phase breather is
  reversible: its multipliers nearest +-1 through ``(M + M^-1)/2``, what ``breather``
  uses), the 20 multipliers of largest modulus
  plus 4 nearest +1 and -1 and the localized modes (record of the orbit, ARPACK products).

The dense path is measured up to ``--dense-max`` sites and fitted with ``a N^b`` on its
largest sizes to say what it would cost at the Krylov sizes (2000 by default); the
figure ``--plot`` (default ``docs/figures/cost_growth.png``, or beside a ``--record-dir``
of its own) draws time against N for the four.  At the sizes both run, the Krylov
multipliers are checked against the dense ones (largest |lambda| equal to 1e-10 or the
dense resolution).

Run: ``.venv/bin/python benchmarks/bench_krylov.py [--json] [--quick]`` (about 45 minutes on
one core, most of it the Krylov spectrum at N = 2000; ``--quick``: N up to 512, a few
minutes).  The README figures: ``--dense-max 1024 --krylov-sizes 512,1024,2000``.
"""

from __future__ import annotations

import argparse
import json
import os
import time
from pathlib import Path

import numpy as np
import scipy.linalg
from bench_monodromy import breather_state
from record import RECORDS, add_record_arguments, write_record
from record import row as table_row

from floquet_breathers.integrators import evolve, monodromy
from floquet_breathers.stability import default_steps, floquet_spectrum

RATIO = "10"


def timed(function, repeat: int = 1) -> tuple[float, object]:
    best, value = float("inf"), None
    for _ in range(repeat):
        start = time.perf_counter()
        value = function()
        best = min(best, time.perf_counter() - start)
    return best, value


def fit_power(ns: list[int], seconds: list[float]) -> tuple[float, float]:
    """``seconds ~ a N^b`` by least squares in log-log on the given points."""
    b, log_a = np.polyfit(np.log(ns), np.log(seconds), 1)
    return float(np.exp(log_a)), float(b)


def measure(n: int, with_dense: bool, with_krylov: bool) -> dict:
    """The timings of one lattice size (module docstring)."""
    params, u0, p0, period = breather_state(RATIO, n)
    steps = default_steps(period, params=params)
    row: dict = {"N": n, "n_steps": steps}
    row["trajectory_s"], _ = timed(lambda: evolve(params, u0, p0, 0.0, period, steps),
                                   repeat=3)
    dense = None
    if with_dense:
        row["dense_monodromy_s"], (matrix, _, _) = timed(
            lambda: monodromy(params, u0, p0, 0.0, period, steps))
        row["dense_eig_s"], _ = timed(lambda: scipy.linalg.eig(matrix, left=True, right=True))
        dense = floquet_spectrum(params, u0, p0, 0.0, period, steps, method="dense")
    if with_krylov:
        row["krylov_s"], spectrum = timed(
            lambda: floquet_spectrum(params, u0, p0, 0.0, period, steps, method="krylov",
                                     n_multipliers=20, symmetry="in"))
        row["krylov_multipliers"] = int(spectrum.multipliers.size)
        row["krylov_stability"] = spectrum.stability
        row["krylov_max_abs"] = float(spectrum.max_abs)
        row["krylov_message"] = spectrum.message
        if dense is not None:
            top = int(np.argmax(np.abs(dense.multipliers)))
            row["max_abs_difference"] = abs(spectrum.max_abs - dense.max_abs)
            row["dense_resolution_of_max"] = float(dense.thresholds[top])
            row["agree"] = bool(row["max_abs_difference"]
                                <= max(1e-10, row["dense_resolution_of_max"])
                                and spectrum.stability == dense.stability)
    return row


def table_rows(report: dict) -> list[dict[str, str]]:
    """The speed-table row: Krylov against the dense spectrum at every N measured."""
    krylov = [r for r in report["rows"] if "krylov_s" in r]

    def dense(r: dict) -> str:
        if "dense_monodromy_s" in r:
            return f"{r['dense_monodromy_s'] + r['dense_eig_s']:.1f} s ({r['N']})"
        return f"~{r['dense_fit_s']:.0f} s ({r['N']}, fit)"

    both = [r for r in krylov if "dense_monodromy_s" in r]
    faster = [r for r in both if r["dense_monodromy_s"] + r["dense_eig_s"] < r["krylov_s"]]
    return [table_row(
        f"Floquet spectrum of a single-site breather embedded in N sites (ratio "
        f"{report['ratio']}, in phase, one core), Krylov against dense",
        "Krylov: " + ", ".join(f"{r['krylov_s']:.1f} s ({r['N']})" for r in krylov),
        "dense: " + ", ".join(dense(r) for r in krylov),
        f"dense faster at {len(faster)} of the {len(both)} sizes measured both ways",
        "see {doc}`guide/large`")]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true")
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--dense-max", type=int, default=512)
    parser.add_argument("--krylov-sizes", default="64,128,256,512,2000")
    parser.add_argument("--plot", type=Path, default=None,
                        help="the figure (default: docs/figures/cost_growth.png beside the "
                             "committed records; cost_growth.png in --record-dir when that is "
                             "another folder, so a partial run leaves the docs alone)")
    add_record_arguments(parser)
    args = parser.parse_args()
    if args.plot is None:
        docs_figure = Path(__file__).resolve().parents[1] / "docs" / "figures"
        elsewhere = Path(args.record_dir).resolve() != RECORDS.resolve()
        args.plot = (Path(args.record_dir) if elsewhere else docs_figure) / "cost_growth.png"
    krylov_sizes = [int(x) for x in args.krylov_sizes.split(",")]
    if args.quick:
        krylov_sizes = [n for n in krylov_sizes if n <= 512]
    dense_sizes = [n for n in (32, 64, 128, 256, 512, 1024) if n <= args.dense_max]
    sizes = sorted(set(dense_sizes) | set(krylov_sizes))
    rows = []
    for n in sizes:
        row = measure(n, n in dense_sizes, n in krylov_sizes)
        rows.append(row)
        if not args.json:
            print(json.dumps({k: v for k, v in row.items() if k != "krylov_message"}),
                  flush=True)
    fit_ns = dense_sizes[-3:]
    mono = fit_power(fit_ns, [r["dense_monodromy_s"] for r in rows if r["N"] in fit_ns])
    eig = fit_power(fit_ns, [r["dense_eig_s"] for r in rows if r["N"] in fit_ns])
    for row in rows:
        if "dense_monodromy_s" not in row:
            row["dense_monodromy_fit_s"] = mono[0] * row["N"] ** mono[1]
            row["dense_eig_fit_s"] = eig[0] * row["N"] ** eig[1]
            row["dense_fit_s"] = row["dense_monodromy_fit_s"] + row["dense_eig_fit_s"]
            if "krylov_s" in row:
                row["dense_fit_over_krylov"] = row["dense_fit_s"] / row["krylov_s"]
    report = {"benchmark": "krylov", "ratio": RATIO, "rows": rows,
              "fit_dense_monodromy": {"a": mono[0], "b": mono[1], "on_N": fit_ns},
              "fit_dense_eig": {"a": eig[0], "b": eig[1], "on_N": fit_ns},
              "load_average": os.getloadavg()[0]}
    plot(rows, mono, eig, args.plot)
    report["plot"] = str(args.plot)
    write_record("krylov", report, table_rows, args)
    if args.json:
        print(json.dumps(report, indent=2))
        return
    print(f"dense monodromy ~ N^{mono[1]:.2f}, dense eig ~ N^{eig[1]:.2f} (fit on N = {fit_ns})")
    for row in rows:
        if "dense_fit_s" in row and "krylov_s" in row:
            print(f"N = {row['N']}: Krylov {row['krylov_s']:.1f} s for "
                  f"{row['krylov_multipliers']} multipliers ({row['krylov_stability']}); the "
                  f"dense path would take ~{row['dense_fit_s']:.0f} s "
                  f"({row['dense_fit_over_krylov']:.1f}x)")
    print(f"wrote {args.plot}")


def plot(rows: list[dict], mono: tuple[float, float], eig: tuple[float, float],
         path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(5.0, 3.6), constrained_layout=True)
    ns = np.array([r["N"] for r in rows])
    ax.loglog(ns, [r["trajectory_s"] for r in rows], "o-", label="trajectory (one period)")
    dense = [r for r in rows if "dense_monodromy_s" in r]
    ax.loglog([r["N"] for r in dense], [r["dense_monodromy_s"] for r in dense], "s-",
              label="dense monodromy")
    ax.loglog([r["N"] for r in dense], [r["dense_eig_s"] for r in dense], "^-",
              label="dense eigenvalues")
    grid = np.geomspace(dense[-1]["N"], ns.max(), 20)
    ax.loglog(grid, mono[0] * grid ** mono[1], "--", color="C1", lw=1,
              label=f"fit ~N^{mono[1]:.1f}")
    ax.loglog(grid, eig[0] * grid ** eig[1], "--", color="C2", lw=1,
              label=f"fit ~N^{eig[1]:.1f}")
    kry = [r for r in rows if "krylov_s" in r]
    ax.loglog([r["N"] for r in kry], [r["krylov_s"] for r in kry], "D-",
              label="Krylov (20 largest + near +-1)")
    ax.set_xlabel("lattice sites N")
    ax.set_ylabel("seconds (one core shared)")
    ax.set_title("Floquet spectrum cost, breather wb/Omega = 10", fontsize=9)
    ax.legend(fontsize=7)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=130)
    plt.close(fig)


if __name__ == "__main__":
    main()
