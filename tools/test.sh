#!/usr/bin/env bash
# Every test of the workspace: the Rust suite (`cargo test --workspace`), then the Python
# package's (a fresh venv, the wheel built and installed, pytest: crates/armkit-py/ci.sh).
# Needs the Rust toolchain and Python >= 3.9; installs everything else it needs.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo test --workspace
crates/armkit-py/ci.sh
