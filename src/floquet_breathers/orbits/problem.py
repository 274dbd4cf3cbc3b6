"""The periodic-orbit problem of a Floquet breather: what is sought, not how.

A :class:`BreatherProblem` fixes the lattice, the breather frequency ``wb``, the
commensurate ratio ``wb/Omega = m_b/m_m`` (which sets ``Omega``), the symmetric family
and the anticontinuous coding of the sites.

Families (docs/conventions.rst, "Families and reversors"), for ``h = 0`` and ``phi`` in {0, pi}
the equations are invariant under ``t -> -t``, and the two reversors are

* ``"in"`` (in phase): ``(u, p, t) -> (u, -p, -t)``; the orbit has ``p_n(0) = 0``,
  ``u_n(-t) = u_n(t)`` (cosine series in t);
* ``"quad"`` (in quadrature): ``(u, p, t) -> (-u, p, -t)``; the orbit has
  ``u_n(0) = 0``, ``u_n(-t) = -u_n(t)`` (sine series in t).

``phi = 0`` puts a modulation maximum at ``t = 0``, ``phi = pi`` a minimum: the four
families (in | quad) x (phi 0 | pi).  With ``h != 0`` the modulation
``cos(h n - Omega t)`` is mapped by ``t -> -t`` to ``cos(h n + Omega t)``, a different
system, so no reversor exists and only the full (non-symmetric) solver applies.

Damped and driven lattices (docs/damped.rst): damping breaks time reversal, so they are
never reversible (full shooting form only).  With the additive drive alone the ratio is
read against ``omega_d`` (``wb / omega_d = m_b / m_m``; ``drive_frequency`` must match);
with the parametric modulation on too it sets ``Omega`` and the drive must fit a whole
number of periods into ``T`` (:func:`.ratio.drive_periods`).  Their coding may name the
branch of each coded site instead of a sign: ``branches`` such as ``("H", "L", "L")``, the
high / middle / low coexisting responses of the single damped driven oscillator
(:mod:`.damped_seeds`); sites outside the coding sit on the low branch.  Without the
additive drive, at the first tongue of the parametric modulation (ratio 1/2), the branches
are ``"0"`` (zero state), ``"P"`` (the period-doubled parametric response) and ``"-P"``
(its half-period shift), e.g. ``("P", "0", "0")`` (:mod:`.parametric_seeds`); sites
outside the coding sit in the zero state.

A breather frequency inside the phonon band or one of its replicas
``|omega_q + m Omega|`` is allowed but flagged (:attr:`BreatherProblem.resonances`).
"""

from __future__ import annotations

import json
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, Literal, cast

import numpy as np

from floquet_breathers.model.params import LatticeParams, ParameterError, require_params
from floquet_breathers.orbits.ratio import FrequencyRatio, RatioError, drive_periods

#: Named codings of the anticontinuous limit (site amplitudes in units of the
#: single-oscillator orbit, placed around site N // 2).
MODES: dict[str, tuple[int, ...]] = {
    "st": (1,),
    "page-in": (1, 1),
    "page-anti": (1, -1),
}

FAMILIES = ("in", "quad")
Family = Literal["in", "quad"]

_PHASE_TOL = 1e-12

#: Branch names of the single damped driven oscillator's coexisting responses, by
#: amplitude: low, middle (the unstable one of a bistable range), high.
BRANCHES = ("L", "M", "H")
#: Branch names of the single damped oscillator under the parametric modulation alone: the
#: zero state, its period-doubled response and that response shifted by half its period.
PARAMETRIC_BRANCHES = ("0", "P", "-P")
#: The coding sign of a parametric branch (the core of the breather: its nonzero sites).
_PARAMETRIC_SIGN = {"0": 0, "P": 1, "-P": -1}


class ProblemError(ValueError):
    """An ill-posed breather problem; the message says which input and how to fix it."""


