#!/usr/bin/env bash
# Runs every test of tailsit as a new user's machine would see it: installs the
# `tailsit` binary with `cargo install` (into target/install, reusing the release
# build) and runs the Rust workspace's tests (unit, property, validation, findings;
# the CLI tests run that installed binary from an empty temporary folder), then
# builds the wheel with maturin into a virtual environment of its own (.venv-test,
# set up here with pip) and runs the pytest suite from outside the checkout.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT="$PWD"
cargo install --locked --quiet --force --path crates/cli --root "$ROOT/target/install" --target-dir "$ROOT/target"
export TAILSIT_BIN="$ROOT/target/install/bin/tailsit"
# the binding crate is tested through Python (its test harness would need libpython);
# in the release profile, so that the dependencies `cargo install` just compiled into
# the same target folder are reused (CI on two cores: one full build fewer)
cargo test --release --workspace --all-targets --exclude tailsit-py
python3 -m venv .venv-test
. .venv-test/bin/activate
python -m pip install -q --upgrade pip
python -m pip install -q pytest numpy scipy mcap control pandas pyarrow "dask[distributed]" cyipopt-wheels
python -m pip install -q ./crates/py
# from an empty folder, so that `import tailsit` can only find the installed wheel
WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT
cd "$WORK"
python -m pytest -q -p no:cacheprovider --rootdir "$ROOT/tests/python" "$ROOT/tests/python"
