"""Number flags: :func:`parse_number` (``2pi/3``, ``-pi/6``, ``1e-3``, ``3*pi``,
``(1+2)/3``; no ``eval``; nan, inf and overflow refused with the flag's name), the
:class:`Number` flag types, ``--threads`` and the modulation-phase flags."""

from __future__ import annotations

import argparse
import math
import re
from dataclasses import dataclass
from typing import Any

from floquet_breathers.cli.parser import (
    notify,
)

# -- numbers ----------------------------------------------------------------------------------
_TOKEN = re.compile(r"\s*(?:(\d+\.?\d*(?:[eE][+-]?\d+)?|\.\d+(?:[eE][+-]?\d+)?)|(pi|π)|"
                    r"(\*\*|[-+*/^()]))")


def parse_number(text: str) -> float:
    """Evaluate a number expression: numbers, ``pi``, ``+ - * /``, powers (``**`` or
    ``^``), parentheses, unary minus and implicit products (``2pi``, ``3(1+pi)``).

    Raises ValueError for anything else, for a non-finite result (``inf``, ``nan``,
    ``1e400``, ``1/0``) and for overflow, with a message saying what to write.
    """
    source = str(text).strip().lower()
    shown = short(text)
    tokens: list[tuple[str, str]] = []
    pos = 0
    while pos < len(source):
        match = _TOKEN.match(source, pos)
        if match is None or match.end() == pos:
            rest = source[pos:].strip()
            if not rest:
                break
            if rest.lstrip("+-") in ("inf", "infinity", "nan"):
                raise ValueError(f"{shown} is not finite; give a finite number")
            raise ValueError(f"{shown} is not a number expression (use e.g. 0.5, 1e-3, "
                             "2pi/3, -pi/6, 3*pi)")
        number, pi, op = match.groups()
        tokens.append(("num", number) if number else ("pi", pi) if pi else ("op", op))
        pos = match.end()
    if not tokens:
        raise ValueError("empty number; give e.g. 0.5 or 2pi/3")
    depth = deepest = 0
    for token in tokens:  # parentheses, powers and signs each nest one level
        depth += {("op", "("): 1, ("op", ")"): -1}.get(token, 0)
        deepest = max(deepest, depth)
    nested = (f"{shown} is nested too deeply (at most {MAX_NESTING} levels of parentheses, "
              "powers or signs); write the number more simply, e.g. 0.5 or 2pi/3")
    if deepest > MAX_NESTING:
        raise ValueError(nested)
    try:
        value, end = _expression(tokens, 0)
    except RecursionError:  # chained powers or signs nested too deeply
        raise ValueError(nested) from None
    except (OverflowError, ZeroDivisionError) as exc:
        kind = "divides by zero" if isinstance(exc, ZeroDivisionError) else "overflows"
        raise ValueError(f"{shown} {kind}; give a finite number") from None
    except IndexError:
        raise ValueError(f"{shown} ends too early (a number or ')' is missing)") from None
    if end != len(tokens):
        raise ValueError(f"{shown} is not a number expression (unexpected "
                         f"{tokens[end][1]!r}; use e.g. 0.5, 2pi/3, -pi/6)")
    if not math.isfinite(value):
        raise ValueError(f"{shown} is not finite (overflow); give a finite number")
    return value


#: Deepest nesting of parentheses a number expression may have.
MAX_NESTING = 100


def short(text: str, limit: int = 40) -> str:
    """``repr(text)`` cut to about ``limit`` characters (an error line stays one line)."""
    text = str(text)
    return repr(text if len(text) <= limit else text[:limit - 3] + "...")


def _expression(tokens: list[tuple[str, str]], i: int) -> tuple[float, int]:
    value, i = _term(tokens, i)
    while i < len(tokens) and tokens[i] in (("op", "+"), ("op", "-")):
        right, j = _term(tokens, i + 1)
        value = value + right if tokens[i][1] == "+" else value - right
        i = j
    return value, i


def _term(tokens: list[tuple[str, str]], i: int) -> tuple[float, int]:
    value, i = _unary(tokens, i)
    while i < len(tokens):
        kind, text = tokens[i]
        if (kind, text) in (("op", "*"), ("op", "/")):
            right, j = _unary(tokens, i + 1)
            value = value * right if text == "*" else value / right
            i = j
        elif (kind == "pi" or (kind, text) == ("op", "(")) and (
                tokens[i - 1][0] == "num" or tokens[i - 1] == ("op", ")")):
            # implicit product after a number or ")": 2pi, 3(1+pi), (1+2)pi
            right, i = _power(tokens, i)
            value *= right
        else:
            break
        if math.isinf(value):
            raise OverflowError
    return value, i


def _unary(tokens: list[tuple[str, str]], i: int) -> tuple[float, int]:
    if tokens[i] in (("op", "-"), ("op", "+")):
        value, j = _unary(tokens, i + 1)
        return (-value if tokens[i][1] == "-" else value), j
    return _power(tokens, i)


def _power(tokens: list[tuple[str, str]], i: int) -> tuple[float, int]:
    base, i = _atom(tokens, i)
    if i < len(tokens) and tokens[i] in (("op", "**"), ("op", "^")):
        exponent, i = _unary(tokens, i + 1)
        base = float(base) ** exponent
        if isinstance(base, complex):
            raise ValueError("a negative number to a fractional power is not real")
    return base, i


