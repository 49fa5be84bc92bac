#!/usr/bin/env bash
# The Python package (python/): builds it with the documented command (pip runs cargo
# and bundles libpsmodel.so), installs it in .venv and runs its pytest suite from
# outside python/, so the installed wheel is what is tested: bit-equality with the C
# library and the CLI, per-row statuses, threads, the pycontrails drop-in against
# pycontrails' PSFlight, the examples, and a wheel installed in a fresh venv.
# Needs: cargo, python3 with venv. `.ci/run` installs the test dependencies
# (python/pyproject.toml's [test] extra); they are installed here when missing.
set -euo pipefail
cd "$(dirname "$0")/.."
root="$PWD"
py="$root/.venv/bin/python"

if [ ! -x "$py" ]; then
  echo "== creating .venv"
  python3 -m venv .venv
fi
if ! "$py" -c 'import pytest, pycontrails, dask.dataframe, matplotlib, pyarrow, setuptools' 2>/dev/null \
   || [ ! -x "$root/.venv/bin/ruff" ]; then
  echo "== installing python/[test] into .venv"
  "$py" -m pip install -q "./python[test]"
fi

echo "== ruff check / format --check python/"
"$root/.venv/bin/ruff" check python
"$root/.venv/bin/ruff" format --check python

echo "== pip install ./python (cargo builds libpsmodel.so into the package)"
"$py" -m pip install -q --no-deps --no-build-isolation --force-reinstall ./python

echo "== cargo build --release -p psmodel-cli (the CLI the tests compare with)"
cargo build --release -q -p psmodel-cli
export PSMODEL_CLI="${CARGO_TARGET_DIR:-$root/target}/release/psmodel"

echo "== pytest python/tests (from outside python/, on the installed package)"
work="$(mktemp -d "${TMPDIR:-/tmp}/psmodel-py.XXXXXX")"
trap 'rm -rf "$work"' EXIT
cd "$work"
PSMODEL_TEST_ALL=1 PSMODEL_REPO="$root" MPLBACKEND=Agg \
  "$py" -m pytest "$root/python/tests" -q -p no:cacheprovider
