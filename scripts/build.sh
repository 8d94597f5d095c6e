#!/usr/bin/env bash
# Configures and builds the release preset (after installing system packages): every target, or
# only those named (`bash scripts/build.sh multigrain`: the binary the report needs).
set -euo pipefail
cd "$(dirname "$0")/.."
# ccache keyed on paths relative to the clone: a second clone (CI's) reuses the first's objects.
export CCACHE_BASEDIR="$PWD"
bash scripts/setup.sh
cmake --preset release >/dev/null
targets=()
for t in "$@"; do targets+=(--target "$t"); done
cmake --build --preset release -j "$(nproc)" "${targets[@]}"
