#!/usr/bin/env python3
"""Runs on the "robot" side of tests/test_two_machines.py and writes what it sees as JSON lines.

Each line: {"k": kind, "t": receive time (s, this machine's clock), ...}
  state  /sim_bot/state: the robot's pose and the person's (sim ground truth)
  det    /detections/info from the laptop: its header stamp (= the camera frame's stamp) and
         the person boxes
  cmd    /cmd_vel from the laptop (AI_driver): linear.x, angular.z
  frame  /camera/image_raw/compressed: stamp and bytes of each JPEG frame
Usage: two_machines_probe.py <output file>
"""
import json
import sys
import threading

import rospy
from geometry_msgs.msg import Twist
from sensor_msgs.msg import CompressedImage
from std_msgs.msg import String
from vision_msgs.msg import Detection2DArray


def main():
    out = open(sys.argv[1], "w", buffering=1)
    lock = threading.Lock()

    def write(kind, **fields):
        fields["k"], fields["t"] = kind, rospy.get_time()
        with lock:
            out.write(json.dumps(fields) + "\n")

    rospy.init_node("two_machines_probe")
    rospy.Subscriber("sim_bot/state", String, lambda m: write("state", s=json.loads(m.data)),
                     queue_size=50)
    rospy.Subscriber("detections/info", Detection2DArray, lambda m: write(
        "det", stamp=m.header.stamp.to_sec(),
        boxes=[[d.results[0].id, d.bbox.center.x, d.bbox.size_x, d.bbox.size_y]
               for d in m.detections if d.results]), queue_size=50, tcp_nodelay=True)
    rospy.Subscriber("cmd_vel", Twist, lambda m: write("cmd", x=m.linear.x, z=m.angular.z),
                     queue_size=50, tcp_nodelay=True)
    rospy.Subscriber("camera/image_raw/compressed", CompressedImage, lambda m: write(
        "frame", stamp=m.header.stamp.to_sec(), n=len(m.data), fmt=m.format), queue_size=5)
    write("ready")
    rospy.spin()
    out.close()


if __name__ == "__main__":
    main()
