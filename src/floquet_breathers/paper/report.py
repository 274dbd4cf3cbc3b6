"""The reproduction report: ``index.html``, ``REPORT.md`` and ``claims.json`` of a
``reproduce`` folder, generated from its data files only.

For every registered figure: the paper's caption in our words, the parameters and run
lengths read from its data file, quick or full mode, the code version the file carries,
our verdict against the paper (the worst verdict of the figure's claims, with their
numbers) and links to the PNG, PDF and data file.  Then the table of every claim of
:data:`floquet_breathers.paper.claims.CLAIMS` and our finding on the symmetric
families.  Nothing depends on the time of writing: the same data files give the same
report.
"""

from __future__ import annotations

import html
import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from floquet_breathers.io import write_json_atomic
from floquet_breathers.io.atomic import atomic_path
from floquet_breathers.paper.claims import (
    AGREES,
    AMBIGUOUS,
    CLAIMS,
    DIFFERS,
    MISSING,
    Claim,
    Finding,
    Sources,
    family_rule,
)
from floquet_breathers.paper.datafile import file_attributes, recorded_mode, recorded_version
from floquet_breathers.paper.families import FAMILY_NAMES
from floquet_breathers.paper.registry import figure_specs

#: Order of severity of the verdicts (a figure shows its worst claim).
SEVERITY = {AGREES: 0, AMBIGUOUS: 1, DIFFERS: 2, MISSING: 3}


@dataclass(frozen=True)
class FigureNote:
    """What the report says about one figure.

    ``caption`` is the paper's caption in our words; ``claims`` the ids of the claims the
    figure checks; ``parameters`` and ``runs`` map a label to a key of the data file
    (parameters of the model; run lengths and resolutions).
    """

    label: str
    caption: str
    claims: tuple[str, ...]
    parameters: tuple[tuple[str, str], ...] = ()
    runs: tuple[tuple[str, str], ...] = ()


_BREATHER = (("kappa", "kappa"), ("delta_1", "d1"), ("delta_2", "d2"), ("wb", "wb"),
             ("Omega", "Omega"), ("wb/Omega", "ratio"), ("N", "N"))

