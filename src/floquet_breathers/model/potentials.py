"""On-site potentials of a Klein-Gordon lattice, as data for the compiled kernels.

Every on-site potential enters the equations in one form (see
:mod:`floquet_breathers.model.params`)

.. math::

    V_n(u, t) = \\tfrac12 (a + c \\cos\\theta_n)\\, u^2 + (b_0 + b_1 \\cos\\theta_n)\\, G(u),
    \\qquad \\theta_n = h n - \\Omega t + \\phi ,

where ``G`` is the *shape* described here and ``(a, c, b0, b1)`` follow from the lattice
(the modulation depth and where the modulation acts).  The shapes:

=====================  =========================================  ============  ===========
name                   G(u)                                       parameters    even in u
=====================  =========================================  ============  ===========
``cantilever``         1/d0 - 1/sqrt(u^2 + d0^2) (magnetic term)  d0 (lattice)  yes
``linear``             omega0^2 u^2 / 2                           omega0        yes
``phi4(beta=..)``      u^2/2 + beta u^4/4                         beta          yes
``poly(c2=.., ...)``   sum_k c_k u^k / k, k = 2..8                c2 > 0, ...   if no odd k
``morse(D=.., b=..)``  D (1 - exp(-b u))^2                        D, b > 0      no
``sine-gordon``        1 - cos u                                  none          yes
user                   any V(u): numba-compilable functions       V, V', V''    checked
=====================  =========================================  ============  ===========

The cantilever shape carries the paper's magnetic term only (its harmonic part
``(omega0^2 - d1) u^2/2`` is the ``a`` of the form); every other shape is the whole
static potential (``a = 0, b0 = 1``).  A shape exposes numpy evaluations
(:meth:`Potential.value`, :meth:`Potential.slope`, :meth:`Potential.curvature`) and the
``kernel_kind`` / ``kernel_coefficients`` that the numba kernels of
:mod:`floquet_breathers.integrators.kernels` evaluate; a user potential brings its own
compiled functions.  Parsing (:func:`parse_potential`) never evaluates user text: it reads
a name and ``key=number`` pairs.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

Array = NDArray[np.float64]

#: Kernel codes of the built-in shapes (``integrators.kernels`` dispatches on them).
KIND_CANTILEVER = 0
KIND_POLY = 1
KIND_MORSE = 2
KIND_SINE_GORDON = 3
KIND_USER = 4

#: Highest power of the ``poly`` potential.
POLY_MAX_DEGREE = 8

#: Names accepted by :func:`parse_potential` (plus user potentials in Python).
POTENTIAL_NAMES = ("cantilever", "linear", "phi4", "poly", "morse", "sine-gordon")


class PotentialError(ValueError):
    """An invalid potential specification; the message says what to write instead."""


@dataclass(frozen=True)
class Potential:
    """Base class of the on-site shapes ``G(u)`` (module docstring).

    Attributes
    ----------
    name : str
        Registry name (``"phi4"``, ``"morse"`` ...).
    """

    name: str = field(init=False, default="")

    # -- numpy evaluation (subclasses) -----------------------------------------------------
    def value(self, u: ArrayLike) -> Array:
        """G(u)."""
        raise NotImplementedError

    def slope(self, u: ArrayLike) -> Array:
        """G'(u)."""
        raise NotImplementedError

    def curvature(self, u: ArrayLike) -> Array:
        """G''(u)."""
        raise NotImplementedError

    # -- description -----------------------------------------------------------------------
    @property
    def spec(self) -> str:
        """Canonical text form, readable by :func:`parse_potential`."""
        raise NotImplementedError

    @property
    def is_even(self) -> bool:
        """G(-u) = G(u): the force is odd and ``u -> -u`` is a symmetry."""
        raise NotImplementedError

    @property
    def kernel_kind(self) -> int:
        raise NotImplementedError

    @property
    def kernel_coefficients(self) -> tuple[float, ...]:
        raise NotImplementedError

    @property
    def is_harmonic(self) -> bool:
        """G is quadratic (no amplitude dependence of the on-site frequency)."""
        return False

    @property
    def escape_energy(self) -> float:
        """Energy above which the isolated oscillator is not bounded (inf if none)."""
        return math.inf

    def curvature_at_zero(self) -> float:
        """G''(0)."""
        return float(self.curvature(np.zeros(1))[0])

    def __str__(self) -> str:
        return self.spec


