#!/usr/bin/env bash
# Runs every test of the workspace (after tools/setup.sh): see tests/run_all.py for options.
set -eo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# shellcheck disable=SC1091
source "$ROOT/tools/env.sh"
exec python3 "$ROOT/tests/run_all.py" "$@"
