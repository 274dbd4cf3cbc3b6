"""sweeps layer: many independent jobs, resumable, on a process pool or a Dask cluster.

* :class:`Job`, :func:`run_sweep` -> :class:`SweepReport` - the generic runner
  (``runner.py``, ``jobs.py``): one result file per finished job, failures recorded,
  finished jobs skipped on a rerun;
* :class:`PanoramaSpec`, :func:`run_panorama` -> :class:`Panorama` - stability of the
  breathers of many ratios ``wb/Omega = m_b/m_m`` along wb (paper
  fig_phonon_band_breathers; ``panorama.py``).
"""

from floquet_breathers.sweeps.jobs import Job, SweepError, load_dict_result
from floquet_breathers.sweeps.panorama import (
    Panorama,
    PanoramaSpec,
    panorama_branch,
    reduced_ratio,
    run_panorama,
)
from floquet_breathers.sweeps.runner import (
    DASK_HINT,
    JobOutcome,
    SweepReport,
    available_cores,
    run_sweep,
)

__all__ = [
    "DASK_HINT",
    "Job",
    "JobOutcome",
    "Panorama",
    "PanoramaSpec",
    "SweepError",
    "SweepReport",
    "available_cores",
    "load_dict_result",
    "panorama_branch",
    "reduced_ratio",
    "run_panorama",
    "run_sweep",
]
