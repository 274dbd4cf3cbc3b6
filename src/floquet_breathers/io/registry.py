"""Which loader reads which kind of result file: ``kind`` attribute -> reader.

Every result file carries its ``kind`` (:mod:`floquet_breathers.io.hdf5`).  A
:class:`KindRegistry` maps each kind to its reader, named as ``"module:attribute"``
(e.g. ``"floquet_breathers.continuation.branch:Branch.load"``) and imported only when a
file of that kind is read, so this base module imports nothing above it; the package
root registers the toolkit's kinds and exposes :func:`floquet_breathers.load`.
"""

from __future__ import annotations

import importlib
import os
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import Any

from floquet_breathers.io.hdf5 import ResultFileError, open_result

Loader = Callable[[Path], Any]


def file_kind(path: str | os.PathLike[str]) -> str:
    """The ``kind`` attribute of the result file ``path`` (:class:`ResultFileError` when
    the file is missing, not HDF5 or has no kind)."""
    with open_result(path) as handle:
        kind = handle.attrs.get("kind")
    if kind is None:
        raise ResultFileError(f"{path}: has no 'kind' attribute, so it was not written by "
                              "floquet-breathers")
    return kind.decode() if isinstance(kind, bytes) else str(kind)


class KindRegistry:
    """Kind -> reader; :meth:`load` dispatches on the file's ``kind``."""

    def __init__(self, entries: Iterable[tuple[str, str | Loader]] = ()):
        self._readers: dict[str, str | Loader] = {}
        for kind, reader in entries:
            self.register(kind, reader)

    def register(self, kind: str, reader: str | Loader) -> None:
        """Read files of ``kind`` with ``reader``: a callable ``reader(path)`` or its
        ``"module:attribute"`` name (imported on first use)."""
        self._readers[kind] = reader

    @property
    def kinds(self) -> tuple[str, ...]:
        return tuple(sorted(self._readers))

    def reader(self, kind: str) -> Loader:
        """The reader of ``kind`` (``KeyError`` when none is registered)."""
        reader = self._readers[kind]
        if isinstance(reader, str):
            module, _, attribute = reader.partition(":")
            target: Any = importlib.import_module(module)
            for part in attribute.split("."):
                target = getattr(target, part)
            reader = self._readers[kind] = target
        return reader

    def load(self, path: str | os.PathLike[str]) -> Any:
        """The object stored in ``path``, of the type its ``kind`` names.

        Raises :class:`ResultFileError` naming the file and the kinds known when the file
        holds another kind (or none).
        """
        path = Path(path)
        kind = file_kind(path)
        if kind not in self._readers:
            raise ResultFileError(f"{path}: holds a {kind!r}, which no reader knows; the kinds "
                                  f"known are {', '.join(self.kinds)}")
        return self.reader(kind)(path)


__all__ = ["KindRegistry", "Loader", "file_kind"]
