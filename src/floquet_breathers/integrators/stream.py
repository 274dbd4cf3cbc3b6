"""A streamed run on disk: :class:`TrajectoryWriter`, the sink of
:func:`~floquet_breathers.integrators.integrate_stream` that writes a ``Trajectory`` file
as the run goes (:class:`floquet_breathers.io.stream.StreamWriter`).

What is kept is chosen per run: ``save`` (any of ``u``, ``p``, ``e`` - the local energies
``e_n``, ``H``, ``K``), a site range for ``u``, ``p``, ``e``, and running observables,
functions of the local energies of all sites at each sample (e.g. the participation
number ``P(t)`` and the energy centre).  ``times`` and ``E`` are always kept.  With
everything saved the file is the one :meth:`Trajectory.save` writes, and
:meth:`Trajectory.load` reads it.

Every :meth:`~floquet_breathers.io.stream.StreamWriter.checkpoint` commits the rows so
far and the full state (sample index, ``K(0)`` and the largest ``|K - K(0)|`` so far) to
the run's journal ``<path>.partial``, so a resumed writer (``resume=True``) continues the
run exactly where the last checkpoint ends, also after a ``kill -9``.  The file itself
is written from the journal when the run ends (:meth:`TrajectoryWriter.finish`,
:meth:`TrajectoryWriter.interrupted`).

Runs made of several phases or with accumulated results (a thermalization before a
record, a spectrum summed sample by sample) use the same writer: another ``kind`` with
``static`` arrays, ``extra_series`` on their own growing axis (:meth:`append_extra`),
file attributes (:attr:`extra_attrs`) and what the checkpoint must hold besides the
state (:attr:`state_attrs`, :attr:`state_arrays`, read back from :attr:`resumed`).
"""

from __future__ import annotations

import os
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from floquet_breathers.integrators.api import RunState, SampleBlock, StreamSummary
from floquet_breathers.integrators.lattice_model import sampled_local_energies
from floquet_breathers.integrators.trajectory import KIND
from floquet_breathers.io.hdf5 import ResultFileError
from floquet_breathers.io.stream import Checkpoint, Series, StreamWriter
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
    kind : str
        The file's kind (default a Trajectory).
    static : mapping, optional
        Arrays written once when the file is created (e.g. the initial state).
    extra_series : mapping, optional
        Series on other growing axes than ``time`` (:meth:`append_extra`).
    extra_attrs : mapping, optional
        File attributes written with every checkpoint (:attr:`extra_attrs` may change).
    """

    def __init__(self, params: LatticeParams, path: str | os.PathLike[str],
                 run: Mapping[str, Any], save: Sequence[str] = SAVE_CHOICES,
                 sites: tuple[int, int] | None = None,
                 observables: Mapping[str, Observable] | None = None,
                 metadata: Mapping[str, Any] | None = None, *, resume: bool = False,
                 buffer_bytes: int = 64 * 2**20, checkpoint_seconds: float = 60.0,
                 kind: str = KIND, static: Mapping[str, np.ndarray] | None = None,
                 extra_series: Mapping[str, Series] | None = None,
                 extra_attrs: Mapping[str, Any] | None = None):
        """Parameters beyond ten: keyword-only file settings (resume, buffer, checkpoint
        interval, kind and the extra series of other writers), each defaulted."""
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
        if params.is_chirped:  # the swept drive frequency omega(t) at every sample
            series["drive_frequency"] = Series()
        series.update(extra_series or {})
        self.series = series
        self.kind = kind
        self.extra_attrs: dict[str, Any] = dict(extra_attrs or {})
        #: checkpoint attributes and arrays besides the state (phase, accumulators ...)
        self.state_attrs: dict[str, Any] = {}
        self.state_arrays: dict[str, np.ndarray] = {}
        #: the checkpoint a resumed writer started from (None for a new file)
        self.resumed: Checkpoint | None = None
        options = {"buffer_bytes": buffer_bytes, "checkpoint_seconds": checkpoint_seconds}
        self.state: RunState | None = None
        self.last_time = float(run["t0"])
        if resume:
            self.writer, checkpoint = StreamWriter.resume(self.path, kind, series, **options)
            self.resumed = checkpoint
            self._check_resume(checkpoint.file_attrs)
            a = checkpoint.attrs
            self.state = RunState(int(a["sample"]), checkpoint.arrays["u"],
                                  checkpoint.arrays["p"], float(a["energy"]),
                                  float(a["k_start"]), float(a["k_deviation"]))
            self.last_time = float(a["time"])
        else:
            self.writer = StreamWriter.create(
                self.path, kind, series, params.to_dict(), self._attrs("running"),
                static=static, sites=np.arange(start, stop), **options)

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
        attrs.update(self.extra_attrs)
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
            energies, _ = sampled_local_energies(self.params, block.times, block.u, block.p)
        if "e" in self.save:
            assert energies is not None
            rows["local_energies"] = energies[:, a:b]
        if "H" in self.save:
            rows["H"] = block.hamiltonian
        if "K" in self.save:
            rows["K"] = block.conserved
        for name, function in self.observables.items():
            assert energies is not None
            rows[name] = np.asarray(function(energies), dtype=float)
        if self.params.is_chirped:
            rows["drive_frequency"] = self.params.drive_phase_at(block.times)[1]
        self.writer.append(rows)
        self.state = state
        self.last_time = float(block.times[-1])
        if self.writer.needs_checkpoint or self.writer.checkpoints == 0:
            self.checkpoint("running")  # the first one at once: resumable from the start

    def append_extra(self, axis: str, rows: Mapping[str, np.ndarray], state: RunState,
                     time: float) -> None:
        """Buffer rows of the ``extra_series`` of ``axis`` (another phase of the run) with
        the state after them; checkpoint as :meth:`write` does."""
        self.writer.append(rows, axis=axis)
        self.state = state
        self.last_time = float(time)
        if self.writer.needs_checkpoint or self.writer.checkpoints == 0:
            self.checkpoint("running")

    def checkpoint(self, status: str, summary: StreamSummary | None = None) -> None:
        """Write what is buffered with the state after it and ``status``."""
        if self.state is None:
            return
        s = self.state
        self.writer.checkpoint(
            {"u": s.u, "p": s.p, **self.state_arrays},
            {"sample": int(s.sample), "energy": float(s.energy), "k_start": float(s.k_start),
             "k_deviation": float(s.k_deviation), "time": self.last_time,
             **self.state_attrs},
            self._attrs(status, summary))

    def finish(self, summary: StreamSummary) -> Path:
        """The last checkpoint, with the run's final status and summary; the file is
        written and the journal removed."""
        self.checkpoint(summary.status, summary)
        return self.writer.close(final=True)

    def interrupted(self, why: str = "interrupted") -> None:
        """Keep everything up to the last block, with a status saying how to go on: the
        file is written, the journal kept for ``--resume``."""
        self.checkpoint(f"{why} at t = {self.last_time:.6g}; continue with --resume")
        self.writer.close(final=False)

    @property
    def rows(self) -> int:
        return self.writer.rows


def _same_number(a: Any, b: Any) -> bool:
    try:
        return float(a) == float(b)
    except (TypeError, ValueError):
        return False


__all__ = ["DATASETS", "SAVE_CHOICES", "TrajectoryWriter"]
