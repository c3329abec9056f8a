#!/bin/bash
# Paper-size triaxial runs (cases/T1-ball.toml, T1-fem.toml, T1-rigid.toml) to a fixed axial
# strain with this tree's flexmem and with an older commit built beside it in a temporary git
# worktree, interleaved (old, new) per boundary and thread count, so every speed-up is a ratio
# measured in one run. Prints per run the whole-process wall time, the steps, body-steps/s
# ((particles + membrane balls or nodes) x steps / wall), the shear stage's steps and wall time,
# a projection to STRAIN_FULL (preparation + shear wall x STRAIN_FULL / STRAIN) and the peak
# memory (/usr/bin/time -v), then the ratios old/new; `uptime` at the start and the end.
# Environment:
#   BASE=f2f8a9d            older commit to compare against (any git revision; "" = none)
#   STRAIN=0.01             final logarithmic axial strain of every run (test.final_axial_strain)
#   STRAIN_FULL=0.16        strain of the projection (the paper's 16 %)
#   BOUNDARIES="ball fem rigid"   THREADS="1 2"   REPEATS=1
#   FLEXMEM=path/to/flexmem (default build-bench/apps/flexmem of this tree, built if missing)
#   NEW_SET="key=value ..."  case keys set on this tree's runs only (--set each), e.g.
#     NEW_SET="run.dashpots=implicit run.timestep_fraction=0.65"; OLD_SET likewise for BASE's runs
#   WORK_DIR=scratch folder (default: a new temporary one); the older commit's worktree and
#     build live in WORK_DIR/base and are reused when WORK_DIR is given again.
set -u
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/.." && pwd)
. "$here/find_flexmem.sh"
BASE=${BASE-f2f8a9d}
STRAIN=${STRAIN:-0.01}
STRAIN_FULL=${STRAIN_FULL:-0.16}
BOUNDARIES=${BOUNDARIES:-"ball fem rigid"}
THREADS=${THREADS:-"1 2"}
REPEATS=${REPEATS:-1}
NEW_SET=${NEW_SET:-}
OLD_SET=${OLD_SET:-}
WORK=${WORK_DIR:-$(mktemp -d)}
mkdir -p "$WORK" || exit 1
if [ -z "${WORK_DIR:-}" ]; then  # a temporary folder: remove it and its worktree at the end
  trap 'git -C "$root" worktree remove --force "$WORK/base" 2>/dev/null; rm -rf "$WORK"' EXIT
fi
echo "machine: $(nproc) cores; start: $(date -u '+%F %T') UTC; uptime: $(uptime)"
echo "new: $FLEXMEM ($(git -C "$root" rev-parse --short HEAD)$(git -C "$root" diff --quiet HEAD || echo ' + uncommitted changes'))${NEW_SET:+, --set $NEW_SET}"

# The older commit: its own worktree and Release build (flexmem target only), reused if present.
old=""
if [ -n "$BASE" ]; then
  base_tree=$WORK/base
  if [ ! -d "$base_tree" ]; then
    git -C "$root" worktree add --detach "$base_tree" "$BASE" >/dev/null 2>&1 || { echo "git worktree add $BASE failed" >&2; exit 1; }
  fi
  old=$base_tree/build/apps/flexmem
  if [ ! -x "$old" ]; then
    echo "building $BASE in $base_tree ..."
    launcher=(); command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
    cmake -S "$base_tree" -B "$base_tree/build" -DCMAKE_BUILD_TYPE=Release -DFLEXMEM_TESTS=OFF "${launcher[@]}" >/dev/null &&
      nice cmake --build "$base_tree/build" -j2 --target flexmem >/dev/null || { echo "build of $BASE failed" >&2; exit 1; }
  fi
  echo "old: $old ($(git -C "$base_tree" rev-parse --short HEAD))"
fi

# A case file of each tree (its own cases/T1-*.toml, so each binary reads keys it knows) with
# the final strain replaced, snapshots at 0 and the end only, and no mid-stage checkpoints; a
# `base = "FILE"` line points to the tree's cases/ folder (the copy lives elsewhere).
make_case() {  # tree boundary -> path
  local src=$1/cases/T1-$2.toml dst=$WORK/$3-T1-$2.toml
  awk -v s="$STRAIN" -v cases="$1/cases" '
    /^base *= *"/ && !section { sub(/"/, "\"" cases "/") }
    /^\[/ { section = $0 }
    section == "[test]" && /^final_axial_strain/ { next }
    { print }
    $0 == "[test]" { print "final_axial_strain = " s; done = 1 }
    END { if (!done) { print "[test]"; print "final_axial_strain = " s } }' "$src" > "$dst"
  grep -q '^\[output\]' "$dst" || printf '\n[output]\n' >> "$dst"
  sed -i "/^\[output\]/a checkpoint_interval = 0\nsnapshot_strains = [0, $STRAIN]" "$dst"
  echo "$dst"
}

