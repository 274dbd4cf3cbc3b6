"""``floquet-breathers simulate``: integrate the modulated lattice and save/plot the run."""

from __future__ import annotations

import argparse
import dataclasses
from pathlib import Path

import numpy as np

from floquet_breathers.cli import dissipation_flags
from floquet_breathers.cli.common import (
    CommandError,
    NumericalTrouble,
    check_budget,
    check_memory,
    cli_progress,
    given,
    params_from_args,
    print_json,
    require_finite,
    seam_warning,
    warn,
)
from floquet_breathers.cli.simulate_args import INIT_CHOICES
from floquet_breathers.cli.streaming import (
    check_stream_arguments,
    choose_dt,
    report_tolerance,
    resumed_arguments,
    sample_dt_estimate,
    sampling,
    stream_run,
)
from floquet_breathers.integrators import (
    Trajectory,
    check_dt,
    integrate,
)
from floquet_breathers.io import ResultFileError, read_result
from floquet_breathers.model.chirp import sweep_duration
from floquet_breathers.model.energy import hamiltonian
from floquet_breathers.model.params import LatticeParams, ParameterError
from floquet_breathers.thermal.initial import InitialStateError, load_breather_state

#: Bytes per site and sample held by a run (u, p, local energies and their copies).
BYTES_PER_SITE_SAMPLE = 8 * 6
#: Bytes of samples a streamed run holds before it writes them (about).
STREAM_BUFFER = 96 * 2**20


def apply_chirp(args: argparse.Namespace, params: LatticeParams, base: LatticeParams | None,
                t_start: float) -> LatticeParams:
    """``params`` with the chirp of ``--chirp``/``--sweep`` starting at ``t_start`` (the
    run's start); without ``--chirp`` the chirp of ``base`` (a resumed run or an ``--init``
    run file) is kept.  Refuses an inconsistent set before any computing."""
    if args.chirp is None:
        if given(args, "sweep"):
            raise CommandError("--sweep shapes a --chirp: give --chirp START:END:RATE too")
        chirp = base.drive_chirp if base is not None else None
        if chirp is None or not params.is_driven:
            return params.with_(drive_chirp=None) if params.drive_chirp else params
        return params.with_(drive_frequency=chirp[0], drive_chirp=chirp)
    if params.drive_amplitude == 0:
        raise CommandError("--chirp sweeps the additive drive: give --drive-amplitude A != 0")
    start, end, rate = args.chirp
    back = 1.0 if args.sweep == "return" else 0.0
    if base is not None and base.drive_chirp is not None and base.drive_chirp[:3] == (
            start, end, rate) and base.drive_chirp[4] == back:
        t_start = base.drive_chirp[3]  # the same chirp resumed: keep its start
    try:
        return params.with_(drive_frequency=start, drive_chirp=(start, end, rate, t_start, back))
    except ParameterError as exc:
        raise CommandError(f"--chirp: {exc}") from None


@dataclasses.dataclass(frozen=True)
class InitialState:
    """The state to start from, the time it belongs to and the file's parameters."""

    u0: np.ndarray | None
    p0: np.ndarray | None
    t0: float = 0.0
    params: LatticeParams | None = None


def read_initial_file(init: str) -> InitialState:
    """u0, p0 (and lattice parameters, start time) of the file named by ``--init``."""
    path = Path(init)
    if not path.is_file():
        raise CommandError(f"--init {init!r} is neither one of {', '.join(INIT_CHOICES)} nor a "
                           "file")
    if path.suffix == ".npz":
        try:
            with np.load(path, allow_pickle=False) as data:
                arrays = dict(data)
        except (OSError, ValueError) as exc:
            raise CommandError(f"--init {path}: not a readable .npz file ({exc})") from None
        if "u0" not in arrays or "p0" not in arrays:
            raise CommandError(f"--init {path}: holds no u0 and p0 arrays to start from")
        return InitialState(*(_state_array(path, name, arrays[name]) for name in ("u0", "p0")))
    try:
        arrays, _, attrs = read_result(path)
    except ResultFileError as exc:
        raise CommandError(f"--init {exc}") from None
    if "u0" in arrays and "p0" in arrays:
        try:
            state = load_breather_state(path)
        except InitialStateError as exc:
            raise CommandError(f"--init {exc}") from None
        return InitialState(state.u0, state.p0, 0.0, state.params)
    if "u" in arrays and "p" in arrays and attrs.get("kind") == "Trajectory":
        run = Trajectory.load(path)
        return InitialState(run.u[-1], run.p[-1], float(run.times[-1]), run.params)
    raise CommandError(f"--init {path}: holds no u0/p0 (or u/p) arrays to start from")