def _number_text(value: float) -> str:
    text = format(float(value), ".15g")
    return text


@dataclass(frozen=True)
class Cantilever(Potential):
    """The paper's magnetic term ``G(u) = 1/d0 - 1/sqrt(u^2 + d0^2)``."""

    d0: float = 2.1087
    name: str = field(init=False, default="cantilever")

    def value(self, u: ArrayLike) -> Array:
        u = np.asarray(u, dtype=float)
        return 1.0 / self.d0 - 1.0 / np.sqrt(u * u + self.d0**2)

    def slope(self, u: ArrayLike) -> Array:
        u = np.asarray(u, dtype=float)
        return u / (u * u + self.d0**2) ** 1.5

    def curvature(self, u: ArrayLike) -> Array:
        u = np.asarray(u, dtype=float)
        return (self.d0**2 - 2 * u * u) / (u * u + self.d0**2) ** 2.5

    @property
    def spec(self) -> str:
        return "cantilever"

    @property
    def is_even(self) -> bool:
        return True

    @property
    def kernel_kind(self) -> int:
        return KIND_CANTILEVER

    @property
    def kernel_coefficients(self) -> tuple[float, ...]:
        return (self.d0 * self.d0, 1.0 / self.d0)


@dataclass(frozen=True)
class Polynomial(Potential):
    """``G(u) = sum_k c_k u^k / k`` for ``k = 2 .. 2 + len(coefficients) - 1``.

    ``phi4(beta)`` is ``c2 = 1, c4 = beta``; ``linear`` is ``c2 = omega0^2``.
    """

    coefficients: tuple[float, ...] = (1.0,)
    label: str = "poly"
    name: str = field(init=False, default="poly")

    def __post_init__(self) -> None:
        coefficients = tuple(float(c) for c in self.coefficients)
        while len(coefficients) > 1 and coefficients[-1] == 0.0:
            coefficients = coefficients[:-1]
        object.__setattr__(self, "coefficients", coefficients)
        object.__setattr__(self, "name", self.label)

    def _powers(self, u: ArrayLike) -> tuple[Array, Array, Array]:
        u = np.asarray(u, dtype=float)
        value = np.zeros_like(u)
        slope = np.zeros_like(u)
        curv = np.zeros_like(u)
        for i, c in enumerate(self.coefficients):
            k = i + 2
            if c == 0.0:
                continue
            value = value + c * u**k / k
            slope = slope + c * u ** (k - 1)
            curv = curv + (k - 1) * c * u ** (k - 2)
        return value, slope, curv

    def value(self, u: ArrayLike) -> Array:
        return self._powers(u)[0]

    def slope(self, u: ArrayLike) -> Array:
        return self._powers(u)[1]

    def curvature(self, u: ArrayLike) -> Array:
        return self._powers(u)[2]

    @property
    def spec(self) -> str:
        if self.label == "linear":
            return "linear"
        if self.label == "phi4":
            beta = self.coefficients[2] if len(self.coefficients) > 2 else 0.0
            return f"phi4(beta={_number_text(beta)})"
        terms = ", ".join(f"c{i + 2}={_number_text(c)}" for i, c in enumerate(self.coefficients)
                          if c != 0.0 or i == 0)
        return f"poly({terms})"

    @property
    def is_even(self) -> bool:
        return all(c == 0.0 for i, c in enumerate(self.coefficients) if (i + 2) % 2 == 1)

    @property
    def is_harmonic(self) -> bool:
        return len(self.coefficients) == 1

    @property
    def kernel_kind(self) -> int:
        return KIND_POLY

    @property
    def kernel_coefficients(self) -> tuple[float, ...]:
        """``(c_k..., c_k / k..., (k - 1) c_k...)`` for ``k = 2..`` (at least up to k = 4):
        the Horner coefficients of ``G'/u``, ``G/u^2`` and ``G''`` (no division in the
        kernel)."""
        c = self.coefficients + (0.0,) * max(0, 3 - len(self.coefficients))  # degree >= 4
        ks = range(2, 2 + len(c))
        return (*c, *(x / k for x, k in zip(c, ks, strict=True)),
                *((k - 1) * x for x, k in zip(c, ks, strict=True)))

    @property
    def escape_energy(self) -> float:
        """Lowest local maximum of G (the separatrix of a soft polynomial), else inf."""
        roots = _real_roots_of_slope(self.coefficients)
        maxima = [r for r in roots if float(self.curvature(np.array([r]))[0]) < 0]
        if not maxima:
            return math.inf
        return float(min(self.value(np.array(maxima))))


