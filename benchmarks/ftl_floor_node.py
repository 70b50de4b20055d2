#!/usr/bin/env python3
"""Stand-in for detectnet with no network, for `bench_ftl_latency.py --config floor`: what the FTL chain
costs with a 0 ms detector.

It reads frames exactly as detectnet does (morbot_common.image_node.CameraFrames: the same
subscription, frame decoding and newest-only worker, kept on the cores the robot configuration
gives its network) and publishes one Detection2DArray per frame through the same message builder
(detectnet.messages), with the frame's header. The box is not looked for: it moves with the
frame's sequence number (30 positions), so each /cmd_vel stays matchable to its frame. What is
left between the camera stamp and /cmd_vel is the ROS transport (a 640x480 frame in, two small
messages out), the thread hand-offs and AI_driver.

Run by bench_ftl_latency.py as `python3 benchmarks/ftl_floor_node.py __name:=detectnet`.
"""
import sys

import rospy
from vision_msgs.msg import Detection2DArray

from detectnet.boxes import Detection
from detectnet.messages import detections_to_msg
from morbot_common.image_node import CameraFrames, run_node
from morbot_common.inference import network_cores

POSITIONS = 30
STEP_PX = 10.0


class FloorNode:
    def __init__(self):
        self.info_pub = rospy.Publisher("detections/info", Detection2DArray, queue_size=2)
        self.camera = CameraFrames("ftl_floor", "camera/image_raw", self.on_frame, self.on_bad_frame,
                                   cpu_affinity=network_cores(0))

    def on_frame(self, msg, bgr):
        x1 = STEP_PX * (msg.header.seq % POSITIONS)
        box = Detection(1, 0.9, x1, 0.25 * bgr.shape[0], x1 + 0.3 * bgr.shape[1], 0.9 * bgr.shape[0])
        self.info_pub.publish(detections_to_msg([box], msg.header))

    def on_bad_frame(self, msg):
        self.info_pub.publish(detections_to_msg([], msg.header))


if __name__ == "__main__":
    sys.exit(run_node("ftl_floor", FloorNode))
