"""Sphinx configuration of the floquet-breathers documentation.

Build: ``bash scripts/build-docs.sh`` (warnings are errors).  The gallery page is
written here from the figure registry: it shows ``docs/figures/<label>.png`` where such
a file exists (a small set is committed; ``bash scripts/build-docs.sh --gallery`` copies
a fresh quick reproduction there first).
"""

from __future__ import annotations

import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "src"))

from floquet_breathers import __version__  # noqa: E402

project = "floquet-breathers"
author = "The floquet-breathers developers"
copyright = "The floquet-breathers developers"
release = __version__
version = __version__

extensions = ["sphinx.ext.autodoc", "sphinx.ext.mathjax", "numpydoc"]
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
autodoc_member_order = "bysource"
autodoc_typehints = "none"
default_role = "code"
exclude_patterns = ["_build", "figures/README.md"]
html_theme = "alabaster"
html_static_path: list[str] = []
suppress_warnings = ["ref.python"]


def write_gallery() -> None:
    """gallery.rst: every registered figure with the report's caption."""
    from floquet_breathers.paper.registry import figure_specs
    from floquet_breathers.paper.report import NOTE_BY_LABEL

    lines = ["Gallery", "=======", "",
             "The figures ``floquet-breathers reproduce --quick`` makes, with the paper's "
             "captions in our words.  The reproduction report (``index.html`` in the output "
             "folder) gives each figure's parameters, run lengths and verdict against the "
             "paper; see :doc:`guide/reproduce`.", ""]
    for label, spec in figure_specs().items():
        note = NOTE_BY_LABEL.get(label)
        caption = (note.caption if note else spec.title).replace("|", "\\|")
        lines += [label, "-" * len(label), "", caption, ""]
        image = HERE / "figures" / f"{label}.png"
        if image.exists():
            lines += [f".. image:: figures/{label}.png", "   :width: 90%", ""]
        else:
            lines += ["(Not in this build: ``bash scripts/build-docs.sh --gallery`` adds it.)",
                      ""]
    text = "\n".join(lines)
    target = HERE / "gallery.rst"
    if not target.exists() or target.read_text() != text:
        target.write_text(text)


write_gallery()
