"""Model flags: declared only by :func:`add_model_arguments` and turned into
:class:`~floquet_breathers.model.LatticeParams` only by :func:`params_from_args` (which
merges the parameters of a seed file; flags given explicitly win), and the checks of
seeds and lattices that commands share.

A flag module (:mod:`.parser`): the model is imported only inside the functions that
need it, so that ``--help`` loads no numerics.
"""

from __future__ import annotations

import argparse
import math
from typing import TYPE_CHECKING, Any

from floquet_breathers.cli.choices import (
    BOUNDARIES,
    MODULATIONS,
    PAPER_D0,
    PAPER_D2,
    PAPER_KAPPA,
)
from floquet_breathers.cli.numbers import (
    NONNEGATIVE,
    REAL,
    Number,
    add_phase_arguments,
)
from floquet_breathers.cli.parser import (
    CommandError,
    given,
    notify,
)

if TYPE_CHECKING:
    from floquet_breathers.model.params import LatticeParams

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
    from floquet_breathers.model.potentials import PotentialError, canonical_spec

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
    group = parser.add_argument_group("model (scaled units)")
    group.add_argument("--N", type=Number(3, integer=True), default=N,
                       help=f"number of sites, >= 3 (default {N})")
    group.add_argument("--kappa", type=NONNEGATIVE, default=PAPER_KAPPA, help="coupling kappa >= 0")
    group.add_argument("--d0", type=Number(1.0, low_open=True), default=PAPER_D0,
                       help="scaled distance d0 > 1 (d1 = 1/d0^3 < omega0^2 = 1, else u = 0 "
                            "is unstable)")
    group.add_argument("--d2", type=NONNEGATIVE, default=PAPER_D2,
                       help="AC depth d2 >= 0 of the magnetic force")
    if Omega is not None:
        group.add_argument("--Omega", type=NONNEGATIVE, default=Omega,
                           help="modulation frequency >= 0")
    group.add_argument("--h", type=REAL, default=0.0,
                       help="modulation wave number h (e.g. 0.5, 2pi/3)")
    add_phase_arguments(group)
    group.add_argument("--potential", type=potential_spec, default="cantilever",
                       metavar="SPEC",
                       help="on-site potential: cantilever (the paper's), linear, "
                            "'phi4(beta=-0.1)', 'morse(D=0.5, b=1)', sine-gordon, "
                            "'poly(c2=1, c3=-0.3, c4=0.2)'")
    group.add_argument("--delta", type=NONNEGATIVE, default=None,
                       help="depth of the on-site modulation of the linearized equation "
                            "u'' = -(omega_lin^2 + delta cos(h n - Omega t + phi)) u; with the "
                            "cantilever potential it sets d2 = delta d0^3 (not given: the depth "
                            "follows from --d2)")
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
    from floquet_breathers.model.params import LatticeParams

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
    import numpy as np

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


__all__ = ["MODEL_FLAGS", "ONE_QUANTITY", "add_model_arguments", "check_one_quantity",
           "check_seed_state", "flag_of", "params_from_args", "potential_spec", "require_breathers",
           "seam_warning"]
