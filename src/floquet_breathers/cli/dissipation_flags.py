"""The damping and drive flags of the commands that take a lattice.

``--damping`` (gamma) or ``--Q`` (gamma = omega_lin / Q), ``--drive-amplitude`` (A),
``--drive-frequency`` (omega_d), ``--drive-phase`` (psi) and ``--drive-profile``
(``uniform``, ``staggered``, ``site:K`` or a FILE of per-site weights ``w_n`` and phases
``phi_n``: ``A_n = A w_n``, ``psi_n = psi + phi_n``) of the model
``u'' + gamma u' = F(u, t) + A_n cos(omega_d t + psi_n)``.  :func:`add_arguments`
declares them, :func:`apply` puts them into a :class:`LatticeParams`, refusing an
inconsistent set with one line that names the flag and the fix.  A flag module
(:mod:`.parser`): the model is imported only by the functions that need it.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING, Any

from floquet_breathers.cli.numbers import NONNEGATIVE, POSITIVE, REAL
from floquet_breathers.cli.parser import CommandError, given

if TYPE_CHECKING:
    from floquet_breathers.model.params import LatticeParams

#: Flag destination -> LatticeParams field.
FIELDS = {"damping": "damping", "Q": "quality_factor", "drive_amplitude": "drive_amplitude",
          "drive_frequency": "drive_frequency", "drive_phase": "drive_phase"}
#: The named drive profiles (anything else is a file).
NAMED_PROFILES = ("uniform", "staggered")


def add_arguments(parser: argparse.ArgumentParser, lab: bool = False) -> None:
    """Declare the damping and drive flags (``lab``: in SI units, for ``params``)."""
    group = parser.add_argument_group(
        "damping and drive (u'' + gamma u' = F + A_n cos(omega_d t + psi_n))"
        + (" in lab units" if lab else ""))
    add_damping_arguments(group, lab)
    group.add_argument("--drive-amplitude", type=REAL, default=0.0,
                       help=("amplitude of the support (base) acceleration [m/s^2]" if lab
                             else "additive drive amplitude A (default 0: no drive)"))
    group.add_argument("--drive-frequency", type=NONNEGATIVE, default=0.0,
                       help=("drive angular frequency [rad/s]" if lab else
                             "drive angular frequency omega_d, > 0 with a drive"))
    group.add_argument("--drive-phase", type=REAL, default=0.0,
                       help="drive phase psi [rad] (default 0)")
    group.add_argument("--drive-profile", default="uniform", metavar="PROFILE",
                       help="uniform (A_n = A), staggered (psi_n = psi + n pi), site:K (only "
                            "site K), or a text FILE with one row per site: weight w_n and "
                            "optionally phase phi_n (A_n = A w_n, psi_n = psi + phi_n)")


def add_damping_arguments(group: Any, lab: bool = False) -> None:
    """Declare ``--damping`` and ``--Q`` alone (commands without an additive drive)."""
    rate = "[1/s] " if lab else ""
    group.add_argument("--damping", type=NONNEGATIVE, default=0.0,
                       help=f"viscous damping gamma >= 0 {rate}(default 0; not with --Q)")
    group.add_argument("--Q", type=POSITIVE, default=None,
                       help="quality factor Q > 0 instead of --damping: gamma = "
                            + ("omega_00 / Q (the ringdown of an isolated cantilever)" if lab
                               else "omega_lin / Q") + " (default: none, gamma is --damping)")


#: Why a command that looks for periodic orbits refuses ``--chirp``.
CHIRP_NO_ORBIT = ("a chirped drive sweeps omega_d, so the lattice has no periodic orbit to "
                  "find")

#: Why the thermal commands refuse ``--chirp``.
CHIRP_NOT_STATIONARY = ("a chirped drive sweeps omega_d, so the record is not stationary and "
                        "its spectrum and energy statistics mean nothing")


class _ChirpIsSimulate(argparse.Action):
    """``--chirp`` on a command other than ``simulate``: refused with the reason (``const``)."""

    def __call__(self, parser, namespace, values, option_string=None):
        parser.error(f"--chirp: {self.const}; run the sweep with `floquet-breathers simulate "
                     "--chirp START:END:RATE`")


def add_chirp_refusal(parser: argparse.ArgumentParser, reason: str = CHIRP_NO_ORBIT) -> None:
    """Declare ``--chirp`` (hidden) on a command that cannot take a chirped drive: given, it
    is refused at parsing, before any computing, with ``reason`` and ``simulate``."""
    parser.add_argument("--chirp", action=_ChirpIsSimulate, nargs="?", const=reason,
                        help=argparse.SUPPRESS)


def refuse_dissipation(args: argparse.Namespace, params: LatticeParams, reason: str,
                       fix: str = "") -> None:
    """Refuse a damped or driven ``params`` (of :func:`apply`) on a command whose
    computation needs the Hamiltonian lattice: one line ``FLAG: reason; drop FLAG[, fix]``."""
    if params.is_hamiltonian:
        return
    names = [flag for dest, flag in (("damping", "--damping"), ("Q", "--Q"),
                                     ("drive_amplitude", "--drive-amplitude"))
             if given(args, dest)] or ["--damping/--drive-amplitude"]
    raise CommandError(f"{' '.join(names)}: {reason}; drop {' and '.join(names)}"
                       + (f", or {fix}" if fix else ""))


def damping_of(args: argparse.Namespace, omega_lin: float) -> float:
    """gamma of ``--damping`` or ``--Q`` (``omega_lin / Q``); refuses both at once."""
    if given(args, "damping") and given(args, "Q"):
        raise CommandError("--damping and --Q give the same quantity (gamma = omega_lin / Q); "
                           "give only one of them")
    return omega_lin / args.Q if args.Q is not None else float(args.damping)


def check(args: argparse.Namespace) -> None:
    """Refuse what is inconsistent whatever the lattice (before any computing)."""
    from floquet_breathers.model.params import ParameterError, drive_site

    damping_of(args, 1.0)
    if args.drive_amplitude != 0 and args.drive_frequency == 0 and (
            given(args, "drive_amplitude") or given(args, "drive_frequency")):
        raise CommandError(f"--drive-frequency must be > 0 with --drive-amplitude "
                           f"{args.drive_amplitude:g} (a static force only shifts the "
                           "equilibrium); give --drive-frequency W > 0 or --drive-amplitude 0")
    profile = args.drive_profile
    if profile.startswith("site:"):
        try:
            drive_site(profile)
        except ParameterError:
            raise CommandError(f"--drive-profile {profile}: K must be a site index (an "
                               "integer), e.g. site:0") from None
    elif profile not in NAMED_PROFILES and not Path(profile).is_file():
        raise CommandError(f"--drive-profile {profile!r} is none of uniform, staggered, site:K "
                           "and not a file; give one of them or the path of a per-site file")


def summary_of(params: LatticeParams) -> dict[str, Any]:
    """The damping and drive of ``params`` for a command's summary (``--json`` and text):
    empty for the Hamiltonian lattice; ``gamma`` is the mean over the sites."""
    if params.is_hamiltonian:
        return {}
    out: dict[str, Any] = {"gamma": params.mean_gamma}
    if params.quality_factor is not None:
        out["quality_factor"] = params.quality_factor
    if params.is_driven:
        out.update(drive_amplitude=params.drive_amplitude,
                   drive_frequency=params.drive_frequency, drive_phase=params.drive_phase,
                   drive_profile=params.drive_profile)
    return out


def describe(params: LatticeParams) -> str:
    """One line of the damping and drive of ``params`` ("" for the Hamiltonian lattice)."""
    fields = summary_of(params)
    if not fields:
        return ""
    text = f"damped: gamma = {fields['gamma']:.6g}"
    if "drive_amplitude" in fields:
        text += (f", driven: A = {fields['drive_amplitude']:.6g}, omega_d = "
                 f"{fields['drive_frequency']:.6g} ({fields['drive_profile']})")
    return text


def read_profile(path: str, n_sites: int) -> tuple[tuple[float, ...], tuple[float, ...] | None]:
    """Weights ``w_n`` and phases ``phi_n`` (or None) of a ``--drive-profile`` FILE."""
    import numpy as np

    try:
        table = np.loadtxt(path, ndmin=2, dtype=float)
    except (OSError, ValueError) as exc:
        raise CommandError(f"--drive-profile {path}: not a table of numbers ({exc}); give one "
                           "row per site: weight [phase]") from None
    if table.shape[0] != n_sites or table.shape[1] not in (1, 2):
        raise CommandError(f"--drive-profile {path}: {table.shape[0]} rows of "
                           f"{table.shape[1]} columns; need {n_sites} rows (one per site, --N) "
                           "of weight [phase]")
    if not np.all(np.isfinite(table)):
        raise CommandError(f"--drive-profile {path}: holds non-finite numbers; give finite "
                           "weights and phases")
    phases = tuple(table[:, 1]) if table.shape[1] == 2 else None
    return tuple(table[:, 0]), phases


def apply(args: argparse.Namespace, params: LatticeParams,
          base: LatticeParams | None = None) -> LatticeParams:
    """``params`` with the damping and drive of the flags; a flag not given keeps the value
    of ``base`` (the parameters of a file read with ``--init``) when there is one.

    Raises :class:`CommandError` naming the flag and the fix when the set is inconsistent
    (also against the lattice: a ``site:K`` outside ``0..N-1``, a FILE of another length).
    """
    from floquet_breathers.model.params import LatticeParams, ParameterError, drive_site

    check(args)
    source = base if base is not None else LatticeParams(N=params.N)
    fields: dict[str, Any] = {name: getattr(source, name) for name in (
        *FIELDS.values(), "drive_profile", "drive_weights", "drive_phases")}
    for dest, name in FIELDS.items():
        if given(args, dest) or base is None:
            fields[name] = getattr(args, dest)
    if given(args, "Q"):
        fields["damping"] = 0.0
    elif given(args, "damping"):
        fields["quality_factor"] = None
    if given(args, "drive_profile") or base is None:
        profile = args.drive_profile
        site = drive_site(profile)
        fields.update(drive_profile=profile, drive_weights=None, drive_phases=None)
        if site is not None and not 0 <= site < params.N:
            raise CommandError(f"--drive-profile {profile}: K must be a site 0..{params.N - 1} "
                               f"of the --N {params.N} lattice; give site:0 .. "
                               f"site:{params.N - 1}")
        if site is None and profile not in NAMED_PROFILES:
            weights, phases = read_profile(profile, params.N)
            fields.update(drive_profile="custom", drive_weights=weights, drive_phases=phases)
    if fields["drive_amplitude"] != 0 and fields["drive_frequency"] == 0:
        raise CommandError(f"--drive-frequency must be > 0 with a drive amplitude "
                           f"{fields['drive_amplitude']:g}; give --drive-frequency W > 0")
    try:
        return params.with_(**fields)
    except ParameterError as exc:
        raise CommandError(f"damping and drive flags: {exc}") from None

