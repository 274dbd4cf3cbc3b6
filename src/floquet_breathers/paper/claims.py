"""The paper's checkable statements and our verdicts on them.

:data:`CLAIMS`: every statement, with the paper's words (short quote or paraphrase),
the data file it is checked against, the command that gives the evidence, and an
``evaluate(sources)`` returning a :class:`Finding` (verdict, our number, detail).  The
numbers no figure holds come from the claims data producer
(:mod:`floquet_breathers.paper.figures.claims_data`, ``claims.h5``); the data files are
read through :mod:`floquet_breathers.paper.datafile` only.

Verdicts: ``agrees``, ``differs``, ``ambiguous`` (the paper's statement allows two
readings or is qualitative where we find a mixed picture), ``not computed`` (its data
file is missing).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from floquet_breathers.paper.datafile import load_figure_data, text
from floquet_breathers.paper.families import FAMILY_KEYS, FAMILY_NAMES, WB, predicted_family

AGREES, DIFFERS, AMBIGUOUS, MISSING = "agrees", "differs", "ambiguous", "not computed"
VERDICTS = (AGREES, DIFFERS, AMBIGUOUS, MISSING)


# -- evaluation -----------------------------------------------------------------------------
@dataclass(frozen=True)
class Finding:
    """Our verdict on one statement: ``status`` (one of :data:`VERDICTS`), ``ours`` (our
    number in a few words) and ``detail`` (the numbers behind the verdict)."""

    status: str
    ours: str
    detail: str = ""


class Sources:
    """The data files of a reproduce folder, loaded on first use (``None`` if absent)."""

    def __init__(self, folder: str | Path):
        self.folder = Path(folder)
        self._cache: dict[str, dict[str, Any] | None] = {}

    def get(self, label: str) -> dict[str, Any] | None:
        if label not in self._cache:
            path = self.folder / f"{label}.h5"
            try:
                self._cache[label] = load_figure_data(path) if path.exists() else None
            except Exception:  # an unreadable file counts as missing
                self._cache[label] = None
        return self._cache[label]


@dataclass(frozen=True)
class Claim:
    """A checkable statement of the paper.

    Attributes
    ----------
    id : str
        Short identifier, e.g. ``"S5B-nT"``.
    section : str
        Where the paper says it.
    paper : str
        The paper's words (short quote) or a close paraphrase.
    source : str
        Label of the data file holding our numbers (a figure label or ``"claims"``).
    command : str
        The command that gives the evidence.
    evaluate : callable
        ``evaluate(data) -> Finding`` on the loaded data of ``source``.
    """

    id: str
    section: str
    paper: str
    source: str
    command: str
    evaluate: Callable[[Mapping[str, Any]], Finding]

    def check(self, sources: Sources) -> Finding:
        data = sources.get(self.source)
        if data is None:
            return Finding(MISSING, "", f"no data file {self.source}.h5: run "
                                        f"`floquet-breathers reproduce --only {self.source}`")
        try:
            return self.evaluate(data)
        except (KeyError, ValueError, IndexError) as exc:
            return Finding(MISSING, "", f"{self.source}.h5 lacks a number this check needs "
                                        f"({type(exc).__name__}: {exc}); rerun with --force")


def g(x: Any, digits: int = 4) -> str:
    return f"{float(x):.{digits}g}"


def _ratio_set(ns: np.ndarray, classes: list[str], unstable: bool) -> list[int]:
    return [int(n) for n, c in zip(ns, classes, strict=True)
            if (c != "stable") == unstable and c != "not converged"]


def _runs(values: np.ndarray, classes: list[str]) -> list[tuple[str, float, float]]:
    runs: list[tuple[str, float, float]] = []
    for v, c in zip(values, classes, strict=True):
        if runs and runs[-1][0] == c:
            runs[-1] = (c, runs[-1][1], float(v))
        else:
            runs.append((c, float(v), float(v)))
    return runs


def _runs_text(runs: list[tuple[str, float, float]]) -> str:
    return "; ".join(f"{c} {a:.4g}-{b:.4g}" if a != b else f"{c} {a:.4g}" for c, a, b in runs)


# Sec. 2 ----------------------------------------------------------------------------------
def _lab(name: str, unit: str) -> Callable[[Mapping[str, Any]], Finding]:
    def evaluate(d: Mapping[str, Any]) -> Finding:
        ours, paper = float(d[f"lab_{name}"]), float(d[f"lab_{name}_paper"])
        rel = abs(ours - paper) / abs(paper)
        status = AGREES if rel < 5e-3 else DIFFERS
        note = ""
        if name == "tau_ms":
            note = "; the quoted 4.286 ms is 1/omega_00, i.e. omega_phys without chi0"
        return Finding(status, f"{ours:.5g}{unit}",
                       f"paper {paper:g}{unit}, relative difference {rel:.2%} from the "
                       f"paper's own lab values{note}")
    return evaluate


def _band_top(d: Mapping[str, Any]) -> Finding:
    top, top1 = float(d["band_top_0.0052"]), float(d["band_top_0.1"])
    ok = abs(top - 1.010) < 5e-4 and abs(top1 - 1.183) < 5e-4
    return Finding(AGREES if ok else DIFFERS, f"{top:.4f} and {top1:.4f}",
                   "sqrt(1 + 4 kappa) for kappa = 0.0052 and 0.10")


def _band_typo(d: Mapping[str, Any]) -> Finding:
    return Finding(DIFFERS, f"[1, {float(d['band_top_0.052']):.4f}] for kappa = 0.052",
                   f"the band [1, 1.01] is that of kappa = 0.0052 "
                   f"(top {float(d['band_top_0.0052']):.4f}): a typo")


# Sec. 4 ----------------------------------------------------------------------------------
def _hb(d: Mapping[str, Any]) -> Finding:
    k15, auto = float(d["hb_15_difference"]), float(d["hb_auto_difference"])
    status = AMBIGUOUS if k15 > 1e-12 else AGREES
    return Finding(status, f"{k15:.1e} with k_m = 15",
                   f"max |u0 - u0_shooting| / max |u0| at Omega = 2 wb: {k15:.1e} with 15 "
                   f"harmonics of wb, {auto:.1e} with K chosen for truncation < 1e-13; shooting "
                   f"residual {float(d['hb_shooting_residual']):.1e}. 15 harmonics give an "
                   "excellent orbit but not one refined beyond shooting")


def _no_unit_pair(d: Mapping[str, Any]) -> Finding:
    lam = np.asarray(d["multipliers_re"]) + 1j * np.asarray(d["multipliers_im"])
    nearest = float(np.min(np.abs(lam - 1.0)))
    return Finding(AGREES if nearest > 1e-3 else DIFFERS, f"min |lambda - 1| = {nearest:.3g}",
                   "non-autonomous system, Omega = 2 wb: no multiplier at +1")


def _extended(d: Mapping[str, Any]) -> Finding:
    unit, match = float(d["unit_pair_distance"]), float(d["match_error"])
    ok = unit < 1e-6 and match < 1e-6
    return Finding(AGREES if ok else DIFFERS, f"|lambda - 1| = {unit:.1e}, others within "
                   f"{match:.1e}", "extended system (2N + 2): a double +1, the other 2N "
                   "multipliers equal to the non-autonomous ones")


# Sec. 5 ----------------------------------------------------------------------------------
def _stability_is(prefix: str, expected: str, what: str) -> Callable[[Mapping[str, Any]], Finding]:
    def evaluate(d: Mapping[str, Any]) -> Finding:
        ours = str(d[f"{prefix}stability"])
        stable = ours == "stable"
        agree = stable == (expected == "stable")
        return Finding(AGREES if agree else DIFFERS,
                       f"{ours}, max |lambda| = {float(d[f'{prefix}max_abs']):.7g}",
                       f"{what}; verdict resolution {float(d.get(f'{prefix}tolerance', 0)):.1e}")
    return evaluate


def _energy_half(d: Mapping[str, Any]) -> Finding:
    spread = float(d["H_half_spread"])
    return Finding(AGREES if spread <= 1e-9 else DIFFERS, f"{spread:.1e}",
                   f"max |H(k T_b/2) - H(0)| / |H(0)| over {int(d['n_periods'])} breather "
                   f"periods (H varies by {100 * float(d['H_range_relative']):.2g} % within "
                   "T_b); round-off, well inside the paper's 1e-9")


def _energy_period(d: Mapping[str, Any]) -> Finding:
    change = float(d["H_period_change"])
    return Finding(AGREES if change < 1e-9 else DIFFERS, f"|H(T) - H(0)|/|H| = {change:.1e}",
                   f"Omega = wb/10 over T = T_m (H varies by "
                   f"{100 * float(d['H_range_relative']):.2g} % within the period)")


def _breathing_mode(d: Mapping[str, Any]) -> Finding:
    if int(d["most_localized"]) < 0:
        return Finding(DIFFERS, "no localized eigenvector")
    lam = np.asarray(d["multipliers_re"]) + 1j * np.asarray(d["multipliers_im"])
    krein = np.asarray(d["krein"], int)
    localized = np.asarray(d["localized"], bool)
    mode = complex(float(d["mode_lambda_re"][0]), float(d["mode_lambda_im"][0]))
    side = np.sign(lam.imag) == np.sign(mode.imag)
    phonons = krein[side & ~localized & (krein != 0)]
    majority = int(np.sign(phonons.sum())) if phonons.size else 0
    sign = int(d["mode_krein"])
    ok = majority != 0 and sign == -majority
    return Finding(AGREES if ok else DIFFERS,
                   f"mode Krein {sign:+d}, phonons {majority:+d}",
                   f"isolated multiplier {mode.real:.5f}{mode.imag:+.5f}i, participation "
                   f"{float(d['mode_participation']):.2f}; {phonons.size} phonon multipliers on "
                   "the same side of the real axis")


def _wb3_text(d: Mapping[str, Any]) -> Finding:
    ours, m = str(d["alt_stability"]), float(d["alt_max_abs"])
    ok = ours == "real instability" and m - 1 < 1e-3
    return Finding(AGREES if ok else DIFFERS, f"{ours}, max |lambda| = {m:.7g}",
                   "wb = 3 Omega (the text's reading), in phase")


def _wb3_caption(d: Mapping[str, Any]) -> Finding:
    return Finding(AMBIGUOUS, f"Omega = 3 wb: {d['stability']}, max |lambda| = "
                   f"{float(d['max_abs']):.6g}",
                   f"the caption says Omega = 3 wb, the text wb = 3 Omega; the text's 'two real "
                   f"multipliers very close to +1' fits wb = 3 Omega (max |lambda| = "
                   f"{float(d['alt_max_abs']):.7g}); both are drawn side by side")


def _nt_list(d: Mapping[str, Any]) -> Finding:
    ns = np.asarray(d["nt_n"])
    in_unstable = _ratio_set(ns, text(d["nt_in_stability"]), True)
    quad_unstable = _ratio_set(ns, text(d["nt_quad_stability"]), True)
    fam_n = np.asarray(d["fam_n"])
    other = _ratio_set(fam_n[fam_n <= 10], text(d["fam_in_max_stability"])[:int(np.sum(
        fam_n <= 10))], True)
    agree = in_unstable == [3, 4, 8] or other == [3, 4, 8]
    worst = np.asarray(d["nt_in_max_abs"])
    detail = (f"wb = n Omega, in phase: unstable for n = {in_unstable} (max |lambda| - 1 = "
              + ", ".join(f"{float(worst[n - 1]) - 1:.1e}" for n in in_unstable)
              + f"), in quadrature: unstable for {quad_unstable or 'none'}; the other reading "
              f"Omega = n wb, in phase: unstable for n = {other}")
    return Finding(AGREES if agree else DIFFERS, f"unstable n = {in_unstable}", detail)


def _halved(d: Mapping[str, Any]) -> Finding:
    in_c, quad_c = text(d["nt_in_stability"])[1], text(d["nt_quad_stability"])[1]
    ok = in_c != "stable" and quad_c == "stable"
    return Finding(AGREES if ok else DIFFERS, f"in phase {in_c}, quadrature {quad_c}",
                   f"wb = 2 Omega: in phase max |lambda| = {float(d['nt_in_max_abs'][1]):.7g}")


# Sec. 6 ----------------------------------------------------------------------------------
def _existence(d: Mapping[str, Any]) -> Finding:
    ns = np.concatenate([np.asarray(d["nt_n"]), np.asarray(d["far_n"])])
    conv = np.concatenate([np.asarray(d["nt_in_converged"]), np.asarray(d["far_in_converged"])])
    missing = [int(n) for n, c in zip(ns, conv, strict=True) if not c]
    span = f"n = 1..10 and {int(np.min(d['far_n']))}..{int(np.max(d['far_n']))}"
    quick = bool(d.get("quick_ranges", False))
    status = AGREES if not missing else DIFFERS
    return Finding(status, f"{int(np.sum(conv))} of {ns.size} converged",
                   f"in-phase ST breathers wb = n Omega, {span}" +
                   (" (quick run: a subset of 1..40)" if quick else "") +
                   (f"; not converged: {missing}" if missing else ""))


def _threshold(d: Mapping[str, Any]) -> Finding:
    ratio = float(d["threshold_ratio"])
    return Finding(AGREES if abs(ratio - 32.3) < 0.05 else DIFFERS, f"{ratio:.2f}",
                   "wb / (sqrt(1 + 4 kappa) - wb): wb + Omega reaches the band top")


def _background(d: Mapping[str, Any]) -> Finding:
    ns = np.asarray(d["far_n"])
    rel = np.asarray(d["far_in_background"])
    q = np.asarray(d["far_in_q"])
    pick = [n for n in (28, 30, 31, 32, 33, 34, 36, 40) if n in ns]
    table = ", ".join(f"{n}: {float(rel[list(ns).index(n)]):.2g}" for n in pick)
    big = ns[rel > 0.05]
    first = int(big.min()) if big.size else None
    qs = q[rel > 0.05]
    ok = first is not None and 31 <= first <= 34 and np.allclose(qs, math.pi)
    return Finding(AGREES if ok else DIFFERS,
                   f"background > 5 % of the core from n = {first}",
                   f"relative far-site amplitude by n = wb/Omega: {table}; wave number "
                   f"{'pi' if ok else ', '.join(f'{x:.3f}' for x in qs)}")


def _clean_lines(d: Mapping[str, Any]) -> Finding:
    level, peak = float(d["clean_band_level"]), float(d["clean_peak"])
    ok = level < 1e-3 and abs(peak - float(d["wb"])) < float(d["Omega"]) / 4
    return Finding(AGREES if ok else DIFFERS, f"phonon-band level {level:.1e} of the peak",
                   f"N = 16 exact breather: peak at {peak:.4f} (wb = {float(d['wb']):g}); lines "
                   "only at wb + m Omega")


def _noisy(d: Mapping[str, Any]) -> Finding:
    level, end = float(d["noisy_band_level"]), float(d["noisy_core_energy_end"])
    ok = level > 10 * float(d["clean_band_level"]) and end > 0.5
    return Finding(AGREES if ok else DIFFERS,
                   f"band level {level:.1e}, core keeps {100 * end:.0f} % of the energy",
                   f"N = 160 noisy: peak at {float(d['noisy_peak']):.4f}; record "
                   f"{float(d['noisy_t_record']):.0f}")


def _page(prefix: str) -> Callable[[Mapping[str, Any]], Finding]:
    def evaluate(d: Mapping[str, Any]) -> Finding:
        claim = str(d[f"{prefix}paper_claim"])
        return _stability_is(prefix, claim, f"Page mode {prefix.rstrip('_')}-phase, wb = 10 "
                             f"Omega; bond-symmetry defect {float(d[f'{prefix}bond_defect']):.1e}"
                             )(d)
    return evaluate


# Sec. 7 ----------------------------------------------------------------------------------
def _branch(d: Mapping[str, Any], fam: str) -> tuple[np.ndarray, list[str], np.ndarray]:
    return (np.asarray(d[f"{fam}_wb"], float), text(d[f"{fam}_stability"]),
            np.asarray(d[f"{fam}_lattice_max_abs"], float))


def _equal_in(d: Mapping[str, Any]) -> Finding:
    wb, classes, _ = _branch(d, "in")
    ok = bool(classes) and all(c == "real instability" for c in classes)
    return Finding(AGREES if ok else DIFFERS, _runs_text(_runs(wb, classes)),
                   f"max |lambda| {float(np.min(d['in_max_abs'])):.4g}-"
                   f"{float(np.max(d['in_max_abs'])):.4g}; stops: {d['in_stop']}")


def _equal_quad(d: Mapping[str, Any]) -> Finding:
    wb, classes, _ = _branch(d, "quad")
    runs = _runs(wb, classes)
    ok = bool(runs) and runs[0][0] == "stable" and any(c == "oscillatory instability"
                                                       for c, _, _ in runs[1:])
    return Finding(AGREES if ok else DIFFERS, _runs_text(runs),
                   "stable up to the band, oscillatory instabilities as the internal modes "
                   "meet the phonons")


def _equal_band(d: Mapping[str, Any]) -> Finding:
    wb, _, _ = _branch(d, "quad")
    top = float(np.max(wb))
    return Finding(AGREES if top > 1.0 else DIFFERS, f"branch ends at wb = {top:.5f}",
                   f"band bottom omega0 = 1; {d['quad_stop']}")


def _doubled_in(d: Mapping[str, Any]) -> Finding:
    wb, classes, lattice = _branch(d, "in")
    runs = _runs(wb, classes)
    pattern = [c for c, _, _ in runs]
    expected = ["stable", "oscillatory instability", "stable", "real instability"]
    real = np.array([c == "real instability" for c in classes])
    lattice_too = bool(np.all(lattice[real] > 1 + 1e-8)) if real.any() else False
    ok = pattern[:4] == expected and lattice_too
    return Finding(AGREES if ok else DIFFERS, _runs_text(runs),
                   "where it is real-unstable the lattice at rest is itself parametrically "
                   f"unstable: {lattice_too}")


def _doubled_quad(d: Mapping[str, Any]) -> Finding:
    wb, classes, _ = _branch(d, "quad")
    ok = bool(classes) and all(c == "real instability" for c in classes)
    return Finding(AGREES if ok else DIFFERS, _runs_text(_runs(wb, classes)),
                   f"max |lambda| up to {float(np.max(d['quad_max_abs'])):.4g}")


def _interchange(d: Mapping[str, Any]) -> Finding:
    fam, classes = text(d["family"]), text(d["stability"])
    wb, mm = np.asarray(d["wb"], float), np.asarray(d["m_m"], int)
    one = both = none = 0
    for m in np.unique(mm):
        stable = {}
        for f in ("in", "quad"):
            sel = np.flatnonzero((mm == m) & (np.asarray(fam) == f))
            if sel.size:
                k = sel[np.argmin(np.abs(wb[sel] - WB))]
                stable[f] = classes[k] == "stable"
        if len(stable) == 2:
            count = sum(stable.values())
            one += count == 1
            both += count == 2
            none += count == 0
    total = one + both + none
    ok = 0 < one < total
    return Finding(AGREES if ok else DIFFERS, f"{one} of {total} ratios",
                   f"at wb = 0.98, wb/Omega = 10/m_m: exactly one family stable for {one}, both "
                   f"for {both}, neither for {none}")


# App. A and C -----------------------------------------------------------------------------
def _participation(d: Mapping[str, Any]) -> Finding:
    mean, target = float(d["mean_P_record"]), float(d["target"])
    ratio = mean / (2 * target)
    ok = abs(mean - target) < 0.15 * target
    return Finding(AGREES if ok else DIFFERS, f"<P> = {mean:.1f} = {ratio:.3f} N",
                   f"target N/2 = {target:g} over a record of {float(d['t_record']):g}; the "
                   "harmonic chain's exact local-energy law is not exponential, hence the "
                   "few per cent above N/2")


def _exponential(d: Mapping[str, Any]) -> Finding:
    D, p = float(d["ks_statistic"]), float(d["ks_p_value"])
    status = AGREES if p > 0.01 else (AMBIGUOUS if D < 0.05 else DIFFERS)
    return Finding(status, f"KS D = {D:.3f}, p = {p:.2g}",
                   f"{int(d['ks_samples'])} thinned samples, first bin discarded; a small "
                   "distance the test resolves when many samples are used" if p <= 0.01 else
                   f"{int(d['ks_samples'])} thinned samples, first bin discarded")


def _mode_spt(d: Mapping[str, Any]) -> Finding:
    fo, ex = float(d["band_weight_fraction"]), float(d["exact_band_weight_fraction"])
    control = float(d["control_weight_fraction"])
    ok = ex > 0.8 and fo > 2 * control
    return Finding(AGREES if ok else DIFFERS,
                   f"{100 * fo:.0f} % (first order), {100 * ex:.0f} % (exact)",
                   f"XTDFT weight within 2 bins of the bands; shifted control "
                   f"{100 * control:.0f} %; record {float(d['t_record']):g}")


def _mixing(d: Mapping[str, Any]) -> Finding:
    q = float(d["fo_exact_worst_q"])
    bins = float(d["fo_exact_worst_bins"])
    return Finding(AMBIGUOUS, f"first order off by {bins:.1f} bins near q = {q:.2f}",
                   "in our sign convention (a wave exp(i[q n - w t]) at +q, +w) the replicas "
                   "mix most there, which is not 'to the right' of the map; the paper's map "
                   "convention is not stated")


def _replicas(prefix: str, what: str) -> Callable[[Mapping[str, Any]], Finding]:
    def evaluate(d: Mapping[str, Any]) -> Finding:
        fo = float(d[f"{prefix}band_weight_fraction"])
        control = float(d[f"{prefix}control_weight_fraction"])
        ok = fo > 0.5 and fo > 2 * control
        return Finding(AGREES if ok else DIFFERS, f"{100 * fo:.0f} % on the first-order bands",
                       f"{what}: XTDFT weight within 2 bins, shifted control {100 * control:.0f}"
                       f" %, resolution {float(d[f'{prefix}resolution']):.2g}")
    return evaluate


def _timemod(d: Mapping[str, Any]) -> Finding:
    parts = [_replicas(f"p{i}_", f"Omega = {float(d[f'p{i}_Omega']):g}")(d) for i in (0, 1)]
    status = AGREES if all(p.status == AGREES for p in parts) else DIFFERS
    return Finding(status, "; ".join(f"Omega = {float(d[f'p{i}_Omega']):g}: {p.ours}"
                                     for i, p in enumerate(parts)),
                   "; ".join(p.detail for p in parts))


def _split_L3(d: Mapping[str, Any]) -> Finding:
    points = np.asarray(d["split_L3_points"])
    expected = np.array([1, 2, 4, 5]) * math.pi / 3
    ok = points.size == 4 and np.allclose(points, expected) and abs(float(d["split_L3_a"])) < 1e-12
    return Finding(AGREES if ok else DIFFERS,
                   "q = " + ", ".join(f"{x / math.pi:.4g} pi" for x in points) +
                   f", a = {float(d['split_L3_a']):.1e}", "h = 2 pi/3 on N = 120")


def _split_size(d: Mapping[str, Any]) -> Finding:
    b = np.asarray(d["split_L3_abs_b"])
    exact = np.asarray(d["split_L3_exact_half_gap"]) / float(d["split_delta"])
    ok = np.allclose(b, 0.5, atol=1e-9) and np.allclose(exact, 0.5, atol=0.1)
    return Finding(AGREES if ok else DIFFERS, f"|b| = {float(np.mean(b)):.3f}",
                   "exact static Bloch half-gap in w^2 at the split points: "
                   + ", ".join(f"{x:.3f}" for x in exact) + " delta (kappa 0.1, delta 0.05)")


def _split_pi(d: Mapping[str, Any]) -> Finding:
    points, b = np.asarray(d["split_pi_points"]), np.asarray(d["split_pi_abs_b"])
    return Finding(DIFFERS, "q = " + ", ".join(f"{x / math.pi:.3g} pi" for x in points)
                   + f", |b| = {float(np.max(b)):.3g}",
                   "the four points pair into two, where both sums of eq. bspread contribute: "
                   "the splitting of w^2 is +-delta, not +-delta/2")


def _tongues(d: Mapping[str, Any]) -> Finding:
    omegas, rates = np.asarray(d["tongue_Omega"]), np.asarray(d["tongue_growth"])
    table = ", ".join(f"Omega = {o:g}: {r:.2g}" for o, r in zip(omegas, rates, strict=True))
    stable_multiples = [o for o, r in zip(omegas, rates, strict=True)
                        if float(o).is_integer() and r == 0]
    return Finding(DIFFERS if stable_multiples else AGREES,
                   f"stable at Omega = {', '.join(f'{o:g}' for o in stable_multiples)}",
                   f"growth rates of the bare lattice (kappa 0.1, delta 0.075): {table}; the "
                   "parametric tongues sit at Omega ~ 2 w_q / n, not at multiples of w0")


def _outside_core(d: Mapping[str, Any]) -> Finding:
    mean, target = float(d["mean_P_record"]), float(d["target"])
    D, p = float(d["ks_statistic"]), float(d["ks_p_value"])
    ok = abs(mean - target) < 0.15 * target and float(d["core_energy_fraction"]) > 0.5
    return Finding(AGREES if ok else DIFFERS, f"<P> = {mean:.1f} (target {target:g})",
                   f"outside an 11-site core of N = 160; KS D = {D:.3f}, p = {p:.2g}; the core "
                   f"holds {100 * float(d['core_energy_fraction']):.0f} % of the energy")


# -- Sec. 4: exact traveling breathers (the ext_traveling_* figures) --------------------------
def _modulation_velocity(d: Mapping[str, Any]) -> Finding:
    """cos(h n - Omega t) = cos(h (n - (Omega/h) t)): the wave moves at Omega/h sites per
    unit time; a surfing breather (m_m = 0) rides it at V_b = Omega/h."""
    omega, h, v_b = float(d["Omega"]), float(d["h"]), float(d["V_b"])
    ours = omega / h
    ok = abs(h / omega - v_b) < 1e-9 * max(1.0, v_b)
    return Finding(AGREES if ok else DIFFERS, f"V_m = Omega/h = {ours:.6g} (h/Omega = "
                   f"{h / omega:.6g})", f"the surfing breather's exact velocity V_b = "
                   f"{v_b:.6g} equals Omega/h; the paper's V_m = h/Omega is its inverse")


def _resonant_lines(d: Mapping[str, Any]) -> Finding:
    fraction, coverage = float(d["line_fraction"]), float(d["line_coverage"])
    ok = fraction >= 0.99 and coverage <= 0.5
    return Finding(AGREES if ok else DIFFERS,
                   f"{100 * fraction:.2f} % of the XTDFT weight within 2 bins of the lines",
                   f"{d['setting']} breather, {float(d['xt_periods']):g} T_F; those bins cover "
                   f"{100 * coverage:.1f} % of the (q, w) plane shown; a second run with another "
                   f"scheme and step: {100 * float(d['run_line_fraction']):.2f} %")


def _breather_line_below(d: Mapping[str, Any]) -> Finding:
    w_i, bottom = float(d["omega_i"]), 1.0
    ok = w_i < bottom
    return Finding(AGREES if ok else DIFFERS, f"m_b omega_F = omega_i = {w_i:.6g} at q = 0",
                   f"below the band bottom omega_0 = {bottom:g} (soft cantilever potential)")


def _wing_at_crossing(d: Mapping[str, Any]) -> Finding:
    peak = np.asarray(d["wing_peak"], float)
    crossing = np.asarray(d["wing_nearest_crossing"], float)
    grid = float(d["wing_q_resolution"])
    if crossing.size < 2 or not np.all(np.isfinite(crossing)):
        return Finding(DIFFERS, "no line-band crossing near the wing peak",
                       f"wing peak at q = {peak[0]:.4g}, w = {peak[1]:.4g}")
    dq = abs(float(peak[0] - crossing[0]))
    ok = dq <= grid * (1 + 1e-9)
    return Finding(AGREES if ok else DIFFERS,
                   f"wing peak {dq / grid:.2f} ring wave numbers from a crossing",
                   f"far-field XTDFT peak at (q, w) = ({peak[0]:.4g}, {peak[1]:.4g}) with "
                   f"{float(d['wing_peak_relative']):.2g} of the whole field's peak intensity; "
                   "predicted crossing "
                   f"({crossing[0]:.4g}, {crossing[1]:.4g}); the crossing lines are the breather "
                   "line's continuations into neighbouring zones and the modulation replicas "
                   "(the breather line itself stays below the band near q = 0)")


def _exact_orbit(d: Mapping[str, Any]) -> Finding:
    residual, error = float(d["residual"]), float(d["shift_periodicity_error"])
    lemma = (float(d["Omega"]) * float(d["T_F"]) - float(d["h"]) * float(d["step"])) / (
        2 * math.pi)
    ok = residual < 1e-10 and error < 1e-9 and abs(lemma - round(lemma)) < 1e-9
    return Finding(AGREES if ok else DIFFERS,
                   f"{d['setting']} orbit exact to {max(residual, error):.1e}",
                   f"(Omega T_F - h s) / 2 pi = {lemma:.12g} = -m_m; {d['stability']}, "
                   f"max |lambda| = {float(d['max_abs']):.6g}")


_FAMILIES = ("free", "surf_min", "surf_max", "time")


def _traveling_existence(d: Mapping[str, Any]) -> Finding:
    paper = float(d["paper_kappa"])

    def reach(f: str) -> float:  # files before the arclength legs: the end value
        return float(d.get(f"kappa_{f}_reach", d[f"kappa_{f}_end_value"]))

    def folds(f: str) -> str:
        turns = np.atleast_1d(d.get(f"kappa_{f}_folds", []))
        return f", folds at {', '.join(f'{float(t):.4g}' for t in turns)}" if turns.size else ""

    reached = [f for f in _FAMILIES if reach(f) <= paper * (1 + 1e-9)]
    return Finding(AMBIGUOUS, f"{len(reached)} of 4 families reach kappa = {paper:g}",
                   "families followed by arclength from kappa = 0.1 reach " + "; ".join(
                       f"{f}: {reach(f):.4g}{folds(f)} (ends {d[f'kappa_{f}_end_code']})"
                       for f in _FAMILIES) + "; the paper states no existence range")


def _doubled_map(d: Mapping[str, Any]) -> Finding:
    """Sec. 7 (wb = Omega/2: in phase stable, in quadrature unstable) over the (wb, d2)
    plane of ext_stability_map."""
    in_codes = np.asarray(d["in_codes"], int)
    quad_codes = np.asarray(d["quad_codes"], int)
    quad_stable = int(np.count_nonzero(quad_codes == 0))
    rows_with_stable = int(np.count_nonzero(np.any(in_codes == 0, axis=1)))
    agreement = float(d.get("onset_agreement", -1.0))
    ok = quad_stable == 0 and rows_with_stable == in_codes.shape[0]
    window = ("; the in-phase oscillatory window opens at the located Krein collision, "
              f"continued in d2 to within {agreement:.1e} of the rows' own events"
              if agreement >= 0 else "")
    return Finding(AGREES if ok else DIFFERS,
                   f"quadrature stable at {quad_stable} of {quad_codes.size} grid points; "
                   f"in phase stable somewhere in {rows_with_stable} of {in_codes.shape[0]} "
                   "rows",
                   "in quadrature real-unstable over the whole (wb, d2) grid; in phase stable "
                   "at low wb in every row, with an oscillatory window and real instability "
                   "near the band" + window)


def _response_breather(d: Mapping[str, Any]) -> Finding:
    """ext_damped_response: the breather H lives inside the uniform bistable range."""
    owner, types = np.asarray(d["branch"], int), text(d["event_type"])
    e_owner = np.asarray(d["event_branch"], int)
    values = np.asarray(d["drive_frequency"], float)
    folds = sorted(float(v) for v, t, b in zip(d["event_value"], types, e_owner,
                                               strict=True) if t == "fold" and b == 0)
    breather = values[owner == 1]
    if len(folds) != 2 or breather.size == 0:
        return Finding(DIFFERS, f"{len(folds)} folds of the uniform response, "
                       f"{breather.size} breather points")
    ok = folds[0] - 0.02 < breather.min() and breather.max() < folds[1] + 0.02
    return Finding(AGREES if ok else DIFFERS,
                   f"breather H on omega_d {breather.min():.4f} .. {breather.max():.4f}, "
                   f"folds at {folds[0]:.4f} and {folds[1]:.4f}",
                   "no paper statement: the breather's high site exists only where the "
                   "single oscillator is bistable (within 0.02 of the folds)")


def _parametric_outside(d: Mapping[str, Any]) -> Finding:
    """ext_parametric_existence: P,0,0 attracts only outside the zero state's tongue."""
    om, gam, codes = (np.asarray(d[k], float) for k in ("Omega", "gamma", "codes"))
    tg, lo, hi = (np.asarray(d[k], float) for k in ("tongue_gamma", "tongue_Omega_lo",
                                                    "tongue_Omega_hi"))
    inside = []
    for i, j in zip(*np.nonzero(codes == 2), strict=True):
        if gam[i] < float(d["gamma_threshold"]):  # below the tip: the tongue's edges
            inside.append(np.interp(gam[i], tg, lo) < om[j] < np.interp(gam[i], tg, hi))
    n_attr = int(np.count_nonzero(codes == 2))
    ok = n_attr > 0 and not any(inside)
    return Finding(AGREES if ok else DIFFERS,
                   f"{n_attr} attractors, {sum(inside)} of them inside the tongue",
                   "no paper statement: inside the zero state's tongue the rest sites of "
                   "P,0,0 are unstable, so an attractor lies outside it")


