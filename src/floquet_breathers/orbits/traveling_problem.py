"""The problem of an exact traveling breather (paper Sec. 4.A-B, Lemma 1).

An exact traveling breather on a ring of N sites repeats itself after the fundamental
time ``T_F`` shifted by the integer step ``s``:

.. math::

    u(n + s, t + T_F) = u(n, t), \\qquad V_b = s / T_F, \\quad \\omega_F = 2\\pi / T_F,
    \\quad \\omega_i = m_b\\, \\omega_F ,

with ``omega_i`` the moving-frame (internal) frequency.  The modulation
``cos(h n - Omega t + phi)`` must repeat as well, ``h s - Omega T_F = 2 pi r``, i.e.
(Lemma 1, ``m_m = -r``)

.. math::

    \\Omega = h V_b + m_m \\omega_F = \\frac{h s + 2\\pi m_m}{T_F} .

The modulation travels at ``Omega / h`` sites per unit time; ``m_m = 0`` (``r = 0``) with
``h != 0`` is the *surfing* case, the breather riding the modulation wave at
``V_b = Omega / h``.  With ``h = 0`` Lemma 1 is the stationary commensurability
``Omega T_F = 2 pi m_m``; ``s = 0`` is a stationary breather with ``wb / Omega = m_b/m_m``.
On a ring the modulation is single-valued only for ``h = 2 pi j / N``; any other ``h``
breaks the shift symmetry at the seam and is refused.

:func:`commensurate_sets` lists the ``(s, m_b, m_m, T_F)`` sets near a wished ``V_b`` and
``omega_i`` (for a given ``Omega``, or with ``Omega`` following from Lemma 1).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from floquet_breathers.model.params import LatticeParams, require_params
from floquet_breathers.orbits.problem import ProblemError

#: Relative tolerance of ``h N / (2 pi)`` being an integer (h is then snapped to 2 pi j/N).
RING_TOL = 1e-6
#: Tolerance of ``(h s - Omega T_F) / (2 pi)`` being an integer (Lemma 1).
LEMMA_TOL = 1e-9
#: Names of the fields that fix the fundamental time (exactly one is given to ``create``).
TIME_FIELDS = ("T_F", "Omega", "omega_i", "V_b")


def _integer(name: str, value: Any, minimum: int | None = None) -> int:
    if isinstance(value, bool):
        raise ProblemError(f"{name} must be an integer, got {value!r}")
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise ProblemError(f"{name} must be an integer, got {value!r}") from None
    if not (math.isfinite(number) and number.is_integer()):
        hint = (" (a whole number of sites per fundamental time: the breather repeats itself "
                "shifted by s sites)" if name == "step" else "")
        raise ProblemError(f"{name} must be an integer{hint}, got {value!r}")
    if minimum is not None and number < minimum:
        raise ProblemError(f"{name} must be an integer >= {minimum}, got {value!r}")
    return int(number)


def ring_wavenumber(h: float, N: int) -> float:
    """``h`` snapped to ``2 pi j / N``; :class:`ProblemError` with the nearest allowed values
    when ``h N / (2 pi)`` is not an integer."""
    j = h * N / (2 * math.pi)
    nearest = round(j)
    if abs(j - nearest) > RING_TOL * max(1.0, abs(j)):
        lo, hi = math.floor(j), math.ceil(j)
        raise ProblemError(
            f"h = {h:.10g} is not of the form 2 pi j/N on the ring of N = {N} sites "
            f"(j = {j:.6g}): the modulation would jump at the seam and break the shift symmetry "
            f"of a traveling breather; use h = 2pi*{lo}/{N} = {2 * math.pi * lo / N:.10g} or "
            f"h = 2pi*{hi}/{N} = {2 * math.pi * hi / N:.10g}")
    return 2 * math.pi * nearest / N


def lemma1_integer(h: float, step: int, Omega: float, T_F: float) -> float:
    """``r = (h s - Omega T_F) / (2 pi)``, which Lemma 1 requires to be an integer."""
    return (h * step - Omega * T_F) / (2 * math.pi)


def lemma1_omega(h: float, step: int, m_m: int, T_F: float) -> float:
    """``Omega = (h s + 2 pi m_m) / T_F`` (Lemma 1)."""
    return (h * step + 2 * math.pi * m_m) / T_F


def check_lemma1(h: float, step: int, Omega: float, T_F: float) -> int:
    """``m_m = -r`` for a consistent set, else :class:`ProblemError` naming the fix."""
    r = lemma1_integer(h, step, Omega, T_F)
    if abs(r - round(r)) > LEMMA_TOL * max(1.0, abs(r)):
        lo, hi = math.floor(r), math.ceil(r)
        options = ", ".join(f"T_F = {(h * step - 2 * math.pi * k) / Omega:.10g} (m_m = {-k})"
                            for k in (lo, hi) if Omega > 0 and (h * step - 2 * math.pi * k) > 0)
        raise ProblemError(
            f"step s = {step}, T_F = {T_F:.10g} and Omega = {Omega:.10g} violate Lemma 1: "
            f"h s - Omega T_F = 2 pi r needs an integer r, here r = {r:.6g} (h = {h:.6g}); "
            "give T_F (Omega then follows as (h s + 2 pi m_m)/T_F)"
            + (f", or use {options}" if options else ""))
    return -int(round(r))


@dataclass(frozen=True)
class TravelingProblem:
    """An exact traveling breather to find: lattice, step, line indices, fundamental time.

    Build it with :meth:`create` (which derives ``T_F`` from whichever of ``T_F``,
    ``Omega``, ``omega_i`` or ``V_b`` is given).

    Attributes
    ----------
    params : LatticeParams
        The lattice; its ``Omega`` is set by Lemma 1 and ``h`` snapped to ``2 pi j / N``.
        ``phi`` places the modulation (``phi = 0``: a maximum at site 0 at ``t = 0``).
    step : int
        ``s``: sites the breather advances per fundamental time (0: stationary).
    m_b : int
        Breather line index, ``omega_i = m_b omega_F`` (>= 1).
    m_m : int
        Modulation line index, ``Omega = h V_b + m_m omega_F`` (``m_m = -r``).
    T_F : float
        Fundamental time.
    """

    params: LatticeParams
    step: int
    m_b: int
    m_m: int
    T_F: float

    def __post_init__(self) -> None:
        require_params(self.params)
        if not self.params.is_periodic:
            raise ProblemError(f"a traveling breather needs a ring (boundary='periodic'), got "
                               f"boundary={self.params.boundary!r}: with free or fixed ends the "
                               "shift S_s of the orbit is not a symmetry of the lattice")
        step = _integer("step", self.step)  # (0: the stationary limit, is_stationary)
        m_b = _integer("m_b", self.m_b, minimum=1)
        m_m = _integer("m_m", self.m_m)
        try:
            t_f = float(self.T_F)
        except (TypeError, ValueError):
            raise ProblemError(f"T_F must be a positive number, got {self.T_F!r}") from None
        if not (math.isfinite(t_f) and t_f > 0):
            raise ProblemError(f"the fundamental time T_F must be > 0, got {self.T_F!r}")
        h = ring_wavenumber(self.params.h, self.params.N)
        omega = lemma1_omega(h, step, m_m, t_f)
        if omega < 0:
            raise ProblemError(
                f"Lemma 1 gives Omega = (h s + 2 pi m_m)/T_F = {omega:.6g} < 0 for s = {step}, "
                f"m_m = {m_m}, h = {h:.6g}; use m_m >= {math.ceil(-h * step / (2 * math.pi))} "
                "(Omega >= 0)")
        given = self.params.Omega
        if given != 0 and abs(given - omega) > 1e-12 * max(1.0, omega):
            other = check_lemma1(h, step, given, t_f)  # raises when not a Lemma 1 set
            raise ProblemError(
                f"params.Omega = {given:.10g} is a Lemma 1 set with m_m = {other}, not "
                f"m_m = {m_m} (which gives Omega = {omega:.10g}); pass m_m = {other} or leave "
                "Omega at 0")
        object.__setattr__(self, "step", step)
        object.__setattr__(self, "m_b", m_b)
        object.__setattr__(self, "m_m", m_m)
        object.__setattr__(self, "T_F", t_f)
        object.__setattr__(self, "params", self.params.with_(h=h, Omega=omega))

    # -- construction ---------------------------------------------------------------------
    @classmethod
    def create(cls, step: int, m_b: int, m_m: int = 0, *, T_F: float | None = None,
               Omega: float | None = None, omega_i: float | None = None,
               V_b: float | None = None, params: LatticeParams | None = None,
               **param_fields: Any) -> TravelingProblem:
        """A problem from the step, the line indices and one of ``T_F``, ``Omega``,
        ``omega_i``, ``V_b`` (the others follow from ``omega_i = 2 pi m_b / T_F``,
        ``V_b = s / T_F`` and Lemma 1); lattice fields as keywords (``N=32, kappa=0.1``)."""
        given = {k: v for k, v in (("T_F", T_F), ("Omega", Omega), ("omega_i", omega_i),
                                   ("V_b", V_b)) if v is not None}
        if len(given) != 1:
            raise ProblemError(
                "give exactly one of T_F, Omega, omega_i, V_b (the others follow from "
                f"omega_i = 2 pi m_b/T_F, V_b = s/T_F, Omega = (h s + 2 pi m_m)/T_F); got "
                f"{', '.join(given) or 'none'}")
        if "Omega" in param_fields:
            raise ProblemError("pass Omega as the keyword Omega=..., not as a lattice field")
        base = params if params is not None else LatticeParams()
        try:
            base = base.with_(Omega=0.0, **param_fields)
        except TypeError as exc:
            raise ProblemError(f"unknown lattice field: {exc}") from None
        step = _integer("step", step)
        m_b = _integer("m_b", m_b, minimum=1)
        m_m = _integer("m_m", m_m)
        name, value = next(iter(given.items()))
        value = float(value)
        if not (math.isfinite(value) and value > 0):
            raise ProblemError(f"{name} must be a positive number, got {value!r}")
        h = ring_wavenumber(base.h, base.N)
        if name == "T_F":
            t_f = value
        elif name == "omega_i":
            t_f = 2 * math.pi * m_b / value
        elif name == "V_b":
            if step == 0:
                raise ProblemError("V_b = s/T_F cannot fix T_F for a stationary breather "
                                   "(step 0); give T_F, omega_i or Omega")
            t_f = step / value
            if t_f <= 0:
                raise ProblemError(f"V_b = {value:g} > 0 needs a step s > 0, got s = {step}")
        else:
            numerator = h * step + 2 * math.pi * m_m
            if numerator <= 0:
                raise ProblemError(
                    f"Omega cannot fix T_F when h s + 2 pi m_m = {numerator:.6g} <= 0 (Lemma 1: "
                    "Omega = (h s + 2 pi m_m)/T_F); give T_F or omega_i, or a larger m_m")
            t_f = numerator / value
        return cls(base, step, m_b, m_m, t_f)

    # -- derived quantities ---------------------------------------------------------------
    @property
    def Omega(self) -> float:  # noqa: N802 - physics name
        return self.params.Omega

    @property
    def h(self) -> float:
        return self.params.h

    @property
    def period(self) -> float:
        """The integration interval of the residual: ``T_F``."""
        return self.T_F

    @property
    def omega_F(self) -> float:  # noqa: N802 - physics name
        """Fundamental frequency ``2 pi / T_F``."""
        return 2 * math.pi / self.T_F

    @property
    def omega_i(self) -> float:
        """Moving-frame (internal) frequency ``m_b omega_F``."""
        return self.m_b * self.omega_F

    @property
    def V_b(self) -> float:  # noqa: N802 - physics name
        """Breather velocity ``s / T_F`` (sites per unit time)."""
        return self.step / self.T_F

    @property
    def r(self) -> int:
        """``r`` of ``h s - Omega T_F = 2 pi r`` (``= -m_m``)."""
        return -self.m_m

    @property
    def modulation_velocity(self) -> float:
        """``Omega / h``, the speed of the modulation wave (inf for ``h = 0``)."""
        return math.inf if self.h == 0 else self.Omega / self.h

    @property
    def is_stationary(self) -> bool:
        return self.step == 0

    @property
    def is_surfing(self) -> bool:
        """``m_m = 0`` with a traveling modulation: the breather rides the wave."""
        return self.m_m == 0 and self.h != 0 and self.step != 0

    @property
    def is_modulated(self) -> bool:
        return self.params.is_modulated

    @property
    def setting(self) -> str:
        """``"unmodulated"``, ``"surfing"``, ``"time-modulated"``, ``"traveling-modulation"``
        or ``"stationary"``."""
        if self.is_stationary:
            return "stationary"
        if not self.is_modulated:
            return "unmodulated"
        if self.h == 0:
            return "time-modulated"
        return "surfing" if self.m_m == 0 else "traveling-modulation"

    def with_(self, **changes: Any) -> TravelingProblem:
        """A copy with ``step, m_b, m_m, T_F`` (or ``V_b`` / ``omega_i``, converted to
        ``T_F``) or lattice fields changed; ``Omega`` follows Lemma 1."""
        own: dict[str, Any] = {k: changes.pop(k) for k in ("step", "m_b", "m_m", "T_F")
                               if k in changes}
        if "V_b" in changes:
            step = own.get("step", self.step)
            v_b = float(changes.pop("V_b"))
            if step == 0 or not v_b * step > 0:
                raise ProblemError(f"V_b = {v_b:g} needs a step of the same sign, got {step}")
            own["T_F"] = step / v_b
        if "omega_i" in changes:
            own["T_F"] = 2 * math.pi * own.get("m_b", self.m_b) / float(changes.pop("omega_i"))
        if "Omega" in changes:
            raise ProblemError("Omega follows Lemma 1 from T_F, s and m_m; change one of those")
        params = self.params.with_(Omega=0.0, **changes)
        fields: dict[str, Any] = dict(params=params, step=self.step, m_b=self.m_b, m_m=self.m_m,
                                      T_F=self.T_F)
        fields.update(own)
        return TravelingProblem(**fields)

    def to_dict(self) -> dict[str, Any]:
        """Problem fields and derived quantities as plain values."""
        return {"step": self.step, "m_b": self.m_b, "m_m": self.m_m, "T_F": self.T_F,
                "Omega": self.Omega, "h": self.h, "phi": self.params.phi, "V_b": self.V_b,
                "omega_F": self.omega_F, "omega_i": self.omega_i, "r": self.r,
                "modulation_velocity": self.modulation_velocity, "setting": self.setting}

    @classmethod
    def from_dict(cls, params: LatticeParams, data: dict[str, Any]) -> TravelingProblem:
        return cls(params.with_(Omega=0.0), int(data["step"]), int(data["m_b"]),
                   int(data["m_m"]), float(data["T_F"]))

    def describe(self) -> str:
        """One line: the Lemma 1 set and its derived quantities."""
        vm = ("inf" if math.isinf(self.modulation_velocity)
              else f"{self.modulation_velocity:.6g}")
        return (f"s = {self.step}, m_b = {self.m_b}, m_m = {self.m_m}, T_F = {self.T_F:.10g}: "
                f"V_b = {self.V_b:.6g}, omega_i = {self.omega_i:.8g}, omega_F = "
                f"{self.omega_F:.6g}, Omega = {self.Omega:.8g}, h = {self.h:.6g} "
                f"(modulation speed {vm}), {self.setting}")


@dataclass(frozen=True)
class CommensurateSet:
    """One ``(s, m_b, m_m, T_F)`` set of Lemma 1 and its derived quantities."""

    step: int
    m_b: int
    m_m: int
    T_F: float
    V_b: float
    omega_i: float
    Omega: float
    distance: float

    def to_dict(self) -> dict[str, Any]:
        return {"step": self.step, "m_b": self.m_b, "m_m": self.m_m, "T_F": self.T_F,
                "V_b": self.V_b, "omega_i": self.omega_i, "Omega": self.Omega,
                "distance": self.distance}


def commensurate_sets(N: int, h: float, V_b: float, omega_i: float,
                      Omega: float | None = None, max_step: int = 3, count: int = 10,
                      m_m: int | None = None) -> list[CommensurateSet]:
    """The Lemma 1 sets closest to a wished velocity and internal frequency.

    With ``Omega`` given, ``T_F = (h s + 2 pi m_m) / Omega`` for integers ``s, m_m`` and
    ``m_b`` is the integer nearest ``omega_i T_F / (2 pi)``; without it ``T_F`` is the time
    that gives ``omega_i`` exactly with ``m_b`` the integer nearest ``omega_i s /
    (2 pi V_b)``, and ``Omega`` follows from Lemma 1 for ``m_m`` (default 0).  Sets with a
    common factor of ``(s, m_b, m_m)`` are left out (their fundamental time is shorter).
    Sets are ranked by ``|V/V_b - 1| + |w/omega_i - 1|``.
    """
    h = ring_wavenumber(h, int(N))
    for name, value in (("V_b", V_b), ("omega_i", omega_i)):
        if not (math.isfinite(value) and value > 0):
            raise ProblemError(f"{name} must be a positive number, got {value!r}")
    if Omega is not None and not (math.isfinite(Omega) and Omega > 0):
        raise ProblemError(f"Omega must be a positive number, got {Omega!r}")
    if not 1 <= int(max_step) <= int(N):
        raise ProblemError(f"max_step must be in 1..N = {int(N)} (on a ring a step s > N is "
                           f"the step s - N), got {max_step!r}")
    found: list[CommensurateSet] = []

    def add(step: int, m_b: int, mm: int, t_f: float) -> None:
        # a common factor g means T_F / g with (s, m_b, m_m) / g is the fundamental time
        if m_b < 1 or t_f <= 0 or math.gcd(math.gcd(step, m_b), mm) != 1:
            return
        v, w = step / t_f, 2 * math.pi * m_b / t_f
        omega = lemma1_omega(h, step, mm, t_f)
        if omega < 0:
            return
        found.append(CommensurateSet(step, m_b, mm, t_f, v, w, omega,
                                     abs(v / V_b - 1) + abs(w / omega_i - 1)))

    for step in range(1, int(max_step) + 1):
        t_wished = step / V_b
        if Omega is None:
            mm = 0 if m_m is None else int(m_m)
            centre = omega_i * t_wished / (2 * math.pi)
            for m_b in {math.floor(centre), math.ceil(centre)}:
                add(step, m_b, mm, 2 * math.pi * m_b / omega_i)
        else:
            centre = (Omega * t_wished - h * step) / (2 * math.pi)
            choices = [int(m_m)] if m_m is not None else range(math.floor(centre) - 1,
                                                               math.ceil(centre) + 2)
            for mm in choices:
                t_f = (h * step + 2 * math.pi * mm) / Omega
                if t_f <= 0:
                    continue
                c = omega_i * t_f / (2 * math.pi)
                for m_b in {math.floor(c), math.ceil(c)}:
                    add(step, m_b, mm, t_f)
    found.sort(key=lambda c: c.distance)
    return found[:int(count)]


__all__ = ["LEMMA_TOL", "RING_TOL", "TIME_FIELDS", "CommensurateSet", "TravelingProblem",
           "check_lemma1", "commensurate_sets", "lemma1_integer", "lemma1_omega",
           "ring_wavenumber"]
