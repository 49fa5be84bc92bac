#!/usr/bin/env bash
# `psmodel flight` end to end (read, parse, process, format, write) on the sample flight
# repeated COPIES times (each copy 3 h after the one before, so that the copies are
# separate flights of one record), on 1 and 2 threads, rounds interleaved with an
# optional second binary (e.g. a build of main, which has no --threads: it runs its one
# thread for both). Prints the best process CPU time (user + system, all threads) and
# wall time of each, and checks that every output is the same bytes.
#
# Usage: benches/cli_flight.sh [ROUNDS] [COPIES] [OTHER_PSMODEL]   (after cargo build --release)
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
ROUNDS="${1:-5}"
COPIES="${2:-20}"
OTHER="${3:-}"
NEW="$ROOT/target/release/psmodel"
DIR="$(mktemp -d /tmp/psm-cli-flight-XXXXXX)"
trap 'rm -rf "$DIR"' EXIT
python3 - "$ROOT/data/sample_flight.csv" "$DIR/flight.csv" "$COPIES" <<'PY'
import datetime, sys
header, *rows = open(sys.argv[1]).read().splitlines()
with open(sys.argv[2], "w") as out:
    out.write(header + "\n")
    for k in range(int(sys.argv[3])):
        shift = datetime.timedelta(hours=3 * k)
        for row in rows:
            stamp, rest = row.split(",", 1)
            t = datetime.datetime.strptime(stamp, "%Y-%m-%dT%H:%M:%SZ") + shift
            out.write(t.strftime("%Y-%m-%dT%H:%M:%SZ") + "," + rest + "\n")
PY
ROWS=$(($(wc -l < "$DIR/flight.csv") - 1))
grep -m1 'model name' /proc/cpuinfo
grep -o -w -E 'avx512f|avx2' /proc/cpuinfo | sort -u | tr '\n' ' '; echo
echo "$ROWS rows; load before: $(cut -d' ' -f1-3 /proc/loadavg)"
bins=(new)
[ -n "$OTHER" ] && bins+=(other)
for r in $(seq "$ROUNDS"); do
  for t in 1 2; do
    for b in "${bins[@]}"; do
      exe="$NEW"; threads=(--threads "$t")
      if [ "$b" = other ]; then exe="$OTHER"; threads=(); fi
      /usr/bin/time -f "$b threads=$t %e %U %S" -o "$DIR/time" \
        "$exe" flight "$DIR/flight.csv" --aircraft A320 --initial-mass-fraction 0.8 \
        -o "$DIR/out_${b}_$t.csv" --summary-json "$DIR/out_${b}_$t.json" "${threads[@]}" \
        >/dev/null 2>&1
      cat "$DIR/time"
    done
  done
done | awk -v rows="$ROWS" '{cpu = $4 + $5; k = $1 " " $2
             if (!(k in c) || cpu < c[k]) c[k] = cpu
             if (!(k in w) || $3 < w[k]) w[k] = $3}
            END {for (k in c) printf "%-18s best CPU %5.2f s (%4.2f M rows per CPU s)  best wall %5.2f s (%4.2f M rows/s)\n",
                                     k, c[k], rows / c[k] / 1e6, w[k], rows / w[k] / 1e6}' | sort
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
for f in "$DIR"/out_*.csv; do
  cmp -s "$f" "$DIR/out_new_1.csv" || { echo "DIFFERENT OUTPUT: $f"; exit 1; }
  cmp -s "${f%.csv}.json" "$DIR/out_new_1.json" || { echo "DIFFERENT SUMMARY: ${f%.csv}.json"; exit 1; }
done
echo "all outputs the same bytes"
