"""One writer per output (lock files), stale locks and temporaries, and file modes that
follow the user's umask."""

from __future__ import annotations

import json
import multiprocessing
import os
import signal
import stat
import subprocess
import sys
import time
from pathlib import Path

import pytest
from kill_helpers import FAILSAFE_SECONDS

from floquet_breathers.continuation import Branch
from floquet_breathers.io import LockBusy, OutputLock, write_result
from floquet_breathers.io.lock import lock_path_of

EXE = str(Path(sys.executable).with_name("floquet-breathers"))
CONTINUE = ["continue", "--ratio", "10/3", "--wb-start", "0.98", "--wb-stop", "0.955",
            "--wb-stop", "1.0", "--step", "0.0005", "--no-progress"]


def _wait_for_lock(path: Path, proc: subprocess.Popen,
                   timeout: float = FAILSAFE_SECONDS) -> dict:
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        try:
            holder = json.loads(path.read_text())
            if holder.get("pid") == proc.pid:
                return holder
        except (OSError, ValueError):
            pass
        assert proc.poll() is None, "the first writer ended before taking its lock"
        time.sleep(0.02)
    pytest.fail("no lock file")


@pytest.mark.faults  # the real command in subprocesses, held locks
def test_second_writer_refuses_with_the_holders_pid_and_a_waiting_one_loses_nothing(tmp_path):
    first = subprocess.Popen([EXE, *CONTINUE, "--out", "b.h5"], cwd=tmp_path,
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    holder = _wait_for_lock(tmp_path / "b.h5.lock", first)
    assert holder["host"] and "continue" in holder["command"]
    # the first writer is held still while the others meet its lock: no race with its end
    first.send_signal(signal.SIGSTOP)
    try:
        second = subprocess.run([EXE, *CONTINUE, "--out", "b.h5"], cwd=tmp_path,
                                capture_output=True, text=True, timeout=FAILSAFE_SECONDS)
        assert second.returncode == 2
        assert f"PID {first.pid}" in second.stderr and "--wait-lock" in second.stderr
        assert second.stderr.count("\n") == 1
        err = tmp_path / "third.err"
        with open(err, "w") as errf:
            third = subprocess.Popen([EXE, "continue", "--resume", "--out", "b.h5",
                                      "--wait-lock", "--json"], cwd=tmp_path,
                                     stdout=subprocess.PIPE, stderr=errf, text=True)
        _wait_for_text(err, f"waiting for PID {first.pid}", third)
    finally:
        first.send_signal(signal.SIGCONT)
    assert first.wait(timeout=FAILSAFE_SECONDS) == 0
    out, _ = third.communicate(timeout=FAILSAFE_SECONDS)
    assert third.returncode == 0, err.read_text()
    branch = Branch.load(tmp_path / "b.h5")
    assert json.loads(out)["points"] == len(branch)
    assert [e.side for e in branch.ends] == ["down", "up"] and branch.pending_targets == ()
    assert branch.values[0] == 0.955 and len(set(branch.values)) == len(branch)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["b.h5", "third.err"]


def _wait_for_text(path: Path, text: str, proc: subprocess.Popen,
                   timeout: float = FAILSAFE_SECONDS) -> None:
    """Wait until the file ``path`` (a command's stderr) holds ``text``."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if text in path.read_text():
            return
        assert proc.poll() is None, f"the command ended before saying {text!r}"
        time.sleep(0.02)
    pytest.fail(f"no {text!r} in {path}")


@pytest.mark.faults  # the real command in subprocesses, held locks
def test_two_panoramas_into_one_folder_the_second_refuses(tmp_path):
    args = ["panorama", "--mb", "10", "--mm", "2:9", "--wb-min", "0.97", "--wb-max", "0.99",
            "--workers", "0", "--no-progress", "--out", "pan"]
    first = subprocess.Popen([EXE, *args], cwd=tmp_path, stdout=subprocess.DEVNULL,
                             stderr=subprocess.DEVNULL)
    _wait_for_lock(tmp_path / "pan" / "panorama.json.lock", first)
    second = subprocess.run([EXE, *args], cwd=tmp_path, capture_output=True, text=True,
                            timeout=FAILSAFE_SECONDS)
    assert second.returncode == 2 and f"PID {first.pid}" in second.stderr
    assert first.wait(timeout=FAILSAFE_SECONDS) == 0
    assert json.loads((tmp_path / "pan" / "sweep.json").read_text())["jobs"]


def _hold(path: str, ready, release) -> None:
    with OutputLock(path, command="holder"):
        ready.set()
        release.wait(30)


def test_busy_lock_refuses_or_waits(tmp_path):
    target = tmp_path / "out.h5"
    ctx = multiprocessing.get_context("fork")
    ready, release = ctx.Event(), ctx.Event()
    child = ctx.Process(target=_hold, args=(str(target), ready, release))
    child.start()
    assert ready.wait(30)
    with pytest.raises(LockBusy, match=f"PID {child.pid} .*holder"):
        OutputLock(target).acquire()
    notes: list[str] = []

    def waiting(message: str) -> None:
        # the waiter met the held lock and says so: only now does the holder let go, so
        # the lock below is taken after a wait, whatever the machine's speed
        notes.append(message)
        assert child.is_alive()
        release.set()

    with OutputLock(target, wait=True, note=waiting, poll=0.05):
        assert json.loads(lock_path_of(target).read_text())["pid"] == os.getpid()
    assert len(notes) == 1 and f"PID {child.pid}" in notes[0]
    child.join(10)
    assert child.exitcode == 0
    assert not lock_path_of(target).exists()


def test_stale_lock_is_taken_over_and_stale_temporaries_removed(tmp_path):
    target = tmp_path / "run.h5"
    dead = subprocess.Popen(["true"])
    dead.wait()
    lock_path_of(target).write_text(json.dumps({"pid": dead.pid, "host": os.uname().nodename,
                                                "command": "killed", "started": "then"}))
    stale = tmp_path / ".run.h5.abcd1234.tmp"
    stale.write_bytes(b"half a file")
    old = time.time() - 60
    os.utime(stale, (old, old))
    other = tmp_path / ".other.h5.abcd1234.tmp"
    other.write_bytes(b"another output's")
    notes: list[str] = []
    with OutputLock(target, note=notes.append):
        assert not stale.exists() and other.exists()
    assert any(f"stale lock {lock_path_of(target)} of PID {dead.pid}" in n for n in notes)
    assert any("removed 1 stale temporary" in n for n in notes)
    assert not lock_path_of(target).exists()


def test_the_lock_is_released_when_the_writer_raises(tmp_path):
    target = tmp_path / "x.h5"
    with pytest.raises(RuntimeError), OutputLock(target):
        raise RuntimeError("crash")
    assert not lock_path_of(target).exists()
    OutputLock(target).acquire().release()


@pytest.mark.parametrize("umask", [0o022, 0o027, 0o077])
def test_result_files_follow_the_umask_also_when_overwriting(tmp_path, umask):
    code = (f"import os; os.umask({umask}); import numpy as np; "
            "from floquet_breathers.io import write_result, write_json_atomic; "
            f"write_result({str(tmp_path / 'r.h5')!r}, 'T', {{'x': np.zeros(2)}}, {{}}); "
            f"write_json_atomic({str(tmp_path / 'r.json')!r}, {{'a': 1}})")
    (tmp_path / "r.h5").write_bytes(b"")
    os.chmod(tmp_path / "r.h5", 0o600)  # the old file's mode does not carry over
    subprocess.run([sys.executable, "-c", code], check=True, timeout=FAILSAFE_SECONDS)
    for name in ("r.h5", "r.json"):
        assert stat.S_IMODE((tmp_path / name).stat().st_mode) == 0o666 & ~umask


def test_write_result_records_the_code_version(tmp_path):
    import h5py

    from floquet_breathers import __version__
    from floquet_breathers.io import code_version, git_commit

    path = write_result(tmp_path / "v.h5", "T", {}, {})
    with h5py.File(path) as handle:
        assert handle.attrs["code_version"] == code_version()
        assert handle.attrs["package_version"] == __version__
    commit = git_commit()
    assert code_version().startswith(__version__)
    if commit is not None:  # a git checkout: the commit is the one of HEAD
        head = subprocess.run(["git", "rev-parse", "HEAD"], capture_output=True, text=True,
                              cwd=Path(__file__).parent, check=True).stdout.strip()
        assert commit.split("+")[0] == head
