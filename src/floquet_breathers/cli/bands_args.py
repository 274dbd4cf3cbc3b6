"""The flags of ``floquet-breathers bands``: a flag module (:mod:`.parser`), it imports no
numerics; the command runs in :mod:`.bands_cmd`."""

from __future__ import annotations

import argparse

from floquet_breathers.cli.choices import PAPER_D0, PAPER_D2, PAPER_KAPPA
from floquet_breathers.cli.dissipation_flags import add_damping_arguments
from floquet_breathers.cli.numbers import (
    COUNT,
    NONNEGATIVE,
    POSITIVE,
    REAL,
    Number,
    add_phase_arguments,
)
from floquet_breathers.cli.outputs import add_lock_arguments, add_output_flag
from floquet_breathers.cli.parser import add_quiet_arguments

THEORIES = ("first-order", "exact", "both")


#: Largest |m| of a band label: replicas w - m Omega that far out are far outside any
#: XTDFT window, and every label costs a pass over the wave numbers.
MAX_ORDER = 1000


def parse_orders(text: str) -> list[int]:
    """``-3:3`` (inclusive range) or a comma list ``0,1,-1``, labels in
    ``-MAX_ORDER .. MAX_ORDER``."""
    try:
        if ":" in text:
            lo, hi = (int(x) for x in text.split(":"))
            if hi < lo:
                raise ValueError
            orders = [lo, hi]
        else:
            orders = [int(x) for x in text.split(",") if x.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"--orders {text!r}: use an inclusive range like -3:3 or a list like 0,1,-1") from None
    if any(abs(m) > MAX_ORDER for m in orders):
        raise argparse.ArgumentTypeError(
            f"--orders {text!r}: band labels m must lie in -{MAX_ORDER}..{MAX_ORDER}; give a "
            "smaller range such as -3:3")
    return list(range(orders[0], orders[1] + 1)) if ":" in text else orders


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "bands", help="phonon bands of the modulated chain (first order and exact)",
        description="Phonon bands w(q) of the linear modulated chain "
                    "u'' = -(w0^2 + delta cos(h n - Omega t)) u + kappa Lap u: first-order "
                    "replicas w = -m Omega + sqrt(w0^2 + 2 kappa (1 - cos(q + m h))) and the "
                    "exact Floquet-Bloch (Hill) bands with the weight |A_0|^2 each band has in "
                    "an XTDFT map and the growth rate where a parametric tongue makes it "
                    "unstable.  Omega = 0 needs h = 2 pi j / L (static Bloch bands).  With "
                    "--damping (or --Q) the exact growth rates are |Im w| - gamma/2 "
                    "(u = exp(-gamma t/2) v maps the damped chain to an undamped one with "
                    "stiffness w0^2 - gamma^2/4) and, for h = 0, the tongues' damping "
                    "thresholds are printed.")
    model = parser.add_argument_group("model (scaled units)")
    model.add_argument("--kappa", type=NONNEGATIVE, default=PAPER_KAPPA,
                       help="coupling kappa >= 0")
    model.add_argument("--delta", type=NONNEGATIVE, default=PAPER_D2 / PAPER_D0**3,
                       help="modulation depth delta >= 0 (default: the paper's d1 d2 = "
                            "%(default)s)")
    model.add_argument("--Omega", type=NONNEGATIVE, default=0.0,
                       help="modulation frequency >= 0")
    model.add_argument("--h", type=REAL, default=0.0,
                       help="modulation wave number h (e.g. 0.5, 2pi/3)")
    model.add_argument("--omega0", type=POSITIVE, default=1.0, help="on-site frequency > 0")
    model.add_argument("--coupling-epsilon", type=Number(0.0, 1.0, high_open=True), default=0.0,
                       help="stiffness modulation of the bonds, kappa_b = kappa (1 + epsilon "
                            "cos(h (b + 1/2) - Omega t + phi)), 0 <= epsilon < 1 (exact bands)")
    add_phase_arguments(model)
    add_damping_arguments(model)
    model.add_argument("--tongues", type=Number(1, 20, integer=True), default=3,
                       metavar="N", help="with damping: thresholds of tongues 1..N "
                                         "(default 3)")
    grid = parser.add_argument_group("wave numbers and bands")
    grid.add_argument("--q", default=None, help="comma-separated wave numbers, e.g. 0,0.5,pi/2")
    grid.add_argument("--nq", type=Number(2, integer=True), default=101,
                      help="otherwise nq equally spaced q in [0, 2 pi] (default 101)")
    grid.add_argument("--theory", choices=THEORIES, default="both",
                      help="bands to compute: the first-order replicas, the exact "
                           "Floquet-Bloch (Hill) bands, or both")
    grid.add_argument("--orders", type=parse_orders, default="-3:3",
                      help="band labels m to report: an inclusive range such as -3:3 or a "
                           "list such as 0,1,-1")
    grid.add_argument("--harmonics", type=COUNT, default=None,
                      help="truncation M of the exact solver (default: chosen from delta, "
                           "Omega, kappa)")
    grid.add_argument("--negative", action="store_true",
                      help="also report the negative-frequency branch (w -> -w(-q))")
    out = parser.add_argument_group("output")
    out.add_argument("--json", action="store_true",
                     help="print one JSON object (parameters, exact-solver status, records)")
    add_output_flag(parser, out, "--plot", "draw the bands (PNG); the table is then not "
                    "printed (--table prints it too)")
    add_output_flag(parser, out, "--out", "write the exact bands (HDF5)")
    out.add_argument("--save", action=_Renamed, nargs="?", help=argparse.SUPPRESS)
    out.add_argument("--table", action="store_true", help="print the table also with --plot")
    add_lock_arguments(parser)
    add_quiet_arguments(parser)
    parser.set_defaults(func="bands_cmd:run_bands")


class _Renamed(argparse.Action):
    def __call__(self, parser, namespace, values, option_string=None):
        parser.error("--save is now --out (the data file flag of every command): use --out "
                     "FILE")


__all__ = ["MAX_ORDER", "THEORIES", "parse_orders", "register"]
