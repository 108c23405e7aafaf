#!/usr/bin/env bash
# Creates MuJoCo's Python environment for the simulator comparison
# (eval/benches/versus_mujoco.rs, sim/tests/mjcf_mujoco.rs): a venv at
# target/mujoco-venv with the pinned wheel of sim/mujoco/requirements-mujoco.txt.
# Idempotent. The benchmark and test skip (saying so) when the venv is absent.
# Prints the venv's python on stdout.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
exec "$root/scripts/pinned_venv.sh" mujoco "$root/target/mujoco-venv" \
  "$root/sim/mujoco/requirements-mujoco.txt" mujoco mujoco
