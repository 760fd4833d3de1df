#!/usr/bin/env bash
# `counterswarm report` on the command line (docs/report.md): registered by
# tests/apps/CMakeLists.txt (report_cli). Usage: report_cli_test.sh COUNTERSWARM WORK_DIR
set -uo pipefail
bin=$1 work=$2
rm -rf "$work" && mkdir -p "$work"
fails=0
check() {  # check NAME WANT_STATUS STDERR_REGEX -- ARGS...
  local name=$1 want=$2 regex=$3; shift 4
  local err status
  err=$("$bin" "$@" 2>&1 >/dev/null); status=$?
  if [ "$status" != "$want" ]; then echo "FAIL $name: exit $status, want $want: $err"; fails=$((fails + 1)); return; fi
  if ! grep -Eq -- "$regex" <<<"$err"; then echo "FAIL $name: stderr does not match /$regex/: $err"; fails=$((fails + 1)); return; fi
  echo "ok   $name"
}
check missing_dir 2 '^counterswarm: error: run directory .*/nope does not exist' -- report "$work/nope"
touch "$work/file"
check not_a_dir 2 'error: .*/file is not a directory' -- report "$work/file"
mkdir -p "$work/empty"
check not_a_run 2 'error: .*/empty is not a counterswarm run directory \(expected meta.json' -- report "$work/empty"
"$bin" fly --out "$work/fly" >/dev/null || { echo "FAIL: fly"; exit 1; }
"$bin" fly --drones 2 --out "$work/fly2" >/dev/null || { echo "FAIL: fly"; exit 1; }
check two_runs_need_out 2 'error: several run directories make one report: name it with --out' -- report "$work/fly" "$work/fly2"
check no_bundle 2 'error: cannot read the viewer bundle .*/missing.js' -- report "$work/fly" --viewer "$work/missing.js"
check no_flag 2 'error: .*--nope' -- report "$work/fly" --nope
# A good run: exit 0, no warnings, report.html self-contained (no external src/href), no temp file left.
err=$("$bin" report "$work/fly" 2>&1 >/dev/null); status=$?
html="$work/fly/report.html"
if [ $status -ne 0 ] || [ -n "$err" ] || [ ! -s "$html" ]; then echo "FAIL good_run: exit $status: $err"; fails=$((fails + 1)); else echo "ok   good_run"; fi
if grep -Eq '<script[^>]+src=|<link[^>]+href=|https?://[^" ]+\.(js|css)' "$html"; then echo "FAIL self_contained: external reference in $html"; fails=$((fails + 1)); else echo "ok   self_contained"; fi
if ls -a "$work/fly" | grep -q '\.tmp'; then echo "FAIL atomic: temp file left"; fails=$((fails + 1)); else echo "ok   atomic"; fi
# Several runs with --out; a folder of runs expands to its runs.
check compare 0 '^$' -- report "$work/fly" "$work/fly2" --out "$work/cmp.html"
mkdir -p "$work/group" && cp -r "$work/fly" "$work/fly2" "$work/group/"
check folder_of_runs 0 '^$' -- report "$work/group"
grep -q '"compare":true' "$work/group/report.html" || { echo "FAIL folder_of_runs: not a compare report"; fails=$((fails + 1)); }
# A bad replay is a warning naming the file; --strict makes it an error.
mkdir -p "$work/bad/replays" && printf '{"format": "counterswarm-replay", "version": "7.0"' > "$work/bad/replays/x.json"
check bad_replay_warns 0 'warning: .*replays/x.json' -- report "$work/bad"
check bad_replay_strict 2 'error: --strict: 1 warning' -- report "$work/bad" --strict --out "$work/strict.html"
[ ! -e "$work/strict.html" ] || { echo "FAIL bad_replay_strict: wrote the report"; fails=$((fails + 1)); }
# formation bench's formation.csv: a bad or empty one is a warning naming it and what is
# wrong (the page shows it too); --strict makes it an error. A folder with only that file
# is a run.
mkdir -p "$work/fbad" "$work/fempty" && printf 'model,agents\nfull,25\n' > "$work/fbad/formation.csv" && : > "$work/fempty/formation.csv"
check formation_bad_csv 0 "warning: .*fbad/formation.csv: no column 'trials'" -- report "$work/fbad"
check formation_empty_csv 0 'warning: .*fempty/formation.csv: empty; expected formation bench' -- report "$work/fempty"
check formation_csv_strict 2 'error: --strict: 1 warning' -- report "$work/fempty" --strict --out "$work/fstrict.html"
[ ! -e "$work/fstrict.html" ] || { echo "FAIL formation_csv_strict: wrote the report"; fails=$((fails + 1)); }
# --png DIR: a clear error (exit 2, nothing written) when node, chromium or the export
# script is missing; else valid, non-blank PNGs of the curves, the replay and the page.
check_env() {  # check_env NAME WANT_STATUS STDERR_REGEX VAR=VALUE... -- ARGS...
  local name=$1 want=$2 regex=$3; shift 3
  local vars=()
  while [ "$1" != "--" ]; do vars+=("$1"); shift; done
  shift
  local err status
  err=$(env -u CS_CHROMIUM "${vars[@]}" "$bin" "$@" 2>&1 >/dev/null); status=$?
  if [ "$status" != "$want" ]; then echo "FAIL $name: exit $status, want $want: $err"; fails=$((fails + 1)); return; fi
  if ! grep -Eq -- "$regex" <<<"$err"; then echo "FAIL $name: stderr does not match /$regex/: $err"; fails=$((fails + 1)); return; fi
  echo "ok   $name"
}
png_check="$(cd "$(dirname "$0")/../viewer" && pwd)/png_check.mjs"
node_bin=$(command -v node || true)
mkdir -p "$work/png-run" && cp -r "$work/fly/replays" "$work/fly/meta.json" "$work/png-run/"
{ echo "env_steps,team_reward,win_rate,entropy"; for i in $(seq 1 40); do echo "$((i * 1000)),$((i * i % 17 - 8)).5,0.$((i % 10)),$((100 - i))"; done; } > "$work/png-run/metrics.csv"
check_env png_no_node 2 'error: --png: node \(/nonexistent/node\) was not found.*COUNTERSWARM_NODE' COUNTERSWARM_NODE=/nonexistent/node -- report "$work/png-run" --png "$work/png-none" --out "$work/png-none.html"
check_env png_bad_chromium 2 'error: --png: \$CS_CHROMIUM=/nonexistent/chromium is not an executable' CS_CHROMIUM=/nonexistent/chromium -- report "$work/png-run" --png "$work/png-none" --out "$work/png-none.html"
check_env png_no_chromium 2 'error: --png: chromium was not found on \$PATH.*install-deps' PATH=/nonexistent COUNTERSWARM_NODE=${node_bin:-/usr/bin/node} -- report "$work/png-run" --png "$work/png-none" --out "$work/png-none.html"
check_env png_no_script 2 'error: --png: \$COUNTERSWARM_EXPORT_PNG=/nonexistent/export.mjs is not a file' COUNTERSWARM_EXPORT_PNG=/nonexistent/export.mjs -- report "$work/png-run" --png "$work/png-none" --out "$work/png-none.html"
check png_bad_frame 2 'error: .*--png-frame' -- report "$work/png-run" --png "$work/png-none" --png-frame -3
if [ -e "$work/png-none" ] || [ -e "$work/png-none.html" ]; then echo "FAIL png_errors: wrote output"; fails=$((fails + 1)); else echo "ok   png_errors_write_nothing"; fi
if [ -z "$node_bin" ] || ! { [ -n "${CS_CHROMIUM:-}" ] || command -v chromium >/dev/null || command -v chromium-browser >/dev/null; }; then
  echo "skip png_export: node or chromium missing"