def parse_coding(value: str | tuple[int, ...] | list[int]) -> tuple[int, ...]:
    """A coding from a mode name (``"st"``, ``"page-in"``, ``"page-anti"``), a string
    like ``"1,0,-1"`` or a sequence of ints in {-1, 0, 1}.

    Raises :class:`ProblemError` listing the valid modes when the input is unknown.
    """
    valid = ", ".join(MODES)
    if isinstance(value, str):
        text = value.strip()
        if text in MODES:
            return MODES[text]
        try:
            entries = [int(x) for x in text.replace(" ", "").split(",") if x != ""]
        except ValueError:
            raise ProblemError(
                f"unknown mode {value!r}; use one of {valid} or a coding of site amplitudes "
                "in {-1, 0, 1} such as '1,0,-1'") from None
    else:
        try:
            entries = [int(x) for x in value]
        except (TypeError, ValueError):
            raise ProblemError(f"coding must be a sequence of ints, got {value!r}") from None
        if any(int(x) != x for x in value):
            raise ProblemError(f"coding entries must be integers in {{-1, 0, 1}}, got {value!r}")
    if not entries:
        raise ProblemError(f"empty coding {value!r}; use one of {valid} or e.g. '1,0,-1'")
    if any(x not in (-1, 0, 1) for x in entries):
        raise ProblemError(
            f"coding {value!r} has entries outside {{-1, 0, 1}}; each entry is the sign of the "
            "site's anticontinuous oscillation (0 = at rest)")
    if all(x == 0 for x in entries):
        raise ProblemError(f"coding {value!r} excites no site; put at least one 1 or -1")
    return tuple(entries)


def parse_branches(value: str | Sequence[str] | None) -> tuple[str, ...] | None:
    """A branch coding from ``"H,L,L"``, ``"P,0,0"`` or a sequence of branch names (None
    stays None).

    Additive-drive branches (:data:`BRANCHES`) and parametric ones
    (:data:`PARAMETRIC_BRANCHES`) are not mixed.  Raises :class:`ProblemError` naming the
    valid branches when an entry is none of them.
    """
    if value is None:
        return None
    entries = [x.strip().upper() for x in (value.split(",") if isinstance(value, str)
                                           else value)]
    entries = [x for x in entries if x]
    if entries and all(x in PARAMETRIC_BRANCHES for x in entries):
        if all(x == "0" for x in entries):
            raise ProblemError(f"branch coding {value!r} puts every site in the zero state; "
                               "put P (or -P) on at least one site, e.g. P,0,0")
        return tuple(entries)
    if not entries or any(x not in BRANCHES for x in entries):
        raise ProblemError(
            f"branch coding {value!r}: every entry must be one of {', '.join(BRANCHES)} (low, "
            "middle, high response of the single damped driven oscillator, e.g. H,L,L) or, "
            f"without the additive drive, one of {', '.join(PARAMETRIC_BRANCHES)} (zero "
            "state, parametric response, its half-period shift, e.g. P,0,0); not both kinds")
    return tuple(entries)


def is_parametric(branches: Sequence[str] | None) -> bool:
    """True for a parametric branch coding (entries in :data:`PARAMETRIC_BRANCHES`)."""
    return branches is not None and all(x in PARAMETRIC_BRANCHES for x in branches)


def is_branch_coding(value: object) -> bool:
    """True for a string whose comma-separated entries are single letters (``"H,L,L"``),
    possibly with ``0`` and ``-P`` entries (``"P,0,-P"``): at least one letter."""
    if not isinstance(value, str):
        return False
    entries = [x.strip().lstrip("-") for x in value.split(",") if x.strip()]
    return (bool(entries) and all(len(x) == 1 and (x.isalpha() or x == "0") for x in entries)
            and any(x.isalpha() for x in entries))


def mode_name(coding: tuple[int, ...]) -> str:
    """The mode name of a coding (``"st"`` ...) or its comma form (``"1,0,-1"``)."""
    for name, code in MODES.items():
        if code == tuple(coding):
            return name
    return ",".join(str(x) for x in coding)


@dataclass(frozen=True)
class Resonance:
    """``s wb = omega_q + m Omega`` for some q of the unmodulated band (``s = +-1``)."""

    m: int
    sign: int
    detuning: float

    def describe(self) -> str:
        """E.g. ``"wb + 1 Omega = 1.0045 inside the phonon band (replica m = -1)"``."""
        if self.m == 0 and self.sign == 1:
            return "wb inside the phonon band"
        lhs = "wb" if self.sign == 1 else "-wb"
        op = "+" if self.m < 0 else "-"
        return (f"{lhs} {op} {abs(self.m)} Omega = omega_q inside the phonon band "
                f"(replica m = {self.m}, {self.detuning:.2e} from its edge)")


