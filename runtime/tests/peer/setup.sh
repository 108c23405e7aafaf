#!/usr/bin/env bash
# Creates the Python environment of the LCM peer test (tests/lcm_peer.rs):
# a venv under target/ with Python's `lcm` package, whose wheel also ships
# `lcm-gen`. Idempotent; scripts/bootstrap runs it, and the test runs it
# again when the venv is missing (e.g. after `cargo clean`).
# Prints the venv's python on stdout.
set -euo pipefail
root="$(cd "$(dirname "$0")/../../.." && pwd)"
venv="$root/target/lcm-peer-venv"
if ! "$venv/bin/python" -c "import lcm" 2>/dev/null; then
  echo "lcm peer: creating $venv with $(command -v python3)" >&2
  rm -rf "$venv"
  python3 -m venv "$venv"
  "$venv/bin/python" -m pip install --quiet --disable-pip-version-check \
    -r "$root/runtime/tests/peer/requirements.txt"
fi
"$venv/bin/python" -c "import lcm" >&2
[ -x "$venv/bin/lcm-gen" ] || { echo "lcm peer: $venv/bin/lcm-gen missing" >&2; exit 1; }
echo "$venv/bin/python"
