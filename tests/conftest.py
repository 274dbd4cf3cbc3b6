"""Shared test set-up: tests by kind, one kernel thread per test, shared fixtures.

Tests by kind (markers declared in ``pyproject.toml``; all but the unit and physics tests
are left out of the default run, ``bash scripts/test.sh --all`` runs every kind):

* ``slow`` - heavier physics checks;
* ``faults`` - subprocess kill / lock / signal drills of the real command;
* ``app`` - application runs (``reproduce``, the examples);
* ``threads`` - thread scaling and the thread settings of the kernels;
* ``docs`` - the Sphinx build and mypy;
* ``browser`` - the report in headless Chromium;
* ``auto`` - the dissipative branches against AUTO-07p (``scripts/setup-auto.sh``).

A file whose tests are all of one kind is listed in :data:`KIND_OF_FILE` (its tests get
the marker here); a file that mixes kinds marks its tests itself.

Every test but those marked ``threads`` runs its kernels on one thread
(``FLOQUET_BREATHERS_THREADS=1``, inherited by the commands a test starts), so two test
workers do not fight over two cores; a value set by the user is kept.

The report tests (and the browser test) read a small synthetic results folder, made in a
few seconds by :mod:`synthetic_results`; the one real quick reproduction
(:func:`quick_reproduction`, minutes) is checked by the ``app``-marked test in
``test_report.py`` and is the uninterrupted reference of the ``reproduce`` kill drills in
``test_cli_faults.py``; the tests that use it are in the xdist group
``quick-reproduction``, so one worker makes it once.
"""

from __future__ import annotations

import math
import os
from pathlib import Path

import pytest
from synthetic_results import make_synthetic_results

#: ``floquet_breathers.integrators.threads.ENV_VARIABLE`` (not imported here: collecting
#: a test file must not load the kernels).
THREADS_VARIABLE = "FLOQUET_BREATHERS_THREADS"

#: Test files whose tests are all of one kind -> the marker they get.
KIND_OF_FILE = {
    "test_cli_faults.py": "faults",
    "test_docs.py": "docs",
    "test_examples.py": "app",
    "test_mypy.py": "docs",
    "test_auto_peer.py": "auto",
    "test_report_browser.py": "browser",
    "test_threads.py": "threads",
}

#: The thread setting the user gave (None: the tests run their kernels on one thread).
USER_THREADS = os.environ.get(THREADS_VARIABLE)


#: The tests of a minute and more (file::name), run first: test workers take tests in
#: collection order, so a long test started last would leave the other worker idle
#: (longest first; scripts/test.sh keeps the order with ``--no-loadscope-reorder``).  Each
#: worker is handed two tests at the start (the first and third, the second and fourth),
#: so the third is a shorter one: it waits for the longest.
LONGEST_FIRST = (
    "test_report.py::test_quick_reproduction_is_complete_and_agrees",
    "test_cli_faults.py::test_reproduce_killed_inside_the_panorama_resumes_its_branches",
    "test_fault_injection.py::test_kills_of_simulate_resume_bit_identical_or_refuse",
    "test_continuation_krylov.py::test_krylov_branch_has_the_dense_classes",
    "test_traveling_existence.py::"
    "test_arclength_finds_the_unmodulated_familys_fold_and_natural_steps_jump_it",
    "test_models.py::test_user_potential_gives_the_same_dynamics_as_the_built_in_one",
    "test_docs.py::test_docs_build_without_warnings",
    "test_mypy.py::test_public_api_type_checks",
)


def _rank(item) -> int:
    """Position of ``item`` in :data:`LONGEST_FIRST` (after them: every other test)."""
    name = f"{item.path.name}::{getattr(item, 'originalname', item.name)}"
    return LONGEST_FIRST.index(name) if name in LONGEST_FIRST else len(LONGEST_FIRST)


def pytest_collection_modifyitems(config, items):
    for item in items:
        kind = KIND_OF_FILE.get(item.path.name)
        if kind is not None:
            item.add_marker(kind)
    items.sort(key=_rank)  # stable: the others keep their order


@pytest.fixture(autouse=True)
def _one_kernel_thread(request, monkeypatch):
    """One kernel thread for every test not about threads (unless the user set one)."""
    if USER_THREADS is None and request.node.get_closest_marker("threads") is None:
        monkeypatch.setenv(THREADS_VARIABLE, "1")


# -- a user potential compiled once per session ------------------------------------------------
def _pendulum(u):
    return 1.0 - math.cos(u)


def _pendulum_slope(u):
    return math.sin(u)


def _pendulum_curvature(u):
    return math.cos(u)


@pytest.fixture(scope="session")
def pendulum():
    """``V = 1 - cos u`` as a specialized :class:`UserPotential`, made once per session.

    Every new instance carries new njit functions, for which the kernels are compiled
    again (:data:`floquet_breathers.integrators.kernels.UNCACHED`, seconds each); tests
    that only need some user potential share this one.
    """
    return _pendulum_potential(specialize=True)


@pytest.fixture(scope="session")
def pendulum_pointers():
    """The same pendulum passed to the kernels as ``cfunc`` pointers (``specialize=False``):
    it runs on the disk-cached kernels, nothing is compiled for it."""
    return _pendulum_potential(specialize=False)


def _pendulum_potential(specialize: bool):
    from numba import njit

    from floquet_breathers.model.potentials import UserPotential

    return UserPotential(njit(_pendulum), njit(_pendulum_slope), njit(_pendulum_curvature),
                         label="pendulum", specialize=specialize)


@pytest.fixture(scope="session")
def quick_reproduction(tmp_path_factory) -> tuple[Path, list]:
    """``(folder, outcomes)`` of one whole ``reproduce(folder, quick=True)``, run on one
    kernel thread as the tests are (a session fixture is made before the per-test
    setting); tests must not change the folder.  Its tests are marked
    ``xdist_group("quick-reproduction")``: one worker makes it, once."""
    from floquet_breathers.paper.reproduce import reproduce

    folder = tmp_path_factory.mktemp("quick_reproduction")
    with pytest.MonkeyPatch.context() as patch:
        if USER_THREADS is None:
            patch.setenv(THREADS_VARIABLE, "1")
        outcomes = reproduce(folder, quick=True)
    return folder, outcomes


@pytest.fixture(scope="session")
def synthetic_results(tmp_path_factory) -> Path:
    """The synthetic results folder of :mod:`synthetic_results`; tests must not change it."""
    return make_synthetic_results(tmp_path_factory.mktemp("synthetic_results"))
