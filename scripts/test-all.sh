#!/usr/bin/env bash
# Runs every test of tailsit: the Rust workspace (unit, property, validation and
# findings tests), then the Python wheel's pytest suite in a virtual environment of
# its own (.venv-test), set up here with pip (maturin builds the wheel).
set -euo pipefail
cd "$(dirname "$0")/.."
# the binding crate is tested through Python (its test harness would need libpython)
cargo test --workspace --all-targets --exclude tailsit-py
cargo build --release -q -p tailsit-cli
export TAILSIT_BIN="$PWD/target/release/tailsit"
python3 -m venv .venv-test
. .venv-test/bin/activate
python -m pip install -q --upgrade pip
python -m pip install -q pytest numpy scipy mcap
python -m pip install -q ./crates/py
python -m pytest -q tests/python
