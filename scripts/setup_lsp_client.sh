#!/usr/bin/env bash
# Creates the Python environment of the language-server client test
# (tests/lsp_pytest.rs runs tests/pytest_lsp/ with it): a venv under target/
# with PyPI's pytest-lsp, pinned in tests/pytest_lsp/requirements.txt.
# Idempotent; scripts/bootstrap runs it (about 8 s on a fresh machine).
# Prints the venv's python on stdout.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
venv="$root/target/lsp-client-venv"
want="$(sed -n 's/^pytest-lsp==//p' "$root/tests/pytest_lsp/requirements.txt")"
have() { "$venv/bin/python" -c "import importlib.metadata as m, pytest_lsp; assert m.version('pytest-lsp') == '$want'" 2>/dev/null; }
if ! have; then
  echo "lsp client: creating $venv (pytest-lsp==$want) with $(command -v python3)" >&2
  rm -rf "$venv"
  python3 -m venv "$venv"
  "$venv/bin/python" -m pip install --quiet --disable-pip-version-check \
    -r "$root/tests/pytest_lsp/requirements.txt"
  have || { echo "lsp client: $venv does not import pytest-lsp $want" >&2; exit 1; }
fi
echo "$venv/bin/python"
