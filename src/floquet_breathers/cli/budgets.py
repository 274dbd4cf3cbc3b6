"""Budgets: :func:`check_budget` refuses runs whose step count or memory exceed
``FLOQUET_BREATHERS_MAX_STEPS`` / ``FLOQUET_BREATHERS_MAX_MEMORY``."""

from __future__ import annotations

import math
import os
from typing import Any

from floquet_breathers.cli.numbers import (
    parse_number,
)
from floquet_breathers.cli.parser import (
    CommandError,
)

# -- budgets ----------------------------------------------------------------------------------
MAX_STEPS_ENV = "FLOQUET_BREATHERS_MAX_STEPS"
MAX_MEMORY_ENV = "FLOQUET_BREATHERS_MAX_MEMORY"
DEFAULT_MAX_STEPS = 2e9
DEFAULT_MAX_MEMORY = 8 * 2**30
_UNITS = {"": 1, "k": 2**10, "m": 2**20, "g": 2**30, "t": 2**40}


def _limit(env: str, default: float, memory: bool) -> float:
    text = os.environ.get(env, "").strip()
    if not text:
        return default
    unit = text[-1].lower() if memory and text[-1].lower() in _UNITS else ""
    try:
        value = parse_number(text[:-1] if unit else text) * _UNITS[unit]
    except ValueError:
        raise CommandError(f"environment variable {env}={text!r} is not a number"
                           + (" (bytes, or e.g. 16G)" if memory else "")) from None
    return value


def _bytes(n: float) -> str:
    for unit, size in (("TiB", 2**40), ("GiB", 2**30), ("MiB", 2**20), ("KiB", 2**10)):
        if n >= size:
            return f"{n / size:.3g} {unit}"
    return f"{n:.0f} B"


def check_budget(what: str, *, steps: float | None = None, memory: float | None = None,
                 fix: str = "") -> None:
    """Refuse a run of more than ``FLOQUET_BREATHERS_MAX_STEPS`` time steps (default 2e9)
    or more than ``FLOQUET_BREATHERS_MAX_MEMORY`` bytes of arrays (default 8 GiB),
    with the estimate, the limit and how to raise it."""
    if steps is not None:
        limit = _limit(MAX_STEPS_ENV, DEFAULT_MAX_STEPS, memory=False)
        if not math.isfinite(steps) or steps > limit:
            raise CommandError(f"{what} needs about {steps:.3g} time steps, more than the limit "
                               f"{limit:.3g}; {fix + '; ' if fix else ''}or raise the limit "
                               f"with {MAX_STEPS_ENV}=...")
    if memory is not None:
        limit = _limit(MAX_MEMORY_ENV, DEFAULT_MAX_MEMORY, memory=True)
        if not math.isfinite(memory) or memory > limit:
            raise CommandError(f"{what} needs about {_bytes(memory)} of memory, more than the "
                               f"limit {_bytes(limit)}; {fix + '; ' if fix else ''}or raise "
                               f"the limit with {MAX_MEMORY_ENV}=... (e.g. 32G)")


#: Dense 2N x 2N float64 matrices a full-form shooting Newton step holds at once: the
#: identity columns it integrates, the tangent map, the Jacobian and the two SVD factors.
SHOOTING_MATRICES = 5
#: The same for the reduced (symmetric) form: 2N x N columns and tangent, an N x N
#: Jacobian and its two SVD factors, 7/4 of a 2N x 2N matrix, rounded up.
REDUCED_SHOOTING_MATRICES = 2


def memory_estimate(N: int, *, samples: float = 0.0, bytes_per_site_sample: int = 0,
                    dense_matrices: float = 0) -> float:
    r"""Bytes of arrays a run on ``N`` sites holds: ``samples`` rows of
    ``bytes_per_site_sample`` per site, and ``dense_matrices`` matrices of size
    2N x 2N,

    .. math:: B = s N b + m (2N)^2 \cdot 8.
    """
    return float(samples) * N * bytes_per_site_sample + dense_matrices * 8.0 * (2.0 * N) ** 2


def check_memory(what: str, N: int, fix: str, **estimate: Any) -> None:
    """Refuse, before any allocation, a run whose :func:`memory_estimate` (``estimate``: its
    keyword arguments) exceeds the memory budget (:func:`check_budget`)."""
    check_budget(what, memory=memory_estimate(N, **estimate), fix=fix)


__all__ = ["DEFAULT_MAX_MEMORY", "DEFAULT_MAX_STEPS", "MAX_MEMORY_ENV", "MAX_STEPS_ENV",
           "REDUCED_SHOOTING_MATRICES", "SHOOTING_MATRICES", "check_budget", "check_memory",
           "memory_estimate"]
