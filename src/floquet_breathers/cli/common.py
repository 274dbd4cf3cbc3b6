"""What every subcommand shares: the parser class, number and path flags, model flags,
seed files, budgets, finiteness checks and JSON output.

Rules kept here so that every command follows them:

* every physical number flag is read by :func:`parse_number` (``2pi/3``, ``-pi/6``,
  ``1e-3``, ``3*pi``, ``(1+2)/3``; no ``eval``), refusing nan, inf and overflow with the
  flag's name (argparse adds ``argument --flag:``);
* a bad flag ends in one line ``error: ...`` and exit code 2 (:class:`Parser`);
* output flags are declared with :func:`add_output_flag`; ``main`` checks every given
  output path and locks it *before* the command computes anything;
* model flags are declared only in :func:`add_model_arguments` and turned into
  :class:`~floquet_breathers.model.LatticeParams` only by :func:`params_from_args`, which
  also merges the parameters of a seed file (flags given explicitly win);
* :func:`check_budget` refuses runs whose step count or memory exceed the limits
  ``FLOQUET_BREATHERS_MAX_STEPS`` / ``FLOQUET_BREATHERS_MAX_MEMORY``;
* :func:`print_json` prints one JSON object and refuses non-finite numbers.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import re
import sys
import tempfile
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from floquet_breathers.io.finite import nonfinite_entries
from floquet_breathers.model.params import (
    BOUNDARIES,
    MODULATIONS,
    PAPER_D0,
    PAPER_D2,
    PAPER_KAPPA,
    LatticeParams,
)
from floquet_breathers.model.potentials import PotentialError, canonical_spec


# -- errors -----------------------------------------------------------------------------------
class CommandError(Exception):
    """A user error detected by a command: printed as ``error: ...`` with exit code 2."""


class NumericalTrouble(Exception):
    """The computation went wrong (blow-up, non-finite numbers): ``error: ...``, exit 2.

    The message says what happened, what was kept and what to try.
    """


# -- the parser -------------------------------------------------------------------------------
_NEGATIVE_VALUE = re.compile(r"^-(\d|\.\d|pi|π|\()")


class Parser(argparse.ArgumentParser):
    """ArgumentParser whose errors are one line (``error: ...``, exit code 2), with no
    abbreviated flags (so a flag given explicitly can be told from a default)."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        kwargs.setdefault("allow_abbrev", False)
        super().__init__(*args, **kwargs)
        # values such as "--h -pi/6", "--orders -3:3", "--code -1,0,1" are values, not flags
        self._negative_number_matcher = _NEGATIVE_VALUE

    def error(self, message: str) -> None:  # type: ignore[override]
        self.exit(2, f"error: {message} (see: {self.prog} --help)\n")


def explicit_dests(parser: argparse.ArgumentParser, argv: Iterable[str]) -> set[str]:
    """Destinations of the options that appear in ``argv`` (given explicitly)."""
    flags = {s: a.dest for a in parser._actions for s in a.option_strings}
    given = set()
    for token in argv:
        if token == "--":
            break
        name = token.split("=", 1)[0] if token.startswith("--") else token
        if name in flags:
            given.add(flags[name])
    return given


def given(args: argparse.Namespace, dest: str) -> bool:
    """True when the flag of ``dest`` was on the command line (not a default)."""
    return dest in getattr(args, "explicit", set())


def notify(args: argparse.Namespace | None, text: str) -> None:
    """A note on stderr (what was taken from a file, a lock taken over ...); not with
    ``--quiet``."""
    if args is not None and getattr(args, "quiet", False):
        return
    print(f"note: {text}", file=sys.stderr, flush=True)


def warn(text: str) -> None:
    """A warning on stderr (always shown)."""
    print(f"warning: {text}", file=sys.stderr, flush=True)


def add_quiet_arguments(parser: argparse.ArgumentParser, progress: bool = True) -> None:
    """``--quiet`` (no notes, no progress) and, for commands with a progress bar,
    ``--no-progress``; the same two spellings in every command."""
    group = parser.add_argument_group("messages")
    group.add_argument("--quiet", action="store_true",
                       help="no notes and no progress on stderr (warnings and errors stay)")
    if progress:
        group.add_argument("--no-progress", action="store_true",
                           help="no progress bar / progress lines on stderr")


def show_progress(args: argparse.Namespace) -> bool:
    """Progress on stderr unless ``--no-progress``, ``--quiet`` or ``--json``."""
    return not (getattr(args, "no_progress", False) or getattr(args, "quiet", False)
                or getattr(args, "json", False))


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


