"""Shared helpers of the Follow the Leader rostest nodes: recorders of the sim's ground truth,
/cmd_vel and /detections/info, and the geometry the checks use."""
import json
import math
import threading

import rospy
from geometry_msgs.msg import Twist
from std_msgs.msg import String
from vision_msgs.msg import Detection2DArray

from morbot_common.testing import artifacts_dir  # noqa: F401 (used by the ftl test nodes)

# The person in sim_bot's `cameraman` billboard stands left of the photo's centre: in the photo
# (512 px wide) the hand-labelled person box spans x = 0..330 px (tests/test_detectnet.py), so the
# body's centre is at 165/512 of the width, 0.178 widths left of the billboard centre as the robot
# sees it (billboards face the camera). The robot aims at the body, so the heading error is
# measured to that point.
CAMERAMAN_BODY_OFFSET_WIDTHS = (256.0 - 165.0) / 512.0
CAMERAMAN_BILLBOARD_WIDTH_M = 1.6   # square photo, 1.6 m tall in the room_person worlds


def wrap_deg(angle_deg):
    return (angle_deg + 180.0) % 360.0 - 180.0


def geometry(robot, target, body_offset_m=0.0):
    """(distance_m, heading_error_deg) from the robot to the target's body.

    robot: dict with x, y, yaw (m, rad); target: dict with x, y (m); body_offset_m: how far the
    body is left of the billboard centre, seen from the robot. Heading error > 0: target to the left.
    """
    dx, dy = target["x"] - robot["x"], target["y"] - robot["y"]
    dist = math.hypot(dx, dy)
    bearing = math.degrees(math.atan2(dy, dx))
    if dist > 1e-6 and body_offset_m:
        bearing += math.degrees(math.atan2(body_offset_m, dist))
    return dist, wrap_deg(bearing - math.degrees(robot["yaw"]))


class Recorder:
    """Collects /sim_bot/state, /cmd_vel and /detections/info with receive times (s).

    ns: the robot's namespace ("/r1"); empty: the root. cmd_topic is taken as given."""

    def __init__(self, cmd_topic="/cmd_vel", ns=""):
        self.lock = threading.Lock()
        self.states = []   # (t, state dict)
        self.cmds = []     # (t, linear.x, angular.z)
        self.dets = []     # (t, stamp s, [(id, score, cx, cy, sx, sy)])
        ns = ns.rstrip("/")
        rospy.Subscriber(ns + "/sim_bot/state", String, self._on_state, queue_size=100)
        rospy.Subscriber(cmd_topic, Twist, self._on_cmd, queue_size=100)
        rospy.Subscriber(ns + "/detections/info", Detection2DArray, self._on_dets, queue_size=100)

    def _on_state(self, msg):
        with self.lock:
            self.states.append((rospy.get_time(), json.loads(msg.data)))

    def _on_cmd(self, msg):
        with self.lock:
            self.cmds.append((rospy.get_time(), msg.linear.x, msg.angular.z))

    def _on_dets(self, msg):
        boxes = [(d.results[0].id, d.results[0].score, d.bbox.center.x, d.bbox.center.y,
                  d.bbox.size_x, d.bbox.size_y) for d in msg.detections if d.results]
        with self.lock:
            self.dets.append((rospy.get_time(), msg.header.stamp.to_sec(), boxes))

    def states_between(self, t0, t1=float("inf")):
        with self.lock:
            return [s for t, s in self.states if t0 <= t <= t1]

    def cmds_between(self, t0, t1=float("inf")):
        with self.lock:
            return [c for c in self.cmds if t0 <= c[0] <= t1]

    def dets_between(self, t0, t1=float("inf")):
        with self.lock:
            return [d for d in self.dets if t0 <= d[0] <= t1]
