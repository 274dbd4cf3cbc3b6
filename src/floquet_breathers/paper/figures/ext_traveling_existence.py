"""ext_traveling_existence: how far each traveling family continues in kappa and in d2.

Beyond the paper (its Sec. 4.A-B leaves the numerics open).  The four cases of
:mod:`._traveling_data` (N = 32, s = 1, m_b = 9, T_F = 57.84785 fixed along the way) are
followed by pseudo-arclength continuation (the family past its folds, the spectrum of
S_s M at every point):

* in kappa from 0.1 towards the paper's 0.0052 (free at d2 = 0; surfing min / max and
  time-modulated at d2 = 0.4);
* in d2 at kappa = 0.1 from 0 to 0.99 (beyond the paper's 0.6996): surfing min / max and
  the two Melnikov zeros of the time-modulated case (full runs only).

A family's reach is the smallest kappa (largest d2) it attains; its folds are where the
parameter turns back (the next singular value of S_s M - I goes to zero there).  Each leg
ends where Newton fails at the smallest step, where the orbit delocalizes (wing > 0.3 of
the core), where it shrinks to zero (the zero state's S_s M then has a multiplier at +1:
the family is born from a linear mode), or at an end value.  Natural steps in the
parameter are not used: near a fold they land on neighbouring solutions of other
families and so report a reach no single family has.  Arclength steps 0.005 in the
weighted norm, dt <= 0.05 (full; the folds move by less than 1e-5 from those of steps
0.01); quick: steps 0.01, dt <= 0.1, the legs in kappa only (under a minute).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from floquet_breathers.continuation import (
    Branch,
    ContinuationOptions,
    continue_both_ways,
    continue_in_parameter,
    solve_traveling,
)
from floquet_breathers.continuation.point_progress import point_progress
from floquet_breathers.model.params import PAPER_D2, PAPER_KAPPA
from floquet_breathers.orbits import ShootingOptions
from floquet_breathers.paper.figures._traveling_data import case_orbit, case_problem
from floquet_breathers.paper.registry import FigureSpec
from floquet_breathers.progress import Progress, task
from floquet_breathers.stability import STABILITY_CLASSES, floquet_spectrum

KAPPA_LEGS = ("free", "surf_min", "surf_max", "time")
D2_LEGS = ("surf_min", "surf_max", "time", "time_max")
LABELS = {"free": "unmodulated (d2 = 0)", "surf_min": "surfing, at the minimum",
          "surf_max": "surfing, at the maximum", "time": "time-modulated, Melnikov 'min'",
          "time_max": "time-modulated, Melnikov 'max'"}
D2_STOP = 0.99


def _options(quick: bool) -> ContinuationOptions:
    # the corrector may need up to 40 updates near a fold; events off (the folds are the
    # turning points, the classes come with every point's spectrum); quick: dt <= 0.1
    # (srkn14a keeps the orbits to ~1e-10 there) and half the arclength resolution
    return ContinuationOptions(step=0.01 if quick else 0.005, predictor="arclength",
                               max_background=0.3, max_points=4000, events=False,
                               shooting=ShootingOptions(max_iter=40,
                                                        dt_max=0.1 if quick else 0.05))


def _turns(values: np.ndarray) -> np.ndarray:
    """Indices of the points where a family turns back (folds), in branch order."""
    v = np.asarray(values, float)
    if v.size < 3:
        return np.zeros(0, int)
    return np.nonzero(np.diff(np.sign(np.diff(v))))[0] + 1


def _zero_state_gap(branch: Branch, index: int) -> float:
    """``min |lambda - 1|`` of ``S_s M`` of the zero state at point ``index``: 0 where a
    linear mode's co-moving frequency meets the breather line."""
    pr = branch.problem_at(index)
    n = pr.params.N
    spec = floquet_spectrum(pr.params, np.zeros(n), np.zeros(n), 0.0, pr.T_F,
                            int(branch.points[index].n_steps), shift=pr.step)
    return float(np.min(np.abs(spec.multipliers - 1.0)))


