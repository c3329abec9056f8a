#!/bin/bash
# Run the peer codes alone on the workloads of bench/PEERS.md, one process each, and print
#   CODE WORKLOAD wall_s particle_steps_per_s
# per run, wall_s being the whole process (start-up, reading the particle file, set-up and
# time loop). For flexmem side by side with the peers use bench/run_bench.sh instead.
#
# Environment (all optional):
#   CODES="lammps liggghts yade"   WORKLOADS="w1 w2"
#   W1_STEPS=5000 W2_STEPS=20000   (fewer only for a quick check; the figures use these)
#   WORK_DIR=DIR   scratch folder for the decks and data/ (default: a new temporary folder);
#                  a data/ already there is reused
#   KEEP_LOGS=DIR  keep every run's output in DIR (default: temporary, removed on success)
# Needs: lmp (Debian lammps), liggghts, yade, and /usr/bin/python3 with numpy for the data.
set -u
peers=$(cd "$(dirname "$0")" && pwd)
codes=${CODES:-"lammps liggghts yade"}
workloads=${WORKLOADS:-"w1 w2"}
spheres=19683

# The decks read lammps/, liggghts/, yade/ and data/ relative to the working folder, so they
# run from a scratch copy and this folder can stay read-only.
work=${WORK_DIR:-$(mktemp -d)}
mkdir -p "$work" || exit 1
cp -r "$peers/lammps" "$peers/liggghts" "$peers/yade" "$work/" || exit 1
cd "$work" || exit 1
if [ ! -f data/w1.data ] || [ ! -f data/w2.data ]; then
  /usr/bin/python3 "$peers/gen_workloads.py" data > /dev/null || exit 1
fi
logs=${KEEP_LOGS:-$(mktemp -d)}
mkdir -p "$logs" || exit 1

steps_of() {  # workload -> number of steps
  case $1 in
    w1) echo "${W1_STEPS:-5000}" ;;
    w2) echo "${W2_STEPS:-20000}" ;;
  esac
}

# run CODE WORKLOAD STEPS LOG: runs the code, returns 0 if its log shows a finished run
run() {
  local code=$1 workload=$2 steps=$3 log=$4 done_pattern
  case $code in
    lammps)   done_pattern='^Loop time of'
              lmp -in "lammps/$workload.in" -var steps "$steps" -log none -nocite ;;
    liggghts) done_pattern='^Loop time of'
              liggghts -in "liggghts/$workload.in" -var steps "$steps" -log none -nocite ;;
    yade)     done_pattern='^END step'
              yade -n -x yade/workload.py "$workload" "$steps" ;;
    *)        echo "unknown code '$code' (lammps, liggghts, yade)"; return 1 ;;
  esac > "$log" 2>&1 < /dev/null
  grep -q "$done_pattern" "$log"
}

status=0
for workload in $workloads; do
  steps=$(steps_of "$workload")
  if [ -z "$steps" ]; then echo "unknown workload '$workload' (w1, w2)" >&2; status=1; continue; fi
  for code in $codes; do
    log=$logs/${code}_$workload.log
    start=$(date +%s.%N)
    if run "$code" "$workload" "$steps" "$log"; then
      end=$(date +%s.%N)
      awk -v c="$code" -v w="$workload" -v a="$start" -v b="$end" -v n="$spheres" -v s="$steps" \
        'BEGIN { t = b - a; printf "%s %s %.2f %.4g\n", c, w, t, n * s / t }'
    else
      echo "$code $workload FAILED (log: $log)"
      status=1
    fi
  done
done
if [ -z "${KEEP_LOGS:-}" ] && [ $status -eq 0 ]; then rm -rf "$logs"; fi
exit $status