NOTES: tuple[FigureNote, ...] = (
    FigureNote("fig_initial", "Energy density e_n(t) (top) and the XTDFT contour map of u_n(t) "
               "(bottom) of the linear lattice after thermalization from random positions in "
               "[-0.5, 0.5]; the first-order replicas w = -m Omega + w(q + m h) on top.",
               ("S3-initial",),
               (("kappa", "kappa"), ("delta", "delta"), ("Omega", "Omega"), ("h", "h"),
                ("N", "N")),
               (("t_therm", "t_therm"), ("t_record", "t_record"), ("resolution", "resolution"))),
    FigureNote("fig_timemod", "XTDFT of the thermalized linear lattice with time modulation only "
               "(h = 0), Omega = 0.1 (a) and 0.01 (b): replicas of the band shifted by m Omega.",
               ("S3-timemod",), (("kappa", "kappa"), ("delta", "delta"), ("N", "N")),
               (("t_therm", "t_therm"), ("t_record", "t_record"),
                ("resolution", "p0_resolution"))),
    FigureNote("fig_mod_spt", "XTDFT with space-time modulation and the theoretical bands: "
               "first-order replicas (dashed) and the exact Floquet-Bloch bands (solid).",
               ("S3-modspt", "S3-mixing"),
               (("kappa", "kappa"), ("delta", "delta"), ("Omega", "Omega"), ("h", "h"),
                ("N", "N")),
               (("t_therm", "t_therm"), ("t_record", "t_record"), ("resolution", "resolution"))),
    FigureNote("fig_phononL3", "Space modulation only, h = 2 pi/3 (Omega = 0): numerical bands "
               "from the XTDFT with the exact static Bloch bands (a), and theory (b): exact bands "
               "and first-order degenerate perturbation theory, which opens gaps at q = pi/3, "
               "2 pi/3, 4 pi/3, 5 pi/3.", ("C1-split", "C1-size"),
               (("kappa", "kappa"), ("delta", "delta"), ("N", "N")),
               (("t_therm", "t_therm"), ("t_record", "t_record"), ("resolution", "resolution"))),
    FigureNote("fig_thermalspace", "Path to equilibrium P(t) from random velocities (a) and the "
               "local-energy distribution against exp(-e/mu)/mu (b), space modulation "
               "h = 2 pi/3.", ("A-P", "A-exp"), (("target P = N/2", "target"),),
               (("t_therm", "t_therm"), ("t_record", "t_record"), ("seed", "seed"))),
    FigureNote("fig_thermalbreather", "The same outside the 11-site core of a breather "
               "(wb = 0.98, Omega = wb/20) embedded in a noisy lattice of N = 160.",
               ("A-noisy",), (("Omega", "Omega"), ("target P = (N - 11)/2", "target")),
               (("t_therm", "t_therm"), ("t_record", "t_record"), ("seed", "seed"))),
    FigureNote("fig_o2wb_profile", "The breather Omega = 2 wb in phase: profile u_n(0) (a), the "
               "centre and its neighbours over one breather period (b), and H(t), which repeats "
               "every T_b/2 (c).", ("S5A-stable", "S5A-energy"), _BREATHER,
               (("breather periods checked", "n_periods"), ("steps per T", "n_steps"))),
    FigureNote("fig_floquetextended", "Floquet multipliers of the breather Omega = 2 wb: "
               "non-autonomous system (a), extended autonomous system (b, the same plus a "
               "double +1), and the eigenvector of the isolated multiplier, a breathing mode "
               "(c).", ("S4D-plus1", "S4E-extended", "S5A-breathing"), _BREATHER,
               (("steps per T", "n_steps"),)),
    FigureNote("fig_wb3Ofloq_spec", "Floquet multipliers of the in-phase breather for both "
               "readings of the paper, Omega = 3 wb (caption; a) and wb = 3 Omega (text; b), "
               "and the site-summed spectra of each embedded in a noisy N = 160 lattice (c, d).",
               ("S5B-wb3", "S5B-caption"), _BREATHER,
               (("noisy t_record", "noisy_t_record"), ("resolution", "resolution"),
                ("resolution (wb = 3 Omega)", "alt_resolution"))),
    FigureNote("fig_O_wdiv10_profile_floq", "The breather Omega = wb/10: profile (a), "
               "Krein-coloured multipliers over T = T_m (b), and the coordinates with the AC "
               "current over one modulation period (c).", ("S6A-wdiv10", "S2-H"), _BREATHER,
               (("steps per T", "n_steps"),)),
    FigureNote("fig_O_wdiv20_fft", "The breather Omega = wb/20: XTDFT of the exact orbit on "
               "N = 16 (a) and of the breather in a noisy N = 160 lattice (b), and their "
               "site-summed spectra (c).", ("S6A-clean", "S6A-noisy"), _BREATHER,
               (("clean periods", "clean_periods"), ("noisy t_therm", "noisy_t_therm"),
                ("noisy t_record", "noisy_t_record"), ("resolution", "noisy_resolution"))),
    FigureNote("fig_phonobreather", "A phonobreather wb/Omega = 35, past the band-top "
               "resonance: profile with its q = pi background and the multipliers (a), and the "
               "spectra where wb + Omega merges with the band top (b).",
               ("S6B-threshold", "S6B-background"), _BREATHER,
               (("clean t_record", "clean_t_record"), ("noisy t_record", "noisy_t_record"),
                ("resolution", "resolution"))),
    FigureNote("fig_bothPage_prof_floq", "Page modes at wb = 10 Omega: in phase (a, "
               "bond-symmetric) and anti-phase (b, bond-antisymmetric), each with its "
               "multipliers.", ("S6C-page-in", "S6C-page-anti"),
               (("wb", "in_wb"), ("Omega", "in_Omega"), ("N", "in_N")), ()),
    FigureNote("fig_phonon_band_breathers", "Stability panorama of ST breathers, "
               "wb/Omega = 10/m_m, m_m = 2..30, in phase (a) and in quadrature (b), continued "
               "in wb; every breather is a marker at (Omega, wb) shaped and coloured by its "
               "stability class, over the phonon band and its replicas m Omega +- w_q.",
               ("S7-interchange",), (("kappa", "kappa"), ("N", "N"), ("m_b", "m_b")), ()),
    FigureNote("fig_floquetbr_evolution", "Equal-period breathers wb = Omega: |lambda_i| (top) "
               "and arg lambda_i (bottom) along wb, in phase (a, c) and in quadrature (b, d), "
               "Krein-coloured, with the stability class of every point.",
               ("S7-equal-in", "S7-equal-quad", "S7-equal-band"),
               (("kappa", "kappa"), ("N", "N"), ("wb/Omega", "ratio")), ()),
    FigureNote("fig_doubled_br_evolution", "Period-doubled breathers wb = Omega/2: the same as "
               "fig_floquetbr_evolution; shaded where the lattice at rest is itself "
               "parametrically unstable.", ("S7-doubled-in", "S7-doubled-quad"),
               (("kappa", "kappa"), ("N", "N"), ("wb/Omega", "ratio")), ()),
)
_TRAVELING = (("kappa", "kappa"), ("d2", "d2"), ("h", "h"), ("Omega", "Omega"),
              ("s", "step"), ("m_b", "m_b"), ("m_m", "m_m"), ("T_F", "T_F"), ("N", "N"))
