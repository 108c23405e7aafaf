#!/usr/bin/env bash
# Creates the Drake peer's Python environment: a venv at target/drake-venv
# with the pinned wheel of runtime/peers/requirements-drake.txt. Idempotent;
# scripts/bootstrap runs it; the Drake tests skip (saying so) when the venv
# is absent. Prints the venv's python on stdout.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
exec "$root/scripts/pinned_venv.sh" "drake peer" "$root/target/drake-venv" \
  "$root/runtime/peers/requirements-drake.txt" drake pydrake.all
