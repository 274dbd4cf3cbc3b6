#!/usr/bin/env bash
# Set up the environment and run the main job: a quick reproduction of the paper's figures.
#   bash scripts/reproduce.sh            quick runs into results/quick
#   bash scripts/reproduce.sh --full     the paper's run lengths into results/figures
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup-env.sh
if [ "${1:-}" = "--full" ]; then
  shift
  echo "reproduce: every figure at the paper's run lengths into results/figures" \
       "(many times the quick run; an interrupted run resumes)" >&2
  exec .venv/bin/floquet-breathers reproduce --out results/figures "$@"
fi
echo "reproduce: every figure in quick mode into results/quick (about 10 minutes on 2 cores;" \
     "one line per figure, the report at the end)" >&2
exec .venv/bin/floquet-breathers reproduce --quick --out results/quick "$@"
