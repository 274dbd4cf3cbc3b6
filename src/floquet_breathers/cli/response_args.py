"""The flags of ``floquet-breathers response``: a flag module, it imports no numerics of
its own; the command runs in :mod:`.response_cmd`."""

from __future__ import annotations

import argparse
from collections.abc import Callable

from floquet_breathers.cli import dissipation_flags
from floquet_breathers.cli.model_flags import add_model_arguments
from floquet_breathers.cli.numbers import POSITIVE
from floquet_breathers.cli.outputs import add_lock_arguments, add_output_flag
from floquet_breathers.cli.parser import add_quiet_arguments
from floquet_breathers.cli.solver_flags import add_dt_max_argument

#: The runner, imported after parsing.
RUNNER = "response_cmd:run_response"


def register(subparsers: argparse._SubParsersAction,
             func: Callable[[argparse.Namespace], int] | str = RUNNER) -> None:
    """Add the ``response`` parser; ``func`` is its runner (its ``"module:function"`` name
    by default)."""
    parser = subparsers.add_parser(
        "response", help="frequency-response curves: the uniform response and breather "
                         "branches of a damped driven lattice against omega_d",
        description="Continue, by arclength in the drive frequency from --from to --to, the "
                    "uniform response (every site on the same branch of the single damped "
                    "driven oscillator) and the breather branches of each --code (default H: "
                    "one site high, the others low), with the Floquet multipliers, the "
                    "attractor verdict and the folds, branch points, period doublings and "
                    "Neimark-Sacker points of every branch.  The amplitude is max |u_c(t)| "
                    "of the centre site over one period.")
    add_model_arguments(parser, N=8, Omega=None)
    dissipation_flags.add_arguments(parser)
    dissipation_flags.add_chirp_refusal(parser)
    r = parser.add_argument_group("response")
    r.add_argument("--vary", default="omega_d", choices=("omega_d", "drive_frequency"),
                   help="the swept parameter: the drive frequency (the only one)")
    r.add_argument("--from", dest="lower", type=POSITIVE, required=True,
                   help="lower end of omega_d")
    r.add_argument("--to", dest="upper", type=POSITIVE, required=True,
                   help="upper end of omega_d")
    r.add_argument("--code", dest="codes", action="append", default=None,
                   help="branch coding of a breather branch (L, M, H entries, e.g. H or "
                        "H,L,H); repeat for several (none given: H)")
    r.add_argument("--no-breathers", action="store_true",
                   help="only the uniform response")
    r.add_argument("--step", type=POSITIVE, default=0.05, help="arclength step")
    add_dt_max_argument(r)
    o = parser.add_argument_group("output")
    add_output_flag(parser, o, "--out", "the response curves (HDF5, xarray-readable: point "
                    "dimension with drive_frequency as its coordinate)")
    add_output_flag(parser, o, "--plot", "the frequency-response figure")
    o.add_argument("--json", action="store_true", help="print one JSON object")
    add_lock_arguments(parser)
    add_quiet_arguments(parser)
    parser.set_defaults(func=func)
