"""``floquet-breathers continue``: follow a breather in wb (or a lattice field) with its
Floquet stability at every point."""

from __future__ import annotations

import argparse
from dataclasses import replace
from pathlib import Path
from typing import Any

from floquet_breathers.cli import dissipation_flags
from floquet_breathers.cli.breather_cmd import (
    check_breather_budget,
    load_seed,
    problem_from_args,
)
from floquet_breathers.cli.common import (
    MODEL_FLAGS,
    CommandError,
    cli_progress,
    flag_of,
    given,
    not_computed_as_null,
    notify,
    print_json,
    require_finite,
)
from floquet_breathers.cli.json_out import print_written
from floquet_breathers.continuation import (
    Branch,
    ContinuationOptions,
    continue_both_ways,
    continue_in_parameter,
    resume_branch,
)
from floquet_breathers.continuation.event_kinds import (
    BUILTIN_NAMES,
    LEVEL_QUANTITIES,
    EventError,
    level,
)
from floquet_breathers.continuation.options import ContinuationError
from floquet_breathers.continuation.parameter import (
    TIME_SCALES,
    canonical_parameter,
    check_parameter,
    parameter_value,
    validate_target,
)
from floquet_breathers.continuation.point_progress import point_progress
from floquet_breathers.io import ResultFileError
from floquet_breathers.orbits import ShootingOptions
from floquet_breathers.progress import Progress, task

#: Flags of the continuation options -> how each sets a ContinuationOptions field.
OPTION_FLAGS = ("step", "min_step", "max_step", "predictor", "stop_at_band", "max_background",
                "max_points", "no_spectrum", "no_events", "dt_max", "scheme", "spectrum_method",
                "multipliers", "stop_at")


def _stop_at(args: argparse.Namespace) -> Any:
    """The terminal level event of ``--stop-at QUANTITY=VALUE`` (None without the flag)."""
    text = getattr(args, "stop_at", None)
    if text is None:
        return None
    quantity, _, value = str(text).partition("=")
    try:
        event = level(quantity.strip(), value.strip(), terminal=True)
    except EventError as exc:
        raise CommandError(f"--stop-at {text}: {exc} (give e.g. --stop-at energy=1.5; "
                           f"quantities: {', '.join(LEVEL_QUANTITIES)})") from None
    if event.needs_spectrum and args.no_spectrum:
        raise CommandError(f"--stop-at {text}: {quantity} needs the Floquet spectrum; drop "
                           "--no-spectrum or stop at energy, amplitude or max_u")
    return event
#: Flags that define the branch itself (refused with --resume).
PROBLEM_FLAGS = (*MODEL_FLAGS.values(), "wb", "ratio", "family", "turning", "mode", "code", "vary",
                 "seed_file", *dissipation_flags.FIELDS, "drive_profile")


def _options(args: argparse.Namespace, stored: ContinuationOptions | None = None
             ) -> ContinuationOptions:
    """The options of the flags; with ``stored`` (a resumed branch) only the flags given
    explicitly change the stored options, and a note names them."""
    flags = {"step": args.step, "min_step": args.min_step, "max_step": args.max_step,
             "predictor": args.predictor, "stop_at_band": args.stop_at_band,
             "max_background": args.max_background, "max_points": args.max_points,
             "spectrum": not args.no_spectrum,
             "events": not args.no_events and not args.no_spectrum,
             "spectrum_method": args.spectrum_method, "multipliers": args.multipliers}
    shooting = {"dt_max": args.dt_max, "scheme": args.scheme}
    if args.spectrum_method == "krylov" and flags["events"] and (
            stored is None or stored.events or given(args, "no_events")):
        raise CommandError("--spectrum-method krylov: the events need every Floquet multiplier "
                           "(the band, Krein collisions), which Krylov does not give; add "
                           "--no-events or use --spectrum-method dense")
    stop = _stop_at(args)
    if stored is None:
        if stop is not None:
            flags["events"] = (*(BUILTIN_NAMES if flags["events"] else ()), stop)
        return ContinuationOptions(**flags, shooting=ShootingOptions(**shooting))
    dest_of = {"spectrum": "no_spectrum", "events": "no_events"}
    changes = {k: v for k, v in flags.items() if given(args, dest_of.get(k, k))}
    names = [flag_of(dest_of.get(k, k)) for k in changes]
    if stop is not None:
        base = changes.get("events", stored.events)
        changes["events"] = (*(BUILTIN_NAMES if base is True else base or ()), stop)
        names.append("--stop-at")
    shoot = {k: v for k, v in shooting.items() if given(args, k)}
    if shoot:
        changes["shooting"] = replace(stored.shooting, **shoot)
    if changes:
        names += [flag_of(k) for k in shoot]
        notify(args, f"resuming with the branch's stored options except {', '.join(names)} "
                     "(given on the command line)")
    return stored.with_(**changes) if changes else stored


