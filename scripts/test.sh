#!/usr/bin/env bash
# Builds everything and runs the test suite (all labels except `long`; pass -L long for the long studies).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
if [ $# -eq 0 ]; then set -- -LE long; fi
exec ctest --test-dir build --output-on-failure -j "$(nproc)" "$@"
