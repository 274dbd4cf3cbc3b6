"""The reproduce driver: data saved then plotted from the file, resume, failures isolated."""

from __future__ import annotations

import ast
from pathlib import Path

import numpy as np
import pytest
from matplotlib.figure import Figure

import floquet_breathers
from floquet_breathers.paper import reproduce as rep
from floquet_breathers.paper.datafile import load_figure_data
from floquet_breathers.paper.registry import FigureSpec, figure_specs


def _specs(calls: list[str]) -> dict[str, FigureSpec]:
    def compute_ok(quick: bool) -> dict:
        calls.append("ok")
        return {"x": np.linspace(0, 1, 5), "quick": quick, "label": "sine"}

    def plot_ok(data: dict) -> Figure:
        fig = Figure()
        fig.add_subplot().plot(data["x"], np.sin(data["x"]))
        fig.suptitle(data["label"])
        return fig

    def compute_bad(quick: bool) -> dict:
        calls.append("bad")
        raise RuntimeError("no convergence")

    return {"fig_ok": FigureSpec("fig_ok", "ok", compute_ok, plot_ok),
            "fig_bad": FigureSpec("fig_bad", "bad", compute_bad, plot_ok)}


def test_reproduce_saves_reuses_and_isolates_failures(tmp_path, monkeypatch):
    calls: list[str] = []
    monkeypatch.setattr(rep, "registered_specs", lambda: _specs(calls))
    first = {o.label: o for o in rep.reproduce(tmp_path, quick=True)}
    assert first["fig_ok"].status == "made" and first["fig_ok"].image_path.stat().st_size > 0
    assert first["fig_bad"].status.startswith("failed: RuntimeError: no convergence")
    data = load_figure_data(first["fig_ok"].data_path)
    assert data["quick"] is True or data["quick"] == 1
    assert np.array_equal(data["x"], np.linspace(0, 1, 5))
    again = {o.label: o for o in rep.reproduce(tmp_path, quick=True, only=["fig_ok"])}
    assert again["fig_ok"].status == "reused"
    assert calls == ["ok", "bad"]  # the saved data was plotted, not recomputed
    rep.reproduce(tmp_path, quick=True, only=["fig_ok"], force=True)
    assert calls == ["ok", "bad", "ok"]
    with pytest.raises(ValueError, match="unknown figure label"):
        rep.reproduce(tmp_path, only=["fig_nope"])


def test_every_registered_figure_has_its_paper_label():
    specs = figure_specs()
    assert len(specs) >= 16
    for label, spec in specs.items():
        # fig_*: the paper's LaTeX labels; ext_*: figures beyond the paper
        assert label == spec.label and label.startswith(("fig_", "ext_"))
        assert callable(spec.compute) and callable(spec.plot)
    assert sum(label.startswith("fig_") for label in specs) >= 16


@pytest.mark.app
def test_paper_convention_draws_the_mirrored_figure(tmp_path, monkeypatch):
    """``paper_convention`` draws a spec's ``paper_plot`` (where it has one) from the same
    data file; specs without one are drawn as usual."""
    drawn: list[str] = []

    def plot(name: str):
        def draw(data: dict) -> Figure:
            drawn.append(name)
            fig = Figure()
            fig.add_subplot().plot(data["x"], data["x"])
            return fig
        return draw

    specs = {"fig_q": FigureSpec("fig_q", "q", lambda quick: {"x": np.arange(3.0)},
                                 plot("ours"), paper_plot=plot("paper")),
             "fig_plain": FigureSpec("fig_plain", "plain", lambda quick: {"x": np.arange(3.0)},
                                     plot("plain"))}
    monkeypatch.setattr(rep, "registered_specs", lambda: specs)
    rep.reproduce(tmp_path, quick=True)
    rep.reproduce(tmp_path, quick=True, paper_convention=True)
    assert drawn == ["ours", "plain", "paper", "plain"]


