"""A Ctrl-C whose KeyboardInterrupt Python drops (raised inside a weakref callback, where
it is printed as "Exception ignored" and lost) still stops the command: at its next
reported step, and at the latest when it returns, with exit code 130, never 0."""

from __future__ import annotations

import os
import signal
import weakref

import pytest

from floquet_breathers.cli import interrupt, main
from floquet_breathers.progress import NO_PROGRESS


class _Referent:
    pass


def _lose(number: int = signal.SIGINT) -> None:
    """Deliver the signal while a weakref callback runs: its exception is dropped."""
    obj = _Referent()
    ref = weakref.ref(obj, lambda _: os.kill(os.getpid(), number))
    del obj  # the callback runs here, and the handler raises inside it
    assert ref() is None


@pytest.fixture(autouse=True)
def _ctrl_c_acts():
    """Python's own SIGINT handler for the test, as in a terminal: a test run that is a
    background job of a script inherits SIGINT ignored, and the command keeps an ignored
    SIGINT ignored."""
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    yield
    signal.signal(signal.SIGINT, previous)


def assert_one_line_stop(err: str, first_words: str) -> None:
    """The stop is said in one line, without the report of the dropped exception."""
    assert err.strip().splitlines()[-1].startswith(first_words), err
    assert "Exception ignored" not in err and "Traceback" not in err, err


def test_a_ctrl_c_lost_in_a_weakref_callback_is_raised_at_the_next_step(monkeypatch):
    with interrupt.stop_requests():
        dropped: list[type[BaseException]] = []
        monkeypatch.setattr("sys.unraisablehook", lambda info: dropped.append(info.exc_type))
        _lose()
        assert dropped == [KeyboardInterrupt]  # Python dropped it
        progress = interrupt.Interruptible(NO_PROGRESS)
        with pytest.raises(KeyboardInterrupt):
            progress.advance()
    interrupt.raise_if_requested()  # the block's end forgets the request


def test_a_command_that_lost_its_ctrl_c_exits_130_not_0(monkeypatch, tmp_path, capsys):
    finished = []

    def lose_then_finish(args):
        _lose()
        finished.append(True)  # the Ctrl-C was lost: the command went on to its end
        return 0

    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(main, "resolve_command", lambda target: lose_then_finish)
    code = main.main(["simulate", "--N", "8", "--t-final", "1", "--quiet"])
    err = capsys.readouterr().err
    assert finished and code == main.EXIT_INTERRUPTED, err
    assert_one_line_stop(err, "interrupted; kept")


def test_a_lost_sigterm_exits_143(monkeypatch, tmp_path, capsys):
    def lose_then_finish(args):
        _lose(signal.SIGTERM)
        return 0

    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(main, "resolve_command", lambda target: lose_then_finish)
    assert main.main(["simulate", "--N", "8", "--t-final", "1", "--quiet"]) == 143
    assert_one_line_stop(capsys.readouterr().err, "terminated; kept")
