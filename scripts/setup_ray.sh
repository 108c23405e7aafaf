#!/usr/bin/env bash
# Creates the Ray driver's Python environment: a venv at target/ray-venv
# with the pinned wheel of scripts/ray/requirements-ray.txt. Idempotent:
# does nothing when the venv imports the pinned version. scripts/bootstrap
# runs it; tests/ray_driver.rs skips (saying so) when the venv is absent.
# Prints the venv's python on stdout.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/.." && pwd)"
venv="$root/target/ray-venv"
want="$(sed -n 's/^ray==//p' "$here/ray/requirements-ray.txt")"
have() { "$venv/bin/python" -c "import importlib.metadata as m, ray; assert m.version('ray') == '$want'" 2>/dev/null; }
if ! have; then
  echo "ray driver: creating $venv (ray==$want) with $(command -v python3)" >&2
  rm -rf "$venv"
  python3 -m venv "$venv"
  "$venv/bin/python" -m pip install --quiet --disable-pip-version-check \
    -r "$here/ray/requirements-ray.txt"
  have || { echo "ray driver: $venv does not import ray $want" >&2; exit 1; }
fi
echo "$venv/bin/python"
