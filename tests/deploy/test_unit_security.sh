#!/usr/bin/env bash
# Installs the build tree into a temporary prefix and rates every installed unit with
# `systemd-analyze security --offline=true`: each unit's exposure is printed and written to
# BUILD/deploy/unit_security.json; any unit above the goal (2.0, "OK") fails the test.
set -euo pipefail
build=$1
goal=${2:-2.0}
command -v systemd-analyze >/dev/null || { echo "systemd-analyze not installed"; exit 1; }
prefix=$(mktemp -d /tmp/roamer_unitsec.XXXXXX)
trap 'rm -rf "$prefix" "$prefix.log"' EXIT
cmake --install "$build" --prefix "$prefix" > "$prefix.log" 2>&1 || { cat "$prefix.log"; exit 1; }
mkdir -p "$build/deploy"
report="$build/deploy/unit_security.json"
fail=0
n=0
echo "{" > "$report.tmp"
for unit in "$prefix"/lib/systemd/system/roamer*.service; do
  name=$(basename "$unit")
  out=$(systemd-analyze security --offline=true "$unit" 2>&1) || true
  line=$(grep "Overall exposure level" <<< "$out" || true)
  [[ -n $line ]] || { echo "$name: no exposure rating:"; echo "$out"; fail=1; continue; }
  exposure=$(sed -E 's/.*: ([0-9.]+) .*/\1/' <<< "$line")
  printf '%-36s exposure %s\n' "$name" "$exposure"
  [[ $n -gt 0 ]] && echo "," >> "$report.tmp"
  printf '  "%s": %s' "$name" "$exposure" >> "$report.tmp"
  n=$((n + 1))
  if awk -v e="$exposure" -v g="$goal" 'BEGIN { exit !(e > g) }'; then
    echo "$name: exposure $exposure above the goal $goal; what counts:"
    grep "✗" <<< "$out" || true
    fail=1
  fi
done
printf '\n}\n' >> "$report.tmp"
mv "$report.tmp" "$report"
[[ $n -ge 6 ]] || { echo "expected 6 installed services, rated $n"; fail=1; }
[[ $fail == 0 ]] || exit 1
echo "every unit at or below $goal (report: $report)"
