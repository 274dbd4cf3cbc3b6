"""Kill -9 of a streamed command at observable moments (never on a time window).

A run's progress is read from its journal: :func:`committed_segments` is the number of
checkpoints the manifest of ``<out>.partial`` lists (written atomically, so it is either
the previous or the next complete list).  :func:`start_command` starts the real command
in a child process forked from the test process (the package already imported, so a
child costs no start-up), and :func:`wait_for_segments` waits until its journal has
committed a given number of checkpoints.
"""

from __future__ import annotations

import contextlib
import io
import json
import os
import select
import signal
import subprocess
import sys
import time
from pathlib import Path

import h5py
import numpy as np

from floquet_breathers.cli.main import main
from floquet_breathers.io.journal import MANIFEST, journal_path

#: Longest wait for an event of a child (a failsafe only: the test waits on the event).
FAILSAFE_SECONDS = 600.0


def datasets(path: Path) -> dict[str, np.ndarray]:
    """Every dataset of an HDF5 file (groups included, by path) read whole."""
    out = {}
    with h5py.File(path) as f:
        f.visititems(lambda name, obj: out.__setitem__(name, obj[()])
                     if isinstance(obj, h5py.Dataset) else None)
    return out


def exe() -> str:
    return str(Path(sys.executable).with_name("floquet-breathers"))


def committed_segments(out: Path) -> int:
    """Checkpoints the journal of ``out`` has committed (0 without a manifest)."""
    try:
        return len(json.loads((journal_path(out) / MANIFEST).read_text())["segments"])
    except (FileNotFoundError, ValueError, KeyError):
        return 0


def start_command(argv: list[str], stderr: Path | None = None) -> int:
    """Fork a child running ``floquet-breathers argv`` (output to /dev/null, stderr to
    the file ``stderr`` if given); its PID."""
    sys.stdout.flush()
    sys.stderr.flush()
    pid = os.fork()
    if pid == 0:  # the child: the command, then out without the parent's clean-up
        code = 1
        try:
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, 1)
            os.dup2(devnull if stderr is None else
                    os.open(stderr, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644), 2)
            sys.stdout = open(1, "w", closefd=False)
            sys.stderr = open(2, "w", closefd=False)
            signal.signal(signal.SIGINT, signal.default_int_handler)
            code = main(argv)
        finally:
            with contextlib.suppress(Exception):
                sys.stdout.flush()
                sys.stderr.flush()
            os._exit(code)
    return pid


def wait_exit(pid: int) -> int:
    """Wait for child ``pid`` to end; its exit code."""
    return os.waitstatus_to_exitcode(os.waitpid(pid, 0)[1])


def ended(pid: int) -> int | None:
    """The exit status of child ``pid`` if it has ended (reaped), else None."""
    done, status = os.waitpid(pid, os.WNOHANG)
    return os.waitstatus_to_exitcode(status) if done else None


def await_exit(pids: list[int], seconds: float) -> None:
    """Block until one of ``pids`` ends, at most ``seconds``: a wait on the processes'
    own exit event (their pidfds), between two looks at what they write."""
    fds = []
    for pid in pids:
        with contextlib.suppress(ProcessLookupError):
            fds.append(os.pidfd_open(pid))
    try:
        if fds:
            select.select(fds, [], [], seconds)
    finally:
        for fd in fds:
            os.close(fd)


def wait_for_segments(out: Path, pid: int, count: int) -> bool:
    """Wait until the journal of ``out`` lists ``count`` checkpoints (True) or the child
    ends first (False, reaped)."""
    deadline = time.monotonic() + FAILSAFE_SECONDS
    while committed_segments(out) < count:
        if ended(pid) is not None:
            return False
        assert time.monotonic() < deadline, f"no {count} checkpoints of {out}"
        await_exit([pid], 0.002)
    return True


def kill_9(pid: int) -> None:
    """SIGKILL the child and reap it."""
    with contextlib.suppress(ProcessLookupError):
        os.kill(pid, signal.SIGKILL)
    os.waitpid(pid, 0)


def run_in_process(argv: list[str]) -> tuple[int, str, str]:
    """``floquet-breathers argv`` in this process: (exit code, stdout, stderr)."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(argv)
    return code, out.getvalue(), err.getvalue()


def run_whole_and_killed(args: list[str], folder: Path) -> tuple[str, Path]:
    """Run the command ``args`` to its end into ``folder/full.h5`` (returns its stdout),
    and again into ``folder/cut.h5`` killed with SIGKILL once its journal lists two
    checkpoints (one with samples after the first)."""
    code, stdout, err = run_in_process([*args, "--out", str(folder / "full.h5")])
    assert code == 0, err
    cut = folder / "cut.h5"
    pid = start_command([*args, "--out", str(cut)])
    assert wait_for_segments(cut, pid, 2), "the run ended before it was killed"
    kill_9(pid)
    return stdout, cut


def run_subprocess(argv: list[str], **kwargs) -> subprocess.CompletedProcess:
    """The real executable (a fresh interpreter), for what needs one."""
    return subprocess.run([exe(), *argv], capture_output=True, text=True, timeout=600,
                          **kwargs)
