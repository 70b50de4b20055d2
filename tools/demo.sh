#!/usr/bin/env bash
# The main job: Follow the Leader in the simulator (after tools/setup.sh).
# The person stands ~2.7 m away and off to one side; 15 s after start-up they start walking
# (sim_bot's start_motion service) and the robot follows. Extra arguments go to roslaunch,
# e.g.  tools/demo.sh with_controller:=false   (watch /cmd_vel, the sim robot stays put).
# DEMO_SECONDS=60 stops it after a minute (for headless runs); otherwise Ctrl+C stops it.
# The trajectory plot is written to artifacts/demo/ftl_trajectory.png when it stops.
set -eo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# shellcheck disable=SC1091
source "$ROOT/tools/env.sh"
mkdir -p "$ROOT/artifacts/demo"
plot="$ROOT/artifacts/demo/ftl_trajectory.png"
rm -f "$plot"
launch=(workshop FTL_demo.launch sim:=true plot:="$plot")
# In the sim, as on the robot, nothing moves without the controller: the demo lets it drive
# unless the caller says otherwise.
[[ " $* " == *" with_controller:="* ]] || launch+=(with_controller:=true)
export ROS_MASTER_URI="${ROS_MASTER_URI:-http://127.0.0.1:11311}"
echo "[demo] Follow the Leader in the simulator"
echo "[demo] watch http://localhost:8080/stream_viewer?topic=/detections/overlay and: rostopic echo /cmd_vel"

start_walk() {   # the person walks once the simulator is up and the robot had time to settle
  for _ in $(seq 60); do
    rosservice list 2>/dev/null | grep -q /sim_bot/start_motion && break
    sleep 1
  done
  sleep 15
  rosservice call /sim_bot/start_motion >/dev/null 2>&1 && echo "[demo] the person starts walking"
}
start_walk &
walker=$!
trap 'kill $walker 2>/dev/null || true' EXIT

rc=0
if [[ -n "${DEMO_SECONDS:-}" ]]; then
  timeout --signal=INT --kill-after=30 "$DEMO_SECONDS" roslaunch "${launch[@]}" "$@" || rc=$?
  [[ $rc -eq 124 ]] && rc=0   # stopped by DEMO_SECONDS, as asked
else
  roslaunch "${launch[@]}" "$@" || rc=$?
fi
if [[ -s "$plot" ]]; then
  echo "[demo] trajectory plot (paths with time markers, distance to the person): $plot"
else
  echo "[demo] no trajectory plot was written (the simulator did not run to a clean stop); see the log above"
fi
exit $rc
