"""The flags of ``floquet-breathers panorama``: a flag module (:mod:`.parser`), it imports no
numerics; the command runs in :mod:`.panorama_cmd`."""

from __future__ import annotations

import argparse

from floquet_breathers.cli import dissipation_flags
from floquet_breathers.cli.breather_args import MODE_HELP
from floquet_breathers.cli.choices import (
    BAND_STOPS,
    MODE_NAMES,
    PANORAMA_SPEC_FILE,
)
from floquet_breathers.cli.model_flags import add_model_arguments
from floquet_breathers.cli.numbers import (
    COUNT,
    POSITIVE,
)
from floquet_breathers.cli.solver_flags import add_dt_max_argument
from floquet_breathers.cli.sweep_flags import add_sweep_arguments


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "panorama", help="stability panorama: breathers of wb/Omega = m_b/m_m for many m_m "
                         "continued in wb",
        description="For each m_m and family, find the breather at --wb-seed and continue it "
                    "in wb down to --wb-min and up to --wb-max (or until it fails or "
                    "delocalizes), with the Floquet stability of every point.  One branch "
                    "file per (m_m, family) is written to --out as soon as it is done; "
                    "running the command again skips the finished ones.")
    add_model_arguments(parser, N=16, Omega=None)
    dissipation_flags.add_arguments(parser)
    dissipation_flags.add_chirp_refusal(parser)
    s = parser.add_argument_group("panorama")
    s.add_argument("--mb", type=COUNT, default=10, help="m_b of the ratios (default 10)")
    s.add_argument("--mm", default="2:30",
                   help="m_m values: a range a:b (inclusive) or a:b:step, a list 2,3,5, or both "
                        "(default 2:30)")
    s.add_argument("--family", default="in,quad",
                   help="families, comma-separated: in (in phase), quad (in quadrature)")
    s.add_argument("--mode", default="st", choices=MODE_NAMES, help=MODE_HELP)
    s.add_argument("--wb-seed", type=POSITIVE, default=0.98,
                   help="frequency of each branch's first breather (default 0.98)")
    s.add_argument("--wb-min", type=POSITIVE, default=0.955, help="lower end in wb")
    s.add_argument("--wb-max", type=POSITIVE, default=1.03, help="upper end in wb")
    s.add_argument("--step", type=POSITIVE, default=0.0025, help="step in wb")
    s.add_argument("--stop-at-band", choices=BAND_STOPS, default="never",
                   help="stop each branch before wb enters the phonon band / a replica")
    add_dt_max_argument(s)
    add_sweep_arguments(parser, PANORAMA_SPEC_FILE, "one branch file per job, panorama.json, "
                        "panorama.h5", "jobs", "the panorama figure (PNG)")
    parser.set_defaults(func="panorama_cmd:run_panorama_cmd")


__all__ = ["register"]