def _leg_fields(prefix: str, branch: Branch, side: str) -> dict[str, Any]:
    pts = branch.points
    code = {name: i for i, name in enumerate(STABILITY_CLASSES)}
    sigma_next = [float(p.singular_values[np.asarray(p.null_vectors).shape[0]])
                  if p.singular_values.size > np.asarray(p.null_vectors).shape[0] else math.nan
                  for p in pts]
    end = branch.end(side)
    last = 0 if side == "down" else len(pts) - 1
    values = branch.values
    reach = (float(values.min()) if side == "down" else float(values.max())) if len(pts) \
        else math.nan
    return {f"{prefix}_values": values, f"{prefix}_wing": branch.background,
            f"{prefix}_reach": reach, f"{prefix}_folds": values[_turns(values)],
            f"{prefix}_fold_index": _turns(values), f"{prefix}_end_index": last,
            f"{prefix}_core": np.array([p.core_amplitude for p in pts]),
            f"{prefix}_sigma_next": np.array(sigma_next),
            f"{prefix}_max_abs": branch.max_abs,
            f"{prefix}_stability": np.array([code.get(s, -1) for s in branch.stability]),
            f"{prefix}_end_code": end.code if end else "running",
            f"{prefix}_end_reason": end.reason if end else "",
            f"{prefix}_end_value": float(end.value) if end else math.nan,
            f"{prefix}_zero_gap": _zero_state_gap(branch, last) if len(pts) else math.nan}


def _time_max_start(quick: bool):
    """The time-modulated orbit at its Melnikov 'max' zero, at d2 = 0.3 (it does not reach
    0.4)."""
    search = solve_traveling(case_problem("time").with_(d2=0.3), "max",
                             seed=case_orbit("free", quick), d2_step=0.1 if quick else 0.05)
    return search.orbit if search.converged else None


def compute(quick: bool, progress: Progress | None = None) -> dict[str, Any]:
    """Every leg's branch; ``progress`` counts the legs and each leg's points."""
    data: dict[str, Any] = {"paper_kappa": PAPER_KAPPA, "paper_d2": PAPER_D2, "quick": quick}
    d2_legs = D2_LEGS if not quick else ()  # the legs in d2: full runs only
    with task(progress, len(KAPPA_LEGS) + len(d2_legs), "legs") as legs:
        for name in KAPPA_LEGS:
            legs.relabel(f"leg kappa {name}")
            orbit = case_orbit(name, quick)
            with task(legs, None, "points") as points:
                branch = continue_in_parameter(orbit.problem, "kappa", PAPER_KAPPA,
                                               _options(quick), seed=orbit,
                                               progress=point_progress(points))
            data.update(_leg_fields(f"kappa_{name}", branch, "down"))
            legs.advance(1)
        for name in d2_legs:
            legs.relabel(f"leg d2 {name}")
            orbit = _time_max_start(quick) if name == "time_max" else case_orbit(name, quick)
            if orbit is None:
                data[f"d2_{name}_end_code"] = "failed"
                legs.advance(1)
                continue
            with task(legs, None, "points") as points:
                branch = continue_both_ways(orbit.problem, 0.0, D2_STOP, "d2", _options(quick),
                                            seed=orbit, progress=point_progress(points))
            data.update(_leg_fields(f"d2_{name}", branch, "up"))
            data[f"d2_{name}_down_code"] = (branch.end("down").code if branch.end("down")
                                            else "")
            legs.advance(1)
    return data


MARKERS = {"free": "o", "surf_min": "s", "surf_max": "^", "time": "D", "time_max": "v"}


def _draw_leg(ax, data: dict[str, Any], prefix: str, quantity: str, label: str, colour: str,
              logy: bool = False, marker: str = "o") -> None:
    from floquet_breathers.plotting.traveling import draw_family

    key = f"{prefix}_values"
    if key not in data or np.size(data[key]) == 0:
        return
    stability = [STABILITY_CLASSES[int(i)] if int(i) >= 0 else ""
                 for i in np.atleast_1d(data[f"{prefix}_stability"])]
    values = np.atleast_1d(data[key])
    y = np.atleast_1d(data[f"{prefix}_{quantity}"])
    code = str(data[f"{prefix}_end_code"])
    draw_family(ax, values, y, stability, label=label, end=code, logy=logy, colour=colour,
                marker=marker)
    end = float(data[f"{prefix}_end_value"])
    if math.isfinite(end) and code != "end":
        # the end point of the branch (files before the arclength legs: nearest value)
        i = int(data.get(f"{prefix}_end_index", np.argmin(np.abs(values - end))))
        ax.plot([values[i]], [y[i]], marker="X", ms=9, color=colour, mec="k", ls="none",
                zorder=4)
    for i in np.atleast_1d(data.get(f"{prefix}_fold_index", [])).astype(int):
        ax.plot([values[i]], [y[i]], marker="|", ms=12, mew=1.5, color=colour, ls="none",
                zorder=4)


