"""ext_stability_map (beyond the paper): stability of the single-site breather at
wb/Omega = 1/2 in the (wb, d2) plane, in phase and in quadrature.

Paper lattice (kappa = 0.0052, d0 = 2.1087, N = 16), ST coding, Omega = 2 wb.  Each row
d2 = const is one branch in wb (from wb = 0.965 down to 0.955 and up to the grid's end)
with its Floquet spectrum and located events (:mod:`floquet_breathers.sweeps.
stability_map`); every grid point is drawn by its stability class, the located events of
neighbouring rows are joined into event curves, and the onset of the oscillatory
instability of the in-phase family (the Krein collision of its internal mode with the
band edge) is continued in d2 as a two-parameter event curve
(:func:`floquet_breathers.continuation.two_parameter.continue_event`), which must pass
through the rows' located collisions.
Full: wb 0.955 .. 0.99 by 0.0025, d2 = 0.1 .. 0.9 by 0.1 (on a process pool); quick: wb
by 0.005 to 0.985 and d2 = 0.3, 0.5, 0.7 (in this process, about 10 s).
"""

from __future__ import annotations

import tempfile
from contextlib import nullcontext
from pathlib import Path
from typing import Any

import numpy as np

from floquet_breathers.continuation import ContinuationOptions
from floquet_breathers.continuation.point_progress import point_progress
from floquet_breathers.continuation.two_parameter import continue_event
from floquet_breathers.orbits import BreatherProblem
from floquet_breathers.paper.registry import FigureSpec
from floquet_breathers.plotting.style import styled
from floquet_breathers.progress import Progress, task
from floquet_breathers.sweeps.stability_map import (
    StabilityMapSpec,
    event_curves,
    run_stability_map,
)

FAMILIES = ("in", "quad")
#: Event kinds of the curves, coded in the data file.
KINDS = ("fold", "real", "period-doubling", "krein", "delocalized", "band-entry", "band-exit")


def grids(quick: bool) -> tuple[np.ndarray, np.ndarray, float]:
    """wb grid, d2 grid and the continuation step."""
    if quick:
        return np.linspace(0.955, 0.985, 7), np.array([0.3, 0.5, 0.7]), 0.005
    return np.linspace(0.955, 0.99, 15), np.round(np.linspace(0.1, 0.9, 9), 12), 0.0025


def map_spec(family: str, quick: bool) -> StabilityMapSpec:
    wb, d2, step = grids(quick)
    problem = BreatherProblem.create(0.965, "1/2", family, "st")
    return StabilityMapSpec(problem, "wb", tuple(wb), "d2", tuple(d2),
                            ContinuationOptions(step=step, event_scope="changes"))