# -- model flags ------------------------------------------------------------------------------
#: LatticeParams field -> argparse dest of its flag.
MODEL_FLAGS = {"N": "N", "kappa": "kappa", "d0": "d0", "d2": "d2", "Omega": "Omega",
               "h": "h", "phi": "phi", "potential": "potential", "delta": "delta",
               "modulation": "modulation", "coupling_epsilon": "coupling_epsilon",
               "coupling_alpha": "fpu_alpha", "coupling_beta": "fpu_beta",
               "boundary": "boundary"}


def potential_spec(text: str) -> str:
    """argparse ``type=`` of ``--potential``: a named potential with its parameters, in
    canonical form (:func:`floquet_breathers.model.potentials.parse_potential`)."""
    try:
        return str(canonical_spec(text))
    except PotentialError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def flag_of(dest: str) -> str:
    return {"phi": "--modulation-phase"}.get(dest, "--" + dest.replace("_", "-"))


def add_model_arguments(parser: argparse.ArgumentParser, N: int = 16,
                        Omega: float | None = 0.0) -> None:
    """--N --kappa --d0 --d2 --Omega --h --modulation-phase --potential --delta --modulation
    --coupling-epsilon --fpu-alpha --fpu-beta --boundary.

    The single place where model flags are declared (:func:`params_from_args` reads
    them).  ``Omega=None`` leaves out ``--Omega`` (breathers: Omega follows wb).
    """
    group = parser.add_argument_group("model (scaled units; paper defaults)")
    group.add_argument("--N", type=Number(3, integer=True), default=N,
                       help=f"number of sites, >= 3 (default {N})")
    group.add_argument("--kappa", type=NONNEGATIVE, default=PAPER_KAPPA, help="coupling >= 0")
    group.add_argument("--d0", type=Number(1.0, low_open=True), default=PAPER_D0,
                       help="scaled distance d0 > 1 (d1 = 1/d0^3 < omega0^2 = 1, else u = 0 "
                            "is unstable)")
    group.add_argument("--d2", type=NONNEGATIVE, default=PAPER_D2,
                       help="AC depth of the magnetic force, >= 0")
    if Omega is not None:
        group.add_argument("--Omega", type=NONNEGATIVE, default=Omega,
                           help="modulation frequency >= 0")
    group.add_argument("--h", type=REAL, default=0.0,
                       help="modulation wave number h (e.g. 0.5, 2pi/3)")
    add_phase_arguments(group)
    group.add_argument("--potential", type=potential_spec, default="cantilever",
                       metavar="SPEC",
                       help="on-site potential: cantilever (default), linear, "
                            "'phi4(beta=-0.1)', 'morse(D=0.5, b=1)', sine-gordon, "
                            "'poly(c2=1, c3=-0.3, c4=0.2)'")
    group.add_argument("--delta", type=NONNEGATIVE, default=None,
                       help="depth of the on-site modulation of the linearized equation "
                            "u'' = -(omega_lin^2 + delta cos(h n - Omega t + phi)) u; with the "
                            "cantilever potential it sets d2 = delta d0^3")
    group.add_argument("--modulation", choices=list(MODULATIONS), default="auto",
                       help="where the on-site modulation acts: auto (the cantilever's "
                            "magnetic term, the whole potential otherwise), whole, harmonic")
    group.add_argument("--coupling-epsilon", type=Number(0.0, 1.0, high_open=True),
                       default=0.0,
                       help="stiffness modulation kappa_b = kappa (1 + epsilon cos(h (b + 1/2) "
                            "- Omega t + phi)), 0 <= epsilon < 1")
    group.add_argument("--fpu-alpha", type=REAL, default=0.0,
                       help="cubic bond term alpha r^3/3 (r = u_{n+1} - u_n)")
    group.add_argument("--fpu-beta", type=REAL, default=0.0,
                       help="quartic bond term beta r^4/4")
    group.add_argument("--boundary", choices=list(BOUNDARIES), default="periodic",
                       help="ends of the chain: periodic (ring), free, fixed (clamped)")


