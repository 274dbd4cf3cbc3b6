"""ext_traveling_surf_min: a breather surfing the modulation wave at its minimum.

Beyond the paper: the case ``surf_min`` of :mod:`._traveling_data` (panels and timing
are described there).
"""

from floquet_breathers.paper.figures._traveling_data import case_figure

SPEC = case_figure("ext_traveling_surf_min", "surf_min",
                   "Surfing at the modulation minimum",
                   "a breather surfing the modulation wave at its minimum")
