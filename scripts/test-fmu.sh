#!/usr/bin/env bash
# FMU tests: builds PollSchumann.fmu with the documented command, validates it with
# fmpy and fmutool (fmu-manipulation-toolbox), builds and validates the FMI 3.0 build,
# runs the fmpy/libcosim test suite
# (fmu/tests/python) and the C state-machine test (fmu/tests/c, with CTest).
# Needs: cargo, python3 with venv (the venv .venv is created from
# fmu/tests/python/requirements.txt when missing); for the C test cmake and a C compiler
# (skipped with a message when absent; valgrind is used when present).
set -euo pipefail
cd "$(dirname "$0")/.."

if [ ! -x .venv/bin/python ]; then
  echo "== creating .venv from fmu/tests/python/requirements.txt"
  python3 -m venv .venv
  .venv/bin/pip install -q -r fmu/tests/python/requirements.txt
fi

FMU=target/fmu/PollSchumann.fmu
echo "== build $FMU"
cargo run --release -q -p psmodel-fmu --bin build-fmu -- -o "$FMU"

echo "== fmpy validate"
.venv/bin/fmpy validate "$FMU"

echo "== fmutool -check"
# Exit status = number of errors found.
.venv/bin/fmutool -input "$FMU" -check

FMU3=target/fmu/PollSchumann-fmi3.fmu
echo "== build $FMU3 (FMI 3.0) and fmpy validate"
cargo run --release -q -p psmodel-fmu --bin build-fmu -- --fmi-version 3 -o "$FMU3"
.venv/bin/fmpy validate "$FMU3"

echo "== pytest fmu/tests/python (fmpy, libcosim)"
PSMODEL_FMU="$PWD/$FMU" PSMODEL_FMU3="$PWD/$FMU3" .venv/bin/python -m pytest fmu/tests/python -q

echo "== C state-machine test (fmu/tests/c)"
if command -v cmake >/dev/null 2>&1 && command -v cc >/dev/null 2>&1; then
  build=target/fmu/tests-c
  cmake -S fmu/tests/c -B "$build" -DPSMODEL_FMU="$PWD/$FMU" >/dev/null
  cmake --build "$build" >/dev/null
  ctest --test-dir "$build" --output-on-failure
else
  echo "skipped: cmake or cc not found"
fi
echo "== FMU tests passed"
