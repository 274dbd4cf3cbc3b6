"""Fault tests of the real command: kill -9, SIGTERM and Ctrl-C in the middle of
``continue``, ``panorama`` and ``reproduce``, then a rerun.

Each checks that nothing finished is recomputed, that the result equals an uninterrupted
run, and that no process, temporary file or lock file is left behind.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
from kill_helpers import FAILSAFE_SECONDS, await_exit, datasets

from floquet_breathers.continuation import Branch
from floquet_breathers.sweeps import Panorama

EXE = str(Path(sys.executable).with_name("floquet-breathers"))


def _default_sigint() -> None:
    """In the child: Ctrl-C acts, also when the tests run with SIGINT ignored (a
    background job of a script, whose children inherit the ignored signal) or blocked."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)
    signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT})


def start(argv: list[str], cwd: Path, name: str) -> tuple[subprocess.Popen, Path]:
    """The command in the background, its stderr to ``<cwd>/<name>.err``."""
    err = cwd / f"{name}.err"
    with open(cwd / f"{name}.out", "w") as out, open(err, "w") as errf:
        proc = subprocess.Popen([EXE, *argv], cwd=cwd, stdout=out, stderr=errf,
                                preexec_fn=_default_sigint)
    return proc, err


def run(argv: list[str], cwd: Path,
        timeout: float = FAILSAFE_SECONDS) -> subprocess.CompletedProcess:
    return subprocess.run([EXE, *argv], cwd=cwd, capture_output=True, text=True,
                          timeout=timeout)


