"""fig_phonon_band_breathers: stability panorama of ST breathers, wb/Omega = 10/m_m.

Paper Sec. ``sec:frequencydependence``: kappa = 0.0052, d0 = 2.1087, d2 = 0.6996, N = 16;
m_b = 10 and m_m = 2..30 (wb/Omega = 5 .. 1/3).  For every ratio and family (in phase on
top, in quadrature below) the Sievers-Takeno breather found at wb = 0.98 is continued in
wb down to 0.955 and up until it fails or delocalizes; every point is a circle at
(Omega, wb), Omega = wb m_m / 10, coloured by its stability class, so each ratio is a
straight line of slope 10/m_m.  Grey: the first-order phonon band (dark) and its
replicas ``m Omega +- w_q`` (light).  The located events of every branch where its
stability class changes (multipliers through +1 and -1, Krein collisions and
restabilizations) and where it delocalizes are drawn at their (Omega, wb).
Full: step 0.0025 in wb, on a process pool (about 15 s on 2 cores); quick: step 0.005,
in this process (about 10 s).  ``reproduce`` passes a ``work_dir`` under its output
folder, where every finished branch is kept, so an interrupted run resumes.
"""

from __future__ import annotations

import tempfile
from contextlib import nullcontext
from pathlib import Path
from typing import Any

import numpy as np

from floquet_breathers.continuation import ContinuationOptions
from floquet_breathers.paper.registry import FigureSpec
from floquet_breathers.plotting.style import styled
from floquet_breathers.progress import Progress
from floquet_breathers.sweeps import PanoramaSpec, run_panorama


def spec(quick: bool) -> PanoramaSpec:
    """m_b = 10, m_m = 2..30, both families, wb from 0.98 down to 0.955 and up."""
    return PanoramaSpec(options=ContinuationOptions(step=0.005 if quick else 0.0025,
                                                    event_scope="changes"))


def compute(quick: bool, work_dir: str | Path | None = None,
            progress: Progress | None = None) -> dict[str, Any]:
    """The panorama's points; its branch files go to ``work_dir`` (kept: a rerun skips the
    finished branches) or to a temporary folder; ``progress`` counts the branches."""
    where = (nullcontext(str(work_dir)) if work_dir is not None
             else tempfile.TemporaryDirectory(prefix="panorama_"))
    with where as folder:
        panorama, report = run_panorama(spec(quick), folder, workers=0 if quick else None,
                                        progress=progress)
    if not report.ok:
        raise RuntimeError("panorama jobs failed: " + report.summary())
    s = panorama.spec
    ev = panorama.events
    return {
        "event_Omega": np.array([e["Omega"] for e in ev], float),
        "event_wb": np.array([e["wb"] for e in ev], float),
        "event_family": np.array([e["family"].encode() for e in ev], dtype=bytes)
        if ev else np.zeros(0, "S1"),
        "event_type": np.array([e["type"].encode() for e in ev], dtype=bytes)
        if ev else np.zeros(0, "S1"),
        "Omega": panorama.Omega, "wb": panorama.wb, "m_m": panorama.m_m,
        "max_abs": panorama.max_abs,
        "family": np.array([f.encode() for f in panorama.family], dtype=bytes),
        "stability": np.array([c.encode() for c in panorama.stability], dtype=bytes),
        "m_b": s.m_b, "m_m_list": np.array(s.m_m), "kappa": s.params.kappa,
        "h": s.params.h, "omega0": s.params.omega0, "N": s.params.N,
        "wb_top": s.params.band_edges[1],
    }


@styled
def plot(data: dict[str, Any]):
    from floquet_breathers.plotting.continuation import (
        band_handles,
        draw_panorama,
        stability_legend,
    )
    from floquet_breathers.plotting.stability_map import draw_events, event_handles
    from floquet_breathers.plotting.style import new_figure, panel_letters

    def text(a) -> np.ndarray:
        return np.array([v.decode() if isinstance(v, bytes) else str(v)
                         for v in np.atleast_1d(a)], dtype=str)

    family = text(data["family"])
    stability = text(data["stability"])
    wb = np.asarray(data["wb"], float)
    omega = np.asarray(data["Omega"], float)
    window = (float(wb.min()) - 0.005, max(float(wb.max()), float(data["wb_top"])) + 0.005)
    fig = new_figure("page", 5.6)
    axes = fig.subplots(2, 1, sharex=True)
    ev_family = text(data["event_family"]) if "event_family" in data else np.zeros(0, str)
    ev_type = text(data["event_type"]) if "event_type" in data else np.zeros(0, str)
    drawn: set[str] = set()
    for ax, fam, name in zip(axes, ("in", "quad"), ("in phase", "in quadrature"), strict=True):
        sel = family == fam
        draw_panorama(ax, omega[sel], wb[sel], stability[sel], float(data["kappa"]),
                      float(data["h"]), float(data["omega0"]), w_range=window, size=9,
                      legend=False)
        if ev_family.size:
            pick = ev_family == fam
            drawn |= draw_events(ax, np.asarray(data["event_Omega"])[pick],
                                 np.asarray(data["event_wb"])[pick], list(ev_type[pick]))
        ax.text(0.005, 0.97, name, transform=ax.transAxes, ha="left", va="top",
                bbox=dict(fc="white", ec="none", alpha=0.85, pad=1))
    axes[0].set_xlabel("")
    stability_legend(fig, list(stability), extra=band_handles() + event_handles(drawn))
    panel_letters(axes)
    return fig


SPEC = FigureSpec("fig_phonon_band_breathers",
                  "stability panorama of ST breathers, wb/Omega = 10/m_m, m_m = 2..30, in phase "
                  "and in quadrature, over the phonon band replicas", compute, plot)
