#!/usr/bin/env bash
# Create .venv (once) and install the package with its test and docs tools. Idempotent:
# a second run with the same pyproject.toml does nothing and prints nothing.
# Progress: one line per step on stderr (pip itself runs quietly; its log is in
# .venv/pip.log when a step fails).
set -euo pipefail
cd "$(dirname "$0")/.."
PYTHON=${PYTHON:-python3}
stamp=.venv/.installed-$(sha1sum pyproject.toml | cut -c1-12)
if [ -x .venv/bin/python ] && [ -f "$stamp" ]; then
  exit 0
fi
say() { echo "setup-env: $*" >&2; }
say "installing floquet-breathers with numpy, scipy, numba, h5py, matplotlib and the test" \
    "and docs tools into .venv (about 2 minutes the first time, from PyPI)"
pip_step() {  # pip_step "what" ARGS...: one line before, the log kept when it fails
  local what=$1; shift
  say "$what"
  if ! .venv/bin/python -m pip install --quiet --log .venv/pip.log "$@"; then
    say "failed: $what (see .venv/pip.log)"
    exit 1
  fi
}
if [ ! -x .venv/bin/python ]; then
  say "1/3 creating .venv with $("$PYTHON" --version 2>&1)"
  "$PYTHON" -m venv .venv
else
  say "1/3 .venv exists"
fi
pip_step "2/3 upgrading pip" --upgrade pip
pip_step "3/3 installing the package and its dependencies (the longest step)" -e '.[dev,docs]'
rm -f .venv/.installed-*
touch "$stamp"
say "done: .venv/bin/floquet-breathers"
