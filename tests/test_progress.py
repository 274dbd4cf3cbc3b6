"""Progress on stderr: a bar in a terminal, nothing in a pipe or with --no-progress/--quiet.

Each command runs in this process with stderr the slave side of a pseudo-terminal
(``pty.openpty``: ``isatty()`` is true, as in a shell) or a plain pipe-like file; the
text that reached the terminal is read back from the master side.  The runs are small
(N = 8, short times); nothing here waits on the clock.
"""

from __future__ import annotations

import contextlib
import io
import os
import pty
import sys
import threading

import pytest

from floquet_breathers.cli.main import main
from floquet_breathers.progress import (
    NO_PROGRESS,
    BarProgress,
    Progress,
    as_progress,
    task,
    terminal_progress,
)


class Recorder:
    """A :class:`Progress` that records every call."""

    def __init__(self) -> None:
        self.calls: list[tuple] = []

    def start(self, total, label):
        self.calls.append(("start", total, label))

    def advance(self, n=1):
        self.calls.append(("advance", n))

    def relabel(self, label):
        self.calls.append(("relabel", label))

    def note(self, text):
        self.calls.append(("note", text))

    def close(self):
        self.calls.append(("close",))

    def opened(self) -> list[str]:
        return [c[2] for c in self.calls if c[0] == "start"]

    def balanced(self) -> bool:
        """Every task opened was closed, never more closes than opens at any point."""
        depth = 0
        for c in self.calls:
            depth += {"start": 1, "close": -1}.get(c[0], 0)
            if depth < 0:
                return False
        return depth == 0


def in_terminal(argv: list[str]) -> tuple[int, str]:
    """Run the command with stderr a pseudo-terminal; (exit code, what the terminal got)."""
    master, slave = pty.openpty()
    chunks: list[bytes] = []

    def drain() -> None:  # keep the terminal's buffer from filling up
        while True:
            try:
                data = os.read(master, 65536)
            except OSError:  # the slave side closed
                return
            if not data:
                return
            chunks.append(data)

    reader = threading.Thread(target=drain)
    reader.start()
    tty = open(slave, "w", buffering=1, closefd=True)
    try:
        with contextlib.redirect_stderr(tty), contextlib.redirect_stdout(io.StringIO()):
            code = main(argv)
        tty.flush()
    finally:
        tty.close()
        reader.join()
        os.close(master)
    return code, b"".join(chunks).decode(errors="replace")


def off_terminal(argv: list[str]) -> tuple[int, str]:
    """Run the command with stderr a file that is no terminal; (exit code, stderr)."""
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        code = main(argv)
    return code, err.getvalue()


# -- the facility -------------------------------------------------------------------------
def test_as_progress_kinds():
    recorder = Recorder()
    assert as_progress(None) is NO_PROGRESS and as_progress(False) is NO_PROGRESS
    assert isinstance(as_progress(True), BarProgress)
    assert as_progress(recorder) is recorder and isinstance(recorder, Progress)
    with pytest.raises(TypeError, match="progress must be"):
        as_progress(lambda fraction: None)


def test_task_closes_when_the_block_fails():
    recorder = Recorder()
    with pytest.raises(RuntimeError), task(recorder, 3, "work") as p:
        p.advance(1)
        raise RuntimeError("boom")
    assert recorder.calls == [("start", 3, "work"), ("advance", 1), ("close",)]


def test_terminal_progress_only_on_a_terminal():
    assert terminal_progress(True, io.StringIO()) is NO_PROGRESS
    master, slave = pty.openpty()
    with open(slave, "w", closefd=True) as tty:
        assert isinstance(terminal_progress(True, tty), BarProgress)
        assert terminal_progress(False, tty) is NO_PROGRESS
    os.close(master)


def test_bar_shows_label_count_and_nesting():
    out = io.StringIO()
    bar = BarProgress(out)
    with task(bar, 2, "figures") as p:
        p.relabel("figures: fig_a")
        with task(p, 5, "sweep") as inner:
            inner.advance(5)
        p.advance(1)
        p.note("a finished point")
    text = out.getvalue()
    assert "figures: fig_a" in text and "sweep" in text and "0/5" in text and "/2" in text
    assert "a finished point" in text


# -- the commands ---------------------------------------------------------------------------
SIMULATE = ["simulate", "--N", "8", "--t-final", "20", "--dt", "0.05"]


@pytest.mark.parametrize("extra", [["--no-progress"], ["--quiet"], ["--json"]])
def test_simulate_silent_with_flags(extra):
    code, text = in_terminal(SIMULATE + extra)
    assert code == 0
    assert "integrating" not in text


def test_simulate_bar_in_terminal_not_in_pipe():
    code, text = in_terminal(SIMULATE)
    assert code == 0 and "integrating" in text and "/20" in text
    code, err = off_terminal(SIMULATE)
    assert code == 0 and "integrating" not in err


if __name__ == "__main__":  # pragma: no cover
    sys.exit(pytest.main([__file__, "-n", "0", "-q"]))
