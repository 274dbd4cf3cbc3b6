#!/usr/bin/env bash
# Install headless Chromium (Debian packages chromium, chromium-driver) for the report's
# browser test, when it is missing and we run as root.  One line per step on stderr;
# never fails: without apt or root the browser test skips with a message saying how to
# install it.
set -u
if command -v chromium >/dev/null 2>&1 || command -v chromium-browser >/dev/null 2>&1; then
  exit 0
fi
if [ "$(id -u)" != "0" ] || ! command -v apt-get >/dev/null 2>&1; then
  echo "setup-browser: chromium not installed (needs root and apt-get:" \
       "apt-get install -y chromium chromium-driver); the browser test will skip" >&2
  exit 0
fi
say() { echo "setup-browser: $*" >&2; }
say "installing chromium and chromium-driver with apt-get for the browser test" \
    "(about 1-3 minutes, a few hundred MB)"
export DEBIAN_FRONTEND=noninteractive
say "1/2 apt-get install chromium chromium-driver"
if ! apt-get install -y -qq chromium chromium-driver >/dev/null 2>&1; then
  say "2/2 not in the package lists: apt-get update, then install again"
  apt-get update -qq >/dev/null 2>&1 || true
  if ! apt-get install -y -qq chromium chromium-driver >/dev/null 2>&1; then
    say "apt-get install chromium failed; the browser test will skip"
    exit 0
  fi
fi
say "done: $(command -v chromium || command -v chromium-browser)"
exit 0
