#!/bin/bash
# flexmem vs LAMMPS / LIGGGHTS (/ YADE) on the peer workloads W1 'lattice' and W2 'settle'
# (bench/PEERS.md), run back to back, alternating codes, REPEATS times, at 1 and 2
# threads (flexmem OpenMP) / MPI ranks (LAMMPS, LIGGGHTS) / OpenMP threads (YADE).
# Prints per workload and thread count the median particle-steps/s of each code (whole-process
# wall time, as bench/peers/run_peers.sh), the ratios flexmem/peer, the peak memory per
# particle, the end-of-run check (pair contacts, kinetic energy) and the machine load.
# Environment: FLEXMEM=path/to/flexmem (default build-bench/apps/flexmem, built if missing; the
#   runs use the flexmem-bench beside it, or FLEXMEM_BENCH=path),
#   REPEATS=3, THREADS="1 2", WORKLOADS="w1 w2", CODES="flexmem lammps liggghts" (add yade: slow),
#   W1_STEPS=5000, W2_STEPS=20000, WORK_DIR=scratch folder (default: a new temporary one).
set -u
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/.." && pwd)
peers=$here/peers   # decks and particle-file generator (bench/PEERS.md)
. "$here/find_flexmem.sh"
REPEATS=${REPEATS:-3}
THREADS=${THREADS:-"1 2"}
WORKLOADS=${WORKLOADS:-"w1 w2"}
CODES=${CODES:-"flexmem lammps liggghts"}
W1_STEPS=${W1_STEPS:-5000}
W2_STEPS=${W2_STEPS:-20000}
N=19683
WORK=${WORK_DIR:-$(mktemp -d)}
mkdir -p "$WORK" && cp -r "$peers/lammps" "$peers/liggghts" "$peers/yade" "$WORK/" && cd "$WORK" || exit 1
[ -f data/w1.data ] && [ -f data/w2.data ] || /usr/bin/python3 "$peers/gen_workloads.py" data >/dev/null || exit 1
results=$WORK/results.txt
: > "$results"
echo "machine: $(nproc) cores; load before: $(uptime | sed 's/.*load average: //')"
mpi=(mpirun --allow-run-as-root --oversubscribe -np)
for rep in $(seq 1 "$REPEATS"); do
  for w in $WORKLOADS; do
    if [ "$w" = w1 ]; then steps=$W1_STEPS; sub=lattice; else steps=$W2_STEPS; sub=settle; fi
    for t in $THREADS; do
      for c in $CODES; do
        case $c in
          flexmem)  cmd=("$FLEXMEM_BENCH" $sub --threads "$t" --steps "$steps" --data data/$w.data) ;;
          lammps)   cmd=(lmp -in lammps/$w.in -var steps "$steps" -log none -nocite)
                    [ "$t" -gt 1 ] && cmd=("${mpi[@]}" "$t" "${cmd[@]}") ;;
          liggghts) cmd=(liggghts -in liggghts/$w.in -var steps "$steps" -log none -nocite)
                    [ "$t" -gt 1 ] && cmd=("${mpi[@]}" "$t" "${cmd[@]}") ;;
          yade)     cmd=(yade -n -j"$t" -x yade/workload.py $w "$steps") ;;
          *) echo "unknown code $c" >&2; continue ;;
        esac
        log=$WORK/${c}_${w}_t${t}_r${rep}.log
        t0=$(date +%s.%N)
        # flexmem picks its own OpenMP wait policy (README: threads); an OMP_WAIT_POLICY set here wins
        OMP_NUM_THREADS=$t /usr/bin/time -f "MAXRSS_KB %M" "${cmd[@]}" > "$log" 2>&1 < /dev/null
        t1=$(date +%s.%N)
        rss=$(awk '/^MAXRSS_KB/ {print $2}' "$log")
        [ "$t" -gt 1 ] && [ "$c" = lammps -o "$c" = liggghts ] && rss=$((rss * t))  # GNU time sees one rank
        # end-of-run check: pair contacts and kinetic energy (translation + rotation)
        case $c in
          flexmem) check=$(awk -v s="$steps" '$1=="step" && $2==s":" {print $6, $10}' "$log") ;;
          lammps|liggghts) check=$(awk -v s="$steps" '$1==s && NF>=5 {printf "%d %.6e\n", $3, $4+$5}' "$log" | tail -1) ;;
          yade) check=$(awk '/^END step/ {print $0}' "$log" | tail -1) ;;
        esac
        echo "$w $t $c $t0 $t1 ${rss:-0} ${check:-FAILED}" >> "$results"
      done
    done
  done
done
echo "load after:  $(uptime | sed 's/.*load average: //')"
/usr/bin/python3 - "$results" "$N" "$W1_STEPS" "$W2_STEPS" <<'PY'
import sys, statistics, collections
path, n, s1, s2 = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
runs = collections.defaultdict(list); mem = collections.defaultdict(list); checks = {}
for line in open(path):
    f = line.split()
    w, t, c, t0, t1, rss = f[0], int(f[1]), f[2], float(f[3]), float(f[4]), int(f[5])
    steps = s1 if w == 'w1' else s2
    runs[(w, t, c)].append(n * steps / (t1 - t0)); mem[(w, t, c)].append(rss * 1024.0 / n)
    checks[(w, t, c)] = ' '.join(f[6:])
for w in sorted({k[0] for k in runs}):
    print(f"\n{w}: median particle-steps/s over {len(next(iter(runs.values())))} runs (whole-process wall time)")
    print(f"  {'code':9s} {'threads':>7s} {'p-steps/s':>11s} {'flexmem/x':>9s} {'peak B/particle':>15s}  end check (pair contacts, kinetic energy J)")
    for t in sorted({k[1] for k in runs if k[0] == w}):
        fx = statistics.median(runs[(w, t, 'flexmem')]) if (w, t, 'flexmem') in runs else None
        for c in sorted({k[2] for k in runs if k[0] == w and k[1] == t}, key=lambda c: c != 'flexmem'):
            m = statistics.median(runs[(w, t, c)])
            ratio = f"{fx / m:9.2f}" if fx else " " * 9
            print(f"  {c:9s} {t:7d} {m:11.4g} {ratio} {statistics.median(mem[(w, t, c)]):15.0f}  {checks[(w, t, c)]}")
    if (w, 1, 'flexmem') in runs and (w, 2, 'flexmem') in runs:
        print(f"  flexmem speed-up 1 -> 2 threads: {statistics.median(runs[(w, 2, 'flexmem')]) / statistics.median(runs[(w, 1, 'flexmem')]):.2f}")
PY
