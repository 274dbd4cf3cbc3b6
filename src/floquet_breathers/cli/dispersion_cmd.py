"""``floquet-breathers dispersion``: numerical dispersion relation (XTDFT) of a thermal run."""

from __future__ import annotations

import argparse
import math
from pathlib import Path
from typing import Any

from floquet_breathers.cli import dissipation_flags
from floquet_breathers.cli.common import (
    CommandError,
    NumericalTrouble,
    check_budget,
    check_memory,
    cli_progress,
    notify,
    params_from_args,
    print_json,
    require_finite,
    seam_warning,
    warn,
)
from floquet_breathers.cli.streaming import (
    check_stream_arguments,
    observable_functions,
)
from floquet_breathers.cli.thermal_resume import resumed_thermal_run
from floquet_breathers.io import ResultFileError
from floquet_breathers.spectral.xtdft import (
    SpectralInputError,
    XtdftAccumulator,
    check_sampling,
)
from floquet_breathers.thermal import ThermalSetup, random_state
from floquet_breathers.thermal.dispersion import (
    RecordInfo,
    compare_with_theory,
    default_w_range,
)
from floquet_breathers.thermal.streamed import StreamedThermalRun


def setup_from_args(args: argparse.Namespace, **more: float) -> ThermalSetup:
    return ThermalSetup(t_therm=args.t_therm, t_record=args.t_record, sample_dt=args.sample_dt,
                        dt=args.dt, scheme=args.scheme, **more)


#: Bytes per site and record sample of a thermal run (u, p, energies, XTDFT, copies).
BYTES_PER_SITE_SAMPLE = 8 * 10

#: Largest ``gamma t`` of a damped thermal run: its energy falls as ``exp(-gamma t)``, and
#: below ``e^-230 ~ 1e-100`` the squared local energies of the participation underflow
#: towards zero, where P is undefined.
MAX_DECAY_EXPONENT = 230.0


def check_thermal_run(args: argparse.Namespace, params, setup: ThermalSetup,
                      record_held: bool = True) -> None:
    """Refuse runs over the step or memory limits; warn about a seam in the modulation
    (``record_held``: the record is kept in memory, not only streamed)."""
    check_budget(f"--t-therm {setup.t_therm:g} + --t-record {setup.t_record:g} with --dt "
                 f"{setup.dt:g}", steps=(setup.t_therm + setup.t_record) / setup.dt,
                 fix="use a larger --dt or shorter times")
    samples = (setup.t_record / setup.sample_dt if record_held
               else setup.t_record / setup.sample_dt / 4)  # the map: half the w grid, complex
    samples += setup.t_therm / setup.therm_sample_dt
    check_memory(f"--N {params.N} with {samples:.3g} samples", params.N, samples=samples,
                 bytes_per_site_sample=BYTES_PER_SITE_SAMPLE,
                 fix="use a larger --sample-dt, a shorter --t-record or a smaller --N")
    check_decay(params, setup.t_therm + setup.t_record)
    seam = seam_warning(params)
    if seam:
        warn(seam)


def check_decay(params, duration: float) -> None:
    """Refuse a damped run whose energy ``H(t) ~ H(0) exp(-gamma t)`` (``gamma`` the mean
    over the sites) would fall below :data:`MAX_DECAY_EXPONENT` within ``duration``."""
    gamma = params.mean_gamma
    if gamma * duration > MAX_DECAY_EXPONENT:
        flag = "--Q" if params.quality_factor is not None else "--damping"
        raise CommandError(
            f"{flag}: gamma = {gamma:.4g} over --t-therm + --t-record = {duration:g} "
            f"damps the energy by exp(-gamma t) = e^-{gamma * duration:.4g}, to below what "
            f"the participation can resolve; run at most t = {MAX_DECAY_EXPONENT / gamma:.4g} "
            f"(gamma t <= {MAX_DECAY_EXPONENT:g}) or give a "
            + ("larger --Q" if flag == "--Q" else "smaller --damping"))


def stream_thermal_run(args: argparse.Namespace, path, params, setup: ThermalSetup, u0, p0,
                       record, core, xtdft: XtdftAccumulator | None) -> tuple[float, float]:
    """Run both phases streamed to ``path`` (or to no file), resuming with ``--resume``;
    a blow-up keeps the file with its status and exits with code 2.  Returns (largest
    relative K error, wall time)."""
    import time

    try:
        streamed = StreamedThermalRun(
            params, setup, u0, p0, path, initial=record, core=core, save=args.save,
            sites=getattr(args, "sites", None),
            observables=observable_functions(args.observables, params), xtdft=xtdft,
            resume=args.resume, checkpoint_seconds=args.checkpoint_every)
    except ResultFileError as exc:
        raise CommandError(f"--resume: {exc}") from None
    if args.resume:
        notify(args, f"--resume: continuing {path} from t = {streamed.writer.last_time:.6g}")
    wall = time.perf_counter()
    _, k_error, status = streamed.run(u0, p0, progress=cli_progress(args))
    if status.startswith("blow-up"):
        kept = f"kept the samples before it in {path} with the status" if path else "no file"
        raise NumericalTrouble(f"{status}; {kept}")
    return k_error, time.perf_counter() - wall


