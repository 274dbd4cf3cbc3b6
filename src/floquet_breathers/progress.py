"""Progress of long steps: one callback protocol for the numerics, one renderer for people.

A base utility like :mod:`floquet_breathers.io`: it imports nothing from the package, so
every layer may take a progress callback.  Numerics take ``progress`` (a
:class:`Progress`, ``None``/``False`` for none, ``True`` for a bar on stderr), call it
through :func:`as_progress` and never print themselves; the command line decides where
it goes (:func:`terminal_progress`: a bar when stderr is a terminal, nothing otherwise).

A step is a *task*: ``start(total, label)`` opens it inside the task already open (a
figure inside ``reproduce``, a sweep inside the figure), ``advance(n)`` counts ``n`` of
its ``total`` units (``total`` None: a count with no end known), ``relabel(label)``
renames it (the current figure), ``note(text)`` prints one line above the bars and
``close()`` ends the innermost task.  :func:`task` opens one for a ``with`` block and
closes it however the block ends.
"""

from __future__ import annotations

import io
import os
import sys
import time
from collections.abc import Iterator
from contextlib import contextmanager, nullcontext
from typing import Any, Protocol, TextIO, runtime_checkable


@runtime_checkable
class Progress(Protocol):
    """What a long computation reports while it runs (all methods return at once)."""

    def start(self, total: int | None, label: str) -> None:
        """Open a task of ``total`` units (None: unknown) inside the open one."""

    def advance(self, n: int = 1) -> None:
        """``n`` more units of the innermost task are done."""

    def relabel(self, label: str) -> None:
        """Rename the innermost task (e.g. the item now being worked on)."""

    def note(self, text: str) -> None:
        """One line of text for the reader (a finished point, a failed job)."""

    def close(self) -> None:
        """End the innermost task."""


class NullProgress:
    """Reports nowhere: the default of every computation and the command line's choice
    off a terminal or with ``--quiet`` / ``--no-progress`` / ``--json``."""

    def start(self, total: int | None, label: str) -> None:
        pass

    def advance(self, n: int = 1) -> None:
        pass

    def relabel(self, label: str) -> None:
        pass

    def note(self, text: str) -> None:
        pass

    def close(self) -> None:
        pass


#: The shared no-op progress.
NO_PROGRESS = NullProgress()


class BarProgress:
    """Progress bars on a stream (stderr by default), one line per open task (tqdm).

    Each bar shows its label, ``i/n`` (or a count when the total is unknown), the
    elapsed time and, with a total, an estimate of the time left.  Bars are removed when
    their task closes; notes print above them.  A bar redraws when its own task advances;
    the outer bars are redrawn with it at most every ``tick_seconds`` (:meth:`tick`), so
    their elapsed times stay live while an inner task moves.  No thread is used (sweeps
    fork worker processes while bars are open).
    """

    def __init__(self, stream: TextIO | None = None, tick_seconds: float = 1.0) -> None:
        self._stream = stream
        self._bars: list[Any] = []
        self._tick_seconds = tick_seconds
        self._ticked = time.monotonic()

    @property
    def stream(self) -> TextIO:
        return self._stream if self._stream is not None else sys.stderr

    def start(self, total: int | None, label: str) -> None:
        from tqdm import tqdm

        self._bars.append(tqdm(total=total, desc=label, file=self.stream, leave=False,
                               position=len(self._bars), mininterval=0.2,
                               **_size(self.stream)))

    def advance(self, n: int = 1) -> None:
        if self._bars:
            self._bars[-1].update(n)
            if len(self._bars) > 1 and time.monotonic() - self._ticked >= self._tick_seconds:
                self.tick()

    def relabel(self, label: str) -> None:
        if self._bars:
            self._bars[-1].set_description(label)

    def note(self, text: str) -> None:
        from tqdm import tqdm

        tqdm.write(text, file=self.stream)

    def close(self) -> None:
        if self._bars:
            self._bars.pop().close()

    def tick(self) -> None:
        """Redraw every open bar (their elapsed times)."""
        self._ticked = time.monotonic()
        for bar in self._bars:
            bar.refresh()

    def paused(self) -> Any:
        """A context in which other output (stdout) may be printed: the bars are cleared
        first and redrawn after."""
        from tqdm import tqdm

        return tqdm.external_write_mode(file=self.stream)


def _size(stream: TextIO) -> dict[str, Any]:
    """tqdm's size settings for ``stream``: follow the terminal's width as it changes, or
    80 x 24 for a terminal that reports no size (a bare pseudo-terminal, on which tqdm
    would draw nothing); nothing for other streams (tqdm decides)."""
    try:
        size = os.get_terminal_size(stream.fileno())
    except (AttributeError, OSError, ValueError, io.UnsupportedOperation):
        return {}
    if size.columns > 0 and size.lines > 0:
        return {"dynamic_ncols": True}
    return {"ncols": 80, "nrows": 24}


def as_progress(progress: Progress | bool | None) -> Progress:
    """The :class:`Progress` of a ``progress`` argument: None/False none, True a bar on
    stderr (:class:`BarProgress`), a :class:`Progress` itself."""
    if progress is None or progress is False:
        return NO_PROGRESS
    if progress is True:
        return BarProgress()
    if not isinstance(progress, Progress):
        raise TypeError(f"progress must be a Progress (start/advance/relabel/note/close), "
                        f"True, False or None, got {type(progress).__name__}")
    return progress


def terminal_progress(enabled: bool = True, stream: TextIO | None = None) -> Progress:
    """A bar on ``stream`` (stderr) when ``enabled`` and the stream is a terminal, else
    :data:`NO_PROGRESS` (a log file or a pipe gets no bar text)."""
    stream = stream if stream is not None else sys.stderr
    isatty = getattr(stream, "isatty", None)
    if enabled and isatty is not None and isatty():
        return BarProgress(stream)
    return NO_PROGRESS


def paused(progress: Progress) -> Any:
    """A context for printing other output while ``progress`` may show bars."""
    pause = getattr(progress, "paused", None)
    return pause() if pause is not None else nullcontext()


@contextmanager
def task(progress: Progress | bool | None, total: int | None, label: str) -> Iterator[Progress]:
    """``with task(progress, total, label) as p:`` opens a task, yields the progress and
    closes the task however the block ends."""
    p = as_progress(progress)
    p.start(total, label)
    try:
        yield p
    finally:
        p.close()


__all__ = ["BarProgress", "NO_PROGRESS", "NullProgress", "Progress", "as_progress", "paused",
           "task", "terminal_progress"]
