"""The paper application: every figure and claim of the reference paper, and the report.

A package part above the library (it may import any library layer; nothing in the
library imports it) and below the command line.  Its modules, each importing only those
listed before it:

* :mod:`.datafile` - the results-folder data-file format (``<label>.h5``), a leaf;
* :mod:`.families` - the four symmetric families and the one-stable-family rule, a leaf;
* :mod:`.registry` - :class:`~.registry.FigureSpec` and the registered figures and data
  producers;
* :mod:`.plots` - the paper-specific panels (breather figures, the claims summary);
* :mod:`.figures` - one module per paper figure (by its LaTeX label), the ``ext_*``
  figures beyond the paper, and the claims data producer (``claims_data``);
* :mod:`.claims` - the paper's checkable statements and our verdicts, from the files;
* :mod:`.report` - ``index.html``, ``REPORT.md`` and ``claims.json`` from the files;
* :mod:`.reproduce` - runs the figures and the data producers, then the report.
"""
