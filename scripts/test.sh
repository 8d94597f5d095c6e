#!/usr/bin/env bash
# Builds everything and runs the test suite: every label but `long` on the release build, the
# mutation tests (every mutant of common/mutants.hpp killed by a quick study; the mutants
# preset, the multigrain binary only), then the unit tests under AddressSanitizer and
# UndefinedBehaviorSanitizer (the debug preset).
# With arguments (e.g. -L long) only the release tests, with those ctest arguments.
# MULTIGRAIN_SKIP_SANITIZERS=1 skips the sanitizer stage (CI does not).
set -euo pipefail
cd "$(dirname "$0")/.."
# ccache keyed on paths relative to the clone: a second clone (CI's) reuses the first's objects.
export CCACHE_BASEDIR="$PWD"
bash scripts/build.sh
if [ $# -gt 0 ]; then
  exec ctest --test-dir build --output-on-failure -j "$(nproc)" "$@"
fi
ctest --test-dir build --output-on-failure -j "$(nproc)" -LE long
echo "multigrain: mutation tests (mutants preset, build-mutants/)" >&2
cmake --preset mutants >/dev/null
cmake --build --preset mutants -j "$(nproc)"
bash verification/mutation_test.sh build-mutants/bin/multigrain build-mutants/mutants.json
if [ "${MULTIGRAIN_SKIP_SANITIZERS:-0}" = 1 ]; then exit 0; fi
echo "multigrain: the unit tests under ASan + UBSan (debug preset, build-debug/)" >&2
cmake --preset debug >/dev/null
cmake --build --preset debug -j "$(nproc)"
exec ctest --test-dir build-debug --output-on-failure -j "$(nproc)" -L unit
