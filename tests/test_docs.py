"""The documentation builds with warnings as errors (Sphinx, numpydoc, autodoc, MyST), works
offline, lists every public name, and the README points only into the repository."""

from __future__ import annotations

import importlib
import importlib.util
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def test_docs_build_without_warnings(tmp_path):
    for module in ("sphinx", "numpydoc", "myst_parser"):
        if importlib.util.find_spec(module) is None:
            pytest.fail(f"{module} not installed: pip install -e '.[docs]'")
    out = tmp_path / "html"
    result = subprocess.run([sys.executable, "-m", "sphinx", "-W", "--keep-going", "-q", "-b",
                             "html", str(ROOT / "docs"), str(out)], capture_output=True,
                            text=True, timeout=600)
    assert result.returncode == 0, result.stderr[-4000:]
    api = (out / "api.html").read_text()
    for name in ("find_breather", "floquet_spectrum", "continue_in_frequency",
                 "floquet_bloch_bands", "thermalize", "run_panorama", "write_report"):
        assert name in api, name
    conventions = (out / "conventions.html").read_text()
    for topic in ("Krein signature", "Half-period reduction", "Lemma 1", "Hill problem",
                  "Modulation phase", "Stability classes", "Layers"):
        assert topic in conventions, topic
    for page in ("simulate", "breathers", "stability", "continuation", "bands", "thermal",
                 "sweeps", "reproduce", "traveling", "command_line", "python_api"):
        assert (out / "guide" / f"{page}.html").exists(), page
    for page in ("differences", "speed", "about"):
        assert (out / f"{page}.html").exists(), page
    gallery = (out / "gallery.html").read_text()
    assert "fig_mod_spt.png" in gallery and "Not in this build" not in gallery
    # with a quick reproduction at hand every registered figure shows; without, the page
    # says how to make them
    import os

    from floquet_breathers.paper.registry import figure_specs

    labels = list(figure_specs())
    named = os.environ.get("FLOQUET_BREATHERS_GALLERY")
    source = Path(named) if named else ROOT / "results" / "quick"
    images = re.findall(r'<img [^>]*src="_images/[^"]+\.png"', gallery)
    if all((source / f"{label}.png").exists() for label in labels):
        assert len(images) == len(labels), (len(images), len(labels))
    else:
        assert "--gallery" in gallery and 0 < len(images) < len(labels)
    # maths offline: the bundled MathJax, no script or style sheet from another host
    assert (out / "_static" / "mathjax" / "tex-chtml.js").exists()
    for page in out.rglob("*.html"):
        remote = re.findall(r'<(?:script|link)[^>]*(?:src|href)="(?:https?:)?//[^"]*"',
                            page.read_text())
        assert not remote, (page.name, remote[:2])
    assert "_static/mathjax/tex-chtml.js" in (out / "index.html").read_text()


def api_members() -> dict[str, set[str]]:
    """Module -> the names docs/api.rst documents in it: the ``:members:`` of its
    ``automodule`` entries and its ``autoclass``/``autofunction``/... entries."""
    text = (ROOT / "docs" / "api.rst").read_text()
    found: dict[str, set[str]] = {}
    for match in re.finditer(r"^\.\. automodule:: (\S+)\n((?:   .*\n)*)", text, flags=re.M):
        members = re.search(r":members:((?:.*)(?:\n {13}.*)*)", match.group(2))
        names = set(re.findall(r"\w+", members.group(1))) if members else set()
        found.setdefault(match.group(1), set()).update(names)
    for match in re.finditer(r"^\.\. auto(?:class|function|data|exception):: (\S+)\.(\w+)$",
                             text, flags=re.M):
        found.setdefault(match.group(1), set()).add(match.group(2))
    return found


def test_api_reference_lists_every_top_level_name():
    import floquet_breathers as fb

    documented = api_members()
    missing = [f"{module}.{name}" for name, module in fb._EXPORTS.items()
               if name not in documented.get(module, set())]
    assert not missing, missing
    # an alias is documented under the name it stands for; the rest (fb.load ...) here
    for name in sorted(set(fb.__all__) - set(fb._EXPORTS) - {"__version__"}):
        module, target = fb._ALIASES.get(name, ("floquet_breathers", name))
        assert target in documented.get(module, set()), f"{module}.{target}"


