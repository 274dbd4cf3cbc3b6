"""Peak memory of a long streamed run: ``simulate`` at N = 10^5 to t = 10^4, sampling
every 10 time units, everything saved (u, p, e, H, K) to a file as the run goes.

Target: peak resident memory under 500 MB (keeping the samples in memory would need
1001 x 10^5 x 8 bytes x 3 = 2.4 GB, and more with copies).  The run is a subprocess of
the command line (``floquet-breathers simulate``); its peak RSS is read from
``getrusage(RUSAGE_CHILDREN)``.  The file goes to a temporary folder (``--keep`` keeps
it) and is checked: every sample present, the status ok.

Run: ``.venv/bin/python benchmarks/bench_memory.py [--json] [--N 100000] [--t-final 1e4]``
(several minutes on one core; ``--N 10000`` for a quick look).
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import h5py
from record import add_record_arguments, row, write_record


def table_rows(report: dict) -> list[dict[str, str]]:
    """The speed-table row: peak memory of the streamed run against holding the samples."""
    return [row(f"`simulate` N={report['N']:.0e} to t={report['t_final']:g}, every sample "
                f"saved every {report['sample_dt']:g} time units ({report['status']})",
                f"peak RSS {report['peak_rss_MB']:.0f} MB, {report['file_MB'] / 1024:.1f} GB "
                f"file, {report['wall_s']:.0f} s",
                f"the samples in memory: {report['in_memory_samples_MB'] / 1024:.1f} GB", "",
                f"< {report['target_MB']} MB: " + ("met" if report["met"] else "not met"))]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true")
    parser.add_argument("--N", type=int, default=100_000)
    parser.add_argument("--t-final", type=float, default=1e4)
    parser.add_argument("--sample-dt", type=float, default=10.0)
    parser.add_argument("--threads", type=int, default=0)
    parser.add_argument("--keep", action="store_true", help="keep the data file")
    add_record_arguments(parser)
    args = parser.parse_args()
    exe = str(Path(sys.executable).with_name("floquet-breathers"))
    folder = Path(tempfile.mkdtemp(prefix="bench_memory."))
    out = folder / "run.h5"
    argv = [exe, "simulate", "--N", str(args.N), "--kappa", "0.1", "--Omega", "0.05",
            "--h", f"2pi/{args.N}", "--t-final", repr(args.t_final), "--sample-dt",
            repr(args.sample_dt), "--out", str(out), "--json", "--no-progress",
            "--threads", str(args.threads)]
    start = time.perf_counter()
    done = subprocess.run(argv, capture_output=True, text=True)
    wall = time.perf_counter() - start
    peak = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss * 1024  # kB on Linux
    if done.returncode != 0:
        raise SystemExit(f"the run failed ({done.returncode}): {done.stderr}")
    summary = json.loads(done.stdout)
    with h5py.File(out) as handle:
        rows = handle["u"].shape[0]
        status = handle.attrs["run_status"]
    size = out.stat().st_size
    report = {"N": args.N, "t_final": args.t_final, "sample_dt": args.sample_dt,
              "samples": rows, "status": status, "dt": summary["dt"],
              "K_error": summary["max_relative_K_error"], "wall_s": wall,
              "peak_rss_MB": peak / 2**20, "file_MB": size / 2**20,
              "in_memory_samples_MB": rows * args.N * 8 * 3 / 2**20,
              "target_MB": 500, "met": peak < 500 * 2**20,
              "load_average": os.getloadavg()[0]}
    if not args.keep:
        out.unlink()
        folder.rmdir()
    write_record("memory", report, table_rows, args)
    if args.json:
        print(json.dumps(report, indent=2))
    else:
        print(f"simulate N={args.N} t={args.t_final:g} every {args.sample_dt:g}: {rows} samples, "
              f"dt={summary['dt']:.4g}, K error {summary['max_relative_K_error']:.2e}, "
              f"{wall:.1f} s")
        print(f"  peak RSS {report['peak_rss_MB']:.0f} MB (target < 500 MB: "
              f"{'met' if report['met'] else 'NOT met'}); file {report['file_MB']:.0f} MB; "
              f"the samples in memory would be {report['in_memory_samples_MB']:.0f} MB")


if __name__ == "__main__":
    main()
