#!/usr/bin/env bash
# The comparison command against an injected slowdown: a build whose density pass repeats its
# sum for every 5th particle (MULTIGRAIN_FAULT=density-slow, ~20 % more work) must be flagged
# in instructions (against the committed counts) and in time (alternated A/B against the
# unchanged build, compare.py --ab), for the density pass (and what contains it) only; the
# unchanged build must pass both, its A/B against itself included. Uses the unchanged timed
# build in build/ (bin/bench_solver). Usage: fault_test.sh [work dir] (default
# build-fault-bench/).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
work=${1:-$root/build-fault-bench}
mkdir -p "$work"
cmake -S "$root" -B "$work/timed" -G Ninja -DCMAKE_BUILD_TYPE=Release -DMULTIGRAIN_FAULT=density-slow >/dev/null 2>&1
cmake --build "$work/timed" --target bench_solver >/dev/null
cmake -S "$root" -B "$work/counts" -G Ninja -DCMAKE_BUILD_TYPE=Release -DMULTIGRAIN_NATIVE=OFF \
  -DCMAKE_CXX_FLAGS=-march=x86-64-v3 -DMULTIGRAIN_FAULT=density-slow >/dev/null 2>&1
cmake --build "$work/counts" --target bench_counts >/dev/null
status=0
/usr/bin/python3 "$root/benchmarks/compare.py" --build "$work/timed" --counts-build "$work/counts" \
  --ab "$root/build" > "$work/faulty.txt" || status=$?
cat "$work/faulty.txt"
[ $status -eq 1 ] || { echo "fault_test: FAIL: the slowed build was not flagged (exit $status)"; exit 1; }
grep -q "REGRESSION: .*density (counts)" "$work/faulty.txt" || { echo "fault_test: FAIL: no count regression for density"; exit 1; }
grep -q "REGRESSION: .*density (time)" "$work/faulty.txt" || { echo "fault_test: FAIL: no A/B time regression for density"; exit 1; }
for other in neighbours force; do
  if grep -q "$other (" "$work/faulty.txt"; then echo "fault_test: FAIL: $other flagged too"; exit 1; fi
done
/usr/bin/python3 "$root/benchmarks/compare.py" --ab "$root/build" > "$work/unchanged.txt" ||
  { cat "$work/unchanged.txt"; echo "fault_test: FAIL: the unchanged build was flagged"; exit 1; }
cat "$work/unchanged.txt"
echo "fault_test: the injected density slowdown is flagged (counts, and time in the A/B against the unchanged build); the unchanged build passes (counts, and its A/B against itself)"
