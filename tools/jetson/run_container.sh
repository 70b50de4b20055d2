#!/usr/bin/env bash
# Runs ON THE JETSON HOST (JetPack 4): builds the robot-profile image (Debian 12 arm64,
# docker/jetson/Dockerfile) and starts it with the board's devices passed through:
#   - every /dev/i2c-* (the JetBot's motor driver and OLED are on I2C bus 1),
#   - every /dev/ttyUSB* and /dev/ttyACM* (a ROSMASTER-type expansion board, a LiDAR),
#   - the host network, so the camera stream of tools/jetson/host_camera.sh on 127.0.0.1 and
#     the ROS master / MQTT broker are reachable as on the host.
#   tools/jetson/run_container.sh                     # a shell in the workspace, robot env sourced
#   tools/jetson/run_container.sh roslaunch workshop FTL_demo.launch with_controller:=true
# Settings (environment): IMAGE (default morbot-robot), NO_BUILD=1 to skip the build.
set -eo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
IMAGE=${IMAGE:-morbot-robot}
if [[ "${NO_BUILD:-0}" != 1 ]]; then
  # The .dockerignore sits beside the Dockerfile, so point the build at a copy at the root.
  cp "$ROOT/docker/jetson/.dockerignore" "$ROOT/.dockerignore"
  trap 'rm -f "$ROOT/.dockerignore"' EXIT
  docker build -t "$IMAGE" -f "$ROOT/docker/jetson/Dockerfile" "$ROOT"
fi
devices=()
for dev in /dev/i2c-* /dev/ttyUSB* /dev/ttyACM* /dev/ttyTHS1; do
  [[ -e "$dev" ]] && devices+=(--device "$dev")
done
echo "passing through: ${devices[*]:-no devices found}"
if (($#)); then
  exec docker run --rm -it --network host "${devices[@]}" "$IMAGE" \
    bash -c 'source tools/env.sh robot && exec "$@"' run "$@"
fi
exec docker run --rm -it --network host "${devices[@]}" "$IMAGE"
