"""One module per paper figure (``compute(quick) -> data``, ``plot(data) -> Figure``) and
the claims data producer; registered in :mod:`floquet_breathers.paper.registry`."""
