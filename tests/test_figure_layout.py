"""Layout of the report's figures: legends never over the data, the colour bar beside its
panel, no empty panel, every marker explained.  Drawn from small made-up data in the
real layout (no computing), rendered with Agg to measure where things landed."""

from __future__ import annotations

import numpy as np
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure


def rendered(fig: Figure):
    """The figure drawn once, and its renderer (for window extents)."""
    canvas = FigureCanvasAgg(fig)
    canvas.draw()
    return canvas.get_renderer()


def overlaps(a, b) -> bool:
    """Whether two display boxes share area (touching edges do not count)."""
    return a.x0 < b.x1 - 1 and b.x0 < a.x1 - 1 and a.y0 < b.y1 - 1 and b.y0 < a.y1 - 1


def data_axes(fig: Figure):
    """The axes that show data (not colour bars, not switched off)."""
    return [ax for ax in fig.axes if ax.axison and not hasattr(ax, "_colorbar")]


def legends(fig: Figure):
    found = list(fig.legends)
    for ax in fig.axes:
        found += [child for child in ax.get_children()
                  if type(child).__name__ == "Legend"]
    return found


def test_fig_mod_spt_legend_colour_bar_and_note_stay_clear():
    from floquet_breathers.paper.figures import fig_mod_spt

    q = np.linspace(0, 2 * np.pi, 64, endpoint=False)
    w = np.linspace(0.8, 1.4, 40)
    bands = np.vstack([np.sqrt(1 + 0.2 * (1 - np.cos(q + m * 0.5))) - m * 0.05
                       for m in (-1, 0, 1)])
    intensity = np.exp(-((w[:, None] - bands[1][None, :]) / 0.02) ** 2) + 1e-4
    data = {"q": q, "w": w, "intensity": intensity, "w_lo": 0.8, "w_hi": 1.4,
            "bands": bands, "theory": "first-order", "exact_bands": bands, "kappa": 0.1}
    for fig in (fig_mod_spt.plot(data), fig_mod_spt.plot_paper_convention(data)):
        renderer = rendered(fig)
        panel = fig.axes[0]
        box = panel.get_window_extent(renderer)
        figure_box = fig.bbox
        for legend in legends(fig):
            extent = legend.get_window_extent(renderer)
            assert not overlaps(extent, box)
            # inside the figure: not clipped
            assert extent.x0 >= figure_box.x0 - 1 and extent.x1 <= figure_box.x1 + 1
        colour_bar = [ax for ax in fig.axes if ax is not panel]
        assert len(colour_bar) == 1
        gap = colour_bar[0].get_window_extent(renderer).x0 - box.x1
        assert 0 <= gap < 0.05 * figure_box.width
        # the sign convention is stated under the q axis, clear of the tick labels
        assert "drawn at" in panel.get_xlabel()
        assert not any("drawn at" in text.get_text() for text in panel.texts)


def test_claims_figure_explains_every_marker():
    from synthetic_results import synthetic_claims_data

    from floquet_breathers.paper.plots.claims import plot_claims_summary
    from floquet_breathers.plotting.style import STABILITY_STYLE

    fig = plot_claims_summary(synthetic_claims_data())
    renderer = rendered(fig)
    assert len(fig.legends) == 1 and all(ax.get_legend() is None for ax in fig.axes)
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    assert any(label.startswith("hollow") for label in labels)
    assert any(label.startswith("ring") for label in labels)
    # the classes of the made-up tables (stable and real-unstable breathers) are named
    named = {STABILITY_STYLE[c]["label"] for c in ("stable", "real instability")}
    assert named <= set(labels)
    extent = fig.legends[0].get_window_extent(renderer)
    for ax in data_axes(fig):
        assert not overlaps(extent, ax.get_window_extent(renderer))


def existence_data(with_d2: bool) -> dict:
    """Made-up families in the layout ``ext_traveling_existence.compute`` writes."""
    from floquet_breathers.paper.figures import ext_traveling_existence as fig_module

    data: dict = {"paper_kappa": 0.0052, "paper_d2": 0.6996}
    legs = [f"kappa_{name}" for name in fig_module.KAPPA_LEGS]
    if with_d2:
        legs += [f"d2_{name}" for name in fig_module.D2_LEGS]
    for i, prefix in enumerate(legs):
        values = np.linspace(0.04 + 0.01 * i, 0.1, 12)
        data.update({f"{prefix}_values": values, f"{prefix}_stability": np.zeros(12, int),
                     f"{prefix}_wing": np.geomspace(1e-3, 0.3, 12),
                     f"{prefix}_core": np.linspace(0.5, 2.5, 12) + i,
                     f"{prefix}_sigma_next": np.geomspace(1e-5, 0.1, 12),
                     f"{prefix}_end_code": "delocalized", f"{prefix}_end_value": values[0],
                     f"{prefix}_end_index": 0, f"{prefix}_fold_index": np.array([5])})
    return data


@pytest.mark.app
def test_traveling_existence_has_no_empty_panel_and_no_legend_over_data():
    from floquet_breathers.paper.figures import ext_traveling_existence as fig_module

    for with_d2 in (False, True):
        fig = fig_module.plot(existence_data(with_d2))
        renderer = rendered(fig)
        shown = data_axes(fig)
        assert len(shown) == (4 if with_d2 else 3)
        for ax in shown:
            assert ax.lines, ax.get_title()  # every panel shows data
        found = legends(fig)
        assert found
        labels = {t.get_text() for legend in found for t in legend.get_texts()}
        assert any(label.startswith("unmodulated") for label in labels)
        for legend in found:
            extent = legend.get_window_extent(renderer)
            for ax in shown:
                assert not overlaps(extent, ax.get_window_extent(renderer)), ax.get_title()
