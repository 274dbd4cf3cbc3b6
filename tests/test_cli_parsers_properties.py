"""Property-based tests (Hypothesis) of the command-line parsers and parameter checks:
number expressions, ranges, frequency ratios, codings, model flags, the seam warning."""

from __future__ import annotations

import argparse
import math
from fractions import Fraction

import pytest
from hypothesis import assume, example, given, settings
from hypothesis import strategies as st

from floquet_breathers.cli.common import (
    Number,
    params_from_args,
    parse_modulation_phase,
    parse_number,
    seam_warning,
)
from floquet_breathers.cli.main import build_parser
from floquet_breathers.model import LatticeParams
from floquet_breathers.model.params import ParameterError
from floquet_breathers.orbits import FrequencyRatio
from floquet_breathers.orbits.problem import ProblemError, parse_coding
from floquet_breathers.orbits.ratio import RatioError

finite = st.floats(allow_nan=False, allow_infinity=False)
magnitudes = st.floats(min_value=0.0, max_value=1e6, allow_nan=False, allow_infinity=False)


# -- number expressions ----------------------------------------------------------------------
def _trees():
    """Expression trees: ("num", x) | ("pi",) | ("neg", t) | (op, a, b)."""
    leaves = st.one_of(magnitudes.map(lambda x: ("num", x)), st.just(("pi",)))
    return st.recursive(leaves, lambda kids: st.one_of(
        kids.map(lambda t: ("neg", t)),
        st.tuples(st.sampled_from("+-*/"), kids, kids)), max_leaves=8)


def _render(tree) -> str:
    kind = tree[0]
    if kind == "num":
        return repr(tree[1])
    if kind == "pi":
        return "pi"
    if kind == "neg":
        return f"-({_render(tree[1])})"
    return f"({_render(tree[1])}){kind}({_render(tree[2])})"


def _value(tree) -> float:
    kind = tree[0]
    if kind == "num":
        return tree[1]
    if kind == "pi":
        return math.pi
    if kind == "neg":
        return -_value(tree[1])
    a, b = _value(tree[1]), _value(tree[2])
    value = {"+": a + b, "-": a - b, "*": a * b}[kind] if kind != "/" else a / b
    if not math.isfinite(value):  # the parser refuses an overflow on the way, e.g. pi/5e-324
        raise OverflowError(f"{a} {kind} {b}")
    return value


@settings(max_examples=300, deadline=None)
@given(_trees())
def test_expressions_evaluate_like_python_arithmetic(tree):
    text = _render(tree)
    try:
        expected = _value(tree)
    except (ZeroDivisionError, OverflowError):
        with pytest.raises(ValueError):
            parse_number(text)
        return
    if not math.isfinite(expected):
        with pytest.raises(ValueError, match="finite|overflow"):
            parse_number(text)
        return
    assert parse_number(text) == expected


@settings(max_examples=300, deadline=None)
@given(st.lists(st.tuples(st.sampled_from(["+", "-", "*", "/", "**"]),
                          st.integers(min_value=1, max_value=50)), min_size=1, max_size=5),
       st.integers(min_value=1, max_value=50))
def test_precedence_is_that_of_ordinary_arithmetic(rest, first):
    text = str(first) + "".join(f"{op}{n}" for op, n in rest)
    assume(text.count("**") <= 1)  # keeps the powers small
    expected = eval(text, {"__builtins__": {}})  # the test's reference only
    if isinstance(expected, int):
        expected = float(expected)
    assume(math.isfinite(expected) and abs(expected) < 1e300)
    assert parse_number(text) == pytest.approx(expected, rel=1e-12, abs=1e-300)


@given(finite)
@example(0.0)
@example(-0.0)
@example(5e-324)
def test_every_finite_float_reads_back_exactly(x):
    assert parse_number(repr(x)) == x


@pytest.mark.parametrize(("text", "value"), [
    ("2pi/3", 2 * math.pi / 3), ("-pi/6", -math.pi / 6), ("3*pi", 3 * math.pi),
    ("pi/2", math.pi / 2), ("1e-3", 1e-3), ("-0.5", -0.5), ("2(1+pi)", 2 * (1 + math.pi)),
    ("10**9", 1e9), ("2^10", 1024.0), ("π", math.pi), (" 0.5 * PI ", 0.5 * math.pi)])
def test_the_forms_users_write(text, value):
    assert parse_number(text) == pytest.approx(value, rel=1e-15)


@pytest.mark.parametrize("text", ["nan", "inf", "-inf", "1e400", "1/0", "10**400", "pi pi",
                                  "pi(2)",
                                  "2 3", "", "(1+2", "1+", "e", "__import__('os')", "1_000",
                                  "0x10", "(-8)**(1/3)"])
def test_what_is_not_a_finite_number_is_refused(text):
    with pytest.raises(ValueError):
        parse_number(text)


@given(finite, finite, st.booleans())
def test_number_ranges_accept_exactly_the_values_inside(x, low, open_):
    kind = Number(low, low_open=open_)
    inside = x > low if open_ else x >= low
    if inside:
        assert kind(repr(x)) == x
    else:
        with pytest.raises(argparse.ArgumentTypeError, match="out of range"):
            kind(repr(x))


@given(st.integers(min_value=-10**6, max_value=10**6), st.integers(min_value=-5, max_value=5))
def test_integer_flags_take_whole_numbers_only(n, low):
    kind = Number(low, integer=True)
    if n >= low:
        assert kind(str(n)) == n and isinstance(kind(str(n)), int)
    with pytest.raises(argparse.ArgumentTypeError):
        kind(f"{n}.5")


