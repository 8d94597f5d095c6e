#!/usr/bin/env bash
# The main job: builds the one binary the report needs and produces the validation report on
# built-in defaults (arguments go to `multigrain report`, e.g. --set full).
set -euo pipefail
cd "$(dirname "$0")/.."
start=$(date +%s)
bash scripts/build.sh multigrain
built=$(date +%s)
echo "scripts/report.sh: build $((built - start)) s" >&2
build/bin/multigrain report "$@"
echo "scripts/report.sh: report $(($(date +%s) - built)) s" >&2
