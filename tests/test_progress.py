"""Progress on stderr: a bar in a terminal, nothing in a pipe or with --no-progress/--quiet.

Each command runs in this process with stderr the slave side of a pseudo-terminal
(``pty.openpty``: ``isatty()`` is true, as in a shell) or a plain pipe-like file; the
text that reached the terminal is read back from the master side.  The runs are small
(N = 8, short times); nothing here waits on the clock.
"""

from __future__ import annotations

import contextlib
import fcntl
import io
import os
import pty
import struct
import sys
import termios
import threading

import numpy as np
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


@pytest.mark.parametrize("size", [None, (30, 100)])
def test_bar_on_a_terminal_with_and_without_a_size(size):
    master, slave = pty.openpty()
    if size is not None:  # rows, columns (a terminal window); a bare pty reports 0 x 0
        fcntl.ioctl(slave, termios.TIOCSWINSZ, struct.pack("HHHH", *size, 0, 0))
    with open(slave, "w", buffering=1, closefd=True) as tty:
        bar = terminal_progress(True, tty)
        with task(bar, 4, "sized bar") as p:
            p.advance(1)
        tty.write("end\n")
    text = b""
    while b"end" not in text:
        text += os.read(master, 65536)
    os.close(master)
    assert b"sized bar" in text and b"0/4" in text


def test_outer_bars_redrawn_as_the_inner_one_advances():
    out = io.StringIO()
    bar = BarProgress(out, tick_seconds=0)  # every advance redraws the outer bars too
    bar.start(3, "outer")
    bar.start(None, "inner")
    before = out.getvalue()
    bar.advance(1)
    redrawn = out.getvalue()[len(before):]
    assert "outer" in redrawn and "inner" in redrawn
    bar.close()
    bar.close()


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


def test_integrate_counts_every_sample_once():
    from floquet_breathers.integrators import integrate
    from floquet_breathers.model.params import LatticeParams

    params = LatticeParams(N=8)
    u0 = np.linspace(-0.1, 0.1, 8)
    recorder = Recorder()
    run = integrate(params, u0, np.zeros(8), t_final=10.0, dt=0.05, sample_every=2,
                    progress=recorder)
    samples = run.times.size - 1
    assert recorder.calls[0] == ("start", samples, "integrating")
    assert sum(c[1] for c in recorder.calls if c[0] == "advance") == samples
    assert len([c for c in recorder.calls if c[0] == "advance"]) > 10  # steps, not one jump
    assert recorder.balanced()
    plain = integrate(params, u0, np.zeros(8), t_final=10.0, dt=0.05, sample_every=2)
    assert np.array_equal(plain.u, run.u)  # progress changes no number


# -- the commands ---------------------------------------------------------------------------
def bar_only_in_terminal(argv: list[str], shown: list[str],
                         off_flags: tuple[str, ...] = ("--no-progress", "--quiet")) -> str:
    """Run ``argv`` in a terminal (every text of ``shown`` must appear), off a terminal and
    in a terminal with each of ``off_flags`` (none may appear); the terminal's text."""
    code, text = in_terminal(argv)
    assert code == 0 and all(s in text for s in shown), text
    code, err = off_terminal(argv)
    assert code == 0 and not any(s in err for s in shown), err
    for flag in off_flags:
        code, quiet = in_terminal([*argv, flag])
        assert code == 0 and not any(s in quiet for s in shown), (flag, quiet)
    return text


def test_simulate_counts_samples():
    bar_only_in_terminal(["simulate", "--N", "8", "--t-final", "20", "--dt", "0.05"],
                         ["integrating", "/20"], ("--no-progress", "--quiet", "--json"))


def test_thermalize_names_the_phases():
    bar_only_in_terminal(["thermalize", "--N", "8", "--t-therm", "10", "--t-record", "20",
                          "--sample-dt", "0.5", "--dt", "0.25"],
                         ["thermalization", "integrating", "/2"])


def test_breather_names_its_steps():
    bar_only_in_terminal(["breather", "--N", "8"], ["breather: Newton", "Floquet spectrum"],
                         ("--no-progress",))


@pytest.mark.slow  # three traveling solves (about 4 s each)
def test_traveling_names_its_steps():
    bar_only_in_terminal(["traveling", "--N", "32", "--kappa", "0.1", "--d2", "0", "--h",
                          "2pi/32", "--step", "1", "--mb", "9", "--mm", "0", "--TF",
                          "57.84785"],
                         ["traveling: search", "spectrum of S_s M"], ("--no-progress",))