def _real_roots_of_slope(coefficients: tuple[float, ...]) -> list[float]:
    """Nonzero real roots of G'(u)/u = sum_k c_k u^(k-2)."""
    poly = np.array(coefficients[::-1], dtype=float)  # highest power first
    if poly.size < 2:
        return []
    roots = np.roots(poly)
    return [float(r.real) for r in roots if abs(r.imag) < 1e-12 * max(1.0, abs(r)) and r != 0]


@dataclass(frozen=True)
class Morse(Potential):
    """``G(u) = D (1 - exp(-b u))^2``: soft for u > 0 (dissociation at energy D), hard
    for u < 0; linear frequency ``sqrt(2 D) b``."""

    D: float = 0.5
    b: float = 1.0
    name: str = field(init=False, default="morse")

    def value(self, u: ArrayLike) -> Array:
        e = np.exp(-self.b * np.asarray(u, dtype=float))
        return self.D * (1.0 - e) ** 2

    def slope(self, u: ArrayLike) -> Array:
        e = np.exp(-self.b * np.asarray(u, dtype=float))
        return 2.0 * self.D * self.b * e * (1.0 - e)

    def curvature(self, u: ArrayLike) -> Array:
        e = np.exp(-self.b * np.asarray(u, dtype=float))
        return 2.0 * self.D * self.b**2 * e * (2.0 * e - 1.0)

    @property
    def spec(self) -> str:
        return f"morse(D={_number_text(self.D)}, b={_number_text(self.b)})"

    @property
    def is_even(self) -> bool:
        return False

    @property
    def kernel_kind(self) -> int:
        return KIND_MORSE

    @property
    def kernel_coefficients(self) -> tuple[float, ...]:
        return (self.D, self.b)

    @property
    def escape_energy(self) -> float:
        return self.D


@dataclass(frozen=True)
class SineGordon(Potential):
    """``G(u) = 1 - cos u`` (the pendulum chain); separatrix at energy 2."""

    name: str = field(init=False, default="sine-gordon")

    def value(self, u: ArrayLike) -> Array:
        return 1.0 - np.cos(np.asarray(u, dtype=float))

    def slope(self, u: ArrayLike) -> Array:
        return np.sin(np.asarray(u, dtype=float))

    def curvature(self, u: ArrayLike) -> Array:
        return np.cos(np.asarray(u, dtype=float))

    @property
    def spec(self) -> str:
        return "sine-gordon"

    @property
    def is_even(self) -> bool:
        return True

    @property
    def kernel_kind(self) -> int:
        return KIND_SINE_GORDON

    @property
    def kernel_coefficients(self) -> tuple[float, ...]:
        return (1.0,)

    @property
    def escape_energy(self) -> float:
        return 2.0


# -- user potentials --------------------------------------------------------------------------
def _python_function(func: Any, what: str) -> Any:
    """The plain Python function behind ``func`` (a numba dispatcher or a function)."""
    inner = getattr(func, "py_func", func)
    if not callable(inner):
        raise PotentialError(f"{what} must be a function of one float, got {func!r}")
    return inner


def _compile(func: Any, what: str) -> Any:
    """A numba ``cfunc`` of signature ``float64(float64)`` made from ``func``."""
    try:
        from numba import cfunc
    except ImportError as exc:  # numba is a hard dependency; keep the message useful anyway
        raise PotentialError(f"user potentials need numba ({exc})") from None
    python = _python_function(func, what)
    try:
        return cfunc("float64(float64)")(python)
    except Exception as exc:  # numba raises many error types; all mean "not compilable"
        first = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
        raise PotentialError(
            f"{what} ({getattr(python, '__name__', python)!r}) cannot be compiled by numba in "
            f"nopython mode ({first}); write it as a function of one float using the math "
            "module, e.g. def V(u): return 1.0 - math.cos(u)") from None


