"""The flags of ``floquet-breathers traveling``: a flag module (:mod:`.parser`), it imports no
numerics; the command runs in :mod:`.traveling_cmd`."""

from __future__ import annotations

import argparse
from pathlib import Path

from floquet_breathers.cli import dissipation_flags
from floquet_breathers.cli.choices import (
    CENTRE_CHOICES,
)
from floquet_breathers.cli.model_flags import add_model_arguments
from floquet_breathers.cli.numbers import (
    COUNT,
    NONNEGATIVE,
    POSITIVE,
    REAL,
    Number,
)
from floquet_breathers.cli.outputs import add_lock_arguments, add_output_flag
from floquet_breathers.cli.parser import add_quiet_arguments
from floquet_breathers.cli.solver_flags import add_dt_max_argument, add_scheme_argument


class _SeedIsRandom(argparse.Action):
    def __call__(self, parser, namespace, values, option_string=None):
        parser.error("--seed is the random seed of simulate and thermalize; here the start "
                     "of the search is --search auto|kick, or --from FILE for an orbit file")


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "traveling", help="exact traveling breather u(n + s, t + T_F) = u(n, t) and S_s M",
        description="Find an exact traveling breather with step s, fundamental time T_F, "
                    "internal frequency omega_i = 2 pi m_b/T_F and Omega = (h s + 2 pi m_m)/T_F "
                    "(Lemma 1), by Newton on S_s Phi_T_F(x) - x with the exact tangent map, then "
                    "the Floquet multipliers of S_s M.  Search 'auto': a stationary breather "
                    "kicked to the wished velocity, then continuation in kappa and d2.  "
                    "--list-sets lists the commensurate (s, m_b, m_m, T_F) near --Vb and "
                    "--omega-i.")
    add_model_arguments(parser, N=32, Omega=None)
    parser.set_defaults(kappa=0.1, d2=0.0)
    t = parser.add_argument_group("traveling breather (Lemma 1)")
    t.add_argument("--step", type=Number(integer=True), default=1,
                   help="s: sites advanced per fundamental time (integer; default 1)")
    t.add_argument("--mb", type=Number(1, integer=True), default=None,
                   help="breather line m_b >= 1")
    t.add_argument("--mm", type=Number(integer=True), default=0,
                   help="modulation line m_m (integer, default 0)")
    t.add_argument("--TF", type=POSITIVE, default=None, help="fundamental time T_F > 0")
    t.add_argument("--Omega", type=NONNEGATIVE, default=None,
                   help="modulation frequency (fixes T_F by Lemma 1 if --TF is not given)")
    t.add_argument("--omega-i", type=POSITIVE, default=None,
                   help="internal frequency omega_i = 2 pi m_b/T_F (fixes T_F)")
    t.add_argument("--Vb", type=REAL, default=None, help="velocity s/T_F (fixes T_F)")
    t.add_argument("--centre-at", choices=CENTRE_CHOICES, default="min",
                   help="Melnikov zero to place the breather at: on the modulation's minimum "
                        "or maximum (default min); --modulation-phase is the model's phi")
    dissipation_flags.add_arguments(parser)  # refused: the damped lattice has no S_s orbit
    dissipation_flags.add_chirp_refusal(parser)
    s = parser.add_argument_group("search and solver")
    s.add_argument("--search", choices=["auto", "kick"], default="auto",
                   help="auto: kick, then continuation in kappa and d2; kick: kicked seed at "
                        "the target directly")
    s.add_argument("--seed", action=_SeedIsRandom, nargs="?", help=argparse.SUPPRESS)
    s.add_argument("--from", dest="seed_file", type=Path, default=None,
                   help="orbit file (traveling or stationary breather) used as the seed")
    s.add_argument("--seed-kappa", type=POSITIVE, default=0.1,
                   help="coupling of the kicked seed when the target one fails")
    add_dt_max_argument(s)
    add_scheme_argument(s)
    sets = parser.add_argument_group("commensurate sets (no solve)")
    sets.add_argument("--list-sets", action="store_true",
                      help="list (s, m_b, m_m, T_F) near --Vb and --omega-i (and --Omega)")
    sets.add_argument("--max-step", type=COUNT, default=3, help="largest s listed")
    sets.add_argument("--count", type=COUNT, default=10, help="sets listed")
    o = parser.add_argument_group("output")
    o.add_argument("--no-spectrum", action="store_true", help="skip the Floquet analysis")
    o.add_argument("--json", action="store_true", help="print one JSON object")
    add_output_flag(parser, o, "--out", "write the orbit (HDF5)")
    add_output_flag(parser, o, "--plot", "space-time, multipliers and resonant-line XTDFT (PNG)")
    add_lock_arguments(parser)
    add_quiet_arguments(parser)
    parser.set_defaults(func="traveling_cmd:run_traveling")


__all__ = ["register"]
