"""The integration flags of the commands that integrate the lattice: ``--scheme`` (the
symplectic scheme) and ``--dt-max`` (the largest step of a period); a flag module
(:mod:`.parser`)."""

from __future__ import annotations

from typing import Any

from floquet_breathers.cli.choices import DEFAULT_SCHEME, SCHEME_NAMES, SCHEME_ORDERS
from floquet_breathers.cli.numbers import POSITIVE


def add_scheme_argument(group: Any) -> None:
    """``--scheme``: the symplectic splitting scheme of every integration of the command."""
    orders = ", ".join(f"{name} {SCHEME_ORDERS[name]}" for name in SCHEME_NAMES)
    group.add_argument("--scheme", choices=SCHEME_NAMES, default=DEFAULT_SCHEME,
                       help=f"symplectic integration scheme, by its order: {orders}")


def add_dt_max_argument(group: Any, default: float = 0.05) -> None:
    """``--dt-max``: the steps of a period are the fewest with ``dt <= dt_max``."""
    group.add_argument("--dt-max", type=POSITIVE, default=default,
                       help="largest time step: a period is cut into the fewest equal steps "
                            "no longer than this")


__all__ = ["add_dt_max_argument", "add_scheme_argument"]
