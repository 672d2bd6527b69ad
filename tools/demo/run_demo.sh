#!/usr/bin/env bash
# tools/roamer demo → tools/demo/demo.py (Debian's python3 with matplotlib).
set -euo pipefail
exec /usr/bin/python3 "$(dirname "$0")/demo.py" "$@"
