#!/usr/bin/env bash
# Smoke test of one built wheel on every CPython >= 3.10 on this machine.
#
#   scripts/wheel_smoke.sh dist/mecanum_adrc-*.whl
#
# Interpreters: /root/.pyenv/versions/*/bin/python3 (or $PYENV_ROOT) and every python3.X on
# PATH (each PATH entry, so a pyenv shim that refuses does not hide /usr/bin/python3.X); those
# that fail to start or are older than 3.10 are skipped, duplicates (same version and base
# prefix) run once. Per interpreter: a fresh venv, `pip install WHEEL` (the dependencies the
# wheel declares, from PyPI), then outside the source tree: import, a Controller step, and
# `mecanum-adrc compare --json out.json` on the defaults, checked for its tables.
set -euo pipefail

wheel="$(realpath "${1:?usage: scripts/wheel_smoke.sh WHEEL}")"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

candidates=()
for p in "${PYENV_ROOT:-/root/.pyenv}"/versions/*/bin/python3; do
    [ -x "$p" ] && candidates+=("$p")
done
IFS=: read -ra path_dirs <<< "$PATH"
for d in "${path_dirs[@]}"; do
    for p in "$d"/python3.[0-9] "$d"/python3.[0-9][0-9]; do
        [ -x "$p" ] && candidates+=("$p")
    done
done

declare -A seen=()
ran=()
skipped=()
for py in "${candidates[@]}"; do
    # "3.12 /root/.pyenv/versions/3.12.1" for a CPython >= 3.10, nothing otherwise.
    id="$("$py" -c 'import sys, platform
if platform.python_implementation() == "CPython" and sys.version_info >= (3, 10):
    print("%d.%d" % sys.version_info[:2], sys.base_prefix)' 2>/dev/null || true)"
    [ -n "$id" ] || continue
    [ -z "${seen[$id]:-}" ] || continue
    seen[$id]=1
    ver="${id%% *}"
    echo "-- CPython $ver ($py)"
    env="$work/venv-${#seen[@]}-$ver"
    if ! "$py" -m venv "$env" > "$work/venv.log" 2>&1; then
        # e.g. a distribution's python3.X without its venv/ensurepip package
        echo "   skipped: no working venv module ($(tail -n1 "$work/venv.log"))"
        skipped+=("$ver ($py)")
        continue
    fi
    "$env/bin/python" -m pip install --quiet --disable-pip-version-check "$wheel"
    (
        cd "$work"
        "$env/bin/python" - <<'PY'
import sys

import numpy as np

import mecanum_adrc
from mecanum_adrc import Controller, Status

assert "site-packages" in mecanum_adrc.__file__, mecanum_adrc.__file__
c = Controller()
c.reset([0.0, 0.0, 0.0])
tau = c.step([0.0, 0.0, 0.0], [-0.1, 0.1, 0.0])
assert tau.shape == (3,) and np.all(np.isfinite(tau)) and tau[0] < 0 < tau[1], tau
assert str(Status(c.status)) == "OK"
print(f"   import, step: ok (mecanum_adrc {mecanum_adrc.__version__}, Python {sys.version.split()[0]})")
PY
        rm -f out.json
        "$env/bin/mecanum-adrc" compare --json out.json > compare.txt
        "$env/bin/python" - <<'PY'
import json

with open("out.json") as f:
    out = json.load(f)
assert out, "empty compare output"
print(f"   compare --json: ok ({len(out)} top-level keys: {', '.join(sorted(out)[:6])})")
PY
    )
    ran+=("$ver ($py)")
done

[ "${#ran[@]}" -gt 0 ] || { echo "no CPython >= 3.10 found" >&2; exit 1; }
printf "wheel smoke passed on %d interpreters:\n" "${#ran[@]}"; printf "  CPython %s\n" "${ran[@]}"
[ "${#skipped[@]}" -eq 0 ] || echo "skipped (no venv): ${skipped[*]}"