@dataclass(frozen=True, eq=False)
class UserPotential(Potential):
    """A potential ``V(u)`` given by the user as three functions of one float.

    Parameters
    ----------
    V, dV, d2V : callables
        ``V(u)``, ``V'(u)`` and ``V''(u)``; numba ``@njit`` functions or plain Python
        functions that numba can compile in nopython mode (``math`` functions on floats).
    label : str
        A name for files and plots (stored as ``user:<label>``).
    check_range : float
        The functions are checked for consistency on ``[-check_range, check_range]``:
        ``V'`` against central differences of ``V`` and ``V''`` against those of ``V'``.
    specialize : bool
        ``True`` (default): the kernels are compiled for these functions (inlined; as fast
        as a built-in potential), once per process at first use (several seconds; kept out
        of numba's disk cache, which could not serve another process).  ``False``: the
        kernels call the functions through pointers (no compile time, about half the speed
        of a built-in shape of the same cost).

    Raises
    ------
    PotentialError
        When a function does not compile, is not finite on the check grid, when ``V'`` is
        not the derivative of ``V`` (or ``V''`` of ``V'``), or when ``u = 0`` is not a
        minimum (``V'(0) != 0`` or ``V''(0) <= 0``).
    """

    V: Any = None
    dV: Any = None
    d2V: Any = None
    label: str = "user"
    check_range: float = 1.0
    specialize: bool = True
    name: str = field(init=False, default="user")
    # set in __post_init__: the compiled functions, their dispatchers and ufuncs, evenness
    _compiled: tuple[Any, ...] = field(init=False, repr=False, default=())
    _dispatchers: tuple[Any, ...] = field(init=False, repr=False, default=())
    _ufuncs: tuple[Any, ...] = field(init=False, repr=False, default=())
    _even: bool = field(init=False, repr=False, default=False)

    def __post_init__(self) -> None:
        if not re.fullmatch(r"[A-Za-z0-9_.-]+", str(self.label)):
            raise PotentialError(f"user potential label {self.label!r}: use letters, digits, "
                                 "'_', '.', '-' only")
        if not (math.isfinite(self.check_range) and self.check_range > 0):
            raise PotentialError(f"check_range must be a positive number, got "
                                 f"{self.check_range!r}")
        compiled = tuple(_compile(f, what) for f, what in
                         ((self.V, "V"), (self.dV, "dV"), (self.d2V, "d2V")))
        object.__setattr__(self, "_compiled", compiled)
        from numba import njit, vectorize

        # the same functions as njit dispatchers: passed to the kernels, they compile a
        # specialization with the functions inlined
        object.__setattr__(self, "_dispatchers", tuple(
            njit(_python_function(f, w))
            for f, w in ((self.V, "V"), (self.dV, "dV"), (self.d2V, "d2V"))))

        # numpy evaluation (energies of long runs) through compiled ufuncs of the same code
        object.__setattr__(self, "_ufuncs", tuple(
            vectorize(["float64(float64)"])(_python_function(f, w))
            for f, w in ((self.V, "V"), (self.dV, "dV"), (self.d2V, "d2V"))))
        self._check_consistency()
        grid = np.linspace(0.0, self.check_range, 201)
        even = bool(np.allclose(self.value(grid), self.value(-grid), rtol=1e-12,
                                atol=1e-14 * max(1.0, float(np.max(np.abs(self.value(grid)))))))
        object.__setattr__(self, "_even", even)

    def _evaluate(self, index: int, u: ArrayLike) -> Array:
        return np.asarray(self._ufuncs[index](np.asarray(u, dtype=np.float64)), dtype=np.float64)

    def value(self, u: ArrayLike) -> Array:
        return self._evaluate(0, u)

    def slope(self, u: ArrayLike) -> Array:
        return self._evaluate(1, u)

    def curvature(self, u: ArrayLike) -> Array:
        return self._evaluate(2, u)

    def _check_consistency(self) -> None:
        grid = np.linspace(-self.check_range, self.check_range, 81)
        step = 1e-4 * self.check_range
        values = [self.value(grid), self.slope(grid), self.curvature(grid)]
        for what, array in zip(("V", "dV", "d2V"), values, strict=True):
            if not np.all(np.isfinite(array)):
                bad = float(grid[np.flatnonzero(~np.isfinite(array))[0]])
                raise PotentialError(f"user potential {self.label!r}: {what}({bad:g}) is not "
                                     "finite; the functions must be finite on "
                                     f"[-{self.check_range:g}, {self.check_range:g}] "
                                     "(lower check_range if the potential has a wall)")
        pairs = (("dV", "V", 0, values[1]), ("d2V", "dV", 1, values[2]))
        for what, of, index, given in pairs:
            numeric = (self._evaluate(index, grid + step) - self._evaluate(index, grid - step)) / (
                2 * step)
            scale = max(1.0, float(np.max(np.abs(numeric))))
            error = float(np.max(np.abs(numeric - given)))
            if error > 1e-5 * scale:
                worst = float(grid[int(np.argmax(np.abs(numeric - given)))])
                raise PotentialError(
                    f"user potential {self.label!r}: {what} is not the derivative of {of} "
                    f"(they differ by {error:.2e} at u = {worst:g}, relative to {scale:.3g}); "
                    f"check the formula of {what}")
        slope0 = float(self.slope(np.zeros(1))[0])
        curv0 = float(self.curvature(np.zeros(1))[0])
        if abs(slope0) > 1e-10 * max(1.0, abs(curv0)) or not curv0 > 0:
            raise PotentialError(
                f"user potential {self.label!r}: u = 0 must be a minimum (V'(0) = 0, "
                f"V''(0) > 0), got V'(0) = {slope0:.3g}, V''(0) = {curv0:.3g}; shift the "
                "potential so its minimum is at u = 0")

    @property
    def compiled(self) -> tuple[Any, Any, Any]:
        """The numba ``cfunc`` objects (V, V', V'') of the functions."""
        return self._compiled

    @property
    def kernel_functions(self) -> tuple[Any, Any, Any]:
        """What the kernels receive for (V, V', V''): njit dispatchers (a specialized,
        inlined compilation) or, without ``specialize``, the ``cfunc`` pointers."""
        return self._dispatchers if self.specialize else self._compiled

    @property
    def spec(self) -> str:
        return f"user:{self.label}"

    @property
    def is_even(self) -> bool:
        return self._even

    @property
    def kernel_kind(self) -> int:
        return KIND_USER

    @property
    def kernel_coefficients(self) -> tuple[float, ...]:
        return (0.0,)

    def __hash__(self) -> int:
        return id(self)

    def __eq__(self, other: object) -> bool:
        return self is other