def test_continue_counts_and_notes_points_only_on_a_terminal():
    bar_only_in_terminal(["continue", "--N", "8", "--wb-stop", "0.97", "--step", "0.005",
                          "--no-spectrum"],
                         ["continue in wb", "wb = 0.98: ", "Newton updates"],
                         ("--json",))


# -- the sweeps and reproduce --------------------------------------------------------------
def square(x: float) -> dict:
    return {"x": x, "square": x * x}


def test_sweep_counts_jobs_and_notes_failures(tmp_path):
    from floquet_breathers.sweeps import Job, run_sweep

    recorder = Recorder()
    jobs = [Job(f"sq{x}", square, {"x": x}) for x in (1.0, 2.0)]
    jobs.append(Job("bad", square, {"x": "text"}))  # "text" * "text" fails
    report = run_sweep(jobs, tmp_path, workers=0, progress=recorder)
    assert not report.ok
    assert recorder.calls[0] == ("start", 3, "sweep")
    assert sum(c[1] for c in recorder.calls if c[0] == "advance") == 3
    assert [c for c in recorder.calls if c[0] == "note" and "bad" in c[1]]
    assert recorder.balanced()


def test_panorama_counts_its_branches(tmp_path):
    argv = ["panorama", "--mb", "10", "--mm", "10", "--family", "in", "--wb-seed", "0.98",
            "--wb-min", "0.975", "--wb-max", "0.985", "--step", "0.005", "--workers", "0",
            "--out"]
    code, text = in_terminal([*argv, str(tmp_path / "tty")])
    assert code == 0 and "sweep" in text and "0/1" in text
    code, err = off_terminal([*argv, str(tmp_path / "pipe")])
    assert code == 0 and "sweep" not in err


def _steps_compute(quick: bool, progress=None) -> dict:
    with task(progress, 3, "panels") as panels:
        for _ in range(3):
            panels.advance(1)
    return {"x": np.linspace(0.0, 1.0, 4)}


def _plain_compute(quick: bool) -> dict:
    return {"x": np.arange(3.0)}


def _plot(data: dict):
    from matplotlib.figure import Figure

    fig = Figure()
    fig.add_subplot().plot(data["x"])
    return fig


@pytest.fixture
def two_figures(monkeypatch):
    from floquet_breathers.paper import reproduce as rep
    from floquet_breathers.paper.registry import FigureSpec

    specs = {"fig_steps": FigureSpec("fig_steps", "steps", _steps_compute, _plot),
             "fig_plain": FigureSpec("fig_plain", "plain", _plain_compute, _plot)}
    monkeypatch.setattr(rep, "registered_specs", lambda: specs)
    # drawing and the report are not under test here (tests/test_reproduce.py)
    monkeypatch.setattr(rep, "write_report", lambda *args: None)
    monkeypatch.setattr(rep, "save_figure_files", lambda *args: None)
    return rep


def test_reproduce_counts_figures_and_hands_progress_to_the_compute(tmp_path, two_figures):
    recorder = Recorder()
    outcomes = two_figures.reproduce(tmp_path, quick=True, progress=recorder)
    assert [o.status for o in outcomes] == ["made", "made"]
    assert recorder.opened() == ["reproduce", "panels"]
    assert recorder.calls[0] == ("start", 2, "reproduce")
    assert ("relabel", "reproduce fig_steps") in recorder.calls
    assert ("relabel", "reproduce fig_plain") in recorder.calls
    inner = recorder.calls.index(("start", 3, "panels"))
    assert recorder.calls[inner + 1:inner + 5] == [("advance", 1)] * 3 + [("close",)]
    assert recorder.balanced()


def test_reproduce_bar_in_terminal_only(tmp_path, two_figures):
    argv = ["reproduce", "--quick", "--out", str(tmp_path / "a")]
    code, text = in_terminal(argv)
    assert code == 0
    assert "reproduce fig_steps" in text and "panels" in text and "/2" in text
    for extra in (["--no-progress"], ["--quiet"]):
        code, text = in_terminal(argv[:-1] + [str(tmp_path / extra[0][2:]), *extra])
        assert code == 0 and "reproduce fig_" not in text and "panels" not in text
    code, err = off_terminal(argv[:-1] + [str(tmp_path / "pipe")])
    assert code == 0 and "reproduce fig_" not in err


if __name__ == "__main__":  # pragma: no cover
    sys.exit(pytest.main([__file__, "-n", "0", "-q"]))
