#!/usr/bin/env bash
# Cross-check with Foxglove's libraries: our file -> @mcap/core + omgidl decode, and a file written
# by @mcap/core -> our reader. Exit 77 (CTest: skipped) when node or the npm packages are missing;
# `cmake --build BUILD --target mcap_js_deps` installs them (from tests/mcap/js/package-lock.json).
set -euo pipefail
fixture="$1" tool="$2" js_dir="$3" script="$4" work="$5"
if ! command -v node >/dev/null || [ ! -d "$js_dir/node_modules/@mcap/core" ]; then
  echo "SKIPPED: node or $js_dir/node_modules missing (build target mcap_js_deps installs them)"
  exit 77
fi
mkdir -p "$work"
"$fixture" "$work/fixture.mcap" "$work/fixture_expected.json"
NODE_PATH="$js_dir/node_modules" node "$script" check "$work/fixture.mcap" "$work/fixture_expected.json"
NODE_PATH="$js_dir/node_modules" node "$script" write "$work/from_mcap_js.mcap"
info=$("$tool" info "$work/from_mcap_js.mcap")
echo "$info"
# The counts @mcap/core wrote must be what our reader lists.
echo "$info" | grep -Eq '^messages: +50$'
echo "$info" | grep -Eq '^a +S +cdr +33 '
echo "$info" | grep -Eq '^b +S +cdr +17 '
echo "cross-check passed"