def params_from_args(args: argparse.Namespace, base: LatticeParams | None = None,
                     source: str | None = None, **overrides: Any) -> LatticeParams:
    """The :class:`LatticeParams` of the model flags.

    With ``base`` (the parameters of a seed file), every field the user did not give
    explicitly is taken from ``base``; a note says which were taken from ``source`` and
    which flags overrode the file.  ``overrides`` are set last (fields the command
    fixes itself, e.g. ``Omega`` of a breather).
    """
    fields: dict[str, Any] = {}
    taken, overridden = [], []
    for name, dest in MODEL_FLAGS.items():
        if not hasattr(args, dest) or name in overrides:
            continue
        if base is not None and not given(args, dest):
            fields[name] = getattr(base, name)
            taken.append(name)
        else:
            fields[name] = getattr(args, dest)
            if base is not None and getattr(base, name) != fields[name]:
                overridden.append(flag_of(dest))
    if base is None or given(args, "delta"):
        # --delta of the cantilever potential is its d2 = delta d0^3
        if fields.get("potential", "cantilever") == "cantilever" and fields.get(
                "delta") is not None:
            fields["d2"] = fields["delta"] * fields["d0"] ** 3
            fields["delta"] = None
    if base is not None:
        fields.setdefault("omega0", base.omega0)
        if given(args, "potential") and fields["potential"] == "cantilever":
            fields["delta"] = None
    fields.update(overrides)
    if base is not None and source is not None:
        text = f"took {', '.join(taken) or 'no parameter'} from {source}"
        if overridden:
            text += f"; overridden by {', '.join(overridden)}"
        notify(args, text)
    return LatticeParams(**fields)


#: Pairs of flags that set one quantity (dest, dest, the quantity): given together, one of
#: them would be silently dropped, so they are refused together in every command.
ONE_QUANTITY = (
    ("delta", "d2", "the modulation depth (with the cantilever potential --delta sets "
                    "d2 = delta d0^3)"),
    ("kinetic_energy", "amplitude", "the size of the random initial state"),
)


def check_one_quantity(args: argparse.Namespace) -> None:
    """Refuse two flags of :data:`ONE_QUANTITY` given together (before any computing)."""
    for first, second, what in ONE_QUANTITY:
        if given(args, first) and given(args, second):
            raise CommandError(f"{flag_of(first)} and {flag_of(second)} both set {what}; "
                               "give only one of them")


def require_breathers(params: LatticeParams) -> None:
    """Refuse, before any job starts, a lattice with no anticontinuous breathers (a
    harmonic on-site potential), with the message ``breather`` gives."""
    from floquet_breathers.orbits.oscillator import OscillatorError, require_anharmonic

    try:
        require_anharmonic(params)
    except OscillatorError as exc:
        raise CommandError(f"--potential {params.potential}: {exc}") from None


def check_seed_state(flag: str, u0: Any, p0: Any, converged: bool | None) -> None:
    """Refuse a seed file whose breather did not converge, is not finite or is zero."""
    if converged is not None and not bool(converged):
        raise CommandError(f"{flag}: holds a breather that did not converge; pass a converged "
                           "breather file")
    u0, p0 = np.asarray(u0, float), np.asarray(p0, float)
    if not (np.all(np.isfinite(u0)) and np.all(np.isfinite(p0))):
        raise CommandError(f"{flag}: its state holds non-finite numbers; pass another file")
    if not (np.any(u0) or np.any(p0)):
        raise CommandError(f"{flag}: holds the zero state, not a breather; pass another file")


def seam_warning(params: LatticeParams) -> str | None:
    """Warning text when ``h N`` is not a multiple of 2 pi (the ring's modulation then
    jumps between sites N-1 and 0), with the nearest seamless ``h = 2 pi j / N``.  A chain
    with free or fixed ends has no seam."""
    if (params.h == 0.0 or not params.is_periodic
            or (params.Omega == 0.0 and not params.is_modulated)):
        return None
    turns = params.h * params.N / (2 * math.pi)
    j = round(turns)
    if abs(turns - j) <= 1e-9 * max(1.0, abs(turns)):
        return None
    return (f"h N = {params.h * params.N:.6g} is not a multiple of 2 pi: the modulation has a "
            f"seam between sites {params.N - 1} and 0 of the ring; the nearest seamless "
            f"value is --h 2pi*{j}/{params.N} = {2 * math.pi * j / params.N:.6g}")


# -- output paths -----------------------------------------------------------------------------
@dataclass(frozen=True)
class OutputSpec:
    """An output flag: its dest, ``"file"`` or ``"folder"``, and the lock file name
    inside a folder (a file's lock is ``<file>.lock``)."""

    dest: str
    kind: str = "file"
    lock_name: str | None = None
    figure: bool = False

    @property
    def flag(self) -> str:
        return flag_of(self.dest)


def output_path(text: str) -> Path:
    """argparse ``type=`` of an output flag: a non-empty path (``''`` would silently be
    the current folder)."""
    if not str(text).strip():
        raise argparse.ArgumentTypeError("empty path; give a file or folder name")
    return Path(text)


