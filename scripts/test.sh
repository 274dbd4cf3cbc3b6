#!/usr/bin/env bash
# Set up the environment and run the tests, by kind (markers: pyproject.toml; the kind of
# each file: tests/conftest.py).
#   bash scripts/test.sh               the unit and physics tests (the default stage)
#   bash scripts/test.sh --all         every stage, one after the other
#   bash scripts/test.sh --stage NAME  one stage: unit slow faults app threads docs browser
#                                      auto
#   bash scripts/test.sh --slow        the stages unit and slow
# Further arguments go to pytest (e.g. -k, -x).  Kernels run on one thread per test worker
# (tests/conftest.py), except in the threads stage.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup-env.sh

STAGES=(unit slow faults app threads docs browser auto)

# stage NAME [pytest arguments...]: run one stage; exit code 5 (no test collected) counts
# as success only when the caller narrowed the selection (a -k, a path ...): every stage
# holds tests, so an empty one on its own means its marker was lost.
stage() {
  local name=$1 workers=2
  shift
  local select=()
  case "$name" in
    unit) ;;  # pyproject's addopts: the unmarked tests
    slow | faults | app | docs) select=(-m "$name") ;;
    threads) select=(-m threads); workers=0 ;;  # they start threads of their own
    browser)
      select=(-m browser); workers=0
      bash scripts/setup-browser.sh ;;  # headless Chromium for the report's browser test
    auto)
      select=(-m auto); workers=0
      # gfortran and bifpy (AUTO-07p); when they cannot be installed the test says so
      bash scripts/setup-auto.sh || true ;;
    *) echo "unknown stage '$name': use one of ${STAGES[*]}" >&2; return 2 ;;
  esac
  echo "== stage $name" >&2
  local code=0
  .venv/bin/python -m pytest -n "$workers" -q "${select[@]}" "$@" || code=$?
  if [ "$code" = 5 ] && [ "$#" -gt 0 ]; then
    echo "== stage $name: no test matches the selection" >&2
    code=0
  fi
  return "$code"
}

case "${1:-}" in
  --all)
    shift
    failed=()
    for name in "${STAGES[@]}"; do
      stage "$name" "$@" || failed+=("$name")
    done
    if [ "${#failed[@]}" -gt 0 ]; then
      echo "failed stages: ${failed[*]}" >&2
      exit 1
    fi ;;
  --stage)
    [ "$#" -ge 2 ] || { echo "--stage needs a name: ${STAGES[*]}" >&2; exit 2; }
    name=$2
    shift 2
    stage "$name" "$@" ;;
  --slow)
    shift
    stage unit "$@" && stage slow "$@" ;;
  *)
    stage unit "$@" ;;
esac
