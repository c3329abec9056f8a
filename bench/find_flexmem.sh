# Sourced by the bench scripts: sets FLEXMEM to $FLEXMEM or build-bench/apps/flexmem,
# building that Release binary (no tests) first if it is missing, and FLEXMEM_BENCH to
# $FLEXMEM_BENCH or the flexmem-bench beside FLEXMEM (built likewise). Needs $root.
FLEXMEM=${FLEXMEM:-$root/build-bench/apps/flexmem}
if [ ! -x "$FLEXMEM" ]; then
  cmake -S "$root" -B "$root/build-bench" -DCMAKE_BUILD_TYPE=Release -DFLEXMEM_TESTS=OFF >/dev/null &&
    cmake --build "$root/build-bench" -j2 --target flexmem flexmem-bench >/dev/null || exit 1
  FLEXMEM=$root/build-bench/apps/flexmem
fi
FLEXMEM_BENCH=${FLEXMEM_BENCH:-$(dirname "$FLEXMEM")/flexmem-bench}
if [ ! -x "$FLEXMEM_BENCH" ]; then
  build=$(cd "$(dirname "$FLEXMEM")/.." && pwd)
  cmake --build "$build" -j2 --target flexmem-bench >/dev/null || exit 1
fi
