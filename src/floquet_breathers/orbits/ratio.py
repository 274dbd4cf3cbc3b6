"""The commensurate frequency ratio of a breather and the modulation.

Written as the paper does (eq. ``commensurateH``, docs/conventions.rst),

.. math::

    \\frac{\\omega_b}{\\Omega} = \\frac{m_b}{m_m},  \\qquad
    T = m_b \\frac{2\\pi}{\\omega_b} = m_m \\frac{2\\pi}{\\Omega},

with ``m_b, m_m`` coprime positive integers: ``"10"`` means ``Omega = wb/10``,
``"1/2"`` means ``Omega = 2 wb``.  ``T`` is the common period used by shooting,
Floquet matrices and energy checks.

With an additive drive ``A_n cos(omega_d t + psi_n)`` (docs/damped.rst) the ratio is read
against ``omega_d`` when the parametric modulation is off (``wb / omega_d = m_b / m_m``,
``T = m_m 2 pi / omega_d``); with both drives on it stays against ``Omega`` and the drive
must be commensurate with ``T``: ``omega_d T / (2 pi)`` a whole number
(:func:`drive_periods`).

A period-``k`` orbit (born at a period-doubling bifurcation: ``k = 2``) repeats after
``k T``: the ratio is the same, with ``periods = k`` (written ``"1/2x2"``), so the problem's
period is ``k m_b 2 pi / wb = k m_m 2 pi / Omega`` and ``Omega`` stays ``wb m_m / m_b``.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from fractions import Fraction

_PATTERN = re.compile(r"^\s*([+-]?\d+)\s*(?:/\s*([+-]?\d+)\s*)?(?:x\s*([+-]?\d+)\s*)?$")


class RatioError(ValueError):
    """A frequency ratio that is not a reduced fraction of positive integers."""


@dataclass(frozen=True)
class FrequencyRatio:
    """``wb / Omega = m_b / m_m`` as a reduced fraction of positive integers.

    Attributes
    ----------
    m_b : int
        Number of breather periods in the common period ``T``.
    m_m : int
        Number of modulation periods in ``T``.
    periods : int
        The orbit's period in units of ``T`` (1; 2 for a period-doubled orbit).
    """

    m_b: int
    m_m: int = 1
    periods: int = 1

    def __post_init__(self) -> None:
        for name in ("m_b", "m_m", "periods"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int):
                raise RatioError(f"{name} must be a positive integer, got {value!r}")
            if value <= 0:
                raise RatioError(
                    f"{name} must be a positive integer, got {value}; the ratio "
                    "wb/Omega = m_b/m_m is written with positive integers, e.g. 10 or 1/2")
        g = math.gcd(self.m_b, self.m_m)
        if g != 1:
            raise RatioError(
                f"ratio {self.m_b}/{self.m_m} is not reduced; write "
                f"{_text(self.m_b // g, self.m_m // g)} (the common period is then "
                f"{self.m_b // g} breather periods)")

    # -- construction ---------------------------------------------------------------------
    @classmethod
    def parse(cls, value: str | int | Fraction | FrequencyRatio) -> FrequencyRatio:
        """Read ``"10"``, ``"10/3"``, ``"1/2"``, an int, a Fraction or a ratio.

        Non-reduced (``"10/2"``), zero or negative, non-numeric and decimal (``"3.3"``)
        input raises :class:`RatioError` saying what to write instead.
        """
        if isinstance(value, FrequencyRatio):
            return value
        if isinstance(value, bool):
            raise RatioError(f"ratio must be m_b or m_b/m_m with positive integers, got {value!r}")
        if isinstance(value, int):
            return cls(value, 1)
        if isinstance(value, Fraction):
            if value <= 0:
                raise RatioError(f"ratio must be positive, got {value}")
            return cls(value.numerator, value.denominator)
        if isinstance(value, float):
            raise RatioError(_decimal_message(str(value)))
        text = str(value)
        match = _PATTERN.match(text)
        if match is None:
            try:
                float(text)
            except ValueError:
                raise RatioError(
                    f"cannot read the frequency ratio {text!r}; write wb/Omega as m_b or "
                    "m_b/m_m with positive integers, e.g. 10 (Omega = wb/10) or 1/2 "
                    "(Omega = 2 wb)") from None
            raise RatioError(_decimal_message(text))
        m_b = int(match.group(1))
        m_m = int(match.group(2)) if match.group(2) is not None else 1
        periods = int(match.group(3)) if match.group(3) is not None else 1
        if m_b <= 0 or m_m <= 0:
            raise RatioError(
                f"ratio {text.strip()!r} must be a positive fraction m_b/m_m (both > 0), "
                "e.g. 10 or 1/2")
        if periods <= 0:
            raise RatioError(f"ratio {text.strip()!r}: the number of periods after 'x' must be "
                             "a positive integer, e.g. 1/2x2 for a period-doubled orbit")
        return cls(m_b, m_m, periods)

    # -- derived quantities ---------------------------------------------------------------
    @property
    def value(self) -> float:
        """wb / Omega as a float."""
        return self.m_b / self.m_m

    @property
    def fraction(self) -> Fraction:
        return Fraction(self.m_b, self.m_m)

    @property
    def breather_periods(self) -> int:
        """Breather periods ``2 pi / wb`` in the orbit's period: ``periods m_b``."""
        return self.periods * self.m_b

    @property
    def modulation_periods(self) -> int:
        """Modulation periods ``2 pi / Omega`` in the orbit's period: ``periods m_m``."""
        return self.periods * self.m_m

    def doubled(self) -> FrequencyRatio:
        """The same ratio with twice the period (the period-doubled orbit's)."""
        return FrequencyRatio(self.m_b, self.m_m, 2 * self.periods)

    def omega_for(self, wb: float) -> float:
        """Modulation frequency ``Omega = wb m_m / m_b``."""
        return _positive_wb(wb) * self.m_m / self.m_b

    def common_period(self, wb: float) -> float:
        """``T = m_b 2 pi / wb = m_m 2 pi / Omega`` (times ``periods``)."""
        return self.breather_periods * 2.0 * math.pi / _positive_wb(wb)

    def __str__(self) -> str:
        base = _text(self.m_b, self.m_m)
        return base if self.periods == 1 else f"{base}x{self.periods}"


