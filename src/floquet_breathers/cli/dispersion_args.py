"""The flags of ``floquet-breathers dispersion``: a flag module (:mod:`.parser`), it imports no
numerics; the command runs in :mod:`.dispersion_cmd`."""

from __future__ import annotations

import argparse

from floquet_breathers.cli import dissipation_flags
from floquet_breathers.cli.choices import (
    INIT_KINDS,
    THERMAL_THEORIES,
)
from floquet_breathers.cli.model_flags import add_model_arguments
from floquet_breathers.cli.numbers import (
    NONNEGATIVE,
    POSITIVE,
    REAL,
    SEED,
    Number,
)
from floquet_breathers.cli.outputs import add_lock_arguments, add_output_flag
from floquet_breathers.cli.parser import add_quiet_arguments
from floquet_breathers.cli.solver_flags import add_scheme_argument
from floquet_breathers.cli.stream_flags import (
    add_stream_arguments,
)

#: Largest --kinetic-energy per site: far above any physical run of the scaled model, and
#: low enough that the energies, their squares (the participation P) and sums stay finite.
MAX_KINETIC_ENERGY = 1e6


#: Largest --amplitude of the random state: velocities of that size carry a mean kinetic
#: energy A^2/6 below MAX_KINETIC_ENERGY.
MAX_AMPLITUDE = 1e3


def add_run_arguments(parser: argparse.ArgumentParser, init: str, t_therm: float,
                      t_record: float) -> None:
    """--init --amplitude --kinetic-energy --seed --t-therm --t-record --sample-dt --dt."""
    run = parser.add_argument_group("thermal run")
    run.add_argument("--init", choices=INIT_KINDS, default=init,
                     help=f"random initial positions or velocities (default {init})")
    run.add_argument("--amplitude", type=Number(0.0, MAX_AMPLITUDE, low_open=True),
                     default=None,
                     help="random values uniform in [-amplitude, amplitude], 0 < A <= "
                          f"{MAX_AMPLITUDE:g} (default 0.5)")
    run.add_argument("--kinetic-energy", type=Number(0.0, MAX_KINETIC_ENERGY, low_open=True),
                     default=None,
                     help="random velocities rescaled to this mean p^2/2 per site, "
                          f"0 < K <= {MAX_KINETIC_ENERGY:g} (instead of --amplitude)")
    run.add_argument("--seed", type=SEED, default=0,
                     help="seed (>= 0) of the random initial state (recorded in the outputs)")
    run.add_argument("--t-therm", type=NONNEGATIVE, default=t_therm,
                     help=f"thermalization time (default {t_therm:g})")
    run.add_argument("--t-record", type=POSITIVE, default=t_record,
                     help=f"recorded time (default {t_record:g})")
    run.add_argument("--sample-dt", type=POSITIVE, default=0.5,
                     help="sampling interval of the record (default 0.5)")
    run.add_argument("--dt", type=POSITIVE, default=0.1,
                     help="largest integration step (the step used divides --sample-dt)")
    add_scheme_argument(run)


def add_thermal_outputs(parser: argparse.ArgumentParser, out) -> None:
    """--json, --wait-lock, --quiet, --no-progress of the thermal commands."""
    out.add_argument("--json", action="store_true", help="print one JSON object")
    add_lock_arguments(parser)
    add_quiet_arguments(parser)


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "dispersion", help="numerical dispersion relation (XTDFT) from a thermalized run",
        description="Thermalize the lattice from random positions or velocities, record, "
                    "take the space-time DFT (paper eq. XTDFTdef) and compare it with the "
                    "first-order or exact Floquet-Bloch bands. Defaults reproduce "
                    "fig_mod_spt (linear lattice, N 120, kappa 0.1, delta 0.05, "
                    "Omega 0.05, h 0.5).")
    add_model_arguments(parser, N=120, Omega=0.05)
    parser.set_defaults(kappa=0.1, h=0.5, potential="linear", delta=0.05)
    dissipation_flags.add_arguments(parser)
    dissipation_flags.add_chirp_refusal(parser, dissipation_flags.CHIRP_NOT_STATIONARY)
    add_run_arguments(parser, init="random-positions", t_therm=5000.0, t_record=5000.0)
    spec = parser.add_argument_group("spectrum")
    spec.add_argument("--theory", choices=THERMAL_THEORIES, default="first-order",
                      help="bands drawn on the map and used by the agreement metric")
    spec.add_argument("--orders", type=Number(0, 1000, integer=True), default=3,
                      help="replica orders m = -K..K of the theory (default 3)")
    spec.add_argument("--w-min", type=REAL, default=None, help="lowest frequency shown")
    spec.add_argument("--w-max", type=REAL, default=None, help="highest frequency shown")
    spec.add_argument("--window", choices=["none", "hann"], default="none",
                      help="time window before the transform (none: the paper's sum)")
    out = parser.add_argument_group("output")
    add_output_flag(parser, out, "--out", "HDF5 file for the dispersion map (DispersionMap)")
    add_output_flag(parser, out, "--save-run",
                    "HDF5 file for the whole run (ThermalRun: record, P(t), seed), written "
                    "as the run goes; the map is summed sample by sample, so --save none "
                    "keeps no u or p at all")
    add_output_flag(parser, out, "--plot", "contour plot (PNG)")
    add_thermal_outputs(parser, out)
    add_stream_arguments(out, target="--save-run", save=("u", "p"))
    parser.set_defaults(func="dispersion_cmd:run_dispersion")


__all__ = ["MAX_AMPLITUDE", "MAX_KINETIC_ENERGY", "add_run_arguments", "add_thermal_outputs",
           "register"]
