"""Fault injection (heavy group): 100+ ``kill -9`` of ``simulate --out`` and 4 of
``thermalize --out`` at random moments after the first committed checkpoint, a third of
them the instant a checkpoint is being written.  Every killed run must resume to a file
bit-identical to the uninterrupted one, or be refused cleanly (exit 2, one line); none
may be silently wrong.  A kill after the run's end but before its journal is removed
leaves a journal that ``--resume`` completes (the result written from it, exit 2 with
"nothing left to resume"); that result is compared too.  The random delays are
seeded; the tally is printed."""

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

pytestmark = pytest.mark.slow

SIMULATE = ["simulate", "--N", "64", "--kappa", "0.1", "--Omega", "0.05", "--h", "2pi/64",
            "--t-final", "10000", "--dt", "0.05", "--sample-every", "100", "--scheme",
            "forest-ruth", "--no-progress", "--checkpoint-every", "0.01", "--threads", "1"]
THERMALIZE = ["thermalize", "--N", "128", "--t-therm", "12000", "--t-record", "200", "--dt",
              "0.1", "--sample-dt", "1", "--no-progress", "--checkpoint-every", "0.01",
              "--threads", "1"]
KILLS, THERMAL_KILLS = 102, 4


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


def _kill_once(args: list[str], out: Path, rng: np.random.Generator, span: int,
               in_write: bool) -> str:
    """Start, kill -9 (at a random committed checkpoint, or the instant a
    checkpoint is written), resume; the outcome."""
    pid = start_command([*args, "--out", str(out)])
    if not wait_for_segments(out, pid, 1):
        return "ended"
    if in_write:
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
        in_write = killed % 3 == 0
        outcome = _kill_once(args, out, rng, span, in_write)
        if outcome == "ended":
            tally["ended before the kill"] += 1
            shutil.rmtree(journal_path(out), ignore_errors=True)
            out.unlink(missing_ok=True)
            continue
        killed += 1
        kind = "inside a checkpoint write" if in_write else "at a random checkpoint"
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


def _report(name: str, tally: collections.Counter) -> None:
    print(f"\n{name}: " + "; ".join(f"{k}: {v}" for k, v in sorted(tally.items())))
    assert not [k for k in tally if k.startswith("SILENTLY")], tally


def test_a_hundred_kills_of_simulate_resume_bit_identical_or_refuse(tmp_path):
    tally = _campaign(SIMULATE, tmp_path, KILLS, seed=17)
    _report("simulate --out", tally)
    assert sum(v for k, v in tally.items() if k != "ended before the kill") == KILLS
    assert sum(v for k, v in tally.items() if "inside a checkpoint write" in k) >= KILLS // 3


def test_kills_of_thermalize_resume_bit_identical_or_refuse(tmp_path):
    tally = _campaign(THERMALIZE, tmp_path, THERMAL_KILLS, seed=18)
    _report("thermalize --out", tally)
    assert sum(v for k, v in tally.items() if k != "ended before the kill") == THERMAL_KILLS