_TRAVELING_RUNS = (("XTDFT record (T_F)", "xt_periods"), ("w resolution", "w_resolution"))

#: Figures beyond the paper: exact traveling breathers (Sec. 4 theory, our numerics).
TRAVELING_NOTES: tuple[FigureNote, ...] = (
    FigureNote("ext_traveling_free", "Beyond the paper: an exact traveling breather of the "
               "unmodulated lattice (s = 1, m_b = 9): energy density in the lab and co-moving "
               "frames, Floquet multipliers of S_s M, and the XTDFT of a long run with the "
               "resonant lines w = q V_b + m w_F, the bands and the predicted wing.",
               ("S4A-lines", "S4A-below", "S4A-wing"), _TRAVELING, _TRAVELING_RUNS),
    FigureNote("ext_traveling_surf_min", "Beyond the paper: the breather riding the "
               "modulation wave (m_m = 0, V_b = Omega/h) at its minimum.",
               ("S4B-lemma1-surf-min", "S4A-Vm"), _TRAVELING, _TRAVELING_RUNS),
    FigureNote("ext_traveling_surf_max", "Beyond the paper: the breather riding the "
               "modulation wave at its maximum (unstable).", ("S4B-lemma1-surf-max",),
               _TRAVELING, _TRAVELING_RUNS),
    FigureNote("ext_traveling_timemod", "Beyond the paper: a traveling breather with time "
               "modulation only (h = 0, Omega = 2 w_i), placed at a zero of the Melnikov "
               "function.", ("S4B-lemma2",), _TRAVELING, _TRAVELING_RUNS),
    FigureNote("ext_traveling_existence", "Beyond the paper: how far each traveling family "
               "continues in kappa (towards the paper's 0.0052) and in d2, followed by "
               "pseudo-arclength round its folds, before it delocalizes, vanishes or Newton "
               "fails; amplitude, wing and max |lambda| along the way, folds marked.",
               ("S4-existence",), (("paper kappa", "paper_kappa"),)),
)
#: Figures beyond the paper: continuation with located events.
CONTINUATION_NOTES: tuple[FigureNote, ...] = (
    FigureNote("ext_stability_map", "Beyond the paper: stability of the single-site breather "
               "at wb/Omega = 1/2 in the (wb, d2) plane, in phase (a) and in quadrature (b): "
               "every grid point by its class, the located events of neighbouring rows "
               "joined, and the in-phase onset of the oscillatory instability continued in "
               "d2 (dashed).", ("S7-doubled-map",),
               (("kappa", "kappa"), ("d0", "d0"), ("wb/Omega", "ratio"), ("N", "N")),
               (("step in wb", "step"), ("events (in phase)", "in_events"),
                ("events (quadrature)", "quad_events"))),
)
#: Figures beyond the paper: damped driven lattices.
DAMPED_NOTES: tuple[FigureNote, ...] = (
    FigureNote("ext_damped_response", "Beyond the paper: the frequency response of a damped "
               "driven hard lattice (V = u^2/2 + u^4/4, uniform drive A cos(omega_d t)): the "
               "uniform response round both folds of its S-shaped curve and the breather H "
               "(centre site on the high branch, the others low) inside the bistable range; "
               "attractors solid, unstable dashed, folds and branch points (+1) marked.",
               ("D-response",),
               (("N", "N"), ("kappa", "kappa"), ("gamma", "gamma"), ("A", "A")),
               (("arclength step", "step"),)),
    FigureNote("ext_parametric_existence", "Beyond the paper: a grid of attempts at the "
               "parametrically sustained period-doubled breather P,0,0 (wb/Omega = 1/2, no "
               "additive drive) in the (Omega, gamma) plane, each an attractor, unstable or "
               "none (no seed, no convergence or not localized), with the edge of the zero "
               "state's first damped Hill tongue at the lattice's depth (a grid, not a "
               "continued bifurcation curve).", ("D-parametric",),
               (("N", "N"), ("kappa", "kappa"), ("delta", "delta"), ("wb/Omega", "ratio")),
               (("tongue threshold gamma_c", "gamma_threshold"),)),
    FigureNote("ext_chirp_experiment", "Beyond the paper: an up-and-down chirped drive "
               "(simulate --chirp START:END:RATE --sweep return) on the damped driven hard "
               "lattice started at rest: drive frequency and mean energy above, local energy "
               "against site and time below; the single oscillator's folds as horizontal "
               "lines and the frequencies of the energy jumps marked.", ("D-chirp",),
               (("N", "N"), ("kappa", "kappa"), ("gamma", "gamma"), ("A", "A")),
               (("sweep rate", "rate"), ("dt", "dt"), ("upper fold", "fold_high"),
                ("lower fold", "fold_low"), ("jump up at", "jump_up"),
                ("jump down at", "jump_down"))),
)
NOTES = NOTES + TRAVELING_NOTES + CONTINUATION_NOTES + DAMPED_NOTES
NOTE_BY_LABEL = {note.label: note for note in NOTES}
CLAIM_BY_ID = {claim.id: claim for claim in CLAIMS}