def require_finite_result(path: Path | None, what: str, value: Any, advice: str) -> None:
    """:func:`require_finite` of a result derived from the run file ``path``; when it holds
    non-finite numbers the file's status stops being ``ok`` (it says what was not finite),
    so that no file of a failed analysis reads as a good run."""
    try:
        require_finite(what, value, advice)
    except NumericalTrouble as exc:
        if path is not None and Path(path).is_file():
            import h5py

            with h5py.File(path, "r+") as handle:
                if str(handle.attrs.get("status", "ok")) == "ok":
                    handle.attrs["status"] = f"non-finite result: {exc}"
            raise NumericalTrouble(f"{exc}; {path} keeps the run with that status") from None
        raise


def run_dispersion(args: argparse.Namespace) -> int:
    resumed = (resumed_thermal_run(args, args.save_run, flag="--save-run") if args.resume
               else None)
    params = (resumed.params if resumed is not None
              else dissipation_flags.apply(args, params_from_args(args)))
    setup = setup_from_args(args)
    check_stream_arguments(args, params, target="save_run", plot_energies=False)
    check_thermal_run(args, params, setup, record_held=False)
    orders = range(-args.orders, args.orders + 1)
    w_range = None
    if args.w_min is not None or args.w_max is not None:
        lo, hi = default_w_range(params, orders)
        w_range = (lo if args.w_min is None else args.w_min, hi if args.w_max is None
                   else args.w_max)
        if not w_range[0] < w_range[1]:
            raise CommandError(f"--w-min must be below --w-max, got {w_range}")
    try:
        # refuse an aliasing sampling or a too short record before the run, not after
        check_sampling(setup.sample_dt, setup.n_record, params=params)
    except SpectralInputError as exc:
        raise CommandError(f"--sample-dt / --t-record: {exc}") from None
    if resumed is not None:
        u0, p0, record = resumed.u0, resumed.p0, resumed.record
    else:
        u0, p0, record = random_state(params.N, args.init, amplitude=0.5 if args.amplitude
                                      is None else args.amplitude,
                                      kinetic_energy=args.kinetic_energy, seed=args.seed)
    accumulator = XtdftAccumulator(params.N, setup.n_record, setup.sample_dt,
                                   window=None if args.window == "none" else args.window)
    k_error, wall = stream_thermal_run(args, args.save_run, params, setup, u0, p0, record,
                                       None, accumulator)
    dmap = accumulator.result(params=params, metadata={"seed": record.seed,
                                                       "init": record.kind,
                                                       "t_therm": setup.t_therm})
    experiment = compare_with_theory(RecordInfo(params, setup, record, k_error, wall), dmap,
                                     args.theory, orders, w_range)
    summary = {**experiment.to_dict(), **dissipation_flags.summary_of(params)}
    require_finite_result(args.save_run, "the thermal run", {"summary": summary},
                          "use a smaller --dt")
    require_finite_result(args.save_run, "the dispersion map", experiment.map.intensity,
                          "use a smaller --dt")
    if args.out is not None:
        experiment.map.save(args.out)
        summary["out"] = str(args.out)
    if args.save_run is not None:
        summary["run_file"] = str(args.save_run)
    if args.plot is not None:
        from floquet_breathers.plotting.dispersion import plot_dispersion

        title = (f"XTDFT, N={params.N}, kappa={params.kappa:g}, "
                 f"delta={params.modulation_depth:.4g}, Omega={params.Omega:g}, "
                 f"h={params.h:.4g} ({params.potential}), seed {experiment.run.initial.seed}")
        fig = plot_dispersion(experiment.map.q, experiment.map.w, experiment.map.intensity,
                              w_range=experiment.w_range,
                              bands=experiment.bands if experiment.bands.size else None,
                              band_label=f"{args.theory} bands" if experiment.bands.size
                              else None, title=title)
        args.plot.parent.mkdir(parents=True, exist_ok=True)
        fig.savefig(args.plot, dpi=130)
        import matplotlib.pyplot as plt

        plt.close(fig)
        summary["plot"] = str(args.plot)
    if args.json:
        print_json(summary)
        return 0
    print(f"XTDFT of N = {params.N}, t_record = {summary['t_record']:g} "
          f"(resolution {summary['frequency_resolution']:.3g}, Nyquist "
          f"{summary['nyquist']:.3g}), seed {summary['seed']}, run {summary['wall_time_s']:.2f} s")
    if not params.is_hamiltonian:
        print(f"  {dissipation_flags.describe(params)}")
    if experiment.agreement is not None:
        a = experiment.agreement
        print(f"  {args.theory} bands m = {-args.orders}..{args.orders}: "
              f"{100 * a.fraction:.1f} % of the weight in [{a.w_range[0]:.3g}, "
              f"{a.w_range[1]:.3g}] lies within {a.width_bins:g} bins "
              f"(control shifted by {a.control_shift:.3g}: {100 * a.control_fraction:.1f} %; "
              f"the counted bins cover {100 * a.coverage:.1f} % of the window)")
    if not math.isfinite(summary["max_relative_K_error"]) or summary[
            "max_relative_K_error"] > 1e-6:
        print(f"  warning: relative error of K = {summary['max_relative_K_error']:.2e}; "
              "use a smaller --dt")
    for key in ("out", "run_file", "plot"):
        if key in summary:
            print(f"  wrote {summary[key]}")
    return 0
