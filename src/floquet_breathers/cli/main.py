"""The ``floquet-breathers`` command: a thin layer that parses, calls the library, prints.

Around every subcommand :func:`main` does what all of them share, in this order:

1. parse (a bad flag: one line ``error: ...``, exit code 2, nothing written);
2. apply ``--threads`` (every command has it); check every output path the command
   declared (:func:`common.add_output_flag`) and take its lock (``<output>.lock``;
   another live writer: refuse with its PID, exit 2, or wait with ``--wait-lock``),
   before any computing;
3. run the command; refused input and numerical trouble (a blow-up, non-finite
   numbers) end in ``error: ...`` with exit code 2, Ctrl-C in ``interrupted; kept ...``
   with exit code 130 (SIGTERM: 143), a closed output pipe silently;
4. release the locks on every exit path and remove the folders it created for outputs
   that stayed empty.
"""

from __future__ import annotations

import argparse
import contextlib
import importlib
import os
import sys
import traceback
from pathlib import Path
from typing import Any

from floquet_breathers._version import __version__
from floquet_breathers.cli.interrupt import Terminated, raise_if_requested, stop_requests
from floquet_breathers.cli.model_flags import check_one_quantity
from floquet_breathers.cli.numbers import add_threads_argument, apply_threads_argument
from floquet_breathers.cli.outputs import (
    OutputSpec,
    check_distinct_outputs,
    check_figure_path,
    check_output_path,
)
from floquet_breathers.cli.parser import (
    CommandError,
    NumericalTrouble,
    Parser,
    explicit_dests,
    notify,
    resolve_command,
)

#: Commands of this package; ``<name>_args.py`` defines ``register(subparsers)``, which
#: adds the command's parser and sets ``func`` to ``"<name>_cmd:<runner>"``: the runner,
#: imported only after parsing (:func:`~.parser.resolve_command`), is called with the
#: parsed namespace and returns an exit code.
COMMAND_MODULES = [
    "params",
    "simulate",
    "reproduce",
    "bands",
    "breather",
    "dispersion",
    "thermalize",
    "continue",
    "panorama",
    "stability_map",
    "traveling",
    "response",
]

__all__ = ["CommandError", "NumericalTrouble", "build_parser", "main"]

#: Exit codes.
EXIT_REFUSED = 2
EXIT_INTERRUPTED = 130
EXIT_TERMINATED = 143


def command_name(module: str) -> str:
    """The command of a module of :data:`COMMAND_MODULES` (``stability_map``:
    ``stability-map``)."""
    return module.replace("_", "-")


def build_parser(command: str | None = None) -> argparse.ArgumentParser:
    """The parser of every command; with ``command``, the flags of that one only (the
    others are bare names), so that parsing a command line imports the flag modules of
    its own command alone (``params`` reads the lab defaults from the model, which loads
    numpy); ``command=""`` declares no command's flags (for ``--version``)."""
    parser = Parser(
        prog="floquet-breathers",
        description="Floquet breathers in space-time modulated nonlinear lattices.",
    )
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in COMMAND_MODULES:
        if command is None or command_name(name) == command:
            module = importlib.import_module(f"floquet_breathers.cli.{name}_args")
            module.register(subparsers)
        else:
            subparsers.add_parser(command_name(name))
    for sub in subparsers.choices.values():  # one --threads flag, the same in every command
        add_threads_argument(sub)
    parser.set_defaults(commands=subparsers.choices)
    return parser


def _named_command(argv: list[str]) -> str | None:
    """The command whose flags parsing ``argv`` needs (:func:`build_parser`): the one it
    names first, none for a bare ``--version``, every one otherwise (the top-level help
    lists them all)."""
    if argv and argv[0] in {command_name(name) for name in COMMAND_MODULES}:
        return argv[0]
    return "" if argv == ["--version"] else None


def _missing_parents(path: Path) -> list[Path]:
    """The folders ``mkdir -p path`` would create, deepest first."""
    out = []
    path = path.absolute()
    while not path.exists() and path.parent != path:
        out.append(path)
        path = path.parent
    return out


