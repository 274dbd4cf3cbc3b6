"""What every subcommand shares: the parser class, number and path flags, model flags,
seed files, budgets, finiteness checks and JSON output.

Rules kept here so that every command follows them:

* every physical number flag is read by :func:`parse_number` (``2pi/3``, ``-pi/6``,
  ``1e-3``, ``3*pi``, ``(1+2)/3``; no ``eval``), refusing nan, inf and overflow with the
  flag's name (argparse adds ``argument --flag:``);
* a bad flag ends in one line ``error: ...`` and exit code 2 (:class:`Parser`);
* output flags are declared with :func:`add_output_flag`; ``main`` checks every given
  output path and locks it *before* the command computes anything;
* model flags are declared only in :func:`add_model_arguments` and turned into
  :class:`~floquet_breathers.model.LatticeParams` only by :func:`params_from_args`, which
  also merges the parameters of a seed file (flags given explicitly win);
* :func:`check_budget` refuses runs whose step count or memory exceed the limits
  ``FLOQUET_BREATHERS_MAX_STEPS`` / ``FLOQUET_BREATHERS_MAX_MEMORY``;
* :func:`print_json` prints one JSON object and refuses non-finite numbers.

By job (this module re-exports them): the parser and its errors in :mod:`.parser`,
number flags in :mod:`.numbers`, model flags in :mod:`.model_flags`, output paths in
:mod:`.outputs`, budgets in :mod:`.budgets`, finiteness and JSON in :mod:`.json_out`.
"""

from __future__ import annotations

import argparse
from collections.abc import Callable

from floquet_breathers.cli.budgets import (
    DEFAULT_MAX_MEMORY,
    DEFAULT_MAX_STEPS,
    MAX_MEMORY_ENV,
    MAX_STEPS_ENV,
    REDUCED_SHOOTING_MATRICES,
    SHOOTING_MATRICES,
    check_budget,
    check_memory,
    memory_estimate,
)
from floquet_breathers.cli.json_out import (
    nan_to_none,
    not_computed_as_null,
    print_json,
    require_finite,
    to_jsonable,
)
from floquet_breathers.cli.model_flags import (
    MODEL_FLAGS,
    ONE_QUANTITY,
    add_model_arguments,
    check_one_quantity,
    check_seed_state,
    flag_of,
    params_from_args,
    potential_spec,
    require_breathers,
    seam_warning,
)
from floquet_breathers.cli.numbers import (
    COUNT,
    MAX_NESTING,
    NONNEGATIVE,
    POSITIVE,
    REAL,
    SEED,
    THREADS,
    Number,
    add_phase_arguments,
    add_threads_argument,
    apply_threads_argument,
    parse_modulation_phase,
    parse_number,
    short,
)
from floquet_breathers.cli.outputs import (
    OutputSpec,
    add_lock_arguments,
    add_output_flag,
    check_distinct_outputs,
    check_figure_path,
    check_output_path,
    figure_formats,
    output_path,
)
from floquet_breathers.cli.parser import (
    CommandError,
    NumericalTrouble,
    Parser,
    add_quiet_arguments,
    cli_progress,
    explicit_dests,
    given,
    notify,
    show_progress,
    warn,
)

#: A subcommand: parsed arguments in, exit code out.
Runner = Callable[[argparse.Namespace], int]

__all__ = ["COUNT", "CommandError", "DEFAULT_MAX_MEMORY", "DEFAULT_MAX_STEPS", "MAX_MEMORY_ENV",
           "MAX_NESTING", "MAX_STEPS_ENV", "MODEL_FLAGS", "NONNEGATIVE", "Number",
           "NumericalTrouble", "ONE_QUANTITY", "OutputSpec", "POSITIVE", "Parser", "REAL",
           "REDUCED_SHOOTING_MATRICES", "Runner", "SEED", "SHOOTING_MATRICES", "THREADS",
           "add_lock_arguments", "add_model_arguments", "add_output_flag", "add_phase_arguments",
           "add_quiet_arguments", "add_threads_argument",
           "apply_threads_argument", "check_budget", "check_distinct_outputs",
           "cli_progress", "check_figure_path",
           "check_memory", "check_one_quantity", "check_output_path", "check_seed_state",
           "explicit_dests", "figure_formats", "flag_of", "given", "memory_estimate", "nan_to_none",
           "not_computed_as_null", "notify", "output_path", "params_from_args",
           "parse_modulation_phase", "parse_number", "potential_spec", "print_json",
           "require_breathers", "require_finite", "seam_warning", "short", "show_progress",
           "to_jsonable", "warn"]
