#!/usr/bin/env bash
# Creates MuJoCo's Python environment for the simulator comparison
# (eval/benches/versus_mujoco.rs, sim/tests/mjcf_mujoco.rs): a venv at
# target/mujoco-venv with the pinned wheel of sim/mujoco/requirements-mujoco.txt.
# Idempotent: does nothing when the venv imports the pinned version. The
# benchmark and test skip (saying so) when the venv is absent.
# Prints the venv's python on stdout.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
venv="$root/target/mujoco-venv"
req="$root/sim/mujoco/requirements-mujoco.txt"
want="$(sed -n 's/^mujoco==//p' "$req")"
have() { "$venv/bin/python" -c "import mujoco; assert mujoco.__version__ == '$want'" 2>/dev/null; }
if ! have; then
  echo "mujoco: creating $venv (mujoco==$want) with $(command -v python3)" >&2
  rm -rf "$venv"
  python3 -m venv "$venv"
  "$venv/bin/python" -m pip install --quiet --disable-pip-version-check -r "$req"
  have || { echo "mujoco: $venv does not import mujoco $want" >&2; exit 1; }
fi
echo "$venv/bin/python"
