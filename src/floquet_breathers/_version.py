"""The package version, a leaf module (it imports nothing of the package).

Every layer may read it (``io`` stamps it into result files, ``cli`` prints it) without
importing the package root, which sits above all layers (it re-exports their entry points).
"""

from __future__ import annotations

from importlib.metadata import PackageNotFoundError, version

try:
    __version__: str = version("floquet-breathers")
except PackageNotFoundError:  # running from a source tree without installation
    __version__ = "0.0.0+unknown"

__all__ = ["__version__"]
