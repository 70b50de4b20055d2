#!/usr/bin/env bash
# The closing line of `make test`: the PC and robot suites' counts added up ("N passed, N failed").
# Each suite's runner (tests/run_all.py) leaves "passed failed" in <results>/summary.txt; a suite
# that was run but left no summary (it crashed) counts as one failure.
#   tools/test_summary.sh artifacts/test_results [artifacts/test_results-robot]
passed=0; failed=0
for dir in "$@"; do
  if read -r p f 2>/dev/null < "$dir/summary.txt"; then
    passed=$((passed + p)); failed=$((failed + f))
  else
    failed=$((failed + 1))
  fi
done
echo "$passed passed, $failed failed"
