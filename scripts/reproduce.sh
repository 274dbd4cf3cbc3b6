#!/usr/bin/env bash
# Set up the environment and run the main job: a quick reproduction of the paper's figures.
#   bash scripts/reproduce.sh            quick runs into results/quick
#   bash scripts/reproduce.sh --full     the paper's run lengths into results/figures
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup-env.sh
if [ "${1:-}" = "--full" ]; then
  shift
  exec .venv/bin/floquet-breathers reproduce --out results/figures "$@"
fi
exec .venv/bin/floquet-breathers reproduce --quick --out results/quick "$@"
