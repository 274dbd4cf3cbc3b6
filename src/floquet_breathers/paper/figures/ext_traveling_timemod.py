"""ext_traveling_timemod: a traveling breather with time-only modulation, Omega = 2 omega_i.

Beyond the paper: the case ``time`` of :mod:`._traveling_data` (panels and timing
are described there).
"""

from floquet_breathers.paper.figures._traveling_data import case_figure

SPEC = case_figure("ext_traveling_timemod", "time",
                   "Time-only modulation, Omega = 2 omega_i",
                   "a traveling breather with time-only modulation, Omega = 2 omega_i")
