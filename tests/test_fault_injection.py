"""Fault injection (heavy group): ``kill -9`` of ``simulate --out`` and of ``thermalize
--out`` after the first committed checkpoint, of three kinds: at a random committed
checkpoint, the instant a checkpoint is being written (a third of them), and after the
run's end but before its journal is removed (every twelfth: a journal that ``--resume``
completes, the result written from it, exit 2 with "nothing left to resume").  Every
killed run must resume to a file bit-identical to the uninterrupted one, or be refused
cleanly (exit 2, one line); none may be silently wrong, and every kind must occur.  The
kill points are seeded; the tally is printed.

The number of kills of ``simulate`` is ``FLOQUET_BREATHERS_TEST_KILLS`` (default 36, the
CI campaign; 102 or more for a longer one); ``thermalize`` gets a twenty-fifth of it, at
least 3."""

from __future__ import annotations

import collections
import os
import shutil
from pathlib import Path

import numpy as np
import pytest
from kill_helpers import (
    await_exit,
    committed_segments,
    datasets,
    ended,
    kill_9,
    run_in_process,
    start_command,
    wait_for_segments,
)

from floquet_breathers.io.journal import Journal, journal_path
from floquet_breathers.io.stream import OPEN_STATUSES

pytestmark = pytest.mark.slow

SIMULATE = ["simulate", "--N", "64", "--kappa", "0.1", "--Omega", "0.05", "--h", "2pi/64",
            "--t-final", "10000", "--dt", "0.05", "--sample-every", "100", "--scheme",
            "forest-ruth", "--no-progress", "--checkpoint-every", "0.01", "--threads", "1"]
THERMALIZE = ["thermalize", "--N", "128", "--t-therm", "12000", "--t-record", "200", "--dt",
              "0.1", "--sample-dt", "1", "--no-progress", "--checkpoint-every", "0.01",
              "--threads", "1"]
