"""Sphinx configuration of the floquet-breathers documentation.

Build: ``bash scripts/build-docs.sh`` (warnings are errors; nothing is fetched from the
network: the maths is rendered by the MathJax copy of the ``sphinx-mathjax-offline``
package, copied into the HTML).  Pages are reStructuredText or Markdown (MyST).

The gallery page is written here from the figure registry.  It shows the PNGs of a
quick reproduction when a results folder exists (``results/quick``, what
``bash scripts/reproduce.sh`` writes, or the folder named by the environment variable
``FLOQUET_BREATHERS_GALLERY``): they are copied to ``docs/_gallery/`` (not committed).
Without one it shows the small committed set in ``docs/figures/`` and says once how to
make the rest.

The speed table (``_speed_table.md``, included by ``speed.md``, not committed) is
rendered here from the benchmarks' committed JSON records by
``benchmarks/speed_table.py``.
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

extensions = ["sphinx.ext.autodoc", "sphinx.ext.mathjax", "numpydoc", "myst_parser",
              "sphinx-mathjax-offline"]
# The bundled MathJax 3 (sphinx-mathjax-offline), never a CDN: the site works offline.
mathjax_path = "mathjax/tex-chtml.js"
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
autodoc_member_order = "bysource"
autodoc_typehints = "none"
default_role = "code"
exclude_patterns = ["_build", "figures/README.md", "_gallery", "_speed_table.md"]
html_theme = "alabaster"
# No links off the site in the footer.
html_show_sphinx = False
html_theme_options = {"show_powered_by": False}
html_static_path: list[str] = []
suppress_warnings = ["ref.python"]


def gallery_source() -> Path | None:
    """The results folder whose PNGs make the gallery, or None when there is none."""
    import os

    named = os.environ.get("FLOQUET_BREATHERS_GALLERY")
    folder = Path(named) if named else HERE.parent / "results" / "quick"
    return folder if folder.is_dir() and any(folder.glob("*.png")) else None


def write_gallery() -> None:
    """gallery.rst: every registered figure with the report's caption and its PNG."""
    import shutil

    from floquet_breathers.paper.registry import figure_specs
    from floquet_breathers.paper.report import NOTE_BY_LABEL

    source = gallery_source()
    copies = HERE / "_gallery"
    lines = ["Gallery", "=======", "",
             "The figures ``floquet-breathers reproduce --quick`` makes, with the paper's "
             "captions in our words.  The reproduction report (``index.html`` in the output "
             "folder) gives each figure's parameters, run lengths and verdict against the "
             "paper; see :doc:`guide/reproduce`.", ""]
    if source is None:
        lines += ["This build shows only the few figures kept in ``docs/figures``.  For "
                  "all of them run ``bash scripts/build-docs.sh --gallery`` (a quick "
                  "reproduction into ``results/quick`` first, about 15 minutes on 2 "
                  "cores, then this site with its figures).", ""]
    else:
        copies.mkdir(exist_ok=True)
        lines += [f"Figures of the quick reproduction in ``{source.name}/``.", ""]
    for label, spec in figure_specs().items():
        note = NOTE_BY_LABEL.get(label)
        caption = (note.caption if note else spec.title).replace("|", "\\|")
        lines += [label, "-" * len(label), "", caption, ""]
        made = source / f"{label}.png" if source is not None else None
        if made is not None and made.exists():
            shutil.copyfile(made, copies / f"{label}.png")
            lines += [f".. image:: _gallery/{label}.png", "   :width: 90%", ""]
        elif (HERE / "figures" / f"{label}.png").exists():
            lines += [f".. image:: figures/{label}.png", "   :width: 90%", ""]
    text = "\n".join(lines)
    target = HERE / "gallery.rst"
    if not target.exists() or target.read_text() != text:
        target.write_text(text)


def write_speed_table() -> None:
    """_speed_table.md (included by speed.md): the rows of the benchmarks' JSON records."""
    sys.path.insert(0, str(HERE.parent / "benchmarks"))
    from speed_table import write_fragment

    write_fragment(HERE / "_speed_table.md")


write_gallery()
write_speed_table()