# -- reading the data files -------------------------------------------------------------------
def _value(data: Mapping[str, Any], key: str) -> str | None:
    if key not in data:
        return None
    value = data[key]
    if isinstance(value, np.ndarray):
        if value.size != 1:
            return None
        value = value.reshape(-1)[0]
    if isinstance(value, bytes):
        value = value.decode()
    if isinstance(value, bool | np.bool_):
        return str(bool(value))
    if isinstance(value, int | np.integer):
        return str(int(value))
    if isinstance(value, float | np.floating):
        return f"{float(value):.6g}" if math.isfinite(float(value)) else str(float(value))
    return str(value)


def _pairs(data: Mapping[str, Any] | None, keys: tuple[tuple[str, str], ...]
           ) -> list[tuple[str, str]]:
    if data is None:
        return []
    return [(name, v) for name, key in keys if (v := _value(data, key)) is not None]


def display_width(path: Path, dpi: int = 300, zoom: float = 1.3) -> int | None:
    """CSS pixels to show a PNG at its physical size (96 px per inch) times ``zoom``."""
    try:
        with open(path, "rb") as handle:
            head = handle.read(24)
    except OSError:
        return None
    if head[:8] != b"\x89PNG\r\n\x1a\n":
        return None
    width = int.from_bytes(head[16:20], "big")
    return round(width / dpi * 96 * zoom)


def worst(statuses: list[str]) -> str:
    return max(statuses, key=lambda s: SEVERITY.get(s, 3)) if statuses else MISSING


