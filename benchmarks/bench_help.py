"""Speed of the command-line help: CPU time of ``floquet-breathers COMMAND --help`` (and of
the top-level ``--help`` and ``--version``) as a ratio to the named baseline, a bare
``python -c pass`` start of the same interpreter, measured in one run.

Also the interpreter's start plus ``import numpy`` and plus the kernels
(``import floquet_breathers.integrators``): what ``--help`` used to pay before the
arguments were parsed ahead of the numerics.  CPU time (user + system of the child,
``os.wait4``), best of ``--repeat``, so a loaded machine changes the ratios little.

Target: every ``--help`` under 1 s (here its CPU time).

Run: ``.venv/bin/python benchmarks/bench_help.py [--json] [--repeat R]`` (about a minute).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys

from record import add_record_arguments, row, write_record

from floquet_breathers.cli.main import COMMAND_MODULES, command_name

BARE = "baseline: python -c pass"
NUMPY = "python -c 'import numpy'"
#: CPU seconds every ``--help`` must stay under.
TARGET_S = 1.0


def cpu_seconds(argv: list[str]) -> float:
    """User + system CPU time of one child process running ``argv``."""
    child = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    _, status, usage = os.wait4(child.pid, 0)
    if os.waitstatus_to_exitcode(status) != 0:
        raise SystemExit(f"{' '.join(argv)} failed")
    return usage.ru_utime + usage.ru_stime


def best_of(repeat: int, argv: list[str]) -> float:
    return min(cpu_seconds(argv) for _ in range(repeat))


def table_rows(figures: dict) -> list[dict[str, str]]:
    """The speed-table rows: the top-level help and version, every command's help (the
    slowest named), and the import of the kernels that help no longer pays."""
    cpu, ratio = figures["cpu_s"], figures["ratio_to_bare_start"]
    base = f"bare start (python -c pass): {1e3 * cpu[BARE]:.0f} ms"
    commands = {k: v for k, v in cpu.items() if k.endswith(" --help") and k != "--help"}
    slowest = max(commands, key=commands.get)
    fastest = min(commands, key=commands.get)
    helps = [cpu["--help"], *commands.values()]

    def met(seconds: list[float]) -> str:
        return f"< {TARGET_S:g} s: " + ("met" if max(seconds) < TARGET_S else "not met")

    return [row("CPU time of `floquet-breathers --help` / `--version`",
                f"{1e3 * cpu['--help']:.0f} ms / {1e3 * cpu['--version']:.0f} ms", base,
                f"{ratio['--help']:.1f}x / {ratio['--version']:.1f}x", met([cpu["--help"]])),
            row(f"CPU time of `COMMAND --help`, {len(commands)} commands",
                f"{1e3 * commands[fastest]:.0f} to {1e3 * commands[slowest]:.0f} ms "
                f"(slowest: {slowest.removesuffix(' --help')})", base,
                f"{ratio[fastest]:.1f}x to {ratio[slowest]:.1f}x", met(helps)),
            row("CPU time of `import numpy` / of the kernels (what `--help` paid before "
                "parsing came first)",
                f"{1e3 * cpu[NUMPY]:.0f} ms / {1e3 * cpu['import the kernels']:.0f} ms", base,
                f"{ratio[NUMPY]:.1f}x / {ratio['import the kernels']:.1f}x", "")]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true")
    parser.add_argument("--repeat", type=int, default=5)
    add_record_arguments(parser)
    args = parser.parse_args()
    load_before = os.getloadavg()[0]
    python = [sys.executable]
    cli = [*python, "-m", "floquet_breathers.cli.main"]
    runs = {BARE: [*python, "-c", "pass"],
            NUMPY: [*python, "-c", "import numpy"],
            "import the kernels": [*python, "-c", "import floquet_breathers.integrators"],
            "--version": [*cli, "--version"], "--help": [*cli, "--help"]}
    runs.update({f"{command_name(m)} --help": [*cli, command_name(m), "--help"]
                 for m in COMMAND_MODULES})
    seconds = {name: best_of(args.repeat, argv) for name, argv in runs.items()}
    base = max(seconds[BARE], 1e-3)
    ratios = {name: value / base for name, value in seconds.items()}
    figures = {"cpu_s": seconds, "ratio_to_bare_start": ratios}
    write_record("help", figures, table_rows, args, load_before)
    if args.json:
        print(json.dumps(figures, indent=2))
        return
    print(f"{'run':32s} {'CPU s':>8s} {'x bare start':>13s}")
    for name in runs:
        print(f"{name:32s} {seconds[name]:8.3f} {ratios[name]:13.1f}")


if __name__ == "__main__":
    main()
