"""Helpers of long runs, shared by the commands that integrate: the step (``--dt`` or
``--tol``), the sampling (``--sample-every`` or ``--sample-dt``), and the streamed output
(``--save``, ``--sites``, ``--observables``, ``--checkpoint-every``, ``--resume``), whose
flags :mod:`.stream_flags` declares.
"""

from __future__ import annotations

import argparse
import functools
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from floquet_breathers.cli.common import (
    CommandError,
    cli_progress,
    given,
    notify,
    warn,
)
from floquet_breathers.cli.stream_flags import (
    DEFAULT_SAMPLE_DT,
    OBSERVABLE_NAMES,
)
from floquet_breathers.integrators import StreamSummary, integrate_stream
from floquet_breathers.integrators.stream import TrajectoryWriter
from floquet_breathers.integrators.tolerance import DEFAULT_TOL, StepChoice, dt_for_tolerance
from floquet_breathers.io import ResultFileError
from floquet_breathers.io.stream import (
    OPEN_STATUSES,
    StreamWriter,
    complete_journal,
    journal_path,
    refuse_stopped_run,
)
from floquet_breathers.model.params import LatticeParams
from floquet_breathers.thermal.observables import energy_centre, participation

#: Running observables ``--observables`` offers: functions of the local energies.
OBSERVABLES = dict(zip(OBSERVABLE_NAMES, (participation, energy_centre), strict=True))


def choose_dt(args: argparse.Namespace, params: LatticeParams, u0: np.ndarray, p0: np.ndarray,
              t0: float, duration: float) -> tuple[float, StepChoice | None]:
    """The step of the run: ``--dt``, or the one :func:`dt_for_tolerance` picks."""
    if given(args, "dt") and given(args, "tol"):
        raise CommandError("--dt and --tol both given: give --dt for a fixed step or --tol "
                           "for a step chosen from the tolerance, not both")
    if args.dt is not None:
        return float(args.dt), None
    tol = DEFAULT_TOL if args.tol is None else float(args.tol)
    try:
        choice = dt_for_tolerance(params, u0, p0, tol, t0=t0, duration=duration,
                                  scheme=args.scheme)
    except ValueError as exc:
        raise CommandError(f"--tol {tol:g}: {exc}") from None
    probe = choice.probes[-1]
    notify(args, f"--tol {tol:g}: dt = {choice.dt:.4g} ({args.scheme}, order {choice.order}; "
                 f"K error {probe[1]:.2e} at dt = {probe[0]:.4g} over a probe of "
                 f"t = {choice.probe_time:.4g}"
                 + ("; the largest stable step" if choice.limited else "") + ")")
    return choice.dt, choice


def report_tolerance(args: argparse.Namespace, summary: dict[str, Any],
                     choice: StepChoice | None) -> None:
    """Put the tolerance and the choice in the summary; warn when the run missed it."""
    tol = choice.tol if choice is not None else getattr(args, "tol", None)
    if choice is not None:
        summary["tol"] = choice.tol
        summary["dt_choice"] = choice.summary()
    achieved = summary.get("max_relative_K_error")
    if str(summary.get("status", "ok")).startswith("blow-up"):
        return  # the blow-up is the message
    if tol is not None and achieved is not None and achieved > tol:
        warn(f"the relative K error {achieved:.2e} of the run missed --tol {tol:g}; rerun with "
             f"a smaller --tol or a --dt below {summary['dt']:.4g}")


# -- sampling -----------------------------------------------------------------------------------
def sample_dt_estimate(args: argparse.Namespace) -> float:
    """Time between samples as far as it is known before the step is chosen."""
    if args.sample_dt is not None:
        return float(args.sample_dt)
    if args.dt is not None:
        return float(args.sample_every) * float(args.dt)
    return DEFAULT_SAMPLE_DT


def sampling(args: argparse.Namespace, dt: float, chosen: bool) -> tuple[float, int]:
    """``(dt, steps between samples)`` from ``--sample-every`` or ``--sample-dt``.

    A step ``chosen`` for a tolerance is shortened to a whole fraction of the sampling
    time (so samples fall exactly ``--sample-dt`` apart and the tolerance still holds); a
    ``--dt`` is kept and the sampling rounded to whole steps.
    """
    if args.sample_dt is not None and given(args, "sample_every"):
        raise CommandError("--sample-every and --sample-dt both given: give one of them")
    if args.sample_dt is None and (not chosen or given(args, "sample_every")):
        return dt, int(args.sample_every)
    every_t = DEFAULT_SAMPLE_DT if args.sample_dt is None else float(args.sample_dt)
    if chosen:
        steps = max(1, math.ceil(every_t / dt - 1e-9))
        return every_t / steps, steps
    return dt, max(1, round(every_t / dt))


