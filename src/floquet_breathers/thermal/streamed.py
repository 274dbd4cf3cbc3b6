"""A thermal run streamed to its file as it goes: bounded memory, checkpoints, resume.

:class:`StreamedThermalRun` holds the two sinks of :func:`~floquet_breathers.thermal.run.
run_phases`: the thermalization path P(t) (series on the ``therm_time`` axis) and the
record (``times``, what ``save`` keeps of ``u``, ``p``, ``e``, ``H``, ``K``, a site range,
the running observables ``P`` and ``P_outside`` of the record and any others), written to
a ``ThermalRun`` file by :class:`~floquet_breathers.integrators.stream.TrajectoryWriter`.
With ``u`` and ``p`` of every site kept, :meth:`ThermalRun.load` reads the file and gives
the run that :func:`~floquet_breathers.thermal.run.run_from_state` keeps in memory, bit
for bit.  An :class:`~floquet_breathers.spectral.xtdft.XtdftAccumulator` can take the
record as it passes (the dispersion map without storing ``u``); its sums are part of the
checkpoint, so a resumed run ends with the same map.  Without a path nothing is written
and only the accumulator and the summaries are kept.
"""

from __future__ import annotations

import functools
import os
import time as _time
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np

from floquet_breathers.integrators import RunState, StreamSummary
from floquet_breathers.integrators.stream import TrajectoryWriter
from floquet_breathers.io.stream import Series
from floquet_breathers.model.params import LatticeParams
from floquet_breathers.progress import Progress
from floquet_breathers.spectral.xtdft import XtdftAccumulator
from floquet_breathers.thermal.initial import InitialRecord
from floquet_breathers.thermal.observables import participation
from floquet_breathers.thermal.run import (
    KIND,
    ParticipationPath,
    ThermalSetup,
    check_core,
    run_phases,
    thermal_phases,
)

#: Growing axis of the thermalization path.
THERM_AXIS = "therm_time"
THERM_SERIES = {name: Series(axis=THERM_AXIS) for name in
                ("therm_times", "therm_participation", "therm_participation_outside")}


def _outside_participation(e: np.ndarray, outside: np.ndarray) -> np.ndarray:
    return participation(e[:, outside])


