"""A Ctrl-C at a chosen call: the in-process stand-in for interrupting a streamed run."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any


def interrupted_at(method: Callable[..., Any], call: int) -> Callable[..., Any]:
    """``method`` raising KeyboardInterrupt at its ``call``-th call (1-based) instead of
    running; set it on the class with ``monkeypatch.setattr`` for the interrupted run."""
    count = {"n": 0}

    def wrapper(*args: Any, **kwargs: Any) -> Any:
        count["n"] += 1
        if count["n"] == call:
            raise KeyboardInterrupt
        return method(*args, **kwargs)

    return wrapper