def wait_until(condition: Callable[[], bool], proc: subprocess.Popen,
               timeout: float = FAILSAFE_SECONDS, what: str = "") -> None:
    """Wait until ``condition()`` holds (the command's end first fails the test); the
    timeout is a failsafe only, far beyond a run on a loaded machine."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if condition():
            return
        try:  # a wait on the command's own end, between two looks at the condition
            proc.wait(timeout=0.02)
        except subprocess.TimeoutExpired:
            continue
        pytest.fail(f"the command ended (code {proc.returncode}) before {what}")
    proc.kill()
    pytest.fail(f"timed out waiting for {what}")


def processes_mentioning(text: str) -> list[int]:
    """PIDs of live (non-zombie) processes whose command line contains ``text``."""
    found = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit() or int(entry.name) == os.getpid():
            continue
        try:
            cmdline = (entry / "cmdline").read_bytes().replace(b"\0", b" ").decode()
            state = (entry / "stat").read_text().rsplit(")", 1)[1].split()[0]
        except OSError:
            continue
        if text in cmdline and state != "Z":
            found.append(int(entry.name))
    return found


def assert_no_process_left(text: str, within: float = 5.0) -> None:
    end = time.monotonic() + within
    while (left := processes_mentioning(text)) and time.monotonic() < end:
        await_exit(left, 0.1)
    assert processes_mentioning(text) == [], f"processes left: {processes_mentioning(text)}"


def leftovers(folder: Path) -> list[str]:
    return sorted(str(p.relative_to(folder)) for p in folder.rglob("*")
                  if p.name.endswith((".tmp", ".lock")))


def branch_points(path: Path) -> int:
    try:
        return len(Branch.load(path))
    except (OSError, ValueError, KeyError):
        return 0


def assert_same_branch(a: Branch, b: Branch) -> None:
    assert len(a) == len(b)
    np.testing.assert_array_equal(a.values, b.values)
    for p, q in zip(a.points, b.points, strict=True):
        np.testing.assert_array_equal(p.u0, q.u0)
        np.testing.assert_array_equal(p.p0, q.p0)
        np.testing.assert_array_equal(p.multipliers, q.multipliers)
        assert p.stability == q.stability and p.max_abs == q.max_abs
    assert a.ends == b.ends


CONTINUE = ["continue", "--ratio", "10/3", "--wb-start", "0.98", "--wb-stop", "0.955",
            "--wb-stop", "1.0", "--step", "0.0005", "--no-progress"]


def test_continue_killed_then_resumed_equals_an_uninterrupted_branch(tmp_path):
    assert run([*CONTINUE, "--out", "ref.h5"], tmp_path).returncode == 0
    reference = Branch.load(tmp_path / "ref.h5")
    proc, _ = start([*CONTINUE, "--out", "cut.h5"], tmp_path, "cut")
    wait_until(lambda: branch_points(tmp_path / "cut.h5") >= 8, proc, what="8 points")
    proc.send_signal(signal.SIGKILL)
    proc.wait(timeout=10)
    cut = Branch.load(tmp_path / "cut.h5")
    assert 8 <= len(cut) < len(reference), "the run was not cut in the middle"
    assert (tmp_path / "cut.h5.lock").exists()  # left by the killed writer
    done = run(["continue", "--resume", "--out", "cut.h5", "--no-progress"], tmp_path)
    assert done.returncode == 0, done.stderr
    assert "took over the stale lock" in done.stderr
    resumed = Branch.load(tmp_path / "cut.h5")
    assert_same_branch(resumed, reference)
    # the points finished before the kill were kept, not recomputed (their own timings)
    kept = {p.value: p.wall_time for p in cut.points}
    assert all(p.wall_time == kept[p.value] for p in resumed.points if p.value in kept)
    assert leftovers(tmp_path) == []
    assert_no_process_left(str(tmp_path))


def test_ctrl_c_prints_one_line_exits_130_and_keeps_the_branch(tmp_path):
    # small steps: the branch must still be running when the signal comes
    proc, err = start([*CONTINUE, "--step", "0.0001", "--out", "b.h5"], tmp_path, "b")
    wait_until(lambda: branch_points(tmp_path / "b.h5") >= 3, proc, what="3 points")
    proc.send_signal(signal.SIGINT)
    code = proc.wait(timeout=FAILSAFE_SECONDS)
    text = err.read_text()
    assert code == 130, text
    assert "Traceback" not in text
    assert text.strip().splitlines()[-1] == "interrupted; kept b.h5"
    assert branch_points(tmp_path / "b.h5") >= 3
    assert leftovers(tmp_path) == []


PANORAMA = ["panorama", "--mb", "10", "--mm", "2:9", "--family", "in,quad", "--wb-seed", "0.98",
            "--wb-min", "0.97", "--wb-max", "0.99", "--step", "0.0025", "--workers", "2",
            "--no-progress"]


def _branch_files(folder: Path) -> dict[str, int]:
    return {p.name: p.stat().st_mtime_ns for p in folder.glob("mb10_*.h5")}


def test_panorama_killed_and_terminated_keeps_every_finished_branch(tmp_path):
    assert run([*PANORAMA, "--out", "ref"], tmp_path).returncode == 0
    reference = Panorama.load(tmp_path / "ref" / "panorama.h5")
    out = tmp_path / "cut"
    # kill -9 of the parent: its workers die with it
    proc, _ = start([*PANORAMA, "--out", "cut"], tmp_path, "kill")
    wait_until(lambda: len(_branch_files(out)) >= 3, proc, what="3 finished branches")
    proc.send_signal(signal.SIGKILL)
    proc.wait(timeout=10)
    assert_no_process_left(str(out))
    first = _branch_files(out)
    assert 3 <= len(first) < 16
    # SIGTERM: the pool stops, the finished branches stay
    proc, err = start([*PANORAMA, "--out", "cut"], tmp_path, "term")
    wait_until(lambda: len(_branch_files(out)) >= len(first) + 2, proc,
               what="two more branches")
    proc.send_signal(signal.SIGTERM)
    assert proc.wait(timeout=FAILSAFE_SECONDS) == 143
    assert "terminated; kept" in err.read_text()
    assert_no_process_left(str(out))
    second = _branch_files(out)
    assert {k: second[k] for k in first} == first  # kept, not rewritten
    # the rerun skips every finished branch and gives the uninterrupted panorama
    done = run([*PANORAMA, "--out", "cut", "--json"], tmp_path)
    assert done.returncode == 0, done.stderr
    report = json.loads(done.stdout)["sweep"]
    assert report["skipped"] == len(second) and report["done"] == 16 - len(second)
    assert {k: _branch_files(out)[k] for k in second} == second
    panorama = Panorama.load(out / "panorama.h5")
    for name in ("m_m", "family", "Omega", "wb", "max_abs", "stability"):
        np.testing.assert_array_equal(getattr(panorama, name), getattr(reference, name))
    assert leftovers(tmp_path) == []


FIGURES = "fig_initial,fig_timemod,fig_mod_spt,fig_phononL3"


@pytest.mark.xdist_group("quick-reproduction")  # its reference: the whole quick reproduction
def test_reproduce_killed_then_rerun_reuses_what_was_finished(tmp_path, quick_reproduction):
    args = ["reproduce", "--quick", "--only", FIGURES]
    reference, _ = quick_reproduction
    proc, _ = start([*args, "--out", "cut"], tmp_path, "cut")
    wait_until(lambda: (tmp_path / "cut" / "fig_initial.png").exists(), proc,
               what="the first figure")
    proc.send_signal(signal.SIGKILL)
    proc.wait(timeout=10)
    finished = {p.stem for p in (tmp_path / "cut").glob("fig_*.h5")}
    assert "fig_initial" in finished and len(finished) < 4
    done = run([*args, "--out", "cut", "--json"], tmp_path)
    assert done.returncode == 0, done.stderr
    status = {f["label"]: f["status"] for f in json.loads(done.stdout)["figures"]}
    assert {label for label, s in status.items() if s == "reused"} == finished
    for label in FIGURES.split(","):
        ours, theirs = datasets(tmp_path / "cut" / f"{label}.h5"), datasets(
            reference / f"{label}.h5")
        assert ours.keys() == theirs.keys()
        for key in ours:
            np.testing.assert_array_equal(ours[key], theirs[key])
    assert leftovers(tmp_path) == []
    assert_no_process_left(str(tmp_path))


@pytest.mark.slow
@pytest.mark.xdist_group("quick-reproduction")  # its reference: the whole quick reproduction
def test_reproduce_killed_inside_the_panorama_resumes_its_branches(tmp_path,
                                                                   quick_reproduction):
    args = ["reproduce", "--quick", "--only", "fig_phonon_band_breathers"]
    work = tmp_path / "cut" / "fig_phonon_band_breathers" / "quick"
    proc, _ = start([*args, "--out", "cut"], tmp_path, "cut")
    wait_until(lambda: len(list(work.glob("mb10_*.h5"))) >= 10, proc,
               what="10 branches of the panorama")
    proc.send_signal(signal.SIGKILL)
    proc.wait(timeout=10)
    finished = {p.name: p.stat().st_mtime_ns for p in work.glob("mb10_*.h5")}
    done = run([*args, "--out", "cut"], tmp_path, timeout=600)
    assert done.returncode == 0, done.stderr
    assert {k: (work / k).stat().st_mtime_ns for k in finished} == finished
    ours = datasets(tmp_path / "cut" / "fig_phonon_band_breathers.h5")
    theirs = datasets(quick_reproduction[0] / "fig_phonon_band_breathers.h5")
    assert ours.keys() == theirs.keys()
    for key in ours:
        np.testing.assert_array_equal(ours[key], theirs[key])
    assert leftovers(tmp_path) == []


# -- a system-wide install: read-only package folder and HOME --------------------------------
#: Run in a fresh interpreter: numba's own cache places (beside the source, ~/.cache/numba)
#: fail as on a read-only install (their write probe raises PermissionError; as root,
#: file modes would not stop the writes), then the command runs.
READ_ONLY_INSTALL = r"""
import sys, tempfile
from numba.core import caching

