"""The claims data producer (label ``claims``, file ``claims.h5``): the numbers behind the
paper's checkable statements that no figure holds.

Registered with ``reproduce`` like a figure (:data:`SPEC`): :func:`compute` gathers the
scaled parameters of Sec. 2, the stability of the breathers ``wb = n Omega`` (the n_T
list of Sec. 5.B) and of the four symmetric families at ``Omega = n wb``, their existence
up to ``n = 40`` and the phonon background (Sec. 6), the harmonic-balance truncation
(Sec. 4.C), the space-only splitting (App. C.1) and the parametric tongues (App. C.2);
:func:`plot` draws the summary figure.  The verdicts on these numbers are in
:mod:`floquet_breathers.paper.claims`.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np

from floquet_breathers.paper.datafile import strings
from floquet_breathers.paper.families import FAMILY_KEYS, FAMILY_N, WB
from floquet_breathers.paper.registry import FigureSpec
from floquet_breathers.progress import Progress, task

#: Same orbit if the states agree to this (after a time shift and u -> -u).
SAME_ORBIT_TOL = 1e-7


def _breather_row(ratio: str, family: Any, phi: float = 0.0) -> tuple[Any, Any]:
    from floquet_breathers.orbits import BreatherProblem, find_breather

    breather = find_breather(BreatherProblem.create(WB, ratio, family, "st", phi=phi))
    return breather, (breather.spectrum() if breather.converged else None)


def _same_orbit(a: Any, b: Any) -> bool:
    """True when ``b(0) = +-a(s)`` for s in {0, T/4, T/2, 3T/4} (T the common period)."""
    run = a.trajectory(n_periods=1, samples_per_period=4)
    target = np.concatenate([b.u0, b.p0])
    scale = max(1.0, float(np.max(np.abs(target))))
    for k in range(4):
        state = np.concatenate([run.u[k], run.p[k]])
        for sign in (1.0, -1.0):
            if np.max(np.abs(sign * state - target)) <= SAME_ORBIT_TOL * scale:
                return True
    return False


def family_table(n_max: int = FAMILY_N) -> dict[str, Any]:
    """Stability of the four symmetric families at ``Omega = n wb``, n = 1..n_max, and
    which of them are the same orbit (``fam_group``: equal ids = one orbit)."""
    out: dict[str, Any] = {"fam_n": np.arange(1, n_max + 1)}
    stab: dict[str, list[str]] = {k: [] for _, _, k in FAMILY_KEYS}
    max_abs: dict[str, list[float]] = {k: [] for _, _, k in FAMILY_KEYS}
    groups = np.zeros((n_max, len(FAMILY_KEYS)), dtype=np.int64)
    for i, n in enumerate(range(1, n_max + 1)):
        ratio = "1" if n == 1 else f"1/{n}"
        found = []
        for family, phi, key in FAMILY_KEYS:
            breather, spectrum = _breather_row(ratio, family, phi)
            found.append(breather if spectrum is not None else None)
            stab[key].append(spectrum.stability if spectrum is not None else "not converged")
            max_abs[key].append(spectrum.max_abs if spectrum is not None else math.nan)
        ids: list[int] = []
        for j, b in enumerate(found):
            same = next((ids[k] for k in range(j) if b is not None and found[k] is not None
                         and _same_orbit(found[k], b)), None)
            ids.append(same if same is not None else j)
        groups[i] = ids
    for _, _, key in FAMILY_KEYS:
        out[f"fam_{key}_stability"] = strings(stab[key])
        out[f"fam_{key}_max_abs"] = np.asarray(max_abs[key])
    out["fam_group"] = groups
    return out


def ratio_table(prefix: str, ns: list[int], families: tuple[str, ...]) -> dict[str, Any]:
    """``wb = n Omega`` breathers: converged, stability, max |lambda|, resolution and the
    far-site background (relative amplitude, wave number) per family."""
    out: dict[str, Any] = {f"{prefix}_n": np.asarray(ns)}
    for family in families:
        rows: dict[str, list[Any]] = {k: [] for k in ("stability", "max_abs", "tolerance",
                                                      "converged", "background", "q")}
        for n in ns:
            breather, spectrum = _breather_row(str(n), family)
            bg = breather.background()
            rows["converged"].append(int(breather.converged))
            rows["stability"].append(spectrum.stability if spectrum else "not converged")
            rows["max_abs"].append(spectrum.max_abs if spectrum else math.nan)
            rows["tolerance"].append(spectrum.tolerance if spectrum else math.nan)
            rows["background"].append(bg.relative)
            rows["q"].append(bg.q)
        out[f"{prefix}_{family}_stability"] = strings(rows.pop("stability"))
        for key, values in rows.items():
            out[f"{prefix}_{family}_{key}"] = np.asarray(values)
    return out


def lab_numbers() -> dict[str, Any]:
    """Our scaled parameters from the paper's lab values beside the quoted ones."""
    from floquet_breathers.model.lab import LabParameters, compare_with_paper, scale

    out: dict[str, Any] = {}
    rows: list[dict[str, Any]] = compare_with_paper(scale(LabParameters()))
    for row in rows:
        out[f"lab_{row['name']}"] = float(row["ours"])
        out[f"lab_{row['name']}_paper"] = float(row["paper"])
    for kappa in (0.0052, 0.052, 0.1):
        out[f"band_top_{kappa:g}"] = math.sqrt(1 + 4 * kappa)
    return out


