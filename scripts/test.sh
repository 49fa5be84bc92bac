#!/usr/bin/env bash
# Runs every test of the project: Rust (fmt, clippy, unit, integration, doc), the C
# examples with CTest (and valgrind), the FMU tests with fmpy, and the Python package
# (python/) with pytest.
# Needs: cargo; for the C part cmake, a C/C++ compiler, valgrind; for the FMU part
# python3 with venv. `.ci/run` installs all of them on a fresh machine.
set -euo pipefail
cd "$(dirname "$0")/.."

echo "== cargo fmt / clippy"
cargo fmt --all -- --check
cargo clippy --workspace --all-targets -- -D warnings

echo "== cargo test"
cargo test --workspace

for part in scripts/test-c.sh scripts/test-fmu.sh scripts/test-python.sh; do
  echo "== $part"
  "$part"
done
echo "== all tests passed"
