"""Plots of a simulated run: the energy density e_n(t) (paper fig_initial, top)."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402


def plot_energy_density(times: np.ndarray, local_energies: np.ndarray, title: str = "",
                        max_rows: int = 2000) -> Figure:
    """Energy density e_n(t) as a colour map over site n (x) and time t (y).

    Rows are thinned to at most ``max_rows`` for drawing (the data file keeps all).
    """
    stride = max(1, times.size // max_rows)
    t = times[::stride]
    e = local_energies[::stride]
    n_sites = e.shape[1]
    fig, ax = plt.subplots(figsize=(6.4, 4.2), constrained_layout=True)
    mesh = ax.pcolormesh(np.arange(n_sites + 1) - 0.5, t, e[:-1] if t.size > 1 else e,
                         shading="flat", cmap="viridis")
    fig.colorbar(mesh, ax=ax, label="local energy $e_n$")
    ax.set_xlabel("site $n$")
    ax.set_ylabel("time $t$")
    if title:
        ax.set_title(title, fontsize=9)
    return fig