@given(finite)
def test_modulation_phase_is_a_number_expression_or_a_name(x):
    assert parse_modulation_phase(repr(x)) == x
    assert parse_modulation_phase("max") == 0.0 and parse_modulation_phase("min") == math.pi
    assert parse_modulation_phase("pi") == math.pi and parse_modulation_phase("0") == 0.0


# -- frequency ratios and codings ------------------------------------------------------------
@given(st.integers(min_value=1, max_value=10**6), st.integers(min_value=1, max_value=10**6))
def test_ratios_are_accepted_reduced_and_refused_otherwise(a, b):
    g = math.gcd(a, b)
    if g == 1:
        ratio = FrequencyRatio.parse(f"{a}/{b}")
        assert (ratio.m_b, ratio.m_m) == (a, b)
        assert FrequencyRatio.parse(str(ratio)) == ratio
        assert ratio.fraction == Fraction(a, b)
    else:
        reduced = Fraction(a, b)
        text = str(reduced.numerator) if reduced.denominator == 1 else str(reduced)
        with pytest.raises(RatioError, match=f"write {text}"):
            FrequencyRatio.parse(f"{a}/{b}")


@given(st.integers(max_value=0), st.integers(min_value=1, max_value=100))
def test_ratios_must_be_positive(a, b):
    with pytest.raises(RatioError):
        FrequencyRatio.parse(f"{a}/{b}")
    with pytest.raises(RatioError):
        FrequencyRatio.parse(f"{b}/{a}")


@given(st.lists(st.sampled_from([-1, 0, 1]), min_size=1, max_size=12))
def test_codings_round_trip_and_need_one_excited_site(entries):
    text = ",".join(str(e) for e in entries)
    if any(entries):
        assert parse_coding(text) == tuple(entries)
    else:
        with pytest.raises(ProblemError):
            parse_coding(text)


@given(st.lists(st.integers(min_value=-5, max_value=5), min_size=1, max_size=8))
def test_codings_outside_the_three_values_are_refused(entries):
    assume(any(e not in (-1, 0, 1) for e in entries))
    with pytest.raises(ProblemError, match="outside"):
        parse_coding(",".join(str(e) for e in entries))


# -- model flags -----------------------------------------------------------------------------
PARSER = build_parser()


def _simulate_args(values: dict[str, float | int]) -> argparse.Namespace:
    argv = ["simulate"]
    for flag, value in values.items():
        argv += [f"--{flag}", repr(value)]
    args = PARSER.parse_args(argv)
    args.explicit = set(values)
    return args


@settings(max_examples=200, deadline=None)
@given(st.integers(min_value=-5, max_value=2000), st.floats(min_value=-1, max_value=10),
       st.floats(min_value=-1, max_value=10), st.floats(min_value=-1, max_value=5),
       st.floats(min_value=-1, max_value=5), st.sampled_from(["cantilever", "linear"]),
       st.none() | st.floats(min_value=-1, max_value=3))
def test_model_flags_accept_their_ranges_and_the_params_match(N, kappa, d0, d2, Omega,
                                                              potential, delta):
    values = {"N": N, "kappa": kappa, "d0": d0, "d2": d2, "Omega": Omega}
    in_range = (N >= 3 and kappa >= 0 and d0 > 1 and d2 >= 0 and Omega >= 0
                and (delta is None or delta >= 0))
    if delta is not None:
        values["delta"] = delta
    if not in_range:
        with pytest.raises(SystemExit):
            _simulate_args(values)
        return
    args = _simulate_args(values)
    args.potential = potential
    depth = (d2 / d0**3) if delta is None else delta
    if potential == "linear" and depth >= 1:
        # the one check across fields: a positive on-site stiffness (LatticeParams)
        with pytest.raises(ParameterError, match="delta"):
            params_from_args(args)
        return
    params = params_from_args(args)
    assert (params.N, params.kappa, params.d0, params.Omega) == (N, kappa, d0, Omega)
    if potential == "cantilever" and delta is not None:
        assert params.d2 == pytest.approx(delta * d0**3, rel=1e-15)  # --delta sets d2
        assert params.modulation_depth == pytest.approx(delta, rel=1e-12)
    elif potential == "linear" and delta is not None:
        assert params.modulation_depth == delta
    else:
        assert params.d2 == d2


@given(st.integers(min_value=3, max_value=500), st.integers(min_value=-50, max_value=50),
       st.floats(min_value=1e-6, max_value=0.49))
def test_seam_warning_exactly_off_the_seamless_wave_numbers(N, j, offset):
    base = LatticeParams(N=N, Omega=0.1)
    assert seam_warning(base.with_(h=2 * math.pi * j / N)) is None
    h = 2 * math.pi * (j + offset) / N
    text = seam_warning(base.with_(h=h))
    assert text is not None and f"2pi*{j}/{N}" in text


@pytest.mark.parametrize("text", ["(" * 3000 + "1" + ")" * 3000, "2**" * 3000 + "1",
                                  "-" * 3000 + "1", "[" * 5000, "1+" * 5000])
def test_huge_or_deeply_nested_expressions_are_short_refusals(text):
    """No RecursionError, and the message quotes the start of the text, not all of it."""
    with pytest.raises(ValueError) as info:
        parse_number(text)
    message = str(info.value)
    assert len(message) < 250 and "..." in message
    if text.startswith(("(", "2**", "-")):
        assert "nested too deeply" in message
