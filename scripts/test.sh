#!/usr/bin/env bash
# Set up the environment and run the tests, by kind (markers: pyproject.toml; the kind of
# each file: tests/conftest.py).
#   bash scripts/test.sh               the unit and physics tests (the default stage)
#   bash scripts/test.sh --all         every stage (what .ci/run runs): unit, then slow faults
#                                      app docs in one pytest run on two workers, then
#                                      threads browser in one run on one worker
#   bash scripts/test.sh --stage NAME  one stage: unit slow faults app threads docs browser
#                                      auto
#   bash scripts/test.sh --stage A,B   several stages in one pytest run (threads, browser and
#                                      auto join only each other: they run on one worker)
#   bash scripts/test.sh --slow        the stages unit and slow
# Further arguments go to pytest (e.g. -k, -x).  Kernels run on one thread per test worker
# (tests/conftest.py), except in the threads stage.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup-env.sh
# Python keeps the compiled bytecode (__pycache__/, ignored by git): without it every test
# worker compiles the test files again and every command a test starts compiles the
# package again (about 1 s each), a cost an environment with PYTHONDONTWRITEBYTECODE=1
# would pay hundreds of times
unset PYTHONDONTWRITEBYTECODE

STAGES=(unit slow faults app threads docs browser auto)
# --all: these run one after the other; a comma joins stages into one pytest run (one
# collection per worker, and no worker idles at the end of each stage)
GROUPS_OF_ALL=(unit slow,faults,app,docs threads,browser,auto)

# stage NAME[,NAME...] [pytest arguments...]: run one stage, or several in one pytest run;
# exit code 5 (no test collected) counts as success only when the caller narrowed the
# selection (a -k, a path ...): every stage holds tests, so an empty one on its own means
# its marker was lost.
stage() {
  local name=$1 workers=2 kind
  shift
  local select=() marks=() kinds=()
  IFS=, read -ra kinds <<< "$name"
  for kind in "${kinds[@]}"; do
    case "$kind" in
      unit)  # the unmarked tests (pyproject's addopts)
        marks+=("not ($(IFS='|'; echo "${STAGES[*]:1}" | sed 's/|/ or /g'))") ;;
      slow | faults | app | docs) marks+=("$kind") ;;
      threads | browser | auto)  # threads start threads of their own; one browser test;
        marks+=("$kind"); workers=0 ;;  # AUTO-07p compiles and runs in its own folders
      *) echo "unknown stage '$kind': use one of ${STAGES[*]}" >&2; return 2 ;;
    esac
  done
  if [ "$workers" = 0 ] && [[ ",$name," =~ ,(unit|slow|faults|app|docs), ]]; then
    echo "stages threads, browser and auto run on one worker: join them only with each other" >&2
    return 2
  fi
  if [ "$name" != unit ]; then
    local expression
    expression="$(IFS='|'; echo "${marks[*]}" | sed 's/|/ or /g')"
    # a test of two kinds, one of them threads, browser or auto, runs only in that stage (one
    # worker), not a second time beside another worker
    [ "$workers" = 0 ] || expression="($expression) and not (threads or browser or auto)"
    select=(-m "$expression")
  fi
  if [[ ",$name," == *,threads,* ]]; then
    compile_kernels threaded-state threaded-tangent
  fi
  if [[ ",$name," == *,browser,* ]]; then
    bash scripts/setup-browser.sh  # headless Chromium for the report's browser test
  fi
  if [[ ",$name," == *,auto,* ]]; then
    # gfortran and bifpy (AUTO-07p); when they cannot be installed the test says so
    bash scripts/setup-auto.sh || true
  fi
  echo "== stage $name" >&2
  local code=0
  local dist=()
  if [ "$workers" != 0 ] && [ "$name" != unit ]; then
    # tests of one xdist_group share a worker (and its fixtures); the longest tests first
    # (tests/conftest.py), in that order
    dist=(--dist loadgroup --no-loadscope-reorder)
  fi
  .venv/bin/python -m pytest -n "$workers" "${dist[@]}" -q "${select[@]}" "$@" || code=$?
  if [ "$code" = 5 ] && [ "$#" -gt 0 ]; then
    echo "== stage $name: no test matches the selection" >&2
    code=0
  fi
  return "$code"
}

# compile_kernels GROUP GROUP: two groups of kernels into numba's disk cache side by side
# (floquet_breathers.integrators.warm_up): with a cold cache each test worker would compile
# them all (half a minute) at the same time, and the one worker of the threads stage both
# threaded kernels one after the other
compile_kernels() {
  local start=$SECONDS code=0
  echo "test: the kernels $1 and $2 into numba's cache (20-40 s the first time, then instant)" >&2
  .venv/bin/python -m floquet_breathers.integrators.warm_up "$1" & local first=$!
  .venv/bin/python -m floquet_breathers.integrators.warm_up "$2" || code=$?
  wait "$first" || code=$?
  if [ "$code" != 0 ]; then
    echo "test: compiling the kernels failed (code $code); the tests compile what they need and show why" >&2
  else
    echo "test: kernels ready in $((SECONDS - start)) s" >&2
  fi
}

main() {
  compile_kernels state others
  case "${1:-}" in
    --all)
      shift
      failed=()
      for name in "${GROUPS_OF_ALL[@]}"; do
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
}

# one line, read whole before it runs: a test.sh changed during a run does not break it
main "$@"; exit $?
