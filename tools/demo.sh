#!/usr/bin/env bash
# The main job: Follow the Leader in the simulator (after tools/setup.sh).
# Extra arguments go to roslaunch, e.g.  tools/demo.sh with_controller:=true
# DEMO_SECONDS=60 stops it after a minute (for headless runs); otherwise Ctrl+C stops it.
set -eo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# shellcheck disable=SC1091
source "$ROOT/tools/env.sh"
if [[ -f "$ROOT/src/workshop/launch/FTL_demo.launch" ]]; then
  launch=(workshop FTL_demo.launch sim:=true)
  echo "[demo] Follow the Leader in the simulator; watch http://localhost:8080/stream_viewer?topic=/detections/overlay"
else
  launch=(workshop smoke.launch)
  echo "[demo] the scenarios are not built yet: smoke launch of the message packages"
fi
export ROS_MASTER_URI="${ROS_MASTER_URI:-http://127.0.0.1:11311}"
if [[ -n "${DEMO_SECONDS:-}" ]]; then
  rc=0
  timeout --signal=INT --kill-after=10 "$DEMO_SECONDS" roslaunch "${launch[@]}" "$@" || rc=$?
  [[ $rc -eq 124 ]] && rc=0   # stopped by DEMO_SECONDS, as asked
  exit $rc
fi
exec roslaunch "${launch[@]}" "$@"