def _state_array(path: Path, name: str, array: np.ndarray) -> np.ndarray:
    """``array`` of an .npz file as one real state of the lattice (one value per site)."""
    if array.dtype.kind not in "biuf":
        raise CommandError(f"--init {path}: {name} holds {array.dtype} values, not real "
                           "numbers; save the state as a float array")
    if array.ndim != 1:
        raise CommandError(f"--init {path}: {name} has shape {array.shape}, not one value per "
                           "site; save one state (a 1-D array of N values)")
    return np.asarray(array, dtype=float)


def initial_state(params: LatticeParams, init: str, amplitude: float, seed: int,
                  state: InitialState | None = None) -> tuple[np.ndarray, np.ndarray]:
    """The initial (u0, p0) named by ``--init`` (``state``: what the file held)."""
    n = params.N
    rng = np.random.default_rng(seed)
    if init == "zero":
        return np.zeros(n), np.zeros(n)
    if init == "random-positions":
        return rng.uniform(-amplitude, amplitude, n), np.zeros(n)
    if init == "random-velocities":
        return np.zeros(n), rng.uniform(-amplitude, amplitude, n)
    state = state or read_initial_file(init)
    u0, p0 = state.u0, state.p0
    size = np.size(u0)
    if state.params is not None and (size != state.params.N or np.size(p0) != size):
        # a partial record (--sites, or u without p): no --N makes it a whole state
        raise CommandError(f"--init {init}: holds {size} of the {state.params.N} sites of its "
                           "lattice (a partial record), not a whole state; pass a file with "
                           "u and p of every site (simulate --out without --sites)")
    if np.shape(u0) != (n,) or np.shape(p0) != (n,):
        raise CommandError(f"--init {init}: its state has N = {size} sites but --N is {n}; "
                           f"pass --N {size}")
    return np.asarray(u0, float), np.asarray(p0, float)


def first_nonfinite_sample(run: Trajectory) -> int | None:
    """Index of the first sample whose state or energy is not finite, or None."""
    bad = ~(np.isfinite(run.hamiltonian) & np.isfinite(run.energy_momentum)
            & np.isfinite(run.u).all(axis=1) & np.isfinite(run.p).all(axis=1))
    return int(np.argmax(bad)) if bad.any() else None


def cut_at_blow_up(run: Trajectory) -> Trajectory:
    """``run`` cut before its first non-finite sample, with a blow-up status (a state that
    stays finite while its energy overflows is a blow-up too)."""
    k = first_nonfinite_sample(run)
    if k is None:
        return run
    k = max(k, 1)
    status = run.status
    if status == "ok":
        status = (f"blow-up: non-finite energy at t = {run.times[k]:.6g} (the state stays "
                  "finite but its energy overflows); use a smaller amplitude or --dt")
    n_steps = round((run.times[k - 1] - run.times[0]) / run.dt)
    return dataclasses.replace(run, times=run.times[:k], u=run.u[:k], p=run.p[:k],
                               energy_momentum=run.energy_momentum[:k],
                               hamiltonian=run.hamiltonian[:k], status=status,
                               n_steps=n_steps)


