#!/usr/bin/env bash
# One way to make a Python environment with one pinned wheel, shared by the
# setup scripts of the optional peers (Drake, MuJoCo, Ray, pytest-lsp).
#   pinned_venv.sh LABEL VENV REQUIREMENTS DIST MODULE
# creates VENV with python3 and installs REQUIREMENTS, unless VENV already
# imports MODULE with distribution DIST at the version REQUIREMENTS pins.
# Idempotent. Prints the venv's python on stdout; progress goes to stderr.
set -euo pipefail
label="$1" venv="$2" req="$3" dist="$4" module="$5"
want="$(sed -n "s/^$dist==//p" "$req")"
[ -n "$want" ] || { echo "$label: $req pins no $dist==VERSION" >&2; exit 1; }
have() {
  "$venv/bin/python" -c "import importlib.metadata as m, $module; assert m.version('$dist') == '$want'" 2>/dev/null
}
if ! have; then
  echo "$label: creating $venv ($dist==$want) with $(command -v python3)" >&2
  rm -rf "$venv"
  python3 -m venv "$venv"
  "$venv/bin/python" -m pip install --quiet --disable-pip-version-check -r "$req"
  have || { echo "$label: $venv does not import $dist $want" >&2; exit 1; }
fi
echo "$venv/bin/python"
