"""Speed of the command-line help: CPU time of ``floquet-breathers COMMAND --help`` (and of
the top-level ``--help`` and ``--version``) as a ratio to the named baseline, a bare
``python -c pass`` start of the same interpreter, measured in one run.

Also the interpreter's start plus ``import numpy`` and plus the kernels
(``import floquet_breathers.integrators``): what ``--help`` used to pay before the
arguments were parsed ahead of the numerics.  CPU time (user + system of the child,
``os.wait4``), best of ``--repeat``, so a loaded machine changes the ratios little.

Run: ``.venv/bin/python benchmarks/bench_help.py [--json] [--repeat R]`` (about a minute).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys

from floquet_breathers.cli.main import COMMAND_MODULES, command_name


def cpu_seconds(argv: list[str]) -> float:
    """User + system CPU time of one child process running ``argv``."""
    child = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    _, status, usage = os.wait4(child.pid, 0)
    if os.waitstatus_to_exitcode(status) != 0:
        raise SystemExit(f"{' '.join(argv)} failed")
    return usage.ru_utime + usage.ru_stime


def best_of(repeat: int, argv: list[str]) -> float:
    return min(cpu_seconds(argv) for _ in range(repeat))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true")
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    python = [sys.executable]
    cli = [*python, "-m", "floquet_breathers.cli.main"]
    runs = {"baseline: python -c pass": [*python, "-c", "pass"],
            "python -c 'import numpy'": [*python, "-c", "import numpy"],
            "import the kernels": [*python, "-c", "import floquet_breathers.integrators"],
            "--version": [*cli, "--version"], "--help": [*cli, "--help"]}
    runs.update({f"{command_name(m)} --help": [*cli, command_name(m), "--help"]
                 for m in COMMAND_MODULES})
    seconds = {name: best_of(args.repeat, argv) for name, argv in runs.items()}
    base = max(seconds["baseline: python -c pass"], 1e-3)
    ratios = {name: value / base for name, value in seconds.items()}
    if args.json:
        print(json.dumps({"cpu_s": seconds, "ratio_to_bare_start": ratios}, indent=2))
        return
    print(f"{'run':32s} {'CPU s':>8s} {'x bare start':>13s}")
    for name in runs:
        print(f"{name:32s} {seconds[name]:8.3f} {ratios[name]:13.1f}")


if __name__ == "__main__":
    main()
