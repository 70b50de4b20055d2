#!/usr/bin/env python3
"""rostest node for segnet_sim.test: segnet_node on sim_bot frames (see the .test file)."""
import json
import math
import threading
import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import Twist
from sensor_msgs.msg import Image, PointCloud
from std_msgs.msg import String


class SegnetSimTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("segnet_sim_check")
        cls.lock = threading.Lock()
        cls.clouds = []        # (receive time, PointCloud)
        cls.image_stamps = set()
        cls.state = None
        rospy.Subscriber("/segnet_estimations/positions", PointCloud, cls._on_cloud, queue_size=50)
        rospy.Subscriber("/camera/image_raw", Image, cls._on_image, queue_size=5, buff_size=2 ** 24)
        rospy.Subscriber("/sim_bot/state", String, cls._on_state, queue_size=5)
        cls.cmd = rospy.Publisher("/cmd_vel", Twist, queue_size=5)

    @classmethod
    def _on_cloud(cls, msg):
        with cls.lock:
            cls.clouds.append((time.monotonic(), msg))

    @classmethod
    def _on_image(cls, msg):
        with cls.lock:
            cls.image_stamps.add(msg.header.stamp.to_nsec())

    @classmethod
    def _on_state(cls, msg):
        cls.state = json.loads(msg.data)

    def clouds_since(self, t0):
        with self.lock:
            return [c for t, c in self.clouds if t >= t0]

    def drive(self, linear_x, angular_z, until, timeout_s):
        """Publish a command at 20 Hz until until(state) is true; then stop."""
        deadline = time.monotonic() + timeout_s
        twist = Twist()
        twist.linear.x, twist.angular.z = linear_x, angular_z
        rate = rospy.Rate(20)
        while time.monotonic() < deadline and not rospy.is_shutdown():
            if self.state is not None and until(self.state["robot"]):
                break
            self.cmd.publish(twist)
            rate.sleep()
        self.cmd.publish(Twist())
        return self.state["robot"]

    def settle_centroid(self, wait_s=1.5):
        """Mean centroid x over the clouds of the last part of a still period (None: empty)."""
        time.sleep(wait_s * 0.5)
        t0 = time.monotonic()
        time.sleep(wait_s * 0.5)
        clouds = self.clouds_since(t0)
        self.assertGreater(len(clouds), 3, "segnet_node publishes one cloud per frame")
        points = [c.points[0] for c in clouds if c.points]
        if len(points) < len(clouds):
            return None, len(clouds) - len(points)
        return sum(p.x for p in points) / len(points), 0

    def test_wall_then_floor_then_turns(self):
        deadline = time.monotonic() + 40
        while self.state is None or not self.clouds_since(0):
            self.assertLess(time.monotonic(), deadline, "no sim state or no segnet output")
            time.sleep(0.2)
        # 1. facing the wall 5 cm away: every cloud is empty
        cx, empty = self.settle_centroid(2.0)
        self.assertIsNone(cx, "a wall up close was taken for floor")
        recent = self.clouds_since(time.monotonic() - 1.0)
        self.assertTrue(recent and all(len(c.points) == 0 for c in recent))
        # the cloud keeps the camera image's header
        with self.lock:
            stamps = set(self.image_stamps)
        self.assertTrue(all(c.header.stamp.to_nsec() in stamps and c.header.frame_id == "camera"
                            for c in recent[-3:]))
        # 2. back up 0.6 m: the strip ahead is floor, centred
        start_x = self.state["robot"]["x"]
        self.drive(-0.3, 0.0, lambda r: r["x"] < start_x - 0.6, 10.0)
        cx0, empty = self.settle_centroid()
        self.assertIsNotNone(cx0, "no floor found on the strip (%d empty clouds)" % empty)
        self.assertLess(abs(cx0 - 319.5), 40, "centroid of a straight strip ahead: %.1f" % cx0)
        with self.lock:
            last = [c for _, c in self.clouds[-5:] if c.points]
        self.assertTrue(all(0 <= c.points[0].y < 480 and c.points[0].y > 240 for c in last))
        # 3. turn left (counter-clockwise) 20 deg: the strip is now to the right
        yaw0 = self.state["robot"]["yaw"]
        self.drive(0.0, 0.06, lambda r: r["yaw"] > yaw0 + math.radians(20), 10.0)
        cx_left, _ = self.settle_centroid()
        # 4. turn right to -20 deg: the strip is to the left
        self.drive(0.0, -0.06, lambda r: r["yaw"] < yaw0 - math.radians(20), 10.0)
        cx_right, _ = self.settle_centroid()
        rospy.loginfo("segnet_sim: centroid x ahead %.1f, after a left turn %.1f, after a right "
                      "turn %.1f", cx0, cx_left or float("nan"), cx_right or float("nan"))
        self.assertIsNotNone(cx_left)
        self.assertIsNotNone(cx_right)
        self.assertGreater(cx_left, cx0 + 12)   # ~23 px measured for 20 deg
        self.assertLess(cx_right, cx0 - 12)


if __name__ == "__main__":
    rostest.rosrun("segnet", "segnet_sim", SegnetSimTest)
