#!/usr/bin/env bash
# Creates the Ray driver's Python environment: a venv at target/ray-venv
# with the pinned wheel of scripts/ray/requirements-ray.txt. Idempotent;
# scripts/bootstrap runs it; tests/ray_driver.rs skips (saying so) when the
# venv is absent. Prints the venv's python on stdout.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
exec "$root/scripts/pinned_venv.sh" "ray driver" "$root/target/ray-venv" \
  "$root/scripts/ray/requirements-ray.txt" ray ray
