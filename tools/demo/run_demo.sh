#!/usr/bin/env bash
# The main job (issue 9). Until every service exists this runs what exists and says so.
set -euo pipefail
echo "[demo] not yet assembled: run 'tools/roamer test' for what exists" >&2
exit 1
