#!/usr/bin/env bash
# Python bindings in CI: a fresh venv, `pip install maturin pytest numpy`, the abi3 wheel built
# and installed with `pip install ./crates/armkit-py`, then pytest. Needs Python >= 3.9 and the
# Rust toolchain; nothing else installed by hand. Override the interpreter with $PYTHON.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
cd "$repo"

python="${PYTHON:-python3}"
"$python" -c 'import sys; assert sys.version_info >= (3, 9), sys.version' \
    || { echo "ci.sh: $python is older than 3.9; set PYTHON" >&2; exit 1; }

venv="$repo/target/armkit-py-ci-venv"
rm -rf "$venv"
"$python" -m venv "$venv"
export PATH="$venv/bin:$PATH"  # maturin's PEP 517 hook runs the `maturin` executable
"$venv/bin/python" -m pip install --quiet --upgrade pip
"$venv/bin/python" -m pip install --quiet maturin pytest numpy
# The venv's maturin builds the wheel (no isolated build environment to download again).
"$venv/bin/python" -m pip install --no-build-isolation ./crates/armkit-py
# Run from the repository root so that `import armkit` is the installed wheel.
"$venv/bin/python" -m pytest -q crates/armkit-py/tests
