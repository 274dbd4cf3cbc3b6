"""Which code made a result: package version and git commit of the source tree.

:func:`code_version` is stored in every result file (attribute ``code_version``,
:mod:`floquet_breathers.io.hdf5`) so a data file can be matched with the code that made
it (``reproduce`` recomputes on a mismatch).  The git commit is that of the checkout
holding this package's source (an editable install); ``+dirty`` marks uncommitted
changes under the package folder.  Outside a git checkout only the version is known.
"""

from __future__ import annotations

import functools
import subprocess
from pathlib import Path

from floquet_breathers._version import __version__

_PACKAGE_DIR = Path(__file__).resolve().parent.parent


def _git(*args: str) -> str | None:
    try:
        done = subprocess.run(["git", "-C", str(_PACKAGE_DIR), *args], capture_output=True,
                              text=True, timeout=10, check=False)
    except (OSError, subprocess.SubprocessError):
        return None
    return done.stdout.strip() if done.returncode == 0 else None


def package_version() -> str:
    """The installed package version (:mod:`floquet_breathers._version`)."""
    return __version__


@functools.lru_cache(maxsize=1)
def git_commit() -> str | None:
    """Commit (40 hex digits, ``+dirty`` when the package has uncommitted changes) of the
    checkout this package's source lives in, or None (not a git checkout, no git)."""
    # the package must be tracked by that checkout (not a copy inside some other repo)
    if _git("ls-files", "--error-unmatch", str(Path(__file__).resolve())) is None:
        return None
    commit = _git("rev-parse", "HEAD")
    if not commit:
        return None
    status = _git("status", "--porcelain", "--untracked-files=no", "--", str(_PACKAGE_DIR))
    return commit + ("+dirty" if status else "")


def code_version() -> str:
    """``<version>`` or ``<version> git <commit>[+dirty]``."""
    commit = git_commit()
    return package_version() if commit is None else f"{package_version()} git {commit}"


__all__ = ["code_version", "git_commit", "package_version"]