def run_simulate(args: argparse.Namespace) -> int:
    if args.chirp is not None:  # before the drive flags are checked: START is omega_d
        if given(args, "drive_frequency"):
            raise CommandError("--chirp START:END:RATE sets the drive frequency (START before "
                               "the sweep); drop --drive-frequency")
        args.drive_frequency = args.chirp[0]
    checkpoint = resumed_arguments(args) if args.resume else None
    state = None
    if checkpoint is None and args.init not in INIT_CHOICES:
        state = read_initial_file(args.init)
    source = f"--init {args.init}" if state is not None and state.params is not None else None
    if checkpoint is not None:
        params = params_from_args(args, base=checkpoint.params, source=f"--resume {args.out}")
        params = dissipation_flags.apply(args, params, base=checkpoint.params)
        params = apply_chirp(args, params, checkpoint.params, checkpoint.t0)
        if params != checkpoint.params:
            raise CommandError(f"--resume: {args.out} holds another lattice than the flags give "
                               "(N, kappa, ...); resume with the same model flags or none")
    else:
        base = state.params if state else None
        params = dissipation_flags.apply(args, params_from_args(args, base=base, source=source),
                                         base=base)
        params = apply_chirp(args, params, base, state.t0 if state is not None else 0.0)
    if params.is_chirped:
        ends = params.drive_chirp[3] + sweep_duration(*params.drive_chirp[:3],
                                                      params.drive_chirp[4])
        t_end = (checkpoint.t0 if checkpoint is not None else
                 state.t0 if state is not None else 0.0) + args.t_final
        if t_end < ends:
            warn(f"--t-final {args.t_final:g}: the run ends at t = {t_end:g}, before the "
                 f"sweep does (t = {ends:g}); give a longer --t-final for the whole sweep")
    if state is not None and given(args, "amplitude"):
        warn("--amplitude has no effect with a state read from --init")
    check_stream_arguments(args, params)
    streamed = args.out is not None or args.plot is None
    # memory before anything is computed (the probe of --tol runs on the whole lattice)
    held = (min(args.t_final / sample_dt_estimate(args), STREAM_BUFFER / (8 * params.N)) + 1
            if streamed else args.t_final / sample_dt_estimate(args) + 1)
    check_memory(f"--N {params.N} with {held:.3g} samples in memory", params.N,
                 samples=held + 8, bytes_per_site_sample=BYTES_PER_SITE_SAMPLE,
                 fix="give --out (streamed to the file) or a larger --sample-every / "
                     "--sample-dt, or a smaller --N")
    if checkpoint is not None:
        u0, p0, t0 = checkpoint.u0, checkpoint.p0, checkpoint.t0
    else:
        u0, p0 = initial_state(params, args.init, args.amplitude, args.seed, state)
        t0 = state.t0 if state is not None else 0.0
    with np.errstate(all="ignore"):
        energy = float(hamiltonian(params, u0, p0, t0))
    if not np.isfinite(energy):
        flag = "--amplitude" if state is None else "--init"
        raise CommandError(f"{flag}: the initial energy is not finite (H = {energy}: the state "
                           "overflows the model's energy); use a smaller --amplitude or a "
                           "finite state")
    dt, choice = choose_dt(args, params, u0, p0, t0, args.t_final)
    dt, sample_every = sampling(args, dt, chosen=choice is not None)
    check_dt(params, dt, args.scheme)
    steps = args.t_final / dt
    samples = steps / sample_every + 1
    check_budget(f"--t-final {args.t_final:g} with dt {dt:.4g}", steps=steps,
                 fix="use a larger --dt (or --tol) or a shorter --t-final")
    if not streamed:
        check_memory(f"--N {params.N} with {samples:.3g} samples in memory", params.N,
                     samples=samples, bytes_per_site_sample=BYTES_PER_SITE_SAMPLE,
                     fix="give --out (streamed to the file) or a larger --sample-every")
    if sample_every > max(1, round(steps)):
        raise CommandError(f"--sample-every {sample_every} exceeds the {round(steps)} "
                           "steps of the run; give a smaller --sample-every or a longer "
                           "--t-final")
    seam = seam_warning(params)
    if seam:
        warn(seam)
    metadata = {"init": args.init, "amplitude": args.amplitude, "seed": args.seed}
    if checkpoint is not None:
        metadata = checkpoint.metadata
    if streamed:
        summary, status = stream_run(args, params, u0, p0, t0, dt, sample_every, metadata,
                                     checkpoint)
        trajectory = None
    else:
        trajectory = integrate(params, u0, p0, t_final=t0 + args.t_final, dt=dt, t0=t0,
                               scheme=args.scheme, sample_every=sample_every,
                               progress=cli_progress(args), stop_on_blow_up=False)
        with np.errstate(all="ignore"):
            trajectory = cut_at_blow_up(trajectory)
        trajectory.metadata.update(metadata)
        summary, status = trajectory.to_dict(), trajectory.status
    report_tolerance(args, summary, choice)
    ok = status == "ok"
    if args.out is not None:
        summary["out"] = str(args.out)
    if args.plot is not None and ok:
        if trajectory is None:
            times, energies = _plot_samples(args.out)
        else:
            times, energies = trajectory.times, trajectory.local_energies()
        require_finite("the local energies to plot", energies, "use a smaller --dt")
        _plot(args, params, times, energies)
        summary["plot"] = str(args.plot)
    if args.json:
        print_json(summary)
    else:
        # a stopped run's figures are those of its last finite sample, and say so
        done = "integrated" if ok else "stopped: the last finite sample after"
        print(f"{done} {summary['steps']} steps ({summary['scheme']}, dt={summary['dt']:.4g}) "
              f"at t={summary['t_final']:g} in {summary['wall_time_s']:.3g} s")
        balance = "" if params.is_hamiltonian else " (the energy balance: E holds the " \
            "damping's loss and the drive's work)"
        upto = "" if ok else f" up to t = {summary['t_final']:g}"
        print(f"  max relative error of K = H + E{balance}{upto}: "
              f"{summary['max_relative_K_error']:.3e}")
        end = "t_final" if ok else f"t = {summary['t_final']:g}"
        print(f"  H(0) = {summary['H_initial']:.10g}, H({end}) = {summary['H_final']:.10g}")
        print(f"  status: {status}")
        for key in ("out", "plot"):
            if key in summary:
                print(f"  wrote {summary[key]}")
    if not ok:
        kept = (f"kept the {summary['samples']} samples up to t = "
                f"{summary['t_final']:.6g} in {args.out} with the status"
                if args.out is not None else "nothing saved (no --out)")
        raise NumericalTrouble(f"{status}; {kept}"
                               + ("; no plot drawn" if args.plot is not None else ""))
    return 0


