#!/usr/bin/env bash
# `psmodel batch` end to end (read, parse, evaluate, format, write) on the peer
# benchmark's 10^6 A320 cruise points as CSV (the bytes pandas writes in
# benches/peers/peers.py, made here without pandas), on 1 and 2 threads, rounds
# interleaved with an optional second binary (e.g. a build of main). Prints the best
# process CPU time (user + system, all threads) and wall time of each, and checks that
# every output is the same bytes.
#
# Usage: benches/cli_batch.sh [ROUNDS] [OTHER_PSMODEL]   (after cargo build --release)
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
ROUNDS="${1:-5}"
OTHER="${2:-}"
NEW="$ROOT/target/release/psmodel"
DIR="$(mktemp -d /tmp/psm-cli-batch-XXXXXX)"
trap 'rm -rf "$DIR"' EXIT
python3 - "$DIR/points.csv" <<'PY'
import sys
with open(sys.argv[1], "w") as out:
    out.write("aircraft,mass_kg,mach,flight_level\n")
    for i in range(1_000_000):
        f = (i % 1000) / 1000.0
        out.write(f"A320,{55_000.0 + 15_000.0 * f!r},{0.70 + 0.08 * f!r},{300.0 + 80.0 * f!r}\n")
PY
grep -m1 'model name' /proc/cpuinfo
grep -o -w -E 'avx512f|avx2' /proc/cpuinfo | sort -u | tr '\n' ' '; echo
echo "load before: $(cut -d' ' -f1-3 /proc/loadavg)"
bins=(new)
[ -n "$OTHER" ] && bins+=(other)
for r in $(seq "$ROUNDS"); do
  for t in 1 2; do
    for b in "${bins[@]}"; do
      exe="$NEW"; [ "$b" = other ] && exe="$OTHER"
      /usr/bin/time -f "$b threads=$t %e %U %S" -o "$DIR/time" \
        "$exe" batch "$DIR/points.csv" -o "$DIR/out_${b}_$t.csv" --threads "$t" 2>/dev/null
      cat "$DIR/time"
    done
  done
done | awk '{cpu = $4 + $5; k = $1 " " $2
             if (!(k in c) || cpu < c[k]) c[k] = cpu
             if (!(k in w) || $3 < w[k]) w[k] = $3}
            END {for (k in c) printf "%-18s best CPU %5.2f s (%4.2f M rows per CPU s)  best wall %5.2f s\n",
                                     k, c[k], 1 / c[k], w[k]}' | sort
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
for f in "$DIR"/out_*.csv; do
  cmp -s "$f" "$DIR/out_new_1.csv" || { echo "DIFFERENT OUTPUT: $f"; exit 1; }
done
echo "all outputs the same bytes"
