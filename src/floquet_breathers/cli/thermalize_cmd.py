"""``floquet-breathers thermalize``: path to equilibrium, energy distribution, noisy systems."""

from __future__ import annotations

import argparse
import math

from floquet_breathers.cli import dissipation_flags
from floquet_breathers.cli.common import (
    CommandError,
    check_seed_state,
    cli_progress,
    given,
    params_from_args,
    print_json,
    require_finite,
)
from floquet_breathers.cli.dispersion_cmd import (
    check_thermal_run,
    require_finite_result,
    setup_from_args,
    stream_thermal_run,
)
from floquet_breathers.cli.streaming import check_stream_arguments
from floquet_breathers.cli.thermal_resume import resumed_thermal_run
from floquet_breathers.model.params import ParameterError
from floquet_breathers.thermal import (
    ThermalRun,
    load_breather_state,
    noisy_breather_state,
    random_state,
    run_from_state,
)
from floquet_breathers.thermal.initial import InitialStateError

#: Mean kinetic energy per site of the noise around a breather when none is given.
DEFAULT_NOISE_KINETIC_ENERGY = 0.002


def _breather_state(args: argparse.Namespace):
    """The breather of ``--breather``: a converged, non-zero state with its lattice."""
    flag = f"--breather {args.breather}"
    try:
        state = load_breather_state(args.breather)
    except InitialStateError as exc:
        raise CommandError(f"--breather: {exc}") from None
    if state.params is None:
        raise CommandError(f"{flag}: holds no lattice parameters to embed the breather in; "
                           "pass a file written by `floquet-breathers breather --out`")
    check_seed_state(flag, state.u0, state.p0, state.attrs.get("converged"))
    if args.embed_N < state.u0.size:
        raise CommandError(f"--embed-N {args.embed_N} is smaller than the breather lattice "
                           f"(N = {state.u0.size})")
    if args.core > args.embed_N:
        raise CommandError(f"--core {args.core} exceeds --embed-N {args.embed_N}")
    return state


def embedding_lattice(state, embed_n: int):
    """The large lattice of a noisy run: the breather's, with ``N = embed_n`` and ``phi``
    moved with the breather (it is re-centred at site ``embed_n // 2``), so that it sits on
    the same phase of a modulation ``cos(h n + ...)``.  A traveling breather needs a ring on
    which its ``h = 2 pi j / N`` stays single-valued."""
    from floquet_breathers.thermal.initial import breather_center

    params = state.params
    moved = embed_n // 2 - breather_center(state.u0, state.p0)
    if str(state.attrs.get("kind", "")) == "TravelingBreather" and params.h != 0:
        j = round(params.h * params.N / (2 * math.pi))
        period = params.N // math.gcd(j, params.N)  # sites of one modulation wavelength
        if embed_n % period:
            fix = period * max(1, round(embed_n / period))
            raise CommandError(f"--embed-N {embed_n}: the traveling breather's modulation "
                               f"h = 2 pi {j}/{params.N} is single-valued only on rings of a "
                               f"multiple of {period} sites; use --embed-N {fix}")
    return params.with_(N=embed_n, phi=params.phi - params.h * moved)


#: Why a damped or driven lattice is refused with the Langevin bath, and the fix.
NOT_WITH_BATH = ("--thermostat langevin brings its own friction, whose noise balances it at "
                 "--temperature; a lattice damping without that noise, or a drive, keeps the "
                 "lattice out of the bath's equilibrium")
BATH_FIX = "give the bath's friction with --friction"


def _bath_fields(args: argparse.Namespace, seed: int) -> dict:
    """The heat-bath fields of the run's ThermalSetup (noise ``seed``), refused before any
    computing when inconsistent."""
    if args.thermostat == "none":
        for dest in ("temperature", "friction"):
            if given(args, dest):
                flag = "--" + dest
                raise CommandError(f"{flag} belongs to a heat bath: add --thermostat langevin "
                                   f"or drop {flag}")
        return {}
    if args.temperature is None:
        raise CommandError("--thermostat langevin needs --temperature T > 0 (the bath's "
                           "temperature)")
    return {"thermostat": "langevin", "temperature": args.temperature,
            "friction": args.friction, "noise_seed": seed}