def harmonic_balance_numbers() -> dict[str, Any]:
    """Relative distance of the harmonic-balance orbit (k_m = 15 harmonics of wb, and the
    automatic K) from the shooting orbit, Omega = 2 wb."""
    from floquet_breathers.orbits import BreatherProblem, find_breather

    problem = BreatherProblem.create(WB, "1/2")
    shot = find_breather(problem)
    scale = float(np.max(np.abs(shot.u0)))
    out: dict[str, Any] = {"hb_shooting_residual": shot.residual}
    choices: tuple[tuple[str, Any], ...] = (("15", 15), ("auto", "auto"))
    for key, harmonics in choices:
        hb = find_breather(problem, method="fourier", n_harmonics=harmonics)
        out[f"hb_{key}_difference"] = (float(np.max(np.abs(hb.u0 - shot.u0))) / scale
                                       if hb.converged else math.nan)
    return out


def band_theory_numbers() -> dict[str, Any]:
    """Space-only splitting (App. C.1, h = 2 pi/3 and h = pi) and parametric tongues
    (App. C.2: growth rate of the bare lattice kappa = 0.1, delta = 0.075)."""
    from floquet_breathers.spectral.hill import floquet_bloch_bands
    from floquet_breathers.spectral.space_modulation import (
        degenerate_matrix_elements,
        split_points,
    )

    out: dict[str, Any] = {}
    for key, h, n in (("L3", 2 * math.pi / 3, 120), ("pi", math.pi, 120)):
        points = split_points(h)
        a, b = degenerate_matrix_elements(points, n, h)
        out[f"split_{key}_points"] = points
        out[f"split_{key}_a"] = a
        out[f"split_{key}_abs_b"] = np.abs(b)
    # exact static gap in w^2 at the split points of h = 2 pi/3 against delta |b| (each side)
    delta, kappa = 0.05, 0.1
    bands = floquet_bloch_bands(out["split_L3_points"], kappa, delta, 0.0, 2 * math.pi / 3)
    w = np.sort(np.real(bands.quasi_frequencies), axis=1)
    w2 = 1 + 2 * kappa * (1 - np.cos(out["split_L3_points"]))
    gaps = []
    for row, level in zip(w, w2, strict=True):
        sq = np.sort(row[row > 0] ** 2)
        pair = np.argsort(np.abs(sq - level))[:2]
        gaps.append(abs(sq[pair[1]] - sq[pair[0]]) / 2)
    out["split_L3_exact_half_gap"] = np.asarray(gaps)
    out["split_delta"] = delta
    omegas = np.array([1.0, 1.09, 2.0, 3.0, 4.0])
    q = np.linspace(0, 2 * math.pi, 121)
    rates = [floquet_bloch_bands(q, 0.1, 0.075, float(om), 0.0).max_growth_rate
             for om in omegas]
    out["tongue_Omega"] = omegas
    out["tongue_growth"] = np.asarray(rates)
    return out


def compute(quick: bool, progress: Progress | None = None) -> dict[str, Any]:
    """Every number of :data:`floquet_breathers.paper.claims.CLAIMS` that no figure
    holds (20 to 30 s quick; full adds the breathers n = 11..40 to the far list);
    ``progress`` counts the six groups of numbers."""
    data: dict[str, Any] = {"quick_ranges": bool(quick)}
    far = list(range(30, 35)) if quick else list(range(11, 41))
    groups: list[tuple[str, Callable[[], dict[str, Any]]]] = [
        ("lab units", lab_numbers), ("symmetric families", family_table),
        ("n_T list", lambda: ratio_table("nt", list(range(1, 11)), ("in", "quad"))),
        ("far ratios", lambda: ratio_table("far", far, ("in",))),
        ("harmonic balance", harmonic_balance_numbers), ("band theory", band_theory_numbers)]
    with task(progress, len(groups), "claims") as bar:
        for name, numbers in groups:
            bar.relabel(f"claims: {name}")
            data.update(numbers())
            bar.advance(1)
    return data


def plot(data: dict[str, Any]):
    """The symmetric-family table (a), the n_T list (b) and the background (c)."""
    from floquet_breathers.paper.plots.claims import plot_claims_summary

    return plot_claims_summary(data)


SPEC = FigureSpec("claims", "numbers behind the paper's checkable statements: "
                  "symmetric families, n_T list, phonobreather background", compute, plot)


__all__ = ["SPEC", "compute", "family_table", "plot", "ratio_table"]