# -- parsing ----------------------------------------------------------------------------------
_SPEC = re.compile(r"^\s*([A-Za-z][A-Za-z0-9_-]*)\s*(?:\((.*)\))?\s*$")
_NUMBER = re.compile(r"^\s*([+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)"
                     r"(?:\s*/\s*(\d+\.?\d*(?:[eE][+-]?\d+)?))?\s*$")

_ALLOWED_KEYS = {
    "cantilever": (), "linear": (), "sine-gordon": (), "phi4": ("beta",), "morse": ("D", "b"),
    "poly": tuple(f"c{k}" for k in range(2, POLY_MAX_DEGREE + 1)),
}
_EXAMPLES = ("cantilever, linear, phi4(beta=-0.1), morse(D=0.5, b=1), sine-gordon, "
             "poly(c2=1, c3=-0.5, c4=0.2)")


def _parse_number(text: str, where: str) -> float:
    match = _NUMBER.match(text)
    if match is None:
        raise PotentialError(f"{where}: {text.strip()!r} is not a number (write e.g. -0.1, "
                             "1e-3 or 1/8)")
    value = float(match.group(1))
    if match.group(2) is not None:
        denominator = float(match.group(2))
        if denominator == 0:
            raise PotentialError(f"{where}: division by zero in {text.strip()!r}")
        value /= denominator
    if not math.isfinite(value):
        raise PotentialError(f"{where}: {text.strip()!r} is not finite")
    return value