else
  out=$("$bin" report "$work/png-run" --png "$work/png" 2>&1); status=$?
  if [ $status -ne 0 ]; then echo "FAIL png_export: exit $status: $out"; fails=$((fails + 1)); else echo "ok   png_export"; fi
  for f in curve-team_reward.png curve-win_rate.png curve-entropy.png replay.png report.png; do
    # Plausible sizes: a chart is ~520 x 270 px, the replay player ~720 x 500.
    # A curve must show its series' colour (the viewer's first palette colour).
    min="300 150 --colour 1f77b4"; [ $f = replay.png ] && min="600 400"; [ $f = report.png ] && min="1000 800"
    if r=$("$node_bin" "$png_check" "$work/png/$f" $min 2>&1); then echo "ok   png_valid $f $r"; else echo "FAIL png_valid $f: $r"; fails=$((fails + 1)); fi
  done
  # A compare report folds each run (and its replays) into a closed <details>: the export
  # opens it to capture the replay.
  out=$("$bin" report "$work/fly" "$work/png-run" --out "$work/png-cmp.html" --png "$work/png-cmp" 2>&1); status=$?
  if [ $status -ne 0 ]; then echo "FAIL png_compare: exit $status: $out"; fails=$((fails + 1)); fi
  for f in curve-team_reward.png replay.png; do
    if r=$("$node_bin" "$png_check" "$work/png-cmp/$f" 300 150 2>&1); then echo "ok   png_compare $f"; else echo "FAIL png_compare $f: $r"; fails=$((fails + 1)); fi
  done
  # --png-frame reaches the export: frame 0 and the last frame differ.
  "$bin" report "$work/png-run" --png "$work/png0" --png-frame 0 --out "$work/png0.html" >/dev/null 2>&1
  if [ -s "$work/png0/replay.png" ] && ! cmp -s "$work/png0/replay.png" "$work/png/replay.png"; then echo "ok   png_frame"; else echo "FAIL png_frame: frame 0's replay.png missing or equal to the last frame's"; fails=$((fails + 1)); fi
fi
[ $fails -eq 0 ] && echo "report_cli: all passed" || echo "report_cli: $fails failed"
exit $((fails > 0))