class StreamedThermalRun:
    """The sinks and the file of one streamed thermal run (module docstring).

    Parameters
    ----------
    params, setup : the lattice and the run's times
    u0, p0 : (N,) arrays
        The initial state (stored in the file).
    path : path-like or None
        The ``ThermalRun`` file (None: nothing written).
    initial : InitialRecord
    core : (N,) bool array, optional
    save, sites, observables
        What the record keeps (:class:`TrajectoryWriter`); ``P`` and ``P_outside`` are
        always among the observables.
    xtdft : XtdftAccumulator, optional
        Takes the record's first ``n_record`` samples.
    resume : bool
        Continue the file's run from its last checkpoint.
    checkpoint_seconds : float
    """

    def __init__(self, params: LatticeParams, setup: ThermalSetup, u0: np.ndarray,
                 p0: np.ndarray, path: str | os.PathLike[str] | None, *,
                 initial: InitialRecord, core: Any = None, save: Sequence[str] = ("u", "p"),
                 sites: tuple[int, int] | None = None,
                 observables: Mapping[str, Callable[[np.ndarray], np.ndarray]] | None = None,
                 xtdft: XtdftAccumulator | None = None, resume: bool = False,
                 checkpoint_seconds: float = 60.0, metadata: Mapping[str, Any] | None = None):
        """Parameters beyond ten: keyword-only settings of the streamed file (what is
        saved, observables, resume, checkpoints, metadata), each defaulted."""
        self.params, self.setup, self.initial = params, setup, initial
        self.core = check_core(params.N, core)
        self.xtdft = xtdft
        therm, record = thermal_phases(setup)
        self.therm_samples = therm.samples if therm is not None else 0
        self.writer: TrajectoryWriter | None = None
        self.state: RunState | None = None
        self.therm_k_error = 0.0
        if path is None:
            return
        run = {"scheme": setup.scheme, "dt": record.dt, "t0": record.t0,
               "t_final": record.t_end, "sample_every": record.every}
        outside = functools.partial(_outside_participation, outside=~self.core)
        kept = {"P": participation, "P_outside": outside, **dict(observables or {})}
        attrs = {**{f"setup_{k}": v for k, v in setup.to_dict().items()},
                 **{f"init_{k}": v for k, v in initial.to_dict().items()},
                 "status": "running", "max_relative_k_error": 0.0, "wall_time": 0.0,
                 "therm_max_relative_k_error": 0.0}
        self.writer = TrajectoryWriter(
            params, path, run, save=save, sites=sites, observables=kept, metadata=metadata,
            resume=resume, checkpoint_seconds=checkpoint_seconds, kind=KIND,
            static={"u0": u0, "p0": p0, "core": self.core.astype(np.int8)},
            extra_series=THERM_SERIES, extra_attrs=attrs)
        if resume:
            self._check_setup()

    def _check_setup(self) -> None:
        assert self.writer is not None and self.writer.resumed is not None
        theirs = self.writer.resumed.file_attrs
        for key, mine in self.writer.extra_attrs.items():
            if key.startswith(("setup_", "init_")) and key in theirs:
                if str(theirs[key]) != str(mine) and not _same(theirs[key], mine):
                    from floquet_breathers.io import ResultFileError

                    raise ResultFileError(
                        f"{self.writer.path}: was run with {key} = {theirs[key]}, not {mine}; "
                        "resume with the same flags (or start a new file)")
        self.therm_k_error = float(theirs.get("therm_max_relative_k_error", 0.0))

    # -- resuming -------------------------------------------------------------------------------
    def resume_point(self) -> tuple[str, RunState] | None:
        """(phase, state) of the file's checkpoint; the accumulator restored with it."""
        if self.writer is None or self.writer.resumed is None:
            return None
        attrs = self.writer.resumed.attrs
        phase = str(attrs.get("phase", "therm" if self.therm_samples else "record"))
        if phase == "record" and self.xtdft is not None:
            self.xtdft.restore(attrs, self.writer.resumed.arrays)
        assert self.writer.state is not None
        return phase, self.writer.state

    # -- the sinks -------------------------------------------------------------------------------
    def therm_sink(self) -> ParticipationPath:
        return ParticipationPath(self.params, self.core, self.therm_samples, self._keep_therm)

    def _keep_therm(self, rows: dict[str, np.ndarray], state: RunState, time: float) -> None:
        self.state = state
        if self.writer is not None:
            self.writer.state_attrs["phase"] = "therm"
            self.writer.append_extra(THERM_AXIS, rows, state, time)

    def write(self, block: Any, state: RunState) -> None:
        """Sink of the record."""
        self.state = state
        if self.xtdft is not None:
            self.xtdft.add(block.first, block.u)
        if self.writer is None:
            return
        self.writer.state_attrs["phase"] = "record"
        self.writer.extra_attrs["therm_max_relative_k_error"] = self.therm_k_error
        if self.xtdft is not None:
            attrs, arrays = self.xtdft.state()
            self.writer.state_attrs.update(attrs)
            self.writer.state_arrays.update(arrays)
        self.writer.write(block, state)

    # -- the run ---------------------------------------------------------------------------------
    def run(self, u0: np.ndarray, p0: np.ndarray, progress: Progress | bool | None = False
            ) -> tuple[StreamSummary, float, str]:
        """Integrate both phases (resuming where the file ends); returns (the last phase's
        summary, the largest relative K error of both, status).  A Ctrl-C or SIGTERM first
        writes everything up to the last block."""
        wall = _time.perf_counter()
        resume = self.resume_point()
        try:
            first, second = run_phases(self.params, u0, p0, self.setup, self.core,
                                       self.therm_sink(), self, progress=progress,
                                       resume=resume)
        except KeyboardInterrupt as exc:
            if self.writer is not None:
                self.writer.interrupted("terminated" if type(exc).__name__ == "Terminated"
                                        else "interrupted")
            raise
        if first is not None:
            self.therm_k_error = first.max_relative_k_error
        last = second if second is not None else first
        assert last is not None
        k_error = max(self.therm_k_error, last.max_relative_k_error if second else 0.0)
        status = last.status
        if self.writer is not None:
            previous = 0.0
            if self.writer.resumed is not None:
                previous = float(self.writer.resumed.file_attrs.get("wall_time", 0.0))
            self.writer.extra_attrs.update({
                "status": status, "max_relative_k_error": k_error,
                "therm_max_relative_k_error": self.therm_k_error,
                "wall_time": previous + _time.perf_counter() - wall})
            self.writer.finish(last)
        return last, k_error, status


def _same(a: Any, b: Any) -> bool:
    try:
        return float(a) == float(b)
    except (TypeError, ValueError):
        return False


__all__ = ["THERM_AXIS", "StreamedThermalRun"]
