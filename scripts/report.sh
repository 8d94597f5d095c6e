#!/usr/bin/env bash
# The main job: builds everything and produces the validation report on built-in defaults.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
exec build/bin/multigrain report "$@"
