"""Every worked example in examples/ runs (small sizes where the script allows) and says
what it promised."""

from __future__ import annotations

import importlib.util
import json
import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"

#: script -> (arguments, text its output must contain)
RUNS = {
    "simulate.py": (["--N", "32", "--t-final", "200"], "K = H + E conserved"),
    "breathers.py": (["--ratio", "1/2"], "orbits differ by"),
    "stability.py": ([], "extended system: 34 multipliers"),
    "continuation.py": (["--stop", "0.97"], "stable"),
    "bands.py": (["--nq", "64"], "largest growth rate"),
    "thermal.py": (["--N", "60", "--t-therm", "200", "--t-record", "400"], "KS distance"),
    "sweeps_dask.py": (["--m-m", "5", "10", "--wb-min", "0.975"], "breathers"),
    "reproduce.py": (["--only", "fig_mod_spt"], "fig_mod_spt:"),
}


def run(script: str, *args: str) -> str:
    result = subprocess.run([sys.executable, str(EXAMPLES / script), *args],
                            capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stderr[-3000:]
    return result.stdout


def test_every_example_is_listed():
    assert {p.name for p in EXAMPLES.glob("*.py")} == set(RUNS) | {"paper_breathers.py",
                                                                 "traveling_existence.py"}
    for path in EXAMPLES.glob("*.py"):
        text = path.read_text()
        assert "What it computes" in text and "How long" in text and "Rerun" in text, path


@pytest.mark.parametrize("script", sorted(RUNS))
def test_example_runs(script, tmp_path):
    args, expected = RUNS[script]
    if script == "reproduce.py":
        args = [*args, "--out", str(tmp_path / "rep")]
    assert expected in run(script, *args)


def test_sweep_example_on_a_local_dask_cluster():
    if importlib.util.find_spec("dask") is None or \
            importlib.util.find_spec("distributed") is None:
        pytest.fail("dask.distributed not installed: pip install -e '.[cluster]'")
    assert "2 done" in run("sweeps_dask.py", "--dask", "--m-m", "10", "--wb-min", "0.975")


def test_paper_breathers_families_group(tmp_path):
    out = tmp_path / "rows.json"
    text = run("paper_breathers.py", "--quick", "--group", "families", "--out", str(out))
    rows = json.loads(out.read_text())
    assert len(rows) == 16 and "n =  4: stable in@min, quad@min" in text
    # Omega = n wb: in phase at a maximum is stable only for n = 2 among n = 1..4
    stable = {r["ratio"] for r in rows.values()
              if r["family"] == "in@max" and r["stability"] == "stable"}
    assert stable == {"1/2"}


@pytest.mark.docs
def test_first_hour_notebook(tmp_path):
    """examples/first_hour.ipynb runs top to bottom in a fresh kernel and shows what its
    text says: a converged breather, its spectrum, the Krein collision of the ratio-1/2
    branch before wb = 0.972, and the branch file read back unchanged."""
    if importlib.util.find_spec("nbclient") is None or \
            importlib.util.find_spec("ipykernel") is None:
        pytest.fail("nbclient/ipykernel not installed: pip install -e '.[dev]'")
    import nbclient
    import nbformat

    notebook = nbformat.read(EXAMPLES / "first_hour.ipynb", as_version=4)
    assert all(not cell.get("outputs") for cell in notebook.cells if cell.cell_type == "code")
    nbclient.NotebookClient(notebook, timeout=300, kernel_name="python3",
                            resources={"metadata": {"path": str(tmp_path)}}).execute()
    printed = "\n".join(out.get("text", "") for cell in notebook.cells
                        if cell.cell_type == "code" for out in cell.outputs)
    assert "converged" in printed
    assert "stable 0.965-0.969" in printed and "krein-collision 0.969" in printed
    assert "True" in printed.splitlines()
    assert (tmp_path / "half.h5").exists()
