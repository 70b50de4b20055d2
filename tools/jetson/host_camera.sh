#!/usr/bin/env bash
# Runs ON THE JETSON HOST (JetPack 4, outside the container): serves the CSI camera as an MJPEG
# stream on TCP 127.0.0.1:$PORT, which camera_publisher in the container reads
# (roslaunch camera_publish container_camera.launch). Needs only JetPack's own GStreamer.
#   tools/jetson/host_camera.sh            # 640x480 at 30 fps, no flip, port 5000
#   WIDTH=320 HEIGHT=240 FLIP=2 tools/jetson/host_camera.sh
#   tools/jetson/host_camera.sh --print    # print the pipeline and exit
# Settings (environment): WIDTH HEIGHT FPS FLIP (nvvidconv flip-method 0..7) SENSOR_ID
# CAPTURE_WIDTH CAPTURE_HEIGHT (sensor mode) PORT QUALITY (JPEG 1..100).
# The pipeline is the one camera_publish.sources.jetson_host_camera_pipeline() builds.
set -eo pipefail
WIDTH=${WIDTH:-640}; HEIGHT=${HEIGHT:-480}; FPS=${FPS:-30}; FLIP=${FLIP:-0}
SENSOR_ID=${SENSOR_ID:-0}; CAPTURE_WIDTH=${CAPTURE_WIDTH:-1640}; CAPTURE_HEIGHT=${CAPTURE_HEIGHT:-1232}
PORT=${PORT:-5000}; QUALITY=${QUALITY:-85}
PIPELINE="nvarguscamerasrc sensor-id=$SENSOR_ID ! video/x-raw(memory:NVMM), width=(int)$CAPTURE_WIDTH, height=(int)$CAPTURE_HEIGHT, format=(string)NV12, framerate=(fraction)$FPS/1 ! nvvidconv flip-method=$FLIP ! video/x-raw, width=(int)$WIDTH, height=(int)$HEIGHT, format=(string)I420 ! videoconvert ! video/x-raw, format=(string)I420 ! jpegenc quality=$QUALITY ! multipartmux boundary=frame ! tcpserversink host=127.0.0.1 port=$PORT sync=false"
if [[ "${1:-}" == --print ]]; then
  printf '%s\n' "$PIPELINE"
  exit 0
fi
echo "serving the CSI camera on tcp://127.0.0.1:$PORT (Ctrl+C stops)"
# Unquoted on purpose: gst-launch-1.0 wants the pipeline as separate words.
# shellcheck disable=SC2086
exec gst-launch-1.0 -e $PIPELINE
