"""The figure of a chirped-drive run: drive frequency above, energy density below.

``simulate --chirp ... --plot``: the top panel shows the drive frequency ``omega(t)`` of
the sweep and, on its right axis, the mean energy per site (the response: an up and down
sweep that ends on another branch shows the hysteresis of the response curve); the bottom
panel the local energy ``e_n(t)`` over time (x, shared) and site (y).
"""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from floquet_breathers.plotting.style import OKABE_ITO, figure_width, styled  # noqa: E402


@styled
def plot_chirp_run(times: np.ndarray, energies: np.ndarray, drive_frequency: np.ndarray, *,
                   title: str = "", max_columns: int = 1500,
                   vmax_quantile: float = 0.995) -> Figure:
    """Drive frequency and mean energy against time over the energy density ``e_n(t)``.

    Parameters
    ----------
    times : (S,) array
    energies : (S, N) array
        Local energies at the samples.
    drive_frequency : (S,) array
        ``omega(t)`` at the samples.
    title : str
    max_columns : int
        At most this many time columns are drawn (every k-th sample).
    vmax_quantile : float
        Colour scale ends at this quantile of the energies (a localized mode saturates).
    """
    times = np.asarray(times, dtype=float)
    energies = np.asarray(energies, dtype=float)
    omega = np.asarray(drive_frequency, dtype=float)
    fig, (top, bottom) = plt.subplots(2, 1, sharex=True, figsize=(figure_width("page"), 5.2),
                                      gridspec_kw={"height_ratios": [1, 2.4]},
                                      constrained_layout=True)
    top.plot(times, omega, color=OKABE_ITO["blue"], lw=1.2)
    top.set_ylabel(r"drive $\omega(t)$", color=OKABE_ITO["blue"])
    right = top.twinx()
    right.plot(times, energies.mean(axis=1), color=OKABE_ITO["vermillion"], lw=0.7)
    right.set_ylabel(r"$\langle e_n \rangle$", color=OKABE_ITO["vermillion"])
    if title:
        top.set_title(title, fontsize=9)
    stride = max(1, times.size // max_columns)
    t, e = times[::stride], energies[::stride]
    vmax = float(np.quantile(e, vmax_quantile)) if e.size else None
    mesh = bottom.imshow(e.T, aspect="auto", origin="lower", cmap="inferno", vmin=0,
                         vmax=vmax if vmax and vmax > 0 else None,
                         extent=(t[0], t[-1], -0.5, e.shape[1] - 0.5), interpolation="nearest")
    mesh.set_rasterized(True)
    fig.colorbar(mesh, ax=bottom, label="local energy $e_n$", pad=0.01, fraction=0.05)
    bottom.set_xlabel("time $t$")
    bottom.set_ylabel("site $n$")
    return fig
