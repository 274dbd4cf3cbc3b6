"""The reproduction report: complete, generated from the data files, reproducible.

The report tests read a small synthetic results folder (the ``synthetic_results``
fixture: real files written by the real writers, made-up small data, a few seconds);
one ``app``-marked test makes a whole real quick reproduction and checks every verdict.
"""

from __future__ import annotations

import json
import shutil
import struct

import numpy as np
import pytest
from synthetic_results import SYNTHETIC_LABELS

from floquet_breathers.paper.claims import AGREES, CLAIMS, DIFFERS, MISSING, VERDICTS
from floquet_breathers.paper.datafile import load_figure_data, save_figure_data, strings, text
from floquet_breathers.paper.families import FAMILY_KEYS, predicted_family
from floquet_breathers.paper.registry import FigureSpec, figure_specs
from floquet_breathers.paper.report import NOTES, write_report
from floquet_breathers.paper.reproduce import save_figure_files
from floquet_breathers.plotting.style import COLUMN_WIDTH, PAGE_WIDTH, PNG_DPI


def png_size(path) -> tuple[int, int]:
    with open(path, "rb") as handle:
        head = handle.read(24)
    assert head[:8] == b"\x89PNG\r\n\x1a\n"
    return struct.unpack(">II", head[16:24])


def test_every_registered_figure_has_a_report_note():
    assert {n.label for n in NOTES} == set(figure_specs())
    ids = {c.id for c in CLAIMS}
    assert len(ids) == len(CLAIMS)
    for note in NOTES:
        assert note.caption and set(note.claims) <= ids, note.label


def test_synthetic_report_shows_what_the_files_hold(synthetic_results):
    """Figures with a data file: their verdict (the worst of their claims), mode, version,
    parameters and files; the others, and the claims they check, not computed with the
    command to run."""
    report = json.loads((synthetic_results / "claims.json").read_text())
    assert [f["label"] for f in report["figures"]] == list(figure_specs())
    assert [c["id"] for c in report["claims"]] == [c.id for c in CLAIMS]
    present = set(SYNTHETIC_LABELS) - {"claims"}
    by_label = {f["label"]: f for f in report["figures"]}
    for label, fig in by_label.items():
        if label not in present:
            assert fig["status"] == MISSING and not fig["files"] and fig["mode"] is None
            continue
        assert fig["mode"] == "quick" and fig["version"]
        assert set(fig["files"]) == {"png", "pdf", "h5"}
        assert ("wb", "0.98") in [tuple(p) for p in fig["parameters"]]
        assert (synthetic_results / fig["files"]["pdf"]).read_bytes()[:5] == b"%PDF-"
        width, _ = png_size(synthetic_results / fig["files"]["png"])
        assert abs(width / PNG_DPI - COLUMN_WIDTH) < 0.15
    # both claims agree for the stable breather; the unstable one differs from "stable"
    assert by_label["fig_o2wb_profile"]["status"] == AGREES
    statuses = {c["id"]: c["status"] for c in by_label["fig_O_wdiv10_profile_floq"]["claims"]}
    assert statuses == {"S6A-wdiv10": DIFFERS, "S2-H": AGREES}
    assert by_label["fig_O_wdiv10_profile_floq"]["status"] == DIFFERS
    for claim in report["claims"]:
        assert claim["status"] in VERDICTS and claim["command"] and claim["paper"]
        if claim["source"] in SYNTHETIC_LABELS:
            assert claim["status"] != MISSING and claim["ours"], claim
        else:
            assert claim["status"] == MISSING and "reproduce --only" in claim["detail"]
    assert sum(report["counts"].values()) == len(CLAIMS)
    html = (synthetic_results / "index.html").read_text()
    markdown = (synthetic_results / "REPORT.md").read_text()
    for claim in CLAIMS:
        assert claim.id in html and claim.id in markdown
    for label in figure_specs():
        assert (f"{label}.png" in html) == (label in present)
        assert (f"{label}.png" in markdown) == (label in present)
    assert "claims.png" in html


def test_regenerating_from_the_same_data_files_gives_the_same_report(synthetic_results,
                                                                     tmp_path):
    copy = tmp_path / "copy"
    copy.mkdir()
    for path in synthetic_results.iterdir():
        if path.suffix in (".h5", ".png", ".pdf"):
            shutil.copy2(path, copy / path.name)
    write_report(copy, quick=True)
    for name in ("index.html", "REPORT.md", "claims.json"):
        assert (copy / name).read_bytes() == (synthetic_results / name).read_bytes(), name


def test_report_without_data_says_what_to_run(tmp_path):
    write_report(tmp_path)
    report = json.loads((tmp_path / "claims.json").read_text())
    assert all(f["status"] == MISSING for f in report["figures"])
    assert all(c["status"] == MISSING and "reproduce --only" in c["detail"]
               for c in report["claims"])
    assert report["findings"]["symmetric_families"] is None