results=$WORK/results.txt
: > "$results"
run_one() {  # label binary tree boundary threads rep
  local label=$1 bin=$2 tree=$3 b=$4 t=$5 rep=$6
  local case_file out log kv sets=()
  if [ "$label" = new ]; then for kv in $NEW_SET; do sets+=(--set "$kv"); done; fi
  if [ "$label" = old ]; then for kv in $OLD_SET; do sets+=(--set "$kv"); done; fi
  case_file=$(make_case "$tree" "$b" "$label")
  out=$WORK/out-$label-$b-t$t-r$rep
  log=$out.log
  rm -rf "$out"
  local t0 t1
  t0=$(date +%s.%N)
  OMP_NUM_THREADS=$t /usr/bin/time -v "$bin" triaxial "$case_file" "${sets[@]}" --out "$out" --threads "$t" --no-plots > "$log" 2>&1 < /dev/null
  local rc=$?
  t1=$(date +%s.%N)
  /usr/bin/python3 - "$log" "$label" "$b" "$t" "$t0" "$t1" "$rc" "$STRAIN" "$STRAIN_FULL" >> "$results" <<'PY'
import re, sys
log, label, b, t, t0, t1, rc, strain, full = sys.argv[1:]
text = open(log, errors='replace').read()
def grab(pattern, default='nan'):
    m = re.search(pattern, text)
    return m.group(1) if m else default
wall = float(t1) - float(t0)
steps = int(grab(r'steps (\d+), time step', '0'))
bodies = int(grab(r'particles (\d+),', '0')) + int(grab(r'membrane balls or nodes (\d+)', '0'))
shear = re.findall(r'stage shear: (\d+) steps(?: \(\d+ in this process\))?, \d+ neighbour-list builds, ([0-9.]+) s wall', text)
shear_steps, shear_wall = (int(shear[-1][0]), float(shear[-1][1])) if shear else (0, float('nan'))
rss_mb = int(grab(r'Maximum resident set size \(kbytes\): (\d+)', '0')) / 1024.0
dt = grab(r'time step ([0-9.e+-]+) s\n')
projected = wall + shear_wall * (float(full) / float(strain) - 1.0)
ok = 'ok' if rc == '0' and steps > 0 else f'FAILED(rc={rc})'
print(label, b, t, f'{wall:.1f}', steps, bodies, shear_steps, f'{shear_wall:.1f}', f'{projected:.1f}', f'{rss_mb:.0f}', dt, ok)
PY
  tail -1 "$results" | awk '{printf "  %-4s %-5s %s thread(s): wall %s s, %s steps, shear %s steps in %s s, peak %s MB, dt %s s, %s\n", $1, $2, $3, $4, $5, $7, $8, $10, $11, $12}'
}

for rep in $(seq 1 "$REPEATS"); do
  for b in $BOUNDARIES; do
    for t in $THREADS; do
      [ -n "$old" ] && run_one old "$old" "$base_tree" "$b" "$t" "$rep"
      run_one new "$FLEXMEM" "$root" "$b" "$t" "$rep"
    done
  done
done
echo "end: $(date -u '+%F %T') UTC; uptime: $(uptime)"

/usr/bin/python3 - "$results" "$STRAIN" "$STRAIN_FULL" <<'PY'
import sys, statistics, collections
path, strain, full = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
rows = collections.defaultdict(list)
for line in open(path):
    f = line.split()
    rows[(f[1], int(f[2]), f[0])].append(f)
def med(k, i):
    return statistics.median(float(r[i]) for r in rows[k])
print(f"\npaper-size T1 to axial strain {strain:g} (median of {max(len(v) for v in rows.values())} run(s)); "
      f"projected = whole wall + shear wall x ({full:g}/{strain:g} - 1)")
print(f"  {'boundary':8s} {'thr':>3s} {'code':4s} {'wall s':>8s} {'steps':>8s} {'body-steps/s':>12s} {'shear s':>8s} "
      f"{'proj. s':>8s} {'peak MB':>8s} {'dt s':>10s}  check")
for b in sorted({k[0] for k in rows}, key=lambda b: ['ball', 'fem', 'rigid'].index(b) if b in ('ball', 'fem', 'rigid') else 9):
    for t in sorted({k[1] for k in rows if k[0] == b}):
        for code in ('old', 'new'):
            k = (b, t, code)
            if k not in rows: continue
            wall, steps, bodies = med(k, 3), med(k, 4), med(k, 5)
            print(f"  {b:8s} {t:3d} {code:4s} {wall:8.1f} {steps:8.0f} {bodies * steps / wall:12.3g} {med(k, 7):8.1f} "
                  f"{med(k, 8):8.1f} {med(k, 9):8.0f} {rows[k][0][10]:>10s}  {' '.join(r[11] for r in rows[k])}")
        if (b, t, 'old') in rows and (b, t, 'new') in rows:
            o, n = (b, t, 'old'), (b, t, 'new')
            print(f"  {'':8s} {t:3d} old/new: wall {med(o, 3) / med(n, 3):.2f}x, shear stage {med(o, 7) / med(n, 7):.2f}x, "
                  f"projected to {full:g} {med(o, 8) / med(n, 8):.2f}x")
for code in ('old', 'new'):
    for t in sorted({k[1] for k in rows}):
        if ('ball', t, code) in rows and ('fem', t, code) in rows:
            print(f"  {code} {t} thread(s): fem / ball wall {med(('fem', t, code), 3) / med(('ball', t, code), 3):.2f}x, "
                  f"projected {med(('fem', t, code), 8) / med(('ball', t, code), 8):.2f}x")
    for b in ('ball', 'fem', 'rigid'):
        if (b, 1, code) in rows and (b, 2, code) in rows:
            print(f"  {code} {b}: 1 -> 2 threads {med((b, 1, code), 3) / med((b, 2, code), 3):.2f}x (wall)")
PY
