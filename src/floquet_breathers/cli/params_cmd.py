"""``floquet-breathers params``: the scaled model from the cantilever array's lab parameters."""

from __future__ import annotations

import argparse
import math
from dataclasses import asdict

import numpy as np

from floquet_breathers.cli import dissipation_flags
from floquet_breathers.cli.common import (
    CommandError,
    print_json,
    warn,
)
from floquet_breathers.cli.params_args import LAB_HELP
from floquet_breathers.model.lab import LabParameters, ScaledModel, compare_with_paper, scale

#: Damping and drive flags (destinations) -> LabParameters fields.
LAB_DRIVE = {"Q": "Q", "damping": "damping", "drive_amplitude": "base_acceleration",
              "drive_frequency": "drive_frequency", "drive_phase": "drive_phase"}


def run(args: argparse.Namespace) -> int:
    dissipation_flags.check(args)
    lab = LabParameters(**{name: getattr(args, name) for name in LAB_HELP},
                        **{field: getattr(args, dest) for dest, field in LAB_DRIVE.items()})
    advice = "give lab values of physical size (SI units: --d0 in m, e.g. 3e-3)"
    try:
        with np.errstate(all="ignore"):
            model = scale(lab)
    except (OverflowError, ZeroDivisionError) as exc:
        kind = ("a scaled quantity divides by zero" if isinstance(exc, ZeroDivisionError)
                else "a scaled quantity exceeds the floating-point range")
        raise CommandError(f"these lab values overflow the scaled model ({kind}); {advice}"
                           ) from None
    if not model.is_finite:
        bad = [k for k, v in asdict(model).items() if not math.isfinite(v)]
        raise CommandError(f"these lab values overflow the scaled model ({', '.join(bad)} not "
                           f"finite); {advice}")
    rows = compare_with_paper(model)
    warnings = model.warnings()
    for text in warnings:
        warn(text)
    if args.json:
        print_json({"lab": asdict(lab), "scaled": asdict(model), "paper_comparison": rows,
                    "warnings": warnings})
        return 0
    print("Scaled model (paper Sec. 2 formulas)")
    hz = model.omega_phys / (2 * math.pi)
    print(f"  omega_phys  = {model.omega_phys:.6g} rad/s   ({hz:.5g} Hz)")
    print(f"  tau         = {model.tau * 1e3:.6g} ms")
    print(f"  sigma       = {model.sigma * 1e3:.6g} mm")
    print(f"  d0bar       = {model.d0bar:.6g}")
    print(f"  kappa       = {model.kappa:.6g}")
    print(f"  delta       = {model.delta:.6g}")
    print(f"  d1          = {model.d1:.6g}")
    print(f"  d2          = {model.d2:.6g}")
    print(f"  phonon band = [{model.band_bottom:.6g}, {model.band_top:.6g}] scaled, "
          f"[{model.band_bottom_hz:.5g}, {model.band_top_hz:.5g}] Hz")
    if model.gamma or model.drive_amplitude:
        print("\nDamping and base excitation, scaled (u'' + gamma u' = ... + A cos(omega_d t "
              "+ psi))")
        quality = f"{1 / model.gamma:.6g}" if model.gamma else "inf"
        print(f"  gamma       = {model.gamma:.6g}   (Q = omega_lin / gamma = {quality})")
        print(f"  A           = {model.drive_amplitude:.6g}   (base acceleration / "
              "(omega_phys^2 sigma))")
        print(f"  omega_d     = {model.drive_frequency:.6g}")
        print(f"  psi         = {model.drive_phase:.6g}   (the inertial force -m a_base: "
              "the support's phase + pi)")
        print(f"  simulate with: {simulate_flags(model, args.drive_profile)}")
    print("\nBeside the paper's quoted numbers:")
    print(f"  {'quantity':10s} {'ours':>12s} {'paper':>12s} {'rel. diff':>10s}")
    for row in rows:
        mark = "  differs" if row["differs"] else ""
        print(f"  {row['name']:10s} {row['ours']:12.6g} {row['paper']:12.6g} "
              f"{row['relative_difference']:10.2e}{mark}")
    tau_without_chi0 = 1e3 / math.sqrt(lab.omega_00**2 + abs(lab.chi1) * lab.I_DC / lab.d0**3)
    print(f"\nNote: leaving chi0 out of omega_phys gives tau = {tau_without_chi0:.4g} ms; the "
          "paper's tau seems computed that way, while its sigma, d0bar and d2 include chi0.")
    return 0


def simulate_flags(model: ScaledModel, profile: str) -> str:
    """The ``simulate`` flags of the scaled damping and drive (full precision)."""
    text = f"--damping {model.gamma!r}"
    if model.drive_amplitude:
        text += (f" --drive-amplitude {model.drive_amplitude!r} --drive-frequency "
                 f"{model.drive_frequency!r} --drive-phase {model.drive_phase!r} "
                 f"--drive-profile {profile}")
    return text
