#!/usr/bin/env bash
# Runs the benchmark scripts (benchmarks/*.py, or the ones named) and prints their figures.
set -eo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# shellcheck disable=SC1091
source "$ROOT/tools/env.sh"
mkdir -p "$ROOT/benchmarks"
scripts=("$@")
((${#scripts[@]})) || mapfile -t scripts < <(ls "$ROOT"/benchmarks/bench_*.py 2>/dev/null)
for s in "${scripts[@]}"; do
  echo "== $s"
  python3 "$s"
done
