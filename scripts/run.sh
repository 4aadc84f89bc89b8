#!/usr/bin/env bash
# The main job: set up, build, and run the quick dockability study on the reference arm into
# ./dockplan-out/ (analysis.json, summary.txt, SVG figures), then a simulated lab docking on the
# HITL arm into ./dockplan-out/sim/ (log.csv, summary.json, tracking.svg), printing its summary.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/build.sh
./build/apps/dockplan analyze   # prints the summary (also in dockplan-out/summary.txt)
./build/apps/dockplan sim models/scenarios/hitl_short.yaml --out dockplan-out/sim
