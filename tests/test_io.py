"""Result files: atomic writes leave either the old file or the new one, never a torso."""

from __future__ import annotations

import json

import numpy as np
import pytest

from floquet_breathers.io import atomic_path, read_result, write_json_atomic, write_result


def test_failed_write_keeps_the_old_file_and_leaves_no_temporary(tmp_path):
    path = tmp_path / "table.json"
    write_json_atomic(path, {"a": np.int64(3), "b": np.float64(0.5)})
    assert json.loads(path.read_text()) == {"a": 3, "b": 0.5}
    with pytest.raises(RuntimeError), atomic_path(path) as tmp_name:
        with open(tmp_name, "w") as handle:
            handle.write('{"half":')
        raise RuntimeError("crash while writing")
    assert json.loads(path.read_text()) == {"a": 3, "b": 0.5}
    assert sorted(p.name for p in tmp_path.iterdir()) == ["table.json"]


def test_hdf5_result_round_trip(tmp_path):
    path = write_result(tmp_path / "sub" / "r.h5", "Thing", {"x": np.arange(4.0)},
                        {"N": 4, "delta": None})
    arrays, parameters, attrs = read_result(path, "Thing")
    assert np.array_equal(arrays["x"], np.arange(4.0))
    assert parameters == {"N": 4, "delta": None}
    assert attrs["kind"] == "Thing" and "package_version" in attrs