def phonon_resonances(params: LatticeParams, wb: float, Omega: float) -> tuple[Resonance, ...]:
    """All integer ``m`` and signs ``s`` with ``s wb - m Omega`` in ``[omega_min, omega_max]``.

    That is, ``wb = |omega_q + m Omega|`` for a phonon ``omega_q`` of the unmodulated band
    ``omega_q^2 = omega0^2 + 2 kappa (1 - cos q)`` (first-order replicas, docs/conventions.rst).
    ``detuning`` is the distance of ``s wb - m Omega`` to the nearest band edge.  An
    unmodulated lattice (``params.is_modulated`` false: delta = 0 / d2 = 0 and no bond
    modulation) has no replicas, whatever ``Omega`` is: only ``m = 0`` is looked at.
    """
    lo, hi = params.band_edges
    found = []
    for sign in (1, -1):
        target = sign * wb
        candidates: Sequence[int]
        if Omega == 0 or not params.is_modulated:
            candidates = [0]
        else:
            candidates = range(math.ceil((target - hi) / Omega), math.floor((target - lo) / Omega)
                               + 1)
        for m in candidates:
            w = target - m * Omega
            if lo - 1e-15 <= w <= hi + 1e-15:
                found.append(Resonance(int(m), sign, float(min(w - lo, hi - w))))
    return tuple(found)


