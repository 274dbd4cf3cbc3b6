"""The command-line parser and its errors: :class:`Parser` (a bad flag ends in one
line ``error: ...`` and exit code 2), :class:`CommandError`, :class:`NumericalTrouble`,
the explicit-flag helpers and the quiet / progress flags (:func:`cli_progress`)."""

from __future__ import annotations

import argparse
import re
import sys
from collections.abc import Iterable
from typing import Any

from floquet_breathers.progress import Progress, terminal_progress


# -- errors -----------------------------------------------------------------------------------
class CommandError(Exception):
    """A user error detected by a command: printed as ``error: ...`` with exit code 2."""


class NumericalTrouble(Exception):
    """The computation went wrong (blow-up, non-finite numbers): ``error: ...``, exit 2.

    The message says what happened, what was kept and what to try.
    """


# -- the parser -------------------------------------------------------------------------------
_NEGATIVE_VALUE = re.compile(r"^-(\d|\.\d|pi|π|\()")


class Parser(argparse.ArgumentParser):
    """ArgumentParser whose errors are one line (``error: ...``, exit code 2), with no
    abbreviated flags (so a flag given explicitly can be told from a default)."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        kwargs.setdefault("allow_abbrev", False)
        super().__init__(*args, **kwargs)
        # values such as "--h -pi/6", "--orders -3:3", "--code -1,0,1" are values, not flags
        self._negative_number_matcher = _NEGATIVE_VALUE

    def error(self, message: str) -> None:  # type: ignore[override]
        self.exit(2, f"error: {message} (see: {self.prog} --help)\n")


def explicit_dests(parser: argparse.ArgumentParser, argv: Iterable[str]) -> set[str]:
    """Destinations of the options that appear in ``argv`` (given explicitly)."""
    flags = {s: a.dest for a in parser._actions for s in a.option_strings}
    given = set()
    for token in argv:
        if token == "--":
            break
        name = token.split("=", 1)[0] if token.startswith("--") else token
        if name in flags:
            given.add(flags[name])
    return given


def given(args: argparse.Namespace, dest: str) -> bool:
    """True when the flag of ``dest`` was on the command line (not a default)."""
    return dest in getattr(args, "explicit", set())


def notify(args: argparse.Namespace | None, text: str) -> None:
    """A note on stderr (what was taken from a file, a lock taken over ...); not with
    ``--quiet``."""
    if args is not None and getattr(args, "quiet", False):
        return
    print(f"note: {text}", file=sys.stderr, flush=True)


def warn(text: str) -> None:
    """A warning on stderr (always shown)."""
    print(f"warning: {text}", file=sys.stderr, flush=True)


def add_quiet_arguments(parser: argparse.ArgumentParser, progress: bool = True) -> None:
    """``--quiet`` (no notes, no progress) and, for commands with a progress bar,
    ``--no-progress``; the same two spellings in every command."""
    group = parser.add_argument_group("messages")
    group.add_argument("--quiet", action="store_true",
                       help="no notes and no progress on stderr (warnings and errors stay; "
                            "default: notes shown)")
    if progress:
        group.add_argument("--no-progress", action="store_true",
                           help="no progress bar on stderr (default: a bar when stderr is a "
                                "terminal, none in a pipe or file)")


def show_progress(args: argparse.Namespace) -> bool:
    """Progress on stderr unless ``--no-progress``, ``--quiet`` or ``--json``."""
    return not (getattr(args, "no_progress", False) or getattr(args, "quiet", False)
                or getattr(args, "json", False))


def cli_progress(args: argparse.Namespace) -> Progress:
    """The command's :class:`~floquet_breathers.progress.Progress`: bars on stderr when
    :func:`show_progress` and stderr is a terminal, nothing otherwise."""
    return terminal_progress(show_progress(args), sys.stderr)


__all__ = ["CommandError", "NumericalTrouble", "Parser", "add_quiet_arguments", "cli_progress",
           "explicit_dests", "given", "notify", "show_progress", "warn"]
