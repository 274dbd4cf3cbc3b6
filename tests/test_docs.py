"""The documentation builds with warnings as errors (Sphinx, numpydoc, autodoc, MyST), works
offline, lists every public name, and the README points only into the repository."""

from __future__ import annotations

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
    # maths offline: the bundled MathJax, no script or style sheet from another host
    assert (out / "_static" / "mathjax" / "tex-chtml.js").exists()
    for page in out.rglob("*.html"):
        remote = re.findall(r'<(?:script|link)[^>]*(?:src|href)="(?:https?:)?//[^"]*"',
                            page.read_text())
        assert not remote, (page.name, remote[:2])
    assert "_static/mathjax/tex-chtml.js" in (out / "index.html").read_text()


def api_members() -> dict[str, set[str]]:
    """Module -> the names its ``automodule`` entries in docs/api.rst document."""
    text = (ROOT / "docs" / "api.rst").read_text()
    found: dict[str, set[str]] = {}
    for match in re.finditer(r"^\.\. automodule:: (\S+)\n((?:   .*\n)*)", text, flags=re.M):
        members = re.search(r":members:((?:.*)(?:\n {13}.*)*)", match.group(2))
        names = set(re.findall(r"\w+", members.group(1))) if members else set()
        found.setdefault(match.group(1), set()).update(names)
    return found


def test_api_reference_lists_every_top_level_name():
    import floquet_breathers as fb

    documented = api_members()
    missing = [f"{module}.{name}" for name, module in fb._EXPORTS.items()
               if name not in documented.get(module, set())]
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
