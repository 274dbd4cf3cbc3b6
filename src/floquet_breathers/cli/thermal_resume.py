"""``--resume`` of the thermal commands (``thermalize``, ``dispersion --save-run``): the run
is continued from its file, which supplies everything the flags leave out.

The lattice, the run times (``--t-therm``, ``--t-record``, ``--sample-dt``, ``--dt``,
``--scheme``, ``--therm-sample-dt``), the initial state (with its seed, its breather and
core) and what the file keeps (``--save``, ``--observables``) are the file's; a flag given
with another value than the file's is refused before anything runs, as in ``simulate
--resume``.
"""

from __future__ import annotations

import argparse
import json
from dataclasses import dataclass
from typing import Any

import numpy as np

from floquet_breathers.cli import dissipation_flags
from floquet_breathers.cli.common import CommandError, given, notify, params_from_args
from floquet_breathers.cli.streaming import check_resumable, refuse_other_value
from floquet_breathers.model.params import LatticeParams
from floquet_breathers.thermal import ThermalSetup
from floquet_breathers.thermal.initial import InitialRecord

#: Run-time flags of the thermal commands and the ThermalSetup fields they set.
SETUP_FLAGS = ("t_therm", "t_record", "sample_dt", "dt", "scheme", "therm_sample_dt",
               "thermostat", "temperature", "friction")
#: Observables every thermal file keeps (not given by --observables).
ALWAYS_KEPT = ("P", "P_outside")


@dataclass(frozen=True)
class ResumedThermal:
    """What a thermal file gives ``--resume``."""

    params: LatticeParams
    setup: ThermalSetup
    u0: np.ndarray
    p0: np.ndarray
    core: np.ndarray
    record: InitialRecord


def _plain(value: Any) -> Any:
    return value.item() if isinstance(value, np.generic) else value


def resumed_thermal_run(args: argparse.Namespace, path: Any, flag: str = "--out"
                        ) -> ResumedThermal:
    """Read the thermal run of ``path`` for ``--resume`` and set the flags not given to
    the file's (module docstring); :class:`CommandError` when the file cannot be resumed
    or a flag contradicts it."""
    if path is None:
        raise CommandError(f"--resume applies to the file of {flag}; give {flag} FILE (the "
                           "run to continue)")
    checkpoint = check_resumable(path, "ThermalRun", args)
    attrs = checkpoint.file_attrs
    base = LatticeParams.from_dict(json.loads(attrs["parameters_json"]))
    params = params_from_args(args, base=base, source=f"--resume {path}")
    if hasattr(args, "drive_amplitude"):  # a damping or drive flag contradicting the file
        params = dissipation_flags.apply(args, params, base=base)
    if params != base:
        raise CommandError(f"--resume: {path} holds another lattice than the flags give (N, "
                           "kappa, ...); resume with the same model flags or none")
    setup_fields = {k[len("setup_"):]: _plain(v) for k, v in attrs.items()
                    if k.startswith("setup_")}
    for dest in SETUP_FLAGS:
        if dest in setup_fields:
            refuse_other_value(args, dest, setup_fields[dest], path)
            if hasattr(args, dest):
                setattr(args, dest, setup_fields[dest])
    record = InitialRecord.from_dict({k[len("init_"):]: _plain(v) for k, v in attrs.items()
                                      if k.startswith("init_")})
    refuse_other_value(args, "seed", record.seed, path)
    refuse_other_value(args, "kinetic_energy", record.kinetic_energy, path)
    if not np.isfinite(record.kinetic_energy):  # else the amplitude is the largest drawn
        refuse_other_value(args, "amplitude", record.amplitude, path)
    if getattr(args, "breather", None) is not None or (hasattr(args, "init") and given(
            args, "init") and args.init != record.kind):
        raise CommandError(f"--resume: the initial state is {path}'s ({record.kind}, seed "
                           f"{record.seed}); leave --init and --breather out")
    if not given(args, "save"):
        args.save = tuple(s for s in str(attrs["stream_save"]).split(",") if s)
    if not given(args, "observables"):
        args.observables = tuple(s for s in str(attrs["stream_observables"]).split(",")
                                 if s and s not in ALWAYS_KEPT)
    if hasattr(args, "sites") and not given(args, "sites"):
        start, stop = (int(x) for x in str(attrs["stream_sites"]).split(":"))
        args.sites = None if (start, stop) == (0, params.N) else (start, stop)
    stored = checkpoint.static
    missing = [name for name in ("u0", "p0", "core") if name not in stored]
    if missing:
        raise CommandError(f"--resume: {path} holds no {', '.join(missing)}; not a thermal "
                           "run to continue")
    notify(args, f"--resume: took the run times, what is kept and the initial state "
                 f"({record.kind}, seed {record.seed}) from {path}")
    return ResumedThermal(params, ThermalSetup(**setup_fields), stored["u0"], stored["p0"],
                          stored["core"].astype(bool), record)


__all__ = ["ResumedThermal", "SETUP_FLAGS", "resumed_thermal_run"]
