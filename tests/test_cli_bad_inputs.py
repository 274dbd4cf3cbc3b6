"""Bad input to every subcommand: exit code 2, one line ``error: ...`` naming the flag,
no traceback, nothing written - refused before any computing.

One row per (command, flag kind): non-finite, negative, zero, huge (over the step or
memory budget), wrong type, bad path (a folder, under a file, /proc), wrong file kind,
plus the cases of the hardening issue.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from floquet_breathers.cli.main import main
from floquet_breathers.integrators import Trajectory
from floquet_breathers.model import LatticeParams
from floquet_breathers.orbits import Breather, BreatherProblem, find_breather
from floquet_breathers.orbits.status import SolverStatus


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    """Input files: a converged breather, an unconverged one, the zero state, a
    trajectory, a text file, an HDF5 file of another kind."""
    folder = tmp_path_factory.mktemp("inputs")
    problem = BreatherProblem(LatticeParams(N=12), 0.98, "10", "in", "st")
    good = find_breather(problem)
    assert good.converged
    good.save(folder / "breather.h5")
    Breather(problem, good.u0, good.p0, SolverStatus(False, "Newton failed", ())
             ).save(folder / "unconverged.h5")
    Breather(problem, np.zeros(12), np.zeros(12), SolverStatus(True, "zero", ())
             ).save(folder / "zero.h5")
    params = LatticeParams(N=12)
    Trajectory.from_samples(params, np.array([0.0, 1.0]), np.zeros((2, 12)), np.zeros((2, 12)),
                            np.zeros(2), scheme="leapfrog", dt=0.1, n_steps=10
                            ).save(folder / "run.h5")
    (folder / "notes.txt").write_text("not a result file\n")
    from floquet_breathers.continuation import ContinuationOptions, continue_in_parameter

    half = BreatherProblem(LatticeParams(N=12), 0.965, "1/2", "in", "st")
    branch = continue_in_parameter(half, "wb", 0.975, ContinuationOptions(step=0.005))
    assert branch.events and all(e.type not in ("period-doubling", "real")
                                 for e in branch.events)
    branch.save(folder / "branch.h5")
    continue_in_parameter(half, "wb", 0.97, ContinuationOptions(step=0.005, events=False)
                          ).save(folder / "noevents.h5")
    (folder / "afile").write_text("x")
    import shutil

    import h5py

    shutil.copy(folder / "breather.h5", folder / "partial.h5")  # 6 of its 12 sites
    with h5py.File(folder / "partial.h5", "a") as handle:
        for name in ("u0", "p0"):
            values = handle[name][:6]
            del handle[name]
            handle[name] = values
    np.savez(folder / "text.npz", u0=np.array(["a", "b", "c"]), p0=np.zeros(3))
    np.savez(folder / "two.npz", u0=np.zeros((2, 16)), p0=np.zeros((2, 16)))
    np.savez(folder / "complex.npz", u0=np.zeros(16) + 1j, p0=np.zeros(16))
    return folder


def _cases(f: Path) -> list[tuple[list[str], str]]:
    """(argv, text the one error line must contain)."""
    return [
        # -- simulate -------------------------------------------------------------------
        (["simulate", "--t-final", "inf"], "argument --t-final"),
        (["simulate", "--t-final", "1e400"], "argument --t-final"),
        (["simulate", "--t-final", "0"], "argument --t-final"),
        (["simulate", "--amplitude", "nan"], "argument --amplitude"),
        (["simulate", "--amplitude", "inf"], "argument --amplitude"),
        (["simulate", "--amplitude", "-1"], "argument --amplitude"),
        (["simulate", "--N", "16", "--amplitude", "1e200", "--t-final", "20"], "--amplitude"),
        (["simulate", "--N", "10**9"], "--N 1000000000"),
        (["simulate", "--N", "2.5"], "argument --N"),
        (["simulate", "--N", "abc"], "argument --N"),
        (["simulate", "--dt", "1e-12"], "time steps"),
        (["simulate", "--dt", "0"], "argument --dt"),
        (["simulate", "--dt", "-1"], "argument --dt"),
        (["simulate", "--seed", "-1"], "argument --seed"),
        (["simulate", "--sample-every", "0"], "argument --sample-every"),
        (["simulate", "--kappa", "-0.1"], "argument --kappa"),
        (["simulate", "--d0", "0"], "argument --d0"),
        (["simulate", "--d0", "1"], "argument --d0: 1 is out of range; need a number > 1"),
        (["simulate", "--d0", "1e-200"], "argument --d0"),
        (["simulate", "--potential", "linear", "--delta", "1.5"], "delta"),
        (["simulate", "--potential", "quartic"], "argument --potential: unknown potential"),
        (["simulate", "--potential", "phi4"], "phi4 needs its quartic coefficient"),
        (["simulate", "--potential", "morse(D=-1)"], "morse needs D > 0"),
        (["simulate", "--potential", "phi4(beta=nan)"], "argument --potential"),
        (["simulate", "--boundary", "open"], "argument --boundary"),
        (["simulate", "--coupling-epsilon", "1"], "argument --coupling-epsilon"),
        (["simulate", "--fpu-beta", "inf"], "argument --fpu-beta"),
        (["simulate", "--modulation", "harmonic"], "modulated on its magnetic term"),
        (["breather", "--potential", "morse(D=0.5, b=1)", "--family", "quad"],
         "not even in u"),
        (["breather", "--turning", "2"], "argument --turning"),
        (["simulate", "--h", "pi/"], "argument --h"),
        (["simulate", "--modulation-phase", "half"], "argument --modulation-phase"),
        (["simulate", "--phase", "0.5"], "--modulation-phase"),
        (["simulate", "--scheme", "euler"], "argument --scheme"),
        (["simulate", "--init", str(f / "missing.h5")], "--init"),
        (["simulate", "--init", str(f / "notes.txt")], "--init"),
        (["simulate", "--N", "16", "--init", str(f / "breather.h5")], "pass --N 12"),
        (["simulate", "--out", "adir", "--t-final", "5"], "--out adir is a directory"),
        (["simulate", "--out", str(f / "afile" / "x.h5")], "--out"),
        (["simulate", "--out", "/proc/run.h5"], "--out /proc/run.h5"),
        (["simulate", "--plot", "adir"], "--plot adir is a directory"),
        (["simulate", "--N", "16", "--t-final", "5", "--sample-every", "1000"],
         "--sample-every"),
        # -- params ---------------------------------------------------------------------
        (["params", "--d0", "1e300"], "overflow"),
        (["params", "--d0", "-3e-3"], "argument --d0"),
        (["params", "--omega-00", "0"], "argument --omega-00"),
        (["params", "--chi1", "nan"], "argument --chi1"),
        (["params", "--I-AC", "x"], "argument --I-AC"),
        # -- bands ----------------------------------------------------------------------
        (["bands", "--nq", "10**9"], "--nq 1000000000"),
        (["bands", "--nq", "1"], "argument --nq"),
        (["bands", "--harmonics", "100000", "--Omega", "0.1"], "memory"),
        (["bands", "--harmonics", "0", "--Omega", "0.3"], "argument --harmonics"),
        (["bands", "--kappa", "inf"], "argument --kappa"),
        (["bands", "--Omega", "-0.1"], "argument --Omega"),
        (["bands", "--q", "0,abc"], "--q"),
        (["bands", "--orders", "3:1"], "argument --orders"),
        (["bands", "--save", "b.h5"], "--out"),
        (["bands", "--out", "adir"], "--out adir is a directory"),
        (["bands", "--plot", "/proc/b.png"], "--plot /proc/b.png"),
        (["bands", "--phase", "quad"], "--family"),
        # -- breather -------------------------------------------------------------------
        (["breather", "--ratio", "1000000000"], "time steps"),
        (["breather", "--ratio", "1/1000000000"], "20 steps per modulation period"),
        (["breather", "--ratio", "10/2"], "write 5"),
        (["breather", "--ratio", "0"], "ratio"),
        (["breather", "--ratio", "x"], "ratio"),
        (["breather", "--wb", "-1"], "argument --wb"),
        (["breather", "--wb", "nan"], "argument --wb"),
        (["breather", "--dt-max", "0"], "argument --dt-max"),
        (["breather", "--n-harmonics", "0"], "argument --n-harmonics"),
        (["breather", "--n-harmonics", "many"], "or auto"),
        (["breather", "--method", "fourier", "--n-harmonics", "100000000"], "memory"),
        (["breather", "--code", "1,5"], "outside"),
        (["breather", "--phase", "in"], "--family in|quad"),
        (["breather", "--family", "sideways"], "argument --family"),
        (["breather", "--from", str(f / "missing.h5")], "no such file"),
        (["breather", "--from", str(f / "run.h5")], "expected a 'Breather'"),
        (["breather", "--from", str(f / "notes.txt")], "not an HDF5"),
        (["breather", "--from", str(f / "unconverged.h5")], "did not converge"),
        (["breather", "--out", "adir"], "--out adir is a directory"),
        (["breather", "--out", "adir.h5"], "spectrum file adir_spectrum.h5 is a directory"),
        (["breather", "--plot", "b.png", "--no-spectrum"], "--no-spectrum"),
        # -- continue -------------------------------------------------------------------
        (["continue", "--ratio", "10", "--vary", "delta", "--wb-stop", "0.1"], "delta"),
        (["continue", "--vary", "N", "--wb-stop", "20"], "argument --vary"),
        (["continue", "--wb-stop", "inf"], "argument --wb-stop"),
        (["continue", "--wb-stop", "0.97", "--step", "0"], "argument --step"),
        (["continue", "--wb-stop", "0.97", "--step", "-0.01"], "argument --step"),
        (["continue", "--wb-stop", "0.97", "--max-points", "0"], "argument --max-points"),
        (["continue", "--wb-stop", "-1"], "wb"),
        (["continue", "--ratio", "1"], "--wb-stop"),
        (["continue", "--wb-stop", "0.97", "--out", "adir"], "--out adir is a directory"),
        (["continue", "--resume", "--out", "missing.h5"], "existing branch file"),
        (["continue", "--resume", "--out", str(f / "breather.h5")], "expected a 'Branch'"),
        (["continue", "--phase", "quad", "--wb-stop", "0.97"], "--family"),
        (["continue", "--wb-stop", "0.97", "--from", str(f / "zero.h5"), "--N", "12"],
         "--from"),
        (["continue", "--predictor", "sideways", "--wb-stop", "0.97"], "argument --predictor"),
        (["continue", "--from-event", str(f / "branch.h5")], "FILE:INDEX"),
        (["continue", "--from-event", str(f / "branch.h5") + ":x"], "INDEX must be an integer"),
        (["continue", "--from-event", str(f / "missing.h5") + ":0"], "no branch file"),
        (["continue", "--from-event", str(f / "branch.h5") + ":99", "--wb-stop", "0.97"],
         "INDEX must be in"),
        (["continue", "--from-event", str(f / "branch.h5") + ":0", "--wb-stop", "0.97"],
         "switch at a period-doubling"),
        (["continue", "--from-event", str(f / "noevents.h5") + ":0"], "no located events"),
        (["continue", "--from-event", str(f / "breather.h5") + ":0"], "expected a 'Branch'"),
        (["continue", "--from-event", str(f / "branch.h5") + ":0", "--N", "12"],
         "sets the breather"),
        (["continue", "--track-event", str(f / "branch.h5") + ":0", "--vary", "wb",
          "--wb-stop", "0.5"], "--vary must name the second"),
        (["continue", "--track-event", str(f / "branch.h5") + ":0", "--from-event",
          str(f / "branch.h5") + ":0"], "not both"),
        # -- stability-map ----------------------------------------------------------------
        (["stability-map", "--out", "m", "--values", "0.96:0.95:3"], "need A < B"),
        (["stability-map", "--out", "m", "--values", "0.95:0.96"], "write A:B:N"),
        (["stability-map", "--out", "m", "--values", "0.95:0.96:1"], "N must be"),
        (["stability-map", "--out", "m", "--values", "0.95:0.96:2.5"], "N must be"),
        (["stability-map", "--out", "m", "--second-values", "0.3:nan:3"], "--second-values"),
        (["stability-map", "--out", "m", "--vary", "d2", "--second", "d2"], "must differ"),
        (["stability-map", "--out", "m", "--wb", "0.99"], "must lie within the grid"),
        (["stability-map", "--out", "m", "--workers", "-1"], "argument --workers"),
        (["stability-map", "--out", "m", "--step", "0"], "argument --step"),
        (["stability-map", "--out", "afile"], "--out afile is a file"),
        (["stability-map", "--out", "/proc/m"], "--out /proc/m"),
        # -- panorama -------------------------------------------------------------------
        (["panorama", "--out", "pan", "--workers", "-1"], "argument --workers"),
        (["panorama", "--out", "pan", "--mm", "a:b"], "--mm"),
        (["panorama", "--out", "pan", "--mm", "0"], "--mm"),
        (["panorama", "--out", "pan", "--mm", "1:1000000000"], "more than 10000"),
        (["panorama", "--out", "pan", "--family", "in,sideways"], "--family"),
        (["panorama", "--out", "pan", "--phase", "quad"], "--family"),
        (["panorama", "--out", "pan", "--wb-min", "0.99"], "wb_min"),
        (["panorama", "--out", "pan", "--wb-max", "inf"], "argument --wb-max"),
        (["panorama", "--out", "pan", "--mb", "1000000000", "--mm", "1"], "time steps"),
        (["panorama", "--out", "pan", "--mm", "1000000000"], "20 steps per modulation period"),
        (["panorama", "--out", "afile"], "--out afile is a file"),
        (["panorama", "--out", "/proc/pan"], "--out /proc/pan"),
        # -- dispersion -----------------------------------------------------------------
        (["dispersion", "--t-record", "1e400"], "argument --t-record"),
        (["dispersion", "--t-therm", "-1"], "argument --t-therm"),
        (["dispersion", "--dt", "1e-12"], "time steps"),
        (["dispersion", "--N", "10**9"], "memory"),
        (["dispersion", "--orders", "-1"], "argument --orders"),
        (["dispersion", "--seed", "x"], "argument --seed"),
        (["dispersion", "--w-min", "2", "--w-max", "1"], "--w-min"),
        (["dispersion", "--save-run", "adir"], "--save-run adir is a directory"),
        (["dispersion", "--out", "/proc/map.h5"], "--out /proc/map.h5"),
        # -- thermalize -----------------------------------------------------------------
        (["thermalize", "--bins", "0"], "argument --bins"),
        (["thermalize", "--bins", "-3"], "argument --bins"),
        (["thermalize", "--core", "0"], "argument --core"),
        (["thermalize", "--kinetic-energy", "nan"], "argument --kinetic-energy"),
        (["thermalize", "--sample-dt", "0"], "argument --sample-dt"),
        (["thermalize", "--breather", str(f / "unconverged.h5")], "did not converge"),
        (["thermalize", "--breather", str(f / "zero.h5")], "zero state"),
        (["thermalize", "--breather", str(f / "notes.txt")], "--breather"),
        (["thermalize", "--breather", str(f / "breather.h5"), "--embed-N", "5"], "--embed-N"),
        (["thermalize", "--plot", "adir"], "--plot adir is a directory"),
        (["thermalize", "--init", "random-positions", "--kinetic-energy", "1"],
         "--kinetic-energy"),
        # -- large runs: streaming, tolerance, Krylov -------------------------------------
        (["simulate", "--tol", "0"], "argument --tol"),
        (["simulate", "--tol", "1"], "argument --tol"),
        (["simulate", "--tol", "nan"], "argument --tol"),
        (["simulate", "--dt", "0.1", "--tol", "1e-9"], "--dt and --tol both given"),
        (["simulate", "--sample-dt", "0"], "argument --sample-dt"),
        (["simulate", "--sample-dt", "1", "--sample-every", "3"], "--sample-every and"),
        (["simulate", "--save", "u,x", "--out", "r.h5"], "argument --save"),
        (["simulate", "--save", "", "--out", "r.h5"], "argument --save"),
        (["simulate", "--save", "u"], "--save applies to the file of --out"),
        (["simulate", "--sites", "5:2", "--out", "r.h5"], "argument --sites"),
        (["simulate", "--sites", "a", "--out", "r.h5"], "argument --sites"),
        (["simulate", "--N", "16", "--sites", "0:20", "--out", "r.h5"], "--sites 0:20"),
        (["simulate", "--observables", "T", "--out", "r.h5"], "argument --observables"),
        (["simulate", "--checkpoint-every", "0", "--out", "r.h5"],
         "argument --checkpoint-every"),
        (["simulate", "--resume"], "--resume"),
        (["simulate", "--resume", "--out", "missing.h5"], "no such file to resume"),
        (["simulate", "--resume", "--out", str(f / "run.h5")], "--resume"),
        (["simulate", "--save", "H,K", "--out", "r.h5", "--plot", "r.png"], "add e to --save"),
        (["simulate", "--N", "16", "--potential", "linear", "--tol", "1e-15", "--scheme",
          "leapfrog", "--t-final", "1e5"], "--tol 1e-15"),
        # -- streamed thermal runs --------------------------------------------------------
        (["thermalize", "--save", "u,p"], "--save applies to the file of --out"),
        (["thermalize", "--save", "H", "--out", "t.h5"], "thermalize analyses the record's u"),
        (["thermalize", "--save", "u,x", "--out", "t.h5"], "argument --save"),
        (["thermalize", "--sites", "0:4", "--out", "t.h5"], "--sites"),
        (["thermalize", "--observables", "T", "--out", "t.h5"], "argument --observables"),
        (["thermalize", "--checkpoint-every", "0", "--out", "t.h5"],
         "argument --checkpoint-every"),
        (["thermalize", "--resume"], "--resume applies to the file of --out"),
        (["thermalize", "--resume", "--out", "missing.h5"], "no such file to resume"),
        (["thermalize", "--resume", "--out", str(f / "run.h5")], "not a streamed 'ThermalRun'"),
        (["dispersion", "--save", "none"], "--save applies to the file of --save-run"),
        (["dispersion", "--save", "nothing", "--save-run", "r.h5"], "argument --save"),
        (["dispersion", "--sites", "0:500", "--save-run", "r.h5"], "--sites 0:500"),
        (["dispersion", "--sites", "3", "--save-run", "r.h5"], "argument --sites"),
        (["dispersion", "--observables", "T", "--save-run", "r.h5"], "argument --observables"),
        (["dispersion", "--checkpoint-every", "-1", "--save-run", "r.h5"],
         "argument --checkpoint-every"),
        (["dispersion", "--resume", "--out", "m.h5"], "--resume applies to the file of "
                                                      "--save-run"),
        (["dispersion", "--resume", "--save-run", "missing.h5"], "no such file to resume"),
        (["continue", "--ratio", "10", "--wb-stop", "0.97", "--spectrum-method", "krylov"],
         "--spectrum-method krylov: the events"),
        (["continue", "--ratio", "10", "--wb-stop", "0.97", "--spectrum-method", "fast"],
         "argument --spectrum-method"),
        (["continue", "--ratio", "10", "--wb-stop", "0.97", "--multipliers", "0"],
         "argument --multipliers"),
        (["breather", "--spectrum-method", "fast"], "argument --spectrum-method"),
        (["breather", "--multipliers", "0"], "argument --multipliers"),
        (["breather", "--spectrum-method", "krylov", "--extended"], "--extended needs"),
        # -- --threads (one flag, every command) -----------------------------------------
        *[([cmd, *extra, "--threads", bad], "argument --threads")
          for cmd, extra in (("simulate", []), ("params", []), ("bands", []),
                             ("breather", []), ("dispersion", []), ("thermalize", []),
                             ("continue", ["--ratio", "10", "--wb-stop", "0.97"]),
                             ("panorama", ["--out", "pan"]), ("traveling", []),
                             ("reproduce", ["--out", "figs"]))
          for bad in ("-1", "1.5", "x")],
        # -- reproduce ------------------------------------------------------------------
        (["reproduce", "--only", "fig_nope", "--out", "figs"], "argument --only"),
        (["reproduce", "--out", "afile"], "--out afile is a file"),
        (["reproduce", "--out", ""], "argument --out: empty path"),
        # -- two outputs on one path, figure suffixes (every command, one rule) -----------
        (["dispersion", "--save-run", "o.h5", "--out", "o.h5"],
         "--out and --save-run both name o.h5"),
        (["dispersion", "--out", "o.png", "--plot", "o.png"], "--out and --plot both name"),
        (["simulate", "--out", "r.h5", "--plot", "./r.h5"], "--out and --plot both name"),
        (["breather", "--out", "b.h5", "--plot", "b.h5"], "--out and --plot both name"),
        (["simulate", "--plot", "noext"], "--plot noext has no suffix; give the format, e.g. "
                                          "noext.png"),
        *[([cmd, *extra, "--plot", "fig.xyz"], "--plot fig.xyz: matplotlib cannot write .xyz")
          for cmd, extra in (("simulate", []), ("bands", []), ("breather", []),
                             ("dispersion", []), ("thermalize", []),
                             ("continue", ["--ratio", "10", "--wb-stop", "0.97"]),
                             ("panorama", ["--out", "pan"]), ("stability-map", ["--out", "m"]),
                             ("traveling", ["--mb", "1", "--TF", "10"]))],
        # -- two flags for one quantity (every command, one rule) --------------------------
        *[([cmd, *extra, "--delta", "0.05", "--d2", "0.3"], "--delta and --d2 both set")
          for cmd, extra in (("simulate", []), ("breather", []), ("dispersion", []),
                             ("thermalize", []), ("panorama", ["--out", "pan"]),
                             ("continue", ["--ratio", "10", "--wb-stop", "0.97"]))],
        (["thermalize", "--kinetic-energy", "1", "--amplitude", "0.5"],
         "--kinetic-energy and --amplitude both set"),
        (["dispersion", "--kinetic-energy", "1", "--amplitude", "0.5"],
         "--kinetic-energy and --amplitude both set"),
        # -- no breathers in a linear lattice, out-of-range energies, contradicting files --
        (["panorama", "--out", "pan", "--potential", "linear"], "--potential linear: the linear "
                                                                 "lattice has no"),
        (["stability-map", "--out", "m", "--potential", "linear"], "--potential linear"),
        (["thermalize", "--kinetic-energy", "1e300"], "argument --kinetic-energy: 1e300 is out "
                                                      "of range"),
        (["thermalize", "--amplitude", "1e150"], "argument --amplitude: 1e150 is out of range"),
        (["dispersion", "--amplitude", "0"], "argument --amplitude: 0 is out of range"),
        (["thermalize", "--breather", str(f / "breather.h5"), "--N", "20"],
         "--N 20: with --breather"),
        # -- nested number expressions ----------------------------------------------------
        (["simulate", "--kappa", "(" * 3000 + "1" + ")" * 3000], "argument --kappa: "),
        (["breather", "--wb", "2**" * 3000 + "1"], "nested too deeply"),
        (["stability-map", "--out", "m", "--values", "2**" * 3000 + "1:2:3"],
         "nested too deeply"),
        (["continue", "--wb-stop", "(" * 150 + "1" + ")" * 150], "nested too deeply"),
        # -- memory estimate before computing -----------------------------------------------
        *[([cmd, *extra, "--N", "1e6"], "--N 1000000: a shooting Newton step")
          for cmd, extra in (("breather", []), ("traveling", ["--mb", "1", "--TF", "10"]),
                             ("continue", ["--ratio", "10", "--wb-stop", "0.97"]),
                             ("panorama", ["--out", "pan"]), ("stability-map", ["--out", "m"]))],
        # -- ranges that would hang ----------------------------------------------------------
        (["bands", "--orders", "-1000000:1000000"], "band labels m must lie in -1000..1000"),
        (["bands", "--orders", "0,5000"], "band labels m must lie in"),
        (["traveling", "--list-sets", "--max-step", "1e9", "--Vb", "0.1", "--omega-i", "0.9"],
         "--max-step 1000000000: need 1 .. 32"),
        (["traveling", "--step", "0", "--mb", "1", "--TF", "10"], "--step 0: need a nonzero"),
        (["traveling", "--boundary", "free", "--mb", "1", "--TF", "10"],
         "--boundary free: a traveling breather needs a ring"),
        # -- misleading messages ---------------------------------------------------------
        (["simulate", "--init", str(f / "branch.h5")], "a 'Branch' file whose u0 holds"),
        (["simulate", "--init", str(f / "branch.h5"), "--N", "36"], "not one breather"),
        (["thermalize", "--breather", str(f / "branch.h5")], "not one breather"),
        (["simulate", "--init", str(f / "partial.h5"), "--N", "12"],
         "holds 6 of the 12 sites of its lattice"),
        (["simulate", "--init", str(f / "text.npz"), "--N", "3"], "not real numbers"),
        (["simulate", "--init", str(f / "complex.npz"), "--N", "16"], "complex128 values"),
        (["simulate", "--init", str(f / "two.npz"), "--N", "16"], "has shape (2, 16)"),
        (["simulate", "--tol", "1e-30", "--t-final", "1"], "below the round-off of K"),
        (["breather", "--d0", "1e300"], "d0 must be > 0 and <= 1e+100"),
        (["params", "--d0", "1e-300"], "(a scaled quantity divides by zero)"),
        (["bands", "--Omega", "1e-300", "--delta", "0.05"], "(here: --harmonics M)"),
        # -- a Dask scheduler that cannot work --------------------------------------------
        (["panorama", "--out", "pan", "--scheduler", "bogus"], "--scheduler 'bogus': write"),
        (["stability-map", "--out", "m", "--scheduler", "tcp://127.0.0.1:1"],
         "no Dask scheduler answers"),
    ]


def _ids() -> list[str]:
    return [" ".join(argv) .replace(os.sep, "/")[:60] for argv, _ in _cases(Path("F"))]


def _listing(folder: Path) -> list[str]:
    return sorted(str(p.relative_to(folder)) for p in folder.rglob("*"))


@pytest.mark.parametrize("index", range(len(_cases(Path("F")))), ids=_ids())
def test_bad_input_is_refused_before_computing(index, files, tmp_path, monkeypatch, capsys):
    argv, needle = _cases(files)[index]
    monkeypatch.chdir(tmp_path)
    (tmp_path / "adir").mkdir()
    (tmp_path / "adir_spectrum.h5").mkdir()
    (tmp_path / "afile").write_text("x")
    before = _listing(tmp_path)
    inputs = _listing(files)
    code = main([*argv, "--quiet"] if argv[0] != "reproduce" else argv)
    err = capsys.readouterr().err
    lines = [line for line in err.splitlines() if line.strip()]
    assert code == 2, err
    assert "Traceback" not in err
    errors = [line for line in lines if line.startswith("error:")]
    assert len(errors) == 1, err
    assert needle in errors[0], errors[0]
    assert _listing(tmp_path) == before, "a refused run wrote something"
    assert _listing(files) == inputs


@pytest.mark.parametrize("argv", [
    ["simulate", "--N", "16", "--t-final", "inf", "--no-progress"],
    ["simulate", "--N", "16", "--t-final", "5", "--no-progress", "--out", "adir"],
    ["continue", "--ratio", "10", "--vary", "delta", "--wb-stop", "0.1"],
    ["thermalize", "--N", "32", "--t-therm", "10", "--t-record", "20", "--bins", "0",
     "--no-progress"],
])
@pytest.mark.slow
def test_the_real_command_exits_2_with_one_line(argv, tmp_path):
    (tmp_path / "adir").mkdir()
    exe = Path(sys.executable).with_name("floquet-breathers")
    done = subprocess.run([str(exe), *argv], cwd=tmp_path, capture_output=True, text=True,
                          timeout=120)
    assert done.returncode == 2
    assert "Traceback" not in done.stderr
    assert done.stderr.count("\n") == 1 and done.stderr.startswith("error:")
    assert done.stdout == ""
    assert _listing(tmp_path) == ["adir"]


@pytest.mark.parametrize("raised", [np.linalg.LinAlgError("SVD did not converge"),
                                    ValueError("array must not contain infs or NaNs")])
def test_failed_linear_algebra_is_a_status_not_its_raw_text(raised, monkeypatch, tmp_path,
                                                            capsys):
    """numpy's LinAlgError ("SVD did not converge") and scipy's finiteness check are
    ValueErrors whose text names no cause: the command says what happened and what to
    try, exit 2."""
    import floquet_breathers.cli.breather_cmd as breather_cmd

    def fails(*args, **kwargs):
        raise raised

    monkeypatch.setattr(breather_cmd, "find_breather_in_family", fails)
    monkeypatch.chdir(tmp_path)
    code = main(["breather", "--N", "12", "--out", "b.h5", "--quiet"])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1
    assert err[0].startswith(f"error: the linear algebra of the solve failed ({raised})")
    assert "try a smaller step" in err[0]
    assert _listing(tmp_path) == []


def test_a_non_finite_result_is_never_a_file_with_status_ok(monkeypatch, tmp_path, capsys):
    """The analysis of a streamed thermal run turns non-finite (as P did when the energies'
    squares overflowed): exit 2, one line, and the file's status says so."""
    from floquet_breathers.thermal import ThermalRun

    real = ThermalRun.to_dict

    def overflowing(self, *args, **kwargs):
        return {**real(self, *args, **kwargs), "mean_participation": float("nan")}

    monkeypatch.setattr(ThermalRun, "to_dict", overflowing)
    monkeypatch.chdir(tmp_path)
    code = main(["thermalize", "--N", "18", "--t-therm", "10", "--t-record", "20", "--out",
                 "t.h5", "--quiet", "--no-progress"])
    err = [line for line in capsys.readouterr().err.splitlines() if line.strip()]
    assert code == 2 and len(err) == 1 and err[0].startswith("error:"), err
    assert "mean_participation" in err[0] and "t.h5 keeps the run with that status" in err[0]
    status = ThermalRun.load(tmp_path / "t.h5").status
    assert status.startswith("non-finite result:") and "mean_participation" in status
