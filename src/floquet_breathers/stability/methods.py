"""How :func:`~floquet_breathers.stability.floquet_spectrum` gets the Floquet operator:
method objects (:class:`Dense`, :class:`Krylov`, :class:`Given`) and their string forms.

* :class:`Dense` - the whole monodromy ``M`` (``S_s M`` for a traveling orbit) from the
  exact tangent map of the scheme, and all ``2N`` multipliers;
* :class:`Krylov` - matrix-free (:mod:`.krylov`): the ``k`` multipliers of largest
  modulus, those nearest +1 and -1 and the localized modes, for large lattices;
* :class:`Given` - the operator is already known (e.g. the solver's last Newton matrix):
  only the orbit is integrated, for its periodicity defect.

The strings of the CLI and of older code map onto them (:func:`resolve_method`):
``"dense"`` -> ``Dense()``, ``"krylov"`` -> ``Krylov(n_multipliers)``, ``"auto"`` ->
``Krylov`` above :data:`.krylov.AUTO_KRYLOV_SITES` sites (not for the extended system),
else ``Dense()``; the older keyword ``operator=M`` is ``Given(M)``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from floquet_breathers.stability.krylov import DEFAULT_COUNT, choose_method


@dataclass(frozen=True)
class Dense:
    """The whole Floquet operator and all ``2N`` multipliers."""


@dataclass(frozen=True)
class Krylov:
    """Matrix-free: the ``k`` multipliers of largest modulus (plus those nearest +-1 and
    the localized modes)."""

    k: int = DEFAULT_COUNT

    def __post_init__(self) -> None:
        if isinstance(self.k, bool) or not isinstance(self.k, int | np.integer) or self.k < 1:
            raise ValueError(f"Krylov(k): k must be a positive integer, got {self.k!r}")


@dataclass(frozen=True, eq=False)
class Given:
    """The Floquet operator ``S_s M`` (``M`` for a stationary orbit, ``2N x 2N``) of this
    orbit on this grid, already known."""

    operator: np.ndarray = field(repr=False)


#: What ``method=`` takes: a method object or its string form.
SpectrumMethod = Dense | Krylov | Given
METHOD_NAMES = ("auto", "dense", "krylov")


def resolve_method(method: SpectrumMethod | str, n_sites: int, extended: bool = False,
                   operator: np.ndarray | None = None,
                   n_multipliers: int | None = None) -> SpectrumMethod:
    """The method object of ``method`` (module docstring), given the older keywords
    ``operator`` and ``n_multipliers`` of the string forms.

    Raises ``TypeError`` when a method object comes with an older keyword, ``ValueError``
    for an unknown string or a method that cannot do what is asked (the extended system
    and a given operator are dense).
    """
    if not isinstance(method, str):
        if not isinstance(method, Dense | Krylov | Given):
            raise TypeError(f"method must be Dense(), Krylov(k), Given(operator) or one of "
                            f"{METHOD_NAMES}, got {method!r}")
        if operator is not None or n_multipliers is not None:
            raise TypeError("operator= and n_multipliers= belong to the string methods; with "
                            "a method object pass Given(operator) or Krylov(k)")
        chosen: SpectrumMethod = method
    else:
        name = choose_method(method, n_sites)
        if method == "auto" and (extended or operator is not None):
            name = "dense"
        if name == "krylov":
            if extended or operator is not None:
                raise ValueError("method='krylov' is matrix-free: the extended system and a "
                                 "given operator need method='dense'")
            chosen = Krylov(DEFAULT_COUNT if n_multipliers is None else int(n_multipliers))
        else:
            chosen = Dense() if operator is None else Given(np.asarray(operator, float))
    if extended and not isinstance(chosen, Dense):
        raise ValueError("the extended system (extended=True) is dense only: use Dense()")
    return chosen


__all__ = ["METHOD_NAMES", "Dense", "Given", "Krylov", "SpectrumMethod", "resolve_method"]