def refuse(self):
    raise PermissionError(13, "Permission denied", self.get_cache_path())

caching.InTreeCacheLocator.ensure_cache_path = refuse
caching.UserWideCacheLocator.ensure_cache_path = refuse
if sys.argv[1] == "nothing-writable":
    tempfile.gettempdir = lambda: sys.argv[2] + "/afile/tmp"  # under a file: not creatable

# the simulation reproduces the failure: a plain cached function cannot be declared
from numba import njit
try:
    njit(cache=True)(lambda x: x + 1)
except RuntimeError as exc:
    assert "no locator available" in str(exc), exc
    print("plain numba:", exc, file=sys.stderr)
else:
    raise SystemExit("the simulation did not reproduce the read-only install")

from floquet_breathers.cli.main import main
from numba.core import config
code = main(sys.argv[3:])
print("cache dir:", config.CACHE_DIR, file=sys.stderr)
sys.exit(code)
"""


@pytest.fixture
def read_only_numba(monkeypatch):
    """numba's own cache places refuse writes, as on a read-only install (in process)."""
    from numba.core import caching, config

    from floquet_breathers.integrators import numba_cache

    def refuse(self):
        raise PermissionError(13, "Permission denied", self.get_cache_path())

    for locator in (caching.InTreeCacheLocator, caching.UserWideCacheLocator):
        monkeypatch.setattr(locator, "ensure_cache_path", refuse)
    monkeypatch.setattr(config, "CACHE_DIR", "")
    monkeypatch.setattr(numba_cache, "NOTE", None)
    return numba_cache


