"""The ``floquet-breathers panorama`` command."""

from __future__ import annotations

import json
import sys

import numpy as np
import pytest

from floquet_breathers.cli.main import CommandError, main
from floquet_breathers.cli.panorama_cmd import parse_families, parse_mm
from floquet_breathers.sweeps import DASK_HINT, Panorama

ARGS = ["panorama", "--mb", "10", "--mm", "5,10", "--family", "in,quad", "--wb-seed", "0.98",
        "--wb-min", "0.975", "--wb-max", "0.985", "--step", "0.005"]


@pytest.mark.slow  # a panorama on a process pool
def test_panorama_runs_saves_plots_and_resumes(tmp_path, capsys):
    out, png = tmp_path / "pan", tmp_path / "pan.png"
    code = main([*ARGS, "--out", str(out), "--workers", "2", "--plot", str(png), "--json"])
    data = json.loads(capsys.readouterr().out)
    assert code == 0 and data["sweep"]["done"] == 4 and data["points"] == 12
    assert set(data["counts"]) == {"in", "quad"}
    assert sum(sum(c.values()) for c in data["counts"].values()) == 12
    assert sorted(p.name for p in out.glob("mb10_*.h5")) == [
        "mb10_mm05_in.h5", "mb10_mm05_quad.h5", "mb10_mm10_in.h5", "mb10_mm10_quad.h5"]
    assert png.read_bytes()[:4] == b"\x89PNG"
    pan = Panorama.load(out / "panorama.h5")
    for m in (5, 10):
        sel = pan.m_m == m
        np.testing.assert_allclose(pan.wb[sel] / pan.Omega[sel], 10 / m, rtol=1e-14)
    code = main([*ARGS, "--out", str(out), "--workers", "2", "--json"])
    again = json.loads(capsys.readouterr().out)
    assert code == 0 and again["sweep"]["skipped"] == 4 and again["sweep"]["done"] == 0


def test_missing_dask_is_a_clear_error(tmp_path, capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "dask", None)
    monkeypatch.setitem(sys.modules, "dask.distributed", None)
    code = main([*ARGS, "--out", str(tmp_path / "d"), "--scheduler", "tcp://127.0.0.1:8786"])
    assert code == 2
    assert DASK_HINT in capsys.readouterr().err


def test_mm_and_family_parsing():
    assert parse_mm("2:30") == tuple(range(2, 31))
    assert parse_mm("2:10:4") == (2, 6, 10)
    assert parse_mm("2:4, 10,3") == (2, 3, 4, 10)
    assert parse_families("quad,in") == ("quad", "in")
    for bad in ("a:b", "0", "2:5:0", ""):
        with pytest.raises(CommandError):
            parse_mm(bad)
    with pytest.raises(CommandError):
        parse_families("in,sideways")
