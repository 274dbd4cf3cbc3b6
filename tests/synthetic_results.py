"""A small synthetic results folder for the report tests (and the browser test).

The folder holds real files in the real format, written by the real code (the claims
data producer's cheap parts, ``make_figure`` with the data-file writer and the figure
saver, then ``write_report``), with small data made up for three of the registered
labels: the claims table and two breather figures.  It takes a few seconds; the one real
quick reproduction is the ``app``-marked test in ``test_report.py``.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

#: The registered labels the synthetic folder has data for.
SYNTHETIC_LABELS = ("fig_o2wb_profile", "fig_O_wdiv10_profile_floq", "claims")


def synthetic_claims_data() -> dict[str, Any]:
    """The claims data: the real lab numbers and band theory, and small made-up breather
    tables in their real layout (the symmetric families for n = 1..4 following the
    one-stable-family rule, the n_T list unstable at n = 3, 4, 8, a background that rises
    past n = 32 at q = pi)."""
    from floquet_breathers.paper.datafile import strings
    from floquet_breathers.paper.families import FAMILY_KEYS, predicted_family
    from floquet_breathers.paper.figures.claims_data import band_theory_numbers, lab_numbers

    data: dict[str, Any] = {"quick_ranges": True, **lab_numbers(), **band_theory_numbers()}
    keys = [k for _, _, k in FAMILY_KEYS]
    ns = np.arange(1, 5)
    groups = np.zeros((ns.size, len(keys)), dtype=np.int64)
    stability: dict[str, list[str]] = {k: [] for k in keys}
    max_abs: dict[str, list[float]] = {k: [] for k in keys}
    for i, n in enumerate(ns):
        stable = keys.index(predicted_family(int(n)))
        other = 1 if stable != 1 else 0  # the second distinct orbit
        # the remaining two families are the same orbits as these two
        for j in range(len(keys)):
            groups[i, j] = stable if j in (stable, (stable + 2) % 4) else other
        for j, key in enumerate(keys):
            is_stable = groups[i, j] == stable
            stability[key].append("stable" if is_stable else "real instability")
            max_abs[key].append(1.0 if is_stable else 1.0 + 0.01 * float(n))
    data["fam_n"] = ns
    data["fam_group"] = groups
    for key in keys:
        data[f"fam_{key}_stability"] = strings(stability[key])
        data[f"fam_{key}_max_abs"] = np.asarray(max_abs[key])
    for prefix, n_list, families in (("nt", list(range(1, 11)), ("in", "quad")),
                                     ("far", list(range(30, 35)), ("in",))):
        data[f"{prefix}_n"] = np.asarray(n_list)
        for family in families:
            unstable = [n in (3, 4, 8) and family == "in" for n in n_list]
            data[f"{prefix}_{family}_stability"] = strings(
                ["real instability" if u else "stable" for u in unstable])
            data[f"{prefix}_{family}_max_abs"] = np.where(unstable, 1.001, 1.0)
            data[f"{prefix}_{family}_tolerance"] = np.full(len(n_list), 1e-8)
            data[f"{prefix}_{family}_converged"] = np.ones(len(n_list), dtype=np.int64)
            data[f"{prefix}_{family}_background"] = np.where(np.asarray(n_list) > 32, 0.2, 1e-4)
            data[f"{prefix}_{family}_q"] = np.full(len(n_list), math.pi)
    data.update({"hb_shooting_residual": 1e-12, "hb_15_difference": 1e-9,
                 "hb_auto_difference": 1e-13})
    return data


def synthetic_breather_data(stability: str, half_spread: float) -> dict[str, Any]:
    """What the two breather figures' claims and report notes read, with small arrays."""
    return {"kappa": 0.0052, "d1": 0.10665, "d2": 0.6996, "wb": 0.98, "Omega": 1.96,
            "ratio": "1/2", "N": 16, "stability": stability, "max_abs": 1.0,
            "tolerance": 1e-8, "H_half_spread": half_spread, "H_period_change": half_spread,
            "H_range_relative": 0.01, "n_periods": 3, "n_steps": 200,
            "u0": np.linspace(-1.0, 1.0, 16)}


def _plot_profile(data: dict[str, Any]):
    from floquet_breathers.plotting.style import COLUMN_WIDTH, new_figure

    fig = new_figure(COLUMN_WIDTH, 2.0)
    fig.add_subplot().plot(np.asarray(data["u0"]))
    return fig


def make_synthetic_results(out: Path) -> Path:
    """Write the synthetic folder ``out`` (data files, PNG and PDF, the report)."""
    from floquet_breathers.paper.figures.claims_data import SPEC as CLAIMS_SPEC
    from floquet_breathers.paper.registry import FigureSpec
    from floquet_breathers.paper.report import write_report
    from floquet_breathers.paper.reproduce import make_figure

    out.mkdir(parents=True, exist_ok=True)
    specs = [
        # stable, as the paper says; H repeats to round-off: both claims agree
        FigureSpec("fig_o2wb_profile", "synthetic", lambda quick: synthetic_breather_data(
            "stable", 1e-13), _plot_profile),
        # unstable where the paper says stable: one claim differs, the other agrees
        FigureSpec("fig_O_wdiv10_profile_floq", "synthetic",
                   lambda quick: synthetic_breather_data("real instability", 1e-13),
                   _plot_profile),
        FigureSpec("claims", CLAIMS_SPEC.title, lambda quick: synthetic_claims_data(),
                   CLAIMS_SPEC.plot),
    ]
    for spec in specs:
        outcome = make_figure(spec, out, quick=True)
        if outcome.status != "made":
            raise RuntimeError(f"synthetic {spec.label}: {outcome.status}")
    write_report(out, quick=True)
    return out
