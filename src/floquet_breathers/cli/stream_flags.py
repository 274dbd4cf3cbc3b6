"""Flags of long runs, shared by the commands that integrate: the step (``--dt`` or
``--tol``), the sampling (``--sample-every`` or ``--sample-dt``), and the streamed output
(``--save``, ``--sites``, ``--observables``, ``--checkpoint-every``, ``--resume``); a flag
module (:mod:`.parser`), the helpers that use the values are in :mod:`.streaming`.
"""

from __future__ import annotations

import argparse
from typing import Any

from floquet_breathers.cli.choices import DEFAULT_TOL, SAVE_CHOICES
from floquet_breathers.cli.numbers import COUNT, POSITIVE, Number

#: Running observables ``--observables`` offers (functions of the local energies,
#: :data:`.streaming.OBSERVABLES`).
OBSERVABLE_NAMES = ("P", "energy_centre")
#: Default wall time between checkpoints of a streamed file (seconds).
CHECKPOINT_SECONDS = 60.0


# -- the step -----------------------------------------------------------------------------------
def add_step_arguments(group: Any) -> None:
    """``--dt`` (a fixed step) or ``--tol`` (the step from a tolerance)."""
    group.add_argument("--dt", type=POSITIVE, default=None,
                       help="fixed time step (default: chosen for --tol)")
    group.add_argument("--tol", type=Number(0.0, 1.0, low_open=True, high_open=True),
                       default=None,
                       help=f"relative K error over the run (default {DEFAULT_TOL:g}): dt is "
                            "chosen from a short probe run using the scheme's order; the "
                            "achieved error is reported, with a warning when it is missed")


#: Time between samples when neither --sample-every nor --sample-dt is given and the
#: step comes from --tol (with --dt the default is 20 steps).
DEFAULT_SAMPLE_DT = 1.0


def add_sampling_arguments(group: Any, every: int = 20) -> None:
    """``--sample-every STEPS`` or ``--sample-dt TIME``."""
    group.add_argument("--sample-every", type=COUNT, default=every,
                       help=f"steps between samples (default: {every} with --dt, else "
                            f"--sample-dt {DEFAULT_SAMPLE_DT:g})")
    group.add_argument("--sample-dt", type=POSITIVE, default=None,
                       help="time between samples (rounded to a whole number of steps); "
                            "instead of --sample-every")


# -- streamed output ----------------------------------------------------------------------------
def _save_list(text: str) -> tuple[str, ...]:
    if str(text).strip() == "none":
        return ()
    items = tuple(s.strip() for s in str(text).split(",") if s.strip())
    bad = [s for s in items if s not in SAVE_CHOICES]
    if bad or not items:
        raise argparse.ArgumentTypeError(
            f"{text!r}: give none or a comma list of {','.join(SAVE_CHOICES)} (e.g. u,H,K); "
            f"{'unknown: ' + ', '.join(bad) if bad else 'empty'}")
    return items


def _observable_list(text: str) -> tuple[str, ...]:
    items = tuple(s.strip() for s in str(text).split(",") if s.strip())
    bad = [s for s in items if s not in OBSERVABLE_NAMES]
    if bad:
        raise argparse.ArgumentTypeError(f"{text!r}: unknown {', '.join(bad)}; give a comma "
                                         f"list of {','.join(OBSERVABLE_NAMES)}")
    return items


def _site_range(text: str) -> tuple[int, int]:
    parts = str(text).split(":")
    try:
        if len(parts) != 2:
            raise ValueError
        start, stop = int(parts[0]), int(parts[1])
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a site range; give START:STOP "
                                         "(half open, e.g. 0:100)") from None
    if not 0 <= start < stop:
        raise argparse.ArgumentTypeError(f"{text!r}: need 0 <= START < STOP")
    return start, stop


def add_stream_arguments(group: Any, target: str = "--out",
                         save: tuple[str, ...] = SAVE_CHOICES, sites: bool = True) -> None:
    """``--save``, ``--sites``, ``--observables``, ``--checkpoint-every``, ``--resume`` of the
    streamed file of ``target`` (``sites=False``: a command that needs every site)."""
    group.add_argument("--save", type=_save_list, default=save, metavar="LIST",
                       help=f"what {target} keeps at every sample: none or a comma list of "
                            f"{','.join(SAVE_CHOICES)} (e = local energies; default "
                            f"{','.join(save)}; times and E are always kept)")
    if sites:
        group.add_argument("--sites", type=_site_range, default=None, metavar="START:STOP",
                           help="keep u, p, e of these sites only (half open; default all)")
    group.add_argument("--observables", type=_observable_list, default=(), metavar="LIST",
                       help=f"running observables kept at every sample, from the local energies "
                            f"of all sites: {','.join(OBSERVABLE_NAMES)} (with --save H,K only, no "
                            "u or p is stored at all)")
    group.add_argument("--checkpoint-every", type=POSITIVE, default=CHECKPOINT_SECONDS,
                       metavar="SECONDS",
                       help=f"wall time between checkpoints of {target} (default "
                            f"{CHECKPOINT_SECONDS:g} s; the run's journal FILE.partial keeps "
                            "every checkpoint, also through a kill -9)")
    group.add_argument("--resume", action="store_true",
                       help=f"continue the stopped run of {target} from its last checkpoint "
                            "(in FILE.partial; the file supplies every run flag, a flag given "
                            "with another value is refused; ends bit-identical to an "
                            "uninterrupted run)")


__all__ = ["CHECKPOINT_SECONDS", "DEFAULT_SAMPLE_DT", "OBSERVABLE_NAMES", "add_sampling_arguments",
           "add_step_arguments", "add_stream_arguments"]