def build_report(folder: str | Path, quick: bool | None = None) -> dict[str, Any]:
    """Everything the report shows, as one JSON-able dict (also written as claims.json).

    ``quick`` is the mode of the run that wrote the folder, used for data files that do
    not record their own mode.
    """
    folder = Path(folder)
    sources = Sources(folder)
    findings: dict[str, tuple[Claim, Finding]] = {c.id: (c, c.check(sources)) for c in CLAIMS}
    fallback = None if quick is None else ("quick" if quick else "full")
    figures: list[dict[str, Any]] = []
    for label, spec in figure_specs().items():
        note = NOTE_BY_LABEL.get(label, FigureNote(label, spec.title, ()))
        data_path = folder / f"{label}.h5"
        attrs = file_attributes(data_path) if data_path.exists() else {}
        data = sources.get(label)
        checks = [findings[cid] for cid in note.claims]
        status = worst([f.status for _, f in checks]) if data is not None else MISSING
        figures.append({
            "label": label, "title": spec.title, "caption": note.caption,
            "mode": recorded_mode(attrs) or (fallback if data is not None else None),
            "version": recorded_version(attrs) if attrs else None,
            "created": attrs.get("created"),
            "parameters": _pairs(data, note.parameters), "runs": _pairs(data, note.runs),
            "status": status,
            "claims": [{"id": c.id, "paper": c.paper, "status": f.status, "ours": f.ours,
                        "detail": f.detail} for c, f in checks],
            "files": {kind: f"{label}.{kind}" for kind in ("png", "pdf", "h5")
                      if (folder / f"{label}.{kind}").exists()},
            "width": display_width(folder / f"{label}.png"),
        })
    claims = [{"id": c.id, "section": c.section, "paper": c.paper, "status": f.status,
               "ours": f.ours, "detail": f.detail, "command": c.command, "source": c.source}
              for c, f in findings.values()]
    claims_data = sources.get("claims")
    rule = family_rule(claims_data) if claims_data is not None else None
    attrs = file_attributes(folder / "claims.h5")
    counts = {v: sum(1 for c in claims if c["status"] == v)
              for v in (AGREES, DIFFERS, AMBIGUOUS, MISSING)}
    versions = sorted({str(f["version"]) for f in figures if f["version"]})
    return {"title": "Reproduction of 'Floquet breathers in a modulated nonlinear lattice'",
            "versions": versions,
            "claims_mode": recorded_mode(attrs) or (fallback if claims_data else None),
            "counts": counts, "figures": figures, "claims": claims,
            "findings": {"symmetric_families": rule},
            "files": {k: f"claims.{k}" for k in ("png", "pdf", "h5")
                      if (folder / f"claims.{k}").exists()},
            "claims_width": display_width(folder / "claims.png")}


# -- writers ----------------------------------------------------------------------------------
def _md_cell(value: Any) -> str:
    return str(value).replace("|", "\\|").replace("\n", " ")


def render_markdown(report: Mapping[str, Any]) -> str:
    """REPORT.md."""
    out = [f"# {report['title']}", "",
           "Generated by `floquet-breathers reproduce` from the data files in this folder "
           "(regenerate it with the same command; nothing here is written by hand).", "",
           "Code version of the data files: " + (", ".join(report["versions"]) or "unknown"),
           "", "Claims: " + ", ".join(f"{n} {k}" for k, n in report["counts"].items()), "",
           "## Figures", ""]
    for fig in report["figures"]:
        out += [f"### {fig['label']}: {fig['status']}", "", fig["caption"], ""]
        if fig["files"]:
            out.append(" | ".join(f"[{k.upper()}]({v})" for k, v in fig["files"].items()))
            out.append("")
            if "png" in fig["files"]:
                out += [f"![{fig['label']}]({fig['files']['png']})", ""]
        out.append(f"- mode: {fig['mode'] or 'not computed'}; code version: "
                   f"{fig['version'] or '-'}")
        if fig["parameters"]:
            out.append("- parameters: " + ", ".join(f"{k} = {v}" for k, v in fig["parameters"]))
        if fig["runs"]:
            out.append("- runs: " + ", ".join(f"{k} = {v}" for k, v in fig["runs"]))
        for c in fig["claims"]:
            out.append(f"- **{c['status']}** ({c['id']}) paper: {c['paper']}; ours: {c['ours']}."
                       f" {c['detail']}")
        out.append("")
    out += ["## Claims", "", "| id | where | the paper | ours | verdict | evidence |",
            "| --- | --- | --- | --- | --- | --- |"]
    for c in report["claims"]:
        ours = c["ours"] + (f" ({c['detail']})" if c["detail"] else "")
        out.append(f"| {c['id']} | {_md_cell(c['section'])} | {_md_cell(c['paper'])} | "
                   f"{_md_cell(ours)} | {c['status']} | `{_md_cell(c['command'])}` |")
    out += ["", "## Our finding: one stable symmetric family for Omega = n wb", ""]
    rule = report["findings"]["symmetric_families"]
    if rule is None:
        out.append("Not computed: run `floquet-breathers reproduce --only claims`.")
    else:
        out += [rule["rule"] + f". Holds for every n computed: {'yes' if rule['holds'] else 'NO'}"
                f" (evidence: `{rule['command']}`).", "",
                "| n | " + " | ".join(FAMILY_NAMES[k] for k in FAMILY_NAMES) +
                " | stable orbit | predicted |",
                "| --- " * (len(FAMILY_NAMES) + 3) + "|"]
        for row in rule["rows"]:
            cells = [_family_cell(row["families"][k], k) for k in FAMILY_NAMES]
            out.append(f"| {row['n']} | " + " | ".join(cells) +
                       f" | {', '.join(row['stable_orbits']) or 'none'} | {row['predicted']}"
                       f"{'' if row['rule_holds'] else ' (rule fails)'} |")
    out.append("")
    return "\n".join(out)


