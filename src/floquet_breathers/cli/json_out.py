"""Finiteness and JSON output: :func:`print_json` prints one JSON object and refuses
non-finite numbers."""

from __future__ import annotations

import json
import math
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

import numpy as np

from floquet_breathers.cli.parser import (
    NumericalTrouble,
)
from floquet_breathers.io.finite import nonfinite_entries


# -- finiteness and JSON ----------------------------------------------------------------------
def require_finite(what: str, value: Any, advice: str = "") -> None:
    """Raise :class:`NumericalTrouble` when ``value`` holds a non-finite number."""
    bad = nonfinite_entries(value)
    if bad:
        shown = ", ".join(bad[:4]) + (f" and {len(bad) - 4} more" if len(bad) > 4 else "")
        raise NumericalTrouble(f"{what} holds non-finite numbers ({shown}); nothing reported as "
                               f"ok{'; ' + advice if advice else ''}")


def to_jsonable(value: Any) -> Any:
    """Numbers, arrays, paths and nested containers as plain JSON values."""
    if isinstance(value, Mapping):
        return {str(k): to_jsonable(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [to_jsonable(v) for v in value]
    if isinstance(value, np.ndarray):
        return to_jsonable(value.tolist())
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, complex):
        return [to_jsonable(value.real), to_jsonable(value.imag)]
    if isinstance(value, Path):
        return str(value)
    return value


def print_json(value: Mapping[str, Any]) -> None:
    """Print one JSON object; non-finite numbers are refused (:class:`NumericalTrouble`)."""
    require_finite("the JSON output", value)
    print(json.dumps(to_jsonable(value), indent=2, allow_nan=False))


def nan_to_none(value: float | None) -> float | None:
    """``None`` for a not-applicable NaN (e.g. no Newton matrix), else the float."""
    if value is None:
        return None
    value = float(value)
    return None if math.isnan(value) else value


def not_computed_as_null(value: Any, keys: Iterable[str]) -> Any:
    """``value`` with the NaN entries under ``keys`` (placeholders of quantities that were
    not computed, e.g. ``max_abs`` without a spectrum) replaced by None (JSON null)."""
    keys = set(keys)

    def clean(v: Any, inside: bool) -> Any:
        if isinstance(v, Mapping):
            return {k: clean(x, inside or k in keys) for k, x in v.items()}
        if isinstance(v, list | tuple | np.ndarray):
            return [clean(x, inside) for x in (v.tolist() if isinstance(v, np.ndarray) else v)]
        if inside and isinstance(v, float | np.floating) and math.isnan(v):
            return None
        return v

    return clean(value, False)


def print_written(files: Mapping[str, Any]) -> None:
    """One ``  wrote NAME: PATH`` line per file a command wrote (its text output's end)."""
    for name, path in files.items():
        print(f"  wrote {name}: {path}")


__all__ = ["nan_to_none", "not_computed_as_null", "print_json", "print_written",
           "require_finite", "to_jsonable"]
