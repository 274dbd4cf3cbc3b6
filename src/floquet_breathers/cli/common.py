"""Argument helpers shared by the subcommands."""

from __future__ import annotations

import argparse
import json
import math
from typing import Any

import numpy as np

from floquet_breathers.model.params import PAPER_D0, PAPER_D2, PAPER_KAPPA, LatticeParams


def add_model_arguments(parser: argparse.ArgumentParser, N: int = 16,
                        Omega: float | None = 0.0) -> None:
    """--N --kappa --d0 --d2 --Omega --h --phase --potential --delta."""
    group = parser.add_argument_group("model (scaled units; paper defaults)")
    group.add_argument("--N", type=int, default=N, help=f"number of sites (default {N})")
    group.add_argument("--kappa", type=float, default=PAPER_KAPPA, help="coupling")
    group.add_argument("--d0", type=float, default=PAPER_D0, help="scaled distance d0")
    group.add_argument("--d2", type=float, default=PAPER_D2, help="AC depth of the magnetic force")
    if Omega is not None:
        group.add_argument("--Omega", type=float, default=Omega, help="modulation frequency")
    group.add_argument("--h", type=float, default=0.0, help="modulation wave number h")
    group.add_argument("--phase", type=float, default=0.0,
                       help="modulation phase phi (0: maximum at t = 0)")
    group.add_argument("--potential", choices=["cantilever", "linear"], default="cantilever")
    group.add_argument("--delta", type=float, default=None,
                       help="modulation depth delta; with the cantilever potential it sets "
                            "d2 = delta d0^3")


def params_from_args(args: argparse.Namespace, **overrides: Any) -> LatticeParams:
    d2 = args.d2
    delta = args.delta
    if args.potential == "cantilever" and delta is not None:
        d2 = delta * args.d0**3
        delta = None
    fields = dict(N=args.N, kappa=args.kappa, d0=args.d0, d2=d2, Omega=getattr(args, "Omega", 0.0),
                  h=args.h, phi=args.phase, potential=args.potential, delta=delta)
    fields.update(overrides)
    return LatticeParams(**fields)


def parse_modulation_phase(text: str) -> float:
    """``--modulation-phase``: ``0``/``max``, ``pi``/``min`` or a number of radians."""
    value = text.strip().lower()
    if value in ("0", "max"):
        return 0.0
    if value in ("pi", "min"):
        return math.pi
    try:
        return float(value)
    except ValueError:
        raise ValueError(f"--modulation-phase {text!r}: use 0, pi or a number (radians)"
                         ) from None


def to_jsonable(value: Any) -> Any:
    """Numbers, arrays and nested containers as plain JSON values (NaN/inf as strings)."""
    if isinstance(value, dict):
        return {str(k): to_jsonable(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [to_jsonable(v) for v in value]
    if isinstance(value, np.ndarray):
        return to_jsonable(value.tolist())
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, complex):
        return [to_jsonable(value.real), to_jsonable(value.imag)]
    if isinstance(value, float) and not math.isfinite(value):
        return str(value)
    return value


def print_json(value: Any) -> None:
    print(json.dumps(to_jsonable(value), indent=2))