def _atom(tokens: list[tuple[str, str]], i: int) -> tuple[float, int]:
    kind, text = tokens[i]
    if kind == "num":
        return float(text), i + 1
    if kind == "pi":
        return math.pi, i + 1
    if text == "(":
        value, j = _expression(tokens, i + 1)
        if j >= len(tokens) or tokens[j] != ("op", ")"):
            raise IndexError
        return value, j + 1
    raise ValueError(f"unexpected {text!r}")


@dataclass(frozen=True)
class Number:
    """argparse ``type=``: a number expression (:func:`parse_number`) in a range.

    ``low``/``high`` bound the value, strictly when ``low_open``/``high_open``;
    ``integer`` asks for a whole number (returned as int).  The error names the range
    (argparse prefixes the flag).
    """

    low: float | None = None
    high: float | None = None
    low_open: bool = False
    high_open: bool = False
    integer: bool = False

    @property
    def __name__(self) -> str:  # argparse uses it in "invalid <name> value"
        return "integer" if self.integer else "number"

    def describe(self) -> str:
        kind = "an integer" if self.integer else "a number"
        parts = []
        if self.low is not None:
            parts.append(f"{'>' if self.low_open else '>='} {self.low:g}")
        if self.high is not None:
            parts.append(f"{'<' if self.high_open else '<='} {self.high:g}")
        return kind + (" " + " and ".join(parts) if parts else "")

    def __call__(self, text: str) -> float | int:
        try:
            value = parse_number(text)
        except ValueError as exc:
            raise argparse.ArgumentTypeError(f"{exc}; need {self.describe()}") from None
        if self.integer:
            if not float(value).is_integer():
                raise argparse.ArgumentTypeError(f"{text!r} is not a whole number; need "
                                                 f"{self.describe()}")
            value = int(value)
        low_bad = self.low is not None and (value <= self.low if self.low_open
                                            else value < self.low)
        high_bad = self.high is not None and (value >= self.high if self.high_open
                                              else value > self.high)
        if low_bad or high_bad:
            raise argparse.ArgumentTypeError(f"{text} is out of range; need {self.describe()}")
        return value


#: Common number types.
REAL = Number()
POSITIVE = Number(0.0, low_open=True)
NONNEGATIVE = Number(0.0)
COUNT = Number(1, integer=True)
SEED = Number(0, 2**63 - 1, integer=True)


THREADS = Number(0, integer=True)


def add_threads_argument(parser: argparse.ArgumentParser) -> None:
    """``--threads N``: kernel threads of this run, the same flag in every command
    (``0`` or absent: the default policy, :mod:`floquet_breathers.integrators.threads`)."""
    parser.add_argument("--threads", type=THREADS, default=0, metavar="N",
                        help="threads of the compiled kernels: 0 (default) = the environment "
                             "variable FLOQUET_BREATHERS_THREADS or all cores, with small "
                             "lattices on one thread; sweep workers always use one each")


def apply_threads_argument(args: argparse.Namespace) -> None:
    """Make ``--threads`` the process setting (:func:`~floquet_breathers.integrators.threads.
    set_threads`); more threads than numba has are reduced to that number with a note."""
    from floquet_breathers.integrators import threads

    wanted = int(getattr(args, "threads", 0) or 0)
    if wanted == 0:
        threads.get_threads()  # a bad FLOQUET_BREATHERS_THREADS is refused before computing
        threads.set_threads(None)
        return
    available = threads.available_threads()
    if wanted > available:
        notify(args, f"--threads {wanted}: this machine runs at most {available} kernel "
                     f"threads (cores or NUMBA_NUM_THREADS); using {available}")
    threads.set_threads(min(wanted, available))


def parse_modulation_phase(text: str) -> float:
    """``--modulation-phase``: ``0``/``max``, ``pi``/``min`` or any number expression."""
    value = str(text).strip().lower()
    if value == "max":
        return 0.0
    if value == "min":
        return math.pi
    try:
        return parse_number(value)
    except ValueError as exc:
        raise ValueError(f"--modulation-phase {text!r}: use 0 (max), pi (min) or a number "
                         f"of radians such as pi/2 ({exc})") from None


def _phase_type(text: str) -> float:
    try:
        return parse_modulation_phase(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc).split(": ", 1)[1]) from None


class _AmbiguousPhase(argparse.Action):
    def __call__(self, parser, namespace, values, option_string=None):
        parser.error("--phase is not a flag of this command: use --family in|quad for the "
                     "breather family (in phase / in quadrature) or --modulation-phase "
                     "0|pi|NUMBER for the modulation phase phi")


def add_phase_arguments(group: Any, default: float = 0.0) -> None:
    """``--modulation-phase`` (phi, dest ``phi``) and the refused ``--phase``."""
    group.add_argument("--modulation-phase", dest="phi", type=_phase_type, default=default,
                       metavar="PHI",
                       help="modulation phase phi: 0 or max (t = 0 at a modulation maximum), "
                            "pi or min (minimum), or any number such as pi/2")
    group.add_argument("--phase", action=_AmbiguousPhase, nargs="?", help=argparse.SUPPRESS)


__all__ = ["COUNT", "MAX_NESTING", "NONNEGATIVE", "Number", "POSITIVE", "REAL", "SEED", "THREADS",
           "add_phase_arguments", "add_threads_argument", "apply_threads_argument",
           "parse_modulation_phase", "parse_number", "short"]
