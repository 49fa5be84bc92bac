#!/usr/bin/env bash
# The peer benchmark: builds the release C library and CLI, creates its own venv with
# pycontrails and OpenAP from PyPI (target/peers-venv), and runs peers.py, which prints
# the ratios. Not a test; see benches/README.md.
set -euo pipefail
cd "$(dirname "$0")/../.."
cargo build --release -p psmodel-capi -p psmodel-cli
venv="${PSM_PEERS_VENV:-target/peers-venv}"
if [ ! -x "$venv/bin/python" ]; then
  python3 -m venv "$venv"
fi
"$venv/bin/pip" install -q -r benches/peers/requirements.txt
exec "$venv/bin/python" benches/peers/peers.py "$@"