def _family_cell(cell: Mapping[str, Any], key: str) -> str:
    text = f"{cell['stability']} ({cell['max_abs']:.6f})"
    return text if cell["orbit"] == key else f"{text} = {cell['orbit']}"


_CSS = """
body { font-family: sans-serif; max-width: 75em; margin: 1em auto; padding: 0 1em;
       color: #111; line-height: 1.4; }
h1 { font-size: 1.5em; } h2 { margin-top: 2em; border-bottom: 1px solid #ccc; }
table { border-collapse: collapse; margin: 0.5em 0; font-size: 0.9em; }
td, th { border: 1px solid #ccc; padding: 0.25em 0.5em; vertical-align: top; text-align: left; }
.agrees { background: #d8f0e4; } .differs { background: #f9dcc9; }
.ambiguous { background: #fdf3c4; } .not-computed { background: #e6e6e6; }
.figure { border: 1px solid #ddd; padding: 0.5em 1em; margin: 1em 0; }
.figure img { max-width: 100%; height: auto; border: 1px solid #eee; }
.badge { padding: 0.1em 0.5em; border-radius: 0.3em; font-weight: bold; }
code { background: #f4f4f4; padding: 0 0.2em; }
"""


def _badge(status: str) -> str:
    return f"<span class='badge {status.replace(' ', '-')}'>{html.escape(status)}</span>"


