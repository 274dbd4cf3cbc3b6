"""The flags of ``floquet-breathers continue``: a flag module (:mod:`.parser`), it imports no
numerics; the command runs in :mod:`.continue_cmd`."""

from __future__ import annotations

import argparse
from pathlib import Path

from floquet_breathers.cli import dissipation_flags
from floquet_breathers.cli.breather_args import (
    add_breather_arguments,
    add_spectrum_method_arguments,
)
from floquet_breathers.cli.choices import (
    BAND_STOPS,
    DISSIPATIVE_ALIASES,
    DISSIPATIVE_FIELDS,
    PARAMETERS,
    PREDICTORS,
)
from floquet_breathers.cli.model_flags import add_model_arguments
from floquet_breathers.cli.numbers import (
    COUNT,
    POSITIVE,
    REAL,
)
from floquet_breathers.cli.outputs import add_lock_arguments, add_output_flag
from floquet_breathers.cli.parser import add_quiet_arguments
from floquet_breathers.cli.solver_flags import add_dt_max_argument, add_scheme_argument


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "continue", help="continue a breather in wb (fixed wb/Omega) or a lattice field, with "
                         "Floquet stability along the branch",
        description="Start from the breather at --wb-start (anticontinuous seed, or --from a "
                    "breather file) and follow it to each --wb-stop (give two values, one on "
                    "each side, for both directions).  Omega = wb m_m/m_b and the common "
                    "period follow wb.  At every point: Floquet multipliers, Krein "
                    "signatures, stability class and max |lambda|.  With --out the branch "
                    "file is rewritten after every point and --resume extends it with the "
                    "options stored in it (flags given explicitly override them).")
    add_model_arguments(parser, N=16, Omega=None)
    dissipation_flags.add_arguments(parser)
    dissipation_flags.add_chirp_refusal(parser)
    b = parser.add_argument_group("breather")
    add_breather_arguments(b, ratio="1", wb_flags=("--wb-start", "--wb"),
                           ratio_help="1 (equal period), 1/2 (period doubled, Omega = 2 wb), "
                                      "2, 10/3 (default 1)")
    b.add_argument("--from", dest="seed_file", type=Path, default=None,
                   help="breather file (from `breather --out`) as the first point's seed; its "
                        "lattice, wb, ratio, family, coding and modulation phase are used "
                        "unless given")
    c = parser.add_argument_group("continuation")
    c.add_argument("--vary", default="wb",
                   choices=(*PARAMETERS, *DISSIPATIVE_FIELDS, *DISSIPATIVE_ALIASES),
                   help="continuation parameter (default wb at fixed ratio; a lattice field "
                        "such as kappa or d2 is varied at fixed wb, from its --kappa/--d2 "
                        "value; on a damped or driven lattice also omega_d (drive_frequency: "
                        "the period follows the drive), A (drive_amplitude), gamma "
                        "(damping) and Omega)")
    c.add_argument("--wb-stop", "--stop", dest="stops", type=REAL, action="append",
                   default=None,
                   help="end value of the varied parameter; repeat it with one value on each "
                        "side of the start to continue both ways")
    c.add_argument("--step", type=POSITIVE, default=0.0025, help="first step (default 0.0025)")
    c.add_argument("--min-step", type=POSITIVE, default=None,
                   help="smallest step before giving up (default step/64)")
    c.add_argument("--max-step", type=POSITIVE, default=None,
                   help="largest step after growth (default: --step)")
    c.add_argument("--predictor", choices=PREDICTORS, default="secant",
                   help="secant or natural steps in the parameter, or arclength "
                        "(pseudo-arclength: goes round folds; --step is then an arclength "
                        "step)")
    c.add_argument("--no-events", action="store_true",
                   help="do not locate events (folds, multipliers through +1/-1, Krein "
                        "collisions, band entries, delocalization)")
    c.add_argument("--stop-at", default=None, metavar="QUANTITY=VALUE",
                   help="end the branch where QUANTITY (energy, amplitude, max_u or max_abs) "
                        "reaches VALUE: a terminal event located like the built-in ones")
    c.add_argument("--from-event", default=None, metavar="FILE:INDEX",
                   help="branch switching: start the family born at event INDEX of the "
                        "branch FILE (a period-doubling event: the period-2T family; a "
                        "symmetry-breaking real event: the asymmetric family) and continue "
                        "it by arclength to --wb-stop")
    c.add_argument("--track-event", default=None, metavar="FILE:INDEX",
                   help="two-parameter continuation: follow event INDEX of the branch FILE "
                        "in the parameter --vary to --wb-stop (steps --step); --out gets the "
                        "event curve")
    c.add_argument("--stop-at-band", choices=BAND_STOPS, default="never",
                   help="stop each branch before wb enters the phonon band / a replica")
    c.add_argument("--max-background", type=POSITIVE, default=0.3,
                   help="far-site amplitude / core amplitude at which the orbit counts as "
                        "delocalized (default 0.3)")
    c.add_argument("--max-points", type=COUNT, default=2000,
                   help="most points of the branch (a resumed branch counts its earlier "
                        "points)")
    c.add_argument("--no-spectrum", action="store_true", help="skip the Floquet analysis")
    add_spectrum_method_arguments(c)
    add_dt_max_argument(c)
    add_scheme_argument(c)
    o = parser.add_argument_group("output")
    add_output_flag(parser, o, "--out", "branch file (HDF5), rewritten atomically after every "
                    "point")
    o.add_argument("--resume", action="store_true",
                   help="extend the branch in --out from its end (to --wb-stop, or to the "
                        "targets of an interrupted run) instead of starting anew")
    add_output_flag(parser, o, "--plot", "|lambda| and arg lambda along the branch (PNG)")
    o.add_argument("--json", action="store_true", help="print one JSON object")
    o.add_argument("--states", action="store_true",
                   help="with --json: include u0, p0, multipliers and Krein signs per point")
    add_lock_arguments(parser)
    add_quiet_arguments(parser)
    parser.set_defaults(func="continue_cmd:run_continue")


__all__ = ["register"]
