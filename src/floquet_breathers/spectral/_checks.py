"""Input checks shared by the band-structure modules (clear errors, never a silent NaN)."""

from __future__ import annotations

import math
from collections.abc import Iterable
from typing import Any

import numpy as np

from floquet_breathers.model.params import ParameterError


def real_number(name: str, value: Any) -> float:
    """``value`` as a finite float, else a :class:`ParameterError` naming ``name``."""
    try:
        number = float(value)
    except (TypeError, ValueError) as exc:
        raise ParameterError(f"{name} must be a real number, got {value!r}") from exc
    if not math.isfinite(number):
        raise ParameterError(f"{name} must be finite, got {value!r}")
    return number


def wavenumbers(q: Any, *, one_dimensional: bool = False) -> np.ndarray:
    """Wave numbers as a float array (1-D when asked; a scalar becomes shape (1,))."""
    try:
        array = np.asarray(q, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ParameterError(f"q must be real wave numbers, got {q!r}") from exc
    if one_dimensional:
        array = np.atleast_1d(array)
        if array.ndim != 1:
            raise ParameterError(f"q must be a 1-D array of wave numbers, got shape {array.shape}")
    if array.size == 0:
        raise ParameterError("q is empty; give at least one wave number")
    if not np.all(np.isfinite(array)):
        raise ParameterError("q has non-finite entries; pass finite wave numbers")
    return array


def model_numbers(kappa: Any, omega0: Any, Omega: Any = 0.0, h: Any = 0.0
                  ) -> tuple[float, float, float, float]:
    """Validated (kappa >= 0, omega0 > 0, Omega >= 0, h)."""
    kappa = real_number("kappa", kappa)
    omega0 = real_number("omega0", omega0)
    Omega = real_number("Omega", Omega)
    h = real_number("h", h)
    if kappa < 0:
        raise ParameterError(f"kappa must be >= 0, got {kappa}")
    if omega0 <= 0:
        raise ParameterError(f"omega0 must be > 0, got {omega0}")
    if Omega < 0:
        raise ParameterError(
            f"Omega must be >= 0, got {Omega} (a negative Omega is the same modulation "
            "with h -> -h, phi -> -phi)")
    return kappa, omega0, Omega, h


def modulation_depth(delta: Any, omega0: float) -> float:
    """Validated delta with 0 <= delta < omega0^2 (as :class:`LatticeParams` requires)."""
    delta = real_number("delta", delta)
    if delta < 0:
        raise ParameterError(
            f"delta must be >= 0, got {delta}; a negative depth is the same modulation "
            "shifted by half a period (use phi -> phi + pi, which leaves the bands unchanged)")
    if delta >= omega0**2:
        raise ParameterError(
            f"delta = {delta} must be < omega0^2 = {omega0**2:g} so that the on-site "
            "stiffness omega0^2 + delta cos(theta) stays positive")
    return delta


def orders_list(orders: Iterable[Any]) -> list[int]:
    """Replica orders as a list of Python ints (rejects non-integers)."""
    try:
        items = list(orders)
    except TypeError as exc:
        raise ParameterError(f"orders must be a sequence of integers, got {orders!r}") from exc
    out = []
    for item in items:
        if isinstance(item, bool) or not float(item).is_integer():
            raise ParameterError(f"orders must be integers, got {item!r}")
        out.append(int(item))
    if not out:
        raise ParameterError("orders is empty; give at least one replica order m")
    return out


def branch_sign(branch: Any) -> int:
    """+1 (positive-frequency branch) or -1."""
    if branch not in (1, -1):
        raise ParameterError(f"branch must be +1 or -1, got {branch!r}")
    return int(branch)
