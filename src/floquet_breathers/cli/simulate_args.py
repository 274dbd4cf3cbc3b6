"""The flags of ``floquet-breathers simulate``: a flag module (:mod:`.parser`), it imports no
numerics; the command runs in :mod:`.simulate_cmd`."""

from __future__ import annotations

import argparse

from floquet_breathers.cli import dissipation_flags
from floquet_breathers.cli.model_flags import add_model_arguments
from floquet_breathers.cli.numbers import (
    NONNEGATIVE,
    POSITIVE,
    REAL,
    SEED,
)
from floquet_breathers.cli.outputs import add_lock_arguments, add_output_flag
from floquet_breathers.cli.parser import add_quiet_arguments
from floquet_breathers.cli.solver_flags import add_scheme_argument
from floquet_breathers.cli.stream_flags import (
    add_sampling_arguments,
    add_step_arguments,
    add_stream_arguments,
)

INIT_CHOICES = ("random-positions", "random-velocities", "zero")
#: Shapes of a chirp: one sweep, or there and back.
SWEEPS = ("once", "return")


def parse_chirp(text: str) -> tuple[float, float, float]:
    """``START:END:RATE`` of ``--chirp``: frequencies > 0 that differ and a rate > 0."""
    fix = ("--chirp: give START:END:RATE with frequencies START != END > 0 and a sweep rate "
           "RATE > 0, e.g. 0.9:1.1:1e-4")
    parts = text.split(":")
    try:
        start, end, rate = (REAL(x) for x in parts) if len(parts) == 3 else (0, 0, 0)
    except argparse.ArgumentTypeError:
        raise argparse.ArgumentTypeError(f"{text!r}: {fix}") from None
    if not (start > 0 and end > 0 and start != end and rate > 0):
        raise argparse.ArgumentTypeError(f"{text!r}: {fix}")
    return float(start), float(end), float(rate)


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "simulate", help="integrate the lattice with a symplectic scheme",
        description="Integrate the modulated lattice from an initial state and write a "
                    "self-describing HDF5 file (times, u, p, local energies, H, K, parameters). "
                    "A blow-up ends the run with exit code 2; the samples before it are kept "
                    "in --out with the status.")
    add_model_arguments(parser, N=128, Omega=0.0)
    dissipation_flags.add_arguments(parser)
    chirp = parser.add_argument_group(
        "chirped drive (a linear sweep of omega_d; the phase is the exact integral of "
        "omega(t))")
    chirp.add_argument("--chirp", type=parse_chirp, default=None, metavar="START:END:RATE",
                       help="sweep the drive frequency from START to END at |d omega/dt| = "
                            "RATE from the run's start, then hold END (default: none; needs "
                            "--drive-amplitude, replaces --drive-frequency)")
    chirp.add_argument("--sweep", choices=SWEEPS, default="once",
                       help="once: START -> END; return: START -> END -> START at the same "
                            "rate, the up and down sweep of a hysteresis loop (default once)")
    run = parser.add_argument_group("run")
    run.add_argument("--init", default="random-positions",
                     help=f"initial state: one of {', '.join(INIT_CHOICES)}, or an HDF5 / .npz "
                          "file holding u0 and p0 (a breather or traveling-breather file, "
                          "whose lattice parameters are used unless given) or u and p (a run, "
                          "continued from its last sample and time)")
    run.add_argument("--amplitude", type=NONNEGATIVE, default=0.5,
                     help="random values uniform in [-amplitude, amplitude] (default 0.5)")
    run.add_argument("--seed", type=SEED, default=0,
                     help="seed (>= 0) of the random initial state (recorded in the outputs)")
    run.add_argument("--t-final", type=POSITIVE, default=1000.0,
                     help="length of the run (default 1000)")
    add_step_arguments(run)
    add_scheme_argument(run)
    add_sampling_arguments(run)
    out = parser.add_argument_group("output")
    add_output_flag(parser, out, "--out", "HDF5 data file (chunked, compressed), streamed "
                                          "as the run goes to its journal FILE.partial and "
                                          "written when the run ends")
    add_output_flag(parser, out, "--plot", "energy-density plot (PNG)")
    out.add_argument("--json", action="store_true", help="print one JSON object")
    add_stream_arguments(out)
    add_lock_arguments(parser)
    add_quiet_arguments(parser)
    parser.set_defaults(func="simulate_cmd:run_simulate")


__all__ = ["INIT_CHOICES", "register"]
