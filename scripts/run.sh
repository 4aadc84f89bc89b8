#!/usr/bin/env bash
# The main job: set up, build, and run dockplan on the reference arm.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/build.sh
./build/apps/dockplan model models/reference_5dof.urdf
