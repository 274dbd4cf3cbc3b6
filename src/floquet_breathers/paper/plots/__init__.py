"""Paper-specific plotting: panels of the breather figures (:mod:`.breathers`) and the
claims summary figure (:mod:`.claims`); the generic plots are in
:mod:`floquet_breathers.plotting`."""