def _resume(args: argparse.Namespace, stops: list[float], progress: Progress) -> Branch:
    if args.out is None or not args.out.is_file():
        raise CommandError("--resume needs --out pointing to an existing branch file")
    fixed = [flag_of(d) for d in PROBLEM_FLAGS if given(args, d)]
    if fixed:
        raise CommandError(f"{', '.join(fixed)}: a resumed branch keeps its own breather and "
                           "lattice; drop these flags or start a new branch in another --out")
    try:
        branch = Branch.load(args.out)
    except ResultFileError as exc:
        raise CommandError(f"--out: {exc}") from None
    if len(stops) > 2:
        raise CommandError("give at most two --wb-stop values (one per side)")
    options = _options(args, branch.options)
    if args.plot is not None and not options.spectrum:
        raise CommandError("--plot needs the Floquet spectra: the branch was made with "
                           "--no-spectrum; drop --plot")
    hook = point_progress(progress, branch, notes=True)
    for stop in stops or [None]:
        branch = resume_branch(branch, stop, options, path=args.out, progress=hook)
    return branch


def _start(args: argparse.Namespace, stops: list[float], progress: Progress) -> Branch:
    if args.out is not None and args.out.exists():
        raise CommandError(f"--out {args.out} exists; pass --resume to extend that branch "
                           "or choose another file")
    if not stops:
        raise CommandError(f"give the end value with --wb-stop (of {args.vary})")
    if len(stops) > 2:
        raise CommandError("give one or two --wb-stop values")
    if args.plot is not None and args.no_spectrum:
        raise CommandError("--plot draws the Floquet multipliers along the branch: drop "
                           "--no-spectrum")
    seed = load_seed("--from", args.seed_file) if args.seed_file is not None else None
    problem = problem_from_args(args, seed, f"--from {args.seed_file}")
    args.vary = canonical_parameter(args.vary)
    try:
        check_parameter(args.vary, problem)
        start = parameter_value(problem, args.vary)
    except ContinuationError as exc:
        raise CommandError(f"--vary {args.vary}: {exc}") from None
    if not problem.params.is_hamiltonian and args.predictor != "arclength" and not given(
            args, "predictor"):
        args.predictor = "arclength"  # a response curve folds over: go round its folds
    for stop in stops:
        try:
            validate_target(problem, args.vary, stop)
        except ContinuationError as exc:
            raise CommandError(f"--wb-stop {stop:g}: {exc}") from None
    # the time scales move wb with them (continuation/parameter.py)
    lowest_wb = (problem.wb * min([start, *stops]) / start if args.vary in TIME_SCALES
                 else problem.wb)
    if lowest_wb > 0:
        check_breather_budget(args, lowest_wb, str(problem.ratio), problem.params.N)
    options = _options(args)
    hook = point_progress(progress, notes=True)
    if len(stops) == 1:
        return continue_in_parameter(problem, args.vary, stops[0], options, seed=seed,
                                     path=args.out, progress=hook)
    lower, upper = sorted(stops)
    if not lower <= start <= upper:
        raise CommandError(f"with two --wb-stop values the start {start:g} must lie "
                           f"between them (got {lower:g}, {upper:g})")
    return continue_both_ways(problem, lower, upper, args.vary, options, seed=seed,
                              path=args.out, progress=hook)


def _event_source(args: argparse.Namespace, flag: str, text: str) -> tuple[Branch, int]:
    """The branch and event index of ``FILE:INDEX`` (checked before computing)."""
    path_text, sep, index_text = text.rpartition(":")
    if not sep or not path_text:
        raise CommandError(f"{flag} {text!r}: write FILE:INDEX, e.g. branch.h5:0 (the event "
                           "indices are listed by `continue --json` under events)")
    try:
        index = int(index_text)
    except ValueError:
        raise CommandError(f"{flag} {text!r}: INDEX must be an integer (0, 1, ...)") from None
    path = Path(path_text)
    if not path.is_file():
        raise CommandError(f"{flag}: no branch file {path}")
    try:
        branch = Branch.load(path)
    except ResultFileError as exc:
        raise CommandError(f"{flag}: {exc}") from None
    if not 0 <= index < len(branch.events):
        raise CommandError(f"{flag}: {path} has {len(branch.events)} located events; INDEX "
                           f"must be in 0..{len(branch.events) - 1}" if branch.events else
                           f"{flag}: {path} has no located events (continue it without "
                           "--no-events first)")
    fixed = [flag_of(d) for d in PROBLEM_FLAGS if d != "vary" and given(args, d)]
    if fixed or args.resume:
        raise CommandError(f"{flag}: the event's branch sets the breather and lattice; drop "
                           f"{', '.join(fixed) or '--resume'}")
    if args.out is not None and args.out.exists():
        raise CommandError(f"--out {args.out} exists; choose another file")
    return branch, index


