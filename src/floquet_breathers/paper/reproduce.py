"""Regenerate the paper's figures: compute each figure's data, save it, plot from the file.

Every data file ``<out>/<label>.h5`` records how it was made: the mode (``quick`` or
``full``, which sets the run lengths of every figure) and the code (package version
and git commit, attribute ``code_version``).  A rerun reuses a data file only when
both match this run; otherwise it recomputes and says why.  A figure whose compute
takes a ``work_dir`` (the panorama of fig_phonon_band_breathers) keeps its partial
results in ``<out>/<label>/<mode>/``, so an interrupted run resumes them.

Orchestration only: the data-file format is :mod:`floquet_breathers.paper.datafile`,
the figures and data producers come from :mod:`floquet_breathers.paper.registry`, and
the report (:mod:`floquet_breathers.paper.report`) is written from the files at the end.
"""

from __future__ import annotations

import inspect
import shutil
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from floquet_breathers.paper.datafile import (
    file_attributes,
    load_figure_data,
    mode_name,
    recorded_mode,
    reuse_problem,
    save_figure_data,
)
from floquet_breathers.paper.registry import FigureSpec, registered_specs
from floquet_breathers.paper.report import write_report
from floquet_breathers.progress import NO_PROGRESS, Progress, task


@dataclass(frozen=True)
class FigureOutcome:
    """What happened to one figure.

    ``status`` is "made", "reused" or "failed: ..."; ``note`` says why data was
    recomputed (another mode or code) when it was.
    """

    label: str
    status: str
    data_path: Path
    image_path: Path
    seconds: float
    note: str = ""


def work_dir_of(out_dir: Path, label: str, quick: bool) -> Path:
    """Where a figure keeps its partial results: ``<out>/<label>/<mode>/``."""
    return out_dir / label / mode_name(quick)


def make_figure(spec: FigureSpec, out_dir: Path, quick: bool, force: bool = False,
                paper_convention: bool = False, progress: Progress = NO_PROGRESS
                ) -> FigureOutcome:
    """Compute (unless a matching data file exists), save, and plot one figure (in the
    paper's sign convention with ``paper_convention``, where the figure has one); a
    compute taking ``progress`` gets it."""
    data_path = out_dir / f"{spec.label}.h5"
    image_path = out_dir / f"{spec.label}.png"
    start = time.perf_counter()
    status, note = "reused", ""
    if data_path.exists() and not force:
        problem = reuse_problem(data_path, quick)
        if problem:
            note = f"recomputed: {problem}"
    if force or not data_path.exists() or note:
        kwargs: dict[str, Any] = {}
        if "work_dir" in inspect.signature(spec.compute).parameters:
            work = work_dir_of(out_dir, spec.label, quick)
            if force and work.exists():
                shutil.rmtree(work)
            kwargs["work_dir"] = work
        if "progress" in inspect.signature(spec.compute).parameters:
            kwargs["progress"] = progress
        save_figure_data(data_path, spec.label, spec.compute(quick, **kwargs), quick)
        status = "made"
    save_figure_files(spec, data_path, image_path, quick, paper_convention)
    return FigureOutcome(spec.label, status, data_path, image_path, time.perf_counter() - start,
                         note)


def select_specs(only: list[str] | None = None) -> dict[str, FigureSpec]:
    """The registered figures and data producers, or those in ``only`` (unknown labels:
    ValueError)."""
    specs = registered_specs()
    if only:
        unknown = sorted(set(only) - set(specs))
        if unknown:
            raise ValueError(f"unknown figure label(s) {unknown}; known: {sorted(specs)}")
        specs = {label: specs[label] for label in only}
    return specs


def save_figure_files(spec: FigureSpec, data_path: Path, image_path: Path, quick: bool,
                      paper_convention: bool = False) -> None:
    """Draw ``spec`` from its data file and write the PDF (vector) and the 300 dpi PNG;
    figures of quick runs carry a visible "quick run" tag.  ``paper_convention`` draws
    :attr:`FigureSpec.paper_plot` where the figure has one."""
    from floquet_breathers.plotting.style import quick_tag, save_figure

    draw = spec.paper_plot if paper_convention and spec.paper_plot else spec.plot
    figure = draw(load_figure_data(data_path))
    mode = recorded_mode(file_attributes(data_path)) or mode_name(quick)
    if mode == "quick":
        quick_tag(figure)
    save_figure(figure, image_path.with_suffix(""))


def reproduce(out_dir: str | Path, quick: bool = True, only: list[str] | None = None,
              force: bool = False, report: Callable[[FigureOutcome], None] | None = None,
              paper_convention: bool = False, progress: Progress | bool | None = None
              ) -> list[FigureOutcome]:
    """Make every registered figure (or those in ``only``); a failure does not stop the
    rest.  ``paper_convention`` draws the figures whose sign convention differs from the
    paper's (:attr:`FigureSpec.paper_plot`) in the paper's.  ``progress`` counts the
    figures in a task labelled with the current one, and gets each figure's own steps
    inside it (:mod:`floquet_breathers.progress`)."""
    out_dir = Path(out_dir)
    specs = select_specs(only)
    out_dir.mkdir(parents=True, exist_ok=True)
    outcomes = []
    with task(progress, len(specs), "reproduce") as bar:
        for spec in specs.values():
            bar.relabel(f"reproduce {spec.label}")
            start = time.perf_counter()
            try:
                outcome = make_figure(spec, out_dir, quick, force, paper_convention, bar)
            except Exception as exc:  # keep going: report which figure failed and why
                outcome = FigureOutcome(spec.label, f"failed: {type(exc).__name__}: {exc}",
                                        out_dir / f"{spec.label}.h5",
                                        out_dir / f"{spec.label}.png",
                                        time.perf_counter() - start)
            outcomes.append(outcome)
            bar.advance(1)
            if report is not None:
                report(outcome)
        bar.relabel("reproduce: the report")
        write_report(out_dir, quick)
    return outcomes
