#!/usr/bin/env bash
# `counterswarm report --png` from an installed tree (docs/report.md, "PNG export"):
# cmake --install into a temporary prefix, move the prefix, and run the installed binary
# from another folder with no COUNTERSWARM_* overrides (so the source tree cannot be
# reached): the report and valid PNGs come out. Then, with the installed playwright-core
# removed, --png is an error that names the installed path, and writes nothing.
# Registered by tests/viewer/CMakeLists.txt (report_png_install).
# Usage: install_png_test.sh CMAKE BUILD_DIR BINDIR DATADIR PNG_CHECK
set -uo pipefail
cmake=$1 build=$2 bindir=$3 datadir=$4 png_check=$5
work=$(mktemp -d "${TMPDIR:-/tmp}/cs-install-png.XXXXXX")
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL $*"; exit 1; }
"$cmake" --install "$build" --prefix "$work/prefix" >/dev/null || fail "cmake --install"
mv "$work/prefix" "$work/moved"
bin="$work/moved/$bindir/counterswarm" share="$work/moved/$datadir/counterswarm"
for f in viewer/counterswarm-viewer.js viewer/scripts/export-png.mjs \
         viewer/node_modules/playwright-core/package.json; do
  [ -f "$share/$f" ] || fail "not installed: $share/$f"
done
mkdir -p "$work/elsewhere" && cd "$work/elsewhere" || exit 1
run() { env -u COUNTERSWARM_DATA_DIR -u COUNTERSWARM_EXPORT_PNG -u COUNTERSWARM_VIEWER "$@"; }
run "$bin" fly --out run >/dev/null 2>&1 || fail "installed fly"
out=$(run "$bin" report run --png png 2>&1) || fail "installed report --png: $out"
echo "ok   installed report --png"
for f in replay.png report.png; do
  min="600 400"; [ $f = report.png ] && min="1000 800"
  r=$(node "$png_check" "png/$f" $min 2>&1) || fail "png $f: $r"
  echo "ok   $f $r"
done
rm -rf "$share/viewer/node_modules/playwright-core"
out=$(run "$bin" report run --png png2 --out r2.html 2>&1); status=$?
[ $status -eq 2 ] || fail "without playwright-core: exit $status, want 2: $out"
grep -Fq "$share/viewer/node_modules/playwright-core is missing" <<<"$out" ||
  fail "without playwright-core, the error does not name the installed path: $out"
[ ! -e png2 ] && [ ! -e r2.html ] || fail "without playwright-core: wrote output"
echo "ok   missing playwright-core is a clear error"
echo "report_png_install: all passed"
