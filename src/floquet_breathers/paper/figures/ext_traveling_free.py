"""ext_traveling_free: an unmodulated exact traveling breather (d2 = 0).

Beyond the paper: the case ``free`` of :mod:`._traveling_data` (panels and timing
are described there).
"""

from floquet_breathers.paper.figures._traveling_data import case_figure

SPEC = case_figure("ext_traveling_free", "free",
                   "Unmodulated traveling breather",
                   "an unmodulated exact traveling breather (d2 = 0)")