def test_fig_mod_spt_paper_convention_mirrors_q():
    """The paper-convention panel draws every band at 2 pi - q of ours."""
    from floquet_breathers.paper.figures import fig_mod_spt

    q = np.linspace(0, 2 * np.pi, 64, endpoint=False)
    w = np.linspace(0.5, 1.6, 40)
    bands = np.vstack([np.sqrt(1 + 0.2 * (1 - np.cos(q + m * 0.5))) - m * 0.05
                       for m in (-1, 0, 1)])
    data = {"q": q, "w": w, "intensity": np.ones((w.size, q.size)), "w_lo": 0.5, "w_hi": 1.6,
            "bands": bands, "theory": "first-order", "exact_bands": bands, "kappa": 0.1}
    ours = fig_mod_spt.plot(data)
    paper = fig_mod_spt.plot_paper_convention(data)

    def points(fig: Figure) -> np.ndarray:
        rows = [np.column_stack(line.get_data()) for line in fig.axes[0].lines]
        xy = np.vstack(rows).astype(float)
        return xy[np.isfinite(xy).all(axis=1)]

    ours_xy, paper_xy = points(ours), points(paper)
    assert len(ours_xy) >= 3 * q.size and len(paper_xy) == len(ours_xy)
    mirrored = np.column_stack([np.mod(2 * np.pi - ours_xy[:, 0], 2 * np.pi), ours_xy[:, 1]])
    gap = np.min(np.abs(paper_xy[:, None, :] - mirrored[None, :, :]).max(axis=2), axis=1)
    assert np.max(gap) < 1e-12
    # and the bands are not mirror-symmetric, so the check could fail
    self_gap = np.min(np.abs(ours_xy[:, None, :] - mirrored[None, :, :]).max(axis=2), axis=1)
    assert np.max(self_gap) > 1e-3


def test_claims_are_registered_like_a_figure():
    """``reproduce`` makes the claims data after the figures, from the same registry."""
    from floquet_breathers.paper.registry import registered_specs

    specs = registered_specs()
    assert list(specs) == [*figure_specs(), "claims"]
    claims = specs["claims"]
    assert callable(claims.compute) and callable(claims.plot)
    assert list(rep.select_specs(["claims"])) == ["claims"]


def _imports(path) -> set[str]:
    """The floquet_breathers modules (and module.name) a source file imports, lazily or not."""
    names: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and node.module:
            names |= {node.module, *(f"{node.module}.{a.name}" for a in node.names)}
        elif isinstance(node, ast.Import):
            names |= {a.name for a in node.names}
    return {n for n in names if n.startswith("floquet_breathers.")}


def test_the_library_does_not_import_the_paper_application():
    """Only the command line (and the package root's lazy ``reproduce``) import
    ``floquet_breathers.paper``; inside it, the modules import each other without a
    circle (datafile and families are leaves, the report never imports reproduce)."""
    root = Path(floquet_breathers.__file__).parent
    upward = [str(p.relative_to(root)) for p in root.rglob("*.py")
              if p.relative_to(root).parts[0] not in ("paper", "cli", "__init__.py")
              and any(n.startswith("floquet_breathers.paper") for n in _imports(p))]
    assert not upward
    modules = {".".join(("floquet_breathers", *p.relative_to(root).with_suffix("").parts)): p
               for p in (root / "paper").rglob("*.py") if p.name != "__init__.py"}
    graph = {m: {n for n in _imports(p) if n in modules and n != m} for m, p in modules.items()}
    assert not graph["floquet_breathers.paper.datafile"]
    assert not graph["floquet_breathers.paper.families"]
    assert "floquet_breathers.paper.reproduce" not in graph["floquet_breathers.paper.report"]
    done: set[str] = set()

    def visit(module: str, path: tuple[str, ...]) -> None:
        assert module not in path, f"import circle {' -> '.join((*path, module))}"
        if module in done:
            return
        for dep in graph[module]:
            visit(dep, (*path, module))
        done.add(module)

    for module in graph:
        visit(module, ())