class _Outputs:
    """Checked and locked outputs of one command run."""

    def __init__(self, args: argparse.Namespace):
        self.args = args
        self.specs: list[OutputSpec] = [s for s in getattr(args, "outputs", ()) or ()
                                        if getattr(args, s.dest, None) is not None]
        self.created: list[Path] = []
        self.stack = contextlib.ExitStack()

    def check(self) -> None:
        for spec in self.specs:
            check_output_path(spec.flag, getattr(self.args, spec.dest), spec.kind)
        check_distinct_outputs((s.flag, getattr(self.args, s.dest)) for s in self.specs)
        for spec in self.specs:
            if spec.figure:
                check_figure_path(spec.flag, getattr(self.args, spec.dest))

    def lock(self) -> None:
        from floquet_breathers.io.lock import OutputLock

        wait = bool(getattr(self.args, "wait_lock", False))
        command = "floquet-breathers " + " ".join(getattr(self.args, "argv", []))
        seen = set()
        for spec in self.specs:
            path = Path(getattr(self.args, spec.dest))
            folder = path if spec.kind == "folder" else path.parent
            self.created += [p for p in _missing_parents(folder) if p not in self.created]
            if spec.kind == "folder":
                lock = OutputLock(path, wait=wait, command=command,
                                  lock_file=path / f"{spec.lock_name or '.folder'}.lock",
                                  note=lambda text: notify(self.args, text), folder=True)
            else:
                lock = OutputLock(path, wait=wait, command=command,
                                  note=lambda text: notify(self.args, text))
            if lock.path.absolute() in seen:
                continue
            seen.add(lock.path.absolute())
            self.stack.enter_context(lock)

    def kept(self) -> str:
        parts = []
        for spec in self.specs:
            path = Path(getattr(self.args, spec.dest))
            if spec.kind == "folder" and path.is_dir():
                n = len([p for p in path.rglob("*.h5") if not p.name.startswith(".")])
                parts.append(f"{path} ({n} finished result files)")
            elif path.is_file():
                parts.append(str(path))
        return ", ".join(parts) if parts else "nothing written"

    def close(self) -> None:
        self.stack.close()
        for folder in self.created:  # deepest first: only the ones left empty
            with contextlib.suppress(OSError):
                folder.rmdir()


#: ValueErrors of numpy / scipy whose own text names no cause: non-finite or extreme
#: numbers reached their linear algebra.
_RAW_NUMERICAL = ("array must not contain infs or NaNs",)


def _numerical_failure(exc: Exception) -> str | None:
    """The message of a numerical failure raised by numpy / scipy themselves (a
    LinAlgError such as "SVD did not converge", a check for non-finite input), or None
    for the library's own messages (which name the input and the fix)."""
    import numpy as np

    if not (isinstance(exc, np.linalg.LinAlgError) or str(exc) in _RAW_NUMERICAL):
        return None
    return (f"the linear algebra of the solve failed ({exc}): its matrices hold non-finite "
            "or extreme numbers; nothing reported as ok; try a smaller step (--dt-max or "
            "--dt), less extreme parameters or another seed")


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    parser = build_parser(_named_command(argv))
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # a bad flag (message printed) or --help / --version
        return exc.code if isinstance(exc.code, int) else 0
    if not getattr(args, "func", None):
        parser.print_help()
        return 1
    args.argv = argv
    args.explicit = explicit_dests(args.commands[args.command], argv)
    # the numerics load only now, after parsing: --help and --version stay fast
    from floquet_breathers.integrators import numba_cache, threads

    run = resolve_command(args.func)
    if numba_cache.NOTE:  # a read-only install: where the compiled kernels are kept
        notify(args, numba_cache.NOTE)
    outputs = _Outputs(args)
    with stop_requests():
        return _run_guarded(run, args, outputs, threads)


def _run_guarded(run: Any, args: argparse.Namespace, outputs: _Outputs, threads: Any) -> int:
    """Step 2 to 4 of the module docstring: the command, its exit code and its one-line
    messages, and the clean-up on every exit path."""
    from floquet_breathers.integrators import IntegrationBlowUp
    from floquet_breathers.io.lock import LockBusy

    try:
        check_one_quantity(args)
        apply_threads_argument(args)
        outputs.check()
        outputs.lock()
        code = int(run(args) or 0)
        raise_if_requested()  # a Ctrl-C whose exception was lost on the way
        return code
    except (CommandError, NumericalTrouble, ValueError, LockBusy, IntegrationBlowUp) as exc:
        numerical = _numerical_failure(exc)
        if numerical is not None:
            print(f"error: {numerical}", file=sys.stderr)
            return EXIT_REFUSED
        # ValueError covers ParameterError and the library's input checks: their messages
        # name the bad input and the fix, so no traceback is shown; a blow-up's message
        # has the time and what to try.
        print(f"error: {exc}", file=sys.stderr)
        return EXIT_REFUSED
    except Terminated:
        print(f"terminated; kept {outputs.kept()}", file=sys.stderr)
        return EXIT_TERMINATED
    except KeyboardInterrupt:
        print(f"interrupted; kept {outputs.kept()}", file=sys.stderr)
        return EXIT_INTERRUPTED
    except BrokenPipeError:
        # the reader of stdout went away (e.g. `| head`): stop quietly
        with contextlib.suppress(OSError):
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, sys.stdout.fileno())
        return 141
    except OSError as exc:  # the file system failed us (disk full, permissions changed)
        print(f"error: {exc}; nothing was reported as done (check the disk and the output "
              "paths)", file=sys.stderr)
        return 1
    except Exception as exc:  # a bug: say so in one line, traceback only on request
        if os.environ.get("FLOQUET_BREATHERS_DEBUG"):
            traceback.print_exc()
        print(f"error: internal error {type(exc).__name__}: {exc} (a bug; rerun with "
              "FLOQUET_BREATHERS_DEBUG=1 for the traceback and report it)", file=sys.stderr)
        return 1
    finally:
        outputs.close()
        threads.set_threads(None)


if __name__ == "__main__":
    sys.exit(main())
