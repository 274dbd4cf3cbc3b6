"""Output flags: declared with :func:`add_output_flag`; ``main`` checks every given
output path and locks it before the command computes anything."""

from __future__ import annotations

import argparse
import os
import tempfile
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from floquet_breathers.cli.model_flags import (
    flag_of,
)
from floquet_breathers.cli.parser import (
    CommandError,
)


# -- output paths -----------------------------------------------------------------------------
@dataclass(frozen=True)
class OutputSpec:
    """An output flag: its dest, ``"file"`` or ``"folder"``, and the lock file name
    inside a folder (a file's lock is ``<file>.lock``)."""

    dest: str
    kind: str = "file"
    lock_name: str | None = None
    figure: bool = False

    @property
    def flag(self) -> str:
        return flag_of(self.dest)


def output_path(text: str) -> Path:
    """argparse ``type=`` of an output flag: a non-empty path (``''`` would silently be
    the current folder)."""
    if not str(text).strip():
        raise argparse.ArgumentTypeError("empty path; give a file or folder name")
    return Path(text)


def add_output_flag(parser: argparse.ArgumentParser, group: Any, flag: str, help: str,
                    kind: str = "file", lock_name: str | None = None, **kwargs: Any) -> None:
    """Declare an output path flag; ``main`` checks and locks it before computing.

    ``--plot`` is a figure: its suffix must be a format matplotlib writes
    (:func:`check_figure_path`)."""
    figure = kwargs.pop("figure", flag == "--plot")
    action = group.add_argument(flag, type=output_path, default=kwargs.pop("default", None),
                                metavar=kwargs.pop("metavar", "DIR" if kind == "folder"
                                                   else "FILE"), help=help, **kwargs)
    specs = tuple(parser.get_default("outputs") or ())
    parser.set_defaults(outputs=(*specs, OutputSpec(action.dest, kind, lock_name, figure)))


def figure_formats() -> tuple[str, ...]:
    """The file suffixes matplotlib can write (``png``, ``pdf``, ``svg``, ...)."""
    from matplotlib.backend_bases import FigureCanvasBase

    return tuple(sorted(FigureCanvasBase.get_supported_filetypes()))


def check_figure_path(flag: str, path: Path) -> None:
    """Refuse a figure path whose suffix matplotlib cannot write, before any computing.

    A path without a suffix is refused too (matplotlib would write ``<path>.png`` and
    the reported name would be wrong)."""
    suffix = Path(path).suffix.lower().lstrip(".")
    formats = figure_formats()
    if suffix in formats:
        return
    shown = ", ".join(formats)
    if not suffix:
        raise CommandError(f"{flag} {path} has no suffix; give the format, e.g. {path}.png "
                           f"(one of {shown})")
    raise CommandError(f"{flag} {path}: matplotlib cannot write .{suffix} figures; use one "
                       f"of {shown}, e.g. {Path(path).with_suffix('.png')}")


def check_distinct_outputs(named: Iterable[tuple[str, Path]]) -> None:
    """Refuse two output flags of one command that name the same file (the second would
    overwrite the first)."""
    seen: dict[Path, str] = {}
    for flag, path in named:
        key = Path(os.path.abspath(path))
        if key in seen:
            raise CommandError(f"{seen[key]} and {flag} both name {path}; give each output "
                               "its own file")
        seen[key] = flag


def add_lock_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--wait-lock", action="store_true",
                        help="if another run writes the same output, wait for it instead of "
                             "refusing")


def check_output_path(flag: str, path: Path, kind: str = "file") -> None:
    """Refuse an output path that cannot be written, before any computing.

    A file must not be a folder, its parent must be (or become) a folder, and the
    nearest existing parent must accept a new file (probed by creating and removing a
    temporary file, which also catches read-only and pseudo file systems like /proc).
    """
    path = Path(path)
    if str(path) == "":
        raise CommandError(f"{flag} is empty; give a file name")
    if kind == "file" and path.is_dir():
        raise CommandError(f"{flag} {path} is a directory; give a file name such as "
                           f"{path / 'result.h5'}")
    if kind == "folder" and path.exists() and not path.is_dir():
        raise CommandError(f"{flag} {path} is a file; give a folder (new or existing)")
    start = path if kind == "folder" else path.parent
    probe = start if str(start) else Path(".")
    while not probe.exists():
        if probe.parent == probe:
            break
        probe = probe.parent
    if not probe.is_dir():
        raise CommandError(f"{flag} {path}: {probe} is a file, not a folder; choose a path in "
                           "a folder")
    try:
        fd, name = tempfile.mkstemp(prefix=".floquet-probe.", dir=probe)
    except OSError as exc:
        raise CommandError(f"{flag} {path}: cannot write in {probe} ({exc.strerror}); choose "
                           "a writable folder") from None
    os.close(fd)
    os.unlink(name)


__all__ = ["OutputSpec", "add_lock_arguments", "add_output_flag", "check_distinct_outputs",
           "check_figure_path", "check_output_path", "figure_formats", "output_path"]
