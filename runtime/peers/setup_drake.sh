#!/usr/bin/env bash
# Creates the Drake peer's Python environment: a venv at target/drake-venv
# with the pinned wheel of runtime/peers/requirements-drake.txt. Idempotent:
# does nothing when the venv imports the pinned version. scripts/bootstrap
# runs it; the Drake tests skip (saying so) when the venv is absent.
# Prints the venv's python on stdout.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
venv="$root/target/drake-venv"
want="$(sed -n 's/^drake==//p' "$here/requirements-drake.txt")"
have() { "$venv/bin/python" -c "import importlib.metadata as m, pydrake.all; assert m.version('drake') == '$want'" 2>/dev/null; }
if ! have; then
  echo "drake peer: creating $venv (drake==$want) with $(command -v python3)" >&2
  rm -rf "$venv"
  python3 -m venv "$venv"
  "$venv/bin/python" -m pip install --quiet --disable-pip-version-check \
    -r "$here/requirements-drake.txt"
  have || { echo "drake peer: $venv does not import drake $want" >&2; exit 1; }
fi
echo "$venv/bin/python"
