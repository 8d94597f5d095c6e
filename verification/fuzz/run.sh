#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (ASan + UBSan; build-fuzz/ at the top of the tree)
# and runs each for SECONDS (default 20) on a working copy of the seed corpus and the
# regression cases. A finding stops with the reproducer's path and exit 1: add it to
# verification/fuzz/regressions/<target>/ with the fix.
set -euo pipefail
seconds=${1:-20}
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build="$root/build-fuzz"
if ! command -v clang++ >/dev/null; then
  echo "fuzz: clang++ is missing (bash scripts/setup.sh installs clang and libclang-rt-14-dev)" >&2
  exit 1
fi
CC=clang CXX=clang++ cmake -S "$here" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$build" -j "$(nproc)" >/dev/null
# Leaks and overreads inside libhdf5 on corrupted files are libhdf5's (lsan.supp, asan.supp),
# and a corrupted size it asks malloc for is refused as a null it handles (not a report); all
# others are findings.
export LSAN_OPTIONS="suppressions=$here/lsan.supp${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
export ASAN_OPTIONS="suppressions=$here/asan.supp:allocator_may_return_null=1${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
status=0
for target in phantom csv params snapshot cache; do
  mkdir -p "$work/$target" "$work/findings-$target"
  cp "$here/corpus/$target/"* "$work/$target/"
  cp "$here/regressions/$target/"* "$work/$target/" 2>/dev/null || true
  max_len=4096
  [ "$target" = params ] && max_len=512
  [ "$target" = snapshot ] && max_len=16384  # our smallest HDF5 files are ~10 KB
  if ! (cd "$work/findings-$target" && "$build/fuzz_$target" -max_total_time="$seconds" \
      -max_len=$max_len -rss_limit_mb=2048 -timeout=10 -print_final_stats=1 \
      "$work/$target" >"$work/$target.log" 2>&1); then
    echo "fuzz_$target: FINDING (log below)" >&2
    tail -40 "$work/$target.log" >&2
    mkdir -p "$root/build-fuzz/findings"
    cp "$work/findings-$target/"* "$root/build-fuzz/findings/" 2>/dev/null || true
    echo "reproducers copied to $root/build-fuzz/findings/" >&2
    status=1
  else
    runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$work/$target.log" | grep -o '[0-9]*$')
    echo "fuzz_$target: ${runs:-?} inputs in ${seconds} s, no finding"
  fi
done
exit $status
