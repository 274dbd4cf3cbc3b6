"""Registry of the paper's figures and data producers: each computes data, then plots it
from the data.

A module ``paper/figures/<name>.py`` defines ``SPEC = FigureSpec(...)``:

* ``compute(quick: bool) -> dict[str, array or scalar]``: the numbers behind the figure
  (``quick`` selects a smaller run that still shows the physics, for the Quickstart); a
  long compute also takes ``work_dir`` (where partial results are kept) and/or
  ``progress`` (a :class:`~floquet_breathers.progress.Progress` it reports its steps to:
  panels, sweep jobs, branch points), which ``reproduce`` passes when the signature has
  them;
* ``plot(data) -> matplotlib.figure.Figure``: draws only from that dict.

:func:`floquet_breathers.paper.reproduce.reproduce` saves each data dict to
``<out>/<label>.h5`` (skipped when the file exists, so an interrupted run resumes) and
the picture to ``<out>/<label>.png``.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

#: Figure modules, by the paper's LaTeX label (``ext_*``: figures beyond the paper).
FIGURE_MODULES: list[str] = [
    "fig_initial",
    "fig_timemod",
    "fig_mod_spt",
    "fig_phononL3",
    "fig_thermalspace",
    "fig_thermalbreather",
    "fig_o2wb_profile",
    "fig_floquetextended",
    "fig_wb3Ofloq_spec",
    "fig_O_wdiv10_profile_floq",
    "fig_O_wdiv20_fft",
    "fig_phonobreather",
    "fig_bothPage_prof_floq",
    "fig_phonon_band_breathers",
    "fig_floquetbr_evolution",
    "fig_doubled_br_evolution",
    # beyond the paper: exact traveling breathers (Sec. 4.A-B)
    "ext_traveling_free",
    "ext_traveling_surf_min",
    "ext_traveling_surf_max",
    "ext_traveling_timemod",
    "ext_traveling_existence",
    # beyond the paper: located events and stability maps
    "ext_stability_map",
    # beyond the paper: damped driven lattices
    "ext_damped_response",
    "ext_parametric_existence",
    "ext_chirp_experiment",
]
#: Data producers, run after the figures (``claims_data``: label ``claims``, ``claims.h5``).
DATA_MODULES: list[str] = ["claims_data"]


@dataclass(frozen=True)
class FigureSpec:
    """How to make one paper figure.

    Attributes
    ----------
    label : str
        The paper's LaTeX label, e.g. ``"fig_mod_spt"``.
    title : str
        One line saying what it shows and with which parameters.
    compute : callable
        ``compute(quick) -> dict`` of numpy arrays and scalars (str, int, float, bool);
        optional keywords ``work_dir`` and ``progress`` (module docstring).
    plot : callable
        ``plot(data) -> matplotlib.figure.Figure``.
    paper_plot : callable or None
        The same figure in the paper's own sign convention where ours differs (e.g. the
        wavenumber mirrored), drawn by ``reproduce --paper-convention``; ``None`` where
        the conventions agree.
    """

    label: str
    title: str
    compute: Callable[[bool], dict[str, Any]]
    plot: Callable[[dict[str, Any]], Any]
    paper_plot: Callable[[dict[str, Any]], Any] | None = None


def _specs(modules: list[str]) -> dict[str, FigureSpec]:
    specs = {}
    for name in modules:
        spec = importlib.import_module(f"floquet_breathers.paper.figures.{name}").SPEC
        specs[spec.label] = spec
    return specs


def figure_specs() -> dict[str, FigureSpec]:
    """The registered figures by label, in the paper's order."""
    return _specs(FIGURE_MODULES)


def data_specs() -> dict[str, FigureSpec]:
    """The registered data producers by label (``claims``)."""
    return _specs(DATA_MODULES)


def registered_specs() -> dict[str, FigureSpec]:
    """Everything ``reproduce`` makes, by label: the figures, then the data producers."""
    return {**figure_specs(), **data_specs()}