def plot(data: dict[str, Any]):
    """Wing, core amplitude and the first non-null singular value along the families in
    kappa, and the core amplitude along the families in d2 (full runs only).

    The legends (families, stability classes) never sit over the data: in a quick run,
    which has no legs in d2, they fill the fourth slot instead of an empty panel; in a
    full run they form a row under the panels.
    """
    from floquet_breathers.plotting.style import (
        OKABE_ITO,
        new_figure,
        panel_letters,
        paper_style,
    )
    from floquet_breathers.plotting.traveling import stability_handles

    with_d2 = any(np.size(data.get(f"d2_{name}_values", [])) for name in D2_LEGS)
    with paper_style():
        fig = new_figure("page", 5.6)
        grid = fig.subplots(2, 2)
        wing, core, sigma = grid[0, 0], grid[0, 1], grid[1, 1] if with_d2 else grid[1, 0]
        d2_axes = grid[1, 0] if with_d2 else None
        key_axes = None if with_d2 else grid[1, 1]
        colours = dict(zip(LABELS, (OKABE_ITO["black"], OKABE_ITO["blue"],
                                    OKABE_ITO["vermillion"], OKABE_ITO["green"],
                                    OKABE_ITO["orange"]), strict=True))
        present: list[str] = []
        for name in KAPPA_LEGS:
            prefix = f"kappa_{name}"
            for ax, quantity, logy in ((wing, "wing", True), (core, "core", False),
                                       (sigma, "sigma_next", True)):
                _draw_leg(ax, data, prefix, quantity, LABELS[name], colours[name], logy,
                          MARKERS[name])
            present += [STABILITY_CLASSES[int(i)] for i in np.atleast_1d(
                data.get(f"{prefix}_stability", [])) if int(i) >= 0]
        if d2_axes is not None:
            for name in D2_LEGS:
                _draw_leg(d2_axes, data, f"d2_{name}", "core", LABELS[name], colours[name],
                          marker=MARKERS[name])
            d2_axes.axvline(float(data["paper_d2"]), color=OKABE_ITO["purple"], ls="--", lw=1)
            d2_axes.set_xlabel(r"modulation depth $\delta_2$ at $\kappa = 0.1$ (dashed: the "
                               "paper's)")
            d2_axes.set_ylabel(r"core amplitude $\max|u_n|$")
            d2_axes.set_title(r"families in $\delta_2$")
        kappa_paper = float(data["paper_kappa"])
        for ax in (wing, core, sigma):
            ax.axvline(kappa_paper, color=OKABE_ITO["purple"], ls="--", lw=1)
            ax.set_xscale("log")
            ax.set_xlim(0.8 * kappa_paper, 0.12)
            ax.set_xlabel(r"coupling $\kappa$ (dashed: the paper's)")
        wing.set_ylabel("wing / core amplitude")
        core.set_ylabel(r"core amplitude $\max|u_n|$")
        sigma.set_ylabel(r"first non-null $\sigma$ of $S_s M - I$")
        core.set_title(r"families in $\kappa$ (|: folds, X: where each stops)")
        sigma.set_title(r"$\to 0$ at a fold")
        # one legend of the families (marker and colour) and one of the classes (fill)
        families = {}
        for ax in (wing, d2_axes) if d2_axes is not None else (wing,):
            for handle, label in zip(*ax.get_legend_handles_labels(), strict=True):
                families.setdefault(label, handle)
        classes = stability_handles(present)
        if key_axes is not None:
            key_axes.axis("off")
            key_axes.add_artist(key_axes.legend(families.values(), families.keys(),
                                                loc="upper left", fontsize=7,
                                                title="families", title_fontsize=7))
            if classes:
                key_axes.add_artist(key_axes.legend(handles=classes, loc="center left",
                                                    fontsize=7, title="stability",
                                                    title_fontsize=7))
            key_axes.text(0.0, 0.12, r"the families in $\delta_2$: full run only",
                          transform=key_axes.transAxes, ha="left", va="center", fontsize=8)
            panel_letters((wing, core, sigma))
        else:
            fig.legend([*families.values(), *classes], [*families.keys(),
                       *(c.get_label() for c in classes)], loc="outside lower center",
                       ncols=3, fontsize=6.5)
            panel_letters((wing, core, d2_axes, sigma))
    return fig


SPEC = FigureSpec("ext_traveling_existence",
                  "existence map of traveling breathers: families continued in kappa towards "
                  "0.0052 and in d2, with the reason each stops", compute, plot)