#: Relative tolerance of "a whole number of drive periods in T".
COMMENSURATE_TOL = 1e-9


def drive_periods(omega_d: float, period: float) -> int:
    """The number ``k = omega_d T / (2 pi)`` of additive-drive periods in ``T``.

    Raises :class:`RatioError` with the reason when ``k`` is not a whole number (relative
    tolerance :data:`COMMENSURATE_TOL`): the two drives are then incommensurate and the
    response is not ``T``-periodic.
    """
    k = float(omega_d) * float(period) / (2.0 * math.pi)
    whole = round(k)
    if whole < 1 or abs(k - whole) > COMMENSURATE_TOL * max(1.0, k):
        raise RatioError(
            f"the additive drive omega_d = {omega_d:.10g} is incommensurate with the common "
            f"period T = {period:.10g} of the parametric modulation: omega_d T / 2 pi = "
            f"{k:.10g} is not a whole number; choose omega_d = k 2 pi / T (e.g. "
            f"{max(1, whole) * 2 * math.pi / period:.10g}) or another ratio")
    return int(whole)


def _text(m_b: int, m_m: int) -> str:
    return str(m_b) if m_m == 1 else f"{m_b}/{m_m}"


def _decimal_message(text: str) -> str:
    try:
        approx = Fraction(text).limit_denominator(12)
        hint = f"e.g. {_text(approx.numerator, approx.denominator)} for {text}"
    except (ValueError, ZeroDivisionError):
        hint = "e.g. 10/3"
    return (f"ratio {text!r} looks like a decimal number; the ratio wb/Omega must be an exact "
            f"fraction of positive integers m_b/m_m ({hint})")


def _positive_wb(wb: float) -> float:
    try:
        value = float(wb)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"wb must be a positive number, got {wb!r}") from exc
    if not (math.isfinite(value) and value > 0):
        raise ValueError(f"the breather frequency wb must be > 0, got {wb!r}")
    return value
