"""Regenerate the paper's figures: compute each figure's data, save it, plot from the file.

Every data file ``<out>/<label>.h5`` records how it was made: the mode (``quick`` or
``full``, which sets the run lengths of every figure) and the code (package version
and git commit, attribute ``code_version``).  A rerun reuses a data file only when
both match this run; otherwise it recomputes and says why.  A figure whose compute
takes a ``work_dir`` (the panorama of fig_phonon_band_breathers) keeps its partial
results in ``<out>/<label>/<mode>/``, so an interrupted run resumes them.
"""

from __future__ import annotations

import inspect
import shutil
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from floquet_breathers.figures.registry import FigureSpec, figure_specs
from floquet_breathers.io import (
    ResultFileError,
    code_version,
    nonfinite_entries,
    read_result,
    write_result,
)

KIND = "FigureData"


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


def mode_name(quick: bool) -> str:
    return "quick" if quick else "full"


def save_figure_data(path: Path, label: str, data: dict[str, Any], quick: bool | None = None
                     ) -> Path:
    """Arrays become datasets, scalars attributes (``parameters``) of one HDF5 file;
    the mode is stored as ``reproduce_mode``.  Non-finite numbers are refused."""
    bad = nonfinite_entries(data)
    if bad:
        raise ValueError(f"the data of {label} holds non-finite numbers ({', '.join(bad[:4])}); "
                         "not saved")
    arrays = {k: v for k, v in data.items() if isinstance(v, np.ndarray)}
    scalars = {k: v for k, v in data.items() if not isinstance(v, np.ndarray)}
    extra = {"figure": label}
    if quick is not None:
        extra["reproduce_mode"] = mode_name(quick)
    return write_result(path, KIND, arrays=arrays, parameters=scalars, extra_attrs=extra)


def load_figure_data(path: Path) -> dict[str, Any]:
    arrays, scalars, _ = read_result(path, KIND)
    return {**scalars, **arrays}


def reuse_problem(data_path: Path, quick: bool) -> str | None:
    """Why the existing data file cannot be reused by this run (None: it can)."""
    try:
        _, _, attrs = read_result(data_path, KIND)
    except ResultFileError as exc:
        return f"unreadable ({exc})"
    made_mode = attrs.get("reproduce_mode")
    if made_mode != mode_name(quick):
        return (f"it was made in {made_mode or 'an unrecorded'} mode, this run is "
                f"{mode_name(quick)}")
    made_code = attrs.get("code_version")
    if made_code != code_version():
        return f"it was made by code {made_code or 'of unknown version'}, this is {code_version()}"
    return None


def work_dir_of(out_dir: Path, label: str, quick: bool) -> Path:
    """Where a figure keeps its partial results: ``<out>/<label>/<mode>/``."""
    return out_dir / label / mode_name(quick)


def make_figure(spec: FigureSpec, out_dir: Path, quick: bool, force: bool = False,
                paper_convention: bool = False) -> FigureOutcome:
    """Compute (unless a matching data file exists), save, and plot one figure (in the
    paper's sign convention with ``paper_convention``, where the figure has one)."""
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
        save_figure_data(data_path, spec.label, spec.compute(quick, **kwargs), quick)
        status = "made"
    save_figure_files(spec, data_path, image_path, quick, paper_convention)
    return FigureOutcome(spec.label, status, data_path, image_path, time.perf_counter() - start,
                         note)


def select_specs(only: list[str] | None = None) -> dict[str, FigureSpec]:
    """The registered figures and data producers, or those in ``only`` (unknown labels:
    ValueError)."""
    specs = {**figure_specs(), **extra_specs()}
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
    from floquet_breathers.figures.report import file_attributes, recorded_mode
    from floquet_breathers.plotting.style import quick_tag, save_figure

    draw = spec.paper_plot if paper_convention and spec.paper_plot else spec.plot
    figure = draw(load_figure_data(data_path))
    mode = recorded_mode(file_attributes(data_path)) or ("quick" if quick else "full")
    if mode == "quick":
        quick_tag(figure)
    save_figure(figure, image_path.with_suffix(""))


def extra_specs() -> dict[str, FigureSpec]:
    """Data producers run after the figures: the claims numbers (``claims.h5``)."""
    from floquet_breathers.figures.claims import CLAIMS_SPEC

    return {CLAIMS_SPEC.label: CLAIMS_SPEC}


def write_report_files(out_dir: Path, quick: bool) -> None:
    """The reproduction report (index.html, REPORT.md, claims.json) from the data files."""
    from floquet_breathers.figures.report import write_report

    write_report(out_dir, quick)


def reproduce(out_dir: str | Path, quick: bool = True, only: list[str] | None = None,
              force: bool = False, report: Callable[[FigureOutcome], None] | None = None,
              paper_convention: bool = False) -> list[FigureOutcome]:
    """Make every registered figure (or those in ``only``); a failure does not stop the
    rest.  ``paper_convention`` draws the figures whose sign convention differs from the
    paper's (:attr:`FigureSpec.paper_plot`) in the paper's."""
    out_dir = Path(out_dir)
    specs = select_specs(only)
    out_dir.mkdir(parents=True, exist_ok=True)
    outcomes = []
    for spec in specs.values():
        start = time.perf_counter()
        try:
            outcome = make_figure(spec, out_dir, quick, force, paper_convention)
        except Exception as exc:  # keep going: report which figure failed and why
            outcome = FigureOutcome(spec.label, f"failed: {type(exc).__name__}: {exc}",
                                    out_dir / f"{spec.label}.h5", out_dir / f"{spec.label}.png",
                                    time.perf_counter() - start)
        outcomes.append(outcome)
        if report is not None:
            report(outcome)
    write_report_files(out_dir, quick)
    return outcomes
