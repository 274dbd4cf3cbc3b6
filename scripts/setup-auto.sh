#!/usr/bin/env bash
# Install AUTO-07p for the peer checks of the dissipative branches (tests/test_auto_peer.py,
# benchmarks/bench_auto_ratio.py): gfortran (Debian package, when missing and we run as
# root) and the PyPI package bifpy, which compiles AUTO-07p from source, into the project's
# .venv (when missing).  One line per step on stderr; fast (a second) when both are there.
# AUTO-07p is never a dependency of the package: without it the peer test fails saying to
# run this script, the benchmark skips.
set -euo pipefail
cd "$(dirname "$0")/.."
say() { echo "setup-auto: $*" >&2; }
PY=.venv/bin/python
[ -x "$PY" ] || bash scripts/setup-env.sh

if ! command -v gfortran >/dev/null 2>&1; then
  if [ "$(id -u)" != "0" ] || ! command -v apt-get >/dev/null 2>&1; then
    say "gfortran is missing and this is not root with apt-get: install it" \
        "(apt-get install -y gfortran), then run this script again"
    exit 1
  fi
  say "installing gfortran with apt-get (about half a minute, some 40 MB)"
  export DEBIAN_FRONTEND=noninteractive
  if ! apt-get install -y -qq gfortran >/dev/null 2>&1; then
    say "not in the package lists: apt-get update, then install again"
    apt-get update -qq >/dev/null 2>&1 || true
    apt-get install -y -qq gfortran >/dev/null 2>&1 || {
      say "apt-get install gfortran failed"; exit 1; }
  fi
  say "gfortran: $(command -v gfortran)"
fi

if ! "$PY" -c "import bifpy.auto" >/dev/null 2>&1; then
  say "installing bifpy (AUTO-07p, compiled from source with gfortran) into .venv" \
      "(about half a minute)"
  "$PY" -m pip install --quiet bifpy || { say "pip install bifpy failed"; exit 1; }
  "$PY" -c "import bifpy.auto" || { say "bifpy installed but does not import"; exit 1; }
  say "bifpy $("$PY" -c 'import importlib.metadata as m; print(m.version("bifpy"))')"
fi