def test_api_reference_lists_every_name_of_every_subpackage():
    """Each name of a subpackage's ``__all__`` is documented there or in the module that
    defines it."""
    import inspect
    import pkgutil

    import floquet_breathers as fb

    documented = api_members()
    missing = []
    packages = [info.name for info in pkgutil.iter_modules(fb.__path__, "floquet_breathers.")
                if info.ispkg]
    with_all = [name for name in packages
                if hasattr(importlib.import_module(name), "__all__")]
    assert len(with_all) >= 9, with_all
    for package in with_all:
        module = importlib.import_module(package)
        for name in module.__all__:
            obj = getattr(module, name)
            home = obj.__module__ if inspect.isclass(obj) or inspect.isfunction(obj) else None
            if name not in documented.get(package, set()) | documented.get(home, set()):
                missing.append(f"{package}.{name}")
    assert not missing, missing


def test_readme_links_stay_in_the_repository():
    """Every link of the README is a file of the repository; none leaves it."""
    readme = (ROOT / "README.md").read_text()
    targets = re.findall(r"\]\(([^)]+)\)", readme)
    assert targets
    for target in targets:
        assert "://" not in target, target
        assert (ROOT / target).exists(), target
    assert len(readme.splitlines()) < 260


def test_speed_table_rows_all_come_from_benchmark_records(tmp_path):
    """docs/speed.md types no figure: its table is the rendering of the benchmarks' JSON
    records, every benchmark writes one, and every row shows where it came from."""
    sys.path.insert(0, str(ROOT / "benchmarks"))
    from rerender import stale
    from speed_table import COLUMNS, read_records, write_fragment

    page = (ROOT / "docs" / "speed.md").read_text()
    assert not [line for line in page.splitlines() if line.lstrip().startswith("|")]
    assert "```{include} _speed_table.md" in page
    records = read_records()
    names = {r["benchmark"] for r in records}
    for script in sorted((ROOT / "benchmarks").glob("bench_*.py")):
        name = script.stem.removeprefix("bench_")
        assert f'write_record("{name}"' in script.read_text(), script.name
        assert name in names, f"no record of {script.name} in benchmarks/data/speed"
    fragment = write_fragment(tmp_path / "table.md").read_text()
    rows = [line for line in fragment.splitlines()
            if line.startswith("| ") and not line.startswith(("| benchmark |", "| --- |"))]
    expected = []
    for record in records:
        for key in ("date", "commit", "machine", "rows"):
            assert record.get(key), (record["benchmark"], key)
        assert record.get("source") == "run" or "transcribed" in record["source"]
        for r in record["rows"]:
            assert tuple(r) == COLUMNS
            expected.append((record["benchmark"], r, record["commit"]))
    assert len(rows) == len(expected) > 0
    for line, (name, r, commit) in zip(rows, expected, strict=True):
        cells = [c.strip() for c in line.strip("|").split("|")]
        assert cells[0] in (f"`bench_{name}`", "same")
        assert cells[1:6] == [str(r[c]).replace("|", "/").strip() for c in COLUMNS]
        assert commit in cells[6]
    # a run's rows are what its benchmark's table_rows makes of the figures it measured
    assert not stale(), sorted(p.name for p in stale())


def code_block(page: Path, name: str) -> str:
    """The body of the ``code-block`` with ``:name: name`` in an rst page (dedented)."""
    import textwrap

    text = page.read_text()
    match = re.search(r"^\.\. code-block:: \w+\n   :name: " + re.escape(name)
                      + r"\n\n((?:   .*\n|\n)+)", text, flags=re.M)
    assert match, f"{page.name}: no code block named {name}"
    return textwrap.dedent(match.group(1))


def test_reading_results_back_example_runs(tmp_path, monkeypatch):
    """The worked example of docs/guide/results.rst: its commands, then its Python."""
    import shlex

    import matplotlib

    from floquet_breathers.cli.main import main

    matplotlib.use("Agg")
    page = ROOT / "docs" / "guide" / "results.rst"
    monkeypatch.chdir(tmp_path)
    commands = [line.removeprefix("$ ") for line in
                code_block(page, "read-back-commands").splitlines() if line.startswith("$ ")]
    assert len(commands) == 2
    for command in commands:
        argv = shlex.split(command)
        assert argv[0] == "floquet-breathers"
        assert main([*argv[1:], "--quiet"]) == 0, command
    namespace: dict = {}
    exec(compile(code_block(page, "read-back-python"), "results.rst", "exec"), namespace)
    assert namespace["ds"].max_abs.sizes == {"point": len(namespace["branch"].values)}
    # every kind fb.load knows is in the page's table
    import floquet_breathers as fb

    text = page.read_text()
    shown = {kind for kind in fb.READERS if f"``{kind}``" in text}
    assert shown | {"SweepResult", "FigureData"} == set(fb.READERS)
