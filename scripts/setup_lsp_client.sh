#!/usr/bin/env bash
# Creates the Python environment of the language-server client test
# (tests/lsp_pytest.rs runs tests/pytest_lsp/ with it): a venv under target/
# with PyPI's pytest-lsp, pinned in tests/pytest_lsp/requirements.txt.
# Idempotent; scripts/bootstrap runs it (about 8 s on a fresh machine).
# Prints the venv's python on stdout.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
exec "$root/scripts/pinned_venv.sh" "lsp client" "$root/target/lsp-client-venv" \
  "$root/tests/pytest_lsp/requirements.txt" pytest-lsp pytest_lsp