def _switch(args: argparse.Namespace, stops: list[float], progress: Progress) -> Branch:
    from floquet_breathers.continuation.switching import SWITCHABLE, switch_branch

    source, index = _event_source(args, "--from-event", args.from_event)
    event = source.events[index]
    if event.type not in SWITCHABLE:
        raise CommandError(f"--from-event: event {index} is a {event.type!r} event; switch at "
                           "a period-doubling or a (symmetry-breaking) real event")
    if len(stops) != 1:
        raise CommandError("--from-event: give one --wb-stop, the new family's end value")
    options = _options(args).with_(predictor="arclength") if not given(
        args, "predictor") else _options(args)
    return switch_branch(source, index, stops[0], options, path=args.out,
                         progress=point_progress(progress, notes=True))


def _track(args: argparse.Namespace, stops: list[float]) -> int:
    from floquet_breathers.continuation.two_parameter import CONTINUABLE, continue_event

    source, index = _event_source(args, "--track-event", args.track_event)
    event = source.events[index]
    args.vary = canonical_parameter(args.vary)
    if args.vary == source.parameter:
        raise CommandError(f"--track-event: --vary must name the second parameter (not the "
                           f"branch's {source.parameter}), e.g. --vary d2")
    if event.type not in CONTINUABLE:
        raise CommandError(f"--track-event: event {index} is a {event.type!r} event; "
                           f"continuable: {', '.join(CONTINUABLE)}")
    if len(stops) != 1:
        raise CommandError("--track-event: give one --wb-stop, the end value of --vary")
    if args.plot is not None:
        raise CommandError("--plot draws a branch; drop it with --track-event")
    curve = continue_event(source, index, args.vary, stop=stops[0], step=args.step)
    require_finite("the event curve", {"values": curve.values, "amplitudes": curve.amplitudes},
                   "try a smaller --step")
    report: dict[str, Any] = curve.to_dict()
    if args.out is not None:
        curve.save(args.out)
        report["files"] = {"curve": str(args.out)}
    if args.json:
        print_json(report)
    else:
        print(curve.summary())
        if args.out is not None:
            print(f"  wrote curve: {args.out}")
    return 0 if len(curve) > 1 else 1


def run_continue(args: argparse.Namespace) -> int:
    stops = args.stops or []
    if args.from_event is not None and args.track_event is not None:
        raise CommandError("give --from-event or --track-event, not both")
    # one task over the points of the path (a count: the end is a parameter value)
    with task(cli_progress(args), None, f"continue in {args.vary}") as progress:
        if args.track_event is not None:
            return _track(args, stops)
        if args.from_event is not None:
            branch = _switch(args, stops, progress)
        elif args.resume:
            branch = _resume(args, stops, progress)
        else:
            branch = _start(args, stops, progress)
    states = {f"{branch.parameter} = {p.value:.8g}": {"u0": p.u0, "p0": p.p0} | (
        {"multipliers": p.multipliers, "max_abs": p.max_abs} if branch.options.spectrum
        else {}) for p in branch.points}
    require_finite("the branch" + (f" in {args.out} (kept as it is)" if args.out else ""),
                   states, "try a smaller --dt-max or --step")
    report: dict[str, Any] = branch.to_dict(states=args.states)
    if not branch.options.spectrum:  # NaN placeholders of the spectra not computed
        report = not_computed_as_null(report, ("max_abs", "tolerance", "multipliers", "mu"))
    files: dict[str, str] = {}
    if args.out is not None:
        files["branch"] = str(args.out)
    if args.plot is not None:
        if not any(p.stability for p in branch.points):
            raise CommandError("--plot needs at least one point with its Floquet spectrum; "
                               f"the branch has none ({branch.stop_reason})")
        _plot(branch, args.plot)
        files["plot"] = str(args.plot)
    report["files"] = files
    if args.json:
        print_json(report)
    else:
        print(branch.summary())
        print_written(files)
    return 0 if len(branch) else 1


def _plot(branch: Branch, path: Path) -> None:
    import matplotlib.pyplot as plt

    from floquet_breathers.plotting.continuation import plot_branch_evolution

    fig = plot_branch_evolution(branch, zoom_arg=True)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120)
    plt.close(fig)