def add_output_flag(parser: argparse.ArgumentParser, group: Any, flag: str, help: str,
                    kind: str = "file", lock_name: str | None = None, **kwargs: Any) -> None:
    """Declare an output path flag; ``main`` checks and locks it before computing.

    ``--plot`` is a figure: its suffix must be a format matplotlib writes
    (:func:`check_figure_path`)."""
    figure = kwargs.pop("figure", flag == "--plot")
    action = group.add_argument(flag, type=output_path, default=kwargs.pop("default", None),
                                metavar=kwargs.pop("metavar", "DIR" if kind == "folder"
                                                   else "FILE"), help=help, **kwargs)
    specs = tuple(parser.get_default("outputs") or ())
    parser.set_defaults(outputs=(*specs, OutputSpec(action.dest, kind, lock_name, figure)))


def figure_formats() -> tuple[str, ...]:
    """The file suffixes matplotlib can write (``png``, ``pdf``, ``svg``, ...)."""
    from matplotlib.backend_bases import FigureCanvasBase

    return tuple(sorted(FigureCanvasBase.get_supported_filetypes()))


def check_figure_path(flag: str, path: Path) -> None:
    """Refuse a figure path whose suffix matplotlib cannot write, before any computing.

    A path without a suffix is refused too (matplotlib would write ``<path>.png`` and
    the reported name would be wrong)."""
    suffix = Path(path).suffix.lower().lstrip(".")
    formats = figure_formats()
    if suffix in formats:
        return
    shown = ", ".join(formats)
    if not suffix:
        raise CommandError(f"{flag} {path} has no suffix; give the format, e.g. {path}.png "
                           f"(one of {shown})")
    raise CommandError(f"{flag} {path}: matplotlib cannot write .{suffix} figures; use one "
                       f"of {shown}, e.g. {Path(path).with_suffix('.png')}")


def check_distinct_outputs(named: Iterable[tuple[str, Path]]) -> None:
    """Refuse two output flags of one command that name the same file (the second would
    overwrite the first)."""
    seen: dict[Path, str] = {}
    for flag, path in named:
        key = Path(os.path.abspath(path))
        if key in seen:
            raise CommandError(f"{seen[key]} and {flag} both name {path}; give each output "
                               "its own file")
        seen[key] = flag


def add_lock_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--wait-lock", action="store_true",
                        help="if another run writes the same output, wait for it instead of "
                             "refusing")


def check_output_path(flag: str, path: Path, kind: str = "file") -> None:
    """Refuse an output path that cannot be written, before any computing.

    A file must not be a folder, its parent must be (or become) a folder, and the
    nearest existing parent must accept a new file (probed by creating and removing a
    temporary file, which also catches read-only and pseudo file systems like /proc).
    """
    path = Path(path)
    if str(path) == "":
        raise CommandError(f"{flag} is empty; give a file name")
    if kind == "file" and path.is_dir():
        raise CommandError(f"{flag} {path} is a directory; give a file name such as "
                           f"{path / 'result.h5'}")
    if kind == "folder" and path.exists() and not path.is_dir():
        raise CommandError(f"{flag} {path} is a file; give a folder (new or existing)")
    start = path if kind == "folder" else path.parent
    probe = start if str(start) else Path(".")
    while not probe.exists():
        if probe.parent == probe:
            break
        probe = probe.parent
    if not probe.is_dir():
        raise CommandError(f"{flag} {path}: {probe} is a file, not a folder; choose a path in "
                           "a folder")
    try:
        fd, name = tempfile.mkstemp(prefix=".floquet-probe.", dir=probe)
    except OSError as exc:
        raise CommandError(f"{flag} {path}: cannot write in {probe} ({exc.strerror}); choose "
                           "a writable folder") from None
    os.close(fd)
    os.unlink(name)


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


Runner = Callable[[argparse.Namespace], int]


def add_spectrum_method_arguments(group: Any) -> None:
    """``--spectrum-method auto|dense|krylov`` and ``--multipliers`` (``breather``,
    ``continue``): how Floquet spectra are computed."""
    from floquet_breathers.stability.krylov import AUTO_KRYLOV_SITES

    group.add_argument("--spectrum-method", choices=("auto", "dense", "krylov"), default="auto",
                       help="dense: the whole monodromy, all 2N multipliers; krylov: "
                            "matrix-free, the --multipliers of largest modulus, those nearest "
                            "+1 and -1 and the localized modes; auto (default): krylov above "
                            f"{AUTO_KRYLOV_SITES} sites")
    group.add_argument("--multipliers", type=COUNT, default=20,
                       help="multipliers of largest modulus the krylov method computes "
                            "(default 20)")
