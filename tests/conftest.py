"""Shared fixtures: one quick ``reproduce`` run for the report tests (and the browser test).

With pytest-xdist every worker would otherwise run it again: the first worker to take
the lock makes it in the session's shared temporary folder, the others wait and reuse it.

Every test process (each xdist worker, and the commands it starts) runs the kernels on
one thread: workers side by side on all cores each would oversubscribe the machine.
Tests about threads ask for their thread counts explicitly.
"""

from __future__ import annotations

import fcntl
import os
from pathlib import Path

import pytest

os.environ["FLOQUET_BREATHERS_THREADS"] = "1"


@pytest.fixture(scope="session")
def quick_report(tmp_path_factory, worker_id) -> Path:
    """A folder with a complete quick reproduction (figures, claims, report)."""
    from floquet_breathers.figures.reproduce import reproduce

    base = tmp_path_factory.getbasetemp()
    root = base if worker_id == "master" else base.parent
    out = root / "quick_reproduction"
    with open(root / "quick_reproduction.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        try:
            if not (out / "claims.json").exists():
                reproduce(out, quick=True)
        finally:
            fcntl.flock(lock, fcntl.LOCK_UN)
    return out
