"""ext_traveling_surf_max: a breather surfing the modulation wave at its maximum.

Beyond the paper: the case ``surf_max`` of :mod:`._traveling_data` (panels and timing
are described there).
"""

from floquet_breathers.paper.figures._traveling_data import case_figure

SPEC = case_figure("ext_traveling_surf_max", "surf_max",
                   "Surfing at the modulation maximum",
                   "a breather surfing the modulation wave at its maximum")