def test_the_family_rule_is_read_from_the_claims_file(synthetic_results, tmp_path):
    """The symmetric-family finding holds for a table that follows the rule, and the
    report says NO once the predicted family of one n is made unstable."""
    report = json.loads((synthetic_results / "claims.json").read_text())
    rule = report["findings"]["symmetric_families"]
    assert rule["holds"] is True and [r["n"] for r in rule["rows"]] == [1, 2, 3, 4]
    assert "Holds for every n computed: yes" in (synthetic_results / "REPORT.md").read_text()
    data = load_figure_data(synthetic_results / "claims.h5")
    key = predicted_family(2)
    classes = text(data[f"fam_{key}_stability"])
    classes[1] = "real instability"
    data[f"fam_{key}_stability"] = strings(classes)
    save_figure_data(tmp_path / "claims.h5", "claims", data, quick=True)
    write_report(tmp_path, quick=True)
    broken = json.loads((tmp_path / "claims.json").read_text())["findings"]
    assert broken["symmetric_families"]["holds"] is False
    assert [r["rule_holds"] for r in broken["symmetric_families"]["rows"]] == [
        True, False, True, True]
    assert "Holds for every n computed: NO" in (tmp_path / "REPORT.md").read_text()


def test_claims_numbers_come_from_the_lab_values(synthetic_results):
    """Sec. 2: only d2 follows from the paper's own lab values (the claims file holds the
    real lab scaling)."""
    by_id = {c["id"]: c for c in json.loads((synthetic_results / "claims.json").read_text())[
        "claims"]}
    assert by_id["S2-d2"]["status"] == AGREES and by_id["S2-tau"]["status"] != AGREES


@pytest.mark.app
@pytest.mark.xdist_group("quick-reproduction")  # one worker makes the fixture
def test_quick_reproduction_is_complete_and_agrees(quick_reproduction):
    """The one real quick reproduction (several minutes): every figure, the claims data
    and the report; every verdict computed; the symmetric families as found."""
    tmp_path, outcomes = quick_reproduction
    assert [o.label for o in outcomes] == [*figure_specs(), "claims"]
    assert all(o.status == "made" for o in outcomes), [o for o in outcomes if o.status != "made"]
    report = json.loads((tmp_path / "claims.json").read_text())
    assert [f["label"] for f in report["figures"]] == list(figure_specs())
    for fig in report["figures"]:
        assert fig["status"] in VERDICTS and fig["status"] != MISSING, fig
        assert fig["mode"] == "quick" and fig["version"] and fig["claims"], fig["label"]
        assert set(fig["files"]) == {"png", "pdf", "h5"}
        width, _ = png_size(tmp_path / fig["files"]["png"])
        inches = width / PNG_DPI
        assert min(abs(inches - COLUMN_WIDTH), abs(inches - PAGE_WIDTH)) < 0.15, (
            fig["label"], inches)
    for claim in report["claims"]:
        assert claim["status"] in VERDICTS and claim["status"] != MISSING, claim
        assert claim["ours"], claim["id"]
    by_id = {c["id"]: c for c in report["claims"]}
    assert by_id["S2-d2"]["status"] == AGREES and by_id["S2-tau"]["status"] != AGREES
    # the band-top resonance wb + Omega = sqrt(1 + 4 kappa) at wb/Omega = 32.3
    assert "32.29" in by_id["S6B-threshold"]["ours"]
    # families found to be one orbit (time shift and u -> -u) have equal max |lambda|;
    # of the two distinct orbits at each n exactly the predicted one is stable
    data = load_figure_data(tmp_path / "claims.h5")
    keys = [k for _, _, k in FAMILY_KEYS]
    groups = np.asarray(data["fam_group"])
    for i, n in enumerate(np.asarray(data["fam_n"])):
        orbits = {keys[g] for g in groups[i]}
        assert len(orbits) == 2, n
        for j, key in enumerate(keys):
            same = keys[groups[i, j]]
            assert data[f"fam_{key}_max_abs"][i] == pytest.approx(
                data[f"fam_{same}_max_abs"][i], abs=1e-6)
        stable = [k for k in orbits if data[f"fam_{k}_stability"][i] == b"stable"]
        assert stable == [predicted_family(int(n))], (n, stable)
    assert report["findings"]["symmetric_families"]["holds"] is True


def test_quick_figures_are_tagged(tmp_path):
    from matplotlib.figure import Figure

    def plot(data):
        fig = Figure(figsize=(COLUMN_WIDTH, 2.0))
        fig.add_subplot().plot(data["x"])
        return fig

    spec = FigureSpec("fig_demo", "demo", lambda quick: {"x": np.arange(3.0)}, plot)
    path = save_figure_data(tmp_path / "fig_demo.h5", "fig_demo", {"x": np.arange(3.0)})
    save_figure_files(spec, path, tmp_path / "fig_demo.png", quick=True)
    width, height = png_size(tmp_path / "fig_demo.png")
    assert width == round(COLUMN_WIDTH * PNG_DPI) and height == round(2.0 * PNG_DPI)
    assert (tmp_path / "fig_demo.pdf").exists()