def compute(quick: bool, work_dir: str | Path | None = None,
            progress: Progress | None = None) -> dict[str, Any]:
    """Both maps (rows kept in ``work_dir``) and the continued Krein-collision curve;
    ``progress`` counts each map's rows."""
    out: dict[str, Any] = {}
    for family in FAMILIES:
        where = (nullcontext(str(Path(work_dir) / family)) if work_dir is not None
                 else tempfile.TemporaryDirectory(prefix="stability_map_"))
        with where as folder, task(progress, None, f"map {family}") as rows:
            smap, report = run_stability_map(map_spec(family, quick), folder,
                                             workers=0 if quick else None, progress=rows)
        if not report.ok:
            raise RuntimeError(f"stability map ({family}) failed: {report.summary()}")
        out[f"{family}_codes"] = smap.codes
        out[f"{family}_max_abs"] = smap.max_abs
        curves = event_curves(smap)
        out[f"{family}_curve_kind"] = np.array([KINDS.index(c[0]) for c in curves], int)
        out[f"{family}_curve_length"] = np.array([c[1].size for c in curves], int)
        out[f"{family}_curve_p"] = (np.concatenate([c[1] for c in curves]) if curves
                                    else np.zeros(0))
        out[f"{family}_curve_q"] = (np.concatenate([c[2] for c in curves]) if curves
                                    else np.zeros(0))
        out[f"{family}_events"] = len(smap.events)
        if family == "in":
            collisions = [e for e in smap.events if e["type"] == "krein-collision"]
    wb, d2, step = grids(quick)
    out["wb"], out["d2"] = wb, d2
    # the in-phase onset of the oscillatory instability, continued in d2 from the top row
    from floquet_breathers.continuation import continue_in_parameter

    top = BreatherProblem.create(0.965, "1/2", "in", "st", d2=float(d2[-1]))
    with task(progress, None, "onset branch") as bar:
        branch = continue_in_parameter(top, "wb", float(wb[-1]),
                                       ContinuationOptions(step=step, event_scope="changes"),
                                       progress=point_progress(bar))
    onset = [e for e in branch.events if e.type == "krein-collision"]
    if onset:
        curve = continue_event(branch, onset[0], "d2", values=list(d2[::-1][1:]))
        out["onset_wb"], out["onset_d2"] = curve.values, curve.second_values
    else:
        out["onset_wb"], out["onset_d2"] = np.zeros(0), np.zeros(0)
    # the rows' own located collisions nearest the curve (the two must agree)
    rows = []
    for q, w in zip(out["onset_d2"], out["onset_wb"], strict=True):
        near = [e["value"] for e in collisions if abs(e["q"] - q) < 1e-12]
        rows.append(min(near, key=lambda v: abs(v - w)) if near else np.nan)
    out["onset_row_wb"] = np.array(rows, float)
    out["onset_agreement"] = float(np.nanmax(np.abs(out["onset_row_wb"] - out["onset_wb"]))
                                   ) if rows and np.any(np.isfinite(rows)) else -1.0
    out.update({"kappa": top.params.kappa, "N": top.params.N, "ratio": "1/2",
                "d0": top.params.d0, "step": step})
    return out


@styled
def plot(data: dict[str, Any]):
    from matplotlib.lines import Line2D

    from floquet_breathers.plotting.stability_map import (
        class_handles,
        draw_stability_map,
        event_handles,
    )
    from floquet_breathers.plotting.style import OKABE_ITO, new_figure, panel_letters

    fig = new_figure("page", 3.0)
    axes = fig.subplots(1, 2, sharey=True)
    drawn: set[str] = set()
    codes_all = []
    for ax, family, name in zip(axes, FAMILIES, ("in phase", "in quadrature"), strict=True):
        kinds = np.asarray(data[f"{family}_curve_kind"], int)
        lengths = np.asarray(data[f"{family}_curve_length"], int)
        p = np.asarray(data[f"{family}_curve_p"], float)
        q = np.asarray(data[f"{family}_curve_q"], float)
        cuts = np.cumsum(lengths)[:-1] if lengths.size else []
        curves = [(KINDS[k], pp, qq) for k, pp, qq in zip(kinds, np.split(p, cuts),
                                                         np.split(q, cuts), strict=True)]
        codes = np.asarray(data[f"{family}_codes"], int)
        codes_all.append(codes)
        drawn |= draw_stability_map(ax, np.asarray(data["wb"]), np.asarray(data["d2"]), codes,
                                    curves)
        ax.set_xlabel(r"$\omega_b$")
        ax.set_title(name)
    onset_wb = np.asarray(data["onset_wb"], float)
    extra = []
    if onset_wb.size:
        axes[0].plot(onset_wb, np.asarray(data["onset_d2"], float), ls="--", lw=1.2,
                     marker="o", markersize=5, markerfacecolor="none",
                     color=OKABE_ITO["vermillion"], zorder=4, gid="two-parameter")
        extra.append(Line2D([], [], ls="--", marker="o", markerfacecolor="none",
                            color=OKABE_ITO["vermillion"], label="collision continued in $d_2$"))
    axes[0].set_ylabel(r"$d_2$")
    handles = class_handles(np.concatenate([c.ravel() for c in codes_all])) + event_handles(
        drawn) + extra
    fig.legend(handles=handles, loc="outside lower center", ncol=3, frameon=False,
               handletextpad=0.3, columnspacing=1.0)
    panel_letters(axes)
    return fig


SPEC = FigureSpec("ext_stability_map",
                  "beyond the paper: stability of the ST breather at wb/Omega = 1/2 in the "
                  "(wb, d2) plane, in phase and in quadrature, with the located events",
                  compute, plot)
