#!/usr/bin/env bash
# Configures and builds the release preset (after installing system packages).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)"
