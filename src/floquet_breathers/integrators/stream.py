"""A streamed run on disk: :class:`TrajectoryWriter`, the sink of
:func:`~floquet_breathers.integrators.integrate_stream` that writes a ``Trajectory`` file
as the run goes (:class:`floquet_breathers.io.stream.StreamWriter`).

What is kept is chosen per run: ``save`` (any of ``u``, ``p``, ``e`` - the local energies
``e_n``, ``H``, ``K``), a site range for ``u``, ``p``, ``e``, and running observables,
functions of the local energies of all sites at each sample (e.g. the participation
number ``P(t)`` and the energy centre).  ``times`` and ``E`` are always kept.  With
everything saved the file is the one :meth:`Trajectory.save` writes, and
:meth:`Trajectory.load` reads it.

The file carries a checkpoint (the full state, sample index, ``K(0)`` and the largest
``|K - K(0)|`` so far) at every :meth:`~floquet_breathers.io.stream.StreamWriter.checkpoint`,
so :meth:`TrajectoryWriter.resume` continues the run exactly where the file ends.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from floquet_breathers.integrators.api import RunState, SampleBlock, StreamSummary
from floquet_breathers.integrators.trajectory import KIND
from floquet_breathers.io.hdf5 import ResultFileError
from floquet_breathers.io.stream import Series, StreamWriter
from floquet_breathers.model.energy import local_energies
from floquet_breathers.model.params import LatticeParams

#: What ``save`` may hold.
SAVE_CHOICES = ("u", "p", "e", "H", "K")
#: Dataset of each ``save`` entry (those of :meth:`Trajectory.save`).
DATASETS = {"u": "u", "p": "p", "e": "local_energies", "H": "H", "K": "K"}

Observable = Callable[[np.ndarray], np.ndarray]


class TrajectoryWriter:
    """Sink of :func:`integrate_stream` writing a Trajectory file (module docstring).

    Parameters
    ----------
    params : LatticeParams
    path : path-like
        The file (created, or continued with :meth:`resume`).
    run : mapping
        How the run is made: ``scheme``, ``dt`` (as requested), ``t0``, ``t_final``,
        ``sample_every``; stored as ``stream_*`` attributes and checked on resume.
    save : sequence of str
        Entries of :data:`SAVE_CHOICES`.
    sites : (start, stop), optional
        Half-open site range of ``u``, ``p``, ``e`` (default: all sites).
    observables : mapping, optional
        Name -> function of the local energies ``(S, N) -> (S,)``.
    metadata : mapping, optional
        Stored as ``meta_*`` attributes (seed, initial state ...).
    buffer_bytes, checkpoint_seconds
        When to checkpoint (:class:`~floquet_breathers.io.stream.StreamWriter`).
    """

    def __init__(self, params: LatticeParams, path: str | os.PathLike[str],
                 run: Mapping[str, Any], save: Sequence[str] = SAVE_CHOICES,
                 sites: tuple[int, int] | None = None,
                 observables: Mapping[str, Observable] | None = None,
                 metadata: Mapping[str, Any] | None = None, *, resume: bool = False,
                 buffer_bytes: int = 64 * 2**20, checkpoint_seconds: float = 60.0):
        unknown = [s for s in save if s not in SAVE_CHOICES]
        if unknown:
            raise ValueError(f"save: {', '.join(unknown)} not among {', '.join(SAVE_CHOICES)}")
        self.params = params
        self.path = Path(path)
        self.save = tuple(s for s in SAVE_CHOICES if s in save)
        start, stop = sites if sites is not None else (0, params.N)
        if not 0 <= start < stop <= params.N:
            raise ValueError(f"sites {start}:{stop} must lie in 0:{params.N} with start < stop")
        self.sites = (int(start), int(stop))
        self.observables = dict(observables or {})
        self.run = {k: run[k] for k in ("scheme", "dt", "t0", "t_final", "sample_every")}
        self.metadata = dict(metadata or {})
        width = stop - start
        series = {"times": Series(), "t": Series(), "E": Series()}
        for key in self.save:
            series[DATASETS[key]] = (Series((width,), ("site",)) if key in ("u", "p", "e")
                                     else Series())
        series.update({name: Series() for name in self.observables})
        self.series = series
        options = {"buffer_bytes": buffer_bytes, "checkpoint_seconds": checkpoint_seconds}
        self.state: RunState | None = None
        self.last_time = float(run["t0"])
        if resume:
            self.writer, checkpoint = StreamWriter.resume(self.path, KIND, series, **options)
            self._check_resume(checkpoint.file_attrs)
            a = checkpoint.attrs
            self.state = RunState(int(a["sample"]), checkpoint.arrays["u"],
                                  checkpoint.arrays["p"], float(a["energy"]),
                                  float(a["k_start"]), float(a["k_deviation"]))
            self.last_time = float(a["time"])
        else:
            self.writer = StreamWriter.create(
                self.path, KIND, series, params.to_dict(), self._attrs("running"),
                sites=np.arange(start, stop), **options)

    def _attrs(self, status: str, summary: StreamSummary | None = None) -> dict[str, Any]:
        attrs: dict[str, Any] = {f"stream_{k}": v for k, v in self.run.items()}
        attrs.update({"stream_save": ",".join(self.save),
                      "stream_sites": f"{self.sites[0]}:{self.sites[1]}",
                      "stream_observables": ",".join(self.observables),
                      "run_scheme": str(self.run["scheme"]), "run_status": status})
        if summary is not None:
            attrs.update({"run_dt": summary.dt, "run_n_steps": int(summary.n_steps),
                          "run_wall_time": summary.wall_time,
                          "run_max_relative_k_error": summary.max_relative_k_error})
        else:
            done = self.state.sample if self.state is not None else 0
            attrs.update({"run_dt": float(self.run["dt"]),
                          "run_n_steps": int(done * int(self.run["sample_every"])),
                          "run_wall_time": 0.0})
        attrs.update({f"meta_{k}": v for k, v in self.metadata.items()})
        return attrs

    def _check_resume(self, attrs: Mapping[str, Any]) -> None:
        mine = self._attrs("")
        for key in ("stream_scheme", "stream_dt", "stream_t0", "stream_t_final",
                    "stream_sample_every", "stream_save", "stream_sites", "stream_observables"):
            if key not in attrs:
                raise ResultFileError(f"{self.path}: not a streamed run (no {key}); start it "
                                      "again without --resume")
            theirs = attrs[key]
            if str(theirs) != str(mine[key]) and not _same_number(theirs, mine[key]):
                flag = "--" + key[len("stream_"):].replace("_", "-")
                raise ResultFileError(
                    f"{self.path}: was run with {key[len('stream_'):]} = {theirs}, not "
                    f"{mine[key]}; resume with the same {flag} (or start a new file)")
        stored = attrs.get("parameters_json")
        if stored is not None:
            import json

            if json.loads(stored) != json.loads(json.dumps(self.params.to_dict(),
                                                           default=float)):
                raise ResultFileError(f"{self.path}: holds another lattice than the one "
                                      "given; resume with the same model flags")

    # -- the sink -----------------------------------------------------------------------------
    def write(self, block: SampleBlock, state: RunState) -> None:
        """Buffer the rows of one block; checkpoint when the buffer is full or the interval
        has passed."""
        rows: dict[str, np.ndarray] = {"times": block.times, "t": block.times,
                                       "E": block.energy_momentum}
        a, b = self.sites
        if "u" in self.save:
            rows["u"] = block.u[:, a:b]
        if "p" in self.save:
            rows["p"] = block.p[:, a:b]
        energies = None
        if "e" in self.save or self.observables:
            energies = np.asarray(local_energies(self.params, block.u, block.p, block.times))
        if "e" in self.save:
            rows["local_energies"] = energies[:, a:b]
        if "H" in self.save:
            rows["H"] = block.hamiltonian
        if "K" in self.save:
            rows["K"] = block.conserved
        for name, function in self.observables.items():
            rows[name] = np.asarray(function(energies), dtype=float)
        self.writer.append(rows)
        self.state = state
        self.last_time = float(block.times[-1])
        if self.writer.needs_checkpoint or self.writer.checkpoints == 0:
            self.checkpoint("running")  # the first one at once: resumable from the start

    def checkpoint(self, status: str, summary: StreamSummary | None = None) -> None:
        """Write what is buffered with the state after it and ``status``."""
        if self.state is None:
            return
        s = self.state
        self.writer.checkpoint(
            {"u": s.u, "p": s.p},
            {"sample": int(s.sample), "energy": float(s.energy), "k_start": float(s.k_start),
             "k_deviation": float(s.k_deviation), "time": self.last_time},
            self._attrs(status, summary))

    def finish(self, summary: StreamSummary) -> Path:
        """The last checkpoint, with the run's final status and summary."""
        self.checkpoint(summary.status, summary)
        return self.path

    def interrupted(self, why: str = "interrupted") -> None:
        """Keep everything up to the last block, with a status saying how to go on."""
        self.checkpoint(f"{why} at t = {self.last_time:.6g}; continue with --resume")

    @property
    def rows(self) -> int:
        return self.writer.rows


def _same_number(a: Any, b: Any) -> bool:
    try:
        return float(a) == float(b)
    except (TypeError, ValueError):
        return False


__all__ = ["DATASETS", "SAVE_CHOICES", "TrajectoryWriter"]
