#!/bin/sh
# Benchmark of the membrane verification (docs/verification.md): the full default radius-ratio study
# (13 ratios, ball + FEM, tension) and single ratio-100 solves, with wall time, peak memory
# (/usr/bin/time -v) and the machine load. Usage: bench/bench_convergence.sh [BUILD_DIR] [OUT_DIR]
set -eu
BUILD=${1:-build}
OUT=${2:-/tmp/flexmem-bench-convergence}
FLEXMEM="$BUILD/apps/flexmem"
[ -x "$FLEXMEM" ] || { echo "no flexmem executable at $FLEXMEM (give the build folder)" >&2; exit 2; }
mkdir -p "$OUT"

peak() {  # label, command...: prints wall seconds and peak resident memory
  label=$1; shift
  /usr/bin/time -v "$@" > "$OUT/$label.log" 2> "$OUT/$label.time"
  wall=$(sed -n 's/.*Elapsed (wall clock) time (h:mm:ss or m:ss): //p' "$OUT/$label.time")
  kb=$(sed -n 's/.*Maximum resident set size (kbytes): //p' "$OUT/$label.time")
  printf '%-28s wall %8s   peak %6d MiB\n' "$label" "$wall" $((kb / 1024))
}

echo "machine: $(nproc) cores, $(uptime)"
peak study_default "$FLEXMEM" convergence --out "$OUT/study"
tail -n 1 "$OUT/study_default.log"
for model in ball fem shell; do
  peak "ratio100_${model}_tension" "$FLEXMEM" verify --load tension --model "$model" --ratio 100 --out "$OUT/r100_$model"
  grep -E "s \(solve" "$OUT/ratio100_${model}_tension.log"
done
echo "after: $(uptime)"
