"""Shared fixtures: a small synthetic results folder for the report tests (and the browser
test), made in a few seconds by :mod:`synthetic_results`; the one real quick reproduction
is the ``app``-marked test in ``test_report.py``.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from synthetic_results import make_synthetic_results


@pytest.fixture(scope="session")
def synthetic_results(tmp_path_factory) -> Path:
    """The synthetic results folder of :mod:`synthetic_results`; tests must not change it."""
    return make_synthetic_results(tmp_path_factory.mktemp("synthetic_results"))