def _parse_arguments(name: str, body: str | None) -> dict[str, float]:
    if body is None or not body.strip():
        return {}
    out: dict[str, float] = {}
    allowed = _ALLOWED_KEYS[name]
    for part in body.split(","):
        if "=" not in part:
            example = f"{name}({allowed[0] if allowed else 'x'}=1)"
            raise PotentialError(f"potential {name}: write parameters as key=value, e.g. "
                                 f"{example}, got {part.strip()!r}")
        key, value = (s.strip() for s in part.split("=", 1))
        if key not in allowed:
            options = ", ".join(allowed) if allowed else "none"
            raise PotentialError(f"potential {name} has no parameter {key!r} (its parameters: "
                                 f"{options})")
        if key in out:
            raise PotentialError(f"potential {name}: parameter {key} given twice")
        out[key] = _parse_number(value, f"potential {name}, {key}")
    return out


def _build(name: str, args: dict[str, float], d0: float, omega0: float) -> Potential:
    if name == "cantilever":
        return Cantilever(d0)
    if name == "linear":
        return Polynomial((omega0**2,), label="linear")
    if name == "sine-gordon":
        return SineGordon()
    if name == "phi4":
        if "beta" not in args:
            raise PotentialError("phi4 needs its quartic coefficient: phi4(beta=-0.1) is soft "
                                 "(V = u^2/2 + beta u^4/4 with beta < 0), phi4(beta=0.1) hard")
        return Polynomial((1.0, 0.0, args["beta"]), label="phi4")
    if name == "morse":
        D, b = args.get("D", 0.5), args.get("b", 1.0)
        if not (D > 0 and b > 0):
            raise PotentialError(f"morse needs D > 0 and b > 0, got D = {D:g}, b = {b:g}")
        return Morse(D, b)
    # poly
    degrees = [int(k[1:]) for k in args]
    if "c2" not in args or not args["c2"] > 0:
        raise PotentialError("poly needs c2 > 0 (the linear stiffness V''(0)), e.g. "
                             "poly(c2=1, c4=-0.1)")
    top = max(degrees)
    coefficients = tuple(args.get(f"c{k}", 0.0) for k in range(2, top + 1))
    return Polynomial(coefficients, label="poly")


@lru_cache(maxsize=256)
def _parse_cached(text: str, d0: float, omega0: float) -> Potential:
    match = _SPEC.match(text)
    if match is None:
        raise PotentialError(f"cannot read the potential {text!r}; use one of {_EXAMPLES}")
    name = match.group(1).lower().replace("_", "-")
    if name == "sine-gordon" or name == "sinegordon" or name == "sg":
        name = "sine-gordon"
    if name == "user":
        raise PotentialError("a user potential cannot be given as text; in Python pass "
                             "potential=UserPotential(V, dV, d2V)")
    if name not in _ALLOWED_KEYS:
        raise PotentialError(f"unknown potential {match.group(1)!r}; use one of {_EXAMPLES}")
    return _build(name, _parse_arguments(name, match.group(2)), d0, omega0)


def parse_potential(spec: str | Potential, d0: float = 2.1087, omega0: float = 1.0
                    ) -> Potential:
    """The :class:`Potential` of ``spec`` (a name with ``key=number`` parameters, or a
    :class:`Potential` returned as it is).

    ``d0`` is the cantilever's distance and ``omega0`` the linear potential's frequency
    (both lattice fields).  Raises :class:`PotentialError` naming the valid forms.
    """
    if isinstance(spec, Potential):
        return spec
    if not isinstance(spec, str):
        raise PotentialError(f"potential must be a name such as 'phi4(beta=-0.1)' or a "
                             f"Potential object, got {type(spec).__name__}")
    return _parse_cached(spec, float(d0), float(omega0))


def canonical_spec(spec: str | Potential) -> str | Potential:
    """The canonical text of a named potential (user potentials are kept as objects)."""
    if isinstance(spec, UserPotential):
        return spec
    return parse_potential(spec).spec


__all__ = ["KIND_CANTILEVER", "KIND_MORSE", "KIND_POLY", "KIND_SINE_GORDON", "KIND_USER",
           "POTENTIAL_NAMES", "Cantilever", "Morse", "Polynomial", "Potential",
           "PotentialError", "SineGordon", "UserPotential", "canonical_spec", "parse_potential"]