#: Kills of simulate (environment FLOQUET_BREATHERS_TEST_KILLS) and of thermalize.
KILLS = int(os.environ.get("FLOQUET_BREATHERS_TEST_KILLS", "36"))
THERMAL_KILLS = max(3, KILLS // 25)
#: The kinds of kill, by the kill's index (:func:`_kind`).
IN_WRITE, AT_END, AT_RANDOM = ("inside a checkpoint write", "after the run's end",
                               "at a random checkpoint")


def _same(a: dict[str, np.ndarray], b: dict[str, np.ndarray]) -> bool:
    return a.keys() == b.keys() and all(np.array_equal(a[k], b[k]) for k in a)


def _writing(out: Path) -> bool:
    """True while a checkpoint is being written: the journal holds a file its manifest
    does not list yet."""
    folder = journal_path(out)
    try:
        listed = Journal.read(folder).listed()
        return any(name not in listed for name in os.listdir(folder))
    except (OSError, ValueError):
        return False


def _kind(index: int) -> str:
    """The kind of the kill number ``index``: every third inside a write, every twelfth
    after the run's end, the others at a random checkpoint (so 3 kills hold each kind)."""
    return IN_WRITE if index % 3 == 0 else AT_END if index % 12 == 1 else AT_RANDOM


def _run_ended(out: Path) -> bool:
    """True once the journal's newest checkpoint carries the run's final status (the run
    has ended; its result is being assembled, the journal not yet removed)."""
    try:
        segments = Journal.read(journal_path(out)).segments
        return bool(segments) and not str(
            segments[-1]["file_attrs"].get("run_status", "running")).startswith(OPEN_STATUSES)
    except (OSError, ValueError, KeyError):
        return False


def _kill_once(args: list[str], out: Path, rng: np.random.Generator, span: int,
               kind: str) -> str:
    """Start, kill -9 (at a random committed checkpoint, the instant a checkpoint is
    written, or after the run's final checkpoint), resume; the outcome."""
    pid = start_command([*args, "--out", str(out)])
    if not wait_for_segments(out, pid, 1):
        return "ended"
    if kind == AT_END:
        while not _run_ended(out):
            if ended(pid) is not None:
                return "ended"
            await_exit([pid], 0.002)
    elif kind == IN_WRITE:
        target = committed_segments(out) + int(rng.integers(0, 4))
        while not (committed_segments(out) >= target and _writing(out)):
            if ended(pid) is not None:
                return "ended"
    elif not wait_for_segments(out, pid, 1 + int(rng.integers(0, span))):
        return "ended"  # killed at a random committed checkpoint: an event, not a delay
    if ended(pid) is not None:
        return "ended"
    kill_9(pid)
    code, _, err = run_in_process([args[0], "--out", str(out), "--resume", "--quiet",
                                   "--no-progress", "--threads", "1"])
    lines = [line for line in err.strip().splitlines() if line.startswith("error:")]
    if code == 2 and len(lines) == 1:
        # killed after the run's end, before its journal was removed: the result is
        # written from the journal (compared below), or the refusal says why not
        if "had ended; wrote" in lines[0]:
            return "completed"
        print(f"\nrefused: {lines[0]}")
        return "refused"
    assert code == 0, f"resume exit {code}: {err}"
    return "resumed"


def _campaign(args: list[str], folder: Path, kills: int, seed: int) -> collections.Counter:
    reference = folder / "reference.h5"
    code, _, err = run_in_process([*args, "--out", str(reference), "--quiet"])
    assert code == 0, err
    # the kill points: any checkpoint a run as long as the reference commits
    pid = start_command([*args, "--out", str(folder / "timing.h5")])
    assert wait_for_segments(folder / "timing.h5", pid, 1)
    span = 1  # the checkpoints a whole run commits (most kills land inside the run)
    while ended(pid) is None:
        span = max(span, committed_segments(folder / "timing.h5"))
        await_exit([pid], 0.005)
    expected = datasets(reference)
    rng = np.random.default_rng(seed)
    tally: collections.Counter = collections.Counter()
    killed = 0
    while killed < kills:
        out = folder / f"cut{killed}.h5"
        kind = _kind(killed)
        outcome = _kill_once(args, out, rng, span, kind)
        if outcome == "ended":
            tally["ended before the kill"] += 1
            assert tally["ended before the kill"] <= 10 * kills, "the kills never land"
            shutil.rmtree(journal_path(out), ignore_errors=True)
            out.unlink(missing_ok=True)
            continue
        killed += 1
        if outcome == "refused" and not out.exists():
            tally[f"refused cleanly ({kind})"] += 1
        elif outcome == "refused":  # e.g. "already complete": the result is in place
            same = _same(datasets(out), expected)
            tally[f"refused, its result {'bit-identical' if same else 'WRONG'} ({kind})"] += 1
            assert same, "a refused run left a wrong result"
        elif _same(datasets(out), expected):
            tally[f"{outcome} bit-identical ({kind})"] += 1
        else:
            tally[f"SILENTLY WRONG ({kind}, {outcome})"] += 1
        out.unlink(missing_ok=True)
        shutil.rmtree(journal_path(out), ignore_errors=True)
    return tally


def _report(name: str, tally: collections.Counter, kills: int) -> None:
    """Print the tally; no silently wrong result, every kill counted, each kind as often
    as :func:`_kind` plans it."""
    print(f"\n{name}: " + "; ".join(f"{k}: {v}" for k, v in sorted(tally.items())))
    assert not [k for k in tally if k.startswith("SILENTLY")], tally
    assert sum(v for k, v in tally.items() if k != "ended before the kill") == kills
    for kind in (IN_WRITE, AT_END, AT_RANDOM):
        planned = sum(_kind(i) == kind for i in range(kills))
        assert sum(v for k, v in tally.items() if f"({kind}" in k) == planned, (kind, tally)
    # a kill after the run's end leaves a whole journal: --resume writes the result from it
    assert tally[f"completed bit-identical ({AT_END})"] >= 1, tally


def test_kills_of_simulate_resume_bit_identical_or_refuse(tmp_path):
    tally = _campaign(SIMULATE, tmp_path, KILLS, seed=17)
    _report("simulate --out", tally, KILLS)


def test_kills_of_thermalize_resume_bit_identical_or_refuse(tmp_path):
    tally = _campaign(THERMALIZE, tmp_path, THERMAL_KILLS, seed=18)
    _report("thermalize --out", tally, THERMAL_KILLS)