def run_thermalize(args: argparse.Namespace) -> int:
    resumed = resumed_thermal_run(args, args.out) if args.resume else None
    # a resumed run's noise seed is its file's (--seed not given keeps it)
    seed = resumed.setup.noise_seed if resumed is not None else args.seed
    setup = setup_from_args(args, therm_sample_dt=args.therm_sample_dt,
                            **_bath_fields(args, seed))
    progress = cli_progress(args)
    core = None
    if resumed is not None:
        params = resumed.params
    elif args.breather is not None:
        if given(args, "N"):
            raise CommandError(f"--N {args.N}: with --breather the lattice is the breather's, "
                               f"embedded in --embed-N sites (now {args.embed_N}); drop --N "
                               f"and give --embed-N {args.N} for a lattice of {args.N} sites")
        state = _breather_state(args)
        base = embedding_lattice(state, args.embed_N)
        params = dissipation_flags.apply(
            args, params_from_args(args, base=base, source=f"--breather {args.breather}",
                                   N=args.embed_N), base=base)
    else:
        if args.init == "random-positions" and args.kinetic_energy is not None:
            raise CommandError("--kinetic-energy applies to random velocities; use --amplitude "
                               "with --init random-positions")
        params = dissipation_flags.apply(args, params_from_args(args))
    bath = setup.bath(0)
    if bath is not None:
        dissipation_flags.refuse_dissipation(args, params, NOT_WITH_BATH, BATH_FIX)
        try:
            bath.check_lattice(params)
        except ParameterError as exc:
            raise CommandError(f"--thermostat langevin: {exc}") from None
    check_stream_arguments(args, params, plot_energies=False)
    if args.out is not None and not {"u", "p"} <= set(args.save):
        raise CommandError(f"--save {','.join(args.save) or 'none'}: thermalize analyses the "
                           "record's u and p; keep u,p (and add e, H, K as wanted)")
    check_thermal_run(args, params, setup)
    if resumed is not None:
        u0, p0, core, record = resumed.u0, resumed.p0, resumed.core, resumed.record
    elif args.breather is not None:
        kinetic_energy = args.kinetic_energy
        if kinetic_energy is None and args.amplitude is None:
            kinetic_energy = DEFAULT_NOISE_KINETIC_ENERGY
        u0, p0, core, record = noisy_breather_state(
            state.u0, state.p0, params.N, core=args.core, kinetic_energy=kinetic_energy,
            amplitude=args.amplitude, seed=args.seed, source=str(args.breather))
    else:
        u0, p0, record = random_state(params.N, args.init,
                                      amplitude=0.5 if args.amplitude is None
                                      else args.amplitude,
                                      kinetic_energy=args.kinetic_energy, seed=args.seed)
    if args.out is None:
        run = run_from_state(params, u0, p0, setup, initial=record, core=core,
                             progress=progress)
    else:
        stream_thermal_run(args, args.out, params, setup, u0, p0, record, core, None)
        run = ThermalRun.load(args.out)
    if not run.record_on_disk:  # (a streamed file holds finite rows only)
        require_finite("the thermal run", {"u": run.u, "p": run.p}, "use a smaller --dt")
    outside = run.has_core
    test = run.exponential_test(outside_core=outside, method=args.test, bins=args.bins)
    summary = {**run.to_dict(), "test": test.summary(),
               **dissipation_flags.summary_of(run.params)}
    if run.params.is_damped and run.setup.thermostat == "none":
        # no noise balances the damping: the lattice relaxes to rest, not to equilibrium
        summary["thermalized"] = False
        summary["message"] += ("; the lattice is damped without a heat bath: it relaxes to "
                               "rest, not to equilibrium (a bath: --thermostat langevin)")
    require_finite_result(args.out, "the thermal diagnostics", summary,
                          "use a longer --t-record, more sites or a smaller --kinetic-energy")
    if args.out is not None:
        summary["out"] = str(args.out)
    if args.plot is not None:
        _plot(run, args, test, outside)
        summary["plot"] = str(args.plot)
    if args.json:
        print_json(summary)
        return 0
    where = f"outside the core of {int(run.core.sum())} sites" if outside else "all sites"
    print(f"thermal run N = {run.params.N} ({run.initial.kind}, seed {run.initial.seed}), "
          f"t_therm = {setup.t_therm:g}, t_record = {setup.t_record:g}, "
          f"{run.wall_time:.2f} s")
    if not run.params.is_hamiltonian:
        print(f"  {dissipation_flags.describe(run.params)}")
    if run.setup.thermostat != "none":
        print(f"  Langevin bath T = {run.setup.temperature:g}, gamma = {run.setup.friction:g}: "
              f"mean energy per site {summary['mean_energy_per_site']:.5g} "
              f"(harmonic equipartition: T)")
    print(f"  {where}: mean P = {summary['mean_participation']:.4g} vs N/2 = "
          f"{summary['equilibrium_participation']:g} "
          f"({100 * summary['participation_relative_deviation']:+.1f} %), mu = "
          f"{summary['mu']:.4g}")
    print(f"  {args.test.upper()} test of exp(-e/mu)/mu above the first bin: statistic "
          f"{test.statistic:.3g}, p = {test.p_value:.3g} ({test.n_samples} samples, strides "
          f"{test.thin_time} in time, {test.thin_sites} in sites; approximate: correlated "
          "samples)")
    print(f"  verdict: {summary['message']}")
    for key in ("out", "plot"):
        if key in summary:
            print(f"  wrote {summary[key]}")
    return 0


def _plot(run, args: argparse.Namespace, test, outside: bool) -> None:
    from floquet_breathers.plotting.thermal import plot_thermal_summary

    t, P = run.participation_path(outside_core=outside)
    hist = run.energy_histogram(outside_core=outside, bins=args.bins)
    times, e, sites_per_column = run.energy_rows()
    log_time = (args.time_axis or ("linear" if outside else "log")) == "log"
    p = run.params
    title = (f"N={p.N}, kappa={p.kappa:g}, delta={p.modulation_depth:.4g}, Omega={p.Omega:.4g}, "
             f"h={p.h:.4g} ({p.potential}), {run.initial.kind}, seed {run.initial.seed}"
             + (f", outside a core of {int(run.core.sum())}" if outside else ""))
    fig = plot_thermal_summary(t, P, run.equilibrium_participation(outside), hist.to_dict(),
                               times, e, log_time=log_time, title=title,
                               note=f"{test.method.upper()} p = {test.p_value:.2g}",
                               sites_per_column=sites_per_column)
    args.plot.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.plot, dpi=120)
    import matplotlib.pyplot as plt

    plt.close(fig)
