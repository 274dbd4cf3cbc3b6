#!/usr/bin/env bash
# Build the documentation (Sphinx, warnings as errors, no network) into build/docs.
#   bash scripts/build-docs.sh            the gallery from results/quick when it exists
#   bash scripts/build-docs.sh --gallery  first a quick reproduction into results/quick
#                                         (when it is missing), for the full gallery
# The speed page's table is rendered from the benchmarks' committed JSON records
# (benchmarks/data/speed/*.json, by benchmarks/speed_table.py); nothing is measured here.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup-env.sh
if [ "${1:-}" = "--gallery" ] && [ ! -f results/quick/index.html ]; then
  echo "build-docs: 1/2 quick reproduction into results/quick for the gallery" \
       "(about 15 minutes on 2 cores)" >&2
  .venv/bin/floquet-breathers reproduce --quick --out results/quick
fi
echo "build-docs: building the HTML into build/docs (about 1 minute)" >&2
.venv/bin/sphinx-build -W --keep-going -q -b html docs build/docs
echo "build-docs: done: open $(pwd)/build/docs/index.html"
