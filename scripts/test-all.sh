#!/usr/bin/env bash
# Runs every test of tailsit: the Rust workspace (unit, property, validation and
# findings tests) and, when the Python wheel exists, its pytest suite in a
# virtual environment of its own (.venv-test), set up here with pip.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo test --workspace --all-targets
if [ -f crates/py/pyproject.toml ] && [ -d tests/python ]; then
  python3 -m venv .venv-test
  . .venv-test/bin/activate
  python -m pip install -q --upgrade pip
  python -m pip install -q ./crates/py pytest numpy
  python -m pytest -q tests/python
fi
