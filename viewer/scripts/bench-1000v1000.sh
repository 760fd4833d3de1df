#!/usr/bin/env bash
# The 1000-vs-1000 perimeter replay frame rate in headless chromium (docs/report.md):
#   viewer/scripts/bench-1000v1000.sh [BUILD_DIR] [WORK_DIR]
# Records one greedy-baseline episode at 1000 v 1000 (configs/perimeter-1000v1000.toml),
# writes its report and runs bench-replay.mjs on it.
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build/release} work=${2:-/tmp/counterswarm-bench-1000v1000}
rm -rf "$work" && mkdir -p "$work"
time "$build/counterswarm" perimeter baselines --config configs/perimeter-1000v1000.toml \
  --baselines greedy --episodes 1 --replay "$work/replays" | tail -1
ls -l "$work/replays"
time "$build/counterswarm" report "$work"
ls -l "$work/report.html"
node viewer/scripts/bench-replay.mjs "$work/report.html" 5
