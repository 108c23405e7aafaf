#!/usr/bin/env bash
# Creates the Python environment with Drake (PyPI `drake`, pinned in
# requirements-drake.txt): a venv at target/drake-venv. Drake's LCM types
# (`from drake import lcmt_iiwa_status`) are the peer of
# runtime/tests/drake_types.rs; the Drake simulation peers run in it too.
# Idempotent; scripts/bootstrap runs it, and tests run it again when the
# venv is missing (e.g. after `cargo clean`). Prints the venv's python.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
venv="$root/target/drake-venv"
requirements="$root/runtime/peers/requirements-drake.txt"
check='import pydrake; from drake import lcmt_iiwa_status'
if ! "$venv/bin/python" -c "$check" 2>/dev/null; then
  echo "drake peer: creating $venv with $(command -v python3)" >&2
  rm -rf "$venv"
  python3 -m venv "$venv"
  "$venv/bin/python" -m pip install --quiet --disable-pip-version-check -r "$requirements"
fi
"$venv/bin/python" -c "$check" >&2
echo "$venv/bin/python"