def check_stream_arguments(args: argparse.Namespace, params: LatticeParams,
                           target: str = "out", plot_energies: bool = True) -> None:
    """Refuse stream flags that cannot apply, before computing (``target``: the dest of
    the streamed file's flag; ``plot_energies``: ``--plot`` draws the saved energies)."""
    flag_of_target = "--" + target.replace("_", "-")
    if getattr(args, target) is None:
        for dest in ("save", "sites", "observables", "checkpoint_every", "resume"):
            if given(args, dest):
                flag = "--" + dest.replace("_", "-")
                raise CommandError(f"{flag} applies to the file of {flag_of_target}; give "
                                   f"{flag_of_target} FILE")
    sites = getattr(args, "sites", None)
    if sites is not None and sites[1] > params.N:
        raise CommandError(f"--sites {sites[0]}:{sites[1]} is beyond the lattice's "
                           f"N = {params.N} sites; give STOP <= {params.N}")
    if (plot_energies and args.plot is not None and getattr(args, target) is not None
            and "e" not in args.save):
        raise CommandError("--plot draws the local energies: add e to --save (or drop --plot)")
    if getattr(args, target) is not None and not getattr(args, "resume", False):
        try:
            refuse_stopped_run(getattr(args, target))
        except ResultFileError as exc:
            raise CommandError(f"{flag_of_target} {exc}") from None


def check_resumable(path: Any, kind: str, args: argparse.Namespace | None = None) -> Any:
    """The checkpoint ``--resume`` continues (a run not finished: the newest verified
    checkpoint of its journal, or a file of the previous format); :class:`CommandError`
    otherwise.  A journal cut back to an older checkpoint is said in one line (to
    ``args``'s notes)."""
    try:
        if complete_journal(path):
            raise CommandError(f"--resume: the run in {journal_path(path)} had ended; wrote "
                               f"{path} from it - nothing left to resume")
        checkpoint = StreamWriter.read_checkpoint(path, kind)
    except ResultFileError as exc:
        raise CommandError(f"--resume: {exc}") from None
    status = str(checkpoint.file_attrs.get("run_status", ""))
    if not status.startswith(OPEN_STATUSES):
        raise CommandError(f"--resume: {path} holds a finished run (status: {status}): already "
                           "complete, nothing to resume - start a new file without --resume")
    if checkpoint.note:
        if args is not None:
            notify(args, f"--resume: {checkpoint.note}")
        else:
            warn(f"--resume: {checkpoint.note}")
    return checkpoint


def same_value(mine: Any, theirs: Any) -> bool:
    """A flag's value equals the file's (numbers as numbers, relative 1e-12)."""
    try:
        a, b = float(mine), float(theirs)
    except (TypeError, ValueError):
        return str(mine) == str(theirs)
    return a == b or abs(a - b) <= 1e-12 * max(abs(a), abs(b))


def refuse_other_value(args: argparse.Namespace, dest: str, theirs: Any, path: Any,
                       flag: str | None = None) -> None:
    """:class:`CommandError` when ``--dest`` was given with another value than the file's
    ``theirs`` (``--resume`` continues the file's run; it does not change it)."""
    if not (hasattr(args, dest) and given(args, dest)):
        return
    mine = getattr(args, dest)
    if not same_value(mine, theirs):
        flag = flag or "--" + dest.replace("_", "-")
        raise CommandError(f"--resume: {path} was run with {flag} {theirs}, not {mine}; give "
                           f"the same value or leave {flag} out")


def observable_functions(names: tuple[str, ...], params: LatticeParams) -> dict[str, Any]:
    """The running observables named by ``--observables``."""
    return {name: _observable(name, params) for name in names}


@dataclass(frozen=True)
class Resumed:
    """What ``--resume`` takes from the file: lattice, run times, state, metadata."""

    params: LatticeParams
    t0: float
    t_final: float
    u0: np.ndarray
    p0: np.ndarray
    metadata: dict[str, Any]