@dataclass(frozen=True)
class BreatherProblem:
    """A breather to find: lattice, frequency, ratio, family and coding.

    Build it with :meth:`create` (which sets ``Omega`` from ``wb`` and the ratio).

    Attributes
    ----------
    params : LatticeParams
        The lattice, with ``Omega = wb m_m / m_b``.
    wb : float
        Breather frequency, > 0.
    ratio : FrequencyRatio
        ``wb / Omega = m_b / m_m``.
    family : {"in", "quad"}
        In phase (``p(0) = 0``) or in quadrature (``u(0) = 0``); see the module docstring.
    coding : tuple of int
        Anticontinuous amplitudes (signs in {-1, 0, 1}) of consecutive sites starting at
        :attr:`first_site`.
    first_site : int or None
        Site of the first coded entry; ``None`` centres the coding:
        ``N // 2 - (len(coding) - 1) // 2`` (ST at ``N // 2``, Page on ``N//2, N//2 + 1``).
    turning : {+1, -1}
        In phase, the side of the turning point where the sites coded +1 start
        (``u > 0`` or ``u < 0``); it matters for potentials that are not even (Morse,
        ``poly`` with odd terms), whose sites coded -1 start at the other turning point.
    """

    params: LatticeParams
    wb: float
    ratio: FrequencyRatio
    family: Family = "in"
    coding: tuple[int, ...] = (1,)
    first_site: int | None = field(default=None)
    turning: int = 1
    branches: tuple[str, ...] | None = None

    def __post_init__(self) -> None:
        try:
            wb = float(self.wb)
        except (TypeError, ValueError):
            raise ProblemError(f"wb must be a positive number, got {self.wb!r}") from None
        if not (math.isfinite(wb) and wb > 0):
            raise ProblemError(f"the breather frequency wb must be > 0, got {self.wb!r}")
        object.__setattr__(self, "wb", wb)
        object.__setattr__(self, "ratio", FrequencyRatio.parse(self.ratio))
        if self.family not in FAMILIES:
            raise ProblemError(
                f"unknown family {self.family!r}; use 'in' (in phase, p(0) = 0) or 'quad' "
                "(in quadrature, u(0) = 0)")
        branches = parse_branches(self.branches)
        object.__setattr__(self, "branches", branches)
        if branches is not None and is_parametric(branches):
            # the core is the sites off the zero state, -P the other sign
            object.__setattr__(self, "coding", tuple(_PARAMETRIC_SIGN[b] for b in branches))
        elif branches is not None:
            # every coded site carries a response; the branch says which one
            object.__setattr__(self, "coding", (1,) * len(branches))
        object.__setattr__(self, "coding", parse_coding(self.coding))
        require_params(self.params)
        if self.params.is_chirped:
            raise ProblemError("a chirped drive (drive_chirp) sweeps its frequency and has no "
                               "periodic orbits; remove the chirp (it is for simulate)")
        if is_parametric(branches):
            self._check_parametric()
        elif branches is not None and not self.params.is_driven:
            raise ProblemError(
                f"branch coding {','.join(branches)} names responses to an additive drive, "
                "but the lattice is not driven: give drive_amplitude and drive_frequency, a "
                "parametric coding such as P,0,0, or a coding of signs such as 1,0,-1")
        if self.turning not in (1, -1) or isinstance(self.turning, bool):
            raise ProblemError(f"turning must be +1 (u > 0) or -1 (u < 0), got {self.turning!r}")
        object.__setattr__(self, "turning", int(self.turning))
        if self.family == "quad" and not self.params.has_odd_force:
            why = ("a cubic bond term" if self.params.coupling_alpha != 0 else
                   f"the {self.params.potential_name} potential, which is not even in u")
            raise ProblemError(
                "the in-quadrature family needs the reversor (u, p, t) -> (-u, p, -t), i.e. a "
                f"force odd in u; {why} breaks it: use family 'in' (choose its turning point "
                "with turning=+1 or -1)")
        omega = self.ratio.omega_for(wb)
        if self.params.is_driven and not self.params.is_modulated:
            # the additive drive alone: the ratio is against omega_d
            drive = self.params.drive_frequency
            if abs(drive - omega) > 1e-12 * omega:
                raise ProblemError(
                    f"drive_frequency = {drive:.15g} contradicts wb/omega_d = {self.ratio}: "
                    "with the additive drive alone the ratio is against omega_d (here wb "
                    f"m_m/m_b = {omega:.15g}); set wb = {drive * self.ratio.value:.15g} or "
                    "change the ratio")
        elif self.params.is_driven:
            try:
                drive_periods(self.params.drive_frequency, self.ratio.common_period(wb))
            except RatioError as exc:
                raise ProblemError(str(exc)) from None
        given = self.params.Omega
        if given != 0 and abs(given - omega) > 1e-12 * omega:
            raise ProblemError(
                f"params.Omega = {given} contradicts wb/Omega = {self.ratio}: Omega is set by wb "
                f"and the ratio (here {omega:.15g}); leave Omega at 0 or change the ratio")
        object.__setattr__(self, "params", self.params.with_(Omega=omega))
        n = self.params.N
        length = len(self.coding)
        if length > n:
            raise ProblemError(
                f"coding {mode_name(self.coding)!r} has {length} sites but the lattice has "
                f"N = {n}; use N >= {length} (a few more sites so the tails can decay)")
        first = self.first_site
        if first is None:
            first = n // 2 - (length - 1) // 2
        if isinstance(first, bool) or int(first) != first:
            raise ProblemError(f"first_site must be an integer, got {first!r}")
        if not 0 <= int(first) < n:  # not reduced modulo N: a site outside is a mistake
            raise ProblemError(f"first_site must be a site 0..{n - 1} of the N = {n} lattice, "
                               f"got {first!r}")
        object.__setattr__(self, "first_site", int(first))

    def _check_parametric(self) -> None:
        """A parametric coding names responses of the damped oscillator to the modulation
        alone at its first tongue: damping, a modulation, no additive drive, ratio 1/2."""
        code = ",".join(self.branches or ())
        params = self.params
        if params.is_driven:
            raise ProblemError(
                f"branch coding {code} names responses to the parametric modulation alone, but "
                "the lattice has an additive drive: set drive_amplitude to 0, or code the "
                "additive responses with L, M, H")
        if not params.is_damped:
            raise ProblemError(
                f"branch coding {code} names parametrically sustained responses of a damped "
                "lattice, but damping is 0: give damping (or quality_factor), or the sign "
                "coding 1,0,0 with ratio 1/2 for the period-doubled Floquet breather")
        if not params.onsite_modulated:
            raise ProblemError(
                f"branch coding {code} needs the on-site parametric modulation: give d2 > 0 "
                "(delta != 0 for the other potentials)")
        if (self.ratio.m_b, self.ratio.m_m) != (1, 2):
            raise ProblemError(
                f"branch coding {code} names the period-doubled response of the first tongue, "
                f"Omega = 2 wb: use ratio 1/2 (got {self.ratio})")

    # -- construction ---------------------------------------------------------------------
    @classmethod
    def create(cls, wb: float, ratio: str | int | FrequencyRatio, family: Family = "in",
               mode: str | tuple[int, ...] = "st", params: LatticeParams | None = None,
               first_site: int | None = None, turning: int = 1, **param_fields: Any
               ) -> BreatherProblem:
        """A problem from ``wb``, the ratio, family, mode/coding and lattice fields.

        ``params`` (default: paper values, N = 16) may be changed by keyword fields such
        as ``N=32, kappa=0.01, phi=math.pi``; ``Omega`` is always set from ``wb`` and
        the ratio.  ``N < 3`` and other bad fields raise :class:`ParameterError`.
        """
        base = params if params is not None else LatticeParams()
        if "Omega" in param_fields:
            raise ProblemError("Omega is set by wb and the ratio; do not pass it")
        try:
            base = base.with_(Omega=0.0, **param_fields)
        except TypeError as exc:
            raise ProblemError(f"unknown lattice field: {exc}") from None
        if is_branch_coding(mode):
            return cls(base, wb, FrequencyRatio.parse(ratio), family, (1,), first_site,
                       turning, parse_branches(str(mode)))
        return cls(base, wb, FrequencyRatio.parse(ratio), family, parse_coding(mode), first_site,
                   turning)

    # -- derived quantities ---------------------------------------------------------------
    @property
    def Omega(self) -> float:  # noqa: N802 - physics name
        return self.params.Omega

    @property
    def period(self) -> float:
        """Common period ``T = m_b 2 pi / wb``."""
        return self.ratio.common_period(self.wb)

    @property
    def breather_period(self) -> float:
        """``T_b = 2 pi / wb``."""
        return 2.0 * math.pi / self.wb

    @property
    def mode(self) -> str:
        if self.branches is not None:
            return ",".join(self.branches)
        return mode_name(self.coding)

    @property
    def site_branches(self) -> tuple[str, ...]:
        """The branch of every site (``"L"``, or ``"0"`` for a parametric coding, outside
        the coded window); empty without a branch coding."""
        if self.branches is None:
            return ()
        out = ["0" if is_parametric(self.branches) else "L"] * self.params.N
        for site, name in zip(self.sites, self.branches, strict=True):
            out[int(site)] = name
        return tuple(out)

    @property
    def modulation_phase_kind(self) -> str | None:
        """``"max"`` for phi = 0, ``"min"`` for phi = pi (mod 2 pi), else ``None``."""
        phi = math.remainder(self.params.phi, 2 * math.pi)
        if abs(phi) < _PHASE_TOL:
            return "max"
        if abs(abs(phi) - math.pi) < _PHASE_TOL:
            return "min"
        return None

    @property
    def is_reversible(self) -> bool:
        """True when ``t -> -t`` is a symmetry: ``h = 0``, ``phi`` in {0, pi}, and neither
        damping (which breaks it) nor an additive drive."""
        return (self.params.h == 0 and self.modulation_phase_kind is not None
                and self.params.is_hamiltonian)

    def require_reversible(self) -> None:
        """Raise :class:`ProblemError` explaining why the symmetric solver cannot be used."""
        if not self.params.is_hamiltonian:
            raise ProblemError(
                "the symmetric (reduced) solver needs a Hamiltonian lattice: damping breaks "
                "time reversal and the additive drive fixes the phase, so a damped or driven "
                "orbit has no reversor; use the full solver (form='full')")
        if self.params.h != 0:
            raise ProblemError(
                f"the symmetric (reduced) solver needs h = 0: with h = {self.params.h} the "
                "time reversal t -> -t maps cos(h n - Omega t) to cos(h n + Omega t), a "
                "different system, so no time-reversible breather exists; use the full "
                "solver (form='full')")
        if self.modulation_phase_kind is None:
            raise ProblemError(
                f"the symmetric (reduced) solver needs phi = 0 or pi (got {self.params.phi}): "
                "only then is t = 0 a turning point of the modulation; use phi = 0 / pi or "
                "the full solver (form='full')")

    @property
    def sites(self) -> np.ndarray:
        """Indices of the coded sites (``len(coding)`` consecutive sites, periodic)."""
        assert self.first_site is not None  # resolved at construction
        return (self.first_site + np.arange(len(self.coding))) % self.params.N

    @property
    def site_signs(self) -> np.ndarray:
        """Length-N array of the coding signs (zeros off the coded sites)."""
        signs = np.zeros(self.params.N)
        signs[self.sites] = self.coding
        return signs

    @property
    def coded_sites(self) -> np.ndarray:
        """The sites with a nonzero coding entry (the breather's core)."""
        return self.sites[np.asarray(self.coding) != 0]

    @property
    def center_site(self) -> int:
        """First excited site of the coding (the breather centre for ST)."""
        first_nonzero = next(i for i, c in enumerate(self.coding) if c != 0)
        return int(self.sites[first_nonzero])

    @property
    def resonances(self) -> tuple[Resonance, ...]:
        """Phonon band / replica coincidences of ``wb`` (see :func:`phonon_resonances`)."""
        return phonon_resonances(self.params, self.wb, self.Omega)

    @property
    def in_band(self) -> bool:
        """wb inside the unmodulated phonon band."""
        return any(r.m == 0 and r.sign == 1 for r in self.resonances)

    @property
    def in_replica(self) -> bool:
        """``wb = |omega_q + m Omega|`` for some m != 0 (or the negative band)."""
        return any(not (r.m == 0 and r.sign == 1) for r in self.resonances)

    @property
    def flags(self) -> dict[str, Any]:
        """Warnings about the problem: band / replica coincidences (allowed, but flagged)."""
        return {"in_band": self.in_band, "in_replica": self.in_replica,
                "resonances": [r.describe() for r in self.resonances]}

    def with_(self, **changes: Any) -> BreatherProblem:
        """A copy with problem fields (``wb``, ``ratio``, ``family``, ``coding``) or
        lattice fields (``kappa``, ``N``, ...) changed; ``Omega`` follows wb and ratio."""
        own: dict[str, Any] = {k: changes.pop(k) for k in ("wb", "ratio", "family", "coding",
                                                           "first_site", "turning", "branches")
                               if k in changes}
        if "mode" in changes:
            own["coding"] = parse_coding(changes.pop("mode"))
        params = self.params.with_(Omega=0.0, **changes)
        fields: dict[str, Any] = dict(params=params, wb=self.wb, ratio=self.ratio,
                                      family=self.family, coding=self.coding,
                                      first_site=self.first_site, turning=self.turning,
                                      branches=self.branches)
        if "coding" in own and "branches" not in own:
            fields["branches"] = None
        if ("coding" in own or "branches" in own or "N" in changes) and "first_site" not in own:
            fields["first_site"] = None  # re-centre on the new lattice / coding
        fields.update(own)
        return BreatherProblem(**fields)

    def to_dict(self) -> dict[str, Any]:
        """Problem fields as plain values (for result files and JSON)."""
        return {"wb": self.wb, "ratio": str(self.ratio), "m_b": self.ratio.m_b,
                "m_m": self.ratio.m_m, "family": self.family, "mode": self.mode,
                "coding": list(self.coding), "first_site": self.first_site,
                "turning": self.turning, "Omega": self.Omega, "period": self.period,
                **({"branches": list(self.branches)} if self.branches is not None else {})}

    @classmethod
    def from_dict(cls, params: LatticeParams, data: dict[str, Any]) -> BreatherProblem:
        coding = data["coding"]
        if isinstance(coding, str):
            coding = parse_coding(coding)
        return cls(params, float(data["wb"]), FrequencyRatio.parse(str(data["ratio"])),
                   cast(Family, str(data["family"])), tuple(int(x) for x in coding),
                   int(data["first_site"]), int(data.get("turning", 1)),
                   parse_branches(_stored_list(data.get("branches"))))


def _stored_list(value: Any) -> Any:
    """A list of strings as a result file holds it (a JSON text) back as a list."""
    if isinstance(value, str) and value.lstrip().startswith("["):
        return json.loads(value)
    return value


__all__ = ["BRANCHES", "FAMILIES", "MODES", "PARAMETRIC_BRANCHES", "BreatherProblem",
           "ParameterError", "ProblemError", "Resonance", "is_branch_coding", "is_parametric",
           "mode_name", "parse_branches", "parse_coding", "phonon_resonances"]
