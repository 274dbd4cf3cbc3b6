"""The command-line parser and its errors: :class:`Parser` (a bad flag ends in one
line ``error: ...`` and exit code 2), :class:`CommandError`, :class:`NumericalTrouble`,
the help formatter, the lazy runner lookup, the explicit-flag helpers and the quiet /
progress flags.

How a command is built (every new command and flag follows it):

* **Flags and implementation live apart.**  ``<name>_args.py`` declares the command's
  flags in ``register(subparsers)`` and imports only the standard library and the other
  flag modules (:mod:`.parser`, :mod:`.numbers`, :mod:`.outputs`, :mod:`.choices`,
  :mod:`.model_flags`, :mod:`.dissipation_flags`, :mod:`.solver_flags`,
  :mod:`.stream_flags`, :mod:`.sweep_flags`, another command's ``_args``);
  ``<name>_cmd.py`` holds what runs and may import the numerics.  ``register`` names its
  runner as text, ``parser.set_defaults(func="<name>_cmd:run_<name>")``, and
  :func:`resolve_command` imports it only after the arguments were parsed; a command line
  that names a command declares that command's flags alone
  (:func:`floquet_breathers.cli.main.build_parser`).  So ``COMMAND --help`` and
  ``--version`` load no numba, scipy, h5py, matplotlib, xarray, nor numpy
  (``tests/test_cli_help.py`` checks it for every command; ``params`` reads its defaults
  from the model and may load numpy).  The command's name goes into
  :data:`floquet_breathers.cli.main.COMMAND_MODULES`.
* **Choices the library defines** (schemes, modes, the paper's lattice ...) are spelled
  in :mod:`.choices`, which imports nothing; a test checks them against the library.
* **Checks that need the numerics** happen in the runner, before any computing; a flag
  type (``type=``) may import a light library module inside the function (it runs while
  parsing a real command line, never for ``--help``).
* **Every flag has help text, and it shows the default of its command**:
  :class:`HelpFormatter` appends ``(default: VALUE)`` unless the text already speaks of
  its default; where the default depends on other flags, the text says so precisely
  (``default: step/64``).  A command that changes a shared default
  (``parser.set_defaults(kappa=0.1)``) shows its own value.  A flag spelled the same in
  two commands means the same thing in both.
"""

from __future__ import annotations

import argparse
import importlib
import re
import sys
from collections.abc import Callable, Iterable
from typing import Any

from floquet_breathers.cli.interrupt import Interruptible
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


def shown_default(value: Any) -> str:
    """A default as the help shows it: floats to 6 significant digits, sequences as a
    comma list (``none`` when empty)."""
    if isinstance(value, bool):
        return str(value)
    if isinstance(value, float):
        return f"{value:.6g}"
    if isinstance(value, list | tuple):
        return ",".join(shown_default(v) for v in value) or "none"
    return str(value)


def takes_value(action: argparse.Action) -> bool:
    """A visible flag that takes a value (not a switch, not hidden)."""
    return bool(action.option_strings) and action.nargs != 0 and action.help not in (
        None, argparse.SUPPRESS)


def shows_default(action: argparse.Action) -> bool:
    """True for the flags whose help must show a default: those that take a value, have
    a default other than None, and are not hidden."""
    return takes_value(action) and action.default not in (None, argparse.SUPPRESS)


class HelpFormatter(argparse.HelpFormatter):
    """Help whose every value flag shows its default: ``(default: VALUE)`` is appended
    unless the text already speaks of its default (e.g. ``default: step/64``)."""

    def _get_help_string(self, action: argparse.Action) -> str:
        text = action.help or ""
        if "default" in text:
            return text
        if shows_default(action):
            text += " (default: %(default)s)"
        elif takes_value(action) and action.default is None:
            text += " (default: none)"  # not given: the flag's quantity is not set
        return text

    def _expand_help(self, action: argparse.Action) -> str:
        # argparse's own expansion, with the default in its readable form
        params = {k: v for k, v in vars(action).items() if v is not argparse.SUPPRESS}
        params["prog"] = self._prog
        for name, value in params.items():
            if hasattr(value, "__name__"):
                params[name] = value.__name__
        if "default" in params:
            params["default"] = shown_default(action.default)
        if params.get("choices") is not None:
            params["choices"] = ", ".join(str(c) for c in params["choices"])
        return self._get_help_string(action) % params


def resolve_command(target: str) -> Callable[[argparse.Namespace], int]:
    """The runner ``"<module>:<function>"`` of this package (e.g.
    ``"simulate_cmd:run_simulate"``), imported now: after parsing, so that ``--help``
    never imports the numerics."""
    module, _, name = target.partition(":")
    return getattr(importlib.import_module(f"floquet_breathers.cli.{module}"), name)


class Parser(argparse.ArgumentParser):
    """ArgumentParser whose errors are one line (``error: ...``, exit code 2), with no
    abbreviated flags (so a flag given explicitly can be told from a default) and with
    every default shown in the help (:class:`HelpFormatter`)."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        kwargs.setdefault("allow_abbrev", False)
        kwargs.setdefault("formatter_class", HelpFormatter)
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
    :func:`show_progress` and stderr is a terminal, nothing otherwise; each step it is
    told of first raises a Ctrl-C whose exception was lost (:mod:`.interrupt`)."""
    return Interruptible(terminal_progress(show_progress(args), sys.stderr))


__all__ = ["CommandError", "HelpFormatter", "NumericalTrouble", "Parser", "add_quiet_arguments",
           "cli_progress", "explicit_dests", "given", "notify", "resolve_command",
           "show_progress", "shown_default", "shows_default", "takes_value", "warn"]