def resumed_arguments(args: argparse.Namespace) -> Resumed:
    """Read the checkpoint of ``--out`` and set the run flags not given to the file's."""
    if args.out is None:
        raise CommandError("--resume continues the file of --out; give --out FILE")
    checkpoint = check_resumable(args.out, "Trajectory", args)
    attrs = checkpoint.file_attrs
    import json

    params = LatticeParams.from_dict(json.loads(attrs["parameters_json"]))
    t0, t_final = float(attrs["stream_t0"]), float(attrs["stream_t_final"])
    # a flag that would change the run is refused (a longer --t-final too: the run's
    # length is part of what it is, and a resume ends bit-identical to it)
    if given(args, "t_final") and not same_value(t0 + float(args.t_final), t_final):
        raise CommandError(f"--resume: {args.out} was run with --t-final {t_final - t0:g} "
                           f"(to t = {t_final:g}), not {args.t_final:g}; leave --t-final out, "
                           "or start a new run (--init FILE continues a finished one)")
    meta = {k[5:]: v for k, v in attrs.items() if k.startswith("meta_")}
    for dest in ("seed", "init", "amplitude"):
        if dest in meta:
            refuse_other_value(args, dest, meta[dest], args.out)
    if given(args, "tol"):  # the step is part of the run: a resume keeps the file's
        raise CommandError(f"--resume: {args.out} runs with the step dt = "
                           f"{float(attrs['stream_dt']):g} it started with; leave --tol out, "
                           "or start a new run")
    for dest, key, kind in (("scheme", "stream_scheme", str), ("dt", "stream_dt", float),
                            ("sample_every", "stream_sample_every", int)):
        refuse_other_value(args, dest, attrs[key], args.out)
        setattr(args, dest, kind(attrs[key]))
    if given(args, "sample_dt"):
        refuse_other_value(args, "sample_dt", float(args.dt) * int(args.sample_every),
                           args.out)
    args.sample_dt = None
    if not given(args, "save"):
        args.save = tuple(s for s in str(attrs["stream_save"]).split(",") if s)
    if not given(args, "sites"):
        start, stop = (int(x) for x in str(attrs["stream_sites"]).split(":"))
        args.sites = None if (start, stop) == (0, params.N) else (start, stop)
    if not given(args, "observables"):
        args.observables = tuple(s for s in str(attrs["stream_observables"]).split(",") if s)
    args.t_final = t_final - t0
    notify(args, f"--resume: continuing {args.out} from t = "
                 f"{float(checkpoint.attrs['time']):.6g} ({checkpoint.rows} samples kept)")
    return Resumed(params, t0, t_final, checkpoint.arrays["u"], checkpoint.arrays["p"], meta)


def _observable(name: str, params: LatticeParams) -> Any:
    if name == "energy_centre":
        return functools.partial(energy_centre, periodic=params.is_periodic)
    return OBSERVABLES[name]


class _Discard:
    """Sink of a run without ``--out``: only the summary is kept."""

    def write(self, block: Any, state: Any) -> None:
        pass


def stream_run(args: argparse.Namespace, params: LatticeParams, u0: np.ndarray, p0: np.ndarray,
               t0: float, dt: float, sample_every: int, metadata: dict[str, Any],
               resumed: Resumed | None) -> tuple[dict[str, Any], str]:
    """Integrate with the samples streamed to ``--out`` (or discarded); a Ctrl-C or
    SIGTERM first writes everything up to the last block.  Returns (summary, status)."""
    t_final = resumed.t_final if resumed is not None else t0 + args.t_final
    run = {"scheme": args.scheme, "dt": dt, "t0": t0, "t_final": t_final,
           "sample_every": sample_every}
    writer: TrajectoryWriter | None = None
    sink: Any = _Discard()
    if args.out is not None:
        try:
            writer = TrajectoryWriter(
                params, args.out, run, save=args.save, sites=args.sites,
                observables=observable_functions(args.observables, params),
                metadata=metadata, resume=resumed is not None,
                checkpoint_seconds=args.checkpoint_every)
        except ResultFileError as exc:
            raise CommandError(f"--resume: {exc}") from None
        sink = writer
    try:
        done: StreamSummary = integrate_stream(
            params, u0, p0, t_final, dt, sink, scheme=args.scheme, sample_every=sample_every,
            t0=t0, progress=cli_progress(args),
            resume=writer.state if (writer is not None and resumed is not None) else None)
    except KeyboardInterrupt as exc:  # Ctrl-C, and SIGTERM (main's Terminated)
        if writer is not None:
            writer.interrupted("terminated" if type(exc).__name__ == "Terminated"
                               else "interrupted")
        raise
    if writer is not None:
        writer.finish(done)
    summary = done.summary()
    if writer is not None:
        summary["samples"] = int(writer.rows)
        summary["checkpoints"] = int(writer.writer.checkpoints)
    return summary, done.status


__all__ = ["OBSERVABLES", "Resumed", "check_resumable", "observable_functions",
           "sample_dt_estimate", "check_stream_arguments", "choose_dt", "report_tolerance",
           "refuse_other_value", "resumed_arguments", "same_value", "sampling", "stream_run"]
