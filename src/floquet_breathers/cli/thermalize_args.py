"""The flags of ``floquet-breathers thermalize``: a flag module (:mod:`.parser`), it imports no
numerics; the command runs in :mod:`.thermalize_cmd`."""

from __future__ import annotations

import argparse
import math
from pathlib import Path

from floquet_breathers.cli import dissipation_flags
from floquet_breathers.cli.choices import THERMOSTATS
from floquet_breathers.cli.dispersion_args import add_run_arguments, add_thermal_outputs
from floquet_breathers.cli.model_flags import add_model_arguments
from floquet_breathers.cli.numbers import (
    POSITIVE,
    Number,
)
from floquet_breathers.cli.outputs import add_output_flag
from floquet_breathers.cli.stream_flags import (
    add_stream_arguments,
)

#: What a streamed thermalize file keeps of the record by default.
SAVE = ("u", "p", "H", "K")

#: Friction of the Langevin bath when none is given.
DEFAULT_FRICTION = 0.1


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "thermalize", help="thermalization run: P(t), local-energy distribution, noisy systems",
        description="Run the lattice from random velocities (or positions), follow the "
                    "participation P(t) towards N/2 and compare the local-energy histogram "
                    "with exp(-e/mu)/mu, mu = 2 <kinetic energy>. With --breather, embed a "
                    "breather file (u0, p0 and its lattice parameters) at the centre of "
                    "--embed-N sites with random velocities outside a core of --core sites "
                    "(a noisy system). Defaults reproduce fig_thermalspace (linear lattice, "
                    "N 120, kappa 0.1, delta 0.05, Omega 0, h 2 pi/3).")
    add_model_arguments(parser, N=120, Omega=0.0)
    parser.set_defaults(kappa=0.1, h=2 * math.pi / 3, potential="linear", delta=0.05)
    dissipation_flags.add_arguments(parser)
    dissipation_flags.add_chirp_refusal(parser, dissipation_flags.CHIRP_NOT_STATIONARY)
    add_run_arguments(parser, init="random-velocities", t_therm=5000.0, t_record=5000.0)
    run = parser.add_argument_group("thermalization path")
    run.add_argument("--therm-sample-dt", type=POSITIVE, default=1.0,
                     help="sampling interval of P(t) during thermalization (default 1)")
    bath = parser.add_argument_group(
        "heat bath (Langevin: p' = F - gamma p + sqrt(2 gamma T) xi, BAOAB splitting)")
    bath.add_argument("--thermostat", choices=THERMOSTATS, default="none",
                      help="none: a microcanonical run; langevin: in contact with a heat bath at "
                           "--temperature, noise seeded by --seed (default: none)")
    bath.add_argument("--temperature", type=POSITIVE, default=None,
                      help="bath temperature T > 0 (needed with --thermostat langevin; "
                           "default none)")
    bath.add_argument("--friction", type=POSITIVE, default=DEFAULT_FRICTION,
                      help=f"bath friction gamma > 0 (default {DEFAULT_FRICTION:g}; the "
                           "relaxation time is about 1/gamma)")
    noisy = parser.add_argument_group("noisy system (breather + noise)")
    noisy.add_argument("--breather", type=Path, default=None,
                       help="breather file (e.g. from `floquet-breathers breather --out`); its "
                            "lattice parameters are used unless given as flags")
    noisy.add_argument("--core", type=Number(1, integer=True), default=11,
                       help="breather core sites left without noise (default 11)")
    noisy.add_argument("--embed-N", type=Number(3, integer=True), default=160,
                       help="sites of the noisy lattice (default 160)")
    analysis = parser.add_argument_group("analysis")
    analysis.add_argument("--bins", type=Number(2, 10**6, integer=True), default=40,
                          help="histogram bins over [0, 6 mu], 2 .. 1e6 (the first bin is left "
                               "out of the test)")
    analysis.add_argument("--test", choices=["ks", "chi2"], default="ks",
                          help="goodness-of-fit test of the exponential law (default ks)")
    analysis.add_argument("--time-axis", choices=["log", "linear"], default=None,
                          help="P(t) time axis (default log; linear with --breather)")
    out = parser.add_argument_group("output")
    add_output_flag(parser, out, "--out", "HDF5 file for the run (ThermalRun), written as the "
                                          "run goes (chunked, compressed; a valid file at "
                                          "every checkpoint)")
    add_output_flag(parser, out, "--plot", "P(t), histogram and energy density (PNG)")
    add_thermal_outputs(parser, out)
    add_stream_arguments(out, save=SAVE, sites=False)
    parser.set_defaults(func="thermalize_cmd:run_thermalize")


__all__ = ["DEFAULT_FRICTION", "SAVE", "register"]