def _chirp_hysteresis(d: Mapping[str, Any]) -> Finding:
    """ext_chirp_experiment: the jumps of an up-and-down chirp enclose the bistable range."""
    up, down = float(d["jump_up"]), float(d["jump_down"])
    low, high = float(d["fold_low"]), float(d["fold_high"])
    ok = down < low < high < up and up - high < 0.1 and low - down < 0.1
    return Finding(AGREES if ok else DIFFERS,
                   f"jumps at {down:.4f} (down) and {up:.4f} (up), folds {low:.4f}, "
                   f"{high:.4f}",
                   "no paper statement: a finite sweep rate delays each jump past the fold "
                   "where its branch ends (within 0.1)")


REPRO = "floquet-breathers reproduce --only"
EXAMPLE = "python examples/paper_breathers.py"

#: Every checkable statement, in the paper's order.
CLAIMS: tuple[Claim, ...] = (
    Claim("S2-tau", "Sec. 2", "time unit tau = 4.286 ms", "claims", "floquet-breathers params",
          _lab("tau_ms", " ms")),
    Claim("S2-sigma", "Sec. 2", "length unit sigma = 1.423 mm", "claims",
          "floquet-breathers params", _lab("sigma_mm", " mm")),
    Claim("S2-d0", "Sec. 2", "scaled distance d0 = 2.1087", "claims", "floquet-breathers params",
          _lab("d0bar", "")),
    Claim("S2-kappa", "Sec. 2", "kappa = 0.0051632", "claims", "floquet-breathers params",
          _lab("kappa", "")),
    Claim("S2-d1", "Sec. 2", "delta_1 = 0.10665", "claims", "floquet-breathers params",
          _lab("d1", "")),
    Claim("S2-d2", "Sec. 2", "delta_2 = 0.6996", "claims", "floquet-breathers params",
          _lab("d2", "")),
    Claim("S2-delta", "Sec. 2", "delta = delta_2 delta_1 = 0.07461", "claims",
          "floquet-breathers params", _lab("delta", "")),
    Claim("S3-band", "Sec. 3", "phonon band [1, 1.010] for kappa = 0.0052 and [1, 1.183] for "
          "kappa = 0.10", "claims", "floquet-breathers params", _band_top),
    Claim("S5-typo", "Sec. 5", "'the unmodulated phonon band for kappa = 0.052 is in [1, 1.01]'",
          "claims", "floquet-breathers params", _band_typo),
    Claim("S3-initial", "Sec. 3, fig_initial", "replicas of the band appear, shifted and "
          "displaced in frequency", "fig_initial", f"{REPRO} fig_initial",
          _replicas("", "Omega = 0.02, h = 0.5")),
    Claim("S3-timemod", "Sec. 3, fig_timemod", "time modulation alone: bands "
          "w = -m Omega + w_q (eq. phonon_timemod)", "fig_timemod", f"{REPRO} fig_timemod",
          _timemod),
    Claim("S3-modspt", "Sec. 3, fig_mod_spt", "theoretical and numerical dispersion show 'a very "
          "good agreement'", "fig_mod_spt", f"{REPRO} fig_mod_spt", _mode_spt),
    Claim("S3-mixing", "Sec. 3, fig_mod_spt", "'there is an area to the right where the "
          "harmonics are very close and become mixed'", "fig_mod_spt", f"{REPRO} fig_mod_spt",
          _mixing),
    Claim("S4C-km", "Sec. 4.C", "'k_m = 15 provides excellent results'; the precision 'can be "
          "refined further' in frequency space", "claims", f"{REPRO} claims", _hb),
    Claim("S4D-plus1", "Sec. 4.D", "the double +1 multiplier does not appear for the "
          "non-autonomous system (Omega = 2 wb)", "fig_floquetextended",
          f"{REPRO} fig_floquetextended", _no_unit_pair),
    Claim("S4E-extended", "Sec. 4.E", "the extended autonomous system has the same multipliers "
          "plus a double +1", "fig_floquetextended", f"{REPRO} fig_floquetextended", _extended),
    Claim("S4A-Vm", "Sec. 4.A", "the modulation phase h n - Omega t has 'velocity V_m = "
          "h/Omega'", "ext_traveling_surf_min", f"{REPRO} ext_traveling_surf_min",
          _modulation_velocity),
    Claim("S4A-lines", "Sec. 4.A", "an exact moving breather is made of resonant harmonics on "
          "the lines w = q V_b + m w_F", "ext_traveling_free", f"{REPRO} ext_traveling_free",
          _resonant_lines),
    Claim("S4A-below", "Sec. 4.A", "'for a soft potential ... the breather line will be below "
          "the phonon band, and close to its minimum at q = 0'", "ext_traveling_free",
          f"{REPRO} ext_traveling_free", _breather_line_below),
    Claim("S4A-wing", "Sec. 4.A", "where a resonant line 'intersects the phonon band, the "
          "intersection phonon will be excited leading to a wing'", "ext_traveling_free",
          f"{REPRO} ext_traveling_free", _wing_at_crossing),
    Claim("S4B-lemma1-surf-min", "Sec. 4.B, Lemma 1", "an exact breather in the space-time "
          "modulated lattice needs Omega = h V_b + m_m w_F (surfing at the modulation minimum)",
          "ext_traveling_surf_min", f"{REPRO} ext_traveling_surf_min", _exact_orbit),
    Claim("S4B-lemma1-surf-max", "Sec. 4.B, Lemma 1", "the same, surfing at the modulation "
          "maximum", "ext_traveling_surf_max", f"{REPRO} ext_traveling_surf_max", _exact_orbit),
    Claim("S4B-lemma2", "Sec. 4.B, Lemma 2", "time modulation only: a moving breather needs "
          "commensurate w_i and Omega", "ext_traveling_timemod",
          f"{REPRO} ext_traveling_timemod", _exact_orbit),
    Claim("S4-existence", "Secs. 4, 6", "the theory of exact moving breathers is applied to "
          "the modulated cantilever lattice; 'will be numerically studied ... in a forthcoming "
          "article'", "ext_traveling_existence", f"{REPRO} ext_traveling_existence",
          _traveling_existence),
    Claim("S5A-stable", "Sec. 5.A, fig_o2wb_profile", "Omega = 2 wb: 'the stable breather'",
          "fig_o2wb_profile", f"{REPRO} fig_o2wb_profile",
          _stability_is("", "stable", "in phase, wb = 0.98, N = 16")),
    Claim("S5A-energy", "Sec. 5.A", "no net gain or loss of energy every T_b/2 'with a relative "
          "precision of 1e-9 after 100 breather periods'", "fig_o2wb_profile",
          f"{REPRO} fig_o2wb_profile", _energy_half),
    Claim("S2-H", "Sec. 2", "H is conserved at the times where breather and modulation both "
          "repeat (commensurate wb/Omega)", "fig_O_wdiv10_profile_floq",
          f"{REPRO} fig_O_wdiv10_profile_floq", _energy_period),
    Claim("S5A-breathing", "Sec. 5.A, fig_floquetextended", "an isolated eigenvalue with a "
          "localized eigenvector (breathing mode) has the Krein signature opposite to the "
          "phonons'", "fig_floquetextended", f"{REPRO} fig_floquetextended", _breathing_mode),
    Claim("S5B-wb3", "Sec. 5.B", "wb = 3 Omega: 'slightly unstable with two real multipliers "
          "very close to +1'", "fig_wb3Ofloq_spec", f"{REPRO} fig_wb3Ofloq_spec", _wb3_text),
    Claim("S5B-caption", "Sec. 5.B, fig_wb3Ofloq_spec", "caption: 'Floquet eigenvalues for a "
          "breather with Omega = 3 wb'", "fig_wb3Ofloq_spec", f"{REPRO} fig_wb3Ofloq_spec",
          _wb3_caption),
    Claim("S5B-nT", "Sec. 5.B", "wb = n_T Omega, n_T = 1..10: 'for n_T = 3, 4, 8, breathers are "
          "unstable, while the rest are stable'", "claims", f"{EXAMPLE} --group wb-n-omega",
          _nt_list),
    Claim("S6A-exist", "Sec. 6.A", "exact ST breathers obtained for n_T = 1, 2, ..., 40 "
          "(wb = n_T Omega)", "claims", f"{EXAMPLE} --group wb-n-omega", _existence),
    Claim("S6A-wdiv10", "Sec. 6.A, fig_O_wdiv10_profile_floq", "Omega = wb/10: the multipliers "
          "show 'its stability'", "fig_O_wdiv10_profile_floq",
          f"{REPRO} fig_O_wdiv10_profile_floq",
          _stability_is("", "stable", "in phase, T = T_m")),
    Claim("S6A-clean", "Sec. 6.A, fig_O_wdiv20_fft", "N = 16 at zero temperature: lines at wb "
          "and wb +- Omega, 'no phonons appear'", "fig_O_wdiv20_fft",
          f"{REPRO} fig_O_wdiv20_fft", _clean_lines),
    Claim("S6A-noisy", "Sec. 6.A, fig_O_wdiv20_fft", "N = 160 with noise: 'the breather "
          "survives, and the phonon band becomes apparent' with replicas +- Omega",
          "fig_O_wdiv20_fft", f"{REPRO} fig_O_wdiv20_fft", _noisy),
    Claim("S6B-threshold", "Sec. 6.B", "wb + Omega reaches the band top at 'wb/Omega ~ 32.3'",
          "fig_phonobreather", f"{REPRO} fig_phonobreather", _threshold),
    Claim("S6B-background", "Sec. 6.B, fig_phonobreather", "past the threshold (caption: "
          "Omega < wb/33) a q = pi background of 'smaller but comparable amplitude' appears",
          "claims", f"{EXAMPLE} --group wb-n-omega", _background),
    Claim("S6C-page-in", "Sec. 6.C, fig_bothPage_prof_floq", "the in-phase Page mode is "
          "unstable (wb = 10 Omega)", "fig_bothPage_prof_floq",
          f"{REPRO} fig_bothPage_prof_floq", _page("in_")),
    Claim("S6C-page-anti", "Sec. 6.C, fig_bothPage_prof_floq", "the anti-phase Page mode is "
          "stable", "fig_bothPage_prof_floq", f"{REPRO} fig_bothPage_prof_floq", _page("anti_")),
    Claim("S7-interchange", "Sec. 7, fig_phonon_band_breathers", "'often, but by no means "
          "always, there is an interchange of stability between the in-phase and the "
          "in-quadrature breathers'", "fig_phonon_band_breathers",
          f"{REPRO} fig_phonon_band_breathers", _interchange),
    Claim("S7-equal-in", "Sec. 7, fig_floquetbr_evolution", "wb = Omega in phase: unstable, "
          "unstable multipliers on the positive real line", "fig_floquetbr_evolution",
          f"{REPRO} fig_floquetbr_evolution", _equal_in),
    Claim("S7-equal-quad", "Sec. 7, fig_floquetbr_evolution", "wb = Omega in quadrature: stable, "
          "oscillatory instabilities once the internal modes traverse the phonon bands",
          "fig_floquetbr_evolution", f"{REPRO} fig_floquetbr_evolution", _equal_quad),
    Claim("S7-equal-band", "Sec. 7, fig_floquetbr_evolution", "'the breather can be continued "
          "inside the phonon band'", "fig_floquetbr_evolution",
          "floquet-breathers continue --ratio 1 --family quad --wb-start 0.98 --wb-stop 1.03",
          _equal_band),
    Claim("S7-doubled-in", "Sec. 7, fig_doubled_br_evolution", "wb = Omega/2 in phase: stable, "
          "oscillatory while crossing the phonon band, stable again, then unstable at +1 where "
          "the system itself is unstable", "fig_doubled_br_evolution",
          f"{REPRO} fig_doubled_br_evolution", _doubled_in),
    Claim("S7-doubled-quad", "Sec. 7, fig_doubled_br_evolution", "wb = Omega/2 in quadrature: "
          "'unstable for all frequencies, with unstable multipliers in the positive real line'",
          "fig_doubled_br_evolution", f"{REPRO} fig_doubled_br_evolution", _doubled_quad),
    Claim("S7-doubled-map", "Sec. 7", "wb = Omega/2: the in-phase breather is stable, the "
          "in-quadrature one unstable", "ext_stability_map", f"{REPRO} ext_stability_map",
          _doubled_map),
    Claim("S7-halved", "Sec. 7", "wb = 2 Omega: 'the in-quadrature breather is again stable, "
          "and the in-phase ones are unstable'", "claims", f"{EXAMPLE} --group sec7", _halved),
    Claim("A-P", "App. A, fig_thermalspace", "at equilibrium P = N/2, 'a few particles above or "
          "below'", "fig_thermalspace", f"{REPRO} fig_thermalspace", _participation),
    Claim("A-exp", "App. A, fig_thermalspace", "local energies follow exp(-e/mu)/mu (first bin "
          "discarded)", "fig_thermalspace", f"{REPRO} fig_thermalspace", _exponential),
    Claim("A-noisy", "App. A, fig_thermalbreather", "outside a breather core the same "
          "equilibrium properties hold (P ~ (N - 11)/2)", "fig_thermalbreather",
          f"{REPRO} fig_thermalbreather", _outside_core),
    Claim("C1-split", "App. C.1", "h = 2 pi/3: a = 0 and the bands split at q = pi/3, 2 pi/3, "
          "4 pi/3, 5 pi/3", "claims", "floquet-breathers bands --kappa 0.1 --delta 0.05 --h 2pi/3",
          _split_L3),
    Claim("C1-size", "App. C.1", "|b| ~ 0.5 there: the degeneracy is raised by 'order delta/2'",
          "claims", "floquet-breathers bands --kappa 0.1 --delta 0.05 --h 2pi/3", _split_size),
    Claim("C1-pi", "App. C.1", "for h = pi the four split points 'degenerate to a single value'",
          "claims", "floquet-breathers bands --kappa 0.1 --delta 0.05 --h pi", _split_pi),
    Claim("C2-multiples", "App. C.2", "'frequencies multiples of w0 lead to the divergence of "
          "the system'", "claims", "floquet-breathers bands --kappa 0.1 --delta 0.075 --Omega 3",
          _tongues),
    Claim("D-response", "beyond the paper (damped)", "a breather of the damped driven lattice "
          "(one site high, the others low) exists between the folds of the uniform response",
          "ext_damped_response", f"{REPRO} ext_damped_response", _response_breather),
    Claim("D-parametric", "beyond the paper (damped)", "the parametrically sustained breather "
          "P,0,0 attracts only outside the zero state's damped tongue",
          "ext_parametric_existence", f"{REPRO} ext_parametric_existence", _parametric_outside),
    Claim("D-chirp", "beyond the paper (damped)", "an up-and-down chirp jumps past the folds "
          "of the response curve (the hysteresis loop encloses the bistable range)",
          "ext_chirp_experiment", f"{REPRO} ext_chirp_experiment", _chirp_hysteresis),
)


