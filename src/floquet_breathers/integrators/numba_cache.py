"""Where numba keeps the compiled kernels, also for a system-wide (read-only) install.

numba caches a ``cache=True`` function next to its source (``__pycache__``) or in the
user-wide folder ``~/.cache/numba``; when neither can be written (a package folder owned
by root and a read-only HOME) the decorator itself raises ``cannot cache function ...: no
locator available`` and the import dies.  :func:`configure` asks numba's own locators
first, in numba's order, and only when none of them can write it points
``numba.config.CACHE_DIR`` (what ``NUMBA_CACHE_DIR`` sets) to the first writable of

1. ``$XDG_CACHE_HOME/floquet-breathers/numba`` (default ``~/.cache/...``),
2. a per-user folder in the temporary directory;

and when none is writable either, the kernels are compiled without a disk cache (every
process compiles them again).  :data:`NOTE` says what was chosen (the command line shows
it as a note); it is None when numba's own places work or ``NUMBA_CACHE_DIR`` is set.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

from numba.core import caching, config

#: What :func:`configure` chose when numba's own cache places were not writable, or None.
NOTE: str | None = None


def _probe() -> None:  # a function whose source file stands for the kernels' file
    pass


def _numba_can_cache(source: str) -> bool:
    """True when numba finds a writable cache place for functions of ``source``."""
    for locator in (caching.UserProvidedCacheLocator, caching.InTreeCacheLocator,
                    caching.UserWideCacheLocator):
        try:
            if locator.from_function(_probe, source) is not None:
                return True
        except OSError:  # numba lets some of these through on exotic file systems
            continue
    return False


def _writable(folder: Path) -> bool:
    """numba's own test (``_CacheLocator.ensure_cache_path``): create it, write a file."""
    try:
        folder.mkdir(parents=True, exist_ok=True)
        tempfile.TemporaryFile(dir=folder).close()
    except OSError:
        return False
    return True


def fallback_folders() -> list[Path]:
    """The folders tried, in order, when numba's own cache places are not writable."""
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    user = getattr(os, "getuid", lambda: os.getpid())()
    return [Path(base) / "floquet-breathers" / "numba",
            Path(tempfile.gettempdir()) / f"floquet-breathers-numba-{user}"]


def configure(source: str) -> bool:
    """Make sure the kernels of ``source`` can be compiled; returns whether they may use
    numba's disk cache (``cache=`` of their decorators).  Sets :data:`NOTE`."""
    global NOTE
    if _numba_can_cache(source):
        return True
    for folder in fallback_folders():
        if _writable(folder):
            config.CACHE_DIR = str(folder)
            NOTE = (f"numba cannot cache the compiled kernels beside the package or in the "
                    f"user cache; caching them in {folder} (set NUMBA_CACHE_DIR to choose)")
            return True
    NOTE = ("numba finds no writable cache folder (package folder, HOME and the temporary "
            "folder are read-only): the kernels are compiled in every run (set "
            "NUMBA_CACHE_DIR to a writable folder to keep them)")
    return False


__all__ = ["NOTE", "configure", "fallback_folders"]
