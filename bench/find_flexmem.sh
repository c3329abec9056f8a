# Sourced by the bench scripts: sets FLEXMEM to $FLEXMEM or build-bench/apps/flexmem,
# building that Release binary (no tests) first if it is missing. Needs $root.
FLEXMEM=${FLEXMEM:-$root/build-bench/apps/flexmem}
if [ ! -x "$FLEXMEM" ]; then
  cmake -S "$root" -B "$root/build-bench" -DCMAKE_BUILD_TYPE=Release -DFLEXMEM_TESTS=OFF >/dev/null &&
    cmake --build "$root/build-bench" -j2 --target flexmem >/dev/null || exit 1
  FLEXMEM=$root/build-bench/apps/flexmem
fi