def check_claims(folder: str | Path) -> list[tuple[Claim, Finding]]:
    """Every claim with its finding from the data files in ``folder``."""
    sources = Sources(folder)
    return [(claim, claim.check(sources)) for claim in CLAIMS]


# -- our finding: one stable symmetric family -------------------------------------------------
def family_rule(data: Mapping[str, Any]) -> dict[str, Any]:
    """Rows of the symmetric-family table and whether the rule holds for each n."""
    ns = np.asarray(data["fam_n"], int)
    groups = np.asarray(data["fam_group"], int)
    keys = [k for _, _, k in FAMILY_KEYS]
    rows = []
    holds = True
    for i, n in enumerate(ns):
        cells: dict[str, dict[str, Any]] = {}
        for j, key in enumerate(keys):
            cells[key] = {"stability": text(data[f"fam_{key}_stability"])[i],
                          "max_abs": float(data[f"fam_{key}_max_abs"][i]),
                          "orbit": keys[int(groups[i, j])]}
        distinct = sorted({str(c["orbit"]) for c in cells.values()})
        stable = [k for k in distinct if cells[k]["stability"] == "stable"]
        predicted = predicted_family(int(n))
        ok = len(distinct) == 2 and len(stable) == 1 and cells[predicted]["stability"] == "stable"
        holds &= ok
        rows.append({"n": int(n), "families": cells, "distinct_orbits": distinct,
                     "stable_orbits": stable, "predicted": predicted, "rule_holds": ok})
    return {"rows": rows, "holds": bool(holds),
            "rule": "Omega = n wb: of the two distinct symmetric orbits exactly one is stable - "
                    "in quadrature for odd n, in phase (modulation maximum at t = 0) for "
                    "n = 2 mod 4, in phase at the modulation minimum for n = 0 mod 4",
            "command": f"{EXAMPLE} --group families"}


__all__ = ["AGREES", "AMBIGUOUS", "CLAIMS", "DIFFERS", "FAMILY_NAMES", "MISSING", "VERDICTS",
           "Claim", "Finding", "Sources", "check_claims", "family_rule", "predicted_family"]
