#!/usr/bin/env bash
# Runs every fuzz target of fuzz/ for a bounded time on its committed corpus (new inputs
# go to a temporary directory: the committed corpus is not changed). A crash, a failed
# assertion, a sanitizer report or a timeout fails the run, with the input saved in
# fuzz/artifacts/<target>/. See fuzz/README.md.
#
#   scripts/fuzz.sh                 every target, 10 s each
#   scripts/fuzz.sh 600 capi        one target, 10 minutes (the longer run)
#
# Needs the nightly toolchain and cargo-fuzz (`cargo install cargo-fuzz`); without them
# it says so and exits 0 (.ci/run installs cargo-fuzz when nightly is there).
set -euo pipefail
cd "$(dirname "$0")/../fuzz"

seconds="${1:-10}"
shift || true
if ! rustup toolchain list 2>/dev/null | grep '^nightly' >/dev/null; then
  echo "== fuzz: SKIPPED: no nightly toolchain (cargo fuzz needs it: rustup toolchain install nightly)"
  exit 0
fi
if ! cargo +nightly fuzz --version >/dev/null 2>&1; then
  echo "== fuzz: SKIPPED: cargo-fuzz is not installed (cargo install cargo-fuzz)"
  exit 0
fi

targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  mapfile -t targets < <(cargo +nightly fuzz list)
fi
echo "== fuzz: building ${#targets[@]} targets (nightly, AddressSanitizer)"
cargo +nightly fuzz build
work="$(mktemp -d "${TMPDIR:-/tmp}/psmodel-fuzz.XXXXXX")"
trap 'rm -rf "$work"' EXIT
for t in "${targets[@]}"; do
  mkdir -p "$work/$t"
  log="$work/$t.log"
  if ! cargo +nightly fuzz run "$t" "$work/$t" "corpus/$t" -- \
      -max_total_time="$seconds" -seed="${PSM_FUZZ_SEED:-1}" -timeout=20 \
      -print_final_stats=1 >"$log" 2>&1; then
    tail -60 "$log"
    echo "== fuzz: $t FAILED (input saved in fuzz/artifacts/$t/)"
    exit 1
  fi
  runs="$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")"
  rate="$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log")"
  echo "fuzz: $t: ${runs} runs in ${seconds} s (${rate}/s), corpus $(ls "corpus/$t" | wc -l) files, 0 failures"
done
echo "fuzz: ${#targets[@]} passed, 0 failed"