def test_cache_fallback_order_on_a_read_only_install(read_only_numba, tmp_path, monkeypatch):
    from numba.core import config

    from floquet_breathers.integrators import kernels

    (tmp_path / "afile").write_text("x")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert read_only_numba.configure(kernels.__file__) is True
    folder = tmp_path / "xdg" / "floquet-breathers" / "numba"
    assert config.CACHE_DIR == str(folder) and folder.is_dir()
    assert f"caching them in {folder}" in read_only_numba.NOTE
    # neither the user cache nor the temporary folder: no disk cache, said so
    monkeypatch.setattr(config, "CACHE_DIR", "")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "afile" / "xdg"))
    monkeypatch.setattr(read_only_numba.tempfile, "gettempdir",
                        lambda: str(tmp_path / "afile" / "tmp"))
    assert read_only_numba.configure(kernels.__file__) is False
    assert config.CACHE_DIR == "" and "compiled in every run" in read_only_numba.NOTE


def _read_only_run(tmp_path: Path, case: str, argv: list[str]) -> subprocess.CompletedProcess:
    (tmp_path / "afile").write_text("x")
    env = {**os.environ, "XDG_CACHE_HOME": str(tmp_path / ("afile/xdg" if case ==
                                                              "nothing-writable" else "xdg"))}
    env.pop("NUMBA_CACHE_DIR", None)
    return subprocess.run([sys.executable, "-c", READ_ONLY_INSTALL, case, str(tmp_path), *argv],
                          cwd=tmp_path, env=env, capture_output=True, text=True, timeout=600)


@pytest.mark.slow
def test_read_only_install_caches_kernels_in_the_user_cache(tmp_path):
    done = _read_only_run(tmp_path, "user-cache", ["params"])
    assert done.returncode == 0, done.stderr
    assert "no locator available" in done.stderr  # what a plain cached function meets
    folder = tmp_path / "xdg" / "floquet-breathers" / "numba"
    notes = [line for line in done.stderr.splitlines() if line.startswith("note: numba")]
    assert len(notes) == 1 and f"caching them in {folder}" in notes[0], done.stderr
    assert f"cache dir: {folder}" in done.stderr and folder.is_dir()
    assert "Traceback" not in done.stderr


@pytest.mark.slow
def test_read_only_install_without_any_writable_folder_runs_uncached(tmp_path):
    done = _read_only_run(tmp_path, "nothing-writable", ["params"])
    assert done.returncode == 0, done.stderr
    assert "note: numba finds no writable cache folder" in done.stderr, done.stderr
    assert "Traceback" not in done.stderr


@pytest.mark.slow
def test_read_only_install_simulates_with_uncached_kernels(tmp_path):
    done = _read_only_run(tmp_path, "nothing-writable",
                          ["simulate", "--N", "8", "--t-final", "1", "--json", "--no-progress"])
    assert done.returncode == 0, done.stderr
    summary = json.loads(done.stdout)
    assert summary["steps"] > 0 and summary["max_relative_K_error"] < 1e-6


def test_a_damaged_failure_record_does_not_stop_the_sweep(tmp_path, capsys):
    """A ``<key>.failed.json`` cut short (a kill while it was written by an older version,
    a full disk) is reported as unreadable, not as a raw JSON decoder error."""
    from floquet_breathers.cli.main import main
    from floquet_breathers.sweeps.jobs import failure_message

    argv = ["panorama", "--mm", "2", "--family", "in", "--N", "12", "--wb-min", "0.975",
            "--wb-max", "0.98", "--step", "0.005", "--workers", "0", "--out",
            str(tmp_path / "pan"), "--quiet", "--json"]
    assert main(argv) == 0
    capsys.readouterr()
    (tmp_path / "pan" / "mb10_mm02_in.h5").unlink()
    record = tmp_path / "pan" / "mb10_mm02_in.failed.json"
    record.write_text('{"error": "Newton fail')
    assert "cannot be read" in failure_message(record)
    assert main([*argv, "--no-retry"]) == 0  # (skipped, as --no-retry asks)
    out = json.loads(capsys.readouterr().out)
    assert out["missing"] == ["mb10_mm02_in"]
    assert "cannot be read" in out["failures"]["mb10_mm02_in"]
