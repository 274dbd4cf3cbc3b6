"""Ctrl-C and SIGTERM that are never lost.

Python runs a signal handler between two bytecodes of whatever the main thread executes,
and an exception raised there while a weakref callback or a ``__del__`` runs is printed
as "Exception ignored in ..." and dropped: the command would go on to its end and exit
0 as if nobody had asked it to stop.  So the handlers of :func:`stop_requests` remember
the request before they raise, and the request is raised again

* at the next step a command reports (:class:`Interruptible` wraps its progress), a
  point where nothing is half written, and
* when the command returns (:func:`raise_if_requested`), so that it never exits 0.

The dropped exception's "Exception ignored" report is not printed: the command says it
was interrupted in its one line.
"""

from __future__ import annotations

import contextlib
import signal
import sys
import threading
from collections.abc import Iterator
from typing import Any

from floquet_breathers.progress import Progress


class Terminated(KeyboardInterrupt):
    """SIGTERM, turned into an exception so that every ``finally`` runs."""


#: The stop asked for and not yet acted on: ``KeyboardInterrupt``, :class:`Terminated`.
_requested: list[type[KeyboardInterrupt]] = []


def _handler(kind: type[KeyboardInterrupt]) -> Any:
    def on_signal(signum: int, frame: Any) -> None:
        if not _requested:
            _requested.append(kind)
        raise kind()
    return on_signal


@contextlib.contextmanager
def stop_requests() -> Iterator[None]:
    """Within the block, SIGINT raises ``KeyboardInterrupt`` and SIGTERM
    :class:`Terminated`, both remembered for :func:`raise_if_requested`.  A SIGINT that
    the process ignores (a background job of a script) stays ignored; outside the main
    thread nothing is changed."""
    _requested.clear()
    report_unraisable = sys.unraisablehook

    def unraisable(info: Any) -> None:  # a stop request dropped by Python: not a bug
        if not (_requested and issubclass(info.exc_type, KeyboardInterrupt)):
            report_unraisable(info)

    sys.unraisablehook = unraisable
    previous: dict[int, Any] = {}
    if threading.current_thread() is threading.main_thread():
        if signal.getsignal(signal.SIGINT) is signal.default_int_handler:
            previous[signal.SIGINT] = signal.signal(signal.SIGINT,
                                                    _handler(KeyboardInterrupt))
        previous[signal.SIGTERM] = signal.signal(signal.SIGTERM, _handler(Terminated))
    try:
        yield
    finally:
        for number, handler in previous.items():
            signal.signal(number, handler)
        sys.unraisablehook = report_unraisable
        _requested.clear()


def raise_if_requested() -> None:
    """Raise the stop asked for by a signal whose exception was lost, if any."""
    if _requested:
        raise _requested[0]()


class Interruptible:
    """A :class:`~floquet_breathers.progress.Progress` that first raises a lost stop
    request (:func:`raise_if_requested`), then reports to the progress it wraps."""

    def __init__(self, inner: Progress) -> None:
        self.inner = inner

    def start(self, total: int | None, label: str) -> None:
        raise_if_requested()
        self.inner.start(total, label)

    def advance(self, n: int = 1) -> None:
        raise_if_requested()
        self.inner.advance(n)

    def relabel(self, label: str) -> None:
        raise_if_requested()
        self.inner.relabel(label)

    def note(self, text: str) -> None:
        raise_if_requested()
        self.inner.note(text)

    def close(self) -> None:
        self.inner.close()

    def __getattr__(self, name: str) -> Any:  # paused(), silent ...: the wrapped one's
        return getattr(self.inner, name)


__all__ = ["Interruptible", "Terminated", "raise_if_requested", "stop_requests"]