def render_html(report: Mapping[str, Any]) -> str:
    """index.html: self-contained (no scripts, no remote resources), relative links."""
    e = html.escape
    parts = ["<!DOCTYPE html>", "<html lang='en'><head><meta charset='utf-8'>",
             f"<title>{e(report['title'])}</title><style>{_CSS}</style></head><body>",
             f"<h1>{e(report['title'])}</h1>",
             "<p>Generated by <code>floquet-breathers reproduce</code> from the data files in "
             "this folder; the same data files give the same page.</p>",
             f"<p>Code version of the data files: {e(', '.join(report['versions']) or 'unknown')}"
             "</p>", "<p>Claims: " + ", ".join(f"{_badge(k)} {n}" for k, n in
                                               report["counts"].items()) + "</p>",
             "<p><a href='#claims'>Claims table</a> | <a href='#families'>Symmetric families</a>"
             " | <a href='REPORT.md'>REPORT.md</a> | <a href='claims.json'>claims.json</a></p>",
             "<h2 id='figures'>Figures</h2>", "<ul>"]
    parts += [f"<li><a href='#{f['label']}'>{e(f['label'])}</a> {_badge(f['status'])}</li>"
              for f in report["figures"]]
    parts.append("</ul>")
    for fig in report["figures"]:
        parts.append(f"<div class='figure' id='{fig['label']}'><h3>{e(fig['label'])} "
                     f"{_badge(fig['status'])}</h3><p>{e(fig['caption'])}</p>")
        files = fig["files"]
        if "png" in files:
            width = f" width='{fig['width']}'" if fig.get("width") else ""
            parts.append(f"<p><a href='{files['png']}'><img src='{files['png']}'{width} "
                         f"alt='{e(fig['label'])}'></a></p>")
        if files:
            parts.append("<p>" + " | ".join(f"<a href='{v}'>{k.upper()}</a>"
                                            for k, v in files.items()) + "</p>")
        rows = [("mode", fig["mode"] or "not computed"), ("code version", fig["version"] or "-")]
        rows += [("parameters", ", ".join(f"{k} = {v}" for k, v in fig["parameters"]))] \
            if fig["parameters"] else []
        rows += [("runs", ", ".join(f"{k} = {v}" for k, v in fig["runs"]))] if fig["runs"] else []
        parts.append("<table>" + "".join(f"<tr><th>{e(k)}</th><td>{e(str(v))}</td></tr>"
                                         for k, v in rows) + "</table>")
        if fig["claims"]:
            parts.append("<table><tr><th>claim</th><th>the paper</th><th>ours</th>"
                         "<th>verdict</th></tr>")
            for c in fig["claims"]:
                parts.append(f"<tr class='{c['status'].replace(' ', '-')}'><td>{e(c['id'])}</td>"
                             f"<td>{e(c['paper'])}</td><td>{e(c['ours'])}<br><small>"
                             f"{e(c['detail'])}</small></td><td>{e(c['status'])}</td></tr>")
            parts.append("</table>")
        parts.append("</div>")
    parts += ["<h2 id='claims'>Claims</h2>",
              "<table><tr><th>id</th><th>where</th><th>the paper</th><th>ours</th>"
              "<th>verdict</th><th>evidence</th></tr>"]
    for c in report["claims"]:
        parts.append(f"<tr class='{c['status'].replace(' ', '-')}'><td>{e(c['id'])}</td>"
                     f"<td>{e(c['section'])}</td><td>{e(c['paper'])}</td><td>{e(c['ours'])}"
                     f"<br><small>{e(c['detail'])}</small></td><td>{e(c['status'])}</td>"
                     f"<td><code>{e(c['command'])}</code></td></tr>")
    parts.append("</table>")
    parts.append("<h2 id='families'>Our finding: one stable symmetric family for "
                 "&Omega; = n &omega;<sub>b</sub></h2>")
    rule = report["findings"]["symmetric_families"]
    if rule is None:
        parts.append("<p>Not computed: run <code>floquet-breathers reproduce --only claims"
                     "</code>.</p>")
    else:
        files = report["files"]
        if "png" in files:
            width = f" width='{report['claims_width']}'" if report.get("claims_width") else ""
            parts.append(f"<p><img src='{files['png']}'{width} alt='claims summary'></p>")
        parts.append(f"<p>{e(rule['rule'])}. Holds for every n computed: "
                     f"<b>{'yes' if rule['holds'] else 'NO'}</b> (evidence: "
                     f"<code>{e(rule['command'])}</code>).</p>")
        parts.append("<table><tr><th>n</th>" + "".join(f"<th>{e(v)}</th>"
                                                        for v in FAMILY_NAMES.values()) +
                     "<th>stable orbit</th><th>predicted</th></tr>")
        for row in rule["rows"]:
            cls = "agrees" if row["rule_holds"] else "differs"
            cells = "".join(f"<td>{e(_family_cell(row['families'][k], k))}</td>"
                            for k in FAMILY_NAMES)
            parts.append(f"<tr class='{cls}'><td>{row['n']}</td>{cells}<td>"
                         f"{e(', '.join(row['stable_orbits']) or 'none')}</td><td>"
                         f"{e(row['predicted'])}</td></tr>")
        parts.append("</table>")
        if files:
            parts.append("<p>" + " | ".join(f"<a href='{v}'>claims {k.upper()}</a>"
                                            for k, v in files.items()) + "</p>")
    parts.append("</body></html>")
    return "\n".join(parts) + "\n"


def _write_text(path: Path, text: str) -> None:
    with atomic_path(path) as tmp:
        Path(tmp).write_text(text, encoding="utf-8")


def write_report(folder: str | Path, quick: bool | None = None) -> dict[str, Path]:
    """Write ``index.html``, ``REPORT.md`` and ``claims.json`` into ``folder``."""
    folder = Path(folder)
    report = build_report(folder, quick)
    paths = {"html": folder / "index.html", "markdown": folder / "REPORT.md",
             "json": folder / "claims.json"}
    write_json_atomic(paths["json"], report)
    _write_text(paths["markdown"], render_markdown(report))
    _write_text(paths["html"], render_html(report))
    return paths


__all__ = ["NOTES", "FigureNote", "build_report", "render_html", "render_markdown",
           "write_report"]