#: Most samples and sites read back from a streamed file for the plot.
PLOT_SAMPLES = 2000
PLOT_SITES = 4000


def _plot_samples(path: Path) -> tuple[np.ndarray, np.ndarray]:
    """Times and local energies of a streamed file for the plot, thinned to at most
    :data:`PLOT_SAMPLES` x :data:`PLOT_SITES` (the file is never read whole)."""
    import h5py

    with h5py.File(path, "r") as handle:
        rows, width = handle["local_energies"].shape
        every = max(1, -(-rows // PLOT_SAMPLES))
        stride = max(1, -(-width // PLOT_SITES))
        return handle["times"][::every], handle["local_energies"][::every, ::stride]


def _plot(args: argparse.Namespace, params: LatticeParams, times: np.ndarray,
          energies: np.ndarray) -> None:
    import matplotlib.pyplot as plt

    from floquet_breathers.plotting.chirp import plot_chirp_run
    from floquet_breathers.plotting.thermal import plot_energy_density

    title = (f"N={params.N}, kappa={params.kappa:g}, delta={params.modulation_depth:.4g}, "
             f"Omega={params.Omega:g}, h={params.h:g} ({params.potential})")
    if params.is_chirped:  # the drive frequency above the energy density
        start, end, rate, _, back = params.drive_chirp
        fig = plot_chirp_run(times, energies, params.drive_phase_at(times)[1],
                             title=f"{title}\nchirp {start:g} -> {end:g}"
                                   f"{f' -> {start:g}' if back else ''} at rate {rate:g}, "
                                   f"A={params.drive_amplitude:g}, "
                                   f"gamma={float(params.gamma.max()):g}")
    else:
        fig, ax = plt.subplots(figsize=(6.4, 4.2), constrained_layout=True)
        plot_energy_density(ax, times, energies)
        ax.set_title(title, fontsize=9)
    args.plot.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.plot, dpi=120)
    plt.close(fig)
