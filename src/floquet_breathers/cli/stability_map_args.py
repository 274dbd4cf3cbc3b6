"""The flags of ``floquet-breathers stability-map``: a flag module (:mod:`.parser`), it imports no
numerics; the command runs in :mod:`.stability_map_cmd`."""

from __future__ import annotations

import argparse

from floquet_breathers.cli import dissipation_flags
from floquet_breathers.cli.breather_args import add_breather_arguments
from floquet_breathers.cli.choices import (
    PARAMETERS,
    STABILITY_MAP_SPEC_FILE,
)
from floquet_breathers.cli.model_flags import add_model_arguments
from floquet_breathers.cli.numbers import (
    POSITIVE,
)
from floquet_breathers.cli.solver_flags import add_dt_max_argument
from floquet_breathers.cli.sweep_flags import add_sweep_arguments


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "stability-map", help="stability of a breather over a grid of two parameters, with "
                              "the located events",
        description="For each value of --second, find the breather at --wb (or the start "
                    "value of --vary) and continue it over the grid of --vary with its "
                    "Floquet spectrum and located events; the class of every grid point and "
                    "the events of every row are collected into the map.  One branch file "
                    "per row is written to --out as soon as it is done; running the command "
                    "again skips the finished rows.")
    add_model_arguments(parser, N=16, Omega=None)
    dissipation_flags.add_arguments(parser)
    dissipation_flags.add_chirp_refusal(parser)
    b = parser.add_argument_group("breather")
    add_breather_arguments(b, ratio="1/2", ratio_help="1/2 (default), 1, 10, 10/3")
    g = parser.add_argument_group("grid")
    g.add_argument("--vary", default="wb", choices=PARAMETERS,
                   help="horizontal parameter, continued along each row (default wb)")
    g.add_argument("--values", default="0.955:0.98:11", metavar="A:B:N",
                   help="grid of --vary: N values from A to B (default 0.955:0.98:11)")
    g.add_argument("--start", type=POSITIVE, default=None,
                   help="start value of --vary in every row (default: the field's value; "
                        "for wb, --wb if given, else the middle of the grid)")
    g.add_argument("--second", default="d2", choices=PARAMETERS,
                   help="vertical parameter, one row per value (default d2)")
    g.add_argument("--second-values", default="0.3:0.7:5", metavar="A:B:N",
                   help="grid of --second (default 0.3:0.7:5)")
    g.add_argument("--step", type=POSITIVE, default=None,
                   help="continuation step (default: the grid spacing of --vary)")
    add_dt_max_argument(g)
    add_sweep_arguments(parser, STABILITY_MAP_SPEC_FILE, "one branch file per row, "
                        f"{STABILITY_MAP_SPEC_FILE}, stability_map.h5", "rows",
                        "the map with the event curves (PNG)")
    parser.set_defaults(func="stability_map_cmd:run_stability_map_cmd")


__all__ = ["register"]
