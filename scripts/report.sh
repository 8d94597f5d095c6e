#!/usr/bin/env bash
# The main job: builds the one binary the report needs and produces the validation report on
# built-in defaults (arguments go to `multigrain report`, e.g. --set full).
set -euo pipefail
cd "$(dirname "$0")/.."
start=$(date +%s)
bash scripts/build.sh multigrain
built=$(date +%s)
echo "scripts/report.sh: build $((built - start)) s" >&2
# The last mutation table of the test command (scripts/test.sh), if there is one: the report's
# first screen names its commit, which may be older than this build's.
mutants=()
[ -s build-mutants/mutants.json ] && mutants=(--mutants build-mutants/mutants.json)
build/bin/multigrain report "${mutants[@]}" "$@"
echo "scripts/report.sh: report $(($(date +%s) - built)) s" >&2
