"""The flags of ``floquet-breathers params``: a flag module (:mod:`.parser`), it imports no
numerics; the command runs in :mod:`.params_cmd`."""

from __future__ import annotations

import argparse

from floquet_breathers.cli import dissipation_flags
from floquet_breathers.cli.numbers import (
    NONNEGATIVE,
    POSITIVE,
    REAL,
)
from floquet_breathers.cli.parser import add_quiet_arguments
from floquet_breathers.model.lab import LabParameters

#: Number type of each lab flag (chi0, chi1, I_DC: any sign; see LabParameters).
LAB_TYPES = {"omega_00": POSITIVE, "d0": POSITIVE, "chi0": REAL, "chi1": REAL,
              "C": NONNEGATIVE, "I_DC": REAL, "I_AC": NONNEGATIVE}


LAB_HELP = {
    "omega_00": "natural angular frequency of a cantilever [rad/s]",
    "d0": "distance tip - electromagnet [m]",
    "chi0": "chi0 [m^3 s^-2]",
    "chi1": "chi1 [m^3 s^-2 A^-1]",
    "C": "coupling constant [s^-2]",
    "I_DC": "DC current [A]",
    "I_AC": "AC current amplitude [A]",
}


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "params", help="scaled model from lab parameters (paper Sec. 2)",
        description="Compute the scaled model (omega_phys, tau, sigma, d0bar, kappa, delta, d1, "
                    "d2, phonon band edges) from the lab parameters; the paper's values are the "
                    "defaults. The paper's quoted scaled numbers are printed beside ours.")
    defaults = LabParameters()
    for name, text in LAB_HELP.items():
        parser.add_argument(f"--{name.replace('_', '-')}", dest=name, type=LAB_TYPES[name],
                            default=getattr(defaults, name),
                            help=f"{text} (default {getattr(defaults, name):.6g})")
    dissipation_flags.add_arguments(parser, lab=True)
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    add_quiet_arguments(parser, progress=False)
    parser.set_defaults(func="params_cmd:run")


__all__ = ["register"]
