#!/usr/bin/env bash
# Installs what is missing, then configures and builds dockplan (Release) into build/.
# Usage: scripts/build.sh [extra cmake -D options]
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
jobs="${DOCKPLAN_JOBS:-$(nproc)}"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
cmake --build build -j"$jobs"
